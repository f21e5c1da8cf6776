// The beauty in OpenEXR (io/exr_beauty.h), read back through OpenEXR's C++ library: a
// scene-linear .exr holds the sRGB decode of the bytes and says so (chromaticities,
// oiio:ColorSpace "lin_rec709"); a display one holds the bytes / 255 tagged "sRGB"; alpha is
// never decoded. writeImage takes the same path for a name ending in .exr, and readImage
// gives the bytes back.
#include <io/exr_beauty.h>
#include <io/image_file.h>
#include <io/srgb_decode.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

fs::path testPath(const std::string& name) {
  return fs::temp_directory_path() / ("ffraster_exr_beauty_" + std::to_string(::getpid()) + "_" + name + ".exr");
}

// Four pixels: R 0, 10 (the last on sRGB's straight segment), 128, 255; alpha 255, 128, 0, 255.
const std::vector<std::uint8_t> kPixels = {0, 1, 2, 255, 10, 20, 30, 128, 128, 64, 32, 0, 255, 255, 255, 255};

struct ReadBack {
  Imf::Header header;
  std::vector<std::vector<half>> channels;  // R, G, B, A
};

ReadBack readBack(const fs::path& path) {
  Imf::InputFile file(path.c_str());
  ReadBack result{file.header(), std::vector<std::vector<half>>(4, std::vector<half>(4))};
  Imf::FrameBuffer slices;
  const char* names[4] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(file.header().channels()[names[c]].type, Imf::HALF) << names[c];
    slices.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(result.channels[c].data()), 2, 8));
  }
  file.setFrameBuffer(slices);
  file.readPixels(0, 0);
  return result;
}

std::string colorSpace(const Imf::Header& header) {
  const auto* attribute = header.findTypedAttribute<Imf::StringAttribute>("oiio:ColorSpace");
  return attribute ? attribute->value() : "(none)";
}

TEST(ExrBeauty, LinearIsTheSrgbDecodeTaggedRec709) {
  const fs::path path = testPath("linear");
  writeBeautyExr(path.string(), 4, 1, kPixels.data(), ExrBeauty::kLinear, {{"k", "v"}});
  const ReadBack file = readBack(path);
  EXPECT_EQ(colorSpace(file.header), "lin_rec709");
  const auto* chromaticities = file.header.findTypedAttribute<Imf::ChromaticitiesAttribute>("chromaticities");
  ASSERT_TRUE(chromaticities);
  EXPECT_EQ(chromaticities->value().red, Imath::V2f(0.64f, 0.33f));
  EXPECT_EQ(chromaticities->value().green, Imath::V2f(0.30f, 0.60f));
  EXPECT_EQ(chromaticities->value().blue, Imath::V2f(0.15f, 0.06f));
  EXPECT_EQ(chromaticities->value().white, Imath::V2f(0.3127f, 0.3290f));
  EXPECT_EQ(file.header.typedAttribute<Imf::StringAttribute>("k").value(), "v");
  // R of pixel 2 is 128: 0.2158605001... exactly, rounded once to half (0x32e8, 0.21582).
  EXPECT_EQ(file.channels[0][2].bits(), 0x32e8);
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(file.channels[c][i].bits(), srgbDecodeHalf()[kPixels[4 * i + c]].bits());
    EXPECT_EQ(file.channels[3][i], half(kPixels[4 * i + 3] / 255.0f)) << "alpha is coverage, not decoded";
  }
  EXPECT_EQ(float(file.channels[0][3]), 1.0f);
  fs::remove(path);
}

TEST(ExrBeauty, DisplayKeepsTheValuesOver255TaggedSrgb) {
  const fs::path path = testPath("display");
  ImageWriteOptions options;
  options.exr_beauty = ExrBeauty::kDisplay;
  writeImage(path.string(), Rgba8Image{4, 1, kPixels}, options);  // through image_file.h, by the name
  const ReadBack file = readBack(path);
  EXPECT_EQ(colorSpace(file.header), "sRGB");
  EXPECT_FALSE(file.header.findTypedAttribute<Imf::ChromaticitiesAttribute>("chromaticities"));
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 4; ++c) EXPECT_EQ(file.channels[c][i], half(kPixels[4 * i + c] / 255.0f)) << i << " " << c;
  }
  fs::remove(path);
}

TEST(ExrBeauty, WriteImageOfAnExrNameIsLinearByDefault) {
  const fs::path path = testPath("default");
  checkImageOutputPath(path.string());  // an .exr needs no image library to be accepted
  writeImage(path.string(), Rgba8Image{4, 1, kPixels});
  const ReadBack file = readBack(path);
  EXPECT_EQ(colorSpace(file.header), "lin_rec709");
  EXPECT_EQ(file.channels[0][1].bits(), srgbDecodeHalf()[10].bits());
  fs::remove(path);
}

// readImage (OpenImageIO) sRGB-encodes a lin_rec709 file, so diff and read_image see the
// bytes the file was made from in either mode.
TEST(ExrBeauty, ReadImageGivesTheBytesBackInBothModes) {
  std::vector<std::uint8_t> every_byte(256 * 4);
  for (int v = 0; v < 256; ++v) {
    for (int c = 0; c < 4; ++c) every_byte[4 * v + c] = std::uint8_t((v + 85 * c) % 256);
  }
  for (ExrBeauty beauty : {ExrBeauty::kLinear, ExrBeauty::kDisplay}) {
    const fs::path path = testPath("read_" + exrBeautyName(beauty));
    writeBeautyExr(path.string(), 16, 16, every_byte.data(), beauty, {});
    EXPECT_EQ(readImage(path.string()).pixels, every_byte) << exrBeautyName(beauty);
    fs::remove(path);
  }
}

TEST(ExrBeauty, NamesAreLinearAndDisplay) {
  EXPECT_EQ(exrBeautyNames().at("linear"), ExrBeauty::kLinear);
  EXPECT_EQ(exrBeautyNames().at("display"), ExrBeauty::kDisplay);
  EXPECT_EQ(exrBeautyName(ExrBeauty::kDisplay), "display");
  EXPECT_EQ(exrBeautyNames().size(), 2u);
}

}  // namespace
}  // namespace ffraster
