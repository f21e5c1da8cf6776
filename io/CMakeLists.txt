# File formats: the beauty image, the AOV OpenEXR file, the PLY mesh and model files (Assimp),
# all written through the one atomic file writer (file_writer.h). Everything that knows a
# file format lives here; scene/ is the scene model and its geometry.
file(GLOB FFRASTER_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FFRASTER_IO_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ffraster_io STATIC ${FFRASTER_IO_SOURCES})
target_link_libraries(ffraster_io PUBLIC ffraster_scene
  PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::LIBDEFLATE PNG::PNG JPEG::JPEG ZLIB::ZLIB TBB::tbb ${CMAKE_DL_LIBS})
# Where the loader looks for the OpenImageIO module once installed (io/oiio_loader.h).
target_compile_definitions(ffraster_io PRIVATE
  FFRASTER_INSTALL_LIBDIR="${CMAKE_INSTALL_FULL_LIBDIR}" FFRASTER_RELATIVE_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

# Every use of OpenImageIO, in a module opened with dlopen only when a format other than
# PNG is written or read: Debian's OpenImageIO maps ~260 libraries, which cost ~0.45 s at
# start-up. Built next to the tool (build/), installed in the libdir.
add_library(ffraster_oiio MODULE oiio/oiio_module.cpp srgb_decode.cpp)
target_include_directories(ffraster_oiio PRIVATE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(ffraster_oiio PRIVATE glm::glm ffraster_fp_flags OpenImageIO::OpenImageIO)
set_target_properties(ffraster_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden)
# Model files (io/mesh_file.cpp) through Debian's libassimp-dev: its headers at build time,
# the library opened with dlopen by its soname when a model file is read (not linked, so
# that runs reading no model do not pay its loading).
find_package(assimp REQUIRED)
target_include_directories(ffraster_io PRIVATE $<TARGET_PROPERTY:assimp::assimp,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(ffraster_io PRIVATE FFRASTER_ASSIMP_LIBRARY="$<TARGET_SONAME_FILE_NAME:assimp::assimp>")
