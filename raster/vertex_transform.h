// Vertex transform: GL 2.1 section 2.11, object -> eye -> clip coordinates, and the
// normal transform with GL_NORMALIZE / GL_RESCALE_NORMAL (2.11.3).
//
// Contract: built once per draw from TransformState. Positions are transformed by the
// modelview (eye) and by the product projection * modelview (clip), as Mesa's
// fixed-function program does; normals by the inverse transpose of the modelview's upper
// 3x3, then rescaled or normalised as the state asks. All in float, no contraction.
// transformLanes does the same for eight vertices at once (vertex_lanes.h: a Highway
// kernel, vertex_transform_simd.cpp, on CPUs whose target has one), with the bits of
// eyePosition, clipPosition and eyeNormal in every lane; clipPositions uses the kernel by
// itself where it can.
#ifndef FFRASTER_RASTER_VERTEX_TRANSFORM_H
#define FFRASTER_RASTER_VERTEX_TRANSFORM_H

#include <raster/pipeline_state.h>
#include <raster/vertex_lanes.h>

#include <glm/glm.hpp>

#include <cstddef>

namespace ffraster {

class VertexTransform {
 public:
  explicit VertexTransform(const TransformState& state);
  glm::vec4 eyePosition(const glm::vec3& object_position) const;
  glm::vec4 clipPosition(const glm::vec3& object_position) const;
  // clipPosition of count consecutive positions (one call for a run of vertices).
  void clipPositions(const glm::vec3* object_positions, std::size_t count, glm::vec4* clip) const;
  glm::vec3 eyeNormal(const glm::vec3& object_normal) const;
  // Eight consecutive vertices; only when vertexLanesAvailable().
  void transformLanes(const glm::vec3* object_positions, const glm::vec3* object_normals,
                      VertexLanes& out) const;

 private:
  glm::mat4 modelview_;
  glm::mat4 modelview_projection_;
  glm::mat3 normal_matrix_;
  bool normalize_;
  bool rescale_;
  float rescale_factor_ = 1.0f;
};

// Row-by-column product m * v evaluated as ((x*m0 + y*m1) + z*m2) + w*m3 per row, the
// order of a DP4; the one place all matrix-vector products go through.
glm::vec4 transformPoint(const glm::mat4& m, const glm::vec4& v);
glm::vec3 transformDirection(const glm::mat3& m, const glm::vec3& v);
// Product of two matrices in float, each element as an ordered sum of four products.
glm::mat4 multiplyMatrices(const glm::mat4& a, const glm::mat4& b);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_VERTEX_TRANSFORM_H
