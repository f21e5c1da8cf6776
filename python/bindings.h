// Bindings: the parts of the _core extension, each registering its classes and functions.
#ifndef FFRASTER_PYTHON_BINDINGS_H
#define FFRASTER_PYTHON_BINDINGS_H

#include <pybind11/pybind11.h>

namespace ffraster::python {

void bindScene(pybind11::module_& m);   // scene_bindings.cpp: parsing, JSON, matrices
void bindRender(pybind11::module_& m);  // render_bindings.cpp: render, Renderer, results

}  // namespace ffraster::python

#endif  // FFRASTER_PYTHON_BINDINGS_H
