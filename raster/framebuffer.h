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

#include <raster/deferred_clear.h>
#include <raster/planes.h>
#include <raster/tile_buffer.h>

#include <glm/glm.hpp>

#include <cstdint>

namespace ffraster {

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
  static constexpr std::uint8_t kColorPending = DeferredClears::kColorPending;
  static constexpr std::uint8_t kDepthPending = DeferredClears::kDepthPending;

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
  mutable DeferredClears pending_;
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_FRAMEBUFFER_H
