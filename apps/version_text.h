// Version text: what `ffraster --version` prints.
//
// Contract: the first line is "ffraster " and the project version CMake gives
// (project(ffraster VERSION ...)); the second names the Highway target the CPU dispatch
// chooses on this machine (the best target both compiled in and supported by the CPU) and
// whether the SIMD kernels run on it or decline to the portable path (raster/simd_kernels.h).
// The bytes rendered do not depend on it; speed does.
#ifndef FFRASTER_APPS_VERSION_TEXT_H
#define FFRASTER_APPS_VERSION_TEXT_H

#include <string>

namespace ffraster {

std::string versionText();

}  // namespace ffraster

#endif  // FFRASTER_APPS_VERSION_TEXT_H
