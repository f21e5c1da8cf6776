// Frame stamps: see frame_stamp.h for the contract.
#include <apps/frame_stamp.h>

#include <io/file_metadata.h>
#include <scene/scene_file.h>

#include <nettle/sha2.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace ffraster {

namespace {

std::string compressionName(ExrCompression compression) {
  for (const auto& [name, value] : exrCompressionNames()) {
    if (value == compression) return name;
  }
  return "unknown";
}

std::string aovSettings(const AovFileOptions& options) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &options.depth_background, sizeof bits);
  char background[16];
  std::snprintf(background, sizeof background, "%08x", unsigned(bits));
  return std::string("normal_space=") + (options.normal_space == NormalSpace::kEye ? "eye" : "world") +
         " depth_background=" + background + " compression=" + compressionName(options.compression) + " beauty=" + exrBeautyName(options.beauty);
}

}  // namespace

std::string sha256Hex(const std::string& bytes) {
  sha256_ctx context;
  sha256_init(&context);
  sha256_update(&context, bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&context, SHA256_DIGEST_SIZE, digest);
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (std::uint8_t byte : digest) {
    hex += kHex[byte >> 4];
    hex += kHex[byte & 15];
  }
  return hex;
}

std::string beautyStamp(const Scene& frame_scene, const std::string& beauty_path, const ImageWriteOptions& options) {
  const std::string exr = lowerExtension(beauty_path) == ".exr" ? "\nexr_beauty=" + exrBeautyName(options.exr_beauty) : "";
  return "sha256:" + sha256Hex("ffraster-beauty-v1\n" + sceneToJson(frame_scene) + exr);
}

std::string aovStamp(const Scene& frame_scene, const AovFileOptions& options) {
  return "sha256:" + sha256Hex("ffraster-aovs-v1\n" + sceneToJson(frame_scene) + "\n" + aovSettings(options));
}

bool fileHasStamp(const std::string& path, const std::string& stamp) {
  const std::optional<FileMetadata> metadata = readFileMetadata(path);
  if (!metadata) return false;
  for (const auto& [key, value] : *metadata) {
    if (key == kSceneHashKey) return value == stamp;
  }
  return false;
}

}  // namespace ffraster
