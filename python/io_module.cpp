// The _io extension of the Python module ffraster: a result written through the tool's own
// writers (io/image_file.h, io/aov_file.h, io/ply_file.h), with the same checks and the same
// atomic write-then-rename, and model files read through the tool's reader. Imported by the
// package only when a file is written or read, because the libraries it links are slow to
// load. Write errors raise ffraster.ImageFileError; a bad or missing model file raises
// ffraster.SceneError (.path the file).
#include <python/render_frame.h>

#include <io/aov_file.h>
#include <io/image_file.h>
#include <io/mesh_file.h>
#include <io/texture_file.h>
#include <io/ply_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <limits>
#include <string>

namespace py = pybind11;

namespace ffraster::python {

namespace {

void requirePngName(const std::string& path) {
  if (lowerExtension(path) != ".png") throw py::value_error("write_png: " + path + ": the name must end in .png");
}

void writePng(const RenderResult& result, const std::string& path) {
  requirePngName(path);
  py::gil_scoped_release release;
  checkImageOutputPath(path);
  writeImage(path, result.frame->framebuffer);
}

// Any (H, W, 3) or (H, W, 4) uint8 image (e.g. a normal map made with numpy), row 0 on top.
void writeArrayPng(const std::string& path, const py::array& pixels) {
  requirePngName(path);
  if (pixels.dtype().kind() != 'u' || pixels.itemsize() != 1 || pixels.ndim() != 3 ||
      (pixels.shape(2) != 3 && pixels.shape(2) != 4)) {
    throw py::value_error("write_png: expected an (H, W, 3) or (H, W, 4) uint8 array");
  }
  const auto view = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(pixels);
  Rgba8Image image;
  image.height = int(view.shape(0));
  image.width = int(view.shape(1));
  const int channels = int(view.shape(2));
  image.pixels.assign(std::size_t(image.width) * image.height * 4, 255);
  const std::uint8_t* in = view.data();
  for (std::size_t i = 0; i < std::size_t(image.width) * image.height; ++i) {
    for (int c = 0; c < channels; ++c) image.pixels[4 * i + c] = in[channels * i + c];
  }
  py::gil_scoped_release release;
  checkImageOutputPath(path);
  writeImage(path, image);
}

NormalSpace normalSpaceNamed(const std::string& name) {
  if (name == "eye") return NormalSpace::kEye;
  if (name == "world") return NormalSpace::kWorld;
  throw py::value_error("normal_space: '" + name + "' is not \"eye\" or \"world\"");
}

ExrCompression compressionNamed(const std::string& name) {
  const auto& names = exrCompressionNames();
  const auto found = names.find(name);
  if (found != names.end()) return found->second;
  std::string known;
  for (const auto& entry : names) known += (known.empty() ? "" : ", ") + entry.first;
  throw py::value_error("compression: '" + name + "' is not one of " + known);
}

ExrBeauty beautyNamed(const std::string& name) {
  const auto found = exrBeautyNames().find(name);
  if (found != exrBeautyNames().end()) return found->second;
  throw py::value_error("beauty: '" + name + "' is not \"linear\" or \"display\"");
}

void writeAovs(const RenderResult& result, const std::string& path, const std::string& normal_space,
               float depth_background, const std::string& compression, const std::string& beauty) {
  AovFileOptions options;
  options.beauty = beautyNamed(beauty);
  options.normal_space = normalSpaceNamed(normal_space);
  options.depth_background = depth_background;
  options.compression = compressionNamed(compression);
  if (!result.frame->framebuffer.hasAovs()) {
    throw py::value_error("write_aovs: this render has no AOV planes; render with aovs=True");
  }
  py::gil_scoped_release release;
  checkAovOutputPath(path);
  writeAovFile(path, result.scene, result.frame->framebuffer, options);
}

// The tool's model-file reader, for _core's MeshReader (passed as a capsule). A bad or
// missing file is a SceneError (the package's ffraster.SceneError, .path the file), as a
// bad scene file is.
Mesh readModelFile(const SurfaceObject& object) {
  try {
    return readMeshObject(object);
  } catch (const MeshFileError& e) {
    throw SceneError(e.what());
  }
}

// The tool's texture reader, for _core's TextureReader (a capsule, as the mesh reader). A
// bad or missing image is a SceneError naming it.
std::shared_ptr<const TextureObject> readTextureImage(const FileTexture& image) {
  try {
    return readTextureObject(image, std::numeric_limits<std::uint64_t>::max());
  } catch (const TextureFileError& e) {
    throw SceneError(e.what());
  }
}

MeshNormals meshNormalsNamed(const std::string& name) {
  if (name == "auto") return MeshNormals::kAuto;
  if (name == "file") return MeshNormals::kFile;
  if (name == "mesh") return MeshNormals::kMesh;
  throw py::value_error("normals: '" + name + "' is not \"auto\", \"file\" or \"mesh\"");
}

template <typename T, int N, typename Vector>
py::array_t<T> rowsArray(const std::vector<Vector>& rows) {
  py::array_t<T> array({py::ssize_t(rows.size()), py::ssize_t(N)});
  std::memcpy(array.mutable_data(), rows.data(), rows.size() * sizeof(Vector));
  return array;
}

// Mesh.from_file: a model file's arrays exactly as the tool draws a {"shape": "mesh"} object
// naming it (positions, normals as `normals` says, indices (M, 3)).
py::tuple readMeshArrays(const std::string& path, const std::string& normals) {
  SurfaceObject object;
  object.shape = Shape::kMesh;
  object.file = path;
  object.normals = meshNormalsNamed(normals);
  Mesh mesh;
  {
    py::gil_scoped_release release;
    mesh = meshObjectGeometry(object, readModelFile);
  }
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 is three packed floats");
  py::array_t<std::uint32_t> indices({py::ssize_t(mesh.indices.size() / 3), py::ssize_t(3)});
  std::copy(mesh.indices.begin(), mesh.indices.end(), indices.mutable_data());
  return py::make_tuple(rowsArray<float, 3>(mesh.positions), rowsArray<float, 3>(mesh.normals), indices);
}

// Mesh.write_ply: the tool's --export-mesh writer (io/ply_file.h; u v are 0).
void writeMeshPly(const std::string& path, const Mesh& mesh) {
  if (lowerExtension(path) != ".ply") throw py::value_error("write_ply: " + path + ": the name must end in .ply");
  py::gil_scoped_release release;
  checkOutputLocation(path);
  writePly(path, mesh);
}

py::array_t<std::uint8_t> readRgba8(const std::string& path) {
  Rgba8Image image;
  {
    py::gil_scoped_release release;
    image = readImage(path);
  }
  py::array_t<std::uint8_t> array({image.height, image.width, 4});
  std::copy(image.pixels.begin(), image.pixels.end(), array.mutable_data());
  return array;
}

}  // namespace

}  // namespace ffraster::python

PYBIND11_MODULE(_io, m) {
  using namespace ffraster::python;
  m.doc() = "ffraster's file writers (loaded on first use by the package ffraster)";
  py::module_::import("ffraster._core");  // RenderResult's type
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ffraster::ImageFileError& e) {
      PyErr_SetString(py::module_::import("ffraster").attr("ImageFileError").ptr(), e.what());
    } catch (const ffraster::IoError& e) {  // the file system failed: same Python class (an OSError)
      PyErr_SetString(py::module_::import("ffraster").attr("ImageFileError").ptr(), e.what());
    }
  });
  m.def("write_png", &writePng, py::arg("result"), py::arg("path"));
  m.def("write_array_png", &writeArrayPng, py::arg("path"), py::arg("pixels"));
  m.def("write_aovs", &writeAovs, py::arg("result"), py::arg("path"), py::arg("normal_space") = "eye",
        py::arg("depth_background") = std::numeric_limits<float>::infinity(), py::arg("compression") = "zip",
        py::arg("beauty") = "linear");
  m.def("mesh_file_reader", [] {
    return py::capsule(reinterpret_cast<void*>(&readModelFile), "ffraster.FileMeshReader");
  });
  m.def("texture_file_reader", [] {
    return py::capsule(reinterpret_cast<void*>(&readTextureImage), "ffraster.FileTextureReader");
  });
  m.def("read_mesh_file", &readMeshArrays, py::arg("path"), py::arg("normals") = "auto",
        "A model file's (positions, normals, indices) as the tool draws it");
  m.def("write_ply", &writeMeshPly, py::arg("path"), py::arg("mesh"), "A NativeMesh as the tool's PLY");
  m.def("read_image", &readRgba8, py::arg("path"), "An image file as (H, W, 4) uint8 RGBA");
}
