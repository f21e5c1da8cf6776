# The command-line tool: one file a subcommand, all calling the library.
file(GLOB FFRASTER_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ffraster ${FFRASTER_APP_SOURCES})
target_link_libraries(ffraster PRIVATE ffraster_scene CLI11::CLI11 TBB::tbb)
# The tool lands at build/ffraster, as the README promises.
set_target_properties(ffraster PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
