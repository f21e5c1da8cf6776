// Rasterizer: GL 2.1 section 3.5 (which pixels a triangle covers and the fragments'
// interpolated values) followed by the per-fragment depth test (4.1.6, GL_LESS) and the
// colour write (colour sum of 3.9 and conversion to 8 bits).
//
// Contract: rasterizeTriangle visits the samples of `setup` inside the pixel rectangle
// [x0, x1) x [y0, y1) (a tile), each once (row by row, or in blocks of two or four rows
// in the SIMD kernel, raster/rasterizer_simd.h), and for each covered sample: evaluates
// window z, converts it to 24 bits and tests it against the depth buffer; on a pass
// writes depth (if the test is enabled), the 8-bit colour and, with AOVs, the
// renormalised eye normal, eye position and uv. A textured layout visits the samples by
// aligned 2 x 2 quads, rows paired from the top as llvmpipe pairs them; a quad's
// fragments outside the triangle still give their extrapolated texture coordinates for
// its level of detail (llvmpipe's helper pixels), and each covered fragment's colour is
// the texture environment of its primary colour and texel, plus the secondary colour
// (colour sum). Pixels of one tile are only ever written
// by one thread, and triangles reach a tile in primitive order, so the result does not
// depend on how the work is scheduled. The tiles the clipped rectangle meets get their
// pending clear first (Framebuffer::prepareRect).
#ifndef FFRASTER_RASTER_RASTERIZER_H
#define FFRASTER_RASTER_RASTERIZER_H

#include <raster/framebuffer.h>
#include <raster/triangle_setup.h>
#include <raster/tuning.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace ffraster {

struct FragmentState {
  bool depth_test = true;
  InterpolationLayout layout{};
  std::uint32_t object_id = 0;  // AOVs only: the id.object value of this draw
  // Textured layouts only: the texture unit (its object, sampler and environment mode).
  const TextureState* texture = nullptr;
};

void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state,
                       const PixelRect& tile, Framebuffer& framebuffer);

// A tile ready to draw all the triangles binned to it without asking the framebuffer per
// triangle: its planes with the pending clear done (prepareTile: the same pixels as
// rasterizeTriangle(setup, state, tile.rect, framebuffer) when the tile is one of the
// framebuffer's and the triangle's bounds meet it), or its TileBuffer
// (Framebuffer::loadTile, whose pixels reach the planes at storeTile).
struct PreparedTile {
  PixelRect rect;
  RasterTarget target;
};
PreparedTile prepareTile(const PixelRect& tile, Framebuffer& framebuffer);
void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state, const PreparedTile& tile);
// The triangles setups[indices[0]], ..., setups[indices[count - 1]] in that order (one
// chunk's list for a tile).
struct TriangleList {
  const TriangleSetup* setups;
  const std::uint32_t* indices;
  std::size_t count;
};
// The triangles of lists[0], ..., lists[list_count - 1] in that order (a tile's lists, one
// per chunk), with the same pixels as rasterizeTriangle of each in turn: one call into the
// SIMD kernel for the tile, so that set-ups are fetched ahead across the lists' ends.
void rasterizeTriangleLists(const TriangleList* lists, std::size_t list_count, const FragmentState& state,
                            const PreparedTile& tile);

namespace raster_detail {
// The portable one-pixel-at-a-time loop alone (no SIMD kernel), the reference the tests
// hold the kernel to on every target. It is also what rasterizeTriangle runs on CPUs
// without a SIMD kernel target, with AOVs and where edge values leave int32.
void rasterizeTrianglePortable(const TriangleSetup& setup, const FragmentState& state, const PixelRect& tile,
                               Framebuffer& framebuffer);
// The portable loop over the non-empty rectangle r (pending clears done), for the kernel's
// rectangles it does not take.
void rasterizeRectPortable(const TriangleSetup& setup, const FragmentState& state, const PixelRect& r,
                           const RasterTarget& target);

// The triangle's bounds within the tile, as a rectangle of pixels; false if empty.
inline bool boundsInTile(const TriangleSetup& setup, const PixelRect& tile, PixelRect& rect) {
  rect = {std::max(setup.x_min, tile.x0), std::max(setup.y_min, tile.y0),
          std::min(setup.x_max + 1, tile.x1), std::min(setup.y_max + 1, tile.y1)};
  return rect.x0 < rect.x1 && rect.y0 < rect.y1;
}


// A set-up's lines, asked for kPrefetchAhead triangles before it is drawn.
inline void prefetchSetup(const TriangleSetup& setup) {
  const char* bytes = reinterpret_cast<const char*>(&setup);
  for (std::size_t line = 0; line < sizeof(TriangleSetup); line += 64) __builtin_prefetch(bytes + line);
}

// A tile's triangles one after another across its lists (empty lists are stepped over).
class TriangleCursor {
 public:
  TriangleCursor(const TriangleList* lists, std::size_t list_count) : list_(lists), end_(lists + list_count) {
    skipEmpty();
  }
  bool done() const { return list_ == end_; }
  const TriangleList* list() const { return list_; }
  const TriangleSetup& setup() const { return list_->setups[list_->indices[k_]]; }
  void next() {
    if (++k_ < list_->count) return;
    ++list_;
    k_ = 0;
    skipEmpty();
  }

 private:
  void skipEmpty() {
    while (list_ != end_ && list_->count == 0) ++list_;
  }
  const TriangleList* list_;
  const TriangleList* end_;
  std::size_t k_ = 0;
};


// Calls draw(setup) for every triangle of the lists in order, prefetching ahead: the
// set-ups kPrefetchAhead triangles ahead, and the index arrays of the lists after the
// ahead cursor's (each list its own small allocation, written by binning on any core:
// the ahead cursor's index load missed otherwise).
template <class Draw>
inline void forEachTriangle(const TriangleList* lists, std::size_t list_count, Draw&& draw) {
  std::size_t asked = 0;  // the index arrays of lists [0, asked) were asked for
  auto askUpTo = [&](std::size_t last) {
    for (; asked < list_count && asked <= last; ++asked) __builtin_prefetch(lists[asked].indices);
  };
  askUpTo(kListsAhead);
  TriangleCursor current(lists, list_count), ahead = current;
  for (int k = 0; k < kPrefetchAhead && !ahead.done(); ++k) ahead.next();
  for (; !current.done(); current.next()) {
    if (!ahead.done()) {
      askUpTo(std::size_t(ahead.list() - lists) + kListsAhead);
      prefetchSetup(ahead.setup());
      ahead.next();
    }
    draw(current.setup());
  }
}
}  // namespace raster_detail

}  // namespace ffraster

#endif  // FFRASTER_RASTER_RASTERIZER_H
