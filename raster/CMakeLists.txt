# The GL pipeline: one stage a file. Depends only on GLM, TBB and Highway, never on a file
# format.
file(GLOB FFRASTER_RASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER FFRASTER_RASTER_SOURCES EXCLUDE REGEX "_test\\.cpp$")
add_library(ffraster_raster STATIC ${FFRASTER_RASTER_SOURCES})
target_include_directories(ffraster_raster PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ffraster>)
target_link_libraries(ffraster_raster PUBLIC glm::glm ffraster_fp_flags hwy::hwy PRIVATE TBB::tbb)
# Highway targets never used (no fused multiply-add: raster/simd_kernels.h), so never built.
# PRIVATE: it sets which targets this library's dispatch tables hold, not a consumer's. The
# project's own units that name those targets (the per-target tests and benches, which pin
# Highway's dispatch to each of them) use the same set through ffraster_use_raster_targets().
set(FFRASTER_HWY_DISABLED_TARGETS "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4)" CACHE INTERNAL "")
target_compile_definitions(ffraster_raster PRIVATE "${FFRASTER_HWY_DISABLED_TARGETS}")
function(ffraster_use_raster_targets target)
  target_compile_definitions(${target} PRIVATE "${FFRASTER_HWY_DISABLED_TARGETS}")
endfunction()
target_compile_definitions(ffraster_raster PUBLIC GLM_ENABLE_EXPERIMENTAL)

# Only the portable code paths (no FMA clones, no SIMD kernel: Highway's static target
# only, which takes the portable path): same bytes, slower. The
# determinism matrix builds it to prove the portable paths agree on an FMA/AVX2 machine.
option(FFRASTER_PORTABLE "Build without CPU-dispatched FMA/AVX2 code paths" OFF)
if(FFRASTER_PORTABLE)
  target_compile_definitions(ffraster_raster PRIVATE FFRASTER_NO_CPU_DISPATCH PUBLIC HWY_COMPILE_ONLY_STATIC)
endif()
