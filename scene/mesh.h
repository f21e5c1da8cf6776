// Mesh: an indexed triangle list with per-vertex positions, normals and surface parameters.
//
// Contract: triangles are counter-clockwise seen from the front (outside of the torus,
// +z of the plane); `indices` holds three entries per triangle. uv holds the surface
// parameters (u, v) in radians for the torus and in [0, 1] for the plane.
#ifndef FFRASTER_SCENE_MESH_H
#define FFRASTER_SCENE_MESH_H

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ffraster {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
};

}  // namespace ffraster

#endif  // FFRASTER_SCENE_MESH_H
