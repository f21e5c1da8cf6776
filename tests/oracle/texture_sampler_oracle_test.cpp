// Texture sampler against llvmpipe: ffraster's sampler (raster/texture_sampling.h) and
// texture environment (raster/texture_environment.h) must give llvmpipe's bytes exactly.
//
// Contract: every case draws one screen-aligned quad over a 64 x 63 window in an exact
// ortho mapping, texture coordinates affine in the window position with dyadic
// coefficients, so that llvmpipe's interpolated (s, t) at each pixel centre is the exact
// binary fraction computed here. Every mip level is uploaded from ffraster's own chain.
// LP_PERF=no_rast_linear keeps llvmpipe off its linear rasterizer. Each pixel is then
// compared with sampleQuad() on the pixel's 2 x 2 quad (rows paired from the image's top
// row, see docs/llvmpipe-numerics.md); the match counts are printed.
#include <raster/fragment_output.h>
#include <raster/texture_environment.h>
#include <raster/texture_object.h>
#include <raster/texture_sampling.h>
#include <tests/oracle/gl_context.h>
#include <tests/oracle/gl_oracle.h>

#include <GL/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace ffraster::oracle {
namespace {

// An odd height: llvmpipe's quads pair the image's rows from the top, so the bottom row's
// quad reaches one row below the window. The viewport is 64 x 64 and starts one row below
// the window, so that the ortho mapping stays exact: object y = GL window y + 1.
constexpr int kWidth = 64;
constexpr int kHeight = 63;
constexpr int kViewport = 64;

// s (or t) = base + dx * X + dy * Y at GL window position (X, Y).
struct AffineCoord {
  double base, dx, dy;
  float at(double x, double y) const { return float(base + dx * x + dy * y); }
};

// Projective mappings pass (s q, t q, 0, q) with q affine too, so that the LOD changes
// from quad to quad. llvmpipe's projective divide is a multiplication by the reciprocal,
// s = (s q) * (1 / q) in float (a true division s q / q misses 126 of 161,280 pixels).
struct Mapping {
  const char* name;
  AffineCoord s, t;
  AffineCoord q = {1, 0, 0};
  bool projective = false;
  float sAt(double x, double y) const { return projective ? s.at(x, y) * (1.0f / q.at(x, y)) : s.at(x, y); }
  float tAt(double x, double y) const { return projective ? t.at(x, y) * (1.0f / q.at(x, y)) : t.at(x, y); }
};

// Dyadic gradients: magnification, isotropic and anisotropic minification with fractional
// LODs, rotated coordinates, an exact LOD tie (rho^2 = 2 on a 16 x 16 texture) and
// minification past the last level. Offsets make coordinates negative and beyond 1.
const std::vector<Mapping>& mappings() {
  static const std::vector<Mapping> list = {
      {"magnify", {-0.3125, 1.0 / 256, 0}, {-0.1875, 0, 3.0 / 512}},
      {"lod_0.28", {-1.3125, 5.0 / 64, 0}, {-0.59375, 0, 5.0 / 64}},
      {"aniso", {-0.5, 11.0 / 64, 0}, {0.25, 0, 3.0 / 64}},
      {"rotated", {-0.75, 3.0 / 64, 3.0 / 64}, {1.5, -3.0 / 64, 5.0 / 128}},
      {"lod_tie", {0.125, 1.0 / 16, 1.0 / 16}, {-0.375, 1.0 / 16, -1.0 / 16}},
      {"lod_1.7", {-2.0625, 13.0 / 64, 0}, {0.03125, 1.0 / 128, 29.0 / 128}},
      {"lod_2.5", {0.5, 23.0 / 64, 1.0 / 64}, {-0.25, 0, 3.0 / 8}},
      {"lod_3.3", {0.1875, 5.0 / 32, 1.0 / 64}, {-0.8125, -1.0 / 32, 11.0 / 64}},
      {"past_last", {-3.0, 2.0, 0}, {1.0, 0, 1.5}},
  };
  return list;
}

std::vector<std::uint8_t> noiseTexture(int width, int height, std::uint32_t seed) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
  std::uint32_t state = seed * 2654435761u + 12345u;
  for (auto& v : rgba) {
    state = state * 1664525u + 1013904223u;
    v = std::uint8_t(state >> 24);
  }
  return rgba;
}

// One OSMesa context for the whole file; LP_PERF must be set before it is made.
GlContext& context() {
  static std::unique_ptr<GlContext> ctx = [] {
    setenv("LP_PERF", "no_rast_linear", 1);
    return std::make_unique<GlContext>(kWidth, kHeight);
  }();
  return *ctx;
}

// Draws the viewport-filling quad (object coordinates = the viewport's pixels), calling
// texcoord(x, y) before each corner, and returns llvmpipe's pixels, top row first.
template <typename TexCoord>
std::vector<std::uint8_t> drawViewportQuad(const float color[4], TexCoord texcoord) {
  glViewport(0, kHeight - kViewport, kViewport, kViewport);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, kViewport, 0, kViewport, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glColor4fv(color);
  const double corners[4][2] = {{0, 0}, {kViewport, 0}, {kViewport, kViewport}, {0, kViewport}};
  glBegin(GL_QUADS);
  for (const auto& c : corners) {
    texcoord(c[0], c[1]);
    glVertex2d(c[0], c[1]);
  }
  glEnd();
  return context().readPixels();
}

std::vector<std::uint8_t> drawWithOpenGL(const Mapping& m, const float color[4]) {
  return drawViewportQuad(color, [&m](double x, double y) {
    if (m.projective)
      glTexCoord4f(m.s.at(x, y), m.t.at(x, y), 0.0f, m.q.at(x, y));
    else
      glTexCoord2f(m.s.at(x, y), m.t.at(x, y));
  });
}

// ffraster's pixels, top row first: quads pair image rows (0, 1), (2, 3), ...
std::vector<std::uint8_t> drawWithSampler(const TextureObject& tex, const SamplerState& st,
                                          TextureEnvMode env, const Mapping& m,
                                          const float color[4]) {
  std::vector<std::uint8_t> rgba(std::size_t(kWidth) * kHeight * 4);
  for (int row = 0; row < kHeight; row += 2) {
    for (int x = 0; x < kWidth; x += 2) {
      QuadTexCoords q;
      for (int f = 0; f < 4; ++f) {
        const double gx = x + (f & 1) + 0.5;
        const double gy = kViewport - 1 - (row + (f >> 1)) + 0.5;  // object y, up
        q.s[f] = m.sAt(gx, gy);
        q.t[f] = m.tAt(gx, gy);
      }
      QuadTexels texels;
      sampleQuad(tex, st, q, texels);
      for (int f = 0; f < 4; ++f) {
        if (row + (f >> 1) >= kHeight) continue;  // the helper row below the window
        float out[4] = {};
        applyTextureEnvironment(env, color, texels.rgba[f], out);
        const std::size_t pixel = (std::size_t(row) + (f >> 1)) * kWidth + x + (f & 1);
        std::uint8_t* px = rgba.data() + pixel * 4;
        for (int c = 0; c < 4; ++c) px[c] = colorToUnorm8(out[c]);
      }
    }
  }
  return rgba;
}

struct Tally {
  long pixels = 0, matching = 0, within1 = 0;
  std::string first_mismatch;
  void add(const std::vector<std::uint8_t>& gl, const std::vector<std::uint8_t>& ours,
           const std::string& what) {
    for (std::size_t p = 0; p < gl.size(); p += 4) {
      int worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(gl[p + c]) - int(ours[p + c])));
      ++pixels;
      matching += worst == 0;
      within1 += worst <= 1;
      if (worst != 0 && first_mismatch.empty()) {
        std::ostringstream o;
        const std::size_t i = p / 4;
        o << what << " pixel (" << i % kWidth << ", row " << i / kWidth << "): GL "
          << int(gl[p]) << "," << int(gl[p + 1]) << "," << int(gl[p + 2]) << "," << int(gl[p + 3])
          << " ffraster " << int(ours[p]) << "," << int(ours[p + 1]) << "," << int(ours[p + 2])
          << "," << int(ours[p + 3]);
        first_mismatch = o.str();
      }
    }
  }
};

const char* minName(MinFilter f) {
  static const char* names[] = {"nearest", "linear", "nearest_mipmap_nearest",
                                "linear_mipmap_nearest", "nearest_mipmap_linear",
                                "linear_mipmap_linear"};
  return names[int(f)];
}

const char* wrapName(TextureWrap w) {
  static const char* names[] = {"repeat", "clamp_to_edge", "mirrored_repeat"};
  return names[int(w)];
}

struct TextureCase {
  int width, height;
};

// Every min filter x both mag filters x every mapping, on one texture and one wrap pair.
Tally runSamplerMatrix(const TextureCase& tc, TextureWrap wrap_s, TextureWrap wrap_t) {
  const std::vector<std::uint8_t> level0 = noiseTexture(tc.width, tc.height, tc.width * 131 + tc.height);
  const TextureObject tex(tc.width, tc.height, level0.data());
  const float white[4] = {1, 1, 1, 1};
  Tally tally;
  for (int mf = 0; mf < 6; ++mf) {
    for (MagFilter mag : {MagFilter::Nearest, MagFilter::Linear}) {
      SamplerState st;
      st.min_filter = MinFilter(mf);
      st.mag_filter = mag;
      st.wrap_s = wrap_s;
      st.wrap_t = wrap_t;
      uploadTexture(tex, st, TextureEnvMode::Replace);
      for (const Mapping& m : mappings()) {
        const std::string what = std::to_string(tc.width) + "x" + std::to_string(tc.height) +
                                 " " + minName(st.min_filter) + "/" +
                                 (mag == MagFilter::Linear ? "linear" : "nearest") + " " +
                                 wrapName(wrap_s) + "," + wrapName(wrap_t) + " " + m.name;
        tally.add(drawWithOpenGL(m, white), drawWithSampler(tex, st, TextureEnvMode::Replace, m, white), what);
      }
    }
  }
  return tally;
}

void expectExact(const Tally& t, const std::string& label) {
  std::cout << "[ sampler  ] " << label << ": " << t.matching << " / " << t.pixels
            << " pixels identical, " << t.within1 << " within 1/255\n";
  EXPECT_EQ(t.matching, t.pixels) << label << "; first mismatch: " << t.first_mismatch;
}

class SamplerMatrix
    : public ::testing::TestWithParam<std::tuple<TextureCase, TextureWrap, TextureWrap>> {};

TEST_P(SamplerMatrix, MatchesLlvmpipeExactly) {
  ASSERT_TRUE(isLlvmpipe(context().rendererString())) << context().rendererString();
  const auto& [tc, ws, wt] = GetParam();
  expectExact(runSamplerMatrix(tc, ws, wt), std::to_string(tc.width) + "x" +
                                                std::to_string(tc.height) + " " + wrapName(ws) +
                                                "," + wrapName(wt));
}

const TextureCase kTextures[] = {{16, 16}, {5, 3}, {13, 7}, {1, 8}, {8, 1}, {32, 4}, {64, 64}, {100, 60}};

std::string caseName(const ::testing::TestParamInfo<SamplerMatrix::ParamType>& info) {
  const auto& [tc, ws, wt] = info.param;
  return std::to_string(tc.width) + "x" + std::to_string(tc.height) + "_" + wrapName(ws) + "_" +
         wrapName(wt);
}

const std::tuple<TextureWrap, TextureWrap> kWrapPairs[] = {
    {TextureWrap::Repeat, TextureWrap::Repeat},
    {TextureWrap::ClampToEdge, TextureWrap::ClampToEdge},
    {TextureWrap::MirroredRepeat, TextureWrap::MirroredRepeat},
    {TextureWrap::Repeat, TextureWrap::ClampToEdge},
    {TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat},
    {TextureWrap::MirroredRepeat, TextureWrap::Repeat},
};

std::vector<std::tuple<TextureCase, TextureWrap, TextureWrap>> allCases() {
  std::vector<std::tuple<TextureCase, TextureWrap, TextureWrap>> cases;
  for (const TextureCase& tc : kTextures)
    for (const auto& [ws, wt] : kWrapPairs) cases.emplace_back(tc, ws, wt);
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Textures, SamplerMatrix, ::testing::ValuesIn(allCases()), caseName);

// The texture environment on top of the sampler: MODULATE with a non-white colour,
// DECAL with the texture's alpha, REPLACE; nearest and trilinear sampling.
TEST(TextureEnvironment, MatchesLlvmpipeExactly) {
  ASSERT_TRUE(isLlvmpipe(context().rendererString())) << context().rendererString();
  const std::vector<std::uint8_t> level0 = noiseTexture(16, 16, 7);
  const TextureObject tex(16, 16, level0.data());
  const float colors[][4] = {{0.75f, 0.375f, 0.5625f, 0.8125f}, {0.3f, 0.9f, 0.123f, 0.45f}};
  Tally tally;
  for (TextureEnvMode env : {TextureEnvMode::Modulate, TextureEnvMode::Decal, TextureEnvMode::Replace}) {
    for (MinFilter mf : {MinFilter::Nearest, MinFilter::LinearMipmapLinear}) {
      SamplerState st;
      st.min_filter = mf;
      uploadTexture(tex, st, env);
      for (const float* color : colors) {
        for (const Mapping& m : mappings()) {
          tally.add(drawWithOpenGL(m, color), drawWithSampler(tex, st, env, m, color),
                    std::string("env ") + std::to_string(int(env)) + " " + minName(mf) + " " + m.name);
        }
      }
    }
  }
  expectExact(tally, "texture environment");
}

// Projective coordinates: the LOD differs between neighbouring quads and crosses 0 inside
// the window, so each quad's own magnification / minification decision and mip levels
// show; min and mag filters differ in every case.
TEST(ProjectiveCoordinates, MatchLlvmpipeExactlyQuadByQuad) {
  ASSERT_TRUE(isLlvmpipe(context().rendererString())) << context().rendererString();
  const Mapping projective[] = {
      {"q_in_x_and_y", {-0.25, 1.0 / 16, 0}, {0.125, 0, 1.0 / 16}, {0.75, 3.0 / 256, 1.0 / 128}, true},
      {"q_steep", {0.5, 3.0 / 32, 1.0 / 64}, {-0.5, -1.0 / 64, 5.0 / 64}, {0.5, 1.0 / 32, 1.0 / 64}, true},
  };
  const std::pair<MinFilter, MagFilter> filters[] = {
      {MinFilter::LinearMipmapLinear, MagFilter::Nearest},
      {MinFilter::NearestMipmapNearest, MagFilter::Linear},
      {MinFilter::NearestMipmapLinear, MagFilter::Linear},
      {MinFilter::Linear, MagFilter::Nearest},
      {MinFilter::LinearMipmapNearest, MagFilter::Nearest},
  };
  const float white[4] = {1, 1, 1, 1};
  Tally tally;
  for (const TextureCase tc : {TextureCase{16, 16}, TextureCase{13, 7}}) {
    const std::vector<std::uint8_t> level0 = noiseTexture(tc.width, tc.height, 77);
    const TextureObject tex(tc.width, tc.height, level0.data());
    for (const auto& [min, mag] : filters) {
      for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::MirroredRepeat}) {
        const SamplerState st{min, mag, wrap, wrap};
        uploadTexture(tex, st, TextureEnvMode::Replace);
        for (const Mapping& m : projective) {
          tally.add(drawWithOpenGL(m, white), drawWithSampler(tex, st, TextureEnvMode::Replace, m, white),
                    std::to_string(tc.width) + "x" + std::to_string(tc.height) + " " + minName(min) +
                        " " + wrapName(wrap) + " " + m.name);
        }
      }
    }
  }
  expectExact(tally, "projective coordinates");
}

}  // namespace
}  // namespace ffraster::oracle

namespace ffraster::oracle {
namespace {

// Which rows form llvmpipe's quads on an odd-height window. A projective texture
// coordinate makes the LOD change from row to row; each mip level is one solid colour, so
// every pixel shows the level its quad chose. The levels predicted with rows paired from
// the image's top (rows 0-1, 2-3, ...) must match every pixel; pairing from the bottom
// (the image's rows 1-2, 3-4, ..., GL's rows 0-1, 2-3, ...) must not.
std::array<std::uint8_t, 4> levelColour(int level) {
  return {std::uint8_t(20 + 29 * level), std::uint8_t(250 - 23 * level), std::uint8_t(97 * level % 256), 255};
}

int levelOfPixel(const std::uint8_t* px, int level_count) {
  for (int k = 0; k < level_count; ++k) {
    const auto c = levelColour(k);
    if (std::equal(c.begin(), c.end(), px)) return k;
  }
  return -1;
}

// (s q, t q, q) at object position (x, y): affine, so every pixel's value is exact.
struct ProjectiveCoords {
  static double q(double y) { return 1.0 + 7.0 * y / 64.0; }
  static double sq(double x) { return x / 2.0; }
  static double tq(double y) { return y / 2.0; }
};

int countLevelsMatching(const std::vector<std::uint8_t>& gl, const TextureObject& tex,
                        const SamplerState& st, int first_pair_row) {
  int matching = 0;
  for (int row = first_pair_row - 2; row < kHeight; row += 2) {
    for (int x = 0; x < kWidth; x += 2) {
      QuadTexCoords q;
      for (int f = 0; f < 4; ++f) {
        const double ox = x + (f & 1) + 0.5;
        const double oy = kViewport - 1 - (row + (f >> 1)) + 0.5;
        const float w = float(ProjectiveCoords::q(oy));
        q.s[f] = float(ProjectiveCoords::sq(ox)) / w;
        q.t[f] = float(ProjectiveCoords::tq(oy)) / w;
      }
      const int level = selectQuadLod(tex, st, q).level0;
      for (int f = 0; f < 4; ++f) {
        const int r = row + (f >> 1);
        if (r < 0 || r >= kHeight) continue;
        matching += levelOfPixel(gl.data() + (std::size_t(r) * kWidth + x + (f & 1)) * 4,
                                 tex.levelCount()) == level;
      }
    }
  }
  return matching;
}

TEST(QuadLayout, RowsPairFromTheImageTopOnAnOddHeight) {
  ASSERT_TRUE(isLlvmpipe(context().rendererString())) << context().rendererString();
  const std::vector<std::uint8_t> level0(64 * 64 * 4, 0);
  const TextureObject tex(64, 64, level0.data());
  SamplerState st;
  st.min_filter = MinFilter::NearestMipmapNearest;
  st.mag_filter = MagFilter::Nearest;
  uploadTexture(tex, st, TextureEnvMode::Replace);
  for (int k = 0; k < tex.levelCount(); ++k) {
    const TextureLevel& l = tex.level(k);
    const auto c = levelColour(k);
    std::vector<std::uint8_t> solid;
    for (int i = 0; i < l.width * l.height; ++i) solid.insert(solid.end(), c.begin(), c.end());
    glTexImage2D(GL_TEXTURE_2D, k, GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 solid.data());
  }
  const float white[4] = {1, 1, 1, 1};
  const std::vector<std::uint8_t> gl = drawViewportQuad(white, [](double x, double y) {
    glTexCoord4f(float(ProjectiveCoords::sq(x)), float(ProjectiveCoords::tq(y)), 0.0f,
                 float(ProjectiveCoords::q(y)));
  });
  const int pixels = kWidth * kHeight;
  const int from_top = countLevelsMatching(gl, tex, st, 0);
  const int from_bottom = countLevelsMatching(gl, tex, st, 1);
  std::cout << "[ quads    ] levels explained with rows paired from the top: " << from_top << " / "
            << pixels << ", from the bottom: " << from_bottom << " / " << pixels << "\n";
  EXPECT_EQ(from_top, pixels);
  EXPECT_LT(from_bottom, pixels);
}

}  // namespace
}  // namespace ffraster::oracle
