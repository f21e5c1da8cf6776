// AVX2 helpers shared by the stages' eight-lane paths (face culling, triangle set-up).
//
// Contract: compiled only where cpu_dispatch.h enables the AVX2 paths; every function is
// `target("avx2")` and inline, called from `target("avx2")` code chosen at run time.
// Data movement only (loads and shuffles): no arithmetic, so nothing here can change a bit.
#ifndef FFRASTER_RASTER_SIMD_AVX2_H
#define FFRASTER_RASTER_SIMD_AVX2_H

#include <raster/cpu_dispatch.h>

#if FFRASTER_HAVE_AVX2_RASTER
#include <immintrin.h>

namespace ffraster {

// Four consecutive floats of eight records, one vector per float: v[0] holds the first
// float of every record, and so on.
struct Lanes4 {
  __m256 v[4];
};

// The four floats at each of eight addresses, transposed into Lanes4.
__attribute__((target("avx2"))) inline Lanes4 transpose8x4(const float* const p[8]) {
  const __m256 r0 = _mm256_loadu2_m128(p[4], p[0]), r1 = _mm256_loadu2_m128(p[5], p[1]);
  const __m256 r2 = _mm256_loadu2_m128(p[6], p[2]), r3 = _mm256_loadu2_m128(p[7], p[3]);
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
  const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
  return {{_mm256_shuffle_ps(t0, t2, 0x44), _mm256_shuffle_ps(t0, t2, 0xee),
           _mm256_shuffle_ps(t1, t3, 0x44), _mm256_shuffle_ps(t1, t3, 0xee)}};
}

}  // namespace ffraster

#endif  // FFRASTER_HAVE_AVX2_RASTER
#endif  // FFRASTER_RASTER_SIMD_AVX2_H
