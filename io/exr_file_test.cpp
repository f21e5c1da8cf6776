// The EXR writer: the chunks ffraster encodes itself (none, ZIPS, ZIP through OpenEXRCore and
// libdeflate) decode through OpenEXR's C++ library to exactly the bits given, the same bits
// as the path through that library (PIZ, lossless), with the same header; the bytes do not
// depend on the thread count; a failing file system leaves no file.
#include <io/exr_file.h>
#include <io/file_writer.h>

#include <Imath/half.h>
#include <OpenEXR/ImfBoxAttribute.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

// 4-byte samples (FLOAT bits or UINT) of a channel: a flat area, a gradient and noise
// (incompressible chunks are stored as they are), NaN and infinity included.
std::uint32_t sampleBits(int channel, int x, int y) {
  std::uint32_t state = std::uint32_t(channel * 7919 + y * 104729 + x * 1299709);
  state ^= state >> 13;
  state *= 0x5bd1e995u;
  state ^= state >> 15;
  if (y < 5) return 0x3f800000u;                    // 1.0f: a flat band
  if (y < 20) return std::uint32_t(x * 3 + y) << 8;  // smooth
  if (x == 0) return 0x7fc00000u;                    // NaN
  if (x == 1) return 0x7f800000u;                    // +infinity
  return state;                                      // noise
}

struct Channel {
  std::string name;
  ExrPixelType type;
};

const std::vector<Channel> kChannels = {{"Z", ExrPixelType::kFloat}, {"id.object", ExrPixelType::kUint},
                                        {"N.X", ExrPixelType::kHalf}, {"A", ExrPixelType::kFloat},
                                        {"CryptoObject00.R", ExrPixelType::kFloat}};

ExrScanlineImage testImage(int width, int height, ExrCompression compression) {
  ExrScanlineImage image;
  image.width = width;
  image.height = height;
  image.compression = compression;
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    const Channel channel = kChannels[c];
    image.channels.push_back({channel.name, channel.type, [c, width, channel](int y, void* row) {
                                for (int x = 0; x < width; ++x) {
                                  const std::uint32_t bits = sampleBits(int(c), x, y);
                                  if (channel.type == ExrPixelType::kHalf) {
                                    static_cast<std::uint16_t*>(row)[x] = std::uint16_t(bits >> 9);
                                  } else {
                                    static_cast<std::uint32_t*>(row)[x] = bits;
                                  }
                                }
                              }});
  }
  image.attributes = {{"chromaticities", ExrChromaticities{0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f}},
                      {"ffraster/scene", std::string("{\"version\":1}")},
                      {"ffraster/near", 0.5f},
                      {"ffraster/orthoWindow", ExrBox2f{-1.0f, -2.0f, 3.0f, 4.0f}},
                      {"worldToCamera", ExrMatrix44f{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}}};
  return image;
}

fs::path testPath(const std::string& name) {
  return fs::temp_directory_path() / ("ffraster_exr_" + std::to_string(::getpid()) + "_" + name + ".exr");
}

struct Decoded {
  Imf::Header header;
  std::vector<std::vector<std::uint32_t>> channels;  // 4-byte samples, or HALF bits widened
};

Decoded decode(const fs::path& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
  Decoded decoded{file.header(), {}};
  std::vector<std::vector<std::uint16_t>> halves(kChannels.size());
  decoded.channels.resize(kChannels.size());
  Imf::FrameBuffer slices;
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    const Imf::Channel* channel = file.header().channels().findChannel(kChannels[c].name);
    EXPECT_TRUE(channel) << kChannels[c].name;
    if (!channel) return decoded;
    const std::size_t pixels = std::size_t(width) * height;
    if (channel->type == Imf::HALF) {
      halves[c].resize(pixels);
      slices.insert(kChannels[c].name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves[c].data()), 2, 2 * width));
    } else {
      decoded.channels[c].resize(pixels);
      slices.insert(kChannels[c].name,
                    Imf::Slice(channel->type, reinterpret_cast<char*>(decoded.channels[c].data()), 4, 4 * width));
    }
  }
  file.setFrameBuffer(slices);
  file.readPixels(window.min.y, window.max.y);
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    for (std::uint16_t h : halves[c]) decoded.channels[c].push_back(h);
  }
  return decoded;
}

std::vector<std::vector<std::uint32_t>> expectedSamples(int width, int height) {
  std::vector<std::vector<std::uint32_t>> expected(kChannels.size());
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::uint32_t bits = sampleBits(int(c), x, y);
        expected[c].push_back(kChannels[c].type == ExrPixelType::kHalf ? (bits >> 9) & 0xffffu : bits);
      }
    }
  }
  return expected;
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 37 rows: two whole ZIP chunks of 16 and a short one; 53 columns: odd row lengths.
constexpr int kWidth = 53, kHeight = 37;

TEST(ExrFile, EveryCompressionDecodesToTheExactSamples) {
  const auto expected = expectedSamples(kWidth, kHeight);
  for (ExrCompression compression : {ExrCompression::kNone, ExrCompression::kZips, ExrCompression::kZip,
                                     ExrCompression::kPiz, ExrCompression::kRle}) {
    const fs::path path = testPath("samples");
    writeExrFile(path.string(), testImage(kWidth, kHeight, compression));
    const Decoded decoded = decode(path);
    for (std::size_t c = 0; c < kChannels.size(); ++c) {
      EXPECT_EQ(decoded.channels[c], expected[c]) << kChannels[c].name << ", compression " << int(compression);
    }
    fs::remove(path);
  }
}

TEST(ExrFile, OwnEncoderWritesTheHeaderOpenExrsLibraryWrites) {
  const fs::path own = testPath("own"), library = testPath("library");
  writeExrFile(own.string(), testImage(kWidth, kHeight, ExrCompression::kZip));
  writeExrFile(library.string(), testImage(kWidth, kHeight, ExrCompression::kPiz));
  const Imf::Header a = decode(own).header, b = decode(library).header;
  EXPECT_EQ(a.compression(), Imf::ZIP_COMPRESSION);
  std::vector<std::string> names_a, names_b;
  for (auto it = a.begin(); it != a.end(); ++it) names_a.push_back(it.name());
  for (auto it = b.begin(); it != b.end(); ++it) names_b.push_back(it.name());
  // OpenEXRCore stores the part's "type" even in a single-part file, where the C++ library
  // leaves it implicit (its readers, exrheader and OpenImageIO report it for both).
  names_b.insert(std::find(names_b.begin(), names_b.end(), "worldToCamera"), "type");
  EXPECT_EQ(names_a, names_b);
  EXPECT_EQ(a.typedAttribute<Imf::StringAttribute>("type").value(), "scanlineimage");
  EXPECT_EQ(a.typedAttribute<Imf::StringAttribute>("ffraster/scene").value(), "{\"version\":1}");
  EXPECT_EQ(a.typedAttribute<Imf::FloatAttribute>("ffraster/near").value(), 0.5f);
  const Imath::Box2f box = a.typedAttribute<Imf::Box2fAttribute>("ffraster/orthoWindow").value();
  EXPECT_EQ(box, Imath::Box2f({-1.0f, -2.0f}, {3.0f, 4.0f}));
  for (const Imf::Header* header : {&a, &b}) {  // both writers store every number in its place
    const Imf::Chromaticities c = header->typedAttribute<Imf::ChromaticitiesAttribute>("chromaticities").value();
    EXPECT_EQ(c.red, Imath::V2f(0.1f, 0.2f));
    EXPECT_EQ(c.green, Imath::V2f(0.3f, 0.4f));
    EXPECT_EQ(c.blue, Imath::V2f(0.5f, 0.6f));
    EXPECT_EQ(c.white, Imath::V2f(0.7f, 0.8f));
  }
  EXPECT_EQ(a.typedAttribute<Imf::M44fAttribute>("worldToCamera").value(),
            b.typedAttribute<Imf::M44fAttribute>("worldToCamera").value());
  EXPECT_EQ(a.typedAttribute<Imf::M44fAttribute>("worldToCamera").value()[1][2], 7.0f);
  EXPECT_EQ(a.dataWindow(), b.dataWindow());
  EXPECT_EQ(a.displayWindow(), b.displayWindow());
  EXPECT_EQ(a.lineOrder(), b.lineOrder());
  EXPECT_EQ(a.pixelAspectRatio(), b.pixelAspectRatio());
  EXPECT_EQ(a.screenWindowCenter(), b.screenWindowCenter());
  EXPECT_EQ(a.screenWindowWidth(), b.screenWindowWidth());
  for (const Channel& channel : kChannels) {
    EXPECT_EQ(a.channels()[channel.name].type, b.channels()[channel.name].type) << channel.name;
    EXPECT_EQ(a.channels()[channel.name].pLinear, b.channels()[channel.name].pLinear) << channel.name;
  }
  fs::remove(own);
  fs::remove(library);
}

TEST(ExrFile, BytesDoNotDependOnTheThreadCount) {
  const fs::path one = testPath("one"), three = testPath("three");
  const ExrScanlineImage image = testImage(301, 203, ExrCompression::kZip);
  tbb::task_arena(1).execute([&] { writeExrFile(one.string(), image); });
  tbb::task_arena(3).execute([&] { writeExrFile(three.string(), image); });
  EXPECT_EQ(readBytes(one), readBytes(three));
  fs::remove(one);
  fs::remove(three);
}

// Through OpenEXR's library the rows go band by band, the band's height following the
// thread count (PIZ: 64 rows with one thread, 192 with three; RLE: 64): the same samples,
// and the same bytes whatever the bands.
TEST(ExrFile, LibraryCompressionsWrittenInBandsGiveTheSameSamplesAndBytes) {
  constexpr int kTallHeight = 301;
  const auto expected = expectedSamples(kWidth, kTallHeight);
  for (ExrCompression compression : {ExrCompression::kPiz, ExrCompression::kRle}) {
    const fs::path one = testPath("band-one"), three = testPath("band-three");
    const ExrScanlineImage image = testImage(kWidth, kTallHeight, compression);
    tbb::task_arena(1).execute([&] { writeExrFile(one.string(), image); });
    tbb::task_arena(3).execute([&] { writeExrFile(three.string(), image); });
    const Decoded decoded = decode(one);
    for (std::size_t c = 0; c < kChannels.size(); ++c) {
      EXPECT_EQ(decoded.channels[c], expected[c]) << kChannels[c].name << ", compression " << int(compression);
    }
    EXPECT_EQ(readBytes(one), readBytes(three)) << "compression " << int(compression);
    fs::remove(one);
    fs::remove(three);
  }
}

TEST(ExrFile, AFailedWriteThrowsIoErrorAndLeavesTheOldFile) {
  const fs::path path = testPath("full");
  writeFileAtomically(path.string(), std::string("old"));
  // RLIMIT_FSIZE as a full disk: writes past it fail with EFBIG (SIGXFSZ ignored).
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* const previous = std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{4096, saved.rlim_max};
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  for (ExrCompression compression : {ExrCompression::kNone, ExrCompression::kZip}) {
    EXPECT_THROW(writeExrFile(path.string(), testImage(kWidth, 400, compression)), IoError);
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(readBytes(path), "old");
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".ffraster_exr_" + std::to_string(::getpid()) + "_full.tmp"),
              std::string::npos);
  }
  fs::remove(path);
}

}  // namespace
}  // namespace ffraster
