// The test binary lives in build/tests/, not next to the OpenImageIO module (build/): point
// the loader (io/oiio_loader.h) at the module just built, unless the caller chose another.
#include <cstdlib>

namespace {

const bool kModulePathSet = [] {
  ::setenv("FFRASTER_OIIO_MODULE", FFRASTER_OIIO_MODULE_PATH, 0);
  return true;
}();

}  // namespace
