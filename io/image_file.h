// Image files: the beauty image written through OpenImageIO, format by file extension.
//
// Contract: checkImageOutputPath refuses, before any rendering, a path whose extension no
// OpenImageIO writer knows or whose directory is missing or not writable. writeImage
// writes to a temporary file beside the target and renames it over the target, so a
// failed run never leaves a partial image. Errors throw ImageFileError naming the path.
#ifndef FFRASTER_IO_IMAGE_FILE_H
#define FFRASTER_IO_IMAGE_FILE_H

#include <io/image_metadata.h>
#include <raster/framebuffer.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffraster {

struct ImageFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An 8-bit RGBA image, row 0 at the top.
struct Rgba8Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

void checkImageOutputPath(const std::string& path);
// `metadata`: string attributes recorded in the file (image_metadata.h).
void writeImage(const std::string& path, const Framebuffer& framebuffer, const ImageMetadata& metadata = {});
void writeImage(const std::string& path, const Rgba8Image& image);
Rgba8Image readImage(const std::string& path);

// Writes with `write(temporary_path)` then renames onto `path`; removes the temporary on failure.
template <typename WriteFn>
void writeAtomically(const std::string& path, WriteFn&& write);

}  // namespace ffraster

#include <io/image_file_impl.h>

#endif  // FFRASTER_IO_IMAGE_FILE_H
