// Surface vertex shader: the tutorial's last paragraph, "the bumping may be performed in
// a vertex shader": each vertex carries only its surface parameters (u, v) (gl_Vertex in
// the tutorial), and the programmable vertex stage evaluates the torus or plane, T, B,
// N, the bump, its displacement and its normal, then hands the object-space position and
// normal to the fixed-function built-ins (ftransform and the built-in lighting).
//
// Contract: for every grid vertex the output is bit-identical to the fixed-function
// shader fed with buildMesh's arrays, because both evaluate SurfaceEvaluator::vertex.
#ifndef FFRASTER_SCENE_SURFACE_VERTEX_SHADER_H
#define FFRASTER_SCENE_SURFACE_VERTEX_SHADER_H

#include <raster/vertex_stage.h>
#include <scene/surface.h>

#include <glm/glm.hpp>

namespace ffraster {

class SurfaceVertexShader final : public VertexShader {
 public:
  SurfaceVertexShader(const PipelineState& state, const SurfaceObject& object,
                      const glm::vec2* parameters, std::size_t count);
  std::size_t vertexCount() const override { return count_; }
  void shade(std::size_t first, std::size_t count, ShadedVertex* out) const override;
  void positions(std::size_t first, std::size_t count, glm::vec4* clip) const override;

 private:
  FixedFunctionVertexProcessing builtins_;
  SurfaceEvaluator surface_;
  const glm::vec2* parameters_;
  std::size_t count_;
};

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SURFACE_VERTEX_SHADER_H
