// Huge pages: the pool's blocks are aligned, advised for huge pages, reused, and keep what
// is written into them (see huge_pages.h).
#include <raster/huge_pages.h>

#include <gtest/gtest.h>

#include <sys/mman.h>

#include <cstdint>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <string>

namespace ffraster {
namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

// The VmFlags of the mapping that holds `address`, from /proc/self/smaps ("" if none).
std::string vmFlagsAt(const void* address) {
  std::ifstream smaps("/proc/self/smaps");
  const auto target = reinterpret_cast<std::uintptr_t>(address);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long begin = 0, end = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx", &begin, &end) == 2) {  // a mapping's first line
      inside = begin <= target && target < end;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

bool advisedForHugePages(const void* address) {
  const std::string flags = vmFlagsAt(address);
  return flags.find(" hg") != std::string::npos;
}

// Whether this system shows the advice in smaps at all: a mapping advised here directly.
// (qemu-user, which the ARM64 CI step runs the core tests under, ignores madvise.)
bool systemShowsHugePageAdvice() {
  constexpr std::size_t kBytes = 4 * kMiB;
  void* control = ::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (control == MAP_FAILED) return false;
  const bool shown = ::madvise(control, kBytes, MADV_HUGEPAGE) == 0 && advisedForHugePages(control);
  ::munmap(control, kBytes);
  return shown;
}

TEST(HugePages, LargeBlocksAreAlignedAndAdvised) {
  if (!usesHugePagePool(kPooledBytes)) GTEST_SKIP() << "no MADV_HUGEPAGE on this system";
  const bool check_advice = systemShowsHugePageAdvice();
  for (std::size_t bytes : {kPooledBytes, 300 * std::size_t{1024}, 3 * kMiB, 9 * kMiB + 5}) {
    void* block = allocateHugePageBlock(bytes);
    ASSERT_NE(block, nullptr);
    const std::size_t alignment = bytes < 2 * kMiB ? kPooledBytes : 2 * kMiB;
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % alignment, 0u) << bytes;
    if (check_advice) {
      EXPECT_TRUE(advisedForHugePages(block)) << bytes << ": " << vmFlagsAt(block);
    }
    freeHugePageBlock(block, bytes);
  }
}

TEST(HugePages, FreedBlocksAreReusedForTheSameSize) {
  if (!usesHugePagePool(kPooledBytes)) GTEST_SKIP() << "no MADV_HUGEPAGE on this system";
  for (std::size_t bytes : {200 * std::size_t{1024}, 10 * kMiB}) {
    void* first = allocateHugePageBlock(bytes);
    freeHugePageBlock(first, bytes);
    void* second = allocateHugePageBlock(bytes);
    EXPECT_EQ(first, second) << bytes;
    freeHugePageBlock(second, bytes);
  }
}

TEST(HugePages, OnlyBlocksOfAtLeast64KiBComeFromThePool) {
  EXPECT_FALSE(usesHugePagePool(kPooledBytes - 1));
  if (!usesHugePagePool(kPooledBytes)) GTEST_SKIP() << "no MADV_HUGEPAGE on this system";
  EXPECT_TRUE(usesHugePagePool(kPooledBytes));
}

// Every size class of the slabs, up to the last one below 2 MiB (which rounds up to
// exactly 2 MiB: a class past the end of the free lists once), is freed and reused.
TEST(HugePages, EverySmallSizeClassIsReused) {
  if (!usesHugePagePool(kPooledBytes)) GTEST_SKIP() << "no MADV_HUGEPAGE on this system";
  for (std::size_t bytes = kPooledBytes; bytes < 2 * kMiB; bytes += kPooledBytes / 2) {
    for (std::size_t size : {bytes, bytes + 1, 2 * kMiB - 1}) {
      void* first = allocateHugePageBlock(size);
      ASSERT_NE(first, nullptr) << size;
      std::memset(first, 0x5A, size);
      freeHugePageBlock(first, size);
      void* second = allocateHugePageBlock(size);
      EXPECT_EQ(first, second) << size;
      freeHugePageBlock(second, size);
    }
  }
}

TEST(HugePages, VectorsKeepTheirContentsThroughGrowthAndCopies) {
  HugePageVector<std::uint32_t> values;
  for (std::uint32_t i = 0; i < 3000000; ++i) values.push_back(i * 2654435761u);  // grows through every size class
  bool intact = true;
  for (std::uint32_t i = 0; i < values.size(); ++i) intact = intact && values[i] == i * 2654435761u;
  EXPECT_TRUE(intact);
  const HugePageVector<std::uint32_t> copy = values;
  EXPECT_TRUE(copy == values);
  values.resize(10);
  values.shrink_to_fit();
  EXPECT_EQ(values[9], 9 * 2654435761u);
}

TEST(HugePages, ResizeDefaultInitialisesAndKeepsMemberInitialisers) {
  struct WithInitialiser {
    int value = 7;
  };
  HugePageVector<WithInitialiser> records;
  records.resize(100000);  // 400 KB: from the pool
  bool all_seven = true;
  for (const WithInitialiser& r : records) all_seven = all_seven && r.value == 7;
  EXPECT_TRUE(all_seven);
}

}  // namespace
}  // namespace ffraster
