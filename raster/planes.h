// Planes: the pixel storage a draw writes, and the raw access the raster stage gets to it.
//
// Contract: a Plane is a row-major array of one value a pixel, in huge-page-backed memory
// whose pages are first touched where the deferred clear or a draw writes them (not when
// the plane is allocated). AovBuffers are the optional AOV planes; RasterTarget is the
// raster stage's view of a rectangle of planes (the framebuffer's own, or a TileBuffer's,
// raster/tile_buffer.h). Depth planes hold 24-bit unsigned normalised values in uint32.
#ifndef FFRASTER_RASTER_PLANES_H
#define FFRASTER_RASTER_PLANES_H

#include <raster/huge_pages.h>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>

namespace ffraster {

inline constexpr std::uint32_t kDepthMax = 0xFFFFFFu;  // 2^24 - 1, a 24-bit depth buffer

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

}  // namespace ffraster

#endif  // FFRASTER_RASTER_PLANES_H
