// CPU dispatch: where ffraster runs faster code on CPUs that have FMA, AVX2 or AVX-512.
//
// Contract: FFRASTER_FMA_CLONES before a function compiles it twice, with FMA
// instructions and without, chosen by CPU at load time (GCC/Clang target_clones). Both
// clones evaluate the same explicit std::fma calls, which are correctly rounded either way
// (the instruction, or libm's fmaf), so the bits are the same. FFRASTER_HAVE_AVX2_RASTER
// enables the hand-written AVX2 / AVX-512 paths chosen at run time by CPU (the vertex
// stage, block marking), which perform the same IEEE operations per lane as the scalar code. The
// rasterizer, culling and set-up are Highway kernels instead (raster/simd_kernels.h). Building with
// FFRASTER_NO_CPU_DISPATCH (CMake option FFRASTER_PORTABLE) keeps only the portable paths,
// so the determinism matrix can prove they give the same bytes on an FMA/AVX2 machine.
#ifndef FFRASTER_RASTER_CPU_DISPATCH_H
#define FFRASTER_RASTER_CPU_DISPATCH_H

#if defined(__x86_64__) && defined(__GNUC__) && !defined(FFRASTER_NO_CPU_DISPATCH)
#define FFRASTER_FMA_CLONES __attribute__((target_clones("fma", "default")))
#define FFRASTER_HAVE_AVX2_RASTER 1
#else
#define FFRASTER_FMA_CLONES
#define FFRASTER_HAVE_AVX2_RASTER 0
#endif

#if FFRASTER_HAVE_AVX2_RASTER
// The target of functions written for the AVX-512 paths (with the AVX2 + FMA they build on).
#define FFRASTER_TARGET_AVX512 __attribute__((target("avx2,fma,avx512f,avx512vl,avx512dq,avx512bw")))

// GCC 12's AVX-512 headers trip -W(maybe-)uninitialized on their own _mm512_undefined
// placeholders, a known false positive: silenced around the AVX-512 code only.
#if defined(__GNUC__) && !defined(__clang__)
#define FFRASTER_AVX512_WARNINGS_OFF                                                     \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wuninitialized\"") \
      _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")
#define FFRASTER_AVX512_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define FFRASTER_AVX512_WARNINGS_OFF
#define FFRASTER_AVX512_WARNINGS_ON
#endif

// Whether this CPU runs the AVX2 and the AVX2 + FMA paths (asked once, then cached).
inline bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
inline bool cpuHasAvx2Fma() {
  static const bool has = cpuHasAvx2() && __builtin_cpu_supports("fma");
  return has;
}
// AVX-512 F, VL, DQ and BW (libgcc also checks that the OS saves the mask and zmm state).
inline bool cpuHasAvx512() {
  static const bool has = cpuHasAvx2Fma() && __builtin_cpu_supports("avx512f") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512bw");
  return has;
}
#endif

#endif  // FFRASTER_RASTER_CPU_DISPATCH_H
