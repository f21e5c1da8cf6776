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
constexpr int kVertexBlockBits = 8;  // vertices are shaded in blocks of 256 indices
constexpr std::size_t kVertexBlock = std::size_t(1) << kVertexBlockBits;
constexpr std::uint32_t kNoSlot = ~std::uint32_t(0);
constexpr int kTileSize = 64;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What setup produced for one chunk of triangles, binned to tiles in primitive order.
struct ChunkBins {
  std::vector<TriangleSetup> setups;
  std::vector<std::vector<std::uint32_t>> tile_lists;  // per tile: indices into setups
  TriangleSetup scratch;  // set-up target before a triangle is known to survive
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
    layout.flat = state.raster.shade_model == ShadeModel::kFlat || !lighting.enabled;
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
  // Vertex stage for the vertices this batch references, in blocks of kVertexBlock
  // consecutive indices. Shading a block-granular set rather than the [min, max] index
  // range matters for closed surfaces: the torus' last rows reference row 0, so a range
  // would shade (and allocate) the whole mesh once more for that batch.
  void shadeVertices(const std::uint32_t* indices, std::size_t triangle_count) {
    markReferencedBlocks(indices, triangle_count * 3);
    vertices_.resize(used_blocks_.size() * kVertexBlock);
    const std::size_t vertex_count = shader_.vertexCount();
    tbb::parallel_for(std::size_t(0), used_blocks_.size(), [&](std::size_t slot) {
      const std::size_t first = std::size_t(used_blocks_[slot]) * kVertexBlock;
      const std::size_t end = std::min(first + kVertexBlock, vertex_count);
      shadeRange(first, end, &vertices_[slot * kVertexBlock]);
    });
  }

  // Gives every block the batch references a slot in vertices_, in first-use order.
  void markReferencedBlocks(const std::uint32_t* indices, std::size_t index_count) {
    for (std::uint32_t block : used_blocks_) block_slot_[block] = kNoSlot;
    used_blocks_.clear();
    for (std::size_t i = 0; i < index_count; ++i) {
      const std::uint32_t block = indices[i] >> kVertexBlockBits;
      if (block >= block_slot_.size()) block_slot_.resize(std::size_t(block) + 1, kNoSlot);
      if (block_slot_[block] != kNoSlot) continue;
      block_slot_[block] = std::uint32_t(used_blocks_.size());
      used_blocks_.push_back(block);
    }
  }

  // Shades [first, end) through a small stack buffer straight into raster vertices, so the
  // ShadedVertex records never take batch-sized memory.
  void shadeRange(std::size_t first, std::size_t end, RasterVertex* out) const {
    constexpr std::size_t kStep = 64;
    ShadedVertex shaded[kStep];
    for (std::size_t begin = first; begin < end; begin += kStep) {
      const std::size_t count = std::min(kStep, end - begin);
      shader_.shade(begin, count, shaded);
      for (std::size_t k = 0; k < count; ++k) *out++ = toRasterVertex(shaded[k], viewport_);
    }
  }

  const RasterVertex& vertex(std::uint32_t index) const {
    const std::size_t slot = block_slot_[index >> kVertexBlockBits];
    return vertices_[slot * kVertexBlock + (index & (kVertexBlock - 1))];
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
    const RasterVertex& a = vertex(tri[0]);
    const RasterVertex& b = vertex(tri[1]);
    const RasterVertex& c = vertex(tri[2]);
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
    // Set up into the chunk's scratch record: most triangles are culled or rejected, and
    // a fresh TriangleSetup would zero ~300 bytes for each of them. Fields a rejected or
    // earlier triangle left behind are never read (the layout is fixed per draw).
    TriangleSetup& setup = chunk.scratch;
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
  std::vector<RasterVertex> vertices_;     // the batch's shaded blocks, by slot
  std::vector<std::uint32_t> block_slot_;  // per vertex block: its slot, or kNoSlot
  std::vector<std::uint32_t> used_blocks_; // the batch's blocks, by slot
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
