// The vertex stage's SIMD output kernel (raster/vertex_stage_simd.cpp, Highway), for
// raster/vertex_stage.cpp.
//
// Contract: storeShadedLanes writes the first `count` (at most kVertexLanes) ShadedVertex
// records of one block of lanes: clip, front and back colours, eye position and normal
// from the blocks, uv from uv[0, count) (or (0, 0) when uv is null). Data movement only,
// so the records have the blocks' bits. Only on a kernel target (vertexLanesAvailable(),
// which vertex_stage_simd.cpp defines too). storeRasterLanes writes the first `count`
// RasterVertex records of one block of lanes as toRasterVertices would: clip; the window
// position, by Viewport::toWindow's operations (an exact division, products and fused
// multiply-adds), where the clip position is inside the frustum; the colours the layout
// interpolates; with AOVs every colour, the eye normal and position, and uv from
// uv[0, count) (or (0, 0) when uv is null), as setRasterVaryings does.
#ifndef FFRASTER_RASTER_VERTEX_STAGE_SIMD_H
#define FFRASTER_RASTER_VERTEX_STAGE_SIMD_H

#include <raster/raster_vertex.h>
#include <raster/triangle_setup.h>
#include <raster/vertex_stage.h>
#include <raster/viewport.h>

namespace ffraster::stage_detail {

void storeShadedLanes(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                      const glm::vec2* uv, int count, ShadedVertex* out);
void storeRasterLanes(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                      const glm::vec2* uv, int count, const Viewport& viewport, const InterpolationLayout& layout,
                      RasterVertex* out);

}  // namespace ffraster::stage_detail

#endif  // FFRASTER_RASTER_VERTEX_STAGE_SIMD_H
