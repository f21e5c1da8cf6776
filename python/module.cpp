// The _core extension of the Python module ffraster (see python/CMakeLists.txt and
// docs/python.md): scene parsing with the tool's strict errors, cameras, rendering into
// numpy views. It links no image library; files are written by the _io extension.
#include <python/bindings.h>

#include <scene/scene_file.h>

#include <string>

namespace py = pybind11;

namespace {

// SceneError's message starts with the JSON path of the offending value (or "scene", or a
// file name) followed by ": "; Python gets it as the exception's `path` attribute too.
std::string pathOf(const std::string& message) {
  const std::size_t colon = message.find(": ");
  return colon == std::string::npos ? std::string() : message.substr(0, colon);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "ffraster's native core: scenes, cameras, rendering (use the package ffraster)";
  static py::exception<ffraster::SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ffraster::SceneError& e) {
      const py::object type = py::reinterpret_borrow<py::object>(scene_error.ptr());
      py::object error = type(e.what());
      error.attr("path") = pathOf(e.what());
      PyErr_SetObject(scene_error.ptr(), error.ptr());
    }
  });
  ffraster::python::bindScene(m);
  ffraster::python::bindRender(m);
}
