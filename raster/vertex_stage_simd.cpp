// The vertex stage's SIMD output, written once with Highway: see vertex_stage_simd.h for
// the contract. A ShadedVertex is 28 consecutive floats, seven groups of four: clip, front
// primary and secondary, back primary and secondary, (eye position, normal x), (normal y,
// normal z, uv). The component blocks are transposed into records, with eight lanes
// eight components at a time (an 8 x 8 transpose, 32-byte stores), else four (4 x 4 inside
// each 128-bit block), and the last group four at a time. A RasterVertex (32 floats: clip,
// window, the varyings) takes clip, the window position it computes and the layout's
// colours, four components at a time. vertexLanesAvailable asks the chosen target whether
// it has the lane kernels (raster/simd_kernels.h).
#include <raster/vertex_stage_simd.h>

#include <raster/simd_kernels.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/vertex_stage_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <raster/viewport_lanes.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

bool HasVertexLanes() { return FFRASTER_SIMD_KERNEL_TARGET; }

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::CappedTag<float, kVertexLanes>;
using VF = hn::Vec<DF>;

constexpr int kShadedFloats = 32;

// The records of the first `count` (at most kVertexLanes) lanes, a bit each.
HWY_INLINE unsigned firstRecords(int count) { return (1u << count) - 1; }

// Quad j of a transposed vector: its first block to record j, its second (eight lanes) to
// record j + 4, of the records in `records` (a bit each), `stride` floats apart.
HWY_INLINE void storeQuad(VF quad, int j, float* out, int stride, unsigned records) {
  const DF df;
  if (hn::Lanes(df) == 4) {
    if (records >> j & 1) hn::StoreU(quad, df, out + j * stride);
    return;
  }
  const hn::Half<DF> dh;
  if (records >> j & 1) hn::StoreU(hn::LowerHalf(dh, quad), dh, out + j * stride);
  if (records >> (j + 4) & 1) hn::StoreU(hn::UpperHalf(dh, quad), dh, out + (j + 4) * stride);
}

// Four components of a vector of lanes as rgba quads of the records in `records` from
// `out` on (`stride` floats apart): a 4 x 4 transpose inside each 128-bit block (block b of
// quad j is then lane 4b + j), each block stored on its own.
HWY_INLINE void storeQuads(VF a, VF b, VF c, VF d, float* out, int stride, unsigned records) {
  const DF df;
  const hn::Repartition<double, DF> d64;
  const auto ab_low = hn::BitCast(d64, hn::InterleaveLower(df, a, b));  // a0 b0 a1 b1
  const auto ab_high = hn::BitCast(d64, hn::InterleaveUpper(df, a, b));
  const auto cd_low = hn::BitCast(d64, hn::InterleaveLower(df, c, d));
  const auto cd_high = hn::BitCast(d64, hn::InterleaveUpper(df, c, d));
  storeQuad(hn::BitCast(df, hn::InterleaveLower(d64, ab_low, cd_low)), 0, out, stride, records);
  storeQuad(hn::BitCast(df, hn::InterleaveUpper(d64, ab_low, cd_low)), 1, out, stride, records);
  storeQuad(hn::BitCast(df, hn::InterleaveLower(d64, ab_high, cd_high)), 2, out, stride, records);
  storeQuad(hn::BitCast(df, hn::InterleaveUpper(d64, ab_high, cd_high)), 3, out, stride, records);
}

// Eight vectors of eight lanes, r_c = component c of lanes 0..7, to eight floats of each of
// the first `count` records from `out` on: an 8 x 8 transpose (within 128-bit blocks, then
// of the blocks), one store per record.
HWY_INLINE void storeOctets(VF r0, VF r1, VF r2, VF r3, VF r4, VF r5, VF r6, VF r7, float* out, int count) {
  const DF df;
  const hn::Repartition<double, DF> d64;
  auto pairs = [&](VF a, VF b, VF& low, VF& high) {
    low = hn::InterleaveLower(df, a, b);
    high = hn::InterleaveUpper(df, a, b);
  };
  auto quads = [&](VF a, VF b, VF& low, VF& high) {
    low = hn::BitCast(df, hn::InterleaveLower(d64, hn::BitCast(d64, a), hn::BitCast(d64, b)));
    high = hn::BitCast(df, hn::InterleaveUpper(d64, hn::BitCast(d64, a), hn::BitCast(d64, b)));
  };
  VF t0, t1, t2, t3, t4, t5, t6, t7;
  pairs(r0, r1, t0, t1);  // components 0 1 of lanes 0 1 | 4 5, and of lanes 2 3 | 6 7
  pairs(r2, r3, t2, t3);
  pairs(r4, r5, t4, t5);
  pairs(r6, r7, t6, t7);
  VF s0, s1, s2, s3, s4, s5, s6, s7;
  quads(t0, t2, s0, s1);  // components 0..3 of lanes 0 | 4, and of lanes 1 | 5
  quads(t1, t3, s2, s3);
  quads(t4, t6, s4, s5);  // components 4..7
  quads(t5, t7, s6, s7);
  auto store = [&](VF v, int k) {
    if (k < count) hn::StoreU(v, df, out + k * kShadedFloats);
  };
  store(hn::ConcatLowerLower(df, s4, s0), 0);
  store(hn::ConcatLowerLower(df, s5, s1), 1);
  store(hn::ConcatLowerLower(df, s6, s2), 2);
  store(hn::ConcatLowerLower(df, s7, s3), 3);
  store(hn::ConcatUpperUpper(df, s4, s0), 4);
  store(hn::ConcatUpperUpper(df, s5, s1), 5);
  store(hn::ConcatUpperUpper(df, s6, s2), 6);
  store(hn::ConcatUpperUpper(df, s7, s3), 7);
}
#endif

void StoreShadedLanesSimd(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                          const glm::vec2* uv, int count, ShadedVertex* vertices) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  N_AVX2::StoreShadedLanesSimd(v, front, back, uv, count, vertices);
#elif FFRASTER_SIMD_KERNEL_TARGET
  static_assert(sizeof(ShadedVertex) == kShadedFloats * sizeof(float), "ShadedVertex is packed floats");
  static_assert(offsetof(ShadedVertex, front) == 4 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, back) == 12 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, eye_position) == 20 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, eye_normal) == 23 * sizeof(float), "layout");
  static_assert(offsetof(ShadedVertex, uv) == 26 * sizeof(float), "layout");
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  // uv: the given values, padded with zeros past count (lanes not stored), or zero.
  alignas(32) glm::vec2 padded_uv[kVertexLanes] = {};
  if (uv && count < kVertexLanes) {
    std::copy_n(uv, count, padded_uv);
    uv = padded_uv;
  }
  const float* components[24] = {
      v.clip.c[0], v.clip.c[1], v.clip.c[2], v.clip.c[3],
      front.primary.c[0], front.primary.c[1], front.primary.c[2], front.primary.c[3],
      front.secondary.c[0], front.secondary.c[1], front.secondary.c[2], front.secondary.c[3],
      back.primary.c[0], back.primary.c[1], back.primary.c[2], back.primary.c[3],
      back.secondary.c[0], back.secondary.c[1], back.secondary.c[2], back.secondary.c[3],
      v.eye_position.c[0], v.eye_position.c[1], v.eye_position.c[2], v.eye_normal.c[0]};
  float* out = reinterpret_cast<float*>(vertices);
  for (std::size_t o = 0; o < kVertexLanes && int(o) < count; o += lanes) {
    float* records = out + o * kShadedFloats;
    const int left = count - int(o);
    auto component = [&](int c) { return hn::Load(df, components[c] + o); };
    if (lanes == 8) {
      for (int first = 0; first < 24; first += 8) {
        storeOctets(component(first), component(first + 1), component(first + 2), component(first + 3),
                    component(first + 4), component(first + 5), component(first + 6), component(first + 7),
                    records + first, left);
      }
    } else {
      for (int first = 0; first < 24; first += 4) {
        storeQuads(component(first), component(first + 1), component(first + 2), component(first + 3),
                   records + first, kShadedFloats, firstRecords(left));
      }
    }
    auto u = hn::Zero(df), w = hn::Zero(df);
    if (uv) hn::LoadInterleaved2(df, &uv[o].x, u, w);
    storeQuads(hn::Load(df, v.eye_normal.c[1] + o), hn::Load(df, v.eye_normal.c[2] + o), u, w, records + 24,
               kShadedFloats, firstRecords(left));
  }
#else
  (void)v, (void)front, (void)back, (void)uv, (void)count, (void)vertices;
#endif
}

void StoreRasterLanesSimd(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                          const glm::vec2* uv, int count, const Viewport::Transform& t,
                          const InterpolationLayout& layout, RasterVertex* vertices) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  N_AVX2::StoreRasterLanesSimd(v, front, back, uv, count, t, layout, vertices);
#elif FFRASTER_SIMD_KERNEL_TARGET
  constexpr int kRasterFloats = int(sizeof(RasterVertex) / sizeof(float));
  static_assert(offsetof(RasterVertex, window) == 4 * sizeof(float), "layout");
  static_assert(offsetof(RasterVertex, varyings) == 8 * sizeof(float), "layout");
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  // uv: the given values, padded with zeros past count (lanes not stored), or zero.
  alignas(32) glm::vec2 padded_uv[kVertexLanes] = {};
  if (uv && count < kVertexLanes) {
    std::copy_n(uv, count, padded_uv);
    uv = padded_uv;
  }
  float* out = reinterpret_cast<float*>(vertices);
  for (std::size_t o = 0; o < kVertexLanes && int(o) < count; o += lanes) {
    float* records = out + o * kRasterFloats;
    const unsigned all = firstRecords(count - int(o));
    const auto x = hn::Load(df, v.clip.c[0] + o), y = hn::Load(df, v.clip.c[1] + o);
    const auto z = hn::Load(df, v.clip.c[2] + o), w = hn::Load(df, v.clip.c[3] + o);
    storeQuads(x, y, z, w, records, kRasterFloats, all);
    // setRasterPosition: the window position only inside the frustum.
    const hn::RebindToSigned<decltype(df)> di;
    const auto inside = hn::RebindMask(df, hn::Eq(viewport_lanes::clipMaskLanes(df, x, y, z, w), hn::Zero(di)));
    std::uint8_t inside_bits[8] = {};
    hn::StoreMaskBits(df, inside, inside_bits);
    VF wx, wy, wz, one_over_w;
    viewport_lanes::windowLanes(df, t, x, y, z, w, wx, wy, wz, one_over_w);
    storeQuads(wx, wy, wz, one_over_w, records + 4, kRasterFloats, all & inside_bits[0]);
    // setRasterColors: the colours the layout interpolates.
    auto storeColor = [&](const LaneBlock<4>& color, int slot) {
      storeQuads(hn::Load(df, color.c[0] + o), hn::Load(df, color.c[1] + o), hn::Load(df, color.c[2] + o),
                 hn::Load(df, color.c[3] + o), records + 8 + slot, kRasterFloats, all);
    };
    storeColor(front.primary, varying::kFrontPrimary);
    if (layout.separate_specular || layout.aovs) storeColor(front.secondary, varying::kFrontSecondary);
    if (layout.two_sided || layout.aovs) {
      storeColor(back.primary, varying::kBackPrimary);
      storeColor(back.secondary, varying::kBackSecondary);
    }
    if (!layout.aovs) continue;
    // setRasterVaryings' AOV values: eye normal and position, uv (slots 16 to 23).
    static_assert(varying::kEyePosition == varying::kEyeNormal + 3 && varying::kUv == varying::kEyeNormal + 6,
                  "two quads of AOV varyings");
    auto u = hn::Zero(df), w_uv = hn::Zero(df);
    if (uv) hn::LoadInterleaved2(df, &uv[o].x, u, w_uv);
    storeQuads(hn::Load(df, v.eye_normal.c[0] + o), hn::Load(df, v.eye_normal.c[1] + o),
               hn::Load(df, v.eye_normal.c[2] + o), hn::Load(df, v.eye_position.c[0] + o),
               records + 8 + varying::kEyeNormal, kRasterFloats, all);
    storeQuads(hn::Load(df, v.eye_position.c[1] + o), hn::Load(df, v.eye_position.c[2] + o), u, w_uv,
               records + 8 + varying::kEyeNormal + 4, kRasterFloats, all);
  }
#else
  (void)v, (void)front, (void)back, (void)uv, (void)count, (void)t, (void)layout, (void)vertices;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(HasVertexLanes);
HWY_EXPORT(StoreShadedLanesSimd);
HWY_EXPORT(StoreRasterLanesSimd);

bool vertexLanesAvailable() { return HWY_DYNAMIC_DISPATCH(HasVertexLanes)(); }

namespace stage_detail {
void storeShadedLanes(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                      const glm::vec2* uv, int count, ShadedVertex* out) {
  HWY_DYNAMIC_DISPATCH(StoreShadedLanesSimd)(v, front, back, uv, count, out);
}

void storeRasterLanes(const VertexLanes& v, const FaceColorLanes& front, const FaceColorLanes& back,
                      const glm::vec2* uv, int count, const Viewport& viewport, const InterpolationLayout& layout,
                      RasterVertex* out) {
  HWY_DYNAMIC_DISPATCH(StoreRasterLanesSimd)(v, front, back, uv, count, viewport.transform(), layout, out);
}
}  // namespace stage_detail
}  // namespace ffraster
#endif  // HWY_ONCE
