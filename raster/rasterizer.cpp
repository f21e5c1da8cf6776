// Rasterizer (GL 2.1 sections 3.5, 3.9, 4.1.6): see rasterizer.h for the contract.
#include <raster/rasterizer.h>

#include <raster/fragment_output.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <raster/cpu_dispatch.h>

#if FFRASTER_HAVE_AVX2_RASTER
#include <immintrin.h>
#endif

namespace ffraster {

namespace {

// The perspective-correct colour of one fragment, colour sum included, in 8 bits.
// The per-fragment helpers are always inlined so the FMA clone of rasterizeTriangle
// evaluates their planes with FMA instructions instead of calls to libm's fmaf (same bits).
[[gnu::always_inline]] inline void shadeColor(const TriangleSetup& setup,
                                              const InterpolationLayout& layout, float px,
                                              float py, float w, std::uint8_t* rgba) {
  for (int k = 0; k < 4; ++k) {
    float c = layout.flat ? setup.color[k].a0 : setup.color[k].at(px, py) * w;
    if (layout.separate_specular) {
      const float s = layout.flat ? setup.color[k + 4].a0 : setup.color[k + 4].at(px, py) * w;
      c = c + s;
    }
    rgba[k] = colorToUnorm8(c);
  }
}

[[gnu::always_inline]] inline void writeAovs(const TriangleSetup& setup, float px, float py,
                                             float w, std::size_t index, std::uint32_t object_id,
                                             AovBuffers& aovs) {
  float values[kAovPlanes];
  for (int k = 0; k < kAovPlanes; ++k) values[k] = setup.aov[k].at(px, py) * w;
  glm::vec3 normal(values[0], values[1], values[2]);
  const float length_squared = (normal.x * normal.x + normal.y * normal.y) + normal.z * normal.z;
  if (length_squared > 0.0f) normal = normal * (1.0f / std::sqrt(length_squared));
  aovs.eye_normal[index] = normal;
  aovs.eye_position[index] = glm::vec3(values[3], values[4], values[5]);
  aovs.uv[index] = glm::vec2(values[6], values[7]);
  aovs.object_id[index] = object_id;
  aovs.primitive_id[index] = setup.primitive;
}

#if FFRASTER_HAVE_AVX2_RASTER
// Eight pixels of a row at a time with AVX2 + FMA: the same IEEE operations per pixel as
// the scalar loop below (vfmadd = correctly rounded fma per lane, exact division, round
// to nearest even = nearbyint in the default mode, clampUnit as an ordered compare and a
// min that maps NaN to 0), so the bytes are the same. Edge functions are stepped in
// int32, which the caller has checked holds every value the rectangle needs.
using V8f = __m256;
using V8i = __m256i;

__attribute__((target("avx2,fma"))) inline V8f planeAt8(const AttributePlane& p, V8f px, V8f py) {
  return _mm256_fmadd_ps(_mm256_set1_ps(p.dady), py,
                         _mm256_fmadd_ps(_mm256_set1_ps(p.dadx), px, _mm256_set1_ps(p.a0)));
}

__attribute__((target("avx2,fma"))) inline V8f clampUnit8(V8f c) {
  const V8f positive = _mm256_cmp_ps(c, _mm256_setzero_ps(), _CMP_GT_OQ);  // false for NaN
  return _mm256_and_ps(positive, _mm256_min_ps(c, _mm256_set1_ps(1.0f)));
}

__attribute__((target("avx2,fma"))) inline V8i toUnorm8(V8f c, float scale) {
  const V8f scaled = _mm256_mul_ps(clampUnit8(c), _mm256_set1_ps(scale));
  return _mm256_cvttps_epi32(_mm256_round_ps(scaled, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
}

// The 8-bit RGBA of eight fragments at (fx, fy): shadeColor's operations, lane by lane.
__attribute__((target("avx2,fma"))) inline V8i shade8(const TriangleSetup& setup,
                                                      const InterpolationLayout& layout, V8f fx, V8f fy) {
  const V8f w = _mm256_div_ps(_mm256_set1_ps(1.0f), planeAt8(setup.one_over_w, fx, fy));
  V8i rgba = _mm256_setzero_si256();
  for (int k = 0; k < 4; ++k) {
    V8f c = layout.flat ? _mm256_set1_ps(setup.color[k].a0) : _mm256_mul_ps(planeAt8(setup.color[k], fx, fy), w);
    if (layout.separate_specular) {
      const V8f sp = layout.flat ? _mm256_set1_ps(setup.color[k + 4].a0)
                                 : _mm256_mul_ps(planeAt8(setup.color[k + 4], fx, fy), w);
      c = _mm256_add_ps(c, sp);
    }
    rgba = _mm256_or_si256(rgba, _mm256_slli_epi32(toUnorm8(c, 255.0f), 8 * k));
  }
  return rgba;
}

__attribute__((target("avx2,fma"))) void rasterizeRect8(const TriangleSetup& setup,
                                                        const FragmentState& state, int x_begin,
                                                        int x_end, int y_begin, int y_end,
                                                        const std::int32_t start[3],
                                                        const RasterTarget& target) {
  const InterpolationLayout& layout = state.layout;
  const V8i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  V8i step8[3], lane_offset[3];
  std::int32_t row_step[3];
  for (int i = 0; i < 3; ++i) {
    const auto sx = std::int32_t(setup.edges[i].step_x);
    step8[i] = _mm256_set1_epi32(sx * 8);
    lane_offset[i] = _mm256_mullo_epi32(lane, _mm256_set1_epi32(sx));
    row_step[i] = std::int32_t(setup.edges[i].step_y);
  }
  std::int32_t row_e[3] = {start[0], start[1], start[2]};
  const V8i zero = _mm256_setzero_si256();
  for (int py = y_begin; py < y_end; ++py) {
    std::uint32_t* depth_row = target.depthRow(py);
    std::uint8_t* color_row = target.colorRow(py);
    const V8f fy = _mm256_set1_ps(float(py));
    V8i e[3];
    for (int i = 0; i < 3; ++i) e[i] = _mm256_add_epi32(_mm256_set1_epi32(row_e[i]), lane_offset[i]);
    for (int px = x_begin; px < x_end; px += 8) {
      const V8i xs = _mm256_add_epi32(_mm256_set1_epi32(px), lane);
      V8i covered = _mm256_cmpgt_epi32(_mm256_set1_epi32(x_end), xs);
      for (int i = 0; i < 3; ++i) {
        covered = _mm256_and_si256(covered, _mm256_cmpgt_epi32(e[i], zero));
        e[i] = _mm256_add_epi32(e[i], step8[i]);
      }
      if (_mm256_testz_si256(covered, covered)) continue;
      const V8f fx = _mm256_cvtepi32_ps(xs);
      const V8i depth = toUnorm8(planeAt8(setup.z, fx, fy), 16777215.0f);
      int* depth_ptr = reinterpret_cast<int*>(depth_row + px);
      V8i pass = covered;
      if (state.depth_test) {
        const V8i old = _mm256_maskload_epi32(depth_ptr, covered);
        pass = _mm256_and_si256(covered, _mm256_cmpgt_epi32(old, depth));  // depth < old (24-bit)
        if (_mm256_testz_si256(pass, pass)) continue;
        _mm256_maskstore_epi32(depth_ptr, pass, depth);
      }
      const V8i rgba = shade8(setup, layout, fx, fy);
      _mm256_maskstore_epi32(reinterpret_cast<int*>(color_row + std::size_t(px) * 4), pass, rgba);
    }
    // Unsigned: past the last row the value may leave int32, and is never used.
    for (int i = 0; i < 3; ++i) row_e[i] = std::int32_t(std::uint32_t(row_e[i]) + std::uint32_t(row_step[i]));
  }
}

// Rectangles at most four pixels wide (dense meshes' one-pixel triangles): a 4 x 2 block
// of two rows per vector, so a two-row triangle is shaded in one pass instead of two.
// Lane (i & 3, i >> 2) of the block at (x_begin, py); the same per-lane operations as
// rasterizeRect8. Edge values step in wrapping int32: a lane's value is exact whenever
// the pixel lies in the bounds the caller checked, and other lanes are masked out.
__attribute__((target("avx2,fma"))) void rasterizeRect4x2(const TriangleSetup& setup,
                                                          const FragmentState& state, int x_begin,
                                                          int x_end, int y_begin, int y_end,
                                                          const std::int32_t start[3],
                                                          const RasterTarget& target) {
  const V8i lane_x = _mm256_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3);
  const V8i lane_y = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
  const V8i zero = _mm256_setzero_si256();
  V8i e[3], step2[3];
  for (int i = 0; i < 3; ++i) {
    const auto sx = std::int32_t(setup.edges[i].step_x), sy = std::int32_t(setup.edges[i].step_y);
    e[i] = _mm256_add_epi32(_mm256_set1_epi32(start[i]),
                            _mm256_add_epi32(_mm256_mullo_epi32(lane_x, _mm256_set1_epi32(sx)),
                                             _mm256_mullo_epi32(lane_y, _mm256_set1_epi32(sy))));
    step2[i] = _mm256_set1_epi32(std::int32_t(std::uint32_t(sy) * 2u));
  }
  const V8i in_x = _mm256_cmpgt_epi32(_mm256_set1_epi32(x_end - x_begin), lane_x);
  const V8i first_row = _mm256_cmpeq_epi32(lane_y, zero);
  const V8f fx = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(x_begin), lane_x));
  for (int py = y_begin; py < y_end; py += 2) {
    const bool second = py + 1 < y_end;
    V8i covered = second ? in_x : _mm256_and_si256(in_x, first_row);
    for (int i = 0; i < 3; ++i) {
      covered = _mm256_and_si256(covered, _mm256_cmpgt_epi32(e[i], zero));
      e[i] = _mm256_add_epi32(e[i], step2[i]);
    }
    if (_mm256_testz_si256(covered, covered)) continue;
    const V8f fy = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(py), lane_y));
    const V8i depth = toUnorm8(planeAt8(setup.z, fx, fy), 16777215.0f);
    // Without a second row its lanes are masked out: address row py for them.
    int* depth0 = reinterpret_cast<int*>(target.depthRow(py) + x_begin);
    int* depth1 = second ? reinterpret_cast<int*>(target.depthRow(py + 1) + x_begin) : depth0;
    V8i pass = covered;
    if (state.depth_test) {
      const V8i old = _mm256_setr_m128i(_mm_maskload_epi32(depth0, _mm256_castsi256_si128(covered)),
                                        _mm_maskload_epi32(depth1, _mm256_extracti128_si256(covered, 1)));
      pass = _mm256_and_si256(covered, _mm256_cmpgt_epi32(old, depth));  // depth < old (24-bit)
      if (_mm256_testz_si256(pass, pass)) continue;
      _mm_maskstore_epi32(depth0, _mm256_castsi256_si128(pass), _mm256_castsi256_si128(depth));
      _mm_maskstore_epi32(depth1, _mm256_extracti128_si256(pass, 1), _mm256_extracti128_si256(depth, 1));
    }
    const V8i rgba = shade8(setup, state.layout, fx, fy);
    int* color0 = reinterpret_cast<int*>(target.colorRow(py) + std::size_t(x_begin) * 4);
    int* color1 = second ? reinterpret_cast<int*>(target.colorRow(py + 1) + std::size_t(x_begin) * 4) : color0;
    _mm_maskstore_epi32(color0, _mm256_castsi256_si128(pass), _mm256_castsi256_si128(rgba));
    _mm_maskstore_epi32(color1, _mm256_extracti128_si256(pass, 1), _mm256_extracti128_si256(rgba, 1));
  }
}


// Sixteen pixels at a time with AVX-512 (F, VL, DQ, BW): blocks of kWidth x (16 /
// kWidth) pixels, so the narrow triangles of dense meshes fill two or four rows per pass.
// The same IEEE operations per lane as rasterizeRect8 (and so as the scalar loop): fma,
// exact division, round to nearest even (vrndscale with no fraction bits = vround 8),
// clampUnit as an ordered compare and a min that maps NaN to 0; coverage lives in mask
// registers, and masked-out lanes neither read nor write memory.
FFRASTER_AVX512_WARNINGS_OFF
using V16f = __m512;
using V16i = __m512i;

FFRASTER_TARGET_AVX512 inline V16f planeAt16(const AttributePlane& p, V16f px, V16f py) {
  return _mm512_fmadd_ps(_mm512_set1_ps(p.dady), py,
                         _mm512_fmadd_ps(_mm512_set1_ps(p.dadx), px, _mm512_set1_ps(p.a0)));
}

FFRASTER_TARGET_AVX512 inline V16i toUnorm16(V16f c, float scale) {
  const __mmask16 positive = _mm512_cmp_ps_mask(c, _mm512_setzero_ps(), _CMP_GT_OQ);  // false for NaN
  const V16f clamped = _mm512_maskz_min_ps(positive, c, _mm512_set1_ps(1.0f));
  const V16f scaled = _mm512_mul_ps(clamped, _mm512_set1_ps(scale));
  return _mm512_cvttps_epi32(_mm512_roundscale_ps(scaled, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
}

// shade8's operations on sixteen lanes.
FFRASTER_TARGET_AVX512 inline V16i shade16(const TriangleSetup& setup, const InterpolationLayout& layout,
                                           V16f fx, V16f fy) {
  const V16f w = _mm512_div_ps(_mm512_set1_ps(1.0f), planeAt16(setup.one_over_w, fx, fy));
  V16i rgba = _mm512_setzero_si512();
  for (int k = 0; k < 4; ++k) {
    V16f c = layout.flat ? _mm512_set1_ps(setup.color[k].a0) : _mm512_mul_ps(planeAt16(setup.color[k], fx, fy), w);
    if (layout.separate_specular) {
      const V16f sp = layout.flat ? _mm512_set1_ps(setup.color[k + 4].a0)
                                  : _mm512_mul_ps(planeAt16(setup.color[k + 4], fx, fy), w);
      c = _mm512_add_ps(c, sp);
    }
    rgba = _mm512_or_si512(rgba, _mm512_slli_epi32(toUnorm16(c, 255.0f), 8 * k));
  }
  return rgba;
}

// The 32-bit values of a block's rows: row r holds lanes [r * kWidth, (r + 1) * kWidth).
template <int kWidth>
FFRASTER_TARGET_AVX512 inline V16i loadRows(std::uint32_t* const (&rows)[16 / kWidth], __mmask16 mask) {
  if constexpr (kWidth == 8) {
    const __m256i low = _mm256_maskz_loadu_epi32(__mmask8(mask), rows[0]);
    const __m256i high = _mm256_maskz_loadu_epi32(__mmask8(mask >> 8), rows[1]);
    return _mm512_inserti64x4(_mm512_castsi256_si512(low), high, 1);
  } else {
    V16i v = _mm512_castsi128_si512(_mm_maskz_loadu_epi32(__mmask8(mask & 15), rows[0]));
    v = _mm512_inserti32x4(v, _mm_maskz_loadu_epi32(__mmask8(mask >> 4 & 15), rows[1]), 1);
    v = _mm512_inserti32x4(v, _mm_maskz_loadu_epi32(__mmask8(mask >> 8 & 15), rows[2]), 2);
    return _mm512_inserti32x4(v, _mm_maskz_loadu_epi32(__mmask8(mask >> 12 & 15), rows[3]), 3);
  }
}

template <int kWidth>
FFRASTER_TARGET_AVX512 inline void storeRows(std::uint32_t* const (&rows)[16 / kWidth], __mmask16 mask, V16i v) {
  if constexpr (kWidth == 8) {
    _mm256_mask_storeu_epi32(rows[0], __mmask8(mask), _mm512_castsi512_si256(v));
    _mm256_mask_storeu_epi32(rows[1], __mmask8(mask >> 8), _mm512_extracti64x4_epi64(v, 1));
  } else {
    _mm_mask_storeu_epi32(rows[0], __mmask8(mask & 15), _mm512_castsi512_si128(v));
    _mm_mask_storeu_epi32(rows[1], __mmask8(mask >> 4 & 15), _mm512_extracti32x4_epi32(v, 1));
    _mm_mask_storeu_epi32(rows[2], __mmask8(mask >> 8 & 15), _mm512_extracti32x4_epi32(v, 2));
    _mm_mask_storeu_epi32(rows[3], __mmask8(mask >> 12 & 15), _mm512_extracti32x4_epi32(v, 3));
  }
}

// Lane (i % kWidth, i / kWidth) of the block at (px, py). Edge values step in wrapping
// int32: exact wherever a lane lies in the bounds the caller checked; others are masked.
template <int kWidth>
FFRASTER_TARGET_AVX512 void rasterizeRect16(const TriangleSetup& setup, const FragmentState& state,
                                            int x_begin, int x_end, int y_begin, int y_end,
                                            const std::int32_t start[3], const RasterTarget& target) {
  constexpr int kRows = 16 / kWidth;
  const V16i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const V16i lane_x = _mm512_and_si512(lane, _mm512_set1_epi32(kWidth - 1));
  const V16i lane_y = _mm512_srli_epi32(lane, kWidth == 8 ? 3 : 2);
  V16i row_e[3], step_x[3], step_rows[3];
  for (int i = 0; i < 3; ++i) {
    const auto sx = std::int32_t(setup.edges[i].step_x), sy = std::int32_t(setup.edges[i].step_y);
    row_e[i] = _mm512_add_epi32(_mm512_set1_epi32(start[i]),
                                _mm512_add_epi32(_mm512_mullo_epi32(lane_x, _mm512_set1_epi32(sx)),
                                                 _mm512_mullo_epi32(lane_y, _mm512_set1_epi32(sy))));
    step_x[i] = _mm512_set1_epi32(std::int32_t(std::uint32_t(sx) * std::uint32_t(kWidth)));
    step_rows[i] = _mm512_set1_epi32(std::int32_t(std::uint32_t(sy) * std::uint32_t(kRows)));
  }
  const V16i zero = _mm512_setzero_si512();
  for (int py = y_begin; py < y_end; py += kRows) {
    const V16i ys = _mm512_add_epi32(_mm512_set1_epi32(py), lane_y);
    const __mmask16 in_rows = _mm512_cmpgt_epi32_mask(_mm512_set1_epi32(y_end), ys);
    const V16f fy = _mm512_cvtepi32_ps(ys);
    // Rows past the last are masked out: address the last row for them.
    std::uint32_t* depth_rows[kRows];
    std::uint32_t* color_rows[kRows];
    for (int r = 0; r < kRows; ++r) {
      const int y = std::min(py + r, y_end - 1);
      depth_rows[r] = target.depthRow(y);
      color_rows[r] = reinterpret_cast<std::uint32_t*>(target.colorRow(y));
    }
    V16i e[3] = {row_e[0], row_e[1], row_e[2]};
    for (int px = x_begin; px < x_end; px += kWidth) {
      const V16i xs = _mm512_add_epi32(_mm512_set1_epi32(px), lane_x);
      __mmask16 covered = in_rows & _mm512_cmpgt_epi32_mask(_mm512_set1_epi32(x_end), xs);
      for (int i = 0; i < 3; ++i) {
        covered &= _mm512_cmpgt_epi32_mask(e[i], zero);
        e[i] = _mm512_add_epi32(e[i], step_x[i]);
      }
      if (!covered) continue;
      std::uint32_t* depth_at[kRows];
      std::uint32_t* color_at[kRows];
      for (int r = 0; r < kRows; ++r) {
        depth_at[r] = depth_rows[r] + px;
        color_at[r] = color_rows[r] + px;
      }
      const V16f fx = _mm512_cvtepi32_ps(xs);
      const V16i depth = toUnorm16(planeAt16(setup.z, fx, fy), 16777215.0f);
      __mmask16 pass = covered;
      if (state.depth_test) {
        const V16i old = loadRows<kWidth>(depth_at, covered);
        pass = _mm512_mask_cmpgt_epi32_mask(covered, old, depth);  // depth < old (24-bit)
        if (!pass) continue;
        storeRows<kWidth>(depth_at, pass, depth);
      }
      storeRows<kWidth>(color_at, pass, shade16(setup, state.layout, fx, fy));
    }
    for (int i = 0; i < 3; ++i) row_e[i] = _mm512_add_epi32(row_e[i], step_rows[i]);
  }
}
FFRASTER_AVX512_WARNINGS_ON
#endif

// The portable loop: one pixel at a time, 64-bit edge values. The plane evaluations are
// std::fma calls; the "fma" clone inlines them as FMA instructions, the default clone
// calls libm's correctly rounded fmaf: same bits, and the dispatch is by CPU at load time.
FFRASTER_FMA_CLONES
void rasterizeRectScalar(const TriangleSetup& setup, const FragmentState& state, int x_begin,
                         int x_end, int y_begin, int y_end, const RasterTarget& target) {
  for (int py = y_begin; py < y_end; ++py) {
    std::int64_t e[3];
    for (int i = 0; i < 3; ++i) {
      e[i] = setup.edges[i].c + setup.edges[i].step_x * x_begin + setup.edges[i].step_y * py;
    }
    std::uint32_t* depth_row = target.depthRow(py);
    std::uint8_t* color_row = target.colorRow(py);
    for (int px = x_begin; px < x_end; ++px) {
      const bool covered = e[0] > 0 && e[1] > 0 && e[2] > 0;
      for (int i = 0; i < 3; ++i) e[i] += setup.edges[i].step_x;
      if (!covered) continue;
      const float fx = float(px), fy = float(py);
      const std::uint32_t depth = depthToUnorm24(setup.z.at(fx, fy));
      if (state.depth_test) {
        if (!(depth < depth_row[px])) continue;
        depth_row[px] = depth;
      }
      const float w = 1.0f / setup.one_over_w.at(fx, fy);
      shadeColor(setup, state.layout, fx, fy, w, color_row + std::size_t(px) * 4);
      if (state.layout.aovs) {
        writeAovs(setup, fx, fy, w, std::size_t(py) * target.width + px, state.object_id, *target.aovs);
      }
    }
  }
}

// The triangle's bounds within the tile, as a rectangle of pixels; false if empty.
bool boundsInTile(const TriangleSetup& setup, const PixelRect& tile, PixelRect& rect) {
  rect = {std::max(setup.x_min, tile.x0), std::max(setup.y_min, tile.y0),
          std::min(setup.x_max + 1, tile.x1), std::min(setup.y_max + 1, tile.y1)};
  return rect.x0 < rect.x1 && rect.y0 < rect.y1;
}

}  // namespace

namespace raster_detail {

RasterPath fastestRasterPath() {
#if FFRASTER_HAVE_AVX2_RASTER
  if (cpuHasAvx512()) return RasterPath::kAvx512;
  if (cpuHasAvx2Fma()) return RasterPath::kAvx2;
#endif
  return RasterPath::kPortable;
}

namespace {

RasterPath fastestPath() {
  static const RasterPath path = fastestRasterPath();  // asked once
  return path;
}

// The triangle's samples in the non-empty rectangle r, whose pending clears are done, on
// `path` (one this CPU runs).
void rasterizeRect(RasterPath path, const TriangleSetup& setup, const FragmentState& state,
                   const PixelRect& r, const RasterTarget& target) {
#if FFRASTER_HAVE_AVX2_RASTER
  if (path != RasterPath::kPortable && !state.layout.aovs) {
    // Setup checked the whole bounds; otherwise this rectangle (x up to its last group of
    // eight) is checked here. No SIMD loop reaches further in x; the block loops step whole
    // blocks of rows, and a lane past the last row may wrap in int32, but it is masked out.
    const int x_last = r.x0 + (r.x1 - r.x0 + 7) / 8 * 8 - 1;
    if (setup.edges_fit_int32 || edgesFitInt32(setup.edges, r.x0, x_last, r.y0, r.y1 - 1)) {
      std::int32_t start[3];
      for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = setup.edges[i];
        start[i] = std::int32_t(e.c + e.step_x * r.x0 + e.step_y * r.y0);
      }
      const bool narrow = r.x1 - r.x0 <= 4;
      const int rows = r.y1 - r.y0;
      // Sixteen lanes where the rectangle fills them; a one- or two-row one (dense meshes'
      // pixel-sized triangles) costs less in eight.
      if (path == RasterPath::kAvx512 && rows > (narrow ? 2 : 1)) {
        if (narrow) {
          rasterizeRect16<4>(setup, state, r.x0, r.x1, r.y0, r.y1, start, target);
        } else {
          rasterizeRect16<8>(setup, state, r.x0, r.x1, r.y0, r.y1, start, target);
        }
      } else if (setup.edges_fit_int32 && narrow && rows >= 2) {
        rasterizeRect4x2(setup, state, r.x0, r.x1, r.y0, r.y1, start, target);
      } else {
        rasterizeRect8(setup, state, r.x0, r.x1, r.y0, r.y1, start, target);
      }
      return;
    }
  }
#else
  (void)path;
#endif
  rasterizeRectScalar(setup, state, r.x0, r.x1, r.y0, r.y1, target);
}

}  // namespace

void rasterizeTriangleOn(RasterPath path, const TriangleSetup& setup, const FragmentState& state,
                         const PixelRect& tile, Framebuffer& framebuffer) {
  PixelRect r;
  if (boundsInTile(setup, tile, r)) {
    rasterizeRect(std::min(path, fastestPath()), setup, state, r, framebuffer.prepareRect(r));
  }
}

void rasterizeTriangleOn(RasterPath path, const TriangleSetup& setup, const FragmentState& state,
                         const PreparedTile& tile) {
  PixelRect r;
  if (boundsInTile(setup, tile.rect, r)) rasterizeRect(std::min(path, fastestPath()), setup, state, r, tile.target);
}

}  // namespace raster_detail


void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state,
                       const PixelRect& tile, Framebuffer& framebuffer) {
  raster_detail::rasterizeTriangleOn(raster_detail::fastestPath(), setup, state, tile, framebuffer);
}

PreparedTile prepareTile(const PixelRect& tile, Framebuffer& framebuffer) {
  return {tile, framebuffer.prepareRect(tile)};
}

void rasterizeTriangle(const TriangleSetup& setup, const FragmentState& state, const PreparedTile& tile) {
  raster_detail::rasterizeTriangleOn(raster_detail::fastestPath(), setup, state, tile);
}

}  // namespace ffraster
