// libFuzzer target: the texture decoder (io/texture_file.h) on arbitrary bytes.
//
// Contract: for every input decodeTextureBytes either returns a texture of 1..16384 texels a
// side whose RGBA8 buffer holds exactly width * height * 4 bytes within the budget, or
// throws TextureFileError naming the label; anything else (another exception, crash, hang,
// sanitizer report) is a bug. The budget is small (kMaxBytes) so that a header claiming a
// large image is refused quickly instead of spending seconds per input in the decoders.
// Seeds: assimp-testmodels' PNG and JPEG images (.ci/steps/30-fuzz.sh collects them).
// The custom mutator recomputes a mutated PNG's chunk CRCs (seven mutations in eight):
// otherwise nearly every mutation stops at the first CRC check and libpng's decoding
// behind it is barely reached.
#include <io/texture_file.h>

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

constexpr std::uint64_t kMaxBytes = 8ull << 20;  // about 1.5 million texels with mipmaps

void checkTexture(const ffraster::TextureImage& texture) {
  if (texture.width < 1 || texture.height < 1) std::abort();
  if (texture.width > ffraster::kMaxTextureSize || texture.height > ffraster::kMaxTextureSize) std::abort();
  if (texture.rgba.size() != std::size_t(texture.width) * texture.height * 4) std::abort();
  if (ffraster::textureBytesWithMipmaps(texture.width, texture.height) > kMaxBytes) std::abort();
}

std::uint32_t bigEndian32(const std::uint8_t* bytes) {
  return std::uint32_t(bytes[0]) << 24 | std::uint32_t(bytes[1]) << 16 | std::uint32_t(bytes[2]) << 8 | bytes[3];
}

// Every whole chunk after the signature gets the CRC of its type and data.
void fixPngCrcs(std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) return;
  for (std::size_t at = 8; at + 12 <= size;) {
    const std::uint64_t length = bigEndian32(data + at);
    if (length > size - at - 12) return;
    const uLong crc = crc32(0L, data + at + 4, uInt(length + 4));
    for (int k = 0; k < 4; ++k) data[at + 8 + length + k] = std::uint8_t(crc >> (24 - 8 * k));
    at += 12 + length;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  size = LLVMFuzzerMutate(data, size, max_size);
  if (seed % 8 != 0) fixPngCrcs(data, size);
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    checkTexture(ffraster::decodeTextureBytes(data, size, "fuzz input", kMaxBytes));
  } catch (const ffraster::TextureFileError& e) {
    if (std::string(e.what()).rfind("fuzz input: ", 0) != 0) std::abort();
  }
  return 0;
}
