// Tests of detSin / detCos (raster/det_math_trig.cpp).
//
// Contract checked: within 2 ulp of the platform's std::sin / std::cos (glibc's are
// correctly rounded in practice) over many points of several ranges; exact special values
// (sin(+-0) = +-0, cos(0) = 1, NaN for inf and NaN); exact odd/even symmetry.
#include <raster/det_math.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace ffraster {
namespace {

// Distance in units of the last place between two finite doubles (ordered bit patterns).
std::int64_t ulpDistance(double a, double b) {
  auto ordered = [](double x) {
    std::int64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return bits < 0 ? std::numeric_limits<std::int64_t>::min() - bits : bits;
  };
  const std::int64_t difference = ordered(a) - ordered(b);
  return difference < 0 ? -difference : difference;
}

std::uint64_t bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

struct MaxErrors {
  std::int64_t sinUlps = 0;
  std::int64_t cosUlps = 0;
};

MaxErrors measure(double low, double high, int count, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> distribution(low, high);
  MaxErrors errors;
  for (int k = 0; k < count; ++k) {
    const double x = distribution(generator);
    errors.sinUlps = std::max(errors.sinUlps, ulpDistance(detSin(x), std::sin(x)));
    errors.cosUlps = std::max(errors.cosUlps, ulpDistance(detCos(x), std::cos(x)));
  }
  return errors;
}

void expectWithin2Ulps(double low, double high, std::uint64_t seed) {
  const MaxErrors errors = measure(low, high, 200000, seed);
  EXPECT_LE(errors.sinUlps, 2) << "sin on [" << low << ", " << high << "]";
  EXPECT_LE(errors.cosUlps, 2) << "cos on [" << low << ", " << high << "]";
}

TEST(DetMathTrig, MatchesLibmOnTheKernelInterval) { expectWithin2Ulps(-0.8, 0.8, 1); }
TEST(DetMathTrig, MatchesLibmOnOneTurn) { expectWithin2Ulps(0.0, 2.0 * kPi, 2); }
TEST(DetMathTrig, MatchesLibmOnMediumArguments) { expectWithin2Ulps(-100.0, 100.0, 3); }
TEST(DetMathTrig, MatchesLibmOnLargeArguments) { expectWithin2Ulps(-1.0e5, 1.0e5, 4); }
TEST(DetMathTrig, MatchesLibmBeyondTheOneStepRange) { expectWithin2Ulps(1.0e6, 1.0e9, 5); }
TEST(DetMathTrig, MatchesLibmOnSmallArguments) { expectWithin2Ulps(-1.0e-3, 1.0e-3, 6); }

TEST(DetMathTrig, MatchesLibmNearMultiplesOfHalfPi) {
  std::int64_t worstSin = 0;
  std::int64_t worstCos = 0;
  for (int k = -2000; k <= 2000; ++k) {
    const double center = k * (kPi / 2.0);
    double x = center;
    for (int step = 0; step < 8; ++step) {
      worstSin = std::max(worstSin, ulpDistance(detSin(x), std::sin(x)));
      worstCos = std::max(worstCos, ulpDistance(detCos(x), std::cos(x)));
      x = std::nextafter(x, 1.0e300);
    }
  }
  EXPECT_LE(worstSin, 2);
  EXPECT_LE(worstCos, 2);
}

TEST(DetMathTrig, GridAnglesOfTheTorus) {
  // The angles the surface uses: 2*pi*i/n for common n.
  for (int n : {3, 7, 64, 128, 1000, 1024, 2048}) {
    for (int i = 0; i <= n; ++i) {
      const double angle = 2.0 * kPi * i / n;
      EXPECT_LE(ulpDistance(detSin(angle), std::sin(angle)), 2) << angle;
      EXPECT_LE(ulpDistance(detCos(angle), std::cos(angle)), 2) << angle;
    }
  }
}

TEST(DetMathTrig, ExactSpecialValues) {
  EXPECT_EQ(bitsOf(detSin(0.0)), bitsOf(0.0));
  EXPECT_EQ(bitsOf(detSin(-0.0)), bitsOf(-0.0));
  EXPECT_EQ(detCos(0.0), 1.0);
  EXPECT_EQ(detCos(-0.0), 1.0);
  EXPECT_EQ(detSin(1.0e-300), 1.0e-300);
  EXPECT_EQ(detCos(1.0e-300), 1.0);
  EXPECT_TRUE(std::isnan(detSin(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(detCos(-std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(detSin(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(detCos(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(detCos(kPi), -1.0);
  EXPECT_EQ(detSin(kPi / 2.0), 1.0);
}

TEST(DetMathTrig, FiniteForHugeArguments) {
  for (double x : {1.0e15, 1.0e100, 1.7e308, -1.7e308}) {
    const double s = detSin(x);
    const double c = detCos(x);
    EXPECT_TRUE(s >= -1.0 && s <= 1.0) << x;
    EXPECT_TRUE(c >= -1.0 && c <= 1.0) << x;
  }
}

TEST(DetMathTrig, OddSineEvenCosineBitForBit) {
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> distribution(0.0, 1.0e4);
  for (int k = 0; k < 100000; ++k) {
    const double x = distribution(generator);
    ASSERT_EQ(bitsOf(detSin(-x)), bitsOf(-detSin(x))) << x;
    ASSERT_EQ(bitsOf(detCos(-x)), bitsOf(detCos(x))) << x;
  }
}

}  // namespace
}  // namespace ffraster
