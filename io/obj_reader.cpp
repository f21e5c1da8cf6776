// OBJ mesh files: see obj_reader.h for the contract. The parsing follows Assimp 5.2.5's
// ObjFileParser and ObjFileImporter step by step (their names are given where it helps).
#include <io/obj_reader.h>

#include <io/decimal_number.h>
#include <io/mtl_reader.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

namespace ffraster {

namespace {

bool isLineEnd(char c) { return c == '\r' || c == '\n' || c == '\0' || c == '\f'; }
bool isSpace(char c) { return c == ' ' || c == '\t'; }
bool isSpaceOrNewLine(char c) { return isSpace(c) || isLineEnd(c); }
bool isNumeric(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+'; }
bool isNanOrInf(const char* p) {
  const auto lower = [](char c) { return char(c | 0x20); };
  return (lower(p[0]) == 'n' && lower(p[1]) == 'a' && lower(p[2]) == 'n') ||
         (lower(p[0]) == 'i' && lower(p[1]) == 'n' && lower(p[2]) == 'f');
}

const char* skipSpaces(const char* p) {
  while (isSpace(*p)) ++p;
  return p;
}

// Past the keyword and the spaces after it (getNextToken).
const char* nextToken(const char* p) {
  while (!isSpaceOrNewLine(*p)) ++p;
  return skipSpaces(p);
}

std::string_view wordAt(const char* p) {
  const char* end = p;
  while (!isSpaceOrNewLine(*end)) ++end;
  return std::string_view(p, std::size_t(end - p));
}

enum class FaceType { polygon, line, point };

struct ObjFace {
  FaceType type = FaceType::polygon;
  std::size_t first_vertex = 0, vertices = 0;    // in ObjMeshPart::vertex_indices
  std::size_t first_normal = 0, normals = 0;     // in ObjMeshPart::normal_indices
  std::size_t first_texture = 0, textures = 0;   // in ObjMeshPart::texture_indices
};

struct ObjMeshPart {
  std::vector<ObjFace> faces;
  std::vector<std::uint32_t> vertex_indices, normal_indices, texture_indices;  // unsigned, as Assimp keeps them
  bool has_normals = false;
  long material = -1;  // none
};

class ObjParser {
 public:
  explicit ObjParser(const std::string& path) : path_(path) { material_index_["DefaultMaterial"] = 0; }

  void line(const std::string& text, int number) {
    line_number_ = number;
    const char* p = text.c_str();
    if (inside_cstype_) {
      if (*p == 'e' && wordAt(p) == "end") inside_cstype_ = false;
      return;
    }
    switch (*p) {
      case 'v': vertexData(p + 1); break;
      case 'f': face(p, FaceType::polygon); break;
      case 'l': face(p, FaceType::line); break;
      case 'p': face(p, FaceType::point); break;
      case 'u': if (wordAt(p) == "usemtl") material(p); break;
      case 'g': group(p); break;
      case 'o': object(p); break;
      case 'c': inside_cstype_ = wordAt(p) == "cstype"; break;
      case 'm': if (wordAt(p) == "mtllib") materialLibrary(p); break;
      default: break;  // comments, smoothing groups, other statements
    }
  }

  FileMesh mesh(std::uint64_t max_bytes) const;
  // The names of `mtllib` lines, in file order, and of the materials, by Assimp's index.
  const std::vector<std::string>& materialLibraries() const { return libraries_; }
  std::vector<std::string> materialNames() const {
    std::vector<std::string> names(material_index_.size());
    for (const auto& [name, index] : material_index_) names[std::size_t(index)] = name;
    return names;
  }

 private:
  [[noreturn]] void refuse(const std::string& what) const {
    refuseMeshFile(path_, "line " + std::to_string(line_number_) + ": " + what);
  }

  // getNumComponentsInDataDefinition: the words that start like a number.
  static int numberCount(const char* p) {
    int count = 0;
    for (p = skipSpaces(p); !isLineEnd(*p); p = skipSpaces(p)) {
      const bool number = isNumeric(*p) || isNanOrInf(p);
      while (!isSpaceOrNewLine(*p)) ++p;
      count += number;
    }
    return count;
  }

  // copyNextWord + fast_atof: the next word's longest number prefix.
  float number(const char*& p) const {
    p = skipSpaces(p);
    const std::string_view word = wordAt(p);
    float value = 0;
    if (!parseFloat(word.data(), word.data() + word.size(), value)) refuse("'" + std::string(word.substr(0, 40)) + "' is not a number");
    p += word.size();
    return value;
  }

  glm::vec3 vector3(const char*& p) const {
    glm::vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = number(p);
    return v;
  }

  void vertexData(const char* p) {
    if (*p == ' ' || *p == '\t') {
      const int count = numberCount(p);
      if (count == 3) {
        positions_.push_back(vector3(p));
      } else if (count == 4) {
        const glm::vec3 v = vector3(p);
        const float w = number(p);
        if (w == 0) refuse("a homogeneous vertex with w = 0");
        positions_.push_back(glm::vec3(v.x / w, v.y / w, v.z / w));
      } else if (count == 6) {
        positions_.push_back(vector3(p));
        // Vertices read before the first colour are white, GL's current colour.
        colours_.resize(positions_.size() - 1, glm::vec4(1.0f));
        colours_.push_back(glm::vec4(vector3(p), 1.0f));
      }
      if (!colours_.empty() && colours_.size() < positions_.size()) colours_.push_back(glm::vec4(1.0f));
    } else if (*p == 't') {
      const int count = numberCount(p + 1);
      if (count != 2 && count != 3) refuse("vt with " + std::to_string(count) + " numbers, not 2 or 3");
      ++p;
      glm::vec2 st;
      for (int k = 0; k < count; ++k) {
        const float value = number(p);
        if (k < 2) st[k] = value;
      }
      texcoords_.push_back(st);
    } else if (*p == 'n') {
      ++p;
      normals_.push_back(vector3(p));
    }
  }

  void createMesh() {
    parts_.emplace_back();
    current_mesh_ = long(parts_.size() - 1);
    if (current_object_ >= 0) objects_[current_object_].push_back(std::size_t(current_mesh_));
  }

  void createObject(const std::string& name) {
    objects_.emplace_back();
    object_names_.push_back(name);
    current_object_ = long(objects_.size() - 1);
    createMesh();
    if (current_material_) parts_[current_mesh_].material = materialIndex(*current_material_);
  }

  long materialIndex(const std::string& name) {
    const auto found = material_index_.find(name);
    if (found != material_index_.end()) return found->second;
    const long index = long(material_index_.size());
    material_index_[name] = index;
    return index;
  }

  // What follows the keyword up to the line's end, without trailing spaces.
  static std::string restOfLine(const char* p) {
    p = nextToken(p);
    const char* end = p;
    while (!isLineEnd(*end)) ++end;
    std::string rest(p, end);
    while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.back()))) rest.pop_back();
    return rest;
  }

  void material(const char* p) {
    const std::string name = restOfLine(p);
    if (name.empty() || (current_material_ && *current_material_ == name)) return;
    current_material_ = name;
    const long index = materialIndex(name);
    const bool new_mesh = current_mesh_ < 0 || (parts_[current_mesh_].material >= 0 && parts_[current_mesh_].material != index &&
                                                 !parts_[current_mesh_].faces.empty());
    if (new_mesh) createMesh();
    parts_[current_mesh_].material = index;
  }

  void group(const char* p) {
    p = nextToken(p);
    const char* end = p;
    while (!isLineEnd(*end)) ++end;
    const std::string name(p, end);
    if (name != active_group_) {
      createObject(name);
      active_group_ = name;
    }
  }

  void object(const char* p) {
    const std::string name(wordAt(nextToken(p)));
    if (name.empty()) return;
    for (std::size_t o = 0; o < object_names_.size(); ++o) {
      if (object_names_[o] == name) {
        current_object_ = long(o);
        return;
      }
    }
    createObject(name);
  }

  void face(const char* p, FaceType type);
  std::uint32_t emitCorner(const ObjMeshPart& part, const ObjFace& face, std::size_t k, FileMesh& file,
                           std::vector<glm::vec3>& normals, bool& normals_ok) const;
  PolygonFaces partFaces(const ObjMeshPart& part, FileMesh& file, std::vector<glm::vec3>& normals, bool& normals_ok,
                         std::size_t& points_and_lines) const;

  // getMaterialLib: the rest of the line is one file name.
  void materialLibrary(const char* p) {
    const std::string name = restOfLine(p);
    if (!name.empty()) libraries_.push_back(name);
  }

  const std::string& path_;
  int line_number_ = 0;
  std::vector<glm::vec3> positions_, normals_;
  std::vector<glm::vec2> texcoords_;
  std::vector<glm::vec4> colours_;  // empty, or one a position once a `v` line gave one
  std::vector<std::string> libraries_;
  bool inside_cstype_ = false;
  std::vector<std::vector<std::size_t>> objects_;  // each object's meshes
  std::vector<std::string> object_names_;
  std::vector<ObjMeshPart> parts_;
  long current_object_ = -1, current_mesh_ = -1;
  std::optional<std::string> current_material_;
  std::map<std::string, long> material_index_;
  std::string active_group_;
};

// getFace, character by character: '/' moves to the next index kind, a space back to the
// vertex; a number is read with atoi and stepped over by its digit count.
void ObjParser::face(const char* p, FaceType type) {
  p = nextToken(p);
  const std::size_t vertex_count = positions_.size(), normal_count = normals_.size();
  const bool vt = !texcoords_.empty(), vn = normal_count > 0;
  ObjFace out;
  out.type = type;
  std::vector<std::uint32_t> vertices, normals, textures;
  bool has_normal = false;
  for (int kind = 0; !isLineEnd(*p);) {
    int step = 1;
    if (*p == '/') {
      ++kind;
    } else if (isSpace(*p)) {
      kind = 0;
    } else {
      const int value = int(std::strtol(p, nullptr, 10));
      for (int rest = value / 10; rest != 0; rest /= 10) ++step;
      if (value < 0) ++step;
      if (kind == 1 && !vt && vn) kind = 2;
      if (value == 0) refuse("a face index must be a non-zero whole number");
      const std::size_t count = kind == 0 ? vertex_count : kind == 1 ? texcoords_.size() : normal_count;
      const std::uint32_t index = value > 0 ? std::uint32_t(value - 1) : std::uint32_t(std::int64_t(count) + value);
      if (kind == 0) vertices.push_back(index);
      if (kind == 1) textures.push_back(index);
      if (kind == 2) {
        normals.push_back(index);
        has_normal = true;
      }
    }
    p += step;
  }
  if (vertices.empty()) return;  // Assimp ignores an empty face
  if (type == FaceType::line && vertices.size() < 2) refuse("a line with one vertex");
  if (current_object_ < 0) createObject("defaultobject");
  if (current_mesh_ < 0) createMesh();
  ObjMeshPart& part = parts_[current_mesh_];
  out.first_vertex = part.vertex_indices.size();
  out.vertices = vertices.size();
  out.first_normal = part.normal_indices.size();
  out.normals = normals.size();
  out.first_texture = part.texture_indices.size();
  out.textures = textures.size();
  part.vertex_indices.insert(part.vertex_indices.end(), vertices.begin(), vertices.end());
  part.normal_indices.insert(part.normal_indices.end(), normals.begin(), normals.end());
  part.texture_indices.insert(part.texture_indices.end(), textures.begin(), textures.end());
  part.faces.push_back(out);
  part.has_normals = part.has_normals || has_normal;
}

// The vertices Assimp's layout gives: one a corner, a line's inner ones twice.
std::uint64_t outputVertices(const std::vector<std::vector<std::size_t>>& objects, const std::vector<ObjMeshPart>& parts) {
  std::uint64_t count = 0;
  for (const std::vector<std::size_t>& object : objects) {
    for (std::size_t id : object) {
      for (const ObjFace& face : parts[id].faces) count += face.type == FaceType::line ? 2 * (face.vertices - 1) : face.vertices;
    }
  }
  return count;
}

// One output vertex for corner k of a face: its position, normal (or (0, 0, 0)), colour
// and texture coordinate (or (0, 0)). Returns its index.
std::uint32_t ObjParser::emitCorner(const ObjMeshPart& part, const ObjFace& face, std::size_t k, FileMesh& file,
                                    std::vector<glm::vec3>& normals, bool& normals_ok) const {
  const std::uint32_t v = part.vertex_indices[face.first_vertex + k];
  if (v >= positions_.size()) {
    refuseMeshFile(path_, "vertex index " + std::to_string(std::int64_t(v) + 1) + " of a face is out of range (" +
                              std::to_string(positions_.size()) + " vertices)");
  }
  file.positions.push_back(positions_[v]);
  if (!colours_.empty()) file.colors.push_back(colours_[v]);
  if (!texcoords_.empty()) {
    glm::vec2 st(0.0f);
    if (k < face.textures) {
      const std::uint32_t t = part.texture_indices[face.first_texture + k];
      if (t >= texcoords_.size()) {
        refuseMeshFile(path_, "texture coordinate index " + std::to_string(std::int64_t(t) + 1) + " of a face is out of range (" +
                                  std::to_string(texcoords_.size()) + " vt)");
      }
      st = texcoords_[t];
    }
    file.texcoords.push_back(st);
  }
  glm::vec3 normal(0.0f);
  if (k < face.normals) {
    const std::uint32_t n = part.normal_indices[face.first_normal + k];
    if (n < normals_.size()) normal = normals_[n]; else normals_ok = false;
  }
  normals.push_back(normal);
  return std::uint32_t(file.positions.size() - 1);
}

// The vertex just emitted once more (a line's inner vertex ends two segments).
void repeatLastVertex(FileMesh& file, std::vector<glm::vec3>& normals) {
  file.positions.push_back(file.positions.back());
  normals.push_back(normals.back());
  if (!file.colors.empty()) file.colors.push_back(file.colors.back());
  if (!file.texcoords.empty()) file.texcoords.push_back(file.texcoords.back());
}

// A mesh's faces as Assimp makes them: a vertex a corner; points and line segments (not
// drawn) with a line's inner vertices twice, once for each segment they end.
PolygonFaces ObjParser::partFaces(const ObjMeshPart& part, FileMesh& file, std::vector<glm::vec3>& normals,
                                  bool& normals_ok, std::size_t& points_and_lines) const {
  PolygonFaces faces;
  for (const ObjFace& face : part.faces) {
    if (face.type == FaceType::polygon) {
      faces.sizes.push_back(std::uint32_t(face.vertices));
      for (std::size_t k = 0; k < face.vertices; ++k) faces.corners.push_back(emitCorner(part, face, k, file, normals, normals_ok));
      continue;
    }
    for (std::size_t k = 0; k < face.vertices; ++k) {
      const std::uint32_t v = emitCorner(part, face, k, file, normals, normals_ok);
      if (face.type == FaceType::point) {
        faces.sizes.push_back(1);
        faces.corners.push_back(v);
      } else if (k + 1 < face.vertices) {
        if (k > 0) repeatLastVertex(file, normals);
        faces.sizes.push_back(2);
        faces.corners.push_back(std::uint32_t(file.positions.size() - 1));
        faces.corners.push_back(std::uint32_t(file.positions.size()));  // the next vertex
      }
    }
    points_and_lines += face.type == FaceType::point ? face.vertices : face.vertices - 1;
  }
  return faces;
}

FileMesh ObjParser::mesh(std::uint64_t max_bytes) const {
  const std::uint64_t vertices = outputVertices(objects_, parts_);
  const std::uint64_t bytes = meshArrayBytes(vertices, !normals_.empty(), 0, !colours_.empty(), !texcoords_.empty());
  if (bytes > max_bytes || vertices > 0xffffffffu) {
    refuseMeshFile(path_, std::to_string(vertices) + " vertices (one a face corner) need " + std::to_string(bytes) +
                              " bytes, more than the memory limit of " + std::to_string(max_bytes) +
                              " bytes (or 32-bit indices); raise it with --max-memory");
  }
  FileMesh file;
  file.positions.reserve(vertices);
  if (!colours_.empty()) file.colors.reserve(vertices);
  if (!texcoords_.empty()) file.texcoords.reserve(vertices);
  bool every_mesh_has_normals = true;
  std::size_t points_and_lines = 0;
  for (const std::vector<std::size_t>& object : objects_) {
    for (std::size_t id : object) {
      const ObjMeshPart& part = parts_[id];
      if (part.faces.empty()) continue;
      bool normals_ok = true;
      std::vector<glm::vec3> normals;
      PolygonFaces faces = partFaces(part, file, normals, normals_ok, points_and_lines);
      if (!faces.sizes.empty()) {
        file.meshes.push_back(std::move(faces));
        file.mesh_materials.push_back(int(part.material));  // Assimp's index; readObjMesh resolves it
      }
      every_mesh_has_normals = every_mesh_has_normals && !normals_.empty() && part.has_normals && normals_ok;
      file.normals.insert(file.normals.end(), normals.begin(), normals.end());
    }
  }
  if (file.positions.empty()) {  // no faces: Assimp's point cloud
    file.positions = positions_;
    file.colors.clear();
    file.texcoords.clear();
  }
  if (!every_mesh_has_normals || file.normals.size() != file.positions.size()) file.normals.clear();
  if (points_and_lines > 0) file.not_drawn.push_back(std::to_string(points_and_lines) + " points and line segments");
  return file;
}

// A material library named by `mtllib`, beside the OBJ file; false when it is not there.
bool readLibrary(const std::string& path, const std::string& name, std::uint64_t max_bytes, MtlLibrary& library) {
  std::string relative = name;
  std::replace(relative.begin(), relative.end(), '\\', '/');
  const std::string mtl_path = (std::filesystem::path(path).parent_path() / relative).string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(mtl_path, error)) return false;
  const std::uintmax_t size = std::filesystem::file_size(mtl_path, error);
  if (!error && size > max_bytes) {
    refuseMeshFile(path, "material library " + mtl_path + " (" + std::to_string(size) +
                             " bytes) is more than the memory limit of " + std::to_string(max_bytes) + " bytes; raise it with --max-memory");
  }
  std::ifstream in(mtl_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) return false;
  readMtlLibrary(path, mtl_path, bytes, library);
  return true;
}

// Each mesh's material (Assimp's index into the usemtl names) as an index into the file's
// materials, every material its libraries define, in their order; -1 (the scene's material)
// for none and for a name no library defines, each such name and each missing library
// named once in not_drawn.
void resolveMaterials(const std::string& path, const ObjParser& parser, std::uint64_t max_bytes, FileMesh& file) {
  MtlLibrary library;
  for (const std::string& name : parser.materialLibraries()) {
    if (!readLibrary(path, name, max_bytes, library)) {
      file.not_drawn.push_back("material library '" + name + "' (no such file; the scene's material is drawn)");
    }
  }
  const std::vector<std::string> names = parser.materialNames();
  std::vector<std::string> unknown;
  for (int& material : file.mesh_materials) {
    if (material < 0) continue;
    const std::string& name = names[std::size_t(material)];
    const auto found = library.index.find(name);
    if (found != library.index.end()) {
      material = int(found->second);
      continue;
    }
    if (std::find(unknown.begin(), unknown.end(), name) == unknown.end()) unknown.push_back(name);
    material = -1;
  }
  for (const std::string& name : unknown) {
    file.not_drawn.push_back("material '" + name + "' (no material library defines it; the scene's material is drawn)");
  }
  file.not_drawn.insert(file.not_drawn.end(), library.not_drawn.begin(), library.not_drawn.end());
  file.materials = std::move(library.materials);
  if (std::all_of(file.mesh_materials.begin(), file.mesh_materials.end(), [](int m) { return m < 0; })) {
    file.mesh_materials.clear();  // no draw uses a file material: one draw with the scene's
    file.materials.clear();
  }
}

}  // namespace

FileMesh readObjMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes) {
  ObjParser parser(path);
  std::string line;
  int number = 1;
  for (std::size_t pos = 0; pos < bytes.size();) {
    line.clear();
    const int first = number;
    while (pos < bytes.size() && !isLineEnd(bytes[pos])) {
      if (bytes[pos] == '\\' && (pos + 1 >= bytes.size() || isLineEnd(bytes[pos + 1]))) {
        // A continued line: what follows the next '\n' joins this one.
        pos = bytes.find('\n', pos);
        pos = pos == std::string_view::npos ? bytes.size() : pos + 1;
        ++number;
        continue;
      }
      line.push_back(bytes[pos++]);
    }
    if (pos < bytes.size() && bytes[pos] == '\n') ++number;
    ++pos;  // the line's end
    line.push_back('\n');
    parser.line(line, first);
  }
  FileMesh file = parser.mesh(max_bytes);
  resolveMaterials(path, parser, max_bytes, file);
  return file;
}

}  // namespace ffraster
