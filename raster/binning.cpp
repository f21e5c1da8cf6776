// Binning (set-ups sorted to tiles, and the tile pass): see binning.h for the contract.
#include <raster/binning.h>

#include <tbb/parallel_for.h>

namespace ffraster {

void clearBins(ChunkBins& chunk, const TileGrid& grid, bool extras) {
  chunk.setup_count = 0;
  chunk.bounds_pixels = 0;
  for (std::uint32_t tile : chunk.touched_tiles) {  // before resizing: the grid may differ
    if (tile < chunk.tile_lists.size()) chunk.tile_lists[tile].clear();
  }
  chunk.touched_tiles.clear();
  chunk.tile_lists.resize(grid.count());
  // Room for every survivor (and a group of eight past it) at once, not grown by doubling.
  chunk.setups.reserve(chunk.survivors.size() + 8);
  if (extras) chunk.extras.reserve(chunk.survivors.size() + 8);
}

void indexTileLists(ChunkSet& chunks, const TileGrid& grid) {
  // Counted per tile, then filled chunk by chunk, so each tile's lists are in chunk order.
  std::vector<std::uint32_t>& slot = chunks.next_list;  // per tile: where its next list goes
  slot.assign(std::size_t(grid.count()) + 1, 0);
  for (const ChunkBins& chunk : chunks) {
    for (std::uint32_t tile : chunk.touched_tiles) ++slot[tile + 1];
  }
  chunks.tiles.clear();
  chunks.list_begin.clear();
  for (int tile = 0; tile < grid.count(); ++tile) {  // slot[tile] is now where its lists begin
    if (slot[tile + 1] != 0) {
      chunks.tiles.push_back(std::uint32_t(tile));
      chunks.list_begin.push_back(slot[tile]);
    }
    slot[tile + 1] += slot[tile];
  }
  chunks.list_begin.push_back(slot[grid.count()]);
  chunks.lists.resize(slot[grid.count()]);
  for (const ChunkBins& chunk : chunks) {
    for (std::uint32_t tile : chunk.touched_tiles) {
      const std::vector<std::uint32_t>& list = chunk.tile_lists[tile];
      chunks.lists[slot[tile]++] = {chunk.setups.data(), list.data(), list.size()};
    }
  }
}

void rasterizeBinnedTiles(const ChunkSet& chunks, const TileGrid& grid, const FragmentState& fragment,
                          Framebuffer& framebuffer, TileBuffers& tile_buffers) {
  // Only the tiles some chunk binned a triangle to (a batch covers a small part of the
  // screen), in any order: each tile still takes the chunks in primitive order.
  tbb::parallel_for(std::size_t(0), chunks.tiles.size(), [&](std::size_t i) {
    const PixelRect rect = grid.rect(int(chunks.tiles[i]), framebuffer);
    const TriangleList* lists = chunks.lists.data() + chunks.list_begin[i];
    const std::size_t list_count = chunks.list_begin[i + 1] - chunks.list_begin[i];
    if (framebuffer.hasAovs()) {  // every triangle here meets the tile: its clear is done once
      rasterizeTriangleLists(lists, list_count, fragment, prepareTile(rect, framebuffer));
      return;
    }
    TileBuffer& buffer = tile_buffers.local();
    rasterizeTriangleLists(lists, list_count, fragment, PreparedTile{rect, framebuffer.loadTile(rect, buffer)});
    framebuffer.storeTile(rect, buffer);
  });
}

}  // namespace ffraster
