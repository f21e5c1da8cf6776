// Block marking (the blocks a range of indices references): see block_marking.h for the
// contract.
#include <raster/block_marking.h>

#include <raster/cpu_dispatch.h>

#if FFRASTER_HAVE_AVX2_RASTER
#include <immintrin.h>
#endif

#include <algorithm>

namespace ffraster {

namespace {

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

#if FFRASTER_HAVE_AVX2_RASTER
// Sixteen indices at a time: their highest folded into `highest`, and marked one by one
// only when some block is not one of the two recent ones. Returns the first index left.
__attribute__((target("avx2"))) std::size_t markBlocksAvx2(const std::uint32_t* indices, std::size_t i,
                                                           std::size_t end, BlockMarker& marker) {
  __m256i highest = _mm256_setzero_si256();
  for (; i + 16 <= end; i += 16) {
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(indices + i));
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(indices + i + 8));
    highest = _mm256_max_epu32(highest, _mm256_max_epu32(a, b));
    const __m256i r0 = _mm256_set1_epi32(std::int32_t(marker.recentBlock(0)));
    const __m256i r1 = _mm256_set1_epi32(std::int32_t(marker.recentBlock(1)));
    const __m256i block_a = _mm256_srli_epi32(a, kVertexBlockBits), block_b = _mm256_srli_epi32(b, kVertexBlockBits);
    const __m256i in_a = _mm256_or_si256(_mm256_cmpeq_epi32(block_a, r0), _mm256_cmpeq_epi32(block_a, r1));
    const __m256i in_b = _mm256_or_si256(_mm256_cmpeq_epi32(block_b, r0), _mm256_cmpeq_epi32(block_b, r1));
    if (_mm256_movemask_epi8(_mm256_and_si256(in_a, in_b)) == -1) continue;
    for (std::size_t k = i; k < i + 16; ++k) marker.mark(indices[k] >> kVertexBlockBits);
  }
  alignas(32) std::uint32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), highest);
  BlockSpan& span = marker.span();
  for (const std::uint32_t lane : lanes) span.highest_index = std::max(span.highest_index, lane);
  return i;
}
#endif

}  // namespace

BlockSpan markBlocks(const std::uint32_t* indices, std::size_t begin, std::size_t end,
                     std::uint32_t* block_slot, std::size_t size) {
  BlockMarker marker(block_slot, size);
  std::size_t i = begin;
#if FFRASTER_HAVE_AVX2_RASTER
  if (cpuHasAvx2()) i = markBlocksAvx2(indices, i, end, marker);
#endif
  for (; i < end; ++i) marker.markIndex(indices[i]);
  return marker.span();
}

}  // namespace ffraster
