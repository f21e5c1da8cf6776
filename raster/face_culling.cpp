// Face culling before lighting (GL 2.1 section 3.5.1): see face_culling.h for the contract.
#include <raster/face_culling.h>

#include <raster/cpu_dispatch.h>
#include <raster/face_culling_simd.h>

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

}  // namespace

namespace culling_detail {
bool survivesAt(const SetupContext& context, const CullInput& input, std::size_t t) {
  const std::uint32_t* tri = input.indices + 3 * t;
  return triangleMayProduceFragments(context, lookUp(input, tri[0]), lookUp(input, tri[1]),
                                     lookUp(input, tri[2]));
}
}  // namespace culling_detail

namespace {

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
void cullTrianglesPortable(const SetupContext& context, const CullInput& input, std::size_t first,
                           std::size_t end, std::vector<std::uint32_t>& survivors) {
  for (std::size_t t = first; t < end; ++t) {
    if (survivesAt(context, input, t)) survivors.push_back(std::uint32_t(t));
  }
}
}  // namespace culling_detail

void cullTriangles(const SetupContext& context, const CullInput& input, std::size_t first,
                   std::size_t end, std::vector<std::uint32_t>& survivors) {
  const std::size_t decided = culling_detail::cullTrianglesSimd(context, input, first, end, survivors);
  culling_detail::cullTrianglesPortable(context, input, decided, end, survivors);
}

}  // namespace ffraster
