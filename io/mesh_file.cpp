// Mesh files: see mesh_file.h for the contract.
#include <io/mesh_file.h>

#include <io/gltf_check.h>
#include <io/gltf_materials.h>
#include <io/mesh_reader.h>
#include <io/obj_reader.h>
#include <io/ply_reader.h>
#include <io/stl_reader.h>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <dlfcn.h>
#include <glm/glm.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <mutex>
#include <vector>

#ifndef FFRASTER_ASSIMP_LIBRARY
#define FFRASTER_ASSIMP_LIBRARY "libassimp.so.5"
#endif

namespace ffraster {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw MeshFileError(path + ": " + what);
}

std::string lowercase(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// What can be said about the path before it is read; returns its extension, lower case.
std::string checkFile(const std::string& path, std::uint64_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) refuse(path, "no such mesh file");
  if (error) refuse(path, "cannot be accessed: " + error.message());
  if (fs::is_directory(status)) refuse(path, "is a directory, not a mesh file");
  const std::string extension = lowercase(fs::path(path).extension().string());
  if (extension != ".ply" && extension != ".obj" && extension != ".gltf" && extension != ".glb" &&
      extension != ".stl") {
    refuse(path, "is not a mesh file this tool reads (.ply, .obj, .gltf, .glb or .stl)");
  }
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) refuse(path, "cannot be read: " + error.message());
  if (size == 0) refuse(path, "the mesh file is empty");
  if (size > max_bytes) {
    refuse(path, "the file alone (" + std::to_string(size) + " bytes) is more than the memory limit of " +
                     std::to_string(max_bytes) + " bytes; raise it with --max-memory");
  }
  if (!std::ifstream(path, std::ios::binary)) refuse(path, "cannot be opened for reading");
  return extension;
}

// Assimp's C API, opened with dlopen the first time a model file is read: mapped at start-up,
// Assimp and its draco and minizip cost every run ~7 ms of loading and relocation, and
// most runs read no model. The library is the one the build found (FFRASTER_ASSIMP_LIBRARY,
// its soname); the headers give the structures, which need none of its code.
struct AssimpLibrary {
  decltype(&aiImportFile) import_file = nullptr;
  decltype(&aiReleaseImport) release_import = nullptr;
  decltype(&aiGetErrorString) error_string = nullptr;
};

template <typename Function>
void bind(void* handle, const char* name, Function& function) {
  function = reinterpret_cast<Function>(::dlsym(handle, name));
}

const AssimpLibrary& assimpLibrary(const std::string& path) {
  static std::once_flag once;
  static AssimpLibrary library;
  static std::string failure;
  std::call_once(once, [] {
    void* handle = ::dlopen(FFRASTER_ASSIMP_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* reason = ::dlerror();
      failure = reason ? reason : "cannot open";
      return;
    }
    bind(handle, "aiImportFile", library.import_file);
    bind(handle, "aiReleaseImport", library.release_import);
    bind(handle, "aiGetErrorString", library.error_string);
    if (!library.import_file || !library.release_import || !library.error_string) {
      failure = "it lacks Assimp's C API (aiImportFile, aiReleaseImport, aiGetErrorString)";
    }  // kept open for the rest of the process
  });
  if (!failure.empty()) {
    refuse(path, "model files are read by Assimp (" FFRASTER_ASSIMP_LIBRARY "), which could not be loaded: " + failure);
  }
  return library;
}

// One mesh of the file under its node's accumulated transform.
struct MeshInstance {
  const aiMesh* mesh = nullptr;
  aiMatrix4x4 transform;  // identity unless the node tree says otherwise
};

void collectInstances(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                      std::vector<MeshInstance>& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    if (node.mMeshes[k] < scene.mNumMeshes) out.push_back({scene.mMeshes[node.mMeshes[k]], transform});
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    if (node.mChildren[c]) collectInstances(scene, *node.mChildren[c], transform, out);
  }
}

std::vector<MeshInstance> meshInstances(const aiScene& scene) {
  std::vector<MeshInstance> instances;
  if (scene.mRootNode) {
    collectInstances(scene, *scene.mRootNode, aiMatrix4x4(), instances);
  } else {
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) instances.push_back({scene.mMeshes[m], aiMatrix4x4()});
  }
  return instances;
}

bool isExactIdentity(const aiMatrix4x4& m) {
  const aiMatrix4x4 identity;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (m[r][c] != identity[r][c]) return false;
    }
  }
  return true;
}

bool finite(const aiVector3D& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct Counts {
  std::uint64_t vertices = 0, triangles = 0, other_faces = 0;
  bool normals = true;     // every mesh has them
  bool colors = false;     // some mesh has them (the others' are white)
  bool texcoords = false;  // some mesh has them (the others' are (0, 0))
};

// Checks every instance's faces and floats and counts what the Mesh will hold.
Counts checkAndCount(const std::string& path, const std::vector<MeshInstance>& instances) {
  Counts counts;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const aiMesh& mesh = *instances[i].mesh;
    const std::string where = "mesh " + std::to_string(i);
    counts.normals = counts.normals && mesh.mNormals != nullptr;
    counts.colors = counts.colors || mesh.mColors[0] != nullptr;
    counts.texcoords = counts.texcoords || mesh.mTextureCoords[0] != nullptr;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      if (!finite(mesh.mVertices[v])) refuse(path, where + ", vertex " + std::to_string(v) + ": a coordinate is NaN or infinite");
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices > 3) refuse(path, where + ", face " + std::to_string(f) + ": not triangulated");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          refuse(path, where + ", face " + std::to_string(f) + ": index " + std::to_string(face.mIndices[k]) +
                           " is out of range (" + std::to_string(mesh.mNumVertices) + " vertices)");
        }
      }
      if (face.mNumIndices == 3) ++counts.triangles; else ++counts.other_faces;
    }
    counts.vertices += mesh.mNumVertices;
  }
  if (counts.triangles == 0) {
    refuse(path, counts.other_faces > 0 ? "has only points or lines, no triangles to draw"
                                        : "has no faces (a point cloud?), no triangles to draw");
  }
  if (counts.vertices > std::numeric_limits<std::uint32_t>::max()) {
    refuse(path, std::to_string(counts.vertices) + " vertices are more than 32-bit indices address");
  }
  return counts;
}

glm::dmat4 toDouble(const aiMatrix4x4& m) {
  glm::dmat4 out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out[c][r] = double(m[r][c]);  // aiMatrix4x4 is row-major
  }
  return out;
}

// `rgb_colors`: the file's colours have no alpha (Assimp gives them 0; GL's and glTF's is 1).
void appendInstance(const MeshInstance& instance, const Counts& counts, bool rgb_colors, Mesh& out) {
  const bool with_normals = counts.normals;
  const aiMesh& mesh = *instance.mesh;
  const auto base = std::uint32_t(out.positions.size());
  const bool identity = isExactIdentity(instance.transform);
  const glm::dmat4 m = toDouble(instance.transform);
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(m)));
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    if (identity) {
      out.positions.emplace_back(p.x, p.y, p.z);
    } else {
      out.positions.push_back(glm::vec3(glm::dvec3(m * glm::dvec4(p.x, p.y, p.z, 1.0))));
    }
    if (!with_normals) continue;
    const aiVector3D& n = mesh.mNormals[v];
    if (identity) {
      out.normals.emplace_back(n.x, n.y, n.z);
    } else {
      const glm::dvec3 turned = normal_matrix * glm::dvec3(n.x, n.y, n.z);
      const double length = glm::length(turned);
      out.normals.push_back(length > 0.0 ? glm::vec3(turned / length) : glm::vec3(0.0f));
    }
  }
  for (unsigned v = 0; counts.colors && v < mesh.mNumVertices; ++v) {
    const aiColor4D c = mesh.mColors[0] ? mesh.mColors[0][v] : aiColor4D(1.0f, 1.0f, 1.0f, 1.0f);
    out.colors.emplace_back(c.r, c.g, c.b, rgb_colors ? 1.0f : c.a);
  }
  // Assimp's glTF importer already gives t as 1 - t (GL's origin), the flip the Mesh contract asks.
  for (unsigned v = 0; counts.texcoords && v < mesh.mNumVertices; ++v) {
    const aiVector3D t = mesh.mTextureCoords[0] ? mesh.mTextureCoords[0][v] : aiVector3D(0.0f);
    out.texcoords.emplace_back(t.x, t.y);
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
  }
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) refuse(path, "cannot be read");
  return bytes;
}

// Once per file: what it holds and the tool does not draw.
void warnNotDrawn(const std::string& path, const std::vector<std::string>& not_drawn) {
  if (not_drawn.empty()) return;
  std::string list;
  for (const std::string& item : not_drawn) list += (list.empty() ? "" : "; ") + item;
  std::cerr << "ffraster: warning: " << path << ": not drawn: " << list << "\n";
}

template <typename Vector>
bool isFinite(const Vector& value) {
  for (int k = 0; k < Vector::length(); ++k) {
    if (!std::isfinite(value[k])) return false;
  }
  return true;
}

template <typename Vector>
void checkFinite(const std::string& path, const std::vector<Vector>& values, const char* what) {
  for (std::size_t v = 0; v < values.size(); ++v) {
    if (!isFinite(values[v])) refuse(path, "vertex " + std::to_string(v) + ": " + what + " is NaN or infinite");
  }
}

// A file's normals light the mesh unless one is NaN or infinite or every one is zero (STL
// exporters that write facet normals (0, 0, 0)): then they are dropped, with one warning,
// and the renderer computes "mesh" normals from the faces.
void dropUnusableNormals(const std::string& path, std::vector<glm::vec3>& normals) {
  if (normals.empty()) return;
  std::string problem;
  bool any_nonzero = false;
  for (std::size_t v = 0; v < normals.size() && problem.empty(); ++v) {
    if (!isFinite(normals[v])) problem = "the normal of vertex " + std::to_string(v) + " is NaN or infinite";
    any_nonzero = any_nonzero || normals[v] != glm::vec3(0.0f);
  }
  if (problem.empty() && !any_nonzero) problem = "every vertex normal is zero";
  if (problem.empty()) return;
  std::cerr << "ffraster: warning: " << path << ": " << problem << "; drawn with normals computed from the faces\n";
  normals.clear();
  normals.shrink_to_fit();
}

std::string arraysTooLarge(std::uint64_t triangles, std::uint64_t vertices, std::uint64_t bytes, std::uint64_t max_bytes) {
  return std::to_string(triangles) + " triangles and " + std::to_string(vertices) + " vertices need " +
         std::to_string(bytes) + " bytes, more than the memory limit of " + std::to_string(max_bytes) +
         " bytes; raise it with --max-memory";
}

// A file read by the project's own readers (ply_reader.h, ...) as the Mesh Assimp made of it.

// Ear cutting takes time that grows with the cube of a polygon's corners (Assimp's
// algorithm, kept for its triangles): a face of a million corners, a few megabytes of file,
// would run for days. Faces of up to kMaxPolygonCorners, and a total work of at most
// kMaxPolygonWork corner^3, take a few seconds at most.
void checkPolygonSizes(const std::string& path, const std::vector<PolygonFaces>& meshes) {
  constexpr std::uint32_t kMaxPolygonCorners = 1024;
  constexpr std::uint64_t kMaxPolygonWork = std::uint64_t(1) << 32;
  std::uint64_t work = 0;
  for (const PolygonFaces& faces : meshes) {
    for (std::size_t f = 0; f < faces.sizes.size(); ++f) {
      const std::uint64_t n = faces.sizes[f];
      if (n <= 4) continue;
      if (n > kMaxPolygonCorners) {
        refuse(path, "face " + std::to_string(f) + " has " + std::to_string(n) + " corners; polygons of more than " +
                         std::to_string(kMaxPolygonCorners) + " corners are refused (their triangulation would take too long)");
      }
      work += n * n * n;
      if (work > kMaxPolygonWork) refuse(path, "its polygons are too many and too large to triangulate in reasonable time");
    }
  }
}

Mesh meshFromFile(const std::string& path, FileMesh file, std::uint64_t max_bytes) {
  checkFinite(path, file.positions, "a coordinate");
  checkFinite(path, file.colors, "a colour");
  checkFinite(path, file.texcoords, "a texture coordinate");
  std::uint64_t triangles = 0, other_faces = 0;
  for (const PolygonFaces& faces : file.meshes) {
    triangles += triangleBound(faces);
    other_faces += faces.sizes.size();
  }
  if (triangles == 0) {
    refuse(path, other_faces > 0 ? "has only points or lines, no triangles to draw"
                                 : "has no faces (a point cloud?), no triangles to draw");
  }
  const std::uint64_t vertices = file.positions.size();
  const std::uint64_t bytes =
      meshArrayBytes(vertices, !file.normals.empty(), triangles, !file.colors.empty(), !file.texcoords.empty());
  if (bytes > max_bytes) refuse(path, arraysTooLarge(triangles, vertices, bytes, max_bytes));
  checkPolygonSizes(path, file.meshes);
  Mesh mesh;
  mesh.indices.reserve(triangles * 3);
  for (std::size_t m = 0; m < file.meshes.size(); ++m) {
    const std::size_t first = mesh.indices.size();
    triangulate(file.positions, file.meshes[m], mesh.indices);
    // One draw a mesh of the file that has triangles, with its material.
    if (!file.materials.empty() && mesh.indices.size() > first) {
      mesh.draws.push_back({first, mesh.indices.size() - first, file.mesh_materials[m]});
    }
  }
  if (mesh.indices.empty()) refuse(path, "its polygons give no triangles (not one ear found)");
  dropUnusableNormals(path, file.normals);
  mesh.positions = std::move(file.positions);
  mesh.normals = std::move(file.normals);
  mesh.colors = std::move(file.colors);
  mesh.texcoords = std::move(file.texcoords);
  mesh.materials = std::move(file.materials);
  warnNotDrawn(path, file.not_drawn);  // only for a file that is drawn
  return mesh;
}

}  // namespace

std::uint64_t meshArrayBytes(std::uint64_t vertices, bool normals, std::uint64_t triangles, bool colors, bool texcoords) {
  const std::uint64_t per_vertex = sizeof(glm::vec3) * (normals ? 2 : 1) + (colors ? sizeof(glm::vec4) : 0) +
                                   (texcoords ? sizeof(glm::vec2) : 0);
  return vertices * per_vertex + triangles * 3 * sizeof(std::uint32_t);
}

namespace {

// Assimp's C API keeps the last error in one string for the whole process, so an import
// and the reading of its error happen under one lock (threads may read files at once).
const aiScene* importScene(const AssimpLibrary& assimp, const std::string& path, std::string& error) {
  static std::mutex import_mutex;
  const std::lock_guard<std::mutex> lock(import_mutex);
  const aiScene* scene = assimp.import_file(path.c_str(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (!scene) error = assimp.error_string();
  return scene;
}

// What a glTF file's meshes hold besides their first colour and UV set.
void listMeshExtras(const std::vector<MeshInstance>& instances, const Counts& counts, std::vector<std::string>& not_drawn) {
  bool second_uv = false, second_colors = false;
  for (const MeshInstance& instance : instances) {
    second_uv = second_uv || instance.mesh->mTextureCoords[1] != nullptr;
    second_colors = second_colors || instance.mesh->mColors[1] != nullptr;
  }
  if (second_uv) not_drawn.push_back("a second UV set (TEXCOORD_1 and on)");
  if (second_colors) not_drawn.push_back("a second colour set (COLOR_1 and on)");
  if (counts.other_faces > 0) not_drawn.push_back(std::to_string(counts.other_faces) + " points and line segments");
}

// Whether a glTF mesh's COLOR_0 is RGB (Assimp's meshes are the file's primitives in order).
bool rgbColors(const aiScene& scene, const GltfFacts& gltf, const aiMesh* mesh) {
  if (gltf.rgb_colors.size() != scene.mNumMeshes) return false;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    if (scene.mMeshes[m] == mesh) return gltf.rgb_colors[m];
  }
  return false;
}

// The file through Assimp; `gltf` (for .gltf and .glb files) adds its materials and draws and
// the warning on what is not drawn.
Mesh readWithAssimp(const std::string& path, std::uint64_t max_bytes, const GltfFacts* gltf) {
  checkFile(path, max_bytes);
  Mesh mesh;
  std::vector<std::string> not_drawn;
  {
    const AssimpLibrary& assimp = assimpLibrary(path);
    // Assimp's imported copy, freed at the end of this block.
    const auto release = [&assimp](const aiScene* imported) { assimp.release_import(imported); };
    std::string error;
    const std::unique_ptr<const aiScene, decltype(release)> imported(importScene(assimp, path, error), release);
    const aiScene* scene = imported.get();
    if (!scene) refuse(path, "not a mesh Assimp can read: " + error);
    if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) refuse(path, "the file is incomplete (Assimp read no complete scene)");
    if (scene->mNumMeshes == 0) refuse(path, "contains no mesh");
    const std::vector<MeshInstance> instances = meshInstances(*scene);
    if (instances.empty()) refuse(path, "no node of the file uses a mesh");
    const Counts counts = checkAndCount(path, instances);
    const std::uint64_t bytes = meshArrayBytes(counts.vertices, counts.normals, counts.triangles, counts.colors, counts.texcoords) +
                                (gltf ? embeddedImageBytes(*scene) : 0);
    if (bytes > max_bytes) refuse(path, arraysTooLarge(counts.triangles, counts.vertices, bytes, max_bytes));
    mesh.positions.reserve(counts.vertices);
    if (counts.normals) mesh.normals.reserve(counts.vertices);
    if (counts.colors) mesh.colors.reserve(counts.vertices);
    if (counts.texcoords) mesh.texcoords.reserve(counts.vertices);
    mesh.indices.reserve(counts.triangles * 3);
    if (gltf) {
      mesh.materials = gltfMaterials(path, *scene, gltf->materials, not_drawn);
      listMeshExtras(instances, counts, not_drawn);
    }
    for (const MeshInstance& instance : instances) {
      const std::size_t first = mesh.indices.size();
      appendInstance(instance, counts, gltf && rgbColors(*scene, *gltf, instance.mesh), mesh);
      if (mesh.materials.empty() || mesh.indices.size() == first) continue;
      const unsigned material = instance.mesh->mMaterialIndex;
      mesh.draws.push_back({first, mesh.indices.size() - first, material < mesh.materials.size() ? int(material) : -1});
    }
  }
  checkFinite(path, mesh.colors, "a colour");
  checkFinite(path, mesh.texcoords, "a texture coordinate");
  dropUnusableNormals(path, mesh.normals);
  if (gltf) {
    for (const std::string& extension : gltf->extensions_used) not_drawn.push_back("extension " + extension);
    warnNotDrawn(path, not_drawn);
  }
  return mesh;
}

}  // namespace

Mesh readMeshFile(const std::string& path, std::uint64_t max_bytes) {
  const std::string extension = checkFile(path, max_bytes);
  if (extension == ".ply") return meshFromFile(path, readPlyMesh(path, fileBytes(path), max_bytes), max_bytes);
  if (extension == ".obj") return meshFromFile(path, readObjMesh(path, fileBytes(path), max_bytes), max_bytes);
  if (extension == ".stl") {
    const std::string bytes = fileBytes(path);
    if (!isBinaryStl(bytes)) return meshFromFile(path, readAsciiStlMesh(path, bytes, max_bytes), max_bytes);
  }
  if (extension == ".gltf" || extension == ".glb") {
    const GltfFacts facts = checkGltfFile(path, extension, fileBytes(path));
    return readWithAssimp(path, max_bytes, &facts);
  }
  return readWithAssimp(path, max_bytes, nullptr);
}

Mesh readMeshFileWithAssimp(const std::string& path, std::uint64_t max_bytes) {
  return readWithAssimp(path, max_bytes, nullptr);
}

Mesh readMeshObject(const SurfaceObject& object, std::uint64_t max_bytes) {
  return readMeshFile(object.file, max_bytes);
}

}  // namespace ffraster
