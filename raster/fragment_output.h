// Fragment output: conversions into the framebuffer's fixed-point formats (GL 2.1
// section 2.14.9 "Final Color Processing" / 4.1.x per-fragment operations).
//
// Contract: colours are clamped to [0, 1] and converted to 8 bits as round-half-even of
// c * 255 in float, as llvmpipe's RGBA8 store does; depth is clamped to [0, 1] and
// converted to 24 bits as round-half-even of z * (2^24 - 1) in float. Both use only IEEE
// operations with the default rounding mode, so they give the same bits everywhere.
#ifndef FFRASTER_RASTER_FRAGMENT_OUTPUT_H
#define FFRASTER_RASTER_FRAGMENT_OUTPUT_H

#include <raster/framebuffer.h>

#include <cmath>
#include <cstdint>

namespace ffraster {

// NaN maps to 0, like a saturating pack of a NaN.
inline float clampUnit(float c) { return c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f; }

inline std::uint8_t colorToUnorm8(float c) {
  return static_cast<std::uint8_t>(std::nearbyint(clampUnit(c) * 255.0f));
}

inline std::uint32_t depthToUnorm24(float z) {
  return static_cast<std::uint32_t>(std::nearbyint(clampUnit(z) * 16777215.0f));
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_FRAGMENT_OUTPUT_H
