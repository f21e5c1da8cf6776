// Scene bindings: the native Scene (opaque to Python; the package's Scene wraps it), read
// and written only through the scene format, so every edit from Python passes the same
// strict checks as a scene file, and the matrices a camera defines.
#include <python/bindings.h>

#include <scene/mesh.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>

namespace py = pybind11;

namespace ffraster::python {

namespace {

// A numpy (4, 4) float64 array in row-major order: a[row, column] = m[column][row].
py::array_t<double> matrixArray(const glm::dmat4& m) {
  py::array_t<double> array({4, 4});
  auto out = array.mutable_unchecked<2>();
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) out(row, column) = m[column][row];
  }
  return array;
}

// OpenEXR's worldToCamera (RenderMan camera space: +z into the picture), as the AOV file
// writes it: the view matrix followed by z -> -z.
glm::dmat4 worldToCameraMatrix(const Scene& scene) {
  glm::dmat4 flip_z(1.0);
  flip_z[2][2] = -1.0;
  return flip_z * viewMatrix(scene.camera);
}

template <typename T, int N>
std::vector<glm::vec<N, float>> vectorsFrom(const py::array_t<T, py::array::c_style>& array) {
  std::vector<glm::vec<N, float>> out(std::size_t(array.shape(0)));
  std::memcpy(out.data(), array.data(), out.size() * sizeof(out[0]));
  return out;
}

// The package's Mesh has checked shapes, dtypes, finiteness and index range; this copies the
// arrays once into the renderer's own vectors.
using FloatRows = std::optional<py::array_t<float, py::array::c_style>>;

// Optional per-vertex rows of `width` floats (colours 4, texture coordinates 2).
template <int N>
std::vector<glm::vec<N, float>> optionalRows(const FloatRows& rows, std::size_t count, const char* name) {
  if (!rows) return {};
  if (rows->ndim() != 2 || rows->shape(1) != N || std::size_t(rows->shape(0)) != count) {
    throw py::value_error(std::string("NativeMesh: expected (N, ") + std::to_string(N) + ") " + name);
  }
  return vectorsFrom<float, N>(*rows);
}

Mesh meshFromArrays(const py::array_t<float, py::array::c_style>& positions,
                    const py::array_t<float, py::array::c_style>& normals,
                    const py::array_t<std::uint32_t, py::array::c_style>& indices, const FloatRows& colors,
                    const FloatRows& texcoords) {
  if (positions.ndim() != 2 || positions.shape(1) != 3 || normals.ndim() != 2 || normals.shape(1) != 3 ||
      normals.shape(0) != positions.shape(0) || indices.ndim() != 2 || indices.shape(1) != 3) {
    throw py::value_error("NativeMesh: expected (N, 3) positions and normals and (M, 3) indices");
  }
  Mesh mesh;
  mesh.positions = vectorsFrom<float, 3>(positions);
  mesh.normals = vectorsFrom<float, 3>(normals);
  mesh.indices.assign(indices.data(), indices.data() + indices.size());
  for (std::uint32_t index : mesh.indices) {
    if (index >= mesh.positions.size()) throw py::value_error("NativeMesh: an index is out of range");
  }
  mesh.colors = optionalRows<4>(colors, mesh.positions.size(), "colors");
  mesh.texcoords = optionalRows<2>(texcoords, mesh.positions.size(), "texture coordinates");
  return mesh;
}

}  // namespace

void bindScene(py::module_& m) {
  py::class_<Mesh>(m, "NativeMesh", "A mesh's arrays as the renderer draws them (use ffraster.Mesh)")
      .def(py::init(&meshFromArrays), py::arg("positions"), py::arg("normals"), py::arg("indices"),
           py::arg("colors") = py::none(), py::arg("texcoords") = py::none())
      .def_property_readonly("vertex_count", &Mesh::vertexCount)
      .def_property_readonly("triangle_count", &Mesh::triangleCount);
  py::class_<Scene>(m, "NativeScene", "A checked scene (use ffraster.Scene)")
      .def_property_readonly("width", [](const Scene& s) { return s.image.width; })
      .def_property_readonly("height", [](const Scene& s) { return s.image.height; })
      .def("to_json", &sceneToJson, "The scene as canonical JSON (every field, fixed key order)")
      .def("view_matrix", [](const Scene& s) { return matrixArray(viewMatrix(s.camera)); })
      .def("projection_matrix", [](const Scene& s) { return matrixArray(projectionMatrix(s)); })
      .def("world_to_camera", [](const Scene& s) { return matrixArray(worldToCameraMatrix(s)); });
  m.def("parse_scene", [](const std::string& text) { return parseScene(text); }, py::arg("json_text"),
        "Parses scene JSON; raises SceneError");
  m.def("load_scene", [](const std::string& path) { return loadSceneFile(path); }, py::arg("path"),
        "Reads a scene file; raises SceneError");
}

}  // namespace ffraster::python
