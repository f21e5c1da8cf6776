// GL bench renderer: llvmpipe drawing a scene's mesh frame after frame, for the benchmark.
//
// Contract: GlBenchRenderer creates one OSMesa/llvmpipe context (tests/oracle/gl_context.h)
// of the scene's size, sets the same fixed-function state the oracle sets
// (tests/oracle/gl_oracle.cpp: projection, lookAt, lights, model transform, material,
// light model, raster state) once, and uploads the mesh once into vertex buffer objects
// (positions, normals, indices). frame() is then what one frame costs a GL program:
// glClear, glDrawElements, glFinish. Test-only (links Mesa); not thread-safe.
#ifndef FFRASTER_BENCH_GL_BENCH_H
#define FFRASTER_BENCH_GL_BENCH_H

#include <scene/mesh.h>
#include <scene/scene.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ffraster::bench {

// A fair llvmpipe: glibc serves large blocks with mmap and trims the heap top when blocks
// are freed, so in a short-lived process llvmpipe's per-frame scene memory goes back to
// the kernel after every frame and is faulted in again on the next (hd_262k: 94 ms a frame
// in a fresh process, 30 ms without this, 26 ms with it). Raising both thresholds to 1 GiB
// keeps freed memory in the process, as a long-running GL program's heap would. Call it
// before the first context is made; it is process-wide, so ffraster's frames run with it
// too (its buffers are kept across frames anyway).
void keepFreedMemoryInProcess();

class GlBenchRenderer {
 public:
  GlBenchRenderer(const Scene& scene, const Mesh& mesh);
  ~GlBenchRenderer();
  GlBenchRenderer(const GlBenchRenderer&) = delete;
  GlBenchRenderer& operator=(const GlBenchRenderer&) = delete;

  void frame();  // clear, draw, glFinish
  std::vector<std::uint8_t> readPixels() const;  // RGBA8, row 0 = top
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffraster::bench

#endif  // FFRASTER_BENCH_GL_BENCH_H
