// ffraster_bench: ffraster against Mesa llvmpipe on the benchmark scenes, side by side.
//
// Contract: for each scene (bench/*.json, or the files given) builds the mesh once (timed:
// buildMesh, and the vertex-shader path = parameter grid + SurfaceVertexShader over every
// vertex, shaded block by block as the pipeline does), then renders frames alternating llvmpipe (clear + draw + glFinish on a kept
// context with the mesh in VBOs), ffraster with --threads N and ffraster with 1 thread
// (clear + drawTriangles into a kept Framebuffer: the 8-bit image is then in memory).
// After `--warmup` frames of each it prints the median frame time of each, the ratio
// llvmpipe / ffraster and the 1 -> N thread speed-up. `--write FILE` replaces the table
// between the bench-table markers of FILE (docs/performance.md) with this run's, machine
// and date included, so the documented figures always come from one command.
#include <bench/gl_bench.h>

#include <io/mesh_file.h>
#include <raster/pipeline.h>
#include <raster/vertex_stage.h>
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>
#include <scene/surface_vertex_shader.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ffraster::bench {

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsOf(const std::function<void()>& work) {
  const auto start = Clock::now();
  work();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct Arguments {
  std::vector<std::string> scenes;
  int frames = 7;
  int warmup = 2;
  int threads = 2;
  std::string write_path;
};

struct SceneResult {
  std::string name;
  std::uint64_t triangles = 0, pixels = 0;
  double mesh_ms = 0, vertex_shader_path_ms = 0;
  double llvmpipe_ms = 0, ffraster_ms = 0, ffraster_1t_ms = 0;
  double identical_fraction = 0;  // share of identical RGBA bytes, a sanity check
};

// ffraster's frame: the same work PreparedScene::render does, minus allocating the
// framebuffer.
class FfrasterFrame {
 public:
  explicit FfrasterFrame(const PreparedScene& prepared)
      : prepared_(prepared), framebuffer_(prepared.scene().image.width, prepared.scene().image.height) {}
  void frame(int threads) {
    framebuffer_.clear(prepared_.scene().image.clear_color);
    prepared_.draw(framebuffer_, threads);
  }
  const Plane<std::uint8_t>& color() const { return framebuffer_.color(); }

 private:
  const PreparedScene& prepared_;
  Framebuffer framebuffer_;
};

// Parameter grid plus the programmable stage over every vertex, on `threads` threads.
double vertexShaderPathMs(const Scene& scene, int threads) {
  return millisecondsOf([&] {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      const SurfaceObject& object = scene.objects.front();
      const Mesh grid = buildParameterGrid(object);
      const PipelineState state = pipelineStateFor(scene, object);
      const SurfaceVertexShader shader(state, object, grid.uvs.data(), grid.uvs.size());
      // Each task shades its range through a small buffer, as the pipeline consumes shaded
      // vertices block by block (a mesh-sized ShadedVertex array would mostly time page
      // faults); the checksum keeps the results alive.
      std::atomic<std::uint32_t> checksum{0};
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid.uvs.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          constexpr std::size_t kStep = 256;
                          ShadedVertex out[kStep];
                          std::uint32_t sum = 0;
                          for (std::size_t first = r.begin(); first < r.end(); first += kStep) {
                            const std::size_t count = std::min(kStep, r.end() - first);
                            shader.shade(first, count, out);
                            for (std::size_t k = 0; k < count; ++k) {
                              std::uint32_t bits = 0;
                              std::memcpy(&bits, &out[k].front.primary.x, sizeof bits);
                              sum += bits;
                            }
                          }
                          checksum += sum;
                        });
      volatile std::uint32_t sink = checksum.load();
      (void)sink;
    });
  });
}

double identicalFraction(const std::vector<std::uint8_t>& a, const Plane<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) return 0.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  return double(same) / double(a.size());
}

SceneResult benchScene(const std::string& path, const Arguments& args) {
  SceneResult result;
  result.name = path.substr(path.find_last_of('/') + 1);
  const Scene scene = loadSceneFile(path);
  if (scene.objects.size() != 1 || scene.objects.front().evaluate != Evaluation::kMesh) {
    throw std::invalid_argument(path + ": the bench compares one-object scenes drawn from arrays");
  }
  // Building the surface, or reading the model file (then "vertex-shader path" is not timed).
  std::unique_ptr<PreparedScene> prepared;
  {
    tbb::task_arena arena(args.threads);
    result.mesh_ms = millisecondsOf([&] {
      arena.execute([&] {
        prepared = std::make_unique<PreparedScene>(scene, [](const SurfaceObject& o) { return readMeshObject(o); });
      });
    });
  }
  const bool mesh_file = scene.objects.front().shape == Shape::kMesh;
  result.vertex_shader_path_ms = mesh_file ? 0.0 : vertexShaderPathMs(scene, args.threads);
  const Mesh& mesh = prepared->geometry(0);
  result.triangles = mesh.triangleCount();
  result.pixels = std::uint64_t(scene.image.width) * scene.image.height;

  GlBenchRenderer gl(scene, mesh);
  FfrasterFrame ff(*prepared);
  std::vector<double> gl_ms, ff_ms, ff1_ms;
  for (int f = 0; f < args.warmup + args.frames; ++f) {
    const double g = millisecondsOf([&] { gl.frame(); });
    const double n = millisecondsOf([&] { ff.frame(args.threads); });
    const double one = millisecondsOf([&] { ff.frame(1); });
    if (f < args.warmup) continue;
    gl_ms.push_back(g);
    ff_ms.push_back(n);
    ff1_ms.push_back(one);
  }
  result.llvmpipe_ms = median(gl_ms);
  result.ffraster_ms = median(ff_ms);
  result.ffraster_1t_ms = median(ff1_ms);
  result.identical_fraction = identicalFraction(gl.readPixels(), ff.color());
  return result;
}

std::string machineDescription() {
  std::string model = "unknown CPU";
  if (FILE* pipe = popen("lscpu 2>/dev/null", "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, pipe)) {
      std::string s(line);
      if (s.rfind("Model name:", 0) == 0) {
        model = s.substr(s.find(':') + 1);
        model.erase(0, model.find_first_not_of(" \t"));
        model.erase(model.find_last_not_of(" \t\n") + 1);
      }
    }
    pclose(pipe);
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

std::string today() {
  char buffer[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d", std::localtime(&now));
  return buffer;
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string markdownTable(const std::vector<SceneResult>& results, const Arguments& args,
                          const std::string& renderer) {
  std::ostringstream out;
  out << "Measured " << today() << " on " << machineDescription() << "; llvmpipe: " << renderer
      << "; ffraster with " << args.threads << " threads; median of " << args.frames
      << " frames after " << args.warmup
      << " warm-up frames, alternating; glibc's mmap and trim thresholds at 1 GiB (llvmpipe's "
         "freed frame memory stays in the process).\n\n"
      << "| scene | triangles | pixels | llvmpipe ms | ffraster ms | ratio (x llvmpipe) | "
         "ffraster 1 thread ms | speed-up 1 -> "
      << args.threads << " | buildMesh / file read ms | vertex-shader path ms | identical bytes |\n"
      << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SceneResult& r : results) {
    out << "| " << r.name << " | " << r.triangles << " | " << r.pixels << " | "
        << format("%.1f", r.llvmpipe_ms) << " | " << format("%.1f", r.ffraster_ms) << " | "
        << format("%.2f", r.llvmpipe_ms / r.ffraster_ms) << " | " << format("%.1f", r.ffraster_1t_ms)
        << " | " << format("%.2f", r.ffraster_1t_ms / r.ffraster_ms) << " | "
        << format("%.1f", r.mesh_ms) << " | "
        << (r.vertex_shader_path_ms > 0.0 ? format("%.1f", r.vertex_shader_path_ms) : std::string("-")) << " | "
        << format("%.2f%%", 100.0 * r.identical_fraction) << " |\n";
  }
  return out.str();
}

// Replaces the text between the markers (or appends the markers) in `path`.
void writeTable(const std::string& path, const std::string& table) {
  const std::string begin = "<!-- bench-table:begin -->", end = "<!-- bench-table:end -->";
  std::string text;
  {
    std::ifstream in(path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  const std::size_t b = text.find(begin), e = text.find(end);
  const std::string block = begin + "\n" + table + end;
  if (b == std::string::npos || e == std::string::npos || e < b) {
    text += "\n" + block + "\n";
  } else {
    text.replace(b, e + end.size() - b, block);
  }
  std::ofstream(path) << text;
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--frames") args.frames = std::stoi(value());
    else if (a == "--warmup") args.warmup = std::stoi(value());
    else if (a == "--threads") args.threads = std::stoi(value());
    else if (a == "--write") args.write_path = value();
    else args.scenes.push_back(a);
  }
  if (args.scenes.empty()) {
    for (const char* name : {"hd_262k.json", "hd_4m.json", "4k_262k.json"}) {
      args.scenes.push_back(std::string(FFRASTER_BENCH_DIR) + "/" + name);
    }
  }
  if (args.frames < 1 || args.threads < 1) throw std::invalid_argument("--frames and --threads must be >= 1");
  return args;
}

}  // namespace

}  // namespace ffraster::bench

int main(int argc, char** argv) {
  using namespace ffraster::bench;
  try {
    const Arguments args = parseArguments(argc, argv);
    keepFreedMemoryInProcess();  // before any GL context: llvmpipe at its best (gl_bench.h)
    std::vector<SceneResult> results;
    std::string renderer;
    for (const std::string& path : args.scenes) {
      results.push_back(benchScene(path, args));
      const SceneResult& r = results.back();
      std::printf("%-14s tris %8llu  llvmpipe %8.2f ms  ffraster(%d) %8.2f ms  ratio %5.2fx  "
                  "ffraster(1) %8.2f ms  speed-up %4.2fx  mesh %7.1f ms  vs-path %7.1f ms  same %.2f%%\n",
                  r.name.c_str(), (unsigned long long)r.triangles, r.llvmpipe_ms, args.threads,
                  r.ffraster_ms, r.llvmpipe_ms / r.ffraster_ms, r.ffraster_1t_ms,
                  r.ffraster_1t_ms / r.ffraster_ms, r.mesh_ms, r.vertex_shader_path_ms,
                  100.0 * r.identical_fraction);
      std::fflush(stdout);
    }
    if (!args.write_path.empty()) {
      // One throwaway context just to name the driver in the table.
      ffraster::Scene probe = ffraster::loadSceneFile(args.scenes.front());
      probe.image.width = probe.image.height = 1;
      renderer = GlBenchRenderer(probe, ffraster::Mesh{}).renderer();
      writeTable(args.write_path, markdownTable(results, args, renderer));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffraster_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
