// Frame stamps: see frame_stamp.h for the contract.
#include <apps/frame_stamp.h>

#include <io/file_metadata.h>
#include <scene/scene_file.h>

#include <openssl/evp.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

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
         " depth_background=" + background + " compression=" + compressionName(options.compression);
}

}  // namespace

std::string sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  }
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

std::string beautyStamp(const Scene& frame_scene) {
  return "sha256:" + sha256Hex("ffraster-beauty-v1\n" + sceneToJson(frame_scene));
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
