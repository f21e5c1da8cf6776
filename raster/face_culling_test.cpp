// Tests of culling before lighting: the SIMD kernel on every Highway target (four to
// sixteen triangles at a time) keeps exactly the triangles the scalar test keeps, in
// primitive order, for every cull mode and winding, on small, sub-pixel, degenerate, huge,
// clipped and invalid input. A target this CPU lacks, or one without a kernel, is skipped.
#include <raster/face_culling.h>
#include <raster/simd_targets_test_util.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <vector>

namespace ffraster {
namespace {

constexpr int kBlockBits = 4;

struct Scene {
  std::vector<CullVertex> vertices;      // by slot: blocks stored in reverse order, or in order
  std::vector<std::uint32_t> block_slot;
  std::vector<std::uint32_t> indices;
  std::int64_t contiguous_base = -1;     // set for a scene whose blocks are in order
  CullInput input() const {
    return {indices.data(), block_slot.data(), kBlockBits, vertices.data(), contiguous_base};
  }
};

CullVertex flagged(std::uint32_t flags) { return {kFlagged + std::int32_t(flags), 0}; }

// Vertices of every size class: clustered within a few pixels (dense meshes), slivers, spread
// over the viewport, on the sample grid, beyond 2^14 subpixels apart, outside the frustum, or not a number.
// With first_block > 0, the indices start at block first_block and the blocks are stored
// in order from slot 0 (one run: contiguous_base is set).
Scene randomScene(std::mt19937& random, int width, int height, std::size_t triangles,
                  std::uint32_t first_block = 0) {
  Scene scene;
  const std::size_t vertex_count = 3 * triangles;
  const std::size_t blocks = (vertex_count >> kBlockBits) + 1;
  const std::uint32_t first_index = first_block << kBlockBits;
  scene.block_slot.assign(first_block + blocks, ~std::uint32_t(0));
  for (std::size_t b = 0; b < blocks; ++b) {
    scene.block_slot[first_block + b] = std::uint32_t(first_block > 0 ? b : blocks - 1 - b);
  }
  if (first_block > 0) scene.contiguous_base = std::int64_t(first_index);
  scene.vertices.resize(blocks << kBlockBits);
  std::uniform_int_distribution<int> kind(0, 99), jitter(-3 * 256, 3 * 256);
  std::uniform_int_distribution<int> long_side(-8 * 256, 8 * 256), short_side(-256, 256);
  std::uniform_int_distribution<int> anywhere_x(-128, width * 256), anywhere_y(-128, height * 256);
  for (std::size_t t = 0; t < triangles; ++t) {
    const int cx = anywhere_x(random), cy = anywhere_y(random);
    const int k = kind(random);
    for (int corner = 0; corner < 3; ++corner) {
      CullVertex v;
      if (k < 35) {
        v.x = cx + jitter(random);
        v.y = cy + jitter(random);
      } else if (k < 45) {  // slivers up to 16 pixels long and one or two wide, both ways
        const int along = long_side(random), across = short_side(random);
        v.x = cx + (t % 2 ? along : across);
        v.y = cy + (t % 2 ? across : along);
      } else if (k < 70) {  // on the sample grid: edges through samples, axis-aligned edges
        v.x = (cx + jitter(random)) / 256 * 256;
        v.y = (cy + jitter(random)) / 256 * 256;
      } else if (k < 90) {
        v.x = anywhere_x(random);
        v.y = anywhere_y(random);
      } else if (k < 94) {
        v.x = cx + (corner == 1 ? 0 : (corner == 0 ? 256 : 512));  // collinear: zero area
        v.y = cy;
      } else if (k < 97) {
        v = corner < 2 ? flagged(clip_plane::kLeft) : CullVertex{cx, cy};  // to be clipped
      } else if (k < 99) {
        v = flagged(clip_plane::kNear | (corner == 0 ? clip_plane::kTop : 0u));  // wholly outside
      } else {
        v = corner == 2 ? flagged(kSnapInvalid) : CullVertex{cx, cy};
      }
      const std::uint32_t index = first_index + std::uint32_t(3 * t + corner);
      const std::uint32_t slot = scene.block_slot[index >> kBlockBits];
      scene.vertices[(std::size_t(slot) << kBlockBits) + (index & ((1u << kBlockBits) - 1))] = v;
      scene.indices.push_back(index);
    }
  }
  return scene;
}

std::vector<std::uint32_t> scalarSurvivors(const SetupContext& context, const Scene& scene) {
  std::vector<std::uint32_t> kept;
  const std::size_t triangles = scene.indices.size() / 3;
  for (std::size_t t = 0; t < triangles; ++t) {
    const auto at = [&](int corner) {
      const std::uint32_t index = scene.indices[3 * t + corner];
      const std::size_t slot = scene.block_slot[index >> kBlockBits];
      return scene.vertices[(slot << kBlockBits) + (index & ((1u << kBlockBits) - 1))];
    };
    if (triangleMayProduceFragments(context, at(0), at(1), at(2))) kept.push_back(std::uint32_t(t));
  }
  return kept;
}

// A 97 x 61 viewport (neither dimension a multiple of anything) with these culling rules.
SetupContext cullingContext(CullMode mode, FrontFace face) {
  SetupContext context;
  context.width = 97;
  context.height = 61;
  context.raster.cull_mode = mode;
  context.raster.front_face = face;
  return context;
}

std::vector<std::uint32_t> survivorsOf(const SetupContext& context, const Scene& scene, std::size_t first,
                                       std::size_t end) {
  std::vector<std::uint32_t> kept;
  cullTriangles(context, scene.input(), first, end, kept);
  return kept;
}

class CullingKernel : public PerSimdTarget {};

// The kernel on this target against the scalar decision.
TEST_P(CullingKernel, KeepsWhatTheScalarTestKeeps) {
  std::mt19937 random(20261213);
  for (CullMode mode : {CullMode::kNone, CullMode::kBack, CullMode::kFront, CullMode::kFrontAndBack}) {
    for (FrontFace face : {FrontFace::kCcw, FrontFace::kCw}) {
      const SetupContext context = cullingContext(mode, face);
      for (std::uint32_t first_block : {0u, 37u}) {  // the block table, then one run without it
        const Scene scene = randomScene(random, context.width, context.height, 20011, first_block);
        const std::vector<std::uint32_t> expected = scalarSurvivors(context, scene);
        // Culling both faces keeps only triangles to clip.
        EXPECT_GT(expected.size(), mode == CullMode::kFrontAndBack ? 100u : 3000u);
        EXPECT_EQ(survivorsOf(context, scene, 0, scene.indices.size() / 3), expected);
        // Ranges not a multiple of the group size, at odd offsets: the tails take the scalar test.
        std::vector<std::uint32_t> pieces;
        for (std::size_t begin = 0; begin < 20011; begin += 4093) {
          const std::vector<std::uint32_t> piece = survivorsOf(context, scene, begin, std::min<std::size_t>(begin + 4093, 20011));
          pieces.insert(pieces.end(), piece.begin(), piece.end());
        }
        EXPECT_EQ(pieces, expected);
      }
    }
  }
}

// With CullInput::needed, the kernel on this target (and the scalar test for the tails)
// flags exactly the slots of the survivors' vertices.
TEST_P(CullingKernel, MarksTheVerticesOfEverySurvivorAndNoOther) {
  std::mt19937 random(20261221);
  const SetupContext context = cullingContext(CullMode::kBack, FrontFace::kCcw);
  for (std::uint32_t first_block : {0u, 37u}) {
    const Scene scene = randomScene(random, context.width, context.height, 20011, first_block);
    const std::vector<std::uint32_t> expected = scalarSurvivors(context, scene);
    std::vector<std::uint8_t> expected_marks(scene.vertices.size(), 0);
    for (std::uint32_t t : expected) {
      for (int k = 0; k < 3; ++k) {
        expected_marks[vertexSlot(scene.block_slot.data(), kBlockBits, scene.contiguous_base,
                                  scene.indices[3 * std::size_t(t) + std::size_t(k)])] = 1;
      }
    }
    std::vector<std::uint8_t> marks(scene.vertices.size(), 0);
    CullInput input = scene.input();
    input.needed = marks.data();
    std::vector<std::uint32_t> kept;
    for (std::size_t begin = 0; begin < 20011; begin += 4093) {  // tails too
      cullTriangles(context, input, begin, std::min<std::size_t>(begin + 4093, 20011), kept);
    }
    EXPECT_EQ(kept, expected);
    EXPECT_EQ(marks, expected_marks);
    EXPECT_GT(std::count(marks.begin(), marks.end(), std::uint8_t(1)), 1000);
  }
}

TEST(FaceCulling, DispatchedPathKeepsWhatTheScalarTestKeeps) {
  std::mt19937 random(20261212);
  for (CullMode mode : {CullMode::kNone, CullMode::kBack, CullMode::kFront, CullMode::kFrontAndBack}) {
    for (FrontFace face : {FrontFace::kCcw, FrontFace::kCw}) {
      const SetupContext context = cullingContext(mode, face);
      const Scene scene = randomScene(random, context.width, context.height, 20003);
      std::vector<std::uint32_t> kept;
      cullTriangles(context, scene.input(), 0, scene.indices.size() / 3, kept);
      EXPECT_EQ(kept, scalarSurvivors(context, scene));
      if (mode == CullMode::kNone) {
        EXPECT_GT(kept.size(), 5000u);
      }
    }
  }
}

// Blocks in one run: the lookups without the table keep what the table's lookups keep.
TEST_P(CullingKernel, ContiguousBlocksKeepWhatTheTableKeeps) {
  std::mt19937 random(7);
  SetupContext context;
  context.width = 97;
  context.height = 61;
  context.raster.cull_mode = CullMode::kBack;
  Scene scene = randomScene(random, context.width, context.height, 20003, 37);
  std::vector<std::uint32_t> without_table, with_table;
  cullTriangles(context, scene.input(), 0, scene.indices.size() / 3, without_table);
  scene.contiguous_base = -1;
  cullTriangles(context, scene.input(), 0, scene.indices.size() / 3, with_table);
  EXPECT_EQ(without_table, with_table);
  EXPECT_EQ(without_table, scalarSurvivors(context, scene));
  EXPECT_GT(without_table.size(), 3000u);
}

TEST(FaceCulling, FlagsSurviveTheEightByteRecord) {
  const CullVertex outside = makeCullVertex(clip_plane::kNear | clip_plane::kLeft, glm::vec4(0.0f));
  EXPECT_EQ(outside.flags(), clip_plane::kNear | clip_plane::kLeft);
  const CullVertex not_a_number = makeCullVertex(0, glm::vec4(NAN, 1.0f, 0.5f, 1.0f));
  EXPECT_EQ(not_a_number.flags(), kSnapInvalid);
  const CullVertex inside = makeCullVertex(0, glm::vec4(0.0f, 2.0f, 0.5f, 1.0f));  // snaps to -128
  EXPECT_EQ(inside.flags(), 0u);
  EXPECT_EQ(inside.x, -128);
  EXPECT_EQ(inside.y, 384);
}

// Clip coordinates that probe every branch of the clip mask and the snap: on the planes,
// beyond them, w = 0, NaN, infinities, denormals, huge values, and windows on half-subpixel
// ties (x / w landing where (window - 0.5) * 256 is exactly k + 0.5).
std::vector<glm::vec4> awkwardClipPositions(std::mt19937& random) {
  std::vector<glm::vec4> clip;
  std::uniform_real_distribution<float> unit(-1.2f, 1.2f), weight(-0.5f, 4.0f);
  const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, NAN, INFINITY, -INFINITY, 1e-40f, 3e38f, -3e38f, 1e9f};
  for (int i = 0; i < 20000; ++i) {
    const float w = weight(random);
    glm::vec4 c(unit(random) * w, unit(random) * w, unit(random) * w, w);
    if (i % 7 == 0) c[i % 4] = specials[(i / 7) % std::size(specials)];
    if (i % 11 == 0) c.x = c.w;  // exactly on the right plane
    if (i % 13 == 0) c = glm::vec4(0.0f);  // inside, w = 0: window is not a number
    if (i % 17 == 0) {  // a subpixel tie: window x = 0.5 + (k + 0.5) / 256 with w = 1
      c = glm::vec4((0.5f + (float(i % 3000) + 0.5f) / 256.0f) / 48.0f - 1.0f, 0.25f, 0.0f, 1.0f);
    }
    clip.push_back(c);
  }
  return clip;
}

TEST_P(CullingKernel, VertexRecordsMatchTheScalarRecords) {
  std::mt19937 random(99);
  const std::vector<glm::vec4> clip = awkwardClipPositions(random);
  const Viewport viewport{96, 61};
  std::vector<CullVertex> fast(clip.size());
  cullVertices(clip.data(), clip.size(), viewport, fast.data());
  int flagged = 0, inside = 0;
  for (std::size_t k = 0; k < clip.size(); ++k) {
    const std::uint32_t mask = computeClipMask(clip[k]);
    const CullVertex expected = makeCullVertex(mask, mask == 0 ? viewport.toWindow(clip[k]) : glm::vec4(0.0f));
    ASSERT_EQ(fast[k].x, expected.x) << k;
    ASSERT_EQ(fast[k].y, expected.y) << k;
    (expected.flagged() ? flagged : inside) += 1;
  }
  EXPECT_GT(flagged, 1000);
  EXPECT_GT(inside, 1000);
}

TEST(FaceCulling, SubrangesAppendInPrimitiveOrder) {
  std::mt19937 random(7);
  SetupContext context;
  context.width = 64;
  context.height = 64;
  const Scene scene = randomScene(random, context.width, context.height, 1001);
  std::vector<std::uint32_t> pieces;
  for (std::size_t first = 0; first < 1001; first += 13) {
    cullTriangles(context, scene.input(), first, std::min<std::size_t>(first + 13, 1001), pieces);
  }
  EXPECT_EQ(pieces, scalarSurvivors(context, scene));
}

// A sliver whose bounds hold two samples it misses, next to a triangle that covers one.
TEST(FaceCulling, DropsTrianglesThatMissTheirOnlySample) {
  Scene scene;
  scene.block_slot = {0};
  // Samples (2, 1) and (2, 2) sit at (512, 256) and (512, 512) in snapped coordinates; the
  // sliver spans y in [370, 412] at x = 512.
  const CullVertex misses[3] = {{300, 200}, {700, 600}, {700, 520}};
  const CullVertex covers[3] = {{500, 500}, {500, 560}, {560, 500}};
  for (const CullVertex& v : misses) scene.vertices.push_back(v);
  for (const CullVertex& v : covers) scene.vertices.push_back(v);
  scene.vertices.resize(1 << kBlockBits);
  scene.indices = {0, 1, 2, 3, 4, 5};
  SetupContext context;
  context.width = 8;
  context.height = 8;
  std::vector<std::uint32_t> kept;
  cullTriangles(context, scene.input(), 0, 2, kept);
  EXPECT_EQ(kept, scalarSurvivors(context, scene));
  EXPECT_EQ(kept, std::vector<std::uint32_t>{1});
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(CullingKernel);

}  // namespace
}  // namespace ffraster
