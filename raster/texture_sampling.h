// Texture sampling: x86 llvmpipe's sampler (Mesa 22.3 gallivm), one 2 x 2 quad at a time.
//
// Contract: sampleQuad() takes the (s, t) of the four fragments of an aligned 2 x 2 quad in
// llvmpipe's quad order (0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right; "top" is
// the smaller row of ffraster's y-down window, see docs/llvmpipe-numerics.md) and returns
// each fragment's filtered RGBA as the float values llvmpipe's texture instruction hands
// to the fragment shader. The result is the same on every CPU: only integer operations,
// IEEE float32 operations in a fixed order and std::fma where llvmpipe's JIT fuses.
//
// What llvmpipe does, and this reproduces:
// - One LOD per quad from the differences to fragment 0 (ddx = f1 - f0, ddy = f2 - f0),
//   scaled by the level-0 size: rho^2 = max(ddx_s^2 + ddx_t^2, ddy_s^2 + ddy_t^2), and
//   lod = 0.5 * fast_log2(rho^2), fast_log2(x) = exponent(x) - 1 + mantissa(x) (piecewise
//   linear, exact at powers of two). With no mipmap or nearest-mipmap filtering the level
//   is (exponent(rho^2) + 1) >> 1, i.e. log2(rho) rounded with ties up.
// - Minified when lod > 0 (rho^2 > 1): the switch-over point c is 0 for every filter pair.
// - Linear mipmap: level floor(lod), fraction lod - floor(lod), clamped at both ends.
// - Repeat and clamp-to-edge on both axes: the 8-bit fixed-point path. Coordinate
//   round_half_even(s * (size * 256)) - 128, texel (v >> 8), weight (v & 255); a lerp
//   is a + ((w * (b - a) + 128) >> 8) (pmulhrsw), x first, then y, then the mip levels
//   with weight trunc(fraction * 256). The bytes are then x * float(1/255).
// - Mirrored repeat on either axis: the float path, texels x * float(1/255), lerps
//   fma(w, b - a, a), the mip lerp with the float fraction.
// Coordinates that are NaN, infinite or beyond +-2^31 texels sample some texel of the
// texture (llvmpipe would read outside it); the result is then not llvmpipe's.
#ifndef FFRASTER_RASTER_TEXTURE_SAMPLING_H
#define FFRASTER_RASTER_TEXTURE_SAMPLING_H

#include <raster/texture_object.h>

#include <cstdint>

namespace ffraster {

enum class MinFilter {
  Nearest, Linear, NearestMipmapNearest, LinearMipmapNearest, NearestMipmapLinear,
  LinearMipmapLinear
};
enum class MagFilter { Nearest, Linear };
enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };

// GL's defaults (GL 2.1 table 6.19).
struct SamplerState {
  MinFilter min_filter = MinFilter::NearestMipmapLinear;
  MagFilter mag_filter = MagFilter::Linear;
  TextureWrap wrap_s = TextureWrap::Repeat;
  TextureWrap wrap_t = TextureWrap::Repeat;
};

// Four fragments' texture coordinates, in llvmpipe's quad order.
struct QuadTexCoords {
  float s[4];
  float t[4];
};

// Four fragments' filtered RGBA, in the same order.
struct QuadTexels {
  float rgba[4][4];
};

// The quad's level of detail as llvmpipe selects it (exposed for tests and tools).
struct QuadLod {
  bool minified = false;   // the min filter applies (else the mag filter, level 0)
  int level0 = 0;          // the (first) level sampled
  int level1 = 0;          // the second level of a linear mipmap filter
  float fraction = 0.0f;   // weight of level1, in [0, 1)
  int fraction8 = 0;       // trunc(fraction * 256), the 8-bit path's weight
};

QuadLod selectQuadLod(const TextureObject& texture, const SamplerState& sampler,
                      const QuadTexCoords& coords);

void sampleQuad(const TextureObject& texture, const SamplerState& sampler,
                const QuadTexCoords& coords, QuadTexels& out);

// float(1/255): llvmpipe's conversion of an 8-bit texel to float is byte * this.
inline float unorm8ToFloat(std::uint8_t v) {
  return static_cast<float>(v) * static_cast<float>(1.0 / 255.0);
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TEXTURE_SAMPLING_H
