// Binning: a batch's set-up triangles sorted to the screen tiles their bounds touch, in
// primitive order, and the tile pass that rasterizes them (llvmpipe's lp_setup bins and
// lp_rast tasks, one chunk list per tile).
//
// Contract: a batch is cut into chunks of kChunkTriangles triangles, each with its own
// ChunkBins, so chunks are set up and binned in parallel. bin() appends a set-up (the
// chunk's next record) to the list of every tile its pixel bounds touch; within a chunk
// the lists are in the order bin() was called. Once every chunk is binned,
// indexTileLists() lists, per tile, its chunks' non-empty lists in chunk order.
// rasterizeBinnedTiles() rasterizes every tile some chunk binned to, tiles in parallel and
// in any order, each taking its lists in that order and each list in order, so every
// pixel sees its triangles in primitive order and the bytes do not depend on the threads.
// Without AOVs a tile is drawn in its thread's tile buffer (Framebuffer::loadTile) and
// written back after its last triangle of the batch.
#ifndef FFRASTER_RASTER_BINNING_H
#define FFRASTER_RASTER_BINNING_H

#include <raster/framebuffer.h>
#include <raster/huge_pages.h>
#include <raster/rasterizer.h>
#include <raster/triangle_setup.h>
#include <raster/tuning.h>

#include <tbb/enumerable_thread_specific.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ffraster {

// What setup produced for one chunk of triangles, binned to tiles in primitive order.
struct ChunkBins {
  // setups[0, setup_count) are this batch's; entries beyond are capacity kept for reuse
  // (no zero-initialisation per triangle: groups of eight are set up in cache and
  // written here with streaming stores, clipped pieces in place). Huge-page backed
  // (raster/huge_pages.h): a frame's set-ups take tens of megabytes.
  HugePageVector<TriangleSetup> setups;
  // extras[i] is setups[i]'s (its extras pointer, once the chunk's set-up is done), for
  // layouts that needsSetupExtras.
  HugePageVector<TriangleSetupExtras> extras;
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
  // The tile index (indexTileLists): the tiles some chunk binned to, ascending, and for
  // tiles[i] its chunks' lists in chunk order, lists[list_begin[i], list_begin[i + 1]).
  // The tile pass reads only these, not every chunk's list of every tile.
  std::vector<std::uint32_t> tiles;
  std::vector<std::uint32_t> list_begin;
  std::vector<TriangleList> lists;
  std::vector<std::uint32_t> next_list;  // indexTileLists' per-tile cursor (capacity kept)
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

// Empties a chunk's bins for a new batch on `grid` (keeping their capacity) and makes room
// for the set-ups of its survivors (and their extras, with `extras`).
void clearBins(ChunkBins& chunk, const TileGrid& grid, bool extras);

// Appends the set-up at chunk.setup_count to the lists of the tiles its bounds touch.
inline void bin(const TriangleSetup& setup, ChunkBins& chunk, const TileGrid& grid) {
  const auto index = std::uint32_t(chunk.setup_count++);
  chunk.bounds_pixels += std::size_t(setup.x_max - setup.x_min + 1) * std::size_t(setup.y_max - setup.y_min + 1);
  for (int ty = setup.y_min / kTileSize; ty <= setup.y_max / kTileSize; ++ty) {
    for (int tx = setup.x_min / kTileSize; tx <= setup.x_max / kTileSize; ++tx) {
      const int tile = ty * grid.columns + tx;
      std::vector<std::uint32_t>& list = chunk.tile_lists[tile];
      if (list.empty()) chunk.touched_tiles.push_back(std::uint32_t(tile));
      list.push_back(index);
    }
  }
}

// Builds chunks' tile index from their bins (after every chunk is binned).
void indexTileLists(ChunkSet& chunks, const TileGrid& grid);

// Each raster thread's tile buffer, kept from batch to batch and draw to draw.
using TileBuffers = tbb::enumerable_thread_specific<TileBuffer>;

// Rasterizes an indexed chunk set's tiles; without AOVs each in its thread's tile buffer
// (Framebuffer::loadTile), with them in the framebuffer's planes.
void rasterizeBinnedTiles(const ChunkSet& chunks, const TileGrid& grid, const FragmentState& fragment,
                          Framebuffer& framebuffer, TileBuffers& tile_buffers);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_BINNING_H
