// Vertex batches: the vertices one batch of triangles references, shaded in two halves
// around culling (GL 2.1 section 2.15's vertex stage, run only where a primitive needs it).
//
// Contract: BatchVertices keeps, for the batch last given to transform(), the vertices its
// indices reference, in blocks of kVertexBlock consecutive indices (block_marking.h) placed
// by slot in ascending block order. Slots only place data in memory: no output depends on
// them. transform() marks the referenced blocks, numbers them, and writes every vertex of
// them a CullVertex (clip mask and snapped window position, from shader.positions()); an
// index past the shader's vertices throws std::out_of_range before anything of the batch
// is shaded, leaving the buffers ready for the next batch. Culling through cullInput()
// flags the vertices of surviving triangles (from any thread; the union does not depend
// on the order: face_culling.h, CullInput::needed), and
// shadeNeeded() writes the RasterVertex of every flagged vertex (and of at most seven
// unflagged ones between two flagged, which nothing reads) with the varyings the
// layout interpolates. Shading a block-granular set rather than the [min, max] index range
// matters for closed surfaces: the torus' last rows reference row 0, so a range would shade
// (and allocate) the whole mesh once more for that batch.
#ifndef FFRASTER_RASTER_BATCH_VERTICES_H
#define FFRASTER_RASTER_BATCH_VERTICES_H

#include <raster/block_marking.h>
#include <raster/face_culling.h>
#include <raster/huge_pages.h>
#include <raster/raster_vertex.h>
#include <raster/triangle_setup.h>
#include <raster/vertex_stage.h>
#include <raster/viewport.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ffraster {

// The vertex batches' buffers, kept from one draw to the next so that their pages are
// faulted in once, not every frame. Capacity only: every batch overwrites what it reads
// (block_slot is all kNoSlot between batches once used_blocks' entries are reset, which
// transform() does first).
struct BatchVertexBuffers {
  // Huge-page backed (raster/huge_pages.h): a batch's vertices take megabytes.
  HugePageVector<RasterVertex> vertices;     // the batch's shaded blocks, by slot
  HugePageVector<CullVertex> cull_vertices;  // the same vertices' positions, by slot
  HugePageVector<std::uint8_t> needed;       // by slot: the vertex needs its attributes
  std::vector<std::uint32_t> block_slot;  // per vertex block: its slot, or kNoSlot
  std::vector<std::uint32_t> used_blocks; // the batch's blocks, by slot
  std::vector<BlockSpan> range_spans;     // per marking range of indices
};

class BatchVertices {
 public:
  BatchVertices(const VertexShader& shader, const Viewport& viewport, const InterpolationLayout& layout,
                BatchVertexBuffers& buffers)
      : shader_(shader), viewport_(viewport), layout_(layout), buffers_(buffers) {}

  // Vertex stage, first half: clip masks and snapped window positions (CullVertex, 8
  // bytes) of the vertices triangles [0, triangle_count) of `indices` reference.
  void transform(const std::uint32_t* indices, std::size_t triangle_count);

  // Vertex stage, second half: the full shader for the vertices culling flagged, in runs
  // of consecutive indices, straight into their raster vertices (VertexShader::shadeRaster).
  void shadeNeeded();

  std::size_t slotOf(std::uint32_t index) const {
    return vertexSlot(buffers_.block_slot.data(), kVertexBlockBits, contiguous_base_, index);
  }
  const RasterVertex& vertexAt(std::size_t slot) const { return buffers_.vertices[slot]; }
  const CullVertex& cullVertexAt(std::size_t slot) const { return buffers_.cull_vertices[slot]; }
  const RasterVertex& vertex(std::uint32_t index) const { return vertexAt(slotOf(index)); }

  // What culling reads of the batch's vertices for `indices`, and where it flags the
  // vertices survivors need.
  CullInput cullInput(const std::uint32_t* indices) {
    return {indices, buffers_.block_slot.data(), kVertexBlockBits, buffers_.cull_vertices.data(), contiguous_base_,
            buffers_.needed.data()};
  }

 private:
  void markReferencedBlocks(const std::uint32_t* indices, std::size_t index_count);

  const VertexShader& shader_;
  Viewport viewport_;
  InterpolationLayout layout_;
  BatchVertexBuffers& buffers_;
  std::int64_t contiguous_base_ = -1;  // CullInput::contiguous_base of the batch
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_BATCH_VERTICES_H
