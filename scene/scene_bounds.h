// Scene bounds: where a prepared scene's objects are in world space (after each object's
// transform, before the camera).
//
// Contract: every vertex of the arrays an object draws (a vertex-shader object: the mesh
// buildMesh gives, the same positions) is taken to world space by its model matrix, built
// and applied in double (scene_setup.h's modelMatrix; no rounding to float). An object's
// Bounds is the axis-aligned box of its vertices, the scene's the box of all of them. The
// bounding sphere's centre is the centre of the scene's box, (lo + hi) / 2, and its radius
// the largest distance from that centre to a vertex: deterministic (a fixed order, in double)
// and containing every vertex, though not the smallest such sphere. An object without
// vertices adds nothing; a scene without any has an empty box.
#ifndef FFRASTER_SCENE_SCENE_BOUNDS_H
#define FFRASTER_SCENE_SCENE_BOUNDS_H

#include <scene/render.h>

#include <glm/glm.hpp>

#include <vector>

namespace ffraster {

struct Bounds {
  glm::dvec3 lo{0.0};
  glm::dvec3 hi{0.0};
  bool empty = true;  // no vertex yet: lo and hi mean nothing

  void add(const glm::dvec3& p);
  void add(const Bounds& other);
  // Whether p lies inside the box or on its faces.
  bool contains(const glm::dvec3& p) const;
};

struct BoundingSphere {
  glm::dvec3 center{0.0};
  double radius = 0.0;
};

// One Bounds an object, in scene order.
std::vector<Bounds> objectWorldBounds(const PreparedScene& scene);
Bounds worldBounds(const PreparedScene& scene);
// Throws SceneError when the scene has no vertex.
BoundingSphere boundingSphere(const PreparedScene& scene);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SCENE_BOUNDS_H
