// Prepared renderer: see prepared_renderer.h for the contract.
#include <python/prepared_renderer.h>

namespace ffraster::python {

PreparedRenderer::PreparedRenderer(const Scene& scene, const MeshReader& read_mesh, const TextureReader& read_texture,
                                   bool aovs, int threads)
    : aovs_(aovs) {
  MeshReader counted;
  if (read_mesh) {
    counted = [this, &read_mesh](const SurfaceObject& object) {
      ++mesh_reads_;
      return read_mesh(object);
    };
  }
  runWithThreads(threads, [&] { prepared_ = std::make_unique<PreparedScene>(scene, counted, read_texture); });
}

std::vector<std::uintptr_t> PreparedRenderer::geometryAddresses() const {
  std::vector<std::uintptr_t> addresses;
  for (std::size_t i = 0; i < prepared_->objectCount(); ++i) {
    addresses.push_back(reinterpret_cast<std::uintptr_t>(prepared_->geometry(i).indices.data()));
  }
  return addresses;
}

std::shared_ptr<RenderFrame> PreparedRenderer::takeFrame() {
  const std::lock_guard<std::mutex> lock(pool_mutex_);
  for (const std::shared_ptr<RenderFrame>& frame : pool_) {
    if (frame.use_count() == 1) {  // only the pool holds it: no result, no array sees it
      frame->invalidateDerived();
      return frame;
    }
  }
  const ImageSettings& image = prepared_->scene().image;
  pool_.push_back(std::make_shared<RenderFrame>(image.width, image.height, aovs_));
  return pool_.back();
}

std::uint64_t PreparedRenderer::framebuffersAllocated() const {
  const std::lock_guard<std::mutex> lock(pool_mutex_);
  return pool_.size();
}

RenderResult PreparedRenderer::render(const Camera& given, int threads) {
  const Camera camera = prepared_->resolveCamera(given);  // camera.fit: framed from this direction
  RenderResult result{takeFrame(), prepared_->scene()};
  result.scene.camera = camera;
  Framebuffer& framebuffer = result.frame->framebuffer;
  runWithThreads(threads, [&] {
    framebuffer.clear(result.scene.image.clear_color);
    prepared_->draw(camera, framebuffer, threads);
    framebuffer.resolveClears();
  });
  return result;
}

}  // namespace ffraster::python
