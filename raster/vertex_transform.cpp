// Vertex transform (GL 2.1 section 2.11): see vertex_transform.h for the contract.
#include <raster/vertex_transform.h>

#include <cmath>

namespace ffraster {

glm::vec4 transformPoint(const glm::mat4& m, const glm::vec4& v) {
  glm::vec4 r;
  for (int row = 0; row < 4; ++row) {
    r[row] = ((v.x * m[0][row] + v.y * m[1][row]) + v.z * m[2][row]) + v.w * m[3][row];
  }
  return r;
}

glm::vec3 transformDirection(const glm::mat3& m, const glm::vec3& v) {
  glm::vec3 r;
  for (int row = 0; row < 3; ++row) {
    r[row] = (v.x * m[0][row] + v.y * m[1][row]) + v.z * m[2][row];
  }
  return r;
}

glm::mat4 multiplyMatrices(const glm::mat4& a, const glm::mat4& b) {
  glm::mat4 c;
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      c[col][row] = ((a[0][row] * b[col][0] + a[1][row] * b[col][1]) + a[2][row] * b[col][2]) +
                    a[3][row] * b[col][3];
    }
  }
  return c;
}

namespace {

// Inverse transpose of the upper 3x3, in double, rounded once to float. A singular
// modelview (a zero scale) has no inverse: like Mesa (m_matrix.c, matrix_invert) use the
// identity instead of letting NaN normals through.
glm::mat3 normalMatrix(const glm::mat4& modelview) {
  const glm::dmat3 upper{glm::dmat4(modelview)};
  const double determinant = glm::determinant(upper);
  if (determinant == 0.0 || !std::isfinite(determinant)) return glm::mat3(1.0f);
  const glm::mat3 result(glm::transpose(glm::inverse(upper)));
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (!std::isfinite(result[c][r])) return glm::mat3(1.0f);
    }
  }
  return result;
}

// GL_RESCALE_NORMAL's factor (2.11.3): 1 / |third row of the inverse's upper 3x3|, which is
// the third column of the inverse transpose.
float rescaleFactor(const glm::mat3& normal_matrix) {
  const glm::vec3 row(normal_matrix[2][0], normal_matrix[2][1], normal_matrix[2][2]);
  const float length_squared = (row.x * row.x + row.y * row.y) + row.z * row.z;
  return length_squared > 0.0f ? 1.0f / std::sqrt(length_squared) : 1.0f;
}

}  // namespace

VertexTransform::VertexTransform(const TransformState& state)
    : modelview_(state.modelview),
      modelview_projection_(multiplyMatrices(state.projection, state.modelview)),
      normal_matrix_(normalMatrix(state.modelview)),
      normalize_(state.normalize),
      rescale_(state.rescale_normal && !state.normalize) {
  if (rescale_) rescale_factor_ = rescaleFactor(normal_matrix_);
}

glm::vec4 VertexTransform::eyePosition(const glm::vec3& p) const {
  return transformPoint(modelview_, glm::vec4(p, 1.0f));
}

glm::vec4 VertexTransform::clipPosition(const glm::vec3& p) const {
  return transformPoint(modelview_projection_, glm::vec4(p, 1.0f));
}

#if FFRASTER_HAVE_AVX2_VERTEX
namespace {

struct Vec3Lanes {
  __m256 x, y, z;
};

// Eight consecutive vec3 (96 bytes; nothing beyond them is read) as lanes.
FFRASTER_LANES_TARGET inline Vec3Lanes loadVec3Lanes(const glm::vec3* v) {
  const float* p = &v[0].x;
  __m256 m03 = _mm256_castps128_ps256(_mm_loadu_ps(p));      // x0 y0 z0 x1
  __m256 m14 = _mm256_castps128_ps256(_mm_loadu_ps(p + 4));  // y1 z1 x2 y2
  __m256 m25 = _mm256_castps128_ps256(_mm_loadu_ps(p + 8));  // z2 x3 y3 z3
  m03 = _mm256_insertf128_ps(m03, _mm_loadu_ps(p + 12), 1);  // x4 y4 z4 x5
  m14 = _mm256_insertf128_ps(m14, _mm_loadu_ps(p + 16), 1);  // y5 z5 x6 y6
  m25 = _mm256_insertf128_ps(m25, _mm_loadu_ps(p + 20), 1);  // z6 x7 y7 z7
  const __m256 xy = _mm256_shuffle_ps(m14, m25, _MM_SHUFFLE(2, 1, 3, 2));  // x2 y2 x3 y3
  const __m256 yz = _mm256_shuffle_ps(m03, m14, _MM_SHUFFLE(1, 0, 2, 1));  // y0 z0 y1 z1
  return {_mm256_shuffle_ps(m03, xy, _MM_SHUFFLE(2, 0, 3, 0)),
          _mm256_shuffle_ps(yz, xy, _MM_SHUFFLE(3, 1, 2, 0)),
          _mm256_shuffle_ps(yz, m25, _MM_SHUFFLE(3, 0, 3, 1))};
}

FFRASTER_LANES_TARGET inline __m256 times(__m256 v, float m) { return _mm256_mul_ps(v, _mm256_set1_ps(m)); }

// transformPoint's row for (p, 1): ((x*m0 + y*m1) + z*m2) + 1*m3.
FFRASTER_LANES_TARGET inline __m256 pointRow(const glm::mat4& m, int row, const Vec3Lanes& p) {
  const __m256 xyz = _mm256_add_ps(_mm256_add_ps(times(p.x, m[0][row]), times(p.y, m[1][row])),
                                   times(p.z, m[2][row]));
  return _mm256_add_ps(xyz, times(_mm256_set1_ps(1.0f), m[3][row]));
}

// transformDirection's row: (x*m0 + y*m1) + z*m2.
FFRASTER_LANES_TARGET inline __m256 directionRow(const glm::mat3& m, int row, const Vec3Lanes& n) {
  return _mm256_add_ps(_mm256_add_ps(times(n.x, m[0][row]), times(n.y, m[1][row])), times(n.z, m[2][row]));
}

// Four rows of lanes (x, y, z, w) stored as eight consecutive vec4.
FFRASTER_LANES_TARGET inline void storeVec4Lanes(__m256 x, __m256 y, __m256 z, __m256 w, glm::vec4* out) {
  const __m256 xy_low = _mm256_unpacklo_ps(x, y);   // x0 y0 x1 y1 | x4 y4 x5 y5
  const __m256 xy_high = _mm256_unpackhi_ps(x, y);  // x2 y2 x3 y3 | x6 y6 x7 y7
  const __m256 zw_low = _mm256_unpacklo_ps(z, w);
  const __m256 zw_high = _mm256_unpackhi_ps(z, w);
  const __m256 v04 = _mm256_shuffle_ps(xy_low, zw_low, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 v15 = _mm256_shuffle_ps(xy_low, zw_low, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 v26 = _mm256_shuffle_ps(xy_high, zw_high, _MM_SHUFFLE(1, 0, 1, 0));
  const __m256 v37 = _mm256_shuffle_ps(xy_high, zw_high, _MM_SHUFFLE(3, 2, 3, 2));
  float* p = &out[0].x;
  _mm256_storeu_ps(p, _mm256_permute2f128_ps(v04, v15, 0x20));
  _mm256_storeu_ps(p + 8, _mm256_permute2f128_ps(v26, v37, 0x20));
  _mm256_storeu_ps(p + 16, _mm256_permute2f128_ps(v04, v15, 0x31));
  _mm256_storeu_ps(p + 24, _mm256_permute2f128_ps(v26, v37, 0x31));
}

FFRASTER_LANES_TARGET void clipPositionsLanes(const glm::mat4& m, const glm::vec3* p, std::size_t groups,
                                              glm::vec4* clip) {
  for (std::size_t g = 0; g < groups; ++g) {
    const Vec3Lanes v = loadVec3Lanes(p + g * kVertexLanes);
    storeVec4Lanes(pointRow(m, 0, v), pointRow(m, 1, v), pointRow(m, 2, v), pointRow(m, 3, v),
                   clip + g * kVertexLanes);
  }
}

struct NormalState {
  const glm::mat3& matrix;
  bool rescale;
  float rescale_factor;
  bool normalize;
};

FFRASTER_LANES_TARGET void transformLanesAvx2(const glm::mat4& modelview, const glm::mat4& mvp,
                                              const NormalState& normal, const glm::vec3* positions,
                                              const glm::vec3* normals, VertexLanes& out) {
  const Vec3Lanes p = loadVec3Lanes(positions);
  for (int row = 0; row < 4; ++row) _mm256_store_ps(out.clip.c[row], pointRow(mvp, row, p));
  for (int row = 0; row < 3; ++row) _mm256_store_ps(out.eye_position.c[row], pointRow(modelview, row, p));
  const Vec3Lanes n = loadVec3Lanes(normals);
  __m256 e[3] = {directionRow(normal.matrix, 0, n), directionRow(normal.matrix, 1, n),
                 directionRow(normal.matrix, 2, n)};
  if (normal.rescale) {
    for (__m256& c : e) c = times(c, normal.rescale_factor);
  }
  if (normal.normalize) {
    const __m256 length_squared = _mm256_add_ps(
        _mm256_add_ps(_mm256_mul_ps(e[0], e[0]), _mm256_mul_ps(e[1], e[1])), _mm256_mul_ps(e[2], e[2]));
    const __m256 inverse = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sqrt_ps(length_squared));
    // A zero (or NaN) length keeps the normal as it is.
    const __m256 positive = _mm256_cmp_ps(length_squared, _mm256_setzero_ps(), _CMP_GT_OQ);
    for (__m256& c : e) c = _mm256_blendv_ps(c, _mm256_mul_ps(c, inverse), positive);
  }
  for (int row = 0; row < 3; ++row) _mm256_store_ps(out.eye_normal.c[row], e[row]);
}

}  // namespace
#endif  // FFRASTER_HAVE_AVX2_VERTEX

void VertexTransform::clipPositions(const glm::vec3* p, std::size_t count, glm::vec4* clip) const {
  std::size_t k = 0;
#if FFRASTER_HAVE_AVX2_VERTEX
  if (vertexLanesAvailable()) {
    const std::size_t groups = count / kVertexLanes;
    clipPositionsLanes(modelview_projection_, p, groups, clip);
    k = groups * kVertexLanes;
  }
#endif
  for (; k < count; ++k) clip[k] = transformPoint(modelview_projection_, glm::vec4(p[k], 1.0f));
}

#if FFRASTER_HAVE_AVX2_VERTEX
void VertexTransform::transformLanes(const glm::vec3* positions, const glm::vec3* normals,
                                     VertexLanes& out) const {
  transformLanesAvx2(modelview_, modelview_projection_, {normal_matrix_, rescale_, rescale_factor_, normalize_},
                     positions, normals, out);
}
#endif

glm::vec3 VertexTransform::eyeNormal(const glm::vec3& n) const {
  glm::vec3 eye = transformDirection(normal_matrix_, n);
  if (rescale_) eye = eye * rescale_factor_;
  if (normalize_) {
    const float length_squared = (eye.x * eye.x + eye.y * eye.y) + eye.z * eye.z;
    // A zero normal stays zero instead of becoming NaN.
    if (length_squared > 0.0f) eye = eye * (1.0f / std::sqrt(length_squared));
  }
  return eye;
}

}  // namespace ffraster
