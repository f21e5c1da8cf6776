// Render: see render.h for the contract.
#include <scene/render.h>

#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>
#include <scene/surface_vertex_shader.h>

namespace ffraster {

namespace {

// glClear, then one glDrawElements with `shader` as the vertex stage.
Framebuffer clearAndDraw(const Scene& scene, const PipelineState& state, const VertexShader& shader,
                         const std::vector<std::uint32_t>& indices, const RenderOptions& options) {
  Framebuffer framebuffer(scene.image.width, scene.image.height);
  if (options.aovs) framebuffer.enableAovs();
  framebuffer.clear(scene.image.clear_color);
  drawTriangles(state, shader, indices.data(), indices.size(), framebuffer, DrawOptions{options.threads});
  return framebuffer;
}

// "evaluate": "vertex_shader": the grid carries only (u, v); the surface is evaluated in
// the programmable vertex stage.
Framebuffer renderInVertexShader(const Scene& scene, const RenderOptions& options) {
  const PipelineState state = pipelineStateFor(scene);
  const Mesh grid = buildParameterGrid(scene.object);
  const SurfaceVertexShader shader(state, scene.object, grid.uvs.data(), grid.uvs.size());
  return clearAndDraw(scene, state, shader, grid.indices, options);
}

}  // namespace

Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options) {
  const PipelineState state = pipelineStateFor(scene);
  const VertexArrays arrays{mesh.positions.data(), mesh.normals.data(),
                            mesh.uvs.empty() ? nullptr : mesh.uvs.data(), mesh.vertexCount()};
  const FixedFunctionVertexShader shader(state, arrays);
  return clearAndDraw(scene, state, shader, mesh.indices, options);
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options) {
  if (scene.object.evaluate == Evaluation::kVertexShader) return renderInVertexShader(scene, options);
  return renderSceneMesh(scene, buildMesh(scene.object), options);
}

}  // namespace ffraster
