// Framebuffer: see framebuffer.h for the contract.
#include <raster/framebuffer.h>

#include <raster/fragment_output.h>
#include <raster/huge_pages.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ffraster {

static_assert(std::is_nothrow_move_constructible_v<Framebuffer>,
              "containers of framebuffers must move them, not copy 16 MB when they grow");

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("framebuffer size must be positive");
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  color_.resize(pixels * 4);  // not written here: see the pending clear below
  depth_.resize(pixels);
  pending_.tiles.assign(std::size_t(tileColumns()) * tileRows(), 1);
  pending_.any.store(true, std::memory_order_release);  // to clear_rgba_ (zero) and kDepthMax
}

PixelRect Framebuffer::tileRect(int tile_x, int tile_y) const {
  return {tile_x * kTileSize, tile_y * kTileSize, std::min((tile_x + 1) * kTileSize, width_),
          std::min((tile_y + 1) * kTileSize, height_)};
}

// Records the values and marks every tile: the pixels are written by prepareRect or
// resolveClears, whichever reaches a tile first.
// A clear still pending is dropped, not resolved: every tile takes the new values.
void Framebuffer::clear(const glm::vec4& clear_color) {
  const std::uint8_t rgba[4] = {colorToUnorm8(clear_color.r), colorToUnorm8(clear_color.g),
                                colorToUnorm8(clear_color.b), colorToUnorm8(clear_color.a)};
  std::copy(rgba, rgba + 4, clear_rgba_);
  std::fill(pending_.tiles.begin(), pending_.tiles.end(), std::uint8_t(1));
  pending_.any.store(true, std::memory_order_release);
}

// The tiles meeting `rect` (one tile for the pipeline's calls), each cleared once.
void Framebuffer::clearPendingTiles(const PixelRect& rect) {
  const int columns = tileColumns();
  for (int ty = rect.y0 >> kTileBits; ty <= (rect.y1 - 1) >> kTileBits; ++ty) {
    for (int tx = rect.x0 >> kTileBits; tx <= (rect.x1 - 1) >> kTileBits; ++tx) {
      std::uint8_t& pending = pending_.tiles[std::size_t(ty) * columns + tx];
      if (!pending) continue;
      clearTile(tx, ty);
      pending = 0;
    }
  }
}

namespace {

// `count` copies of the 4 bytes `value` from `out`. Streaming: with non-temporal stores
// for spans no draw is about to read (no read-for-ownership, no cache pollution); the
// caller fences before anyone else reads them.
void fill4(std::uint8_t* out, std::size_t count, const std::uint8_t (&value)[4], bool streaming) {
  std::size_t i = 0;
#if defined(__SSE2__)
  if (streaming) {
    for (; i < count && (reinterpret_cast<std::uintptr_t>(out + 4 * i) & 15) != 0; ++i) {
      std::memcpy(out + 4 * i, value, 4);
    }
    std::int32_t word;
    std::memcpy(&word, value, 4);
    const __m128i v = _mm_set1_epi32(word);
    for (; i + 4 <= count; i += 4) _mm_stream_si128(reinterpret_cast<__m128i*>(out + 4 * i), v);
  }
#else
  (void)streaming;
#endif
  for (; i < count; ++i) std::memcpy(out + 4 * i, value, 4);
}

// in[0, count) to out, with streaming stores (see fill4); the caller fences.
void copyStreaming(std::uint32_t* out, const std::uint32_t* in, std::size_t count) {
  std::size_t i = 0;
#if defined(__SSE2__)
  for (; i < count && (reinterpret_cast<std::uintptr_t>(out + i) & 15) != 0; ++i) out[i] = in[i];
  for (; i + 4 <= count; i += 4) {
    _mm_stream_si128(reinterpret_cast<__m128i*>(out + i), _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i)));
  }
#endif
  std::copy(in + i, in + count, out + i);
}

}  // namespace

// Pixels [x0, x1) of rows [y0, y1) take the clear values.
void Framebuffer::clearSpan(int x0, int x1, int y0, int y1, bool streaming) const {
  std::uint8_t depth_bytes[4];
  std::memcpy(depth_bytes, &kDepthMax, 4);
  const std::size_t n = std::size_t(x1 - x0);
  for (int y = y0; y < y1; ++y) {
    const std::size_t first = std::size_t(y) * width_ + x0;
    fill4(color_.data() + 4 * first, n, clear_rgba_, streaming);
    fill4(reinterpret_cast<std::uint8_t*>(depth_.data() + first), n, depth_bytes, streaming);
    if (has_aovs_) clearAovSpan(first, n);
  }
}

void Framebuffer::clearAovSpan(std::size_t first, std::size_t count) const {
  std::fill_n(aovs_.eye_normal.data() + first, count, glm::vec3(0.0f));
  std::fill_n(aovs_.eye_position.data() + first, count, glm::vec3(0.0f));
  std::fill_n(aovs_.uv.data() + first, count, glm::vec2(0.0f));
  std::fill_n(aovs_.object_id.data() + first, count, 0u);
  std::fill_n(aovs_.primitive_id.data() + first, count, 0u);
}

RasterTarget Framebuffer::loadTile(const PixelRect& rect, TileBuffer& buffer) {
  std::uint8_t& pending = pending_.tiles[std::size_t(rect.y0 >> kTileBits) * tileColumns() + (rect.x0 >> kTileBits)];
  const bool clearing = pending_.any.load(std::memory_order_relaxed) && pending != 0;
  pending = 0;
  const RasterTarget target{reinterpret_cast<std::uint8_t*>(buffer.color.data()), buffer.depth.data(), nullptr,
                            kTileSize, rect.x0, rect.y0};
  std::uint32_t clear_word;
  std::memcpy(&clear_word, clear_rgba_, 4);
  const std::size_t n = std::size_t(rect.x1 - rect.x0);
  for (int y = rect.y0; y < rect.y1; ++y) {
    auto* color = reinterpret_cast<std::uint32_t*>(target.colorRow(y));
    const std::size_t first = std::size_t(y) * width_ + rect.x0;
    if (clearing) {
      std::fill_n(color, n, clear_word);
      std::fill_n(target.depthRow(y), n, kDepthMax);
    } else {
      std::memcpy(color, color_.data() + 4 * first, 4 * n);
      std::memcpy(target.depthRow(y), depth_.data() + first, 4 * n);
    }
  }
  return target;
}

void Framebuffer::storeTile(const PixelRect& rect, const TileBuffer& buffer) {
  const std::size_t n = std::size_t(rect.x1 - rect.x0);
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t first = std::size_t(y) * width_ + rect.x0, at = std::size_t(y - rect.y0) * kTileSize;
    copyStreaming(reinterpret_cast<std::uint32_t*>(color_.data() + 4 * first), buffer.color.data() + at, n);
    copyStreaming(depth_.data() + first, buffer.depth.data() + at, n);
  }
#if defined(__SSE2__)
  _mm_sfence();  // the streaming stores are visible before the tile's task ends
#endif
}

// Cached stores: the raster stage draws into the tile right after.
void Framebuffer::clearTile(int tile_x, int tile_y) const {
  const PixelRect r = tileRect(tile_x, tile_y);
  clearSpan(r.x0, r.x1, r.y0, r.y1, false);
}

void Framebuffer::resolveClears() const {
  if (!pending_.any.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(pending_.resolving);
  if (!pending_.any.load(std::memory_order_relaxed)) return;
  const int columns = tileColumns();
  // Isolated: a thread waiting here must not pick up an outer task that reads this
  // framebuffer and would block on the lock it holds.
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(0, tileRows(), [&](int ty) {
      // Runs of pending tiles in the row, cleared row by row as one long span.
      std::uint8_t* pending = &pending_.tiles[std::size_t(ty) * columns];
      for (int tx = 0; tx < columns;) {
        if (!pending[tx]) {
          ++tx;
          continue;
        }
        int end = tx;
        while (end < columns && pending[end]) pending[end++] = 0;
        const PixelRect first = tileRect(tx, ty), last = tileRect(end - 1, ty);
        clearSpan(first.x0, last.x1, first.y0, first.y1, true);
        tx = end;
      }
#if defined(__SSE2__)
      _mm_sfence();  // the streaming stores are visible before the draw returns
#endif
    });
  });
  pending_.any.store(false, std::memory_order_release);
}

// Pending tiles get their zero AOVs with their clear; the tiles already drawn or cleared
// get them here.
void Framebuffer::enableAovs() {
  if (has_aovs_) return;
  const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
  aovs_.eye_normal.resize(pixels);
  aovs_.eye_position.resize(pixels);
  aovs_.uv.resize(pixels);
  aovs_.object_id.resize(pixels);
  aovs_.primitive_id.resize(pixels);
  has_aovs_ = true;
  const int columns = tileColumns();
  for (int ty = 0; ty < tileRows(); ++ty) {
    for (int tx = 0; tx < columns; ++tx) {
      if (pending_.tiles[std::size_t(ty) * columns + tx]) continue;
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
