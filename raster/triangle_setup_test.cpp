// Tests of triangle setup and rasterization rules: snapping, facing, culling and the fill
// rule (samples on left and bottom edges belong to the triangle; shared edges are owned
// exactly once).
#include <raster/rasterizer.h>
#include <raster/simd_targets_test_util.h>
#include <raster/triangle_setup.h>
#include <raster/triangle_setup_simd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <random>
#include <tuple>
#include <vector>

namespace ffraster {
namespace {

// A vertex at window position (x, y) (y down), z = 0.5, w = 1, white.
RasterVertex windowVertex(float x, float y) {
  RasterVertex v;
  v.window = glm::vec4(x, y, 0.5f, 1.0f);
  v.clip = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  for (int k = 0; k < 4; ++k) v.varyings[varying::kFrontPrimary + k] = 1.0f;
  return v;
}

SetupContext contextFor(int width, int height, CullMode cull = CullMode::kNone) {
  SetupContext context;
  context.width = width;
  context.height = height;
  context.raster.cull_mode = cull;
  return context;
}

// Which pixels of a w x h framebuffer the triangle covers (1 per hit), without depth test.
std::vector<int> coverage(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
                          int width, int height, std::vector<int> counts = {}) {
  if (counts.empty()) counts.assign(std::size_t(width) * height, 0);
  TriangleSetup setup;
  if (!setupTriangle(contextFor(width, height), a, b, c, c, setup)) return counts;
  Framebuffer framebuffer(width, height);
  framebuffer.clear(glm::vec4(0.0f));
  FragmentState state;
  state.depth_test = false;
  rasterizeTriangle(setup, state, PixelRect{0, 0, width, height}, framebuffer);
  for (int i = 0; i < width * height; ++i) counts[i] += framebuffer.color()[i * 4] != 0;
  return counts;
}

int at(const std::vector<int>& counts, int width, int x, int y) { return counts[y * width + x]; }

// Pixel centres are at half-integers: a square from (1,1) to (3,3) has edges exactly
// through no centre and covers pixels 1 and 2 in each direction.
TEST(TriangleSetup, PixelCentresAreAtHalfIntegers) {
  const auto counts = coverage(windowVertex(1, 1), windowVertex(1, 3), windowVertex(3, 3), 4, 4);
  EXPECT_EQ(at(counts, 4, 1, 2), 1);
  EXPECT_EQ(at(counts, 4, 0, 2), 0);
  EXPECT_EQ(at(counts, 4, 2, 1), 0);  // centre (2.5, 1.5) is above the diagonal
}

// Edges through pixel centres: the left vertical edge x = 1.5 and the bottom edge
// y = 3.5 (larger y is lower on screen) own their samples, the right and top do not.
TEST(TriangleSetup, LeftAndBottomEdgesOwnTheirSamples) {
  const int w = 6, h = 6;
  // Square [1.5, 4.5] x [1.5, 3.5] as two triangles sharing a diagonal.
  auto counts = coverage(windowVertex(1.5f, 1.5f), windowVertex(1.5f, 3.5f), windowVertex(4.5f, 3.5f), w, h);
  counts = coverage(windowVertex(1.5f, 1.5f), windowVertex(4.5f, 3.5f), windowVertex(4.5f, 1.5f), w, h, counts);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool inside = x >= 1 && x <= 3 && y >= 2 && y <= 3;
      EXPECT_EQ(at(counts, w, x, y), inside ? 1 : 0) << "pixel " << x << "," << y;
    }
  }
}

// Triangles sharing edges in every direction (a fan around a centre through pixel
// centres) cover every sample of the square exactly once.
TEST(TriangleSetup, FanCoversEverySampleOnce) {
  const int w = 9, h = 9;
  const glm::vec2 centre(4.5f, 4.5f);
  const glm::vec2 ring[] = {{0.5f, 0.5f}, {4.5f, 0.5f}, {8.5f, 0.5f}, {8.5f, 4.5f},
                            {8.5f, 8.5f}, {4.5f, 8.5f}, {0.5f, 8.5f}, {0.5f, 4.5f}};
  std::vector<int> counts(w * h, 0);
  for (int i = 0; i < 8; ++i) {
    const glm::vec2 a = ring[i], b = ring[(i + 1) % 8];
    counts = coverage(windowVertex(centre.x, centre.y), windowVertex(b.x, b.y),
                      windowVertex(a.x, a.y), w, h, counts);
  }
  // The square [0.5, 8.5]^2 owns samples with centre in [0.5, 8.5) x (0.5, 8.5].
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool inside = x <= 7 && y >= 1;
      EXPECT_EQ(at(counts, w, x, y), inside ? 1 : 0) << "pixel " << x << "," << y;
    }
  }
}

TEST(TriangleSetup, ZeroAreaAfterSnappingIsDropped) {
  TriangleSetup setup;
  // Three points within 1/512 pixel of a line snap onto it.
  EXPECT_FALSE(setupTriangle(contextFor(8, 8), windowVertex(1, 1), windowVertex(5, 5),
                             windowVertex(3.0f + 1.0f / 1024.0f, 3.0f), windowVertex(0, 0), setup));
}

// On screen (y down), (1,1) -> (1,5) -> (5,5) runs counter-clockwise: GL front for GL_CCW.
TEST(TriangleSetup, FacingAndCulling) {
  const RasterVertex a = windowVertex(1, 1), b = windowVertex(1, 5), c = windowVertex(5, 5);
  TriangleSetup setup;
  ASSERT_TRUE(setupTriangle(contextFor(8, 8), a, b, c, c, setup));
  EXPECT_TRUE(setup.front_facing);
  ASSERT_TRUE(setupTriangle(contextFor(8, 8), b, a, c, c, setup));
  EXPECT_FALSE(setup.front_facing);
  EXPECT_FALSE(setupTriangle(contextFor(8, 8, CullMode::kBack), b, a, c, c, setup));
  EXPECT_TRUE(setupTriangle(contextFor(8, 8, CullMode::kBack), a, b, c, c, setup));
  EXPECT_FALSE(setupTriangle(contextFor(8, 8, CullMode::kFront), a, b, c, c, setup));
  EXPECT_FALSE(setupTriangle(contextFor(8, 8, CullMode::kFrontAndBack), a, b, c, c, setup));
  SetupContext cw = contextFor(8, 8, CullMode::kBack);
  cw.raster.front_face = FrontFace::kCw;
  EXPECT_FALSE(setupTriangle(cw, a, b, c, c, setup));
  EXPECT_TRUE(setupTriangle(cw, b, a, c, c, setup));
}

// Planes reproduce the vertex values at the vertices' pixel centres.
TEST(TriangleSetup, PlanesInterpolateLinearlyInWindowSpace) {
  RasterVertex a = windowVertex(0.5f, 0.5f), b = windowVertex(0.5f, 8.5f), c = windowVertex(8.5f, 8.5f);
  a.window.z = 0.0f;
  b.window.z = 0.5f;
  c.window.z = 1.0f;
  TriangleSetup setup;
  ASSERT_TRUE(setupTriangle(contextFor(16, 16), a, b, c, c, setup));
  EXPECT_FLOAT_EQ(setup.z.at(0.0f, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(setup.z.at(0.0f, 8.0f), 0.5f);
  EXPECT_FLOAT_EQ(setup.z.at(8.0f, 8.0f), 1.0f);
}

}  // namespace
}  // namespace ffraster

namespace ffraster {
namespace {

bool samePlane(const AttributePlane& a, const AttributePlane& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every field setupTriangle writes for the common layout, compared bit for bit.
void expectSameSetup(const TriangleSetup& a, const TriangleSetup& b, int lane) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.edges[i].c, b.edges[i].c) << lane;
    EXPECT_EQ(a.edges[i].step_x, b.edges[i].step_x) << lane;
    EXPECT_EQ(a.edges[i].step_y, b.edges[i].step_y) << lane;
  }
  EXPECT_EQ(std::tie(a.x_min, a.y_min, a.x_max, a.y_max), std::tie(b.x_min, b.y_min, b.x_max, b.y_max)) << lane;
  EXPECT_EQ(a.edges_fit_int32, b.edges_fit_int32) << lane;
  EXPECT_EQ(a.front_facing, b.front_facing) << lane;
  EXPECT_TRUE(samePlane(a.z, b.z)) << lane;
  EXPECT_TRUE(samePlane(a.one_over_w, b.one_over_w)) << lane;
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(samePlane(a.color[k], b.color[k])) << lane << " colour " << k;
  ASSERT_EQ(a.extras == nullptr, b.extras == nullptr) << lane;
  if (!a.extras) return;
  for (int k = 0; k < kColorPlanes; ++k) {
    EXPECT_TRUE(samePlane(a.extras->secondary[k], b.extras->secondary[k])) << lane << " secondary " << k;
  }
  for (int k = 0; k < kAovPlanes; ++k) EXPECT_TRUE(samePlane(a.extras->aov[k], b.extras->aov[k])) << lane << " aov " << k;
}

// Every interpolation layout: all 16 combinations of the four flags.
std::vector<InterpolationLayout> everyLayout() {
  std::vector<InterpolationLayout> layouts;
  for (int bits = 0; bits < 16; ++bits) {
    InterpolationLayout layout;
    layout.separate_specular = bits & 1;
    layout.two_sided = bits & 2;
    layout.flat = bits & 4;
    layout.aovs = bits & 8;
    layouts.push_back(layout);
  }
  return layouts;
}

// Random triangles of every size and winding, some degenerate in float (collinear window
// positions whose snapped area is not zero) or with NaN / huge attributes, small ones and
// ones far beyond the viewport (edges past int32) up to the snapping limit, a few with a
// position that does not snap (NaN, 1e30), under every cull mode, front face and
// interpolation layout: the batch of eight gives exactly what setupTriangle gives one by
// one. Once per Highway target: the SIMD kernel (which must take the batch there, for every
// layout) against the portable code.
class SetupKernel : public PerSimdTarget {};

TEST_P(SetupKernel, EightAtATimeGivesWhatOneAtATimeGives) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> value(-0.5f, 1.5f), one_over_w(0.05f, 3.0f);
  const float awkward[] = {NAN, INFINITY, 1e-40f, 3e38f, 0.0f};
  const float unsnappable[] = {NAN, 1e30f, -1e30f};
  struct Scale {
    float low, high, max_size;
  };
  // The last scale reaches the snapping limit (2^29 / 256 = 2 097 152 pixels), where the
  // 64-bit lanes' 32-bit operands are at their widest.
  for (const Scale scale : {Scale{-2.0f, 70.0f, 30.0f}, Scale{-3000.0f, 3000.0f, 3000.0f},
                            Scale{-2097000.0f, 2097000.0f, 2097000.0f}})
  for (CullMode cull : {CullMode::kNone, CullMode::kBack, CullMode::kFront, CullMode::kFrontAndBack})
  for (FrontFace front_face : {FrontFace::kCcw, FrontFace::kCw})
  for (const InterpolationLayout& layout : everyLayout()) {
    std::uniform_real_distribution<float> position(scale.low, scale.high), size(0.05f, scale.max_size);
    SetupContext context = contextFor(64, 48, cull);
    context.raster.front_face = front_face;
    context.layout = layout;
    const bool extras = needsSetupExtras(layout);
    SCOPED_TRACE(testing::Message() << "flat " << layout.flat << " two-sided " << layout.two_sided
                                    << " separate specular " << layout.separate_specular << " aovs " << layout.aovs);
    for (int round = 0; round < 20; ++round) {
      std::vector<RasterVertex> vertices(24);
      for (int i = 0; i < 24; ++i) {
        const float cx = position(random), cy = position(random), extent = size(random);
        RasterVertex& v = vertices[i];
        v.window = glm::vec4(cx + extent * value(random), cy + extent * value(random), value(random), one_over_w(random));
        if (random() % 53 == 0) v.window[random() % 2] = unsnappable[random() % std::size(unsnappable)];
        for (float& f : v.varyings) f = value(random);
        if (random() % 29 == 0) v.varyings[random() % varying::kCount] = awkward[random() % std::size(awkward)];
        if (i % 3 == 2 && random() % 7 == 0) {  // on the line through the other two: float area ~ 0
          const glm::vec4 a = vertices[i - 2].window, b = vertices[i - 1].window;
          v.window = glm::vec4(a.x + 2.0f * (b.x - a.x), a.y + 2.0f * (b.y - a.y), v.window.z, v.window.w);
        }
      }
      SetupInput in[8];
      TriangleSetup batch[8], single[8];
      TriangleSetupExtras batch_extras[8], single_extras[8];
      TriangleSetup* out[8];
      bool expected[8];
      for (int t = 0; t < 8; ++t) {
        batch[t].extras = extras ? &batch_extras[t] : nullptr;
        single[t].extras = extras ? &single_extras[t] : nullptr;
        for (int k = 0; k < 3; ++k) {
          in[t].v[k] = &vertices[3 * t + k];
          in[t].s[k] = snapWindow(vertices[3 * t + k].window);
        }
        out[t] = &batch[t];
        expected[t] = setupTriangle(context, *in[t].v[0], *in[t].v[1], *in[t].v[2], *in[t].v[2], single[t]);
      }
      unsigned accepted = 0;
      ASSERT_TRUE(triangle_detail::setupTrianglesSimd(context, in, out, &accepted));
      EXPECT_EQ(setupTriangles(context, in, 8, out), accepted);
      for (int t = 0; t < 8; ++t) {
        ASSERT_EQ(bool(accepted >> t & 1), expected[t]) << t;
        if (expected[t]) expectSameSetup(batch[t], single[t], t);
      }
    }
  }
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(SetupKernel);

}  // namespace
}  // namespace ffraster
