# The Python module `ffraster` (docs/python.md): a pure-Python package python/ffraster/ over
# two pybind11 extensions, laid out in build/python/ffraster/ so that PYTHONPATH=build/python
# imports it straight from the build tree:
#   _core  scenes, cameras and rendering; links only ffraster_scene (no image library), so
#          `import ffraster` maps neither OpenImageIO nor OpenEXR;
#   _io    the tool's writers (io/), imported the first time a result is written to a file.
set(FFRASTER_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ffraster)

pybind11_add_module(ffraster_python_core MODULE NO_EXTRAS
  module.cpp scene_bindings.cpp render_bindings.cpp render_frame.cpp prepared_renderer.cpp)
target_link_libraries(ffraster_python_core PRIVATE ffraster_scene ffraster_fp_flags TBB::tbb)

pybind11_add_module(ffraster_python_io MODULE NO_EXTRAS io_module.cpp render_frame.cpp)
target_link_libraries(ffraster_python_io PRIVATE ffraster_io ffraster_scene ffraster_fp_flags TBB::tbb)

foreach(target ffraster_python_core ffraster_python_io)
  string(REPLACE "ffraster_python" "" module_name ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${module_name}
                        LIBRARY_OUTPUT_DIRECTORY ${FFRASTER_PYTHON_PACKAGE_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()

# The pure-Python part, copied beside the extensions (configure_file re-copies on change).
file(GLOB FFRASTER_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ffraster/*.py)
foreach(source ${FFRASTER_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${FFRASTER_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# `cmake --install build --prefix P` puts the package where Debian's python3 looks for
# P's packages: P/lib/python3.X/dist-packages (on sys.path by itself for P = /usr/local).
set(FFRASTER_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package, relative to the prefix")
install(TARGETS ffraster_python_core ffraster_python_io
        LIBRARY DESTINATION ${FFRASTER_PYTHON_INSTALL_DIR}/ffraster)
install(FILES ${FFRASTER_PYTHON_SOURCES} DESTINATION ${FFRASTER_PYTHON_INSTALL_DIR}/ffraster)

if(FFRASTER_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FFRASTER_BUILD_DIR=${PROJECT_BINARY_DIR};FFRASTER_TOOL=$<TARGET_FILE:ffraster>"
    TIMEOUT 900)
  # The README's Python commands as written, in a temporary copy of the clone (readme_example.py).
  add_test(NAME python_readme_example
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/readme_example.py
                   --readme ${PROJECT_SOURCE_DIR}/README.md --build ${PROJECT_BINARY_DIR})
  set_tests_properties(python_readme_example PROPERTIES TIMEOUT 600)
endif()
