// Vertex batches (the vertices of one batch, shaded around culling): see batch_vertices.h
// for the contract.
#include <raster/batch_vertices.h>
#include <raster/tuning.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ffraster {

namespace {


}  // namespace

void BatchVertices::transform(const std::uint32_t* indices, std::size_t triangle_count) {
  markReferencedBlocks(indices, triangle_count * 3);
  const std::vector<std::uint32_t>& used_blocks = buffers_.used_blocks;
  buffers_.vertices.resize(used_blocks.size() * kVertexBlock);
  buffers_.needed.resize(used_blocks.size() * kVertexBlock);
  buffers_.cull_vertices.resize(used_blocks.size() * kVertexBlock);
  const std::size_t vertex_count = shader_.vertexCount();
  tbb::parallel_for(std::size_t(0), used_blocks.size(), [&](std::size_t slot) {
    const std::size_t first = std::size_t(used_blocks[slot]) * kVertexBlock;
    const std::size_t end = std::min(first + kVertexBlock, vertex_count);
    constexpr std::size_t kStep = 64;
    glm::vec4 clip[kStep];
    CullVertex* cull = &buffers_.cull_vertices[slot * kVertexBlock];
    std::fill_n(&buffers_.needed[slot * kVertexBlock], kVertexBlock, std::uint8_t(0));
    for (std::size_t begin = first; begin < end; begin += kStep) {
      const std::size_t count = std::min(kStep, end - begin);
      shader_.positions(begin, count, clip);
      cullVertices(clip, count, viewport_, cull);
      cull += count;
    }
  });
}

// Gives every block the batch references a slot, in ascending block order. Blocks are
// marked in parallel over fixed ranges of indices, then numbered in one pass over the
// marked span. An index past the shader's vertices would read outside its arrays: the
// batch is refused (std::out_of_range) before any of it is drawn.
void BatchVertices::markReferencedBlocks(const std::uint32_t* indices, std::size_t index_count) {
  std::vector<std::uint32_t>& block_slot = buffers_.block_slot;
  std::vector<std::uint32_t>& used_blocks = buffers_.used_blocks;
  std::vector<BlockSpan>& range_spans = buffers_.range_spans;
  for (std::uint32_t block : used_blocks) block_slot[block] = kNoSlot;
  used_blocks.clear();
  const std::size_t known_blocks = (shader_.vertexCount() + kVertexBlock - 1) / kVertexBlock;
  if (block_slot.size() < known_blocks) block_slot.resize(known_blocks, kNoSlot);
  const std::size_t range_count = (index_count + kMarkingRange - 1) / kMarkingRange;
  range_spans.resize(range_count);
  const std::size_t size = block_slot.size();
  tbb::parallel_for(std::size_t(0), range_count, [&](std::size_t r) {
    const std::size_t end = std::min(index_count, (r + 1) * kMarkingRange);
    range_spans[r] = markBlocks(indices, r * kMarkingRange, end, block_slot.data(), size);
  });
  std::uint32_t low = ~std::uint32_t(0), high = 0, highest_index = 0;
  for (const BlockSpan& span : range_spans) {
    low = std::min(low, span.low);
    high = std::max(high, span.high);
    highest_index = std::max(highest_index, span.highest_index);
  }
  if (std::size_t(highest_index) >= shader_.vertexCount()) {
    for (std::uint32_t block = low; block <= high && block < size; ++block) block_slot[block] = kNoSlot;
    throw std::out_of_range("drawTriangles: index " + std::to_string(highest_index) +
                            " is past the last of " + std::to_string(shader_.vertexCount()) +
                            " vertices");
  }
  for (std::uint32_t block = low; block <= high; ++block) {
    if (block_slot[block] != kMarked) continue;
    block_slot[block] = std::uint32_t(used_blocks.size());
    used_blocks.push_back(block);
  }
  // One run of blocks (a grid mesh's batch but the one closing the torus): slot =
  // index - base, no table lookup.
  contiguous_base_ = !used_blocks.empty() && used_blocks.size() == std::size_t(high - low) + 1
                         ? std::int64_t(low) << kVertexBlockBits
                         : -1;
}

void BatchVertices::shadeNeeded() {
  const std::size_t vertex_count = shader_.vertexCount();
  const std::vector<std::uint32_t>& used_blocks = buffers_.used_blocks;
  tbb::parallel_for(std::size_t(0), used_blocks.size(), [&](std::size_t slot) {
    const std::size_t first = std::size_t(used_blocks[slot]) * kVertexBlock;
    const std::size_t count = std::min(first + kVertexBlock, vertex_count) - first;
    const std::uint8_t* needed = &buffers_.needed[slot * kVertexBlock];
    RasterVertex* out = &buffers_.vertices[slot * kVertexBlock];
    constexpr std::size_t kStep = 64;
    std::size_t k = 0;
    while (k < count) {
      if (!needed[k]) {
        ++k;
        continue;
      }
      // A run takes in gaps of fewer than eight unneeded vertices: shading them costs
      // less than splitting the run (an eight-lane shader pays per group of eight).
      constexpr std::size_t kGap = 8;
      std::size_t last = k;
      for (std::size_t j = k + 1; j < count && j - k < kStep && j - last < kGap; ++j) {
        if (needed[j]) last = j;
      }
      const std::size_t run = last - k + 1;
      shader_.shadeRaster(first + k, run, viewport_, layout_, out + k);
      k += run;
    }
  });
}

}  // namespace ffraster
