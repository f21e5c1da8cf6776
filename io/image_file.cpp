// Image files: PNG through io/png_file.h, OpenEXR through io/exr_beauty.h, every other format through the OpenImageIO module
// (io/oiio_loader.h) encoding to memory; see image_file.h for the contract.
#include <io/image_file.h>

#include <io/oiio_loader.h>
#include <io/png_file.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <unistd.h>

namespace ffraster {

namespace {

bool isPngPath(const std::string& path) { return lowerExtension(path) == ".png"; }
bool isExrPath(const std::string& path) { return lowerExtension(path) == ".exr"; }

// OpenImageIO encodes into memory; the bytes go through the atomic writer.
void writeThroughOiio(const std::string& path, int width, int height, const std::uint8_t* pixels,
                      const FileMetadata& metadata) {
  std::vector<unsigned char> bytes;
  const std::string error = oiioModule().encodeRgba8(path, width, height, pixels, metadata, bytes);
  if (!error.empty()) throw ImageFileError(error);
  writeFileAtomically(path, bytes.data(), bytes.size());
}

void writeRgba8(const std::string& path, int width, int height, const std::uint8_t* pixels,
                const ImageWriteOptions& options, const FileMetadata& metadata) {
  if (isPngPath(path)) {
    writePng(path, width, height, pixels, options.png_compression, metadata);
  } else if (isExrPath(path)) {
    writeBeautyExr(path, width, height, pixels, options.exr_beauty, metadata);
  } else {
    writeThroughOiio(path, width, height, pixels, metadata);
  }
}

}  // namespace

std::string lowerExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

std::string parentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void checkOutputLocation(const std::string& path) {
  if (path.empty()) throw ImageFileError("output path is empty");
  const std::string directory = parentDirectory(path);
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw ImageFileError(path + ": directory " + directory + " does not exist");
  }
  if (::access(directory.c_str(), W_OK) != 0) {
    throw ImageFileError(path + ": directory " + directory + " is not writable");
  }
  if (std::filesystem::is_directory(path, error)) throw ImageFileError(path + ": is a directory");
}

void checkImageOutputPath(const std::string& path) {
  checkOutputLocation(path);
  if (isPngPath(path) || isExrPath(path)) return;
  const std::string refusal = oiioModule().checkWritable(path);
  if (!refusal.empty()) throw ImageFileError(refusal);
}

void writeImage(const std::string& path, const Rgba8Image& image, const ImageWriteOptions& options,
                const FileMetadata& metadata) {
  writeRgba8(path, image.width, image.height, image.pixels.data(), options, metadata);
}

void writeImage(const std::string& path, const Framebuffer& framebuffer, const ImageWriteOptions& options,
                const FileMetadata& metadata) {
  writeRgba8(path, framebuffer.width(), framebuffer.height(), framebuffer.color().data(), options, metadata);
}

Rgba8Image readImage(const std::string& path) {
  if (hasPngSignature(path)) return readPng(path).image;
  Rgba8Image image;
  const std::string error = oiioModule().readRgba8(path, image);
  if (!error.empty()) throw ImageFileError(error);
  return image;
}

}  // namespace ffraster
