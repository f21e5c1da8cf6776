// Test helper: the SIMD paths a stage offers (RasterPath, CullPath: kPortable, kAvx2,
// kAvx512, in that order) that this CPU and build run, for tests that compare each
// with the portable path. Empty on a portable build or a CPU without AVX2.
#ifndef FFRASTER_RASTER_SIMD_PATHS_TEST_UTIL_H
#define FFRASTER_RASTER_SIMD_PATHS_TEST_UTIL_H

#include <vector>

namespace ffraster {

template <typename Path>
std::vector<Path> simdPathsUpTo(Path fastest) {
  std::vector<Path> paths;
  if (fastest >= Path::kAvx2) paths.push_back(Path::kAvx2);
  if (fastest >= Path::kAvx512) paths.push_back(Path::kAvx512);
  return paths;
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_SIMD_PATHS_TEST_UTIL_H
