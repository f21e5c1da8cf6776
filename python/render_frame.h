// Render frame: one framebuffer as the Python module hands it out, with the planes derived
// from it, and the result object that owns it.
//
// Contract: a RenderFrame is a Framebuffer plus the float planes Python users want but the
// framebuffer does not store: eye depth (-P.z, +inf on the background), window depth
// (z-buffer / (2^24 - 1)) and coverage (1 where the surface was drawn: the AOV position is
// not (0, 0, 0), as in the AOV file's A). They are computed once, on first use, from the
// framebuffer as it is after the draw (ensureDerived, thread-safe). A RenderResult owns its
// frame through a shared_ptr; a frame is reused for a new draw only while nothing but its
// pool holds it, so arrays handed out never change under a reader. Shared by the _core and
// _io extensions (both link this file).
#ifndef FFRASTER_PYTHON_RENDER_FRAME_H
#define FFRASTER_PYTHON_RENDER_FRAME_H

#include <raster/framebuffer.h>
#include <scene/scene.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace ffraster::python {

struct RenderFrame {
  RenderFrame(int width, int height, bool aovs);
  explicit RenderFrame(Framebuffer&& drawn);

  // Called before a frame is drawn again: the derived planes no longer hold.
  void invalidateDerived();
  // Computes the derived planes if they are not computed for this draw yet.
  void ensureDerived();

  Framebuffer framebuffer;
  std::vector<float> depth_window;
  std::vector<float> depth;            // only with AOVs
  std::vector<std::uint8_t> coverage;  // only with AOVs

 private:
  std::mutex derived_mutex_;
  bool derived_ = false;
};

struct RenderResult {
  std::shared_ptr<RenderFrame> frame;
  Scene scene;  // the scene as drawn (AOV file attributes, matrices)
};

}  // namespace ffraster::python

#endif  // FFRASTER_PYTHON_RENDER_FRAME_H
