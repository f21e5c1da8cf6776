// Render budget: how much memory a render will take, known before it starts, so a render
// that cannot fit is refused up front instead of being killed halfway.
//
// Contract: estimateRenderBytes is an upper bound of the render's large allocations: the
// framebuffer (colour, depth, optional AOV planes), every generated surface (or the
// vertex-shader path's parameter grid), the arrays of the mesh files read so far
// (`loaded_mesh_bytes`: a mesh object's size is known only once its file is read;
// io/mesh_file.h refuses a file that would not fit before allocating its arrays) and the
// pipeline's per-batch working set.
// checkRenderBudget throws RenderBudgetError, whose message gives both numbers, when the
// estimate exceeds `limit_bytes`. defaultMemoryLimit is half the machine's physical memory.
#ifndef FFRASTER_APPS_RENDER_BUDGET_H
#define FFRASTER_APPS_RENDER_BUDGET_H

#include <scene/scene.h>

#include <cstdint>
#include <stdexcept>

namespace ffraster {

struct RenderBudgetError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The draw's working set (raster/pipeline.cpp's workspace: two chunk sets of set-ups, one
// batch's vertex blocks, tile lists and tile buffers), kept between draws. Its size is
// bounded by the batch, not the mesh: measured peak 157 MiB on hd_4m (1024 x 2048 torus,
// batches of 2^18 triangles) and 75 MiB on the 262k scenes (docs/performance.md,
// "Memory"); a mesh whose triangles reference vertices far apart in the index space
// makes a batch touch more vertex blocks and can need more.
inline constexpr std::uint64_t kPipelineWorkingSetBytes = 192ull << 20;

std::uint64_t estimateRenderBytes(const Scene& scene, bool aovs, std::uint64_t loaded_mesh_bytes = 0);
std::uint64_t defaultMemoryLimit();
void checkRenderBudget(const Scene& scene, bool aovs, std::uint64_t limit_bytes,
                       std::uint64_t loaded_mesh_bytes = 0);

}  // namespace ffraster

#endif  // FFRASTER_APPS_RENDER_BUDGET_H
