# The scene model: scene files, the tutorial's geometry, matrices, lights and state. No file
# format but the scene JSON; images, AOVs and meshes are io/.
file(GLOB FFRASTER_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FFRASTER_SCENE_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ffraster_scene STATIC ${FFRASTER_SCENE_SOURCES})
target_link_libraries(ffraster_scene PUBLIC ffraster_raster nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)

# The default scene is reference/default_scene.json, embedded at build time so the file
# and the tool can never disagree.
file(READ ${PROJECT_SOURCE_DIR}/reference/default_scene.json FFRASTER_DEFAULT_SCENE_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/default_scene_json.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/scene/default_scene_json.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/reference/default_scene.json)
target_include_directories(ffraster_scene PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
