// OpenEXR scan-line files written from rows that the caller computes on demand.
//
// Contract: writeExrFile writes a single-part scan-line file of width x height (data window
// = display window from (0, 0), increasing y, pixel aspect 1, screen window (0, 0) / 1, as
// OpenEXR's C++ library writes them) with the given
// channels and attributes. Channels may come in any order: the file stores them sorted by
// name. Each channel supplies its own rows: fill(y, row) writes the `width` values of row y
// in the channel's type, in the machine's (little-endian) order, to `row`, which is aligned
// for that type. Rows are asked for in any
// order and from several threads at once, so fill must only read shared state.
//
// kNone, kZips and kZip (the default, and the one worth making fast: an HD frame with every
// AOV is 166 MB before compression) are encoded here and written chunk by chunk through
// OpenEXRCore's exr_write_scanline_chunk: the chunks (16 rows for ZIP, 1 for ZIPS) are packed
// and deflated in parallel on the caller's TBB arena, then written in order. ZIP is
// OpenEXR's: the chunk's bytes split into the even and the odd ones, delta-coded, and
// deflated into a zlib stream, here by libdeflate (level kDeflateLevel; OpenEXR 3.1 deflates
// with zlib at about a third of libdeflate's speed); a chunk that does not shrink is stored
// as it is. The other compressions go through OpenEXR's C++ library (Imf::OutputFile on its
// own thread pool) in bands of rows, each band whole compression blocks for every thread
// of the pool (the bytes do not depend on the band); OpenEXRCore 3.1 has no DWA encoder. The decoded
// file is the same either way: the same channels, values and attributes, except that
// OpenEXRCore also stores the implicit "type" attribute ("scanlineimage"), which exrheader
// and OpenImageIO report for both.
//
// Written through the atomic file writer (io/file_writer.h): a failing file system throws
// IoError naming the file and the reason, and an existing file stays as it was; anything
// OpenEXR refuses throws ImageFileError naming the path.
#ifndef FFRASTER_IO_EXR_FILE_H
#define FFRASTER_IO_EXR_FILE_H

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ffraster {

enum class ExrCompression { kNone, kRle, kZips, kZip, kPiz, kPxr24, kB44, kB44a, kDwaa, kDwab };
enum class ExrPixelType { kUint, kHalf, kFloat };

std::size_t bytesPerSample(ExrPixelType type);

struct ExrChannel {
  std::string name;
  ExrPixelType type;
  std::function<void(int y, void* row)> fill;
};

// (min.x, min.y) - (max.x, max.y).
struct ExrBox2f {
  float min_x, min_y, max_x, max_y;
};
// Imath's M44f order: m[4 * row + column], applied to row vectors (p * M).
using ExrMatrix44f = std::array<float, 16>;
// OpenEXR's chromaticities: the CIE xy of the red, green and blue primaries and the white point.
struct ExrChromaticities {
  float red_x, red_y, green_x, green_y, blue_x, blue_y, white_x, white_y;
};

struct ExrAttribute {
  std::string name;
  std::variant<std::string, float, ExrBox2f, ExrMatrix44f, ExrChromaticities> value;
};

struct ExrScanlineImage {
  int width = 0;
  int height = 0;
  std::vector<ExrChannel> channels;
  std::vector<ExrAttribute> attributes;
  ExrCompression compression = ExrCompression::kZip;
};

// libdeflate's level for ZIP and ZIPS. Not an attribute: it changes how small the chunks
// get, never a value. Measured in docs/performance.md ("EXR encoding").
inline constexpr int kDeflateLevel = 1;

void writeExrFile(const std::string& path, const ExrScanlineImage& image);

// A channel whose row y holds Sample(value(i)) of pixels i = y * width .. y * width + width - 1.
template <typename Sample, typename Value>
ExrChannel pixelChannel(std::string name, ExrPixelType type, int width, Value value) {
  static_assert(sizeof(Sample) == 2 || sizeof(Sample) == 4, "EXR samples are HALF, FLOAT or UINT");
  return {std::move(name), type, [width, value](int y, void* row) {
            Sample* out = static_cast<Sample*>(row);
            const std::size_t first = std::size_t(y) * std::size_t(width);
            for (int x = 0; x < width; ++x) out[x] = Sample(value(first + std::size_t(x)));
          }};
}

}  // namespace ffraster

#endif  // FFRASTER_IO_EXR_FILE_H
