// Triangle setup (GL 2.1 section 3.5.1): see triangle_setup.h for the contract.
#include <raster/triangle_setup.h>

#include <raster/cpu_dispatch.h>
#include <raster/simd_avx2.h>

#include <algorithm>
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
constexpr int kSmallBoundsSamples = 16;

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
  const int channels = context.layout.separate_specular ? 8 : 4;
  for (int k = 0; k < channels; ++k) {
    const int slot = k < 4 ? primary + k : secondary + (k - 4);
    if (context.layout.flat) {
      out.color[k] = {provoking.varyings[slot], 0.0f, 0.0f};
    } else {
      out.color[k] = builder.perspectivePlane(v, slot);
    }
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
  const PlaneBuilder builder(v[0]->window, v[1]->window, v[2]->window);
  out.z = builder.plane(v[0]->window.z, v[1]->window.z, v[2]->window.z);
  out.one_over_w = builder.plane(v[0]->window.w, v[1]->window.w, v[2]->window.w);
  setupColorPlanes(context, builder, v, provoking, out);
  if (context.layout.aovs) {
    for (int k = 0; k < kAovPlanes; ++k) out.aov[k] = builder.perspectivePlane(v, varying::kEyeNormal + k);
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

#if FFRASTER_HAVE_AVX2_RASTER
// Eight lanes of PlaneBuilder::plane: the same IEEE operations in the same order.
struct PlaneBuilder8 {
  __m256 x0c, y0c, dx01_ooa, dy01_ooa, dx20_ooa, dy20_ooa, finite;
};

// From the window positions (x, y, z, w as Lanes4) of the three vertices.
__attribute__((target("avx2"))) PlaneBuilder8 planeBuilder8(const Lanes4& w0, const Lanes4& w1, const Lanes4& w2) {
  const __m256 half = _mm256_set1_ps(0.5f);
  PlaneBuilder8 b;
  b.x0c = _mm256_sub_ps(w0.v[0], half);
  b.y0c = _mm256_sub_ps(w0.v[1], half);
  const __m256 dx01 = _mm256_sub_ps(w0.v[0], w1.v[0]), dy01 = _mm256_sub_ps(w0.v[1], w1.v[1]);
  const __m256 dx20 = _mm256_sub_ps(w2.v[0], w0.v[0]), dy20 = _mm256_sub_ps(w2.v[1], w0.v[1]);
  const __m256 one_over_area = _mm256_div_ps(
      _mm256_set1_ps(1.0f), _mm256_sub_ps(_mm256_mul_ps(dx01, dy20), _mm256_mul_ps(dy01, dx20)));
  const __m256 magnitude = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), one_over_area);
  b.finite = _mm256_cmp_ps(magnitude, _mm256_set1_ps(3.40282347e38f), _CMP_LE_OQ);  // not inf or NaN
  b.dx01_ooa = _mm256_mul_ps(dx01, one_over_area);
  b.dy01_ooa = _mm256_mul_ps(dy01, one_over_area);
  b.dx20_ooa = _mm256_mul_ps(dx20, one_over_area);
  b.dy20_ooa = _mm256_mul_ps(dy20, one_over_area);
  return b;
}

// One plane for eight triangles, stored as a0, dadx, dady rows of eight.
__attribute__((target("avx2"))) void plane8(const PlaneBuilder8& b, __m256 a0, __m256 a1, __m256 a2,
                                            float (&row)[3][8]) {
  const __m256 da01 = _mm256_sub_ps(a0, a1), da20 = _mm256_sub_ps(a2, a0);
  const __m256 dadx = _mm256_sub_ps(_mm256_mul_ps(da01, b.dy20_ooa), _mm256_mul_ps(da20, b.dy01_ooa));
  const __m256 dady = _mm256_sub_ps(_mm256_mul_ps(da20, b.dx01_ooa), _mm256_mul_ps(da01, b.dx20_ooa));
  const __m256 c = _mm256_sub_ps(a0, _mm256_add_ps(_mm256_mul_ps(dadx, b.x0c), _mm256_mul_ps(dady, b.y0c)));
  // A degenerate triangle's plane is {a0, 0, 0}.
  _mm256_storeu_ps(row[0], _mm256_blendv_ps(a0, c, b.finite));
  _mm256_storeu_ps(row[1], _mm256_and_ps(dadx, b.finite));
  _mm256_storeu_ps(row[2], _mm256_and_ps(dady, b.finite));
}

// setupPlanes for eight triangles of the common layout (smooth, one face colour, primary
// only, no AOVs), the triangles' vertices already in set-up order.
__attribute__((target("avx2"))) void setupPlanes8(const RasterVertex* const (*v)[3], unsigned accepted,
                                                  TriangleSetup* const* out) {
  Lanes4 window[3], color[3];
  for (int i = 0; i < 3; ++i) {
    const float* w[8];
    const float* c[8];
    for (int lane = 0; lane < 8; ++lane) {
      w[lane] = &v[lane][i]->window.x;
      c[lane] = &v[lane][i]->varyings[varying::kFrontPrimary];
    }
    window[i] = transpose8x4(w);
    color[i] = transpose8x4(c);
  }
  const PlaneBuilder8 builder = planeBuilder8(window[0], window[1], window[2]);
  float planes[6][3][8];
  const __m256 w[3] = {window[0].v[3], window[1].v[3], window[2].v[3]};  // 1 / w_clip
  plane8(builder, window[0].v[2], window[1].v[2], window[2].v[2], planes[0]);
  plane8(builder, w[0], w[1], w[2], planes[1]);
  for (int k = 0; k < 4; ++k) {  // perspective: the planes of colour / w_clip
    plane8(builder, _mm256_mul_ps(color[0].v[k], w[0]), _mm256_mul_ps(color[1].v[k], w[1]),
           _mm256_mul_ps(color[2].v[k], w[2]), planes[2 + k]);
  }
  for (int lane = 0; lane < 8; ++lane) {
    if (!(accepted >> lane & 1)) continue;
    TriangleSetup& o = *out[lane];
    AttributePlane* targets[6] = {&o.z, &o.one_over_w, &o.color[0], &o.color[1], &o.color[2], &o.color[3]};
    for (int p = 0; p < 6; ++p) *targets[p] = {planes[p][0][lane], planes[p][1][lane], planes[p][2][lane]};
  }
}

// setupPositions for eight triangles in 64-bit lanes (AVX-512): the same exact integer
// operations (the snapped coordinates and their differences fit 32 bits, so vpmuldq's
// 32 x 32 -> 64-bit products are makeEdge's and the area's). Bit k of the result is
// setupPositions' return value for triangle k, whose vertices `v[k]` are reordered as it
// reorders them. A lane with an invalid coordinate takes setupPositions itself, and one
// whose extents are not small takes edgesFitInt32 for its flag.
FFRASTER_AVX512_WARNINGS_OFF
struct Lanes64 {
  alignas(64) std::int64_t lane[8];
};

FFRASTER_TARGET_AVX512 inline __m512i load64(const Lanes64& l) { return _mm512_load_si512(l.lane); }
FFRASTER_TARGET_AVX512 inline void store64(Lanes64& l, __m512i v) { _mm512_store_si512(l.lane, v); }

FFRASTER_TARGET_AVX512 unsigned setupPositions8(const SetupContext& context, const SetupInput* in,
                                                const RasterVertex* (*v)[3], TriangleSetup* const* out) {
  Lanes64 coordinate[3][2];
  for (int lane = 0; lane < 8; ++lane) {
    for (int k = 0; k < 3; ++k) {
      coordinate[k][0].lane[lane] = in[lane].s[k].x;
      coordinate[k][1].lane[lane] = in[lane].s[k].y;
    }
  }
  __m512i x[3], y[3];
  __mmask8 invalid = 0;
  const __m512i invalid_fixed = _mm512_set1_epi64(kInvalidFixed);
  for (int k = 0; k < 3; ++k) {
    x[k] = load64(coordinate[k][0]);
    y[k] = load64(coordinate[k][1]);
    invalid |= _mm512_cmpeq_epi64_mask(x[k], invalid_fixed) | _mm512_cmpeq_epi64_mask(y[k], invalid_fixed);
  }
  const __m512i zero = _mm512_setzero_si512();
  const __m512i area = _mm512_sub_epi64(_mm512_mul_epi32(_mm512_sub_epi64(x[0], x[1]), _mm512_sub_epi64(y[2], y[0])),
                                        _mm512_mul_epi32(_mm512_sub_epi64(x[2], x[0]), _mm512_sub_epi64(y[0], y[1])));
  const __mmask8 counter_clockwise = _mm512_cmpgt_epi64_mask(area, zero);
  const __mmask8 front = context.raster.front_face == FrontFace::kCcw ? counter_clockwise : __mmask8(~counter_clockwise);
  __mmask8 kept = _mm512_cmpneq_epi64_mask(area, zero);
  switch (context.raster.cull_mode) {
    case CullMode::kNone: break;
    case CullMode::kBack: kept &= front; break;
    case CullMode::kFront: kept &= __mmask8(~front); break;
    case CullMode::kFrontAndBack: kept = 0; break;
  }
  // Positive area: swap vertices 0 and 1 where it is negative.
  const __mmask8 swap = __mmask8(~counter_clockwise);
  const __m512i x0 = _mm512_mask_blend_epi64(swap, x[0], x[1]), x1 = _mm512_mask_blend_epi64(swap, x[1], x[0]);
  const __m512i y0 = _mm512_mask_blend_epi64(swap, y[0], y[1]), y1 = _mm512_mask_blend_epi64(swap, y[1], y[0]);
  const __m512i qx[3] = {x0, x1, x[2]}, qy[3] = {y0, y1, y[2]};
  const __m512i min_x = _mm512_min_epi64(_mm512_min_epi64(x0, x1), x[2]);
  const __m512i max_x = _mm512_max_epi64(_mm512_max_epi64(x0, x1), x[2]);
  const __m512i min_y = _mm512_min_epi64(_mm512_min_epi64(y0, y1), y[2]);
  const __m512i max_y = _mm512_max_epi64(_mm512_max_epi64(y0, y1), y[2]);
  const __m512i round_up = _mm512_set1_epi64(kSubpixelOne - 1);
  const __m512i x_min = _mm512_max_epi64(_mm512_srai_epi64(_mm512_add_epi64(min_x, round_up), kSubpixelBits), zero);
  const __m512i y_min = _mm512_max_epi64(_mm512_srai_epi64(_mm512_add_epi64(min_y, round_up), kSubpixelBits), zero);
  const __m512i x_max = _mm512_min_epi64(_mm512_srai_epi64(max_x, kSubpixelBits), _mm512_set1_epi64(context.width - 1));
  const __m512i y_max = _mm512_min_epi64(_mm512_srai_epi64(max_y, kSubpixelBits), _mm512_set1_epi64(context.height - 1));
  kept &= _mm512_cmple_epi64_mask(x_min, x_max) & _mm512_cmple_epi64_mask(y_min, y_max);
  const __m512i small_limit = _mm512_set1_epi64(std::int64_t(1) << 14);
  const __mmask8 small = _mm512_cmplt_epi64_mask(_mm512_sub_epi64(max_x, min_x), small_limit) &
                         _mm512_cmplt_epi64_mask(_mm512_sub_epi64(max_y, min_y), small_limit);
  Lanes64 c[3], step_x[3], step_y[3], bounds[4];
  for (int i = 0; i < 3; ++i) {  // makeEdge(q[i], q[i + 1])
    const int j = (i + 1) % 3;
    const __m512i dcdx = _mm512_sub_epi64(qy[i], qy[j]);
    const __m512i dcdy = _mm512_sub_epi64(qx[i], qx[j]);
    const __m512i value = _mm512_sub_epi64(_mm512_mul_epi32(dcdx, qx[i]), _mm512_mul_epi32(dcdy, qy[i]));
    const __mmask8 owned = _mm512_cmplt_epi64_mask(dcdx, zero) |
                           (_mm512_cmpeq_epi64_mask(dcdx, zero) & _mm512_cmplt_epi64_mask(dcdy, zero));
    store64(c[i], _mm512_mask_add_epi64(value, owned, value, _mm512_set1_epi64(1)));
    store64(step_x[i], _mm512_slli_epi64(_mm512_sub_epi64(zero, dcdx), kSubpixelBits));
    store64(step_y[i], _mm512_slli_epi64(dcdy, kSubpixelBits));
  }
  store64(bounds[0], x_min);
  store64(bounds[1], y_min);
  store64(bounds[2], x_max);
  store64(bounds[3], y_max);
  unsigned accepted = 0;
  for (int lane = 0; lane < 8; ++lane) {
    if (invalid >> lane & 1) {
      FixedPoint p[3] = {{in[lane].s[0].x, in[lane].s[0].y}, {in[lane].s[1].x, in[lane].s[1].y},
                         {in[lane].s[2].x, in[lane].s[2].y}};
      if (setupPositions(context, p, v[lane], *out[lane])) accepted |= 1u << lane;
      continue;
    }
    if (!(kept >> lane & 1)) continue;
    accepted |= 1u << lane;
    if (swap >> lane & 1) std::swap(v[lane][0], v[lane][1]);
    TriangleSetup& o = *out[lane];
    for (int i = 0; i < 3; ++i) o.edges[i] = {c[i].lane[lane], step_x[i].lane[lane], step_y[i].lane[lane]};
    o.x_min = int(bounds[0].lane[lane]);
    o.y_min = int(bounds[1].lane[lane]);
    o.x_max = int(bounds[2].lane[lane]);
    o.y_max = int(bounds[3].lane[lane]);
    o.front_facing = front >> lane & 1;
    o.edges_fit_int32 = (small >> lane & 1) || edgesFitInt32(o.edges, o.x_min, o.x_max + 7, o.y_min, o.y_max);
  }
  return accepted;
}
FFRASTER_AVX512_WARNINGS_ON
#endif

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
#if FFRASTER_HAVE_AVX2_RASTER
  const InterpolationLayout& layout = context.layout;
  const bool common_layout = !layout.flat && !layout.aovs && !layout.two_sided && !layout.separate_specular;
  if (count == 8 && common_layout && cpuHasAvx2()) {
    const RasterVertex* ordered[8][3];
    for (int lane = 0; lane < 8; ++lane) {
      for (int i = 0; i < 3; ++i) ordered[lane][i] = in[lane].v[i];
    }
    if (cpuHasAvx512()) {
      accepted = setupPositions8(context, in, ordered, out);
    } else {
      for (int lane = 0; lane < 8; ++lane) {
        const SetupInput& t = in[lane];
        FixedPoint p[3] = {{t.s[0].x, t.s[0].y}, {t.s[1].x, t.s[1].y}, {t.s[2].x, t.s[2].y}};
        if (setupPositions(context, p, ordered[lane], *out[lane])) accepted |= 1u << lane;
      }
    }
    setupPlanes8(ordered, accepted, out);
    return accepted;
  }
#endif
  for (int k = 0; k < count; ++k) {
    const SetupInput& t = in[k];
    if (setupTriangle(context, *t.v[0], *t.v[1], *t.v[2], *t.v[2], t.s[0], t.s[1], t.s[2], *out[k])) {
      accepted |= 1u << k;
    }
  }
  return accepted;
}

}  // namespace ffraster
