# Benchmark: ffraster against Mesa llvmpipe on bench/*.json (test-only: links the oracle's
# OSMesa context). Regenerate the documented table with
#   build/bench/ffraster_bench --write docs/performance.md
#
# The culling kernel alone, on request only (not part of `all`, so CI does not build it):
#   cmake --build build --target ffraster_cull_bench && build/bench/ffraster_cull_bench 25
add_executable(ffraster_cull_bench EXCLUDE_FROM_ALL cull_bench.cpp)
ffraster_use_raster_targets(ffraster_cull_bench)
target_link_libraries(ffraster_cull_bench PRIVATE ffraster_raster)

# Only with the oracle (FFRASTER_BUILD_TESTS and FFRASTER_BUILD_ORACLE): it links Mesa.
if(NOT TARGET ffraster_gl_oracle)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)
add_executable(ffraster_bench bench_main.cpp gl_bench.cpp)
target_include_directories(ffraster_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ffraster_bench PRIVATE ffraster_gl_oracle ffraster_io ffraster_scene TBB::tbb
  PkgConfig::OSMESA PkgConfig::GLU ffraster_fp_flags)
target_compile_definitions(ffraster_bench PRIVATE FFRASTER_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Depth and normals against Intel Embree 3 (Debian's libembree-dev), when it is installed:
#   build/bench/ffraster_embree_bench [SCENE.json ...] [--frames N] [--threads N]
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(ffraster_embree_bench embree_bench.cpp)
  target_link_libraries(ffraster_embree_bench PRIVATE ffraster_scene embree TBB::tbb ffraster_fp_flags)
  target_compile_definitions(ffraster_embree_bench PRIVATE FFRASTER_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
