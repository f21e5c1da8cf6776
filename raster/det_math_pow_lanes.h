// detPowf on lanes, written once with Highway (raster-internal, per-target header).
//
// Contract: include after <hwy/highway.h> in a unit compiled for every target
// (foreach_target.h); it defines, in ffraster::HWY_NAMESPACE on targets with a SIMD kernel
// (raster/simd_kernels.h), detPowfLanes(x, y, active, groups, out, tables): for groups (at
// most kMaxLaneGroups) of kVertexLanes lanes it gives in every lane whose `active` word
// has its sign bit set exactly detPowf(x, y)'s bits (other lanes: unspecified, no scalar
// work). Per lane it performs the operations of det_math_pow.cpp's table-driven fast path
// in double (the same tables, constants and operation order; no fused operation), applies
// detPowfReference's special values with selects, and hands the lanes that path cannot
// decide (near a float midpoint, t between 127.5 and 129, subnormal x) to the scalar
// detPowfReference, as detPowf does. A vector holds up to four doubles (AVX2, AVX-512,
// SVE: four; NEON: two), so a block of eight lanes is two or four vectors.

// Per-target include guard (Highway's toggle idiom: once per target).
#if defined(FFRASTER_RASTER_DET_MATH_POW_LANES_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FFRASTER_RASTER_DET_MATH_POW_LANES_H_
#undef FFRASTER_RASTER_DET_MATH_POW_LANES_H_
#else
#define FFRASTER_RASTER_DET_MATH_POW_LANES_H_
#endif

#include <raster/det_math.h>
#include <raster/det_math_pow_tables.h>
#include <raster/simd_kernels.h>
#include <raster/vertex_lanes.h>

#include <hwy/highway.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace pow_lanes {
namespace hn = hwy::HWY_NAMESPACE;

// Doubles of the fast path, and the floats (and their bits) of the same lanes.
using DD = hn::CappedTag<double, 4>;
using DF = hn::Rebind<float, DD>;
using DI = hn::Rebind<std::int32_t, DD>;
using DU = hn::Rebind<std::uint32_t, DD>;
using DI64 = hn::Rebind<std::int64_t, DD>;
using DU64 = hn::Rebind<std::uint64_t, DD>;

// One bit per lane (at most eight lanes), lane 0 lowest.
template <class D>
HWY_INLINE unsigned laneBits(D d, hn::Mask<D> mask) {
  std::uint8_t bytes[8] = {};
  hn::StoreMaskBits(d, mask, bytes);
  return bytes[0];
}

// Lanes whose word has its sign bit set.
HWY_INLINE hn::Mask<DF> signBitSet(hn::Vec<DF> v) {
  const DI di;
  return hn::RebindMask(DF(), hn::Lt(hn::BitCast(di, v), hn::Zero(di)));
}

// table[index], one scalar load per lane: on the development CPU (AMD Zen 4) faster in
// the vertex stage than a gather instruction, and a shorter dependency chain.
HWY_INLINE hn::Vec<DD> lookup(const double* table, hn::Vec<DI> index) {
  const DD dd;
  alignas(32) std::int32_t lanes[4];
  alignas(32) double values[4];
  hn::Store(index, DI(), lanes);
  for (std::size_t k = 0; k < hn::Lanes(dd); ++k) values[k] = table[lanes[k]];
  return hn::Load(dd, values);
}

// powFast's first half: t = y * log2(x) from the log tables.
HWY_INLINE hn::Vec<DD> log2Times(hn::Vec<DF> x, hn::Vec<DF> y, const DetPowTables& tables) {
  const DD dd;
  const DI di;
  const DU du;
  const DU64 du64;
  const auto xbits = hn::BitCast(du, x);
  const auto exponent =
      hn::PromoteTo(dd, hn::Sub(hn::BitCast(di, hn::ShiftRight<23>(xbits)), hn::Set(di, 127)));
  const auto j = hn::BitCast(di, hn::And(hn::ShiftRight<15>(xbits), hn::Set(du, 255)));
  const auto mantissa_bits = hn::ShiftLeft<29>(hn::PromoteTo(du64, hn::And(xbits, hn::Set(du, 0x7fffffu))));
  const auto mantissa = hn::BitCast(dd, hn::Or(mantissa_bits, hn::Set(du64, 0x3ff0000000000000ULL)));
  const auto inverse = lookup(tables.inverse, j);
  const auto minus_log2_inverse = lookup(tables.minus_log2_inverse, j);
  const auto r = hn::Sub(hn::Mul(mantissa, inverse), hn::Set(dd, 1.0));
  const auto r2 = hn::Mul(r, r);
  const auto tail = hn::Add(hn::Sub(hn::Set(dd, 1.0 / 3.0), hn::Mul(hn::Set(dd, 0.25), r)), hn::Mul(hn::Set(dd, 0.2), r2));
  const auto log1p_r = hn::Add(hn::Sub(r, hn::Mul(hn::Set(dd, 0.5), r2)), hn::Mul(hn::Mul(r2, r), tail));
  const auto log2_x =
      hn::Add(exponent, hn::Add(minus_log2_inverse, hn::Mul(log1p_r, hn::Set(dd, 1.44269504088896340736))));
  return hn::Mul(hn::PromoteTo(dd, y), log2_x);
}

// powFast's second half: 2^t from the exp table rounded to float (0 and +inf beyond the
// range), and the lanes where that may round unlike the series (`needs_series`): the
// undecided range and the midpoint tests of normal and of small (spacing 2^-149) results.
HWY_INLINE hn::Vec<DF> exp2Rounded(hn::Vec<DD> t, const DetPowTables& tables, hn::Mask<DD>& needs_series) {
  const DD dd;
  const DI di;
  const DI64 di64;
  const auto fast = hn::And(hn::Ge(t, hn::Set(dd, -151.0)), hn::Lt(t, hn::Set(dd, 127.5)));
  const auto small = hn::Le(t, hn::Set(dd, -125.5));
  const auto bias = hn::Set(dd, 6755399441055744.0);  // 1.5 * 2^52
  const auto scaled = hn::Sub(hn::Add(hn::Mul(t, hn::Set(dd, 256.0)), bias), bias);
  const auto f = hn::Sub(t, hn::Mul(scaled, hn::Set(dd, 1.0 / 256.0)));
  const auto n = hn::DemoteTo(di, scaled);  // exact where fast; the indices stay in [0, 255]
  const auto whole = hn::ShiftRight<8>(n);
  const auto fraction = hn::And(n, hn::Set(di, 255));
  const auto g = hn::Mul(f, hn::Set(dd, 0.69314718055994530942));
  const auto g2 = hn::Mul(g, g);
  const auto exp_g = hn::Add(hn::Add(hn::Set(dd, 1.0), g),
                             hn::Mul(g2, hn::Add(hn::Add(hn::Set(dd, 0.5), hn::Mul(g, hn::Set(dd, 1.0 / 6.0))),
                                                 hn::Mul(g2, hn::Set(dd, 1.0 / 24.0)))));
  const auto power_of_two =
      hn::BitCast(dd, hn::ShiftLeft<52>(hn::PromoteTo(di64, hn::Add(whole, hn::Set(di, 1023)))));
  const auto value = hn::Mul(hn::Mul(lookup(tables.exp2_fraction, fraction), exp_g), power_of_two);
  // Normal results: |low 29 bits - 2^28| <= 2^17, within 2^-35 (relative) of a midpoint.
  const auto below = hn::And(hn::BitCast(di64, value), hn::Set(di64, (std::int64_t(1) << 29) - 1));
  const auto near_midpoint =
      hn::RebindMask(dd, hn::And(hn::Gt(below, hn::Set(di64, (std::int64_t(1) << 28) - (std::int64_t(1) << 17) - 1)),
                                 hn::Gt(hn::Set(di64, (std::int64_t(1) << 28) + (std::int64_t(1) << 17) + 1), below)));
  // Small results: q = value * 2^149 within q * 2^-35 of an integer + 1/2.
  const auto q = hn::Mul(value, hn::Set(dd, 0x1p149));
  const auto nearest_integer = hn::Sub(hn::Add(q, bias), bias);
  const auto to_midpoint = hn::Sub(hn::Set(dd, 0.5), hn::Abs(hn::Sub(q, nearest_integer)));
  const auto near_small_midpoint = hn::Le(to_midpoint, hn::Mul(q, hn::Set(dd, 0x1p-35)));
  const auto underflow = hn::Lt(t, hn::Set(dd, -151.0));
  const auto overflow = hn::Ge(t, hn::Set(dd, 129.0));
  const auto decided = hn::Or(fast, hn::Or(underflow, overflow));
  const auto near = hn::Or(hn::And(small, near_small_midpoint), hn::AndNot(small, near_midpoint));
  needs_series = hn::Or(hn::Not(decided), hn::And(fast, near));
  // 0 and +inf convert to float exactly, so selecting them before the rounding is the same.
  const auto result = hn::IfThenElse(overflow, hn::Set(dd, HUGE_VAL), hn::IfThenElseZero(hn::Not(underflow), value));
  return hn::DemoteTo(DF(), result);
}

// Lanes the fast path computes: positive normal finite x != 1, finite y != 0.
HWY_INLINE hn::Mask<DF> ordinary(hn::Vec<DF> x, hn::Vec<DF> y) {
  const DF df;
  const auto inf = hn::Set(df, HUGE_VALF);
  const auto abs_y = hn::Abs(y);
  const auto x_normal = hn::And(hn::Ge(x, hn::Set(df, 1.17549435e-38f)), hn::Lt(x, inf));
  const auto y_finite = hn::And(hn::Gt(abs_y, hn::Zero(df)), hn::Lt(abs_y, inf));
  return hn::And(hn::And(x_normal, y_finite), hn::Ne(x, hn::Set(df, 1.0f)));
}

// detPowfReference's special values (in its order of precedence) where `special` is set.
HWY_INLINE hn::Vec<DF> specialValues(hn::Vec<DF> x, hn::Vec<DF> y, hn::Mask<DF>& special) {
  const DF df;
  const auto zero = hn::Zero(df);
  const auto one = hn::Set(df, 1.0f);
  const auto inf = hn::Set(df, HUGE_VALF);
  const auto is_one = hn::Or(hn::Eq(y, zero), hn::Eq(x, one));
  const auto is_nan = hn::Or(hn::Or(hn::IsNaN(x), hn::IsNaN(y)), hn::Lt(x, zero));
  const auto x_zero = hn::Eq(x, zero);
  const auto x_inf = hn::Eq(x, inf);
  const auto y_inf = hn::Eq(y, inf);
  const auto y_minus_inf = hn::Eq(y, hn::Neg(inf));
  const auto y_positive = hn::Gt(y, zero);
  const auto x_below_one = hn::Lt(x, one);
  auto v = hn::IfThenElseZero(y_minus_inf, hn::IfThenElse(x_below_one, inf, zero));
  v = hn::IfThenElse(y_inf, hn::IfThenElse(x_below_one, zero, inf), v);
  v = hn::IfThenElse(x_inf, hn::IfThenElse(y_positive, inf, zero), v);
  v = hn::IfThenElse(x_zero, hn::IfThenElse(y_positive, zero, inf), v);
  const DI di;
  v = hn::IfThenElse(is_nan, hn::BitCast(df, hn::Set(di, 0x7fc00000)), v);  // quiet_NaN
  v = hn::IfThenElse(is_one, one, v);
  special = hn::Or(hn::Or(hn::Or(is_one, is_nan), hn::Or(x_zero, x_inf)), hn::Or(y_inf, y_minus_inf));
  return v;
}

}  // namespace pow_lanes

// out = detPowf(x, y) for groups of kVertexLanes lanes, in passes over the groups (log,
// then exp, then the few special and series lanes) so that the groups' long dependency
// chains overlap.
HWY_INLINE void detPowfLanes(const LaneBlock<1>* x, const LaneBlock<1>* y, const LaneBlock<1>* active, int groups,
                             LaneBlock<1>* out, const DetPowTables& tables) {
  namespace hn = hwy::HWY_NAMESPACE;
  using namespace pow_lanes;
  const DD dd;
  const DF df;
  const std::size_t lanes = hn::Lanes(dd);
  alignas(64) double t[kMaxLaneGroups][kVertexLanes];
  unsigned series_lanes[kMaxLaneGroups] = {};
  unsigned special_groups = 0;
  for (int g = 0; g < groups; ++g) {
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      const auto xs = hn::Load(df, x[g].c[0] + o), ys = hn::Load(df, y[g].c[0] + o);
      hn::Store(log2Times(xs, ys, tables), dd, t[g] + o);
      const auto other = hn::AndNot(ordinary(xs, ys), signBitSet(hn::Load(df, active[g].c[0] + o)));
      if (!hn::AllFalse(df, other)) special_groups |= 1u << g;
    }
  }
  for (int g = 0; g < groups; ++g) {
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      hn::Mask<DD> needs_series;
      hn::Store(exp2Rounded(hn::Load(dd, t[g] + o), tables, needs_series), df, out[g].c[0] + o);
      const unsigned series = laneBits(dd, needs_series) & laneBits(df, signBitSet(hn::Load(df, active[g].c[0] + o)));
      series_lanes[g] |= series << o;
    }
  }
  // Lanes outside the fast path's domain: special values by selects, subnormal x by the series.
  for (int g = 0; g < groups; ++g) {
    if (!(special_groups & (1u << g))) continue;
    for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
      const auto xs = hn::Load(df, x[g].c[0] + o), ys = hn::Load(df, y[g].c[0] + o);
      hn::Mask<DF> special;
      const auto value = specialValues(xs, ys, special);
      hn::Store(hn::IfThenElse(special, value, hn::Load(df, out[g].c[0] + o)), df, out[g].c[0] + o);
      const auto active_lanes = signBitSet(hn::Load(df, active[g].c[0] + o));
      const auto subnormal = hn::AndNot(special, hn::AndNot(ordinary(xs, ys), active_lanes));
      series_lanes[g] = (series_lanes[g] & ~(laneBits(df, special) << o)) | (laneBits(df, subnormal) << o);
    }
  }
  for (int g = 0; g < groups; ++g) {
    for (unsigned bits = series_lanes[g]; bits != 0; bits &= bits - 1) {
      const int k = __builtin_ctz(bits);
      out[g].c[0][k] = detPowfReference(x[g].c[0][k], y[g].c[0][k]);
    }
  }
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
