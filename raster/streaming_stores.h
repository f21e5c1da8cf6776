// Streaming stores: writes to memory that no one reads soon, with the CPU's non-temporal
// stores, so that the destination lines are not read for ownership first and do not fill
// this core's caches (docs/performance.md, "Tiles and tile buffers").
//
// Contract (raster/streaming_stores.cpp, written once with Highway, one dispatch a call):
// - copyStreaming copies `bytes` from `in` to `out`, any alignment: the part of `out` from
//   its first vector boundary to its last streams, the ends are plain stores.
// - copyStreamingLines copies whole cache lines (`bytes` a multiple of 64, `out` 64-byte
//   aligned) with the widest stores the CPU streams, up to one a line, so that a line's
//   write-combining buffer fills with one instruction.
// - fillStreaming4 writes `count` copies of the 4-byte `word` from `out` (4-byte aligned).
// - storeTruncatedStreaming writes out[i] = int32(float with the bits in[i]), truncated,
//   for `count` values (4-byte aligned): it decodes a tile buffer's depth
//   (unorm24FromTileDepth, raster/tile_buffer.h).
// The stores are weakly ordered: the writing thread calls fenceStreamingStores before
// another thread may read them (a task's end, a lock's release), and reads back its own
// stores in program order as usual. Where the CPU has no streaming store, they are plain.
#ifndef FFRASTER_RASTER_STREAMING_STORES_H
#define FFRASTER_RASTER_STREAMING_STORES_H

#include <cstddef>
#include <cstdint>

namespace ffraster {

void copyStreaming(void* out, const void* in, std::size_t bytes);
void copyStreamingLines(void* out, const void* in, std::size_t bytes);
void fillStreaming4(void* out, std::size_t count, std::uint32_t word);
void storeTruncatedStreaming(std::uint32_t* out, const std::uint32_t* in, std::size_t count);
void fenceStreamingStores();

}  // namespace ffraster

#endif  // FFRASTER_RASTER_STREAMING_STORES_H
