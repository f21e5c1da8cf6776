// PNG files: 8-bit RGBA written by ffraster's own band-parallel encoder (zlib), read
// through libpng.
//
// Contract: encodePng gives the bytes of a PNG of an 8-bit RGBA image (row 0 on top):
// IHDR (colour type 6, bit depth 8, not interlaced), sRGB (rendering intent 0, perceptual:
// the pixels are sRGB-encoded display values; no gAMA or cHRM, which sRGB makes redundant for
// every reader that knows it), one tEXt chunk per metadata pair in order, one IDAT, IEND. The rows are filtered one by one (compression 0: filter None;
// otherwise libpng's heuristic, the filter with the least sum of absolute values) and
// deflated in fixed bands of kPngBandRows rows, in parallel on the caller's TBB arena, each
// band primed with the 32 KiB before it and ended by a sync flush, into one zlib stream
// whose Adler-32 is combined from the bands' (as pigz does). The bands do not depend on the
// thread count, so neither do the bytes. compression is zlib's level 0..9.
// readPng decodes any PNG libpng can read into 8-bit RGBA (grey and palette expanded,
// 16-bit reduced, a missing alpha opaque) with its text chunks; a truncated or corrupt file
// (a bad CRC, a bad Adler-32, missing rows) throws ImageFileError naming the path.
// decodePngBytes is the reader for files from elsewhere (textures, io/texture_file.h):
// from bytes in memory, with the PngDecodeOptions below; it throws ImageFileError with
// libpng's reason and no name (the caller names the image).
#ifndef FFRASTER_IO_PNG_FILE_H
#define FFRASTER_IO_PNG_FILE_H

#include <io/file_metadata.h>
#include <io/image_file.h>

#include <cstdint>
#include <string>

namespace ffraster {

inline constexpr int kPngBandRows = 32;

std::string encodePng(int width, int height, const std::uint8_t* rgba, int compression,
                      const FileMetadata& metadata = {});
// encodePng, then the bytes through the atomic file writer (IoError on failure).
void writePng(const std::string& path, int width, int height, const std::uint8_t* rgba, int compression,
              const FileMetadata& metadata = {});

struct PngContents {
  Rgba8Image image;
  FileMetadata text;
};
PngContents readPng(const std::string& path);
bool hasPngSignature(const std::string& path);

struct PngDecodeOptions {
  bool bottom_row_first = false;   // image.pixels starts with the file's last row
  // 16-bit channels to round(v * 255 / 65535) (libpng's png_set_scale_16, GL's conversion of
  // a normalised value) instead of readPng's high byte.
  bool round_16_bit = false;
  // libpng's warnings and benign errors refuse the file (a bad CRC in any chunk, extra or
  // missing image data); every ancillary chunk but tRNS is skipped unread.
  bool strict = false;
  std::uint32_t max_width = 0, max_height = 0;  // png_set_user_limits; 0: libpng's defaults
  std::size_t max_chunk_bytes = 0;              // png_set_chunk_malloc_max; 0: libpng's default
};
PngContents decodePngBytes(const std::uint8_t* data, std::size_t size, const PngDecodeOptions& options);

}  // namespace ffraster

#endif  // FFRASTER_IO_PNG_FILE_H
