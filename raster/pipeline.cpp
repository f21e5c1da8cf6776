// Pipeline (the GL 2.1 pipeline as stages): see pipeline.h for the contract.
#include <raster/pipeline.h>

#include <raster/cpu_dispatch.h>

#include <raster/clipping.h>
#include <raster/face_culling.h>
#include <raster/raster_vertex.h>
#include <raster/rasterizer.h>
#include <raster/triangle_setup.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#if FFRASTER_HAVE_AVX2_RASTER
#include <immintrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

// Triangles per batch (docs/benchmarks.md: with two threads 2^16 is 2-8 % slower, 2^18
// needs up to twice the working set; with one thread 2^16 would be 4-9 % faster). The
// batch size changes no byte of the output.
constexpr std::size_t kBatchTriangles = 1 << 17;
// Overlap a batch's raster stage with the next batch's front end when its set-ups' bounds
// hold fewer pixels than this per triangle of the batch (the front end dominates).
constexpr std::size_t kOverlapBelowPixelsPerTriangle = 4;
constexpr std::size_t kChunkTriangles = 1 << 10;  // setup/binning unit, fixed for determinism
constexpr int kVertexBlockBits = 8;  // vertices are shaded in blocks of 256 indices
constexpr std::size_t kVertexBlock = std::size_t(1) << kVertexBlockBits;
constexpr std::uint32_t kNoSlot = ~std::uint32_t(0);
constexpr std::uint32_t kMarked = kNoSlot - 1;  // referenced, slot not yet assigned

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What setup produced for one chunk of triangles, binned to tiles in primitive order.
struct ChunkBins {
  // setups[0, setup_count) are this batch's; entries beyond are capacity kept for reuse
  // (set-up happens in place: no copy, no zero-initialisation per triangle).
  std::vector<TriangleSetup> setups;
  std::size_t setup_count = 0;
  std::vector<std::vector<std::uint32_t>> tile_lists;  // per tile: indices into setups
  std::vector<std::uint32_t> touched_tiles;  // the tiles whose list is not empty
  std::size_t bounds_pixels = 0;  // pixels in the bounds of the set-ups
  std::vector<std::uint32_t> survivors;  // batch triangle indices that passed cullTriangles
};

// A batch's chunks: [0, count) are in use. Entries beyond keep their buffers for the next
// batch, so a draw's smaller last batch frees and regrows nothing.
struct ChunkSet {
  std::vector<ChunkBins> chunks;
  std::size_t count = 0;
  void use(std::size_t n) {
    if (chunks.size() < n) chunks.resize(n);
    count = n;
  }
  ChunkBins& operator[](std::size_t c) { return chunks[c]; }
  const ChunkBins* begin() const { return chunks.data(); }
  const ChunkBins* end() const { return chunks.data() + count; }
};

// The framebuffer's tiles, numbered row by row (the bins' and the raster tasks' index).
struct TileGrid {
  int columns, rows;
  explicit TileGrid(const Framebuffer& framebuffer)
      : columns(framebuffer.tileColumns()), rows(framebuffer.tileRows()) {}
  int count() const { return columns * rows; }
  PixelRect rect(int tile, const Framebuffer& framebuffer) const {
    return framebuffer.tileRect(tile % columns, tile / columns);
  }
};

// The draw's buffers, kept from one drawTriangles call to the next on the calling thread
// so that their pages are faulted in once, not every frame. Capacity only: every draw
// overwrites what it reads (block_slot is all kNoSlot between batches once used_blocks'
// entries are reset, which markReferencedBlocks does first).
struct DrawWorkspace {
  std::vector<RasterVertex> vertices;     // the batch's shaded blocks, by slot
  std::vector<CullVertex> cull_vertices;  // the same vertices' positions, by slot
  std::vector<std::uint8_t> needed;       // by slot: the vertex needs its attributes
  std::vector<std::uint32_t> block_slot;  // per vertex block: its slot, or kNoSlot
  std::vector<std::uint32_t> used_blocks; // the batch's blocks, by slot
  ChunkSet chunk_sets[2];  // one batch is set up while the previous rasterizes
};

// The raster vertices of shaded vertices (the same window positions cullVertices
// snapped: positions() and shade() give the same clip coordinates), with the varyings
// this draw's set-up reads: the front primary colour always, the secondary colours with
// separate specular, the back colours with two-sided lighting, the AOV values with AOVs.
// (The others keep what they held; clipping interpolates them too, but nothing reads them.)
FFRASTER_FMA_CLONES
void rasterVertices(const ShadedVertex* shaded, std::size_t count, const Viewport& viewport,
                    const InterpolationLayout& layout, RasterVertex* out) {
  const auto copy4 = [](const glm::vec4& from, float* to) { std::memcpy(to, &from, sizeof from); };
  for (std::size_t k = 0; k < count; ++k) {
    const ShadedVertex& v = shaded[k];
    RasterVertex& r = out[k];
    setRasterPosition(v.clip, viewport, r);
    copy4(v.front.primary, &r.varyings[varying::kFrontPrimary]);
    if (layout.separate_specular) copy4(v.front.secondary, &r.varyings[varying::kFrontSecondary]);
    if (layout.two_sided) {
      copy4(v.back.primary, &r.varyings[varying::kBackPrimary]);
      copy4(v.back.secondary, &r.varyings[varying::kBackSecondary]);
    }
    if (layout.aovs) setRasterVaryings(v, r);
  }
}

// What markBlocks saw of a range of indices.
struct BlockSpan {
  std::uint32_t low = ~std::uint32_t(0), high = 0;  // lowest and highest block referenced
  std::uint32_t highest_index = 0;
};

// Marks blocks as referenced (kMarked) where they are below `size`, keeping their span.
// A grid mesh's triangles reference two rows at a time, so the two most recently marked
// blocks are remembered and not marked again.
class BlockMarker {
 public:
  BlockMarker(std::uint32_t* block_slot, std::size_t size) : block_slot_(block_slot), size_(size) {}
  void mark(std::uint32_t block) {
    if (block == recent_[0] || block == recent_[1]) return;
    recent_[1] = recent_[0];
    recent_[0] = block;
    span_.low = std::min(span_.low, block);
    span_.high = std::max(span_.high, block);
    if (block < size_) __atomic_store_n(&block_slot_[block], kMarked, __ATOMIC_RELAXED);
  }
  void markIndex(std::uint32_t index) {
    mark(index >> kVertexBlockBits);
    span_.highest_index = std::max(span_.highest_index, index);
  }
  std::uint32_t recentBlock(int k) const { return recent_[k]; }
  BlockSpan& span() { return span_; }

 private:
  std::uint32_t* block_slot_;
  std::size_t size_;
  std::uint32_t recent_[2] = {~std::uint32_t(0), ~std::uint32_t(0)};
  BlockSpan span_;
};

#if FFRASTER_HAVE_AVX2_RASTER
// Sixteen indices at a time: their highest folded into `highest`, and marked one by one
// only when some block is not one of the two recent ones. Returns the first index left.
__attribute__((target("avx2"))) std::size_t markBlocksAvx2(const std::uint32_t* indices, std::size_t i,
                                                           std::size_t end, BlockMarker& marker) {
  __m256i highest = _mm256_setzero_si256();
  for (; i + 16 <= end; i += 16) {
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(indices + i));
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(indices + i + 8));
    highest = _mm256_max_epu32(highest, _mm256_max_epu32(a, b));
    const __m256i r0 = _mm256_set1_epi32(std::int32_t(marker.recentBlock(0)));
    const __m256i r1 = _mm256_set1_epi32(std::int32_t(marker.recentBlock(1)));
    const __m256i block_a = _mm256_srli_epi32(a, kVertexBlockBits), block_b = _mm256_srli_epi32(b, kVertexBlockBits);
    const __m256i in_a = _mm256_or_si256(_mm256_cmpeq_epi32(block_a, r0), _mm256_cmpeq_epi32(block_a, r1));
    const __m256i in_b = _mm256_or_si256(_mm256_cmpeq_epi32(block_b, r0), _mm256_cmpeq_epi32(block_b, r1));
    if (_mm256_movemask_epi8(_mm256_and_si256(in_a, in_b)) == -1) continue;
    for (std::size_t k = i; k < i + 16; ++k) marker.mark(indices[k] >> kVertexBlockBits);
  }
  alignas(32) std::uint32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), highest);
  BlockSpan& span = marker.span();
  for (const std::uint32_t lane : lanes) span.highest_index = std::max(span.highest_index, lane);
  return i;
}
#endif

// Marks the blocks that indices [begin, end) reference, where they are below `size`, and
// returns their span and the highest index.
BlockSpan markBlocks(const std::uint32_t* indices, std::size_t begin, std::size_t end,
                     std::uint32_t* block_slot, std::size_t size) {
  BlockMarker marker(block_slot, size);
  std::size_t i = begin;
#if FFRASTER_HAVE_AVX2_RASTER
  if (cpuHasAvx2()) i = markBlocksAvx2(indices, i, end, marker);
#endif
  for (; i < end; ++i) marker.markIndex(indices[i]);
  return marker.span();
}

class DrawContext {
 public:
  DrawContext(const PipelineState& state, const VertexShader& shader, Framebuffer& framebuffer,
              DrawWorkspace& workspace)
      : shader_(shader), framebuffer_(framebuffer), grid_(framebuffer),
        vertices_(workspace.vertices), cull_vertices_(workspace.cull_vertices), needed_(workspace.needed), block_slot_(workspace.block_slot),
        used_blocks_(workspace.used_blocks), chunk_sets_(workspace.chunk_sets) {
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

  // Vertex stage, culling, set-up and binning of one batch into chunk set `set`.
  // Returns the pixels in the bounds of the triangles set up: a measure of raster work.
  std::size_t prepareBatch(const std::uint32_t* indices, std::size_t triangle_count, int set,
                           DrawStatistics& stats) {
    chunks_ = &chunk_sets_[set];
    auto start = Clock::now();
    transformVertices(indices, triangle_count);
    stats.vertex_seconds += secondsSince(start);
    start = Clock::now();
    cullTriangles(indices, triangle_count);
    stats.setup_seconds += secondsSince(start);
    start = Clock::now();
    shadeNeededVertices();
    stats.vertex_seconds += secondsSince(start);
    start = Clock::now();
    setupAndBin(indices);
    stats.setup_seconds += secondsSince(start);
    stats.triangles_in += triangle_count;
    std::size_t bounds_pixels = 0;
    for (const ChunkBins& chunk : *chunks_) {
      stats.triangles_rasterized += chunk.setup_count;
      bounds_pixels += chunk.bounds_pixels;
    }
    return bounds_pixels;
  }

  // Rasterization of a prepared chunk set, tiles in parallel. It reads only the set's
  // set-ups, so it may run while the next batch is prepared into the other set.
  void rasterizeBatch(int set, double& seconds) {
    const auto start = Clock::now();
    rasterizeTiles(chunk_sets_[set]);
    seconds += secondsSince(start);
  }

 private:
  // Vertex stage, first half: clip masks and snapped window positions (CullVertex, 8
  // bytes) of the vertices this batch references, in blocks of kVertexBlock consecutive
  // indices; the raster vertices of those that survive culling are written when they are
  // shaded. Shading a block-granular
  // set rather than the [min, max] index range matters for closed surfaces: the torus'
  // last rows reference row 0, so a range would shade (and allocate) the whole mesh once
  // more for that batch.
  void transformVertices(const std::uint32_t* indices, std::size_t triangle_count) {
    markReferencedBlocks(indices, triangle_count * 3);
    vertices_.resize(used_blocks_.size() * kVertexBlock);
    needed_.resize(used_blocks_.size() * kVertexBlock);
    cull_vertices_.resize(used_blocks_.size() * kVertexBlock);
    const std::size_t vertex_count = shader_.vertexCount();
    tbb::parallel_for(std::size_t(0), used_blocks_.size(), [&](std::size_t slot) {
      const std::size_t first = std::size_t(used_blocks_[slot]) * kVertexBlock;
      const std::size_t end = std::min(first + kVertexBlock, vertex_count);
      constexpr std::size_t kStep = 64;
      glm::vec4 clip[kStep];
      CullVertex* cull = &cull_vertices_[slot * kVertexBlock];
      std::fill_n(&needed_[slot * kVertexBlock], kVertexBlock, std::uint8_t(0));
      for (std::size_t begin = first; begin < end; begin += kStep) {
        const std::size_t count = std::min(kStep, end - begin);
        shader_.positions(begin, count, clip);
        cullVertices(clip, count, viewport_, cull);
        cull += count;
      }
    });
  }

  // Gives every block the batch references a slot in vertices_, in ascending block order
  // (slots only place data in memory: the output does not depend on them). Blocks are
  // marked in parallel over fixed ranges of indices, then numbered in one pass over the
  // marked span. An index past the shader's vertices would read outside its arrays: the
  // batch is refused (std::out_of_range) before any of it is drawn.
  void markReferencedBlocks(const std::uint32_t* indices, std::size_t index_count) {
    for (std::uint32_t block : used_blocks_) block_slot_[block] = kNoSlot;
    used_blocks_.clear();
    const std::size_t known_blocks = (shader_.vertexCount() + kVertexBlock - 1) / kVertexBlock;
    if (block_slot_.size() < known_blocks) block_slot_.resize(known_blocks, kNoSlot);
    constexpr std::size_t kRange = 3 * kChunkTriangles;
    const std::size_t range_count = (index_count + kRange - 1) / kRange;
    range_spans_.resize(range_count);
    const std::size_t size = block_slot_.size();
    tbb::parallel_for(std::size_t(0), range_count, [&](std::size_t r) {
      const std::size_t end = std::min(index_count, (r + 1) * kRange);
      range_spans_[r] = markBlocks(indices, r * kRange, end, block_slot_.data(), size);
    });
    std::uint32_t low = ~std::uint32_t(0), high = 0, highest_index = 0;
    for (const BlockSpan& span : range_spans_) {
      low = std::min(low, span.low);
      high = std::max(high, span.high);
      highest_index = std::max(highest_index, span.highest_index);
    }
    if (std::size_t(highest_index) >= shader_.vertexCount()) {
      for (std::uint32_t block = low; block <= high && block < size; ++block) block_slot_[block] = kNoSlot;
      throw std::out_of_range("drawTriangles: index " + std::to_string(highest_index) +
                              " is past the last of " + std::to_string(shader_.vertexCount()) +
                              " vertices");
    }
    for (std::uint32_t block = low; block <= high; ++block) {
      if (block_slot_[block] != kMarked) continue;
      block_slot_[block] = std::uint32_t(used_blocks_.size());
      used_blocks_.push_back(block);
    }
    // One run of blocks (a grid mesh's batch but the one closing the torus): slot =
    // index - base, no table lookup.
    contiguous_base_ = !used_blocks_.empty() && used_blocks_.size() == std::size_t(high - low) + 1
                           ? std::int64_t(low) << kVertexBlockBits
                           : -1;
  }

  // Keeps, per chunk and in primitive order, the triangles that may produce fragments:
  // inside the frustum and accepted by setup's position tests, or to be clipped. Their
  // vertices are marked as needing the attribute half of the vertex stage. (A vertex's
  // flag is set by whichever chunk gets there; the union does not depend on the order.)
  void cullTriangles(const std::uint32_t* indices, std::size_t triangle_count) {
    const std::size_t chunk_count = (triangle_count + kChunkTriangles - 1) / kChunkTriangles;
    chunks_->use(chunk_count);
    const CullInput input{indices, block_slot_.data(), kVertexBlockBits, cull_vertices_.data(), contiguous_base_};
    tbb::parallel_for(std::size_t(0), chunk_count, [&](std::size_t c) {
      ChunkBins& chunk = (*chunks_)[c];
      chunk.survivors.clear();
      const std::size_t end = std::min(triangle_count, (c + 1) * kChunkTriangles);
      ffraster::cullTriangles(setup_, input, c * kChunkTriangles, end, chunk.survivors);
      for (std::uint32_t t : chunk.survivors) {
        const std::uint32_t* tri = indices + 3 * std::size_t(t);
        for (int k = 0; k < 3; ++k) __atomic_store_n(&needed_[slotOf(tri[k])], std::uint8_t(1), __ATOMIC_RELAXED);
      }
    });
  }

  // Vertex stage, second half: the full shader for the marked vertices only, in runs of
  // consecutive indices through a small stack buffer.
  void shadeNeededVertices() {
    const std::size_t vertex_count = shader_.vertexCount();
    tbb::parallel_for(std::size_t(0), used_blocks_.size(), [&](std::size_t slot) {
      const std::size_t first = std::size_t(used_blocks_[slot]) * kVertexBlock;
      const std::size_t count = std::min(first + kVertexBlock, vertex_count) - first;
      const std::uint8_t* needed = &needed_[slot * kVertexBlock];
      RasterVertex* out = &vertices_[slot * kVertexBlock];
      constexpr std::size_t kStep = 64;
      ShadedVertex shaded[kStep];
      std::size_t k = 0;
      while (k < count) {
        if (!needed[k]) {
          ++k;
          continue;
        }
        // A run takes in gaps of fewer than eight unneeded vertices: shading them costs
        // less than splitting the run (an eight-lane shader pays per group of eight).
        constexpr std::size_t kGap = 8;
        std::size_t last = k;
        for (std::size_t j = k + 1; j < count && j - k < kStep && j - last < kGap; ++j) {
          if (needed[j]) last = j;
        }
        const std::size_t run = last - k + 1;
        shader_.shade(first + k, run, shaded);
        rasterVertices(shaded, run, viewport_, setup_.layout, out + k);
        k += run;
      }
    });
  }

  std::size_t slotOf(std::uint32_t index) const {
    return vertexSlot(block_slot_.data(), kVertexBlockBits, contiguous_base_, index);
  }

  const RasterVertex& vertex(std::uint32_t index) const { return vertices_[slotOf(index)]; }

  void setupAndBin(const std::uint32_t* indices) {
    tbb::parallel_for(std::size_t(0), chunks_->count, [&](std::size_t c) {
      ChunkBins& chunk = (*chunks_)[c];
      chunk.setup_count = 0;
      chunk.bounds_pixels = 0;
      for (std::uint32_t tile : chunk.touched_tiles) {  // before resizing: the grid may differ
        if (tile < chunk.tile_lists.size()) chunk.tile_lists[tile].clear();
      }
      chunk.touched_tiles.clear();
      chunk.tile_lists.resize(grid_.count());
      // Triangles inside the frustum are set up eight at a time; one to be clipped first
      // lets those before it through, so binning stays in primitive order.
      SetupInput pending[8];
      int pending_count = 0;
      for (std::uint32_t t : chunk.survivors) {
        const std::uint32_t* tri = indices + 3 * std::size_t(t);
        SetupInput& next = pending[pending_count];
        bool inside = true;
        for (int k = 0; k < 3; ++k) {  // the compact CullVertex says whether it is inside
          const std::size_t slot = slotOf(tri[k]);
          const CullVertex& cull = cull_vertices_[slot];
          next.v[k] = &vertices_[slot];
          next.s[k] = snappedPosition(cull);
          inside = inside && !cull.flagged();
        }
        if (inside) {
          if (++pending_count == 8) setUpAndBinPending(pending, pending_count, chunk);
          continue;
        }
        setUpAndBinPending(pending, pending_count, chunk);
        clipAndSetUp(tri, chunk);
      }
      setUpAndBinPending(pending, pending_count, chunk);
    });
  }

  // Sets up the pending triangles into the chunk's next records and bins those accepted.
  void setUpAndBinPending(const SetupInput* pending, int& count, ChunkBins& chunk) {
    if (count == 0) return;
    const std::size_t base = chunk.setup_count;
    if (chunk.setups.size() < base + count) chunk.setups.resize(base + count);
    TriangleSetup* out[8];
    for (int k = 0; k < count; ++k) out[k] = &chunk.setups[base + k];
    // The next group's records, last read by a raster task (often on the other core):
    // asked for now so that its stores do not wait on them.
    const std::size_t ahead_end = std::min(chunk.setups.size(), base + count + 8);
    if (base + count < ahead_end) {
      const char* first = reinterpret_cast<const char*>(chunk.setups.data() + base + count);
      const char* last = reinterpret_cast<const char*>(chunk.setups.data() + ahead_end);
      for (const char* line = first; line < last; line += 64) __builtin_prefetch(line, 1);
    }
    const unsigned accepted = setupTriangles(setup_, pending, count, out);
    for (int k = 0; k < count; ++k) {
      if (!(accepted >> k & 1)) continue;
      // Culling kept only triangles setup accepts; should one be refused, close the gap.
      if (chunk.setup_count != base + k) chunk.setups[chunk.setup_count] = chunk.setups[base + k];
      bin(chunk.setups[chunk.setup_count], chunk);
    }
    count = 0;
  }

  // Primitive assembly of a triangle partly outside the frustum (those inside go to
  // setUpAndBinPending): trivially reject, or clip, then set up and bin the pieces.
  void clipAndSetUp(const std::uint32_t* tri, ChunkBins& chunk) {
    const RasterVertex& a = vertex(tri[0]);
    const RasterVertex& b = vertex(tri[1]);
    const RasterVertex& c = vertex(tri[2]);
    if (clipMask(a) & clipMask(b) & clipMask(c)) return;
    ClippedPolygon polygon;
    clipTriangle(a, b, c, viewport_, polygon);
    for (int i = 2; i < polygon.count; ++i) {
      emit(polygon.vertices[i - 1], polygon.vertices[i], polygon.vertices[0], c, chunk);
    }
  }

  void emit(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c,
            const RasterVertex& provoking, ChunkBins& chunk) {
    // Set up in place into the next record: a rejected triangle (only clipped pieces get
    // here and fail) leaves it to be overwritten. Fields a rejected or earlier triangle
    // left behind are never read (the layout is fixed per draw).
    if (chunk.setup_count == chunk.setups.size()) chunk.setups.emplace_back();
    TriangleSetup& setup = chunk.setups[chunk.setup_count];
    if (setupTriangle(setup_, a, b, c, provoking, setup)) bin(setup, chunk);
  }

  // Appends the set-up at chunk.setup_count to the lists of the tiles its bounds touch.
  void bin(const TriangleSetup& setup, ChunkBins& chunk) {
    const auto index = std::uint32_t(chunk.setup_count++);
    chunk.bounds_pixels += std::size_t(setup.x_max - setup.x_min + 1) * std::size_t(setup.y_max - setup.y_min + 1);
    for (int ty = setup.y_min / kTileSize; ty <= setup.y_max / kTileSize; ++ty) {
      for (int tx = setup.x_min / kTileSize; tx <= setup.x_max / kTileSize; ++tx) {
        const int tile = ty * grid_.columns + tx;
        std::vector<std::uint32_t>& list = chunk.tile_lists[tile];
        if (list.empty()) chunk.touched_tiles.push_back(std::uint32_t(tile));
        list.push_back(index);
      }
    }
  }

  void rasterizeTiles(const ChunkSet& chunks) {
    // Only the tiles some chunk binned a triangle to (a batch covers a small part of the
    // screen), in any order: each tile still takes the chunks in primitive order.
    std::vector<std::uint8_t> listed(grid_.count(), 0);
    std::vector<int> tiles;
    for (const ChunkBins& chunk : chunks) {
      for (std::uint32_t tile : chunk.touched_tiles) {
        if (!listed[tile]) tiles.push_back(int(tile));
        listed[tile] = 1;
      }
    }
    tbb::parallel_for(std::size_t(0), tiles.size(), [&](std::size_t i) {
      const int tile = tiles[i];
      // Every triangle binned here has bounds meeting the tile, so the tile's pending
      // clear is done once for all of them.
      const PreparedTile prepared = prepareTile(grid_.rect(tile, framebuffer_), framebuffer_);
      for (const ChunkBins& chunk : chunks) {
        const std::vector<std::uint32_t>& list = chunk.tile_lists[tile];
        for (std::size_t k = 0; k < list.size(); ++k) {  // all < setup_count
          // The set-up two triangles ahead, often written by the other core: its lines
          // arrive while this one is drawn (4k_262k -2 %, hd_262k -3 %, 2 threads).
          if (k + 2 < list.size()) {
            const char* next = reinterpret_cast<const char*>(&chunk.setups[list[k + 2]]);
            for (std::size_t line = 0; line < sizeof(TriangleSetup); line += 64) __builtin_prefetch(next + line);
          }
          rasterizeTriangle(chunk.setups[list[k]], fragment_, prepared);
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
  std::vector<RasterVertex>& vertices_;
  std::vector<CullVertex>& cull_vertices_;
  std::vector<std::uint8_t>& needed_;
  std::vector<std::uint32_t>& block_slot_;
  std::vector<std::uint32_t>& used_blocks_;
  ChunkSet (&chunk_sets_)[2];
  ChunkSet* chunks_ = nullptr;  // the set prepareBatch fills
  std::vector<BlockSpan> range_spans_;  // per index range
  std::int64_t contiguous_base_ = -1;    // CullInput::contiguous_base of the batch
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
    // When the front end dominates (dense meshes: small triangles, most culled), batch n + 1
    // is prepared while batch n rasterizes, so the raster tasks fill the threads the front
    // end's phases leave idle; when the raster stage dominates, running both at once
    // costs more in cache than it saves (4K: 18.9 -> 21.2 ms a frame), so the batch
    // rasterizes on its own. Either way batches rasterize one after another, in order,
    // and the bytes are the same.
    tbb::task_group rasterizing;
    double raster_seconds = 0.0;
    int set = 0;
    try {
      for (std::size_t first = 0; first < triangle_count; first += kBatchTriangles) {
        const std::size_t count = std::min(kBatchTriangles, triangle_count - first);
        const std::size_t raster_pixels = context.prepareBatch(indices + 3 * first, count, set, stats);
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
    framebuffer.resolveClears();  // tiles no triangle reached, on the draw's threads
    stats.raster_seconds = raster_seconds + secondsSince(start);
  });
  return stats;
}

}  // namespace ffraster
