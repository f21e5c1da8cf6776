// Mesh normals: vertex normals of an indexed triangle list from its faces, the "mesh"
// normals of the scene format for a model file.
//
// Contract: a vertex's normal is the normalised sum, over the triangles that use it, of
// (b - a) x (c - a) (twice the triangle's area times its unit normal, so larger faces
// weigh more), in double, triangles in index order, rounded to float once: the formula of
// the torus's "mesh" bump normals (scene/surface.cpp), whose ring sum is the same
// area-weighted sum. A vertex no triangle uses, or whose sum is zero, gets (0, 0, 0).
// Indices must be < positions.size().
#ifndef FFRASTER_SCENE_MESH_NORMALS_H
#define FFRASTER_SCENE_MESH_NORMALS_H

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ffraster {

std::vector<glm::vec3> areaWeightedNormals(const std::vector<glm::vec3>& positions,
                                           const std::vector<std::uint32_t>& indices);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_MESH_NORMALS_H
