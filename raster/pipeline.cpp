// Pipeline (the GL 2.1 pipeline as stages): see pipeline.h for the contract.
#include <raster/pipeline.h>

#include <raster/clipping.h>
#include <raster/raster_vertex.h>
#include <raster/rasterizer.h>
#include <raster/triangle_setup.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace ffraster {

namespace {

constexpr std::size_t kBatchTriangles = 1 << 15;  // triangles per batch
constexpr std::size_t kChunkTriangles = 1 << 10;  // setup/binning unit, fixed for determinism
constexpr std::size_t kVertexGrain = 512;
constexpr int kTileSize = 64;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What setup produced for one chunk of triangles, binned to tiles in primitive order.
struct ChunkBins {
  std::vector<TriangleSetup> setups;
  std::vector<std::vector<std::uint32_t>> tile_lists;  // per tile: indices into setups
};

struct TileGrid {
  int columns, rows;
  TileGrid(int width, int height)
      : columns((width + kTileSize - 1) / kTileSize), rows((height + kTileSize - 1) / kTileSize) {}
  int count() const { return columns * rows; }
  PixelRect rect(int tile, int width, int height) const {
    const int tx = tile % columns, ty = tile / columns;
    return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, width),
            std::min((ty + 1) * kTileSize, height)};
  }
};

class DrawContext {
 public:
  DrawContext(const PipelineState& state, const VertexShader& shader, Framebuffer& framebuffer)
      : shader_(shader), framebuffer_(framebuffer), grid_(framebuffer.width(), framebuffer.height()) {
    viewport_ = {framebuffer.width(), framebuffer.height()};
    setup_.raster = state.raster;
    setup_.width = framebuffer.width();
    setup_.height = framebuffer.height();
    InterpolationLayout& layout = setup_.layout;
    const LightingState& lighting = state.lighting;
    layout.separate_specular =
        lighting.enabled && lighting.model.color_control == ColorControl::kSeparateSpecularColor;
    layout.two_sided = lighting.enabled && lighting.model.two_side;
    layout.flat = state.raster.shade_model == ShadeModel::kFlat;
    layout.aovs = framebuffer.hasAovs();
    fragment_.depth_test = state.raster.depth_test;
    fragment_.layout = layout;
  }

  void drawBatch(const std::uint32_t* indices, std::size_t triangle_count, DrawStatistics& stats) {
    auto start = Clock::now();
    shadeVertices(indices, triangle_count);
    stats.vertex_seconds += secondsSince(start);
    start = Clock::now();
    setupAndBin(indices, triangle_count);
    stats.setup_seconds += secondsSince(start);
    start = Clock::now();
    rasterizeTiles();
    stats.raster_seconds += secondsSince(start);
    stats.triangles_in += triangle_count;
    for (const ChunkBins& chunk : chunks_) stats.triangles_rasterized += chunk.setups.size();
  }

 private:
  // Vertex stage for the index range this batch touches.
  void shadeVertices(const std::uint32_t* indices, std::size_t triangle_count) {
    const auto [lowest, highest] = std::minmax_element(indices, indices + triangle_count * 3);
    first_vertex_ = *lowest;
    const std::size_t count = std::size_t(*highest) - first_vertex_ + 1;
    shaded_.resize(count);
    vertices_.resize(count);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, kVertexGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        shader_.shade(first_vertex_ + r.begin(), r.size(), &shaded_[r.begin()]);
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          vertices_[i] = toRasterVertex(shaded_[i], viewport_);
                        }
                      });
  }

  void setupAndBin(const std::uint32_t* indices, std::size_t triangle_count) {
    const std::size_t chunk_count = (triangle_count + kChunkTriangles - 1) / kChunkTriangles;
    chunks_.resize(chunk_count);
    tbb::parallel_for(std::size_t(0), chunk_count, [&](std::size_t c) {
      ChunkBins& chunk = chunks_[c];
      chunk.setups.clear();
      chunk.tile_lists.resize(grid_.count());
      for (auto& list : chunk.tile_lists) list.clear();
      const std::size_t end = std::min(triangle_count, (c + 1) * kChunkTriangles);
      for (std::size_t t = c * kChunkTriangles; t < end; ++t) assembleTriangle(indices + 3 * t, chunk);
    });
  }

  // Primitive assembly: trivially accept, trivially reject, or clip, then set up and bin.
  void assembleTriangle(const std::uint32_t* tri, ChunkBins& chunk) {
    const RasterVertex& a = vertices_[tri[0] - first_vertex_];
    const RasterVertex& b = vertices_[tri[1] - first_vertex_];
    const RasterVertex& c = vertices_[tri[2] - first_vertex_];
    if ((a.clip_mask | b.clip_mask | c.clip_mask) == 0) {
      emit(a, b, c, c, chunk);
      return;
    }
    if (a.clip_mask & b.clip_mask & c.clip_mask) return;
    ClippedPolygon polygon;
    clipTriangle(a, b, c, viewport_, polygon);
    for (int i = 2; i < polygon.count; ++i) {
      emit(polygon.vertices[i - 1], polygon.vertices[i], polygon.vertices[0], c, chunk);
    }
  }

  void emit(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
            const RasterVertex& provoking, ChunkBins& chunk) {
    TriangleSetup setup;
    if (!setupTriangle(setup_, a, b, c, provoking, setup)) return;
    const auto index = std::uint32_t(chunk.setups.size());
    chunk.setups.push_back(setup);
    for (int ty = setup.y_min / kTileSize; ty <= setup.y_max / kTileSize; ++ty) {
      for (int tx = setup.x_min / kTileSize; tx <= setup.x_max / kTileSize; ++tx) {
        chunk.tile_lists[ty * grid_.columns + tx].push_back(index);
      }
    }
  }

  void rasterizeTiles() {
    const int width = framebuffer_.width(), height = framebuffer_.height();
    tbb::parallel_for(0, grid_.count(), [&](int tile) {
      const PixelRect rect = grid_.rect(tile, width, height);
      for (const ChunkBins& chunk : chunks_) {
        for (std::uint32_t index : chunk.tile_lists[tile]) {
          rasterizeTriangle(chunk.setups[index], fragment_, rect, framebuffer_);
        }
      }
    });
  }

  const VertexShader& shader_;
  Framebuffer& framebuffer_;
  TileGrid grid_;
  Viewport viewport_;
  SetupContext setup_;
  FragmentState fragment_;
  std::size_t first_vertex_ = 0;
  std::vector<ShadedVertex> shaded_;
  std::vector<RasterVertex> vertices_;
  std::vector<ChunkBins> chunks_;
};

}  // namespace

DrawStatistics drawTriangles(const PipelineState& state, const VertexShader& shader,
                             const std::uint32_t* indices, std::size_t index_count,
                             Framebuffer& framebuffer, const DrawOptions& options) {
  DrawStatistics stats;
  const std::size_t triangle_count = index_count / 3;
  if (triangle_count == 0) return stats;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    DrawContext context(state, shader, framebuffer);
    for (std::size_t first = 0; first < triangle_count; first += kBatchTriangles) {
      const std::size_t count = std::min(kBatchTriangles, triangle_count - first);
      context.drawBatch(indices + 3 * first, count, stats);
    }
  });
  return stats;
}

}  // namespace ffraster
