// The sRGB decode of 8-bit display values: what turns the beauty image's bytes into the
// scene-linear Rec.709 values an OpenEXR file holds, and back.
//
// Contract: srgbDecodeFloat()[v] and srgbDecodeHalf()[v] are the exact IEC 61966-2-1
// decode of c = v / 255 (c / 12.92 for c <= 0.04045, ((c + 0.055) / 1.055)^2.4 otherwise),
// computed in double and rounded once to float, and once (from the double, not through the
// float) to half, ties to even. 0 decodes to 0 and 255 to 1. The double is within a few
// 1e-16 of the exact value and no exact value lies closer than 2.5e-10 (relative) to a float
// or half rounding boundary (tools/srgb_decode_table.py), so the tables are the same on every
// CPU and libm; io/srgb_decode_test.cpp pins all 512 entries.
#ifndef FFRASTER_IO_SRGB_DECODE_H
#define FFRASTER_IO_SRGB_DECODE_H

#include <Imath/half.h>

#include <array>
#include <cstdint>

namespace ffraster {

const std::array<float, 256>& srgbDecodeFloat();
const std::array<Imath::half, 256>& srgbDecodeHalf();

// The inverse on the tables' values: the byte whose decode is nearest to `linear` (so
// srgbEncodeByte(srgbDecodeFloat()[v]) == v, and the same for the half table); 0 below,
// 255 above, 0 for NaN.
std::uint8_t srgbEncodeByte(float linear);

// The nearest half to a positive finite double below 65520 (round to nearest, ties to even).
Imath::half roundToHalf(double value);

}  // namespace ffraster

#endif  // FFRASTER_IO_SRGB_DECODE_H
