// The beauty image in OpenEXR files: how the 8-bit display values become the R, G, B
// channels of the AOV file (io/aov_file.h) and of a beauty image written as .exr
// (io/image_file.h), and how those channels are tagged.
//
// Contract: ExrBeauty::kLinear (the default) stores scene-linear Rec.709, the sRGB decode of
// each 8-bit value v (io/srgb_decode.h), tagged with the attributes "chromaticities"
// (Rec.709 primaries, D65 white: OpenEXR's default chromaticities) and "oiio:ColorSpace"
// "lin_rec709". ExrBeauty::kDisplay stores v / 255 (the display values, as in the PNG),
// tagged "oiio:ColorSpace" "sRGB" and no chromaticities. Alpha is coverage, never decoded:
// a / 255 in either mode. FLOAT samples are float(v) / 255 or the float table; HALF samples
// are rounded once from the exact value (the half table), or Imath::half(float(v) / 255).
// writeBeautyExr writes an 8-bit RGBA image as a scan-line EXR with HALF R, G, B, A, ZIP
// compressed, through io/exr_file.h (so through the atomic file writer), with the colour
// attributes and then each metadata pair as a string attribute.
#ifndef FFRASTER_IO_EXR_BEAUTY_H
#define FFRASTER_IO_EXR_BEAUTY_H

#include <io/exr_file.h>
#include <io/file_metadata.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ffraster {

enum class ExrBeauty { kLinear, kDisplay };

// "linear", "display": the values of --exr-beauty.
const std::map<std::string, ExrBeauty>& exrBeautyNames();
const std::string& exrBeautyName(ExrBeauty beauty);

// The rgba[4 * i + component] of every pixel i as channel `name` (type kFloat or kHalf),
// decoded as `beauty` says.
ExrChannel beautyChannel(std::string name, const std::uint8_t* rgba, int component, int width, ExrBeauty beauty,
                         ExrPixelType type);
// rgba[4 * i + 3] / 255.
ExrChannel alphaChannel(std::string name, const std::uint8_t* rgba, int width, ExrPixelType type);
std::vector<ExrAttribute> beautyColourAttributes(ExrBeauty beauty);

void writeBeautyExr(const std::string& path, int width, int height, const std::uint8_t* rgba, ExrBeauty beauty,
                    const FileMetadata& metadata);

}  // namespace ffraster

#endif  // FFRASTER_IO_EXR_BEAUTY_H
