// Face culling before lighting (GL 2.1 section 3.5.1): see face_culling.h for the contract.
#include <raster/face_culling.h>

#include <raster/cpu_dispatch.h>

#include <algorithm>

#include <raster/simd_avx2.h>

namespace ffraster {

bool triangleMayProduceFragments(const SetupContext& context, const CullVertex& a,
                                 const CullVertex& b, const CullVertex& c) {
  const std::uint32_t any = a.flags() | b.flags() | c.flags();
  if ((any & kClipMaskBits) != 0) return (a.flags() & b.flags() & c.flags() & kClipMaskBits) == 0;
  if (any & kSnapInvalid) return false;  // setup rejects a position that is not a number
  return triangleSurvives(context, snappedPosition(a), snappedPosition(b), snappedPosition(c));
}

namespace {

// Inlined std::fma calls of toWindow: FMA instructions in the "fma" clone, libm's fmaf in
// the default one (same bits).
FFRASTER_FMA_CLONES
void cullVerticesScalar(const glm::vec4* clip, std::size_t count, const Viewport& viewport,
                        CullVertex* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t mask = computeClipMask(clip[k]);
    out[k] = makeCullVertex(mask, mask == 0 ? viewport.toWindow(clip[k]) : glm::vec4(0.0f));
  }
}

const CullVertex& lookUp(const CullInput& input, std::uint32_t index) {
  return input.vertices[vertexSlot(input.block_slot, input.block_bits, input.contiguous_base, index)];
}

bool survivesAt(const SetupContext& context, const CullInput& input, std::size_t t) {
  const std::uint32_t* tri = input.indices + 3 * t;
  return triangleMayProduceFragments(context, lookUp(input, tri[0]), lookUp(input, tri[1]),
                                     lookUp(input, tri[2]));
}

#if FFRASTER_HAVE_AVX2_RASTER
using V8i = __m256i;
using V8f = __m256;

// The clip-mask bit where an inside test failed.
__attribute__((target("avx2"))) inline V8i outsideBit(V8f inside, int bit) {
  return _mm256_andnot_si256(_mm256_castps_si256(inside), _mm256_set1_epi32(bit));
}

// snapWindow of one coordinate, and whether it is accepted (not NaN, at most 2^29).
__attribute__((target("avx2"))) inline V8i snap8(V8f c, V8i& valid) {
  const V8f v = _mm256_mul_ps(_mm256_sub_ps(c, _mm256_set1_ps(0.5f)), _mm256_set1_ps(float(kSubpixelOne)));
  const V8f magnitude = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
  valid = _mm256_castps_si256(_mm256_cmp_ps(magnitude, _mm256_set1_ps(triangle_detail::kMaxSnapped), _CMP_LE_OQ));
  return _mm256_cvtps_epi32(_mm256_round_ps(v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
}

// Eight vertices: the clip tests of computeClipMask (ordered compares, so NaN is outside),
// Viewport::toWindow's x and y (1 / w, a product and one FMA each), and snapWindow's
// (c - 0.5) * 256 rounded to nearest even (vroundps; what roundHalfEven computes for every
// value it accepts), refused beyond 2^29 or NaN as snapWindow refuses it.
__attribute__((target("avx2,fma"))) void cullVertices8(const glm::vec4* clip, const Viewport& viewport,
                                                       CullVertex* out) {
  const float* records[8];
  for (int k = 0; k < 8; ++k) records[k] = &clip[k].x;
  const Lanes4 c = transpose8x4(records);
  const V8f x = c.v[0], y = c.v[1], z = c.v[2], w = c.v[3];
  const V8f zero = _mm256_setzero_ps();
  // Ordered compares are false for NaN, so NaN is outside, as in computeClipMask.
  V8i mask = outsideBit(_mm256_cmp_ps(x, w, _CMP_LE_OQ), clip_plane::kRight);
  mask = _mm256_or_si256(mask, outsideBit(_mm256_cmp_ps(_mm256_add_ps(x, w), zero, _CMP_GE_OQ), clip_plane::kLeft));
  mask = _mm256_or_si256(mask, outsideBit(_mm256_cmp_ps(y, w, _CMP_LE_OQ), clip_plane::kTop));
  mask = _mm256_or_si256(mask, outsideBit(_mm256_cmp_ps(_mm256_add_ps(y, w), zero, _CMP_GE_OQ), clip_plane::kBottom));
  mask = _mm256_or_si256(mask, outsideBit(_mm256_cmp_ps(_mm256_add_ps(z, w), zero, _CMP_GE_OQ), clip_plane::kNear));
  mask = _mm256_or_si256(mask, outsideBit(_mm256_cmp_ps(z, w, _CMP_LE_OQ), clip_plane::kFar));
  const Viewport::Transform t = viewport.transform();
  const V8f one_over_w = _mm256_div_ps(_mm256_set1_ps(1.0f), w);
  const V8f wx = _mm256_fmadd_ps(_mm256_mul_ps(x, one_over_w), _mm256_set1_ps(t.scale_x), _mm256_set1_ps(t.translate_x));
  const V8f wy = _mm256_fmadd_ps(_mm256_mul_ps(y, one_over_w), _mm256_set1_ps(t.scale_y), _mm256_set1_ps(t.translate_y));
  V8i valid_x, valid_y;
  const V8i sx = snap8(wx, valid_x), sy = snap8(wy, valid_y);
  const V8i inside = _mm256_cmpeq_epi32(mask, _mm256_setzero_si256());
  const V8i valid = _mm256_and_si256(valid_x, valid_y);
  // Flagged: kFlagged + clip mask outside; kFlagged + kSnapInvalid inside but not snappable.
  const V8i flags = _mm256_blendv_epi8(mask, _mm256_set1_epi32(int(kSnapInvalid)), inside);
  const V8i flagged = _mm256_add_epi32(_mm256_set1_epi32(kFlagged), flags);
  const V8i good = _mm256_and_si256(inside, valid);
  const V8i out_x = _mm256_blendv_epi8(flagged, sx, good);
  const V8i out_y = _mm256_and_si256(sy, good);
  // Interleave into (x, y) pairs.
  const V8i lo = _mm256_unpacklo_epi32(out_x, out_y), hi = _mm256_unpackhi_epi32(out_x, out_y);
  auto* dst = reinterpret_cast<__m256i*>(out);
  _mm256_storeu_si256(dst, _mm256_permute2x128_si256(lo, hi, 0x20));
  _mm256_storeu_si256(dst + 1, _mm256_permute2x128_si256(lo, hi, 0x31));
}

struct Positions8 {
  V8i x[3], y[3];
};

// x and y of eight CullVertex records: two 64-bit gathers (a gather costs per element),
// then x and y apart.
__attribute__((target("avx2"))) void gatherVertices8(const CullVertex* vertices, V8i slot, V8i& x, V8i& y) {
  const auto* base = reinterpret_cast<const long long*>(vertices);
  const V8i low = _mm256_i64gather_epi64(base, _mm256_cvtepi32_epi64(_mm256_castsi256_si128(slot)), 8);
  const V8i high = _mm256_i64gather_epi64(base, _mm256_cvtepi32_epi64(_mm256_extracti128_si256(slot, 1)), 8);
  const V8i even_odd = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const V8i a = _mm256_permutevar8x32_epi32(low, even_odd);   // x0..x3 y0..y3
  const V8i b = _mm256_permutevar8x32_epi32(high, even_odd);  // x4..x7 y4..y7
  x = _mm256_permute2x128_si256(a, b, 0x20);
  y = _mm256_permute2x128_si256(a, b, 0x31);
}

// The three vertices of triangles t .. t + 7, looked up through the slot table.
__attribute__((target("avx2"))) Positions8 gatherTriangles8(const CullInput& input, std::size_t t) {
  const int* indices = reinterpret_cast<const int*>(input.indices + 3 * t);
  const int* block_slot = reinterpret_cast<const int*>(input.block_slot);
  const V8i low_mask = _mm256_set1_epi32((1 << input.block_bits) - 1);
  const __m128i bits = _mm_cvtsi32_si128(input.block_bits);
  // Deinterleave the 24 indices with blends and permutes (cheaper than gathers).
  const V8i a = _mm256_loadu_si256(reinterpret_cast<const V8i*>(indices));
  const V8i b = _mm256_loadu_si256(reinterpret_cast<const V8i*>(indices + 8));
  const V8i c = _mm256_loadu_si256(reinterpret_cast<const V8i*>(indices + 16));
  const V8i corner[3] = {
      _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x92), c, 0x24),
                                  _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5)),
      _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x24), c, 0x49),
                                  _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6)),
      _mm256_permutevar8x32_epi32(_mm256_blend_epi32(_mm256_blend_epi32(a, b, 0x49), c, 0x92),
                                  _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7))};
  Positions8 p;
  if (input.contiguous_base >= 0) {  // slots below 2^31 (the gathers' signed indices): a batch's arrays are far smaller
    const V8i base = _mm256_set1_epi32(std::int32_t(std::uint32_t(input.contiguous_base)));
    for (int k = 0; k < 3; ++k) gatherVertices8(input.vertices, _mm256_sub_epi32(corner[k], base), p.x[k], p.y[k]);
    return p;
  }
  for (int k = 0; k < 3; ++k) {
    const V8i block = _mm256_srl_epi32(corner[k], bits);
    const V8i slot = _mm256_add_epi32(_mm256_sll_epi32(_mm256_i32gather_epi32(block_slot, block, 4), bits),
                                      _mm256_and_si256(corner[k], low_mask));
    gatherVertices8(input.vertices, slot, p.x[k], p.y[k]);
  }
  return p;
}

__attribute__((target("avx2"))) inline V8i min3(V8i a, V8i b, V8i c) {
  return _mm256_min_epi32(a, _mm256_min_epi32(b, c));
}
__attribute__((target("avx2"))) inline V8i max3(V8i a, V8i b, V8i c) {
  return _mm256_max_epi32(a, _mm256_max_epi32(b, c));
}

// One edge of the sample test, as makeEdge builds it from a to b (triangle_setup.cpp),
// evaluated at the bounds' first sample: dcdx (a.x - 256 x) - dcdy (a.y - 256 y) + bias,
// which is makeEdge's c + step_x x + step_y y rearranged (exact integers). Every value
// fits 32 bits because both extents are below 2^14.
struct Edge8 {
  V8i value, step_x, step_y;
};

__attribute__((target("avx2"))) Edge8 edge8(V8i ax, V8i ay, V8i bx, V8i by, V8i x0, V8i y0) {
  const V8i zero = _mm256_setzero_si256();
  const V8i dcdx = _mm256_sub_epi32(ay, by);
  const V8i dcdy = _mm256_sub_epi32(ax, bx);
  const V8i left = _mm256_cmpgt_epi32(zero, dcdx);
  const V8i bottom = _mm256_and_si256(_mm256_cmpeq_epi32(dcdx, zero), _mm256_cmpgt_epi32(zero, dcdy));
  const V8i bias = _mm256_srli_epi32(_mm256_or_si256(left, bottom), 31);  // 1 where owned
  const V8i rx = _mm256_sub_epi32(ax, _mm256_slli_epi32(x0, kSubpixelBits));
  const V8i ry = _mm256_sub_epi32(ay, _mm256_slli_epi32(y0, kSubpixelBits));
  Edge8 e;
  e.value = _mm256_add_epi32(_mm256_sub_epi32(_mm256_mullo_epi32(dcdx, rx), _mm256_mullo_epi32(dcdy, ry)), bias);
  e.step_x = _mm256_sub_epi32(zero, _mm256_slli_epi32(dcdx, kSubpixelBits));
  e.step_y = _mm256_slli_epi32(dcdy, kSubpixelBits);
  return e;
}

// Lanes (in `candidates`) with a sample inside, over bounds of at most 4 x 4 samples.
__attribute__((target("avx2"))) V8i coversSample8(const Positions8& p, V8i swap, V8i x0, V8i y0,
                                                 V8i columns, V8i rows, V8i candidates) {
  // Positive area: swap vertices 0 and 1 where the snapped area is negative, as setup does.
  const V8i qx0 = _mm256_blendv_epi8(p.x[0], p.x[1], swap), qx1 = _mm256_blendv_epi8(p.x[1], p.x[0], swap);
  const V8i qy0 = _mm256_blendv_epi8(p.y[0], p.y[1], swap), qy1 = _mm256_blendv_epi8(p.y[1], p.y[0], swap);
  const Edge8 edges[3] = {edge8(qx0, qy0, qx1, qy1, x0, y0), edge8(qx1, qy1, p.x[2], p.y[2], x0, y0),
                          edge8(p.x[2], p.y[2], qx0, qy0, x0, y0)};
  const V8i zero = _mm256_setzero_si256();
  V8i covered = zero;
  V8i row_value[3] = {edges[0].value, edges[1].value, edges[2].value};
  for (int dy = 0; dy < 4; ++dy) {
    const V8i row_ok = _mm256_and_si256(candidates, _mm256_cmpgt_epi32(rows, _mm256_set1_epi32(dy)));
    if (_mm256_testz_si256(row_ok, row_ok)) break;
    V8i value[3] = {row_value[0], row_value[1], row_value[2]};
    for (int dx = 0; dx < 4; ++dx) {
      V8i inside = _mm256_and_si256(row_ok, _mm256_cmpgt_epi32(columns, _mm256_set1_epi32(dx)));
      for (int i = 0; i < 3; ++i) {
        inside = _mm256_and_si256(inside, _mm256_cmpgt_epi32(value[i], zero));
        value[i] = _mm256_add_epi32(value[i], edges[i].step_x);
      }
      covered = _mm256_or_si256(covered, inside);
    }
    for (int i = 0; i < 3; ++i) row_value[i] = _mm256_add_epi32(row_value[i], edges[i].step_y);
  }
  return covered;
}

// Eight triangles: a bit per lane that may produce fragments. Lanes the integer path
// cannot decide exactly (clip flags, large extents, sample bounds beyond 4 x 4 with at
// most 16 samples) take the scalar test.
__attribute__((target("avx2"))) unsigned survivors8(const SetupContext& context, const CullInput& input,
                                                   std::size_t t, const Positions8& p) {
  const V8i zero = _mm256_setzero_si256();
  const V8i min_x = min3(p.x[0], p.x[1], p.x[2]), max_x = max3(p.x[0], p.x[1], p.x[2]);
  const V8i min_y = min3(p.y[0], p.y[1], p.y[2]), max_y = max3(p.y[0], p.y[1], p.y[2]);
  const V8i extent_limit = _mm256_set1_epi32((1 << 14) - 1);
  const V8i unflagged = _mm256_cmpgt_epi32(min_x, _mm256_set1_epi32(kFlagged + 255));
  const V8i small = _mm256_andnot_si256(
      _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_sub_epi32(max_x, min_x), extent_limit),
                      _mm256_cmpgt_epi32(_mm256_sub_epi32(max_y, min_y), extent_limit)),
      unflagged);
  // Snapped area in 32 bits (|factors| < 2^14), its sign and facing.
  const V8i area = _mm256_sub_epi32(
      _mm256_mullo_epi32(_mm256_sub_epi32(p.x[0], p.x[1]), _mm256_sub_epi32(p.y[2], p.y[0])),
      _mm256_mullo_epi32(_mm256_sub_epi32(p.x[2], p.x[0]), _mm256_sub_epi32(p.y[0], p.y[1])));
  const V8i counter_clockwise = _mm256_cmpgt_epi32(area, zero);
  const V8i front = context.raster.front_face == FrontFace::kCcw
                        ? counter_clockwise
                        : _mm256_xor_si256(counter_clockwise, _mm256_set1_epi32(-1));
  V8i kept = _mm256_xor_si256(_mm256_cmpeq_epi32(area, zero), _mm256_set1_epi32(-1));
  switch (context.raster.cull_mode) {
    case CullMode::kNone: break;
    case CullMode::kBack: kept = _mm256_and_si256(kept, front); break;
    case CullMode::kFront: kept = _mm256_andnot_si256(front, kept); break;
    case CullMode::kFrontAndBack: kept = zero; break;
  }
  // Sample bounds: ceil of the minimum, floor of the maximum, clipped to the viewport.
  const V8i x0 = _mm256_max_epi32(_mm256_srai_epi32(_mm256_add_epi32(min_x, _mm256_set1_epi32(kSubpixelOne - 1)), kSubpixelBits), zero);
  const V8i y0 = _mm256_max_epi32(_mm256_srai_epi32(_mm256_add_epi32(min_y, _mm256_set1_epi32(kSubpixelOne - 1)), kSubpixelBits), zero);
  const V8i x1 = _mm256_min_epi32(_mm256_srai_epi32(max_x, kSubpixelBits), _mm256_set1_epi32(context.width - 1));
  const V8i y1 = _mm256_min_epi32(_mm256_srai_epi32(max_y, kSubpixelBits), _mm256_set1_epi32(context.height - 1));
  const V8i one = _mm256_set1_epi32(1);
  const V8i columns = _mm256_add_epi32(_mm256_sub_epi32(x1, x0), one);
  const V8i rows = _mm256_add_epi32(_mm256_sub_epi32(y1, y0), one);
  kept = _mm256_and_si256(kept, _mm256_and_si256(_mm256_cmpgt_epi32(columns, zero), _mm256_cmpgt_epi32(rows, zero)));
  const V8i many_samples = _mm256_cmpgt_epi32(_mm256_mullo_epi32(columns, rows), _mm256_set1_epi32(16));
  const V8i four = _mm256_set1_epi32(4);
  const V8i within_4x4 = _mm256_andnot_si256(
      _mm256_or_si256(_mm256_cmpgt_epi32(columns, four), _mm256_cmpgt_epi32(rows, four)), kept);
  const V8i test_samples = _mm256_andnot_si256(many_samples, within_4x4);
  V8i result = _mm256_and_si256(kept, many_samples);
  if (!_mm256_testz_si256(test_samples, test_samples)) {
    const V8i swap = _mm256_cmpgt_epi32(zero, area);
    result = _mm256_or_si256(result, coversSample8(p, swap, x0, y0, columns, rows, test_samples));
  }
  // Undecided: not small, or kept with at most 16 samples in bounds wider than 4 x 4.
  const V8i undecided = _mm256_or_si256(
      _mm256_andnot_si256(small, _mm256_set1_epi32(-1)),
      _mm256_andnot_si256(_mm256_or_si256(many_samples, within_4x4), kept));
  unsigned bits = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_and_si256(result, small))));
  unsigned scalar = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(undecided)));
  while (scalar) {
    const int lane = __builtin_ctz(scalar);
    scalar &= scalar - 1;
    bits &= ~(1u << lane);
    if (survivesAt(context, input, t + lane)) bits |= 1u << lane;
  }
  return bits;
}

// Gathers first, for a run of groups, into a small SoA buffer, then tests: the lookups
// of a group depend on one another (index, slot, position), and with the tests in the
// same loop the CPU could not overlap one group's lookups with the next group's.
constexpr std::size_t kRunGroups = 32;

struct PositionRun {
  Positions8 groups[kRunGroups];
};

__attribute__((target("avx2"))) void cullTriangles8(const SetupContext& context, const CullInput& input,
                                                    std::size_t first, std::size_t end,
                                                    std::vector<std::uint32_t>& survivors) {
  PositionRun run;
  std::size_t t = first;
  while (t + 8 <= end) {
    const std::size_t groups = std::min(kRunGroups, (end - t) / 8);
    for (std::size_t g = 0; g < groups; ++g) run.groups[g] = gatherTriangles8(input, t + 8 * g);
    for (std::size_t g = 0; g < groups; ++g, t += 8) {
      unsigned bits = survivors8(context, input, t, run.groups[g]);
      while (bits) {
        survivors.push_back(std::uint32_t(t + __builtin_ctz(bits)));
        bits &= bits - 1;
      }
    }
  }
  for (; t < end; ++t) {
    if (survivesAt(context, input, t)) survivors.push_back(std::uint32_t(t));
  }
}

// Sixteen triangles at a time with AVX-512 (F, VL, DQ, BW): survivors8's exact int32
// tests, lane for lane, with the lane masks in mask registers, and 8-qword gathers.
FFRASTER_AVX512_WARNINGS_OFF
using V16i = __m512i;

struct Positions16 {
  V16i x[3], y[3];
};

// x and y of sixteen CullVertex records (slots in 32 bits).
FFRASTER_TARGET_AVX512 inline void gatherVertices16(const CullVertex* vertices, V16i slot, V16i& x, V16i& y) {
  const auto* base = reinterpret_cast<const long long*>(vertices);
  const V16i low = _mm512_i32gather_epi64(_mm512_castsi512_si256(slot), base, 8);
  const V16i high = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(slot, 1), base, 8);
  const V16i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  x = _mm512_permutex2var_epi32(low, even, high);
  y = _mm512_permutex2var_epi32(low, _mm512_add_epi32(even, _mm512_set1_epi32(1)), high);
}

// Corner k (0, 1, 2) of sixteen triangles from their 48 indices in a, b, c.
FFRASTER_TARGET_AVX512 inline V16i corner16(V16i a, V16i b, V16i c, int k) {
  const V16i source = _mm512_add_epi32(_mm512_mullo_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                                                          _mm512_set1_epi32(3)),
                                       _mm512_set1_epi32(k));  // 3 j + k, in [0, 48)
  const V16i from_ab = _mm512_permutex2var_epi32(a, source, b);  // sources below 32
  const __mmask16 in_c = _mm512_cmpge_epi32_mask(source, _mm512_set1_epi32(32));
  return _mm512_mask_permutexvar_epi32(from_ab, in_c, _mm512_sub_epi32(source, _mm512_set1_epi32(32)), c);
}

FFRASTER_TARGET_AVX512 Positions16 gatherTriangles16(const CullInput& input, std::size_t t) {
  const std::uint32_t* indices = input.indices + 3 * t;
  const V16i a = _mm512_loadu_si512(indices), b = _mm512_loadu_si512(indices + 16), c = _mm512_loadu_si512(indices + 32);
  Positions16 p;
  for (int k = 0; k < 3; ++k) {
    const V16i corner = corner16(a, b, c, k);
    V16i slot;
    if (input.contiguous_base >= 0) {
      slot = _mm512_sub_epi32(corner, _mm512_set1_epi32(std::int32_t(std::uint32_t(input.contiguous_base))));
    } else {
      const V16i block = _mm512_srli_epi32(corner, unsigned(input.block_bits));
      const V16i table = _mm512_i32gather_epi32(block, reinterpret_cast<const int*>(input.block_slot), 4);
      slot = _mm512_add_epi32(_mm512_slli_epi32(table, unsigned(input.block_bits)),
                              _mm512_and_si512(corner, _mm512_set1_epi32((1 << input.block_bits) - 1)));
    }
    gatherVertices16(input.vertices, slot, p.x[k], p.y[k]);
  }
  return p;
}

struct Edge16 {
  V16i value, step_x, step_y;
};

// edge8 on sixteen lanes.
FFRASTER_TARGET_AVX512 inline Edge16 edge16(V16i ax, V16i ay, V16i bx, V16i by, V16i x0, V16i y0) {
  const V16i zero = _mm512_setzero_si512();
  const V16i dcdx = _mm512_sub_epi32(ay, by);
  const V16i dcdy = _mm512_sub_epi32(ax, bx);
  const __mmask16 owned = _mm512_cmplt_epi32_mask(dcdx, zero) |
                          (_mm512_cmpeq_epi32_mask(dcdx, zero) & _mm512_cmplt_epi32_mask(dcdy, zero));
  const V16i rx = _mm512_sub_epi32(ax, _mm512_slli_epi32(x0, kSubpixelBits));
  const V16i ry = _mm512_sub_epi32(ay, _mm512_slli_epi32(y0, kSubpixelBits));
  const V16i value = _mm512_sub_epi32(_mm512_mullo_epi32(dcdx, rx), _mm512_mullo_epi32(dcdy, ry));
  Edge16 e;
  e.value = _mm512_mask_add_epi32(value, owned, value, _mm512_set1_epi32(1));
  e.step_x = _mm512_sub_epi32(zero, _mm512_slli_epi32(dcdx, kSubpixelBits));
  e.step_y = _mm512_slli_epi32(dcdy, kSubpixelBits);
  return e;
}

// coversSample8 on sixteen lanes: lanes of `candidates` with a sample inside bounds of
// at most 4 x 4 samples.
FFRASTER_TARGET_AVX512 __mmask16 coversSample16(const Positions16& p, __mmask16 swap, V16i x0, V16i y0,
                                                 V16i columns, V16i rows, __mmask16 candidates) {
  const V16i qx0 = _mm512_mask_blend_epi32(swap, p.x[0], p.x[1]), qx1 = _mm512_mask_blend_epi32(swap, p.x[1], p.x[0]);
  const V16i qy0 = _mm512_mask_blend_epi32(swap, p.y[0], p.y[1]), qy1 = _mm512_mask_blend_epi32(swap, p.y[1], p.y[0]);
  const Edge16 edges[3] = {edge16(qx0, qy0, qx1, qy1, x0, y0), edge16(qx1, qy1, p.x[2], p.y[2], x0, y0),
                           edge16(p.x[2], p.y[2], qx0, qy0, x0, y0)};
  const V16i zero = _mm512_setzero_si512();
  __mmask16 covered = 0;
  V16i row_value[3] = {edges[0].value, edges[1].value, edges[2].value};
  for (int dy = 0; dy < 4; ++dy) {
    const __mmask16 row_ok = candidates & _mm512_cmpgt_epi32_mask(rows, _mm512_set1_epi32(dy));
    if (!row_ok) break;
    V16i value[3] = {row_value[0], row_value[1], row_value[2]};
    for (int dx = 0; dx < 4; ++dx) {
      __mmask16 inside = row_ok & _mm512_cmpgt_epi32_mask(columns, _mm512_set1_epi32(dx));
      for (int i = 0; i < 3; ++i) {
        inside &= _mm512_cmpgt_epi32_mask(value[i], zero);
        value[i] = _mm512_add_epi32(value[i], edges[i].step_x);
      }
      covered |= inside;
    }
    for (int i = 0; i < 3; ++i) row_value[i] = _mm512_add_epi32(row_value[i], edges[i].step_y);
  }
  return covered;
}

// survivors8 on sixteen lanes: a bit per lane that may produce fragments.
FFRASTER_TARGET_AVX512 unsigned survivors16(const SetupContext& context, const CullInput& input,
                                            std::size_t t, const Positions16& p) {
  const V16i zero = _mm512_setzero_si512();
  const V16i min_x = _mm512_min_epi32(p.x[0], _mm512_min_epi32(p.x[1], p.x[2]));
  const V16i max_x = _mm512_max_epi32(p.x[0], _mm512_max_epi32(p.x[1], p.x[2]));
  const V16i min_y = _mm512_min_epi32(p.y[0], _mm512_min_epi32(p.y[1], p.y[2]));
  const V16i max_y = _mm512_max_epi32(p.y[0], _mm512_max_epi32(p.y[1], p.y[2]));
  const V16i extent_limit = _mm512_set1_epi32((1 << 14) - 1);
  const __mmask16 unflagged = _mm512_cmpgt_epi32_mask(min_x, _mm512_set1_epi32(kFlagged + 255));
  const __mmask16 small = unflagged & _mm512_cmple_epi32_mask(_mm512_sub_epi32(max_x, min_x), extent_limit) &
                          _mm512_cmple_epi32_mask(_mm512_sub_epi32(max_y, min_y), extent_limit);
  const V16i area = _mm512_sub_epi32(
      _mm512_mullo_epi32(_mm512_sub_epi32(p.x[0], p.x[1]), _mm512_sub_epi32(p.y[2], p.y[0])),
      _mm512_mullo_epi32(_mm512_sub_epi32(p.x[2], p.x[0]), _mm512_sub_epi32(p.y[0], p.y[1])));
  const __mmask16 counter_clockwise = _mm512_cmpgt_epi32_mask(area, zero);
  const __mmask16 front = context.raster.front_face == FrontFace::kCcw ? counter_clockwise : __mmask16(~counter_clockwise);
  __mmask16 kept = _mm512_cmpneq_epi32_mask(area, zero);
  switch (context.raster.cull_mode) {
    case CullMode::kNone: break;
    case CullMode::kBack: kept &= front; break;
    case CullMode::kFront: kept &= __mmask16(~front); break;
    case CullMode::kFrontAndBack: kept = 0; break;
  }
  const V16i round_up = _mm512_set1_epi32(kSubpixelOne - 1);
  const V16i x0 = _mm512_max_epi32(_mm512_srai_epi32(_mm512_add_epi32(min_x, round_up), kSubpixelBits), zero);
  const V16i y0 = _mm512_max_epi32(_mm512_srai_epi32(_mm512_add_epi32(min_y, round_up), kSubpixelBits), zero);
  const V16i x1 = _mm512_min_epi32(_mm512_srai_epi32(max_x, kSubpixelBits), _mm512_set1_epi32(context.width - 1));
  const V16i y1 = _mm512_min_epi32(_mm512_srai_epi32(max_y, kSubpixelBits), _mm512_set1_epi32(context.height - 1));
  const V16i one = _mm512_set1_epi32(1);
  const V16i columns = _mm512_add_epi32(_mm512_sub_epi32(x1, x0), one);
  const V16i rows = _mm512_add_epi32(_mm512_sub_epi32(y1, y0), one);
  kept &= _mm512_cmpgt_epi32_mask(columns, zero) & _mm512_cmpgt_epi32_mask(rows, zero);
  const __mmask16 many_samples = _mm512_cmpgt_epi32_mask(_mm512_mullo_epi32(columns, rows), _mm512_set1_epi32(16));
  const V16i four = _mm512_set1_epi32(4);
  const __mmask16 within_4x4 = kept & _mm512_cmple_epi32_mask(columns, four) & _mm512_cmple_epi32_mask(rows, four);
  const __mmask16 test_samples = within_4x4 & __mmask16(~many_samples);
  __mmask16 result = kept & many_samples;
  if (test_samples) {
    const __mmask16 swap = _mm512_cmplt_epi32_mask(area, zero);
    result |= coversSample16(p, swap, x0, y0, columns, rows, test_samples);
  }
  // Undecided: not small, or kept with at most 16 samples in bounds wider than 4 x 4.
  const __mmask16 undecided = __mmask16(~small) | (kept & __mmask16(~(many_samples | within_4x4)));
  unsigned bits = unsigned(result & small);
  unsigned scalar = unsigned(undecided);
  while (scalar) {
    const int lane = __builtin_ctz(scalar);
    scalar &= scalar - 1;
    bits &= ~(1u << lane);
    if (survivesAt(context, input, t + lane)) bits |= 1u << lane;
  }
  return bits;
}

// cullTriangles8's loop, sixteen triangles a group.
FFRASTER_TARGET_AVX512 void cullTriangles16(const SetupContext& context, const CullInput& input,
                                            std::size_t first, std::size_t end,
                                            std::vector<std::uint32_t>& survivors) {
  constexpr std::size_t kRun = 16;
  Positions16 run[kRun];
  std::size_t t = first;
  while (t + 16 <= end) {
    const std::size_t groups = std::min(kRun, (end - t) / 16);
    for (std::size_t g = 0; g < groups; ++g) run[g] = gatherTriangles16(input, t + 16 * g);
    for (std::size_t g = 0; g < groups; ++g, t += 16) {
      unsigned bits = survivors16(context, input, t, run[g]);
      while (bits) {
        survivors.push_back(std::uint32_t(t + __builtin_ctz(bits)));
        bits &= bits - 1;
      }
    }
  }
  for (; t < end; ++t) {
    if (survivesAt(context, input, t)) survivors.push_back(std::uint32_t(t));
  }
}
FFRASTER_AVX512_WARNINGS_ON
#endif

}  // namespace

void cullVertices(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out) {
  std::size_t k = 0;
#if FFRASTER_HAVE_AVX2_RASTER
  if (cpuHasAvx2Fma()) {
    for (; k + 8 <= count; k += 8) cullVertices8(clip + k, viewport, out + k);
  }
#endif
  cullVerticesScalar(clip + k, count - k, viewport, out + k);
}

namespace culling_detail {

CullPath fastestCullPath() {
#if FFRASTER_HAVE_AVX2_RASTER
  if (cpuHasAvx512()) return CullPath::kAvx512;
  if (cpuHasAvx2()) return CullPath::kAvx2;
#endif
  return CullPath::kPortable;
}

namespace {
CullPath fastestPath() {
  static const CullPath path = fastestCullPath();  // asked once
  return path;
}
}  // namespace

void cullTrianglesOn(CullPath path, const SetupContext& context, const CullInput& input, std::size_t first,
                     std::size_t end, std::vector<std::uint32_t>& survivors) {
  path = std::min(path, fastestPath());
#if FFRASTER_HAVE_AVX2_RASTER
  if (path == CullPath::kAvx512) {
    cullTriangles16(context, input, first, end, survivors);
    return;
  }
  if (path == CullPath::kAvx2) {
    cullTriangles8(context, input, first, end, survivors);
    return;
  }
#else
  (void)path;
#endif
  for (std::size_t t = first; t < end; ++t) {
    if (survivesAt(context, input, t)) survivors.push_back(std::uint32_t(t));
  }
}

}  // namespace culling_detail

void cullTriangles(const SetupContext& context, const CullInput& input, std::size_t first,
                   std::size_t end, std::vector<std::uint32_t>& survivors) {
  culling_detail::cullTrianglesOn(culling_detail::fastestPath(), context, input, first, end, survivors);
}

}  // namespace ffraster
