// The clip test and viewport transform on lanes, written once with Highway (raster-internal,
// per-target header): what the culling kernel's vertex records and the vertex stage's
// raster vertices both compute from clip positions.
//
// Contract: include after <hwy/highway.h> in a unit compiled for every target
// (foreach_target.h). In ffraster::HWY_NAMESPACE, per lane and with the scalar code's
// operations: clipMaskLanes is computeClipMask (raster_vertex.h: ordered compares, so NaN
// is outside; the clip_plane bits), and windowLanes is Viewport::toWindow (an exact
// 1 / w, then a product and one fused multiply-add per coordinate).

// Per-target include guard (Highway's toggle idiom: once per target).
#if defined(FFRASTER_RASTER_VIEWPORT_LANES_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FFRASTER_RASTER_VIEWPORT_LANES_H_
#undef FFRASTER_RASTER_VIEWPORT_LANES_H_
#else
#define FFRASTER_RASTER_VIEWPORT_LANES_H_
#endif

#include <raster/raster_vertex.h>
#include <raster/viewport.h>

#include <hwy/highway.h>

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {
namespace viewport_lanes {
namespace hn = hwy::HWY_NAMESPACE;

// computeClipMask of each lane's clip position (x, y, z, w).
template <class DF, class VF = hn::Vec<DF>>
HWY_INLINE hn::Vec<hn::RebindToSigned<DF>> clipMaskLanes(DF df, VF x, VF y, VF z, VF w) {
  const hn::RebindToSigned<DF> di;
  const auto zero = hn::Zero(df);
  auto outsideBit = [&](hn::Mask<DF> inside, std::uint32_t bit) {
    return hn::IfThenZeroElse(hn::RebindMask(di, inside), hn::Set(di, std::int32_t(bit)));
  };
  auto mask = outsideBit(hn::Le(x, w), clip_plane::kRight);
  mask = hn::Or(mask, outsideBit(hn::Ge(hn::Add(x, w), zero), clip_plane::kLeft));
  mask = hn::Or(mask, outsideBit(hn::Le(y, w), clip_plane::kTop));
  mask = hn::Or(mask, outsideBit(hn::Ge(hn::Add(y, w), zero), clip_plane::kBottom));
  mask = hn::Or(mask, outsideBit(hn::Ge(hn::Add(z, w), zero), clip_plane::kNear));
  return hn::Or(mask, outsideBit(hn::Le(z, w), clip_plane::kFar));
}

// Viewport::toWindow of each lane's clip position: window x, y, z and 1 / w.
template <class DF, class VF = hn::Vec<DF>>
HWY_INLINE void windowLanes(DF df, const Viewport::Transform& t, VF x, VF y, VF z, VF w, VF& wx, VF& wy, VF& wz,
                            VF& one_over_w) {
  one_over_w = hn::Div(hn::Set(df, 1.0f), w);
  wx = hn::MulAdd(hn::Mul(x, one_over_w), hn::Set(df, t.scale_x), hn::Set(df, t.translate_x));
  wy = hn::MulAdd(hn::Mul(y, one_over_w), hn::Set(df, t.scale_y), hn::Set(df, t.translate_y));
  wz = hn::MulAdd(hn::Mul(z, one_over_w), hn::Set(df, 0.5f), hn::Set(df, 0.5f));
}

}  // namespace viewport_lanes
}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#endif  // FFRASTER_RASTER_VIEWPORT_LANES_H_
