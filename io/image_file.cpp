// Image files through OpenImageIO: see image_file.h for the contract.
#include <io/image_file.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <unistd.h>

namespace ffraster {

namespace {

std::string parentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void writeRgba8(const std::string& path, int width, int height, const std::uint8_t* pixels,
                const ImageMetadata& metadata = {}) {
  auto output = OIIO::ImageOutput::create(path);
  if (!output) throw ImageFileError(path + ": no image format for this extension");
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  for (const auto& [key, value] : metadata) spec.attribute(key, value);
  if (!output->open(path, spec) || !output->write_image(OIIO::TypeDesc::UINT8, pixels) ||
      !output->close()) {
    throw ImageFileError(path + ": " + output->geterror());
  }
}

}  // namespace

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
  if (!OIIO::ImageOutput::create(path)) {
    throw ImageFileError(path + ": no image format is known for extension '" +
                         std::filesystem::path(path).extension().string() + "'");
  }
}

void writeImage(const std::string& path, const Rgba8Image& image) {
  writeAtomically(path, [&](const std::string& temporary) {
    writeRgba8(temporary, image.width, image.height, image.pixels.data());
  });
}

void writeImage(const std::string& path, const Framebuffer& framebuffer, const ImageMetadata& metadata) {
  writeAtomically(path, [&](const std::string& temporary) {
    writeRgba8(temporary, framebuffer.width(), framebuffer.height(), framebuffer.color().data(), metadata);
  });
}

Rgba8Image readImage(const std::string& path) {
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
