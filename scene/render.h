// Render: a Scene in, a finished framebuffer out; the few lines a library user calls.
//
// Contract: renderScene builds the surface (scene/surface.h), the pipeline state
// (scene/scene_setup.h) and draws it with the raster pipeline (raster/pipeline.h) into a
// framebuffer of the scene's image size, cleared to its clear colour. Deterministic: the
// same scene gives the same bytes for any thread count.
#ifndef FFRASTER_SCENE_RENDER_H
#define FFRASTER_SCENE_RENDER_H

#include <raster/framebuffer.h>
#include <scene/mesh.h>
#include <scene/scene.h>

namespace ffraster {

struct RenderOptions {
  int threads = 0;         // 0: all hardware threads
  bool aovs = false;       // also fill the framebuffer's AOV planes
};

Framebuffer renderScene(const Scene& scene, const RenderOptions& options = {});
// Same, drawing an already built mesh (what the oracle and the benchmark use).
Framebuffer renderSceneMesh(const Scene& scene, const Mesh& mesh, const RenderOptions& options = {});

}  // namespace ffraster

#endif  // FFRASTER_SCENE_RENDER_H
