// The tables of detPowf's fast path (raster-internal), shared by the scalar fast path
// (det_math_pow.cpp) and the Highway lanes (det_math_pow_lanes.h).
//
// Contract: detPowTables() builds them once (thread-safe) from the reference routines:
// inverse[j] ~ 1 / (1 + (j + 0.5) / 256) with 16 significant bits, minus_log2_inverse[j] =
// -log2(inverse[j]), exp2_fraction[j] = 2^(j / 256).
#ifndef FFRASTER_RASTER_DET_MATH_POW_TABLES_H
#define FFRASTER_RASTER_DET_MATH_POW_TABLES_H

namespace ffraster {

struct DetPowTables {
  double inverse[256];
  double minus_log2_inverse[256];
  double exp2_fraction[256];
};
const DetPowTables& detPowTables();

}  // namespace ffraster

#endif  // FFRASTER_RASTER_DET_MATH_POW_TABLES_H
