// glTF materials as fixed-function materials: see gltf_materials.h for the contract.
#include <io/gltf_materials.h>

#include <io/mesh_reader.h>

#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

namespace ffraster {

namespace {

// GL's enums for the sampler values (glTF's own filter values already are GL's).
constexpr int kGlRepeat = 0x2901, kGlClampToEdge = 0x812F, kGlMirroredRepeat = 0x8370;

// Material properties are read from aiMaterial's array as the headers lay it out: Assimp is
// opened with dlopen (mesh_file.cpp), and its aiGetMaterial* functions are not bound.
const aiMaterialProperty* property(const aiMaterial& material, const char* key, unsigned semantic = 0, unsigned index = 0) {
  for (unsigned p = 0; p < material.mNumProperties; ++p) {
    const aiMaterialProperty* candidate = material.mProperties[p];
    if (candidate && candidate->mSemantic == semantic && candidate->mIndex == index &&
        std::strcmp(candidate->mKey.C_Str(), key) == 0) {
      return candidate;
    }
  }
  return nullptr;
}

std::optional<glm::vec4> floats(const aiMaterial& material, const char* key, int count) {
  const aiMaterialProperty* p = property(material, key);
  if (!p || p->mType != aiPTI_Float || p->mDataLength < unsigned(count) * sizeof(float)) return std::nullopt;
  glm::vec4 out(1.0f);
  std::memcpy(&out[0], p->mData, std::size_t(count) * sizeof(float));
  return out;
}

std::optional<int> integer(const aiMaterial& material, const char* key, unsigned semantic) {
  const aiMaterialProperty* p = property(material, key, semantic);
  if (!p || p->mDataLength < sizeof(std::int32_t) || p->mType == aiPTI_Float || p->mType == aiPTI_Double ||
      p->mType == aiPTI_String) {
    return std::nullopt;
  }
  std::int32_t value;
  std::memcpy(&value, p->mData, sizeof value);
  return int(value);
}

// A string property: a 32-bit length, the characters and a '\0' (aiString's layout).
std::optional<std::string> text(const aiMaterial& material, const char* key, unsigned semantic = 0) {
  const aiMaterialProperty* p = property(material, key, semantic);
  if (!p || p->mType != aiPTI_String || p->mDataLength < sizeof(std::uint32_t)) return std::nullopt;
  std::uint32_t length;
  std::memcpy(&length, p->mData, sizeof length);
  length = std::min<std::uint32_t>(length, p->mDataLength - sizeof length);
  return std::string(p->mData + sizeof length, length);
}

void noteOnce(std::vector<std::string>& not_drawn, const std::string& what) {
  if (std::find(not_drawn.begin(), not_drawn.end(), what) == not_drawn.end()) not_drawn.push_back(what);
}

int glWrap(int assimp_mode) {
  if (assimp_mode == aiTextureMapMode_Clamp) return kGlClampToEdge;
  if (assimp_mode == aiTextureMapMode_Mirror) return kGlMirroredRepeat;
  return kGlRepeat;
}

Material glMaterial(const aiMaterial& file) {
  const glm::vec4 base = floats(file, "$clr.base", 4).value_or(floats(file, "$clr.diffuse", 4).value_or(glm::vec4(1.0f)));
  const float metallic = std::clamp(floats(file, "$mat.metallicFactor", 1).value_or(glm::vec4(1.0f)).x, 0.0f, 1.0f);
  const float roughness = std::clamp(floats(file, "$mat.roughnessFactor", 1).value_or(glm::vec4(1.0f)).x, 0.0f, 1.0f);
  const glm::vec4 emissive = floats(file, "$clr.emissive", 3).value_or(glm::vec4(0.0f));
  Material m;
  m.ambient = glm::vec4(glm::vec3(base), 1.0f);
  m.diffuse = base;
  m.specular = glm::vec4(glm::mix(glm::vec3(0.04f), glm::vec3(base), metallic) * (1.0f - roughness), 1.0f);
  const float r2 = roughness * roughness;
  m.shininess = r2 > 0.0f ? std::clamp(2.0f / (r2 * r2) - 2.0f, 0.0f, 128.0f) : 128.0f;
  m.emission = glm::vec4(glm::vec3(emissive), 1.0f);
  return m;
}

// JSON has no NaN, but a factor of 1e39 is infinite as a float.
void checkFiniteMaterial(const std::string& path, unsigned index, const Material& m) {
  const glm::vec4 colours[] = {m.ambient, m.diffuse, m.specular, m.emission};
  bool finite = std::isfinite(m.shininess);
  for (const glm::vec4& c : colours) {
    finite = finite && std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a);
  }
  if (!finite) refuseMeshFile(path, "materials[" + std::to_string(index) + "]: a factor is too large for a float");
}

std::optional<FileTexture> baseColorTexture(const std::string& path, const aiScene& scene, const aiMaterial& material,
                                            std::vector<std::string>& not_drawn) {
  unsigned semantic = aiTextureType_BASE_COLOR;
  std::optional<std::string> file = text(material, "$tex.file", semantic);
  if (!file) file = text(material, "$tex.file", semantic = aiTextureType_DIFFUSE);
  if (!file) return std::nullopt;
  if (integer(material, "$tex.uvwsrc", semantic).value_or(0) != 0) {
    noteOnce(not_drawn, "base-colour textures on a second UV set");
    return std::nullopt;
  }
  FileTexture texture;
  if (!file->empty() && (*file)[0] == '*') {
    const long index = std::strtol(file->c_str() + 1, nullptr, 10);
    if (index < 0 || unsigned(index) >= scene.mNumTextures || !scene.mTextures[index]) {
      refuseMeshFile(path, "a material's texture " + *file + " names no embedded image");
    }
    const aiTexture& image = *scene.mTextures[index];
    if (image.mHeight != 0) refuseMeshFile(path, "embedded image " + std::to_string(index) + " is not an encoded image file");
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(image.pcData);
    texture.encoded.assign(bytes, bytes + image.mWidth);
    texture.label = path + ": image " + std::to_string(index);
  } else {
    texture.path = (std::filesystem::path(path).parent_path() / percentDecoded(*file)).string();
    texture.label = texture.path;
  }
  texture.mag_filter = integer(material, "$tex.mappingfiltermag", semantic).value_or(0);
  texture.min_filter = integer(material, "$tex.mappingfiltermin", semantic).value_or(0);
  if (const std::optional<int> u = integer(material, "$tex.mapmodeu", semantic)) texture.wrap_s = glWrap(*u);
  if (const std::optional<int> v = integer(material, "$tex.mapmodev", semantic)) texture.wrap_t = glWrap(*v);
  return texture;
}

// The maps a glTF material can have besides its base colour, by Assimp's texture type.
void listOtherMaps(const aiMaterial& material, std::vector<std::string>& not_drawn) {
  static const std::pair<aiTextureType, const char*> kMaps[] = {
      {aiTextureType_NORMALS, "normal maps"},
      {aiTextureType_LIGHTMAP, "occlusion maps"},
      {aiTextureType_UNKNOWN, "metallic-roughness maps"},
      {aiTextureType_EMISSIVE, "emissive maps"},
      {aiTextureType_SPECULAR, "specular maps"},
      {aiTextureType_SHEEN, "sheen maps"},
      {aiTextureType_CLEARCOAT, "clearcoat maps"},
      {aiTextureType_TRANSMISSION, "transmission maps"}};
  for (const auto& [type, name] : kMaps) {
    if (text(material, "$tex.file", type)) noteOnce(not_drawn, name);
  }
}

// Per-material state a GL program would set around the draw, which the scene decides here.
void listBlending(const aiMaterial& material, std::vector<std::string>& not_drawn) {
  const std::string alpha_mode = text(material, "$mat.gltf.alphaMode").value_or("OPAQUE");
  if (alpha_mode != "OPAQUE") noteOnce(not_drawn, "alphaMode " + alpha_mode + " (drawn opaque)");
  const aiMaterialProperty* two_sided = property(material, "$mat.twosided");
  if (two_sided && two_sided->mDataLength >= 1 && two_sided->mData[0] != 0) {
    noteOnce(not_drawn, "doubleSided (the scene's light_model decides two-sided lighting)");
  }
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::string percentDecoded(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hexDigit(uri[i + 1]) >= 0 && hexDigit(uri[i + 2]) >= 0) {
      out.push_back(char(hexDigit(uri[i + 1]) * 16 + hexDigit(uri[i + 2])));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

std::uint64_t embeddedImageBytes(const aiScene& scene) {
  std::uint64_t bytes = 0;
  for (unsigned t = 0; t < scene.mNumTextures; ++t) {
    if (scene.mTextures[t] && scene.mTextures[t]->mHeight == 0) bytes += scene.mTextures[t]->mWidth;
  }
  return bytes;
}

std::vector<FileMaterial> gltfMaterials(const std::string& path, const aiScene& scene, std::size_t file_materials,
                                        std::vector<std::string>& not_drawn) {
  std::vector<FileMaterial> materials;
  for (unsigned i = 0; i < scene.mNumMaterials && i < file_materials; ++i) {
    const aiMaterial* file = scene.mMaterials[i];
    FileMaterial material;
    if (file) {
      material.name = text(*file, "?mat.name").value_or("");
      material.material = glMaterial(*file);
      checkFiniteMaterial(path, i, material.material);
      material.base_color_texture = baseColorTexture(path, scene, *file, not_drawn);
      listOtherMaps(*file, not_drawn);
      listBlending(*file, not_drawn);
    }
    materials.push_back(std::move(material));
  }
  return materials;
}

}  // namespace ffraster
