// Vertex lanes: eight vertices at a time, the structure-of-arrays blocks the vertex
// stage's AVX2 + FMA path passes between its parts (transform, lighting, output).
//
// Contract: a block holds the values of eight consecutive vertices, one array of eight
// floats per component, lane k being vertex k. The eight-lane functions that read and
// write these blocks (VertexTransform::transformLanes, VertexLighting::lightLanes,
// detPowfLanes) perform per lane exactly the IEEE operations of the scalar code, in the
// same order (std::fma as vfmadd, nothing else fused), so every lane has the scalar bits.
// They exist only when FFRASTER_HAVE_AVX2_VERTEX is 1 and may be called only when
// vertexLanesAvailable() says the CPU has AVX2 and FMA; otherwise the scalar code runs.
// The block layouts do not depend on the build flags (headers are shared with scene/).
#ifndef FFRASTER_RASTER_VERTEX_LANES_H
#define FFRASTER_RASTER_VERTEX_LANES_H

#include <raster/cpu_dispatch.h>

// Same condition as the rasterizer's AVX2 loop (x86-64 GCC/Clang, not FFRASTER_PORTABLE).
#define FFRASTER_HAVE_AVX2_VERTEX FFRASTER_HAVE_AVX2_RASTER

#if FFRASTER_HAVE_AVX2_VERTEX
#include <immintrin.h>
#define FFRASTER_LANES_TARGET __attribute__((target("avx2,fma")))
#endif

namespace ffraster {

inline constexpr int kVertexLanes = 8;
// The eight-lane functions that take several groups of lanes take at most this many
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
};

// The lit colours of one face for eight vertices (rgba each).
struct FaceColorLanes {
  LaneBlock<4> primary;
  LaneBlock<4> secondary;
};

// True when this build has the eight-lane path and the CPU runs it (checked once).
bool vertexLanesAvailable();

}  // namespace ffraster

#endif  // FFRASTER_RASTER_VERTEX_LANES_H
