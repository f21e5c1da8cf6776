// Cryptomatte: object ID mattes as the Cryptomatte specification 1.1.0 defines them
// (github.com/Psyop/Cryptomatte, specification/cryptomatte_specification), for Nuke's and
// Blender's matte pickers.
//
// Contract: murmurHash3_32 is MurmurHash3_x86_32 of the name's bytes with seed 0;
// cryptomatteHashToFloat is the specification's uint32_to_float32 conversion (the bits
// copied, the exponent clamped to [1, 254], so no hash becomes a NaN, an infinity or a
// denormal); cryptomatteHexId is the 8 lowercase hex digits of that float's bits (the
// manifest's form). The object layer, "CryptoObject", has the key of the first 7 hex digits
// of the hash of its name; its manifest is the JSON object {name: hex id} of the scene's
// objects, keys sorted (nlohmann's order). Without anti-aliasing a pixel holds one ID at
// coverage 1: CryptoObject00.R = the object's float ID, .G = 1, .B = .A = 0 (rank 1 unused);
// the background holds 0 everywhere (the specification: "no object: the hash value 0").
#ifndef FFRASTER_IO_CRYPTOMATTE_H
#define FFRASTER_IO_CRYPTOMATTE_H

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ffraster {

std::uint32_t murmurHash3_32(const std::string& bytes, std::uint32_t seed = 0);
float cryptomatteHashToFloat(std::uint32_t hash);
std::string cryptomatteHexId(const std::string& name);  // "13851a76" for "bunny"

inline constexpr const char* kCryptoObjectLayer = "CryptoObject";

struct CryptomatteLayer {
  std::string key;  // "cryptomatte/<key>/..." attributes
  std::map<std::string, std::string> attributes;  // full attribute name -> value
  std::vector<float> object_ids;  // per object index: its float ID
};

// The layer for objects named `names` (index i: object i, id.object i + 1).
CryptomatteLayer cryptoObjectLayer(const std::vector<std::string>& names);

}  // namespace ffraster

#endif  // FFRASTER_IO_CRYPTOMATTE_H
