// Scene files: reading and writing the JSON scene format (docs/scene-format.md, version 1).
//
// Contract (see scene_file.h): parseScene accepts exactly the documented format, fills every
// omitted field with the format's default and throws SceneError naming the JSON path of the
// first problem; sceneToJson writes every field so that parseScene(sceneToJson(s)) == s.
//
// Reading happens in two passes. A SAX pass checks the text's structure without building
// anything: syntax (with the byte position of an error), nesting depth (nlohmann's SAX parser
// is iterative, so even 100000 nested '[' cannot overflow the stack) and duplicate keys. Only
// then is the text parsed into an ordered_json tree (document order, so the first unknown key
// reported is the first one written) and read field by field.
#include <scene/scene_file.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <utility>
#include <vector>

namespace ffraster {
namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Messages

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw SceneError(path + ": " + message);
}

std::string shortened(const std::string& text, std::size_t max_length) {
  if (text.size() <= max_length) return text;
  return text.substr(0, max_length) + "...";
}

std::string keyPath(const std::string& parent, const std::string& key) {
  const std::string shown = shortened(key, 64);
  return parent.empty() ? shown : parent + "." + shown;
}

std::string indexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// The fewest decimal digits that read back as the same float.
std::string formatFloat(float value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string plural(std::size_t count, const char* noun) {
  return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

// A JSON value as a message shows it: scalars as written, containers by their size.
std::string describe(const Json& value) {
  if (value.is_array()) return "an array of " + plural(value.size(), "element");
  if (value.is_object()) return "an object with " + plural(value.size(), "key");
  return shortened(value.dump(-1, ' ', false, Json::error_handler_t::replace), 40);
}

// ---------------------------------------------------------------------------------------------
// Structure check: syntax, nesting depth and duplicate keys, before any tree is built.

class JsonStructureCheck final : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return valueDone(); }
  bool boolean(bool) override { return valueDone(); }
  bool number_integer(number_integer_t) override { return valueDone(); }
  bool number_unsigned(number_unsigned_t) override { return valueDone(); }
  bool number_float(number_float_t, const string_t&) override { return valueDone(); }
  bool string(string_t&) override { return valueDone(); }
  bool binary(binary_t&) override { return valueDone(); }
  bool start_object(std::size_t) override { return enter(false); }
  bool end_object() override { return leave(); }
  bool start_array(std::size_t) override { return enter(true); }
  bool end_array() override { return leave(); }
  bool key(string_t& key) override;
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& error) override;

  const std::string& error() const { return error_; }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;  // arrays: the element being read
    std::string key;        // objects: the key being read
    std::set<std::string> keys;
  };

  bool enter(bool is_array);
  bool leave();
  bool valueDone();
  std::string pathOfCurrentObject() const;
  std::string pathOfCurrentValue() const;

  std::vector<Frame> frames_;
  std::string error_;
};

bool JsonStructureCheck::enter(bool is_array) {
  if (frames_.size() >= static_cast<std::size_t>(kMaxSceneJsonDepth)) {
    error_ =
        "scene: the JSON is nested deeper than " + std::to_string(kMaxSceneJsonDepth) + " levels";
    return false;
  }
  frames_.push_back(Frame{is_array, 0, {}, {}});
  return true;
}

bool JsonStructureCheck::leave() {
  frames_.pop_back();
  return valueDone();
}

bool JsonStructureCheck::valueDone() {
  if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  return true;
}

std::string JsonStructureCheck::pathOfCurrentObject() const {
  std::string path;
  for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
    path = frames_[i].is_array ? indexPath(path, frames_[i].index) : keyPath(path, frames_[i].key);
  }
  return path;
}

// The path of the value being read (where a syntax error, e.g. a number overflow, sits).
std::string JsonStructureCheck::pathOfCurrentValue() const {
  std::string path;
  for (const Frame& frame : frames_) {
    path = frame.is_array ? indexPath(path, frame.index) : keyPath(path, frame.key);
  }
  return path;
}

bool JsonStructureCheck::key(string_t& key) {
  Frame& object = frames_.back();
  if (!object.keys.insert(key).second) {
    error_ = keyPath(pathOfCurrentObject(), key) + ": duplicate key";
    return false;
  }
  object.key = key;
  return true;
}

bool JsonStructureCheck::parse_error(std::size_t position, const std::string&,
                                     const nlohmann::detail::exception& error) {
  std::string detail = error.what();
  const std::size_t bracket = detail.find("] ");  // drop "[json.exception.parse_error.101] "
  if (bracket != std::string::npos) detail.erase(0, bracket + 2);
  error_ = "scene: not valid JSON at byte " + std::to_string(position) + ": " + detail;
  // A number beyond a double's range (1e400) is valid JSON syntax that nlohmann cannot
  // read: name the field too, and what it expects.
  if (detail.find("number overflow") != std::string::npos && !frames_.empty()) {
    error_ += " (at " + pathOfCurrentValue() + ", which expects a finite number)";
  }
  return false;
}

void checkJsonStructure(const std::string& text) {
  JsonStructureCheck check;
  const bool ok = Json::sax_parse(text, &check);
  if (!ok || !check.error().empty()) {
    throw SceneError(check.error().empty() ? "scene: not valid JSON" : check.error());
  }
}

// nlohmann's reader stops at a NUL byte as if the text ended there, so `{...}\0garbage`
// would be read as valid: JSON text never contains a raw NUL, so refuse it anywhere.
void checkNoNulByte(const std::string& text) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return;
  throw SceneError("scene: not valid JSON at byte " + std::to_string(nul + 1) +
                   ": a NUL byte (JSON text cannot contain one)");
}

bool isBlank(const std::string& text) {
  return text.find_first_not_of(" \t\r\n") == std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// Scalars and fixed-length arrays

// The double rounded to the nearest float, as IEEE 754 rounds, or infinity where it overflows;
// written out because a plain static_cast of a double beyond FLT_MAX is undefined in C++.
float roundToFloat(double value) {
  constexpr double kMax = std::numeric_limits<float>::max();
  constexpr double kOverflow = kMax + 0x1p103;  // FLT_MAX plus half its ulp: ties go to infinity
  const double magnitude = std::fabs(value);
  if (magnitude <= kMax) return static_cast<float>(value);
  const float rounded =
      magnitude >= kOverflow ? std::numeric_limits<float>::infinity() : static_cast<float>(kMax);
  return std::signbit(value) ? -rounded : rounded;
}

float readFloat(const Json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "expected a number, got " + describe(value));
  const float result = roundToFloat(value.get<double>());
  if (!std::isfinite(result)) fail(path, describe(value) + " is not a finite float");
  return result;
}

bool readBool(const Json& value, const std::string& path) {
  if (!value.is_boolean()) fail(path, "expected true or false, got " + describe(value));
  return value.get<bool>();
}

// Only numbers written without fraction or exponent are integers: 2.0 and 2e0 are refused.
long long readInteger(const Json& value, const std::string& path) {
  if (!value.is_number_integer()) fail(path, "expected an integer, got " + describe(value));
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() >
          static_cast<std::uint64_t>(std::numeric_limits<long long>::max())) {
    return std::numeric_limits<long long>::max();
  }
  return value.get<long long>();
}

int readIntIn(const Json& value, const std::string& path, long long low, long long high) {
  const long long result = readInteger(value, path);
  if (result < low || result > high) {
    fail(path, describe(value) + " is not in [" + std::to_string(low) + ", " +
                   std::to_string(high) + "]");
  }
  return static_cast<int>(result);
}

void requireArrayOf(const Json& value, const std::string& path, std::size_t count,
                    const char* elements) {
  const std::string expected =
      "expected an array of " + std::to_string(count) + " " + elements + ", got ";
  if (!value.is_array()) fail(path, expected + describe(value));
  if (value.size() != count) fail(path, expected + std::to_string(value.size()));
}

template <int N>
glm::vec<N, float> readFloats(const Json& value, const std::string& path) {
  requireArrayOf(value, path, N, "numbers");
  glm::vec<N, float> result{};
  for (int i = 0; i < N; ++i) result[i] = readFloat(value[i], indexPath(path, i));
  return result;
}

glm::vec3 readVec3(const Json& value, const std::string& path) {
  return readFloats<3>(value, path);
}
glm::vec4 readVec4(const Json& value, const std::string& path) {
  return readFloats<4>(value, path);
}

// ---------------------------------------------------------------------------------------------
// Ranges of floats

struct FloatRange {
  float low = -std::numeric_limits<float>::infinity();
  float high = std::numeric_limits<float>::infinity();
  bool low_open = false;
  bool high_open = false;

  bool contains(float x) const {
    const bool above_low = low_open ? x > low : x >= low;
    const bool below_high = high_open ? x < high : x <= high;
    return above_low && below_high;
  }
  // "in [0, 128]", "in (0, 180)", ">= 0", "> 0"
  std::string text() const {
    if (std::isinf(high)) return (low_open ? "> " : ">= ") + formatFloat(low);
    return std::string("in ") + (low_open ? "(" : "[") + formatFloat(low) + ", " +
           formatFloat(high) + (high_open ? ")" : "]");
  }
};

FloatRange atLeast(float low) {
  return FloatRange{low, std::numeric_limits<float>::infinity(), false, true};
}
FloatRange greaterThan(float low) {
  return FloatRange{low, std::numeric_limits<float>::infinity(), true, true};
}
FloatRange closedRange(float low, float high) { return FloatRange{low, high, false, false}; }
FloatRange openRange(float low, float high) { return FloatRange{low, high, true, true}; }

float readFloatIn(const Json& value, const std::string& path, const FloatRange& range) {
  const float result = readFloat(value, path);
  if (!range.contains(result)) fail(path, describe(value) + " is not " + range.text());
  return result;
}

// Readers with their range bound, for ObjectFields::read.
auto floatIn(FloatRange range) {
  return [range](const Json& value, const std::string& path) {
    return readFloatIn(value, path, range);
  };
}

auto intIn(long long low, long long high) {
  return [low, high](const Json& value, const std::string& path) {
    return readIntIn(value, path, low, high);
  };
}

// ---------------------------------------------------------------------------------------------
// Enumerations: one table a type, used both to read and to write.

template <typename E>
using NameTable = std::pair<const char*, E>;

constexpr NameTable<Projection> kProjectionNames[] = {{"perspective", Projection::kPerspective},
                                                      {"ortho", Projection::kOrtho}};
constexpr NameTable<Shape> kShapeNames[] = {
    {"torus", Shape::kTorus}, {"plane", Shape::kPlane}, {"mesh", Shape::kMesh}};
// kAuto has no name: it is the default and is never written.
constexpr NameTable<MeshNormals> kMeshNormalsNames[] = {{"file", MeshNormals::kFile},
                                                        {"mesh", MeshNormals::kMesh}};
constexpr NameTable<Appearance> kAppearanceNames[] = {{"file", Appearance::kFile},
                                                      {"scene", Appearance::kScene}};
constexpr NameTable<MaterialFace> kMaterialFaceNames[] = {{"front", MaterialFace::kFront},
                                                          {"back", MaterialFace::kBack},
                                                          {"front_and_back", MaterialFace::kFrontAndBack}};
constexpr NameTable<ColorMaterialMode> kColorMaterialModeNames[] = {
    {"emission", ColorMaterialMode::kEmission},
    {"ambient", ColorMaterialMode::kAmbient},
    {"diffuse", ColorMaterialMode::kDiffuse},
    {"specular", ColorMaterialMode::kSpecular},
    {"ambient_and_diffuse", ColorMaterialMode::kAmbientAndDiffuse}};
constexpr NameTable<MinFilter> kMinFilterNames[] = {{"nearest", MinFilter::Nearest},
                                                    {"linear", MinFilter::Linear},
                                                    {"nearest_mipmap_nearest", MinFilter::NearestMipmapNearest},
                                                    {"linear_mipmap_nearest", MinFilter::LinearMipmapNearest},
                                                    {"nearest_mipmap_linear", MinFilter::NearestMipmapLinear},
                                                    {"linear_mipmap_linear", MinFilter::LinearMipmapLinear}};
constexpr NameTable<MagFilter> kMagFilterNames[] = {{"nearest", MagFilter::Nearest}, {"linear", MagFilter::Linear}};
constexpr NameTable<TextureWrap> kTextureWrapNames[] = {{"repeat", TextureWrap::Repeat},
                                                        {"clamp_to_edge", TextureWrap::ClampToEdge},
                                                        {"mirrored_repeat", TextureWrap::MirroredRepeat}};
constexpr NameTable<TextureEnvMode> kTextureEnvModeNames[] = {{"modulate", TextureEnvMode::Modulate},
                                                              {"replace", TextureEnvMode::Replace},
                                                              {"decal", TextureEnvMode::Decal}};
constexpr NameTable<BumpNormals> kBumpNormalsNames[] = {{"base", BumpNormals::kBase},
                                                        {"tbn", BumpNormals::kTbn},
                                                        {"analytic", BumpNormals::kAnalytic},
                                                        {"mesh", BumpNormals::kMesh}};
constexpr NameTable<Evaluation> kEvaluationNames[] = {{"mesh", Evaluation::kMesh},
                                                      {"vertex_shader", Evaluation::kVertexShader}};
constexpr NameTable<LightSpace> kLightSpaceNames[] = {{"world", LightSpace::kWorld},
                                                      {"eye", LightSpace::kEye}};
constexpr NameTable<ColorControl> kColorControlNames[] = {
    {"single_color", ColorControl::kSingleColor},
    {"separate_specular_color", ColorControl::kSeparateSpecularColor}};
constexpr NameTable<ShadeModel> kShadeModelNames[] = {{"smooth", ShadeModel::kSmooth},
                                                      {"flat", ShadeModel::kFlat}};
constexpr NameTable<CullMode> kCullModeNames[] = {{"none", CullMode::kNone},
                                                  {"back", CullMode::kBack},
                                                  {"front", CullMode::kFront},
                                                  {"front_and_back", CullMode::kFrontAndBack}};
constexpr NameTable<FrontFace> kFrontFaceNames[] = {{"ccw", FrontFace::kCcw},
                                                    {"cw", FrontFace::kCw}};

// `"a", "b" or "c"`
template <typename E, std::size_t N>
std::string listNames(const NameTable<E> (&names)[N]) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) list += (i + 1 == N) ? " or " : ", ";
    list += std::string("\"") + names[i].first + "\"";
  }
  return list;
}

template <typename E, std::size_t N>
auto enumOf(const NameTable<E> (&names)[N]) {
  return [&names](const Json& value, const std::string& path) {
    if (!value.is_string()) {
      fail(path, "expected " + listNames(names) + ", got " + describe(value));
    }
    for (const auto& [name, enumerator] : names) {
      if (value.get_ref<const std::string&>() == name) return enumerator;
    }
    fail(path, describe(value) + " is not " + listNames(names));
  };
}

template <typename E, std::size_t N>
const char* nameOf(E enumerator, const NameTable<E> (&names)[N]) {
  for (const auto& [name, candidate] : names) {
    if (candidate == enumerator) return name;
  }
  return "invalid";  // not a declared enumerator; parsing it back reports the field
}

// ---------------------------------------------------------------------------------------------
// Objects: the keys a JSON object may have, and reading the ones it has.

// Levenshtein distance (insertions, deletions, substitutions), byte by byte.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substituted = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substituted});
    }
  }
  return row[b.size()];
}

// "; did you mean K?" for the known key nearest `key` (the first of equals), when it is at most
// two edits away and those edits change at most half of `key`; else nothing (a guess that far
// off would mislead).
std::string suggestion(const std::string& key, std::initializer_list<const char*> known_keys) {
  const char* nearest = nullptr;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (const char* candidate : known_keys) {
    const std::size_t distance = editDistance(key, candidate);
    if (distance < best) best = distance, nearest = candidate;
  }
  if (nearest == nullptr || best > 2 || 2 * best > key.size()) return "";
  return std::string("; did you mean ") + nearest + "?";
}

class ObjectFields {
 public:
  // Throws unless `value` is an object whose keys are all in `known_keys`.
  ObjectFields(const Json& value, std::string path, std::initializer_list<const char*> known_keys)
      : object_(value), path_(std::move(path)) {
    if (!value.is_object()) fail(path_, "expected an object, got " + describe(value));
    for (const auto& item : value.items()) {
      bool known = false;
      for (const char* key : known_keys) known = known || item.key() == key;
      if (!known) fail(pathOf(item.key()), "unknown key" + suggestion(item.key(), known_keys));
    }
  }

  const Json* find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  std::string pathOf(const std::string& key) const { return keyPath(path_, key); }

  // target = read_value(value, path) if the key is present; otherwise target keeps its default.
  template <typename T, typename Reader>
  void read(const char* key, T& target, Reader read_value) const {
    if (const Json* value = find(key)) target = read_value(*value, pathOf(key));
  }

 private:
  const Json& object_;
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// image, camera

ImageSettings parseImage(const Json& value, const std::string& path) {
  ImageSettings image;
  const ObjectFields fields(value, path, {"width", "height", "clear_color"});
  fields.read("width", image.width, intIn(1, 16384));
  fields.read("height", image.height, intIn(1, 16384));
  fields.read("clear_color", image.clear_color, readVec4);
  return image;
}

void checkClipPlanes(const Camera& camera, const ObjectFields& fields) {
  if (camera.projection == Projection::kPerspective && !(camera.near_plane > 0.0f)) {
    fail(fields.pathOf("near"), formatFloat(camera.near_plane) +
                                    " is not > 0 (a perspective projection needs 0 < near < far)");
  }
  if (!(camera.near_plane < camera.far_plane)) {
    fail(fields.pathOf("far"),
         formatFloat(camera.far_plane) + " is not > near (" + formatFloat(camera.near_plane) + ")");
  }
  if (!std::isfinite(camera.far_plane - camera.near_plane)) {
    fail(fields.pathOf("far"), "far - near is not a finite float");
  }
}

// glOrtho and glFrustum refuse left == right and bottom == top (GL_INVALID_VALUE); so do we.
// Mirrored boxes (left > right) are legal GL and accepted.
void checkWindowBox(const glm::vec4& box, const std::string& path) {
  const float width = box[1] - box[0];
  const float height = box[3] - box[2];
  if (width == 0.0f || height == 0.0f) {
    fail(path, "left equals right or bottom equals top, so the box is empty");
  }
  if (!std::isfinite(width) || !std::isfinite(height)) {
    fail(path, "right - left or top - bottom is not a finite float");
  }
}

// The frustum replaces gluPerspective's fovy: only a perspective camera has one, and a scene
// that gave both would say two different things.
void checkFrustum(const Camera& camera, const ObjectFields& fields) {
  if (!fields.find("frustum")) return;
  if (camera.projection != Projection::kPerspective) {
    fail(fields.pathOf("frustum"),
         "only a \"perspective\" camera has a frustum (this one is \"ortho\"; use camera.ortho)");
  }
  if (fields.find("fovy")) {
    fail(fields.pathOf("fovy"), "must be omitted when camera.frustum is given (the frustum sets the view)");
  }
  checkWindowBox(*camera.frustum, fields.pathOf("frustum"));
}

std::string formatVec3(const glm::vec3& v) {
  return "[" + formatFloat(v.x) + ", " + formatFloat(v.y) + ", " + formatFloat(v.z) + "]";
}

// gluLookAt needs a view direction and an up vector not parallel to it.
void checkViewDirection(const Camera& camera, const ObjectFields& fields) {
  const glm::dvec3 view = glm::dvec3(camera.center) - glm::dvec3(camera.eye);
  const glm::dvec3 up(camera.up);
  if (view == glm::dvec3(0.0)) {
    fail(fields.pathOf("eye"),
         formatVec3(camera.eye) + " equals camera.center, so the camera has no view direction");
  }
  const double sine_scale = glm::length(glm::cross(up, view));
  if (!(sine_scale > 1e-6 * glm::length(up) * glm::length(view))) {
    fail(fields.pathOf("up"),
         formatVec3(camera.up) + " is zero or parallel to camera.center - camera.eye");
  }
}

// camera.fit: true, or {"margin": m} with m in [0, 1).
CameraFit readFit(const Json& value, const std::string& path) {
  CameraFit fit;
  if (value.is_boolean() && value.get<bool>()) return fit;
  if (!value.is_object()) fail(path, "expected true or an object {\"margin\": m}, got " + describe(value));
  const ObjectFields fields(value, path, {"margin"});
  fields.read("margin", fit.margin, floatIn(FloatRange{0.0f, 1.0f, false, true}));
  return fit;
}

Camera parseCamera(const Json& value, const std::string& path, bool fit_camera) {
  Camera camera;
  const ObjectFields fields(value, path,
                            {"eye", "center", "up", "projection", "fovy", "ortho", "frustum", "near",
                             "far", "fit"});
  fields.read("fit", camera.fit, readFit);
  if (fit_camera && !camera.fit) camera.fit = CameraFit{};
  if (camera.fit) {
    camera.fit->near_given = fields.find("near") != nullptr;
    camera.fit->far_given = fields.find("far") != nullptr;
  }
  fields.read("eye", camera.eye, readVec3);
  fields.read("center", camera.center, readVec3);
  fields.read("up", camera.up, readVec3);
  fields.read("projection", camera.projection, enumOf(kProjectionNames));
  fields.read("fovy", camera.fovy, floatIn(openRange(0.0f, 180.0f)));
  fields.read("ortho", camera.ortho, readVec4);
  fields.read("frustum", camera.frustum, readVec4);
  fields.read("near", camera.near_plane, readFloat);
  fields.read("far", camera.far_plane, readFloat);
  checkClipPlanes(camera, fields);
  checkWindowBox(camera.ortho, fields.pathOf("ortho"));
  checkFrustum(camera, fields);
  checkViewDirection(camera, fields);
  return camera;
}

// ---------------------------------------------------------------------------------------------
// object

constexpr int kMaxSegmentsEach = 16384;
constexpr long long kMaxQuads = 1LL << 26;

glm::ivec2 readSegments(const Json& value, const std::string& path, int min_each) {
  requireArrayOf(value, path, 2, "integers");
  glm::ivec2 segments;
  for (std::size_t i = 0; i < 2; ++i) {
    segments[static_cast<int>(i)] =
        readIntIn(value[i], indexPath(path, i), min_each, kMaxSegmentsEach);
  }
  const long long quads = static_cast<long long>(segments.x) * segments.y;
  if (quads > kMaxQuads) {
    fail(path, std::to_string(segments.x) + " x " + std::to_string(segments.y) + " = " +
                   std::to_string(quads) + " quads is more than " + std::to_string(kMaxQuads));
  }
  return segments;
}

Bumps parseBumps(const Json& value, const std::string& path) {
  Bumps bumps;
  bumps.present = true;
  const ObjectFields fields(value, path, {"u", "v", "height", "displace", "normals"});
  fields.read("u", bumps.u, intIn(1, 1000000));
  fields.read("v", bumps.v, intIn(1, 1000000));
  if (const Json* height = fields.find("height")) {
    bumps.height = readFloatIn(*height, fields.pathOf("height"), atLeast(0.0f));
    bumps.height_given = true;
  }
  // Omitted height: height_given stays false and the geometry derives it from the cell size.
  fields.read("displace", bumps.displace, readBool);
  fields.read("normals", bumps.normals, enumOf(kBumpNormalsNames));
  return bumps;
}

TransformOp readRotate(const Json& value, const std::string& path) {
  TransformOp op;
  op.kind = TransformOp::Kind::kRotate;
  op.values = readVec4(value, path);
  if (op.values[1] == 0.0f && op.values[2] == 0.0f && op.values[3] == 0.0f) {
    fail(path, "the axis [0, 0, 0] has no direction");  // glRotatef leaves this undefined
  }
  return op;
}

TransformOp readTranslateOrScale(const Json& value, const std::string& path,
                                 TransformOp::Kind kind) {
  TransformOp op;
  op.kind = kind;
  op.values = glm::vec4(readVec3(value, path), 0.0f);
  return op;
}

TransformOp parseTransformOp(const Json& value, const std::string& path) {
  const ObjectFields fields(value, path, {"rotate", "translate", "scale"});
  if (value.size() != 1) {
    const std::string expected =
        R"(expected an object with exactly one key, "rotate", "translate" or "scale", got )";
    fail(path, expected + describe(value));
  }
  const std::string& key = value.begin().key();
  const std::string op_path = fields.pathOf(key);
  if (key == "rotate") return readRotate(value.front(), op_path);
  const auto kind = key == "translate" ? TransformOp::Kind::kTranslate : TransformOp::Kind::kScale;
  return readTranslateOrScale(value.front(), op_path, kind);
}

std::vector<TransformOp> parseTransform(const Json& value, const std::string& path) {
  if (!value.is_array()) fail(path, "expected an array of operations, got " + describe(value));
  std::vector<TransformOp> ops;
  for (std::size_t i = 0; i < value.size(); ++i) {
    ops.push_back(parseTransformOp(value[i], indexPath(path, i)));
  }
  return ops;
}

// minor_radius in (0, major_radius], checked for either shape since both fields are stored.
void checkMinorRadius(const SurfaceObject& object, const ObjectFields& fields) {
  if (object.minor_radius > object.major_radius) {
    const bool given = fields.find("minor_radius") != nullptr;
    fail(fields.pathOf("minor_radius"),
         formatFloat(object.minor_radius) + (given ? "" : " (the default)") +
             " is not in (0, major_radius] = (0, " + formatFloat(object.major_radius) + "]");
  }
}

// Fields of a torus or plane that a mesh does not have, and those only a mesh has.
constexpr const char* kSurfaceOnlyKeys[] = {"major_radius", "minor_radius", "segments", "bumps",
                                            "evaluate"};
constexpr const char* kMeshOnlyKeys[] = {"file", "normals", "appearance"};

void checkShapeKeys(const SurfaceObject& object, const ObjectFields& fields) {
  const bool mesh = object.shape == Shape::kMesh;
  if (mesh) {
    for (const char* key : kSurfaceOnlyKeys) {
      if (fields.find(key)) fail(fields.pathOf(key), "only a torus or a plane has this field, not a mesh");
    }
  } else {
    for (const char* key : kMeshOnlyKeys) {
      if (fields.find(key)) {
        fail(fields.pathOf(key), std::string("only a mesh has this field, not a ") +
                                     nameOf(object.shape, kShapeNames));
      }
    }
  }
}

std::string readNonEmptyString(const Json& value, const std::string& path) {
  if (!value.is_string()) fail(path, "expected a string, got " + describe(value));
  const std::string& text = value.get_ref<const std::string&>();
  if (text.empty()) fail(path, "the string is empty");
  if (text.find('\0') != std::string::npos) fail(path, "the string contains a NUL character");
  return text;
}

void readTorusOrPlaneFields(SurfaceObject& object, const ObjectFields& fields) {
  const bool torus = object.shape == Shape::kTorus;
  object.segments = torus ? glm::ivec2(64, 128) : glm::ivec2(64, 64);
  fields.read("major_radius", object.major_radius, floatIn(greaterThan(0.0f)));
  fields.read("minor_radius", object.minor_radius, floatIn(greaterThan(0.0f)));
  checkMinorRadius(object, fields);
  const int min_segments = torus ? 3 : 1;
  fields.read("segments", object.segments, [min_segments](const Json& v, const std::string& p) {
    return readSegments(v, p, min_segments);
  });
  fields.read("bumps", object.bumps, parseBumps);
  fields.read("evaluate", object.evaluate, enumOf(kEvaluationNames));
}

void readMeshFields(SurfaceObject& object, const ObjectFields& fields, const std::string& path) {
  object.segments = glm::ivec2(64, 64);  // unused; fixed so that a round trip compares equal
  if (!fields.find("file")) fail(path, "a mesh needs \"file\", the path of its model file");
  fields.read("file", object.file, readNonEmptyString);
  fields.read("normals", object.normals, enumOf(kMeshNormalsNames));
  fields.read("appearance", object.appearance, enumOf(kAppearanceNames));
}

Material parseMaterial(const Json& value, const std::string& path, Material material);

ObjectTexture parseTexture(const Json& value, const std::string& path) {
  ObjectTexture texture;
  const ObjectFields fields(value, path, {"file", "min_filter", "mag_filter", "wrap_s", "wrap_t", "env_mode", "transform"});
  if (!fields.find("file")) fail(path, "a texture needs \"file\", the path of a PNG or JPEG image");
  fields.read("file", texture.file, readNonEmptyString);
  fields.read("min_filter", texture.sampler.min_filter, enumOf(kMinFilterNames));
  fields.read("mag_filter", texture.sampler.mag_filter, enumOf(kMagFilterNames));
  fields.read("wrap_s", texture.sampler.wrap_s, enumOf(kTextureWrapNames));
  fields.read("wrap_t", texture.sampler.wrap_t, enumOf(kTextureWrapNames));
  fields.read("env_mode", texture.env_mode, enumOf(kTextureEnvModeNames));
  fields.read("transform", texture.transform, parseTransform);
  return texture;
}

// `index` names the default; `defaults` gives the materials an object without its own takes;
// `with_materials`: objects in `objects` may have their own, the single `object` may not.
SurfaceObject parseObject(const Json& value, const std::string& path, std::size_t index,
                          const Scene& defaults, bool with_materials) {
  SurfaceObject object;
  object.name = "object" + std::to_string(index);
  object.material = defaults.material;
  object.back_material = defaults.back_material;
  const ObjectFields fields(value, path,
                            {"shape", "name", "file", "normals", "major_radius", "minor_radius",
                             "segments", "bumps", "evaluate", "transform", "color", "material",
                             "back_material", "appearance", "texture"});
  fields.read("shape", object.shape, enumOf(kShapeNames));
  checkShapeKeys(object, fields);
  if (!with_materials) {
    for (const char* key : {"material", "back_material"}) {
      if (fields.find(key)) fail(fields.pathOf(key), "per-object materials belong to objects in \"objects\"; use the top-level one");
    }
  }
  fields.read("name", object.name, readNonEmptyString);
  if (object.shape == Shape::kMesh) {
    readMeshFields(object, fields, path);
  } else {
    readTorusOrPlaneFields(object, fields);
  }
  fields.read("transform", object.transform, parseTransform);
  fields.read("color", object.color, readVec4);
  if (fields.find("texture")) {
    ObjectTexture texture;
    fields.read("texture", texture, parseTexture);
    object.texture = std::move(texture);
    if (object.shape != Shape::kMesh && object.evaluate == Evaluation::kVertexShader) {
      fail(fields.pathOf("texture"), "a texture is drawn on \"evaluate\": \"mesh\" objects only");
    }
  }
  // As at the top level: a given back_material starts from the GL defaults, an omitted one
  // is the object's front material when the object gives one, else the scene's back material.
  const auto readOwnMaterial = [](const Json& v, const std::string& p) { return parseMaterial(v, p, Material{}); };
  fields.read("material", object.material, readOwnMaterial);
  if (fields.find("material")) object.back_material = object.material;
  fields.read("back_material", object.back_material, readOwnMaterial);
  return object;
}

std::vector<SurfaceObject> parseObjects(const Json& value, const std::string& path, const Scene& defaults) {
  const std::string expected = "expected an array of 1 to " + std::to_string(kMaxSceneObjects) + " objects, got ";
  if (!value.is_array()) fail(path, expected + describe(value));
  if (value.empty() || value.size() > std::size_t(kMaxSceneObjects)) fail(path, expected + std::to_string(value.size()));
  std::vector<SurfaceObject> objects;
  for (std::size_t i = 0; i < value.size(); ++i) {
    objects.push_back(parseObject(value[i], indexPath(path, i), i, defaults, true));
  }
  return objects;
}

// ---------------------------------------------------------------------------------------------
// material, lights, light_model, state

// Fills the keys the object gives; the others keep their value in `material`.
Material parseMaterial(const Json& value, const std::string& path, Material material) {
  const ObjectFields fields(value, path,
                            {"ambient", "diffuse", "specular", "emission", "shininess"});
  fields.read("ambient", material.ambient, readVec4);
  fields.read("diffuse", material.diffuse, readVec4);
  fields.read("specular", material.specular, readVec4);
  fields.read("emission", material.emission, readVec4);
  fields.read("shininess", material.shininess, floatIn(closedRange(0.0f, 128.0f)));
  return material;
}

float readSpotCutoff(const Json& value, const std::string& path) {
  const float cutoff = readFloat(value, path);
  if (!((cutoff >= 0.0f && cutoff <= 90.0f) || cutoff == 180.0f)) {
    fail(path, describe(value) + " is not in [0, 90] and not 180");
  }
  return cutoff;
}

// GL_LIGHT0 is white; every other light is black (GL 2.1 table 6.10).
SceneLight defaultLight(std::size_t index) {
  SceneLight light;
  if (index == 0) light.diffuse = light.specular = glm::vec4(1.0f);
  return light;
}

SceneLight parseLight(const Json& value, const std::string& path, std::size_t index) {
  SceneLight light = defaultLight(index);
  const ObjectFields fields(
      value, path,
      {"position", "space", "ambient", "diffuse", "specular", "spot_direction", "spot_exponent",
       "spot_cutoff", "constant_attenuation", "linear_attenuation", "quadratic_attenuation"});
  fields.read("position", light.position, readVec4);
  fields.read("space", light.space, enumOf(kLightSpaceNames));
  fields.read("ambient", light.ambient, readVec4);
  fields.read("diffuse", light.diffuse, readVec4);
  fields.read("specular", light.specular, readVec4);
  fields.read("spot_direction", light.spot_direction, readVec3);
  fields.read("spot_exponent", light.spot_exponent, floatIn(closedRange(0.0f, 128.0f)));
  fields.read("spot_cutoff", light.spot_cutoff, readSpotCutoff);
  fields.read("constant_attenuation", light.constant_attenuation, floatIn(atLeast(0.0f)));
  fields.read("linear_attenuation", light.linear_attenuation, floatIn(atLeast(0.0f)));
  fields.read("quadratic_attenuation", light.quadratic_attenuation, floatIn(atLeast(0.0f)));
  return light;
}

std::vector<SceneLight> parseLights(const Json& value, const std::string& path) {
  const std::string expected =
      "expected an array of at most " + std::to_string(kMaxLights) + " lights, got ";
  if (!value.is_array()) fail(path, expected + describe(value));
  if (value.size() > static_cast<std::size_t>(kMaxLights)) {
    fail(path, expected + std::to_string(value.size()));
  }
  std::vector<SceneLight> lights;
  for (std::size_t i = 0; i < value.size(); ++i) {
    lights.push_back(parseLight(value[i], indexPath(path, i), i));
  }
  return lights;
}

LightModel parseLightModel(const Json& value, const std::string& path) {
  LightModel model;
  const ObjectFields fields(value, path, {"ambient", "local_viewer", "two_side", "color_control"});
  fields.read("ambient", model.ambient, readVec4);
  fields.read("local_viewer", model.local_viewer, readBool);
  fields.read("two_side", model.two_side, readBool);
  fields.read("color_control", model.color_control, enumOf(kColorControlNames));
  return model;
}

// state.color_material: a bool (true: GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE) or
// {"face", "mode"}, each defaulting as GL's glColorMaterial state does.
ColorMaterial parseColorMaterial(const Json& value, const std::string& path) {
  ColorMaterial tracking;
  if (value.is_boolean()) {
    tracking.enabled = value.get<bool>();
    return tracking;
  }
  if (!value.is_object()) fail(path, "expected true, false or an object with \"face\" and \"mode\", got " + describe(value));
  tracking.enabled = true;
  const ObjectFields fields(value, path, {"face", "mode"});
  fields.read("face", tracking.face, enumOf(kMaterialFaceNames));
  fields.read("mode", tracking.mode, enumOf(kColorMaterialModeNames));
  return tracking;
}

SceneState parseState(const Json& value, const std::string& path) {
  SceneState state;
  const ObjectFields fields(value, path,
                            {"lighting", "shade_model", "cull_face", "front_face", "depth_test",
                             "normalize", "rescale_normal", "color_material"});
  fields.read("lighting", state.lighting, readBool);
  fields.read("shade_model", state.shade_model, enumOf(kShadeModelNames));
  fields.read("cull_face", state.cull_face, enumOf(kCullModeNames));
  fields.read("front_face", state.front_face, enumOf(kFrontFaceNames));
  fields.read("depth_test", state.depth_test, readBool);
  fields.read("normalize", state.normalize, readBool);
  fields.read("rescale_normal", state.rescale_normal, readBool);
  if (fields.find("color_material")) {
    ColorMaterial tracking;
    fields.read("color_material", tracking, parseColorMaterial);
    state.color_material = tracking;
  }
  return state;
}

// ---------------------------------------------------------------------------------------------
// Top level

int readVersion(const Json& value, const std::string& path) {
  const long long version = readInteger(value, path);
  if (version != 1) fail(path, describe(value) + " is not 1, the only version this reader knows");
  return 1;
}

Material readMaterialFromGlDefaults(const Json& value, const std::string& path) {
  return parseMaterial(value, path, Material{});
}

Scene parseSceneObject(const Json& root, const SceneReadOptions& options) {
  if (!root.is_object()) {
    throw SceneError("scene: expected a JSON object at the top level, got " + describe(root));
  }
  Scene scene;
  // The version comes first: a file of another version may well have keys this one lacks.
  if (root.contains("version")) scene.version = readVersion(root.at("version"), "version");
  const ObjectFields fields(root, "",
                            {"version", "image", "camera", "object", "objects", "material",
                             "back_material", "lights", "light_model", "state"});
  fields.read("image", scene.image, parseImage);
  const auto read_camera = [&](const Json& value, const std::string& path) {
    return parseCamera(value, path, options.fit_camera);
  };
  if (!fields.find("camera") && options.fit_camera) scene.camera = read_camera(Json::object(), "camera");
  fields.read("camera", scene.camera, read_camera);
  if (fields.find("object") && fields.find("objects")) {
    fail("objects", "a scene has either \"object\" or \"objects\", never both");
  }
  fields.read("material", scene.material, readMaterialFromGlDefaults);
  // Decision: back_material defaults to the whole front material when omitted; when given, its
  // own omitted keys take the GL defaults, NOT the front material's values (each glMaterial
  // face starts from the GL defaults). So {"back_material": {}} means a GL-default back face.
  scene.back_material = scene.material;
  fields.read("back_material", scene.back_material, readMaterialFromGlDefaults);
  // The objects come after the materials, which they default to.
  scene.objects.front().material = scene.material;
  scene.objects.front().back_material = scene.back_material;
  if (const Json* object = fields.find("object")) {
    scene.objects = {parseObject(*object, "object", 0, scene, false)};
  }
  if (const Json* objects = fields.find("objects")) scene.objects = parseObjects(*objects, "objects", scene);
  fields.read("lights", scene.lights, parseLights);
  fields.read("light_model", scene.light_model, parseLightModel);
  fields.read("state", scene.state, parseState);
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Writing

// The shortest decimal that reads back (through a double, as parseScene reads) as `value`.
Json floatJson(float value) {
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  double shortest = 0.0;
  const auto read = std::from_chars(buffer, written.ptr, shortest);
  const bool exact = read.ec == std::errc() && roundToFloat(shortest) == value &&
                     std::signbit(shortest) == std::signbit(value);
  return exact ? shortest : static_cast<double>(value);
}

template <int N>
Json floatsJson(const glm::vec<N, float>& v) {
  Json array = Json::array();
  for (int i = 0; i < N; ++i) array.push_back(floatJson(v[i]));
  return array;
}

Json imageJson(const ImageSettings& image) {
  Json json = Json::object();
  json["width"] = image.width;
  json["height"] = image.height;
  json["clear_color"] = floatsJson(image.clear_color);
  return json;
}

Json cameraJson(const Camera& camera) {
  Json json = Json::object();
  json["eye"] = floatsJson(camera.eye);
  json["center"] = floatsJson(camera.center);
  json["up"] = floatsJson(camera.up);
  json["projection"] = nameOf(camera.projection, kProjectionNames);
  // A frustum replaces fovy (the two together would not read back).
  if (camera.frustum) {
    json["frustum"] = floatsJson(*camera.frustum);
  } else {
    json["fovy"] = floatJson(camera.fovy);
  }
  json["ortho"] = floatsJson(camera.ortho);
  // A camera still to be fitted writes the clip planes it was given only, so that reading it
  // back leaves the others to the fit.
  if (!camera.fit || camera.fit->near_given) json["near"] = floatJson(camera.near_plane);
  if (!camera.fit || camera.fit->far_given) json["far"] = floatJson(camera.far_plane);
  if (camera.fit) json["fit"] = Json{{"margin", floatJson(camera.fit->margin)}};
  return json;
}

// height is written only when given, so that reading back leaves height_given as it was.
Json bumpsJson(const Bumps& bumps) {
  Json json = Json::object();
  json["u"] = bumps.u;
  json["v"] = bumps.v;
  if (bumps.height_given) json["height"] = floatJson(bumps.height);
  json["displace"] = bumps.displace;
  json["normals"] = nameOf(bumps.normals, kBumpNormalsNames);
  return json;
}

Json transformOpJson(const TransformOp& op) {
  Json json = Json::object();
  switch (op.kind) {
    case TransformOp::Kind::kRotate:
      json["rotate"] = floatsJson(op.values);
      break;
    case TransformOp::Kind::kTranslate:
      json["translate"] = floatsJson(glm::vec3(op.values));
      break;
    case TransformOp::Kind::kScale:
      json["scale"] = floatsJson(glm::vec3(op.values));
      break;
  }
  return json;
}

Json materialJson(const Material& material);

// Every field the object's shape has, and its resolved name and materials.
Json textureJson(const ObjectTexture& texture) {
  Json json = Json::object();
  json["file"] = texture.file;
  json["min_filter"] = nameOf(texture.sampler.min_filter, kMinFilterNames);
  json["mag_filter"] = nameOf(texture.sampler.mag_filter, kMagFilterNames);
  json["wrap_s"] = nameOf(texture.sampler.wrap_s, kTextureWrapNames);
  json["wrap_t"] = nameOf(texture.sampler.wrap_t, kTextureWrapNames);
  json["env_mode"] = nameOf(texture.env_mode, kTextureEnvModeNames);
  json["transform"] = Json::array();
  for (const TransformOp& op : texture.transform) json["transform"].push_back(transformOpJson(op));
  return json;
}

Json objectJson(const SurfaceObject& object) {
  Json json = Json::object();
  json["shape"] = nameOf(object.shape, kShapeNames);
  json["name"] = object.name;
  if (object.shape == Shape::kMesh) {
    json["file"] = object.file;
    if (object.normals != MeshNormals::kAuto) json["normals"] = nameOf(object.normals, kMeshNormalsNames);
    if (object.appearance != Appearance::kFile) json["appearance"] = nameOf(object.appearance, kAppearanceNames);
  } else {
    json["major_radius"] = floatJson(object.major_radius);
    json["minor_radius"] = floatJson(object.minor_radius);
    json["segments"] = Json::array({object.segments.x, object.segments.y});
    if (object.bumps.present) json["bumps"] = bumpsJson(object.bumps);
    json["evaluate"] = nameOf(object.evaluate, kEvaluationNames);
  }
  json["transform"] = Json::array();
  for (const TransformOp& op : object.transform) json["transform"].push_back(transformOpJson(op));
  json["color"] = floatsJson(object.color);
  if (const std::optional<ObjectTexture>& texture = object.texture) json["texture"] = textureJson(*texture);
  json["material"] = materialJson(object.material);
  json["back_material"] = materialJson(object.back_material);
  return json;
}

Json materialJson(const Material& material) {
  Json json = Json::object();
  json["ambient"] = floatsJson(material.ambient);
  json["diffuse"] = floatsJson(material.diffuse);
  json["specular"] = floatsJson(material.specular);
  json["emission"] = floatsJson(material.emission);
  json["shininess"] = floatJson(material.shininess);
  return json;
}

Json lightJson(const SceneLight& light) {
  Json json = Json::object();
  json["position"] = floatsJson(light.position);
  json["space"] = nameOf(light.space, kLightSpaceNames);
  json["ambient"] = floatsJson(light.ambient);
  json["diffuse"] = floatsJson(light.diffuse);
  json["specular"] = floatsJson(light.specular);
  json["spot_direction"] = floatsJson(light.spot_direction);
  json["spot_exponent"] = floatJson(light.spot_exponent);
  json["spot_cutoff"] = floatJson(light.spot_cutoff);
  json["constant_attenuation"] = floatJson(light.constant_attenuation);
  json["linear_attenuation"] = floatJson(light.linear_attenuation);
  json["quadratic_attenuation"] = floatJson(light.quadratic_attenuation);
  return json;
}

Json lightModelJson(const LightModel& model) {
  Json json = Json::object();
  json["ambient"] = floatsJson(model.ambient);
  json["local_viewer"] = model.local_viewer;
  json["two_side"] = model.two_side;
  json["color_control"] = nameOf(model.color_control, kColorControlNames);
  return json;
}

Json stateJson(const SceneState& state) {
  Json json = Json::object();
  json["lighting"] = state.lighting;
  json["shade_model"] = nameOf(state.shade_model, kShadeModelNames);
  json["cull_face"] = nameOf(state.cull_face, kCullModeNames);
  json["front_face"] = nameOf(state.front_face, kFrontFaceNames);
  json["depth_test"] = state.depth_test;
  json["normalize"] = state.normalize;
  json["rescale_normal"] = state.rescale_normal;
  if (const std::optional<ColorMaterial>& tracking = state.color_material) {
    if (tracking->enabled) {
      json["color_material"] = {{"face", nameOf(tracking->face, kMaterialFaceNames)},
                                {"mode", nameOf(tracking->mode, kColorMaterialModeNames)}};
    } else {
      json["color_material"] = false;
    }
  }
  return json;
}

// ---------------------------------------------------------------------------------------------
// Files

constexpr std::size_t kMaxSceneFileBytes = std::size_t{64} << 20;

void requireReadableFile(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw SceneError(path + ": no such file");
  }
  if (error) throw SceneError(path + ": cannot be accessed: " + error.message());
  if (std::filesystem::is_directory(status)) {
    throw SceneError(path + ": is a directory, not a scene file");
  }
}

std::string readFileText(const std::string& path) {
  requireReadableFile(path);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SceneError(path + ": cannot be opened: " + std::strerror(errno));
  std::string text;
  char chunk[65536];
  while (file.read(chunk, sizeof chunk) || file.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(file.gcount()));
    if (text.size() > kMaxSceneFileBytes) throw SceneError(path + ": is larger than 64 MiB");
  }
  if (file.bad()) throw SceneError(path + ": cannot be read: " + std::strerror(errno));
  return text;
}

}  // namespace

Scene parseScene(const std::string& json_text, const SceneReadOptions& options) {
  if (isBlank(json_text)) throw SceneError("scene: the text is empty");
  checkNoNulByte(json_text);
  checkJsonStructure(json_text);
  Json root;
  try {
    root = Json::parse(json_text);
  } catch (const nlohmann::json::exception& error) {  // not expected after the check above
    throw SceneError(std::string("scene: not valid JSON: ") + error.what());
  }
  return parseSceneObject(root, options);
}

Scene loadSceneFile(const std::string& path, const SceneReadOptions& options) {
  const std::string text = readFileText(path);
  if (isBlank(text)) throw SceneError(path + ": the file is empty");
  Scene scene = parseScene(text, options);
  // Model files are named relative to the scene file.
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  const auto relativeToScene = [&directory](std::string& file) {
    if (std::filesystem::path(file).is_relative()) file = (directory / file).lexically_normal().string();
  };
  for (SurfaceObject& object : scene.objects) {
    if (object.shape == Shape::kMesh) relativeToScene(object.file);
    if (object.texture) relativeToScene(object.texture->file);
  }
  return scene;
}

std::string sceneToJson(const Scene& scene) {
  Json json = Json::object();
  json["version"] = scene.version;
  json["image"] = imageJson(scene.image);
  json["camera"] = cameraJson(scene.camera);
  json["material"] = materialJson(scene.material);
  json["back_material"] = materialJson(scene.back_material);
  json["objects"] = Json::array();
  for (const SurfaceObject& object : scene.objects) json["objects"].push_back(objectJson(object));
  json["lights"] = Json::array();
  for (const SceneLight& light : scene.lights) json["lights"].push_back(lightJson(light));
  json["light_model"] = lightModelJson(scene.light_model);
  json["state"] = stateJson(scene.state);
  return json.dump();
}

}  // namespace ffraster
