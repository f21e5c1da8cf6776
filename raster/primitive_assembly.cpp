// Primitive assembly (cull, clip, set up and bin a batch's triangles): see
// primitive_assembly.h for the contract.
#include <raster/primitive_assembly.h>

#include <raster/clipping.h>
#include <raster/face_culling.h>
#include <raster/raster_vertex.h>
#include <raster/streaming_stores.h>

#include <tbb/parallel_for.h>

#include <algorithm>

namespace ffraster {

namespace {

// One chunk's set-up and binning: the triangles it keeps, pending groups of eight and the
// clipped ones, into its bins.
class ChunkAssembly {
 public:
  ChunkAssembly(const SetupContext& setup, const BatchVertices& vertices, const Viewport& viewport,
                const TileGrid& grid, ChunkBins& chunk, std::uint32_t first_triangle)
      : setup_(setup), vertices_(vertices), viewport_(viewport), grid_(grid), chunk_(chunk),
        first_triangle_(first_triangle), extras_(needsSetupExtras(setup.layout)) {}

  void run(const std::uint32_t* indices) {
    clearBins(chunk_, grid_, extras_);
    // Triangles inside the frustum are set up eight at a time; one to be clipped first
    // lets those before it through, so binning stays in primitive order.
    SetupInput pending[8];
    std::uint32_t pending_triangles[8];  // their index in the batch, for id.primitive
    int pending_count = 0;
    for (std::uint32_t t : chunk_.survivors) {
      const std::uint32_t* tri = indices + 3 * std::size_t(t);
      SetupInput& next = pending[pending_count];
      bool inside = true;
      for (int k = 0; k < 3; ++k) {  // the compact CullVertex says whether it is inside
        const std::size_t slot = vertices_.slotOf(tri[k]);
        const CullVertex& cull = vertices_.cullVertexAt(slot);
        next.v[k] = &vertices_.vertexAt(slot);
        __builtin_prefetch(next.v[k]);  // window and colour, read when the group is set up
        next.s[k] = snappedPosition(cull);
        inside = inside && !cull.flagged();
      }
      if (inside) {
        pending_triangles[pending_count] = t;
        if (++pending_count == 8) setUpAndBinPending(pending, pending_triangles, pending_count);
        continue;
      }
      setUpAndBinPending(pending, pending_triangles, pending_count);
      clipAndSetUp(tri, t);
    }
    setUpAndBinPending(pending, pending_triangles, pending_count);
    flushGroup();
    fenceStreamingStores();  // before the raster tasks (other threads) read the records
    // Growing `extras` past its reserve (clipped pieces) moved it: point each set-up at its
    // extras again once all are in. (Only then: the records were just streamed out, and a
    // store to them reads them back.)
    if (extras_moved_) {
      for (std::size_t i = 0; i < chunk_.setup_count; ++i) chunk_.setups[i].extras = &chunk_.extras[i];
    }
  }

 private:
  // Room for the extras of records [first, first + count) (setupTriangle writes them),
  // with a layout that has them: made for all of them before any pointer to them is
  // handed out, so that none is moved before set-up writes through it.
  void provideExtras(std::size_t first, std::size_t count) {
    if (!extras_ || chunk_.extras.size() >= first + count) return;
    const TriangleSetupExtras* before = chunk_.extras.data();
    chunk_.extras.resize(first + count);
    extras_moved_ = extras_moved_ || (first > 0 && chunk_.extras.data() != before);
  }
  TriangleSetupExtras* extrasOf(std::size_t record) { return extras_ ? &chunk_.extras[record] : nullptr; }

  // Sets up the pending triangles into the chunk's next records and bins those accepted.
  void setUpAndBinPending(const SetupInput* pending, const std::uint32_t* triangles, int& count) {
    if (count == 0) return;
    ChunkBins& chunk = chunk_;
    const std::size_t base = chunk.setup_count;
    if (chunk.setups.size() < base + count) chunk.setups.resize(base + count);
    provideExtras(base, std::size_t(count));
    TriangleSetup* group = groups_[current_];
    TriangleSetup* out[8];
    for (int k = 0; k < count; ++k) {
      group[k].extras = extrasOf(base + std::size_t(k));
      out[k] = &group[k];
    }
    const unsigned accepted = setupTriangles(setup_, pending, count, out);
    int kept = 0;
    for (int k = 0; k < count; ++k) {
      if (!(accepted >> k & 1)) continue;
      // Culling kept only triangles setup accepts; should one be refused, close the gap.
      if (kept != k) {
        group[kept] = group[k];
        if (extras_) {
          chunk.extras[base + kept] = chunk.extras[base + k];
          group[kept].extras = extrasOf(base + kept);
        }
      }
      if (setup_.layout.aovs) group[kept].primitive = first_triangle_ + triangles[k];
      ++kept;
    }
    for (int k = 0; k < kept; ++k) bin(group[k], chunk, grid_);
    // The group's records go out with the next group's set-up, by when their stores have
    // reached the cache: a copy right away waits for them (store forwarding fails for loads
    // wider than the stores).
    flushGroup();
    deferred_ = {base, kept, current_};
    current_ ^= 1;
    count = 0;
  }

  // The deferred group's records out in one streaming copy, a line a store where the CPU can.
  void flushGroup() {
    if (deferred_.count == 0) return;
    copyStreamingLines(&chunk_.setups[deferred_.first], groups_[deferred_.buffer],
                       std::size_t(deferred_.count) * sizeof(TriangleSetup));
    deferred_.count = 0;
  }

  // A triangle partly outside the frustum (those inside go to setUpAndBinPending):
  // trivially reject, or clip, then set up and bin the pieces.
  void clipAndSetUp(const std::uint32_t* tri, std::uint32_t triangle) {
    const RasterVertex& a = vertices_.vertex(tri[0]);
    const RasterVertex& b = vertices_.vertex(tri[1]);
    const RasterVertex& c = vertices_.vertex(tri[2]);
    if (clipMask(a) & clipMask(b) & clipMask(c)) return;
    ClippedPolygon polygon;
    clipTriangle(a, b, c, viewport_, polygon);
    for (int i = 2; i < polygon.count; ++i) {
      emit(polygon.vertices[i - 1], polygon.vertices[i], polygon.vertices[0], c, triangle);
    }
  }

  void emit(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c, const RasterVertex& provoking,
            std::uint32_t triangle) {
    // Set up in place into the next record: a rejected triangle (only clipped pieces get
    // here and fail) leaves it to be overwritten. Fields a rejected or earlier triangle
    // left behind are never read (the layout is fixed per draw).
    if (chunk_.setup_count == chunk_.setups.size()) chunk_.setups.emplace_back();
    provideExtras(chunk_.setup_count, 1);
    TriangleSetup& setup = chunk_.setups[chunk_.setup_count];
    setup.extras = extrasOf(chunk_.setup_count);
    if (!setupTriangle(setup_, a, b, c, provoking, setup)) return;
    if (setup_.layout.aovs) setup.primitive = first_triangle_ + triangle;  // every piece: its triangle's
    bin(setup, chunk_, grid_);
  }

  // A group's set-ups, written here in cache, then to the chunk's records with streaming
  // stores, so a frame's records (tens of megabytes) are not read for ownership first
  // (docs/performance.md, "Set-up records: 192 bytes, streamed"). Two
  // buffers: one group is copied out while the next is set up (flushGroup).
  TriangleSetup groups_[2][8];
  int current_ = 0;  // the group being set up
  struct {
    std::size_t first = 0;  // its first record
    int count = 0;          // none when 0
    int buffer = 0;
  } deferred_;              // the group set up before it, not yet copied out
  const SetupContext& setup_;
  const BatchVertices& vertices_;
  const Viewport& viewport_;
  const TileGrid& grid_;
  ChunkBins& chunk_;
  std::uint32_t first_triangle_;  // the batch's first triangle in the draw
  bool extras_;                   // the layout's set-ups have extras (chunk_.extras)
  bool extras_moved_ = false;     // chunk_.extras moved after pointers into it were handed out
};

}  // namespace

// Keeps, per chunk and in primitive order, the triangles that may produce fragments:
// inside the frustum and accepted by setup's position tests, or to be clipped. (A vertex's
// flag is set by whichever chunk gets there; the union does not depend on the order.)
void cullChunks(const SetupContext& setup, BatchVertices& vertices, const std::uint32_t* indices,
                std::size_t triangle_count, ChunkSet& chunks) {
  const std::size_t chunk_count = (triangle_count + kChunkTriangles - 1) / kChunkTriangles;
  chunks.use(chunk_count);
  const CullInput input = vertices.cullInput(indices);
  tbb::parallel_for(std::size_t(0), chunk_count, [&](std::size_t c) {
    ChunkBins& chunk = chunks[c];
    chunk.survivors.clear();
    const std::size_t end = std::min(triangle_count, (c + 1) * kChunkTriangles);
    cullTriangles(setup, input, c * kChunkTriangles, end, chunk.survivors);  // marks the survivors' vertices
  });
}

void setUpAndBinChunks(const SetupContext& setup, const BatchVertices& vertices, const Viewport& viewport,
                       const std::uint32_t* indices, const TileGrid& grid, ChunkSet& chunks,
                       std::size_t first_triangle) {
  tbb::parallel_for(std::size_t(0), chunks.count, [&](std::size_t c) {
    ChunkAssembly(setup, vertices, viewport, grid, chunks[c], std::uint32_t(first_triangle)).run(indices);
  });
}

}  // namespace ffraster
