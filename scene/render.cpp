// Render: see render.h for the contract.
#include <scene/render.h>

#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>

namespace ffraster {

namespace {

Framebuffer preparedFramebuffer(const Scene& scene, const RenderOptions& options) {
  Framebuffer framebuffer(scene.image.width, scene.image.height);
  if (options.aovs) framebuffer.enableAovs();
  framebuffer.clear(scene.image.clear_color);
  return framebuffer;
}

}  // namespace

Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options) {
  Framebuffer framebuffer = preparedFramebuffer(scene, options);
  const PipelineState state = pipelineStateFor(scene);
  const VertexArrays arrays{mesh.positions.data(), mesh.normals.data(),
                            mesh.uvs.empty() ? nullptr : mesh.uvs.data(), mesh.vertexCount()};
  const FixedFunctionVertexShader shader(state, arrays);
  drawTriangles(state, shader, mesh.indices.data(), mesh.indices.size(), framebuffer,
                DrawOptions{options.threads});
  return framebuffer;
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options) {
  return renderSceneMesh(scene, buildMesh(scene.object), options);
}

}  // namespace ffraster
