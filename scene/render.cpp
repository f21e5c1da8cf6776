// Render: see render.h for the contract.
#include <scene/render.h>

#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/camera_fit.h>
#include <scene/mesh_normals.h>
#include <scene/scene_bounds.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>
#include <scene/surface_vertex_shader.h>

#include <algorithm>
#include <functional>
#include <iostream>
#include <map>
#include <utility>

namespace ffraster {

namespace {

void addStatistics(DrawStatistics& sum, const DrawStatistics& draw) {
  sum.vertex_seconds += draw.vertex_seconds;
  sum.setup_seconds += draw.setup_seconds;
  sum.raster_seconds += draw.raster_seconds;
  sum.triangles_in += draw.triangles_in;
  sum.triangles_rasterized += draw.triangles_rasterized;
}

// Texture unit 0 for one of an object's draws.
using DrawTexture = std::function<TextureState(const MeshDraw& draw)>;

// The glDrawElements calls of `geometry` with the object's state: the fixed-function shader
// over the arrays (colour and texture-coordinate arrays included), one draw per run of its
// draws with that run's materials and texture, or the surface evaluated in the vertex
// stage over a (u, v) grid.
DrawStatistics drawObjectGeometry(const Scene& scene, const SurfaceObject& object, const Mesh& geometry,
                                  bool vertex_shader, Framebuffer& framebuffer, const DrawOptions& options,
                                  const DrawTexture& texture_of) {
  PipelineState state = pipelineStateFor(scene, object);
  if (vertex_shader) {
    const SurfaceVertexShader shader(state, object, geometry.uvs.data(), geometry.uvs.size());
    return drawTriangles(state, shader, geometry.indices.data(), geometry.indices.size(), framebuffer, options);
  }
  state.lighting.color_material = colorMaterialFor(scene, geometry);
  VertexArrays arrays{geometry.positions.data(), geometry.normals.data(),
                      geometry.uvs.empty() ? nullptr : geometry.uvs.data(), geometry.vertexCount(),
                      geometry.colors.empty() ? nullptr : geometry.colors.data()};
  arrays.texcoords = geometry.texcoords.empty() ? nullptr : geometry.texcoords.data();
  const std::vector<MeshDraw> whole{MeshDraw{0, geometry.indices.size(), -1}};
  DrawStatistics sum;
  for (const MeshDraw& draw : geometry.draws.empty() ? whole : geometry.draws) {
    if (!geometry.draws.empty()) setDrawMaterials(object, geometry, draw, state.lighting);
    if (texture_of) state.texture = texture_of(draw);
    const FixedFunctionVertexShader shader(state, arrays);
    addStatistics(sum, drawTriangles(state, shader, geometry.indices.data() + draw.first_index, draw.index_count,
                                     framebuffer, options));
  }
  return sum;
}

// GL's enums of a glTF sampler (0: not given) as sampler state; GL's defaults where not given.
SamplerState fileSampler(const FileTexture& image) {
  SamplerState sampler;
  switch (image.mag_filter) {
    case 0x2600: sampler.mag_filter = MagFilter::Nearest; break;
    case 0x2601: sampler.mag_filter = MagFilter::Linear; break;
    default: break;
  }
  switch (image.min_filter) {
    case 0x2600: sampler.min_filter = MinFilter::Nearest; break;
    case 0x2601: sampler.min_filter = MinFilter::Linear; break;
    case 0x2700: sampler.min_filter = MinFilter::NearestMipmapNearest; break;
    case 0x2701: sampler.min_filter = MinFilter::LinearMipmapNearest; break;
    case 0x2702: sampler.min_filter = MinFilter::NearestMipmapLinear; break;
    case 0x2703: sampler.min_filter = MinFilter::LinearMipmapLinear; break;
    default: break;
  }
  const auto wrap = [](int mode, TextureWrap fallback) {
    switch (mode) {
      case 0x2901: return TextureWrap::Repeat;
      case 0x812F: return TextureWrap::ClampToEdge;
      case 0x8370: return TextureWrap::MirroredRepeat;
      default: return fallback;
    }
  };
  sampler.wrap_s = wrap(image.wrap_s, sampler.wrap_s);
  sampler.wrap_t = wrap(image.wrap_t, sampler.wrap_t);
  return sampler;
}

// Reads each image once: keyed by its path, or by its label when the model embeds it.
class TextureCache {
 public:
  explicit TextureCache(const TextureReader& read) : read_(read) {}
  std::shared_ptr<const TextureObject> get(const FileTexture& image) {
    const std::string key = image.encoded.empty() ? "file " + image.path : "embedded " + image.label;
    auto found = textures_.find(key);
    if (found != textures_.end()) return found->second;
    if (!read_) throw SceneError(image.label + ": this program cannot read textures");
    return textures_[key] = read_(image);
  }

 private:
  const TextureReader& read_;
  std::map<std::string, std::shared_ptr<const TextureObject>> textures_;
};

Framebuffer clearedFramebuffer(const Scene& scene, const RenderOptions& options) {
  Framebuffer framebuffer(scene.image.width, scene.image.height);
  if (options.aovs) framebuffer.enableAovs();
  framebuffer.clear(scene.image.clear_color);
  return framebuffer;
}

}  // namespace

Mesh meshObjectGeometry(const SurfaceObject& object, const MeshReader& read_mesh) {
  if (!read_mesh) throw SceneError(object.file + ": this program cannot read mesh files");
  Mesh mesh = read_mesh(object);
  const bool file_has_normals = !mesh.normals.empty();
  if (object.normals == MeshNormals::kFile && !file_has_normals) {
    throw SceneError(object.file + ": has no vertex normals, but the scene asks for \"normals\": \"file\"");
  }
  if (object.normals == MeshNormals::kMesh || !file_has_normals) {
    mesh.normals = areaWeightedNormals(mesh.positions, mesh.indices);
  }
  mesh.uvs.clear();
  if (object.appearance == Appearance::kScene) {
    mesh.colors.clear();
    mesh.texcoords.clear();
    mesh.materials.clear();
    mesh.draws.clear();
  }
  return mesh;
}

namespace {

// A textured mesh without texture coordinates is drawn as GL draws it: every vertex with
// the current texture coordinate (0, 0); a warning says so.
void giveTextureCoordinates(const SurfaceObject& object, Mesh& mesh) {
  if (!mesh.texcoords.empty()) return;
  std::cerr << "ffraster: warning: " << object.file
            << ": textured, but the file has no texture coordinates; every vertex samples the texture at (0, 0)\n";
  mesh.texcoords.assign(mesh.positions.size(), glm::vec2(0.0f));
}

}  // namespace

PreparedScene::PreparedScene(Scene scene, const MeshReader& read_mesh, const TextureReader& read_texture)
    : scene_(std::move(scene)) {
  objects_.reserve(scene_.objects.size());
  TextureCache textures(read_texture);
  for (const SurfaceObject& object : scene_.objects) {
    Object prepared;
    if (object.texture) {
      if (object.shape != Shape::kMesh && object.evaluate == Evaluation::kVertexShader) {
        throw SceneError("object '" + object.name + "': a texture is drawn on \"evaluate\": \"mesh\" objects only");
      }
      prepared.texture = textures.get(FileTexture{object.texture->file, {}, object.texture->file});
    }
    if (object.shape == Shape::kMesh) {
      prepared.geometry = meshObjectGeometry(object, read_mesh);
      for (const FileMaterial& material : prepared.geometry.materials) {
        const bool file_texture = material.base_color_texture && !prepared.texture;
        prepared.material_textures.push_back(file_texture ? textures.get(*material.base_color_texture) : nullptr);
      }
      const bool textured = prepared.texture || std::any_of(prepared.material_textures.begin(),
                                                            prepared.material_textures.end(),
                                                            [](const auto& t) { return t != nullptr; });
      if (textured) giveTextureCoordinates(object, prepared.geometry);
    } else if (object.texture) {
      prepared.geometry = buildTexturedMesh(object);
    } else if (object.evaluate == Evaluation::kVertexShader) {
      prepared.geometry = buildParameterGrid(object);
      prepared.vertex_shader = true;
    } else {
      prepared.geometry = buildMesh(object);
    }
    objects_.push_back(std::move(prepared));
  }
  // camera.fit needs the objects' vertices: resolved here, once, for every frame drawn.
  scene_.camera = resolveCamera(scene_.camera);
}

Camera PreparedScene::resolveCamera(const Camera& camera) const {
  return camera.fit ? fitCamera(camera, scene_.image, boundingSphere(*this)) : camera;
}

std::uint64_t PreparedScene::triangleCount() const {
  std::uint64_t triangles = 0;
  for (const Object& object : objects_) triangles += object.geometry.triangleCount();
  return triangles;
}

std::uint64_t PreparedScene::geometryBytes() const {
  std::uint64_t bytes = 0;
  for (const Object& object : objects_) {
    const Mesh& mesh = object.geometry;
    bytes += mesh.positions.size() * sizeof(glm::vec3) + mesh.normals.size() * sizeof(glm::vec3) +
             mesh.uvs.size() * sizeof(glm::vec2) + mesh.indices.size() * sizeof(std::uint32_t);
  }
  return bytes;
}

namespace {

void appendInWorld(const Mesh& mesh, const std::vector<TransformOp>& transform, Mesh& out) {
  const auto base = std::uint32_t(out.positions.size());
  const glm::dmat4 model = modelMatrix(transform);
  const bool identity = transform.empty();
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(model)));
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const glm::vec3 p = mesh.positions[v], n = mesh.normals[v];
    if (identity) {
      out.positions.push_back(p);
      out.normals.push_back(n);
    } else {
      out.positions.push_back(glm::vec3(glm::dvec3(model * glm::dvec4(glm::dvec3(p), 1.0))));
      const glm::dvec3 turned = normal_matrix * glm::dvec3(n);
      const double length = glm::length(turned);
      out.normals.push_back(length > 0.0 ? glm::vec3(turned / length) : glm::vec3(0.0f));
    }
    out.uvs.push_back(mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[v]);
  }
  for (const std::uint32_t index : mesh.indices) out.indices.push_back(base + index);
}

// What the exported mesh holds besides positions and normals, when some object has it:
// colours (an object without a colour array gives its current colour, as GL draws it) and
// texture coordinates after the object's texture matrix ((0, 0) where it has none, GL's
// current texture coordinate), computed as the vertex stage computes them.
void appendLook(const Mesh& mesh, const SurfaceObject& object, bool colors, bool texcoords, Mesh& out) {
  for (std::size_t v = 0; colors && v < mesh.vertexCount(); ++v) {
    out.colors.push_back(mesh.colors.empty() ? object.color : mesh.colors[v]);
  }
  if (!texcoords) return;
  PipelineState state;
  if (object.texture) state.texture.matrix = glm::mat4(modelMatrix(object.texture->transform));
  const FixedFunctionVertexProcessing processing(state);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const glm::vec2 st = mesh.texcoords.empty() ? glm::vec2(0.0f) : mesh.texcoords[v];
    out.texcoords.push_back(glm::vec2(processing.textureCoordinate(st)));
  }
}

}  // namespace

Mesh PreparedScene::worldGeometry() const {
  bool colors = false, texcoords = false;
  for (const Object& object : objects_) {
    colors = colors || !object.geometry.colors.empty();
    texcoords = texcoords || !object.geometry.texcoords.empty();
  }
  Mesh world;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const SurfaceObject& object = scene_.objects[i];
    const Mesh evaluated = objects_[i].vertex_shader ? buildMesh(object) : Mesh{};
    const Mesh& mesh = objects_[i].vertex_shader ? evaluated : objects_[i].geometry;
    appendInWorld(mesh, object.transform, world);
    appendLook(mesh, object, colors, texcoords, world);
  }
  return world;
}

TextureState PreparedScene::drawTexture(std::size_t i, const MeshDraw& draw) const {
  const Object& prepared = objects_[i];
  TextureState texture;
  if (prepared.texture) {
    const ObjectTexture& given = *scene_.objects[i].texture;
    texture.enabled = true;
    texture.object = prepared.texture;
    texture.sampler = given.sampler;
    texture.env_mode = given.env_mode;
    texture.matrix = glm::mat4(modelMatrix(given.transform));
    return texture;
  }
  if (draw.material < 0 || std::size_t(draw.material) >= prepared.material_textures.size()) return texture;
  if (const std::shared_ptr<const TextureObject>& image = prepared.material_textures[std::size_t(draw.material)]) {
    texture.enabled = true;
    texture.object = image;
    texture.sampler = fileSampler(*prepared.geometry.materials[std::size_t(draw.material)].base_color_texture);
  }
  return texture;
}

DrawStatistics PreparedScene::drawObject(std::size_t i, const Scene& framed, Framebuffer& framebuffer,
                                         const DrawOptions& options) const {
  return drawObjectGeometry(framed, framed.objects[i], objects_[i].geometry, objects_[i].vertex_shader, framebuffer,
                            options, [this, i](const MeshDraw& draw) { return drawTexture(i, draw); });
}

DrawStatistics PreparedScene::draw(const Camera& camera, Framebuffer& framebuffer, int threads) const {
  Scene framed = scene_;  // the state of a frame: this camera, the scene's everything else
  framed.camera = camera;
  DrawStatistics sum;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const SurfaceObject& object = scene_.objects[i];
    const DrawOptions options{threads, std::uint32_t(i + 1)};
    addStatistics(sum, drawObject(i, framed, framebuffer, options));
  }
  return sum;
}

Framebuffer PreparedScene::render(const Camera& camera, const RenderOptions& options) const {
  Framebuffer framebuffer = clearedFramebuffer(scene_, options);
  draw(camera, framebuffer, options.threads);
  return framebuffer;
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options, const MeshReader& read_mesh,
                        const TextureReader& read_texture) {
  return PreparedScene(scene, read_mesh, read_texture).render(options);
}

Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options) {
  Framebuffer framebuffer = clearedFramebuffer(scene, options);
  const SurfaceObject& object = scene.objects.front();
  drawObjectGeometry(scene, object, mesh, false, framebuffer, DrawOptions{options.threads, 1}, {});
  return framebuffer;
}

}  // namespace ffraster
