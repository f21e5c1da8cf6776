// Conformance suite: the scenes of tests/conformance/, each drawn by ffraster and by the
// OpenGL oracle from the same mesh and compared; shared by the GoogleTest binary and the
// report tool.
//
// Contract: tests/conformance/index.json lists the scenes in report order as
// {"scenes": [{"file": "<name>.json", "tests": "<what part of the pipeline>"}]}; a scene's
// name is its file name without ".json". runScene loads the scene with loadSceneFile,
// prepares it once (PreparedScene: generated surfaces, mesh files read with
// io/mesh_file.h) and hands the same arrays to PreparedScene::render (one draw per
// object) and renderObjectsWithOpenGL (one glDrawElements per object). The thresholds are the and are not to be loosened.
#ifndef FFRASTER_TESTS_ORACLE_CONFORMANCE_SUITE_H
#define FFRASTER_TESTS_ORACLE_CONFORMANCE_SUITE_H

#include <tests/oracle/compare.h>

#include <raster/pipeline_state.h>
#include <scene/mesh.h>
#include <scene/render.h>
#include <scene/scene.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ffraster::oracle {

inline constexpr double kMinPercentIdentical = 99.5;
inline constexpr double kMinPercentWithinOne = 99.99;
inline constexpr double kMaxPercentCoverageMismatch = 0.01;

struct SceneEntry {
  std::string name;  // file name without .json
  std::string path;  // full path of the scene file
  std::string tests;  // what part of the pipeline it is aimed at
};

struct SceneRun {
  SceneEntry entry;
  int width = 0;
  int height = 0;
  std::size_t triangles = 0;
  std::vector<std::uint8_t> ffraster;  // RGBA8, row 0 = top
  std::vector<std::uint8_t> opengl;    // RGBA8, row 0 = top
  std::string renderer;                // the oracle's GL_RENDERER
  ImageComparison comparison;

  bool passes() const;
};

// The entries of <conformance_dir>/index.json. Throws std::runtime_error when it is
// missing or malformed.
std::vector<SceneEntry> loadSceneIndex(const std::string& conformance_dir);
// File names of every *.json in conformance_dir except index.json, sorted.
std::vector<std::string> sceneFilesOnDisk(const std::string& conformance_dir);

SceneRun runScene(const SceneEntry& entry, bool verbose = false);
// The two renderers on a prepared scene, every object.
SceneRun runPrepared(const PreparedScene& prepared, bool verbose = false);
// The two renderers on a given scene and mesh (no file involved).
SceneRun runMesh(const Scene& scene, const Mesh& mesh, bool verbose = false);
// The same with texture unit 0 (texture.enabled, texture.object set) for the scene's first
// object, drawn with the mesh's texcoords: ffraster's pipeline as the scene's draw sets it
// up (pipelineStateFor, colour material) plus `texture`; the oracle with
// OracleOptions::texture.
SceneRun runTexturedMesh(const Scene& scene, const Mesh& mesh, const TextureState& texture, bool verbose = false);

// Writes ffraster.png, opengl.png and diff.png (compare.h's differenceImage) into dir,
// creating it. Returns false and says why on stderr when a file cannot be written.
bool writeComparisonImages(const SceneRun& run, const std::string& dir);
bool writePng(const std::string& path, int width, int height,
              const std::vector<std::uint8_t>& rgba);

// A scene whose camera maps world (x, y, 0) to window (x, y) exactly (GL window
// coordinates: origin bottom-left, y up): ortho [0, width] x [0, height], eye on +z looking
// down -z. Lighting, culling and depth test off; clear alpha 0, object colour opaque white.
Scene windowAlignedScene(int width, int height);

}  // namespace ffraster::oracle

#endif  // FFRASTER_TESTS_ORACLE_CONFORMANCE_SUITE_H
