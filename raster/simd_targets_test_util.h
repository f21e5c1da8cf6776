// Test helper: one instance of a test per Highway target compiled into ffraster
// (HWY_TARGETS), run with Highway's dispatch pinned to that target, for tests that hold a
// SIMD kernel (raster/simd_kernels.h) to the portable path bit for bit. An instance is
// skipped, not passed, where this CPU lacks the target or the target has no SIMD kernel
// (it takes the portable path, so there is nothing to compare; a FFRASTER_PORTABLE build
// has only such a target).
#ifndef FFRASTER_RASTER_SIMD_TARGETS_TEST_UTIL_H
#define FFRASTER_RASTER_SIMD_TARGETS_TEST_UTIL_H

#include <raster/simd_kernels.h>

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffraster {

class PerSimdTarget : public ::testing::TestWithParam<std::int64_t> {
 protected:
  void SetUp() override {
    const std::int64_t target = GetParam();
    if ((FFRASTER_SIMD_KERNEL_TARGETS & target) == 0) {
      GTEST_SKIP() << hwy::TargetName(target) << " has no SIMD kernel (it takes the portable path)";
    }
    if ((hwy::SupportedTargets() & target) == 0) GTEST_SKIP() << "this CPU lacks " << hwy::TargetName(target);
    hwy::SetSupportedTargetsForTest(target);
  }
  void TearDown() override { hwy::SetSupportedTargetsForTest(0); }
};

// Every target compiled in, one bit each.
inline std::vector<std::int64_t> compiledSimdTargets() {
  std::vector<std::int64_t> targets;
  for (std::int64_t left = HWY_TARGETS; left != 0; left &= left - 1) targets.push_back(left & -left);
  return targets;
}

inline std::string simdTargetName(const ::testing::TestParamInfo<std::int64_t>& info) {
  return hwy::TargetName(info.param);
}

}  // namespace ffraster

#define FFRASTER_INSTANTIATE_PER_SIMD_TARGET(suite)                                                   \
  INSTANTIATE_TEST_SUITE_P(Targets, suite, ::testing::ValuesIn(::ffraster::compiledSimdTargets()), \
                           ::ffraster::simdTargetName)

#endif  // FFRASTER_RASTER_SIMD_TARGETS_TEST_UTIL_H
