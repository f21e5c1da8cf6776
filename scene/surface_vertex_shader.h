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

#include <memory>

namespace ffraster {

// The shader's "uniform" data: the surface's per-column and per-row values (sines,
// cosines, cell offsets), tabulated once with the functions SurfaceEvaluator::vertex calls,
// so a vertex costs what buildMesh pays for it and gives the same bits as
// SurfaceEvaluator::vertexAtParameters. Defined in surface.cpp.
class SurfaceTables {
 public:
  explicit SurfaceTables(const SurfaceObject& object);
  ~SurfaceTables();
  SurfaceTables(const SurfaceTables&) = delete;
  SurfaceTables& operator=(const SurfaceTables&) = delete;
  SurfaceVertex vertexAtParameters(const glm::vec2& uv) const;
  glm::vec3 positionAtParameters(const glm::vec2& uv) const;  // vertexAtParameters(uv).position

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class SurfaceVertexShader final : public VertexShader {
 public:
  SurfaceVertexShader(const PipelineState& state, const SurfaceObject& object,
                      const glm::vec2* parameters, std::size_t count);
  std::size_t vertexCount() const override { return count_; }
  void shade(std::size_t first, std::size_t count, ShadedVertex* out) const override;
  void positions(std::size_t first, std::size_t count, glm::vec4* clip) const override;

 private:
  FixedFunctionVertexProcessing builtins_;
  SurfaceTables surface_;
  const glm::vec2* parameters_;
  std::size_t count_;
};

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SURFACE_VERTEX_SHADER_H
