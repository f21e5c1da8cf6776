// Tests for markBlocks (raster/block_marking.h): its table and span against a direct
// reading of the contract, on every Highway target compiled in (the SIMD kernel), skipped
// where this CPU lacks the target or the target has no kernel.
//
// Contract: for index lists shaped like a grid mesh's (two rows of blocks at a time: the
// kernel's fast case), random lists, lists with blocks at or past the table's size, and
// ranges of every length and offset (so chunk tails and the portable loop are used),
// markBlocks marks exactly the referenced blocks below `size`, leaves every other entry as
// it was, and returns the lowest and highest block and the highest index.
#include <raster/block_marking.h>
#include <raster/simd_targets_test_util.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace ffraster {
namespace {

// Triangles of a grid mesh `columns` vertices wide: each references two rows.
std::vector<std::uint32_t> gridIndices(std::uint32_t columns, std::uint32_t rows) {
  std::vector<std::uint32_t> indices;
  for (std::uint32_t r = 0; r + 1 < rows; ++r) {
    for (std::uint32_t c = 0; c + 1 < columns; ++c) {
      const std::uint32_t a = r * columns + c, b = a + 1, d = a + columns, e = d + 1;
      indices.insert(indices.end(), {a, d, b, b, d, e});
    }
  }
  return indices;
}

// Checks one range against the contract, read directly.
void expectMarksAsContracted(const std::vector<std::uint32_t>& indices, std::size_t begin, std::size_t end,
                             std::size_t size) {
  std::vector<std::uint32_t> table(size, kNoSlot), expected(size, kNoSlot);
  for (std::size_t i = 0; i < size; i += 7) table[i] = expected[i] = std::uint32_t(i);  // left alone unless marked
  BlockSpan span;
  for (std::size_t i = begin; i < end; ++i) {
    const std::uint32_t block = indices[i] >> kVertexBlockBits;
    if (block < size) expected[block] = kMarked;
    span.low = std::min(span.low, block);
    span.high = std::max(span.high, block);
    span.highest_index = std::max(span.highest_index, indices[i]);
  }
  const BlockSpan got = markBlocks(indices.data(), begin, end, table.data(), size);
  ASSERT_EQ(table, expected) << "range [" << begin << ", " << end << ") size " << size;
  ASSERT_EQ(got.low, span.low);
  ASSERT_EQ(got.high, span.high);
  ASSERT_EQ(got.highest_index, span.highest_index);
}

class BlockMarkingKernel : public PerSimdTarget {};

TEST_P(BlockMarkingKernel, GridMeshMarksItsRows) {
  const std::vector<std::uint32_t> indices = gridIndices(300, 200);
  const std::size_t blocks = (300 * 200 >> kVertexBlockBits) + 1;
  expectMarksAsContracted(indices, 0, indices.size(), blocks);
  expectMarksAsContracted(indices, 0, indices.size(), blocks / 2);  // blocks past the table: not stored
  for (std::size_t begin = 0; begin < 40; ++begin) {
    for (std::size_t length = 0; length < 70; length += 3) expectMarksAsContracted(indices, begin * 97, begin * 97 + length, blocks);
  }
}

TEST_P(BlockMarkingKernel, RandomIndicesMarkTheirBlocks) {
  std::mt19937 random(2026u);
  for (int round = 0; round < 200; ++round) {
    std::vector<std::uint32_t> indices(1 + random() % 500);
    const std::uint32_t spread = round % 3 == 0 ? 1u << 10 : (round % 3 == 1 ? 1u << 16 : ~0u);
    const std::uint32_t base = round % 5 == 0 ? 0xffff0000u : 0u;
    for (std::uint32_t& index : indices) index = base + std::uint32_t(random()) % spread;
    // Runs of one block, so whole chunks are "recent" and skipped.
    if (round % 2 == 0) std::fill(indices.begin(), indices.begin() + indices.size() / 2, indices.back());
    const std::size_t size = round % 4 == 0 ? 4 : 300;
    const std::size_t begin = random() % indices.size();
    expectMarksAsContracted(indices, begin, indices.size(), size);
    expectMarksAsContracted(indices, 0, indices.size(), size);
  }
}

TEST_P(BlockMarkingKernel, EmptyRangeMarksNothing) {
  const std::vector<std::uint32_t> indices = gridIndices(20, 20);
  expectMarksAsContracted(indices, 5, 5, 8);
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(BlockMarkingKernel);

}  // namespace
}  // namespace ffraster
