// Render bindings: ffraster.render, the Renderer (a prepared scene drawn under many
// cameras) and the result, whose arrays are numpy views of the memory the result owns.
//
// Every array's base is the Python result object, so the framebuffer lives as long as any
// array of it; arrays are read-only (they are the render, not a scratch buffer). color,
// zbuffer, normal, position and uv view the Framebuffer's own planes (no copy; rows top
// first, as the framebuffer stores them); depth, depth_window and coverage view planes the
// result computes once, on first access. Drawing and those computations release the GIL.
#include <python/bindings.h>
#include <python/prepared_renderer.h>
#include <python/render_frame.h>

#include <scene/render.h>
#include <scene/scene_file.h>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <map>

#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;

namespace ffraster::python {

namespace {

void checkThreads(int threads) {
  if (threads < 0) throw py::value_error("threads: " + std::to_string(threads) + " is not >= 0 (0: all cores)");
}

// A read-only (height, width[, channels]) view of `data`, kept alive by `owner`.
template <typename T>
py::array planeView(const py::object& owner, const RenderFrame& frame, const T* data, std::size_t channels) {
  const py::ssize_t width = frame.framebuffer.width(), height = frame.framebuffer.height();
  const py::ssize_t item = sizeof(T);
  std::vector<py::ssize_t> shape{height, width}, strides{width * item * py::ssize_t(channels), item * py::ssize_t(channels)};
  if (channels > 1) {
    shape.push_back(py::ssize_t(channels));
    strides.push_back(item);
  }
  py::array array(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

const RenderFrame& framebufferWithAovs(const RenderResult& result, const char* plane) {
  if (!result.frame->framebuffer.hasAovs()) {
    throw py::value_error(std::string("RenderResult.") + plane +
                          ": this render has no AOV planes; render with aovs=True");
  }
  return *result.frame;
}

RenderFrame& derived(const RenderResult& result) {
  py::gil_scoped_release release;
  result.frame->ensureDerived();
  return *result.frame;
}

// The view of one AOV plane (glm vectors are tightly packed floats).
template <typename Vec>
py::array aovView(const py::object& self, const char* plane, const std::vector<Vec>& (*select)(const AovBuffers&)) {
  const RenderResult& result = self.cast<const RenderResult&>();
  const RenderFrame& frame = framebufferWithAovs(result, plane);
  static_assert(sizeof(Vec) == sizeof(float) * Vec::length(), "glm vectors must be packed");
  return planeView(self, frame, &select(frame.framebuffer.aovs())[0].x, Vec::length());
}

using FileMeshReader = Mesh (*)(const SurfaceObject&);

// Mesh objects: a numpy mesh by its key (the object's "file"), a model file through the _io
// extension's reader (a capsule holding a FileMeshReader) when the package passed one.
MeshReader meshReader(std::map<std::string, const Mesh*> numpy_meshes, const py::object& file_reader) {
  FileMeshReader read_file = nullptr;
  if (!file_reader.is_none()) read_file = reinterpret_cast<FileMeshReader>(file_reader.cast<py::capsule>().get_pointer());
  return [numpy_meshes, read_file](const SurfaceObject& object) -> Mesh {
    const auto found = numpy_meshes.find(object.file);
    if (found != numpy_meshes.end()) return *found->second;  // the one copy into the renderer
    if (read_file) return read_file(object);
    throw SceneError(object.file + ": not a mesh of this scene (a numpy mesh's key or a model file)");
  };
}

RenderResult renderOnce(const Scene& scene, int threads, bool aovs, std::map<std::string, const Mesh*> numpy_meshes,
                        const py::object& file_reader) {
  checkThreads(threads);
  const MeshReader read_mesh = meshReader(std::move(numpy_meshes), file_reader);
  py::gil_scoped_release release;
  RenderOptions options;
  options.threads = threads;
  options.aovs = aovs;
  std::shared_ptr<RenderFrame> frame;
  runWithThreads(threads, [&] {
    frame = std::make_shared<RenderFrame>(renderScene(scene, options, read_mesh));
    frame->framebuffer.resolveClears();
  });
  return RenderResult{std::move(frame), scene};
}

const char* const kDepthDoc =
    "(H, W) float32: positive eye-space depth (-P.z, the distance along the view axis) in "
    "scene units, +inf on the background. Needs aovs=True.";

void bindResult(py::module_& m) {
  py::class_<RenderResult>(m, "RenderResult",
                           "One render. Every array is a read-only numpy view of memory this object owns; "
                           "row 0 is the top row of the image.")
      .def_property_readonly("width", [](const RenderResult& r) { return r.frame->framebuffer.width(); })
      .def_property_readonly("height", [](const RenderResult& r) { return r.frame->framebuffer.height(); })
      .def_property_readonly("has_aovs", [](const RenderResult& r) { return r.frame->framebuffer.hasAovs(); })
      .def_property_readonly("scene_json", [](const RenderResult& r) { return sceneToJson(r.scene); },
                             "The scene as drawn, canonical JSON")
      .def_property_readonly(
          "color",
          [](const py::object& self) {
            const RenderResult& r = self.cast<const RenderResult&>();
            return planeView(self, *r.frame, r.frame->framebuffer.color().data(), 4);
          },
          "(H, W, 4) uint8 RGBA, the 8-bit colour buffer itself (no copy)")
      .def_property_readonly(
          "zbuffer",
          [](const py::object& self) {
            const RenderResult& r = self.cast<const RenderResult&>();
            return planeView(self, *r.frame, r.frame->framebuffer.depth().data(), 1);
          },
          "(H, W) uint32: the 24-bit depth buffer itself (no copy), 2^24 - 1 where nothing was drawn")
      .def_property_readonly(
          "depth_window",
          [](const py::object& self) {
            const RenderFrame& frame = derived(self.cast<const RenderResult&>());
            return planeView(self, frame, frame.depth_window.data(), 1);
          },
          "(H, W) float32: window depth in [0, 1] as the depth test saw it (zbuffer / (2^24 - 1)); 1 on the background")
      .def_property_readonly(
          "depth",
          [](const py::object& self) {
            const RenderResult& r = self.cast<const RenderResult&>();
            framebufferWithAovs(r, "depth");
            const RenderFrame& frame = derived(r);
            return planeView(self, frame, frame.depth.data(), 1);
          },
          kDepthDoc)
      .def_property_readonly(
          "coverage",
          [](const py::object& self) {
            const RenderResult& r = self.cast<const RenderResult&>();
            framebufferWithAovs(r, "coverage");
            const RenderFrame& frame = derived(r);
            return planeView(self, frame, frame.coverage.data(), 1).attr("view")("bool");
          },
          "(H, W) bool: True where the surface was drawn. Needs aovs=True.")
      .def_property_readonly(
          "normal",
          [](const py::object& self) {
            return aovView<glm::vec3>(self, "normal", [](const AovBuffers& a) -> const std::vector<glm::vec3>& { return a.eye_normal; });
          },
          "(H, W, 3) float32: the unit normal used for lighting, in GL eye space (x right, y up, "
          "+z towards the camera); 0 on the background. A view of the framebuffer (no copy). Needs aovs=True.")
      .def_property_readonly(
          "position",
          [](const py::object& self) {
            return aovView<glm::vec3>(self, "position", [](const AovBuffers& a) -> const std::vector<glm::vec3>& { return a.eye_position; });
          },
          "(H, W, 3) float32: eye-space position (camera at 0 looking down -z), scene units; 0 on the background. "
          "A view of the framebuffer (no copy). Needs aovs=True.")
      .def_property_readonly(
          "uv",
          [](const py::object& self) {
            return aovView<glm::vec2>(self, "uv", [](const AovBuffers& a) -> const std::vector<glm::vec2>& { return a.uv; });
          },
          "(H, W, 2) float32: the surface parameters (u, v); 0 on the background. A view of the framebuffer "
          "(no copy). Needs aovs=True.")
      .def("_color_address", [](const RenderResult& r) {
        return reinterpret_cast<std::uintptr_t>(r.frame->framebuffer.color().data());
      })
      .def("_aov_address", [](const RenderResult& r, const std::string& plane) {
        const AovBuffers& a = r.frame->framebuffer.aovs();
        const void* data = plane == "normal" ? static_cast<const void*>(a.eye_normal.data())
                           : plane == "position" ? static_cast<const void*>(a.eye_position.data())
                                                 : static_cast<const void*>(a.uv.data());
        return reinterpret_cast<std::uintptr_t>(data);
      });
}

void bindRenderer(py::module_& m) {
  py::class_<PreparedRenderer>(m, "NativeRenderer")
      .def(py::init([](const Scene& scene, std::map<std::string, const Mesh*> numpy_meshes,
                       const py::object& file_reader, bool aovs, int threads) {
             checkThreads(threads);
             const MeshReader read_mesh = meshReader(std::move(numpy_meshes), file_reader);
             py::gil_scoped_release release;
             return std::make_unique<PreparedRenderer>(scene, read_mesh, aovs, threads);
           }),
           py::arg("scene"), py::arg("numpy_meshes"), py::arg("file_reader"), py::arg("aovs") = false,
           py::arg("threads") = 0)
      .def(
          "render",
          [](PreparedRenderer& renderer, const Scene& camera_from, int threads) {
            checkThreads(threads);
            py::gil_scoped_release release;
            return renderer.render(camera_from.camera, threads);
          },
          py::arg("camera_from"), py::arg("threads") = 0)
      .def_property_readonly("mesh_builds", &PreparedRenderer::meshBuilds)
      .def_property_readonly("framebuffers_allocated", &PreparedRenderer::framebuffersAllocated);
}

}  // namespace

void bindRender(py::module_& m) {
  bindResult(m);
  bindRenderer(m);
  m.def("render", &renderOnce, py::arg("scene"), py::arg("threads"), py::arg("aovs"), py::arg("numpy_meshes"),
        py::arg("file_reader"));
}

}  // namespace ffraster::python
