// Scene bounds: see scene_bounds.h for the contract.
#include <scene/scene_bounds.h>

#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>

#include <algorithm>

namespace ffraster {

void Bounds::add(const glm::dvec3& p) {
  lo = empty ? p : glm::min(lo, p);
  hi = empty ? p : glm::max(hi, p);
  empty = false;
}

void Bounds::add(const Bounds& other) {
  if (other.empty) return;
  add(other.lo);
  add(other.hi);
}

bool Bounds::contains(const glm::dvec3& p) const {
  return !empty && glm::all(glm::lessThanEqual(lo, p)) && glm::all(glm::lessThanEqual(p, hi));
}

namespace {

// Calls visit(world position) for every vertex of object i, in order.
template <typename Visit>
void forEachWorldVertex(const PreparedScene& scene, std::size_t i, Visit visit) {
  const SurfaceObject& object = scene.scene().objects[i];
  const glm::dmat4 model = modelMatrix(object.transform);
  const auto visit_all = [&](const Mesh& mesh) {
    for (const glm::vec3& p : mesh.positions) visit(glm::dvec3(model * glm::dvec4(glm::dvec3(p), 1.0)));
  };
  if (scene.evaluatedInVertexShader(i)) {
    visit_all(buildMesh(object));  // the grid holds (u, v) only; buildMesh has the positions
  } else {
    visit_all(scene.geometry(i));
  }
}

}  // namespace

std::vector<Bounds> objectWorldBounds(const PreparedScene& scene) {
  std::vector<Bounds> bounds(scene.objectCount());
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    forEachWorldVertex(scene, i, [&](const glm::dvec3& p) { bounds[i].add(p); });
  }
  return bounds;
}

Bounds worldBounds(const PreparedScene& scene) {
  Bounds all;
  for (const Bounds& object : objectWorldBounds(scene)) all.add(object);
  return all;
}

BoundingSphere boundingSphere(const PreparedScene& scene) {
  const Bounds box = worldBounds(scene);
  if (box.empty) throw SceneError("camera.fit: the scene has no vertex to frame");
  BoundingSphere sphere;
  sphere.center = (box.lo + box.hi) * 0.5;
  for (std::size_t i = 0; i < scene.objectCount(); ++i) {
    forEachWorldVertex(scene, i, [&](const glm::dvec3& p) {
      sphere.radius = std::max(sphere.radius, glm::length(p - sphere.center));
    });
  }
  return sphere;
}

}  // namespace ffraster
