// CPU dispatch: where ffraster runs faster code on CPUs that have FMA or AVX2.
//
// Contract: FFRASTER_FMA_CLONES before a function compiles it twice, with FMA
// instructions and without, chosen by CPU at load time (GCC/Clang target_clones). Both
// clones evaluate the same explicit std::fma calls, which are correctly rounded either way
// (the instruction, or libm's fmaf), so the bits are the same. FFRASTER_HAVE_AVX2_RASTER
// enables the rasterizer's eight-pixel AVX2 loop, chosen at run time, which performs the
// same IEEE operations per pixel as the scalar loop. Building with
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
// Whether this CPU runs the AVX2 and the AVX2 + FMA paths (asked once, then cached).
inline bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
inline bool cpuHasAvx2Fma() {
  static const bool has = cpuHasAvx2() && __builtin_cpu_supports("fma");
  return has;
}
#endif

#endif  // FFRASTER_RASTER_CPU_DISPATCH_H
