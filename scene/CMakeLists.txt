# Geometry of the tutorial, scene files and image files: everything that knows a format.
file(GLOB FFRASTER_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FFRASTER_SCENE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ffraster_scene STATIC ${FFRASTER_SCENE_SOURCES})
target_link_libraries(ffraster_scene PUBLIC ffraster_raster nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXR TBB::tbb)
