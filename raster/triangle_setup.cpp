// Triangle setup (GL 2.1 section 3.5.1): see triangle_setup.h for the contract.
#include <raster/triangle_setup.h>

#include <raster/triangle_setup_simd.h>
#include <raster/tuning.h>

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace ffraster {

namespace {

struct FixedPoint {
  std::int64_t x, y;
};

using triangle_detail::kInvalidFixed;

bool isValid(const std::int64_t (&coordinates)[6]) {
  for (std::int64_t c : coordinates) {
    if (c == kInvalidFixed) return false;
  }
  return true;
}

FixedPoint snap(const glm::vec4& window) {
  const SnappedPosition p = snapWindow(window);
  return {p.x, p.y};
}

bool isCulled(CullMode mode, bool front_facing) {
  switch (mode) {
    case CullMode::kNone: return false;
    case CullMode::kBack: return !front_facing;
    case CullMode::kFront: return front_facing;
    case CullMode::kFrontAndBack: return true;
  }
  return false;
}

// Edge from a to b of a triangle with positive area: inside positive; samples on a left
// edge (going down the screen) or a bottom edge (going right) get +1 so they are inside.
EdgeFunction makeEdge(const FixedPoint& a, const FixedPoint& b) {
  const std::int64_t dcdx = a.y - b.y;
  const std::int64_t dcdy = a.x - b.x;
  std::int64_t c = dcdx * a.x - dcdy * a.y;
  const bool left_edge = dcdx < 0;
  const bool bottom_edge = dcdx == 0 && dcdy < 0;
  if (left_edge || bottom_edge) c += 1;
  return {c, -dcdx * kSubpixelOne, dcdy * kSubpixelOne};
}

// Pixel bounds of the samples the snapped triangle can cover, clipped to the viewport.

struct PixelBounds {
  int x_min, y_min, x_max, y_max;
};

template <typename Out>
bool boundingBox(const FixedPoint p[3], int width, int height, Out& out) {
  const std::int64_t min_x = std::min({p[0].x, p[1].x, p[2].x});
  const std::int64_t max_x = std::max({p[0].x, p[1].x, p[2].x});
  const std::int64_t min_y = std::min({p[0].y, p[1].y, p[2].y});
  const std::int64_t max_y = std::max({p[0].y, p[1].y, p[2].y});
  // ceil for the minimum, floor for the maximum (arithmetic shifts floor).
  out.x_min = int(std::max<std::int64_t>((min_x + kSubpixelOne - 1) >> kSubpixelBits, 0));
  out.y_min = int(std::max<std::int64_t>((min_y + kSubpixelOne - 1) >> kSubpixelBits, 0));
  out.x_max = int(std::min<std::int64_t>(max_x >> kSubpixelBits, width - 1));
  out.y_max = int(std::min<std::int64_t>(max_y >> kSubpixelBits, height - 1));
  return out.x_min <= out.x_max && out.y_min <= out.y_max;
}

// Both extents below 2^14 (64 pixels): then the edges fit int32 over the bounds (and x up
// to x_max + 7) without looking: |dcdx|, |dcdy| < 2^14 and every sample the bounds hold is
// within (64 + 8) pixels of each vertex, so a value is below 2 * 2^14 * 2^14.2 < 2^31.
bool smallExtent(const FixedPoint p[3]) {
  constexpr std::int64_t kSmall = std::int64_t(1) << 14;
  const auto extent = [](std::int64_t a, std::int64_t b, std::int64_t c) {
    return std::max({a, b, c}) - std::min({a, b, c});
  };
  return extent(p[0].x, p[1].x, p[2].x) < kSmall && extent(p[0].y, p[1].y, p[2].y) < kSmall;
}

// The float set-up of llvmpipe: gradients from positions relative to vertex 0.
struct PlaneBuilder {
  float x0c, y0c, dx01_ooa, dy01_ooa, dx20_ooa, dy20_ooa;
  bool degenerate;

  PlaneBuilder(const glm::vec4& w0, const glm::vec4& w1, const glm::vec4& w2) {
    x0c = w0.x - 0.5f;
    y0c = w0.y - 0.5f;
    const float dx01 = w0.x - w1.x, dy01 = w0.y - w1.y;
    const float dx20 = w2.x - w0.x, dy20 = w2.y - w0.y;
    const float one_over_area = 1.0f / (dx01 * dy20 - dy01 * dx20);
    degenerate = !std::isfinite(one_over_area);
    dx01_ooa = dx01 * one_over_area;
    dy01_ooa = dy01 * one_over_area;
    dx20_ooa = dx20 * one_over_area;
    dy20_ooa = dy20 * one_over_area;
  }

  AttributePlane plane(float a0, float a1, float a2) const {
    if (degenerate) return {a0, 0.0f, 0.0f};
    const float da01 = a0 - a1, da20 = a2 - a0;
    AttributePlane p;
    p.dadx = da01 * dy20_ooa - da20 * dy01_ooa;
    p.dady = da20 * dx01_ooa - da01 * dx20_ooa;
    p.a0 = a0 - (p.dadx * x0c + p.dady * y0c);
    return p;
  }

  // Perspective-correct varying: the plane of a / w_clip (window.w holds 1 / w_clip).
  AttributePlane perspectivePlane(const RasterVertex* const v[3], int slot) const {
    return plane(v[0]->varyings[slot] * v[0]->window.w, v[1]->varyings[slot] * v[1]->window.w,
                 v[2]->varyings[slot] * v[2]->window.w);
  }
};

void setupColorPlanes(const SetupContext& context, const PlaneBuilder& builder,
                      const RasterVertex* const v[3], const RasterVertex& provoking, TriangleSetup& out) {
  const bool back = context.layout.two_sided && !out.front_facing;
  const int primary = back ? varying::kBackPrimary : varying::kFrontPrimary;
  const int secondary = back ? varying::kBackSecondary : varying::kFrontSecondary;
  auto colorPlane = [&](int slot) {
    return context.layout.flat ? AttributePlane{provoking.varyings[slot], 0.0f, 0.0f}
                               : builder.perspectivePlane(v, slot);
  };
  for (int k = 0; k < kColorPlanes; ++k) out.color[k] = colorPlane(primary + k);
  if (context.layout.separate_specular) {
    for (int k = 0; k < kColorPlanes; ++k) out.extras->secondary[k] = colorPlane(secondary + k);
  }
}

}  // namespace

bool triangleSurvives(const SetupContext& context, const SnappedPosition& p0,
                      const SnappedPosition& p1, const SnappedPosition& p2) {
  const FixedPoint p[3] = {{p0.x, p0.y}, {p1.x, p1.y}, {p2.x, p2.y}};
  if (!isValid({p0.x, p0.y, p1.x, p1.y, p2.x, p2.y})) return false;
  const std::int64_t area =
      (p[0].x - p[1].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[0].y - p[1].y);
  if (area == 0) return false;
  const bool front_facing = (area > 0) == (context.raster.front_face == FrontFace::kCcw);
  if (isCulled(context.raster.cull_mode, front_facing)) return false;
  PixelBounds bounds;
  if (!boundingBox(p, context.width, context.height, bounds)) return false;
  // Small bounds (dense meshes: most triangles are about a pixel): test the samples with
  // setupTriangle's edge functions, so a triangle that covers none is dropped here, before
  // its vertices are lit and its planes set up. Dropping it changes no pixel.
  const int columns = bounds.x_max - bounds.x_min + 1, rows = bounds.y_max - bounds.y_min + 1;
  if (columns * rows > kSmallBoundsSamples) return true;
  FixedPoint q[3] = {p[0], p[1], p[2]};
  if (area < 0) std::swap(q[0], q[1]);
  const EdgeFunction edges[3] = {makeEdge(q[0], q[1]), makeEdge(q[1], q[2]), makeEdge(q[2], q[0])};
  for (int py = bounds.y_min; py <= bounds.y_max; ++py) {
    for (int px = bounds.x_min; px <= bounds.x_max; ++px) {
      bool inside = true;
      for (const EdgeFunction& e : edges) inside = inside && e.c + e.step_x * px + e.step_y * py > 0;
      if (inside) return true;
    }
  }
  return false;
}

namespace {

// The integer half of set-up: validity, facing, culling, bounds, edge functions. Swaps
// v[0] and v[1] (and p) when the snapped area is negative; false if the triangle is rejected.
bool setupPositions(const SetupContext& context, FixedPoint (&p)[3], const RasterVertex* (&v)[3],
                    TriangleSetup& out) {
  if (!isValid({p[0].x, p[0].y, p[1].x, p[1].y, p[2].x, p[2].y})) return false;
  std::int64_t area = (p[0].x - p[1].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[0].y - p[1].y);
  if (area == 0) return false;
  const bool counter_clockwise = area > 0;
  out.front_facing = counter_clockwise == (context.raster.front_face == FrontFace::kCcw);
  if (isCulled(context.raster.cull_mode, out.front_facing)) return false;
  if (!counter_clockwise) {
    // Make the area positive by swapping v0 and v1; the provoking vertex v2 stays put.
    std::swap(p[0], p[1]);
    std::swap(v[0], v[1]);
  }
  if (!boundingBox(p, context.width, context.height, out)) return false;
  for (int i = 0; i < 3; ++i) out.edges[i] = makeEdge(p[i], p[(i + 1) % 3]);
  out.edges_fit_int32 = smallExtent(p) || edgesFitInt32(out.edges, out.x_min, out.x_max + 7, out.y_min, out.y_max);
  return true;
}

// The float half: the attribute planes of the (reordered) vertices.
void setupPlanes(const SetupContext& context, const RasterVertex* const (&v)[3],
                 const RasterVertex& provoking, TriangleSetup& out) {
  assert(out.extras || !needsSetupExtras(context.layout));
  const PlaneBuilder builder(v[0]->window, v[1]->window, v[2]->window);
  out.z = builder.plane(v[0]->window.z, v[1]->window.z, v[2]->window.z);
  out.one_over_w = builder.plane(v[0]->window.w, v[1]->window.w, v[2]->window.w);
  setupColorPlanes(context, builder, v, provoking, out);
  if (context.layout.aovs) {
    for (int k = 0; k < kAovPlanes; ++k) out.extras->aov[k] = builder.perspectivePlane(v, varying::kEyeNormal + k);
  }
  if (context.layout.textured) {
    for (int k = 0; k < kTexCoordPlanes; ++k) {
      out.extras->texcoord[k] = builder.perspectivePlane(v, varying::kTexCoord + k);
    }
  }
}

bool setupFromSnapped(const SetupContext& context, const RasterVertex& v0, const RasterVertex& v1,
                      const RasterVertex& v2, const RasterVertex& provoking, FixedPoint (&p)[3],
                      TriangleSetup& out) {
  const RasterVertex* v[3] = {&v0, &v1, &v2};
  if (!setupPositions(context, p, v, out)) return false;
  setupPlanes(context, v, provoking, out);
  return true;
}


}  // namespace

bool edgesFitInt32(const EdgeFunction (&edges)[3], int x0, int x1, int y0, int y1) {
  constexpr std::int64_t kLimit = (std::int64_t(1) << 31) - 1;
  for (const EdgeFunction& e : edges) {
    if (std::abs(e.step_x) * 8 > kLimit || std::abs(e.step_y) > kLimit) return false;
    for (const std::int64_t v : {e.c + e.step_x * x0 + e.step_y * y0, e.c + e.step_x * x1 + e.step_y * y0,
                                 e.c + e.step_x * x0 + e.step_y * y1, e.c + e.step_x * x1 + e.step_y * y1}) {
      if (v > kLimit || v < -kLimit) return false;
    }
  }
  return true;
}

bool setupTriangle(const SetupContext& context, const RasterVertex& v0, const RasterVertex& v1,
                   const RasterVertex& v2, const RasterVertex& provoking, TriangleSetup& out) {
  FixedPoint p[3] = {snap(v0.window), snap(v1.window), snap(v2.window)};
  return setupFromSnapped(context, v0, v1, v2, provoking, p, out);
}

bool setupTriangle(const SetupContext& context, const RasterVertex& v0, const RasterVertex& v1,
                   const RasterVertex& v2, const RasterVertex& provoking, const SnappedPosition& s0,
                   const SnappedPosition& s1, const SnappedPosition& s2, TriangleSetup& out) {
  FixedPoint p[3] = {{s0.x, s0.y}, {s1.x, s1.y}, {s2.x, s2.y}};
  return setupFromSnapped(context, v0, v1, v2, provoking, p, out);
}

unsigned setupTriangles(const SetupContext& context, const SetupInput* in, int count,
                        TriangleSetup* const* out) {
  unsigned accepted = 0;
  if (count == triangle_detail::kSetupGroup && triangle_detail::setupTrianglesSimd(context, in, out, &accepted)) {
    return accepted;
  }
  for (int k = 0; k < count; ++k) {
    const SetupInput& t = in[k];
    if (setupTriangle(context, *t.v[0], *t.v[1], *t.v[2], *t.v[2], t.s[0], t.s[1], t.s[2], *out[k])) {
      accepted |= 1u << k;
    }
  }
  return accepted;
}

}  // namespace ffraster
