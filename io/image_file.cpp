// Image files: PNG through io/png_file.h, every other format through OpenImageIO encoding
// to memory; see image_file.h for the contract.
#include <io/image_file.h>

#include <io/png_file.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <unistd.h>

namespace ffraster {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

bool isPngPath(const std::string& path) { return lowerExtension(path) == ".png"; }

// OpenImageIO encodes into memory (its IOProxy); the bytes go through the atomic writer.
void writeThroughOiio(const std::string& path, int width, int height, const std::uint8_t* pixels,
                      const FileMetadata& metadata) {
  auto output = OIIO::ImageOutput::create(path);
  if (!output) throw ImageFileError(path + ": no image format for this extension");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  if (!output->set_ioproxy(&memory)) throw ImageFileError(path + ": this format cannot be written by ffraster");
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  for (const auto& [key, value] : metadata) spec.attribute(key, value);
  if (!output->open(path, spec) || !output->write_image(OIIO::TypeDesc::UINT8, pixels) || !output->close()) {
    throw ImageFileError(path + ": " + output->geterror());
  }
  writeFileAtomically(path, bytes.data(), bytes.size());
}

void writeRgba8(const std::string& path, int width, int height, const std::uint8_t* pixels,
                const ImageWriteOptions& options, const FileMetadata& metadata) {
  if (isPngPath(path)) {
    writePng(path, width, height, pixels, options.png_compression, metadata);
  } else {
    writeThroughOiio(path, width, height, pixels, metadata);
  }
}

}  // namespace

std::string parentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void checkImageOutputPath(const std::string& path) {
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
  if (isPngPath(path)) return;
  auto output = OIIO::ImageOutput::create(path);
  if (!output) {
    throw ImageFileError(path + ": no image format is known for extension '" +
                         std::filesystem::path(path).extension().string() + "'");
  }
  if (!output->supports("ioproxy")) {
    throw ImageFileError(path + ": the " + std::string(output->format_name()) +
                         " writer cannot encode to memory, so ffraster cannot write it safely");
  }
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
  auto input = OIIO::ImageInput::open(path);
  if (!input) throw ImageFileError(path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  Rgba8Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.pixels.assign(std::size_t(spec.width) * spec.height * 4, 255);
  // Read whatever channels there are into RGBA; missing alpha stays opaque.
  const int channels = std::min(spec.nchannels, 4);
  if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, image.pixels.data(), 4)) {
    throw ImageFileError(path + ": " + input->geterror());
  }
  return image;
}

}  // namespace ffraster
