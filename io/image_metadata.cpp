// Image metadata read back through OpenImageIO: see image_metadata.h for the contract.
#include <io/image_metadata.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <vector>

namespace ffraster {

namespace {

// Decodes every pixel of every channel; a truncated or corrupt file fails here.
bool decodesCompletely(OIIO::ImageInput& input) {
  const OIIO::ImageSpec& spec = input.spec();
  std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
  return input.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
}

}  // namespace

std::optional<ImageMetadata> readCompleteImageMetadata(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
  auto input = OIIO::ImageInput::open(path);
  if (!input) {
    OIIO::geterror();  // clear the thread's pending error
    return std::nullopt;
  }
  const bool complete = decodesCompletely(*input);
  ImageMetadata metadata;
  for (const OIIO::ParamValue& attribute : input->spec().extra_attribs) {
    if (attribute.type() == OIIO::TypeDesc::STRING) metadata[attribute.name().string()] = attribute.get_string();
  }
  input->geterror();
  input->close();
  if (!complete) return std::nullopt;
  return metadata;
}

}  // namespace ffraster
