// Tests for detPowf: accuracy against the double-precision std::pow rounded to float,
// and the special values GL's lighting relies on (0^0 = 1, 0^y = 0, 1^y = 1).
//
// Contract: over random x in [0, 1] and y in [0, 128] (the ranges of a spot cosine or
// N.H and of an exponent) detPowf is within one float ulp of float(std::pow(double,
// double)) everywhere and equal to it in more than 99.9% of cases. The random stream is
// a fixed-seed mt19937 turned into floats by bit arithmetic, so the cases are the same
// on every platform. detPowfBatch (the Highway lanes of det_math_pow_lanes.h, tested on every
// target compiled in, skipped where this CPU lacks it) must give detPowf's bits for every
// input, including the lanes it hands to the series.
#include <raster/det_math.h>
#include <raster/simd_targets_test_util.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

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

// Results near and below the smallest normal float (spacing 2^-149), rounding to 0, and
// near the overflow: the fast path decides these too and must agree with the series.
TEST(DetPowfFastPath, SmallAndHugeResultsAreBitIdenticalToTheReferenceSeries) {
  int mismatches = 0;
  const auto check = [&](float x, float y) {
    if (floatBits(detPowf(x, y)) != floatBits(detPowfReference(x, y)) && ++mismatches <= 5) {
      ADD_FAILURE() << "x=" << x << " y=" << y;
    }
  };
  // Every third float whose power by 40 or 128 lies in [2^-160, 2^-120].
  for (float y : {40.0f, 128.0f}) {
    const float low = static_cast<float>(std::exp2(-160.0 / y));  // test-side only
    const float high = static_cast<float>(std::exp2(-120.0 / y));
    for (std::uint32_t b = floatBits(low); b < floatBits(high); b += 3) {
      float x = 0.0f;
      std::memcpy(&x, &b, sizeof x);
      check(x, y);
    }
  }
  // Exact midpoints between multiples of 2^-149: (m 2^-75)^2 and (m 2^-50)^3 for odd m.
  for (int m = 1; m < 5900; m += 2) check(std::ldexp(static_cast<float>(m), -75), 2.0f);
  for (int m = 1; m < 290; m += 2) check(std::ldexp(static_cast<float>(m), -50), 3.0f);
  // x = 2^(t / y) for random y and t around -151, -125.5, 127.5 and 129.
  std::mt19937 random(2718u);
  for (int i = 0; i < 300000; ++i) {
    const double centres[] = {-151.0, -125.5, 127.5, 129.0};
    const double t = centres[i % 4] + 4.0 * unitFloat(random) - 2.0;
    const float y = i % 8 < 4 ? 0.5f + 150.0f * unitFloat(random) : -(0.5f + 150.0f * unitFloat(random));
    check(static_cast<float>(std::exp2(t / y)), y);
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

// --- detPowfBatch against detPowf, bit for bit. ---

float floatFromBits(std::uint32_t bits) {
  float value = 0.0f;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Runs detPowfBatch over the pairs in batches of varying length (so the eight-lane body,
// the scalar remainder and every lane position are used) and counts bit mismatches.
int batchMismatches(const std::vector<float>& x, const std::vector<float>& y) {
  std::vector<float> out(x.size());
  std::size_t done = 0;
  for (std::size_t length = 1; done < x.size(); length = length % 37 + 1) {
    const std::size_t n = std::min(length * 8 + length % 8, x.size() - done);
    detPowfBatch(&x[done], &y[done], n, &out[done]);
    done += n;
  }
  int mismatches = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const float expected = detPowf(x[k], y[k]);
    if (floatBits(out[k]) != floatBits(expected)) {
      if (++mismatches <= 5) {
        ADD_FAILURE() << "detPowfBatch(" << x[k] << " [0x" << std::hex << floatBits(x[k]) << "], " << y[k]
                      << " [0x" << floatBits(y[k]) << "]) = 0x" << floatBits(out[k]) << ", detPowf 0x"
                      << floatBits(expected) << std::dec;
      }
    }
  }
  return mismatches;
}

// Once per Highway target compiled in (raster/simd_targets_test_util.h).
class DetPowfBatchKernel : public PerSimdTarget {};

TEST_P(DetPowfBatchKernel, MatchesDetPowfOnRandomLightingInputs) {
  // Bases in [0, 1] (N.H, spot cosines) and in [0, 8]; exponents in [0, 128], in
  // [-128, 128] and the common shininess values.
  std::mt19937 random(4242u);
  const float fixed_exponents[] = {1.0f, 2.0f, 5.0f, 10.0f, 20.0f, 40.0f, 64.0f, 128.0f, 0.5f, -3.0f};
  std::vector<float> x, y;
  for (int i = 0; i < 3000000; ++i) {
    x.push_back(i % 4 == 3 ? unitFloat(random) * 8.0f : unitFloat(random));
    y.push_back(i % 3 == 0 ? fixed_exponents[i % 10]
                           : (i % 3 == 1 ? 128.0f * unitFloat(random) : 256.0f * unitFloat(random) - 128.0f));
  }
  EXPECT_EQ(batchMismatches(x, y), 0);
}

TEST_P(DetPowfBatchKernel, MatchesDetPowfOnExactMidpoints) {
  // (1 + k 2^-12)^2 = 1 + k 2^-11 + k^2 2^-24 lies exactly halfway between two floats for
  // odd k: the fast path cannot decide these and hands them to the series.
  std::vector<float> x, y;
  for (int k = 1; k < 4096; ++k) {
    for (float scale : {1.0f, 0.5f, 0.25f, 2.0f}) {
      x.push_back((1.0f + static_cast<float>(k) / 4096.0f) * scale);
      y.push_back(2.0f);
    }
  }
  // Exact midpoints of results spaced 2^-149 (subnormal or just above the smallest normal).
  for (int m = 1; m < 5900; m += 2) {
    x.push_back(std::ldexp(static_cast<float>(m), -75));  // test-side only
    y.push_back(2.0f);
  }
  for (int m = 1; m < 290; m += 2) {
    x.push_back(std::ldexp(static_cast<float>(m), -50));
    y.push_back(3.0f);
  }
  // Every float just below 1 with the common specular exponents.
  for (std::uint32_t b = floatBits(0.99f); b < floatBits(1.0f); b += 3) {
    for (float e : {10.0f, 40.0f, 128.0f}) {
      x.push_back(floatFromBits(b));
      y.push_back(e);
    }
  }
  EXPECT_EQ(batchMismatches(x, y), 0);
}

TEST_P(DetPowfBatchKernel, MatchesDetPowfNearTheEndsOfTheFloatRange) {
  // x = 2^(t / y) for t around the fast path's range (-125.5, 127.5), the series' 0 / inf
  // thresholds (-152, 129) and the eight-lane shortcuts (-153, 130).
  std::mt19937 random(77u);
  std::vector<float> x, y;
  for (int i = 0; i < 400000; ++i) {
    const double t = i % 2 ? -160.0 + 40.0 * unitFloat(random) : 120.0 + 15.0 * unitFloat(random);
    const float e = i % 3 == 0 ? 40.0f : (i % 3 == 1 ? 128.0f : 0.25f + 200.0f * unitFloat(random));
    x.push_back(static_cast<float>(std::exp2(t / e)));  // test-side only
    y.push_back(e);
    x.push_back(static_cast<float>(std::exp2(t / -e)));
    y.push_back(-e);
  }
  EXPECT_EQ(batchMismatches(x, y), 0);
}

TEST_P(DetPowfBatchKernel, MatchesDetPowfOnSpecialAndAdversarialValues) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float kNaN = std::numeric_limits<float>::quiet_NaN();
  const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, kInf, -kInf, kNaN, -kNaN,
                          std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                          0.5f * std::numeric_limits<float>::min(), 1e-30f, 1e-10f, 0.5f, 0.75f, 2.0f, 128.0f,
                          129.0f, -128.0f, -129.0f, 1e9f, -1e9f, 1e30f, -1e30f,
                          std::numeric_limits<float>::max(), floatFromBits(floatBits(1.0f) - 1),
                          floatFromBits(floatBits(1.0f) + 1), floatFromBits(0x7f800001u) /* signalling NaN */};
  std::vector<float> x, y;
  for (float a : values) {
    for (float b : values) {
      x.push_back(a);
      y.push_back(b);
    }
  }
  // Denormal bases with random exponents, and random bit patterns of both arguments.
  std::mt19937 random(31337u);
  for (int i = 0; i < 200000; ++i) {
    x.push_back(floatFromBits(random() & 0x007fffffu));
    y.push_back(4.0f * unitFloat(random) - 1.0f);
    x.push_back(floatFromBits(static_cast<std::uint32_t>(random())));
    y.push_back(floatFromBits(static_cast<std::uint32_t>(random())));
  }
  EXPECT_EQ(batchMismatches(x, y), 0);
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(DetPowfBatchKernel);

}  // namespace
}  // namespace ffraster
