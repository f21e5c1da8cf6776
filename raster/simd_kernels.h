// Which Highway targets run ffraster's SIMD kernels, and why only those.
//
// Contract: every kernel (raster/*_simd.cpp) is written once with Google Highway and
// compiled for each target Highway attains (foreach_target.h), chosen at run time by CPU
// (HWY_DYNAMIC_DISPATCH). A kernel takes its SIMD path only on a target in
// FFRASTER_SIMD_KERNEL_TARGETS: those whose MulAdd is one fused, correctly rounded
// operation per lane (x86 AVX2 and AVX-512, AArch64 NEON, SVE, SVE2), so that it performs
// exactly the IEEE operations of the portable std::fma code. On any other target (SSE4,
// SSSE3, EMU128, SCALAR, 32-bit NEON without VFPv4) MulAdd is a multiply then an add, two
// roundings: there the kernel declines and the caller runs the portable path. A build with
// FFRASTER_NO_CPU_DISPATCH (CMake FFRASTER_PORTABLE) compiles only Highway's static target
// and no SIMD path, to prove the portable code alone gives the same bytes.
//
// CMake compiles this library, and the units that pin its targets (the per-target tests),
// with the same HWY_DISABLED_TARGETS (SSSE3 and SSE4 are never used, so never built),
// because Highway's dispatch table layout depends on the set of compiled targets. It is
// private to them: a program using the installed library chooses its own.
#ifndef FFRASTER_RASTER_SIMD_KERNELS_H
#define FFRASTER_RASTER_SIMD_KERNELS_H

#include <hwy/detect_targets.h>

#if defined(FFRASTER_NO_CPU_DISPATCH)
#define FFRASTER_SIMD_KERNEL_TARGETS 0
#else
#define FFRASTER_SIMD_KERNEL_TARGETS                                                    \
  (HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL | HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128 | \
   (HWY_ARCH_ARM_A64 ? HWY_NEON : 0))
#endif

// Inside a kernel's per-target code: whether this target takes the SIMD path.
#define FFRASTER_SIMD_KERNEL_TARGET ((FFRASTER_SIMD_KERNEL_TARGETS & HWY_TARGET) != 0)

#endif  // FFRASTER_RASTER_SIMD_KERNELS_H
