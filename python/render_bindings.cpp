// Render bindings: ffraster.render, the Renderer (a prepared scene drawn under many
// cameras) and the result, whose arrays are numpy views of the memory the result owns.
//
// Every array's base is the Python result object, so the framebuffer lives as long as any
// array of it; arrays are read-only (they are the render, not a scratch buffer). One table,
// kPlanes, says for each array where its memory is: color, zbuffer, normal, position, uv,
// object_id and primitive_id view the Framebuffer's own planes (no copy; rows top first, as
// the framebuffer stores them); depth, depth_window and coverage view planes the result
// computes once, on first access. Drawing and those computations release the GIL.
#include <python/bindings.h>
#include <python/prepared_renderer.h>
#include <python/render_frame.h>

#include <scene/render.h>
#include <scene/scene_bounds.h>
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

// Where one plane of a result lives: its first element, numpy's element type and how many
// elements a pixel has. Every plane is (height, width[, channels]), row-major, rows top first.
struct PlaneMemory {
  const void* data;
  py::dtype dtype;
  py::ssize_t channels;
};

template <typename T, typename Allocator>
PlaneMemory scalars(const std::vector<T, Allocator>& plane, py::ssize_t channels = 1) {
  return {plane.data(), py::dtype::of<T>(), channels};
}

template <glm::length_t N, typename Allocator>
PlaneMemory vectors(const std::vector<glm::vec<N, float>, Allocator>& plane) {
  static_assert(sizeof(glm::vec<N, float>) == N * sizeof(float), "glm vectors must be packed");
  return {&plane[0].x, py::dtype::of<float>(), N};
}

// One array of RenderResult: its name, whether it needs aovs=True, whether RenderFrame
// computes it on first access (ensureDerived) rather than the framebuffer holding it, and
// where it is once it exists.
struct Plane {
  const char* name;
  bool needs_aovs;
  bool derived;
  PlaneMemory (*memory)(const RenderFrame& frame);
  const char* doc;
};

const Plane kPlanes[] = {
    {"color", false, false, [](const RenderFrame& f) { return scalars(f.framebuffer.color(), 4); },
     "(H, W, 4) uint8 RGBA, the 8-bit colour buffer itself (no copy)"},
    {"zbuffer", false, false, [](const RenderFrame& f) { return scalars(f.framebuffer.depth()); },
     "(H, W) uint32: the 24-bit depth buffer itself (no copy), 2^24 - 1 where nothing was drawn"},
    {"depth_window", false, true, [](const RenderFrame& f) { return scalars(f.depth_window); },
     "(H, W) float32: window depth in [0, 1] as the depth test saw it (zbuffer / (2^24 - 1)); 1 on the background"},
    {"depth", true, true, [](const RenderFrame& f) { return scalars(f.depth); },
     "(H, W) float32: positive eye-space depth (-P.z, the distance along the view axis) in scene units, +inf on "
     "the background. Needs aovs=True."},
    {"coverage", true, true,
     [](const RenderFrame& f) { return PlaneMemory{f.coverage.data(), py::dtype::of<bool>(), 1}; },
     "(H, W) bool: True where the surface was drawn. Needs aovs=True."},
    {"normal", true, false, [](const RenderFrame& f) { return vectors(f.framebuffer.aovs().eye_normal); },
     "(H, W, 3) float32: the unit normal used for lighting, in GL eye space (x right, y up, +z towards the "
     "camera); 0 on the background. A view of the framebuffer (no copy). Needs aovs=True."},
    {"position", true, false, [](const RenderFrame& f) { return vectors(f.framebuffer.aovs().eye_position); },
     "(H, W, 3) float32: eye-space position (camera at 0 looking down -z), scene units; 0 on the background. "
     "A view of the framebuffer (no copy). Needs aovs=True."},
    {"uv", true, false, [](const RenderFrame& f) { return vectors(f.framebuffer.aovs().uv); },
     "(H, W, 2) float32: the surface parameters (u, v); 0 on the background. A view of the framebuffer "
     "(no copy). Needs aovs=True."},
    {"object_id", true, false, [](const RenderFrame& f) { return scalars(f.framebuffer.aovs().object_id); },
     "(H, W) uint32: which object covers the pixel, i + 1 for scene.objects[i]; 0 on the background. "
     "A view of the framebuffer (no copy). Needs aovs=True."},
    {"primitive_id", true, false, [](const RenderFrame& f) { return scalars(f.framebuffer.aovs().primitive_id); },
     "(H, W) uint32: the index of the covering triangle in its object's triangle list (for a numpy Mesh, "
     "the row of `indices`); 0 on the background, so tell the background by object_id == 0. A view of the "
     "framebuffer (no copy). Needs aovs=True."},
};

const Plane& planeNamed(const std::string& name) {
  for (const Plane& plane : kPlanes) {
    if (name == plane.name) return plane;
  }
  throw py::value_error("RenderResult: no plane named " + name);
}

// The plane's memory in `result`'s frame, computing derived planes first (GIL released).
PlaneMemory memoryOf(const RenderResult& result, const Plane& plane) {
  RenderFrame& frame = *result.frame;
  if (plane.needs_aovs && !frame.framebuffer.hasAovs()) {
    throw py::value_error(std::string("RenderResult.") + plane.name +
                          ": this render has no AOV planes; render with aovs=True");
  }
  if (plane.derived) {
    py::gil_scoped_release release;
    frame.ensureDerived();
  }
  return plane.memory(frame);
}

// A read-only numpy view of the plane whose base is the Python result `self`, so the frame
// lives as long as any array of it.
py::array planeView(const py::object& self, const Plane& plane) {
  const RenderResult& result = self.cast<const RenderResult&>();
  const PlaneMemory memory = memoryOf(result, plane);
  const py::ssize_t width = result.frame->framebuffer.width(), height = result.frame->framebuffer.height();
  const py::ssize_t element = memory.dtype.itemsize(), pixel = element * memory.channels;
  std::vector<py::ssize_t> shape{height, width}, strides{width * pixel, pixel};
  if (memory.channels > 1) {
    shape.push_back(memory.channels);
    strides.push_back(element);
  }
  py::array array(memory.dtype, shape, strides, memory.data, self);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

using FileMeshReader = Mesh (*)(const SurfaceObject&);
using FileTextureReader = std::shared_ptr<const TextureObject> (*)(const FileTexture&);

// The package passes the _io extension's readers as (mesh capsule, texture capsule), or None
// when the scene reads no file.
template <class Function>
Function readerFrom(const py::object& file_readers, int which) {
  if (file_readers.is_none()) return nullptr;
  return reinterpret_cast<Function>(file_readers.cast<py::tuple>()[which].cast<py::capsule>().get_pointer());
}

// Textures through the _io extension's reader, when the package passed one.
TextureReader textureReader(const py::object& file_readers) {
  const FileTextureReader read = readerFrom<FileTextureReader>(file_readers, 1);
  if (!read) return {};
  return [read](const FileTexture& image) { return read(image); };
}

// Mesh objects: a numpy mesh by its key (the object's "file"), a model file through the _io
// extension's reader (a capsule holding a FileMeshReader) when the package passed one.
MeshReader meshReader(std::map<std::string, const Mesh*> numpy_meshes, const py::object& file_reader) {
  const FileMeshReader read_file = readerFrom<FileMeshReader>(file_reader, 0);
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
  const TextureReader read_texture = textureReader(file_reader);
  py::gil_scoped_release release;
  RenderOptions options;
  options.threads = threads;
  options.aovs = aovs;
  std::shared_ptr<RenderFrame> frame;
  std::unique_ptr<PreparedScene> prepared;
  runWithThreads(threads, [&] {
    prepared = std::make_unique<PreparedScene>(scene, read_mesh, read_texture);
    frame = std::make_shared<RenderFrame>(prepared->render(options));
    frame->framebuffer.resolveClears();
  });
  return RenderResult{std::move(frame), prepared->scene()};  // the camera as drawn (fitted)
}

void bindResult(py::module_& m) {
  py::class_<RenderResult> result(m, "RenderResult",
                                  "One render. Every array is a read-only numpy view of memory this object owns; "
                                  "row 0 is the top row of the image.");
  result.def_property_readonly("width", [](const RenderResult& r) { return r.frame->framebuffer.width(); })
      .def_property_readonly("height", [](const RenderResult& r) { return r.frame->framebuffer.height(); })
      .def_property_readonly("has_aovs", [](const RenderResult& r) { return r.frame->framebuffer.hasAovs(); })
      .def_property_readonly("scene_json", [](const RenderResult& r) { return sceneToJson(r.scene); },
                             "The scene as drawn, canonical JSON");
  for (const Plane& plane : kPlanes) {
    result.def_property_readonly(
        plane.name, [&plane](const py::object& self) { return planeView(self, plane); }, plane.doc);
  }
  // For the tests: where a plane's memory is, to compare with an array's data pointer.
  result.def("_address", [](const RenderResult& r, const std::string& name) {
    return reinterpret_cast<std::uintptr_t>(memoryOf(r, planeNamed(name)).data);
  });
}

void bindRenderer(py::module_& m) {
  py::class_<PreparedRenderer>(m, "NativeRenderer")
      .def(py::init([](const Scene& scene, std::map<std::string, const Mesh*> numpy_meshes,
                       const py::object& file_reader, bool aovs, int threads) {
             checkThreads(threads);
             const MeshReader read_mesh = meshReader(std::move(numpy_meshes), file_reader);
             const TextureReader read_texture = textureReader(file_reader);
             py::gil_scoped_release release;
             return std::make_unique<PreparedRenderer>(scene, read_mesh, read_texture, aovs, threads);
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
      .def_property_readonly("mesh_reads", &PreparedRenderer::meshReads)
      .def_property_readonly("framebuffers_allocated", &PreparedRenderer::framebuffersAllocated)
      .def("_geometry_addresses", &PreparedRenderer::geometryAddresses);
}

// The world-space box of every object's vertices (scene/scene_bounds.h) as two numpy (3,)
// float64 arrays. The camera plays no part (a fit is not resolved, so it cannot fail here).
py::tuple sceneBounds(Scene scene, std::map<std::string, const Mesh*> numpy_meshes, const py::object& file_reader) {
  const MeshReader read_mesh = meshReader(std::move(numpy_meshes), file_reader);
  scene.camera.fit.reset();
  Bounds bounds;
  {
    py::gil_scoped_release release;
    bounds = worldBounds(PreparedScene(std::move(scene), read_mesh, textureReader(file_reader)));
  }
  if (bounds.empty) throw py::value_error("Scene.bounds: the scene has no vertex");
  const auto array = [](const glm::dvec3& v) {
    py::array_t<double> out(3);
    for (int k = 0; k < 3; ++k) out.mutable_at(k) = v[k];
    return out;
  };
  return py::make_tuple(array(bounds.lo), array(bounds.hi));
}

}  // namespace

void bindRender(py::module_& m) {
  bindResult(m);
  bindRenderer(m);
  m.def("render", &renderOnce, py::arg("scene"), py::arg("threads"), py::arg("aovs"), py::arg("numpy_meshes"),
        py::arg("file_reader"));
  m.def("scene_bounds", &sceneBounds, py::arg("scene"), py::arg("numpy_meshes"), py::arg("file_reader"));
}

}  // namespace ffraster::python
