# One GoogleTest binary for the unit and golden-image tests (tests beside their code in
# raster/, scene/, io/ and apps/, plus tests/*_test.cpp), registered with CTest.
include(GoogleTest)
file(GLOB FFRASTER_TEST_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/raster/*_test.cpp
  ${PROJECT_SOURCE_DIR}/scene/*_test.cpp
  ${PROJECT_SOURCE_DIR}/io/*_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ffraster_tests ${FFRASTER_TEST_SOURCES} oiio_module_environment.cpp)
ffraster_use_raster_targets(ffraster_tests)  # the per-target tests pin each of them
target_link_libraries(ffraster_tests PRIVATE ffraster_cli ffraster_io ffraster_scene OpenImageIO::OpenImageIO
  GTest::gtest GTest::gtest_main TBB::tbb)
target_compile_definitions(ffraster_tests PRIVATE
  FFRASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FFRASTER_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output")
gtest_discover_tests(ffraster_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)

if(FFRASTER_BUILD_ORACLE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/oracle/CMakeLists.txt)
  add_subdirectory(oracle)
endif()

# tests/bad_input_test.cpp runs the real tool.
target_compile_definitions(ffraster_tests PRIVATE FFRASTER_TOOL_PATH="$<TARGET_FILE:ffraster>")
add_dependencies(ffraster_tests ffraster ffraster_oiio)
target_compile_definitions(ffraster_tests PRIVATE FFRASTER_OIIO_MODULE_PATH="$<TARGET_FILE:ffraster_oiio>")
