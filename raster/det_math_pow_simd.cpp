// detPowfBatch (det_math.h): detPowf over arrays, kMaxLaneGroups blocks of lanes at a time
// with the Highway lanes of det_math_pow_lanes.h on targets with a SIMD kernel
// (raster/simd_kernels.h), the scalar detPowf elsewhere and for the last few values.
// Both give detPowf's bits in every element.
#include <raster/det_math.h>
#include <raster/det_math_pow_tables.h>
#include <raster/simd_kernels.h>
#include <raster/vertex_lanes.h>

#include <algorithm>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/det_math_pow_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <raster/det_math_pow_lanes.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {

// out[k] = detPowf(x[k], y[k]) for k below the returned count (whole blocks of lanes;
// 0 on a target without a kernel).
std::size_t DetPowfBatchSimd(const float* x, const float* y, std::size_t count, float* out) {
#if FFRASTER_VERTEX_LANES_VIA_AVX2
  return N_AVX2::DetPowfBatchSimd(x, y, count, out);
#elif FFRASTER_SIMD_KERNEL_TARGET
  const DetPowTables& tables = detPowTables();
  constexpr std::size_t kBlock = kMaxLaneGroups * kVertexLanes;
  LaneBlock<1> xs[kMaxLaneGroups], ys[kMaxLaneGroups], active[kMaxLaneGroups], result[kMaxLaneGroups];
  for (LaneBlock<1>& a : active) std::fill(a.c[0], a.c[0] + kVertexLanes, -0.0f);  // sign bit set: every lane
  std::size_t k = 0;
  while (count - k >= kVertexLanes) {
    const int groups = static_cast<int>(std::min(kBlock, count - k) / kVertexLanes);
    for (int g = 0; g < groups; ++g) {
      std::copy_n(x + k + g * kVertexLanes, kVertexLanes, xs[g].c[0]);
      std::copy_n(y + k + g * kVertexLanes, kVertexLanes, ys[g].c[0]);
    }
    detPowfLanes(xs, ys, active, groups, result, tables);
    for (int g = 0; g < groups; ++g) std::copy_n(result[g].c[0], kVertexLanes, out + k + g * kVertexLanes);
    k += static_cast<std::size_t>(groups) * kVertexLanes;
  }
  return k;
#else
  (void)x, (void)y, (void)count, (void)out;
  return 0;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(DetPowfBatchSimd);

void detPowfBatch(const float* x, const float* y, std::size_t count, float* out) {
  std::size_t k = HWY_DYNAMIC_DISPATCH(DetPowfBatchSimd)(x, y, count, out);
  for (; k < count; ++k) out[k] = detPowf(x[k], y[k]);
}
}  // namespace ffraster
#endif  // HWY_ONCE
