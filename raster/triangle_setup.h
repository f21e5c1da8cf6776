// Triangle setup: GL 2.1 section 3.5.1 (polygon rasterization: facing, culling, which
// samples a triangle covers, attribute interpolation), with llvmpipe's exact rules.
//
// Contract: setupTriangle takes three raster vertices in window coordinates (y down) and
// either rejects the triangle (zero area after snapping, culled, or no sample inside the
// viewport) or fills a TriangleSetup:
//  - vertex positions snapped to 1/256 pixel after subtracting the pixel centre (0.5), so
//    sample (px, py) sits at (256 px, 256 py) in fixed point;
//  - facing from the sign of the 64-bit snapped area (counter-clockwise in GL's y-up
//    window coordinates is front for GL_CCW);
//  - three integer edge functions, inside positive, with samples exactly on a left edge or
//    on a bottom edge owned by the triangle (GL's lower-left convention, as llvmpipe has it
//    for window-system buffers), so triangles sharing an edge own each sample once;
//  - planes a(px, py) = fma(dady, py, fma(dadx, px, a0)) for window z, 1 / w and each varying,
//    computed in float from the unsnapped positions relative to vertex 0 minus the pixel
//    centre, as llvmpipe's setup does; smooth varyings are planes of a / w (perspective),
//    flat ones are the provoking vertex's values.
#ifndef FFRASTER_RASTER_TRIANGLE_SETUP_H
#define FFRASTER_RASTER_TRIANGLE_SETUP_H

#include <raster/pipeline_state.h>
#include <raster/raster_vertex.h>

#include <cmath>
#include <cstdint>

namespace ffraster {

inline constexpr int kSubpixelBits = 8;  // llvmpipe's FIXED_ORDER
inline constexpr int kSubpixelOne = 1 << kSubpixelBits;

struct EdgeFunction {
  std::int64_t c = 0;       // value at pixel (0, 0), fill-rule bias included
  std::int64_t step_x = 0;  // change per pixel to the right
  std::int64_t step_y = 0;  // change per pixel down
};

struct AttributePlane {
  float a0 = 0.0f;
  float dadx = 0.0f;
  float dady = 0.0f;
  // Two fused multiply-adds, x term first: llvmpipe's fragment interpolation on a CPU with
  // FMA. std::fma is correctly rounded on every platform, so this is deterministic.
  [[gnu::always_inline]] float at(float px, float py) const { return std::fma(dady, py, std::fma(dadx, px, a0)); }
};

// Which values a draw interpolates, decided once per draw.
struct InterpolationLayout {
  bool separate_specular = false;  // interpolate the secondary colour too
  bool two_sided = false;          // pick the back colours for back-facing triangles
  // Colours constant over the triangle: GL_FLAT (the provoking vertex's), or lighting off,
  // where Mesa's fixed-function program reads the current colour as a uniform that the
  // linker propagates into the fragment shader, so it is never interpolated.
  bool flat = false;
  bool aovs = false;               // interpolate eye normal, eye position and uv
  // Interpolate the texture coordinates (s, t, r, q), always smooth (GL_FLAT is for
  // colours only), and sample the draw's texture per 2 x 2 quad.
  bool textured = false;
};

inline constexpr int kColorPlanes = 4;  // rgba
inline constexpr int kAovPlanes = 8;

inline constexpr int kTexCoordPlanes = 4;  // s, t, r, q

// The planes only some layouts interpolate: the secondary colour (separate specular), the
// AOV values and the texture coordinates. Kept apart from TriangleSetup so that a common draw's set-ups take three
// cache lines, not five (a frame's set-ups are tens of megabytes: docs/performance.md,
// "Set-up records: 192 bytes, streamed").
struct TriangleSetupExtras {
  AttributePlane secondary[kColorPlanes];  // secondary rgba, added to the primary
  AttributePlane aov[kAovPlanes];          // eye normal xyz, eye position xyz, uv (a / w planes)
  AttributePlane texcoord[kTexCoordPlanes];  // s, t, r, q (a / w planes)
};

// Whether a draw of this layout fills (and reads) a TriangleSetupExtras per set-up.
inline bool needsSetupExtras(const InterpolationLayout& layout) {
  return layout.separate_specular || layout.aovs || layout.textured;
}

// 192 bytes on a 64-byte boundary: what a common draw sets up and rasterizes.
struct alignas(64) TriangleSetup {
  EdgeFunction edges[3];
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;  // inclusive pixel bounds in the viewport
  // Every edge value over [x_min, x_max + 7] x [y_min, y_max], eight x steps and a y step
  // fit int32, so the rasterizer's SIMD loops may step edges in int32 anywhere in the
  // bounds (lanes of a block of rows past y_max wrap, and are masked out). False means:
  // check per rectangle (never wrong, only slower).
  bool edges_fit_int32 = false;
  bool front_facing = true;
  // With AOVs only: the triangle's index in its draw (the id.primitive pass); set by the
  // pipeline, not by setup.
  std::uint32_t primitive = 0;
  // Where setupTriangle writes, and the rasterizer reads, the planes of the layouts that
  // need them (needsSetupExtras); the caller provides the storage. Unread otherwise.
  TriangleSetupExtras* extras = nullptr;
  AttributePlane z;
  AttributePlane one_over_w;
  AttributePlane color[kColorPlanes];  // primary rgba
};
static_assert(sizeof(TriangleSetup) == 192, "three cache lines");

struct SetupContext {
  RasterState raster{};
  InterpolationLayout layout{};
  int width = 1;
  int height = 1;
};

// A window position snapped as setupTriangle snaps it (1/256 pixel, pixel centre at 0).
struct SnappedPosition {
  std::int64_t x = 0, y = 0;
};

namespace triangle_detail {
// Snapped coordinates are bounded by 2^29 (2^21 pixels; clipped geometry lies within the
// 16384-pixel viewport), so areas and edge constants cannot overflow 64 bits. Anything
// larger, infinite or NaN (numerical garbage from huge geometry) snaps to kInvalidFixed
// and its triangle is rejected.
inline constexpr float kMaxSnapped = 536870912.0f;  // 2^29
inline constexpr std::int64_t kInvalidFixed = INT64_MIN;

// round-half-even(v) as std::nearbyint gives it in the default rounding mode: below 2^22
// in magnitude, adding and subtracting 1.5 * 2^23 rounds to an integer (ties to even)
// without a libm call; larger values take nearbyint itself.
[[gnu::always_inline]] inline std::int64_t roundHalfEven(float v) {
  constexpr float kBias = 12582912.0f;  // 1.5 * 2^23
  if (std::fabs(v) < 4194304.0f) return std::int64_t((v + kBias) - kBias);
  if (!(std::fabs(v) <= kMaxSnapped)) return kInvalidFixed;
  return std::int64_t(std::nearbyint(v));
}
}  // namespace triangle_detail

// Whether every value of the three edge functions over pixels [x0, x1] x [y0, y1], and
// eight x steps and one y step, fit int32 (the rasterizer's eight-pixel stepping). An
// edge function is linear, so its extremes over a rectangle are at the corners.
bool edgesFitInt32(const EdgeFunction (&edges)[3], int x0, int x1, int y0, int y1);

// round-half-even((coordinate - 0.5) * 256) in float, as llvmpipe's SSE snapping does.
// Inline: the pipeline's position pass snaps every vertex it transforms.
[[gnu::always_inline]] inline SnappedPosition snapWindow(const glm::vec4& window) {
  const float sx = (window.x - 0.5f) * float(kSubpixelOne);
  const float sy = (window.y - 0.5f) * float(kSubpixelOne);
  return {triangle_detail::roundHalfEven(sx), triangle_detail::roundHalfEven(sy)};
}

// setupTriangle's rejection from snapped window positions alone (zero area, culled, or no
// sample inside the viewport), for a triangle inside the frustum; a triangle with small
// bounds (at most 16 samples) is also rejected when its edge functions cover none of
// them. False only for triangles that produce no fragment. The pipeline uses it to cull
// before lighting.
bool triangleSurvives(const SetupContext& context, const SnappedPosition& p0,
                      const SnappedPosition& p1, const SnappedPosition& p2);

// Returns false if the triangle produces no fragments. `provoking` supplies flat colours.
// For a layout that needsSetupExtras, out.extras must point to the storage of its extra
// planes.
bool setupTriangle(const SetupContext& context, const RasterVertex& v0, const RasterVertex& v1,
                   const RasterVertex& v2, const RasterVertex& provoking, TriangleSetup& out);
// The same with the vertices' window positions already snapped (snapWindow of v0, v1, v2
// .window, e.g. by the pipeline's position pass): identical result, no second snapping.
bool setupTriangle(const SetupContext& context, const RasterVertex& v0, const RasterVertex& v1,
                   const RasterVertex& v2, const RasterVertex& provoking, const SnappedPosition& s0,
                   const SnappedPosition& s1, const SnappedPosition& s2, TriangleSetup& out);

// Triangles inside the frustum, with their snapped window positions, for setupTriangles.
struct SetupInput {
  const RasterVertex* v[3];  // v[2] is the provoking vertex
  SnappedPosition s[3];
};

// setupTriangle(context, *v[0], *v[1], *v[2], *v[2], s[0], s[1], s[2], *out[k]) for each of
// `count` (at most 8) triangles; bit k of the result is its return value. Eight triangles
// of the common layout (smooth, one face colour, no separate specular, no AOVs) are set up
// together by the SIMD kernel where the CPU has one (raster/triangle_setup_simd.h): the
// integer half in 64-bit lanes (exact: snapped coordinates are bounded by 2^29, so their
// differences fit 32-bit operands), the planes in float lanes, with the same operations
// per lane.
unsigned setupTriangles(const SetupContext& context, const SetupInput* in, int count,
                        TriangleSetup* const* out);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TRIANGLE_SETUP_H
