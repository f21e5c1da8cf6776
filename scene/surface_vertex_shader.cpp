// Surface vertex shader: see surface_vertex_shader.h for the contract.
#include <scene/surface_vertex_shader.h>

#include <algorithm>

namespace ffraster {

SurfaceVertexShader::SurfaceVertexShader(const PipelineState& state, const SurfaceObject& object,
                                         const glm::vec2* parameters, std::size_t count)
    : builtins_(state), surface_(object), parameters_(parameters), count_(count) {}

namespace {
// The surface is evaluated a run at a time into small arrays, which the built-ins then
// process as a batch (eight vertices at a time where the CPU allows).
constexpr std::size_t kRun = 64;
}  // namespace

void SurfaceVertexShader::shade(std::size_t first, std::size_t count, ShadedVertex* out) const {
  glm::vec3 positions[kRun], normals[kRun];
  glm::vec2 uvs[kRun];
  for (std::size_t done = 0; done < count; done += kRun) {
    const std::size_t n = std::min(kRun, count - done);
    for (std::size_t k = 0; k < n; ++k) {
      const SurfaceVertex v = surface_.vertexAtParameters(parameters_[first + done + k]);
      positions[k] = v.position;
      normals[k] = v.normal;
      uvs[k] = v.uv;
    }
    builtins_.processBatch(positions, normals, uvs, n, out + done);
  }
}

void SurfaceVertexShader::positions(std::size_t first, std::size_t count, glm::vec4* clip) const {
  glm::vec3 positions[kRun];
  for (std::size_t done = 0; done < count; done += kRun) {
    const std::size_t n = std::min(kRun, count - done);
    for (std::size_t k = 0; k < n; ++k) positions[k] = surface_.positionAtParameters(parameters_[first + done + k]);
    builtins_.clipPositions(positions, n, clip + done);
  }
}

}  // namespace ffraster
