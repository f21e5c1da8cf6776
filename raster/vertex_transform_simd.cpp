// The vertex transform's SIMD kernels, written once with Highway: see
// vertex_transform_simd.h for the contract and vertex_transform.cpp (transformPoint,
// transformDirection, eyeNormal) for the scalar operations each lane repeats, in order:
// a row is ((x*m0 + y*m1) + z*m2) + w*m3 with every product and sum rounded on its own,
// the normalisation an exact square root and division.
#include <raster/vertex_transform_simd.h>

#include <raster/simd_kernels.h>

#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/vertex_transform_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

#if FFRASTER_SIMD_KERNEL_TARGET
namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::CappedTag<float, kVertexLanes>;
using VF = hn::Vec<DF>;

HWY_INLINE VF times(VF v, float m) { return hn::Mul(v, hn::Set(DF(), m)); }

// transformPoint's row for (p, 1): ((x*m0 + y*m1) + z*m2) + 1*m3.
HWY_INLINE VF pointRow(const glm::mat4& m, int row, VF x, VF y, VF z) {
  const VF xyz = hn::Add(hn::Add(times(x, m[0][row]), times(y, m[1][row])), times(z, m[2][row]));
  return hn::Add(xyz, times(hn::Set(DF(), 1.0f), m[3][row]));
}

// transformDirection's row: (x*m0 + y*m1) + z*m2.
HWY_INLINE VF directionRow(const glm::mat3& m, int row, VF x, VF y, VF z) {
  return hn::Add(hn::Add(times(x, m[0][row]), times(y, m[1][row])), times(z, m[2][row]));
}
#endif  // FFRASTER_SIMD_KERNEL_TARGET

std::size_t ClipPositionsSimd(const glm::mat4& mvp, const glm::vec3* p, std::size_t count, glm::vec4* clip) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  return N_AVX2::ClipPositionsSimd(mvp, p, count, clip);
#elif FFRASTER_SIMD_KERNEL_TARGET
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  std::size_t k = 0;
  for (; k + lanes <= count; k += lanes) {
    VF x, y, z;
    hn::LoadInterleaved3(df, &p[k].x, x, y, z);
    hn::StoreInterleaved4(pointRow(mvp, 0, x, y, z), pointRow(mvp, 1, x, y, z), pointRow(mvp, 2, x, y, z),
                          pointRow(mvp, 3, x, y, z), df, &clip[k].x);
  }
  return k;
#else
  (void)mvp, (void)p, (void)count, (void)clip;
  return 0;
#endif
}

void TransformLanesSimd(const glm::mat4& modelview, const glm::mat4& mvp, const transform_detail::NormalTransform& normal,
                        const glm::vec3* positions, const glm::vec3* normals, VertexLanes& out) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  N_AVX2::TransformLanesSimd(modelview, mvp, normal, positions, normals, out);
#elif FFRASTER_SIMD_KERNEL_TARGET
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  for (std::size_t o = 0; o < kVertexLanes; o += lanes) {
    VF x, y, z;
    hn::LoadInterleaved3(df, &positions[o].x, x, y, z);
    for (int row = 0; row < 4; ++row) hn::Store(pointRow(mvp, row, x, y, z), df, out.clip.c[row] + o);
    for (int row = 0; row < 3; ++row) hn::Store(pointRow(modelview, row, x, y, z), df, out.eye_position.c[row] + o);
    hn::LoadInterleaved3(df, &normals[o].x, x, y, z);
    VF e0 = directionRow(*normal.matrix, 0, x, y, z);
    VF e1 = directionRow(*normal.matrix, 1, x, y, z);
    VF e2 = directionRow(*normal.matrix, 2, x, y, z);
    if (normal.rescale) {
      e0 = times(e0, normal.rescale_factor);
      e1 = times(e1, normal.rescale_factor);
      e2 = times(e2, normal.rescale_factor);
    }
    if (normal.normalize) {
      const VF length_squared = hn::Add(hn::Add(hn::Mul(e0, e0), hn::Mul(e1, e1)), hn::Mul(e2, e2));
      const VF inverse = hn::Div(hn::Set(df, 1.0f), hn::Sqrt(length_squared));
      // A zero (or NaN) length keeps the normal as it is.
      const auto positive = hn::Gt(length_squared, hn::Zero(df));
      e0 = hn::IfThenElse(positive, hn::Mul(e0, inverse), e0);
      e1 = hn::IfThenElse(positive, hn::Mul(e1, inverse), e1);
      e2 = hn::IfThenElse(positive, hn::Mul(e2, inverse), e2);
    }
    hn::Store(e0, df, out.eye_normal.c[0] + o);
    hn::Store(e1, df, out.eye_normal.c[1] + o);
    hn::Store(e2, df, out.eye_normal.c[2] + o);
  }
#else
  (void)modelview, (void)mvp, (void)normal, (void)positions, (void)normals, (void)out;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(ClipPositionsSimd);
HWY_EXPORT(TransformLanesSimd);

namespace transform_detail {
std::size_t clipPositionsSimd(const glm::mat4& mvp, const glm::vec3* p, std::size_t count, glm::vec4* clip) {
  return HWY_DYNAMIC_DISPATCH(ClipPositionsSimd)(mvp, p, count, clip);
}

void transformLanesSimd(const glm::mat4& modelview, const glm::mat4& mvp, const NormalTransform& normal,
                        const glm::vec3* positions, const glm::vec3* normals, VertexLanes& out) {
  HWY_DYNAMIC_DISPATCH(TransformLanesSimd)(modelview, mvp, normal, positions, normals, out);
}
}  // namespace transform_detail
}  // namespace ffraster
#endif  // HWY_ONCE
