// Surface vertex shader: see surface_vertex_shader.h for the contract.
#include <scene/surface_vertex_shader.h>

namespace ffraster {

SurfaceVertexShader::SurfaceVertexShader(const PipelineState& state, const SurfaceObject& object,
                                         const glm::vec2* parameters, std::size_t count)
    : builtins_(state), surface_(object), parameters_(parameters), count_(count) {}

void SurfaceVertexShader::shade(std::size_t first, std::size_t count, ShadedVertex* out) const {
  for (std::size_t k = 0; k < count; ++k) {
    const SurfaceVertex v = surface_.vertexAtParameters(parameters_[first + k]);
    out[k] = builtins_.process(v.position, v.normal, v.uv);
  }
}

void SurfaceVertexShader::positions(std::size_t first, std::size_t count, glm::vec4* clip) const {
  for (std::size_t k = 0; k < count; ++k) {
    clip[k] = builtins_.clipPosition(surface_.positionAtParameters(parameters_[first + k]));
  }
}

}  // namespace ffraster
