// Clipping: GL 2.1 section 2.12, triangles against the six planes of the view volume
// -w <= x, y, z <= w in homogeneous clip coordinates, with colour and associated data
// clipped alongside (2.14.8).
//
// Contract: clipTriangle takes a triangle whose vertices are not all inside, clips it
// plane by plane (Sutherland-Hodgman in the plane order x+, x-, y+, y-, near, far) with
// every varying interpolated linearly in clip space, recomputes window coordinates of
// the new vertices, and returns the polygon as a fan of triangles that keeps the
// triangle's provoking (last) vertex first in the list, as Mesa's draw module does. For
// flat shading the caller takes colours from the original provoking vertex.
#ifndef FFRASTER_RASTER_CLIPPING_H
#define FFRASTER_RASTER_CLIPPING_H

#include <raster/raster_vertex.h>
#include <raster/viewport.h>

#include <array>

namespace ffraster {

// clip_plane bits and computeClipMask: raster/raster_vertex.h.

// A convex polygon after clipping: at most 3 + 6 vertices.
struct ClippedPolygon {
  static constexpr int kMaxVertices = 3 + clip_plane::kCount;
  std::array<RasterVertex, kMaxVertices> vertices;
  int count = 0;
};

// Clips triangle (v0, v1, v2); the result's vertex 0 is the provoking vertex v2 or a
// vertex created from it; the fan (p[i-1], p[i], p[0]) for i in [2, count) keeps p[0] last.
void clipTriangle(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                  const Viewport& viewport, ClippedPolygon& out);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_CLIPPING_H
