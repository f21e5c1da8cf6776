// ASCII STL files: see stl_reader.h for the contract.
#include <io/stl_reader.h>

#include <io/decimal_number.h>

#include <cstdint>
#include <cstring>

namespace ffraster {

namespace {

// Assimp's character classes (ParsingUtils.h); the end of the file reads as '\0'.
bool isLineEnd(char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; }
bool isSpace(char c) { return c == ' ' || c == '\t'; }
bool isSpaceOrNewLine(char c) { return isSpace(c) || isLineEnd(c); }

class StlText {
 public:
  StlText(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}
  const std::string& path() const { return path_; }

  char at(std::size_t offset = 0) const { return pos_ + offset < bytes_.size() ? bytes_[pos_ + offset] : '\0'; }
  bool startsWith(const char* word) const { return bytes_.compare(pos_, std::strlen(word), word) == 0; }
  void skip(std::size_t n) { pos_ += n; }
  void skipSpaces() { while (isSpace(at())) ++pos_; }
  // Assimp's SkipSpacesAndLineEnd: false at the end of the file.
  bool skipSpacesAndLineEnds() {
    while (isSpace(at()) || at() == '\r' || at() == '\n') ++pos_;
    return at() != '\0';
  }
  bool atEnd() const { return pos_ >= bytes_.size(); }

  // Assimp's IsAsciiSTL on what is left: not sized as a binary STL, "solid" after spaces,
  // and 7-bit text.
  bool solidFollows() const {
    if (isBinaryStl(bytes_.substr(pos_))) return false;
    std::size_t p = pos_;
    while (p < bytes_.size() && isSpace(bytes_[p])) ++p;
    if (p + 5 >= bytes_.size() || bytes_.compare(p, 5, "solid") != 0) return false;
    if (bytes_.size() - pos_ < 500) return true;
    for (std::size_t i = p; i < p + 500 && i < bytes_.size(); ++i) {
      if (static_cast<unsigned char>(bytes_[i]) > 127) return false;
    }
    return true;
  }

  glm::vec3 vector(std::size_t solid) {
    glm::vec3 v;
    for (int k = 0; k < 3; ++k) {
      skipSpaces();
      const char* first = bytes_.data() + pos_;
      const char* end = parseFloat(first, bytes_.data() + bytes_.size(), v[k]);
      if (!end) {
        std::size_t n = 0;
        while (!isSpaceOrNewLine(at(n)) && n < 20) ++n;
        refuse(solid, "'" + std::string(first, n) + "' is not a number");
      }
      pos_ = std::size_t(end - bytes_.data());
    }
    return v;
  }

  [[noreturn]] void refuse(std::size_t solid, const std::string& what) const {
    refuseMeshFile(path_, "solid " + std::to_string(solid) + ": " + what);
  }

 private:
  const std::string& path_;
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

// One `solid ... endsolid` block, as Assimp's LoadASCIIFile reads it.
// The arrays an ASCII STL fills hold about twice its text (28 bytes a vertex from some 13
// bytes of "vertex x y z"): checked as they grow, before they pass `max_bytes`.
void checkGrowth(const std::string& path, const FileMesh& mesh, std::uint64_t max_bytes) {
  const std::uint64_t bytes = (std::uint64_t(mesh.positions.size()) + mesh.normals.size()) * sizeof(glm::vec3) +
                              std::uint64_t(mesh.positions.size()) * sizeof(std::uint32_t);
  if (bytes > max_bytes) {
    refuseMeshFile(path, "its vertices need more than the memory limit of " + std::to_string(max_bytes) +
                             " bytes; raise it with --max-memory");
  }
}

void readSolid(StlText& text, std::size_t solid, FileMesh& mesh, std::uint64_t max_bytes) {
  const std::size_t first_vertex = mesh.positions.size();
  text.skipSpaces();
  text.skip(5);  // "solid"
  text.skipSpaces();
  while (!isSpaceOrNewLine(text.at())) text.skip(1);  // the name
  int facet_vertices = 3;
  while (text.skipSpacesAndLineEnds()) {
    if (text.startsWith("facet") && isSpaceOrNewLine(text.at(5)) && text.at(5) != '\0') {
      facet_vertices = 0;
      text.skip(6);
      text.skipSpaces();
      if (!text.startsWith("normal")) text.refuse(solid, "a facet without its normal");
      if (text.at(6) == '\0') text.refuse(solid, "the file ends inside a facet line");
      text.skip(7);
      const glm::vec3 normal = text.vector(solid);
      mesh.normals.insert(mesh.normals.end(), 3, normal);
      checkGrowth(text.path(), mesh, max_bytes);
    } else if (text.startsWith("vertex") && isSpaceOrNewLine(text.at(6))) {
      if (facet_vertices >= 3) {  // a facet's fourth vertex: Assimp skips it
        text.skip(1);
        continue;
      }
      if (text.at(6) == '\0') text.refuse(solid, "the file ends inside a vertex line");
      text.skip(7);
      mesh.positions.push_back(text.vector(solid));
      checkGrowth(text.path(), mesh, max_bytes);
      ++facet_vertices;
    } else if (text.startsWith("endsolid")) {
      do text.skip(1); while (!isLineEnd(text.at()));
      text.skipSpacesAndLineEnds();
      break;
    } else {
      do text.skip(1); while (!isSpaceOrNewLine(text.at()));
    }
  }
  const std::size_t vertices = mesh.positions.size() - first_vertex;
  if (vertices == 0) text.refuse(solid, "no vertices (Assimp refuses a mesh without faces)");
  if (vertices % 3 != 0) text.refuse(solid, std::to_string(vertices) + " vertices, not three a facet");
  if (mesh.normals.size() != mesh.positions.size()) text.refuse(solid, "a facet without its normal");
  PolygonFaces faces;
  faces.sizes.assign(vertices / 3, 3);
  for (std::size_t v = 0; v < vertices; ++v) faces.corners.push_back(std::uint32_t(first_vertex + v));
  mesh.meshes.push_back(std::move(faces));
}

}  // namespace

bool isBinaryStl(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t triangles;
  std::memcpy(&triangles, bytes.data() + 80, sizeof triangles);  // little-endian host
  return std::uint64_t(triangles) * 50 + 84 == bytes.size();
}

FileMesh readAsciiStlMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes) {
  StlText text(path, bytes);
  if (!text.solidFollows()) {
    refuseMeshFile(path, "not an STL file: neither binary (84 + 50 bytes a triangle, the count at byte 80) "
                         "nor ASCII (7-bit text starting with \"solid\")");
  }
  FileMesh mesh;
  for (std::size_t solid = 0; !text.atEnd() && text.solidFollows(); ++solid) {
    if (mesh.positions.size() > 0xffffffffu) refuseMeshFile(path, "more vertices than 32-bit indices address");
    readSolid(text, solid, mesh, max_bytes);
  }
  return mesh;
}

}  // namespace ffraster
