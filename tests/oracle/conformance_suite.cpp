// Conformance suite (see conformance_suite.h).
#include <tests/oracle/conformance_suite.h>

#include <tests/oracle/gl_oracle.h>

#include <io/mesh_file.h>
#include <io/texture_file.h>
#include <raster/framebuffer.h>
#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace ffraster::oracle {
namespace fs = std::filesystem;

bool SceneRun::passes() const {
  return comparison.percentIdentical() >= kMinPercentIdentical &&
         comparison.percentWithinOne() >= kMinPercentWithinOne &&
         comparison.percentCoverageMismatch() <= kMaxPercentCoverageMismatch;
}

std::vector<SceneEntry> loadSceneIndex(const std::string& conformance_dir) {
  const fs::path index_path = fs::path(conformance_dir) / "index.json";
  std::ifstream in(index_path);
  if (!in) throw std::runtime_error("cannot open " + index_path.string());
  const nlohmann::json index = nlohmann::json::parse(in);
  std::vector<SceneEntry> entries;
  for (const nlohmann::json& item : index.at("scenes")) {
    SceneEntry e;
    const std::string file = item.at("file").get<std::string>();
    e.name = fs::path(file).stem().string();
    e.path = (fs::path(conformance_dir) / file).string();
    e.tests = item.at("tests").get<std::string>();
    entries.push_back(e);
  }
  return entries;
}

std::vector<std::string> sceneFilesOnDisk(const std::string& conformance_dir) {
  std::vector<std::string> files;
  for (const fs::directory_entry& f : fs::directory_iterator(conformance_dir)) {
    const std::string name = f.path().filename().string();
    if (f.path().extension() == ".json" && name != "index.json") files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

constexpr std::uint64_t kNoMemoryLimit = ~std::uint64_t(0);

// ffraster's image is in; the oracle draws `meshes` (one draw each) and the two are compared.
SceneRun compareWithOracle(const Scene& scene, const Plane<std::uint8_t>& ffraster,
                           const std::vector<const Mesh*>& meshes, bool verbose,
                           const TextureState* texture = nullptr,
                           std::vector<std::vector<TextureState>> draw_textures = {}) {
  SceneRun run;
  run.width = scene.image.width;
  run.height = scene.image.height;
  for (const Mesh* mesh : meshes) run.triangles += mesh->triangleCount();
  run.ffraster.assign(ffraster.begin(), ffraster.end());
  OracleOptions options;
  options.verbose = verbose;
  options.texture = texture;
  options.draw_textures = std::move(draw_textures);
  OracleImage gl = renderObjectsWithOpenGL(scene, meshes, options);
  run.opengl = std::move(gl.rgba);
  run.renderer = gl.renderer;
  run.comparison = compareImages(run.width, run.height, run.ffraster, run.opengl);
  return run;
}

}  // namespace

SceneRun runMesh(const Scene& scene, const Mesh& mesh, bool verbose) {
  return compareWithOracle(scene, renderSceneMesh(scene, mesh).color(), {&mesh}, verbose);
}

SceneRun runTexturedMesh(const Scene& scene, const Mesh& mesh, const TextureState& texture, bool verbose) {
  Framebuffer framebuffer(scene.image.width, scene.image.height);
  framebuffer.clear(scene.image.clear_color);
  PipelineState state = pipelineStateFor(scene);
  state.lighting.color_material = colorMaterialFor(scene, mesh);
  state.texture = texture;
  const VertexArrays arrays{mesh.positions.data(), mesh.normals.data(), nullptr, mesh.vertexCount(),
                            mesh.colors.empty() ? nullptr : mesh.colors.data(),
                            mesh.texcoords.empty() ? nullptr : mesh.texcoords.data()};
  const FixedFunctionVertexShader shader(state, arrays);
  drawTriangles(state, shader, mesh.indices.data(), mesh.indices.size(), framebuffer);
  return compareWithOracle(scene, framebuffer.color(), {&mesh}, verbose, &texture);
}

SceneRun runPrepared(const PreparedScene& prepared, bool verbose) {
  const Scene& scene = prepared.scene();
  // The same arrays for GL (a vertex-shader object as the mesh it evaluates to, bit for bit).
  std::vector<Mesh> evaluated(prepared.objectCount());
  std::vector<const Mesh*> meshes;
  for (std::size_t i = 0; i < prepared.objectCount(); ++i) {
    if (prepared.evaluatedInVertexShader(i)) evaluated[i] = buildMesh(scene.objects[i]);
    meshes.push_back(prepared.evaluatedInVertexShader(i) ? &evaluated[i] : &prepared.geometry(i));
  }
  // Each draw's texture as ffraster binds it: the same images, samplers and matrices.
  std::vector<std::vector<TextureState>> draw_textures(prepared.objectCount());
  for (std::size_t i = 0; i < prepared.objectCount(); ++i) {
    const Mesh& mesh = *meshes[i];
    if (mesh.draws.empty()) draw_textures[i].push_back(prepared.drawTexture(i, MeshDraw{0, mesh.indices.size(), -1}));
    for (const MeshDraw& draw : mesh.draws) draw_textures[i].push_back(prepared.drawTexture(i, draw));
  }
  return compareWithOracle(scene, prepared.render().color(), meshes, verbose, nullptr, std::move(draw_textures));
}

SceneRun runScene(const SceneEntry& entry, bool verbose) {
  const PreparedScene prepared(loadSceneFile(entry.path), [](const SurfaceObject& o) { return readMeshObject(o); },
                               [](const FileTexture& image) { return readTextureObject(image, kNoMemoryLimit); });
  SceneRun run = runPrepared(prepared, verbose);
  run.entry = entry;
  return run;
}

bool writePng(const std::string& path, int width, int height,
              const std::vector<std::uint8_t>& rgba) {
  auto out = OIIO::ImageOutput::create(path);
  const OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba.data()) ||
      !out->close()) {
    std::cerr << "cannot write " << path << ": " << OIIO::geterror() << "\n";
    return false;
  }
  return true;
}

bool writeComparisonImages(const SceneRun& run, const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  const fs::path d(dir);
  const std::vector<std::uint8_t> diff =
      differenceImage(run.width, run.height, run.ffraster, run.opengl);
  bool ok = writePng((d / "ffraster.png").string(), run.width, run.height, run.ffraster);
  ok = writePng((d / "opengl.png").string(), run.width, run.height, run.opengl) && ok;
  return writePng((d / "diff.png").string(), run.width, run.height, diff) && ok;
}

Scene windowAlignedScene(int width, int height) {
  Scene s;
  s.image.width = width;
  s.image.height = height;
  s.image.clear_color = glm::vec4(0.0f);
  s.camera.eye = glm::vec3(0.0f, 0.0f, 1.0f);
  s.camera.center = glm::vec3(0.0f, 0.0f, 0.0f);
  s.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  s.camera.projection = Projection::kOrtho;
  s.camera.ortho = glm::vec4(0.0f, float(width), 0.0f, float(height));
  s.camera.near_plane = 0.5f;
  s.camera.far_plane = 1.5f;
  s.objects.front().color = glm::vec4(1.0f);
  s.state.lighting = false;
  s.state.cull_face = CullMode::kNone;
  s.state.depth_test = false;
  return s;
}

}  // namespace ffraster::oracle
