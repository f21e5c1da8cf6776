// Face culling's SIMD kernels (raster/face_culling_simd.cpp), for raster/face_culling.cpp.
//
// Contract: cullVerticesSimd writes the records of vertices [0, k) for some k <= count,
// whole vectors of the best SIMD target's lanes, exactly as cullVertices' portable loop
// (makeCullVertex of computeClipMask and toWindow), and returns k (0 on a target without a
// kernel). cullTrianglesSimd decides triangles [first, t) for some t <= end, whole groups
// of the best SIMD target's lane count (raster/simd_kernels.h), exactly as
// triangleMayProduceFragments decides each (lanes it cannot decide in exact 32-bit
// arithmetic take culling_detail::survivesAt), appends the survivors in primitive order
// and returns t; the caller decides [t, end). On a target without a kernel it returns
// first.
#ifndef FFRASTER_RASTER_FACE_CULLING_SIMD_H
#define FFRASTER_RASTER_FACE_CULLING_SIMD_H

#include <raster/face_culling.h>

namespace ffraster::culling_detail {

std::size_t cullVerticesSimd(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out);
std::size_t cullTrianglesSimd(const SetupContext& context, const CullInput& input, std::size_t first,
                              std::size_t end, std::vector<std::uint32_t>& survivors);

}  // namespace ffraster::culling_detail

#endif  // FFRASTER_RASTER_FACE_CULLING_SIMD_H
