// Test helper: bitwise equality of two framebuffer planes (raster/framebuffer.h's
// Plane<T>), the comparison behind every "same bytes" test: floats are compared as bits,
// so -0 and 0, or two NaNs with different payloads, differ.
#ifndef FFRASTER_RASTER_PLANE_TEST_UTIL_H
#define FFRASTER_RASTER_PLANE_TEST_UTIL_H

#include <raster/framebuffer.h>

#include <cstring>

namespace ffraster {

template <typename T>
bool sameBytes(const Plane<T>& a, const Plane<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_PLANE_TEST_UTIL_H
