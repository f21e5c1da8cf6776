// Huge page pool: the blocks behind HugePageAllocator (huge_pages.h), and when their memory
// goes back to the system.
//
// Contract: allocate(bytes) gives a block of at least `bytes` (nullptr if the system has
// none to give), advised MADV_HUGEPAGE: below 2 MiB a piece of a shared 8 MiB slab, in
// multiples of 64 KiB and aligned to 64 KiB; from 2 MiB its own 2 MiB-aligned mapping,
// rounded up to 2 MiB. free(block, bytes) (the same `bytes`) keeps the block, resident, for
// the next request that rounds to the same size, so that a sequence asking for the same
// sizes every frame faults its pages in once and makes no system call after its first
// frames. The cache follows the working set:
//  - Large blocks stay cached, resident, up to max(cache_floor, bytes in use) and never past
//    cache_limit; beyond that the oldest are unmapped as blocks are freed. A working set that
//    shrinks (a lower resolution, no AOVs) keeps at most what it uses.
//  - A cached block unused for longer than `idle` is released at the pool's next call (or
//    by releaseIdle()): a large block is unmapped; a slab piece is advised MADV_DONTNEED (its
//    pages go back, the piece stays for its size class and is handed out again as zero
//    pages), since a piece of a slab cannot be unmapped alone.
// A block's bytes are whatever was last written there, or zeros: callers write before they
// read. Thread-safe. Linux only (FFRASTER_HUGE_PAGE_POOL); elsewhere the allocator uses
// operator new.
#ifndef FFRASTER_RASTER_HUGE_PAGE_POOL_H
#define FFRASTER_RASTER_HUGE_PAGE_POOL_H

#include <chrono>
#include <cstddef>
#include <mutex>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__linux__) && defined(MADV_HUGEPAGE)
#define FFRASTER_HUGE_PAGE_POOL 1
#endif

namespace ffraster {

#if defined(FFRASTER_HUGE_PAGE_POOL)

class HugePagePool {
 public:
  using Clock = std::chrono::steady_clock;
  struct Limits {
    Clock::duration idle;      // a cached block unused this long is released
    std::size_t cache_floor;   // large blocks cached whatever the bytes in use
    std::size_t cache_limit;   // large blocks cached at most
  };

  explicit HugePagePool(const Limits& limits) : limits_(limits) {}
  HugePagePool(const HugePagePool&) = delete;
  HugePagePool& operator=(const HugePagePool&) = delete;

  void* allocate(std::size_t bytes);
  void free(void* block, std::size_t bytes) noexcept;
  void releaseIdle();  // what has been unused for longer than limits.idle, now

  std::size_t bytesInUse() const;
  std::size_t bytesCached() const;  // kept resident for reuse, large blocks and pieces

 private:
  static constexpr std::size_t kSmallClasses = 33;  // 64 KiB .. 2 MiB, by 64 KiB
  struct Cached {
    void* block;
    std::size_t bytes;
    Clock::time_point freed;
  };
  // Freed pieces of one size class, oldest first; the first `released` have no pages.
  struct PieceList {
    std::vector<Cached> pieces;
    std::size_t released = 0;
  };

  void* allocateSmall(std::size_t bytes);
  void* allocateLarge(std::size_t bytes);
  void trimLarge();
  void unmapOldestLarge(std::size_t count);
  void releaseIdleLocked(Clock::time_point now);
  void releaseIdlePieces(PieceList& list, Clock::time_point before);

  const Limits limits_;
  mutable std::mutex mutex_;
  std::vector<PieceList> piece_lists_ = std::vector<PieceList>(kSmallClasses);
  char* slab_next_ = nullptr;
  std::size_t slab_left_ = 0;
  std::vector<Cached> large_free_;  // oldest first
  std::size_t in_use_ = 0;
  std::size_t cached_large_ = 0;
  std::size_t cached_pieces_ = 0;  // resident ones only
  Clock::time_point next_sweep_{};
};

#endif

}  // namespace ffraster

#endif  // FFRASTER_RASTER_HUGE_PAGE_POOL_H
