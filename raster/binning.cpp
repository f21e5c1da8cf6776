// Binning (set-ups sorted to tiles, and the tile pass): see binning.h for the contract.
#include <raster/binning.h>

#include <tbb/parallel_for.h>

namespace ffraster {

void clearBins(ChunkBins& chunk, const TileGrid& grid) {
  chunk.setup_count = 0;
  chunk.bounds_pixels = 0;
  for (std::uint32_t tile : chunk.touched_tiles) {  // before resizing: the grid may differ
    if (tile < chunk.tile_lists.size()) chunk.tile_lists[tile].clear();
  }
  chunk.touched_tiles.clear();
  chunk.tile_lists.resize(grid.count());
  // Room for every survivor (and a group of eight past it) at once, not grown by doubling.
  chunk.setups.reserve(chunk.survivors.size() + 8);
}

void rasterizeBinnedTiles(const ChunkSet& chunks, const TileGrid& grid, const FragmentState& fragment,
                          Framebuffer& framebuffer) {
  // Only the tiles some chunk binned a triangle to (a batch covers a small part of the
  // screen), in any order: each tile still takes the chunks in primitive order.
  std::vector<std::uint8_t> listed(grid.count(), 0);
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
    const PreparedTile prepared = prepareTile(grid.rect(tile, framebuffer), framebuffer);
    for (const ChunkBins& chunk : chunks) {
      const std::vector<std::uint32_t>& list = chunk.tile_lists[tile];  // all < setup_count
      rasterizeTriangles(chunk.setups.data(), list.data(), list.size(), fragment, prepared);
    }
  });
}

}  // namespace ffraster
