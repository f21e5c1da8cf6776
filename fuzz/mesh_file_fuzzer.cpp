// libFuzzer target: the mesh file readers (io/mesh_file.h) on arbitrary bytes, every format
// the tool accepts.
//
// Contract: the first input byte chooses the extension (byte % 5: .ply, .obj, .stl, .gltf,
// .glb), the rest is the file's content, written to a file of that extension in a private
// temporary directory (readMeshFile dispatches by extension, and Assimp reads glTF and
// binary STL from a path). For every input readMeshFile either returns a Mesh whose indices
// all address its vertices, with finite positions, normals, colours and texture coordinates
// (each array empty or one a vertex) and draws that cover the indices in order with
// materials it has, or throws MeshFileError;
// anything else (another exception, crash, hang, sanitizer report) is a bug. Seeds: the
// model files of assimp-testmodels, each with its extension's byte in front
// (.ci/steps/30-fuzz.sh makes them). FFRASTER_FUZZ_MESH_FORMATS, a comma-separated list of
// extensions without the dot (say "ply,obj,stl"), limits the run to those formats: inputs
// whose first byte picks another are skipped (docs/bad-input.md says why the CI's short run
// leaves glTF out).
#include <io/mesh_file.h>

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

constexpr const char* kExtensions[] = {".ply", ".obj", ".stl", ".gltf", ".glb"};
constexpr std::uint64_t kMaxBytes = 256ull << 20;  // as a small --max-memory

const std::string& scratchDirectory() {
  static const std::string directory = [] {
    char name[] = "/tmp/ffraster_mesh_fuzzer_XXXXXX";
    if (!::mkdtemp(name)) std::abort();
    return std::string(name);
  }();
  return directory;
}

void checkMesh(const ffraster::Mesh& mesh) {
  for (std::uint32_t index : mesh.indices) {
    if (index >= mesh.vertexCount()) std::abort();
  }
  if (mesh.indices.size() % 3 != 0 || mesh.indices.empty()) std::abort();
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) std::abort();
  for (const glm::vec3& p : mesh.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
  }
  for (const glm::vec3& n : mesh.normals) {
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) std::abort();
  }
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) std::abort();
  if (!mesh.texcoords.empty() && mesh.texcoords.size() != mesh.positions.size()) std::abort();
  for (const glm::vec4& c : mesh.colors) {
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || !std::isfinite(c.a)) std::abort();
  }
  for (const glm::vec2& t : mesh.texcoords) {
    if (!std::isfinite(t.x) || !std::isfinite(t.y)) std::abort();
  }
  std::size_t next = 0;
  for (const ffraster::MeshDraw& draw : mesh.draws) {
    if (draw.first_index != next || draw.index_count % 3 != 0 || draw.material >= int(mesh.materials.size())) std::abort();
    next += draw.index_count;
  }
  if (!mesh.draws.empty() && next != mesh.indices.size()) std::abort();
}

// Whether FFRASTER_FUZZ_MESH_FORMATS (unset: every format) names kExtensions[k].
bool formatWanted(int k) {
  static const std::string formats = [] {
    const char* list = std::getenv("FFRASTER_FUZZ_MESH_FORMATS");
    return list ? "," + std::string(list) + "," : std::string();
  }();
  return formats.empty() || formats.find("," + std::string(kExtensions[k] + 1) + ",") != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || !formatWanted(data[0] % 5)) return 0;
  const std::string path = scratchDirectory() + "/input" + kExtensions[data[0] % 5];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  try {
    checkMesh(ffraster::readMeshFile(path, kMaxBytes));
  } catch (const ffraster::MeshFileError&) {
    // A clean refusal.
  }
  return 0;
}
