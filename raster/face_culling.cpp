// Face culling before lighting (GL 2.1 section 3.5.1): see face_culling.h for the contract.
#include <raster/face_culling.h>

#include <raster/cpu_dispatch.h>
#include <raster/face_culling_simd.h>

#include <algorithm>

namespace ffraster {

bool triangleMayProduceFragments(const SetupContext& context, const CullVertex& a,
                                 const CullVertex& b, const CullVertex& c) {
  const std::uint32_t any = a.flags() | b.flags() | c.flags();
  if ((any & kClipMaskBits) != 0) return (a.flags() & b.flags() & c.flags() & kClipMaskBits) == 0;
  if (any & kSnapInvalid) return false;  // setup rejects a position that is not a number
  return triangleSurvives(context, snappedPosition(a), snappedPosition(b), snappedPosition(c));
}

namespace {

// Inlined std::fma calls of toWindow: FMA instructions in the "fma" clone, libm's fmaf in
// the default one (same bits).
FFRASTER_FMA_CLONES
void cullVerticesScalar(const glm::vec4* clip, std::size_t count, const Viewport& viewport,
                        CullVertex* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t mask = computeClipMask(clip[k]);
    out[k] = makeCullVertex(mask, mask == 0 ? viewport.toWindow(clip[k]) : glm::vec4(0.0f));
  }
}

// The slots of triangle t's three vertices.
void slotsAt(const CullInput& input, std::size_t t, std::size_t (&slots)[3]) {
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t index = input.indices[3 * t + std::size_t(k)];
    slots[k] = vertexSlot(input.block_slot, input.block_bits, input.contiguous_base, index);
  }
}

bool survivesWithSlots(const SetupContext& context, const CullInput& input, const std::size_t (&slots)[3]) {
  return triangleMayProduceFragments(context, input.vertices[slots[0]], input.vertices[slots[1]],
                                     input.vertices[slots[2]]);
}

}  // namespace

namespace culling_detail {
bool survivesAt(const SetupContext& context, const CullInput& input, std::size_t t) {
  std::size_t slots[3];
  slotsAt(input, t, slots);
  return survivesWithSlots(context, input, slots);
}
}  // namespace culling_detail

void cullVertices(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out) {
  const std::size_t k = culling_detail::cullVerticesSimd(clip, count, viewport, out);
  cullVerticesScalar(clip + k, count - k, viewport, out + k);
}

namespace culling_detail {
void cullTrianglesPortable(const SetupContext& context, const CullInput& input, std::size_t first,
                           std::size_t end, std::vector<std::uint32_t>& survivors) {
  for (std::size_t t = first; t < end; ++t) {
    std::size_t slots[3];  // looked up once: for the decision and the marks
    slotsAt(input, t, slots);
    if (!survivesWithSlots(context, input, slots)) continue;
    survivors.push_back(std::uint32_t(t));
    if (!input.needed) continue;
    for (std::size_t slot : slots) markVertexNeeded(input.needed, slot);
  }
}
}  // namespace culling_detail

void cullTriangles(const SetupContext& context, const CullInput& input, std::size_t first,
                   std::size_t end, std::vector<std::uint32_t>& survivors) {
  const std::size_t decided = culling_detail::cullTrianglesSimd(context, input, first, end, survivors);
  culling_detail::cullTrianglesPortable(context, input, decided, end, survivors);
}

}  // namespace ffraster
