// `ffraster render [SCENE...] -o OUT [--aovs AOVS.exr] [--frames A-B --orbit DEG --shard I/N]
// [--skip-existing] ...`: scene files in; for each, a beauty image, optionally an OpenEXR file
// of AOVs and a PLY of the mesh, for one frame or a turntable sequence, out.
// Everything that can be refused (scenes, frame range, shard, every output path of every frame
// of the shard, the memory budget) is checked before rendering starts (render_plan.h), so bad
// input writes nothing and exits with status 2. A failure to write exits with status 3, a
// signal with 128 + N (command_line.h); nothing else is left half-done.
#include "command_line.h"

#include <apps/frame_pipeline.h>
#include <apps/option_text.h>
#include <apps/progress.h>
#include <apps/render_budget.h>
#include <apps/render_plan.h>
#include <io/file_writer.h>
#include <io/image_file.h>
#include <io/mesh_file.h>
#include <io/texture_file.h>
#include <scene/scene_file.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace ffraster {

namespace {

// Two framebuffers in flight (one drawing, one encoding) when the budget holds both; else one.
int framesInFlight(const RenderArguments& args, const RenderPlan& plan) {
  for (const ScenePlan& scene : plan.scenes) {
    const bool aovs = !args.aov_path.empty();
    const std::uint64_t second = Framebuffer::bytesNeeded(scene.scene.image.width, scene.scene.image.height, aovs);
    if (estimateRenderBytes(scene.scene, aovs) + second > args.max_memory) return 1;
  }
  return 2;
}

int planOrFail(const RenderArguments& args, RenderPlan& plan) {
  try {
    plan = planRender(args);
    return 0;
  } catch (const RenderInputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const ImageFileError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const FrameSequenceError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const RenderBudgetError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const MeshFileError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const TextureFileError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const SceneError& e) {  // a mesh object's normals the file does not have
    return fail(kExitBadInput, e.what());
  }
}

int runRender(const RenderArguments& args) {
  RenderPlan plan;
  if (const int status = planOrFail(args, plan); status != 0) return status;
  for (const ScenePlan& scene : plan.scenes) {
    for (const std::string& warning : scene.warnings) std::fprintf(stderr, "ffraster: warning: %s\n", warning.c_str());
  }
  const bool show_progress = progressWanted(args.quiet);
  if (args.skip_existing) {
    skipUpToDateOutputs(plan, args.aov_options, args.image_options);
    if (show_progress && plan.skipped_frames > 0) {
      std::fprintf(stderr, "ffraster: %d frame(s) already up to date, skipped\n", plan.skipped_frames);
    }
  }
  FramePipelineOptions options;
  options.threads = args.threads;
  options.frames_in_flight = framesInFlight(args, plan);
  options.aov_options = args.aov_options;
  options.image_options = args.image_options;
  ProgressBar progress(int(plan.frames.size()), show_progress);
  try {
    renderPlannedFrames(plan, options, progress);
  } catch (const IoError& e) {
    progress.finish();
    return fail(kExitIoFailure, e.what());
  }
  progress.finish();
  return 0;
}

// Every channel group io/aov_file.h writes, as --aov-channels names them.
const char* const kAovsHelp =
    "also write the AOVs to this OpenEXR file: RGBA, N, Z, depth.window, P, uv, id (id.object, id.primitive) "
    "and CryptoObject (Cryptomatte), or the groups --aov-channels names";

void addAovOptions(CLI::App& command, RenderArguments& args) {
  CLI::Option* aovs = command.add_option("--aovs", args.aov_path, kAovsHelp)->type_name("FILE");
  const std::vector<std::pair<std::string, NormalSpace>> spaces{{"eye", NormalSpace::kEye}, {"world", NormalSpace::kWorld}};
  addChoiceOption(command, "--normal-space", args.aov_options.normal_space, spaces,
                  "space of the N.X N.Y N.Z channels (default eye)");
  command.add_option("--depth-background", args.aov_options.depth_background,
                     "Z of background pixels (default +inf; Cycles uses 1e10)")
      ->type_name("Z");
  addChoiceOption(command, "--exr-compression", args.aov_options.compression, exrCompressionNames(),
                  "AOV file compression (default zip)");
  command.add_option("--aov-channels", args.aov_options.channels,
                     "write only these AOV channel groups, comma-separated: " + joinNames(aovChannelNames(), ", ") +
                         " (default all)")
      ->delimiter(',')
      ->type_name("GROUP,...")
      ->check(choiceValidator(aovChannelNames()))
      ->needs(aovs);
  const std::vector<std::pair<std::string, AovType>> types{{"float", AovType::kFloat}, {"half", AovType::kHalf}};
  addChoiceOption(command, "--aov-type", args.aov_options.type, types,
                  "half: N and uv as 16-bit HALF; Z, depth.window, P stay float (default float)");
}

// --exr-beauty: the R, G, B of every EXR written, the AOV file's and an .exr beauty's alike.
void addExrBeautyOption(CLI::App& command, RenderArguments& args) {
  const std::vector<std::string> names = {"linear", "display"};
  std::vector<std::string> values;
  for (const std::string& name : names) values.push_back(std::to_string(int(exrBeautyNames().at(name))));
  command.add_option_function<ExrBeauty>(
             "--exr-beauty",
             [&args](const ExrBeauty& beauty) {
               args.aov_options.beauty = beauty;
               args.image_options.exr_beauty = beauty;
             },
             "R G B of EXR files: linear (scene-linear Rec.709, the sRGB decode; default) or display "
             "(the 8-bit values / 255, tagged sRGB)")
      ->type_name(joinNames(names, "|"))
      ->transform(choiceValidator(names, values));
}

void addSequenceOptions(CLI::App& command, RenderArguments& args) {
  command.add_option("--frames", args.frames, "render frames A-B (or one frame N); paths take out.####.png or out.%04d.png")
      ->type_name("A-B");
  command.add_option("--orbit", args.orbit_degrees,
                     "turn the camera about camera.up through camera.center by DEGREES over the range "
                     "(frame f: DEGREES * (f - A) / (B - A + 1))")
      ->type_name("DEGREES");
  command.add_option("--orbit-range", args.orbit_range,
                     "the frames A-B the orbit spans, when --frames is one chunk of them (default: --frames)")
      ->type_name("A-B");
  command.add_option("--shard", args.shard, "render only the frames whose index in the range is I modulo N (0-based I)")
      ->type_name("I/N");
  command.add_flag("--skip-existing", args.skip_existing,
                   "render only frames whose files are missing, damaged or made from another scene or camera");
  command.add_flag("-q,--quiet", args.quiet, "no progress bar");
}

}  // namespace

void addRenderCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<RenderArguments>();
  args->max_memory = defaultMemoryLimit();
  CLI::App* command = app.add_subcommand("render", "render a scene file to an image");
  command->add_option("scene", args->scene_paths,
                      "scene files (JSON); default: the built-in bumpy torus. With several, paths need {name}")
      ->type_name("SCENE");
  command->add_option("-o,--output", args->output_path,
                      "output image (.png, .tif, .exr, ...); {name}: the scene file's stem")
      ->type_name("FILE");  // required, checked by runRender: an unknown option is reported first
  inIntegerRange(command->add_option("--threads", args->threads, "worker threads (0: all cores)"), 0, 1024);
  inIntegerRange(command->add_option("--png-compression", args->image_options.png_compression,
                                     "zlib level of PNG output, 0 (none, fastest) to 9 (smallest); default " +
                                         std::to_string(kDefaultPngCompression)),
                 0, 9);
  command->add_flag("--fit", args->fit,
                    "frame every object: as if the scene's camera said \"fit\": true (docs/scene-format.md)");
  addAovOptions(*command, *args);
  addExrBeautyOption(*command, *args);
  addSequenceOptions(*command, *args);
  command->add_option("--export-mesh", args->mesh_path, "also write the mesh as drawn to this PLY file")
      ->type_name("FILE");
  CLI::Validator size = CLI::AsSizeValue(false);
  command->add_option("--max-memory", args->max_memory,
                      "refuse renders needing more: bytes, or with a unit K, M, G, KiB, ... (default half the RAM)")
      ->type_name("SIZE")
      ->transform(size.description(""));
  command->callback([args, &result] {
    result.exit_status = args->output_path.empty() ? fail(kExitBadInput, "--output is required: the image to write, e.g. -o out.png")
                                                   : runRender(*args);
  });
}

}  // namespace ffraster
