// Block marking: which blocks of consecutive vertex indices a range of an index list
// references, the first pass of the vertex batches (batch_vertices.h) over a batch.
//
// Contract: vertices are shaded in blocks of kVertexBlock = 2^kVertexBlockBits consecutive
// indices. markBlocks(indices, begin, end, block_slot, size) stores kMarked into
// block_slot[b] for every block b = indices[i] >> kVertexBlockBits, i in [begin, end),
// that is below `size` (relaxed atomic stores: disjoint ranges may be marked in parallel
// into one table), and returns the lowest and highest block referenced (below `size` or
// not) and the highest index. It stores nothing else. The SIMD kernel (Highway) reads sixteen
// indices at a time and marks one by one only where some block is not one of the two most recently
// marked; the table and the span it leaves are the same as the portable loop's.
#ifndef FFRASTER_RASTER_BLOCK_MARKING_H
#define FFRASTER_RASTER_BLOCK_MARKING_H

#include <raster/tuning.h>

#include <cstddef>
#include <cstdint>

namespace ffraster {

inline constexpr std::size_t kVertexBlock = std::size_t(1) << kVertexBlockBits;
inline constexpr std::uint32_t kNoSlot = ~std::uint32_t(0);  // block_slot: not referenced
inline constexpr std::uint32_t kMarked = kNoSlot - 1;        // referenced, slot not yet assigned

// What markBlocks saw of a range of indices.
struct BlockSpan {
  std::uint32_t low = ~std::uint32_t(0), high = 0;  // lowest and highest block referenced
  std::uint32_t highest_index = 0;
};

BlockSpan markBlocks(const std::uint32_t* indices, std::size_t begin, std::size_t end,
                     std::uint32_t* block_slot, std::size_t size);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_BLOCK_MARKING_H
