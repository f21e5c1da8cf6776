// The rasterizer's SIMD kernel (raster/rasterizer_simd.cpp), for raster/rasterizer.cpp.
//
// Contract: rasterizeRectSimd draws the triangle's samples in the non-empty rectangle
// `rect` (pending clears done) exactly as the portable loop of rasterizer.cpp does, bit
// for bit, on the best SIMD target this CPU runs (raster/simd_kernels.h), and returns
// true; it draws nothing and returns false where it does not apply: a target without a
// fused multiply-add, or edge values that leave int32 in the rectangle. Every layout is
// drawn, AOVs included (into the framebuffer's planes: an AOV draw has no tile buffer).
// rasterizeTriangleListsSimd does the same for a tile's whole lists, with one dispatch.
#ifndef FFRASTER_RASTER_RASTERIZER_SIMD_H
#define FFRASTER_RASTER_RASTERIZER_SIMD_H

#include <raster/rasterizer.h>

namespace ffraster::raster_detail {

bool rasterizeRectSimd(const TriangleSetup& setup, const FragmentState& state, const PixelRect& rect,
                       const RasterTarget& target);
// rasterizeTriangleLists' lists in one call: each triangle as rasterizeRectSimd would draw
// its rectangle in the tile, or by the portable loop where that declines. False (nothing
// drawn) where the kernel does not apply to the whole lists: no SIMD target, or AOVs.
bool rasterizeTriangleListsSimd(const TriangleList* lists, std::size_t list_count, const FragmentState& state,
                                const PreparedTile& tile);

}  // namespace ffraster::raster_detail

#endif  // FFRASTER_RASTER_RASTERIZER_SIMD_H
