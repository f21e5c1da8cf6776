// Version text: see version_text.h for the contract.
#include <apps/version_text.h>

#include <raster/simd_kernels.h>

#include <hwy/targets.h>

namespace ffraster {

std::string versionText() {
  const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  // Highway numbers better targets with lower bits; dynamic dispatch takes the lowest.
  const std::int64_t chosen = targets.empty() ? HWY_STATIC_TARGET : targets.front();
  const bool simd = (FFRASTER_SIMD_KERNEL_TARGETS & chosen) != 0;
  return std::string("ffraster ") + FFRASTER_VERSION + "\nSIMD target: " + hwy::TargetName(chosen) +
         (simd ? " (SIMD kernels)" : " (portable kernels: this target's multiply-add rounds twice)");
}

}  // namespace ffraster
