// Streaming stores: copies to memory that no one reads soon, with non-temporal stores
// where the CPU has them (x86: SSE2 and up), plain copies elsewhere.
//
// Contract: copyStreaming16 copies `bytes` (a multiple of 16) from `in` to `out`, `out`
// 16-byte aligned, without reading the destination lines for ownership first and without
// keeping them in this core's caches. copyStreamingLines does the same for whole cache
// lines (`bytes` a multiple of 64, `out` 64-byte aligned) with the CPU's widest
// non-temporal stores, up to one a line, so that a line's write-combining buffer fills
// with one instruction (raster/streaming_stores.cpp, Highway; one dispatch a call, so for
// a run of lines). The stores are weakly ordered: the writing thread calls
// fenceStreamingStores before another thread may read them (a task's end, a lock's
// release), and reads back its own stores in program order as usual.
#ifndef FFRASTER_RASTER_STREAMING_STORES_H
#define FFRASTER_RASTER_STREAMING_STORES_H

#include <cstddef>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ffraster {

inline void copyStreaming16(void* out, const void* in, std::size_t bytes) {
#if defined(__SSE2__)
  auto* to = static_cast<__m128i*>(out);
  const auto* from = static_cast<const __m128i*>(in);
  for (std::size_t i = 0; i < bytes / 16; ++i) _mm_stream_si128(to + i, _mm_loadu_si128(from + i));
#else
  std::memcpy(out, in, bytes);
#endif
}

void copyStreamingLines(void* out, const void* in, std::size_t bytes);

inline void fenceStreamingStores() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_STREAMING_STORES_H
