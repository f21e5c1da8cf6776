// Primitive assembly: a batch's triangles, chunk by chunk in primitive order, culled on
// their snapped positions, clipped where they cross the frustum, set up and binned (GL 2.1
// sections 2.6.1 and 2.12, then 3.5.1; Mesa's draw_pipe_cull / draw_pipe_clip stages
// before lp_setup).
//
// Contract: cullChunks(setup, vertices, indices, triangle_count, chunks) cuts triangles
// [0, triangle_count) of `indices` into chunks of kChunkTriangles (binning.h), keeps per
// chunk, in primitive order, the survivors of cullTriangles (face_culling.h), which flags
// their vertices through vertices.cullInput. setUpAndBinChunks(...), after the needed
// vertices are shaded, sets up every survivor and bins it into its chunk: one wholly
// inside the frustum as it is (eight at a time through setupTriangles), one partly outside
// trivially rejected or clipped (clipping.h) into a fan of triangles, each set up with the
// original provoking vertex. A chunk's set-ups and bins are in primitive order whatever
// the grouping, and chunks are independent, so both run chunks in parallel. With AOVs each
// set-up (every clipped piece too) carries its triangle's index in the draw,
// first_triangle + its index in the batch, for the id.primitive pass.
#ifndef FFRASTER_RASTER_PRIMITIVE_ASSEMBLY_H
#define FFRASTER_RASTER_PRIMITIVE_ASSEMBLY_H

#include <raster/batch_vertices.h>
#include <raster/binning.h>
#include <raster/triangle_setup.h>
#include <raster/viewport.h>

#include <cstddef>
#include <cstdint>

namespace ffraster {

void cullChunks(const SetupContext& setup, BatchVertices& vertices, const std::uint32_t* indices,
                std::size_t triangle_count, ChunkSet& chunks);

void setUpAndBinChunks(const SetupContext& setup, const BatchVertices& vertices, const Viewport& viewport,
                       const std::uint32_t* indices, const TileGrid& grid, ChunkSet& chunks,
                       std::size_t first_triangle = 0);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_PRIMITIVE_ASSEMBLY_H
