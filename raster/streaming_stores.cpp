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

// Up to a cache line a store (AVX-512 one store a line, AVX2 two, SSE2 and NEON four).
void CopyStreamingLines(void* out, const void* in, std::size_t bytes) {
  const hn::CappedTag<std::uint8_t, 64> d;
  auto* to = static_cast<std::uint8_t*>(out);
  const auto* from = static_cast<const std::uint8_t*>(in);
  for (std::size_t i = 0; i < bytes; i += hn::Lanes(d)) hn::Stream(hn::LoadU(d, from + i), d, to + i);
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
