// The beauty image in OpenEXR files: see exr_beauty.h.
#include <io/exr_beauty.h>

#include <io/srgb_decode.h>

#include <Imath/half.h>

#include <utility>

namespace ffraster {

namespace {

// OpenEXR's Rec.709 chromaticities (ImfChromaticities.h's defaults): sRGB's primaries, D65.
constexpr ExrChromaticities kRec709{0.6400f, 0.3300f, 0.3000f, 0.6000f, 0.1500f, 0.0600f, 0.3127f, 0.3290f};

// The value of byte v as a channel stores it.
template <typename Sample>
Sample sampleOf(std::uint8_t v, bool decode) {
  if constexpr (sizeof(Sample) == 2) {
    return decode ? srgbDecodeHalf()[v] : Imath::half(float(v) / 255.0f);
  } else {
    return decode ? srgbDecodeFloat()[v] : float(v) / 255.0f;
  }
}

ExrChannel byteChannel(std::string name, const std::uint8_t* rgba, int component, int width, bool decode,
                       ExrPixelType type) {
  const std::uint8_t* bytes = rgba + component;
  if (type == ExrPixelType::kHalf) {
    return pixelChannel<Imath::half>(std::move(name), type, width,
                                     [bytes, decode](std::size_t i) { return sampleOf<Imath::half>(bytes[4 * i], decode); });
  }
  return pixelChannel<float>(std::move(name), ExrPixelType::kFloat, width,
                             [bytes, decode](std::size_t i) { return sampleOf<float>(bytes[4 * i], decode); });
}

}  // namespace

const std::map<std::string, ExrBeauty>& exrBeautyNames() {
  static const std::map<std::string, ExrBeauty> names = {{"linear", ExrBeauty::kLinear}, {"display", ExrBeauty::kDisplay}};
  return names;
}

const std::string& exrBeautyName(ExrBeauty beauty) {
  for (const auto& [name, value] : exrBeautyNames()) {
    if (value == beauty) return name;
  }
  return exrBeautyNames().begin()->first;  // unreachable: every enumerator has a name
}

ExrChannel beautyChannel(std::string name, const std::uint8_t* rgba, int component, int width, ExrBeauty beauty,
                         ExrPixelType type) {
  return byteChannel(std::move(name), rgba, component, width, beauty == ExrBeauty::kLinear, type);
}

ExrChannel alphaChannel(std::string name, const std::uint8_t* rgba, int width, ExrPixelType type) {
  return byteChannel(std::move(name), rgba, 3, width, false, type);
}

std::vector<ExrAttribute> beautyColourAttributes(ExrBeauty beauty) {
  if (beauty == ExrBeauty::kDisplay) return {{"oiio:ColorSpace", std::string("sRGB")}};
  return {{"chromaticities", kRec709}, {"oiio:ColorSpace", std::string("lin_rec709")}};
}

void writeBeautyExr(const std::string& path, int width, int height, const std::uint8_t* rgba, ExrBeauty beauty,
                    const FileMetadata& metadata) {
  ExrScanlineImage image;
  image.width = width;
  image.height = height;
  image.compression = ExrCompression::kZip;
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) image.channels.push_back(beautyChannel(names[c], rgba, c, width, beauty, ExrPixelType::kHalf));
  image.channels.push_back(alphaChannel("A", rgba, width, ExrPixelType::kHalf));
  image.attributes = beautyColourAttributes(beauty);
  for (const auto& [key, value] : metadata) image.attributes.push_back({key, value});
  writeExrFile(path, image);
}

}  // namespace ffraster
