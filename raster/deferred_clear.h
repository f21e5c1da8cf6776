// Deferred clears: which tiles of a framebuffer still wait for its recorded glClear, and
// in which parts (colour with the AOVs, depth).
//
// Contract: `tiles` has one flag a tile, row-major, of kColorPending and kDepthPending
// bits; `parts` is the union of the bits some tile may still have (a tile drawn since does
// not unset them: a reader that finds it zero knows nothing is pending). A tile's flag is
// only touched by the one thread drawing the tile; `resolving` serialises readers that
// resolve what is pending. Copyable and movable (a copy gets its own mutex); the moves do
// not throw, so a framebuffer moves (never copies) when a container of them grows.
#ifndef FFRASTER_RASTER_DEFERRED_CLEAR_H
#define FFRASTER_RASTER_DEFERRED_CLEAR_H

#include <atomic>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace ffraster {

struct DeferredClears {
  static constexpr std::uint8_t kColorPending = 1;  // colour, and the AOVs with it
  static constexpr std::uint8_t kDepthPending = 2;

  std::vector<std::uint8_t> tiles;  // per tile, row-major: its pending parts
  std::atomic<std::uint8_t> parts{0};
  std::mutex resolving;

  DeferredClears() = default;
  DeferredClears(const DeferredClears& other) : tiles(other.tiles), parts(other.parts.load()) {}
  DeferredClears(DeferredClears&& other) noexcept : tiles(std::move(other.tiles)), parts(other.parts.exchange(0)) {}
  DeferredClears& operator=(const DeferredClears& other) {
    tiles = other.tiles;
    parts = other.parts.load();
    return *this;
  }
  DeferredClears& operator=(DeferredClears&& other) noexcept {
    tiles = std::move(other.tiles);
    parts = other.parts.exchange(0);
    return *this;
  }
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_DEFERRED_CLEAR_H
