// libffraster_oiio.so: every use of OpenImageIO, behind the table of io/oiio_module.h.
// Loaded on demand by io/oiio_loader.cpp; never linked into the tool.
#include <io/image_file.h>
#include <io/oiio_module.h>
#include <io/srgb_decode.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>

namespace ffraster {

namespace {

std::string checkWritable(const std::string& path) {
  try {
    auto output = OIIO::ImageOutput::create(path);
    if (!output) {
      return path + ": no image format is known for extension '" + std::filesystem::path(path).extension().string() + "'";
    }
    if (!output->supports("ioproxy")) {
      return path + ": the " + std::string(output->format_name()) +
             " writer cannot encode to memory, so ffraster cannot write it safely";
    }
    return {};
  } catch (const std::exception& e) {
    return path + ": " + e.what();
  }
}

std::string encodeRgba8(const std::string& path, int width, int height, const std::uint8_t* rgba,
                        const FileMetadata& metadata, std::vector<unsigned char>& bytes) {
  try {
    auto output = OIIO::ImageOutput::create(path);
    if (!output) return path + ": no image format for this extension";
    OIIO::Filesystem::IOVecOutput memory(bytes);
    if (!output->set_ioproxy(&memory)) return path + ": this format cannot be written by ffraster";
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
    for (const auto& [key, value] : metadata) spec.attribute(key, value);
    if (!output->open(path, spec) || !output->write_image(OIIO::TypeDesc::UINT8, rgba) || !output->close()) {
      return path + ": " + output->geterror();
    }
    return {};
  } catch (const std::exception& e) {
    return path + ": " + e.what();
  }
}

// A scene-linear file (ffraster's EXRs, io/exr_beauty.h) back to the 8-bit display values:
// R G B through the sRGB encode (exactly the bytes written), alpha as OpenImageIO converts it.
std::string readLinearAsDisplay(const std::string& path, OIIO::ImageInput& input, int channels, Rgba8Image& image) {
  std::vector<float> linear(std::size_t(image.width) * image.height * 4, 1.0f);
  if (!input.read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, linear.data(), 4 * sizeof(float))) {
    return path + ": " + input.geterror();
  }
  for (std::size_t i = 0; i < linear.size(); ++i) {
    const float value = linear[i];
    image.pixels[i] = i % 4 == 3 ? std::uint8_t(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f)) : srgbEncodeByte(value);
  }
  return {};
}

std::string readRgba8(const std::string& path, Rgba8Image& image) {
  try {
    auto input = OIIO::ImageInput::open(path);
    if (!input) return path + ": " + OIIO::geterror();
    const OIIO::ImageSpec& spec = input->spec();
    image.width = spec.width;
    image.height = spec.height;
    image.pixels.assign(std::size_t(spec.width) * spec.height * 4, 255);
    // Read whatever channels there are into RGBA; missing alpha stays opaque.
    const int channels = std::min(spec.nchannels, 4);
    if (spec.get_string_attribute("oiio:ColorSpace") == "lin_rec709") return readLinearAsDisplay(path, *input, channels, image);
    if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, image.pixels.data(), 4)) {
      return path + ": " + input->geterror();
    }
    return {};
  } catch (const std::exception& e) {
    return path + ": " + e.what();
  }
}

const OiioModule kModule = {kOiioModuleAbiVersion, checkWritable, encodeRgba8, readRgba8};

}  // namespace

}  // namespace ffraster

extern "C" __attribute__((visibility("default"))) const ffraster::OiioModule* ffraster_oiio_module() {
  return &ffraster::kModule;
}
