// Prepared renderer: a scene whose geometry is built once and drawn many times, each time
// with the camera the caller gives (the loop "move the camera, render" of data generation).
//
// Contract: a PreparedScene (scene/render.h) builds or reads every object's arrays once, at
// construction (meshReads() counts the mesh reader's calls, geometryAddresses() says where
// the arrays are, so a test sees that no render rebuilds them); render() draws them under the given camera into a framebuffer from a small
// pool: a pooled frame is reused when no result holds it any more, so a loop that keeps one
// result at a time alternates between two framebuffers and allocates nothing. Same bytes as
// renderScene on the scene with that camera. render() may be called from several threads
// at once.
#ifndef FFRASTER_PYTHON_PREPARED_RENDERER_H
#define FFRASTER_PYTHON_PREPARED_RENDERER_H

#include <python/render_frame.h>
#include <scene/render.h>
#include <scene/scene.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace ffraster::python {

// Runs `work` on `threads` worker threads (0: all of them), so that every parallel part of a
// render (mesh build, draw, clears) honours the count.
template <typename Work>
void runWithThreads(int threads, Work&& work);

class PreparedRenderer {
 public:
  PreparedRenderer(const Scene& scene, const MeshReader& read_mesh, const TextureReader& read_texture, bool aovs,
                   int threads);
  // A camera with `fit` is fitted to the prepared objects first (PreparedScene::resolveCamera).
  RenderResult render(const Camera& camera, int threads);

  std::uint64_t meshReads() const { return mesh_reads_; }
  std::uint64_t framebuffersAllocated() const;
  std::vector<std::uintptr_t> geometryAddresses() const;  // each object's index array

 private:
  std::shared_ptr<RenderFrame> takeFrame();

  std::unique_ptr<PreparedScene> prepared_;
  bool aovs_;
  std::atomic<std::uint64_t> mesh_reads_{0};
  mutable std::mutex pool_mutex_;
  std::vector<std::shared_ptr<RenderFrame>> pool_;
};

}  // namespace ffraster::python

#include <tbb/task_arena.h>

namespace ffraster::python {

template <typename Work>
void runWithThreads(int threads, Work&& work) {
  if (threads <= 0) {
    work();
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute(work);
}

}  // namespace ffraster::python

#endif  // FFRASTER_PYTHON_PREPARED_RENDERER_H
