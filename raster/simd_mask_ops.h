// Mask helpers shared by the Highway kernels (raster/*_simd.cpp), per target: include it
// after <hwy/highway.h> in a file that re-includes itself through foreach_target.h.
//
// Contract: both(a, b) is hn::And(a, b), lane for lane, on every target. On AVX-512 it
// combines the mask registers' bits with a plain &, which the compiler folds into the
// compare that produced one of them (a write-masked vpcmp); Highway 1.0.3's And is the
// kand intrinsic, which it keeps as a separate instruction (measured: 78 kandw and no
// masked compare in the culling kernel, 24 and 48 with this). bitsOf(d, m) is the bits
// StoreMaskBits writes (lane i in bit i), read from the mask register on AVX-512.
#if defined(FFRASTER_RASTER_SIMD_MASK_OPS_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FFRASTER_RASTER_SIMD_MASK_OPS_H_
#undef FFRASTER_RASTER_SIMD_MASK_OPS_H_
#else
#define FFRASTER_RASTER_SIMD_MASK_OPS_H_
#endif

#include <hwy/highway.h>

#include <cstdint>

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

// The mask's lanes as bits, lane i in bit i (StoreMaskBits' order), for up to 64 lanes.
// On AVX-512 the mask register already is those bits; elsewhere StoreMaskBits writes them
// to memory and they are read back.
template <class D>
HWY_INLINE std::uint64_t bitsOf(D d, hwy::HWY_NAMESPACE::Mask<D> mask) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  return std::uint64_t(mask.raw) & ((std::uint64_t(2) << (hwy::HWY_NAMESPACE::MaxLanes(d) - 1)) - 1);
#else
  std::uint8_t bytes[8] = {};
  hwy::HWY_NAMESPACE::StoreMaskBits(d, mask, bytes);
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= std::uint64_t(bytes[i]) << (8 * i);
  return bits;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#endif  // FFRASTER_RASTER_SIMD_MASK_OPS_H_
