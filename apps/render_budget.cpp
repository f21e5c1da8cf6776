// Render budget: see render_budget.h for the contract.
#include <apps/render_budget.h>

#include <raster/framebuffer.h>
#include <scene/mesh.h>

#include <string>
#include <unistd.h>

namespace ffraster {

namespace {

std::uint64_t meshBytes(const SurfaceObject& object) {
  if (object.shape == Shape::kMesh) return 0;  // known once read: the loaded_mesh_bytes
  const std::uint64_t su = std::uint64_t(object.segments.x), sv = std::uint64_t(object.segments.y);
  const std::uint64_t vertices = (su + 1) * (sv + 1);
  const std::uint64_t triangles = 2 * su * sv;
  const std::uint64_t per_vertex = object.evaluate == Evaluation::kVertexShader
                                       ? sizeof(glm::vec2)
                                       : 2 * sizeof(glm::vec3) + sizeof(glm::vec2);
  // Mesh normals keep a double-precision copy of the displaced positions while building.
  const std::uint64_t scratch = object.bumps.normals == BumpNormals::kMesh ? vertices * 24 : 0;
  return vertices * per_vertex + triangles * 3 * sizeof(std::uint32_t) + scratch;
}

std::string mebibytes(std::uint64_t bytes) {
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

}  // namespace

std::uint64_t estimateRenderBytes(const Scene& scene, bool aovs, std::uint64_t loaded_mesh_bytes) {
  std::uint64_t generated = 0;
  for (const SurfaceObject& object : scene.objects) generated += meshBytes(object);
  return Framebuffer::bytesNeeded(scene.image.width, scene.image.height, aovs) + generated +
         loaded_mesh_bytes + kPipelineWorkingSetBytes;
}

std::uint64_t defaultMemoryLimit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 4ull << 30;
  return std::uint64_t(pages) * std::uint64_t(page_size) / 2;
}

void checkRenderBudget(const Scene& scene, bool aovs, std::uint64_t limit_bytes,
                       std::uint64_t loaded_mesh_bytes) {
  const std::uint64_t needed = estimateRenderBytes(scene, aovs, loaded_mesh_bytes);
  if (needed > limit_bytes) {
    throw RenderBudgetError("the render would need about " + std::to_string(needed) + " bytes (" +
                            mebibytes(needed) + "), more than the memory limit of " +
                            std::to_string(limit_bytes) + " bytes (" + mebibytes(limit_bytes) +
                            "); raise it with --max-memory or shrink image, segments or meshes");
  }
}

}  // namespace ffraster
