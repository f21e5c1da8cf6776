// The rasterizer's SIMD kernel on every Highway target (and the int32 edge bound from
// set-up it relies on) against the portable one-pixel loop, bit for bit: colour, depth and
// AOV bytes of whole sequences of overlapping triangles, drawn tile by tile as the pipeline
// does. A target this CPU lacks, or one without a kernel, is skipped.
#include <raster/fragment_output.h>
#include <raster/plane_test_util.h>
#include <raster/rasterizer.h>
#include <raster/rasterizer_simd.h>
#include <raster/simd_targets_test_util.h>
#include <raster/triangle_setup.h>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace ffraster {
namespace {

class RasterizerKernel : public PerSimdTarget {};

// Uniform floats from raw mt19937 bits: the same sequence with every standard library.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  float uniform(float low, float high) { return low + (high - low) * float(engine_() >> 8) * 0x1p-24f; }

 private:
  std::mt19937 engine_;
};

struct Options {
  int width = 200, height = 150;
  float min_size = 0.5f, max_size = 6.0f;  // triangle extent in pixels
  float centre_snap = 0.0f;  // > 0: centres near multiples of this (tile borders)
  float reach = 0.0f;        // > 0: vertices up to this far outside the viewport
  bool depth_test = true;
  bool unit_alpha = false;  // every vertex's primary alpha 1
  InterpolationLayout layout{};
  int count = 1500;
};

RasterVertex randomVertex(Random& random, float x, float y) {
  RasterVertex v;
  v.window = glm::vec4(x, y, random.uniform(0.0f, 1.0f), random.uniform(0.2f, 2.0f));
  v.clip = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  // Beyond [0, 1] too, so the clamps are exercised.
  for (float& value : v.varyings) value = random.uniform(-0.2f, 1.2f);
  return v;
}

// `extras` holds the set-ups' extra planes (a deque: its elements never move).
std::vector<TriangleSetup> randomSetups(const Options& options, std::uint32_t seed,
                                        std::deque<TriangleSetupExtras>& extras) {
  Random random(seed);
  SetupContext context;
  context.width = options.width;
  context.height = options.height;
  context.raster.cull_mode = CullMode::kNone;
  context.layout = options.layout;
  std::vector<TriangleSetup> setups;
  while (int(setups.size()) < options.count) {
    float cx = random.uniform(0.0f, float(options.width)), cy = random.uniform(0.0f, float(options.height));
    if (options.centre_snap > 0.0f) {
      cx = float(int(cx / options.centre_snap)) * options.centre_snap + random.uniform(-2.0f, 2.0f);
      cy = float(int(cy / options.centre_snap)) * options.centre_snap + random.uniform(-2.0f, 2.0f);
    }
    RasterVertex v[3];
    for (RasterVertex& vertex : v) {
      const float size = random.uniform(options.min_size, options.max_size);
      float x = cx + random.uniform(-size, size), y = cy + random.uniform(-size, size);
      if (options.reach > 0.0f) {
        x = random.uniform(-options.reach, float(options.width) + options.reach);
        y = random.uniform(-options.reach, float(options.height) + options.reach);
      }
      vertex = randomVertex(random, x, y);
      if (options.unit_alpha) vertex.varyings[varying::kFrontPrimary + 3] = 1.0f;
    }
    TriangleSetup setup;
    if (needsSetupExtras(context.layout)) setup.extras = &extras.emplace_back();
    if (!setupTriangle(context, v[0], v[1], v[2], v[2], setup)) continue;
    setup.primitive = std::uint32_t(setups.size() * 2654435761u);  // any distinct ids
    setups.push_back(setup);
  }
  return setups;
}

// kDispatched: each tile's triangles through rasterizeTriangleLists, as the pipeline draws
// them, cut into lists of 0 to 12 triangles (the pipeline's are one per chunk). Without
// AOVs in the tile's buffer (Framebuffer::loadTile) in two visits, as two batches would
// (the first takes the tile's clear, the second copies the tile in); with AOVs in one call
// on the framebuffer's planes.
enum class Path { kPortable, kDispatched };

std::vector<TriangleList> cutIntoLists(const std::vector<TriangleSetup>& setups,
                                       const std::vector<std::uint32_t>& indices) {
  std::vector<TriangleList> lists;
  for (std::size_t begin = 0, k = 0; begin < indices.size(); ++k) {
    const std::size_t count = std::min(indices.size() - begin, k % 4 == 1 ? 0 : k * 7 % 13);  // runs of empty lists too
    lists.push_back({setups.data(), indices.data() + begin, count});
    begin += count;
  }
  lists.push_back({setups.data(), indices.data() + indices.size(), 0});
  return lists;
}

// Draws every setup tile by tile, triangles in order within a tile, like the pipeline.
Framebuffer draw(const std::vector<TriangleSetup>& setups, const Options& options, Path path) {
  Framebuffer framebuffer(options.width, options.height);
  if (options.layout.aovs) framebuffer.enableAovs();
  framebuffer.clear(glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  FragmentState state;
  state.depth_test = options.depth_test;
  state.layout = options.layout;
  state.object_id = 0xC0FFEEu;
  std::vector<std::uint32_t> in_order(setups.size());
  for (std::size_t i = 0; i < in_order.size(); ++i) in_order[i] = std::uint32_t(i);
  const std::vector<TriangleList> lists = cutIntoLists(setups, in_order);
  for (int ty = 0; ty < framebuffer.tileRows(); ++ty) {
    for (int tx = 0; tx < framebuffer.tileColumns(); ++tx) {
      const PixelRect tile = framebuffer.tileRect(tx, ty);
      if (path == Path::kDispatched && options.layout.aovs) {
        rasterizeTriangleLists(lists.data(), lists.size(), state, prepareTile(tile, framebuffer));
        continue;
      }
      if (path == Path::kDispatched) {
        TileBuffer buffer;
        const std::size_t first_visit = lists.size() / 2;
        for (const auto& [begin, count] : {std::pair{std::size_t(0), first_visit},
                                           std::pair{first_visit, lists.size() - first_visit}}) {
          rasterizeTriangleLists(lists.data() + begin, count, state, {tile, framebuffer.loadTile(tile, buffer)});
          framebuffer.storeTile(tile, buffer);
        }
        continue;
      }
      for (const TriangleSetup& setup : setups) raster_detail::rasterizeTrianglePortable(setup, state, tile, framebuffer);
    }
  }
  return framebuffer;
}

std::size_t drawnPixels(const Framebuffer& framebuffer) {
  std::size_t drawn = 0;
  for (std::uint32_t depth : framebuffer.depth()) drawn += depth != kDepthMax;
  return drawn;
}

void expectSameBytes(const Framebuffer& fast, const Framebuffer& scalar, const Options& options);

void expectFastPathMatchesScalar(const Options& options, std::uint32_t seed) {
  std::deque<TriangleSetupExtras> extras;
  const std::vector<TriangleSetup> setups = randomSetups(options, seed, extras);
  expectSameBytes(draw(setups, options, Path::kDispatched), draw(setups, options, Path::kPortable), options);
}

void expectSameBytes(const Framebuffer& fast, const Framebuffer& scalar, const Options& options) {
  EXPECT_TRUE(sameBytes(fast.color(), scalar.color()));
  EXPECT_TRUE(sameBytes(fast.depth(), scalar.depth()));
  if (options.layout.aovs) {
    EXPECT_TRUE(sameBytes(fast.aovs().eye_normal, scalar.aovs().eye_normal));
    EXPECT_TRUE(sameBytes(fast.aovs().eye_position, scalar.aovs().eye_position));
    EXPECT_TRUE(sameBytes(fast.aovs().uv, scalar.aovs().uv));
    EXPECT_TRUE(sameBytes(fast.aovs().object_id, scalar.aovs().object_id));
    EXPECT_TRUE(sameBytes(fast.aovs().primitive_id, scalar.aovs().primitive_id));
  }
  // Without a depth test, depth stays at the clear value: count colour changes instead.
  if (options.depth_test) {
    EXPECT_GT(drawnPixels(fast), std::size_t(options.width) * options.height / 10);  // not vacuous
  }
}

TEST_P(RasterizerKernel, SmallTrianglesMatchScalar) { expectFastPathMatchesScalar(Options{}, 1); }

TEST_P(RasterizerKernel, SubPixelTrianglesMatchScalar) {
  Options options;
  options.min_size = 0.1f;
  options.max_size = 1.5f;
  options.count = 20000;
  expectFastPathMatchesScalar(options, 2);
}

// Triangles around the tile corners of a framebuffer about 4.7 x 3.1 tiles, scaled with
// the tile size (300 x 200 pixels and triangles up to 20 pixels for 64-pixel tiles).
Options tileBorderOptions() {
  static_assert(kTileSize % 64 == 0, "the scale below assumes tiles of a multiple of 64 pixels");
  const int scale = kTileSize / 64;
  Options options;
  options.width = 300 * scale;
  options.height = 200 * scale;
  options.centre_snap = float(kTileSize);
  options.max_size = 20.0f * float(scale);
  return options;
}

TEST_P(RasterizerKernel, TrianglesOnTileBordersMatchScalar) { expectFastPathMatchesScalar(tileBorderOptions(), 3); }

// Narrow triangles (the 4 x 2 and 4 x 4 block paths) on the last rows and columns of a
// framebuffer whose height is odd (a block's second row may lie past the bottom); many
// small triangles, so every edge row and column is reached.
TEST_P(RasterizerKernel, NarrowTrianglesAtTheFramebufferEdgesMatchScalar) {
  Options options;
  options.width = kTileSize;
  options.height = kTileSize + 3;
  options.min_size = 0.3f;
  options.max_size = 3.0f;
  options.count = 3000;
  options.layout.separate_specular = true;
  expectFastPathMatchesScalar(options, 13);
}

TEST_P(RasterizerKernel, MediumTrianglesSpanningTilesMatchScalar) {
  Options options;
  options.width = 333;  // not a multiple of the tile size or of 8
  options.height = 141;
  options.min_size = 10.0f;
  options.max_size = 90.0f;
  options.count = 300;
  expectFastPathMatchesScalar(options, 4);
}

// Vertices far outside the viewport: edge values need 64 bits over most tiles, so the
// rasterizer must fall back (per rectangle) where int32 does not hold them.
TEST_P(RasterizerKernel, HugeTrianglesWithEdgesBeyondInt32MatchScalar) {
  Options options;
  options.width = 256;
  options.height = 192;
  options.reach = 6000.0f;
  options.count = 60;
  expectFastPathMatchesScalar(options, 5);
}

TEST_P(RasterizerKernel, DepthTestOffMatchesScalar) {
  Options options;
  options.depth_test = false;
  expectFastPathMatchesScalar(options, 6);
}

TEST_P(RasterizerKernel, FlatShadingMatchesScalar) {
  Options options;
  options.layout.flat = true;
  expectFastPathMatchesScalar(options, 7);
}

// A float x near `target` / scale whose product x * scale is exactly `target` (a tie
// when target is an odd multiple of 0.5), or the nearest one tried.
float factorGiving(float target, float scale) {
  float x = target / scale;
  for (int step = 0; step < 64 && x * scale != target; ++step) {
    x = std::nextafter(x, x * scale < target ? 2.0f : -2.0f);
  }
  return x;
}

// The 8- and 24-bit conversions where rounding and clamping decide: colours and depths
// whose scaled value is a tie (n + 0.5: to even), around 2^23 (where the kernel's
// conversion changes method), 0, 1, beyond [0, 1] and NaN, as flat colours and
// constant depth planes, against the portable path.
TEST_P(RasterizerKernel, ConversionTiesAndClampsMatchScalar) {
  Options options;
  options.layout.flat = true;
  options.layout.separate_specular = true;
  options.min_size = 2.0f;
  options.max_size = 12.0f;
  options.count = 2000;
  std::vector<float> colours = {0.0f, -0.0f, 1.0f, 2.0f, -1.0f, std::nanf(""), 1e-30f, 0.99999994f};
  for (int n = 0; n < 255; ++n) colours.push_back(factorGiving(float(n) + 0.5f, 255.0f));
  std::vector<float> depths = {0.0f, 1.0f, 1.5f, -0.5f, std::nanf(""), 0.99999994f};
  for (const float scaled : {0.5f, 1.5f, 8388606.5f, 8388607.5f, 8388607.0f, 8388608.0f, 8388609.0f,
                             4194304.5f, 6000000.5f, 16777214.0f}) {
    depths.push_back(factorGiving(scaled, 16777215.0f));
  }
  std::deque<TriangleSetupExtras> extras;
  std::vector<TriangleSetup> setups = randomSetups(options, 15, extras);
  for (std::size_t i = 0; i < setups.size(); ++i) {
    TriangleSetup& setup = setups[i];
    for (int k = 0; k < kColorPlanes; ++k) {
      setup.color[k].a0 = colours[(i * 4 + std::size_t(k)) % colours.size()];
      // The specular half adds 0 or a second tie, so sums are exercised too.
      setup.extras->secondary[k].a0 = i % 3 == 0 ? 0.0f : colours[(i * 7 + std::size_t(k + 4)) % colours.size()];
    }
    setup.z = AttributePlane{depths[i % depths.size()], 0.0f, 0.0f};
  }
  const Framebuffer fast = draw(setups, options, Path::kDispatched);
  const Framebuffer portable = draw(setups, options, Path::kPortable);
  expectSameBytes(fast, portable, options);
}

// What the kernel's unit-alpha shading rests on, for every float p: the portable
// colorToUnorm8(p * (1 / p)) is 255 where p is finite and not zero, else 0.
TEST(UnitAlpha, EveryFloatTimesItsReciprocalConvertsTo255OrZero) {
  std::atomic<std::uint64_t> wrong{0};
  tbb::parallel_for(std::uint32_t(0), std::uint32_t(1) << 16, [&](std::uint32_t high) {
    std::uint64_t wrong_here = 0;
    for (std::uint32_t low = 0; low < (std::uint32_t(1) << 16); ++low) {
      const std::uint32_t bits = high << 16 | low;
      float p;
      std::memcpy(&p, &bits, sizeof p);
      const float w = 1.0f / p;
      const std::uint8_t expected = std::isfinite(p) && p != 0.0f ? 255 : 0;
      wrong_here += colorToUnorm8(p * w) != expected;
    }
    wrong += wrong_here;
  });
  EXPECT_EQ(wrong.load(), 0u);
}

// Vertex alphas of 1, whose alpha plane is the 1 / w plane bit for bit, which the kernel
// shades without evaluating it: with ordinary planes, and with planes set to zero
// (either sign), infinities, NaN, subnormals, the largest floats and gradients that reach
// exactly zero at pixel centres, where alpha is 0, against the portable path.
TEST_P(RasterizerKernel, UnitAlphaMatchesScalar) {
  Options options;
  options.unit_alpha = true;
  options.min_size = 2.0f;
  options.max_size = 12.0f;
  options.count = 2000;
  std::deque<TriangleSetupExtras> extras;
  std::vector<TriangleSetup> setups = randomSetups(options, 16, extras);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<AttributePlane> special = {
      {0.0f, 0.0f, 0.0f},    {-0.0f, 0.0f, 0.0f},   {inf, 0.0f, 0.0f},   {-inf, 0.0f, 0.0f},
      {std::nanf(""), 0.0f, 0.0f}, {1e-40f, 0.0f, 0.0f}, {-1e-40f, 0.0f, 0.0f}, {0x1p-126f, 0.0f, 0.0f},
      {std::numeric_limits<float>::max(), 0.0f, 0.0f},  {-50.0f, 1.0f, 0.0f},  {-40.0f, 0.0f, 1.0f},
      {-90.0f, 1.0f, 1.0f},  {1e-39f, 1e-40f, -1e-40f}, {3e38f, 3e38f, 0.0f}};
  for (std::size_t i = 0; i < setups.size(); ++i) {
    TriangleSetup& setup = setups[i];
    ASSERT_EQ(std::memcmp(&setup.color[3], &setup.one_over_w, sizeof(AttributePlane)), 0);
    if (i % 3 == 0) setup.one_over_w = setup.color[3] = special[i / 3 % special.size()];
  }
  expectSameBytes(draw(setups, options, Path::kDispatched), draw(setups, options, Path::kPortable), options);
}

TEST_P(RasterizerKernel, SeparateSpecularMatchesScalar) {
  Options options;
  options.layout.separate_specular = true;
  expectFastPathMatchesScalar(options, 8);
  options.layout.flat = true;
  expectFastPathMatchesScalar(options, 9);
}

TEST_P(RasterizerKernel, AovsOnMatchScalar) {
  Options options;
  options.layout.aovs = true;
  options.layout.separate_specular = true;
  expectFastPathMatchesScalar(options, 10);
  options.layout.separate_specular = false;
  options.layout.flat = true;
  options.depth_test = false;
  expectFastPathMatchesScalar(options, 11);
}

// Every layout runs the kernel: on a SIMD target rasterizeRectSimd draws a triangle of
// each layout (and does not hand it back to the portable loop).
TEST_P(RasterizerKernel, EveryLayoutRunsTheKernel) {
  for (int bits = 0; bits < 16; ++bits) {
    Options options;
    options.layout.separate_specular = bits & 1;
    options.layout.two_sided = bits & 2;
    options.layout.flat = bits & 4;
    options.layout.aovs = bits & 8;
    options.count = 1;
    std::deque<TriangleSetupExtras> extras;
    const TriangleSetup setup = randomSetups(options, 12, extras).front();
    Framebuffer framebuffer(options.width, options.height);
    if (options.layout.aovs) framebuffer.enableAovs();
    framebuffer.clear(glm::vec4(0.0f));
    FragmentState state;
    state.layout = options.layout;
    const PixelRect rect{setup.x_min, setup.y_min, setup.x_max + 1, setup.y_max + 1};
    EXPECT_TRUE(raster_detail::rasterizeRectSimd(setup, state, rect, framebuffer.prepareRect(rect))) << bits;
  }
}

// The set-up's bound: when it says the edges fit int32, every value the eight-pixel loop
// computes over the bounds (x up to x_max + 7) does, checked pixel by pixel in 64 bits.
TEST(RasterizerSetupBound, SetupInt32BoundHoldsAtEveryPixel) {
  for (const float reach : {0.0f, 40.0f, 400.0f, 3000.0f}) {
    Options options;
    options.reach = reach;
    options.min_size = 0.5f;
    options.max_size = 40.0f;
    options.count = 200;
    int flagged = 0;
    std::deque<TriangleSetupExtras> extras;
    for (const TriangleSetup& setup : randomSetups(options, 11, extras)) {
      if (!setup.edges_fit_int32) continue;
      ++flagged;
      for (const EdgeFunction& e : setup.edges) {
        ASSERT_LE(std::abs(e.step_x) * 8, INT32_MAX);
        for (int y = setup.y_min; y <= setup.y_max; ++y) {
          for (int x = setup.x_min; x <= setup.x_max + 7; ++x) {
            const std::int64_t v = e.c + e.step_x * x + e.step_y * y;
            ASSERT_TRUE(v <= INT32_MAX && v >= -INT32_MAX) << "reach " << reach;
          }
        }
      }
    }
    if (reach == 0.0f) {
      EXPECT_EQ(flagged, options.count);
    }
  }
}

// With the flag cleared the rasterizer checks each rectangle itself: same bytes.
TEST_P(RasterizerKernel, PerRectangleFitCheckGivesTheSameBytes) {
  Options options;
  options.max_size = 30.0f;
  std::deque<TriangleSetupExtras> extras;
  std::vector<TriangleSetup> setups = randomSetups(options, 12, extras);
  std::vector<TriangleSetup> unflagged_setups = setups;
  for (TriangleSetup& setup : unflagged_setups) setup.edges_fit_int32 = false;
  const Framebuffer flagged = draw(setups, options, Path::kDispatched);
  const Framebuffer unflagged = draw(unflagged_setups, options, Path::kDispatched);
  EXPECT_TRUE(sameBytes(flagged.color(), unflagged.color()));
  EXPECT_TRUE(sameBytes(flagged.depth(), unflagged.depth()));
}

// Per triangle, on tiles prepared once, and through the framebuffer per triangle, against
// each tile's list in one call: the same bytes.
TEST_P(RasterizerKernel, PreparedTilesGiveTheSameBytes) {
  const Options options = tileBorderOptions();
  std::deque<TriangleSetupExtras> extras;
  const std::vector<TriangleSetup> setups = randomSetups(options, 14, extras);
  Framebuffer prepared(options.width, options.height);
  prepared.clear(glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  FragmentState state;
  state.layout = options.layout;
  for (int ty = 0; ty < prepared.tileRows(); ++ty) {
    for (int tx = 0; tx < prepared.tileColumns(); ++tx) {
      const PixelRect rect = prepared.tileRect(tx, ty);
      // Only tiles some triangle's bounds meet, as the pipeline bins them.
      bool binned = false;
      for (const TriangleSetup& setup : setups) {
        binned = binned || (setup.x_min < rect.x1 && setup.x_max >= rect.x0 && setup.y_min < rect.y1 &&
                            setup.y_max >= rect.y0);
      }
      if (!binned) continue;
      const PreparedTile tile = prepareTile(rect, prepared);
      for (const TriangleSetup& setup : setups) rasterizeTriangle(setup, state, tile);
    }
  }
  Framebuffer unprepared(options.width, options.height);
  unprepared.clear(glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  for (int ty = 0; ty < unprepared.tileRows(); ++ty) {
    for (int tx = 0; tx < unprepared.tileColumns(); ++tx) {
      for (const TriangleSetup& setup : setups) rasterizeTriangle(setup, state, unprepared.tileRect(tx, ty), unprepared);
    }
  }
  const Framebuffer lists = draw(setups, options, Path::kDispatched);
  EXPECT_TRUE(sameBytes(prepared.color(), lists.color()));
  EXPECT_TRUE(sameBytes(prepared.depth(), lists.depth()));
  EXPECT_TRUE(sameBytes(unprepared.color(), lists.color()));
  EXPECT_TRUE(sameBytes(unprepared.depth(), lists.depth()));
  EXPECT_GT(drawnPixels(prepared), std::size_t(options.width) * options.height / 10);
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(RasterizerKernel);

}  // namespace
}  // namespace ffraster
