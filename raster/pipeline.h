// Pipeline: one glDrawElements(GL_TRIANGLES) through every stage of the GL 2.1 pipeline,
// assembled from the stage files: vertex stage (vertex_stage.h), viewport (viewport.h),
// primitive assembly and clipping (clipping.h), facing, culling and setup
// (triangle_setup.h), rasterization with depth test and colour write (rasterizer.h).
//
// Contract: drawTriangles reads `indices` (three per triangle) into vertices produced by
// `shader`, and renders them into `framebuffer` (not cleared here). Work is split into
// batches of 256K triangles; each batch is shaded in
// parallel, its triangles are set up in fixed chunks and binned to screen tiles in
// primitive order, and tiles are rasterized in parallel, while the next batch is
// prepared. Every triangle is set up and rasterized the same way whatever batch or chunk
// it falls in, and each tile receives its triangles in primitive order, so the output is
// the same bytes for any `threads` value. An index past
// the shader's vertices throws std::out_of_range before any triangle of its batch is
// drawn (the check rides on the batch's pass over its indices; earlier batches of the
// draw may be in the framebuffer already, so its contents are then unspecified).
#ifndef FFRASTER_RASTER_PIPELINE_H
#define FFRASTER_RASTER_PIPELINE_H

#include <raster/framebuffer.h>
#include <raster/pipeline_state.h>
#include <raster/vertex_stage.h>

#include <cstddef>
#include <cstdint>

namespace ffraster {

struct DrawOptions {
  int threads = 0;  // 0: all hardware threads
  // Written to the id.object AOV plane of the pixels this draw covers (AOVs only).
  std::uint32_t object_id = 0;
};

// Wall-clock seconds spent per stage, summed over the batches of a draw.
struct DrawStatistics {
  double vertex_seconds = 0.0;
  double setup_seconds = 0.0;
  double raster_seconds = 0.0;
  std::uint64_t triangles_in = 0;
  std::uint64_t triangles_rasterized = 0;  // after clipping, culling and bounds rejection
};

DrawStatistics drawTriangles(const PipelineState& state, const VertexShader& shader,
                             const std::uint32_t* indices, std::size_t index_count,
                             Framebuffer& framebuffer, const DrawOptions& options = {});

}  // namespace ffraster

#endif  // FFRASTER_RASTER_PIPELINE_H
