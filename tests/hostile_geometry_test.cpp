// Hostile geometry: valid scenes that stress the pipeline (eye inside or on the surface,
// extreme near/far, singular and mirroring model transforms, extreme image shapes,
// geometry far outside the viewport, sub-pixel and zero-area triangles, tiny grids with
// many bumps), rendered through the library (scene/scene_file.h, scene/render.h).
//
// Contract under test: every scene parseScene accepts renders (no crash, no hang: each
// render well under kMaxSecondsPerRender), with no NaN or infinity in the AOV planes, the
// same bytes for 1 and for all threads, and a sensible image where one can be predicted
// (nothing drawn when the object is out of view or collapsed to a point, something drawn
// when it fills the view). Run under ASan/UBSan (.ci/steps/20-sanitizers.sh) this also
// shows no write outside a buffer and no NaN converted to a byte.
#include <scene/render.h>
#include <scene/scene_file.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

namespace ffraster {
namespace {

// Generous for a sanitizer build on a slow CI core; a Release build takes milliseconds.
constexpr double kMaxSecondsPerRender = 10.0;

// A small scene with lighting, specular and back-face culling off, into which each test
// splices its object, camera and image settings.
std::string sceneText(const std::string& image, const std::string& camera, const std::string& object) {
  return R"({"version": 1, "image": )" + image + R"(, "camera": )" + camera + R"(, "object": )" + object +
         R"(, "material": {"specular": [0.6, 0.6, 0.6, 1], "shininess": 40},
         "lights": [{"position": [3, -3, 4, 1]}, {"position": [0, 0, 1, 0], "spot_cutoff": 30}]})";
}

const std::string kSmallImage = R"({"width": 64, "height": 48, "clear_color": [0, 0, 0, 0]})";
const std::string kDefaultCamera = R"({"eye": [0, -3.2, 2.2], "center": [0, 0, 0], "up": [0, 0, 1]})";
const std::string kCoarseTorus = R"({"segments": [32, 64], "bumps": {"u": 8, "v": 24, "height": 0.06}})";

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Pixels whose AOVs hold a NaN or an infinity.
int nonFiniteAovPixels(const Framebuffer& framebuffer) {
  const AovBuffers& aovs = framebuffer.aovs();
  int bad = 0;
  for (std::size_t i = 0; i < aovs.uv.size(); ++i) {
    const bool ok = finite3(aovs.eye_normal[i]) && finite3(aovs.eye_position[i]) &&
                    std::isfinite(aovs.uv[i].x) && std::isfinite(aovs.uv[i].y);
    bad += ok ? 0 : 1;
  }
  return bad;
}

// Pixels whose depth was written (anything drawn, whatever its colour).
int drawnPixels(const Framebuffer& framebuffer) {
  int drawn = 0;
  for (std::uint32_t depth : framebuffer.depth()) drawn += depth != kDepthMax ? 1 : 0;
  return drawn;
}

Framebuffer timedRender(const Scene& scene, int threads) {
  RenderOptions options;
  options.threads = threads;
  options.aovs = true;
  const auto start = std::chrono::steady_clock::now();
  Framebuffer framebuffer = renderScene(scene, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, kMaxSecondsPerRender) << "render took " << seconds << " s";
  return framebuffer;
}

// Renders with 1 and with all threads; checks the invariants every render must keep and
// returns the number of pixels drawn.
int renderChecked(const Scene& scene) {
  const Framebuffer one = timedRender(scene, 1);
  const Framebuffer all = timedRender(scene, 0);
  EXPECT_EQ(one.width(), scene.image.width);
  EXPECT_EQ(one.height(), scene.image.height);
  EXPECT_EQ(nonFiniteAovPixels(one), 0) << "scene: " << sceneToJson(scene);
  EXPECT_TRUE(one.color() == all.color()) << "colour differs between 1 and all threads";
  EXPECT_TRUE(one.depth() == all.depth()) << "depth differs between 1 and all threads";
  return drawnPixels(one);
}

int renderText(const std::string& text) { return renderChecked(parseScene(text)); }

// Section: the camera in awkward places.

TEST(HostileGeometry, ReferenceSceneDrawsSomething) {
  EXPECT_GT(renderText(sceneText(kSmallImage, kDefaultCamera, kCoarseTorus)), 200);
}

TEST(HostileGeometry, EyeInsideTheTube) {
  // (1, 0, 0) is on the tube's centre circle; look along the tube and across it.
  for (const char* center_up : {R"("center": [1, 1, 0], "up": [0, 0, 1])", R"("center": [0, 0, 0], "up": [0, 0, 1])",
                                R"("center": [1, 0, 1], "up": [0, 1, 0])"}) {
    SCOPED_TRACE(center_up);
    const std::string camera = std::string(R"({"eye": [1, 0, 0], )") + center_up + R"(, "near": 0.01, "far": 10})";
    const std::string object = R"({"segments": [32, 64]})";
    EXPECT_GT(renderText(sceneText(kSmallImage, camera, object)), 64 * 48 / 2);
  }
}

TEST(HostileGeometry, EyeExactlyOnTheSurface) {
  // Without bumps the torus passes through (1.4, 0, 0) and (1, 0, 0.4), which are grid
  // vertices: some vertices sit exactly at the eye (clip w = 0).
  const std::string object = R"({"segments": [32, 64]})";
  for (const char* camera : {R"({"eye": [1.4, 0, 0], "center": [0, 0, 0], "up": [0, 0, 1]})",
                             R"({"eye": [1.4, 0, 0], "center": [1.4, 1, 0], "up": [0, 0, 1], "near": 1e-6})",
                             R"({"eye": [1, 0, 0.4], "center": [1, 0, 0], "up": [0, 1, 0]})"}) {
    SCOPED_TRACE(camera);
    renderText(sceneText(kSmallImage, camera, object));
  }
}

TEST(HostileGeometry, ExtremeNearAndFar) {
  const std::string camera = R"({"eye": [0, -3.2, 2.2], "center": [0, 0, 0], "up": [0, 0, 1], "near": 1e-6, "far": 1e6})";
  const int drawn = renderText(sceneText(kSmallImage, camera, kCoarseTorus));
  EXPECT_GT(drawn, 200);  // the torus is still in view; depth precision is poor, that is all
  const std::string ortho = R"({"projection": "ortho", "near": 1e-6, "far": 1e6})";
  EXPECT_GT(renderText(sceneText(kSmallImage, ortho, kCoarseTorus)), 200);
}

// Section: model transforms that collapse or mirror the object.

TEST(HostileGeometry, ZeroScaleCollapsesTheObject) {
  const std::string zero = R"({"segments": [16, 32], "transform": [{"scale": [0, 0, 0]}]})";
  EXPECT_EQ(renderText(sceneText(kSmallImage, kDefaultCamera, zero)), 0);
}

// One axis scaled to zero: a flat ring, seen at an angle, so it covers pixels while its
// modelview, and so the normal matrix, is singular.
TEST(HostileGeometry, SingularNormalMatrixGivesFiniteNormals) {
  // Was a bug: glm::inverse of the singular upper 3x3 gave NaN normals; now the identity
  // is used, as Mesa does (math/m_matrix.c, matrix_invert).
  for (const char* state : {"{}", R"({"normalize": true})", R"({"rescale_normal": true})"}) {
    for (const char* scale : {"[1, 1, 0]", "[1, 0, 1]"}) {
      SCOPED_TRACE(std::string(state) + " scale " + scale);
      Scene scene = parseScene(sceneText(kSmallImage, kDefaultCamera,
                                         std::string(R"({"segments": [16, 32], "transform": [{"scale": )") + scale + "}]}"));
      scene.state = parseScene(std::string(R"({"version": 1, "state": )") + state + "}").state;
      EXPECT_GT(renderChecked(scene), 0);
    }
  }
}

TEST(HostileGeometry, NegativeScaleMirrorsTheObject) {
  for (const char* scale : {"[-1, 1, 1]", "[-1, -1, -1]", "[1, 1, -2]"}) {
    SCOPED_TRACE(scale);
    const std::string object = std::string(R"({"segments": [32, 64], "transform": [{"scale": )") + scale + "}]}";
    EXPECT_GT(renderText(sceneText(kSmallImage, kDefaultCamera, object)), 200);
  }
}

// Section: image shapes.

TEST(HostileGeometry, OneByOneImage) {
  EXPECT_LE(renderText(sceneText(R"({"width": 1, "height": 1})", kDefaultCamera, kCoarseTorus)), 1);
  // Looking straight at the tube, the single pixel is covered.
  const std::string camera = R"({"eye": [0, -3, 0], "center": [0, -1, 0], "up": [0, 0, 1]})";
  EXPECT_EQ(renderText(sceneText(R"({"width": 1, "height": 1})", camera, kCoarseTorus)), 1);
}

TEST(HostileGeometry, VeryWideImage) {
  EXPECT_GT(renderText(sceneText(R"({"width": 16384, "height": 16})", kDefaultCamera, kCoarseTorus)), 0);
  EXPECT_GT(renderText(sceneText(R"({"width": 16, "height": 16384})", kDefaultCamera, kCoarseTorus)), 0);
}

// Section: triangles far outside the viewport (guard band, clipping of huge triangles).

TEST(HostileGeometry, ObjectFarOutOfView) {
  for (const char* translate : {"[1e6, 0, 0]", "[0, 0, -1e30]", "[1e30, 1e30, 1e30]", "[0, -3.2, 2.2]"}) {
    SCOPED_TRACE(translate);
    const std::string object = std::string(R"({"segments": [16, 32], "transform": [{"translate": )") + translate + "}]}";
    const int drawn = renderText(sceneText(kSmallImage, kDefaultCamera, object));
    if (std::string(translate) != "[0, -3.2, 2.2]") {
      EXPECT_EQ(drawn, 0);
    }
  }
}

TEST(HostileGeometry, HugeTorusAroundTheCamera) {
  // A torus scaled 1e6: its triangles are far larger than the viewport and cross the
  // near plane; the camera looks at its tube from inside the hole.
  for (const char* camera : {R"({"eye": [0, 0, 0], "center": [1, 0, 0], "up": [0, 0, 1], "near": 0.5, "far": 1e7})",
                             R"({"eye": [0, -3.2, 2.2], "center": [0, 0, 0], "up": [0, 0, 1], "far": 1e7})",
                             R"({"eye": [1e6, 0, 0], "center": [1e6, 1, 0], "up": [0, 0, 1], "far": 1e7})"}) {
    SCOPED_TRACE(camera);
    const std::string object = R"({"segments": [16, 32], "transform": [{"scale": [1e6, 1e6, 1e6]}]})";
    renderText(sceneText(kSmallImage, camera, object));
  }
}

TEST(HostileGeometry, HugeTriangleThroughTheView) {
  // The plane scaled 1e7: two triangles per cell, each vastly larger than the image.
  const std::string object = R"({"shape": "plane", "segments": [2, 2], "transform": [{"scale": [1e7, 1e7, 1]}, {"translate": [-0.5, -0.5, 0]}]})";
  const std::string camera = R"({"eye": [0, -3, 1], "center": [0, 0, 0], "up": [0, 0, 1], "far": 1e8})";
  EXPECT_GT(renderText(sceneText(kSmallImage, camera, object)), 64 * 48 / 4);
}

// Found by fuzz/render_fuzzer (bump height 9999999999999999999990.06 in the default scene).
TEST(HostileGeometry, HugeTrianglesCrossingTheNearPlane) {
  // Was a bug: geometry of size ~1e9 and more crossing the near plane reached snap()
  // with NaN window coordinates (UB in the float-to-int64 cast). Such coordinates now
  // snap to an invalid marker and the triangle is rejected.
  const std::string camera = R"({"eye": [0, -3, 1], "center": [0, 0, 0], "up": [0, 0, 1], "far": 1e8})";
  for (const char* object :
       {R"({"segments": [16, 32], "bumps": {"height": 1e9}})", R"({"segments": [16, 32], "bumps": {"height": 1e22}})",
        R"({"shape": "plane", "segments": [2, 2], "transform": [{"scale": [1e10, 1e10, 1]}, {"translate": [-0.5, -0.5, 0]}]})",
        R"({"shape": "plane", "segments": [2, 2], "transform": [{"scale": [1e20, 1e20, 1]}, {"translate": [-0.5, -0.5, 0]}]})"}) {
    SCOPED_TRACE(object);
    renderText(sceneText(kSmallImage, camera, object));
  }
}

// Section: tiny and degenerate triangles.

TEST(HostileGeometry, SubPixelTriangles) {
  const std::string object = R"({"segments": [512, 1024], "bumps": {"u": 8, "v": 24}})";
  EXPECT_GT(renderText(sceneText(R"({"width": 24, "height": 16})", kDefaultCamera, object)), 20);
}

TEST(HostileGeometry, ZeroAreaTrianglesEdgeOn) {
  // The plane (z = 0) seen exactly edge-on: every triangle has zero area in the window.
  const std::string camera = R"({"eye": [0.5, -4, 0], "center": [0.5, 0.5, 0], "up": [0, 0, 1]})";
  const std::string object = R"({"shape": "plane", "segments": [16, 16]})";
  EXPECT_EQ(renderText(sceneText(kSmallImage, camera, object)), 0);
  // And a torus flattened into z = 0, seen from the side: all triangles are lines.
  const std::string flat = R"({"segments": [16, 32], "transform": [{"scale": [1, 1, 0]}]})";
  const std::string side = R"({"eye": [0, -4, 0], "center": [0, 0, 0], "up": [0, 0, 1]})";
  EXPECT_EQ(renderText(sceneText(kSmallImage, side, flat)), 0);
}

TEST(HostileGeometry, ThreeByThreeSegments) {
  EXPECT_GT(renderText(sceneText(kSmallImage, kDefaultCamera, R"({"segments": [3, 3]})")), 50);
  const std::string vs = R"({"segments": [3, 3], "evaluate": "vertex_shader", "bumps": {"u": 2, "v": 2}})";
  EXPECT_GT(renderText(sceneText(kSmallImage, kDefaultCamera, vs)), 50);
}

TEST(HostileGeometry, ThousandBumpsOnThreeSegments) {
  for (const char* normals : {"base", "tbn", "analytic", "mesh"}) {
    SCOPED_TRACE(normals);
    const std::string object = std::string(R"({"segments": [3, 3], "bumps": {"u": 1000, "v": 1000, "normals": ")") +
                               normals + R"("}})";
    renderText(sceneText(kSmallImage, kDefaultCamera, object));
  }
}

}  // namespace
}  // namespace ffraster
