// OBJ mesh files: see obj_reader.h for the contract. The parsing follows Assimp 5.2.5's
// ObjFileParser and ObjFileImporter step by step (their names are given where it helps).
#include <io/obj_reader.h>

#include <io/decimal_number.h>

#include <cctype>
#include <cstdlib>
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
  std::size_t first_vertex = 0, vertices = 0;  // in ObjMeshPart::vertex_indices
  std::size_t first_normal = 0, normals = 0;   // in ObjMeshPart::normal_indices
};

struct ObjMeshPart {
  std::vector<ObjFace> faces;
  std::vector<std::uint32_t> vertex_indices, normal_indices;  // unsigned, as Assimp keeps them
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
      default: break;  // comments, mtllib, smoothing groups, other statements
    }
  }

  FileMesh mesh(std::uint64_t max_bytes) const;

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
        vector3(p);  // a colour, not drawn
        colours_ = true;
      }
    } else if (*p == 't') {
      const int count = numberCount(p + 1);
      if (count != 2 && count != 3) refuse("vt with " + std::to_string(count) + " numbers, not 2 or 3");
      ++p;
      for (int k = 0; k < count; ++k) number(p);
      ++texture_coordinates_;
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

  void material(const char* p) {
    p = nextToken(p);
    const char* end = p;
    while (!isLineEnd(*end)) ++end;
    std::string name(p, end);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    if (name.empty() || (current_material_ && *current_material_ == name)) return;
    uses_materials_ = true;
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

  const std::string& path_;
  int line_number_ = 0;
  std::vector<glm::vec3> positions_, normals_;
  std::size_t texture_coordinates_ = 0;
  bool colours_ = false, uses_materials_ = false, inside_cstype_ = false;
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
  const bool vt = texture_coordinates_ > 0, vn = normal_count > 0;
  ObjFace out;
  out.type = type;
  std::vector<std::uint32_t> vertices, normals;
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
      const std::size_t count = kind == 0 ? vertex_count : kind == 1 ? texture_coordinates_ : normal_count;
      const std::uint32_t index = value > 0 ? std::uint32_t(value - 1) : std::uint32_t(std::int64_t(count) + value);
      if (kind == 0) vertices.push_back(index);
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
  part.vertex_indices.insert(part.vertex_indices.end(), vertices.begin(), vertices.end());
  part.normal_indices.insert(part.normal_indices.end(), normals.begin(), normals.end());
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

FileMesh ObjParser::mesh(std::uint64_t max_bytes) const {
  const std::uint64_t vertices = outputVertices(objects_, parts_);
  const std::uint64_t bytes = meshArrayBytes(vertices, !normals_.empty(), 0);
  if (bytes > max_bytes || vertices > 0xffffffffu) {
    refuseMeshFile(path_, std::to_string(vertices) + " vertices (one a face corner) need " + std::to_string(bytes) +
                              " bytes, more than the memory limit of " + std::to_string(max_bytes) +
                              " bytes (or 32-bit indices); raise it with --max-memory");
  }
  FileMesh file;
  file.positions.reserve(vertices);
  bool every_mesh_has_normals = true;
  std::size_t points_and_lines = 0;
  for (const std::vector<std::size_t>& object : objects_) {
    for (std::size_t id : object) {
      const ObjMeshPart& part = parts_[id];
      if (part.faces.empty()) continue;
      const bool with_normals = !normals_.empty() && part.has_normals;
      bool normals_ok = true;
      std::vector<glm::vec3> normals;
      PolygonFaces faces;
      for (std::size_t f = 0; f < part.faces.size(); ++f) {
        const ObjFace& face = part.faces[f];
        const auto emit = [&](std::size_t k) {
          const std::uint32_t v = part.vertex_indices[face.first_vertex + k];
          if (v >= positions_.size()) refuseMeshFile(path_, "vertex index " + std::to_string(std::int64_t(v) + 1) + " of a face is out of range (" + std::to_string(positions_.size()) + " vertices)");
          file.positions.push_back(positions_[v]);
          glm::vec3 normal(0.0f);
          if (k < face.normals) {
            const std::uint32_t n = part.normal_indices[face.first_normal + k];
            if (n < normals_.size()) normal = normals_[n]; else normals_ok = false;
          }
          normals.push_back(normal);
          return std::uint32_t(file.positions.size() - 1);
        };
        if (face.type == FaceType::polygon) {
          faces.sizes.push_back(std::uint32_t(face.vertices));
          for (std::size_t k = 0; k < face.vertices; ++k) faces.corners.push_back(emit(k));
          continue;
        }
        // Points and line segments (not drawn) as Assimp makes them: a line's inner
        // vertices twice, once for each segment they end.
        for (std::size_t k = 0; k < face.vertices; ++k) {
          const std::uint32_t v = emit(k);
          if (face.type == FaceType::point) {
            faces.sizes.push_back(1);
            faces.corners.push_back(v);
          } else if (k + 1 < face.vertices) {
            if (k > 0) {
              file.positions.push_back(file.positions.back());
              normals.push_back(normals.back());
            }
            faces.sizes.push_back(2);
            faces.corners.push_back(std::uint32_t(file.positions.size() - 1));
            faces.corners.push_back(std::uint32_t(file.positions.size()));  // the next vertex
          }
        }
        points_and_lines += face.type == FaceType::point ? face.vertices : face.vertices - 1;
      }
      if (!faces.sizes.empty()) file.meshes.push_back(std::move(faces));
      every_mesh_has_normals = every_mesh_has_normals && with_normals && normals_ok;
      file.normals.insert(file.normals.end(), normals.begin(), normals.end());
    }
  }
  if (file.positions.empty()) file.positions = positions_;  // no faces: Assimp's point cloud
  if (!every_mesh_has_normals || file.normals.size() != file.positions.size()) file.normals.clear();
  if (texture_coordinates_ > 0) file.not_drawn.push_back(std::to_string(texture_coordinates_) + " texture coordinates (vt)");
  if (colours_) file.not_drawn.push_back("vertex colours");
  if (uses_materials_) file.not_drawn.push_back("materials (usemtl: the scene's material is drawn)");
  if (points_and_lines > 0) file.not_drawn.push_back(std::to_string(points_and_lines) + " points and line segments");
  return file;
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
  return parser.mesh(max_bytes);
}

}  // namespace ffraster
