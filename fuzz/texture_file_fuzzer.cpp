// libFuzzer target: the texture decoder (io/texture_file.h) on arbitrary bytes.
//
// Contract: for every input decodeTextureBytes either returns a texture of 1..16384 texels a
// side whose RGBA8 buffer holds exactly width * height * 4 bytes within the budget, or
// throws TextureFileError naming the label; anything else (another exception, crash, hang,
// sanitizer report) is a bug. The budget is small (kMaxBytes) so that a header claiming a
// large image is refused quickly instead of spending seconds per input in the decoders.
// Seeds: assimp-testmodels' PNG and JPEG images (.ci/steps/30-fuzz.sh collects them).
#include <io/texture_file.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

constexpr std::uint64_t kMaxBytes = 8ull << 20;  // about 1.5 million texels with mipmaps

void checkTexture(const ffraster::TextureImage& texture) {
  if (texture.width < 1 || texture.height < 1) std::abort();
  if (texture.width > ffraster::kMaxTextureSize || texture.height > ffraster::kMaxTextureSize) std::abort();
  if (texture.rgba.size() != std::size_t(texture.width) * texture.height * 4) std::abort();
  if (ffraster::textureBytesWithMipmaps(texture.width, texture.height) > kMaxBytes) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    checkTexture(ffraster::decodeTextureBytes(data, size, "fuzz input", kMaxBytes));
  } catch (const ffraster::TextureFileError& e) {
    if (std::string(e.what()).rfind("fuzz input: ", 0) != 0) std::abort();
  }
  return 0;
}
