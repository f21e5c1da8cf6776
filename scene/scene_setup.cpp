// Scene setup: see scene_setup.h for the contract.
#include <scene/scene_setup.h>

#include <raster/det_math.h>
#include <raster/vertex_transform.h>

#include <cmath>

namespace ffraster {

namespace {
constexpr double kDegreesToRadians = kPi / 180.0;
}

glm::dmat4 perspectiveMatrix(double fovy_degrees, double aspect, double near_plane, double far_plane) {
  const double half = fovy_degrees * 0.5 * kDegreesToRadians;
  const double cotangent = detCos(half) / detSin(half);
  const double depth = far_plane - near_plane;
  glm::dmat4 m(0.0);
  m[0][0] = cotangent / aspect;
  m[1][1] = cotangent;
  m[2][2] = -(far_plane + near_plane) / depth;
  m[2][3] = -1.0;
  m[3][2] = -2.0 * near_plane * far_plane / depth;
  return m;
}

// glFrustum (GL 2.1 section 2.11.2): the window [left, right] x [bottom, top] at the near plane.
glm::dmat4 frustumMatrix(const glm::dvec4& lrbt, double near_plane, double far_plane) {
  const double l = lrbt[0], r = lrbt[1], b = lrbt[2], t = lrbt[3];
  const double depth = far_plane - near_plane;
  glm::dmat4 m(0.0);
  m[0][0] = 2.0 * near_plane / (r - l);
  m[1][1] = 2.0 * near_plane / (t - b);
  m[2][0] = (r + l) / (r - l);
  m[2][1] = (t + b) / (t - b);
  m[2][2] = -(far_plane + near_plane) / depth;
  m[2][3] = -1.0;
  m[3][2] = -2.0 * near_plane * far_plane / depth;
  return m;
}

glm::dmat4 orthoMatrix(const glm::dvec4& lrbt, double near_plane, double far_plane) {
  const double l = lrbt[0], r = lrbt[1], b = lrbt[2], t = lrbt[3];
  glm::dmat4 m(1.0);
  m[0][0] = 2.0 / (r - l);
  m[1][1] = 2.0 / (t - b);
  m[2][2] = -2.0 / (far_plane - near_plane);
  m[3][0] = -(r + l) / (r - l);
  m[3][1] = -(t + b) / (t - b);
  m[3][2] = -(far_plane + near_plane) / (far_plane - near_plane);
  return m;
}

glm::dmat4 lookAtMatrix(const glm::dvec3& eye, const glm::dvec3& center, const glm::dvec3& up) {
  const glm::dvec3 forward = glm::normalize(center - eye);
  const glm::dvec3 side = glm::normalize(glm::cross(forward, up));
  const glm::dvec3 true_up = glm::cross(side, forward);
  glm::dmat4 m(1.0);
  for (int k = 0; k < 3; ++k) {
    m[k][0] = side[k];
    m[k][1] = true_up[k];
    m[k][2] = -forward[k];
  }
  m[3][0] = -glm::dot(side, eye);
  m[3][1] = -glm::dot(true_up, eye);
  m[3][2] = glm::dot(forward, eye);
  return m;
}

namespace {

// glRotatef's matrix (GL 2.1 section 2.11.2); a zero axis leaves the matrix alone, as Mesa does.
glm::dmat4 rotationMatrix(double degrees, glm::dvec3 axis) {
  const double length = glm::length(axis);
  if (!(length > 0.0)) return glm::dmat4(1.0);
  axis /= length;
  const double angle = degrees * kDegreesToRadians;
  const double c = detCos(angle), s = detSin(angle), t = 1.0 - c;
  const double x = axis.x, y = axis.y, z = axis.z;
  glm::dmat4 m(1.0);
  m[0][0] = x * x * t + c;     m[1][0] = x * y * t - z * s; m[2][0] = x * z * t + y * s;
  m[0][1] = y * x * t + z * s; m[1][1] = y * y * t + c;     m[2][1] = y * z * t - x * s;
  m[0][2] = x * z * t - y * s; m[1][2] = y * z * t + x * s; m[2][2] = z * z * t + c;
  return m;
}

glm::dmat4 opMatrix(const TransformOp& op) {
  const glm::dvec4 v(op.values);
  switch (op.kind) {
    case TransformOp::Kind::kRotate: return rotationMatrix(v[0], glm::dvec3(v[1], v[2], v[3]));
    case TransformOp::Kind::kTranslate: {
      glm::dmat4 m(1.0);
      m[3] = glm::dvec4(v.x, v.y, v.z, 1.0);
      return m;
    }
    case TransformOp::Kind::kScale: {
      glm::dmat4 m(1.0);
      m[0][0] = v.x; m[1][1] = v.y; m[2][2] = v.z;
      return m;
    }
  }
  return glm::dmat4(1.0);
}

Light lightFor(const SceneLight& in, const glm::mat4& view) {
  const glm::mat4 modelview = in.space == LightSpace::kWorld ? view : glm::mat4(1.0f);
  Light light;
  light.enabled = true;
  light.ambient = in.ambient;
  light.diffuse = in.diffuse;
  light.specular = in.specular;
  light.eye_position = transformPoint(modelview, in.position);
  light.eye_spot_direction = transformDirection(glm::mat3(modelview), in.spot_direction);
  light.spot_exponent = in.spot_exponent;
  light.spot_cutoff = in.spot_cutoff;
  light.constant_attenuation = in.constant_attenuation;
  light.linear_attenuation = in.linear_attenuation;
  light.quadratic_attenuation = in.quadratic_attenuation;
  return light;
}

}  // namespace

glm::dmat4 modelMatrix(const std::vector<TransformOp>& ops) {
  glm::dmat4 m(1.0);
  for (const TransformOp& op : ops) m = m * opMatrix(op);
  return m;
}

glm::dmat4 projectionMatrix(const Scene& scene) {
  const Camera& camera = scene.camera;
  if (camera.projection == Projection::kOrtho) {
    return orthoMatrix(glm::dvec4(camera.ortho), camera.near_plane, camera.far_plane);
  }
  if (camera.frustum) return frustumMatrix(glm::dvec4(*camera.frustum), camera.near_plane, camera.far_plane);
  const double aspect = double(scene.image.width) / double(scene.image.height);
  return perspectiveMatrix(camera.fovy, aspect, camera.near_plane, camera.far_plane);
}

glm::dmat4 viewMatrix(const Camera& camera) {
  return lookAtMatrix(glm::dvec3(camera.eye), glm::dvec3(camera.center), glm::dvec3(camera.up));
}

PipelineState pipelineStateFor(const Scene& scene, const SurfaceObject& object) {
  PipelineState state;
  const glm::dmat4 view = viewMatrix(scene.camera);
  state.transform.projection = glm::mat4(projectionMatrix(scene));
  state.transform.modelview = glm::mat4(view * modelMatrix(object.transform));
  state.transform.normalize = scene.state.normalize;
  state.transform.rescale_normal = scene.state.rescale_normal;

  LightingState& lighting = state.lighting;
  lighting.enabled = scene.state.lighting;
  lighting.front_material = object.material;
  lighting.back_material = object.back_material;
  lighting.model = scene.light_model;
  lighting.color_material = scene.state.color_material.value_or(ColorMaterial{});
  for (std::size_t i = 0; i < scene.lights.size() && i < std::size_t(kMaxLights); ++i) {
    lighting.lights[i] = lightFor(scene.lights[i], glm::mat4(view));
  }

  state.raster.shade_model = scene.state.shade_model;
  state.raster.cull_mode = scene.state.cull_face;
  state.raster.front_face = scene.state.front_face;
  state.raster.depth_test = scene.state.depth_test;
  state.current_color = object.color;
  return state;
}

PipelineState pipelineStateFor(const Scene& scene) { return pipelineStateFor(scene, scene.objects.front()); }

ColorMaterial colorMaterialFor(const Scene& scene, const Mesh& geometry) {
  if (scene.state.color_material) return *scene.state.color_material;
  ColorMaterial tracking;
  tracking.enabled = !geometry.colors.empty();
  return tracking;
}

void setDrawMaterials(const SurfaceObject& object, const Mesh& geometry, const MeshDraw& draw,
                      LightingState& lighting) {
  if (draw.material < 0) {
    lighting.front_material = object.material;
    lighting.back_material = object.back_material;
    return;
  }
  lighting.front_material = lighting.back_material = geometry.materials.at(std::size_t(draw.material)).material;
}

}  // namespace ffraster

namespace ffraster {
namespace {

// How the model matrix's linear part scales normals: 1 (rotations, mirrors), another uniform
// factor, or non-uniformly. Decided from M^T M (s^2 I exactly when uniform), with a relative
// tolerance for the rounding of rotations.
enum class NormalScale { kNone, kUniform, kNonUniform };

NormalScale normalScaleOf(const std::vector<TransformOp>& transform) {
  const glm::dmat3 linear(modelMatrix(transform));
  const glm::dmat3 gram = glm::transpose(linear) * linear;
  const double mean = (gram[0][0] + gram[1][1] + gram[2][2]) / 3.0;
  constexpr double kTolerance = 1e-6;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      const double expected = c == r ? mean : 0.0;
      if (std::abs(gram[c][r] - expected) > kTolerance * mean) return NormalScale::kNonUniform;
    }
  }
  return std::abs(mean - 1.0) > kTolerance ? NormalScale::kUniform : NormalScale::kNone;
}

}  // namespace

std::vector<std::string> normalScaleWarnings(const Scene& scene) {
  std::vector<std::string> warnings;
  if (!scene.state.lighting || scene.state.normalize) return warnings;
  for (const SurfaceObject& object : scene.objects) {
    const NormalScale scale = normalScaleOf(object.transform);
    if (scale == NormalScale::kNonUniform) {
      warnings.push_back("object '" + object.name +
                         "' is scaled non-uniformly, which lights its normals wrongly; set \"state\": "
                         "{\"normalize\": true}");
    } else if (scale == NormalScale::kUniform && !scene.state.rescale_normal) {
      warnings.push_back("object '" + object.name +
                         "' is scaled, which makes it lit too bright or too dark; set \"state\": "
                         "{\"rescale_normal\": true} (or \"normalize\": true)");
    }
  }
  return warnings;
}

}  // namespace ffraster
