cmake_minimum_required(VERSION 3.20)
project(ffraster VERSION 0.1.0 LANGUAGES CXX)

# ffraster: a deterministic CPU rasterizer reproducing OpenGL 2.1 fixed-function lighting.
# raster/ is the GL pipeline library (no file formats); scene/ is the scene model (scene files,
# geometry); io/ writes and reads image, AOV and mesh files; apps/ holds the thin command-line
# tool; tests/ the GoogleTest suite.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Before the subdirectories: their targets' install interface uses CMAKE_INSTALL_INCLUDEDIR.
include(GNUInstallDirs)

option(FFRASTER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FFRASTER_BUILD_ORACLE "Build the OpenGL (Mesa OSMesa) conformance oracle for the tests" ON)
option(FFRASTER_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# Determinism is a build setting: no FMA contraction, no fast-math, IEEE semantics everywhere.
# The FP flags are part of the interface on purpose: a user's translation unit that
# instantiates ffraster's inline header code must compile it the same way ffraster does.
add_library(ffraster_fp_flags INTERFACE)
target_compile_options(ffraster_fp_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off -fno-fast-math>)
# Warnings are ffraster's own business and are not passed on to users of the package.
add_compile_options("$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall;-Wextra>")

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(HWY REQUIRED)  # Google Highway (libhwy-dev): the SIMD kernels in raster/
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ffrasterSanitizers)  # FFRASTER_SANITIZE, and libFuzzer instrumentation for fuzz/
include(ffrasterFindOpenImageIO)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(raster)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(apps)
if(FFRASTER_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(FFRASTER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Install: library, headers, tool and a CMake package for find_package(ffraster).
include(CMakePackageConfigHelpers)
install(TARGETS ffraster_raster ffraster_scene ffraster_io ffraster_fp_flags EXPORT ffrasterTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffraster)
install(TARGETS ffraster RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY raster scene io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffraster
        FILES_MATCHING PATTERN "*.h" PATTERN "*_test_util.h" EXCLUDE)
install(EXPORT ffrasterTargets NAMESPACE ffraster:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffraster)
configure_package_config_file(cmake/ffrasterConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ffrasterConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffraster)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ffrasterConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ffrasterConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ffrasterConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffraster)
add_subdirectory(bench)  # benchmark harness; needs the oracle (FFRASTER_BUILD_ORACLE), see bench/CMakeLists.txt
