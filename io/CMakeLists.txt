# File formats: the beauty image, the AOV OpenEXR file and the PLY mesh, all written through
# the one atomic file writer (file_writer.h). Everything that knows a file format lives
# here; scene/ is the scene model and its geometry.
file(GLOB FFRASTER_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FFRASTER_IO_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ffraster_io STATIC ${FFRASTER_IO_SOURCES})
target_link_libraries(ffraster_io PUBLIC ffraster_scene
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB TBB::tbb)
