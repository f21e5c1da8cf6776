// detPowf: x^y for the lighting path (spotlight exponent, specular exponent), the same
// bits on every machine.
//
// Contract: detPowf(x, y) for x >= 0 returns x^y rounded to float. It is computed in
// double as 2^(y * log2 x) from IEEE-754 +, -, *, / and bit manipulation only (no libm),
// so it depends on nothing but IEEE arithmetic; with -ffp-contract=off and SSE2 (or any
// FPU that rounds every double operation once) it is bit-identical everywhere. The
// double intermediate is within a few 1e-15 relative of the exact power, so the float
// result is the correctly rounded powf except in rare near-halfway cases (then 1 ulp).
// Special values follow GL's lighting and C's pow: y == 0 or x == 1 gives 1 (0^0 = 1),
// 0^y = 0 for y > 0 and +inf for y < 0, inf^y = inf / 0, NaN in gives NaN, and a
// negative x (never produced by GL's lighting) gives NaN.
#include <raster/det_math.h>

#include <cstdint>
#include <cstring>
#include <limits>

namespace ffraster {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr double kSqrt2 = 1.41421356237309504880;
// Round-to-nearest-integer bias: adding and subtracting it rounds |t| < 2^51 to an integer.
constexpr double kRoundBias = 6755399441055744.0;  // 1.5 * 2^52
constexpr int kAtanhTerms = 13;   // s^2 <= 0.0295: 0.0295^13 / 27 < 1e-21
constexpr int kExpTerms = 16;     // |g| <= 0.347: 0.347^17 / 17! < 1e-22
constexpr int kDoubleExponentBias = 1023;
constexpr std::uint64_t kDoubleMantissaMask = 0x000fffffffffffffULL;
constexpr std::uint64_t kDoubleExponentOfOne = 0x3ff0000000000000ULL;

std::uint64_t bitsOf(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

double doubleFromBits(std::uint64_t bits) {
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

bool isNan(double value) { return value != value; }

// 2^n for an integer n inside the double's normal exponent range.
double powerOfTwo(int n) {
  return doubleFromBits(static_cast<std::uint64_t>(n + kDoubleExponentBias) << 52);
}

// log2 of a positive, finite, normal double. x = 2^e * m with m in [sqrt(1/2), sqrt(2)),
// and ln m = 2 atanh(s), s = (m - 1) / (m + 1), summed as a series in s^2.
double log2Positive(double x) {
  const std::uint64_t bits = bitsOf(x);
  int exponent = static_cast<int>((bits >> 52) & 0x7ff) - kDoubleExponentBias;
  double mantissa = doubleFromBits((bits & kDoubleMantissaMask) | kDoubleExponentOfOne);
  if (mantissa >= kSqrt2) {
    mantissa *= 0.5;  // exact
    ++exponent;
  }
  const double s = (mantissa - 1.0) / (mantissa + 1.0);  // mantissa - 1 is exact
  const double s2 = s * s;
  double series = 0.0;  // 1 + s2/3 + s2^2/5 + ...
  for (int k = kAtanhTerms; k >= 0; --k) {
    series = series * s2 + 1.0 / static_cast<double>(2 * k + 1);
  }
  const double ln_mantissa = 2.0 * s * series;
  return static_cast<double>(exponent) + ln_mantissa / kLn2;
}

// 2^t for t in [-152, 129]: t = n + f with n the nearest integer, 2^f = e^(f ln 2) by a
// Horner-evaluated Taylor series, then scaled exactly by 2^n.
double exp2Bounded(double t) {
  const double n = (t + kRoundBias) - kRoundBias;
  const double f = t - n;  // exact, |f| <= 0.5
  const double g = f * kLn2;
  double series = 1.0;
  for (int k = kExpTerms; k >= 1; --k) {
    series = 1.0 + g * series / static_cast<double>(k);
  }
  return series * powerOfTwo(static_cast<int>(n));
}

// x^y for finite x > 0, x != 1, finite y != 0, rounded once from double to float.
float powPositiveFinite(float x, float y) {
  const double t = static_cast<double>(y) * log2Positive(static_cast<double>(x));
  if (t >= 129.0) return std::numeric_limits<float>::infinity();
  if (t < -152.0) return 0.0f;  // below half the smallest float denormal (2^-150)
  return static_cast<float>(exp2Bounded(t));
}

}  // namespace

float detPowf(float x, float y) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (y == 0.0f || x == 1.0f) return 1.0f;
  if (isNan(x) || isNan(y) || x < 0.0f) return std::numeric_limits<float>::quiet_NaN();
  if (x == 0.0f) return y > 0.0f ? 0.0f : kInfinity;
  if (x == kInfinity) return y > 0.0f ? kInfinity : 0.0f;
  if (y == kInfinity) return x < 1.0f ? 0.0f : kInfinity;
  if (y == -kInfinity) return x < 1.0f ? kInfinity : 0.0f;
  return powPositiveFinite(x, y);
}

}  // namespace ffraster
