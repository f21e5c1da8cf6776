// ffraster: the command-line tool. Thin: parses the command line with CLI11 and calls
// the library. Exit status: 0 success, 2 bad input (scene, command line, output path),
// 1 anything else. Errors go to stderr as "ffraster: error: ...".
#include <raster/framebuffer.h>
#include <scene/default_scene.h>
#include <scene/image_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace {

constexpr int kExitBadInput = 2;

int fail(int status, const std::string& message) {
  std::fprintf(stderr, "ffraster: error: %s\n", message.c_str());
  return status;
}

struct RenderArguments {
  std::string scene_path;  // empty: the embedded default scene
  std::string output_path;
  int threads = 0;
};

int runRender(const RenderArguments& args) {
  using namespace ffraster;
  Scene scene;
  try {
    scene = args.scene_path.empty() ? defaultScene() : loadSceneFile(args.scene_path);
    checkImageOutputPath(args.output_path);
  } catch (const SceneError& e) {
    const std::string source = args.scene_path.empty() ? "default scene" : args.scene_path;
    return fail(kExitBadInput, source + ": " + e.what());
  } catch (const ImageFileError& e) {
    return fail(kExitBadInput, e.what());
  }
  RenderOptions options;
  options.threads = args.threads;
  const Framebuffer framebuffer = renderScene(scene, options);
  writeImage(args.output_path, framebuffer);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ffraster: OpenGL 2.1 fixed-function lighting on the CPU, bit for bit"};
  app.require_subcommand(1);
  RenderArguments render;
  CLI::App* render_command = app.add_subcommand("render", "render a scene file to an image");
  render_command->add_option("scene", render.scene_path, "scene file (JSON); default: the built-in bumpy torus");
  render_command->add_option("-o,--output", render.output_path, "output image (.png, .tif, .exr, ...)")->required();
  render_command->add_option("--threads", render.threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(kExitBadInput, e.what());
  }
  try {
    if (*render_command) return runRender(render);
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}
