// Streaming stores, written once with Highway: see streaming_stores.h for the contract.
//
// On Highway's native targets hn::Stream is the CPU's streaming store (AVX2 and AVX-512
// movnt, SVE's stnt1; NEON has none and stores plainly). Highway's emulated targets (EMU128 and
// SCALAR: an x86 CPU without AVX2, or the portable build) implement Stream as a plain
// store, so there the 16-byte SSE2 streaming store is used where the compiler targets it:
// this file is the one place in raster/ that names an intrinsic.
#include <raster/streaming_stores.h>

#include <algorithm>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/streaming_stores.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One vector's worth of streaming stores at `to` (aligned to vectorBytes()): a copy, a
// fill with one word, and the truncating conversion of float bits to int32.
#if HWY_TARGET == HWY_EMU128 || HWY_TARGET == HWY_SCALAR
// 16 bytes at a time on the emulated targets: SSE2 where there is SSE2, plain elsewhere.
std::size_t vectorBytes() { return 16; }

#if defined(__SSE2__)
__m128i load16(const std::uint8_t* from) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(from)); }
void stream16(std::uint8_t* to, __m128i v) { _mm_stream_si128(reinterpret_cast<__m128i*>(to), v); }
void streamCopy(std::uint8_t* to, const std::uint8_t* from) { stream16(to, load16(from)); }
void streamWord(std::uint8_t* to, std::uint32_t word) { stream16(to, _mm_set1_epi32(std::int32_t(word))); }
void streamTruncated(std::uint8_t* to, const std::uint8_t* from) {
  stream16(to, _mm_cvttps_epi32(_mm_castsi128_ps(load16(from))));
}
#else
void streamCopy(std::uint8_t* to, const std::uint8_t* from) { std::memcpy(to, from, 16); }
void streamWord(std::uint8_t* to, std::uint32_t word) {
  for (int k = 0; k < 4; ++k) std::memcpy(to + 4 * k, &word, 4);
}
void streamTruncated(std::uint8_t* to, const std::uint8_t* from) {
  for (int k = 0; k < 4; ++k) {
    float value;
    std::memcpy(&value, from + 4 * k, sizeof value);
    const auto word = std::uint32_t(std::int32_t(value));
    std::memcpy(to + 4 * k, &word, 4);
  }
}
#endif
#else
// A whole native vector of 32-bit words, up to a cache line (AVX-512: one store a line).
using WordTag = hn::CappedTag<std::uint32_t, 16>;
std::size_t vectorBytes() { return hn::Lanes(WordTag()) * 4; }

void streamCopy(std::uint8_t* to, const std::uint8_t* from) {
  const WordTag d;
  hn::Stream(hn::LoadU(d, reinterpret_cast<const std::uint32_t*>(from)), d, reinterpret_cast<std::uint32_t*>(to));
}
void streamWord(std::uint8_t* to, std::uint32_t word) {
  const WordTag d;
  hn::Stream(hn::Set(d, word), d, reinterpret_cast<std::uint32_t*>(to));
}
void streamTruncated(std::uint8_t* to, const std::uint8_t* from) {
  const WordTag d;
  const hn::Rebind<float, WordTag> df;
  const hn::Rebind<std::int32_t, WordTag> di;
  const auto bits = hn::LoadU(d, reinterpret_cast<const std::uint32_t*>(from));
  hn::Stream(hn::BitCast(d, hn::ConvertTo(di, hn::BitCast(df, bits))), d, reinterpret_cast<std::uint32_t*>(to));
}
#endif

// The bytes before `out`'s first vector boundary, at most `bytes` and a multiple of 4
// when `out` is 4-byte aligned.
std::size_t headBytes(const std::uint8_t* out, std::size_t bytes, std::size_t vector_bytes) {
  const std::size_t misaligned = reinterpret_cast<std::uintptr_t>(out) % vector_bytes;
  return misaligned == 0 ? 0 : std::min(bytes, vector_bytes - misaligned);
}

// Runs `plain(offset, n)` on the unaligned ends and `vector(offset)` on each whole
// aligned vector of `out` in between.
template <class Plain, class Vector>
HWY_INLINE void forEachVector(const std::uint8_t* out, std::size_t bytes, const Plain& plain, const Vector& vector) {
  const std::size_t vector_bytes = vectorBytes();
  const std::size_t head = headBytes(out, bytes, vector_bytes);
  plain(0, head);
  std::size_t offset = head;
  for (; offset + vector_bytes <= bytes; offset += vector_bytes) vector(offset);
  plain(offset, bytes - offset);
}

void CopyStreaming(void* out, const void* in, std::size_t bytes) {
  auto* to = static_cast<std::uint8_t*>(out);
  const auto* from = static_cast<const std::uint8_t*>(in);
  forEachVector(
      to, bytes, [&](std::size_t at, std::size_t n) { std::memcpy(to + at, from + at, n); },
      [&](std::size_t at) { streamCopy(to + at, from + at); });
}

void CopyStreamingLines(void* out, const void* in, std::size_t bytes) { CopyStreaming(out, in, bytes); }

void FillStreaming4(void* out, std::size_t count, std::uint32_t word) {
  auto* to = static_cast<std::uint8_t*>(out);
  forEachVector(
      to, count * 4,
      [&](std::size_t at, std::size_t n) {
        for (std::size_t k = 0; k < n; k += 4) std::memcpy(to + at + k, &word, 4);
      },
      [&](std::size_t at) { streamWord(to + at, word); });
}

void StoreTruncatedStreaming(std::uint32_t* out, const std::uint32_t* in, std::size_t count) {
  auto* to = reinterpret_cast<std::uint8_t*>(out);
  const auto* from = reinterpret_cast<const std::uint8_t*>(in);
  forEachVector(
      to, count * 4,
      [&](std::size_t at, std::size_t n) {
        for (std::size_t k = at / 4; k < (at + n) / 4; ++k) {
          float value;
          std::memcpy(&value, &in[k], sizeof value);
          out[k] = std::uint32_t(std::int32_t(value));
        }
      },
      [&](std::size_t at) { streamTruncated(to + at, from + at); });
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(CopyStreaming);
HWY_EXPORT(CopyStreamingLines);
HWY_EXPORT(FillStreaming4);
HWY_EXPORT(StoreTruncatedStreaming);

void copyStreaming(void* out, const void* in, std::size_t bytes) {
  HWY_DYNAMIC_DISPATCH(CopyStreaming)(out, in, bytes);
}
void copyStreamingLines(void* out, const void* in, std::size_t bytes) {
  HWY_DYNAMIC_DISPATCH(CopyStreamingLines)(out, in, bytes);
}
void fillStreaming4(void* out, std::size_t count, std::uint32_t word) {
  HWY_DYNAMIC_DISPATCH(FillStreaming4)(out, count, word);
}
void storeTruncatedStreaming(std::uint32_t* out, const std::uint32_t* in, std::size_t count) {
  HWY_DYNAMIC_DISPATCH(StoreTruncatedStreaming)(out, in, count);
}
void fenceStreamingStores() { hwy::FlushStream(); }
}  // namespace ffraster
#endif  // HWY_ONCE
