// Pipeline state: the fixed-function OpenGL 2.1 state a draw reads, as plain values.
//
// Contract: this is what glLight*, glMaterial*, glLightModel*, glShadeModel, glCullFace,
// glFrontFace, glColorMaterial, glEnable(GL_DEPTH_TEST/GL_NORMALIZE/GL_RESCALE_NORMAL/GL_LIGHTING/
// GL_COLOR_MATERIAL/GL_TEXTURE_2D), glBindTexture, glTexParameter, glTexEnv and the
// matrix stacks would hold at draw time. Defaults are OpenGL's (GL 2.1 tables 6.9-6.11).
// Light positions and spot directions are stored in eye coordinates, as GL stores them
// after transforming them by the modelview current when glLightfv was called (2.14.1).
#ifndef FFRASTER_RASTER_PIPELINE_STATE_H
#define FFRASTER_RASTER_PIPELINE_STATE_H

#include <raster/texture_environment.h>
#include <raster/texture_sampling.h>

#include <glm/glm.hpp>

#include <array>
#include <memory>

namespace ffraster {

inline constexpr int kMaxLights = 8;

struct Material {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 emission{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;
};

struct Light {
  bool enabled = false;
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{0.0f, 0.0f, 0.0f, 1.0f};   // GL_LIGHT0 defaults to (1,1,1,1)
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};  // GL_LIGHT0 defaults to (1,1,1,1)
  glm::vec4 eye_position{0.0f, 0.0f, 1.0f, 0.0f};  // w == 0: directional
  glm::vec3 eye_spot_direction{0.0f, 0.0f, -1.0f};
  float spot_exponent = 0.0f;
  float spot_cutoff = 180.0f;  // degrees; 180 means no spotlight
  float constant_attenuation = 1.0f;
  float linear_attenuation = 0.0f;
  float quadratic_attenuation = 0.0f;
};

enum class ColorControl { kSingleColor, kSeparateSpecularColor };

struct LightModel {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  bool local_viewer = false;
  bool two_side = false;
  ColorControl color_control = ColorControl::kSingleColor;
};

// GL_COLOR_MATERIAL (2.14.3): which material colours of which faces the vertex colour
// stands for (glColorMaterial's face and mode).
enum class MaterialFace { kFront, kBack, kFrontAndBack };
enum class ColorMaterialMode { kEmission, kAmbient, kDiffuse, kSpecular, kAmbientAndDiffuse };

struct ColorMaterial {
  bool enabled = false;
  MaterialFace face = MaterialFace::kFrontAndBack;
  ColorMaterialMode mode = ColorMaterialMode::kAmbientAndDiffuse;
};

struct LightingState {
  bool enabled = true;  // GL_LIGHTING
  ColorMaterial color_material{};
  std::array<Light, kMaxLights> lights{};
  Material front_material{};
  Material back_material{};
  LightModel model{};
};

enum class ShadeModel { kSmooth, kFlat };
enum class CullMode { kNone, kBack, kFront, kFrontAndBack };
enum class FrontFace { kCcw, kCw };

struct RasterState {
  ShadeModel shade_model = ShadeModel::kSmooth;
  CullMode cull_mode = CullMode::kNone;
  FrontFace front_face = FrontFace::kCcw;
  bool depth_test = true;  // GL_DEPTH_TEST with GL_LESS
};

struct TransformState {
  glm::mat4 modelview{1.0f};
  glm::mat4 projection{1.0f};
  bool normalize = false;       // GL_NORMALIZE
  bool rescale_normal = false;  // GL_RESCALE_NORMAL
};

// Texture unit 0 (GL 2.1 section 3.8): GL_TEXTURE_2D with its bound texture object, the
// object's sampler parameters, the unit's environment mode and the texture matrix
// (glMatrixMode(GL_TEXTURE)). A draw is textured when enabled and object is set.
struct TextureState {
  bool enabled = false;
  std::shared_ptr<const TextureObject> object;
  SamplerState sampler{};
  TextureEnvMode env_mode = TextureEnvMode::Modulate;
  glm::mat4 matrix{1.0f};
};

// Everything a draw reads besides its vertices and the framebuffer.
struct PipelineState {
  TransformState transform{};
  LightingState lighting{};
  RasterState raster{};
  TextureState texture{};
  // glColor: what an unlit vertex has, and what colour material reads, where the draw has
  // no colour array.
  glm::vec4 current_color{1.0f, 1.0f, 1.0f, 1.0f};
};

}  // namespace ffraster

#endif  // FFRASTER_RASTER_PIPELINE_STATE_H
