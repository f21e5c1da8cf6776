// detPowf's fast path must return exactly the reference series' bits.
#include <raster/det_math.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

namespace ffraster {
namespace {

std::uint32_t bits(float f) {
  std::uint32_t b = 0;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

TEST(DetPowf, FastPathIsBitIdenticalToTheReference) {
  std::mt19937 random(12345);
  std::uniform_real_distribution<float> base(0.0f, 1.0f);
  std::uniform_real_distribution<float> exponent(-128.0f, 128.0f);
  const float fixed_exponents[] = {1.0f, 2.0f, 5.0f, 10.0f, 20.0f, 40.0f, 64.0f, 128.0f, 0.5f, -3.0f};
  int mismatches = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float x = i % 4 == 3 ? base(random) * 8.0f : base(random);
    const float y = i % 2 ? exponent(random) : fixed_exponents[i % 10];
    if (bits(detPowf(x, y)) != bits(detPowfReference(x, y))) ++mismatches;
  }
  // Every float just below 1 with the common specular exponents, and near-1 bases.
  for (std::uint32_t b = bits(0.9f); b < bits(1.0f); b += 7) {
    float x = 0.0f;
    std::memcpy(&x, &b, sizeof x);
    for (float y : {10.0f, 40.0f, 128.0f}) {
      if (bits(detPowf(x, y)) != bits(detPowfReference(x, y))) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(DetPowf, SpecialValues) {
  EXPECT_EQ(detPowf(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(detPowf(0.0f, 3.0f), 0.0f);
  EXPECT_EQ(detPowf(1.0f, 100.0f), 1.0f);
  EXPECT_EQ(detPowf(1e-30f, 128.0f), 0.0f);
  EXPECT_EQ(detPowf(0.5f, 2.0f), 0.25f);
  EXPECT_EQ(bits(detPowf(1e-40f, 0.5f)), bits(detPowfReference(1e-40f, 0.5f)));
}

}  // namespace
}  // namespace ffraster
