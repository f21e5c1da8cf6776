// The vertex transform's SIMD kernels (raster/vertex_transform_simd.cpp, Highway), for
// raster/vertex_transform.cpp.
//
// Contract: clipPositionsSimd writes clip[k] = transformPoint(mvp, (p[k], 1)) for k below
// the count it returns (whole vectors of the chosen target; 0 on a target without a kernel,
// raster/simd_kernels.h), the caller does the rest. transformLanesSimd fills one block of
// VertexLanes from kVertexLanes consecutive vertices with the bits of VertexTransform's
// eyePosition, clipPosition and eyeNormal in every lane (only on a kernel target:
// vertexLanesAvailable()).
#ifndef FFRASTER_RASTER_VERTEX_TRANSFORM_SIMD_H
#define FFRASTER_RASTER_VERTEX_TRANSFORM_SIMD_H

#include <raster/vertex_lanes.h>

#include <glm/glm.hpp>

#include <cstddef>

namespace ffraster::transform_detail {

// How eyeNormal treats the normal after the normal matrix.
struct NormalTransform {
  const glm::mat3* matrix;
  bool rescale;
  float rescale_factor;
  bool normalize;
};

std::size_t clipPositionsSimd(const glm::mat4& mvp, const glm::vec3* p, std::size_t count, glm::vec4* clip);
void transformLanesSimd(const glm::mat4& modelview, const glm::mat4& mvp, const NormalTransform& normal,
                        const glm::vec3* positions, const glm::vec3* normals, VertexLanes& out);

}  // namespace ffraster::transform_detail

#endif  // FFRASTER_RASTER_VERTEX_TRANSFORM_SIMD_H
