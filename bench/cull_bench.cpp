// Micro-benchmark of the culling kernel alone: cullTriangles (raster/face_culling.h) over
// an orthographic torus of 2048 x 1024 quads (4.2M triangles, about one pixel a vertex,
// like bench/hd_4m.json) on a 1920 x 1080 viewport, back faces culled, one thread, in the
// pipeline's units: batches of 128K triangles whose CullVertex records are stored by slot
// (one contiguous run, except the last batch, which wraps to row 0 and takes the block
// table), cut into chunks of kChunkTriangles.
//
// Usage: ffraster_cull_bench [REPS] [avx2]. Prints the sum over batches of each batch's
// least time over REPS passes (robust on a shared machine), the survivors and a hash of
// them (the same on every target and build). `avx2` pins Highway's dispatch to AVX2.
// Built on request only: cmake --build build --target ffraster_cull_bench.
#include <raster/binning.h>
#include <raster/face_culling.h>

#include <hwy/targets.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

using namespace ffraster;

constexpr int kRings = 2048, kSegments = 1024;  // quads around the major, the minor circle
constexpr int kBlockBits = 8;
constexpr std::size_t kBatchTriangles = std::size_t(1) << 17;

struct Torus {
  std::vector<CullVertex> vertices;  // by index
  std::vector<std::uint32_t> indices;
};

Torus makeTorus() {
  Torus torus;
  torus.vertices.resize(std::size_t(kRings) * kSegments);
  const double major = 420, minor = 170, tilt = 0.9, pi = std::acos(-1.0);
  for (int u = 0; u < kRings; ++u) {
    for (int v = 0; v < kSegments; ++v) {
      const double a = 2 * pi * u / kRings, b = 2 * pi * v / kSegments;
      const double r = major + minor * std::cos(b);
      const double x = 960 + r * std::cos(a);
      const double y = 540 + r * std::sin(a) * std::cos(tilt) - minor * std::sin(b) * std::sin(tilt);
      torus.vertices[std::size_t(u) * kSegments + v] = {std::int32_t(std::lround((x - 0.5) * 256)),
                                                        std::int32_t(std::lround((y - 0.5) * 256))};
    }
  }
  auto at = [](int u, int v) { return std::uint32_t((u % kRings) * kSegments + v % kSegments); };
  for (int u = 0; u < kRings; ++u) {
    for (int v = 0; v < kSegments; ++v) {
      const std::uint32_t a = at(u, v), b = at(u + 1, v), c = at(u + 1, v + 1), d = at(u, v + 1);
      torus.indices.insert(torus.indices.end(), {a, b, c, a, c, d});
    }
  }
  return torus;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 25;
  if (argc > 2 && std::strcmp(argv[2], "avx2") == 0) hwy::SetSupportedTargetsForTest(HWY_AVX2);
  const Torus torus = makeTorus();
  SetupContext context;
  context.width = 1920;
  context.height = 1080;
  context.raster.cull_mode = CullMode::kBack;
  const std::size_t triangles = torus.indices.size() / 3;
  std::vector<std::uint32_t> block_slot((torus.vertices.size() >> kBlockBits) + 1);
  std::vector<CullVertex> by_slot;
  std::vector<std::uint32_t> survivors;
  std::vector<double> least;
  std::size_t kept = 0;
  std::uint64_t hash = 0;
  for (std::size_t first = 0; first < triangles; first += kBatchTriangles) {
    const std::size_t end = std::min(triangles, first + kBatchTriangles);
    const auto [low, high] = std::minmax_element(torus.indices.begin() + 3 * first, torus.indices.begin() + 3 * end);
    const std::uint32_t first_block = *low >> kBlockBits, last_block = *high >> kBlockBits;
    by_slot.assign(std::size_t(last_block - first_block + 1) << kBlockBits, CullVertex{});
    const std::size_t first_index = std::size_t(first_block) << kBlockBits;
    std::copy(torus.vertices.begin() + first_index,
              torus.vertices.begin() + std::min(torus.vertices.size(), first_index + by_slot.size()), by_slot.begin());
    for (std::uint32_t b = first_block; b <= last_block; ++b) block_slot[b] = b - first_block;
    const bool one_run = last_block - first_block < 1024;  // the wrapping last batch takes the table
    const CullInput input{torus.indices.data(), block_slot.data(), kBlockBits, by_slot.data(),
                          one_run ? std::int64_t(first_index) : -1};
    double best = 1e30;
    for (int rep = 0; rep < reps; ++rep) {
      const auto start = std::chrono::steady_clock::now();
      std::size_t batch_kept = 0;
      for (std::size_t c = first; c < end; c += kChunkTriangles) {
        survivors.clear();
        cullTriangles(context, input, c, std::min(end, c + kChunkTriangles), survivors);
        batch_kept += survivors.size();
        if (rep == 0) {
          for (std::uint32_t s : survivors) hash = hash * 1000003u + s;
        }
      }
      best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      if (rep == 0) kept += batch_kept;
    }
    least.push_back(best);
  }
  double total = 0;
  for (double ms : least) total += ms;
  std::printf("cullTriangles %.3f ms (sum of per-batch minima over %d passes), %zu of %zu triangles kept, hash %016llx\n",
              total, reps, kept, triangles, static_cast<unsigned long long>(hash));
  return 0;
}
