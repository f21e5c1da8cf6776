// detPowf eight lanes at a time (raster-internal; AVX2 + FMA builds only).
//
// Contract: detPowfLanes(x, y, active, groups, out, tables) gives in every lane set in
// `active` exactly detPowf(x, y)'s bits (other lanes: unspecified, no scalar work).
// Per lane it performs the operations of det_math_pow.cpp's table-driven fast path in
// double (the same tables, the same constants and operation order, no fusing),
// applies detPowfReference's special values with selects, and hands the lanes that path
// cannot decide (near a float midpoint, t between 127.5 and 129, subnormal x) to the
// scalar detPowfReference, as detPowf does.
#ifndef FFRASTER_RASTER_DET_MATH_POW_LANES_H
#define FFRASTER_RASTER_DET_MATH_POW_LANES_H

#include <raster/det_math.h>
#include <raster/vertex_lanes.h>

#include <cstdint>

namespace ffraster {

// The fast path's tables (det_math_pow.cpp): inverse[j] ~ 1 / (1 + (j + 0.5) / 256) with
// 16 significant bits, minus_log2_inverse[j] = -log2(inverse[j]), exp2_fraction[j] =
// 2^(j / 256), all computed once by the reference routines.
struct DetPowTables {
  double inverse[256];
  double minus_log2_inverse[256];
  double exp2_fraction[256];
};
const DetPowTables& detPowTables();

#if FFRASTER_HAVE_AVX2_VERTEX
namespace pow_lanes {

FFRASTER_LANES_TARGET inline __m256d pd(double v) { return _mm256_set1_pd(v); }

// A mask of four 64-bit lanes as four 32-bit lanes.
FFRASTER_LANES_TARGET inline __m128 narrowMask(__m256d mask) {
  const __m256i even = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(mask), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6));
  return _mm_castsi128_ps(_mm256_castsi256_si128(even));
}

// table[index] for four lanes, as four loads: on the development CPU (AMD Zen 4) that was
// ~5% faster in the vertex stage than vgatherdpd, and shortens the dependency chain.
FFRASTER_LANES_TARGET inline __m256d gather(const double* table, __m128i index) {
  return _mm256_setr_pd(table[_mm_cvtsi128_si32(index)], table[_mm_extract_epi32(index, 1)],
                        table[_mm_extract_epi32(index, 2)], table[_mm_extract_epi32(index, 3)]);
}

// powFast's first half for four lanes: t = y * log2(x) from the log tables.
FFRASTER_LANES_TARGET inline __m256d log2Times(__m128 x, __m128 y, const DetPowTables& tables) {
  const __m128i xbits = _mm_castps_si128(x);
  const __m256d exponent =
      _mm256_cvtepi32_pd(_mm_sub_epi32(_mm_srli_epi32(xbits, 23), _mm_set1_epi32(127)));
  const __m128i j = _mm_and_si128(_mm_srli_epi32(xbits, 15), _mm_set1_epi32(255));
  const __m256i mantissa_bits = _mm256_slli_epi64(
      _mm256_cvtepu32_epi64(_mm_and_si128(xbits, _mm_set1_epi32(0x7fffff))), 29);
  const __m256d mantissa = _mm256_castsi256_pd(
      _mm256_or_si256(mantissa_bits, _mm256_set1_epi64x(0x3ff0000000000000LL)));
  const __m256d inverse = gather(tables.inverse, j);
  const __m256d minus_log2_inverse = gather(tables.minus_log2_inverse, j);
  const __m256d r = _mm256_sub_pd(_mm256_mul_pd(mantissa, inverse), pd(1.0));
  const __m256d r2 = _mm256_mul_pd(r, r);
  const __m256d tail = _mm256_add_pd(_mm256_sub_pd(pd(1.0 / 3.0), _mm256_mul_pd(pd(0.25), r)),
                                     _mm256_mul_pd(pd(0.2), r2));
  const __m256d log1p_r = _mm256_add_pd(_mm256_sub_pd(r, _mm256_mul_pd(pd(0.5), r2)),
                                        _mm256_mul_pd(_mm256_mul_pd(r2, r), tail));
  const __m256d log2_x = _mm256_add_pd(
      exponent, _mm256_add_pd(minus_log2_inverse, _mm256_mul_pd(log1p_r, pd(1.44269504088896340736))));
  return _mm256_mul_pd(_mm256_cvtps_pd(y), log2_x);
}

struct Exp2Result {
  __m128 value;
  __m128 needs_series;  // all ones where the fast value may round unlike the series
};

// powFast's second half for four lanes: 2^t from the exp table, the range tests, and the
// midpoint tests of normal and of small (spacing 2^-149) results.
FFRASTER_LANES_TARGET inline Exp2Result exp2Rounded(__m256d t, const DetPowTables& tables) {
  const __m256d fast = _mm256_and_pd(_mm256_cmp_pd(t, pd(-151.0), _CMP_GE_OQ),
                                     _mm256_cmp_pd(t, pd(127.5), _CMP_LT_OQ));
  const __m256d small = _mm256_cmp_pd(t, pd(-125.5), _CMP_LE_OQ);
  const __m256d bias = pd(6755399441055744.0);  // 1.5 * 2^52
  const __m256d scaled = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(t, pd(256.0)), bias), bias);
  const __m256d f = _mm256_sub_pd(t, _mm256_mul_pd(scaled, pd(1.0 / 256.0)));
  const __m128i n = _mm256_cvtpd_epi32(scaled);  // exact where fast; indices stay in [0, 255]
  const __m128i whole = _mm_srai_epi32(n, 8);
  const __m128i fraction = _mm_and_si128(n, _mm_set1_epi32(255));
  const __m256d g = _mm256_mul_pd(f, pd(0.69314718055994530942));
  const __m256d g2 = _mm256_mul_pd(g, g);
  const __m256d exp_g = _mm256_add_pd(
      _mm256_add_pd(pd(1.0), g),
      _mm256_mul_pd(g2, _mm256_add_pd(_mm256_add_pd(pd(0.5), _mm256_mul_pd(g, pd(1.0 / 6.0))),
                                      _mm256_mul_pd(g2, pd(1.0 / 24.0)))));
  const __m256d power_of_two = _mm256_castsi256_pd(
      _mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_add_epi32(whole, _mm_set1_epi32(1023))), 52));
  const __m256d exp2_fraction = gather(tables.exp2_fraction, fraction);
  const __m256d value = _mm256_mul_pd(_mm256_mul_pd(exp2_fraction, exp_g), power_of_two);
  // Normal results: |low 29 bits - 2^28| <= 2^17, within 2^-35 (relative) of a midpoint.
  const __m256i below = _mm256_and_si256(_mm256_castpd_si256(value), _mm256_set1_epi64x((1LL << 29) - 1));
  const __m256d near_midpoint = _mm256_castsi256_pd(_mm256_and_si256(
      _mm256_cmpgt_epi64(below, _mm256_set1_epi64x((1LL << 28) - (1LL << 17) - 1)),
      _mm256_cmpgt_epi64(_mm256_set1_epi64x((1LL << 28) + (1LL << 17) + 1), below)));
  // Small results: q = value * 2^149 within q * 2^-35 of an integer + 1/2.
  const __m256d q = _mm256_mul_pd(value, pd(0x1p149));
  const __m256d nearest_integer = _mm256_sub_pd(_mm256_add_pd(q, bias), bias);
  const __m256d to_midpoint =
      _mm256_sub_pd(pd(0.5), _mm256_andnot_pd(pd(-0.0), _mm256_sub_pd(q, nearest_integer)));
  const __m256d near_small_midpoint = _mm256_cmp_pd(to_midpoint, _mm256_mul_pd(q, pd(0x1p-35)), _CMP_LE_OQ);
  const __m256d underflow = _mm256_cmp_pd(t, pd(-151.0), _CMP_LT_OQ);
  const __m256d overflow = _mm256_cmp_pd(t, pd(129.0), _CMP_GE_OQ);
  __m128 result = _mm256_cvtpd_ps(value);
  result = _mm_blendv_ps(result, _mm_setzero_ps(), narrowMask(underflow));
  result = _mm_blendv_ps(result, _mm_set1_ps(__builtin_inff()), narrowMask(overflow));
  const __m256d decided = _mm256_or_pd(fast, _mm256_or_pd(underflow, overflow));
  const __m256d near = _mm256_blendv_pd(near_midpoint, near_small_midpoint, small);
  const __m256d needs_series = _mm256_or_pd(_mm256_andnot_pd(decided, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))),
                                            _mm256_and_pd(fast, near));
  return {result, narrowMask(needs_series)};
}

// True in lanes the fast path computes: positive normal finite x != 1, finite y != 0.
FFRASTER_LANES_TARGET inline __m256 ordinary(__m256 x, __m256 y) {
  const __m256 abs_y = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), y);
  const __m256 x_normal = _mm256_and_ps(_mm256_cmp_ps(x, _mm256_set1_ps(1.17549435e-38f), _CMP_GE_OQ),
                                        _mm256_cmp_ps(x, _mm256_set1_ps(__builtin_inff()), _CMP_LT_OQ));
  const __m256 y_finite = _mm256_and_ps(_mm256_cmp_ps(abs_y, _mm256_setzero_ps(), _CMP_GT_OQ),
                                        _mm256_cmp_ps(abs_y, _mm256_set1_ps(__builtin_inff()), _CMP_LT_OQ));
  return _mm256_and_ps(_mm256_and_ps(x_normal, y_finite), _mm256_cmp_ps(x, _mm256_set1_ps(1.0f), _CMP_NEQ_UQ));
}

// detPowfReference's special values (in its order of precedence) where `special` is set.
FFRASTER_LANES_TARGET inline __m256 specialValues(__m256 x, __m256 y, __m256* special) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 inf = _mm256_set1_ps(__builtin_inff());
  const __m256 is_one = _mm256_or_ps(_mm256_cmp_ps(y, zero, _CMP_EQ_OQ), _mm256_cmp_ps(x, one, _CMP_EQ_OQ));
  const __m256 is_nan = _mm256_or_ps(_mm256_cmp_ps(x, y, _CMP_UNORD_Q), _mm256_cmp_ps(x, zero, _CMP_LT_OQ));
  const __m256 x_zero = _mm256_cmp_ps(x, zero, _CMP_EQ_OQ);
  const __m256 x_inf = _mm256_cmp_ps(x, inf, _CMP_EQ_OQ);
  const __m256 y_inf = _mm256_cmp_ps(y, inf, _CMP_EQ_OQ);
  const __m256 y_minus_inf = _mm256_cmp_ps(y, _mm256_set1_ps(-__builtin_inff()), _CMP_EQ_OQ);
  const __m256 y_positive = _mm256_cmp_ps(y, zero, _CMP_GT_OQ);
  const __m256 x_below_one = _mm256_cmp_ps(x, one, _CMP_LT_OQ);
  __m256 v = _mm256_and_ps(y_minus_inf, _mm256_blendv_ps(zero, inf, x_below_one));
  v = _mm256_blendv_ps(v, _mm256_blendv_ps(inf, zero, x_below_one), y_inf);
  v = _mm256_blendv_ps(v, _mm256_blendv_ps(zero, inf, y_positive), x_inf);
  v = _mm256_blendv_ps(v, _mm256_blendv_ps(inf, zero, y_positive), x_zero);
  v = _mm256_blendv_ps(v, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fc00000)), is_nan);  // quiet_NaN
  v = _mm256_blendv_ps(v, one, is_one);
  *special = _mm256_or_ps(_mm256_or_ps(_mm256_or_ps(is_one, is_nan), _mm256_or_ps(x_zero, x_inf)),
                          _mm256_or_ps(y_inf, y_minus_inf));
  return v;
}

}  // namespace pow_lanes

// out = detPowf(x, y) for groups (at most kMaxLaneGroups) of eight lanes, exactly in every
// lane whose `active` word has its sign bit set. In passes over the groups (log, then
// exp, then the few series lanes) so that the groups' long dependency chains overlap.
FFRASTER_LANES_TARGET inline void detPowfLanes(const LaneBlock<1>* x, const LaneBlock<1>* y,
                                               const LaneBlock<1>* active, int groups, LaneBlock<1>* out,
                                               const DetPowTables& tables) {
  alignas(32) double t[kMaxLaneGroups][kVertexLanes];
  int series_lanes[kMaxLaneGroups];
  int special_groups = 0;
  for (int g = 0; g < groups; ++g) {
    const __m256 xg = _mm256_load_ps(x[g].c[0]);
    const __m256 yg = _mm256_load_ps(y[g].c[0]);
    _mm256_store_pd(t[g], pow_lanes::log2Times(_mm256_castps256_ps128(xg), _mm256_castps256_ps128(yg), tables));
    _mm256_store_pd(t[g] + 4, pow_lanes::log2Times(_mm256_extractf128_ps(xg, 1), _mm256_extractf128_ps(yg, 1), tables));
    const __m256 other = _mm256_andnot_ps(pow_lanes::ordinary(xg, yg), _mm256_load_ps(active[g].c[0]));
    if (_mm256_movemask_ps(other) != 0) special_groups |= 1 << g;
  }
  for (int g = 0; g < groups; ++g) {
    const pow_lanes::Exp2Result low = pow_lanes::exp2Rounded(_mm256_load_pd(t[g]), tables);
    const pow_lanes::Exp2Result high = pow_lanes::exp2Rounded(_mm256_load_pd(t[g] + 4), tables);
    _mm256_store_ps(out[g].c[0], _mm256_set_m128(high.value, low.value));
    const __m256 series = _mm256_and_ps(_mm256_set_m128(high.needs_series, low.needs_series),
                                        _mm256_load_ps(active[g].c[0]));
    series_lanes[g] = _mm256_movemask_ps(series);
  }
  // Lanes outside the fast path's domain: special values by selects, subnormal x by the series.
  for (int g = 0; g < groups; ++g) {
    if (!(special_groups & (1 << g))) continue;
    const __m256 xg = _mm256_load_ps(x[g].c[0]);
    const __m256 yg = _mm256_load_ps(y[g].c[0]);
    __m256 special;
    const __m256 value = pow_lanes::specialValues(xg, yg, &special);
    _mm256_store_ps(out[g].c[0], _mm256_blendv_ps(_mm256_load_ps(out[g].c[0]), value, special));
    const __m256 subnormal = _mm256_andnot_ps(special, _mm256_andnot_ps(pow_lanes::ordinary(xg, yg), _mm256_load_ps(active[g].c[0])));
    series_lanes[g] = (series_lanes[g] & ~_mm256_movemask_ps(special)) | _mm256_movemask_ps(subnormal);
  }
  for (int g = 0; g < groups; ++g) {
    for (int lanes = series_lanes[g]; lanes != 0; lanes &= lanes - 1) {
      const int k = __builtin_ctz(static_cast<unsigned>(lanes));
      out[g].c[0][k] = detPowfReference(x[g].c[0][k], y[g].c[0][k]);
    }
  }
}
#endif  // FFRASTER_HAVE_AVX2_VERTEX

}  // namespace ffraster

#endif  // FFRASTER_RASTER_DET_MATH_POW_LANES_H
