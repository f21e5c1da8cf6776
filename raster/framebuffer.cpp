// Framebuffer: see framebuffer.h for the contract.
#include <raster/framebuffer.h>

#include <raster/fragment_output.h>
#include <raster/huge_pages.h>
#include <raster/streaming_stores.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace ffraster {

static_assert(std::is_nothrow_move_constructible_v<Framebuffer>,
              "containers of framebuffers must move them, not copy 16 MB when they grow");

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("framebuffer size must be positive");
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  color_.resize(pixels * 4);  // not written here: see the pending clear below
  depth_.resize(pixels);
  pending_.tiles.assign(std::size_t(tileColumns()) * tileRows(), kColorPending | kDepthPending);
  pending_.parts.store(kColorPending | kDepthPending, std::memory_order_release);  // to zero and kDepthMax
}

PixelRect Framebuffer::tileRect(int tile_x, int tile_y) const {
  return {tile_x * kTileSize, tile_y * kTileSize, std::min((tile_x + 1) * kTileSize, width_),
          std::min((tile_y + 1) * kTileSize, height_)};
}

// Records the values and marks every tile: the pixels are written by prepareRect, loadTile
// (into the tile's buffer) or resolveClears, whichever reaches a tile first.
// A clear still pending is dropped, not resolved: every tile takes the new values.
void Framebuffer::clear(const glm::vec4& clear_color) {
  const std::uint8_t rgba[4] = {colorToUnorm8(clear_color.r), colorToUnorm8(clear_color.g),
                                colorToUnorm8(clear_color.b), colorToUnorm8(clear_color.a)};
  std::copy(rgba, rgba + 4, clear_rgba_);
  std::fill(pending_.tiles.begin(), pending_.tiles.end(), std::uint8_t(kColorPending | kDepthPending));
  pending_.parts.store(kColorPending | kDepthPending, std::memory_order_release);
}

// The tiles meeting `rect` (one tile for the pipeline's calls), each cleared once, with
// cached stores: the raster stage draws into the tile's planes right after (with AOVs, or
// through the per-triangle entry points; other draws go through loadTile).
void Framebuffer::clearPendingTiles(const PixelRect& rect) {
  for (int ty = rect.y0 >> kTileBits; ty <= (rect.y1 - 1) >> kTileBits; ++ty) {
    for (int tx = rect.x0 >> kTileBits; tx <= (rect.x1 - 1) >> kTileBits; ++tx) {
      std::uint8_t& pending = pendingFlag(tx, ty);
      if (!pending) continue;
      const PixelRect r = tileRect(tx, ty);
      clearSpan(r.x0, r.x1, r.y0, r.y1, pending, false);
      pending = 0;
    }
  }
}

namespace {

// `count` copies of the 4 bytes `value` from `out`. Streaming: with non-temporal stores
// for spans no draw is about to read (no read-for-ownership, no cache pollution); the
// caller fences before anyone else reads them.
void fill4(std::uint8_t* out, std::size_t count, const std::uint8_t (&value)[4], bool streaming) {
  std::uint32_t word;
  std::memcpy(&word, value, 4);
  if (streaming) {
    fillStreaming4(out, count, word);
    return;
  }
  for (std::size_t i = 0; i < count; ++i) std::memcpy(out + 4 * i, &word, 4);
}

}  // namespace

// `count` pixels of colour (RGBA8) or depth (uint32) take the clear value.
void Framebuffer::clearColorPixels(std::uint8_t* color, std::size_t count, bool streaming) const {
  fill4(color, count, clear_rgba_, streaming);
}
void Framebuffer::clearDepthPixels(std::uint32_t* depth, std::size_t count, bool streaming) const {
  std::uint8_t depth_bytes[4];
  std::memcpy(depth_bytes, &kDepthMax, 4);
  fill4(reinterpret_cast<std::uint8_t*>(depth), count, depth_bytes, streaming);
}

void Framebuffer::clearSpan(int x0, int x1, int y0, int y1, std::uint8_t parts, bool streaming) const {
  const std::size_t n = std::size_t(x1 - x0);
  for (int y = y0; y < y1; ++y) {
    const std::size_t first = std::size_t(y) * width_ + x0;
    if (parts & kColorPending) {
      clearColorPixels(color_.data() + 4 * first, n, streaming);
      if (has_aovs_) clearAovSpan(first, n);
    }
    if (parts & kDepthPending) clearDepthPixels(depth_.data() + first, n, streaming);
  }
}

void Framebuffer::clearAovSpan(std::size_t first, std::size_t count) const {
  std::fill_n(aovs_.eye_normal.data() + first, count, glm::vec3(0.0f));
  std::fill_n(aovs_.eye_position.data() + first, count, glm::vec3(0.0f));
  std::fill_n(aovs_.uv.data() + first, count, glm::vec2(0.0f));
  std::fill_n(aovs_.object_id.data() + first, count, 0u);
  std::fill_n(aovs_.primitive_id.data() + first, count, 0u);
}

// The tile's pending flag stays set until storeTile: until then the planes do not hold
// the tile's clear, and an accessor resolving meanwhile must still clear them. Colour and
// depth are pending apart (a draw's end resolves only the colour).
RasterTarget Framebuffer::loadTile(const PixelRect& rect, TileBuffer& buffer) {
  assert(rect.x0 % kTileSize == 0 && rect.y0 % kTileSize == 0 && rect.x1 - rect.x0 <= kTileSize &&
         rect.y1 - rect.y0 <= kTileSize);
  const std::uint8_t pending =
      pending_.parts.load(std::memory_order_relaxed) ? pendingFlag(rect.x0 >> kTileBits, rect.y0 >> kTileBits) : 0;
  const RasterTarget target{reinterpret_cast<std::uint8_t*>(buffer.color.data()), buffer.depth.data(), nullptr,
                            kTileSize, rect.x0, rect.y0, true};
  const std::uint32_t clear_depth = tileDepthFromUnorm24(kDepthMax);
  const std::size_t n = std::size_t(rect.x1 - rect.x0);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t first = std::size_t(y) * width_ + rect.x0;
    if (pending & kColorPending) {
      clearColorPixels(target.colorRow(y), n, false);
    } else {
      std::memcpy(target.colorRow(y), color_.data() + 4 * first, 4 * n);
    }
    if (pending & kDepthPending) {
      std::fill_n(target.depthRow(y), n, clear_depth);
    } else {
      loadTileDepth(target.depthRow(y), depth_.data() + first, n);
    }
  }
  return target;
}

void Framebuffer::storeTile(const PixelRect& rect, const TileBuffer& buffer) {
  const std::size_t n = std::size_t(rect.x1 - rect.x0);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t first = std::size_t(y) * width_ + rect.x0, at = std::size_t(y - rect.y0) * kTileSize;
    copyStreaming(color_.data() + 4 * first, buffer.color.data() + at, 4 * n);
    storeTileDepth(depth_.data() + first, buffer.depth.data() + at, n);
  }
  fenceStreamingStores();  // before the tile's task ends
  std::uint8_t& pending = pendingFlag(rect.x0 >> kTileBits, rect.y0 >> kTileBits);
  if (pending) pending = 0;  // written only when set: the flags of neighbouring tiles share a line
}

// `parts` of every tile that has them pending, with streaming stores (no draw is about to
// read them).
void Framebuffer::resolve(std::uint8_t parts) const {
  if (!(pending_.parts.load(std::memory_order_acquire) & parts)) return;
  std::lock_guard<std::mutex> lock(pending_.resolving);
  if (!(pending_.parts.load(std::memory_order_relaxed) & parts)) return;
  const int columns = tileColumns();
  // Isolated: a thread waiting here must not pick up an outer task that reads this
  // framebuffer and would block on the lock it holds.
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(0, tileRows(), [&](int ty) {
      // Runs of tiles with the same parts to clear, cleared row by row as one long span.
      std::uint8_t* pending = &pending_.tiles[std::size_t(ty) * columns];
      for (int tx = 0; tx < columns;) {
        const std::uint8_t run_parts = pending[tx] & parts;
        if (!run_parts) {
          ++tx;
          continue;
        }
        int end = tx;
        for (; end < columns && (pending[end] & parts) == run_parts; ++end) pending[end] &= std::uint8_t(~parts);
        const PixelRect first = tileRect(tx, ty), last = tileRect(end - 1, ty);
        clearSpan(first.x0, last.x1, first.y0, first.y1, run_parts, true);
        tx = end;
      }
      fenceStreamingStores();  // before the draw returns
    });
  });
  pending_.parts.fetch_and(std::uint8_t(~parts), std::memory_order_release);
}

// Tiles with their colour pending get their zero AOVs with its clear; the others get them
// here.
void Framebuffer::enableAovs() {
  if (has_aovs_) return;
  const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
  aovs_.eye_normal.resize(pixels);
  aovs_.eye_position.resize(pixels);
  aovs_.uv.resize(pixels);
  aovs_.object_id.resize(pixels);
  aovs_.primitive_id.resize(pixels);
  has_aovs_ = true;
  for (int ty = 0; ty < tileRows(); ++ty) {
    for (int tx = 0; tx < tileColumns(); ++tx) {
      if (pendingFlag(tx, ty) & kColorPending) continue;
      const PixelRect r = tileRect(tx, ty);
      for (int y = r.y0; y < r.y1; ++y) clearAovSpan(std::size_t(y) * width_ + r.x0, std::size_t(r.x1 - r.x0));
    }
  }
}

std::uint64_t Framebuffer::bytesNeeded(int width, int height, bool with_aovs) {
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  const std::uint64_t per_pixel = 4 + 4 + (with_aovs ? sizeof(glm::vec3) * 2 + sizeof(glm::vec2) + 2 * sizeof(std::uint32_t) : 0);
  return pixels * per_pixel;
}

}  // namespace ffraster
