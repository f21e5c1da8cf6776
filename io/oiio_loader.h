// Opens the OpenImageIO module (io/oiio_module.h) the first time a format other than PNG
// is written or read.
//
// Contract: oiioModule() looks for libffraster_oiio.so, in order: the file named by the
// environment variable FFRASTER_OIIO_MODULE; the directory of the running executable
// (/proc/self/exe); <that directory>/../<libdir>; the install libdir. The first that opens
// and has the expected ABI version is kept for the process. When none does, it throws
// ImageFileError naming the places tried and dlopen's reason.
#ifndef FFRASTER_IO_OIIO_LOADER_H
#define FFRASTER_IO_OIIO_LOADER_H

#include <io/oiio_module.h>

namespace ffraster {

const OiioModule& oiioModule();

}  // namespace ffraster

#endif  // FFRASTER_IO_OIIO_LOADER_H
