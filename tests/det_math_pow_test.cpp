// Tests for detPowf: accuracy against the double-precision std::pow rounded to float,
// and the special values GL's lighting relies on (0^0 = 1, 0^y = 0, 1^y = 1).
//
// Contract: over random x in [0, 1] and y in [0, 128] (the ranges of a spot cosine or
// N.H and of an exponent) detPowf is within one float ulp of float(std::pow(double,
// double)) everywhere and equal to it in more than 99.9% of cases. The random stream is
// a fixed-seed mt19937 turned into floats by bit arithmetic, so the cases are the same
// on every platform.
#include <raster/det_math.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace ffraster {
namespace {

std::uint32_t floatBits(float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

// Distance in units in the last place between two non-negative finite floats.
std::uint32_t ulpDistance(float a, float b) {
  const std::uint32_t bits_a = floatBits(a);
  const std::uint32_t bits_b = floatBits(b);
  return bits_a > bits_b ? bits_a - bits_b : bits_b - bits_a;
}

float referencePow(float x, float y) {
  return static_cast<float>(std::pow(static_cast<double>(x), static_cast<double>(y)));
}

// Uniform float in [0, 1) with 24 random bits, platform independent.
float unitFloat(std::mt19937& random) {
  return static_cast<float>(random() >> 8) * (1.0f / 16777216.0f);
}

struct AccuracyStats {
  int cases = 0;
  int equal = 0;
  std::uint32_t max_ulps = 0;
};

void accumulate(AccuracyStats& stats, float x, float y) {
  const float expected = referencePow(x, y);
  const float actual = detPowf(x, y);
  ++stats.cases;
  if (floatBits(actual) == floatBits(expected)) {
    ++stats.equal;
  } else {
    const std::uint32_t ulps = ulpDistance(actual, expected);
    if (ulps > stats.max_ulps) stats.max_ulps = ulps;
    EXPECT_LE(ulps, 1u) << "x=" << x << " y=" << y << " got " << actual << " want "
                        << expected;
  }
}

void expectAccurate(const AccuracyStats& stats) {
  EXPECT_LE(stats.max_ulps, 1u);
  EXPECT_GT(static_cast<double>(stats.equal), 0.999 * static_cast<double>(stats.cases))
      << stats.equal << " of " << stats.cases << " equal";
}

TEST(DetPowf, UniformBaseAndExponentMatchCorrectlyRoundedPow) {
  std::mt19937 random(20221130u);
  AccuracyStats stats;
  for (int i = 0; i < 200000; ++i) {
    const float x = unitFloat(random);
    const float y = 128.0f * unitFloat(random);
    accumulate(stats, x, y);
  }
  expectAccurate(stats);
}

TEST(DetPowf, SmallExponentsNearOneMatch) {
  // Spot cosines and N.H values close to 1 with the small exponents scenes use.
  std::mt19937 random(7u);
  AccuracyStats stats;
  for (int i = 0; i < 100000; ++i) {
    const float x = 1.0f - 0.25f * unitFloat(random);
    const float y = 8.0f * unitFloat(random);
    accumulate(stats, x, y);
  }
  expectAccurate(stats);
}

TEST(DetPowf, TinyAndDenormalBasesMatch) {
  // x = 2^-e * m over the whole float range down into denormals; results that
  // underflow to denormals or zero must round the same way.
  std::mt19937 random(99u);
  AccuracyStats stats;
  for (int i = 0; i < 50000; ++i) {
    const float mantissa = 1.0f + unitFloat(random);
    const int exponent = -static_cast<int>(random() % 149u);
    const float x = std::ldexp(mantissa, exponent);  // test-side only
    const float y = 2.0f * unitFloat(random);
    accumulate(stats, x, y);
  }
  expectAccurate(stats);
}

TEST(DetPowf, IntegerExponentsAreExactWhenRepresentable) {
  EXPECT_EQ(detPowf(0.5f, 2.0f), 0.25f);
  EXPECT_EQ(detPowf(0.5f, 10.0f), 1.0f / 1024.0f);
  EXPECT_EQ(detPowf(0.75f, 2.0f), 0.5625f);
  EXPECT_EQ(detPowf(2.0f, 3.0f), 8.0f);
  EXPECT_EQ(detPowf(0.25f, 0.5f), 0.5f);
  EXPECT_EQ(detPowf(0.5f, 149.0f), std::numeric_limits<float>::denorm_min());
}

TEST(DetPowf, GlSpecialValues) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(detPowf(0.0f, 0.0f), 1.0f);  // GL: 0^0 = 1
  EXPECT_EQ(detPowf(0.3f, 0.0f), 1.0f);
  EXPECT_EQ(detPowf(0.0f, 5.0f), 0.0f);
  EXPECT_EQ(detPowf(0.0f, 128.0f), 0.0f);
  EXPECT_EQ(detPowf(-0.0f, 3.0f), 0.0f);
  EXPECT_EQ(detPowf(1.0f, 128.0f), 1.0f);
  EXPECT_EQ(detPowf(1.0f, 0.0f), 1.0f);
  EXPECT_EQ(detPowf(0.0f, -1.0f), kInf);
  EXPECT_EQ(detPowf(kInf, 2.0f), kInf);
  EXPECT_EQ(detPowf(0.5f, kInf), 0.0f);
  EXPECT_EQ(detPowf(1e-30f, 128.0f), 0.0f);  // underflow
  EXPECT_TRUE(std::isnan(detPowf(std::numeric_limits<float>::quiet_NaN(), 2.0f)));
  EXPECT_TRUE(std::isnan(detPowf(0.5f, std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(detPowf(-0.5f, 2.0f)));
}

// The table-driven fast path must return exactly the reference series' bits.
TEST(DetPowfFastPath, IsBitIdenticalToTheReferenceSeries) {
  std::mt19937 random(12345);
  const float fixed_exponents[] = {1.0f, 2.0f, 5.0f, 10.0f, 20.0f, 40.0f, 64.0f, 128.0f, 0.5f, -3.0f};
  int mismatches = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float x = i % 4 == 3 ? unitFloat(random) * 8.0f : unitFloat(random);
    const float y = i % 2 ? unitFloat(random) * 256.0f - 128.0f : fixed_exponents[i % 10];
    if (floatBits(detPowf(x, y)) != floatBits(detPowfReference(x, y))) ++mismatches;
  }
  // Every float just below 1 with the common specular exponents, and near-1 bases.
  for (std::uint32_t b = floatBits(0.9f); b < floatBits(1.0f); b += 7) {
    float x = 0.0f;
    std::memcpy(&x, &b, sizeof x);
    for (float y : {10.0f, 40.0f, 128.0f}) {
      if (floatBits(detPowf(x, y)) != floatBits(detPowfReference(x, y))) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(DetPowfFastPath, SpecialValues) {
  EXPECT_EQ(detPowf(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(detPowf(0.0f, 3.0f), 0.0f);
  EXPECT_EQ(detPowf(1.0f, 100.0f), 1.0f);
  EXPECT_EQ(detPowf(1e-30f, 128.0f), 0.0f);
  EXPECT_EQ(detPowf(0.5f, 2.0f), 0.25f);
  EXPECT_EQ(floatBits(detPowf(1e-40f, 0.5f)), floatBits(detPowfReference(1e-40f, 0.5f)));
}

}  // namespace
}  // namespace ffraster
