// Decimal numbers in text mesh files (io/decimal_number.h): parseFloat gives strtof's float,
// bit for bit, on a million random decimals of every length and exponent the files write,
// including subnormals, values beyond the largest float and below half the smallest.
#include <io/decimal_number.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

namespace ffraster {
namespace {

std::uint32_t bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// A decimal as files write it: sign, digits with a point somewhere (or none), an exponent
// (or none), e.g. "-0.000123456789", "+4.2e-41", "340282350000000000000000000000000000000".
std::string randomDecimal(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> digit(0, 9), digits(1, 20), coin(0, 3);
  std::string text;
  const int sign = coin(rng);
  if (sign == 0) text += '-';
  if (sign == 1) text += '+';
  const int count = digits(rng);
  const int point = std::uniform_int_distribution<int>(-1, count)(rng);  // -1: no point
  for (int i = 0; i < count; ++i) {
    if (i == point) text += '.';
    text += char('0' + digit(rng));
  }
  if (point == count) text += ".0";
  if (coin(rng) != 0) {  // an exponent, mostly around the float range's ends
    const int kind = coin(rng);
    const int exponent = kind == 0   ? std::uniform_int_distribution<int>(-60, -30)(rng)   // subnormal, zero
                         : kind == 1 ? std::uniform_int_distribution<int>(30, 45)(rng)     // near the largest
                                     : std::uniform_int_distribution<int>(-12, 12)(rng);  // ordinary
    text += coin(rng) == 0 ? 'E' : 'e';
    if (exponent >= 0 && coin(rng) == 0) text += '+';
    text += std::to_string(exponent);
  }
  return text;
}

TEST(DecimalNumber, AMillionRandomDecimalsAreStrtofsFloats) {
  std::mt19937_64 rng(20261222);
  int subnormal = 0, infinite = 0, zero = 0;
  for (int n = 0; n < 1000000; ++n) {
    const std::string text = randomDecimal(rng);
    float parsed = 0.5f;
    const char* end = parseFloat(text.data(), text.data() + text.size(), parsed);
    ASSERT_EQ(end, text.data() + text.size()) << text;
    const float expected = std::strtof(text.c_str(), nullptr);
    ASSERT_EQ(bits(parsed), bits(expected)) << text << ": " << parsed << " vs strtof " << expected;
    subnormal += std::fpclassify(expected) == FP_SUBNORMAL;
    infinite += std::isinf(expected);
    zero += expected == 0.0f;
  }
  // The ranges the generator aims at are reached.
  EXPECT_GT(subnormal, 10000);
  EXPECT_GT(infinite, 10000);
  EXPECT_GT(zero, 10000);
}

TEST(DecimalNumber, EdgesOfTheFloatRange) {
  for (const char* text : {"3.4028235e38", "3.40282356e38", "3.40282357e38", "1e39", "-1e39", "1.17549435e-38",
                           "1.4e-45", "7.0064924e-46", "7.006492e-46", "1e-50", "-1e-50", "0.1", "-2.75e-3",
                           "1e-99999999999999999999", "1e99999999999999999999", "0.0000000000000000000000000000000000000000000000000001",
                           "100000000000000000000000000000000000000000000000000", "-0", "+0.5"}) {
    float parsed = 0.5f;
    const char* end = parseFloat(text, text + std::strlen(text), parsed);
    ASSERT_EQ(end, text + std::strlen(text)) << text;
    EXPECT_EQ(bits(parsed), bits(std::strtof(text, nullptr))) << text;
  }
}

TEST(DecimalNumber, WhatIsNotANumberIsRefused) {
  for (const char* text : {"", "-", "+", "e5", ".", "+-1", "x"}) {
    float value = 0;
    EXPECT_EQ(parseFloat(text, text + std::strlen(text), value), nullptr) << text;
  }
  std::int64_t i = 0;
  const char* big = "99999999999999999999";
  EXPECT_EQ(parseInteger(big, big + 20, i), nullptr);
  const char* negative = "-12 ";
  EXPECT_EQ(parseInteger(negative, negative + 4, i), negative + 3);
  EXPECT_EQ(i, -12);
}

}  // namespace
}  // namespace ffraster
