// x86 llvmpipe's texture sampler for one quad (see texture_sampling.h for the contract;
// docs/llvmpipe-numerics.md "Texture sampling" for where each step comes from).
#include <raster/texture_sampling.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ffraster {

namespace {

enum class ImageFilter { Nearest, Linear };
enum class MipFilter { None, Nearest, Linear };

ImageFilter minImageFilter(MinFilter f) {
  switch (f) {
    case MinFilter::Linear:
    case MinFilter::LinearMipmapNearest:
    case MinFilter::LinearMipmapLinear: return ImageFilter::Linear;
    default: return ImageFilter::Nearest;
  }
}

MipFilter mipFilter(MinFilter f) {
  switch (f) {
    case MinFilter::NearestMipmapNearest:
    case MinFilter::LinearMipmapNearest: return MipFilter::Nearest;
    case MinFilter::NearestMipmapLinear:
    case MinFilter::LinearMipmapLinear: return MipFilter::Linear;
    default: return MipFilter::None;
  }
}

ImageFilter magImageFilter(MagFilter f) {
  return f == MagFilter::Linear ? ImageFilter::Linear : ImageFilter::Nearest;
}

// float -> int32 as x86's cvtps2dq / cvttps2dq do: out of range or NaN gives INT32_MIN.
constexpr float kTwo31 = 2147483648.0f;
int toInt32(float integral) {
  return (integral >= -kTwo31 && integral < kTwo31) ? static_cast<int>(integral) : INT32_MIN;
}
int roundHalfEven(float x) { return toInt32(std::nearbyint(x)); }
// The 8-bit path's round(x) - 128 in wrapping 32-bit arithmetic, as the JIT's vector add.
int roundedMinusHalfTexel(float x) {
  return static_cast<int>(static_cast<std::uint32_t>(roundHalfEven(x)) - 128u);
}
int floorToInt(float x) { return toInt32(std::floor(x)); }
int truncToInt(float x) { return toInt32(std::trunc(x)); }
float fract(float x) { return x - std::floor(x); }
// lp_build_fract_safe: fract kept below 1.
float fractSafe(float x) { return std::min(fract(x), 0x1.fffffep-1f); }
// Arithmetic shift right by 8, written so that it is defined for negative values.
int shiftRight8(int v) { return v >= 0 ? v >> 8 : ~((~v) >> 8); }

bool isPowerOfTwo(int n) { return (n & (n - 1)) == 0; }

std::uint32_t floatBits(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}
// lp_build_extract_exponent(x, 0): the unbiased exponent field.
int exponentOf(float x) { return int((floatBits(x) >> 23) & 0xffu) - 127; }
// lp_build_extract_mantissa: x with its exponent replaced by 0, in [1, 2).
float mantissaOf(float x) {
  const std::uint32_t bits = (floatBits(x) & 0x007fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  return m;
}

// lp_build_rho with no_rho_approx (the default): rho squared, per quad.
float quadRhoSquared(const QuadTexCoords& c, float width, float height) {
  const float dsdx = (c.s[1] - c.s[0]) * width;
  const float dsdy = (c.s[2] - c.s[0]) * width;
  const float dtdx = (c.t[1] - c.t[0]) * height;
  const float dtdy = (c.t[2] - c.t[0]) * height;
  const float rho_x = dsdx * dsdx + dtdx * dtdx;
  const float rho_y = dsdy * dsdy + dtdy * dtdy;
  return rho_y > rho_x ? rho_y : rho_x;
}

// The 2 x 2 texels a linear filter reads: [row y0 / y1][column x0 / x1].
struct Footprint {
  const std::uint8_t* texel[2][2];
};

// Every texel index ends here, in range. Only coordinates that are NaN, infinite or beyond
// +-2^31 texels can give an index outside the level (llvmpipe then reads outside the
// texture); they get an edge texel instead.
int inLevel(int i, int n) { return std::clamp(i, 0, n - 1); }

const std::uint8_t* texelAt(const TextureObject& tex, int level, int x, int y) {
  const TextureLevel& l = tex.level(level);
  return tex.texel(level, inLevel(x, l.width), inLevel(y, l.height));
}

Footprint footprint(const TextureObject& tex, int level, int x0, int x1, int y0, int y1) {
  return {{{texelAt(tex, level, x0, y0), texelAt(tex, level, x1, y0)},
           {texelAt(tex, level, x0, y1), texelAt(tex, level, x1, y1)}}};
}

// ---- The 8-bit fixed-point path (lp_bld_sample_aos.c), repeat and clamp_to_edge ----

struct FixedAxis {
  int i0, i1;
  int weight;  // 0..255
};

FixedAxis fixedLinearAxis(float s, int n, bool pot, TextureWrap wrap) {
  FixedAxis a{};
  if (wrap == TextureWrap::Repeat && !pot) {
    const int v = roundedMinusHalfTexel((fract(s) * float(n)) * 256.0f);
    a.weight = v & 255;
    a.i0 = shiftRight8(v);
    if (a.i0 < 0) a.i0 = n - 1;
    a.i0 = std::min(a.i0, n - 1);
    a.i1 = a.i0 != n - 1 ? a.i0 + 1 : 0;
    return a;
  }
  const int v = roundedMinusHalfTexel(s * float(n * 256));
  a.weight = v & 255;
  a.i0 = shiftRight8(v);
  if (wrap == TextureWrap::Repeat) {
    a.i1 = (a.i0 + 1) & (n - 1);
    a.i0 &= n - 1;
  } else {
    a.i1 = std::clamp(a.i0 + 1, 0, n - 1);
    a.i0 = std::clamp(a.i0, 0, n - 1);
  }
  return a;
}

int fixedNearestAxis(float s, int n, bool pot, TextureWrap wrap) {
  if (wrap == TextureWrap::Repeat) {
    if (pot) return floorToInt(s * float(n)) & (n - 1);
    return truncToInt(fractSafe(s) * float(n));
  }
  return std::clamp(floorToInt(s * float(n)), 0, n - 1);
}

// pmulhrsw(w, (b - a) << 7) added to a: a + ((w * (b - a) + 128) >> 8).
std::uint8_t lerp8(int w, std::uint8_t a, std::uint8_t b) {
  const int delta = int(b) - int(a);
  return std::uint8_t(int(a) + shiftRight8(w * delta + 128));
}

void fixedSample(const TextureObject& tex, int level, ImageFilter filter, const SamplerState& st,
                 float s, float t, std::uint8_t out[4]) {
  const TextureLevel& l = tex.level(level);
  const bool pot_s = isPowerOfTwo(tex.level(0).width);
  const bool pot_t = isPowerOfTwo(tex.level(0).height);
  if (filter == ImageFilter::Nearest) {
    const int x = fixedNearestAxis(s, l.width, pot_s, st.wrap_s);
    const int y = fixedNearestAxis(t, l.height, pot_t, st.wrap_t);
    std::memcpy(out, texelAt(tex, level, x, y), 4);
    return;
  }
  const FixedAxis ax = fixedLinearAxis(s, l.width, pot_s, st.wrap_s);
  const FixedAxis ay = fixedLinearAxis(t, l.height, pot_t, st.wrap_t);
  const Footprint fp = footprint(tex, level, ax.i0, ax.i1, ay.i0, ay.i1);
  for (int c = 0; c < 4; ++c) {
    const std::uint8_t row0 = lerp8(ax.weight, fp.texel[0][0][c], fp.texel[0][1][c]);
    const std::uint8_t row1 = lerp8(ax.weight, fp.texel[1][0][c], fp.texel[1][1][c]);
    out[c] = lerp8(ay.weight, row0, row1);
  }
}

// ---- The float path (lp_bld_sample_soa.c), taken when an axis mirrors ----

struct FloatAxis {
  int i0, i1;
  float weight;
};

// lp_build_coord_mirror(posOnly): |2 * (x/2 - round_half_even(x/2))|, in [0, 1].
float mirrorCoord(float s) {
  const float half = s * 0.5f;
  const float f = half - std::nearbyint(half);
  return std::fabs(f + f);
}

FloatAxis splitFloor(float u) {
  const float fl = std::floor(u);
  return {floorToInt(u), 0, u - fl};
}

FloatAxis floatLinearAxis(float s, int n, bool pot, TextureWrap wrap) {
  const float size = float(n);
  FloatAxis a{};
  switch (wrap) {
    case TextureWrap::Repeat:
      a = splitFloor((pot ? s : fract(s)) * size - 0.5f);
      if (pot) {
        a.i1 = (a.i0 + 1) & (n - 1);
        a.i0 &= n - 1;
      } else {
        if (a.i0 < 0) a.i0 = n - 1;
        a.i1 = a.i0 + 1 == n ? 0 : a.i0 + 1;
      }
      break;
    case TextureWrap::ClampToEdge:
      a = splitFloor(std::clamp(s * size, 0.0f, size) - 0.5f);
      a.i1 = std::min(a.i0 + 1, n - 1);
      a.i0 = std::max(a.i0, 0);
      break;
    case TextureWrap::MirroredRepeat:
      a = splitFloor(mirrorCoord(s) * size - 0.5f);
      a.i1 = std::min(a.i0 + 1, n - 1);
      a.i0 = std::max(a.i0, 0);
      break;
  }
  return a;
}

int floatNearestAxis(float s, int n, bool pot, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat:
      if (pot) return floorToInt(s * float(n)) & (n - 1);
      return truncToInt(fractSafe(s) * float(n));
    case TextureWrap::ClampToEdge:
      return std::clamp(floorToInt(s * float(n)), 0, n - 1);
    case TextureWrap::MirroredRepeat:
      return std::min(truncToInt(mirrorCoord(s) * float(n)), n - 1);
  }
  return 0;
}

// lp_build_lerp on floats is lp_build_mad, which LLVM fuses on x86 with FMA.
float lerpFloat(float w, float a, float b) { return std::fma(w, b - a, a); }

void floatSample(const TextureObject& tex, int level, ImageFilter filter, const SamplerState& st,
                 float s, float t, float out[4]) {
  const TextureLevel& l = tex.level(level);
  const bool pot_s = isPowerOfTwo(tex.level(0).width);
  const bool pot_t = isPowerOfTwo(tex.level(0).height);
  if (filter == ImageFilter::Nearest) {
    const std::uint8_t* v = texelAt(tex, level, floatNearestAxis(s, l.width, pot_s, st.wrap_s),
                                      floatNearestAxis(t, l.height, pot_t, st.wrap_t));
    for (int c = 0; c < 4; ++c) out[c] = unorm8ToFloat(v[c]);
    return;
  }
  const FloatAxis ax = floatLinearAxis(s, l.width, pot_s, st.wrap_s);
  const FloatAxis ay = floatLinearAxis(t, l.height, pot_t, st.wrap_t);
  const Footprint fp = footprint(tex, level, ax.i0, ax.i1, ay.i0, ay.i1);
  for (int c = 0; c < 4; ++c) {
    const float row0 = lerpFloat(ax.weight, unorm8ToFloat(fp.texel[0][0][c]), unorm8ToFloat(fp.texel[0][1][c]));
    const float row1 = lerpFloat(ax.weight, unorm8ToFloat(fp.texel[1][0][c]), unorm8ToFloat(fp.texel[1][1][c]));
    out[c] = lerpFloat(ay.weight, row0, row1);
  }
}

bool usesFixedPointPath(const SamplerState& st) {
  return st.wrap_s != TextureWrap::MirroredRepeat && st.wrap_t != TextureWrap::MirroredRepeat;
}

}  // namespace

QuadLod selectQuadLod(const TextureObject& texture, const SamplerState& sampler,
                      const QuadTexCoords& coords) {
  QuadLod q;
  const MipFilter mip = mipFilter(sampler.min_filter);
  const bool filters_differ = minImageFilter(sampler.min_filter) != magImageFilter(sampler.mag_filter);
  if (mip == MipFilter::None && !filters_differ) return q;  // llvmpipe computes no LOD

  const int last_level = texture.levelCount() - 1;
  const float rho2 = quadRhoSquared(coords, float(texture.level(0).width),
                                    float(texture.level(0).height));
  if (mip != MipFilter::Linear) {
    // lp_build_lod_selector's shortcut without LOD bias or clamps: iround(log2(sqrt(rho^2)))
    // from the exponent alone, and "minified" as rho^2 > 1.
    q.minified = rho2 > 1.0f;
    if (mip == MipFilter::Nearest) {
      const int level = (exponentOf(rho2) + 1) >> 1;  // arithmetic shift, as LLVM's ashr
      q.level0 = q.level1 = std::clamp(level, 0, last_level);
    }
    return q;
  }
  const float fast_log2 = float(exponentOf(rho2) - 1) + mantissaOf(rho2);
  const float lod = fast_log2 * 0.5f;
  q.minified = lod > 0.0f;
  const float lod_floor = std::floor(lod);
  const int level = floorToInt(lod);
  float fraction = lod - lod_floor;
  if (level < 0) {
    q.level0 = q.level1 = 0;
    fraction = 0.0f;
  } else if (level >= last_level) {
    q.level0 = q.level1 = last_level;
    fraction = 0.0f;
  } else {
    q.level0 = level;
    q.level1 = level + 1;
  }
  q.fraction = fraction;
  q.fraction8 = truncToInt(fraction * 256.0f);
  return q;
}

void sampleQuad(const TextureObject& texture, const SamplerState& sampler,
                const QuadTexCoords& coords, QuadTexels& out) {
  const QuadLod lod = selectQuadLod(texture, sampler, coords);
  const ImageFilter min_image = minImageFilter(sampler.min_filter);
  const ImageFilter mag_image = magImageFilter(sampler.mag_filter);
  // Equal image filters: llvmpipe always takes the min path (its levels are 0 when
  // magnified). Otherwise the quad's LOD chooses, and magnification never mipmaps.
  const bool use_min = min_image == mag_image || lod.minified;
  const ImageFilter filter = use_min ? min_image : mag_image;
  const MipFilter mip = use_min ? mipFilter(sampler.min_filter) : MipFilter::None;
  const int level0 = mip == MipFilter::None ? 0 : lod.level0;
  const bool fixed_point = usesFixedPointPath(sampler);
  for (int f = 0; f < 4; ++f) {
    const float s = coords.s[f], t = coords.t[f];
    float* rgba = out.rgba[f];
    if (fixed_point) {
      std::uint8_t v0[4];
      fixedSample(texture, level0, filter, sampler, s, t, v0);
      if (mip == MipFilter::Linear && lod.fraction8 > 0) {
        std::uint8_t v1[4];
        fixedSample(texture, lod.level1, filter, sampler, s, t, v1);
        for (int c = 0; c < 4; ++c) v0[c] = lerp8(lod.fraction8, v0[c], v1[c]);
      }
      for (int c = 0; c < 4; ++c) rgba[c] = unorm8ToFloat(v0[c]);
    } else {
      floatSample(texture, level0, filter, sampler, s, t, rgba);
      if (mip == MipFilter::Linear && lod.fraction > 0.0f) {
        float v1[4];
        floatSample(texture, lod.level1, filter, sampler, s, t, v1);
        for (int c = 0; c < 4; ++c) rgba[c] = lerpFloat(lod.fraction, rgba[c], v1[c]);
      }
    }
  }
}

}  // namespace ffraster
