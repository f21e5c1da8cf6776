// glTF and GLB files before Assimp: see gltf_check.h for the contract.
#include <io/gltf_check.h>

#include <io/mesh_reader.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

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

// Bytes of one element of an accessor: its components times the component's size; 0 for a
// type or component type glTF does not define (Assimp refuses those itself).
std::uint64_t elementBytes(const nlohmann::json& accessor) {
  static const std::pair<const char*, int> kComponents[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                            {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  const auto type = accessor.find("type");
  const auto component = accessor.find("componentType");
  if (type == accessor.end() || !type->is_string() || component == accessor.end() || !component->is_number_unsigned()) return 0;
  int components = 0;
  for (const auto& [name, count] : kComponents) {
    if (*type == name) components = count;
  }
  const std::uint64_t c = component->get<std::uint64_t>();
  const int size = c == 5120 || c == 5121 ? 1 : c == 5122 || c == 5123 ? 2 : c == 5125 || c == 5126 ? 4 : 0;
  return std::uint64_t(components) * std::uint64_t(size);
}

std::uint64_t unsignedOr(const nlohmann::json& object, const char* key, std::uint64_t otherwise) {
  const auto value = object.find(key);
  return value != object.end() && value->is_number_unsigned() ? value->get<std::uint64_t>() : otherwise;
}

// glTF 2.0: every accessor's elements lie inside its buffer view, and every buffer view
// inside its buffer's declared length. Assimp 5.2.5 copies an accessor's elements without
// looking: an accessor one element longer than its view made it read past the buffer (the
// mesh fuzzer, from assimp-testmodels' simple_skin.gltf). Sparse accessors and a buffer's
// real length against its declared one are Assimp's own checks.
void checkAccessorBounds(const std::string& path, const nlohmann::json& json) {
  const auto accessors = json.find("accessors"), views = json.find("bufferViews"), buffers = json.find("buffers");
  if (views != json.end() && views->is_array()) {
    for (std::size_t v = 0; v < views->size(); ++v) {
      const nlohmann::json& view = (*views)[v];
      if (!view.is_object()) continue;
      const std::uint64_t buffer = unsignedOr(view, "buffer", ~0ull);
      if (buffers == json.end() || !buffers->is_array() || buffer >= buffers->size() || !(*buffers)[buffer].is_object()) {
        refuseMeshFile(path, "bufferViews[" + std::to_string(v) + "]: no such buffer");
      }
      const std::uint64_t end = unsignedOr(view, "byteOffset", 0) + unsignedOr(view, "byteLength", 0);
      if (end > unsignedOr((*buffers)[buffer], "byteLength", 0)) {
        refuseMeshFile(path, "bufferViews[" + std::to_string(v) + "] reaches past the end of its buffer");
      }
    }
  }
  if (accessors == json.end() || !accessors->is_array()) return;
  for (std::size_t a = 0; a < accessors->size(); ++a) {
    const nlohmann::json& accessor = (*accessors)[a];
    if (!accessor.is_object() || !accessor.contains("bufferView")) continue;  // all zeros, or sparse only
    const std::uint64_t view_index = unsignedOr(accessor, "bufferView", ~0ull);
    if (views == json.end() || !views->is_array() || view_index >= views->size() || !(*views)[view_index].is_object()) {
      refuseMeshFile(path, "accessors[" + std::to_string(a) + "]: no such bufferView");
    }
    const nlohmann::json& view = (*views)[view_index];
    const std::uint64_t element = elementBytes(accessor), count = unsignedOr(accessor, "count", 0);
    if (element == 0 || count == 0) continue;
    const std::uint64_t stride = unsignedOr(view, "byteStride", element);
    const std::uint64_t offset = unsignedOr(accessor, "byteOffset", 0), length = unsignedOr(view, "byteLength", 0);
    // offset + (count - 1) * stride + element <= length, without overflow.
    const bool inside = offset <= length && element <= length - offset &&
                        (count - 1) <= (length - offset - element) / std::max<std::uint64_t>(stride, 1);
    if (!inside) {
      refuseMeshFile(path, "accessors[" + std::to_string(a) + "]: " + std::to_string(count) +
                               " elements reach past the end of bufferViews[" + std::to_string(view_index) + "]");
    }
  }
}

// Every image's bufferView exists (its bounds are the view's, checked above).
void checkImages(const std::string& path, const nlohmann::json& json) {
  const auto images = json.find("images"), views = json.find("bufferViews");
  if (images == json.end() || !images->is_array()) return;
  for (std::size_t i = 0; i < images->size(); ++i) {
    const nlohmann::json& image = (*images)[i];
    if (!image.is_object() || !image.contains("bufferView")) continue;
    const std::uint64_t view = unsignedOr(image, "bufferView", ~0ull);
    if (views == json.end() || !views->is_array() || view >= views->size()) {
      refuseMeshFile(path, "images[" + std::to_string(i) + "]: no such bufferView");
    }
  }
}

GltfFacts factsOf(const nlohmann::json& json) {
  GltfFacts facts;
  const auto materials = json.find("materials");
  if (materials != json.end() && (materials->is_array() || materials->is_object())) facts.materials = materials->size();
  const auto meshes = json.find("meshes"), accessors = json.find("accessors");
  if (meshes != json.end() && meshes->is_array()) {
    for (const nlohmann::json& mesh : *meshes) {
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (const nlohmann::json& primitive : mesh["primitives"]) {
        const nlohmann::json* color = nullptr;
        if (primitive.is_object() && primitive.contains("attributes") && primitive["attributes"].is_object() &&
            primitive["attributes"].contains("COLOR_0")) {
          color = &primitive["attributes"]["COLOR_0"];
        }
        const nlohmann::json* accessor = nullptr;
        if (color && color->is_number_unsigned() && accessors != json.end() && accessors->is_array() &&
            color->get<std::uint64_t>() < accessors->size()) {
          accessor = &(*accessors)[color->get<std::size_t>()];
        }
        facts.rgb_colors.push_back(accessor && accessor->is_object() && accessor->contains("type") &&
                                   (*accessor)["type"] == "VEC3");
      }
    }
  }
  const auto extensions = json.find("extensionsUsed");
  if (extensions != json.end() && extensions->is_array()) {
    for (const nlohmann::json& name : *extensions) {
      if (name.is_string()) facts.extensions_used.push_back(name.get<std::string>());
    }
  }
  return facts;
}

nlohmann::json checkGltfJson(const std::string& path, std::string_view bytes) {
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
  if (version[0] == '2') {
    checkAccessorBounds(path, json);
    checkImages(path, json);
  }
  return json;
}

// A GLB's buffer without a uri is its BIN chunk (the chunk after the JSON): that chunk lies
// inside the file, and the buffer's declared length inside the chunk. Assimp reads the
// buffer's declared length from the file: a buffer view past the chunk would be read from
// past the end of the file (an image's bytes are copied without further look).
void checkBinaryChunk(const std::string& path, std::string_view bytes, std::size_t bin_offset, const nlohmann::json& json) {
  const auto buffers = json.find("buffers");
  if (buffers == json.end() || !buffers->is_array() || buffers->empty()) return;
  const nlohmann::json& buffer = (*buffers)[0];
  if (!buffer.is_object() || buffer.contains("uri")) return;
  std::uint64_t chunk = 0;
  if (bin_offset + 8 <= bytes.size() && bytes.substr(bin_offset + 4, 4) == std::string_view("BIN\0", 4)) {
    chunk = littleEndian32(bytes.data() + bin_offset);
    if (chunk > bytes.size() - bin_offset - 8) refuseMeshFile(path, "the GLB file's BIN chunk is longer than the file");
  }
  const std::uint64_t declared = unsignedOr(buffer, "byteLength", 0);
  if (declared > chunk) {
    refuseMeshFile(path, "buffers[0] is " + std::to_string(declared) + " bytes, the GLB file's BIN chunk " +
                             std::to_string(chunk) + ": its buffer views would lie outside the file");
  }
}

GltfFacts checkGlbHeader(const std::string& path, std::string_view bytes) {
  if (bytes.size() < 12 || bytes.substr(0, 4) != "glTF") refuseMeshFile(path, "not a GLB file (it does not start with \"glTF\")");
  const std::uint32_t version = littleEndian32(bytes.data() + 4);
  if (version != 1 && version != 2) refuseMeshFile(path, "GLB version " + std::to_string(version) + ", not 1 or 2");
  const std::uint32_t length = littleEndian32(bytes.data() + 8);
  if (length != bytes.size()) {
    refuseMeshFile(path, "the GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()));
  }
  if (version == 1) return {};
  // Version 2: the first chunk is the JSON, checked as a .gltf is.
  if (bytes.size() < 20 || bytes.substr(16, 4) != "JSON") refuseMeshFile(path, "the GLB file's first chunk is not its JSON");
  const std::uint32_t json_length = littleEndian32(bytes.data() + 12);
  if (json_length > bytes.size() - 20) refuseMeshFile(path, "the GLB file's JSON chunk is longer than the file");
  const nlohmann::json json = checkGltfJson(path, bytes.substr(20, json_length));
  // Chunks start on 4-byte boundaries.
  checkBinaryChunk(path, bytes, 20 + ((std::size_t(json_length) + 3) & ~std::size_t(3)), json);
  return factsOf(json);
}

}  // namespace

GltfFacts checkGltfFile(const std::string& path, std::string_view extension, std::string_view bytes) {
  if (extension == ".glb") return checkGlbHeader(path, bytes);
  return factsOf(checkGltfJson(path, bytes));
}

}  // namespace ffraster
