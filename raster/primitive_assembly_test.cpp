// Primitive assembly with a layout whose set-ups have extras (separate specular): every
// set-up a chunk holds, clipped pieces included, must point to its own extras and carry
// exactly the planes setupTriangle gives the same triangle (or the same clipped piece)
// on its own. The chunk is fresh and its triangles are first 170 that clipping cuts into
// three pieces each, then 130 inside: the extras array outgrows its reserve (308) while
// the pieces are set up, and with libstdc++'s doubling again at record 616, in the middle
// of a group of eight inside triangles (fails if a group's extras are made room for one at
// a time: records 614 and 615 then lose their planes).
#include <raster/batch_vertices.h>
#include <raster/binning.h>
#include <raster/clipping.h>
#include <raster/framebuffer.h>
#include <raster/primitive_assembly.h>
#include <raster/triangle_setup.h>
#include <raster/vertex_stage.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace ffraster {
namespace {

constexpr int kClipped = 170, kInside = 130;

PipelineState separateSpecularState() {
  PipelineState state;  // identity transforms: clip = (x, y, z, 1)
  Light& light = state.lighting.lights[0];
  light.enabled = true;
  light.diffuse = light.specular = glm::vec4(1.0f);
  light.eye_position = glm::vec4(0.3f, 0.2f, 5.0f, 1.0f);
  state.lighting.front_material.specular = glm::vec4(0.5f, 0.4f, 0.3f, 1.0f);
  state.lighting.front_material.shininess = 10.0f;
  state.lighting.model.color_control = ColorControl::kSeparateSpecularColor;
  return state;
}

// Triangle t: the first kClipped have a vertex past the near plane (z < -1) and one past
// the left plane (x < -1), so clipping leaves a pentagon; the others lie inside.
void addTriangle(int t, std::vector<glm::vec3>& positions) {
  const float d = 0.001f * float(t);
  if (t < kClipped) {
    positions.insert(positions.end(), {{0.9f, 0.5f + d, -1.5f}, {-3.0f, -0.5f, 0.5f}, {0.6f, -0.6f + d, 0.2f}});
  } else {
    positions.insert(positions.end(), {{-0.5f + d, -0.5f, 0.0f}, {0.5f, -0.5f + d, 0.1f}, {0.0f, 0.5f, -0.1f}});
  }
}

bool samePlanes(const TriangleSetup& a, const TriangleSetup& b) {
  return std::memcmp(&a.z, &b.z, sizeof(AttributePlane) * (2 + kColorPlanes)) == 0 &&
         std::memcmp(a.extras->secondary, b.extras->secondary, sizeof a.extras->secondary) == 0;
}

TEST(PrimitiveAssembly, EverySetUpHasItsOwnExtrasAsSetUpAlone) {
  const PipelineState state = separateSpecularState();
  std::vector<glm::vec3> positions;
  for (int t = 0; t < kClipped + kInside; ++t) addTriangle(t, positions);
  const std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  std::vector<std::uint32_t> indices(positions.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = std::uint32_t(i);
  const FixedFunctionVertexShader shader(state, {positions.data(), normals.data(), nullptr, positions.size()});

  Framebuffer framebuffer(256, 256);
  const Viewport viewport{framebuffer.width(), framebuffer.height()};
  SetupContext setup;
  setup.raster = state.raster;
  setup.width = framebuffer.width();
  setup.height = framebuffer.height();
  setup.layout.separate_specular = true;
  ASSERT_TRUE(needsSetupExtras(setup.layout));
  BatchVertexBuffers buffers;
  BatchVertices vertices(shader, viewport, setup.layout, buffers);
  const std::size_t triangles = indices.size() / 3;
  vertices.transform(indices.data(), triangles);
  ChunkSet chunks;  // fresh: its arrays have no capacity from earlier draws
  cullChunks(setup, vertices, indices.data(), triangles, chunks);
  vertices.shadeNeeded();
  const TileGrid grid(framebuffer);
  setUpAndBinChunks(setup, vertices, viewport, indices.data(), grid, chunks);
  ASSERT_EQ(chunks.count, 1u);
  const ChunkBins& chunk = chunks[0];
  ASSERT_EQ(chunk.setup_count, std::size_t(3 * kClipped + kInside)) << "each clipped triangle: three pieces";

  std::size_t record = 0;
  auto expectNext = [&](const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
                        const RasterVertex& provoking) {
    TriangleSetupExtras extras;
    TriangleSetup alone;
    alone.extras = &extras;
    ASSERT_TRUE(setupTriangle(setup, a, b, c, provoking, alone));
    ASSERT_LT(record, chunk.setup_count);
    const TriangleSetup& drawn = chunk.setups[record];
    EXPECT_EQ(drawn.extras, &chunk.extras[record]) << "record " << record;
    EXPECT_TRUE(samePlanes(drawn, alone)) << "record " << record;
    ++record;
  };
  for (std::size_t t = 0; t < triangles; ++t) {
    const RasterVertex& a = vertices.vertex(indices[3 * t]);
    const RasterVertex& b = vertices.vertex(indices[3 * t + 1]);
    const RasterVertex& c = vertices.vertex(indices[3 * t + 2]);
    if (t >= std::size_t(kClipped)) {
      expectNext(a, b, c, c);
      continue;
    }
    ClippedPolygon polygon;
    clipTriangle(a, b, c, viewport, polygon);
    ASSERT_EQ(polygon.count, 5) << "triangle " << t;
    for (int i = 2; i < polygon.count; ++i) expectNext(polygon.vertices[i - 1], polygon.vertices[i], polygon.vertices[0], c);
  }
  EXPECT_EQ(record, chunk.setup_count);
}

// A survivor that set-up refuses (culling never hands one over, but primitive assembly
// must not depend on it): a back-facing copy of a survivor, slipped into the survivors in
// the middle of a group of eight. The records are then the other survivors', in order,
// with no gap, each as set up alone and binned under its own index; in the common layout
// (the SIMD group kernel) and with extras.
void expectRefusedSurvivorLeavesNoGap(bool separate_specular) {
  const PipelineState state = separateSpecularState();
  std::vector<glm::vec3> positions;
  for (int t = 0; t < 16; ++t) addTriangle(kClipped + t, positions);
  const std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  std::vector<std::uint32_t> indices(positions.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = std::uint32_t(i);
  indices.insert(indices.end(), {indices[10], indices[9], indices[11]});  // triangle 3 reversed: back-facing
  const FixedFunctionVertexShader shader(state, {positions.data(), normals.data(), nullptr, positions.size()});
  Framebuffer framebuffer(256, 256);
  const Viewport viewport{framebuffer.width(), framebuffer.height()};
  SetupContext setup;
  setup.raster = state.raster;
  setup.raster.cull_mode = CullMode::kBack;
  setup.width = framebuffer.width();
  setup.height = framebuffer.height();
  setup.layout.separate_specular = separate_specular;
  BatchVertexBuffers buffers;
  BatchVertices vertices(shader, viewport, setup.layout, buffers);
  const std::size_t triangles = indices.size() / 3;
  vertices.transform(indices.data(), triangles);
  ChunkSet chunks;
  cullChunks(setup, vertices, indices.data(), triangles, chunks);
  std::vector<std::uint32_t>& survivors = chunks[0].survivors;
  ASSERT_EQ(survivors.size(), 16u) << "the reversed copy is culled";
  survivors.insert(survivors.begin() + 4, 16);  // fifth of the first group of eight
  vertices.shadeNeeded();
  const TileGrid grid(framebuffer);
  setUpAndBinChunks(setup, vertices, viewport, indices.data(), grid, chunks);
  const ChunkBins& chunk = chunks[0];
  ASSERT_EQ(chunk.setup_count, 16u);
  std::vector<int> binned(16, 0);
  for (const std::vector<std::uint32_t>& list : chunk.tile_lists) {
    for (std::uint32_t index : list) ++binned.at(index);
  }
  for (std::size_t t = 0; t < 16; ++t) {
    const RasterVertex& a = vertices.vertex(indices[3 * t]);
    const RasterVertex& b = vertices.vertex(indices[3 * t + 1]);
    const RasterVertex& c = vertices.vertex(indices[3 * t + 2]);
    TriangleSetupExtras extras;
    TriangleSetup alone;
    alone.extras = &extras;
    ASSERT_TRUE(setupTriangle(setup, a, b, c, c, alone));
    const TriangleSetup& drawn = chunk.setups[t];
    EXPECT_EQ(std::memcmp(&drawn.z, &alone.z, sizeof(AttributePlane) * (2 + kColorPlanes)), 0) << "record " << t;
    EXPECT_EQ(std::memcmp(drawn.edges, alone.edges, sizeof alone.edges), 0) << "record " << t;
    if (separate_specular) {
      EXPECT_EQ(drawn.extras, &chunk.extras[t]) << "record " << t;
      EXPECT_EQ(std::memcmp(drawn.extras->secondary, extras.secondary, sizeof extras.secondary), 0) << "record " << t;
    }
    EXPECT_GT(binned[t], 0) << "record " << t;
  }
}

TEST(PrimitiveAssembly, RefusedSurvivorLeavesNoGapInTheCommonLayout) { expectRefusedSurvivorLeavesNoGap(false); }
TEST(PrimitiveAssembly, RefusedSurvivorLeavesNoGapWithExtras) { expectRefusedSurvivorLeavesNoGap(true); }

}  // namespace
}  // namespace ffraster
