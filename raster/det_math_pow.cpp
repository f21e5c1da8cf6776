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
//
// Speed without changing a bit: detPowf first computes x^y by a short table-driven
// log2/exp2 in double (tables built once from the reference routines below; error far
// below 2^-40 relative). Both that value and the reference series' value are within
// 2^-40 of the exact power, so when the fast value is farther than 2^-35 (relative) from
// the midpoint between two floats, both round to the same float and the fast one is
// returned; otherwise (about 1 call in 2^12) the reference series decides. That holds
// for subnormal results too (the midpoints are then those of the multiples of 2^-149).
// Far outside the float range (t = y log2 x below -151 or from 129 on) the result is 0
// or +inf, which the series also gives since its t agrees with the fast one to ~1e-8
// relative; between 127.5 and 129 the series decides. detPowf therefore returns exactly
// what detPowfReference returns, for every input. detPowfBatch (det_math_pow_simd.cpp) runs
// the same steps on lanes with Highway (det_math_pow_lanes.h).
#include <raster/det_math.h>
#include <raster/det_math_pow_tables.h>

#include <algorithm>
#include <cmath>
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

// Tables for the fast path, from exactly representable arguments through the reference
// routines: inverse[j] ~ 1 / (1 + (j + 0.5) / 256) with 16 significant bits (so a float
// mantissa times it is exact in double), minus_log2_inverse[j] = -log2(inverse[j]),
// exp2_fraction[j] = 2^(j / 256).
DetPowTables buildTables() {
  DetPowTables tables;
  for (int j = 0; j < 256; ++j) {
    const double centre = 1.0 + (static_cast<double>(j) + 0.5) / 256.0;
    const double scaled = 65536.0 / centre;  // in (32768, 65536]: 16 integer bits
    const double rounded = (scaled + kRoundBias) - kRoundBias;
    tables.inverse[j] = rounded / 65536.0;  // exact
    tables.minus_log2_inverse[j] = -log2Positive(tables.inverse[j]);
  }
  for (int j = 0; j < 256; ++j) tables.exp2_fraction[j] = exp2Bounded(static_cast<double>(j) / 256.0);
  return tables;
}

constexpr double kInverseLn2 = 1.44269504088896340736;
constexpr std::uint64_t kBelowFloatMask = (std::uint64_t(1) << 29) - 1;  // double bits a float drops
constexpr std::uint64_t kFloatMidpoint = std::uint64_t(1) << 28;
constexpr std::uint64_t kMidpointMargin = std::uint64_t(1) << 17;  // 2^-35 relative
// The fast path's range of t = y log2 x: results from 2^-151 (rounding to 0) up to
// 2^127.5, with the float spacing 2^-149 below 2^-125.5; +inf from 2^129 on.
constexpr double kSmallestFastT = -151.0;
constexpr double kSmallResultT = -125.5;
constexpr double kLargestFastT = 127.5;
constexpr double kInfiniteT = 129.0;

// x^y for finite normal x > 0, x != 1, finite y != 0: the fast value when it provably
// rounds like the reference, else the reference.
float powFast(float x, float y) {
  const DetPowTables& tables = detPowTables();
  std::uint32_t xbits = 0;
  std::memcpy(&xbits, &x, sizeof xbits);
  const int exponent = static_cast<int>(xbits >> 23) - 127;
  const int j = static_cast<int>((xbits >> 15) & 255);
  const double mantissa = doubleFromBits((static_cast<std::uint64_t>(xbits & 0x7fffff) << 29) | kDoubleExponentOfOne);
  const double r = mantissa * tables.inverse[j] - 1.0;  // both steps exact, |r| < 2^-8.9
  // log(1 + r) = r - r^2/2 + ... + r^5/5, |r|^6 / 6 < 1e-17; in two halves for latency.
  const double r2 = r * r;
  const double log1p_r = (r - 0.5 * r2) + r2 * r * ((1.0 / 3.0 - 0.25 * r) + 0.2 * r2);
  const double log2_x =
      static_cast<double>(exponent) + (tables.minus_log2_inverse[j] + log1p_r * kInverseLn2);
  const double t = static_cast<double>(y) * log2_x;
  if (!(t >= kSmallestFastT && t < kLargestFastT)) {
    // This t and the series' agree to ~1e-8 relative, so beyond these bounds the series
    // gives 0 (2^t < 2^-150.99 rounds to 0) or +inf (t >= 128.99) as well.
    if (t < kSmallestFastT) return 0.0f;
    if (t >= kInfiniteT) return std::numeric_limits<float>::infinity();
    return powPositiveFinite(x, y);
  }
  const double scaled = (t * 256.0 + kRoundBias) - kRoundBias;  // nearest multiple of 1/256, times 256
  const double f = t - scaled * (1.0 / 256.0);                  // |f| <= 1/512
  const int n = static_cast<int>(scaled);
  const int whole = n >> 8;  // floor(n / 256)
  const int fraction = n & 255;
  const double g = f * kLn2;  // |g| < 0.0014: |g|^5 / 5! < 1e-16 * 2^-8
  const double g2 = g * g;
  const double exp_g = (1.0 + g) + g2 * ((0.5 + g * (1.0 / 6.0)) + g2 * (1.0 / 24.0));
  const double value = tables.exp2_fraction[fraction] * exp_g * powerOfTwo(whole);
  if (t <= kSmallResultT) {
    // Below 2^-125.5 the floats are the multiples of 2^-149 (subnormal, or in
    // [2^-126, 2^-125)): the midpoints are where q = value * 2^149 is an integer + 1/2.
    const double q = value * 0x1p149;  // exact
    const double nearest_integer = (q + kRoundBias) - kRoundBias;
    const double to_midpoint = 0.5 - std::fabs(q - nearest_integer);  // exact where it matters (near 0)
    if (to_midpoint <= q * 0x1p-35) return powPositiveFinite(x, y);
    return static_cast<float>(value);
  }
  // |below - midpoint| <= margin, as one unsigned comparison (no data-dependent branch).
  const std::uint64_t below = bitsOf(value) & kBelowFloatMask;
  if (below - (kFloatMidpoint - kMidpointMargin) <= 2 * kMidpointMargin) return powPositiveFinite(x, y);
  return static_cast<float>(value);
}

bool isSpecial(float x, float y) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  return y == 0.0f || x == 1.0f || isNan(x) || isNan(y) || x < 0.0f || x == 0.0f ||
         x == kInfinity || y == kInfinity || y == -kInfinity;
}

}  // namespace

const DetPowTables& detPowTables() {
  static const DetPowTables tables = buildTables();
  return tables;
}

float detPowf(float x, float y) {
  if (!isSpecial(x, y) && x >= std::numeric_limits<float>::min()) return powFast(x, y);
  return detPowfReference(x, y);
}

float detPowfReference(float x, float y) {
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
