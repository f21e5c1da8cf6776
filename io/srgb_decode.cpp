// The sRGB decode tables: see srgb_decode.h.
#include <io/srgb_decode.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ffraster {

namespace {

double srgbDecode(int v) {
  const double c = double(v) / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

}  // namespace

Imath::half roundToHalf(double value) {
  if (!(value > 0.0)) return Imath::half(0.0f);
  int exponent = 0;
  const double mantissa = std::frexp(value, &exponent);  // value = mantissa * 2^exponent, mantissa in [0.5, 1)
  // Halves are normal from 2^-14; below, the step is 2^-24 (subnormals).
  const int shift = exponent - 1 >= -14 ? 11 : exponent + 24;
  // Exact scalings by powers of two; nearbyint rounds half to even in the default mode.
  const double steps = std::nearbyint(std::ldexp(mantissa, shift));
  std::uint16_t bits = 0;
  if (exponent - 1 >= -14) {
    // steps in [1024, 2048]: 2048 carries into the next exponent, as the bit layout adds it.
    bits = std::uint16_t(((exponent - 1 + 15) << 10) + (int(steps) - 1024));
  } else {
    bits = std::uint16_t(steps);  // a subnormal, or 1024: the smallest normal
  }
  Imath::half half;
  half.setBits(bits);
  return half;
}

const std::array<float, 256>& srgbDecodeFloat() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[std::size_t(v)] = float(srgbDecode(v));
    return t;
  }();
  return table;
}

const std::array<Imath::half, 256>& srgbDecodeHalf() {
  static const std::array<Imath::half, 256> table = [] {
    std::array<Imath::half, 256> t{};
    for (int v = 0; v < 256; ++v) t[std::size_t(v)] = roundToHalf(srgbDecode(v));
    return t;
  }();
  return table;
}

std::uint8_t srgbEncodeByte(float linear) {
  // Midpoints between neighbouring entries, in double: exact for two floats.
  static const std::array<double, 255> midpoints = [] {
    std::array<double, 255> m{};
    for (std::size_t v = 0; v < 255; ++v) m[v] = (double(srgbDecodeFloat()[v]) + double(srgbDecodeFloat()[v + 1])) / 2.0;
    return m;
  }();
  if (!(linear > 0.0f)) return 0;
  return std::uint8_t(std::upper_bound(midpoints.begin(), midpoints.end(), double(linear)) - midpoints.begin());
}

}  // namespace ffraster
