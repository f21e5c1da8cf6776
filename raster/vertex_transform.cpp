// Vertex transform (GL 2.1 section 2.11): see vertex_transform.h for the contract.
#include <raster/vertex_transform.h>

#include <raster/vertex_transform_simd.h>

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

void VertexTransform::clipPositions(const glm::vec3* p, std::size_t count, glm::vec4* clip) const {
  std::size_t k = transform_detail::clipPositionsSimd(modelview_projection_, p, count, clip);
  for (; k < count; ++k) clip[k] = transformPoint(modelview_projection_, glm::vec4(p[k], 1.0f));
}

void VertexTransform::transformLanes(const glm::vec3* positions, const glm::vec3* normals,
                                     VertexLanes& out) const {
  transform_detail::transformLanesSimd(modelview_, modelview_projection_,
                                       {&normal_matrix_, rescale_, rescale_factor_, normalize_}, positions, normals,
                                       out);
}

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
