// PLY mesh files: see ply_reader.h for the contract.
#include <io/ply_reader.h>

#include <io/decimal_number.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <optional>

namespace ffraster {

namespace {

enum class PlyFormat { ascii, little_endian, big_endian };
enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // a list's item type
  std::optional<PlyType> list_count;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;
};

std::size_t typeBytes(PlyType type) {
  switch (type) {
    case PlyType::int8: case PlyType::uint8: return 1;
    case PlyType::int16: case PlyType::uint16: return 2;
    case PlyType::int32: case PlyType::uint32: case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 8;
}

bool isInteger(PlyType type) { return type != PlyType::float32 && type != PlyType::float64; }

std::optional<PlyType> typeNamed(std::string_view name) {
  static const std::pair<std::string_view, PlyType> kTypes[] = {
      {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& [type_name, type] : kTypes) {
    if (name == type_name) return type;
  }
  return std::nullopt;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

class HeaderParser {
 public:
  HeaderParser(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}

  PlyHeader parse() {
    if (nextLine() != std::vector<std::string_view>{"ply"}) refuseMeshFile(path_, "not a PLY file (its first line is not \"ply\")");
    bool format_seen = false;
    for (;;) {
      const std::vector<std::string_view> w = nextLine();
      if (w.empty()) continue;
      if (w[0] == "end_header") break;
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        format(w);
        format_seen = true;
      } else if (w[0] == "element") {
        element(w);
      } else if (w[0] == "property") {
        property(w);
      } else {
        if (ignored_lines_++ == 0) first_ignored_line_ = line_number_;  // as Assimp does (Blender writes such lines)
      }
    }
    if (!format_seen) refuseMeshFile(path_, "bad PLY header: no format line");
    header_.body_offset = offset_;
    return header_;
  }

  // Header lines that start with no PLY keyword.
  // How many header lines had no PLY keyword, and the first of them (counted, not listed:
  // a header of junk lines must not cost memory or a warning as long as itself).
  std::uint64_t ignoredLines() const { return ignored_lines_; }
  int firstIgnoredLine() const { return first_ignored_line_; }

 private:
  std::vector<std::string_view> nextLine() {
    if (offset_ >= bytes_.size()) refuseMeshFile(path_, "bad PLY header: it ends without end_header");
    const std::size_t end = std::min(bytes_.find('\n', offset_), bytes_.size());
    const std::string_view line = bytes_.substr(offset_, end - offset_);
    offset_ = std::min(end + 1, bytes_.size());  // the last line may have no '\n'
    ++line_number_;
    return words(line);
  }

  [[noreturn]] void bad(const std::string& what) const {
    refuseMeshFile(path_, "bad PLY header, line " + std::to_string(line_number_) + ": " + what);
  }

  void format(const std::vector<std::string_view>& w) {
    if (w.size() != 3) bad("a format line is \"format <ascii|binary_little_endian|binary_big_endian> 1.0\"");
    if (w[1] == "ascii") header_.format = PlyFormat::ascii;
    else if (w[1] == "binary_little_endian") header_.format = PlyFormat::little_endian;
    else if (w[1] == "binary_big_endian") header_.format = PlyFormat::big_endian;
    else {
      refuseMeshFile(path_, "unknown PLY format '" + std::string(w[1]) +
                                "' (ascii, binary_little_endian or binary_big_endian)");
    }
  }

  void element(const std::vector<std::string_view>& w) {
    std::int64_t count = -1;
    if (w.size() != 3 || parseInteger(w[2].data(), w[2].data() + w[2].size(), count) != w[2].data() + w[2].size() ||
        count < 0) {
      bad("an element line is \"element <name> <count>\", the count a whole number >= 0");
    }
    header_.elements.push_back({std::string(w[1]), std::uint64_t(count), {}});
  }

  PlyType type(std::string_view name) const {
    const std::optional<PlyType> t = typeNamed(name);
    if (!t) bad("unknown property type '" + std::string(name) + "'");
    return *t;
  }

  void property(const std::vector<std::string_view>& w) {
    if (header_.elements.empty()) bad("a property before any element");
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list") {
      p.list_count = type(w[2]);
      if (!isInteger(*p.list_count)) bad("a list's count type must be an integer type");
      p.type = type(w[3]);
      p.name = std::string(w[4]);
    } else if (w.size() == 3) {
      p.type = type(w[1]);
      p.name = std::string(w[2]);
    } else {
      bad("a property line is \"property <type> <name>\" or \"property list <count type> <type> <name>\"");
    }
    header_.elements.back().properties.push_back(p);
  }

  const std::string& path_;
  std::string_view bytes_;
  std::size_t offset_ = 0;
  int line_number_ = 0;
  PlyHeader header_;
  std::uint64_t ignored_lines_ = 0;
  int first_ignored_line_ = 0;
};

// The fewest bytes one instance of an element takes in the body (lists may be empty).
std::uint64_t minimumBytes(const PlyElement& element, PlyFormat format) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& p : element.properties) {
    bytes += format == PlyFormat::ascii ? 2 : typeBytes(p.list_count ? *p.list_count : p.type);
  }
  return bytes;
}

// Every element's count against what the body can hold, before anything is sized by it.
void checkCounts(const std::string& path, const PlyHeader& header, std::uint64_t body_bytes) {
  // The last ASCII value needs no separator after it.
  std::uint64_t room = body_bytes + (header.format == PlyFormat::ascii ? 1 : 0);
  for (const PlyElement& element : header.elements) {
    if (element.count == 0) continue;
    const std::uint64_t each = minimumBytes(element, header.format);
    if (each == 0) refuseMeshFile(path, "element '" + element.name + "' has " + std::to_string(element.count) + " instances and no properties");
    if (element.count > room / each) {
      refuseMeshFile(path, "element '" + element.name + "' claims " + std::to_string(element.count) +
                               " instances, more than the " + std::to_string(body_bytes) +
                               " bytes after the header can hold (" + std::to_string(each) +
                               " bytes each at least): is the file truncated?");
    }
    room -= element.count * each;
  }
}

// The body's values, one at a time, in the file's format.
class BodyReader {
 public:
  BodyReader(const std::string& path, std::string_view body, PlyFormat format) : path_(path), body_(body), format_(format) {}

  // Where the reader is, for messages: element name and instance.
  void at(const std::string& element, std::uint64_t instance) {
    element_ = &element;
    instance_ = instance;
  }

  double value(PlyType type) { return format_ == PlyFormat::ascii ? text(type) : binary(type); }

  // Whether `items` more values of `type` can still be in the body.
  bool fits(std::uint64_t items, PlyType type) const {
    const std::uint64_t left = body_.size() - offset_;
    if (format_ == PlyFormat::ascii) return items <= (left + 1) / 2;
    return items <= left / typeBytes(type);
  }

  [[noreturn]] void refuse(const std::string& what) const {
    refuseMeshFile(path_, "element '" + *element_ + "' " + std::to_string(instance_) + ": " + what);
  }

 private:
  double text(PlyType type) {
    while (offset_ < body_.size() && isSpace(body_[offset_])) ++offset_;
    std::size_t end = offset_;
    while (end < body_.size() && !isSpace(body_[end])) ++end;
    if (end == offset_) refuse("the file ends here (truncated?)");
    const char* first = body_.data() + offset_;
    const char* last = body_.data() + end;
    const std::string token(first, last);
    offset_ = end;
    double out = 0;
    bool whole = false;
    if (isInteger(type)) {
      std::int64_t i = 0;
      whole = parseInteger(first, last, i) == last;
      out = double(i);
    } else if (type == PlyType::float32) {
      float f = 0;
      whole = parseFloat(first, last, f) == last;
      out = f;
    } else {
      whole = parseDouble(first, last, out) == last;
    }
    if (!whole) refuse("'" + token.substr(0, 40) + "' is not " + (isInteger(type) ? "an integer" : "a number"));
    return out;
  }

  double binary(PlyType type) {
    const std::size_t size = typeBytes(type);
    if (body_.size() - offset_ < size) refuse("the file ends here (truncated)");
    unsigned char bytes[8];
    std::memcpy(bytes, body_.data() + offset_, size);
    offset_ += size;
    if (format_ == PlyFormat::big_endian) std::reverse(bytes, bytes + size);  // host: little endian
    return decode(bytes, type);
  }

  static double decode(const unsigned char* bytes, PlyType type) {
    switch (type) {
      case PlyType::int8: return load<std::int8_t>(bytes);
      case PlyType::uint8: return load<std::uint8_t>(bytes);
      case PlyType::int16: return load<std::int16_t>(bytes);
      case PlyType::uint16: return load<std::uint16_t>(bytes);
      case PlyType::int32: return load<std::int32_t>(bytes);
      case PlyType::uint32: return load<std::uint32_t>(bytes);
      case PlyType::float32: return load<float>(bytes);
      case PlyType::float64: return load<double>(bytes);
    }
    return 0;
  }

  template <typename T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof value);
    return double(value);
  }

  const std::string& path_;
  std::string_view body_;
  PlyFormat format_;
  std::size_t offset_ = 0;
  const std::string* element_ = nullptr;
  std::uint64_t instance_ = 0;
};

// A value read from the file, for a message (integers without a fraction).
std::string describe(double value) {
  if (std::fabs(value) < 1e15 && value == std::floor(value)) return std::to_string(std::int64_t(value));
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// A list's length: whole, not negative, and its items within the rest of the body.
std::uint64_t listLength(BodyReader& body, const PlyProperty& property) {
  const double count = body.value(*property.list_count);
  if (!(count >= 0 && count < 4294967296.0) || !body.fits(std::uint64_t(count), property.type)) {
    body.refuse("a list of " + describe(count) + " items, more than the rest of the file holds");
  }
  return std::uint64_t(count);
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the PLY reader assumes a little-endian host");

// Which property of the vertex element feeds which coordinate (-1: none).
struct VertexLayout {
  int position[3] = {-1, -1, -1};
  int normal[3] = {-1, -1, -1};
  int color[4] = {-1, -1, -1, -1};  // red, green, blue and the optional alpha
  int texcoord[2] = {-1, -1};
  bool normals() const { return normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0; }
  bool colors() const { return color[0] >= 0 && color[1] >= 0 && color[2] >= 0; }
  bool texcoords() const { return texcoord[0] >= 0 && texcoord[1] >= 0; }
  bool uses(int p) const {
    const auto in = [p](const int* first, const int* last) { return std::find(first, last, p) != last; };
    return in(position, position + 3) || (normals() && in(normal, normal + 3)) || (colors() && in(color, color + 4)) ||
           (texcoords() && in(texcoord, texcoord + 2));
  }
};

// The first of `names` the element has as a scalar property.
int scalarNamed(const PlyElement& element, std::initializer_list<const char*> names, bool (*usable)(PlyType)) {
  for (const char* name : names) {
    for (int p = 0; p < int(element.properties.size()); ++p) {
      const PlyProperty& property = element.properties[p];
      if (!property.list_count && property.name == name && usable(property.type)) return p;
    }
  }
  return -1;
}

// Colour channels: uchar (c / 255) or floating point (as given; GL clamps colours to [0, 1]).
bool isColorType(PlyType type) { return type == PlyType::uint8 || !isInteger(type); }
bool anyType(PlyType) { return true; }

VertexLayout vertexLayout(const std::string& path, const PlyElement& vertex) {
  VertexLayout layout;
  static const char* const kPosition[3] = {"x", "y", "z"};
  static const char* const kNormal[3] = {"nx", "ny", "nz"};
  for (int k = 0; k < 3; ++k) {
    layout.position[k] = scalarNamed(vertex, {kPosition[k]}, anyType);
    layout.normal[k] = scalarNamed(vertex, {kNormal[k]}, anyType);
    if (layout.position[k] < 0) refuseMeshFile(path, std::string("the vertex element has no scalar '") + kPosition[k] + "' property");
  }
  layout.color[0] = scalarNamed(vertex, {"red"}, isColorType);
  layout.color[1] = scalarNamed(vertex, {"green"}, isColorType);
  layout.color[2] = scalarNamed(vertex, {"blue"}, isColorType);
  layout.color[3] = scalarNamed(vertex, {"alpha"}, isColorType);
  // The pair names PLY writers use, one pair taken whole: s t (Blender), texture_u texture_v, u v.
  static const std::pair<const char*, const char*> kTexcoords[] = {
      {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}, {"u", "v"}};
  for (const auto& [s, t] : kTexcoords) {
    const int ps = scalarNamed(vertex, {s}, anyType), pt = scalarNamed(vertex, {t}, anyType);
    if (ps >= 0 && pt >= 0) {
      layout.texcoord[0] = ps;
      layout.texcoord[1] = pt;
      break;
    }
  }
  return layout;
}

int faceListProperty(const std::string& path, const PlyElement& face) {
  for (int p = 0; p < int(face.properties.size()); ++p) {
    const PlyProperty& property = face.properties[p];
    if (property.list_count && (property.name == "vertex_indices" || property.name == "vertex_index")) return p;
  }
  refuseMeshFile(path, "the face element has no 'vertex_indices' (or 'vertex_index') list property");
}

// What readPlyMesh reads the body into, and how.
struct PlyTargets {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  VertexLayout layout;
  int face_list = -1;
};

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "'" : ", '") + name + "'";
  return out;
}

void listNotDrawn(const PlyHeader& header, const PlyTargets& targets, FileMesh& mesh) {
  for (const PlyElement& element : header.elements) {
    std::vector<std::string> unused;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const int q = int(p);
      const bool used = (&element == targets.vertex && targets.layout.uses(q)) || (&element == targets.face && q == targets.face_list);
      if (!used) unused.push_back(element.properties[p].name);
    }
    if (&element != targets.vertex && &element != targets.face) {
      mesh.not_drawn.push_back("element '" + element.name + "' (" + std::to_string(element.count) + ")");
    } else if (!unused.empty()) {
      mesh.not_drawn.push_back(element.name + " properties " + joined(unused));
    }
  }
}

void readVertex(BodyReader& body, const PlyElement& element, const VertexLayout& layout, FileMesh& mesh) {
  glm::vec3 position(0.0f), normal(0.0f);
  glm::vec4 color(1.0f);
  glm::vec2 texcoord(0.0f);
  for (int p = 0; p < int(element.properties.size()); ++p) {
    const PlyProperty& property = element.properties[p];
    if (property.list_count) {
      const std::uint64_t count = listLength(body, property);
      for (std::uint64_t i = 0; i < count; ++i) body.value(property.type);
      continue;
    }
    const double read = body.value(property.type);
    const float value = float(read);
    for (int k = 0; k < 3; ++k) {
      if (layout.position[k] == p) position[k] = value;
      if (layout.normal[k] == p) normal[k] = value;
    }
    for (int k = 0; k < 4; ++k) {
      if (layout.color[k] == p) color[k] = property.type == PlyType::uint8 ? float(read) / 255.0f : value;
    }
    for (int k = 0; k < 2; ++k) {
      if (layout.texcoord[k] == p) texcoord[k] = value;
    }
  }
  mesh.positions.push_back(position);
  if (layout.normals()) mesh.normals.push_back(normal);
  if (layout.colors()) mesh.colors.push_back(color);
  if (layout.texcoords()) mesh.texcoords.push_back(texcoord);
}

void readFace(BodyReader& body, const PlyElement& element, int face_list, std::uint64_t vertices, PolygonFaces& faces) {
  for (int p = 0; p < int(element.properties.size()); ++p) {
    const PlyProperty& property = element.properties[p];
    if (!property.list_count) {
      body.value(property.type);
      continue;
    }
    const std::uint64_t count = listLength(body, property);
    if (p == face_list) faces.sizes.push_back(std::uint32_t(count));
    for (std::uint64_t i = 0; i < count; ++i) {
      const double index = body.value(property.type);
      if (p != face_list) continue;
      if (!(index >= 0 && index < double(vertices) && index == std::floor(index))) {
        body.refuse("index " + describe(index) + " is out of range (" + std::to_string(vertices) + " vertices)");
      }
      faces.corners.push_back(std::uint32_t(index));
    }
  }
}

}  // namespace

FileMesh readPlyMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes) {
  HeaderParser parser(path, bytes);
  const PlyHeader header = parser.parse();
  const std::string_view body_bytes = bytes.substr(header.body_offset);
  checkCounts(path, header, body_bytes.size());
  PlyTargets targets;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex" && !targets.vertex) targets.vertex = &element;
    if (element.name == "face" && !targets.face) targets.face = &element;
  }
  if (!targets.vertex) refuseMeshFile(path, "the PLY header has no vertex element");
  targets.layout = vertexLayout(path, *targets.vertex);
  if (targets.face) targets.face_list = faceListProperty(path, *targets.face);
  const std::uint64_t vertices = targets.vertex->count;
  if (vertices > 0xffffffffu) refuseMeshFile(path, std::to_string(vertices) + " vertices are more than 32-bit indices address");
  const std::uint64_t array_bytes =
      meshArrayBytes(vertices, targets.layout.normals(), 0, targets.layout.colors(), targets.layout.texcoords());
  if (array_bytes > max_bytes) {
    refuseMeshFile(path, std::to_string(vertices) + " vertices need " + std::to_string(array_bytes) +
                             " bytes, more than the memory limit of " + std::to_string(max_bytes) +
                             " bytes; raise it with --max-memory");
  }
  FileMesh mesh;
  if (const std::uint64_t ignored = parser.ignoredLines(); ignored == 1) {
    mesh.not_drawn.push_back("header line " + std::to_string(parser.firstIgnoredLine()) + " (no PLY keyword)");
  } else if (ignored > 1) {
    mesh.not_drawn.push_back(std::to_string(ignored) + " header lines with no PLY keyword (the first is line " +
                             std::to_string(parser.firstIgnoredLine()) + ")");
  }
  listNotDrawn(header, targets, mesh);
  mesh.positions.reserve(vertices);
  if (targets.layout.normals()) mesh.normals.reserve(vertices);
  if (targets.layout.colors()) mesh.colors.reserve(vertices);
  if (targets.layout.texcoords()) mesh.texcoords.reserve(vertices);
  PolygonFaces faces;
  if (targets.face) faces.sizes.reserve(targets.face->count);
  BodyReader body(path, body_bytes, header.format);
  for (const PlyElement& element : header.elements) {
    for (std::uint64_t i = 0; i < element.count; ++i) {
      body.at(element.name, i);
      if (&element == targets.vertex) {
        readVertex(body, element, targets.layout, mesh);
      } else {
        readFace(body, element, &element == targets.face ? targets.face_list : -1, vertices, faces);
        // A face's corners take 4 bytes each, whatever the file's index type: checked as they grow.
        if (array_bytes + 4 * (std::uint64_t(faces.corners.size()) + faces.sizes.size()) > max_bytes) {
          refuseMeshFile(path, "its faces need more than the memory limit of " + std::to_string(max_bytes) +
                                   " bytes; raise it with --max-memory");
        }
      }
    }
  }
  mesh.meshes.push_back(std::move(faces));
  return mesh;
}

}  // namespace ffraster
