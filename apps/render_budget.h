// Render budget: how much memory a render will take, known before it starts, so a render
// that cannot fit is refused up front instead of being killed halfway.
//
// Contract: estimateRenderBytes is an upper bound of the render's large allocations: the
// framebuffer (colour, depth, optional AOV planes), the generated mesh (or the
// vertex-shader path's parameter grid) and the pipeline's per-batch working set.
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

std::uint64_t estimateRenderBytes(const Scene& scene, bool aovs);
std::uint64_t defaultMemoryLimit();
void checkRenderBudget(const Scene& scene, bool aovs, std::uint64_t limit_bytes);

}  // namespace ffraster

#endif  // FFRASTER_APPS_RENDER_BUDGET_H
