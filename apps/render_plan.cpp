// Render plan: see render_plan.h for the contract.
#include <apps/render_plan.h>

#include <apps/frame_stamp.h>
#include <apps/render_budget.h>
#include <io/image_file.h>
#include <io/mesh_file.h>
#include <io/texture_file.h>
#include <scene/default_scene.h>
#include <scene/scene_bounds.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <filesystem>
#include <set>
#include <unistd.h>

namespace ffraster {

namespace {

constexpr const char* kNameField = "{name}";
constexpr const char* kDefaultSceneName = "default_scene";

bool hasNameField(const std::string& path) { return path.find(kNameField) != std::string::npos; }

std::string expandName(std::string path, const std::string& name) {
  for (std::size_t at = path.find(kNameField); at != std::string::npos; at = path.find(kNameField, at + name.size())) {
    path.replace(at, std::string(kNameField).size(), name);
  }
  return path;
}

Scene loadScene(const std::string& path, bool fit) {
  const SceneReadOptions options{fit};
  try {
    return path.empty() ? parseScene(defaultSceneJson(), options) : loadSceneFile(path, options);
  } catch (const SceneError& e) {
    // File-level errors already name the file; format errors start with the JSON path.
    const std::string source = path.empty() ? "default scene" : path;
    const std::string message = e.what();
    throw RenderInputError(message.rfind(source, 0) == 0 ? message : source + ": " + message);
  }
}

void checkMeshOutputPath(const std::string& path) {
  const std::filesystem::path target(path);
  if (target.extension() != ".ply") throw RenderInputError(path + ": the mesh is written as PLY; the name must end in .ply");
  const std::string directory = target.parent_path().empty() ? "." : target.parent_path().string();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw RenderInputError(path + ": directory " + directory + " does not exist");
  }
  if (::access(directory.c_str(), W_OK) != 0) throw RenderInputError(path + ": directory " + directory + " is not writable");
  if (std::filesystem::is_directory(target, error)) throw RenderInputError(path + ": is a directory");
}

void checkPatterns(const RenderArguments& args, const FrameRange& range) {
  const bool several_scenes = args.scene_paths.size() > 1;
  for (const std::string* path : {&args.output_path, &args.aov_path, &args.mesh_path}) {
    if (path->empty()) continue;
    if (several_scenes && !hasNameField(*path)) {
      throw RenderInputError(*path + ": " + std::to_string(args.scene_paths.size()) +
                             " scenes need {name} in the name (out/{name}.png)");
    }
    if (path != &args.mesh_path && range.count() > 1 && !hasFramePattern(*path)) {
      throw RenderInputError(*path + ": " + std::to_string(range.count()) +
                             " frames need a frame pattern in the name (out.####.png or out.%04d.png)");
    }
  }
  if (!args.aov_path.empty() && args.aov_path == args.output_path) {
    throw RenderInputError(args.aov_path + ": the AOV file and the beauty image need different names");
  }
}

bool recordsStamps(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".png" || extension == ".exr";
}

void checkSkipExisting(const RenderArguments& args) {
  if (args.skip_existing && !recordsStamps(args.output_path)) {
    throw RenderInputError(args.output_path + ": --skip-existing needs PNG or EXR output, the formats that record the scene hash");
  }
}

// Each output path once in the whole plan: two frames or scenes writing one file is a mistake.
class OutputPaths {
 public:
  void add(const std::string& path) {
    const std::string normal = std::filesystem::absolute(path).lexically_normal().string();
    if (!seen_.insert(normal).second) throw RenderInputError(path + ": two outputs of this render would write this file");
  }

 private:
  std::set<std::string> seen_;
};

std::string framePath(const std::string& pattern, bool sequence, int frame, const std::string& name) {
  return expandName(sequence ? expandFramePattern(pattern, frame) : pattern, name);
}

std::string sceneName(const std::string& scene_path) {
  return scene_path.empty() ? kDefaultSceneName : std::filesystem::path(scene_path).stem().string();
}

FrameRange orbitRange(const RenderArguments& args, const FrameRange& range) {
  if (args.orbit_range.empty()) return range;
  const FrameRange orbit = parseFrameRange(args.orbit_range);
  if (range.first < orbit.first || range.last > orbit.last) {
    throw RenderInputError("--frames " + args.frames + " is not inside --orbit-range " + args.orbit_range);
  }
  return orbit;
}

// Mesh files and textures are read now, so a bad one writes nothing; each may use what is left of the budget.
void prepareScene(ScenePlan& plan, bool aovs, std::uint64_t max_memory) {
  checkRenderBudget(plan.scene, aovs, max_memory);
  std::uint64_t loaded = 0;
  const MeshReader read_within_budget = [&](const SurfaceObject& object) {
    const std::uint64_t used = estimateRenderBytes(plan.scene, aovs, loaded);
    Mesh mesh = readMeshObject(object, max_memory > used ? max_memory - used : 0);
    // normals: the file's or computed; embedded images: their encoded bytes
    loaded += meshArrayBytes(mesh.vertexCount(), true, mesh.triangleCount(), !mesh.colors.empty(), !mesh.texcoords.empty());
    for (const FileMaterial& material : mesh.materials) {
      if (material.base_color_texture) loaded += material.base_color_texture->encoded.size();
    }
    return mesh;
  };
  // A texture and its mip chain, within what is left (io/texture_file.h checks the header first).
  const TextureReader read_texture_within_budget = [&](const FileTexture& image) {
    const std::uint64_t used = estimateRenderBytes(plan.scene, aovs, loaded);
    std::shared_ptr<const TextureObject> texture = readTextureObject(image, max_memory > used ? max_memory - used : 0);
    loaded += texture->texels().size();
    return texture;
  };
  plan.prepared = std::make_shared<const PreparedScene>(plan.scene, read_within_budget, read_texture_within_budget);
  checkRenderBudget(plan.scene, aovs, max_memory, loaded);
}

// The scene's objects whose world-space box holds some frame's eye: drawn from inside, an
// object usually hides the rest.
std::vector<std::string> eyeInsideWarnings(const ScenePlan& scene, const std::vector<FramePlan>& frames, int first) {
  const std::vector<Bounds> bounds = objectWorldBounds(*scene.prepared);
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    for (std::size_t f = std::size_t(first); f < frames.size(); ++f) {
      const glm::vec3 eye = frames[f].camera.eye;
      if (!bounds[i].contains(glm::dvec3(eye))) continue;
      warnings.push_back(scene.source + ": the eye (" + std::to_string(eye.x) + ", " + std::to_string(eye.y) + ", " +
                         std::to_string(eye.z) + ") of frame " + std::to_string(frames[f].frame) +
                         " is inside the bounds of object '" + scene.scene.objects[i].name +
                         "'; it may hide the scene (camera.fit or --fit frames every object)");
      break;
    }
  }
  return warnings;
}

void addScene(RenderPlan& plan, const RenderArguments& args, const std::string& scene_path,
              const FrameRange& orbit, const std::vector<int>& frames, OutputPaths& outputs) {
  ScenePlan scene;
  scene.name = sceneName(scene_path);
  scene.scene = loadScene(scene_path, args.fit);
  scene.source = scene_path.empty() ? "default scene" : scene_path;
  const bool sequence = !args.frames.empty();
  const std::size_t first_frame = plan.frames.size();
  for (const int frame : frames) {
    FramePlan job;
    job.scene = int(plan.scenes.size());
    job.frame = frame;
    job.beauty_path = framePath(args.output_path, sequence, frame, scene.name);
    checkImageOutputPath(job.beauty_path);
    outputs.add(job.beauty_path);
    if (!args.aov_path.empty()) {
      job.aov_path = framePath(args.aov_path, sequence, frame, scene.name);
      checkAovOutputPath(job.aov_path);
      outputs.add(job.aov_path);
      job.write_aovs = true;
    }
    plan.frames.push_back(std::move(job));
  }
  if (!args.mesh_path.empty()) {
    scene.mesh_path = expandName(args.mesh_path, scene.name);
    checkMeshOutputPath(scene.mesh_path);
    outputs.add(scene.mesh_path);
  }
  try {
    prepareScene(scene, !args.aov_path.empty(), args.max_memory);
  } catch (const SceneError& e) {  // a mesh's missing normals, a camera.fit refused
    throw RenderInputError(scene.source + ": " + e.what());
  }
  // Preparing fits the camera (camera.fit); the orbit turns the fitted one.
  scene.scene.camera = scene.prepared->scene().camera;
  for (std::size_t f = first_frame; f < plan.frames.size(); ++f) {
    FramePlan& job = plan.frames[f];
    job.camera = orbitCamera(scene.scene.camera, orbitAngleDegrees(orbit, args.orbit_degrees, job.frame));
  }
  scene.warnings = eyeInsideWarnings(scene, plan.frames, int(first_frame));
  for (const std::string& warning : normalScaleWarnings(scene.scene)) scene.warnings.push_back(scene.source + ": " + warning);
  plan.scenes.push_back(std::move(scene));
}

}  // namespace

RenderPlan planRender(const RenderArguments& args) {
  const FrameRange range = args.frames.empty() ? FrameRange{} : parseFrameRange(args.frames);
  const std::vector<int> frames = shardFrames(range, parseShard(args.shard));
  checkPatterns(args, range);
  checkSkipExisting(args);
  const FrameRange orbit = orbitRange(args, range);
  RenderPlan plan;
  OutputPaths outputs;
  const std::vector<std::string> scene_paths = args.scene_paths.empty() ? std::vector<std::string>{""} : args.scene_paths;
  for (const std::string& scene_path : scene_paths) addScene(plan, args, scene_path, orbit, frames, outputs);
  return plan;
}

Scene frameScene(const RenderPlan& plan, const FramePlan& frame) {
  Scene scene = plan.scenes[frame.scene].scene;
  scene.camera = frame.camera;
  return scene;
}

void skipUpToDateOutputs(RenderPlan& plan, const AovFileOptions& aov_options, const ImageWriteOptions& image_options) {
  std::vector<FramePlan> pending;
  for (FramePlan& frame : plan.frames) {
    const Scene scene = frameScene(plan, frame);
    frame.write_beauty = !fileHasStamp(frame.beauty_path, beautyStamp(scene, frame.beauty_path, image_options));
    frame.write_aovs = !frame.aov_path.empty() && !fileHasStamp(frame.aov_path, aovStamp(scene, aov_options));
    if (frame.write_beauty || frame.write_aovs) {
      pending.push_back(std::move(frame));
    } else {
      ++plan.skipped_frames;
    }
  }
  plan.frames = std::move(pending);
}

}  // namespace ffraster
