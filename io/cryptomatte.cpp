// Cryptomatte: see cryptomatte.h for the contract.
#include <io/cryptomatte.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace ffraster {

namespace {

std::uint32_t rotateLeft(std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); }

std::uint32_t finalMix(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

std::string hex8(std::uint32_t bits) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", bits);
  return text;
}

}  // namespace

// Austin Appleby's MurmurHash3_x86_32, blocks read little-endian as the reference does on x86.
std::uint32_t murmurHash3_32(const std::string& bytes, std::uint32_t seed) {
  constexpr std::uint32_t c1 = 0xcc9e2d51u, c2 = 0x1b873593u;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t length = bytes.size();
  const std::size_t blocks = length / 4;
  std::uint32_t h = seed;
  for (std::size_t i = 0; i < blocks; ++i) {
    const unsigned char* b = data + 4 * i;
    std::uint32_t k = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                      std::uint32_t(b[3]) << 24;
    k *= c1;
    k = rotateLeft(k, 15);
    k *= c2;
    h ^= k;
    h = rotateLeft(h, 13);
    h = h * 5 + 0xe6546b64u;
  }
  const unsigned char* tail = data + 4 * blocks;
  std::uint32_t k = 0;
  switch (length & 3) {
    case 3: k ^= std::uint32_t(tail[2]) << 16; [[fallthrough]];
    case 2: k ^= std::uint32_t(tail[1]) << 8; [[fallthrough]];
    case 1:
      k ^= tail[0];
      k *= c1;
      k = rotateLeft(k, 15);
      k *= c2;
      h ^= k;
  }
  h ^= std::uint32_t(length);
  return finalMix(h);
}

float cryptomatteHashToFloat(std::uint32_t hash) {
  const std::uint32_t mantissa = hash & ((1u << 23) - 1);
  const std::uint32_t exponent = std::min(std::max((hash >> 23) & 255u, 1u), 254u);
  const std::uint32_t bits = (hash & 0x80000000u) | exponent << 23 | mantissa;
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

std::string cryptomatteHexId(const std::string& name) {
  const float id = cryptomatteHashToFloat(murmurHash3_32(name));
  std::uint32_t bits;
  std::memcpy(&bits, &id, sizeof bits);
  return hex8(bits);
}

CryptomatteLayer cryptoObjectLayer(const std::vector<std::string>& names) {
  CryptomatteLayer layer;
  layer.key = hex8(murmurHash3_32(kCryptoObjectLayer)).substr(0, 7);
  nlohmann::json manifest = nlohmann::json::object();
  for (const std::string& name : names) {
    manifest[name] = cryptomatteHexId(name);
    layer.object_ids.push_back(cryptomatteHashToFloat(murmurHash3_32(name)));
  }
  const std::string prefix = "cryptomatte/" + layer.key + "/";
  layer.attributes[prefix + "name"] = kCryptoObjectLayer;
  layer.attributes[prefix + "hash"] = "MurmurHash3_32";
  layer.attributes[prefix + "conversion"] = "uint32_to_float32";
  layer.attributes[prefix + "manifest"] = manifest.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return layer;
}

}  // namespace ffraster
