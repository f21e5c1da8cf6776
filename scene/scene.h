// Scene: the in-memory form of a scene file (docs/scene-format.md, version 1).
//
// Contract: every field holds the value the file gave or, where the file is silent, the
// OpenGL default the format lists. Nothing here is derived: matrices, meshes and pipeline
// state are built from a Scene by scene/scene_setup.h and scene/surface.h. A scene is a
// list of objects, each a shape, a transform and a material: a file's single `object`
// is read as a one-object list. Every object holds its resolved name and materials (the
// top-level ones where it gives none); a mesh's `file` is as written in the scene text,
// or, read with loadSceneFile, joined to the scene file's directory.
#ifndef FFRASTER_SCENE_SCENE_H
#define FFRASTER_SCENE_SCENE_H

#include <raster/pipeline_state.h>
#include <raster/texture_environment.h>
#include <raster/texture_sampling.h>

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace ffraster {

struct ImageSettings {
  int width = 640;
  int height = 480;
  glm::vec4 clear_color{0.0f, 0.0f, 0.0f, 0.0f};
};

enum class Projection { kPerspective, kOrtho };

inline constexpr float kDefaultFitMargin = 0.05f;

// camera.fit: frame every object (scene/camera_fit.h). Which clip planes the file gave is
// kept because fitting sets the others (and, written back, only the given ones are written).
struct CameraFit {
  float margin = kDefaultFitMargin;  // a fraction of the view's smaller half-extent, in [0, 1)
  bool near_given = false;
  bool far_given = false;
};

struct Camera {
  glm::vec3 eye{0.0f, -4.0f, 2.0f};
  glm::vec3 center{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 0.0f, 1.0f};
  Projection projection = Projection::kPerspective;
  float fovy = 40.0f;                                 // degrees
  glm::vec4 ortho{-2.0f, 2.0f, -1.5f, 1.5f};          // left, right, bottom, top
  // glFrustum's left, right, bottom, top at the near plane (an off-centre principal point);
  // perspective only, and then it replaces fovy.
  std::optional<glm::vec4> frustum;
  float near_plane = 0.5f;
  float far_plane = 20.0f;
  // Present: the camera is still to be fitted to the objects (PreparedScene does it, once);
  // a fitted camera has none.
  std::optional<CameraFit> fit;
};

enum class Shape { kTorus, kPlane, kMesh };
enum class BumpNormals { kBase, kTbn, kAnalytic, kMesh };
enum class Evaluation { kMesh, kVertexShader };
// A mesh object's vertex normals: kAuto is the format's default ("file" when the file
// has normals, else "mesh") and is never written back.
enum class MeshNormals { kAuto, kFile, kMesh };

// A mesh object's look: kFile draws what its file defines (materials, vertex colours), kScene
// only the scene's material and the object's colour.
enum class Appearance { kFile, kScene };

struct Bumps {
  bool present = false;  // false: the object has no bump grid
  int u = 1;
  int v = 1;
  bool height_given = false;  // false: half the cell's width along u, in world units
  float height = 0.0f;
  bool displace = true;
  BumpNormals normals = BumpNormals::kTbn;
};

// One op of the model transform, applied like glRotatef / glTranslatef / glScalef.
struct TransformOp {
  enum class Kind { kRotate, kTranslate, kScale } kind = Kind::kTranslate;
  glm::vec4 values{0.0f};  // rotate: degrees, x, y, z; translate/scale: x, y, z, unused
};

// object.texture: GL_TEXTURE_2D on one unit (GL 2.1 3.8), an RGBA8 image from a PNG or JPEG.
struct ObjectTexture {
  std::string file;  // as written, or, read with loadSceneFile, joined to the scene file's directory
  SamplerState sampler{};
  TextureEnvMode env_mode = TextureEnvMode::Modulate;
  std::vector<TransformOp> transform;  // the texture matrix, ops as in the model transform
};

struct SurfaceObject {
  Shape shape = Shape::kTorus;
  std::string name = "object0";           // "object<i>" (i: index in objects) unless named
  std::string file;                       // mesh only: the model file
  MeshNormals normals = MeshNormals::kAuto;  // mesh only
  Appearance appearance = Appearance::kFile;  // mesh only
  std::optional<ObjectTexture> texture;  // for a mesh, replaces its file's base-colour texture
  float major_radius = 1.0f;
  float minor_radius = 0.4f;
  glm::ivec2 segments{64, 128};  // quads along u and v; the plane's default is {64, 64}
  Bumps bumps{};
  Evaluation evaluate = Evaluation::kMesh;
  std::vector<TransformOp> transform;
  glm::vec4 color{1.0f, 1.0f, 1.0f, 1.0f};
  Material material{};       // the scene's `material` unless the object gives its own
  Material back_material{};  // the scene's `back_material` unless the object gives its own
};

// The most objects a scene may hold (ids and the budget stay small numbers).
inline constexpr int kMaxSceneObjects = 4096;

enum class LightSpace { kWorld, kEye };

// A light as the file states it: position and spot direction before any transform.
struct SceneLight {
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
  LightSpace space = LightSpace::kWorld;
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{0.0f, 0.0f, 0.0f, 1.0f};   // light 0: (1,1,1,1)
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};  // light 0: (1,1,1,1)
  glm::vec3 spot_direction{0.0f, 0.0f, -1.0f};
  float spot_exponent = 0.0f;
  float spot_cutoff = 180.0f;
  float constant_attenuation = 1.0f;
  float linear_attenuation = 0.0f;
  float quadratic_attenuation = 0.0f;
};

struct SceneState {
  bool lighting = true;
  ShadeModel shade_model = ShadeModel::kSmooth;
  CullMode cull_face = CullMode::kNone;
  FrontFace front_face = FrontFace::kCcw;
  bool depth_test = true;
  bool normalize = false;
  bool rescale_normal = false;
  // GL_COLOR_MATERIAL as the file gives it; absent: off, except for a mesh drawn with its
  // file's vertex colours, which draws with GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE.
  std::optional<ColorMaterial> color_material;
};

struct Scene {
  int version = 1;
  ImageSettings image{};
  Camera camera{};
  std::vector<SurfaceObject> objects = std::vector<SurfaceObject>(1);  // drawn in order
  Material material{};
  Material back_material{};  // equals `material` unless the file gives back_material
  std::vector<SceneLight> lights;
  LightModel light_model{};
  SceneState state{};
};

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SCENE_H
