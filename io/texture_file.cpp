// Texture images: the format by signature, the size checks, and the JPEG decoder; PNG goes
// through io/png_file.h's libpng reader. See texture_file.h.
#include <io/texture_file.h>

#include <io/png_file.h>
#include <raster/texture_object.h>

// jpeglib.h needs size_t and FILE declared before it.
#include <cstdio>
#include <jpeglib.h>
#include <jerror.h>
#include <jpegint.h>  // struct jpeg_inverse_dct: the IDCT of each component

#include <algorithm>
#include <cctype>
#include <climits>
#include <csetjmp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace ffraster {

namespace {

[[noreturn]] void refuse(const std::string& label, const std::string& reason) {
  throw TextureFileError(label + ": " + reason);
}

// ---- What the bytes are -------------------------------------------------------------------

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint8_t kJpegSignature[3] = {0xff, 0xd8, 0xff};

bool startsWith(const std::uint8_t* data, std::size_t size, const void* prefix, std::size_t length) {
  return size >= length && std::memcmp(data, prefix, length) == 0;
}

// Other formats' signatures, to say what a refused file looks like.
struct KnownSignature {
  const char* bytes;
  std::size_t length;
  const char* name;
};
constexpr KnownSignature kOtherFormats[] = {
    {"GIF8", 4, "a GIF image"},          {"BM", 2, "a BMP image"},
    {"II*\0", 4, "a TIFF image"},        {"MM\0*", 4, "a TIFF image"},
    {"DDS ", 4, "a DDS texture"},        {"\xabKTX", 4, "a KTX texture"},
    {"v/1\x01", 4, "an OpenEXR image"},  {"#?RADIANCE", 10, "a Radiance HDR image"},
    {"\0\0\0\x0cjP  ", 8, "a JPEG 2000 image"}, {"\xff\x0a", 2, "a JPEG XL image"},
    {"\x1f\x8b", 2, "gzip data"},        {"PK\x03\x04", 4, "a ZIP archive"},
    {"glTF", 4, "a GLB model"},
};

std::string hexBytes(const std::uint8_t* data, std::size_t count) {
  static const char digits[] = "0123456789abcdef";
  std::string hex;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) hex += ' ';
    hex += digits[data[i] >> 4];
    hex += digits[data[i] & 15];
  }
  return hex;
}

std::string describeContent(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return "it is empty";
  if (startsWith(data, size, "RIFF", 4) && size >= 12 && std::memcmp(data + 8, "WEBP", 4) == 0) {
    return "it looks like a WebP image";
  }
  for (const KnownSignature& format : kOtherFormats) {
    if (startsWith(data, size, format.bytes, format.length)) return std::string("it looks like ") + format.name;
  }
  const std::size_t shown = std::min<std::size_t>(size, 16);
  const bool text = std::all_of(data, data + shown, [](std::uint8_t c) {
    return std::isprint(c) || c == '\n' || c == '\r' || c == '\t';
  });
  if (text) {
    std::string start(reinterpret_cast<const char*>(data), shown);
    std::replace_if(start.begin(), start.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
    return "it looks like text, starting \"" + start + "\"";
  }
  return "it starts with the bytes " + hexBytes(data, std::min<std::size_t>(size, 8));
}

// ---- Sizes --------------------------------------------------------------------------------

std::string dimensions(std::uint64_t width, std::uint64_t height) {
  return std::to_string(width) + " x " + std::to_string(height);
}

void checkSize(const std::string& label, std::uint64_t width, std::uint64_t height, std::uint64_t max_bytes) {
  if (width == 0 || height == 0) refuse(label, "the header says " + dimensions(width, height) + " texels");
  if (width > std::uint64_t(kMaxTextureSize) || height > std::uint64_t(kMaxTextureSize)) {
    refuse(label, "the header says " + dimensions(width, height) + " texels; a texture is at most " +
                      dimensions(kMaxTextureSize, kMaxTextureSize));
  }
  const std::uint64_t bytes = textureBytesWithMipmaps(int(width), int(height));
  if (bytes > max_bytes) {
    refuse(label, dimensions(width, height) + " texels need " + std::to_string(bytes) +
                      " bytes with their mipmaps, more than the memory limit of " + std::to_string(max_bytes) +
                      " bytes; raise it with --max-memory");
  }
}

// ---- PNG ----------------------------------------------------------------------------------

std::uint32_t bigEndian32(const std::uint8_t* bytes) {
  return std::uint32_t(bytes[0]) << 24 | std::uint32_t(bytes[1]) << 16 | std::uint32_t(bytes[2]) << 8 | bytes[3];
}

TextureImage decodePngTexture(const std::uint8_t* data, std::size_t size, const std::string& label,
                              std::uint64_t max_bytes) {
  // PNG's first chunk is IHDR, width and height at bytes 16 and 20: the sizes are checked
  // here, before libpng allocates anything for them (libpng refuses a file without one).
  if (size >= 24 && std::memcmp(data + 12, "IHDR", 4) == 0) {
    checkSize(label, bigEndian32(data + 16), bigEndian32(data + 20), max_bytes);
  }
  PngDecodeOptions options;
  options.bottom_row_first = true;
  options.round_16_bit = true;
  options.strict = true;
  options.max_width = options.max_height = kMaxTextureSize;
  options.max_chunk_bytes = std::size_t(std::min<std::uint64_t>(max_bytes, SIZE_MAX));
  PngContents contents;
  try {
    contents = decodePngBytes(data, size, options);
  } catch (const ImageFileError& e) {
    refuse(label, std::string("corrupt or truncated PNG: ") + e.what());
  }
  TextureImage image;
  image.width = contents.image.width;
  image.height = contents.image.height;
  image.rgba = std::move(contents.image.pixels);
  return image;
}

// ---- JPEG ---------------------------------------------------------------------------------

// libjpeg's C accurate integer IDCT (jidctint.c): exported by libjpeg62-turbo, declared in a
// header it does not install.
extern "C" void jpeg_idct_islow(j_decompress_ptr cinfo, jpeg_component_info* component, JCOEFPTR coefficients,
                                JSAMPARRAY output, JDIMENSION output_column);

// libjpeg's error manager, extended with the jump back into decodeJpegTexture.
struct JpegErrors {
  jpeg_error_mgr manager;  // first: libjpeg sees a jpeg_error_mgr*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
};

extern "C" void jpegErrorExit(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, errors->message);
  std::longjmp(errors->jump, 1);
}

// Level -1 is a warning: corrupt data that libjpeg would go on to fill (with grey, for a
// premature end). It refuses the file, as TurboJPEG's TJFLAG_STOPONWARNING does.
extern "C" void jpegEmitMessage(j_common_ptr cinfo, int level) {
  if (level < 0) jpegErrorExit(cinfo);
}

extern "C" void jpegCountScans(j_common_ptr cinfo) {
  auto* decompress = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (decompress->input_scan_number > kMaxJpegScans) {
    auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
    std::snprintf(errors->message, sizeof errors->message, "more than %d scans", kMaxJpegScans);
    std::longjmp(errors->jump, 1);
  }
}

// The decompressor and its managers; destroyed (with every libjpeg allocation, which live
// in its pools) whichever way decodeJpegTexture leaves.
struct JpegDecoder {
  jpeg_decompress_struct cinfo{};
  JpegErrors errors{};
  jpeg_progress_mgr progress{};
  bool created = false;
  ~JpegDecoder() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

void checkJpegColours(const std::string& label, const jpeg_decompress_struct& cinfo) {
  if (cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK) {
    refuse(label, "a CMYK JPEG; a texture JPEG is grey or colour (YCbCr or RGB)");
  }
  if (cinfo.num_components != 1 && cinfo.num_components != 3) {
    refuse(label, "a JPEG of " + std::to_string(cinfo.num_components) + " components; a texture is grey or colour");
  }
}

// The decoder settings that decide the bytes, set explicitly (docs/determinism.md).
void requestRgba8(jpeg_decompress_struct& cinfo, std::uint64_t max_bytes) {
  cinfo.out_color_space = JCS_EXT_RGBA;  // alpha 255; grey replicated
  cinfo.dct_method = JDCT_ISLOW;
  cinfo.do_fancy_upsampling = TRUE;
  cinfo.do_block_smoothing = FALSE;
  cinfo.quantize_colors = FALSE;
  cinfo.scale_num = cinfo.scale_denom = 1;
  cinfo.mem->max_memory_to_use = long(std::min<std::uint64_t>(max_bytes, LONG_MAX));
}

// After a libjpeg error: its own memory beyond the budget (a progressive file's coefficients,
// 2 bytes a sample, can take more than the texture) or the reason for the refusal.
[[noreturn]] void refuseJpeg(const std::string& label, const JpegDecoder& decoder, std::uint64_t max_bytes) {
  const int code = decoder.errors.manager.msg_code;
  if (code == JERR_NO_BACKING_STORE || code == JERR_OUT_OF_MEMORY) {
    refuse(label, "decoding this JPEG takes more than the memory limit of " + std::to_string(max_bytes) +
                      " bytes; raise it with --max-memory");
  }
  refuse(label, std::string("corrupt or unreadable JPEG: ") + decoder.errors.message);
}

// libjpeg-turbo's SIMD IDCTs (SSE2, AVX2, NEON) compute in 16-bit lanes, its C IDCT in 32
// bits: they agree on every coefficient an 8-bit image produces, but a file's coefficients
// can be anything, and where they overflow x86 and ARM64 give different bytes. So every
// component goes through the C IDCT (set after jpeg_start_decompress, which picks the
// IDCTs; the one output pass keeps them). Upsampling and colour conversion keep their SIMD
// code: their inputs are 8-bit samples, on which it equals the C code.
void useTheCIdct(const std::string& label, jpeg_decompress_struct& cinfo) {
  for (int c = 0; c < cinfo.num_components; ++c) {
    if (cinfo.comp_info[c].DCT_scaled_size != DCTSIZE) refuse(label, "libjpeg chose a scaled IDCT");
    cinfo.idct->inverse_DCT[c] = jpeg_idct_islow;
  }
}

// Between the setjmp and the end, no C++ object is constructed while libjpeg runs: its
// longjmp skips no destructor.
TextureImage decodeJpegTexture(const std::uint8_t* data, std::size_t size, const std::string& label,
                               std::uint64_t max_bytes) {
  JpegDecoder decoder;
  TextureImage image;
  decoder.cinfo.err = jpeg_std_error(&decoder.errors.manager);
  decoder.errors.manager.error_exit = jpegErrorExit;
  decoder.errors.manager.emit_message = jpegEmitMessage;
  if (setjmp(decoder.errors.jump)) refuseJpeg(label, decoder, max_bytes);
  jpeg_create_decompress(&decoder.cinfo);
  decoder.created = true;
  decoder.progress.progress_monitor = jpegCountScans;
  decoder.cinfo.progress = &decoder.progress;
  jpeg_mem_src(&decoder.cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&decoder.cinfo, TRUE);
  checkJpegColours(label, decoder.cinfo);
  checkSize(label, decoder.cinfo.image_width, decoder.cinfo.image_height, max_bytes);
  requestRgba8(decoder.cinfo, max_bytes);
  jpeg_start_decompress(&decoder.cinfo);
  useTheCIdct(label, decoder.cinfo);
  if (decoder.cinfo.output_components != 4 || decoder.cinfo.output_width != decoder.cinfo.image_width ||
      decoder.cinfo.output_height != decoder.cinfo.image_height) {
    refuse(label, "libjpeg did not decode the JPEG to full-size RGBA");
  }
  image.width = int(decoder.cinfo.output_width);
  image.height = int(decoder.cinfo.output_height);
  image.rgba.resize(std::size_t(image.width) * image.height * 4);
  while (decoder.cinfo.output_scanline < decoder.cinfo.output_height) {
    JSAMPROW row = image.rgba.data() + std::size_t(image.height - 1 - decoder.cinfo.output_scanline) * image.width * 4;
    jpeg_read_scanlines(&decoder.cinfo, &row, 1);
  }
  jpeg_finish_decompress(&decoder.cinfo);
  return image;
}

}  // namespace

std::shared_ptr<const TextureObject> readTextureObject(const FileTexture& texture, std::uint64_t max_bytes) {
  const TextureImage image = decodeFileTexture(texture, max_bytes);
  return std::make_shared<const TextureObject>(image.width, image.height, image.rgba.data());
}

std::uint64_t textureBytesWithMipmaps(int width, int height) {
  return textureBytesNeeded(std::max(width, 1), std::max(height, 1));  // the texture object's own count
}

TextureImage decodeTextureBytes(const std::uint8_t* data, std::size_t size, const std::string& label,
                                std::uint64_t max_bytes) {
  if (startsWith(data, size, kPngSignature, sizeof kPngSignature)) {
    return decodePngTexture(data, size, label, max_bytes);
  }
  if (startsWith(data, size, kJpegSignature, sizeof kJpegSignature)) {
    return decodeJpegTexture(data, size, label, max_bytes);
  }
  if (size > 0 && (startsWith(kPngSignature, sizeof kPngSignature, data, size) ||
                   startsWith(kJpegSignature, sizeof kJpegSignature, data, size))) {
    refuse(label, "truncated within the image signature (" + std::to_string(size) + " bytes)");
  }
  refuse(label, "not a PNG or JPEG image: " + describeContent(data, size));
}

TextureImage decodeTextureFile(const std::string& path, std::uint64_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) refuse(path, "no such texture file");
  if (error) refuse(path, "cannot be accessed: " + error.message());
  if (fs::is_directory(status)) refuse(path, "is a directory, not a texture file");
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) refuse(path, "cannot be read: " + error.message());
  if (size > max_bytes) {
    refuse(path, "the file alone (" + std::to_string(size) + " bytes) is more than the memory limit of " +
                     std::to_string(max_bytes) + " bytes; raise it with --max-memory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, "cannot be opened for reading");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (std::size_t(in.gcount()) != bytes.size()) refuse(path, "cannot be read to its end");
  return decodeTextureBytes(bytes.data(), bytes.size(), path, max_bytes);
}

TextureImage decodeFileTexture(const FileTexture& texture, std::uint64_t max_bytes) {
  if (!texture.encoded.empty()) {
    return decodeTextureBytes(texture.encoded.data(), texture.encoded.size(), texture.label, max_bytes);
  }
  return decodeTextureFile(texture.path, max_bytes);
}

}  // namespace ffraster
