// Block marking (the blocks a range of indices references): see block_marking.h for the
// contract. The portable loop is markBlocks' tail; the SIMD kernel (Highway, chosen by CPU
// on targets with a kernel, raster/simd_kernels.h) reads sixteen indices at a time, folds
// their highest into a vector maximum, and marks one by one only where some block is not
// one of the two most recently marked, so it leaves the same table and span.
#include <raster/block_marking.h>

#include <raster/simd_kernels.h>

#include <algorithm>
#include <cstddef>

// The marker the kernel and the portable loop share (defined once, before the targets).
#ifndef FFRASTER_RASTER_BLOCK_MARKER
#define FFRASTER_RASTER_BLOCK_MARKER
namespace ffraster::marking_detail {

// Marks blocks as referenced (kMarked) where they are below `size`, keeping their span.
// A grid mesh's triangles reference two rows at a time, so the two most recently marked
// blocks are remembered and not marked again.
class BlockMarker {
 public:
  BlockMarker(std::uint32_t* block_slot, std::size_t size) : block_slot_(block_slot), size_(size) {}
  void mark(std::uint32_t block) {
    if (block == recent_[0] || block == recent_[1]) return;
    recent_[1] = recent_[0];
    recent_[0] = block;
    span_.low = std::min(span_.low, block);
    span_.high = std::max(span_.high, block);
    if (block < size_) __atomic_store_n(&block_slot_[block], kMarked, __ATOMIC_RELAXED);
  }
  void markIndex(std::uint32_t index) {
    mark(index >> kVertexBlockBits);
    span_.highest_index = std::max(span_.highest_index, index);
  }
  std::uint32_t recentBlock(int k) const { return recent_[k]; }
  BlockSpan& span() { return span_; }

 private:
  std::uint32_t* block_slot_;
  std::size_t size_;
  std::uint32_t recent_[2] = {~std::uint32_t(0), ~std::uint32_t(0)};
  BlockSpan span_;
};

}  // namespace ffraster::marking_detail
#endif  // FFRASTER_RASTER_BLOCK_MARKER

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/block_marking.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

// Indices [i, k) for the returned k (whole chunks of sixteen; i on a target without a
// kernel): their highest folded into the span, their blocks marked.
std::size_t MarkBlocksSimd(const std::uint32_t* indices, std::size_t i, std::size_t end,
                           marking_detail::BlockMarker& marker) {
#if FFRASTER_SIMD_KERNEL_TARGET
  namespace hn = hwy::HWY_NAMESPACE;
  constexpr std::size_t kChunk = 16;
  const hn::CappedTag<std::uint32_t, kChunk> du;
  const std::size_t lanes = hn::Lanes(du);
  auto highest = hn::Zero(du);
  for (; i + kChunk <= end; i += kChunk) {
    const auto r0 = hn::Set(du, marker.recentBlock(0)), r1 = hn::Set(du, marker.recentBlock(1));
    bool all_recent = true;
    for (std::size_t o = 0; o < kChunk; o += lanes) {
      const auto index = hn::LoadU(du, indices + i + o);
      highest = hn::Max(highest, index);
      const auto block = hn::ShiftRight<kVertexBlockBits>(index);
      all_recent = all_recent && hn::AllTrue(du, hn::Or(hn::Eq(block, r0), hn::Eq(block, r1)));
    }
    if (all_recent) continue;
    for (std::size_t k = i; k < i + kChunk; ++k) marker.mark(indices[k] >> kVertexBlockBits);
  }
  // The lanes' maximum one by one (Highway 1.0.3's MaxOfLanes of u32 gave wrong values
  // under qemu's NEON: BlockMarkingKernel failed there).
  alignas(64) std::uint32_t lanes_out[kChunk];
  hn::Store(highest, du, lanes_out);
  BlockSpan& span = marker.span();
  for (std::size_t k = 0; k < lanes; ++k) span.highest_index = std::max(span.highest_index, lanes_out[k]);
  return i;
#else
  (void)indices, (void)end, (void)marker;
  return i;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(MarkBlocksSimd);

BlockSpan markBlocks(const std::uint32_t* indices, std::size_t begin, std::size_t end,
                     std::uint32_t* block_slot, std::size_t size) {
  marking_detail::BlockMarker marker(block_slot, size);
  std::size_t i = HWY_DYNAMIC_DISPATCH(MarkBlocksSimd)(indices, begin, end, marker);
  for (; i < end; ++i) marker.markIndex(indices[i]);
  return marker.span();
}
}  // namespace ffraster
#endif  // HWY_ONCE
