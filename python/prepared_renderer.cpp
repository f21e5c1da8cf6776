// Prepared renderer: see prepared_renderer.h for the contract.
#include <python/prepared_renderer.h>

#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>
#include <scene/surface_vertex_shader.h>

namespace ffraster::python {

namespace {

bool inVertexShader(const Scene& scene) { return scene.object.evaluate == Evaluation::kVertexShader; }

}  // namespace

PreparedRenderer::PreparedRenderer(const Scene& scene, const Mesh* mesh, bool aovs, int threads)
    : scene_(scene), aovs_(aovs), vertex_shader_(!mesh && inVertexShader(scene)) {
  runWithThreads(threads, [&] {
    if (mesh) {
      mesh_ = *mesh;
    } else {
      mesh_ = vertex_shader_ ? buildParameterGrid(scene_.object) : buildMesh(scene_.object);
    }
  });
  ++mesh_builds_;
}

std::shared_ptr<RenderFrame> PreparedRenderer::takeFrame() {
  const std::lock_guard<std::mutex> lock(pool_mutex_);
  for (const std::shared_ptr<RenderFrame>& frame : pool_) {
    if (frame.use_count() == 1) {  // only the pool holds it: no result, no array sees it
      frame->invalidateDerived();
      return frame;
    }
  }
  pool_.push_back(std::make_shared<RenderFrame>(scene_.image.width, scene_.image.height, aovs_));
  return pool_.back();
}

std::uint64_t PreparedRenderer::framebuffersAllocated() const {
  const std::lock_guard<std::mutex> lock(pool_mutex_);
  return pool_.size();
}

RenderResult PreparedRenderer::render(const Camera& camera, int threads) {
  RenderResult result{takeFrame(), scene_};
  result.scene.camera = camera;
  const PipelineState state = pipelineStateFor(result.scene);
  Framebuffer& framebuffer = result.frame->framebuffer;
  runWithThreads(threads, [&] {
    framebuffer.clear(result.scene.image.clear_color);
    const DrawOptions options{threads};
    if (vertex_shader_) {
      const SurfaceVertexShader shader(state, result.scene.object, mesh_.uvs.data(), mesh_.uvs.size());
      drawTriangles(state, shader, mesh_.indices.data(), mesh_.indices.size(), framebuffer, options);
    } else {
      const FixedFunctionVertexShader shader(
          state, VertexArrays{mesh_.positions.data(), mesh_.normals.data(),
                              mesh_.uvs.empty() ? nullptr : mesh_.uvs.data(), mesh_.vertexCount()});
      drawTriangles(state, shader, mesh_.indices.data(), mesh_.indices.size(), framebuffer, options);
    }
    framebuffer.resolveClears();
  });
  return result;
}

}  // namespace ffraster::python
