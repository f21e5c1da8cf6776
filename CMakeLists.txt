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
# The core alone: raster/, scene/, the raw-pixel driver (tools/raw) and, with the tests, the
# core's own GoogleTest subset. Needs only GLM, oneTBB and nlohmann-json, so it cross-compiles
# for any CPU Debian has those for (.ci/steps/40-arm64.sh builds it for aarch64).
option(FFRASTER_CORE_ONLY "Build only the core libraries, the raw-pixel driver and the core tests" OFF)

# Determinism is a build setting: no FMA contraction, no fast-math, IEEE semantics everywhere.
# The FP flags are part of the interface on purpose: a user's translation unit that
# instantiates ffraster's inline header code must compile it the same way ffraster does.
add_library(ffraster_fp_flags INTERFACE)
target_compile_options(ffraster_fp_flags INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off -fno-fast-math>)
# Warnings are ffraster's own business and are not passed on to users of the package.
add_compile_options("$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall;-Wextra>")

# The Python module (python/): pybind11 from Debian, built for Debian's own /usr/bin/python3
# (the one with python3-numpy and python3-pytest; a `python3` earlier on PATH may be another
# build). On by default when pybind11 is found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
# Off in sanitizer builds: an ASan-instrumented extension cannot be loaded by Debian's
# uninstrumented python3 (ASan's runtime must come first), so its tests could only abort.
if(pybind11_FOUND AND NOT FFRASTER_SANITIZE)
  set(FFRASTER_PYTHON_DEFAULT ON)
else()
  set(FFRASTER_PYTHON_DEFAULT OFF)
endif()
option(FFRASTER_BUILD_PYTHON "Build the Python module ffraster (python/; needs pybind11)" ${FFRASTER_PYTHON_DEFAULT})
if(FFRASTER_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "FFRASTER_BUILD_PYTHON needs pybind11-dev, python3-pybind11 and python3-dev")
  endif()
  # The static libraries go into the module's shared object. Without semantic interposition
  # -fPIC code calls and reads its own symbols directly, as -fPIE code does, so the tool
  # does not slow down.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options("$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>")
endif()

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(HWY REQUIRED)  # Google Highway (libhwy-dev): the SIMD kernels in raster/
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ffrasterSanitizers)  # FFRASTER_SANITIZE, and libFuzzer instrumentation for fuzz/
find_package(nlohmann_json REQUIRED)
if(NOT FFRASTER_CORE_ONLY)
  include(ffrasterFindOpenImageIO)
  find_package(OpenEXR REQUIRED)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)  # texture images (io/texture_file.h): libjpeg-turbo
  find_package(ZLIB REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)  # SHA-256 of the frame stamps (apps/frame_stamp.h)
  pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # the EXR writer's deflate (io/exr_file.h)
endif()

add_subdirectory(raster)
add_subdirectory(scene)
add_subdirectory(tools/raw)
if(FFRASTER_CORE_ONLY)
  if(FFRASTER_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests/core)
  endif()
  return()  # no io/, apps/, bench/, fuzzers nor install rules
endif()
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
if(FFRASTER_BUILD_PYTHON)
  add_subdirectory(python)  # after enable_testing: it registers the pytest suite with CTest
endif()

# Install: library, headers, tool and a CMake package for find_package(ffraster).
include(CMakePackageConfigHelpers)
install(TARGETS ffraster_raster ffraster_scene ffraster_io ffraster_fp_flags EXPORT ffrasterTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffraster)
install(TARGETS ffraster RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ffraster_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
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
