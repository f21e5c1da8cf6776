// Streaming stores' whole-vector copy, written once with Highway: see streaming_stores.h
// for the contract.
#include <raster/streaming_stores.h>

#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/streaming_stores.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ffraster {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Up to a cache line a store (AVX-512 one store a line, AVX2 two, NEON four plain stores).
// Highway's emulated targets (an x86 CPU without AVX2, or the portable build) store
// plainly: there the SSE2 copy streams.
void CopyStreamingLines(void* out, const void* in, std::size_t bytes) {
#if HWY_TARGET == HWY_EMU128 || HWY_TARGET == HWY_SCALAR
  copyStreaming16(out, in, bytes);
#else
  const hn::CappedTag<std::uint8_t, 64> d;
  auto* to = static_cast<std::uint8_t*>(out);
  const auto* from = static_cast<const std::uint8_t*>(in);
  for (std::size_t i = 0; i < bytes; i += hn::Lanes(d)) hn::Stream(hn::LoadU(d, from + i), d, to + i);
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace ffraster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ffraster {
HWY_EXPORT(CopyStreamingLines);

void copyStreamingLines(void* out, const void* in, std::size_t bytes) {
  HWY_DYNAMIC_DISPATCH(CopyStreamingLines)(out, in, bytes);
}
}  // namespace ffraster
#endif  // HWY_ONCE
