// Depth and normals of one frame: ffraster's AOV draw against Intel Embree 3's primary
// rays, the CPU alternative a computer-vision user would pick (Open3D's RaycastingScene
// and trimesh call Embree for depth maps).
//
//   build/bench/ffraster_embree_bench [SCENE.json ...] [--frames N] [--threads N]
//
// Contract: for each scene (default bench/hd_262k.json and bench/4k_262k.json; one torus
// or plane object without a transform, a perspective camera), both renderers get the same
// triangles and vertex normals (buildMesh) and the same threads. Timed per frame:
// - ffraster: clear + draw with the AOV planes, then the eye-depth plane derived from the
//   eye positions (-P.z, +inf on the background), as the Python module hands it out; the
//   normals are the AOV plane itself.
// - Embree: one ray per pixel centre, coherent packets of 16 rays (4 x 4 pixels,
//   rtcIntersect16 with RTC_INTERSECT_CONTEXT_FLAG_COHERENT), the eye depth (the ray's
//   direction has unit length along the view axis, so t is the depth) and the normal
//   interpolated from the vertex normals and normalised, over every tile of 4 x 4 pixels
//   in parallel. The BVH is built once, not timed (rtcCommitScene), as the mesh is for
//   ffraster.
// The frames alternate between the two after a warm-up of each; medians are printed as
// one JSON line per scene, with the share of pixels both cover and, of those, the share
// whose depths agree to 1e-4 relative (a check that both computed the same picture: the
// rest lie on silhouettes, where a pixel centre falls on different sides of an edge
// snapped to 1/256 pixel and of the exact one).
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>
#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef FFRASTER_BENCH_DIR
#define FFRASTER_BENCH_DIR "bench"
#endif

namespace {

using namespace ffraster;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

struct DepthNormals {
  std::vector<float> depth;  // eye depth, +inf on the background
  std::vector<glm::vec3> normal;
};

// A camera's primary rays: origin and, for pixel (x, y), the direction whose component
// along the view axis is 1 (so a hit's t is its eye depth).
struct PrimaryRays {
  glm::vec3 origin, forward, right, up;  // right and up scaled to one pixel
  float x0, y0;                          // the direction's offsets at pixel (0, 0)'s centre

  PrimaryRays(const Camera& camera, int width, int height) : origin(camera.eye) {
    forward = glm::normalize(camera.center - camera.eye);
    const glm::vec3 side = glm::normalize(glm::cross(forward, camera.up));
    const glm::vec3 true_up = glm::cross(side, forward);
    const float half_height = std::tan(glm::radians(camera.fovy) * 0.5f);
    const float pixel = 2.0f * half_height / float(height);
    right = side * pixel;
    up = -true_up * pixel;  // rows go down
    x0 = (0.5f - 0.5f * float(width));
    y0 = (0.5f - 0.5f * float(height));
  }
  glm::vec3 direction(int x, int y) const { return forward + right * (x0 + float(x)) + up * (y0 + float(y)); }
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const Mesh& mesh) : mesh_(mesh) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    scene_ = rtcNewScene(device_);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.positions.size()));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      for (int c = 0; c < 3; ++c) vertices[3 * i + c] = mesh.positions[i][c];
    }
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), mesh.triangleCount()));
    std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Depth and normals of every pixel, 4 x 4 pixels a packet.
  void trace(const PrimaryRays& rays, int width, int height, DepthNormals& out) const {
    out.depth.assign(std::size_t(width) * height, std::numeric_limits<float>::infinity());
    out.normal.assign(std::size_t(width) * height, glm::vec3(0.0f));
    tbb::parallel_for(tbb::blocked_range2d<int>(0, (height + 3) / 4, 4, 0, (width + 3) / 4, 16),
                      [&](const tbb::blocked_range2d<int>& r) {
                        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
                          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
                            tracePacket(rays, width, height, 4 * tx, 4 * ty, out);
                          }
                        }
                      });
  }

 private:
  void tracePacket(const PrimaryRays& rays, int width, int height, int x0, int y0, DepthNormals& out) const {
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (int k = 0; k < 16; ++k) {
      const int x = x0 + (k & 3), y = y0 + (k >> 2);
      valid[k] = x < width && y < height ? -1 : 0;
      const glm::vec3 d = rays.direction(x, y);
      packet.ray.org_x[k] = rays.origin.x;
      packet.ray.org_y[k] = rays.origin.y;
      packet.ray.org_z[k] = rays.origin.z;
      packet.ray.dir_x[k] = d.x;
      packet.ray.dir_y[k] = d.y;
      packet.ray.dir_z[k] = d.z;
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
      packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = ~0u;
      packet.ray.id[k] = unsigned(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(valid, scene_, &context, &packet);
    for (int k = 0; k < 16; ++k) {
      if (!valid[k] || packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      const std::size_t pixel = std::size_t(y0 + (k >> 2)) * width + std::size_t(x0 + (k & 3));
      const std::uint32_t* corner = &mesh_.indices[3 * std::size_t(packet.hit.primID[k])];
      const float u = packet.hit.u[k], v = packet.hit.v[k];
      const glm::vec3 n = mesh_.normals[corner[0]] * (1.0f - u - v) + mesh_.normals[corner[1]] * u +
                          mesh_.normals[corner[2]] * v;
      out.depth[pixel] = packet.ray.tfar[k];
      out.normal[pixel] = glm::normalize(n);
    }
  }

  const Mesh& mesh_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// ffraster's frame: clear + draw with AOVs, then the eye depth from the eye positions.
void drawDepthNormals(const PreparedScene& prepared, const Scene& scene, Framebuffer& framebuffer, int threads,
                      std::vector<float>& depth) {
  framebuffer.clear(scene.image.clear_color);
  prepared.draw(framebuffer, threads);
  const Plane<glm::vec3>& position = framebuffer.aovs().eye_position;
  depth.resize(position.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, position.size(), 1 << 16), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      depth[i] = position[i] != glm::vec3(0.0f) ? -position[i].z : std::numeric_limits<float>::infinity();
    }
  });
}

void checkScene(const Scene& scene, const std::string& path) {
  if (scene.objects.size() != 1 || scene.objects[0].shape == Shape::kMesh || !scene.objects[0].transform.empty() ||
      scene.camera.projection != Projection::kPerspective || scene.camera.frustum) {
    throw std::runtime_error(path + ": needs one torus or plane without a transform and a perspective camera");
  }
}

void benchScene(const std::string& path, int frames, int threads) {
  const Scene scene = loadSceneFile(path);
  checkScene(scene, path);
  const int width = scene.image.width, height = scene.image.height;
  const Mesh mesh = buildMesh(scene.objects[0]);
  const PreparedScene prepared(scene, nullptr);
  Framebuffer framebuffer(width, height);
  framebuffer.enableAovs();
  std::vector<float> depth;

  auto build_start = Clock::now();
  const EmbreeScene embree(mesh);
  const double bvh_ms = msSince(build_start);
  const PrimaryRays rays(scene.camera, width, height);
  DepthNormals traced;

  std::vector<double> ffraster_ms, embree_ms;
  for (int f = 0; f <= frames; ++f) {  // frame 0 warms both up
    auto start = Clock::now();
    drawDepthNormals(prepared, scene, framebuffer, threads, depth);
    const double ours = msSince(start);
    start = Clock::now();
    embree.trace(rays, width, height, traced);
    const double theirs = msSince(start);
    if (f == 0) continue;
    ffraster_ms.push_back(ours);
    embree_ms.push_back(theirs);
  }

  std::size_t both = 0, either = 0, agreeing = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const bool a = std::isfinite(depth[i]), b = std::isfinite(traced.depth[i]);
    either += a || b;
    if (!a || !b) continue;
    ++both;
    agreeing += std::fabs(depth[i] - traced.depth[i]) <= 1e-4f * depth[i];
  }
  const double ours = median(ffraster_ms), theirs = median(embree_ms);
  std::printf(
      "{\"scene\": \"%s\", \"threads\": %d, \"frames\": %d, \"triangles\": %zu, \"ffraster_ms\": %.2f, "
      "\"embree_ms\": %.2f, \"ratio\": %.2f, \"embree_bvh_build_ms\": %.1f, \"pixels_both_cover\": %.5f, "
      "\"depth_agrees\": %.5f}\n",
      path.c_str(), threads, frames, mesh.triangleCount(), ours, theirs, theirs / ours, bvh_ms,
      either ? double(both) / double(either) : 1.0, both ? double(agreeing) / double(both) : 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenes;
  int frames = 15, threads = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--frames" || a == "--threads") && i + 1 < argc) {
      (a == "--frames" ? frames : threads) = std::max(1, std::atoi(argv[++i]));
    } else if (!a.empty() && a[0] != '-') {
      scenes.push_back(a);
    } else {
      std::fprintf(stderr, "usage: ffraster_embree_bench [SCENE.json ...] [--frames N] [--threads N]\n");
      return 2;
    }
  }
  if (scenes.empty()) scenes = {FFRASTER_BENCH_DIR "/hd_262k.json", FFRASTER_BENCH_DIR "/4k_262k.json"};
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  try {
    for (const std::string& path : scenes) tbb::task_arena(threads).execute([&] { benchScene(path, frames, threads); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ffraster_embree_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
