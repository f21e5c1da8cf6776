// Pipeline (the GL 2.1 pipeline as stages): see pipeline.h for the contract.
#include <raster/pipeline.h>

#include <raster/batch_vertices.h>
#include <raster/binning.h>
#include <raster/primitive_assembly.h>
#include <raster/rasterizer.h>
#include <raster/triangle_setup.h>
#include <raster/tuning.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>

namespace ffraster {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The draw's buffers, kept from one drawTriangles call to the next on the calling thread
// so that their pages are faulted in once, not every frame (capacity only).
struct DrawWorkspace {
  BatchVertexBuffers vertices;
  ChunkSet chunk_sets[2];  // one batch is set up while the previous rasterizes
  TileBuffers tile_buffers;
};

SetupContext makeSetupContext(const PipelineState& state, const VertexShader& shader, const Framebuffer& framebuffer) {
  SetupContext setup;
  setup.raster = state.raster;
  setup.width = framebuffer.width();
  setup.height = framebuffer.height();
  InterpolationLayout& layout = setup.layout;
  const LightingState& lighting = state.lighting;
  layout.separate_specular =
      lighting.enabled && lighting.model.color_control == ColorControl::kSeparateSpecularColor;
  layout.two_sided = lighting.enabled && lighting.model.two_side;
  // Unlit vertices of one colour fill a triangle with it: flat set-up gives the same bytes.
  layout.flat = state.raster.shade_model == ShadeModel::kFlat || (!lighting.enabled && !shader.unlitColorsVary());
  layout.aovs = framebuffer.hasAovs();
  layout.textured = state.texture.enabled && state.texture.object != nullptr;
  return setup;
}

// One draw's stages, in order: per batch the vertex stage's first half (batch_vertices.h),
// culling (primitive_assembly.h), the vertex stage's second half, set-up with clipping and
// binning (primitive_assembly.h, binning.h); then the batch's tiles are rasterized
// (binning.h, rasterizer.h).
class DrawContext {
 public:
  DrawContext(const PipelineState& state, const VertexShader& shader, Framebuffer& framebuffer,
              DrawWorkspace& workspace)
      : framebuffer_(framebuffer), grid_(framebuffer), viewport_{framebuffer.width(), framebuffer.height()},
        setup_(makeSetupContext(state, shader, framebuffer)),
        fragment_{state.raster.depth_test, setup_.layout, 0, &state.texture},
        vertices_(shader, viewport_, setup_.layout, workspace.vertices), chunk_sets_(workspace.chunk_sets),
        tile_buffers_(workspace.tile_buffers) {}

  // The id.object value of this draw's fragments (AOVs only).
  void setObjectId(std::uint32_t object_id) { fragment_.object_id = object_id; }

  // Vertex stage, culling, set-up and binning of one batch into chunk set `set`; the batch
  // starts at triangle `first_triangle` of the draw (id.primitive with AOVs).
  // Returns the pixels in the bounds of the triangles set up: a measure of raster work.
  std::size_t prepareBatch(const std::uint32_t* indices, std::size_t triangle_count, int set,
                           DrawStatistics& stats, std::size_t first_triangle) {
    ChunkSet& chunks = chunk_sets_[set];
    auto start = Clock::now();
    vertices_.transform(indices, triangle_count);
    stats.vertex_seconds += secondsSince(start);
    start = Clock::now();
    cullChunks(setup_, vertices_, indices, triangle_count, chunks);
    stats.setup_seconds += secondsSince(start);
    start = Clock::now();
    vertices_.shadeNeeded();
    stats.vertex_seconds += secondsSince(start);
    start = Clock::now();
    setUpAndBinChunks(setup_, vertices_, viewport_, indices, grid_, chunks, first_triangle);
    indexTileLists(chunks, grid_);
    stats.setup_seconds += secondsSince(start);
    stats.triangles_in += triangle_count;
    std::size_t bounds_pixels = 0;
    for (const ChunkBins& chunk : chunks) {
      stats.triangles_rasterized += chunk.setup_count;
      bounds_pixels += chunk.bounds_pixels;
    }
    return bounds_pixels;
  }

  // Rasterization of a prepared chunk set, tiles in parallel. It reads only the set's
  // set-ups, so it may run while the next batch is prepared into the other set.
  void rasterizeBatch(int set, double& seconds) {
    const auto start = Clock::now();
    rasterizeBinnedTiles(chunk_sets_[set], grid_, fragment_, framebuffer_, tile_buffers_);
    seconds += secondsSince(start);
  }

 private:
  Framebuffer& framebuffer_;
  TileGrid grid_;
  Viewport viewport_;
  SetupContext setup_;
  FragmentState fragment_;
  BatchVertices vertices_;
  ChunkSet (&chunk_sets_)[2];
  TileBuffers& tile_buffers_;
};

}  // namespace

DrawStatistics drawTriangles(const PipelineState& state, const VertexShader& shader,
                             const std::uint32_t* indices, std::size_t index_count,
                             Framebuffer& framebuffer, const DrawOptions& options) {
  DrawStatistics stats;
  const std::size_t triangle_count = index_count / 3;
  if (triangle_count == 0) return stats;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  // oneTBB caps its workers at the core count unless told otherwise: without this,
  // --threads 3 on two cores would quietly run two, and the determinism tests would not
  // test what they say.
  tbb::global_control allow_threads(tbb::global_control::max_allowed_parallelism,
                                    std::size_t(std::max(threads, 1)));
  thread_local DrawWorkspace workspace;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    DrawContext context(state, shader, framebuffer, workspace);
    context.setObjectId(options.object_id);
    // When the front end dominates (dense meshes: small triangles, most culled), batch n + 1
    // is prepared while batch n rasterizes, so the raster tasks fill the threads the front
    // end's phases leave idle; when the raster stage dominates, running both at once
    // costs more in cache than it saves (docs/performance.md, "Batches and chunks"), so the batch
    // rasterizes on its own. Either way batches rasterize one after another, in order,
    // and the bytes are the same.
    tbb::task_group rasterizing;
    double raster_seconds = 0.0;
    int set = 0;
    try {
      for (std::size_t first = 0; first < triangle_count; first += kBatchTriangles) {
        const std::size_t count = std::min(kBatchTriangles, triangle_count - first);
        const std::size_t raster_pixels = context.prepareBatch(indices + 3 * first, count, set, stats, first);
        rasterizing.wait();
        if (raster_pixels < kOverlapBelowPixelsPerTriangle * count) {
          rasterizing.run([&context, &raster_seconds, set] { context.rasterizeBatch(set, raster_seconds); });
        } else {
          context.rasterizeBatch(set, raster_seconds);
        }
        set ^= 1;
      }
    } catch (...) {
      rasterizing.wait();  // the previous batch reads the workspace: let it finish
      throw;
    }
    rasterizing.wait();
    const auto start = Clock::now();
    // The colour of the tiles no triangle reached, on the draw's threads (their depth
    // stays pending: see framebuffer.h).
    framebuffer.resolveColorClears();
    stats.raster_seconds = raster_seconds + secondsSince(start);
  });
  return stats;
}

}  // namespace ffraster
