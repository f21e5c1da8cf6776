// The rasterizer's SIMD kernel, written once with Highway: see rasterizer_simd.h for the
// contract and rasterizer.cpp for the portable loop it reproduces.
//
// A vector holds a block of kRows rows of W = lanes / kRows pixels: lane i is pixel
// (i % W, i / W) of the block. Per lane it performs the portable loop's operations:
// coverage from the three edge functions (> 0), window z from its plane (two fused
// multiply-adds), the 24-bit conversion (clamp as an ordered compare and a min that maps
// NaN to 0, multiply, round to nearest even; kept as a float's bits in a tile buffer,
// whose depth is encoded so: tileDepthFromUnorm24), the GL_LESS test, 1 / w by exact division,
// each colour plane times w, the colour sum, the 8-bit conversion, and with AOVs each AOV
// plane times w and the normal renormalised (1 / sqrt of its squared length, summed x, y,
// then z), stored lane by lane into the AOV planes. Edge values step in
// wrapping 32-bit arithmetic: a lane's value is exact wherever the pixel lies in the
// rectangle, which the caller checked fits int32; other lanes are masked out, and masked
// lanes neither read nor write memory (so neighbouring tiles, drawn by other threads, are
// never touched), except in a tile buffer, whose blocks' depth and colour are read and
// written back whole, masked lanes with the values read (its margins take what lies past
// the tile: RasterTarget::tile_buffer). In a tile buffer every block of the rectangle is
// drawn, with no branch on its coverage or its depth test.
#include <raster/rasterizer_simd.h>

#include <raster/simd_kernels.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/rasterizer_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>
#include <raster/simd_mask_ops.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;

// The block: up to sixteen 32-bit lanes (AVX-512 sixteen, AVX2 eight, NEON four).
using BlockTag = hn::CappedTag<std::uint32_t, 16>;

// The tag of one row of a block of kRows rows.
template <class D, int kRows>
struct RowTagOf {
  using type = typename RowTagOf<hn::Half<D>, kRows / 2>::type;
};
template <class D>
struct RowTagOf<D, 1> {
  using type = D;
};

// One row's masked load and store. NEON has no masked memory operations (Highway would
// read, blend and write the whole vector, touching pixels of other tiles): lane by lane.
template <class D>
HWY_INLINE hn::Vec<D> loadMasked(D d, hn::Mask<D> mask, const std::uint32_t* p) {
#if HWY_TARGET == HWY_NEON
  alignas(16) std::uint32_t lanes[HWY_MAX_BYTES / 4], on[HWY_MAX_BYTES / 4];
  hn::Store(hn::VecFromMask(d, mask), d, on);
  for (std::size_t i = 0; i < hn::Lanes(d); ++i) lanes[i] = on[i] ? p[i] : 0u;
  return hn::Load(d, lanes);
#elif HWY_TARGET & (HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
  // An SVE mask spans the whole register (a half or capped tag's upper lanes too).
  return hn::MaskedLoad(hn::And(mask, hn::FirstN(d, hn::Lanes(d))), d, p);
#else
  return hn::MaskedLoad(mask, d, p);
#endif
}

template <class D>
HWY_INLINE void storeMasked(D d, hn::Mask<D> mask, hn::Vec<D> v, std::uint32_t* p) {
#if HWY_TARGET == HWY_NEON
  alignas(16) std::uint32_t lanes[HWY_MAX_BYTES / 4], on[HWY_MAX_BYTES / 4];
  hn::Store(hn::VecFromMask(d, mask), d, on);
  hn::Store(v, d, lanes);
  for (std::size_t i = 0; i < hn::Lanes(d); ++i) {
    if (on[i]) p[i] = lanes[i];
  }
#elif HWY_TARGET & (HWY_SVE | HWY_SVE2 | HWY_SVE_256 | HWY_SVE2_128)
  hn::BlendedStore(v, hn::And(mask, hn::FirstN(d, hn::Lanes(d))), d, p);
#else
  hn::BlendedStore(v, mask, d, p);
#endif
}

// The lower and upper halves of a block's mask, for its rows' loads and stores. AVX-512
// masks are bits in mask registers: shift them (a vector round trip, mask to vector to
// mask, costs three instructions per half and made the kernel slower than shifts). Other
// targets' masks are vectors, whose halves are the vector's halves.
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
template <class D>
HWY_INLINE hn::Mask<hn::Half<D>> lowerHalfOfMask(D d, hn::Mask<D> mask) {
  const std::uint64_t half_bits = (std::uint64_t{1} << (hn::Lanes(d) / 2)) - 1;
  return hn::Mask<hn::Half<D>>::FromBits(std::uint64_t(mask.raw) & half_bits);
}
template <class D>
HWY_INLINE hn::Mask<hn::Half<D>> upperHalfOfMask(D d, hn::Mask<D> mask) {
  return hn::Mask<hn::Half<D>>::FromBits(std::uint64_t(mask.raw) >> (hn::Lanes(d) / 2));
}
#else
template <class D>
HWY_INLINE hn::Mask<hn::Half<D>> lowerHalfOfMask(D d, hn::Mask<D> mask) {
  return hn::MaskFromVec(hn::LowerHalf(hn::Half<D>(), hn::VecFromMask(d, mask)));
}
template <class D>
HWY_INLINE hn::Mask<hn::Half<D>> upperHalfOfMask(D d, hn::Mask<D> mask) {
  return hn::MaskFromVec(hn::UpperHalf(hn::Half<D>(), hn::VecFromMask(d, mask)));
}
#endif

// The 32-bit values of a block's rows: row r holds lanes [r * W, (r + 1) * W). Masked
// lanes are not read or written, or, kWhole, every lane is (for a tile buffer, which has
// margins, RasterTarget::tile_buffer: a load of a block a whole store wrote takes the
// stored value directly, where after a masked store it waits for the store to reach the
// cache, and adjacent triangles of a mesh share blocks).
template <int kRows, bool kWhole, class D>
HWY_INLINE hn::Vec<D> loadRows(D d, hn::Mask<D> mask, std::uint32_t* const* rows) {
  if constexpr (kRows == 1) {
    return kWhole ? hn::LoadU(d, rows[0]) : loadMasked(d, mask, rows[0]);
  } else {
    const hn::Half<D> dh;
    const auto low = loadRows<kRows / 2, kWhole>(dh, lowerHalfOfMask(d, mask), rows);
    const auto high = loadRows<kRows / 2, kWhole>(dh, upperHalfOfMask(d, mask), rows + kRows / 2);
    return hn::Combine(d, high, low);
  }
}

template <int kRows, bool kWhole, class D>
HWY_INLINE void storeRows(D d, hn::Mask<D> mask, hn::Vec<D> v, std::uint32_t* const* rows) {
  if constexpr (kRows == 1) {
    if constexpr (kWhole) {
      hn::StoreU(v, d, rows[0]);
    } else {
      storeMasked(d, mask, v, rows[0]);
    }
  } else {
    const hn::Half<D> dh;
    storeRows<kRows / 2, kWhole>(dh, lowerHalfOfMask(d, mask), hn::LowerHalf(dh, v), rows);
    storeRows<kRows / 2, kWhole>(dh, upperHalfOfMask(d, mask), hn::UpperHalf(dh, v), rows + kRows / 2);
  }
}

// AttributePlane::at: fma(dady, py, fma(dadx, px, a0)).
template <class DF>
HWY_INLINE hn::Vec<DF> planeAt(DF df, const AttributePlane& p, hn::Vec<DF> px, hn::Vec<DF> py) {
  return hn::MulAdd(hn::Set(df, p.dady), py, hn::MulAdd(hn::Set(df, p.dadx), px, hn::Set(df, p.a0)));
}

// clampUnit(c) * scale: an ordered compare and a min that maps NaN to 0.
template <class DF>
HWY_INLINE hn::Vec<DF> clampedTimes(DF df, hn::Vec<DF> c, float scale) {
  const auto clamped = hn::IfThenElseZero(hn::Gt(c, hn::Zero(df)), hn::Min(c, hn::Set(df, 1.0f)));
  return hn::Mul(clamped, hn::Set(df, scale));
}

// nearbyint(x) of an x in [0, 2^23], as the bits of the float sum x + 2^23: the sum lies
// in [2^23, 2^24], where floats are the integers, so the addition rounds x to an integer
// exactly as nearbyint does (in every rounding mode, x being >= 0), and the sum's bits
// are 0x4B000000 + that integer. One addition instead of a round, a conversion and the
// conversion's overflow fix-up (Highway's ConvertTo), which x's range never needs.
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<DF>> roundedPlus2p23Bits(DF df, hn::Vec<DF> x) {
  return hn::BitCast(hn::RebindToUnsigned<DF>(), hn::Add(x, hn::Set(df, 8388608.0f)));
}

// depthToUnorm24: nearbyint(clampUnit(z) * 16777215) (Highway's NearestInt rounds to
// nearest even, the default rounding mode, as nearbyint); in a tile buffer, its encoding
// (tileDepthFromUnorm24): the bits of the rounded float itself, one instruction where the
// conversion to an integer takes four with its overflow fix-up (never needed here: the
// product is below 2^24), on the critical path of every block.
template <bool kTileBuffer, class DF>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<DF>> fragmentDepthLanes(DF df, hn::Vec<DF> z) {
  const hn::RebindToUnsigned<DF> du;
  const auto x = clampedTimes(df, z, 16777215.0f);
  if constexpr (kTileBuffer) {
    return hn::BitCast(du, hn::Round(x));
  } else {
    return hn::BitCast(du, hn::NearestInt(x));
  }
}

// shadeColor's operations: the packed 8-bit RGBA of the block's fragments. Channel k's
// colorToUnorm8 is roundedPlus2p23Bits(clampUnit(c) * 255) = 0x4B0000nn: shifted left
// by 8, 16 or 24 bits only nn remains; channel 0 keeps its low byte. With unit_alpha (the
// alpha plane is the 1 / w plane, as every vertex alpha of 1 makes it), alpha is
// p * (1 / p) for the plane's value p, whose colorToUnorm8 is 255 where p is finite and
// not zero and 0 elsewhere (checked for every float p by the test
// UnitAlpha.EveryFloatTimesItsReciprocalConvertsTo255OrZero).
template <class DF, class Shading>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<DF>> shade(DF df, const TriangleSetup& setup, const Shading& layout,
                                                   bool unit_alpha, hn::Vec<DF> fx, hn::Vec<DF> fy) {
  const hn::RebindToUnsigned<DF> du;
  const auto one_over_w = planeAt(df, setup.one_over_w, fx, fy);
  const auto w = hn::Div(hn::Set(df, 1.0f), one_over_w);
  auto channel = [&](int k) {
    auto c = layout.flat() ? hn::Set(df, setup.color[k].a0) : hn::Mul(planeAt(df, setup.color[k], fx, fy), w);
    if (layout.separateSpecular()) {
      const AttributePlane& secondary = setup.extras->secondary[k];
      const auto specular =
          layout.flat() ? hn::Set(df, secondary.a0) : hn::Mul(planeAt(df, secondary, fx, fy), w);
      c = hn::Add(c, specular);
    }
    return roundedPlus2p23Bits(df, clampedTimes(df, c, 255.0f));
  };
  const auto red = hn::And(channel(0), hn::Set(du, 0xFFu));
  const auto green = hn::ShiftLeft<8>(channel(1));
  const auto blue = hn::ShiftLeft<16>(channel(2));
  const auto alpha =
      unit_alpha ? hn::IfThenElseZero(hn::RebindMask(du, both(hn::IsFinite(one_over_w), hn::Ne(one_over_w, hn::Zero(df)))),
                                      hn::Set(du, 0xFF000000u))
                 : hn::ShiftLeft<24>(channel(3));
  return hn::Or(hn::Or(red, green), hn::Or(blue, alpha));
}

// Whether the alpha plane is the 1 / w plane, bit for bit (see shade); only where alpha
// is the primary colour's alone, interpolated.
template <class Shading>
HWY_INLINE bool unitAlpha(const TriangleSetup& setup, const Shading& layout) {
  if (layout.flat() || layout.separateSpecular()) return false;
  const AttributePlane &alpha = setup.color[3], &p = setup.one_over_w;
  auto same = [](float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; };
  return same(alpha.a0, p.a0) && same(alpha.dadx, p.dadx) && same(alpha.dady, p.dady);
}

// What a draw's fragments do, read from its state (any draw) or known at compile time
// (the common draw: smooth colours, no separate specular, depth test on), so that the
// common draw's block loop holds no branch on the layout and keeps its registers.
class AnyShading {
 public:
  explicit AnyShading(const FragmentState& state)
      : flat_(state.layout.flat), separate_specular_(state.layout.separate_specular), depth_test_(state.depth_test),
        aovs_(state.layout.aovs), object_id_(state.object_id) {}
  bool flat() const { return flat_; }
  bool separateSpecular() const { return separate_specular_; }
  bool depthTest() const { return depth_test_; }
  bool aovs() const { return aovs_; }
  std::uint32_t objectId() const { return object_id_; }

 private:
  bool flat_, separate_specular_, depth_test_, aovs_;
  std::uint32_t object_id_;
};

struct CommonShading {
  static bool covers(const FragmentState& state) {
    return state.depth_test && !state.layout.flat && !state.layout.separate_specular && !state.layout.aovs;
  }
  static constexpr bool flat() { return false; }
  static constexpr bool separateSpecular() { return false; }
  static constexpr bool depthTest() { return true; }
  static constexpr bool aovs() { return false; }
  static constexpr std::uint32_t objectId() { return 0; }
};

// writeAovs for the block's passing lanes (lane i is pixel (px + i % width, py + i / width)):
// the AOV planes over w, the normal renormalised where its length is positive, written to
// the framebuffer's planes (AOV draws never use a tile buffer) with the draw's object id
// and the triangle's primitive id.
template <class D, class DF>
HWY_INLINE void writeAovLanes(D d, DF df, const TriangleSetup& setup, std::uint32_t object_id, hn::Mask<D> pass,
                              int px, int py, int width, hn::Vec<DF> fx, hn::Vec<DF> fy, const RasterTarget& target) {
  assert(!target.tile_buffer && target.x_origin == 0 && target.y_origin == 0 && target.aovs);
  if (hn::AllFalse(d, pass)) return;
  constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / 4;
  alignas(64) std::uint32_t on[kMaxLanes];
  alignas(64) float values[kAovPlanes][kMaxLanes];
  hn::Store(hn::VecFromMask(d, pass), d, on);
  const auto w = hn::Div(hn::Set(df, 1.0f), planeAt(df, setup.one_over_w, fx, fy));
  for (int k = 0; k < kAovPlanes; ++k) hn::Store(hn::Mul(planeAt(df, setup.extras->aov[k], fx, fy), w), df, values[k]);
  const auto nx = hn::Load(df, values[0]), ny = hn::Load(df, values[1]), nz = hn::Load(df, values[2]);
  const auto length_squared = hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz));
  const auto scale = hn::Div(hn::Set(df, 1.0f), hn::Sqrt(length_squared));
  const auto positive = hn::Gt(length_squared, hn::Zero(df));
  hn::Store(hn::IfThenElse(positive, hn::Mul(nx, scale), nx), df, values[0]);
  hn::Store(hn::IfThenElse(positive, hn::Mul(ny, scale), ny), df, values[1]);
  hn::Store(hn::IfThenElse(positive, hn::Mul(nz, scale), nz), df, values[2]);
  AovBuffers& aovs = *target.aovs;
  for (int i = 0; i < int(hn::Lanes(d)); ++i) {
    if (!on[i]) continue;
    const std::size_t index = std::size_t(py + i / width) * target.stride + std::size_t(px + i % width);
    aovs.eye_normal[index] = glm::vec3(values[0][i], values[1][i], values[2][i]);
    aovs.eye_position[index] = glm::vec3(values[3][i], values[4][i], values[5][i]);
    aovs.uv[index] = glm::vec2(values[6][i], values[7][i]);
    aovs.object_id[index] = object_id;
    aovs.primitive_id[index] = setup.primitive;
  }
}

// The rectangle in blocks of kRows rows of Lanes(d) / kRows pixels; kTileBuffer: the
// target is a tile buffer, with margins (depth and colour are read and written in whole
// block rows) and encoded depth.
template <int kRows, bool kTileBuffer, class D, class Shading>
HWY_NOINLINE void rasterizeBlocks(D d, const TriangleSetup& setup, const Shading& shading, const PixelRect& r,
                                  const std::int32_t start[3], const RasterTarget& target) {
  const hn::Rebind<float, D> df;
  const hn::RebindToSigned<D> di;
  const int width = int(hn::Lanes(d)) / kRows;
  // Whole rows stay in the tile buffer's margins: a block starting at its last row or
  // pixel reaches kRows - 1 rows and width - 1 pixels past it.
  static_assert(!kTileBuffer || kRows - 1 <= kTileMarginRows, "a block's rows past the tile fit its margin");
  assert(!kTileBuffer || width - 1 <= kTileMarginPixels);
  alignas(64) std::uint32_t lane_x_of[HWY_MAX_BYTES / 4], lane_y_of[HWY_MAX_BYTES / 4];
  for (int i = 0; i < int(hn::Lanes(d)); ++i) {
    lane_x_of[i] = std::uint32_t(i % width);
    lane_y_of[i] = std::uint32_t(i / width);
  }
  const auto lane_x = hn::Load(d, lane_x_of), lane_y = hn::Load(d, lane_y_of);
  // The three edges' values at the block's lanes (no arrays: SVE vectors are sizeless).
  auto edgeAtLanes = [&](int i) {
    const auto sx = std::uint32_t(setup.edges[i].step_x), sy = std::uint32_t(setup.edges[i].step_y);
    return hn::Add(hn::Set(d, std::uint32_t(start[i])),
                   hn::Add(hn::Mul(lane_x, hn::Set(d, sx)), hn::Mul(lane_y, hn::Set(d, sy))));
  };
  auto stepX = [&](int i) { return hn::Set(d, std::uint32_t(setup.edges[i].step_x) * std::uint32_t(width)); };
  auto stepRows = [&](int i) { return hn::Set(d, std::uint32_t(setup.edges[i].step_y) * std::uint32_t(kRows)); };
  auto row_e0 = edgeAtLanes(0), row_e1 = edgeAtLanes(1), row_e2 = edgeAtLanes(2);
  const auto step_x0 = stepX(0), step_x1 = stepX(1), step_x2 = stepX(2);
  const auto step_rows0 = stepRows(0), step_rows1 = stepRows(1), step_rows2 = stepRows(2);
  const auto lane_xi = hn::BitCast(di, lane_x), lane_yi = hn::BitCast(di, lane_y);
  const bool unit_alpha = unitAlpha(setup, shading);
  const auto zero = hn::Zero(di);
  for (int py = r.y0; py < r.y1; py += kRows) {
    const auto ys = hn::Add(hn::Set(di, py), lane_yi);
    const auto in_rows = hn::Lt(ys, hn::Set(di, r.y1));
    const auto fy = hn::ConvertTo(df, ys);
    // Rows past the last are masked out: address the last row for them (or, in a tile
    // buffer, their own rows in the margin for the whole-row depth and colour).
    std::uint32_t* depth_rows[kRows];
    std::uint32_t* color_rows[kRows];
    for (int row = 0; row < kRows; ++row) {
      const int y = std::min(py + row, r.y1 - 1);
      depth_rows[row] = target.depthRow(kTileBuffer ? py + row : y);
      color_rows[row] = reinterpret_cast<std::uint32_t*>(target.colorRow(kTileBuffer ? py + row : y));
    }
    auto e0 = row_e0, e1 = row_e1, e2 = row_e2;
    // The lanes' x and its float (integers below 2^24: the float steps are exact).
    auto next_xs = hn::Add(hn::Set(di, r.x0), lane_xi);
    auto next_fx = hn::ConvertTo(df, next_xs);
    for (int px = r.x0; px < r.x1; px += width) {
      const auto xs = next_xs;
      const auto fx = next_fx;
      next_xs = hn::Add(next_xs, hn::Set(di, width));
      next_fx = hn::Add(next_fx, hn::Set(df, float(width)));
      const auto covered =
          both(both(both(both(in_rows, hn::Lt(xs, hn::Set(di, r.x1))), hn::Gt(hn::BitCast(di, e0), zero)),
                    hn::Gt(hn::BitCast(di, e1), zero)),
               hn::Gt(hn::BitCast(di, e2), zero));
      e0 = hn::Add(e0, step_x0);
      e1 = hn::Add(e1, step_x1);
      e2 = hn::Add(e2, step_x2);
      // In a tile buffer every block is drawn, covered or not (an empty block's depth and
      // colour rows go back unchanged): small triangles' blocks are covered or
      // not at random, and the branch's mispredictions cost more than the blocks' work
      // (docs/performance.md, "Branch-free blocks").
      if (!kTileBuffer && hn::AllFalse(di, covered)) continue;
      std::uint32_t* depth_at[kRows];
      std::uint32_t* color_at[kRows];
      for (int row = 0; row < kRows; ++row) {
        depth_at[row] = depth_rows[row] + (px - target.x_origin);
        color_at[row] = color_rows[row] + (px - target.x_origin);
      }
      const auto depth = fragmentDepthLanes<kTileBuffer>(df, planeAt(df, setup.z, fx, fy));
      auto pass = hn::RebindMask(d, covered);
      if (shading.depthTest()) {
        const auto old = loadRows<kRows, kTileBuffer>(d, pass, depth_at);
        // depth < old, compared as int32 (both are 24-bit, or both encoded).
        pass = both(pass, hn::RebindMask(d, hn::Lt(hn::BitCast(di, depth), hn::BitCast(di, old))));
        if (!kTileBuffer && hn::AllFalse(d, pass)) continue;  // (likewise)
        storeRows<kRows, kTileBuffer>(d, pass, hn::IfThenElse(pass, depth, old), depth_at);
      }
      const auto color = shade(df, setup, shading, unit_alpha, fx, fy);
      // A tile buffer's colour rows too are read, blended and written whole: on the CPUs
      // measured a masked store costs more than the load and blend (docs/performance.md,
      // "Whole rows in a tile buffer").
      if constexpr (kTileBuffer) {
        const auto old_color = loadRows<kRows, true>(d, pass, color_at);
        storeRows<kRows, true>(d, pass, hn::IfThenElse(pass, color, old_color), color_at);
      } else {
        storeRows<kRows, false>(d, pass, color, color_at);
        if (shading.aovs()) writeAovLanes(d, df, setup, shading.objectId(), pass, px, py, width, fx, fy, target);
      }
    }
    row_e0 = hn::Add(row_e0, step_rows0);
    row_e1 = hn::Add(row_e1, step_rows1);
    row_e2 = hn::Add(row_e2, step_rows2);
  }
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

#if FFRASTER_SIMD_KERNEL_TARGET
// rasterizeBlocks in the shape rasterizeRect chose: half or whole vectors, of block_rows.
template <bool kTileBuffer, class Shading>
HWY_INLINE void rasterizeInBlockShape(const TriangleSetup& setup, const Shading& shading, const PixelRect& r,
                                      const std::int32_t start[3], const RasterTarget& target, bool half,
                                      int block_rows) {
  const BlockTag d;
  if (half) {
    const hn::Half<BlockTag> dh;
    if (block_rows == 2) {
      rasterizeBlocks<2, kTileBuffer>(dh, setup, shading, r, start, target);
    } else {
      rasterizeBlocks<1, kTileBuffer>(dh, setup, shading, r, start, target);
    }
  } else if (block_rows == 4) {
    rasterizeBlocks<4, kTileBuffer>(d, setup, shading, r, start, target);
  } else if (block_rows == 2) {
    rasterizeBlocks<2, kTileBuffer>(d, setup, shading, r, start, target);
  } else {
    rasterizeBlocks<1, kTileBuffer>(d, setup, shading, r, start, target);
  }
}

// The rectangle in the block shape that fits it; false where the edges may leave int32.
template <class Shading>
HWY_INLINE bool rasterizeRect(const TriangleSetup& setup, const Shading& shading, const PixelRect& r,
                              const RasterTarget& target) {
  const BlockTag d;
  const int lanes = int(hn::Lanes(d));
  const bool narrow = r.x1 - r.x0 <= 4;
  const int rows = r.y1 - r.y0;
  // The block shape: sixteen lanes as 8 x 2, or 4 x 4 for a narrow rectangle, where the
  // rectangle fills them; else eight lanes as 8 x 1, or 4 x 2 for a narrow one (dense
  // meshes' pixel-sized triangles); four lanes as 4 x 1.
  const bool half = lanes >= 16 && rows <= (narrow ? 2 : 1);
  const int block_lanes = half ? lanes / 2 : lanes;
  const int block_rows = block_lanes >= 16 ? (narrow ? 4 : 2) : block_lanes >= 8 && narrow && rows >= 2 ? 2 : 1;
  const int width = block_lanes / block_rows;
  // Setup checked the whole bounds (x up to x_max + 7); otherwise this rectangle, x up to
  // its last block, is checked here.
  const int x_last = r.x0 + (r.x1 - r.x0 + width - 1) / width * width - 1;
  if (!(setup.edges_fit_int32 && width <= 8) && !edgesFitInt32(setup.edges, r.x0, x_last, r.y0, r.y1 - 1)) {
    return false;
  }
  std::int32_t start[3];
  for (int i = 0; i < 3; ++i) {
    const EdgeFunction& e = setup.edges[i];
    start[i] = std::int32_t(e.c + e.step_x * r.x0 + e.step_y * r.y0);
  }
  if (target.tile_buffer) {
    rasterizeInBlockShape<true>(setup, shading, r, start, target, half, block_rows);
  } else {
    rasterizeInBlockShape<false>(setup, shading, r, start, target, half, block_rows);
  }
  return true;
}

// draw(shading) with the draw's shading, chosen once per call, not per triangle.
template <class Draw>
HWY_INLINE void withShading(const FragmentState& state, Draw&& draw) {
  if (CommonShading::covers(state)) {
    draw(CommonShading());
  } else {
    draw(AnyShading(state));
  }
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

bool RasterizeRectSimd(const TriangleSetup& setup, const FragmentState& state, const PixelRect& r,
                       const RasterTarget& target) {
#if FFRASTER_SIMD_KERNEL_TARGET
  if (state.layout.textured) return false;  // textured layouts: the portable quad loop
  bool drawn = false;
  withShading(state, [&](const auto& shading) { drawn = rasterizeRect(setup, shading, r, target); });
  return drawn;
#else
  (void)setup, (void)state, (void)r, (void)target;
  return false;
#endif
}

bool RasterizeTriangleListsSimd(const TriangleList* lists, std::size_t list_count, const FragmentState& state,
                                const PreparedTile& tile) {
#if FFRASTER_SIMD_KERNEL_TARGET
  if (state.layout.textured) return false;  // textured layouts: the portable quad loop
  withShading(state, [&](const auto& shading) {
    raster_detail::forEachTriangle(lists, list_count, [&](const TriangleSetup& setup) {
      PixelRect r;
      if (!raster_detail::boundsInTile(setup, tile.rect, r)) return;
      if (!rasterizeRect(setup, shading, r, tile.target)) raster_detail::rasterizeRectPortable(setup, state, r, tile.target);
    });
  });
  return true;
#else
  (void)lists, (void)list_count, (void)state, (void)tile;
  return false;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(RasterizeRectSimd);
HWY_EXPORT(RasterizeTriangleListsSimd);

namespace raster_detail {
bool rasterizeRectSimd(const TriangleSetup& setup, const FragmentState& state, const PixelRect& rect,
                       const RasterTarget& target) {
  return HWY_DYNAMIC_DISPATCH(RasterizeRectSimd)(setup, state, rect, target);
}

bool rasterizeTriangleListsSimd(const TriangleList* lists, std::size_t list_count, const FragmentState& state,
                                const PreparedTile& tile) {
  return HWY_DYNAMIC_DISPATCH(RasterizeTriangleListsSimd)(lists, list_count, state, tile);
}
}  // namespace raster_detail
}  // namespace ffraster
#endif  // HWY_ONCE
