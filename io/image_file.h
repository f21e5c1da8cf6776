// Image files: the beauty image, format by file extension. PNG through ffraster's own
// encoder and libpng (io/png_file.h), OpenEXR (.exr) through OpenEXR (io/exr_beauty.h:
// scene-linear by default); every other format, and reading anything but PNG, through
// OpenImageIO, in a module loaded only when such a format is asked for (io/oiio_loader.h).
//
// Contract: checkImageOutputPath refuses (ImageFileError), before any rendering, a path
// whose extension no writer knows or whose directory is missing or not writable, or that
// is a directory. writeImage encodes in memory and writes the bytes through the atomic
// file writer (io/file_writer.h): a failed write leaves no partial image and an existing
// target byte-identical, and throws IoError naming the file and the system's reason.
// metadata goes into the file as text (io/file_metadata.h). readImage reads any image as
// 8-bit RGBA (a missing alpha opaque), a scene-linear one tagged "lin_rec709" (an .exr
// ffraster wrote) sRGB-encoded back to exactly the bytes it was made from (io/srgb_decode.h):
// ImageFileError for a file it cannot decode,
// IoError for one it cannot open.
#ifndef FFRASTER_IO_IMAGE_FILE_H
#define FFRASTER_IO_IMAGE_FILE_H

#include <io/exr_beauty.h>
#include <io/file_metadata.h>
#include <io/file_writer.h>
#include <raster/framebuffer.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffraster {

// A file that is not what its name or contents promise (bad input, exit status 2 for the
// tool's output paths); a failing file system is IoError instead.
struct ImageFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An 8-bit RGBA image, row 0 at the top.
struct Rgba8Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

// Level 4: for an HD frame 9 % larger than level 6 (the former OpenImageIO default) for less
// than half its deflate time; level 1-2 save a quarter more time for 20-26 % more bytes
// (docs/file-output.md).
inline constexpr int kDefaultPngCompression = 4;

struct ImageWriteOptions {
  int png_compression = kDefaultPngCompression;  // zlib level 0..9; PNG only
  ExrBeauty exr_beauty = ExrBeauty::kLinear;      // the R, G, B of an .exr (io/exr_beauty.h)
};

void checkImageOutputPath(const std::string& path);
// The format-free part of that check: the directory exists and is writable, the path is not
// a directory.
void checkOutputLocation(const std::string& path);
void writeImage(const std::string& path, const Framebuffer& framebuffer, const ImageWriteOptions& options = {},
                const FileMetadata& metadata = {});
void writeImage(const std::string& path, const Rgba8Image& image, const ImageWriteOptions& options = {},
                const FileMetadata& metadata = {});
Rgba8Image readImage(const std::string& path);

// The path's extension in lower case, with its dot (".exr"); empty without one.
std::string lowerExtension(const std::string& path);

// The directory a path's file lives in ("." for a bare name).
std::string parentDirectory(const std::string& path);

}  // namespace ffraster

#endif  // FFRASTER_IO_IMAGE_FILE_H
