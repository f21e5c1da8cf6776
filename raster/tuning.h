// The pipeline's tuning constants, in one place, each with the reason for its value.
//
// Contract: none of these changes a byte of the output. Batches and chunks are cut at
// fixed triangle counts, never by the number of threads, and tiles receive their
// triangles in primitive order for any value here; only speed and memory move. Where a
// measurement decided a value, docs/performance.md has it under the section named.
#ifndef FFRASTER_RASTER_TUNING_H
#define FFRASTER_RASTER_TUNING_H

#include <cstddef>

namespace ffraster {

// Triangles per batch. A batch rasterizes each of its tiles once, through a tile buffer (a
// tile's pixels read in, unless its clear is pending, and written back); fewer, larger
// batches read and write the framebuffer less, and 2^18 makes the 262k bench meshes one
// batch. The price is two chunk sets of set-ups alive at once ("Batches and chunks").
inline constexpr std::size_t kBatchTriangles = std::size_t(1) << 18;

// A batch's raster stage overlaps the next batch's front end when its set-ups' bounds hold
// fewer pixels than this per triangle (the front end dominates); otherwise running both at
// once costs more in cache than it saves ("Batches and chunks").
inline constexpr std::size_t kOverlapBelowPixelsPerTriangle = 4;

// The set-up and binning unit. A tile reads one list per chunk that binned to it: 4096
// rather than 1024 makes a quarter as many, each a likely miss; 8192 was within the spread
// and 4096 keeps 64 chunks a batch for set-up's parallel loop ("Batches and chunks").
inline constexpr std::size_t kChunkTriangles = std::size_t(1) << 12;

// Tiles of 128 x 128 pixels: the unit of the raster stage's parallel work, of deferred
// clears and of the tile buffers (128 KiB of colour and depth, in a core's L2); 64 and 256
// were slower ("Tiles and tile buffers").
inline constexpr int kTileBits = 7;

// Vertices are marked and shaded in blocks of 2^8 indices: a block is the unit a batch
// references and shades, small enough that a batch of a torus touches few it does not need.
inline constexpr int kVertexBlockBits = 8;

// Indices marked per task: fixed ranges, so the work split never depends on the threads
// (nor does the marked set, a union).
inline constexpr std::size_t kMarkingRange = 3 * 1024;

// One or two vertices cost less one at a time than as a padded group of eight lanes, whose
// dependency chain then has nothing to overlap with.
inline constexpr std::size_t kShortestLaneRun = 3;

// Culling tests the samples of a triangle whose bounds hold at most this many pixels
// (dense meshes: most triangles are about a pixel), so one that covers none is dropped
// before its vertices are lit; larger ones are left to the rasterizer.
inline constexpr int kSmallBoundsSamples = 16;

// How far ahead in a tile's lists set-ups are prefetched. They are often written by the
// other core, or long enough ago to have left its caches; dense meshes' pixel-sized
// triangles take a fraction of a miss's latency each (hd_4m raster 25.3 ms two ahead,
// 23.5 six, 21.7 ten; the 262k scenes within the spread).
inline constexpr int kPrefetchAhead = 8;

// How many lists past the prefetch cursor's have their index arrays asked for.
inline constexpr int kListsAhead = 3;

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TUNING_H
