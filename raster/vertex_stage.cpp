// Vertex stage (GL 2.1 sections 2.11, 2.14 and 2.15): see vertex_stage.h for the contract.
#include <raster/vertex_stage.h>

#include <algorithm>

namespace ffraster {

void VertexShader::positions(std::size_t first, std::size_t count, glm::vec4* clip) const {
  constexpr std::size_t kStep = 16;
  ShadedVertex shaded[kStep];
  for (std::size_t done = 0; done < count; done += kStep) {
    const std::size_t n = std::min(kStep, count - done);
    shade(first + done, n, shaded);
    for (std::size_t k = 0; k < n; ++k) clip[done + k] = shaded[k].clip;
  }
}

FixedFunctionVertexProcessing::FixedFunctionVertexProcessing(const PipelineState& state)
    : transform_(state.transform),
      lighting_(state.lighting),
      lighting_enabled_(state.lighting.enabled),
      current_color_(state.current_color) {}

ShadedVertex FixedFunctionVertexProcessing::process(const glm::vec3& object_position,
                                                    const glm::vec3& object_normal,
                                                    const glm::vec2& uv) const {
  ShadedVertex out;
  const glm::vec4 eye = transform_.eyePosition(object_position);
  out.clip = transform_.clipPosition(object_position);
  out.eye_position = glm::vec3(eye);
  out.eye_normal = transform_.eyeNormal(object_normal);
  out.uv = uv;
  if (lighting_enabled_) {
    out.front = lighting_.front(out.eye_position, out.eye_normal);
    out.back = lighting_.twoSided() ? lighting_.back(out.eye_position, out.eye_normal) : out.front;
  } else {
    out.front.primary = current_color_;
    out.back = out.front;
  }
  return out;
}

FixedFunctionVertexShader::FixedFunctionVertexShader(const PipelineState& state,
                                                     const VertexArrays& arrays)
    : processing_(state), arrays_(arrays) {}

void FixedFunctionVertexShader::shade(std::size_t first, std::size_t count,
                                      ShadedVertex* out) const {
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = first + k;
    const glm::vec2 uv = arrays_.uvs ? arrays_.uvs[i] : glm::vec2(0.0f);
    out[k] = processing_.process(arrays_.positions[i], arrays_.normals[i], uv);
  }
}

}  // namespace ffraster

namespace ffraster {

void FixedFunctionVertexShader::positions(std::size_t first, std::size_t count,
                                          glm::vec4* clip) const {
  processing_.clipPositions(&arrays_.positions[first], count, clip);
}

}  // namespace ffraster
