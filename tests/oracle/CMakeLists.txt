# The OpenGL conformance oracle (test-only: the product never links Mesa).
#   ffraster_gl_oracle          OSMesa/llvmpipe context, the fixed-function GL reading of a
#                               scene, and the image comparison
#   ffraster_conformance_tests  GoogleTest: every scene of tests/conformance/ and the fill
#                               rule, ffraster against OpenGL
#   ffraster_conformance_report regenerates docs/conformance.md:
#       build/tests/oracle/ffraster_conformance_report --write docs/conformance.md
# Needs Debian's libosmesa6-dev and libglu1-mesa-dev (pkg-config modules osmesa, glu).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)

add_library(ffraster_gl_oracle STATIC gl_context.cpp gl_oracle.cpp compare.cpp)
# Only ffraster's headers (Scene, Mesh) are used here, never its code: the oracle's reading
# of a scene must stay independent of ffraster's.
target_include_directories(ffraster_gl_oracle PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ffraster_gl_oracle PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(ffraster_gl_oracle PUBLIC glm::glm PRIVATE PkgConfig::OSMESA PkgConfig::GLU
  ffraster_fp_flags)

add_library(ffraster_conformance_suite STATIC conformance_suite.cpp)
target_link_libraries(ffraster_conformance_suite PUBLIC ffraster_gl_oracle ffraster_io ffraster_scene
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)

set(FFRASTER_CONFORMANCE_DEFINITIONS
  FFRASTER_CONFORMANCE_DIR="${PROJECT_SOURCE_DIR}/tests/conformance"
  FFRASTER_CONFORMANCE_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output/conformance")

add_executable(ffraster_conformance_tests conformance_test.cpp color_material_test.cpp
  texture_draw_oracle_test.cpp)
target_link_libraries(ffraster_conformance_tests PRIVATE ffraster_conformance_suite
  GTest::gtest GTest::gtest_main)
target_compile_definitions(ffraster_conformance_tests PRIVATE ${FFRASTER_CONFORMANCE_DEFINITIONS})
gtest_discover_tests(ffraster_conformance_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  DISCOVERY_TIMEOUT 60)

add_executable(ffraster_conformance_report report_main.cpp)
target_link_libraries(ffraster_conformance_report PRIVATE ffraster_conformance_suite)
target_compile_definitions(ffraster_conformance_report PRIVATE ${FFRASTER_CONFORMANCE_DEFINITIONS})

# ffraster's texture sampler and texture environment against llvmpipe's, pixel for pixel.
add_executable(ffraster_texture_oracle_tests texture_sampler_oracle_test.cpp)
target_link_libraries(ffraster_texture_oracle_tests PRIVATE ffraster_gl_oracle ffraster_raster
  PkgConfig::OSMESA ffraster_fp_flags GTest::gtest GTest::gtest_main)
gtest_discover_tests(ffraster_texture_oracle_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
  DISCOVERY_TIMEOUT 60)
