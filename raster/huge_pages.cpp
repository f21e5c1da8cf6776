// Huge pages: the block pool behind HugePageAllocator; see huge_pages.h for the contract.
#include <raster/huge_pages.h>

#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace ffraster {

#if defined(__linux__) && defined(MADV_HUGEPAGE)

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kSlabBytes = std::size_t{8} << 20;
constexpr std::size_t kGrain = kPooledBytes;  // size classes of slab blocks
constexpr std::size_t kSmallClasses = kHugePage / kGrain + 1;  // 64 KiB .. 2 MiB, by 64 KiB

std::size_t roundUp(std::size_t bytes, std::size_t unit) { return (bytes + unit - 1) / unit * unit; }

// `bytes` (a multiple of 2 MiB) of fresh zero pages, 2 MiB-aligned, advised for huge pages.
void* mapAligned(std::size_t bytes) {
  const std::size_t reserved = bytes + kHugePage;
  void* start = ::mmap(nullptr, reserved, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (start == MAP_FAILED) return nullptr;
  const auto begin = reinterpret_cast<std::uintptr_t>(start);
  const std::uintptr_t aligned = roundUp(begin, kHugePage);
  if (aligned > begin) ::munmap(start, aligned - begin);
  const std::size_t tail = begin + reserved - (aligned + bytes);
  if (tail > 0) ::munmap(reinterpret_cast<void*>(aligned + bytes), tail);
  void* block = reinterpret_cast<void*>(aligned);
  ::madvise(block, bytes, MADV_HUGEPAGE);  // a hint: refused, the pages are only smaller
  return block;
}

class HugePagePool {
 public:
  void* allocate(std::size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes < kHugePage ? allocateSmall(roundUp(bytes, kGrain)) : allocateLarge(roundUp(bytes, kHugePage));
  }

  void free(void* block, std::size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (bytes < kHugePage) {
      // A list that cannot grow loses the block (a slab's piece cannot be unmapped alone);
      // free() is reached from noexcept deallocate().
      try {
        small_free_[roundUp(bytes, kGrain) / kGrain].push_back(block);
      } catch (const std::bad_alloc&) {
      }
      return;
    }
    const std::size_t size = roundUp(bytes, kHugePage);
    try {
      large_free_.push_back({block, size});
    } catch (const std::bad_alloc&) {
      ::munmap(block, size);
      return;
    }
    cached_large_ += size;
    while (cached_large_ > kCachedLargeBytes) {  // the oldest go back to the system
      ::munmap(large_free_.front().block, large_free_.front().bytes);
      cached_large_ -= large_free_.front().bytes;
      large_free_.erase(large_free_.begin());
    }
  }

 private:
  struct LargeBlock {
    void* block;
    std::size_t bytes;
  };

  // A freed block of this class, else the next piece of the current slab (a slab's tail
  // too short for the request stays unused).
  void* allocateSmall(std::size_t bytes) {
    std::vector<void*>& free_list = small_free_[bytes / kGrain];
    if (!free_list.empty()) {
      void* block = free_list.back();
      free_list.pop_back();
      return block;
    }
    if (slab_left_ < bytes) {
      slab_next_ = static_cast<char*>(mapAligned(kSlabBytes));
      slab_left_ = slab_next_ ? kSlabBytes : 0;
      if (!slab_next_) return nullptr;
    }
    void* block = slab_next_;
    slab_next_ += bytes;
    slab_left_ -= bytes;
    return block;
  }

  void* allocateLarge(std::size_t bytes) {
    for (std::size_t i = large_free_.size(); i-- > 0;) {  // the most recently freed first
      if (large_free_[i].bytes != bytes) continue;
      void* block = large_free_[i].block;
      large_free_.erase(large_free_.begin() + std::ptrdiff_t(i));
      cached_large_ -= bytes;
      return block;
    }
    return mapAligned(bytes);
  }

  std::mutex mutex_;
  std::vector<void*> small_free_[kSmallClasses];
  char* slab_next_ = nullptr;
  std::size_t slab_left_ = 0;
  std::vector<LargeBlock> large_free_;
  std::size_t cached_large_ = 0;
};

// Never destroyed: thread-local buffers may return their blocks during exit.
HugePagePool& pool() {
  static HugePagePool* const instance = new HugePagePool;
  return *instance;
}

}  // namespace

bool usesHugePagePool(std::size_t bytes) { return bytes >= kPooledBytes; }

void adviseHugePages(const void* data, std::size_t bytes) {
  if (bytes < kHugePage) return;
  static const auto kPage = std::uintptr_t(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(data) & ~(kPage - 1);
  const std::uintptr_t end = roundUp(reinterpret_cast<std::uintptr_t>(data) + bytes, kPage);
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
