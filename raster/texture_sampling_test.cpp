// Texture sampling: the rules of x86 llvmpipe's sampler on hand-made quads, and a
// fingerprint of the sampler's float bits over a matrix of textures, filters, wraps and
// dyadic coordinates. tests/oracle/texture_sampler_oracle_test.cpp checks this code against
// llvmpipe pixel for pixel on x86; the fingerprint, computed by the x86 build, holds every
// other build (ARM64 under qemu in the core tests, the portable build) to the same bits.
#include <raster/texture_sampling.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace ffraster {
namespace {

QuadTexCoords uniformQuad(float s, float t) {
  QuadTexCoords q;
  for (int f = 0; f < 4; ++f) {
    q.s[f] = s;
    q.t[f] = t;
  }
  return q;
}

// A quad whose fragments 1 and 2 differ from fragment 0 by (dsdx, dtdx) and (dsdy, dtdy).
QuadTexCoords gradientQuad(float s, float t, float dsdx, float dtdx, float dsdy, float dtdy) {
  QuadTexCoords q;
  const float ds[4] = {0, dsdx, dsdy, dsdx + dsdy};
  const float dt[4] = {0, dtdx, dtdy, dtdx + dtdy};
  for (int f = 0; f < 4; ++f) {
    q.s[f] = s + ds[f];
    q.t[f] = t + dt[f];
  }
  return q;
}

std::vector<std::uint8_t> noise(int width, int height, std::uint32_t seed) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
  for (auto& v : rgba) {
    seed = seed * 1664525u + 1013904223u;
    v = std::uint8_t(seed >> 24);
  }
  return rgba;
}

TEST(TextureSampling, LinearFilterRoundsItsLerpLikePmulhrsw) {
  const std::uint8_t texels[8] = {10, 200, 0, 255, 200, 10, 255, 0};  // 2 x 1
  const TextureObject tex(2, 1, texels);
  SamplerState st;
  st.min_filter = MinFilter::Linear;
  st.wrap_s = st.wrap_t = TextureWrap::ClampToEdge;
  for (int w = 0; w < 256; ++w) {
    // round(s * 2 * 256) - 128 = w: texel 0, weight w.
    QuadTexels out;
    sampleQuad(tex, st, uniformQuad(float(128 + w) / 512.0f, 0.5f), out);
    const int rising = 10 + ((w * 190 + 128) >> 8);
    const int falling = 200 + ((w * -190 + 128) >> 8);  // arithmetic shift: floor
    EXPECT_EQ(out.rgba[0][0], unorm8ToFloat(std::uint8_t(rising))) << "w " << w;
    EXPECT_EQ(out.rgba[0][1], unorm8ToFloat(std::uint8_t(falling))) << "w " << w;
  }
}

TEST(TextureSampling, LodTieRoundsUpForNearestMipmaps) {
  const std::vector<std::uint8_t> data = noise(16, 16, 1);
  const TextureObject tex(16, 16, data.data());
  // rho^2 = (1/16 * 16)^2 + (1/16 * 16)^2 = 2: log2(rho) = 0.5 exactly.
  const QuadTexCoords q = gradientQuad(0.5f, 0.5f, 1.0f / 16, 1.0f / 16, 1.0f / 16, -1.0f / 16);
  SamplerState st;
  st.min_filter = MinFilter::NearestMipmapNearest;
  EXPECT_EQ(selectQuadLod(tex, st, q).level0, 1);
  st.min_filter = MinFilter::LinearMipmapLinear;
  const QuadLod lod = selectQuadLod(tex, st, q);
  EXPECT_EQ(lod.level0, 0);
  EXPECT_EQ(lod.level1, 1);
  EXPECT_EQ(lod.fraction, 0.5f);
  EXPECT_EQ(lod.fraction8, 128);
}

TEST(TextureSampling, MinificationStartsAboveLodZeroForEveryFilterPair) {
  const std::vector<std::uint8_t> data = noise(16, 16, 2);
  const TextureObject tex(16, 16, data.data());
  SamplerState st;
  st.min_filter = MinFilter::NearestMipmapNearest;  // GL 2.1 would put c at 0.5 here
  st.mag_filter = MagFilter::Linear;
  const float one_texel = 1.0f / 16;
  EXPECT_FALSE(selectQuadLod(tex, st, gradientQuad(0.25f, 0.25f, one_texel, 0, 0, one_texel)).minified);
  const float a_bit_more = one_texel * (1.0f + 1.0f / 1024);
  EXPECT_TRUE(selectQuadLod(tex, st, gradientQuad(0.25f, 0.25f, a_bit_more, 0, 0, a_bit_more)).minified);
}

TEST(TextureSampling, FastLog2IsPiecewiseLinear) {
  const std::vector<std::uint8_t> data = noise(64, 64, 3);
  const TextureObject tex(64, 64, data.data());
  SamplerState st;
  st.min_filter = MinFilter::LinearMipmapLinear;
  // rho = 3 texels a pixel: rho^2 = 9 = 2^3 * 1.125, fast_log2 = 3 - 1 + 1.125 = 3.125,
  // lod = 1.5625 (a true log2 would give 1.585).
  const QuadLod lod = selectQuadLod(tex, st, gradientQuad(0.5f, 0.5f, 3.0f / 64, 0, 0, 3.0f / 64));
  EXPECT_EQ(lod.level0, 1);
  EXPECT_EQ(lod.fraction, 0.5625f);
  EXPECT_EQ(lod.fraction8, 144);
}

// Every texel read stays inside the texture: the CI sanitizer step runs this under
// AddressSanitizer, which reports a heap-buffer-overflow here without the index clamp.
TEST(TextureSampling, HostileCoordinatesStayInsideTheTexture) {
  const float inf = std::numeric_limits<float>::infinity();
  const float hostile[] = {std::numeric_limits<float>::quiet_NaN(), inf, -inf, 1e30f, -1e30f,
                           3e9f, -3e9f, 0.0f};
  for (const auto& size : {std::pair{16, 16}, std::pair{5, 3}, std::pair{1, 1}}) {
    const std::vector<std::uint8_t> data = noise(size.first, size.second, 9);
    const TextureObject tex(size.first, size.second, data.data());
    for (int mf = 0; mf < 6; ++mf)
      for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat})
        for (float a : hostile)
          for (float b : hostile) {
            const SamplerState st{MinFilter(mf), MagFilter::Linear, wrap, wrap};
            QuadTexels out;
            sampleQuad(tex, st, gradientQuad(a, b, a, b, b, a), out);
            // The float path's lerp weights are NaN for NaN coordinates, as llvmpipe's.
            const bool nan_allowed = wrap == TextureWrap::MirroredRepeat;
            for (const auto& rgba : out.rgba)
              for (float v : rgba)
                EXPECT_TRUE((v >= 0.0f && v <= 1.0f) || (nan_allowed && std::isnan(v))) << v;
          }
  }
}

// FNV-1a over the float bits of every sampled value.
struct Fingerprint {
  std::uint64_t hash = 1469598103934665603ull;
  void add(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 4; ++b) hash = (hash ^ ((bits >> (8 * b)) & 0xffu)) * 1099511628211ull;
  }
};

TEST(TextureSampling, GivesTheX86BitsOnEveryBuild) {
  const int sizes[][2] = {{16, 16}, {5, 3}, {13, 7}, {1, 8}, {32, 4}};
  const TextureWrap wraps[] = {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat};
  const float gradients[][4] = {{1.0f / 256, 0, 0, 3.0f / 512}, {5.0f / 64, 0, 0, 5.0f / 64},
                                {11.0f / 64, 0, 0, 3.0f / 64}, {3.0f / 64, -3.0f / 64, 3.0f / 64, 5.0f / 128},
                                {13.0f / 64, 1.0f / 128, 0, 29.0f / 128}, {2.0f, 0, 0, 1.5f}};
  Fingerprint fp;
  for (const auto& size : sizes) {
    const std::vector<std::uint8_t> data = noise(size[0], size[1], std::uint32_t(size[0] * 31 + size[1]));
    const TextureObject tex(size[0], size[1], data.data());
    for (int mf = 0; mf < 6; ++mf)
      for (MagFilter mag : {MagFilter::Nearest, MagFilter::Linear})
        for (TextureWrap ws : wraps)
          for (TextureWrap wt : wraps)
            for (const auto& g : gradients)
              for (int quad = 0; quad < 16; ++quad) {
                SamplerState st{MinFilter(mf), mag, ws, wt};
                const float x = float(2 * (quad % 4)), y = float(2 * (quad / 4));
                const float s = -1.3125f + g[0] * x + g[2] * y, t = -0.59375f + g[1] * x + g[3] * y;
                QuadTexels out;
                sampleQuad(tex, st, gradientQuad(s, t, g[0], g[1], g[2], g[3]), out);
                for (const auto& rgba : out.rgba)
                  for (float v : rgba) fp.add(v);
              }
  }
  EXPECT_EQ(fp.hash, 4311449568117754271ull);
}

}  // namespace
}  // namespace ffraster
