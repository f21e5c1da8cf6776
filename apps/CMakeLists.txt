# The command-line tool: one file a subcommand, all calling the libraries. The helpers that
# only the tool needs (frame patterns and shards, progress, the memory budget, the diff
# verdict) are the static library ffraster_cli, which the tests link too.
add_library(ffraster_cli STATIC frame_sequence.cpp progress.cpp render_budget.cpp image_compare.cpp
  render_plan.cpp frame_stamp.cpp frame_pipeline.cpp option_text.cpp version_text.cpp)
target_include_directories(ffraster_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(ffraster_cli PUBLIC ffraster_io ffraster_scene CLI11::CLI11 PRIVATE PkgConfig::NETTLE)
ffraster_use_raster_targets(ffraster_cli)  # version_text.cpp reports the library's pick of SIMD target
# --version prints the project version.
set_source_files_properties(version_text.cpp PROPERTIES COMPILE_DEFINITIONS "FFRASTER_VERSION=\"${PROJECT_VERSION}\"")

file(GLOB FFRASTER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/ffraster_main.cpp)
add_executable(ffraster ${FFRASTER_APP_SOURCES})
target_link_libraries(ffraster PRIVATE ffraster_cli CLI11::CLI11 TBB::tbb)
# The tool lands at build/ffraster, as the README promises.
set_target_properties(ffraster PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Formats other than PNG and EXR come from the OpenImageIO module beside the tool.
add_dependencies(ffraster ffraster_oiio)
