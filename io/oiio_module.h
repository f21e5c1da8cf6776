// The boundary to the OpenImageIO module (libffraster_oiio.so), which holds every use of
// OpenImageIO: writing and reading the image formats other than PNG (TIFF, JPEG, EXR as a
// beauty image, ...). The tool and ffraster_io do not link OpenImageIO, whose Debian build
// maps ~260 libraries; io/oiio_loader.cpp opens the module with dlopen the first time such
// a format is asked for.
//
// Contract: the module exports one C function, ffraster_oiio_module(), returning a table of
// functions that never throw; each returns an error message, empty on success. The module
// and its loader are built together, so the table may use C++ types; abi_version guards a
// stale module from an older build.
#ifndef FFRASTER_IO_OIIO_MODULE_H
#define FFRASTER_IO_OIIO_MODULE_H

#include <io/file_metadata.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffraster {

struct Rgba8Image;

inline constexpr int kOiioModuleAbiVersion = 1;

struct OiioModule {
  int abi_version;
  // Empty when OpenImageIO can encode this file name's format into memory.
  std::string (*checkWritable)(const std::string& path);
  // The file's bytes, encoded in memory (the caller writes them through io/file_writer.h).
  std::string (*encodeRgba8)(const std::string& path, int width, int height, const std::uint8_t* rgba,
                             const FileMetadata& metadata, std::vector<unsigned char>& bytes);
  // Any image as 8-bit RGBA (a missing alpha opaque); one tagged oiio:ColorSpace
  // "lin_rec709" (ffraster's EXRs) with R G B sRGB-encoded back to display values.
  std::string (*readRgba8)(const std::string& path, Rgba8Image& image);
};

}  // namespace ffraster

extern "C" const ffraster::OiioModule* ffraster_oiio_module();

#endif  // FFRASTER_IO_OIIO_MODULE_H
