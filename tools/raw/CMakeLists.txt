# ffraster_render_raw: a scene's pixels as raw bytes, from the core alone (render_raw.cpp).
# Built in every configuration; with the image library (not FFRASTER_CORE_ONLY) it can also
# decode an image file's pixels (--image), and with Highway found it reports Highway's
# pick of SIMD target for the CPU it runs on.
add_executable(ffraster_render_raw render_raw.cpp)
target_link_libraries(ffraster_render_raw PRIVATE ffraster_scene)
if(FFRASTER_CORE_ONLY)
  target_compile_definitions(ffraster_render_raw PRIVATE FFRASTER_RAW_HAVE_IO=0)
else()
  target_link_libraries(ffraster_render_raw PRIVATE ffraster_io)
  target_compile_definitions(ffraster_render_raw PRIVATE FFRASTER_RAW_HAVE_IO=1)
endif()
find_package(hwy QUIET)
if(TARGET hwy::hwy)
  target_link_libraries(ffraster_render_raw PRIVATE hwy::hwy)
  ffraster_use_raster_targets(ffraster_render_raw)  # it reports the library's pick of target
  target_compile_definitions(ffraster_render_raw PRIVATE FFRASTER_RAW_HAVE_HWY=1)
endif()
