// Render plan: what `ffraster render` will write, worked out and checked before anything is
// drawn. One or more scene files, each a single frame or a (sharded) turntable sequence.
//
// Contract: planRender loads every scene, expands every output path of every frame of the
// shard and checks it (frame patterns, "{name}", directories, formats, duplicates, the
// memory budget); anything refused throws RenderInputError naming the file or option, so
// bad input writes nothing. "{name}" in -o, --aovs and --export-mesh is replaced by the scene
// file's stem ("default_scene" for the built-in scene); with several scenes every given path
// must contain it, and no two outputs of the plan may share a path. Frame patterns
// (frame_sequence.h) are expanded before "{name}", so a scene name cannot act as one.
// Each scene is prepared (scene/render.h: its surfaces built, its model files read within the
// memory budget) while planning, so a bad model file is bad input too; a MeshFileError or
// SceneError from that passes through. Preparing also fits a camera with camera.fit (or
// --fit) to the objects; every frame's camera is the fitted one, orbited. A frame whose eye
// lies inside an object's world-space box gets a warning in its ScenePlan.
// The orbit's turn spans --orbit-range when given (a scheduler's chunk --frames 9-16 of a
// 1-24 turntable: --orbit-range 1-24), else the --frames range; every frame rendered must lie
// in it. The frames are listed scene by scene, in frame order. skipUpToDateOutputs (--skip-existing)
// then marks the outputs whose file already decodes completely and carries the stamp this
// run would write (frame_stamp.h); a frame with nothing left to write is dropped.
#ifndef FFRASTER_APPS_RENDER_PLAN_H
#define FFRASTER_APPS_RENDER_PLAN_H

#include <apps/frame_sequence.h>
#include <io/aov_file.h>
#include <io/image_file.h>
#include <scene/render.h>
#include <scene/scene.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffraster {

struct RenderArguments {
  std::vector<std::string> scene_paths;  // empty: the embedded default scene
  std::string output_path;
  std::string aov_path;    // empty: no AOV file
  std::string mesh_path;   // empty: no PLY export
  std::string frames;      // empty: one frame, paths taken literally
  std::string orbit_range;  // empty: the --frames range; else the frames the turn spans
  std::string shard = "0/1";
  double orbit_degrees = 0.0;
  AovFileOptions aov_options;
  ImageWriteOptions image_options;  // --png-compression
  std::uint64_t max_memory = 0;
  int threads = 0;
  bool quiet = false;
  bool skip_existing = false;
  bool fit = false;  // --fit: every scene as if its camera said "fit": true
};

// Bad input that is not a scene's syntax: always exit status 2.
struct RenderInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ScenePlan {
  std::string name;       // what "{name}" expands to
  Scene scene;
  std::shared_ptr<const PreparedScene> prepared;  // every object's arrays, built or read once
  std::string mesh_path;  // expanded; empty: no PLY
  std::string source;     // the scene file, or "default scene": what messages name
  std::vector<std::string> warnings;  // for stderr: things that render, but likely not as meant
};

struct FramePlan {
  int scene = 0;  // index into RenderPlan::scenes
  int frame = 0;
  Camera camera;  // this frame's camera (the orbit applied)
  std::string beauty_path;
  std::string aov_path;  // empty: no AOV file
  bool write_beauty = true;
  bool write_aovs = false;
};

struct RenderPlan {
  std::vector<ScenePlan> scenes;
  std::vector<FramePlan> frames;
  int skipped_frames = 0;  // dropped by skipUpToDateOutputs
};

RenderPlan planRender(const RenderArguments& args);
Scene frameScene(const RenderPlan& plan, const FramePlan& frame);
void skipUpToDateOutputs(RenderPlan& plan, const AovFileOptions& aov_options, const ImageWriteOptions& image_options);

}  // namespace ffraster

#endif  // FFRASTER_APPS_RENDER_PLAN_H
