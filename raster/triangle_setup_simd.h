// Triangle set-up's SIMD kernel (raster/triangle_setup_simd.cpp), for
// raster/triangle_setup.cpp.
//
// Contract: setupTrianglesSimd sets up eight triangles of any interpolation layout (smooth
// or flat, one- or two-sided colours, with or without the secondary colour and the AOV
// planes), given as setupTriangles takes them with the provoking vertex last, exactly as
// setupTriangle sets up each, bit for bit, on the best SIMD target this CPU runs
// (raster/simd_kernels.h): the integer half (validity, area, facing, culling, vertex
// order, bounds, edge functions, the int32 flag) in 64-bit lanes, the planes (z, 1 / w,
// and varying / w four varyings at a time) in float lanes. Bit k of *accepted is
// setupTriangle's return value for triangle k, and *out[k] (with its extras, which the
// caller points to where the layout needs them) is filled where it is set. It returns false and writes nothing where the CPU has no SIMD kernel
// target; the caller then runs the portable code.
#ifndef FFRASTER_RASTER_TRIANGLE_SETUP_SIMD_H
#define FFRASTER_RASTER_TRIANGLE_SETUP_SIMD_H

#include <raster/triangle_setup.h>

namespace ffraster::triangle_detail {

inline constexpr int kSetupGroup = 8;  // triangles per setupTrianglesSimd call

bool setupTrianglesSimd(const SetupContext& context, const SetupInput* in, TriangleSetup* const* out,
                        unsigned* accepted);

}  // namespace ffraster::triangle_detail

#endif  // FFRASTER_RASTER_TRIANGLE_SETUP_SIMD_H
