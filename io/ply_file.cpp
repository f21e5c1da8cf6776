// PLY export: see ply_file.h for the contract.
#include <io/ply_file.h>

#include <io/file_writer.h>
#include <io/image_file.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ffraster {

namespace {

static_assert(sizeof(float) == 4 && sizeof(std::uint32_t) == 4, "PLY properties are 32-bit");

// The byte order of the host; PLY binary_little_endian needs it swapped on big-endian hosts.
bool hostIsLittleEndian() {
  const std::uint32_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

template <typename T>
void putLittleEndian(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!hostIsLittleEndian()) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

std::string plyHeader(const Mesh& mesh) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment ffraster mesh, exactly as drawn\n"
    << "element vertex " << mesh.vertexCount() << "\n"
    << "property float x\nproperty float y\nproperty float z\n"
    << "property float nx\nproperty float ny\nproperty float nz\n"
    << "property float u\nproperty float v\n";
  if (!mesh.texcoords.empty()) h << "property float s\nproperty float t\n";
  if (!mesh.colors.empty()) h << "property float red\nproperty float green\nproperty float blue\nproperty float alpha\n";
  h << "element face " << mesh.triangleCount() << "\n"
    << "property list uchar uint vertex_indices\nend_header\n";
  return h.str();
}

std::string plyBody(const Mesh& mesh) {
  std::string body;
  const std::size_t vertex_bytes = 4 * (8 + (mesh.texcoords.empty() ? 0 : 2) + (mesh.colors.empty() ? 0 : 4));
  body.reserve(mesh.vertexCount() * vertex_bytes + mesh.triangleCount() * 13);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    const glm::vec2 uv = mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i];
    const float values[8] = {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z,
                             mesh.normals[i].x,   mesh.normals[i].y,   mesh.normals[i].z,
                             uv.x,                uv.y};
    for (float v : values) putLittleEndian(body, v);
    if (!mesh.texcoords.empty()) {
      for (int k = 0; k < 2; ++k) putLittleEndian(body, mesh.texcoords[i][k]);
    }
    if (!mesh.colors.empty()) {
      for (int k = 0; k < 4; ++k) putLittleEndian(body, mesh.colors[i][k]);
    }
  }
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    body.push_back(char(3));
    for (int k = 0; k < 3; ++k) putLittleEndian(body, mesh.indices[3 * t + k]);
  }
  return body;
}

template <typename T>
T getLittleEndian(std::istream& in) {
  unsigned char bytes[sizeof(T)];
  in.read(reinterpret_cast<char*>(bytes), sizeof(T));
  if (!hostIsLittleEndian()) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

}  // namespace

void writePly(const std::string& path, const Mesh& mesh) {
  const std::string header = plyHeader(mesh);
  const std::string body = plyBody(mesh);
  AtomicFile file(path);
  file.write(header);
  file.write(body);
  file.commit();
}

Mesh readPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageFileError(path + ": cannot open");
  std::size_t vertices = 0, faces = 0;
  bool texcoords = false, colors = false;
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    std::istringstream words(line);
    std::string keyword, element, name;
    words >> keyword >> element >> name;
    if (keyword == "element" && element == "vertex") std::istringstream(name) >> vertices;
    if (keyword == "element" && element == "face") std::istringstream(name) >> faces;
    if (keyword == "property" && name == "s") texcoords = true;
    if (keyword == "property" && name == "red") colors = true;
  }
  Mesh mesh;
  mesh.positions.resize(vertices);
  mesh.normals.resize(vertices);
  mesh.uvs.resize(vertices);
  if (texcoords) mesh.texcoords.resize(vertices);
  if (colors) mesh.colors.resize(vertices);
  for (std::size_t i = 0; i < vertices; ++i) {
    for (int k = 0; k < 3; ++k) mesh.positions[i][k] = getLittleEndian<float>(in);
    for (int k = 0; k < 3; ++k) mesh.normals[i][k] = getLittleEndian<float>(in);
    for (int k = 0; k < 2; ++k) mesh.uvs[i][k] = getLittleEndian<float>(in);
    for (int k = 0; texcoords && k < 2; ++k) mesh.texcoords[i][k] = getLittleEndian<float>(in);
    for (int k = 0; colors && k < 4; ++k) mesh.colors[i][k] = getLittleEndian<float>(in);
  }
  mesh.indices.resize(faces * 3);
  for (std::size_t t = 0; t < faces; ++t) {
    if (getLittleEndian<std::uint8_t>(in) != 3) throw ImageFileError(path + ": not a triangle mesh");
    for (int k = 0; k < 3; ++k) mesh.indices[3 * t + k] = getLittleEndian<std::uint32_t>(in);
  }
  if (!in) throw ImageFileError(path + ": truncated PLY file");
  return mesh;
}

}  // namespace ffraster
