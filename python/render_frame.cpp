// Render frame: see render_frame.h for the contract.
#include <python/render_frame.h>

#include <limits>
#include <utility>

namespace ffraster::python {

RenderFrame::RenderFrame(int width, int height, bool aovs) : framebuffer(width, height) {
  if (aovs) framebuffer.enableAovs();
}

RenderFrame::RenderFrame(Framebuffer&& drawn) : framebuffer(std::move(drawn)) {}

void RenderFrame::invalidateDerived() {
  const std::lock_guard<std::mutex> lock(derived_mutex_);
  derived_ = false;
}

void RenderFrame::ensureDerived() {
  const std::lock_guard<std::mutex> lock(derived_mutex_);
  if (derived_) return;
  const std::size_t pixels = std::size_t(framebuffer.width()) * framebuffer.height();
  const Plane<std::uint32_t>& zbuffer = framebuffer.depth();
  depth_window.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    depth_window[i] = float(double(zbuffer[i]) / double(kDepthMax));  // as the AOV file's depth.window
  }
  if (framebuffer.hasAovs()) {
    const Plane<glm::vec3>& position = framebuffer.aovs().eye_position;
    depth.resize(pixels);
    coverage.resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
      const bool covered = position[i] != glm::vec3(0.0f);
      coverage[i] = covered ? 1 : 0;
      depth[i] = covered ? -position[i].z : std::numeric_limits<float>::infinity();
    }
  }
  derived_ = true;
}

}  // namespace ffraster::python
