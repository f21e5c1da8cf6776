// Camera fit: camera.fit resolved against the scene's bounding sphere (scene_bounds.h).
//
// Contract: the view direction d = normalize(eye - center) and `up` are kept; `center`
// becomes the sphere's centre c and `eye` is c + D d, D chosen so that the sphere, seen along
// its view axis, fills (1 - margin) of the view's smallest extent from the axis:
//   e = the view window's smallest distance from its axis to an edge, as a tangent (a slope
//       at unit distance): perspective tan(fovy / 2) * min(1, aspect); frustum
//       min(-left, right, -bottom, top) / near (the narrower half-angle);
//   t = (1 - margin) e;  the sphere's silhouette cone has half-angle atan(t), so
//   D = radius * sqrt(1 + t^2) / t   (= radius / sin(atan t)).
// An orthographic view keeps its window's shape and its offset from the axis and scales it
// by radius / ((1 - margin) min(-left, right, -bottom, top)); the eye is then at D = 2 radius.
// A near or far plane the file did not give becomes 0.99 (D - radius) or 1.01 (D + radius),
// just outside the sphere; a frustum's window (given at the near plane) is scaled with its
// near plane, so its angles stay. Everything in double, rounded to float once. The result has
// no fit. Throws SceneError (naming camera.fit) when the view window does not contain its
// axis, the sphere is a point, the fitted camera overflows float, or a given clip plane leaves
// far <= near.
#ifndef FFRASTER_SCENE_CAMERA_FIT_H
#define FFRASTER_SCENE_CAMERA_FIT_H

#include <scene/scene.h>
#include <scene/scene_bounds.h>

namespace ffraster {

Camera fitCamera(const Camera& camera, const ImageSettings& image, const BoundingSphere& sphere);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_CAMERA_FIT_H
