// Tile buffers: one tile's colour and depth, private to a raster thread (GL 2.1 chapter 4's
// framebuffer, drawn a tile at a time).
//
// Contract: a TileBuffer holds a kTileSize x kTileSize tile's RGBA8 colour and its depth,
// with margins past the tile's last row and pixel that a block of the SIMD kernel may
// read and write back whole (RasterTarget::tile_buffer). Its depth is encoded: the
// 24-bit value d is held as the bits of float(d) (tileDepthFromUnorm24), which is exact
// and keeps d's order, so the depth test compares the bits. This header owns that one
// encoding: loadTileDepth encodes a row of a depth plane into a tile buffer,
// storeTileDepth decodes one back (with streaming stores). Framebuffer::loadTile and
// storeTile move whole tiles.
#ifndef FFRASTER_RASTER_TILE_BUFFER_H
#define FFRASTER_RASTER_TILE_BUFFER_H

#include <raster/tuning.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace ffraster {

// The unit of the raster stage's parallel work and of deferred clears (kTileBits,
// raster/tuning.h): a tile is only ever drawn by one thread at a time, so its pending flag
// needs no synchronisation.
inline constexpr int kTileSize = 1 << kTileBits;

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

// A row of `count` depth values of a plane at `in`, encoded into a tile buffer at `out`.
void loadTileDepth(std::uint32_t* out, const std::uint32_t* in, std::size_t count);
// A row of `count` encoded depth values of a tile buffer at `in`, decoded into a plane at
// `out` with streaming stores (the caller fences: raster/streaming_stores.h).
void storeTileDepth(std::uint32_t* out, const std::uint32_t* in, std::size_t count);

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

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TILE_BUFFER_H
