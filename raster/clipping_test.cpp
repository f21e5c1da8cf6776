// Tests of clipping (GL 2.1 section 2.12) and of flat versus smooth shading through the
// whole pipeline: triangles crossing the near and far planes, triangles behind the eye,
// and the provoking (last) vertex's colour under GL_FLAT.
#include <raster/clipping.h>
#include <raster/pipeline.h>

#include <gtest/gtest.h>

#include <vector>

namespace ffraster {
namespace {

const Viewport kViewport{64, 64};

RasterVertex clipVertex(float x, float y, float z, float w, float red = 0.0f) {
  RasterVertex v;
  v.clip = glm::vec4(x, y, z, w);
  if (clipMask(v) == 0) v.window = kViewport.toWindow(v.clip);
  v.varyings[varying::kFrontPrimary] = red;
  return v;
}

TEST(Clipping, ClipMaskNamesEveryPlane) {
  EXPECT_EQ(computeClipMask({0, 0, 0, 1}), 0u);
  EXPECT_EQ(computeClipMask({2, 0, 0, 1}), clip_plane::kRight);
  EXPECT_EQ(computeClipMask({-2, 0, 0, 1}), clip_plane::kLeft);
  EXPECT_EQ(computeClipMask({0, 2, 0, 1}), clip_plane::kTop);
  EXPECT_EQ(computeClipMask({0, -2, 0, 1}), clip_plane::kBottom);
  EXPECT_EQ(computeClipMask({0, 0, -2, 1}), clip_plane::kNear);
  EXPECT_EQ(computeClipMask({0, 0, 2, 1}), clip_plane::kFar);
  // Behind the eye (w < 0) a point is outside several planes at once.
  EXPECT_NE(computeClipMask({0, 0, 0, -1}), 0u);
  // NaN is outside.
  EXPECT_NE(computeClipMask({std::nanf(""), 0, 0, 1}), 0u);
}

// A triangle with one vertex in front of the near plane loses a corner: the polygon has
// four vertices, all on or inside the near plane, colours interpolated in clip space.
TEST(Clipping, TriangleCrossingNearPlaneBecomesQuad) {
  const RasterVertex a = clipVertex(-0.5f, -0.5f, -3.0f, 1.0f, 1.0f);  // in front of near
  const RasterVertex b = clipVertex(0.5f, -0.5f, 0.0f, 1.0f, 0.0f);
  const RasterVertex c = clipVertex(0.0f, 0.5f, 0.0f, 1.0f, 0.0f);
  ClippedPolygon polygon;
  clipTriangle(a, b, c, kViewport, polygon);
  ASSERT_EQ(polygon.count, 4);
  for (int i = 0; i < polygon.count; ++i) {
    const glm::vec4& p = polygon.vertices[i].clip;
    EXPECT_GE(p.z + p.w, -1e-6f) << "vertex " << i;
  }
  // The provoking vertex c comes first, as the fan (p[i-1], p[i], p[0]) needs.
  EXPECT_EQ(polygon.vertices[0].clip, c.clip);
  // The new vertex on edge a-b sits at t = 1/3 from a: z + w = 0 exactly there.
  bool found = false;
  for (int i = 0; i < polygon.count; ++i) {
    const RasterVertex& v = polygon.vertices[i];
    if (v.clip.y == -0.5f && v.clip.x > -0.5f && v.clip.x < 0.5f) {
      found = true;
      EXPECT_NEAR(v.clip.z, -1.0f, 1e-6f);
      EXPECT_NEAR(v.varyings[varying::kFrontPrimary], 1.0f / 3.0f, 1e-6f);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Clipping, TriangleCrossingFarPlaneIsCut) {
  const RasterVertex a = clipVertex(-0.5f, -0.5f, 3.0f, 1.0f);
  const RasterVertex b = clipVertex(0.5f, -0.5f, 3.0f, 1.0f);
  const RasterVertex c = clipVertex(0.0f, 0.5f, 0.0f, 1.0f);
  ClippedPolygon polygon;
  clipTriangle(a, b, c, kViewport, polygon);
  ASSERT_EQ(polygon.count, 3);
  for (int i = 0; i < polygon.count; ++i) EXPECT_LE(polygon.vertices[i].clip.z, 1.0f + 1e-6f);
}

TEST(Clipping, TriangleWhollyBehindTheEyeVanishes) {
  const RasterVertex a = clipVertex(-0.5f, -0.5f, 0.5f, -1.0f);
  const RasterVertex b = clipVertex(0.5f, -0.5f, 0.5f, -1.0f);
  const RasterVertex c = clipVertex(0.0f, 0.5f, 0.5f, -1.0f);
  ClippedPolygon polygon;
  clipTriangle(a, b, c, kViewport, polygon);
  EXPECT_EQ(polygon.count, 0);
}

// A triangle reaching behind the eye (one vertex with w < 0) is clipped, not projected
// through the eye: what is drawn stays inside the viewport and in front of the camera.
TEST(Clipping, TriangleReachingBehindTheEyeDrawsOnlyTheVisiblePart) {
  const RasterVertex a = clipVertex(0.0f, 0.5f, 2.0f, -1.0f);  // behind the eye
  const RasterVertex b = clipVertex(-0.5f, -0.5f, 0.0f, 1.0f);
  const RasterVertex c = clipVertex(0.5f, -0.5f, 0.0f, 1.0f);
  ClippedPolygon polygon;
  clipTriangle(a, b, c, kViewport, polygon);
  ASSERT_GE(polygon.count, 3);
  for (int i = 0; i < polygon.count; ++i) {
    const glm::vec4& p = polygon.vertices[i].clip;
    EXPECT_GT(p.w, 0.0f);
    EXPECT_EQ(computeClipMask(p) & ~(clip_plane::kNear | clip_plane::kFar), 0u);
  }
}

// Shades three fixed clip-space vertices with given colours (the shader is the identity).
class ListShader final : public VertexShader {
 public:
  explicit ListShader(std::vector<ShadedVertex> vertices) : vertices_(std::move(vertices)) {}
  std::size_t vertexCount() const override { return vertices_.size(); }
  void shade(std::size_t first, std::size_t count, ShadedVertex* out) const override {
    for (std::size_t k = 0; k < count; ++k) out[k] = vertices_[first + k];
  }

 private:
  std::vector<ShadedVertex> vertices_;
};

ShadedVertex coloured(float x, float y, const glm::vec4& color) {
  ShadedVertex v;
  v.clip = glm::vec4(x, y, 0.0f, 1.0f);
  v.front.primary = color;
  v.back = v.front;
  return v;
}

Plane<std::uint8_t> drawRgbTriangle(ShadeModel shade_model) {
  PipelineState state;
  state.raster.shade_model = shade_model;
  state.lighting.enabled = true;  // colours come from the vertices
  const ListShader shader({coloured(-0.9f, -0.9f, {1, 0, 0, 1}), coloured(0.9f, -0.9f, {0, 1, 0, 1}),
                           coloured(0.0f, 0.9f, {0, 0, 1, 1})});
  Framebuffer framebuffer(32, 32);
  framebuffer.clear(glm::vec4(0.0f));
  const std::uint32_t indices[3] = {0, 1, 2};
  drawTriangles(state, shader, indices, 3, framebuffer);
  return framebuffer.color();
}

TEST(ShadeModel, FlatTakesTheProvokingLastVertex) {
  const Plane<std::uint8_t> rgba = drawRgbTriangle(ShadeModel::kFlat);
  int covered = 0;
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    if (rgba[i + 3] == 0) continue;
    ++covered;
    EXPECT_EQ(rgba[i + 0], 0);
    EXPECT_EQ(rgba[i + 1], 0);
    EXPECT_EQ(rgba[i + 2], 255);
  }
  EXPECT_GT(covered, 200);
}

TEST(ShadeModel, SmoothInterpolatesBetweenTheVertices) {
  const Plane<std::uint8_t> rgba = drawRgbTriangle(ShadeModel::kSmooth);
  int mixed = 0;
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    if (rgba[i + 3] == 0) continue;
    EXPECT_NEAR(rgba[i] + rgba[i + 1] + rgba[i + 2], 255, 2);  // barycentric weights sum to 1
    if (rgba[i] > 20 && rgba[i + 1] > 20 && rgba[i + 2] > 20) ++mixed;
  }
  EXPECT_GT(mixed, 50);
}

}  // namespace
}  // namespace ffraster

namespace ffraster {
namespace {

// An index past the vertex arrays is refused before anything of its batch is drawn.
TEST(Pipeline, IndexPastTheVerticesThrows) {
  PipelineState state;
  const ListShader shader({coloured(-0.9f, -0.9f, {1, 0, 0, 1}), coloured(0.9f, -0.9f, {0, 1, 0, 1}),
                           coloured(0.0f, 0.9f, {0, 0, 1, 1})});
  Framebuffer framebuffer(8, 8);
  framebuffer.clear(glm::vec4(0.0f));
  const std::uint32_t indices[3] = {0, 1, 3};
  EXPECT_THROW(drawTriangles(state, shader, indices, 3, framebuffer), std::out_of_range);
  for (std::uint8_t byte : framebuffer.color()) EXPECT_EQ(byte, 0);
}

// Wherever the bad index sits in a long list (marked in parallel ranges of 3072 indices,
// sixteen at a time on AVX2 CPUs, the tail one by one), and whatever its block (the
// recent one, another past the vertices, or far past the block table), it is found.
TEST(Pipeline, IndexPastTheVerticesThrowsAnywhereInALongList) {
  PipelineState state;
  const ListShader shader({coloured(-0.9f, -0.9f, {1, 0, 0, 1}), coloured(0.9f, -0.9f, {0, 1, 0, 1}),
                           coloured(0.0f, 0.9f, {0, 0, 1, 1})});
  constexpr std::size_t kTriangles = 3000;
  for (const std::uint32_t bad_index : {3u, 300u, 1u << 30}) {
    for (const std::size_t at : {std::size_t(0), std::size_t(17), std::size_t(1501), std::size_t(3100),
                                 std::size_t(6200), 3 * kTriangles - 1}) {
      std::vector<std::uint32_t> indices;
      for (std::size_t t = 0; t < kTriangles; ++t) indices.insert(indices.end(), {0u, 1u, 2u});
      indices[at] = bad_index;
      Framebuffer framebuffer(8, 8);
      framebuffer.clear(glm::vec4(0.0f));
      EXPECT_THROW(drawTriangles(state, shader, indices.data(), indices.size(), framebuffer), std::out_of_range)
          << "index " << bad_index << " at " << at;
    }
  }
}

}  // namespace
}  // namespace ffraster
