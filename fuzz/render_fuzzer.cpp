// libFuzzer target: the whole render (scene/render.h) of a fuzzed scene at small size.
//
// Contract: every scene parseScene accepts must render without a crash, hang or sanitizer
// report, and with no NaN or infinity in the AOV planes (eye normal, eye position, uv).
// The scene is clamped AFTER parsing, so the parser sees the raw input: the image to at
// most 64 x 64 pixels and the grid to at most 64 x 64 segments (clamping only lowers
// sizes the parser accepted, so the scene stays one the renderer must draw). One thread,
// so a report is deterministic and reproducible.
#include <scene/render.h>
#include <scene/scene_file.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

constexpr int kMaxImageSide = 64;
constexpr int kMaxSegments = 64;

void clampToSmallSize(ffraster::Scene& scene) {
  scene.image.width = std::min(scene.image.width, kMaxImageSide);
  scene.image.height = std::min(scene.image.height, kMaxImageSide);
  scene.object.segments.x = std::min(scene.object.segments.x, kMaxSegments);
  scene.object.segments.y = std::min(scene.object.segments.y, kMaxSegments);
}

template <typename Vec>
bool allFinite(const Vec& v) {
  for (int k = 0; k < Vec::length(); ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

void checkAovsFinite(const ffraster::Framebuffer& framebuffer, const std::string& scene_text) {
  const ffraster::AovBuffers& aovs = framebuffer.aovs();
  for (std::size_t i = 0; i < aovs.uv.size(); ++i) {
    if (allFinite(aovs.eye_normal[i]) && allFinite(aovs.eye_position[i]) && allFinite(aovs.uv[i])) continue;
    std::fprintf(stderr, "non-finite AOV at pixel %zu (x %zu, y %zu)\nscene: %s\n", i,
                 i % std::size_t(framebuffer.width()), i / std::size_t(framebuffer.width()),
                 scene_text.c_str());
    std::abort();
  }
}

// known bug (tests/hostile_geometry_test.cpp SingularNormalMatrixGivesFiniteNormals): a
// scale with a zero component makes the normal matrix the inverse of a singular matrix
// (raster/vertex_transform.cpp), so the eye normals are NaN. Until it is fixed, such
// scenes are still rendered (crashes and sanitizer reports count) but their AOVs are not
// checked. Remove this exemption with the fix.
bool hasZeroScale(const ffraster::Scene& scene) {
  for (const ffraster::TransformOp& op : scene.object.transform) {
    if (op.kind != ffraster::TransformOp::Kind::kScale) continue;
    if (op.values.x == 0.0f || op.values.y == 0.0f || op.values.z == 0.0f) return true;
  }
  return false;
}

// known bug (tests/hostile_geometry_test.cpp HugeTrianglesCrossingTheNearPlane): geometry
// about 1e9 or more in size that crosses the near plane reaches triangle setup with NaN
// window coordinates (raster/triangle_setup.cpp snap() casts NaN to int64: UB). Until it
// is fixed, such scenes are not rendered here. A rough bound of the object's extent in
// world units: scales times (radii + bump height), plus translations. Remove with the fix.
bool hasHugeGeometry(const ffraster::Scene& scene) {
  const ffraster::SurfaceObject& object = scene.object;
  double extent = std::fabs(object.major_radius) + std::fabs(object.minor_radius) +
                  (object.bumps.present ? std::fabs(object.bumps.height) + 1.0 : 0.0);
  for (const ffraster::TransformOp& op : object.transform) {
    const glm::dvec3 v(op.values.x, op.values.y, op.values.z);
    if (op.kind == ffraster::TransformOp::Kind::kScale) extent *= std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
    if (op.kind == ffraster::TransformOp::Kind::kTranslate) extent += std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
  }
  return !(extent < 1e8);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ffraster::Scene scene;
  try {
    scene = ffraster::parseScene(text);
  } catch (const ffraster::SceneError&) {
    return 0;
  }
  clampToSmallSize(scene);
  if (hasHugeGeometry(scene)) return 0;
  ffraster::RenderOptions options;
  options.threads = 1;
  options.aovs = true;
  const ffraster::Framebuffer framebuffer = ffraster::renderScene(scene, options);
  if (!hasZeroScale(scene)) checkAovsFinite(framebuffer, ffraster::sceneToJson(scene));
  return 0;
}
