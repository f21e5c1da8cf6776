// Streaming stores (raster/streaming_stores.h) on every Highway target compiled in, the
// emulated ones included (their SSE2 path): each write equals its plain counterpart for
// every alignment of the destination and every length up to a few vectors, and writes
// nothing outside [out, out + length).
#include <raster/simd_targets_test_util.h>
#include <raster/streaming_stores.h>

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace ffraster {
namespace {

class StreamingStores : public ::testing::TestWithParam<std::int64_t> {
 protected:
  void SetUp() override {
    if ((hwy::SupportedTargets() & GetParam()) == 0) GTEST_SKIP() << "this CPU lacks " << hwy::TargetName(GetParam());
    hwy::SetSupportedTargetsForTest(GetParam());
  }
  void TearDown() override { hwy::SetSupportedTargetsForTest(0); }
};

constexpr std::uint32_t kGuard = 0xA5A5A5A5u;
constexpr std::size_t kMaxWords = 70;  // past four 64-byte vectors

// A destination of guard words, 64-byte aligned, with room on both sides.
struct Destination {
  alignas(64) std::uint32_t words[16 + kMaxWords + 16];
  Destination() {
    for (std::uint32_t& w : words) w = kGuard;
  }
  std::uint32_t* at(std::size_t offset) { return words + 16 + offset; }
};

std::vector<std::uint32_t> source() {
  std::vector<std::uint32_t> in(kMaxWords);
  for (std::size_t k = 0; k < in.size(); ++k) in[k] = std::uint32_t(k * 2654435761u);
  return in;
}

// Runs `write` at every word offset within a vector and every length, then checks the
// written words against `expected(k)` and the guards around them.
template <class Write, class Expected>
void forEveryPlacement(const Write& write, const Expected& expected) {
  for (std::size_t offset = 0; offset < 16; ++offset) {
    for (std::size_t count = 0; count + offset <= kMaxWords; ++count) {
      Destination out;
      write(out.at(offset), count);
      fenceStreamingStores();
      for (std::size_t k = 0; k < 16 + kMaxWords + 16; ++k) {
        const std::ptrdiff_t i = std::ptrdiff_t(k) - 16 - std::ptrdiff_t(offset);
        const bool inside = i >= 0 && std::size_t(i) < count;
        ASSERT_EQ(out.words[k], inside ? expected(std::size_t(i)) : kGuard)
            << "offset " << offset << " count " << count << " word " << i;
      }
    }
  }
}

TEST_P(StreamingStores, CopyEqualsMemcpy) {
  const std::vector<std::uint32_t> in = source();
  forEveryPlacement([&](std::uint32_t* out, std::size_t count) { copyStreaming(out, in.data(), 4 * count); },
                    [&](std::size_t k) { return in[k]; });
}

TEST_P(StreamingStores, FillWritesTheWordEverywhere) {
  forEveryPlacement([](std::uint32_t* out, std::size_t count) { fillStreaming4(out, count, 0x01020304u); },
                    [](std::size_t) { return 0x01020304u; });
}

TEST_P(StreamingStores, TruncatedStoreConvertsIntegralFloats) {
  std::vector<std::uint32_t> in(kMaxWords);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const float value = float((k * 239017u) % 16777216u);  // the 24-bit depth range
    std::memcpy(&in[k], &value, 4);
  }
  forEveryPlacement([&](std::uint32_t* out, std::size_t count) { storeTruncatedStreaming(out, in.data(), count); },
                    [&](std::size_t k) { return std::uint32_t((k * 239017u) % 16777216u); });
}

TEST_P(StreamingStores, WholeLinesCopy) {
  alignas(64) std::uint8_t in[256], out[256];
  for (int k = 0; k < 256; ++k) in[k] = std::uint8_t(k * 7 + 1);
  for (std::size_t bytes : {64u, 128u, 192u, 256u}) {
    std::memset(out, 0, sizeof out);
    copyStreamingLines(out, in, bytes);
    fenceStreamingStores();
    EXPECT_EQ(std::memcmp(out, in, bytes), 0) << bytes;
    if (bytes < 256) {
      EXPECT_EQ(out[bytes], 0) << bytes;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, StreamingStores, ::testing::ValuesIn(compiledSimdTargets()), simdTargetName);

}  // namespace
}  // namespace ffraster
