// Triangle set-up's SIMD kernel, written once with Highway: see triangle_setup_simd.h for
// the contract and triangle_setup.cpp for the portable code it reproduces.
//
// Lane k holds triangle k. The integer half performs setupPositions' exact operations in
// 64-bit lanes: the products of the area and of makeEdge take 32-bit operands (MulEven,
// a 32 x 32 -> 64-bit multiply), which is exact because snapped coordinates are bounded
// by 2^29 (triangle_detail::kMaxSnapped) and so their differences by 2^30; a lane with an
// unsnappable coordinate (kInvalidFixed) computes garbage and is rejected, as
// setupPositions rejects it first. The float half performs PlaneBuilder's operations in
// the same order: multiplies, adds, subtracts and one exact division, no fused
// multiply-add (the portable code has none there either).
#include <raster/triangle_setup_simd.h>

#include <raster/simd_kernels.h>

#include <cstddef>
#include <cstdint>
#include <utility>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/triangle_setup_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;
using triangle_detail::kSetupGroup;

// One value of each triangle of the group, lane k for triangle k.
template <typename T>
struct GroupLanes {
  alignas(64) T lane[kSetupGroup];
};
using Lanes64 = GroupLanes<std::int64_t>;
using LanesF = GroupLanes<float>;

// The vertices of each triangle, in set-up order once setupPositionsLanes has swapped them.
using GroupVertices = const RasterVertex* [kSetupGroup][3];

// Bit k for lane k of a group of lanes starting at triangle `first`.
template <class D>
HWY_INLINE unsigned maskBits(D d, hn::Mask<D> mask, std::size_t first) {
  std::uint8_t bytes[16] = {};
  hn::StoreMaskBits(d, mask, bytes);
  return unsigned(bytes[0]) << first;
}

// setupPositions for the group; bit k of the result is its return value for triangle k.
// Vertices 0 and 1 of `v[k]` are swapped where it swaps them.
unsigned setupPositionsLanes(const SetupContext& context, const SetupInput* in, GroupVertices& v,
                             TriangleSetup* const* out) {
  const hn::CappedTag<std::int64_t, kSetupGroup> d;
  const hn::Repartition<std::int32_t, decltype(d)> d32;
  const std::size_t lanes = hn::Lanes(d);
  Lanes64 coordinate[3][2];
  for (int t = 0; t < kSetupGroup; ++t) {
    for (int k = 0; k < 3; ++k) {
      coordinate[k][0].lane[t] = in[t].s[k].x;
      coordinate[k][1].lane[t] = in[t].s[k].y;
    }
  }
  // The exact product of two values that fit int32 (see the header comment).
  auto product = [&](hn::Vec<decltype(d)> a, hn::Vec<decltype(d)> b) {
    return hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
  };
  Lanes64 c[3], step_x[3], step_y[3], bounds[4];
  unsigned kept_bits = 0, swap_bits = 0, front_bits = 0, small_bits = 0;
  const auto zero = hn::Zero(d);
  for (std::size_t first = 0; first < std::size_t(kSetupGroup); first += lanes) {
    const auto x0_in = hn::Load(d, coordinate[0][0].lane + first), y0_in = hn::Load(d, coordinate[0][1].lane + first);
    const auto x1_in = hn::Load(d, coordinate[1][0].lane + first), y1_in = hn::Load(d, coordinate[1][1].lane + first);
    const auto x2 = hn::Load(d, coordinate[2][0].lane + first), y2 = hn::Load(d, coordinate[2][1].lane + first);
    const auto invalid_fixed = hn::Set(d, triangle_detail::kInvalidFixed);
    const auto invalid = hn::Or(hn::Or(hn::Or(hn::Eq(x0_in, invalid_fixed), hn::Eq(y0_in, invalid_fixed)),
                                       hn::Or(hn::Eq(x1_in, invalid_fixed), hn::Eq(y1_in, invalid_fixed))),
                                hn::Or(hn::Eq(x2, invalid_fixed), hn::Eq(y2, invalid_fixed)));
    const auto area = hn::Sub(product(hn::Sub(x0_in, x1_in), hn::Sub(y2, y0_in)),
                              product(hn::Sub(x2, x0_in), hn::Sub(y0_in, y1_in)));
    const auto counter_clockwise = hn::Lt(zero, area);
    const auto front = context.raster.front_face == FrontFace::kCcw ? counter_clockwise : hn::Not(counter_clockwise);
    auto kept = hn::AndNot(invalid, hn::Not(hn::Eq(area, zero)));
    switch (context.raster.cull_mode) {
      case CullMode::kNone: break;
      case CullMode::kBack: kept = hn::And(kept, front); break;
      case CullMode::kFront: kept = hn::AndNot(front, kept); break;
      case CullMode::kFrontAndBack: kept = hn::FirstN(d, 0); break;
    }
    // Positive area: swap vertices 0 and 1 where it is negative.
    const auto swap = hn::Not(counter_clockwise);
    const auto x0 = hn::IfThenElse(swap, x1_in, x0_in), x1 = hn::IfThenElse(swap, x0_in, x1_in);
    const auto y0 = hn::IfThenElse(swap, y1_in, y0_in), y1 = hn::IfThenElse(swap, y0_in, y1_in);
    const auto min_x = hn::Min(hn::Min(x0, x1), x2), max_x = hn::Max(hn::Max(x0, x1), x2);
    const auto min_y = hn::Min(hn::Min(y0, y1), y2), max_y = hn::Max(hn::Max(y0, y1), y2);
    // boundingBox: ceil for the minimum, floor for the maximum (arithmetic shifts floor).
    const auto round_up = hn::Set(d, kSubpixelOne - 1);
    const auto x_min = hn::Max(hn::ShiftRight<kSubpixelBits>(hn::Add(min_x, round_up)), zero);
    const auto y_min = hn::Max(hn::ShiftRight<kSubpixelBits>(hn::Add(min_y, round_up)), zero);
    const auto x_max = hn::Min(hn::ShiftRight<kSubpixelBits>(max_x), hn::Set(d, context.width - 1));
    const auto y_max = hn::Min(hn::ShiftRight<kSubpixelBits>(max_y), hn::Set(d, context.height - 1));
    kept = hn::And(kept, hn::And(hn::Not(hn::Lt(x_max, x_min)), hn::Not(hn::Lt(y_max, y_min))));
    // smallExtent.
    const auto small_limit = hn::Set(d, std::int64_t(1) << 14);
    const auto small = hn::And(hn::Lt(hn::Sub(max_x, min_x), small_limit), hn::Lt(hn::Sub(max_y, min_y), small_limit));
    // makeEdge(q[i], q[i + 1]).
    auto storeEdge = [&](int i, hn::Vec<decltype(d)> ax, hn::Vec<decltype(d)> ay, hn::Vec<decltype(d)> bx,
                         hn::Vec<decltype(d)> by) {
      const auto dcdx = hn::Sub(ay, by), dcdy = hn::Sub(ax, bx);
      const auto value = hn::Sub(product(dcdx, ax), product(dcdy, ay));
      const auto owned = hn::Or(hn::Lt(dcdx, zero), hn::And(hn::Eq(dcdx, zero), hn::Lt(dcdy, zero)));
      hn::Store(hn::IfThenElse(owned, hn::Add(value, hn::Set(d, 1)), value), d, c[i].lane + first);
      hn::Store(hn::ShiftLeft<kSubpixelBits>(hn::Sub(zero, dcdx)), d, step_x[i].lane + first);
      hn::Store(hn::ShiftLeft<kSubpixelBits>(dcdy), d, step_y[i].lane + first);
    };
    storeEdge(0, x0, y0, x1, y1);
    storeEdge(1, x1, y1, x2, y2);
    storeEdge(2, x2, y2, x0, y0);
    hn::Store(x_min, d, bounds[0].lane + first);
    hn::Store(y_min, d, bounds[1].lane + first);
    hn::Store(x_max, d, bounds[2].lane + first);
    hn::Store(y_max, d, bounds[3].lane + first);
    kept_bits |= maskBits(d, kept, first);
    swap_bits |= maskBits(d, swap, first);
    front_bits |= maskBits(d, front, first);
    small_bits |= maskBits(d, small, first);
  }
  for (int t = 0; t < kSetupGroup; ++t) {
    if (!(kept_bits >> t & 1)) continue;
    if (swap_bits >> t & 1) std::swap(v[t][0], v[t][1]);
    TriangleSetup& o = *out[t];
    for (int i = 0; i < 3; ++i) o.edges[i] = {c[i].lane[t], step_x[i].lane[t], step_y[i].lane[t]};
    o.x_min = int(bounds[0].lane[t]);
    o.y_min = int(bounds[1].lane[t]);
    o.x_max = int(bounds[2].lane[t]);
    o.y_max = int(bounds[3].lane[t]);
    o.front_facing = front_bits >> t & 1;
    o.edges_fit_int32 = (small_bits >> t & 1) || edgesFitInt32(o.edges, o.x_min, o.x_max + 7, o.y_min, o.y_max);
  }
  return kept_bits;
}

// The varyings a layout interpolates with perspective, in groups of four consecutive
// slots: the primary colour, the secondary colour, and the eight AOV values as two groups.
// A group's base slot is per triangle (two-sided lighting picks the back colours of back
// faces); its four planes go to a per-triangle target.
constexpr int kMaxVaryingGroups = 5;
constexpr int kMaxPlanes = 2 + 4 * kMaxVaryingGroups;  // z, 1 / w, then four a group

struct VaryingGroups {
  int count = 0;
  int base[kMaxVaryingGroups][kSetupGroup];                 // first slot, per triangle
  AttributePlane* target[kMaxVaryingGroups][kSetupGroup];  // its four planes, per triangle
};

// PlaneBuilder and its planes z, 1 / w and varying / w for the lanes of one vector, from
// the vertices' window positions (window(i, c): component c of vertex i) and the groups'
// varyings (varying(g, i, k): component k of group g at vertex i); plane p's a0, dadx, dady
// go to planes[p][0..2] at lane `first`.
template <int kGroups, class DF, class GetWindow, class GetVarying>
HWY_INLINE void planesOfLanes(DF df, const GetWindow& window, const GetVarying& varying, std::size_t first,
                              LanesF (&planes)[kMaxPlanes][3]) {
  const auto half = hn::Set(df, 0.5f);
  const auto x0c = hn::Sub(window(0, 0), half), y0c = hn::Sub(window(0, 1), half);
  const auto dx01 = hn::Sub(window(0, 0), window(1, 0)), dy01 = hn::Sub(window(0, 1), window(1, 1));
  const auto dx20 = hn::Sub(window(2, 0), window(0, 0)), dy20 = hn::Sub(window(2, 1), window(0, 1));
  const auto one_over_area = hn::Div(hn::Set(df, 1.0f), hn::Sub(hn::Mul(dx01, dy20), hn::Mul(dy01, dx20)));
  const auto finite = hn::Le(hn::Abs(one_over_area), hn::Set(df, 3.40282347e38f));  // not inf or NaN
  const auto dx01_ooa = hn::Mul(dx01, one_over_area), dy01_ooa = hn::Mul(dy01, one_over_area);
  const auto dx20_ooa = hn::Mul(dx20, one_over_area), dy20_ooa = hn::Mul(dy20, one_over_area);
  // PlaneBuilder::plane; a degenerate triangle's plane is {a0, 0, 0}.
  auto plane = [&](int p, hn::Vec<DF> a0, hn::Vec<DF> a1, hn::Vec<DF> a2) {
    const auto da01 = hn::Sub(a0, a1), da20 = hn::Sub(a2, a0);
    const auto dadx = hn::Sub(hn::Mul(da01, dy20_ooa), hn::Mul(da20, dy01_ooa));
    const auto dady = hn::Sub(hn::Mul(da20, dx01_ooa), hn::Mul(da01, dx20_ooa));
    const auto c = hn::Sub(a0, hn::Add(hn::Mul(dadx, x0c), hn::Mul(dady, y0c)));
    hn::Store(hn::IfThenElse(finite, c, a0), df, planes[p][0].lane + first);
    hn::Store(hn::IfThenElseZero(finite, dadx), df, planes[p][1].lane + first);
    hn::Store(hn::IfThenElseZero(finite, dady), df, planes[p][2].lane + first);
  };
  const auto w0 = window(0, 3), w1 = window(1, 3), w2 = window(2, 3);  // 1 / w_clip
  plane(0, window(0, 2), window(1, 2), window(2, 2));
  plane(1, w0, w1, w2);
  for (int g = 0; g < kGroups; ++g) {
    for (int k = 0; k < 4; ++k) {  // perspective: the planes of varying / w_clip
      plane(2 + 4 * g + k, hn::Mul(varying(g, 0, k), w0), hn::Mul(varying(g, 1, k), w1),
            hn::Mul(varying(g, 2, k), w2));
    }
  }
}

#if !HWY_HAVE_SCALABLE
// The four consecutive floats at p[t] for the triangles t of one vector (lanes 4b..4b+3
// from p[4b..4b+3] in block b), transposed: out[k] holds float k of each. Data movement
// only: one 4 x 4 transpose per 128-bit block, straight into registers.
template <class DF>
HWY_INLINE void transposeFour(DF df, const float* const* p, hn::Vec<DF> (&out)[4]) {
  const hn::FixedTag<float, 4> d4;
  const hn::Repartition<std::uint64_t, DF> d64;
  constexpr std::size_t kBlocks = hn::MaxLanes(DF()) / 4;
  static_assert(kBlocks == 1 || kBlocks == 2, "one or two blocks of four floats");
  auto row = [&](int j) {
    if constexpr (kBlocks == 1) {
      return hn::LoadU(d4, p[j]);
    } else {
      return hn::Combine(df, hn::LoadU(d4, p[j + 4]), hn::LoadU(d4, p[j]));
    }
  };
  const auto r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  const auto low01 = hn::BitCast(d64, hn::InterleaveLower(df, r0, r1));  // floats 0, 1 of triangles 0, 1
  const auto low23 = hn::BitCast(d64, hn::InterleaveLower(df, r2, r3));
  const auto high01 = hn::BitCast(d64, hn::InterleaveUpper(df, r0, r1));  // floats 2, 3
  const auto high23 = hn::BitCast(d64, hn::InterleaveUpper(df, r2, r3));
  out[0] = hn::BitCast(df, hn::InterleaveLower(d64, low01, low23));
  out[1] = hn::BitCast(df, hn::InterleaveUpper(d64, low01, low23));
  out[2] = hn::BitCast(df, hn::InterleaveLower(d64, high01, high23));
  out[3] = hn::BitCast(df, hn::InterleaveUpper(d64, high01, high23));
}
#endif

// The planes z, 1 / w and those of `groups` for every triangle of the group (rejected ones
// too: their planes are not written out).
template <int kGroups>
void planesOfGroup(const GroupVertices& v, const VaryingGroups& groups, LanesF (&planes)[kMaxPlanes][3]) {
  const hn::CappedTag<float, kSetupGroup> df;
  const std::size_t lanes = hn::Lanes(df);
  const float* position[3][kSetupGroup];
  const float* values[kMaxVaryingGroups][3][kSetupGroup];
  for (int i = 0; i < 3; ++i) {
    for (int t = 0; t < kSetupGroup; ++t) {
      position[i][t] = &v[t][i]->window.x;
      for (int g = 0; g < kGroups; ++g) values[g][i][t] = &v[t][i]->varyings[groups.base[g][t]];
    }
  }
#if HWY_HAVE_SCALABLE
  // Sizeless vectors cannot be held in arrays: gather lane by lane into memory.
  LanesF window[3][4], varying[kMaxVaryingGroups][3][4];
  for (int i = 0; i < 3; ++i) {
    for (int t = 0; t < kSetupGroup; ++t) {
      for (int k = 0; k < 4; ++k) {
        window[i][k].lane[t] = position[i][t][k];
        for (int g = 0; g < kGroups; ++g) varying[g][i][k].lane[t] = values[g][i][t][k];
      }
    }
  }
  for (std::size_t first = 0; first < std::size_t(kSetupGroup); first += lanes) {
    auto window_at = [&](int i, int k) { return hn::Load(df, window[i][k].lane + first); };
    auto varying_at = [&](int g, int i, int k) { return hn::Load(df, varying[g][i][k].lane + first); };
    planesOfLanes<kGroups>(df, window_at, varying_at, first, planes);
  }
#else
  for (std::size_t first = 0; first < std::size_t(kSetupGroup); first += lanes) {
    hn::Vec<decltype(df)> window[3][4], varying[kGroups > 0 ? kGroups : 1][3][4];
    for (int i = 0; i < 3; ++i) {
      transposeFour(df, position[i] + first, window[i]);
      for (int g = 0; g < kGroups; ++g) transposeFour(df, values[g][i] + first, varying[g][i]);
    }
    auto window_at = [&](int i, int k) { return window[i][k]; };
    auto varying_at = [&](int g, int i, int k) { return varying[g][i][k]; };
    planesOfLanes<kGroups>(df, window_at, varying_at, first, planes);
  }
#endif
}

// Which groups the layout interpolates, and where each triangle's planes go (setupPlanes:
// setupColorPlanes and the AOV planes). Flat colours have no group: they are constant.
VaryingGroups varyingGroupsOf(const InterpolationLayout& layout, unsigned accepted, TriangleSetup* const* out) {
  VaryingGroups groups;
  auto add = [&](auto base_of, auto target_of) {
    for (int t = 0; t < kSetupGroup; ++t) {
      const bool kept = accepted >> t & 1;
      groups.base[groups.count][t] = base_of(t, kept);
      groups.target[groups.count][t] = kept ? target_of(*out[t]) : nullptr;
    }
    ++groups.count;
  };
  // Rejected triangles read the front slots: any valid slot does, their planes are dropped.
  auto back = [&](int t, bool kept) { return kept && layout.two_sided && !out[t]->front_facing; };
  if (!layout.flat) {
    add([&](int t, bool kept) { return back(t, kept) ? varying::kBackPrimary : varying::kFrontPrimary; },
        [](TriangleSetup& o) { return o.color; });
    if (layout.separate_specular) {
      add([&](int t, bool kept) { return back(t, kept) ? varying::kBackSecondary : varying::kFrontSecondary; },
          [](TriangleSetup& o) { return o.extras->secondary; });
    }
  }
  if (layout.aovs) {
    add([](int, bool) { return varying::kEyeNormal; }, [](TriangleSetup& o) { return o.extras->aov; });
    add([](int, bool) { return varying::kEyeNormal + 4; }, [](TriangleSetup& o) { return o.extras->aov + 4; });
  }
  if (layout.textured) {
    static_assert(kTexCoordPlanes == 4, "one group");
    add([](int, bool) { return varying::kTexCoord; }, [](TriangleSetup& o) { return o.extras->texcoord; });
  }
  return groups;
}

// Flat colours: the provoking vertex's (vertex 2, which set-up never swaps), constant.
void setFlatColors(const InterpolationLayout& layout, const RasterVertex& provoking, TriangleSetup& o) {
  const bool back = layout.two_sided && !o.front_facing;
  const int primary = back ? varying::kBackPrimary : varying::kFrontPrimary;
  const int secondary = back ? varying::kBackSecondary : varying::kFrontSecondary;
  for (int k = 0; k < kColorPlanes; ++k) o.color[k] = {provoking.varyings[primary + k], 0.0f, 0.0f};
  if (!layout.separate_specular) return;
  for (int k = 0; k < kColorPlanes; ++k) o.extras->secondary[k] = {provoking.varyings[secondary + k], 0.0f, 0.0f};
}

// The planes of the group's accepted triangles (setupPlanes, for every layout).
void setupPlanesLanes(const InterpolationLayout& layout, const GroupVertices& v, unsigned accepted,
                      TriangleSetup* const* out) {
  const VaryingGroups groups = varyingGroupsOf(layout, accepted, out);
  LanesF planes[kMaxPlanes][3];
  switch (groups.count) {
    case 0: planesOfGroup<0>(v, groups, planes); break;
    case 1: planesOfGroup<1>(v, groups, planes); break;
    case 2: planesOfGroup<2>(v, groups, planes); break;
    case 3: planesOfGroup<3>(v, groups, planes); break;
    case 4: planesOfGroup<4>(v, groups, planes); break;
    default: planesOfGroup<5>(v, groups, planes); break;
  }
  auto planeOf = [&](int p, int t) -> AttributePlane {
    return {planes[p][0].lane[t], planes[p][1].lane[t], planes[p][2].lane[t]};
  };
  for (int t = 0; t < kSetupGroup; ++t) {
    if (!(accepted >> t & 1)) continue;
    TriangleSetup& o = *out[t];
    o.z = planeOf(0, t);
    o.one_over_w = planeOf(1, t);
    for (int g = 0; g < groups.count; ++g) {
      for (int k = 0; k < 4; ++k) groups.target[g][t][k] = planeOf(2 + 4 * g + k, t);
    }
    if (layout.flat) setFlatColors(layout, *v[t][2], o);
  }
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

bool SetupTrianglesSimd(const SetupContext& context, const SetupInput* in, TriangleSetup* const* out,
                        unsigned* accepted) {
#if FFRASTER_SIMD_KERNEL_TARGET
  GroupVertices v;
  for (int t = 0; t < kSetupGroup; ++t) {
    for (int i = 0; i < 3; ++i) v[t][i] = in[t].v[i];
  }
  *accepted = setupPositionsLanes(context, in, v, out);
  setupPlanesLanes(context.layout, v, *accepted, out);
  return true;
#else
  (void)context, (void)in, (void)out, (void)accepted;
  return false;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(SetupTrianglesSimd);

namespace triangle_detail {
bool setupTrianglesSimd(const SetupContext& context, const SetupInput* in, TriangleSetup* const* out,
                        unsigned* accepted) {
  return HWY_DYNAMIC_DISPATCH(SetupTrianglesSimd)(context, in, out, accepted);
}
}  // namespace triangle_detail
}  // namespace ffraster
#endif  // HWY_ONCE
