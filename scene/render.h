// Render: a Scene in, a finished framebuffer out; the few lines a library user calls.
//
// Contract: a scene is drawn as an OpenGL program would draw it: glClear, then for every
// object, in array order, one glDrawElements with that object's modelview, material and
// current colour (scene/scene_setup.h), into the same framebuffer (so depth ties between
// objects go to the earlier one, as GL_LESS does). PreparedScene builds each object's
// arrays once (the generated surface, its parameter grid for "evaluate": "vertex_shader",
// or a model file through a MeshReader) and can then draw any number of frames, each with
// its own camera. With AOVs, object i's pixels get id.object i + 1 and id.primitive the
// triangle's index in its object's index list. Deterministic: the same scene gives the same
// bytes for any thread count.
#ifndef FFRASTER_SCENE_RENDER_H
#define FFRASTER_SCENE_RENDER_H

#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <scene/mesh.h>
#include <scene/scene.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace ffraster {

struct RenderOptions {
  int threads = 0;         // 0: all hardware threads
  bool aovs = false;       // also fill the framebuffer's AOV planes
};

// Reads a mesh object's model file (object.file): positions, normals exactly as the file
// has them (empty when it has none; uvs stay empty) and three indices a triangle. Throws
// on a bad file. io/mesh_file.h's readMeshObject is the one the tool uses.
using MeshReader = std::function<Mesh(const SurfaceObject& object)>;

// Reads a texture image into a texture object (its mip chain made): an object's
// texture.file (as FileTexture::path) or a model file's base-colour image (its path or
// embedded bytes). Throws on a bad image. io/texture_file.h's readTextureObject is the
// tool's.
using TextureReader = std::function<std::shared_ptr<const TextureObject>(const FileTexture& image)>;

// A mesh object's arrays as they are drawn: read_mesh's, with the normals the object's
// `normals` asks for (the file's, or area-weighted ones: scene/mesh_normals.h), uvs empty.
// SceneError without a reader or for "file" normals of a file that has none.
Mesh meshObjectGeometry(const SurfaceObject& object, const MeshReader& read_mesh);

class PreparedScene {
 public:
  // Builds or reads every object's arrays. A mesh object takes its normals as the scene
  // says (the file's, or area-weighted ones: scene/mesh_normals.h); SceneError when the
  // scene has a mesh object and no reader was given, or asks for the file's normals of a
  // file that has none. Whatever read_mesh throws passes through. A camera with `fit` is
  // then fitted to the objects (scene/camera_fit.h): scene() holds the fitted camera.
  // Textures are read here too, once each (an image several draws name is read once):
  // an object's `texture`, else, with appearance "file", its model's base-colour textures.
  // SceneError when one is needed and no reader was given, or for a textured object drawn
  // in the vertex shader.
  explicit PreparedScene(Scene scene, const MeshReader& read_mesh = {}, const TextureReader& read_texture = {});

  const Scene& scene() const { return scene_; }
  // `camera` as drawn: one with `fit` fitted to these objects (scene/camera_fit.h; a pass
  // over every vertex), any other unchanged.
  Camera resolveCamera(const Camera& camera) const;
  std::size_t objectCount() const { return objects_.size(); }
  // The arrays drawn for object i (positions and normals empty on the vertex-shader path,
  // which draws a grid of (u, v) only).
  const Mesh& geometry(std::size_t i) const { return objects_[i].geometry; }
  bool evaluatedInVertexShader(std::size_t i) const { return objects_[i].vertex_shader; }
  // Texture unit 0 as object i's draw `draw` has it (disabled for an untextured draw):
  // the object's own texture with its sampler, environment and matrix, else the draw's
  // file material's base-colour texture with the file's sampler, GL_MODULATE and the
  // identity matrix.
  TextureState drawTexture(std::size_t i, const MeshDraw& draw) const;
  std::uint64_t triangleCount() const;
  std::uint64_t geometryBytes() const;  // what the prepared arrays take
  // Every object as one mesh in world coordinates (after its transform, before the view),
  // objects in order, indices offset by the vertices before: what --export-mesh writes.
  // An object whose transform is the identity keeps its floats bit for bit; otherwise
  // positions are M * p and normals normalise(inverse-transpose(M) * n), in double, rounded
  // once. Vertex-shader objects are exported as buildMesh gives them (the same bits). When
  // some object has vertex colours or texture coordinates, every vertex has them: an
  // object's current colour where it has no colour array, its texture coordinates after its
  // texture matrix ((0, 0) where it has none).
  Mesh worldGeometry() const;

  // Draws every object into `framebuffer` (neither cleared nor resized), seen by `camera`
  // instead of the scene's; returns the draws' statistics summed.
  DrawStatistics draw(const Camera& camera, Framebuffer& framebuffer, int threads = 0) const;
  DrawStatistics draw(Framebuffer& framebuffer, int threads = 0) const {
    return draw(scene_.camera, framebuffer, threads);
  }
  // A framebuffer of the scene's image size (with AOV planes if asked), cleared to the
  // clear colour, then draw(camera, ...).
  Framebuffer render(const Camera& camera, const RenderOptions& options = {}) const;
  Framebuffer render(const RenderOptions& options = {}) const { return render(scene_.camera, options); }

 private:
  struct Object {
    Mesh geometry;
    bool vertex_shader = false;
    std::shared_ptr<const TextureObject> texture;  // the object's `texture`
    std::vector<std::shared_ptr<const TextureObject>> material_textures;  // per file material; null: none
  };
  // drawObject's work for object i (render.cpp).
  DrawStatistics drawObject(std::size_t i, const Scene& framed, Framebuffer& framebuffer,
                            const DrawOptions& options) const;
  Scene scene_;
  std::vector<Object> objects_;
};

// PreparedScene(scene, read_mesh).render(options): one frame.
Framebuffer renderScene(const Scene& scene, const RenderOptions& options = {},
                        const MeshReader& read_mesh = {}, const TextureReader& read_texture = {});
// A one-object scene drawn from an already built mesh (what the oracle's single-object
// scenes use): the first object's state, `mesh` as its arrays.
Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options = {});

}  // namespace ffraster

#endif  // FFRASTER_SCENE_RENDER_H
