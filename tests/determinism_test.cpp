// Determinism: the guarantee of docs/determinism.md, tested inside one build.
//
// Contract: (1) renders of a reference scene with 1, 2, 3 and 4 threads are byte-identical
// in colour, depth and every AOV plane, and without AOVs (tile buffers, SIMD kernel) in
// colour and depth to those with them (the planes, portable loop), one batch or two; (2) the mesh path drawn from an explicitly built
// mesh equals renderScene and a repeated renderScene; (3) the exact comparison that the
// golden tests and the GCC/Clang matrix rely on is sensitive to a one-ulp change of a
// single input: the pinned perturbation below (one float of the scene moved to its next
// representable value with std::nextafter) changes at least one pixel, and compareImages
// reports it. The pin was found by trying the candidates in kOneUlpCandidates in order on
// the same scene; the test of all candidates keeps that search reproducible.
// The cross-build part (GCC vs Clang, -O0 vs -O2) is tools/determinism-check.sh.
#include <apps/image_compare.h>
#include <raster/plane_test_util.h>
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ffraster {
namespace {

Scene referenceScene(const std::string& name) {
  return loadSceneFile((std::filesystem::path(FFRASTER_SOURCE_DIR) / "reference" / (name + ".json")).string());
}

void expectSameFramebuffer(const Framebuffer& a, const Framebuffer& b) {
  EXPECT_TRUE(sameBytes(a.color(), b.color())) << compareImages(imageFromFramebuffer(a), imageFromFramebuffer(b)).summary();
  EXPECT_TRUE(sameBytes(a.depth(), b.depth()));
  EXPECT_EQ(a.hasAovs(), b.hasAovs());
  EXPECT_TRUE(sameBytes(a.aovs().eye_normal, b.aovs().eye_normal));
  EXPECT_TRUE(sameBytes(a.aovs().eye_position, b.aovs().eye_position));
  EXPECT_TRUE(sameBytes(a.aovs().uv, b.aovs().uv));
}

Framebuffer renderWithThreads(const Scene& scene, int threads, bool aovs = true) {
  RenderOptions options;
  options.threads = threads;
  options.aovs = aovs;
  return renderScene(scene, options);
}

TEST(Determinism, AnyThreadCountGivesTheSameBytes) {
  for (const char* name : {"default_scene", "07_torus_tbn_vertex_shader"}) {
    SCOPED_TRACE(name);
    const Scene scene = referenceScene(name);
    const Framebuffer one = renderWithThreads(scene, 1);
    ASSERT_TRUE(one.hasAovs());
    for (int threads : {2, 3, 4}) {
      SCOPED_TRACE(threads);
      expectSameFramebuffer(one, renderWithThreads(scene, threads));
    }
  }
}

// Without AOVs the raster stage draws each tile in a tile buffer with the SIMD kernel;
// with them, in the planes with the portable loop: colour and depth are the same bytes,
// for any thread count. The dense torus is two batches (pipeline.cpp's kBatchTriangles,
// 2^18), so the second batch's tiles are copied back into their buffers.
TEST(Determinism, TileBuffersGiveThePlanesBytesForAnyThreadCount) {
  Scene dense = referenceScene("default_scene");
  dense.objects.front().segments = {512, 512};  // 524288 triangles
  for (const Scene& scene : {referenceScene("default_scene"), dense}) {
    SCOPED_TRACE(scene.objects.front().segments.x);
    const Framebuffer planes = renderWithThreads(scene, 1, true);
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(threads);
      const Framebuffer buffered = renderWithThreads(scene, threads, false);
      ASSERT_FALSE(buffered.hasAovs());
      EXPECT_TRUE(sameBytes(planes.color(), buffered.color()))
          << compareImages(imageFromFramebuffer(planes), imageFromFramebuffer(buffered)).summary();
      EXPECT_TRUE(sameBytes(planes.depth(), buffered.depth()));
    }
  }
}

TEST(Determinism, MeshPathAndRepeatedRenderAgree) {
  const Scene scene = referenceScene("default_scene");
  const Framebuffer first = renderScene(scene);
  expectSameFramebuffer(first, renderScene(scene));
  expectSameFramebuffer(first, renderSceneMesh(scene, buildMesh(scene.objects.front())));
}

float nextUp(float value) { return std::nextafter(value, std::numeric_limits<float>::infinity()); }

struct OneUlpCandidate {
  const char* what;
  std::function<void(Scene&)> perturb;
};

// Single floats of the scene, each moved up by one ulp; tried in this order.
std::vector<OneUlpCandidate> oneUlpCandidates() {
  return {
      {"light 0 position x", [](Scene& s) { s.lights.at(0).position.x = nextUp(s.lights.at(0).position.x); }},
      {"light 0 position z", [](Scene& s) { s.lights.at(0).position.z = nextUp(s.lights.at(0).position.z); }},
      {"material diffuse red", [](Scene& s) { s.material.diffuse.r = nextUp(s.material.diffuse.r); }},
      {"material ambient green", [](Scene& s) { s.material.ambient.g = nextUp(s.material.ambient.g); }},
      {"material shininess", [](Scene& s) { s.material.shininess = nextUp(s.material.shininess); }},
      {"camera eye y", [](Scene& s) { s.camera.eye.y = nextUp(s.camera.eye.y); }},
  };
}

// The scene the search runs on and the candidate it found; pinned.
constexpr const char* kOneUlpScene = "default_scene";
constexpr const char* kPinnedCandidate = "light 0 position x";

ImageDifference differenceAfter(const OneUlpCandidate& candidate, const Scene& scene, const Rgba8Image& base) {
  Scene perturbed = scene;
  candidate.perturb(perturbed);
  return compareImages(base, imageFromFramebuffer(renderScene(perturbed)));
}

TEST(Determinism, ExactComparisonCatchesAOneUlpChange) {
  const Scene scene = referenceScene(kOneUlpScene);
  const Rgba8Image base = imageFromFramebuffer(renderScene(scene));
  for (const OneUlpCandidate& candidate : oneUlpCandidates()) {
    if (std::string(candidate.what) != kPinnedCandidate) continue;
    const ImageDifference difference = differenceAfter(candidate, scene, base);
    EXPECT_FALSE(difference.identical()) << "one ulp of " << candidate.what << " went unnoticed";
    EXPECT_GT(difference.differing_pixels, 0u);
    EXPECT_EQ(judgeDifference(difference, CompareThresholds{}), CompareVerdict::kFailure);
    std::printf("one ulp of %s: %s\n", candidate.what, difference.summary().c_str());
    return;
  }
  FAIL() << "pinned candidate " << kPinnedCandidate << " is not in the list";
}

// The search that found the pin: the first candidate, in order, that changes a pixel.
TEST(Determinism, OneUlpSearchFindsThePinnedCandidateFirst) {
  const Scene scene = referenceScene(kOneUlpScene);
  const Rgba8Image base = imageFromFramebuffer(renderScene(scene));
  std::string first;
  for (const OneUlpCandidate& candidate : oneUlpCandidates()) {
    const ImageDifference difference = differenceAfter(candidate, scene, base);
    std::printf("one ulp of %s: %s\n", candidate.what, difference.summary().c_str());
    if (!difference.identical()) {
      first = candidate.what;
      break;
    }
  }
  EXPECT_EQ(first, kPinnedCandidate);
}

}  // namespace
}  // namespace ffraster
