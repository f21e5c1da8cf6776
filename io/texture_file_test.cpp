// The texture decoder: every PNG and JPEG of assimp-testmodels decodes; each PNG colour
// type expands as GL's RGBA8 upload does, bottom row first; a JPEG's bytes are pinned by a
// checksum (decoder settings included); and every refusal names the file and the reason.
// PNGs are made here with libpng's writer, JPEGs with libjpeg's compressor.
#include <io/texture_file.h>

#include <io/png_file.h>

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

// jpeglib.h needs size_t and FILE declared before it.
#include <cstdio>
#include <jpeglib.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kBudget = 1ull << 30;

using Bytes = std::vector<std::uint8_t>;

// ---- Making PNGs --------------------------------------------------------------------------

struct PngSpec {
  int width = 0, height = 0;
  int color_type = PNG_COLOR_TYPE_RGB;
  int bit_depth = 8;
  bool interlaced = false;
  std::vector<png_color> palette;
  std::vector<png_byte> palette_alpha;  // tRNS of a palette image
  bool grey_key = false;                // tRNS of a grey image: grey_key_value is transparent
  int grey_key_value = 0;
  std::vector<Bytes> rows;              // the file's rows, top first, packed as the file has them
};

extern "C" void appendToBytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}
extern "C" void flushNothing(png_structp) {}

Bytes encodeWithLibpng(const PngSpec& spec) {
  Bytes out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows;
  for (const Bytes& row : spec.rows) rows.push_back(const_cast<png_bytep>(row.data()));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ADD_FAILURE() << "libpng could not write the test image";
    return {};
  }
  png_set_write_fn(png, &out, appendToBytes, flushNothing);
  png_set_IHDR(png, info, png_uint_32(spec.width), png_uint_32(spec.height), spec.bit_depth, spec.color_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) png_set_PLTE(png, info, spec.palette.data(), int(spec.palette.size()));
  if (!spec.palette_alpha.empty()) {
    png_set_tRNS(png, info, spec.palette_alpha.data(), int(spec.palette_alpha.size()), nullptr);
  }
  png_color_16 key{};
  key.gray = png_uint_16(spec.grey_key_value);
  if (spec.grey_key) png_set_tRNS(png, info, nullptr, 0, &key);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

// A PNG of one row of `width` pixels (packed as the file has them).
PngSpec oneRow(int width, int color_type, const Bytes& row) {
  PngSpec spec;
  spec.width = width;
  spec.height = 1;
  spec.color_type = color_type;
  spec.rows = {row};
  return spec;
}

// An 8-bit PNG of `channels` bytes a pixel (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA).
Bytes eightBitPng(int width, int height, int channels, const Bytes& pixels) {
  static const int kTypes[] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                               PNG_COLOR_TYPE_RGB_ALPHA};
  PngSpec spec;
  spec.width = width;
  spec.height = height;
  spec.color_type = kTypes[channels];
  const std::size_t row_bytes = std::size_t(width) * channels;
  for (int y = 0; y < height; ++y) spec.rows.emplace_back(pixels.begin() + y * row_bytes, pixels.begin() + (y + 1) * row_bytes);
  return encodeWithLibpng(spec);
}

// Texel (x, y) of a texture, y counted from the bottom row.
std::vector<int> texel(const TextureImage& image, int x, int y) {
  const std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
  return {p[0], p[1], p[2], p[3]};
}

TextureImage decode(const Bytes& bytes, std::uint64_t budget = kBudget) {
  return decodeTextureBytes(bytes.data(), bytes.size(), "test.png", budget);
}

// The message of the TextureFileError that decoding throws ("" and a failure if none).
std::string refusal(const Bytes& bytes, const std::string& label = "tex", std::uint64_t budget = kBudget) {
  try {
    decodeTextureBytes(bytes.data(), bytes.size(), label, budget);
  } catch (const TextureFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "decoded without a refusal";
  return "";
}

// The chunk of type `type` in a PNG: its offset (at its length field).
std::size_t chunkOffset(const Bytes& png, const char* type) {
  for (std::size_t at = 8; at + 8 <= png.size();) {
    const std::uint32_t length = std::uint32_t(png[at]) << 24 | png[at + 1] << 16 | png[at + 2] << 8 | png[at + 3];
    if (std::memcmp(&png[at + 4], type, 4) == 0) return at;
    at += 12 + length;
  }
  ADD_FAILURE() << "no " << type << " chunk";
  return 0;
}

void putBigEndian32(Bytes& bytes, std::size_t at, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) bytes[at + k] = std::uint8_t(value >> (24 - 8 * k));
}

// Recomputes the CRC of the chunk at `at` after its data was changed.
void fixCrc(Bytes& png, std::size_t at) {
  const std::uint32_t length = std::uint32_t(png[at]) << 24 | png[at + 1] << 16 | png[at + 2] << 8 | png[at + 3];
  const uLong crc = crc32(0L, &png[at + 4], uInt(length + 4));
  putBigEndian32(png, at + 8 + length, std::uint32_t(crc));
}

Bytes withSize(Bytes png, std::uint32_t width, std::uint32_t height) {
  putBigEndian32(png, 16, width);
  putBigEndian32(png, 20, height);
  fixCrc(png, 8);
  return png;
}

// ---- Making JPEGs -------------------------------------------------------------------------

struct JpegSpec {
  int width = 16, height = 16;
  int components = 3;
  J_COLOR_SPACE color_space = JCS_RGB;
  bool progressive = false;
  bool arithmetic = false;
  bool full_chroma = false;           // 4:4:4 instead of libjpeg's default 4:2:0
  int quality = 90;
  std::vector<jpeg_scan_info> scans;  // a custom scan script, if any
  Bytes pixels;                       // width * height * components, top row first
};

Bytes encodeJpeg(const JpegSpec& spec) {
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr errors{};
  cinfo.err = jpeg_std_error(&errors);  // a test image libjpeg refuses exits the test binary
  jpeg_create_compress(&cinfo);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &buffer, &size);
  cinfo.image_width = JDIMENSION(spec.width);
  cinfo.image_height = JDIMENSION(spec.height);
  cinfo.input_components = spec.components;
  cinfo.in_color_space = spec.color_space;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, spec.quality, TRUE);
  for (int c = 0; spec.full_chroma && c < cinfo.num_components; ++c) {
    cinfo.comp_info[c].h_samp_factor = cinfo.comp_info[c].v_samp_factor = 1;
  }
  if (spec.progressive) jpeg_simple_progression(&cinfo);
  if (!spec.scans.empty()) {
    cinfo.scan_info = spec.scans.data();
    cinfo.num_scans = int(spec.scans.size());
  }
  cinfo.arith_code = spec.arithmetic ? TRUE : FALSE;
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(&spec.pixels[std::size_t(cinfo.next_scanline) * spec.width * spec.components]);
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  Bytes out(buffer, buffer + size);
  jpeg_destroy_compress(&cinfo);
  std::free(buffer);
  return out;
}

JpegSpec gradientJpeg(int components, J_COLOR_SPACE color_space) {
  JpegSpec spec;
  spec.components = components;
  spec.color_space = color_space;
  for (int y = 0; y < spec.height; ++y) {
    for (int x = 0; x < spec.width; ++x) {
      for (int c = 0; c < components; ++c) spec.pixels.push_back(std::uint8_t(x * 16 + y * 3 + c * 50));
    }
  }
  return spec;
}

// The offset of a JPEG's first SOF0/SOF2 marker's height field.
std::size_t jpegFrameSizeOffset(const Bytes& jpeg) {
  for (std::size_t at = 2; at + 9 < jpeg.size(); ++at) {
    if (jpeg[at] == 0xff && (jpeg[at + 1] == 0xc0 || jpeg[at + 1] == 0xc2)) return at + 5;
  }
  ADD_FAILURE() << "no SOF marker";
  return 0;
}

// Every entry of the JPEG's 8-bit quantisation tables set to `value`: the entropy-coded
// coefficients stay valid, their dequantised values grow beyond any 8-bit image's.
void setQuantTables(Bytes& jpeg, std::uint8_t value) {
  for (std::size_t at = 2; at + 4 < jpeg.size() && jpeg[at + 1] != 0xda;) {
    const std::size_t length = std::size_t(jpeg[at + 2]) << 8 | jpeg[at + 3];
    if (jpeg[at + 1] == 0xdb) {
      for (std::size_t table = at + 4; table < at + 2 + length; table += 65) {
        std::fill(jpeg.begin() + std::ptrdiff_t(table + 1), jpeg.begin() + std::ptrdiff_t(table + 65), value);
      }
    }
    at += 2 + length;
  }
}

std::uint32_t checksum(const TextureImage& image) {
  return std::uint32_t(crc32(0L, image.rgba.data(), uInt(image.rgba.size())));
}

Bytes fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const std::string kModels = "/usr/share/assimp/models";

// ---- Decoding -----------------------------------------------------------------------------

// The models' PNG and JPEG files, sorted (directory order is the file system's).
std::vector<std::string> modelImages() {
  std::vector<std::string> paths;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(kModels)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](char c) { return char(std::tolower(c)); });
    if (extension == ".png" || extension == ".jpg" || extension == ".jpeg") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(TextureFile, EveryPngAndJpegOfTheTestModelsDecodes) {
  int pngs = 0, jpegs = 0;
  uLong jpeg_checksum = crc32(0L, Z_NULL, 0);
  for (const std::string& path : modelImages()) {
    SCOPED_TRACE(path);
    const TextureImage image = decodeTextureFile(path, kBudget);
    ASSERT_GT(image.width, 0);
    ASSERT_EQ(image.rgba.size(), std::size_t(image.width) * image.height * 4);
    if (!hasPngSignature(path)) {
      ++jpegs;
      jpeg_checksum = crc32(jpeg_checksum, image.rgba.data(), uInt(image.rgba.size()));
      continue;
    }
    ++pngs;
    // The same texels as the tool's image reader gives, rows reversed (all are 8-bit).
    const Rgba8Image top_first = readPng(path).image;
    ASSERT_EQ(top_first.width, image.width);
    ASSERT_EQ(top_first.height, image.height);
    const std::size_t row = std::size_t(image.width) * 4;
    for (int y = 0; y < image.height; ++y) {
      ASSERT_EQ(std::memcmp(&image.rgba[y * row], &top_first.pixels[(image.height - 1 - y) * row], row), 0) << y;
    }
  }
  EXPECT_EQ(pngs, 38);
  EXPECT_EQ(jpegs, 21);
  // Every JPEG's texels, in path order: the same with libjpeg-turbo's SIMD paths (AVX2,
  // SSE2: JSIMD_FORCESSE2=1) and without them (JSIMD_FORCENONE=1), docs/bad-input.md.
  EXPECT_EQ(jpeg_checksum, 3896027112u);
}

TEST(TextureFile, GreyExpandsToOpaqueGreyBottomRowFirst) {
  const TextureImage image = decode(eightBitPng(3, 2, 1, {10, 20, 30, 40, 50, 60}));
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 2);
  EXPECT_EQ(texel(image, 0, 0), (std::vector<int>{40, 40, 40, 255}));  // the file's bottom row
  EXPECT_EQ(texel(image, 2, 0), (std::vector<int>{60, 60, 60, 255}));
  EXPECT_EQ(texel(image, 0, 1), (std::vector<int>{10, 10, 10, 255}));  // the file's top row: t = 1
}

TEST(TextureFile, GreyAlphaKeepsItsAlpha) {
  const TextureImage image = decode(eightBitPng(2, 2, 2, {1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(texel(image, 0, 0), (std::vector<int>{5, 5, 5, 6}));
  EXPECT_EQ(texel(image, 1, 1), (std::vector<int>{3, 3, 3, 4}));
}

TEST(TextureFile, RgbIsOpaqueAndRgbaUnchanged) {
  const TextureImage rgb = decode(eightBitPng(1, 2, 3, {1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(texel(rgb, 0, 0), (std::vector<int>{4, 5, 6, 255}));
  EXPECT_EQ(texel(rgb, 0, 1), (std::vector<int>{1, 2, 3, 255}));
  const TextureImage rgba = decode(eightBitPng(1, 2, 4, {1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(texel(rgba, 0, 0), (std::vector<int>{5, 6, 7, 8}));
  EXPECT_EQ(texel(rgba, 0, 1), (std::vector<int>{1, 2, 3, 4}));
}

TEST(TextureFile, PaletteExpandsWithItsTrnsAlphas) {
  PngSpec spec = oneRow(3, PNG_COLOR_TYPE_PALETTE, {2, 1, 0});
  spec.palette = {{10, 20, 30}, {40, 50, 60}, {70, 80, 90}};
  spec.palette_alpha = {0, 128};  // the third entry has none: opaque
  const TextureImage image = decode(encodeWithLibpng(spec));
  EXPECT_EQ(texel(image, 0, 0), (std::vector<int>{70, 80, 90, 255}));
  EXPECT_EQ(texel(image, 1, 0), (std::vector<int>{40, 50, 60, 128}));
  EXPECT_EQ(texel(image, 2, 0), (std::vector<int>{10, 20, 30, 0}));
}

TEST(TextureFile, GreyColourKeyBecomesTransparent) {
  PngSpec spec = oneRow(2, PNG_COLOR_TYPE_GRAY, {7, 8});
  spec.grey_key = true;
  spec.grey_key_value = 7;
  const TextureImage image = decode(encodeWithLibpng(spec));
  EXPECT_EQ(texel(image, 0, 0), (std::vector<int>{7, 7, 7, 0}));
  EXPECT_EQ(texel(image, 1, 0), (std::vector<int>{8, 8, 8, 255}));
}

TEST(TextureFile, LowBitDepthGreyScalesExactly) {
  for (int depth : {1, 2, 4}) {
    const int levels = 1 << depth;
    Bytes row((levels * depth + 7) / 8, 0);
    for (int v = 0; v < levels; ++v) row[v * depth / 8] |= std::uint8_t(v << (8 - depth - (v * depth) % 8));
    PngSpec spec = oneRow(levels, PNG_COLOR_TYPE_GRAY, row);
    spec.bit_depth = depth;
    const TextureImage image = decode(encodeWithLibpng(spec));
    for (int v = 0; v < levels; ++v) {
      const int expected = v * 255 / (levels - 1);
      EXPECT_EQ(texel(image, v, 0), (std::vector<int>{expected, expected, expected, 255})) << depth << " bits";
    }
  }
}

TEST(TextureFile, SixteenBitChannelsRoundToNearest) {
  // Every 16-bit value once: round(v * 255 / 65535), not the high byte.
  PngSpec spec;
  spec.width = spec.height = 256;
  spec.color_type = PNG_COLOR_TYPE_GRAY;
  spec.bit_depth = 16;
  for (int y = 0; y < 256; ++y) {
    Bytes row;
    for (int x = 0; x < 256; ++x) row.insert(row.end(), {std::uint8_t(y), std::uint8_t(x)});
    spec.rows.push_back(row);
  }
  const TextureImage image = decode(encodeWithLibpng(spec));
  int mismatches = 0;
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      const unsigned v = unsigned(y) * 256 + unsigned(x);
      const int expected = int((v * 255 + 32767) / 65535);
      if (texel(image, x, 255 - y) != std::vector<int>{expected, expected, expected, 255}) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(TextureFile, InterlacedGivesTheSameTexels) {
  Bytes pixels;
  for (int i = 0; i < 13 * 11 * 3; ++i) pixels.push_back(std::uint8_t(i * 7));
  PngSpec spec;
  spec.width = 13;
  spec.height = 11;
  for (int y = 0; y < 11; ++y) spec.rows.emplace_back(pixels.begin() + y * 39, pixels.begin() + (y + 1) * 39);
  const TextureImage plain = decode(encodeWithLibpng(spec));
  spec.interlaced = true;
  EXPECT_EQ(decode(encodeWithLibpng(spec)).rgba, plain.rgba);
}

TEST(TextureFile, JpegBytesArePinned) {
  // A baseline 4:2:0 JPEG, a progressive one and one made here: a change of IDCT,
  // upsampling or smoothing changes these.
  EXPECT_EQ(checksum(decodeTextureFile(kModels + "/OBJ/SpiderTex.jpg", kBudget)), 1871256120u);
  EXPECT_EQ(checksum(decodeTextureFile(kModels + "/MS3D/jeep1.jpg", kBudget)), 1028559835u);
  EXPECT_EQ(checksum(decode(encodeJpeg(gradientJpeg(3, JCS_RGB)))), 4084928498u);
}

TEST(TextureFile, JpegCoefficientsNoImageHasDecodeAsLibjpegsCIdctDoes) {
  // Quality 100, then every quantiser 255: dequantised coefficients overflow the 16-bit
  // lanes of libjpeg-turbo's SIMD IDCTs, which then give other bytes on x86 (AVX2, SSE2) and
  // on ARM64 (NEON). The pinned value is its C IDCT's, the bytes of JSIMD_FORCENONE=1 on
  // both (docs/bad-input.md).
  JpegSpec spec = gradientJpeg(3, JCS_RGB);
  spec.quality = 100;
  std::uint32_t state = 7;
  for (std::uint8_t& sample : spec.pixels) sample = std::uint8_t((state = state * 1664525u + 1013904223u) >> 24);
  Bytes jpeg = encodeJpeg(spec);
  setQuantTables(jpeg, 255);
  EXPECT_EQ(checksum(decode(jpeg)), 275986133u);
}

TEST(TextureFile, JpegIsBottomRowFirstAndOpaque) {
  JpegSpec spec = gradientJpeg(1, JCS_GRAYSCALE);
  std::fill(spec.pixels.begin(), spec.pixels.begin() + spec.width * 8, 0);      // top half black
  std::fill(spec.pixels.begin() + spec.width * 8, spec.pixels.end(), 255);    // bottom half white
  const TextureImage image = decode(encodeJpeg(spec));
  ASSERT_EQ(image.width, 16);
  EXPECT_EQ(texel(image, 3, 0), (std::vector<int>{255, 255, 255, 255}));
  EXPECT_EQ(texel(image, 3, 15), (std::vector<int>{0, 0, 0, 255}));
}

TEST(TextureFile, ProgressiveAndArithmeticJpegsDecodeAsBaseline) {
  // Lossless re-orderings of the same coefficients: the same texels.
  const TextureImage baseline = decode(encodeJpeg(gradientJpeg(3, JCS_RGB)));
  JpegSpec progressive = gradientJpeg(3, JCS_RGB);
  progressive.progressive = true;
  EXPECT_EQ(decode(encodeJpeg(progressive)).rgba, baseline.rgba);
  JpegSpec arithmetic = gradientJpeg(3, JCS_RGB);
  arithmetic.arithmetic = true;
  EXPECT_EQ(decode(encodeJpeg(arithmetic)).rgba, baseline.rgba);
}

TEST(TextureFile, TextureBytesCountEveryMipLevel) {
  EXPECT_EQ(textureBytesWithMipmaps(1, 1), 4u);
  EXPECT_EQ(textureBytesWithMipmaps(2, 2), 20u);
  EXPECT_EQ(textureBytesWithMipmaps(4, 1), 28u);          // 4x1, 2x1, 1x1
  EXPECT_EQ(textureBytesWithMipmaps(3, 5), 60u + 8u + 4u);  // 3x5, 1x2, 1x1
  EXPECT_EQ(textureBytesWithMipmaps(16384, 16384), 1431655764u);  // 4 * (4^15 - 1) / 3
}

TEST(TextureFile, EmbeddedBytesAreDecodedUnderTheirLabel) {
  FileTexture texture;
  const Bytes bytes = eightBitPng(1, 1, 3, {9, 8, 7});
  texture.encoded = bytes;
  texture.label = "model.glb: image 0";
  EXPECT_EQ(texel(decodeFileTexture(texture, kBudget), 0, 0), (std::vector<int>{9, 8, 7, 255}));
  texture.encoded.resize(20);
  try {
    decodeFileTexture(texture, kBudget);
    ADD_FAILURE() << "a truncated embedded image decoded";
  } catch (const TextureFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("model.glb: image 0: ", 0), 0u) << e.what();
  }
}

// ---- Refusals -----------------------------------------------------------------------------

std::string fileRefusal(const std::string& path, std::uint64_t budget = kBudget) {
  try {
    decodeTextureFile(path, budget);
  } catch (const TextureFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " decoded without a refusal";
  return "";
}

TEST(TextureFileRefusals, MissingDirectoryAndOversizedFiles) {
  EXPECT_EQ(fileRefusal("/nonexistent/tex.png"), "/nonexistent/tex.png: no such texture file");
  EXPECT_EQ(fileRefusal("/tmp"), "/tmp: is a directory, not a texture file");
  const std::string spider = kModels + "/OBJ/SpiderTex.jpg";
  EXPECT_EQ(fileRefusal(spider, 1000).rfind(spider + ": the file alone (", 0), 0u);
}

TEST(TextureFileRefusals, NotAnImageSaysWhatItLooksLike) {
  EXPECT_EQ(refusal({}), "tex: not a PNG or JPEG image: it is empty");
  EXPECT_EQ(refusal({'G', 'I', 'F', '8', '9', 'a', 1, 0}), "tex: not a PNG or JPEG image: it looks like a GIF image");
  const std::string text = "{\"asset\": 1}";
  EXPECT_EQ(refusal(Bytes(text.begin(), text.end())),
            "tex: not a PNG or JPEG image: it looks like text, starting \"{\"asset\": 1}\"");
  EXPECT_EQ(refusal({0, 1, 2, 0xfe}), "tex: not a PNG or JPEG image: it starts with the bytes 00 01 02 fe");
  EXPECT_EQ(refusal({0x89, 'P', 'N'}), "tex: truncated within the image signature (3 bytes)");
  // A JPEG named .png is a JPEG: the signature decides.
  const Bytes jpeg = encodeJpeg(gradientJpeg(3, JCS_RGB));
  EXPECT_EQ(decodeTextureBytes(jpeg.data(), jpeg.size(), "named.png", kBudget).width, 16);
}

TEST(TextureFileRefusals, TruncatedOrCorruptPng) {
  Bytes pixels(64 * 64 * 3);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = std::uint8_t(i * 31 + i / 7);
  const Bytes png = eightBitPng(64, 64, 3, pixels);
  const Bytes truncated(png.begin(), png.begin() + std::ptrdiff_t(png.size() / 2));
  EXPECT_EQ(refusal(truncated), "tex: corrupt or truncated PNG: the data ends early (truncated)");
  const std::size_t idat = chunkOffset(png, "IDAT");
  const std::size_t idat_length = std::size_t(png[idat]) << 24 | png[idat + 1] << 16 | png[idat + 2] << 8 | png[idat + 3];
  Bytes bad_crc = png;
  bad_crc[idat + 8 + idat_length] ^= 1;
  EXPECT_EQ(refusal(bad_crc), "tex: corrupt or truncated PNG: IDAT: CRC error");
  Bytes bad_data = png;  // with its CRC made right again: zlib finds the damage
  bad_data[idat + 20] ^= 1;
  fixCrc(bad_data, idat);
  EXPECT_EQ(refusal(bad_data).rfind("tex: corrupt or truncated PNG: IDAT: ", 0), 0u);
  // One row more than the image data holds.
  EXPECT_EQ(refusal(withSize(png, 64, 65)), "tex: corrupt or truncated PNG: Not enough image data");
  // One row fewer: the data left over is refused too (libpng only warns).
  EXPECT_EQ(refusal(withSize(png, 64, 63)), "tex: corrupt or truncated PNG: IDAT: Too much image data");
}

TEST(TextureFileRefusals, BadCrcInAnAncillaryChunk) {
  PngSpec spec = oneRow(1, PNG_COLOR_TYPE_PALETTE, {0});
  spec.palette = {{1, 2, 3}};
  spec.palette_alpha = {5};
  Bytes png = encodeWithLibpng(spec);
  png[chunkOffset(png, "tRNS") + 8] ^= 1;
  EXPECT_EQ(refusal(png), "tex: corrupt or truncated PNG: tRNS: CRC error");
}

TEST(TextureFileRefusals, TruncatedOrCorruptJpeg) {
  const Bytes jpeg = fileBytes(kModels + "/OBJ/SpiderTex.jpg");
  const Bytes truncated(jpeg.begin(), jpeg.begin() + std::ptrdiff_t(jpeg.size() / 2));
  EXPECT_EQ(refusal(truncated), "tex: corrupt or unreadable JPEG: Premature end of JPEG file");
  // Stray bytes before the end marker: libjpeg warns and skips them.
  Bytes stray(jpeg.begin(), jpeg.end() - 2);
  stray.insert(stray.end(), {0x12, 0x34, 0xff, 0xd9});
  EXPECT_EQ(refusal(stray), "tex: corrupt or unreadable JPEG: Corrupt JPEG data: 2 extraneous bytes before marker 0xd9");
  const Bytes header_only(jpeg.begin(), jpeg.begin() + 40);
  EXPECT_EQ(refusal(header_only).rfind("tex: corrupt or unreadable JPEG: ", 0), 0u);
}

TEST(TextureFileRefusals, HeadersLargerThanTheLimit) {
  const Bytes png = eightBitPng(1, 1, 3, {1, 2, 3});
  EXPECT_EQ(refusal(withSize(png, 1000000, 1000000)),
            "tex: the header says 1000000 x 1000000 texels; a texture is at most 16384 x 16384");
  EXPECT_EQ(refusal(withSize(png, 16385, 1)),
            "tex: the header says 16385 x 1 texels; a texture is at most 16384 x 16384");
  EXPECT_EQ(refusal(withSize(png, 0x7fffffff, 0x7fffffff)),
            "tex: the header says 2147483647 x 2147483647 texels; a texture is at most 16384 x 16384");
  Bytes jpeg = encodeJpeg(gradientJpeg(3, JCS_RGB));
  const std::size_t at = jpegFrameSizeOffset(jpeg);
  jpeg[at] = 0x4e, jpeg[at + 1] = 0x20;  // height 20000
  EXPECT_EQ(refusal(jpeg), "tex: the header says 16 x 20000 texels; a texture is at most 16384 x 16384");
}

TEST(TextureFileRefusals, OverTheMemoryBudget) {
  const Bytes png = eightBitPng(1, 1, 3, {1, 2, 3});
  EXPECT_EQ(refusal(withSize(png, 1000, 1000), "tex", 5000000),
            "tex: 1000 x 1000 texels need 5332856 bytes with their mipmaps, more than the memory limit of 5000000 "
            "bytes; raise it with --max-memory");
  const Bytes jpeg = encodeJpeg(gradientJpeg(3, JCS_RGB));
  EXPECT_EQ(refusal(jpeg, "tex", 1000),
            "tex: 16 x 16 texels need 1364 bytes with their mipmaps, more than the memory limit of 1000 bytes; "
            "raise it with --max-memory");
  EXPECT_EQ(decode(jpeg, 1364).width, 16);
}

TEST(TextureFileRefusals, JpegDecoderOverTheMemoryBudget) {
  // A progressive 4:4:4 colour JPEG keeps 6 bytes of coefficients a texel while it decodes,
  // more than its texture's 16/3: within the texture budget, over libjpeg's.
  JpegSpec spec;
  spec.width = spec.height = 256;
  spec.progressive = true;
  spec.full_chroma = true;
  for (int i = 0; i < 256 * 256 * 3; ++i) spec.pixels.push_back(std::uint8_t(i % 251));
  const Bytes jpeg = encodeJpeg(spec);
  const std::uint64_t texture = textureBytesWithMipmaps(256, 256);
  EXPECT_EQ(refusal(jpeg, "tex", texture),
            "tex: decoding this JPEG takes more than the memory limit of 349524 bytes; raise it with --max-memory");
  EXPECT_EQ(decode(jpeg, 2 * texture).width, 256);
}

TEST(TextureFileRefusals, CmykJpeg) {
  EXPECT_EQ(refusal(encodeJpeg(gradientJpeg(4, JCS_CMYK))),
            "tex: a CMYK JPEG; a texture JPEG is grey or colour (YCbCr or RGB)");
  EXPECT_EQ(refusal(encodeJpeg(gradientJpeg(2, JCS_UNKNOWN))), "tex: a JPEG of 2 components; a texture is grey or colour");
}

TEST(TextureFileRefusals, JpegWithTooManyScans) {
  // A valid progressive grey JPEG of 631 scans: DC, then each AC coefficient alone in ten
  // successive-approximation steps (Al 9 down to 0).
  JpegSpec spec = gradientJpeg(1, JCS_GRAYSCALE);
  spec.scans.push_back({1, {0}, 0, 0, 0, 0});
  for (int k = 1; k < 64; ++k) {
    spec.scans.push_back({1, {0}, k, k, 0, 9});
    for (int al = 8; al >= 0; --al) spec.scans.push_back({1, {0}, k, k, al + 1, al});
  }
  ASSERT_GT(spec.scans.size(), std::size_t(kMaxJpegScans));
  EXPECT_EQ(refusal(encodeJpeg(spec)), "tex: corrupt or unreadable JPEG: more than 500 scans");
  spec.scans.resize(1 + 10 * 40);  // 401 scans: decodes
  spec.scans.push_back({1, {0}, 41, 63, 0, 0});
  EXPECT_EQ(decode(encodeJpeg(spec)).width, 16);
}

}  // namespace
}  // namespace ffraster
