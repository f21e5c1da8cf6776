// Clipping (GL 2.1 section 2.12): see clipping.h for the contract.
#include <raster/clipping.h>

#include <cmath>

namespace ffraster {

namespace {

// Signed distance of a clip position to plane p (>= 0 inside), as an ordered dot4.
float planeDistance(int plane, const glm::vec4& c) {
  static constexpr float kPlanes[clip_plane::kCount][4] = {
      {-1, 0, 0, 1}, {1, 0, 0, 1}, {0, -1, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0, 0, -1, 1}};
  const float* q = kPlanes[plane];
  return ((c.x * q[0] + c.y * q[1]) + c.z * q[2]) + c.w * q[3];
}

// out + t * (in - out) for every component, measured from the outside vertex.
RasterVertex interpolate(const RasterVertex& out, const RasterVertex& in, float t,
                         const Viewport& viewport) {
  RasterVertex r;
  for (int k = 0; k < 4; ++k) r.clip[k] = out.clip[k] + t * (in.clip[k] - out.clip[k]);
  for (int k = 0; k < varying::kCount; ++k) {
    r.varyings[k] = out.varyings[k] + t * (in.varyings[k] - out.varyings[k]);
  }
  r.window = viewport.toWindowUnfused(r.clip);
  return r;
}

using VertexList = std::array<RasterVertex, ClippedPolygon::kMaxVertices>;

// One Sutherland-Hodgman pass; returns the new vertex count (0: all clipped away).
int clipAgainstPlane(int plane, const VertexList& in, int count, VertexList& out,
                     const Viewport& viewport) {
  // Walk the closed loop from vertex 0 like Mesa's draw module: keep the previous vertex
  // if inside, then add the crossing of the edge (previous, current) if there is one.
  int written = 0;
  const RasterVertex* prev = &in[0];
  float prev_distance = planeDistance(plane, prev->clip);
  if (!std::isfinite(prev_distance)) return 0;
  for (int k = 1; k <= count; ++k) {
    const RasterVertex* cur = &in[k % count];
    const float distance = planeDistance(plane, cur->clip);
    if (!std::isfinite(distance)) return 0;
    const bool prev_inside = !std::signbit(prev_distance);
    const bool cur_inside = !std::signbit(distance);
    if (prev_inside) out[written++] = *prev;
    if (prev_inside != cur_inside) {
      if (cur_inside) {
        out[written++] = interpolate(*prev, *cur, prev_distance / (prev_distance - distance), viewport);
      } else {
        out[written++] = interpolate(*cur, *prev, distance / (distance - prev_distance), viewport);
      }
    }
    prev = cur;
    prev_distance = distance;
  }
  return written;
}

}  // namespace

void clipTriangle(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                  const Viewport& viewport, ClippedPolygon& result) {
  // Start the loop at the provoking vertex so it stays first in the fan.
  VertexList buffers[2];
  buffers[0][0] = v2;
  buffers[0][1] = v0;
  buffers[0][2] = v1;
  int count = 3;
  int current = 0;
  const std::uint32_t planes = clipMask(v0) | clipMask(v1) | clipMask(v2);
  for (int plane = 0; plane < clip_plane::kCount && count >= 3; ++plane) {
    if (!(planes & (1u << plane))) continue;
    count = clipAgainstPlane(plane, buffers[current], count, buffers[1 - current], viewport);
    current = 1 - current;
  }
  result.count = count >= 3 ? count : 0;
  for (int k = 0; k < result.count; ++k) result.vertices[k] = buffers[current][k];
}

}  // namespace ffraster
