// Mask helpers shared by the Highway kernels (raster/*_simd.cpp), per target: include it
// after <hwy/highway.h> in a file that re-includes itself through foreach_target.h.
//
// Contract: both(a, b) is hn::And(a, b), lane for lane, on every target. On AVX-512 it
// combines the mask registers' bits with a plain &, which the compiler folds into the
// compare that produced one of them (a write-masked vpcmp); Highway 1.0.3's And is the
// kand intrinsic, which it keeps as a separate instruction (measured: 78 kandw and no
// masked compare in the culling kernel, 24 and 48 with this).
#if defined(FFRASTER_RASTER_SIMD_MASK_OPS_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FFRASTER_RASTER_SIMD_MASK_OPS_H_
#undef FFRASTER_RASTER_SIMD_MASK_OPS_H_
#else
#define FFRASTER_RASTER_SIMD_MASK_OPS_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

template <class M>
HWY_INLINE M both(M a, M b) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  return M{static_cast<decltype(a.raw)>(a.raw & b.raw)};
#else
  return hwy::HWY_NAMESPACE::And(a, b);
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#endif  // FFRASTER_RASTER_SIMD_MASK_OPS_H_
