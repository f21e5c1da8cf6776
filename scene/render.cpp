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

#include <iostream>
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

// The glDrawElements calls of `geometry` with `state`: the fixed-function shader over the
// arrays (colour array included), one draw per run of its draws with that run's materials,
// or the surface evaluated in the vertex stage over a (u, v) grid.
DrawStatistics drawObject(const Scene& scene, const SurfaceObject& object, const Mesh& geometry,
                          bool vertex_shader, Framebuffer& framebuffer, const DrawOptions& options) {
  PipelineState state = pipelineStateFor(scene, object);
  if (vertex_shader) {
    const SurfaceVertexShader shader(state, object, geometry.uvs.data(), geometry.uvs.size());
    return drawTriangles(state, shader, geometry.indices.data(), geometry.indices.size(), framebuffer, options);
  }
  state.lighting.color_material = colorMaterialFor(scene, geometry);
  const VertexArrays arrays{geometry.positions.data(), geometry.normals.data(),
                            geometry.uvs.empty() ? nullptr : geometry.uvs.data(), geometry.vertexCount(),
                            geometry.colors.empty() ? nullptr : geometry.colors.data()};
  if (geometry.draws.empty()) {
    const FixedFunctionVertexShader shader(state, arrays);
    return drawTriangles(state, shader, geometry.indices.data(), geometry.indices.size(), framebuffer, options);
  }
  DrawStatistics sum;
  for (const MeshDraw& draw : geometry.draws) {
    setDrawMaterials(object, geometry, draw, state.lighting);
    const FixedFunctionVertexShader shader(state, arrays);
    addStatistics(sum, drawTriangles(state, shader, geometry.indices.data() + draw.first_index, draw.index_count,
                                     framebuffer, options));
  }
  return sum;
}

// What a mesh's file defines and this renderer does not draw yet: one warning.
void warnOfUndrawnTextures(const SurfaceObject& object, const Mesh& mesh) {
  std::size_t textured = 0;
  for (const FileMaterial& material : mesh.materials) textured += material.base_color_texture ? 1 : 0;
  if (textured == 0) return;
  std::cerr << "ffraster: warning: " << object.file << ": not drawn: " << textured
            << " base-colour texture" << (textured == 1 ? "" : "s")
            << " (texturing is not implemented yet; the materials' colours are drawn)\n";
}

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
  } else {
    warnOfUndrawnTextures(object, mesh);
  }
  return mesh;
}

PreparedScene::PreparedScene(Scene scene, const MeshReader& read_mesh) : scene_(std::move(scene)) {
  objects_.reserve(scene_.objects.size());
  for (const SurfaceObject& object : scene_.objects) {
    if (object.texture) {
      std::cerr << "ffraster: warning: object '" << object.name << "': texture " << object.texture->file
                << " not drawn (texturing is not implemented yet)\n";
    }
    Object prepared;
    if (object.shape == Shape::kMesh) {
      prepared.geometry = meshObjectGeometry(object, read_mesh);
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

}  // namespace

Mesh PreparedScene::worldGeometry() const {
  Mesh world;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const SurfaceObject& object = scene_.objects[i];
    if (objects_[i].vertex_shader) {
      appendInWorld(buildMesh(object), object.transform, world);
    } else {
      appendInWorld(objects_[i].geometry, object.transform, world);
    }
  }
  return world;
}

DrawStatistics PreparedScene::draw(const Camera& camera, Framebuffer& framebuffer, int threads) const {
  Scene framed = scene_;  // the state of a frame: this camera, the scene's everything else
  framed.camera = camera;
  DrawStatistics sum;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const SurfaceObject& object = scene_.objects[i];
    const DrawOptions options{threads, std::uint32_t(i + 1)};
    addStatistics(sum, drawObject(framed, object, objects_[i].geometry, objects_[i].vertex_shader, framebuffer,
                                  options));
  }
  return sum;
}

Framebuffer PreparedScene::render(const Camera& camera, const RenderOptions& options) const {
  Framebuffer framebuffer = clearedFramebuffer(scene_, options);
  draw(camera, framebuffer, options.threads);
  return framebuffer;
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options, const MeshReader& read_mesh) {
  return PreparedScene(scene, read_mesh).render(options);
}

Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options) {
  Framebuffer framebuffer = clearedFramebuffer(scene, options);
  const SurfaceObject& object = scene.objects.front();
  drawObject(scene, object, mesh, false, framebuffer, DrawOptions{options.threads, 1});
  return framebuffer;
}

}  // namespace ffraster
