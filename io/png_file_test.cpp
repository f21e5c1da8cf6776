// The band-parallel PNG encoder: libpng decodes every level to the exact pixels, across
// band boundaries and odd sizes, and the bytes do not depend on the thread count.
#include <io/png_file.h>

#include <gtest/gtest.h>
#include <png.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

// Smooth gradients, flat areas and noise, so every filter type gets chosen somewhere.
std::vector<std::uint8_t> testImage(int width, int height) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
  std::uint32_t state = 12345;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgba[(std::size_t(y) * width + x) * 4];
      state = state * 1664525u + 1013904223u;
      const bool noisy = (x / 16 + y / 16) % 3 == 0;
      p[0] = std::uint8_t(noisy ? state >> 24 : x * 3);
      p[1] = std::uint8_t(y * 2 + x);
      p[2] = std::uint8_t(x < width / 2 ? 40 : (state >> 16));
      p[3] = std::uint8_t(y % 5 == 0 ? 255 : 128 + x % 100);
    }
  }
  return rgba;
}

std::vector<std::uint8_t> decode(const std::string& bytes, const std::string& name) {
  const fs::path path = fs::temp_directory_path() / ("ffraster_png_" + std::to_string(::getpid()) + "_" + name);
  writeFileAtomically(path.string(), bytes);
  PngContents contents = readPng(path.string());
  fs::remove(path);
  return contents.image.pixels;
}

TEST(PngFile, EveryLevelDecodesToTheSamePixels) {
  // Heights around the band size: one band, exactly two, two and a row, many.
  for (const auto& [width, height] : std::vector<std::pair<int, int>>{
           {1, 1}, {7, kPngBandRows}, {33, 2 * kPngBandRows}, {50, 2 * kPngBandRows + 1}, {301, 203}}) {
    const std::vector<std::uint8_t> rgba = testImage(width, height);
    for (int level : {0, 1, 4, 6, 9}) {
      const std::string bytes = encodePng(width, height, rgba.data(), level, {{"k", "v"}});
      EXPECT_EQ(decode(bytes, "levels.png"), rgba) << width << "x" << height << " level " << level;
    }
  }
}

// The chunk after IHDR, as libpng reads it: sRGB, rendering intent 0 (perceptual).
struct MemoryReader {
  const std::string& bytes;
  std::size_t at = 0;
};

extern "C" void readFromMemory(png_structp png, png_bytep out, png_size_t size) {
  auto* reader = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (reader->at + size > reader->bytes.size()) png_error(png, "read past the end");
  std::memcpy(out, reader->bytes.data() + reader->at, size);
  reader->at += size;
}

// -1: no sRGB chunk (or a libpng error).
int srgbIntentOf(const std::string& bytes) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  int intent = -1;
  MemoryReader reader{bytes};
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_read_fn(png, &reader, readFromMemory);
    png_read_info(png, info);
    if (png_get_sRGB(png, info, &intent) != PNG_INFO_sRGB) intent = -1;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return intent;
}

TEST(PngFile, AnSrgbChunkWithPerceptualIntentFollowsTheHeader) {
  const std::vector<std::uint8_t> rgba = testImage(9, 5);
  const std::string bytes = encodePng(9, 5, rgba.data(), 4, {{"k", "v"}});
  EXPECT_EQ(srgbIntentOf(bytes), PNG_sRGB_INTENT_PERCEPTUAL);
  // Signature (8) and IHDR (25), then length 1, "sRGB", intent 0 and the chunk's CRC-32.
  EXPECT_EQ(bytes.substr(33, 13), std::string("\0\0\0\x01sRGB\0\xae\xce\x1c\xe9", 13));
}

TEST(PngFile, BytesDoNotDependOnTheThreadCount) {
  const std::vector<std::uint8_t> rgba = testImage(640, 480);
  std::string one, two, three;
  tbb::task_arena(1).execute([&] { one = encodePng(640, 480, rgba.data(), 6); });
  tbb::task_arena(2).execute([&] { two = encodePng(640, 480, rgba.data(), 6); });
  tbb::task_arena(3).execute([&] { three = encodePng(640, 480, rgba.data(), 6); });
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  EXPECT_EQ(decode(one, "threads.png"), rgba);
}

TEST(PngFile, BandsPrimedWithTheirWindowCostLittleSize) {
  // A repeating image: with the 32 KiB window carried across bands, band starts still
  // find their matches, so the file stays near the size of a single deflate stream.
  const int width = 64, height = 8 * kPngBandRows;  // a band is 8 KiB: inside the window
  std::vector<std::uint8_t> rgba = testImage(width, kPngBandRows);
  for (int band = 1; band < 8; ++band) rgba.insert(rgba.end(), rgba.begin(), rgba.begin() + width * kPngBandRows * 4);
  const std::string bytes = encodePng(width, height, rgba.data(), 6);
  const std::string first_band = encodePng(width, kPngBandRows, rgba.data(), 6);
  EXPECT_LT(bytes.size(), first_band.size() * 2) << "bands after the first should cost little";
  EXPECT_EQ(decode(bytes, "window.png"), rgba);
}

}  // namespace
}  // namespace ffraster
