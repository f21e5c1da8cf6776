add_executable(ffraster ffraster_main.cpp)
target_link_libraries(ffraster PRIVATE ffraster_scene CLI11::CLI11 TBB::tbb)
# The tool lands at build/ffraster, as the README promises.
set_target_properties(ffraster PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
