// `ffraster render [SCENE] -o OUT [--aovs AOVS.exr] [--frames A-B --orbit DEG --shard I/N] ...`:
// a scene file in; a beauty image, optionally an OpenEXR file of AOVs and a PLY of the mesh,
// for one frame or a turntable sequence, out.
// Everything that can be refused (scene, frame range, shard, every output path of every frame
// of the shard, the memory budget) is checked before rendering starts, so bad input writes
// nothing and exits with status 2.
#include "command_line.h"

#include <io/aov_file.h>
#include <io/file_writer.h>
#include <scene/default_scene.h>
#include <apps/frame_sequence.h>
#include <io/image_file.h>
#include <io/ply_file.h>
#include <apps/progress.h>
#include <scene/render.h>
#include <apps/render_budget.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <filesystem>
#include <memory>
#include <unistd.h>

namespace ffraster {

namespace {

struct RenderArguments {
  std::string scene_path;  // empty: the embedded default scene
  std::string output_path;
  std::string aov_path;    // empty: no AOV file
  std::string mesh_path;   // empty: no PLY export
  std::string frames;      // empty: one frame, paths taken literally
  std::string shard = "0/1";
  double orbit_degrees = 0.0;
  AovFileOptions aov_options;
  std::uint64_t max_memory = defaultMemoryLimit();
  int threads = 0;
  bool quiet = false;
};

// What the checks produced: the scene and the frames this shard renders.
struct RenderPlan {
  Scene scene;
  FrameRange range;
  std::vector<int> frames;
  bool sequence = false;  // --frames given: paths are frame patterns
};

// A bad-input error that is not the scene's.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string framePath(const RenderPlan& plan, const std::string& pattern, int frame) {
  return plan.sequence ? expandFramePattern(pattern, frame) : pattern;
}

void checkMeshOutputPath(const std::string& path) {
  const std::filesystem::path target(path);
  if (target.extension() != ".ply") throw BadInput(path + ": the mesh is written as PLY; the name must end in .ply");
  const std::string directory = target.parent_path().empty() ? "." : target.parent_path().string();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw BadInput(path + ": directory " + directory + " does not exist");
  }
  if (::access(directory.c_str(), W_OK) != 0) throw BadInput(path + ": directory " + directory + " is not writable");
  if (std::filesystem::is_directory(target, error)) throw BadInput(path + ": is a directory");
}

void checkSequencePatterns(const RenderArguments& args, const RenderPlan& plan) {
  if (plan.range.count() == 1) return;
  for (const std::string* path : {&args.output_path, &args.aov_path}) {
    if (!path->empty() && !hasFramePattern(*path)) {
      throw BadInput(*path + ": " + std::to_string(plan.range.count()) +
                     " frames need a frame pattern in the name (out.####.png or out.%04d.png)");
    }
  }
}

void checkOutputPaths(const RenderArguments& args, const RenderPlan& plan) {
  checkSequencePatterns(args, plan);
  if (!args.aov_path.empty() && args.aov_path == args.output_path) {
    throw BadInput(args.aov_path + ": the AOV file and the beauty image need different names");
  }
  for (const int frame : plan.frames) {
    checkImageOutputPath(framePath(plan, args.output_path, frame));
    if (!args.aov_path.empty()) checkAovOutputPath(framePath(plan, args.aov_path, frame));
  }
  if (!args.mesh_path.empty()) checkMeshOutputPath(args.mesh_path);
}

RenderPlan planRender(const RenderArguments& args, Scene scene) {
  RenderPlan plan;
  plan.scene = std::move(scene);
  plan.sequence = !args.frames.empty();
  plan.range = plan.sequence ? parseFrameRange(args.frames) : FrameRange{};
  plan.frames = shardFrames(plan.range, parseShard(args.shard));
  checkOutputPaths(args, plan);
  checkRenderBudget(plan.scene, !args.aov_path.empty(), args.max_memory);
  return plan;
}

Scene frameScene(const RenderArguments& args, const RenderPlan& plan, int frame) {
  Scene scene = plan.scene;
  scene.camera = orbitCamera(scene.camera, orbitAngleDegrees(plan.range, args.orbit_degrees, frame));
  return scene;
}

void renderFrame(const RenderArguments& args, const RenderPlan& plan, int frame) {
  const Scene scene = frameScene(args, plan, frame);
  RenderOptions options;
  options.threads = args.threads;
  options.aovs = !args.aov_path.empty();
  const Framebuffer framebuffer = renderScene(scene, options);
  writeImage(framePath(plan, args.output_path, frame), framebuffer);
  if (options.aovs) writeAovFile(framePath(plan, args.aov_path, frame), scene, framebuffer, args.aov_options);
}

void renderPlan(const RenderArguments& args, const RenderPlan& plan) {
  // The camera moves, the object does not: one mesh serves every frame.
  if (!args.mesh_path.empty()) writePly(args.mesh_path, buildMesh(plan.scene.object));
  ProgressBar progress(int(plan.frames.size()), progressWanted(args.quiet));
  for (const int frame : plan.frames) {
    renderFrame(args, plan, frame);
    progress.frameDone();
  }
  progress.finish();
}

Scene loadScene(const RenderArguments& args) {
  try {
    return args.scene_path.empty() ? defaultScene() : loadSceneFile(args.scene_path);
  } catch (const SceneError& e) {
    // File-level errors already name the file; format errors start with the JSON path.
    const std::string source = args.scene_path.empty() ? "default scene" : args.scene_path;
    const std::string message = e.what();
    throw BadInput(message.rfind(source, 0) == 0 ? message : source + ": " + message);
  }
}

int runRender(const RenderArguments& args) {
  RenderPlan plan;
  try {
    plan = planRender(args, loadScene(args));
  } catch (const BadInput& e) {
    return fail(kExitBadInput, e.what());
  } catch (const ImageFileError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const FrameSequenceError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const RenderBudgetError& e) {
    return fail(kExitBadInput, e.what());
  }
  try {
    renderPlan(args, plan);
  } catch (const IoError& e) {
    return fail(kExitIoFailure, e.what());
  }
  return 0;
}

void addAovOptions(CLI::App& command, RenderArguments& args) {
  command.add_option("--aovs", args.aov_path, "also write the AOVs (RGBA, N, Z, depth.window, P, uv) to this OpenEXR file");
  const std::map<std::string, NormalSpace> spaces{{"eye", NormalSpace::kEye}, {"world", NormalSpace::kWorld}};
  command.add_option("--normal-space", args.aov_options.normal_space, "space of the N.X N.Y N.Z channels (default eye)")
      ->transform(CLI::CheckedTransformer(spaces));
  command.add_option("--depth-background", args.aov_options.depth_background,
                     "Z of background pixels (default +inf; Cycles uses 1e10)");
  command.add_option("--exr-compression", args.aov_options.compression, "AOV file compression (default zip)")
      ->transform(CLI::CheckedTransformer(exrCompressionNames()));
}

void addSequenceOptions(CLI::App& command, RenderArguments& args) {
  command.add_option("--frames", args.frames, "render frames A-B (or one frame N); paths take out.####.png or out.%04d.png");
  command.add_option("--orbit", args.orbit_degrees,
                     "turn the camera about world z through camera.center by DEGREES over the range "
                     "(frame f: DEGREES * (f - A) / (B - A + 1))");
  command.add_option("--shard", args.shard, "render only the frames whose index in the range is I modulo N (0-based I)");
  command.add_flag("-q,--quiet", args.quiet, "no progress bar");
}

}  // namespace

void addRenderCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* command = app.add_subcommand("render", "render a scene file to an image");
  command->add_option("scene", args->scene_path, "scene file (JSON); default: the built-in bumpy torus");
  command->add_option("-o,--output", args->output_path, "output image (.png, .tif, .exr, ...)")->required();
  command->add_option("--threads", args->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 1024));
  addAovOptions(*command, *args);
  addSequenceOptions(*command, *args);
  command->add_option("--export-mesh", args->mesh_path, "also write the mesh as drawn to this PLY file");
  command->add_option("--max-memory", args->max_memory, "refuse renders needing more (K, M, G, KiB, ...; default half the RAM)")
      ->transform(CLI::AsSizeValue(false));
  command->callback([args, &result] { result.exit_status = runRender(*args); });
}

}  // namespace ffraster
