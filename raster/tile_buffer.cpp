// Tile buffers: see tile_buffer.h for the contract.
#include <raster/tile_buffer.h>

#include <raster/streaming_stores.h>

namespace ffraster {

// A loop the compiler vectorises.
void loadTileDepth(std::uint32_t* out, const std::uint32_t* in, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) out[i] = tileDepthFromUnorm24(in[i]);
}

// unorm24FromTileDepth is a truncating conversion of an integral float.
void storeTileDepth(std::uint32_t* out, const std::uint32_t* in, std::size_t count) {
  storeTruncatedStreaming(out, in, count);
}

}  // namespace ffraster
