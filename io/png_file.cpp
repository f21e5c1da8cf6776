// PNG files: the band-parallel encoder and the libpng reader; see png_file.h.
#include <io/png_file.h>

#include <io/file_writer.h>
#include <raster/huge_pages.h>

#include <png.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

// ---- Chunks -------------------------------------------------------------------------------

void putBigEndian32(std::string& out, std::uint32_t value) {
  const char bytes[4] = {char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
  out.append(bytes, 4);
}

// A whole chunk: length, type, data (appended by `put_data`), CRC of type and data.
template <typename PutData>
void putChunkWith(std::string& out, const char type[4], PutData&& put_data) {
  const std::size_t length_at = out.size();
  putBigEndian32(out, 0);
  const std::size_t crc_start = out.size();
  out.append(type, 4);
  put_data(out);
  const std::uint32_t length = std::uint32_t(out.size() - crc_start - 4);
  for (int k = 0; k < 4; ++k) out[length_at + k] = char(length >> (24 - 8 * k));
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(out.data() + crc_start), uInt(out.size() - crc_start));
  putBigEndian32(out, std::uint32_t(crc));
}

void putChunk(std::string& out, const char type[4], const std::string& data) {
  putChunkWith(out, type, [&](std::string& o) { o += data; });
}

// The sRGB chunk's rendering intent (PNG 1.2, 11.3.3.5): 0 is perceptual.
constexpr int kSrgbPerceptual = 0;

std::string headerChunkData(int width, int height) {
  std::string data;
  putBigEndian32(data, std::uint32_t(width));
  putBigEndian32(data, std::uint32_t(height));
  data += std::string{char(8), char(6), char(0), char(0), char(0)};  // 8-bit RGBA, deflate, no interlace
  return data;
}

std::string textChunkData(const std::string& key, const std::string& value) {
  if (key.empty() || key.size() > 79 || key.find('\0') != std::string::npos || value.find('\0') != std::string::npos) {
    throw ImageFileError("PNG text key '" + key + "': needs 1-79 bytes and no NUL in key or value");
  }
  return key + '\0' + value;
}

// ---- Filtering ----------------------------------------------------------------------------

constexpr int kBytesPerPixel = 4;

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Filter `type` of `row` (above: the previous row, or zeros) into out[0..n). One loop per
// type, so each is a simple pass the compiler vectorises.
void filterRow(int type, const std::uint8_t* row, const std::uint8_t* above, std::size_t n, std::uint8_t* out) {
  constexpr std::size_t bpp = kBytesPerPixel;
  switch (type) {
    case 0:
      std::memcpy(out, row, n);
      return;
    case 1:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = row[i];
      for (std::size_t i = bpp; i < n; ++i) out[i] = std::uint8_t(row[i] - row[i - bpp]);
      return;
    case 2:
      for (std::size_t i = 0; i < n; ++i) out[i] = std::uint8_t(row[i] - above[i]);
      return;
    case 3:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = std::uint8_t(row[i] - above[i] / 2);
      for (std::size_t i = bpp; i < n; ++i) out[i] = std::uint8_t(row[i] - (row[i - bpp] + above[i]) / 2);
      return;
    default:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = std::uint8_t(row[i] - above[i]);  // paeth(0, b, 0) = b
      for (std::size_t i = bpp; i < n; ++i) {
        out[i] = std::uint8_t(row[i] - paeth(row[i - bpp], above[i], above[i - bpp]));
      }
      return;
  }
}

// libpng's heuristic: the filtered row whose bytes, read as signed, sum smallest in magnitude.
// Summed in 32 bits over stretches of 2^24 bytes (of at most 128 each: no overflow), which
// the compiler vectorises wider than a 64-bit sum.
std::uint64_t filteredCost(const std::uint8_t* bytes, std::size_t n) {
  constexpr std::size_t kStretch = std::size_t{1} << 24;
  std::uint64_t total = 0;
  for (std::size_t start = 0; start < n; start += kStretch) {
    const std::size_t end = std::min(n, start + kStretch);
    std::uint32_t sum = 0;
    for (std::size_t i = start; i < end; ++i) sum += bytes[i] < 128 ? bytes[i] : 256u - bytes[i];
    total += sum;
  }
  return total;
}

// One filtered row: the filter byte, then the bytes. Each filter is tried into a candidate
// buffer, which becomes the best one when it costs less (the first of equal costs wins):
// one copy a row, not one per improvement.
void filterBestRow(const std::uint8_t* row, const std::uint8_t* above, std::size_t n, bool none_only,
                   std::uint8_t* out, std::vector<std::uint8_t>& scratch) {
  if (none_only) {
    out[0] = 0;
    std::memcpy(out + 1, row, n);
    return;
  }
  scratch.resize(2 * n);
  std::uint8_t* best = scratch.data();
  std::uint8_t* candidate = scratch.data() + n;
  std::uint64_t best_cost = ~std::uint64_t(0);
  for (int type = 0; type < 5; ++type) {
    filterRow(type, row, above, n, candidate);
    const std::uint64_t cost = filteredCost(candidate, n);
    if (cost < best_cost) {
      best_cost = cost;
      out[0] = std::uint8_t(type);
      std::swap(best, candidate);
    }
  }
  std::memcpy(out + 1, best, n);
}

// Not value-initialised: every byte is written, and zeroing 8 MB is a measurable part of a
// frame. Huge-page backed, and reused from frame to frame (raster/huge_pages.h).
using ByteBuffer = HugePageVector<std::uint8_t>;

ByteBuffer filterImage(int width, int height, const std::uint8_t* rgba, bool none_only) {
  const std::size_t row_bytes = std::size_t(width) * kBytesPerPixel;
  ByteBuffer filtered(std::size_t(height) * (row_bytes + 1));
  const std::vector<std::uint8_t> zeros(row_bytes, 0);
  tbb::parallel_for(0, height, [&](int y) {
    thread_local std::vector<std::uint8_t> scratch;
    const std::uint8_t* above = y > 0 ? rgba + (y - 1) * row_bytes : zeros.data();
    filterBestRow(rgba + y * row_bytes, above, row_bytes, none_only, filtered.data() + y * (row_bytes + 1), scratch);
  });
  return filtered;
}

// ---- Deflate in bands ---------------------------------------------------------------------

struct DeflatedBand {
  ByteBuffer bytes;
  std::size_t size = 0;
  uLong adler = 0;
  std::size_t input_size = 0;
};

// A raw deflate stream at `level`, kept by each thread and reset for every band: zlib's
// 270 KB of state are allocated (and their pages faulted in) once per thread, not per band.
// deflateReset leaves a stream exactly as deflateInit2 made it.
class ThreadDeflater {
 public:
  ~ThreadDeflater() {
    if (level_ >= 0) deflateEnd(&z_);
  }
  z_stream& stream(int level) {
    if (level_ == level) {
      if (deflateReset(&z_) != Z_OK) throw std::runtime_error("PNG: deflateReset failed");
      return z_;
    }
    if (level_ >= 0) deflateEnd(&z_);
    level_ = -1;
    z_ = z_stream{};
    if (deflateInit2(&z_, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
    level_ = level;
    return z_;
  }

 private:
  z_stream z_{};
  int level_ = -1;
};

DeflatedBand deflateBand(const std::uint8_t* start, std::size_t size, const std::uint8_t* stream_start,
                         int level, bool last) {
  thread_local ThreadDeflater deflater;
  z_stream& z = deflater.stream(level);
  // Primed with the window before the band, so splitting costs almost nothing in size.
  const std::size_t dictionary = std::min<std::size_t>(32768, std::size_t(start - stream_start));
  if (dictionary > 0) deflateSetDictionary(&z, start - dictionary, uInt(dictionary));
  DeflatedBand band;
  const std::size_t capacity = deflateBound(&z, uLong(size)) + 16;
  band.bytes.resize(capacity);
  z.next_in = const_cast<Bytef*>(start);
  z.avail_in = uInt(size);
  z.next_out = band.bytes.data();
  z.avail_out = uInt(capacity);
  const int result = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool complete = last ? result == Z_STREAM_END : (result == Z_OK && z.avail_in == 0);
  band.size = capacity - z.avail_out;
  if (!complete) throw std::runtime_error("PNG: deflate did not finish a band");
  band.adler = adler32(adler32(0L, Z_NULL, 0), start, uInt(size));
  band.input_size = size;
  return band;
}

// The zlib header: deflate, 32 KiB window, FLEVEL from the level (informative only).
std::string zlibHeader(int level) {
  const int flevel = level <= 1 ? 0 : level <= 5 ? 1 : level == 6 ? 2 : 3;
  const int cmf = 0x78;
  int flg = flevel << 6;
  flg += 31 - ((cmf * 256 + flg) % 31);
  return std::string{char(cmf), char(flg)};
}

// The IDAT chunk's data, appended to `out` (its length and CRC around it by the caller).
void appendImageData(std::string& out, int width, int height, const std::uint8_t* rgba, int level) {
  const ByteBuffer filtered = filterImage(width, height, rgba, level == 0);
  const std::size_t row_bytes = std::size_t(width) * kBytesPerPixel + 1;
  const int bands = (height + kPngBandRows - 1) / kPngBandRows;
  std::vector<DeflatedBand> deflated(static_cast<std::size_t>(bands));
  tbb::parallel_for(0, bands, [&](int b) {
    const int first = b * kPngBandRows, last = std::min(height, first + kPngBandRows);
    deflated[b] = deflateBand(filtered.data() + first * row_bytes, std::size_t(last - first) * row_bytes,
                              filtered.data(), level, b == bands - 1);
  });
  std::size_t total = 2 + 4;
  for (const DeflatedBand& band : deflated) total += band.size;
  out.reserve(out.size() + total + 64);
  out += zlibHeader(level);
  uLong adler = adler32(0L, Z_NULL, 0);
  for (const DeflatedBand& band : deflated) {
    out.append(reinterpret_cast<const char*>(band.bytes.data()), band.size);
    adler = adler32_combine(adler, band.adler, z_off_t(band.input_size));
  }
  putBigEndian32(out, std::uint32_t(adler));
}

// ---- Reading ------------------------------------------------------------------------------

struct PngReadError {
  std::string message;
  std::string first_warning;  // refuses the file when PngDecodeOptions::strict
};

extern "C" void throwPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngReadError*>(png_get_error_ptr(png));
  error->message = message;
  png_longjmp(png, 1);
}

// Warnings are noted, not thrown: libpng expects its warning callback to return.
extern "C" void notePngWarning(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngReadError*>(png_get_error_ptr(png));
  if (error->first_warning.empty()) error->first_warning = message;
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

// Bytes in memory, read through png_set_read_fn.
struct PngMemorySource {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t position = 0;
};

extern "C" void readPngMemory(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<PngMemorySource*>(png_get_io_ptr(png));
  if (length > source->size - source->position) png_error(png, "the data ends early (truncated)");
  std::memcpy(out, source->data + source->position, length);
  source->position += length;
}

void collectText(png_structp png, png_infop info, FileMetadata& text) {
  png_textp entries = nullptr;
  const int count = png_get_text(png, info, &entries, nullptr);
  for (int i = 0; i < count; ++i) {
    const std::size_t length = entries[i].compression >= PNG_ITXT_COMPRESSION_NONE ? entries[i].itxt_length
                                                                                   : entries[i].text_length;
    text.emplace_back(entries[i].key, std::string(entries[i].text ? entries[i].text : "", length));
  }
}

void applyLimits(png_structp png, const PngDecodeOptions& options) {
  if (options.max_width > 0 && options.max_height > 0) {
    png_set_user_limits(png, options.max_width, options.max_height);
  }
  if (options.max_chunk_bytes > 0) png_set_chunk_malloc_max(png, options.max_chunk_bytes);
  if (!options.strict) return;
  png_set_benign_errors(png, 0);
  png_set_crc_action(png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
  // Negative count: every chunk but IHDR, PLTE, tRNS, IDAT and IEND, known or not.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
}

// Asks libpng for 8-bit RGBA whatever the file holds.
void requestRgba8(png_structp png, png_infop info, const PngDecodeOptions& options) {
  png_set_expand(png);
  if (options.round_16_bit) {
    png_set_scale_16(png);
  } else {
    png_set_strip_16(png);
  }
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
}

// The libpng calls, reading `file` or else `memory`; returns false after a libpng error
// (error.message set). Every C++ object lives from before the setjmp: a longjmp skips no
// destructor.
bool decodePng(std::FILE* file, PngMemorySource* memory, const PngDecodeOptions& options, PngContents& contents,
               PngReadError& error) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, throwPngError, notePngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  png_infop end_info = info ? png_create_info_struct(png) : nullptr;
  if (!end_info) {
    png_destroy_read_struct(&png, &info, nullptr);
    error.message = "out of memory";
    return false;
  }
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, &end_info);
    return false;
  }
  if (file) {
    png_init_io(png, file);
  } else {
    png_set_read_fn(png, memory, readPngMemory);
  }
  applyLimits(png, options);
  png_read_info(png, info);
  requestRgba8(png, info, options);
  Rgba8Image& image = contents.image;
  image.width = int(png_get_image_width(png, info));
  image.height = int(png_get_image_height(png, info));
  const std::size_t bytes = std::size_t(image.width) * image.height * 4;
  image.pixels.reserve(bytes);
  adviseHugePages(image.pixels.data(), bytes);  // an HD image: 2 thousand page faults otherwise
  image.pixels.resize(bytes);
  rows.resize(std::size_t(image.height));
  for (int y = 0; y < image.height; ++y) {
    const int row = options.bottom_row_first ? image.height - 1 - y : y;
    rows[y] = image.pixels.data() + std::size_t(row) * image.width * 4;
  }
  png_read_image(png, rows.data());
  png_read_end(png, end_info);
  collectText(png, info, contents.text);
  collectText(png, end_info, contents.text);
  png_destroy_read_struct(&png, &info, &end_info);
  return true;
}

}  // namespace

std::string encodePng(int width, int height, const std::uint8_t* rgba, int compression, const FileMetadata& metadata) {
  if (width <= 0 || height <= 0) throw ImageFileError("PNG: the image is empty");
  const int level = std::clamp(compression, 0, 9);
  std::string out("\x89PNG\r\n\x1a\n", 8);
  putChunk(out, "IHDR", headerChunkData(width, height));
  putChunk(out, "sRGB", std::string(1, char(kSrgbPerceptual)));
  for (const auto& [key, value] : metadata) putChunk(out, "tEXt", textChunkData(key, value));
  putChunkWith(out, "IDAT", [&](std::string& o) { appendImageData(o, width, height, rgba, level); });
  putChunk(out, "IEND", std::string());
  return out;
}

void writePng(const std::string& path, int width, int height, const std::uint8_t* rgba, int compression,
              const FileMetadata& metadata) {
  std::string bytes;
  try {
    bytes = encodePng(width, height, rgba, compression, metadata);
  } catch (const ImageFileError& e) {
    throw ImageFileError(path + ": " + e.what());
  }
  writeFileAtomically(path, bytes);
}

bool hasPngSignature(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  unsigned char signature[8];
  return file && std::fread(signature, 1, 8, file.get()) == 8 && png_sig_cmp(signature, 0, 8) == 0;
}

PngContents readPng(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw IoError(systemErrorMessage(path, errno));
  PngContents contents;
  PngReadError error;
  if (!decodePng(file.get(), nullptr, PngDecodeOptions{}, contents, error)) {
    throw ImageFileError(path + ": " + error.message);
  }
  return contents;
}

PngContents decodePngBytes(const std::uint8_t* data, std::size_t size, const PngDecodeOptions& options) {
  PngMemorySource memory{data, size, 0};
  PngContents contents;
  PngReadError error;
  if (!decodePng(nullptr, &memory, options, contents, error)) throw ImageFileError(error.message);
  if (options.strict && !error.first_warning.empty()) throw ImageFileError(error.first_warning);
  return contents;
}

}  // namespace ffraster
