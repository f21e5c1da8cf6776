// Mesh normals: see mesh_normals.h for the contract.
#include <scene/mesh_normals.h>

#include <cmath>

namespace ffraster {

std::vector<glm::vec3> areaWeightedNormals(const std::vector<glm::vec3>& positions,
                                           const std::vector<std::uint32_t>& indices) {
  std::vector<glm::dvec3> sums(positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    const glm::dvec3 pa(positions[a]);
    const glm::dvec3 face = glm::cross(glm::dvec3(positions[b]) - pa, glm::dvec3(positions[c]) - pa);
    sums[a] += face;
    sums[b] += face;
    sums[c] += face;
  }
  std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
  for (std::size_t v = 0; v < sums.size(); ++v) {
    const double length_squared = glm::dot(sums[v], sums[v]);
    // Also refuses an infinite sum (huge coordinates), which would normalise to NaN.
    if (length_squared > 0.0 && std::isfinite(length_squared)) {
      normals[v] = glm::vec3(sums[v] / std::sqrt(length_squared));
    }
  }
  return normals;
}

}  // namespace ffraster
