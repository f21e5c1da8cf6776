# The core's GoogleTest subset (FFRASTER_CORE_ONLY builds): every test file of raster/,
# scene/ and tests/ that needs neither a file format (io/, OpenImageIO), nor the tool's
# helpers (apps/), nor the tool itself. Picked by what the file includes, so a new test of
# the pipeline joins the subset without being listed here. One binary, ffraster_core_tests,
# which .ci/steps/40-arm64.sh runs under qemu-aarch64.
include(GoogleTest)
file(GLOB FFRASTER_CANDIDATE_TESTS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/raster/*_test.cpp
  ${PROJECT_SOURCE_DIR}/scene/*_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
set(FFRASTER_CORE_TEST_SOURCES)
foreach(source IN LISTS FFRASTER_CANDIDATE_TESTS)
  file(STRINGS ${source} needs_more REGEX "#include <(io|apps|OpenImageIO)/|FFRASTER_(TOOL_PATH|TEST_OUTPUT_DIR)")
  if(NOT needs_more)
    list(APPEND FFRASTER_CORE_TEST_SOURCES ${source})
  endif()
endforeach()
add_executable(ffraster_core_tests ${FFRASTER_CORE_TEST_SOURCES})
ffraster_use_raster_targets(ffraster_core_tests)
target_link_libraries(ffraster_core_tests PRIVATE ffraster_scene GTest::gtest GTest::gtest_main TBB::tbb)
target_compile_definitions(ffraster_core_tests PRIVATE FFRASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME ffraster_core_tests COMMAND ffraster_core_tests)
