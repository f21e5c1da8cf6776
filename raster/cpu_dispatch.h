// CPU dispatch for the scalar code: FMA instructions where the CPU has them.
//
// Contract: FFRASTER_FMA_CLONES before a function compiles it twice, with FMA
// instructions and without, chosen by CPU at load time (GCC/Clang target_clones). Both
// clones evaluate the same explicit std::fma calls, which are correctly rounded either way
// (the instruction, or libm's fmaf), so the bits are the same. Every SIMD kernel (culling,
// set-up, the rasterizer, the vertex transform, lighting and pow lanes, block marking) is a
// Highway kernel with its own dynamic dispatch instead (raster/simd_kernels.h). Building
// with FFRASTER_NO_CPU_DISPATCH (CMake option FFRASTER_PORTABLE) keeps only the portable
// paths, so the determinism matrix can prove they give the same bytes on an FMA/AVX2 machine.
#ifndef FFRASTER_RASTER_CPU_DISPATCH_H
#define FFRASTER_RASTER_CPU_DISPATCH_H

#if defined(__x86_64__) && defined(__GNUC__) && !defined(FFRASTER_NO_CPU_DISPATCH)
#define FFRASTER_FMA_CLONES __attribute__((target_clones("fma", "default")))
#else
#define FFRASTER_FMA_CLONES
#endif

#endif  // FFRASTER_RASTER_CPU_DISPATCH_H
