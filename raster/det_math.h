// Deterministic transcendental functions: the same bits on every CPU, compiler and libm.
//
// Contract: built from IEEE-754 +, -, *, / and sqrt only (correctly rounded everywhere,
// and -ffp-contract=off forbids fusing them), so results do not depend on the platform's
// libm, which differs between glibc versions and architectures. Accuracy is within about
// one ulp of the double result for detSin/detCos and within one float ulp for detPowf.
#ifndef FFRASTER_RASTER_DET_MATH_H
#define FFRASTER_RASTER_DET_MATH_H

#include <cstddef>

namespace ffraster {

inline constexpr double kPi = 3.14159265358979323846;

double detSin(double x);  // defined in det_math_trig.cpp
double detCos(double x);  // defined in det_math_trig.cpp
// x^y for x >= 0 as GL's lighting uses it (0^0 = 1, 0^y = 0 for y > 0).
float detPowf(float x, float y);  // defined in det_math_pow.cpp
// The series detPowf is defined by (slower); detPowf returns exactly its bits.
float detPowfReference(float x, float y);
// out[k] = detPowf(x[k], y[k]) for k < count, on SIMD lanes where the CPU has a kernel
// (det_math_pow_simd.cpp, Highway), bit for bit the same.
void detPowfBatch(const float* x, const float* y, std::size_t count, float* out);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_DET_MATH_H
