// Face culling's SIMD kernels (vertex records, triangles), written once with Highway: see face_culling_simd.h for the
// contract and face_culling.cpp (triangleMayProduceFragments) for the decision it
// reproduces.
//
// A vector holds one corner of up to sixteen triangles. Per lane, in exact 32-bit integer
// arithmetic (the triangle's extents are below 2^14 in 1/256 pixel, so every product and
// edge value fits): the snapped area, its sign, facing and the cull mode; the sample
// bounds; and, for bounds of at most 16 samples, each sample against the three edges as
// makeEdge builds them (triangle_setup.cpp). Lanes the integer test cannot decide
// exactly (clip flags, large extents) take the scalar test.
#include <raster/face_culling_simd.h>

#include <raster/simd_kernels.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/face_culling_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <raster/simd_mask_ops.h>
#include <raster/viewport_lanes.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;

// Up to sixteen triangles a group (AVX-512 sixteen, AVX2 eight, NEON four).
using GroupTag = hn::CappedTag<std::int32_t, 16>;
constexpr std::size_t kMaxGroupLanes = 16;

// Gathers first, for a run of groups, into a small buffer, then tests: the lookups of a
// group depend on one another (index, slot, position), and with the tests in the same
// loop the CPU could not overlap one group's lookups with the next group's.
constexpr std::size_t kRunGroups = 16;

// One group in the run buffer: each corner's CullVertex records, (x, y) pairs in lane order.
// (Plain integers, not CullVertex, which would zero the buffer on every call.)
struct GroupPositions {
  alignas(64) std::int32_t corners[3][2 * kMaxGroupLanes];
  alignas(64) std::int32_t slots[3 * kMaxGroupLanes];  // the corners' slots, three a triangle
};

// Corner k's x and y of the group's triangles.
template <class D>
HWY_INLINE void loadCorner(D d, const GroupPositions& p, int k, hn::Vec<D>& x, hn::Vec<D>& y) {
  const auto low = hn::Load(d, p.corners[k]), high = hn::Load(d, p.corners[k] + hn::Lanes(d));
  x = hn::ConcatEven(d, high, low);
  y = hn::ConcatOdd(d, high, low);
}

// The slots of indices, through the block-slot table or the contiguous run.
template <class D>
HWY_INLINE hn::Vec<D> slotsOf(D d, const CullInput& input, hn::Vec<D> index) {
  if (input.contiguous_base >= 0) {
    return hn::Sub(index, hn::Set(d, std::int32_t(std::uint32_t(input.contiguous_base))));
  }
  const auto bits = hn::Set(d, input.block_bits);
  const hn::RebindToUnsigned<D> du;
  const auto block = hn::BitCast(d, hn::Shr(hn::BitCast(du, index), hn::BitCast(du, bits)));
  const auto table = hn::GatherIndex(d, reinterpret_cast<const std::int32_t*>(input.block_slot), block);
  return hn::Add(hn::Shl(table, bits), hn::And(index, hn::Set(d, (1 << input.block_bits) - 1)));
}

// The three corners of the group's triangles from t on: the slots of its indices as they
// lie (three corners a triangle), a vector at a time, then one 8-byte copy per corner.
// Copies, not gathers: on the AVX-512 CPUs measured, 48 loads and stores take less time
// than six 8-lane 64-bit gathers (docs/performance.md, "Culling before lighting").
template <class D>
HWY_INLINE void gatherGroup(D d, const CullInput& input, std::size_t t, GroupPositions& out) {
  const std::size_t n = hn::Lanes(d);
  const auto* indices = reinterpret_cast<const std::int32_t*>(input.indices + 3 * t);
  std::int32_t* slots = out.slots;
  for (std::size_t i = 0; i < 3; ++i) {
    hn::Store(slotsOf(d, input, hn::LoadU(d, indices + i * n)), d, slots + i * n);
  }
  const auto* vertices = reinterpret_cast<const unsigned char*>(input.vertices);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t k = 0; k < 3; ++k) {
      std::memcpy(out.corners[k] + 2 * j, vertices + std::size_t(slots[3 * j + k]) * sizeof(CullVertex),
                  sizeof(CullVertex));
    }
  }
}

// One edge from a to b as makeEdge builds it, at the bounds' first sample:
// dcdx (a.x - 256 x0) - dcdy (a.y - 256 y0) + bias (makeEdge's c + step_x x + step_y y
// rearranged, exact), and its step per sample to the right.
template <class D>
HWY_INLINE void edgeAt(D d, hn::Vec<D> ax, hn::Vec<D> ay, hn::Vec<D> bx, hn::Vec<D> by, hn::Vec<D> x0,
                       hn::Vec<D> y0, hn::Vec<D>& value, hn::Vec<D>& step_x, hn::Vec<D>& step_y) {
  const auto zero = hn::Zero(d);
  const auto dcdx = hn::Sub(ay, by), dcdy = hn::Sub(ax, bx);
  const auto owned = hn::Or(hn::Lt(dcdx, zero), hn::And(hn::Eq(dcdx, zero), hn::Lt(dcdy, zero)));
  const auto rx = hn::Sub(ax, hn::ShiftLeft<kSubpixelBits>(x0));
  const auto ry = hn::Sub(ay, hn::ShiftLeft<kSubpixelBits>(y0));
  const auto bias = hn::IfThenElseZero(owned, hn::Set(d, 1));
  value = hn::Add(hn::Sub(hn::Mul(dcdx, rx), hn::Mul(dcdy, ry)), bias);
  step_x = hn::Sub(zero, hn::ShiftLeft<kSubpixelBits>(dcdx));
  step_y = hn::ShiftLeft<kSubpixelBits>(dcdy);
}

// Lanes of `candidates` with a sample inside, over bounds of at most kColumns x kRows
// samples.
template <int kColumns, int kRows, class D>
HWY_INLINE hn::Mask<D> coversSample(D d, const GroupPositions& p, hn::Mask<D> swap, hn::Vec<D> x0, hn::Vec<D> y0,
                                    hn::Vec<D> columns, hn::Vec<D> rows, hn::Mask<D> candidates) {
  hn::Vec<D> px0, px1, px2, py0, py1, py2;
  loadCorner(d, p, 0, px0, py0);
  loadCorner(d, p, 1, px1, py1);
  loadCorner(d, p, 2, px2, py2);
  // Positive area: swap vertices 0 and 1 where the snapped area is negative, as setup does.
  const auto qx0 = hn::IfThenElse(swap, px1, px0), qx1 = hn::IfThenElse(swap, px0, px1);
  const auto qy0 = hn::IfThenElse(swap, py1, py0), qy1 = hn::IfThenElse(swap, py0, py1);
  hn::Vec<D> row0, row1, row2, step_x0, step_x1, step_x2, step_y0, step_y1, step_y2;
  edgeAt(d, qx0, qy0, qx1, qy1, x0, y0, row0, step_x0, step_y0);
  edgeAt(d, qx1, qy1, px2, py2, x0, y0, row1, step_x1, step_y1);
  edgeAt(d, px2, py2, qx0, qy0, x0, y0, row2, step_x2, step_y2);
  // A sample is inside when the least of its three edge values is positive; a lane has a
  // sample inside when the greatest such least value over its samples in bounds is. Vector
  // minima and maxima, not a compare and mask operation per edge and sample: samples
  // outside the bounds take the least int32, which no edge value is below.
  const auto zero = hn::Zero(d);
  const auto outside = hn::Set(d, INT32_MIN), in_bounds = hn::Set(d, INT32_MAX);
  auto best = outside;
  for (int dy = 0; dy < kRows; ++dy) {
    const auto row_in_bounds = hn::Gt(rows, hn::Set(d, dy));
    if (hn::AllFalse(d, both(candidates, row_in_bounds))) break;
    auto v0 = row0, v1 = row1, v2 = row2;
    auto row_best = outside;
    for (int dx = 0; dx < kColumns; ++dx) {
      // (The same per row: the compiler computes it once.)
      const auto column_limit = hn::IfThenElse(hn::Gt(columns, hn::Set(d, dx)), in_bounds, outside);
      const auto least = hn::Min(hn::Min(v0, v1), hn::Min(v2, column_limit));
      row_best = hn::Max(row_best, least);
      v0 = hn::Add(v0, step_x0);
      v1 = hn::Add(v1, step_x1);
      v2 = hn::Add(v2, step_x2);
    }
    best = hn::Max(best, hn::IfThenElse(row_in_bounds, row_best, outside));
    row0 = hn::Add(row0, step_y0);
    row1 = hn::Add(row1, step_y1);
    row2 = hn::Add(row2, step_y2);
  }
  return both(candidates, hn::Gt(best, zero));
}

// What a group's test reads of the draw, set once per call: read through the context in
// the loop, the fields would be reloaded after every survivor stored (a uint32_t store
// may alias them), and the cull mode would be a branch per group. Scalars, not vectors:
// SVE's sizeless vectors cannot be members.
struct GroupRules {
  std::int32_t keep_ccw, keep_cw;  // 1 where counter-clockwise / clockwise triangles are kept
  std::int32_t last_column, last_row;

  GroupRules(const RasterState& raster, int width, int height) : last_column(width - 1), last_row(height - 1) {
    const CullMode mode = raster.cull_mode;
    const bool keep_front = mode == CullMode::kNone || mode == CullMode::kBack;
    const bool keep_back = mode == CullMode::kNone || mode == CullMode::kFront;
    const bool ccw_is_front = raster.front_face == FrontFace::kCcw;
    keep_ccw = (ccw_is_front ? keep_front : keep_back) ? 1 : 0;
    keep_cw = (ccw_is_front ? keep_back : keep_front) ? 1 : 0;
  }
};

// A window of samples for coversSample, as a type (columns, rows).
template <int kColumns, int kRows>
using Window = std::pair<std::integral_constant<int, kColumns>, std::integral_constant<int, kRows>>;

// A bit per lane (triangle t + lane) that may produce fragments.
template <class D>
HWY_INLINE std::uint64_t survivors(D d, const GroupRules& rules, const SetupContext& context,
                                   const CullInput& input, std::size_t t, const GroupPositions& p) {
  const auto zero = hn::Zero(d);
  hn::Vec<D> x0, x1, x2, y0, y1, y2;
  loadCorner(d, p, 0, x0, y0);
  loadCorner(d, p, 1, x1, y1);
  loadCorner(d, p, 2, x2, y2);
  const auto min_x = hn::Min(x0, hn::Min(x1, x2)), max_x = hn::Max(x0, hn::Max(x1, x2));
  const auto min_y = hn::Min(y0, hn::Min(y1, y2)), max_y = hn::Max(y0, hn::Max(y1, y2));
  const auto extent_limit = hn::Set(d, (1 << 14) - 1);
  const auto unflagged = hn::Gt(min_x, hn::Set(d, kFlagged + 255));
  const auto small = both(both(unflagged, hn::Not(hn::Gt(hn::Sub(max_x, min_x), extent_limit))),
                          hn::Not(hn::Gt(hn::Sub(max_y, min_y), extent_limit)));
  // Snapped area in 32 bits (|factors| < 2^14), its sign, and the cull mode's choice by
  // winding (facing is the winding or its opposite).
  const auto area = hn::Sub(hn::Mul(hn::Sub(x0, x1), hn::Sub(y2, y0)), hn::Mul(hn::Sub(x2, x0), hn::Sub(y0, y1)));
  const auto counter_clockwise = hn::Gt(area, zero);
  const auto keep = hn::IfThenElse(counter_clockwise, hn::Set(d, rules.keep_ccw), hn::Set(d, rules.keep_cw));
  auto kept = both(hn::Not(hn::Eq(area, zero)), hn::Gt(keep, zero));
  // Sample bounds: ceil of the minimum, floor of the maximum, clipped to the viewport.
  const auto round_up = hn::Set(d, kSubpixelOne - 1);
  const auto bx0 = hn::Max(hn::ShiftRight<kSubpixelBits>(hn::Add(min_x, round_up)), zero);
  const auto by0 = hn::Max(hn::ShiftRight<kSubpixelBits>(hn::Add(min_y, round_up)), zero);
  const auto bx1 = hn::Min(hn::ShiftRight<kSubpixelBits>(max_x), hn::Set(d, rules.last_column));
  const auto by1 = hn::Min(hn::ShiftRight<kSubpixelBits>(max_y), hn::Set(d, rules.last_row));
  const auto one = hn::Set(d, 1);
  const auto columns = hn::Add(hn::Sub(bx1, bx0), one), rows = hn::Add(hn::Sub(by1, by0), one);
  kept = both(both(kept, hn::Gt(columns, zero)), hn::Gt(rows, zero));
  const auto many_samples = hn::Gt(hn::Mul(columns, rows), hn::Set(d, 16));
  auto result = hn::And(kept, many_samples);
  const auto few_samples = hn::AndNot(many_samples, kept);
  auto left = few_samples;  // kept, at most 16 samples, in no window tested yet
  if (!hn::AllFalse(d, few_samples)) {
    const auto swap = hn::Lt(area, zero);
    // Every bounds of at most 16 samples fits one of these windows: at most 4 x 4; 5 to 8
    // columns in at most 2 rows; 9 to 16 columns in one row; 5 x 3; and the transposes.
    auto within = [&](int max_columns, int max_rows) {
      return both(hn::Not(hn::Gt(columns, hn::Set(d, max_columns))), hn::Not(hn::Gt(rows, hn::Set(d, max_rows))));
    };
    auto test = [&](auto window) {
      constexpr int kColumns = decltype(window)::first_type::value, kRows = decltype(window)::second_type::value;
      const auto candidates = both(left, within(kColumns, kRows));
      if (hn::AllFalse(d, candidates)) return;
      left = hn::AndNot(candidates, left);
      result = hn::Or(result, coversSample<kColumns, kRows>(d, p, swap, bx0, by0, columns, rows, candidates));
    };
    test(Window<4, 4>());
    test(Window<8, 2>());
    test(Window<2, 8>());
    test(Window<16, 1>());
    test(Window<1, 16>());
    test(Window<5, 3>());
    test(Window<3, 5>());
  }
  // Undecided: extents too large for 32-bit edge values (and, were a shape of at most 16
  // samples missing from the windows above, its lanes).
  const auto undecided = hn::Or(hn::Not(small), left);
  std::uint64_t bits = bitsOf(d, hn::And(result, small));
  std::uint64_t scalar = bitsOf(d, undecided);
  while (scalar) {
    const int lane = __builtin_ctzll(scalar);
    scalar &= scalar - 1;
    bits &= ~(std::uint64_t(1) << lane);
    if (culling_detail::survivesAt(context, input, t + lane)) bits |= std::uint64_t(1) << lane;
  }
  return bits;
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

// Vertex records, a vector of vertices at a time: the clip tests of computeClipMask
// (ordered compares, so NaN is outside), Viewport::toWindow's x and y (exact 1 / w, a
// product and one fused multiply-add each), and snapWindow's (c - 0.5) * 256 rounded to
// nearest even (what roundHalfEven computes for every value it accepts), refused beyond
// 2^29 or NaN as snapWindow refuses it; then makeCullVertex's choice.
std::size_t CullVerticesSimd(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out) {
#if FFRASTER_SIMD_KERNEL_TARGET
  const hn::CappedTag<float, 16> df;
  const hn::RebindToSigned<decltype(df)> di;
  const std::size_t lanes = hn::Lanes(df);
  const Viewport::Transform t = viewport.transform();
  auto snap = [&](hn::Vec<decltype(df)> c, hn::Mask<decltype(di)>& valid) {
    const auto v = hn::Mul(hn::Sub(c, hn::Set(df, 0.5f)), hn::Set(df, float(kSubpixelOne)));
    valid = hn::RebindMask(di, hn::Le(hn::Abs(v), hn::Set(df, triangle_detail::kMaxSnapped)));
    return hn::ConvertTo(di, hn::Round(v));
  };
  std::size_t k = 0;
  for (; k + lanes <= count; k += lanes) {
    hn::Vec<decltype(df)> x, y, z, w;
    hn::LoadInterleaved4(df, &clip[k].x, x, y, z, w);
    const auto mask = viewport_lanes::clipMaskLanes(df, x, y, z, w);
    hn::Vec<decltype(df)> wx, wy, wz, one_over_w;  // (wz and 1 / w unused)
    viewport_lanes::windowLanes(df, t, x, y, z, w, wx, wy, wz, one_over_w);
    hn::Mask<decltype(di)> valid_x, valid_y;
    const auto sx = snap(wx, valid_x), sy = snap(wy, valid_y);
    const auto inside = hn::Eq(mask, hn::Zero(di));
    // Flagged: kFlagged + clip mask outside; kFlagged + kSnapInvalid inside but not snappable.
    const auto flags = hn::IfThenElse(inside, hn::Set(di, std::int32_t(kSnapInvalid)), mask);
    const auto flagged = hn::Add(hn::Set(di, kFlagged), flags);
    const auto good = hn::And(inside, hn::And(valid_x, valid_y));
    hn::StoreInterleaved2(hn::IfThenElse(good, sx, flagged), hn::IfThenElseZero(good, sy), di,
                          reinterpret_cast<std::int32_t*>(out + k));
  }
  return k;
#else
  (void)clip, (void)count, (void)viewport, (void)out;
  return 0;
#endif
}

std::size_t CullTrianglesSimd(const SetupContext& context, const CullInput& input, std::size_t first,
                              std::size_t end, std::vector<std::uint32_t>& survivors_out) {
#if FFRASTER_SIMD_KERNEL_TARGET
  const GroupTag d;
  const std::size_t lanes = hn::Lanes(d);
  GroupPositions run[kRunGroups];
  const GroupRules rules(context.raster, context.width, context.height);
  std::size_t t = first;
  while (t + lanes <= end) {
    const std::size_t groups = std::min(kRunGroups, (end - t) / lanes);
    for (std::size_t g = 0; g < groups; ++g) gatherGroup(d, input, t + lanes * g, run[g]);
    for (std::size_t g = 0; g < groups; ++g, t += lanes) {
      std::uint64_t bits = survivors(d, rules, context, input, t, run[g]);
      while (bits) {
        const int lane = __builtin_ctzll(bits);
        bits &= bits - 1;
        survivors_out.push_back(std::uint32_t(t + std::size_t(lane)));
        if (!input.needed) continue;
        for (int k = 0; k < 3; ++k) markVertexNeeded(input.needed, std::size_t(run[g].slots[3 * lane + k]));
      }
    }
  }
  return t;
#else
  (void)context, (void)input, (void)end, (void)survivors_out;
  return first;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(CullTrianglesSimd);
HWY_EXPORT(CullVerticesSimd);

namespace culling_detail {
std::size_t cullTrianglesSimd(const SetupContext& context, const CullInput& input, std::size_t first,
                              std::size_t end, std::vector<std::uint32_t>& survivors) {
  return HWY_DYNAMIC_DISPATCH(CullTrianglesSimd)(context, input, first, end, survivors);
}

std::size_t cullVerticesSimd(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out) {
  return HWY_DYNAMIC_DISPATCH(CullVerticesSimd)(clip, count, viewport, out);
}
}  // namespace culling_detail
}  // namespace ffraster
#endif  // HWY_ONCE
