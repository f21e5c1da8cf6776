// The vertex stage's SIMD output, written once with Highway: see vertex_stage_simd.h for
// the contract. A ShadedVertex is 28 consecutive floats, seven groups of four: clip, front
// primary and secondary, back primary and secondary, (eye position, normal x), (normal y,
// normal z, uv). Each group is interleaved from four component blocks into rgba order
// (StoreInterleaved4), then copied to its records. vertexLanesAvailable asks the chosen
// target whether it has the lane kernels (raster/simd_kernels.h).
#include <raster/vertex_stage_simd.h>

#include <raster/simd_kernels.h>

#include <algorithm>
#include <cstddef>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/vertex_stage_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

bool HasVertexLanes() { return FFRASTER_SIMD_KERNEL_TARGET; }

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::CappedTag<float, kVertexLanes>;

constexpr int kShadedFloats = 28;
#endif

void StoreShadedLanesSimd(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                          const glm::vec2* uv, int count, ShadedVertex* vertices) {
#if FFRASTER_SIMD_KERNEL_TARGET
  static_assert(sizeof(ShadedVertex) == kShadedFloats * sizeof(float), "ShadedVertex is packed floats");
  static_assert(offsetof(ShadedVertex, front) == 4 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, back) == 12 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, eye_position) == 20 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, eye_normal) == 23 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, uv) == 26 * sizeof(float), "layout");
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  // uv as two blocks (zero past count, or without uv).
  LaneBlock<2> uv_lanes = {};
  if (uv) {
    for (int k = 0; k < count; ++k) uv_lanes.c[0][k] = uv[k].x, uv_lanes.c[1][k] = uv[k].y;
  }
  const float* groups[7][4] = {
      {v.clip.c[0], v.clip.c[1], v.clip.c[2], v.clip.c[3]},
      {front.primary.c[0], front.primary.c[1], front.primary.c[2], front.primary.c[3]},
      {front.secondary.c[0], front.secondary.c[1], front.secondary.c[2], front.secondary.c[3]},
      {back.primary.c[0], back.primary.c[1], back.primary.c[2], back.primary.c[3]},
      {back.secondary.c[0], back.secondary.c[1], back.secondary.c[2], back.secondary.c[3]},
      {v.eye_position.c[0], v.eye_position.c[1], v.eye_position.c[2], v.eye_normal.c[0]},
      {v.eye_normal.c[1], v.eye_normal.c[2], uv_lanes.c[0], uv_lanes.c[1]}};
  float* out = reinterpret_cast<float*>(vertices);
  alignas(64) float interleaved[4 * kVertexLanes];
  for (int group = 0; group < 7; ++group) {
    const float* const* c = groups[group];
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      hn::StoreInterleaved4(hn::Load(df, c[0] + o), hn::Load(df, c[1] + o), hn::Load(df, c[2] + o),
                            hn::Load(df, c[3] + o), df, interleaved + 4 * o);
    }
    for (int k = 0; k < count; ++k) std::memcpy(out + k * kShadedFloats + 4 * group, interleaved + 4 * k, 4 * sizeof(float));
  }
#else
  (void)v, (void)front, (void)back, (void)uv, (void)count, (void)vertices;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(HasVertexLanes);
HWY_EXPORT(StoreShadedLanesSimd);

bool vertexLanesAvailable() { return HWY_DYNAMIC_DISPATCH(HasVertexLanes)(); }

namespace stage_detail {
void storeShadedLanes(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                      const glm::vec2* uv, int count, ShadedVertex* out) {
  HWY_DYNAMIC_DISPATCH(StoreShadedLanesSimd)(v, front, back, uv, count, out);
}
}  // namespace stage_detail
}  // namespace ffraster
#endif  // HWY_ONCE
