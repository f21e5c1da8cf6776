// Huge pages: the pool's blocks are aligned, advised for huge pages, reused, and keep what
// is written into them; the memory of blocks no longer used goes back to the system (see
// huge_pages.h and huge_page_pool.h).
#include <raster/huge_page_pool.h>
#include <raster/huge_pages.h>

#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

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

// Resident pages of [block, block + bytes) by mincore(); -1 if any of it is unmapped.
long residentPages(const void* block, std::size_t bytes) {
  static const auto kPage = std::size_t(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> pages((bytes + kPage - 1) / kPage);
  if (::mincore(const_cast<void*>(block), bytes, pages.data()) != 0) return -1;
  return long(std::count_if(pages.begin(), pages.end(), [](unsigned char p) { return (p & 1) != 0; }));
}

// Whether [block, block + bytes) holds no resident page (unmapped, or its pages dropped).
bool released(const void* block, std::size_t bytes) { return residentPages(block, bytes) <= 0; }

// Whether this system drops an anonymous page advised MADV_DONTNEED (a later read gives
// zero). qemu-user, which the ARM64 CI step runs the core tests under, may ignore it.
bool systemDropsPagesOnDontNeed() {
  const auto page = std::size_t(::sysconf(_SC_PAGESIZE));
  void* probe = ::mmap(nullptr, page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (probe == MAP_FAILED) return false;
  *static_cast<volatile unsigned char*>(probe) = 1;
  const bool dropped = ::madvise(probe, page, MADV_DONTNEED) == 0 && *static_cast<volatile unsigned char*>(probe) == 0;
  ::munmap(probe, page);
  return dropped;
}

long pagesIn(std::size_t bytes) { return long(bytes / std::size_t(::sysconf(_SC_PAGESIZE))); }

// The process's resident set, from /proc/self/statm.
std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * std::size_t(::sysconf(_SC_PAGESIZE));
}

#if defined(FFRASTER_HUGE_PAGE_POOL)

constexpr HugePagePool::Limits kKeepForAnHour{std::chrono::hours(1), 8 * kMiB, 256 * kMiB};

// The per-frame case: a block freed and asked for again is the same memory, its pages and
// bytes still there (nothing was released in between).
TEST(HugePagePool, SameSizeReuseKeepsPagesAndBytes) {
  HugePagePool pool(kKeepForAnHour);
  for (std::size_t bytes : {256 * std::size_t{1024}, 8 * kMiB}) {
    auto* first = static_cast<unsigned char*>(pool.allocate(bytes));
    ASSERT_NE(first, nullptr);
    std::memset(first, 0xA5, bytes);
    const std::size_t cached = pool.bytesCached();
    pool.free(first, bytes);
    EXPECT_EQ(pool.bytesCached(), cached + bytes);
    auto* second = static_cast<unsigned char*>(pool.allocate(bytes));
    EXPECT_EQ(first, second) << bytes;
    EXPECT_EQ(residentPages(second, bytes), pagesIn(bytes)) << bytes;
    EXPECT_TRUE(std::all_of(second, second + bytes, [](unsigned char b) { return b == 0xA5; })) << bytes;
    pool.free(second, bytes);
  }
}

// Cached large blocks are kept up to the bytes in use (or the floor), the oldest unmapped
// first; when the working set goes, its cache goes with it.
TEST(HugePagePool, CachedLargeBlocksFollowTheBytesInUse) {
  HugePagePool pool(kKeepForAnHour);
  void* frame = pool.allocate(40 * kMiB);  // the working set of a large frame
  void* pieces[3];
  for (void*& piece : pieces) {
    piece = pool.allocate(16 * kMiB);
    ASSERT_NE(piece, nullptr);
    std::memset(piece, 1, 16 * kMiB);
  }
  for (void* piece : pieces) pool.free(piece, 16 * kMiB);
  EXPECT_EQ(pool.bytesInUse(), 40 * kMiB);
  EXPECT_EQ(pool.bytesCached(), 32 * kMiB);  // two of three: within the 40 MiB in use
  EXPECT_TRUE(released(pieces[0], 16 * kMiB)) << "the oldest is unmapped";
  EXPECT_EQ(residentPages(pieces[2], 16 * kMiB), pagesIn(16 * kMiB));
  pool.free(frame, 40 * kMiB);
  EXPECT_EQ(pool.bytesInUse(), 0u);
  EXPECT_EQ(pool.bytesCached(), 0u);  // each block is larger than the 8 MiB floor
  for (void* piece : pieces) EXPECT_TRUE(released(piece, 16 * kMiB));
  void* again = pool.allocate(16 * kMiB);  // a fresh mapping, usable
  ASSERT_NE(again, nullptr);
  std::memset(again, 2, 16 * kMiB);
  EXPECT_EQ(residentPages(again, 16 * kMiB), pagesIn(16 * kMiB));
  pool.free(again, 16 * kMiB);
}

// A cached block unused for longer than `idle` is released at the pool's next call: a large
// one unmapped, a slab piece's pages dropped; the piece is handed out again, as zeros, and
// is usable.
TEST(HugePagePool, IdleBlocksAreReleased) {
  HugePagePool pool({std::chrono::milliseconds(50), 64 * kMiB, 256 * kMiB});
  constexpr std::size_t kPiece = 512 * 1024, kLarge = 6 * kMiB;
  auto* piece = static_cast<unsigned char*>(pool.allocate(kPiece));
  void* large = pool.allocate(kLarge);
  ASSERT_NE(piece, nullptr);
  ASSERT_NE(large, nullptr);
  std::memset(piece, 0x5A, kPiece);
  std::memset(large, 0x5A, kLarge);
  pool.free(piece, kPiece);
  pool.free(large, kLarge);
  pool.releaseIdle();  // not idle yet
  EXPECT_EQ(pool.bytesCached(), kPiece + kLarge);
  EXPECT_EQ(residentPages(piece, kPiece), pagesIn(kPiece));
  EXPECT_EQ(residentPages(large, kLarge), pagesIn(kLarge));
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  void* other = pool.allocate(3 * kMiB);  // any call releases what has been idle
  EXPECT_EQ(pool.bytesCached(), 0u);
  EXPECT_TRUE(released(large, kLarge));
  const bool dropped = systemDropsPagesOnDontNeed();
  if (dropped) {
    EXPECT_EQ(residentPages(piece, kPiece), 0);
  }
  auto* reused = static_cast<unsigned char*>(pool.allocate(kPiece));
  EXPECT_EQ(reused, piece);
  if (dropped) {
    EXPECT_TRUE(std::all_of(reused, reused + kPiece, [](unsigned char b) { return b == 0; }));
  }
  std::memset(reused, 0x33, kPiece);
  EXPECT_TRUE(std::all_of(reused, reused + kPiece, [](unsigned char b) { return b == 0x33; }));
  EXPECT_EQ(residentPages(reused, kPiece), pagesIn(kPiece));
  pool.free(reused, kPiece);
  pool.free(other, 3 * kMiB);
}

#endif

// Through the allocator: a large buffer's memory goes back to the system when it is freed
// while little else is in use (the cache keeps at most kCachedFloorBytes then).
TEST(HugePages, AFreedLargeBufferLeavesTheResidentSet) {
  if (!usesHugePagePool(kPooledBytes)) GTEST_SKIP() << "no MADV_HUGEPAGE on this system";
  constexpr std::size_t kBytes = 128 * kMiB;
  const std::size_t before = residentBytes();
  {
    HugePageVector<std::uint8_t> big(kBytes);
    std::memset(big.data(), 7, kBytes);
    EXPECT_GE(residentBytes(), before + kBytes - 8 * kMiB);
  }
  EXPECT_LT(residentBytes(), before + kCachedFloorBytes + 8 * kMiB);
}

}  // namespace
}  // namespace ffraster
