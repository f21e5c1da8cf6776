// Huge page pool: see huge_page_pool.h for the contract.
#include <raster/huge_page_pool.h>

#if defined(FFRASTER_HUGE_PAGE_POOL)

#include <algorithm>
#include <cstdint>
#include <new>

namespace ffraster {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kSlabBytes = std::size_t{8} << 20;
constexpr std::size_t kGrain = std::size_t{64} << 10;  // size classes of slab pieces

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

}  // namespace

void* HugePagePool::allocate(std::size_t bytes) {
  const std::lock_guard<std::mutex> lock(mutex_);
  releaseIdleLocked(Clock::now());
  const std::size_t size = bytes < kHugePage ? roundUp(bytes, kGrain) : roundUp(bytes, kHugePage);
  void* block = size < kHugePage ? allocateSmall(size) : allocateLarge(size);
  if (block) in_use_ += size;
  return block;
}

void HugePagePool::free(void* block, std::size_t bytes) noexcept {
  const std::lock_guard<std::mutex> lock(mutex_);
  const Clock::time_point now = Clock::now();
  releaseIdleLocked(now);
  const std::size_t size = bytes < kHugePage ? roundUp(bytes, kGrain) : roundUp(bytes, kHugePage);
  in_use_ -= size;
  if (size < kHugePage) {
    // A list that cannot grow loses the piece (a slab's piece cannot be unmapped alone).
    try {
      piece_lists_[size / kGrain].pieces.push_back({block, size, now});
      cached_pieces_ += size;
    } catch (const std::bad_alloc&) {
    }
    return;
  }
  try {
    large_free_.push_back({block, size, now});
  } catch (const std::bad_alloc&) {
    ::munmap(block, size);
    return;
  }
  cached_large_ += size;
  trimLarge();
}

void HugePagePool::releaseIdle() {
  const std::lock_guard<std::mutex> lock(mutex_);
  next_sweep_ = {};
  releaseIdleLocked(Clock::now());
}

std::size_t HugePagePool::bytesInUse() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return in_use_;
}

std::size_t HugePagePool::bytesCached() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return cached_large_ + cached_pieces_;
}

// The most recently freed piece of this class, else the next piece of the current slab (a
// slab's tail too short for the request stays unused).
void* HugePagePool::allocateSmall(std::size_t bytes) {
  PieceList& list = piece_lists_[bytes / kGrain];
  if (!list.pieces.empty()) {
    void* block = list.pieces.back().block;
    list.pieces.pop_back();
    if (list.released > list.pieces.size()) {
      list.released = list.pieces.size();  // a released piece: nothing resident to count
    } else {
      cached_pieces_ -= bytes;
    }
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

void* HugePagePool::allocateLarge(std::size_t bytes) {
  for (std::size_t i = large_free_.size(); i-- > 0;) {  // the most recently freed first
    if (large_free_[i].bytes != bytes) continue;
    void* block = large_free_[i].block;
    large_free_.erase(large_free_.begin() + std::ptrdiff_t(i));
    cached_large_ -= bytes;
    return block;
  }
  return mapAligned(bytes);
}

// The oldest large blocks go back until the cache is within its bound for the bytes in use.
void HugePagePool::trimLarge() {
  const std::size_t bound = std::min(limits_.cache_limit, std::max(limits_.cache_floor, in_use_));
  std::size_t count = 0;
  for (std::size_t cached = cached_large_; cached > bound; cached -= large_free_[count++].bytes) {
  }
  unmapOldestLarge(count);
}

void HugePagePool::unmapOldestLarge(std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    ::munmap(large_free_[i].block, large_free_[i].bytes);
    cached_large_ -= large_free_[i].bytes;
  }
  large_free_.erase(large_free_.begin(), large_free_.begin() + std::ptrdiff_t(count));
}

// At most a few times per `idle`: a sweep looks at every size class.
void HugePagePool::releaseIdleLocked(Clock::time_point now) {
  if (now < next_sweep_) return;
  next_sweep_ = now + limits_.idle / 4;
  const Clock::time_point before = now - limits_.idle;
  std::size_t idle = 0;
  while (idle < large_free_.size() && large_free_[idle].freed < before) ++idle;
  unmapOldestLarge(idle);
  for (PieceList& list : piece_lists_) releaseIdlePieces(list, before);
}

void HugePagePool::releaseIdlePieces(PieceList& list, Clock::time_point before) {
  while (list.released < list.pieces.size() && list.pieces[list.released].freed < before) {
    const Cached& piece = list.pieces[list.released++];
    ::madvise(piece.block, piece.bytes, MADV_DONTNEED);
    cached_pieces_ -= piece.bytes;
  }
}

}  // namespace ffraster

#endif  // FFRASTER_HUGE_PAGE_POOL
