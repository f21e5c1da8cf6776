// Vertex lanes: eight vertices at a time, the structure-of-arrays blocks the vertex
// stage's SIMD path passes between its parts (transform, lighting, output).
//
// Contract: a block holds the values of eight consecutive vertices, one array of eight
// floats per component, lane k being vertex k. The Highway kernels that read and write
// these blocks (VertexTransform::transformLanes, VertexLighting::lightLanes, detPowfLanes,
// the vertex stage's output) perform per lane exactly the IEEE operations of the scalar
// code, in the same order (std::fma as MulAdd, nothing else fused), so every lane has the
// scalar bits. A target's vector holds four to eight of a block's lanes (NEON four, AVX2
// eight). They may be called only when vertexLanesAvailable() says the best Highway target
// of this CPU has these kernels (raster/simd_kernels.h: a target with a fused MulAdd);
// otherwise the scalar code runs. The block layouts do not depend on the build flags or the
// target (headers are shared with scene/).
#ifndef FFRASTER_RASTER_VERTEX_LANES_H
#define FFRASTER_RASTER_VERTEX_LANES_H

// Inside a lane kernel's per-target code (Highway): whether this target runs the AVX2
// build of the kernel instead of its own. Blocks of eight lanes fill an AVX2 vector, so
// AVX-512 adds nothing but moves the kernels' many mask operations into mask registers,
// which on the development CPU (AMD Zen 4) made the lighting and pow lanes 40-70 % slower
// (perf samples, 1M vertices). Same operations, same bits; AVX2 must be compiled before
// (foreach_target.h's order, unless it is the static target).
#define FFRASTER_VERTEX_LANES_VIA_AVX2                                                     \
  ((HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL) && (HWY_TARGETS & HWY_AVX2) != 0 && \
   HWY_STATIC_TARGET != HWY_AVX2)

namespace ffraster {

inline constexpr int kVertexLanes = 8;
// The lane functions that take several groups of lanes take at most this many
// (64 vertices: a run of the pipeline's vertex stage).
inline constexpr int kMaxLaneGroups = 8;

// One float per lane for each component.
template <int Components>
struct alignas(32) LaneBlock {
  float c[Components][kVertexLanes];
};

// What the transform gives the lighting and the output for eight vertices.
struct VertexLanes {
  LaneBlock<4> clip;
  LaneBlock<3> eye_position;
  LaneBlock<3> eye_normal;  // after normalize / rescale, as lighting uses it
  LaneBlock<4> color;       // the vertex colour, when colour material reads it (else unset)
};

// The lit colours of one face for eight vertices (rgba each).
struct FaceColorLanes {
  LaneBlock<4> primary;
  LaneBlock<4> secondary;
};

// True when the Highway target chosen for this CPU has the lane kernels (asked at each
// call: a test may pin the target).
bool vertexLanesAvailable();

}  // namespace ffraster

#endif  // FFRASTER_RASTER_VERTEX_LANES_H
