// `ffraster bench [SCENE] [--frames N] [--threads N] [--layout L]`: how fast ffraster draws
// a scene.
//
// Contract: prepares the scene once (PreparedScene: every object's mesh built or read from
// its file; timed), then renders `frames` frames after one warm-up frame, each being what
// a frame costs: clear the framebuffer and draw every object (the 8-bit image is then in
// memory). Prints one JSON line: the median frame in ms, triangles, pixels, the
// preparation in ms (mesh_build_ms) and, for the median frame, the seconds per pipeline
// stage from DrawStatistics, summed over the objects. `--layout` draws the scene with one
// more piece of state that changes what set-up and the rasterizer interpolate (flat
// shading, two-sided lighting, the separate specular colour, or every AOV plane), so each
// layout's cost can be read against the plain draw of the same scene. `--layout textured`
// draws the first object (a torus or plane) with its texture coordinates
// (buildTexturedMesh) and a generated 256 x 256 checker, linear_mipmap_linear, repeated
// 8 x 32 times by the texture matrix, modulated. No comparison with OpenGL here (the
// product never links Mesa); bench/ffraster_bench does that.
#include "command_line.h"

#include <apps/option_text.h>

#include <io/mesh_file.h>
#include <raster/pipeline.h>
#include <raster/texture_object.h>
#include <scene/default_scene.h>
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

enum class BenchLayout { kScene, kFlat, kTwoSided, kSeparateSpecular, kAovs, kTextured };

struct BenchArguments {
  std::string scene_path;  // empty: the embedded default scene
  int frames = 10;
  int threads = 0;
  BenchLayout layout = BenchLayout::kScene;
};

const char* layoutName(BenchLayout layout) {
  switch (layout) {
    case BenchLayout::kScene: return "scene";
    case BenchLayout::kFlat: return "flat";
    case BenchLayout::kTwoSided: return "two_sided";
    case BenchLayout::kSeparateSpecular: return "separate_specular";
    case BenchLayout::kAovs: return "aovs";
    case BenchLayout::kTextured: return "textured";
  }
  return "scene";
}

// The scene's own state plus the layout's (AOVs are the framebuffer's, see runBench).
void applyLayout(BenchLayout layout, Scene& scene) {
  if (layout == BenchLayout::kFlat) scene.state.shade_model = ShadeModel::kFlat;
  if (layout == BenchLayout::kTwoSided) scene.light_model.two_side = true;
  if (layout == BenchLayout::kSeparateSpecular) scene.light_model.color_control = ColorControl::kSeparateSpecularColor;
}

// The textured layout's draw: the first object's textured mesh and its pipeline state.
class TexturedBenchDraw {
 public:
  explicit TexturedBenchDraw(const Scene& scene)
      : mesh_(buildTexturedMesh(scene.objects.front())), state_(pipelineStateFor(scene)) {
    constexpr int kSize = 256;
    std::vector<std::uint8_t> rgba;
    rgba.reserve(std::size_t(kSize) * kSize * 4);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const std::uint8_t v = ((x / 16 + y / 16) % 2) == 0 ? 60 : 230;
        rgba.insert(rgba.end(), {v, std::uint8_t(255 - v / 2), std::uint8_t(x), 255});
      }
    }
    state_.texture.enabled = true;
    state_.texture.object = std::make_shared<TextureObject>(kSize, kSize, rgba.data());
    state_.texture.sampler.min_filter = MinFilter::LinearMipmapLinear;
    state_.texture.matrix[0][0] = 8.0f;
    state_.texture.matrix[1][1] = 32.0f;
  }
  DrawStatistics draw(Framebuffer& framebuffer, int threads) const {
    const VertexArrays arrays{mesh_.positions.data(), mesh_.normals.data(), nullptr, mesh_.vertexCount(), nullptr,
                              mesh_.texcoords.data()};
    const FixedFunctionVertexShader shader(state_, arrays);
    return drawTriangles(state_, shader, mesh_.indices.data(), mesh_.indices.size(), framebuffer, {threads, 1});
  }

 private:
  Mesh mesh_;
  PipelineState state_;
};

struct TimedFrame {
  double ms;
  DrawStatistics stats;
};

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int runBench(const BenchArguments& args) {
  Scene scene;
  try {
    scene = args.scene_path.empty() ? defaultScene() : loadSceneFile(args.scene_path);
  } catch (const SceneError& e) {
    return fail(kExitBadInput, e.what());
  }
  applyLayout(args.layout, scene);
  const bool textured = args.layout == BenchLayout::kTextured;
  if (textured && (scene.objects.empty() || scene.objects.front().shape == Shape::kMesh)) {
    return fail(kExitBadInput, "bench --layout textured: the scene's first object must be a torus or a plane");
  }
  const int threads = args.threads > 0 ? args.threads : tbb::this_task_arena::max_concurrency();
  std::unique_ptr<PreparedScene> prepared;
  std::unique_ptr<TexturedBenchDraw> textured_draw;
  auto start = std::chrono::steady_clock::now();
  try {
    tbb::task_arena(threads).execute([&] {
      prepared = std::make_unique<PreparedScene>(scene, [](const SurfaceObject& o) { return readMeshObject(o); });
      if (textured) textured_draw = std::make_unique<TexturedBenchDraw>(prepared->scene());
    });
  } catch (const MeshFileError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const SceneError& e) {
    return fail(kExitBadInput, e.what());
  }
  const double mesh_ms = msSince(start);

  Framebuffer framebuffer(scene.image.width, scene.image.height);
  if (args.layout == BenchLayout::kAovs) framebuffer.enableAovs();
  std::vector<TimedFrame> frames;
  for (int f = 0; f <= args.frames; ++f) {  // frame 0 is the warm-up
    start = std::chrono::steady_clock::now();
    framebuffer.clear(scene.image.clear_color);
    const DrawStatistics stats = textured ? textured_draw->draw(framebuffer, threads) : prepared->draw(framebuffer, threads);
    if (f > 0) frames.push_back({msSince(start), stats});
  }
  std::sort(frames.begin(), frames.end(), [](const TimedFrame& a, const TimedFrame& b) { return a.ms < b.ms; });
  const TimedFrame& m = frames[frames.size() / 2];
  std::printf(
      "{\"scene\": \"%s\", \"layout\": \"%s\", \"threads\": %d, \"frames\": %d, \"median_frame_ms\": %.3f, "
      "\"triangles\": %llu, \"triangles_rasterized\": %llu, \"pixels\": %llu, "
      "\"vertex_ms\": %.3f, \"setup_ms\": %.3f, \"raster_ms\": %.3f, \"mesh_build_ms\": %.3f}\n",
      args.scene_path.empty() ? "default" : args.scene_path.c_str(), layoutName(args.layout), threads, args.frames, m.ms,
      (unsigned long long)m.stats.triangles_in, (unsigned long long)m.stats.triangles_rasterized,
      (unsigned long long)(std::uint64_t(scene.image.width) * scene.image.height),
      m.stats.vertex_seconds * 1e3, m.stats.setup_seconds * 1e3, m.stats.raster_seconds * 1e3, mesh_ms);
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<BenchArguments>();
  CLI::App* command = app.add_subcommand("bench", "time clear + draw of a scene, print one JSON line");
  command->add_option("scene", args->scene_path, "scene file (JSON); default: the built-in bumpy torus")
      ->type_name("SCENE");
  inIntegerRange(command->add_option("--frames", args->frames, "timed frames after one warm-up"), 1, 100000);
  inIntegerRange(command->add_option("--threads", args->threads, "worker threads (0: all cores)"), 0, 1024);
  const std::pair<const char*, BenchLayout> layouts[] = {{"scene", BenchLayout::kScene},
                                                         {"flat", BenchLayout::kFlat},
                                                         {"two_sided", BenchLayout::kTwoSided},
                                                         {"separate_specular", BenchLayout::kSeparateSpecular},
                                                         {"aovs", BenchLayout::kAovs},
                                                         {"textured", BenchLayout::kTextured}};
  addChoiceOption(*command, "--layout", args->layout, layouts,
                  "draw with this state added to the scene's (scene: as the file says; aovs: every AOV plane; textured: the first object with a "
                  "generated checker texture, linear_mipmap_linear)");
  command->callback([args, &result] { result.exit_status = runBench(*args); });
}

}  // namespace ffraster
