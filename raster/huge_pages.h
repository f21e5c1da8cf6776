// Huge pages: an allocator for the big buffers of a frame (framebuffer planes, the draw's
// workspace, the encoders' buffers), whose pages are faulted in 2 MiB at a time.
//
// Contract: HugePageAllocator<T> is a standard allocator. Blocks of at least kPooledBytes
// come from anonymous mappings aligned to 2 MiB and advised MADV_HUGEPAGE (Linux
// transparent huge pages, which this machine class enables in `madvise` mode): the first
// touch of 2 MiB costs one page fault instead of 512, and a page fault costs ~10 us on a
// virtual machine, more than most of a frame's work on the page. Blocks below 2 MiB are
// carved from shared 8 MiB slabs in multiples of 64 KiB; larger ones get their own
// mapping, rounded up to 2 MiB. Freed blocks are kept, resident, for the next request of
// their size (a sequence asks for the same sizes every frame, so it faults its pages in
// once), and the memory of sizes no longer asked for goes back (raster/huge_page_pool.h):
// cached large blocks beyond max(kCachedFloorBytes, the bytes in use), or beyond
// kCachedLargeBytes, are unmapped, oldest first, and a cached block unused for
// kReleaseIdleAfter is released (a large one unmapped, a slab piece's pages dropped). So a
// long-lived process that changes resolution or scene keeps about its current working set.
// Smaller blocks, and every block on a system without MADV_HUGEPAGE, come from operator
// new. Thread-safe.
// adviseHugePages(data, bytes) gives the same hint for memory allocated elsewhere (a
// std::vector's storage, before it is first touched): the 2 MiB-aligned stretches inside
// it get huge pages, its ends ordinary ones.
// Only performance changes: the bytes of a buffer are what its writer puts there. A block
// is not zeroed (a reused one holds old bytes, or zeros if its pages were released), and
// construct() without arguments default-initialises, so resize() leaves elements without
// initialisers (bytes, ints, glm vectors) unwritten: the owner writes them before anyone
// reads them. Element types with default member initialisers get them as usual.
#ifndef FFRASTER_RASTER_HUGE_PAGES_H
#define FFRASTER_RASTER_HUGE_PAGES_H

#include <chrono>
#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace ffraster {

inline constexpr std::size_t kPooledBytes = std::size_t{64} << 10;
inline constexpr std::size_t kCachedLargeBytes = std::size_t{256} << 20;
inline constexpr std::size_t kCachedFloorBytes = std::size_t{32} << 20;
inline constexpr std::chrono::seconds kReleaseIdleAfter{5};

// The pool behind the allocator: a block of at least `bytes` (nullptr if the system has
// none to give), and its return (the same `bytes`).
void* allocateHugePageBlock(std::size_t bytes);
void freeHugePageBlock(void* block, std::size_t bytes);
void adviseHugePages(const void* data, std::size_t bytes);
// Whether blocks of this size come from the pool (else from operator new).
bool usesHugePagePool(std::size_t bytes);

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (usesHugePagePool(bytes)) {
      if (void* block = allocateHugePageBlock(bytes)) return static_cast<T*>(block);
      throw std::bad_alloc();
    }
    return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (usesHugePagePool(bytes)) {
      freeHugePageBlock(p, bytes);
    } else {
      ::operator delete(p, std::align_val_t(alignof(T)));
    }
  }
  // Default-initialisation for resize(n) and emplace_back(): see the contract.
  template <typename U>
  void construct(U* p) noexcept(noexcept(U())) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <typename T, typename U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept { return true; }
template <typename T, typename U>
bool operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) noexcept { return false; }

template <typename T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace ffraster

#endif  // FFRASTER_RASTER_HUGE_PAGES_H
