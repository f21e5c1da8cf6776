// AOV files: see aov_file.h for the contract.
#include <io/aov_file.h>

#include <io/cryptomatte.h>
#include <io/exr_beauty.h>
#include <io/exr_file.h>
#include <io/image_file.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <Imath/half.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

bool wanted(const AovFileOptions& options, const std::string& group) {
  return options.channels.empty() ||
         std::find(options.channels.begin(), options.channels.end(), group) != options.channels.end();
}

// What turns an eye-space normal into the normal the file stores.
glm::dmat3 normalTransform(const Scene& scene, NormalSpace space) {
  if (space == NormalSpace::kEye) return glm::dmat3(1.0);
  // The view is a rotation and a translation, so its inverse rotation is the transpose.
  return glm::transpose(glm::dmat3(viewMatrix(scene.camera)));
}

// The channels of one render, each computed from the framebuffer's planes row by row as
// the writer packs them (no whole-image copy). A pixel is covered when its eye-space
// position is not (0, 0, 0): the rasterizer leaves the cleared AOV planes untouched
// elsewhere.
class AovChannels {
 public:
  AovChannels(const Scene& scene, const Framebuffer& framebuffer, const AovFileOptions& options)
      : framebuffer_(framebuffer), options_(options), width_(framebuffer.width()),
        normal_transform_(normalTransform(scene, options.normal_space)),
        eye_position_(framebuffer.aovs().eye_position.data()), eye_normal_(framebuffer.aovs().eye_normal.data()) {
    if (wanted(options, kCryptoObjectLayer)) {
      std::vector<std::string> names;
      for (const SurfaceObject& object : scene.objects) names.push_back(object.name);
      crypto_layer_ = cryptoObjectLayer(names);
    }
  }

  const CryptomatteLayer& cryptoLayer() const { return crypto_layer_; }

  // The channels in the order of docs/aovs.md, those of the groups asked for.
  std::vector<ExrChannel> selected() const {
    std::vector<ExrChannel> channels;
    auto add = [&](const char* group, std::vector<ExrChannel> group_channels) {
      if (!wanted(options_, group)) return;
      for (ExrChannel& channel : group_channels) channels.push_back(std::move(channel));
    };
    add("R", {beauty("R", 0)});
    add("G", {beauty("G", 1)});
    add("B", {beauty("B", 2)});
    add("A", {coverage()});
    add("N", {normal("N.X", 0), normal("N.Y", 1), normal("N.Z", 2)});
    add("Z", {eyeDepth()});
    add("depth.window", {windowDepth()});
    add("P", {position("P.X", 0), position("P.Y", 1), position("P.Z", 2)});
    add("uv", {surfaceParameter("uv.U", 0), surfaceParameter("uv.V", 1)});
    add("id", {id("id.object", framebuffer_.aovs().object_id), id("id.primitive", framebuffer_.aovs().primitive_id)});
    if (wanted(options_, kCryptoObjectLayer)) {
      const std::string prefix = std::string(kCryptoObjectLayer) + "00.";
      add(kCryptoObjectLayer, {cryptoRank0(prefix + "R", true), cryptoRank0(prefix + "G", false),
                               constant(prefix + "B", 0.0f), constant(prefix + "A", 0.0f)});
    }
    return channels;
  }

 private:
  bool covered(std::size_t i) const { return eye_position_[i] != glm::vec3(0.0f); }

  // The beauty from the 8-bit image: scene-linear or display values (io/exr_beauty.h).
  ExrChannel beauty(const char* name, int component) const {
    return beautyChannel(name, framebuffer_.color().data(), component, width_, options_.beauty, ExrPixelType::kFloat);
  }
  ExrChannel coverage() const {
    return pixelChannel<float>("A", ExrPixelType::kFloat, width_,
                               [this](std::size_t i) { return covered(i) ? 1.0f : 0.0f; });
  }
  // One component of normal_transform * N in double, glm's expression for it (so that the
  // identity maps some -0.0 components to +0.0, as the files have always had them).
  ExrChannel normal(const char* name, int component) const {
    const glm::dmat3& m = normal_transform_;
    auto value = [this, m, component](std::size_t i) {
      if (!covered(i)) return 0.0f;
      const glm::dvec3 n(eye_normal_[i]);
      return float(m[0][component] * n.x + m[1][component] * n.y + m[2][component] * n.z);
    };
    return halfOrFloat(name, value);
  }
  ExrChannel eyeDepth() const {
    const float background = options_.depth_background;
    return pixelChannel<float>("Z", ExrPixelType::kFloat, width_, [this, background](std::size_t i) {
      return covered(i) ? -eye_position_[i].z : background;
    });
  }
  ExrChannel windowDepth() const {
    const std::uint32_t* depth = framebuffer_.depth().data();
    return pixelChannel<float>("depth.window", ExrPixelType::kFloat, width_,
                               [depth](std::size_t i) { return float(double(depth[i]) / double(kDepthMax)); });
  }
  ExrChannel position(const char* name, int component) const {
    const glm::vec3* p = framebuffer_.aovs().eye_position.data();
    return pixelChannel<float>(name, ExrPixelType::kFloat, width_, [p, component](std::size_t i) { return p[i][component]; });
  }
  ExrChannel surfaceParameter(const char* name, int component) const {
    const glm::vec2* uv = framebuffer_.aovs().uv.data();
    return halfOrFloat(name, [uv, component](std::size_t i) { return uv[i][component]; });
  }
  ExrChannel id(const char* name, const Plane<std::uint32_t>& plane) const {
    const std::uint32_t* ids = plane.data();
    return pixelChannel<std::uint32_t>(name, ExrPixelType::kUint, width_, [ids](std::size_t i) { return ids[i]; });
  }
  // Rank 0: R the object's hashed name, G coverage 1 (no anti-aliasing); 0 on the background.
  ExrChannel cryptoRank0(std::string name, bool hash) const {
    const std::uint32_t* ids = framebuffer_.aovs().object_id.data();
    const std::vector<float>* object_ids = &crypto_layer_.object_ids;
    return pixelChannel<float>(std::move(name), ExrPixelType::kFloat, width_, [ids, object_ids, hash](std::size_t i) {
      const std::uint32_t object = ids[i];  // index in the scene's objects + 1; 0: background
      if (object == 0 || object > object_ids->size()) return 0.0f;
      return hash ? (*object_ids)[object - 1] : 1.0f;
    });
  }
  ExrChannel constant(std::string name, float value) const {
    return pixelChannel<float>(std::move(name), ExrPixelType::kFloat, width_, [value](std::size_t) { return value; });
  }
  // N and uv are HALF for AovType::kHalf (rounded from their float values), else FLOAT.
  template <typename Value>
  ExrChannel halfOrFloat(const char* name, Value value) const {
    if (options_.type == AovType::kHalf) {
      return pixelChannel<Imath::half>(name, ExrPixelType::kHalf, width_, [value](std::size_t i) { return Imath::half(value(i)); });
    }
    return pixelChannel<float>(name, ExrPixelType::kFloat, width_, value);
  }

  const Framebuffer& framebuffer_;
  const AovFileOptions& options_;
  int width_;
  glm::dmat3 normal_transform_;
  // The planes the per-pixel lambdas read, taken once (the accessor checks for a pending
  // clear on every call).
  const glm::vec3* eye_position_;
  const glm::vec3* eye_normal_;
  CryptomatteLayer crypto_layer_;
};

// glm is column-major with column vectors; Imath multiplies row vectors (p * M). The
// transpose that converts one into the other leaves the 16 numbers in the same order.
ExrMatrix44f toExr(const glm::dmat4& m) {
  const glm::mat4 f(m);
  ExrMatrix44f out;
  for (int column = 0; column < 4; ++column) {
    for (int row = 0; row < 4; ++row) out[std::size_t(4 * column + row)] = f[column][row];
  }
  return out;
}

// OpenEXR's camera space is RenderMan's: left-handed, +z into the picture. GL eye space
// looks down -z, so worldToCamera is the view matrix followed by z -> -z.
glm::dmat4 worldToCamera(const Scene& scene) {
  glm::dmat4 flip_z(1.0);
  flip_z[2][2] = -1.0;
  return flip_z * viewMatrix(scene.camera);
}

// NDC (RenderMan): after the divide by w, (0, 0) is the display window's top-left corner and
// (1, 1) its bottom-right; z keeps GL's window depth in [0, 1].
glm::dmat4 worldToNdc(const Scene& scene) {
  glm::dmat4 clip_to_ndc(1.0);
  clip_to_ndc[0][0] = 0.5;
  clip_to_ndc[1][1] = -0.5;
  clip_to_ndc[2][2] = 0.5;
  clip_to_ndc[3] = glm::dvec4(0.5, 0.5, 0.5, 1.0);
  return clip_to_ndc * projectionMatrix(scene) * viewMatrix(scene.camera);
}

// OpenEXR's standard worldToCamera and worldToNDC, then ffraster's own camera attributes.
std::vector<ExrAttribute> cameraAttributes(const Scene& scene) {
  const Camera& camera = scene.camera;
  std::vector<ExrAttribute> attributes = {{"worldToCamera", toExr(worldToCamera(scene))},
                                          {"worldToNDC", toExr(worldToNdc(scene))},
                                          {"ffraster/near", camera.near_plane},
                                          {"ffraster/far", camera.far_plane}};
  const bool perspective = camera.projection == Projection::kPerspective;
  attributes.push_back({"ffraster/projection", std::string(perspective ? "perspective" : "orthographic")});
  if (perspective && camera.frustum) {
    const glm::vec4& f = *camera.frustum;
    attributes.push_back({"ffraster/frustum", ExrBox2f{f.x, f.z, f.y, f.w}});
  } else if (perspective) {
    attributes.push_back({"ffraster/fovy", camera.fovy});
  } else {
    attributes.push_back({"ffraster/orthoWindow", ExrBox2f{camera.ortho.x, camera.ortho.z, camera.ortho.y, camera.ortho.w}});
  }
  attributes.push_back({"ffraster/scene", sceneToJson(scene)});
  return attributes;
}

}  // namespace

const std::vector<std::string>& aovChannelNames() {
  static const std::vector<std::string> names = {"R", "G", "B", "A", "N", "Z", "depth.window", "P", "uv",
                                                 "id", kCryptoObjectLayer};
  return names;
}

const std::map<std::string, ExrCompression>& exrCompressionNames() {
  static const std::map<std::string, ExrCompression> names = {
      {"none", ExrCompression::kNone}, {"rle", ExrCompression::kRle},     {"zips", ExrCompression::kZips},
      {"zip", ExrCompression::kZip},   {"piz", ExrCompression::kPiz},     {"pxr24", ExrCompression::kPxr24},
      {"b44", ExrCompression::kB44},   {"b44a", ExrCompression::kB44a},   {"dwaa", ExrCompression::kDwaa},
      {"dwab", ExrCompression::kDwab}};
  return names;
}

void checkAovOutputPath(const std::string& path) {
  if (lowerExtension(path) != ".exr") throw ImageFileError(path + ": AOV files are OpenEXR; the name must end in .exr");
  checkOutputLocation(path);
}

void writeAovFile(const std::string& path, const Scene& scene, const Framebuffer& framebuffer,
                  const AovFileOptions& options, const FileMetadata& metadata) {
  if (!framebuffer.hasAovs()) throw ImageFileError(path + ": the render has no AOV planes");
  framebuffer.resolveClears();  // every pending clear (depth too) once, before the rows are read in parallel
  const AovChannels channels(scene, framebuffer, options);
  ExrScanlineImage image;
  image.width = framebuffer.width();
  image.height = framebuffer.height();
  image.compression = options.compression;
  image.channels = channels.selected();
  image.attributes = cameraAttributes(scene);
  if (wanted(options, "R") || wanted(options, "G") || wanted(options, "B")) {
    for (ExrAttribute& attribute : beautyColourAttributes(options.beauty)) image.attributes.push_back(std::move(attribute));
  }
  for (const auto& [key, value] : metadata) image.attributes.push_back({key, value});
  // The Cryptomatte attributes (name, hash, conversion, manifest) go with its channels.
  if (wanted(options, kCryptoObjectLayer)) {
    for (const auto& [key, value] : channels.cryptoLayer().attributes) image.attributes.push_back({key, value});
  }
  writeExrFile(path, image);
}

}  // namespace ffraster
