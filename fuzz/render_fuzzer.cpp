// libFuzzer target: the whole render (scene/render.h) of a fuzzed scene at small size.
//
// Contract: every scene parseScene accepts must render (or, with camera.fit, be refused with a
// SceneError naming camera.fit) without a crash, hang or sanitizer report, and with no NaN or infinity in the AOV planes (eye normal, eye position, uv).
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
#include <memory>
#include <string>

namespace {

constexpr int kMaxImageSide = 64;
constexpr int kMaxSegments = 64;

void clampToSmallSize(ffraster::Scene& scene) {
  scene.image.width = std::min(scene.image.width, kMaxImageSide);
  scene.image.height = std::min(scene.image.height, kMaxImageSide);
  // A few small objects: mesh files are not the fuzzer's input (they have their own tests).
  if (scene.objects.size() > 4) scene.objects.resize(4);
  for (ffraster::SurfaceObject& object : scene.objects) {
    if (object.shape == ffraster::Shape::kMesh) object.shape = ffraster::Shape::kPlane;
    object.segments.x = std::min(object.segments.x, kMaxSegments);
    object.segments.y = std::min(object.segments.y, kMaxSegments);
  }
}

template <typename Vec>
bool allFinite(const Vec& v) {
  for (int k = 0; k < Vec::length(); ++k) {
    if (!std::isfinite(v[k])) return false;
  }
  return true;
}

// Every image a scene names reads as one small texture (5 x 3, odd sizes, mipmapped), so
// the textured path is fuzzed without image files (the decoder has its own fuzzer).
std::shared_ptr<const ffraster::TextureObject> fixedTexture(const ffraster::FileTexture&) {
  static const std::shared_ptr<const ffraster::TextureObject> texture = [] {
    std::uint8_t texels[5 * 3 * 4];
    for (std::size_t i = 0; i < sizeof texels; ++i) texels[i] = std::uint8_t(i * 37 + 11);
    return std::make_shared<const ffraster::TextureObject>(5, 3, texels);
  }();
  return texture;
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
  ffraster::RenderOptions options;
  options.threads = 1;
  options.aovs = true;
  try {
    const ffraster::Framebuffer framebuffer = ffraster::renderScene(scene, options, {}, fixedTexture);
    checkAovsFinite(framebuffer, ffraster::sceneToJson(scene));
  } catch (const ffraster::SceneError& e) {
    // camera.fit is resolved against the geometry: a fit the objects cannot give is refused.
    if (std::string(e.what()).rfind("camera.fit: ", 0) == 0) return 0;
    throw;
  }
  return 0;
}
