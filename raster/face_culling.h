// Face culling before lighting: GL 2.1 section 3.5.1 (facing and culling) and the part of
// polygon rasterization that decides whether a triangle covers any sample, evaluated on
// snapped window positions only, so that the pipeline lights and sets up only triangles
// that can produce fragments.
//
// Contract: cullTriangles reads triangles [first, end) of an index list, looks their
// vertices up through a block-slot table (vertex i lives at
// block_slot[i >> block_bits] * 2^block_bits + (i & (2^block_bits - 1)), or at
// i - contiguous_base when the blocks are one run) in CullVertex records, and appends to `survivors`, in primitive order, every triangle that is
//   - inside the frustum and accepted by triangleSurvives (triangle_setup.h: non-zero
//     area, not culled, covers a sample or has bounds of more than 16 samples), or
//   - partly outside the frustum but not wholly outside one clip plane (to be clipped);
// with CullInput::needed, it also marks there the slots of every survivor's vertices.
// The result does not depend on the code path: the SIMD kernel (one Highway kernel, four
// to sixteen triangles at a time by target) tests in exact 32-bit integer arithmetic where
// the triangle is small enough for it (both extents below 2^14 in 1/256 pixel), and hands
// every other triangle to the scalar test.
#ifndef FFRASTER_RASTER_FACE_CULLING_H
#define FFRASTER_RASTER_FACE_CULLING_H

#include <raster/raster_vertex.h>
#include <raster/triangle_setup.h>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ffraster {

// What culling reads of a vertex, in 8 bytes: its snapped window position (snapWindow;
// it fits 32 bits inside the frustum), or, for a vertex outside the frustum or whose
// window position is not a number (w = 0), kFlagged + its flags in x: the clip mask, and
// kSnapInvalid for the latter.
inline constexpr std::uint32_t kClipMaskBits = (1u << clip_plane::kCount) - 1;
inline constexpr std::uint32_t kSnapInvalid = 1u << clip_plane::kCount;
inline constexpr std::int32_t kFlagged = INT32_MIN;  // snapped positions are above -2^30

struct CullVertex {
  std::int32_t x = 0, y = 0;
  bool flagged() const { return x < kFlagged + 256; }
  std::uint32_t flags() const { return flagged() ? std::uint32_t(x - kFlagged) : 0u; }
};

inline CullVertex makeCullVertex(std::uint32_t clip_mask, const glm::vec4& window) {
  if (clip_mask != 0) return {kFlagged + std::int32_t(clip_mask), 0};
  const SnappedPosition p = snapWindow(window);
  if (p.x == triangle_detail::kInvalidFixed || p.y == triangle_detail::kInvalidFixed) {
    return {kFlagged + std::int32_t(kSnapInvalid), 0};
  }
  return {std::int32_t(p.x), std::int32_t(p.y)};
}

inline SnappedPosition snappedPosition(const CullVertex& v) { return {v.x, v.y}; }

// makeCullVertex(computeClipMask(clip[k]), viewport.toWindow(clip[k])) for count vertices
// (a vector at a time in the SIMD kernel, raster/face_culling_simd.h, with the same
// operations per lane).
void cullVertices(const glm::vec4* clip, std::size_t count, const Viewport& viewport, CullVertex* out);

struct CullInput {
  const std::uint32_t* indices = nullptr;     // three per triangle
  const std::uint32_t* block_slot = nullptr;  // per vertex block: its slot
  int block_bits = 0;
  const CullVertex* vertices = nullptr;       // by slot
  // When the referenced blocks are one run numbered in order (block_slot[b] == b -
  // first for every b referenced), first * 2^block_bits; -1 otherwise. Then vertex i
  // lives at slot i - contiguous_base, and the lookups skip the table.
  std::int64_t contiguous_base = -1;
  // When set, by slot: every survivor's three vertices get 1 here (markVertexNeeded).
  std::uint8_t* needed = nullptr;
};

// needed[slot] = 1, as a relaxed atomic store: chunks culled in parallel share vertices, and
// the union of the marks does not depend on the order.
inline void markVertexNeeded(std::uint8_t* needed, std::size_t slot) {
  __atomic_store_n(&needed[slot], std::uint8_t(1), __ATOMIC_RELAXED);
}

// Where vertex `index` lives in arrays stored by slot, blocks of 2^block_bits vertices.
inline std::size_t vertexSlot(const std::uint32_t* block_slot, int block_bits, std::uint32_t index) {
  return (std::size_t(block_slot[index >> block_bits]) << block_bits) + (index & ((1u << block_bits) - 1));
}
// The same, knowing CullInput::contiguous_base (the same slot when it is not -1).
inline std::size_t vertexSlot(const std::uint32_t* block_slot, int block_bits, std::int64_t contiguous_base,
                              std::uint32_t index) {
  return contiguous_base >= 0 ? std::size_t(std::int64_t(index) - contiguous_base)
                              : vertexSlot(block_slot, block_bits, index);
}

// (With input.needed, also marks the survivors' vertices there.)
void cullTriangles(const SetupContext& context, const CullInput& input, std::size_t first,
                   std::size_t end, std::vector<std::uint32_t>& survivors);

namespace culling_detail {
// Triangle t's decision: triangleMayProduceFragments of its three vertices.
bool survivesAt(const SetupContext& context, const CullInput& input, std::size_t t);
// cullTriangles on the portable path alone (one triangle at a time), the reference the
// tests hold the SIMD kernel (raster/face_culling_simd.h) to on every target.
void cullTrianglesPortable(const SetupContext& context, const CullInput& input, std::size_t first,
                           std::size_t end, std::vector<std::uint32_t>& survivors);
}  // namespace culling_detail

// The scalar decision for one triangle (what every path must agree with).
bool triangleMayProduceFragments(const SetupContext& context, const CullVertex& a,
                                 const CullVertex& b, const CullVertex& c);

}  // namespace ffraster

#endif  // FFRASTER_RASTER_FACE_CULLING_H
