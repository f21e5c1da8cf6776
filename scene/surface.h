// Surface: the tutorial's geometry (../shared/seed/bumpy-torus-tutorial.txt) as the scene
// format defines it: the torus and the plane, the hemispherical bump grid, the displaced
// positions and the four kinds of vertex normals (base, tbn, analytic, mesh).
//
// Contract: SurfaceEvaluator is a pure function of the grid vertex (i, j), i along u in
// [0, segments.x), j along v in [0, segments.y) for the closed torus (the seam reuses row
// and column 0), and [0, segments] for the plane. The mesh path (buildMesh) and the
// vertex-shader path both call vertex(i, j), so their results are bit-identical.
#ifndef FFRASTER_SCENE_SURFACE_H
#define FFRASTER_SCENE_SURFACE_H

#include <scene/mesh.h>
#include <scene/scene.h>

#include <glm/glm.hpp>

namespace ffraster {

struct SurfaceVertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};
  glm::vec2 uv{0.0f};
};

class SurfaceEvaluator {
 public:
  explicit SurfaceEvaluator(const SurfaceObject& object);
  // Grid size in vertices, and the vertex index of grid point (i, j) (wrapping on the torus).
  glm::ivec2 gridSize() const;
  std::uint32_t vertexIndex(int i, int j) const;
  // Position, normal (as the scene's `normals` option asks) and (u, v) of grid point (i, j).
  SurfaceVertex vertex(int i, int j) const;
  // Same, with the grid parameters given as (u, v) (the vertex-shader path's input).
  SurfaceVertex vertexAtParameters(const glm::vec2& uv) const;
  // (u, v) of grid point (i, j), as the vertex-shader path receives it.
  glm::vec2 parameters(int i, int j) const;

 private:
  SurfaceObject object_;
};

Mesh buildMesh(const SurfaceObject& object);
// buildMesh with the format's texture coordinates: the plane's s = u, t = v; the torus'
// s = u / 2 pi, t = v / 2 pi, with its seam vertices duplicated (s = 1 along i =
// segments.x, t = 1 along j = segments.y, positions and normals those of row and column 0)
// so that no triangle's coordinates wrap from 1 back to 0. Same triangles in the same order.
// (buildMesh alone, for untextured objects, keeps the closed torus.)
Mesh buildTexturedMesh(const SurfaceObject& object);
// The vertex-shader path's input: the same grid and triangles as buildMesh, but each
// vertex carries only its (u, v) (positions and normals stay empty).
Mesh buildParameterGrid(const SurfaceObject& object);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SURFACE_H
