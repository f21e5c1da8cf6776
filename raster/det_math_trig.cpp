// Deterministic sine and cosine (declared in det_math.h).
//
// Contract: detSin / detCos use only IEEE-754 double +, -, * and / (plus exact conversions
// between double and int64), so they return the same bits on every platform built with
// -ffp-contract=off. No libm function is called.
//
// Method:
//  * Argument reduction x = n * pi/2 + r (Cody-Waite). pi/2 is split into three parts of
//    33 significant bits each plus a 53-bit tail (~152 bits of pi/2 in all). With n of at
//    most 20 significant bits every product n * part is exact, and each subtraction is
//    done with an exact two-sum, so r is carried as a double-double (hi + lo).
//  * |x| < 2^19 * pi/2 (about 8.2e5) is reduced in one step; accuracy there is ~1 ulp.
//    Larger |x| is reduced in several such steps, each taking off a multiple of pi/2 whose
//    multiplier is truncated to 20 significant bits. This stays deterministic for every
//    finite x, but the 152-bit pi/2 limits accuracy: the absolute error of r grows like
//    |x| * 2^-152. Measured against glibc: <= 1 ulp for |x| up to 1e15, 3 ulp at 1e18;
//    beyond that the results are deterministic but increasingly inaccurate.
//  * sin and cos of r on [-pi/4, pi/4] are fdlibm's minimax polynomials (degree 13 and 14,
//    error below 1 ulp), taking the low part of r into account.
//  * sin is odd and cos even bit for bit (every step is sign-symmetric); sin(+-0) = +-0,
//    cos(0) = 1; NaN and +-inf give NaN.
#include <raster/det_math.h>

#include <cstdint>

namespace ffraster {
namespace {

constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPiOver2Part1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
constexpr double kPiOver2Part2 = 6.07710050630396597660e-11;  // next 33 bits
constexpr double kPiOver2Part3 = 2.02226624871116645580e-21;  // next 33 bits
constexpr double kPiOver2Tail = 8.47842766036889956997e-32;   // pi/2 - parts 1..3
constexpr double kOneStepLimit = 524288.0;                    // 2^19: |n| of a single step
constexpr double kTwoPow21 = 2097152.0;
constexpr double kTiny = 7.450580596923828125e-09;            // 2^-27
constexpr double kMaxFinite = 1.7976931348623157e308;

struct DoubleDouble {
  double hi;
  double lo;
};

// hi + lo == a + b exactly, hi = fl(a + b) (Knuth's two-sum; no magnitude precondition).
DoubleDouble twoSum(double a, double b) {
  const double sum = a + b;
  const double bVirtual = sum - a;
  const double aVirtual = sum - bVirtual;
  const double error = (a - aVirtual) + (b - bVirtual);
  return {sum, error};
}

double absolute(double x) { return x < 0.0 ? -x : x; }

// Nearest integer, halves away from zero, for |y| < 2^52 (symmetric in the sign of y).
double roundToInteger(double y) {
  const double shifted = y < 0.0 ? y - 0.5 : y + 0.5;
  return static_cast<double>(static_cast<std::int64_t>(shifted));
}

// y with all but its top 20 significant bits cleared, for |y| >= 2^19 (an integer then).
double keepTop20Bits(double y) {
  // Scale |y| into [2^19, 2^20), drop the fraction, scale back: all exact.
  double scale = 1.0;
  double magnitude = absolute(y);
  while (magnitude >= 1048576.0 * scale) scale *= 2.0;
  const double truncated = static_cast<double>(static_cast<std::int64_t>(magnitude / scale)) * scale;
  return y < 0.0 ? -truncated : truncated;
}

// (hi + lo) - n * pi/2 as a double-double; exact up to the tail's rounding when n has
// at most 20 significant bits.
DoubleDouble subtractMultipleOfPiOver2(const DoubleDouble& x, double n) {
  const DoubleDouble step1 = twoSum(x.hi, -(n * kPiOver2Part1));
  const DoubleDouble step2 = twoSum(step1.hi, -(n * kPiOver2Part2));
  const DoubleDouble step3 = twoSum(step2.hi, -(n * kPiOver2Part3));
  const double error = ((x.lo + step1.lo) + (step2.lo + step3.lo)) - n * kPiOver2Tail;
  return twoSum(step3.hi, error);
}

// n mod 4 for an integer-valued double n (multiples of 4 when |n| >= 2^21 here).
int quadrantOf(double n) {
  if (absolute(n) >= kTwoPow21) return 0;
  return static_cast<int>(static_cast<std::int64_t>(n) & 3);
}

struct Reduced {
  DoubleDouble r;  // |r.hi| <= ~pi/4
  int quadrant;    // x = (4k + quadrant) * pi/2 + r
};

// Requires finite x.
Reduced reduceByPiOver2(double x) {
  DoubleDouble r{x, 0.0};
  int quadrant = 0;
  for (;;) {
    const double y = r.hi * kTwoOverPi;
    const bool finalStep = absolute(y) < kOneStepLimit;
    const double n = finalStep ? roundToInteger(y) : keepTop20Bits(y);
    r = subtractMultipleOfPiOver2(r, n);
    quadrant = (quadrant + quadrantOf(n)) & 3;
    if (finalStep) return {r, quadrant};
  }
}

constexpr double kS1 = -1.66666666666666324348e-01;
constexpr double kS2 = 8.33333333332248946124e-03;
constexpr double kS3 = -1.98412698298579493134e-04;
constexpr double kS4 = 2.75573137070700676789e-06;
constexpr double kS5 = -2.50507602534068634195e-08;
constexpr double kS6 = 1.58969099521155010221e-10;
constexpr double kC1 = 4.16666666666666019037e-02;
constexpr double kC2 = -1.38888888888741095749e-03;
constexpr double kC3 = 2.48015872894767294178e-05;
constexpr double kC4 = -2.75573143513906633035e-07;
constexpr double kC5 = 2.08757232129817482790e-09;
constexpr double kC6 = -1.13596475577881948265e-11;

// sin(x + y) for |x| <= ~pi/4, |y| <= ulp(x)/2.
double sinKernel(double x, double y) {
  if (absolute(x) < kTiny) return x + y;
  const double z = x * x;
  const double w = z * z;
  const double r = kS2 + z * (kS3 + z * kS4) + z * w * (kS5 + z * kS6);
  const double v = z * x;
  return x - ((z * (0.5 * y - v * r) - y) - v * kS1);
}

// cos(x + y) for |x| <= ~pi/4, |y| <= ulp(x)/2.
double cosKernel(double x, double y) {
  if (absolute(x) < kTiny) return 1.0;
  const double z = x * x;
  const double w = z * z;
  const double r = z * (kC1 + z * (kC2 + z * kC3)) + w * w * (kC4 + z * (kC5 + z * kC6));
  const double halfZ = 0.5 * z;
  const double oneMinusHalfZ = 1.0 - halfZ;
  return oneMinusHalfZ + (((1.0 - oneMinusHalfZ) - halfZ) + (z * r - x * y));
}

bool isFinite(double x) { return absolute(x) <= kMaxFinite; }  // false for NaN and inf

}  // namespace

double detSin(double x) {
  if (!isFinite(x)) return x - x;
  if (absolute(x) < kTiny) return x;  // keeps the sign of zero
  const Reduced reduced = reduceByPiOver2(x);
  const double hi = reduced.r.hi;
  const double lo = reduced.r.lo;
  switch (reduced.quadrant) {
    case 0: return sinKernel(hi, lo);
    case 1: return cosKernel(hi, lo);
    case 2: return -sinKernel(hi, lo);
    default: return -cosKernel(hi, lo);
  }
}

double detCos(double x) {
  if (!isFinite(x)) return x - x;
  if (absolute(x) < kTiny) return 1.0;
  const Reduced reduced = reduceByPiOver2(x);
  const double hi = reduced.r.hi;
  const double lo = reduced.r.lo;
  switch (reduced.quadrant) {
    case 0: return cosKernel(hi, lo);
    case 1: return -sinKernel(hi, lo);
    case 2: return -cosKernel(hi, lo);
    default: return sinKernel(hi, lo);
  }
}

}  // namespace ffraster
