// Huge pages: the block pool behind HugePageAllocator; see huge_pages.h for the contract.
#include <raster/huge_pages.h>

#include <raster/huge_page_pool.h>

#include <chrono>
#include <cstdint>

#if defined(__linux__)
#include <unistd.h>
#endif

namespace ffraster {

#if defined(FFRASTER_HUGE_PAGE_POOL)

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// Never destroyed: thread-local buffers may return their blocks during exit.
HugePagePool& pool() {
  static HugePagePool* const instance = new HugePagePool({kReleaseIdleAfter, kCachedFloorBytes, kCachedLargeBytes});
  return *instance;
}

}  // namespace

bool usesHugePagePool(std::size_t bytes) { return bytes >= kPooledBytes; }

void adviseHugePages(const void* data, std::size_t bytes) {
  if (bytes < kHugePage) return;
  static const auto kPage = std::uintptr_t(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(data) & ~(kPage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes + kPage - 1) & ~(kPage - 1);
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}
void* allocateHugePageBlock(std::size_t bytes) { return pool().allocate(bytes); }
void freeHugePageBlock(void* block, std::size_t bytes) { pool().free(block, bytes); }

#else  // no transparent huge pages: everything from operator new

bool usesHugePagePool(std::size_t) { return false; }
void adviseHugePages(const void*, std::size_t) {}
void* allocateHugePageBlock(std::size_t) { return nullptr; }
void freeHugePageBlock(void*, std::size_t) {}

#endif

}  // namespace ffraster
