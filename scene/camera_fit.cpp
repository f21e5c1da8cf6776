// Camera fit: see camera_fit.h for the contract.
#include <scene/camera_fit.h>

#include <raster/det_math.h>
#include <scene/scene_file.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace ffraster {

namespace {

// The smallest distance from the window's axis (0, 0) to one of its edges; <= 0 when the
// axis is not inside the window.
double axisToNearestEdge(const glm::vec4& left_right_bottom_top) {
  const glm::dvec4 w(left_right_bottom_top);
  return std::min({-w[0], w[1], -w[2], w[3]});
}

// How far the perspective view reaches from its axis at unit distance, in its narrower
// direction.
double perspectiveSlope(const Camera& camera, const ImageSettings& image) {
  if (camera.frustum) return axisToNearestEdge(*camera.frustum) / double(camera.near_plane);
  const double half = double(camera.fovy) * 0.5 * (kPi / 180.0);
  const double aspect = double(image.width) / double(image.height);
  return detSin(half) / detCos(half) * std::min(1.0, aspect);  // det*: the fit is part of the output
}

bool allFinite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

[[noreturn]] void refuse(const std::string& why) { throw SceneError("camera.fit: " + why); }

}  // namespace

Camera fitCamera(const Camera& camera, const ImageSettings& image, const BoundingSphere& sphere) {
  if (!camera.fit) return camera;
  if (!(sphere.radius > 0.0)) refuse("every vertex of the scene is one point; there is nothing to frame");
  const CameraFit fit = *camera.fit;
  const double keep = 1.0 - double(fit.margin);
  Camera fitted = camera;
  fitted.fit.reset();
  double distance = 0.0;
  if (camera.projection == Projection::kOrtho) {
    const double edge = axisToNearestEdge(camera.ortho);
    if (!(edge > 0.0)) refuse("camera.ortho does not contain the view axis, so the sphere cannot be centred in it");
    fitted.ortho = glm::vec4(glm::dvec4(camera.ortho) * (sphere.radius / (keep * edge)));
    distance = 2.0 * sphere.radius;
  } else {
    const double slope = keep * perspectiveSlope(camera, image);
    if (!(slope > 0.0)) refuse("camera.frustum does not contain the view axis, so the sphere cannot be centred in it");
    distance = sphere.radius * std::sqrt(1.0 + slope * slope) / slope;
  }
  const glm::dvec3 back = glm::normalize(glm::dvec3(camera.eye) - glm::dvec3(camera.center));
  fitted.center = glm::vec3(sphere.center);
  fitted.eye = glm::vec3(sphere.center + distance * back);
  if (!fit.near_given) fitted.near_plane = float(0.99 * (distance - sphere.radius));
  if (!fit.far_given) fitted.far_plane = float(1.01 * (distance + sphere.radius));
  if (camera.frustum && !fit.near_given) {  // the window lies at the near plane: keep its angles
    fitted.frustum = glm::vec4(glm::dvec4(*camera.frustum) * (double(fitted.near_plane) / double(camera.near_plane)));
  }
  const bool finite = allFinite(glm::vec4(fitted.eye, fitted.far_plane)) && allFinite(fitted.ortho) &&
                      (!fitted.frustum || allFinite(*fitted.frustum));
  if (!finite) refuse("the scene is too large for the fitted camera to be held in float");
  if (fitted.eye == fitted.center) refuse("the sphere is too small for float to place the eye apart from its centre");
  if (!(fitted.near_plane < fitted.far_plane) ||
      (camera.projection == Projection::kPerspective && !(fitted.near_plane > 0.0f))) {
    refuse("the fitted clip planes near " + std::to_string(fitted.near_plane) + ", far " +
           std::to_string(fitted.far_plane) + " are not 0 < near < far (a given near or far conflicts with the fit)");
  }
  return fitted;
}

}  // namespace ffraster
