// `ffraster render [SCENE] -o OUT [--threads N]`: a scene file in, an image out.
// Everything that can be refused is checked before rendering starts, so bad input
// writes nothing.
#include "command_line.h"

#include <scene/default_scene.h>
#include <scene/image_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <memory>

namespace ffraster {

namespace {

struct RenderArguments {
  std::string scene_path;  // empty: the embedded default scene
  std::string output_path;
  int threads = 0;
};

int runRender(const RenderArguments& args) {
  Scene scene;
  try {
    scene = args.scene_path.empty() ? defaultScene() : loadSceneFile(args.scene_path);
    checkImageOutputPath(args.output_path);
  } catch (const SceneError& e) {
    // File-level errors already name the file; format errors start with the JSON path.
    const std::string source = args.scene_path.empty() ? "default scene" : args.scene_path;
    const std::string message = e.what();
    return fail(kExitBadInput, message.rfind(source, 0) == 0 ? message : source + ": " + message);
  } catch (const ImageFileError& e) {
    return fail(kExitBadInput, e.what());
  }
  RenderOptions options;
  options.threads = args.threads;
  writeImage(args.output_path, renderScene(scene, options));
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* command = app.add_subcommand("render", "render a scene file to an image");
  command->add_option("scene", args->scene_path, "scene file (JSON); default: the built-in bumpy torus");
  command->add_option("-o,--output", args->output_path, "output image (.png, .tif, .exr, ...)")->required();
  command->add_option("--threads", args->threads, "worker threads (0: all cores)")->check(CLI::Range(0, 1024));
  command->callback([args, &result] { result.exit_status = runRender(*args); });
}

}  // namespace ffraster
