// Framebuffer: the colour, depth and AOV buffers a draw writes (GL 2.1 chapter 4).
//
// Contract: colour is RGBA with 8 bits a channel; depth holds 24-bit unsigned normalised
// values in uint32 (cleared to 0xFFFFFF, i.e. 1.0; a value above 0xFFFFFF written through
// depthRow is not kept by a draw that reaches its tile: tile buffers hold 24 bits). Row 0
// is the TOP row of the image, as in a window-system buffer, so pixel (x, y) lives at
// index y * width + x. The optional AOV planes (enabled with enableAovs) receive, per
// covered pixel, the interpolated eye-space normal (renormalised), eye-space position and
// surface parameters (u, v), and the ids of what covers it: the draw's object id
// (DrawOptions::object_id) and the triangle's index in its draw's index list (clipped
// pieces keep their triangle's); cleared to 0.
//
// clear() is deferred: it records the clear values and marks the colour and the depth of
// every kTileSize tile pending. The raster stage clears a tile just before it first draws
// into it (in its TileBuffer with loadTile, or in cache in the planes with prepareRect);
// resolveColorClears() clears the colour (and AOVs) still pending, resolveClears() the
// depth too. A draw resolves the colour at its end, in parallel: the image is complete
// when it returns. The depth of a tile no triangle reached stays pending (a GPU's fast
// clear: the tile is marked, not written) until a draw reaches the tile or a reader asks
// for depth. Every accessor resolves what it exposes first, so no caller ever sees a
// pixel from before the clear. A new framebuffer starts with a pending clear to colour
// (0, 0, 0, 0) and depth 1.0, so its planes are first written where they are drawn, not
// when they are allocated.
#ifndef FFRASTER_RASTER_FRAMEBUFFER_H
#define FFRASTER_RASTER_FRAMEBUFFER_H

#include <raster/huge_pages.h>
#include <raster/tuning.h>

#include <glm/glm.hpp>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <utility>
#include <vector>

namespace ffraster {

inline constexpr std::uint32_t kDepthMax = 0xFFFFFFu;  // 2^24 - 1, a 24-bit depth buffer

// A tile buffer's depth (TileBuffer) holds each 24-bit value d as the bits of float(d):
// exact (d < 2^24), and ordered as d is (non-negative floats order as their bits read as
// integers), so the depth test compares the bits as it would compare d. The SIMD kernel
// then makes a fragment's depth with one rounding instruction and no conversion to an
// integer. loadTile encodes, storeTile decodes; the planes hold d itself.
inline std::uint32_t tileDepthFromUnorm24(std::uint32_t depth) {
  const float value = float(std::int32_t(depth));
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}
inline std::uint32_t unorm24FromTileDepth(std::uint32_t bits) {
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return std::uint32_t(std::int32_t(value));
}

// The unit of the raster stage's parallel work and of deferred clears (kTileBits,
// raster/tuning.h): a tile is only ever drawn by one thread at a time, so its pending flag
// needs no synchronisation.
inline constexpr int kTileSize = 1 << kTileBits;

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open
};

// A plane of pixels. Its storage is not written when allocated: the first touch of its
// pages is the deferred clear's (or the draw's), tile by tile on the raster threads, in
// parallel and in cache, instead of a single-threaded fill of 16-100 MB before the draw.
template <typename T>
using Plane = HugePageVector<T>;

struct AovBuffers {
  Plane<glm::vec3> eye_normal;
  Plane<glm::vec3> eye_position;
  Plane<glm::vec2> uv;
  Plane<std::uint32_t> object_id;
  Plane<std::uint32_t> primitive_id;
};

// Raw pixel access for the raster stage, valid inside the rectangle it was prepared for:
// pixel (x, y) is colorRow(y)[4 * (x - x_origin)] and depthRow(y)[x - x_origin]. The
// framebuffer's own planes have origin (0, 0) and a stride of its width; a tile buffer's
// origin is its tile's corner.
struct RasterTarget {
  std::uint8_t* color;   // RGBA8, row-major
  std::uint32_t* depth;  // row-major
  AovBuffers* aovs;      // nullptr without AOVs (only the framebuffer's own planes have them)
  int stride;            // pixels from one row to the next
  int x_origin = 0, y_origin = 0;
  // True for a tile buffer (private to its thread, with margins): the colour and depth of the
  // kTileMarginRows rows below any row of the tile and of the kTileMarginPixels pixels
  // after any pixel may be read and written back, so the SIMD kernel reads and writes whole
  // blocks (which later loads of the same pixels take straight from the store) instead of
  // masked lanes (which they must wait for until the store has reached the cache, and
  // whose masked stores cost more); and its depth is encoded (tileDepthFromUnorm24).
  bool tile_buffer = false;
  std::uint8_t* colorRow(int y) const { return color + std::size_t(y - y_origin) * stride * 4; }
  std::uint32_t* depthRow(int y) const { return depth + std::size_t(y - y_origin) * stride; }
};

// One tile's colour and depth in buffers of their own (Framebuffer::loadTile, storeTile).
// A raster thread reuses its buffer from tile to tile, so it stays in cache: the tile's
// clear is written there, not to the framebuffer (which would read every line for
// ownership first), and the framebuffer is written once per visit of the tile (per batch
// that reaches it), with streaming stores.
// Its depth is encoded (tileDepthFromUnorm24), and its colour and depth have margins
// (RasterTarget::tile_buffer): the pixels past its last row that a block of a rectangle in
// the tile may reach, rows of kTileSize pixels.
inline constexpr int kTileMarginRows = 3;     // a block of 4 rows starting at the tile's last row
inline constexpr int kTileMarginPixels = 7;  // a block row of 8 pixels starting at a row's last pixel
struct TileBuffer {
  static constexpr std::size_t kPixels = std::size_t(kTileSize) * (kTileSize + kTileMarginRows) + kTileMarginPixels;
  std::vector<std::uint32_t> color = std::vector<std::uint32_t>(kPixels);  // RGBA8
  std::vector<std::uint32_t> depth = std::vector<std::uint32_t>(kPixels);
};

class Framebuffer {
 public:
  Framebuffer(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // glClear of the colour (converted to 8 bits like a fragment) and depth (to 1.0),
  // deferred per tile (see the contract above).
  void clear(const glm::vec4& clear_color);
  void enableAovs();
  bool hasAovs() const { return has_aovs_; }

  std::uint8_t* colorRow(int y) { resolveColorClears(); return color_.data() + std::size_t(y) * width_ * 4; }
  std::uint32_t* depthRow(int y) { resolveClears(); return depth_.data() + std::size_t(y) * width_; }
  const Plane<std::uint8_t>& color() const { resolveColorClears(); return color_; }
  const Plane<std::uint32_t>& depth() const { resolveClears(); return depth_; }
  AovBuffers& aovs() { resolveColorClears(); return aovs_; }
  const AovBuffers& aovs() const { resolveColorClears(); return aovs_; }

  int tileColumns() const { return (width_ + kTileSize - 1) / kTileSize; }
  int tileRows() const { return (height_ + kTileSize - 1) / kTileSize; }
  PixelRect tileRect(int tile_x, int tile_y) const;

  // For the raster stage: performs the pending clears of the tiles that meet the
  // non-empty rectangle and returns raw access to it. Callers drawing concurrently must
  // work on disjoint tiles.
  RasterTarget prepareRect(const PixelRect& rect) {
    if (pending_.parts.load(std::memory_order_relaxed)) clearPendingTiles(rect);
    return {color_.data(), depth_.data(), has_aovs_ ? &aovs_ : nullptr, width_};
  }
  // For the raster stage, without AOVs: tile `rect` (tileRect of one tile) in `buffer`,
  // cleared there if its clear is pending, else copied from the planes; once drawn,
  // storeTile writes it back with streaming stores and only then marks the tile's clear
  // done (until then the planes keep the tile's old pixels, and an accessor would still
  // clear them). Callers drawing concurrently must work on different tiles.
  RasterTarget loadTile(const PixelRect& rect, TileBuffer& buffer);
  void storeTile(const PixelRect& rect, const TileBuffer& buffer);
  // Clear every tile's pending colour (and AOVs), or everything still pending, in parallel
  // on the calling task arena's threads. Safe to call from several readers at once.
  void resolveColorClears() const { resolve(kColorPending); }
  void resolveClears() const { resolve(kColorPending | kDepthPending); }

  // Bytes the buffers of a width x height framebuffer take, with or without AOVs.
  static std::uint64_t bytesNeeded(int width, int height, bool with_aovs);

 private:
  // The parts of a tile that may wait for the recorded clear (bits of a pending flag).
  static constexpr std::uint8_t kColorPending = 1;  // colour, and the AOVs with it
  static constexpr std::uint8_t kDepthPending = 2;

  // Which tiles still wait for the recorded clear, and in which parts. Copyable and movable
  // (a copy gets its own mutex); the moves do not throw, so a framebuffer moves (never
  // copies) when a container of them grows.
  struct PendingClears {
    std::vector<std::uint8_t> tiles;  // per tile, row-major: its pending parts
    // The parts some tile may still have pending (tiles drawn since do not unset them).
    std::atomic<std::uint8_t> parts{0};
    std::mutex resolving;  // serialises concurrent resolves of const readers
    PendingClears() = default;
    PendingClears(const PendingClears& other) : tiles(other.tiles), parts(other.parts.load()) {}
    PendingClears(PendingClears&& other) noexcept : tiles(std::move(other.tiles)), parts(other.parts.exchange(0)) {}
    PendingClears& operator=(const PendingClears& other) {
      tiles = other.tiles;
      parts = other.parts.load();
      return *this;
    }
    PendingClears& operator=(PendingClears&& other) noexcept {
      tiles = std::move(other.tiles);
      parts = other.parts.exchange(0);
      return *this;
    }
  };

  std::uint8_t& pendingFlag(int tile_x, int tile_y) const {
    return pending_.tiles[std::size_t(tile_y) * tileColumns() + tile_x];
  }
  void resolve(std::uint8_t parts) const;
  void clearPendingTiles(const PixelRect& rect);
  void clearColorPixels(std::uint8_t* color, std::size_t count, bool streaming) const;
  void clearDepthPixels(std::uint32_t* depth, std::size_t count, bool streaming) const;
  // The given parts of pixels [x0, x1) of rows [y0, y1) take the clear values.
  void clearSpan(int x0, int x1, int y0, int y1, std::uint8_t parts, bool streaming) const;
  void clearAovSpan(std::size_t first, std::size_t count) const;

  int width_;
  int height_;
  // Mutable: a const reader may perform a pending clear, which changes no observable pixel.
  mutable Plane<std::uint8_t> color_;
  mutable Plane<std::uint32_t> depth_;
  bool has_aovs_ = false;
  mutable AovBuffers aovs_;
  std::uint8_t clear_rgba_[4] = {0, 0, 0, 0};
  mutable PendingClears pending_;
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_FRAMEBUFFER_H
