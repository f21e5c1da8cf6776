// glTF and GLB files before Assimp: see gltf_check.h for the contract.
#include <io/gltf_check.h>

#include <io/mesh_reader.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>

namespace ffraster {

namespace {

std::uint32_t littleEndian32(const char* bytes) {
  std::uint32_t value;
  std::memcpy(&value, bytes, sizeof value);  // the host is little endian (ply_reader.cpp)
  return value;
}

// Every mesh primitive names a POSITION accessor that exists: glTF 2.0 by index into the
// accessors array, glTF 1.0 by name in the accessors object. Assimp 5.2.5 takes a primitive
// without one for 0 vertices: its glTF 2.0 importer then makes 2^32 - 1 lines of a line
// strip and allocates 64 GiB for them, its glTF 1.0 importer finds the indices out of range
// and aborts the process (an ai_assert Debian's build keeps).
bool namesAccessor(const nlohmann::json& position, const nlohmann::json& accessors, bool version1) {
  if (version1) return position.is_string() && accessors.is_object() && accessors.contains(position.get<std::string>());
  return position.is_number_unsigned() && accessors.is_array() && position.get<std::uint64_t>() < accessors.size();
}

void checkPrimitives(const std::string& path, const nlohmann::json& json, bool version1) {
  static const nlohmann::json kNone;
  const auto accessors = json.find("accessors");
  const auto meshes = json.find("meshes");
  if (meshes == json.end() || !(meshes->is_array() || meshes->is_object())) return;
  for (const auto& [mesh_name, mesh] : meshes->items()) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    const nlohmann::json& primitives = mesh["primitives"];
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const nlohmann::json& primitive = primitives[p];
      const nlohmann::json* attributes = primitive.is_object() && primitive.contains("attributes") ? &primitive["attributes"] : nullptr;
      const bool has_position = attributes && attributes->is_object() && attributes->contains("POSITION") &&
                                namesAccessor((*attributes)["POSITION"], accessors == json.end() ? kNone : *accessors, version1);
      if (!has_position) {
        refuseMeshFile(path, "meshes[" + (meshes->is_array() ? mesh_name : "\"" + mesh_name + "\"") + "].primitives[" +
                                 std::to_string(p) + "]: no POSITION attribute naming one of the file's accessors");
      }
    }
  }
}

void checkGltfJson(const std::string& path, std::string_view bytes) {
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);  // a UTF-8 byte order mark
  const nlohmann::json json = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (json.is_discarded() || !json.is_object()) refuseMeshFile(path, "not a glTF file (not a JSON object)");
  // The version as text: glTF 2.0 writes a string, glTF 1.0 files also a number.
  const auto asset = json.find("asset");
  std::string version;
  if (asset != json.end() && asset->is_object() && asset->contains("version")) {
    const nlohmann::json& v = (*asset)["version"];
    version = v.is_string() ? v.get<std::string>() : v.is_number() ? v.dump() : "";
  }
  if (version.rfind("1", 0) != 0 && version.rfind("2", 0) != 0) {
    refuseMeshFile(path, "not a glTF 1.x or 2.x file (no \"asset\" object with a \"version\" 1.x or 2.x)");
  }
  checkPrimitives(path, json, version[0] == '1');
}

void checkGlbHeader(const std::string& path, std::string_view bytes) {
  if (bytes.size() < 12 || bytes.substr(0, 4) != "glTF") refuseMeshFile(path, "not a GLB file (it does not start with \"glTF\")");
  const std::uint32_t version = littleEndian32(bytes.data() + 4);
  if (version != 1 && version != 2) refuseMeshFile(path, "GLB version " + std::to_string(version) + ", not 1 or 2");
  const std::uint32_t length = littleEndian32(bytes.data() + 8);
  if (length != bytes.size()) {
    refuseMeshFile(path, "the GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()));
  }
  if (version == 1) return;
  // Version 2: the first chunk is the JSON, checked as a .gltf is.
  if (bytes.size() < 20 || bytes.substr(16, 4) != "JSON") refuseMeshFile(path, "the GLB file's first chunk is not its JSON");
  const std::uint32_t json_length = littleEndian32(bytes.data() + 12);
  if (json_length > bytes.size() - 20) refuseMeshFile(path, "the GLB file's JSON chunk is longer than the file");
  checkGltfJson(path, bytes.substr(20, json_length));
}

}  // namespace

void checkGltfFile(const std::string& path, std::string_view extension, std::string_view bytes) {
  if (extension == ".glb") checkGlbHeader(path, bytes);
  if (extension == ".gltf") checkGltfJson(path, bytes);
}

}  // namespace ffraster
