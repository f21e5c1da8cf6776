// camera.fit: how it is read and written back, the bounds it frames (scene/scene_bounds.h),
// the fitted camera (scene/camera_fit.h) and what a fitted render shows.
//
// Contract under test: docs/scene-format.md (camera.fit), scene/camera_fit.h, scene/scene_bounds.h.
#include <apps/image_compare.h>
#include <raster/det_math.h>
#include <scene/camera_fit.h>
#include <scene/render.h>
#include <scene/scene_bounds.h>
#include <scene/scene_file.h>

#include <tests/scene_error_messages.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ffraster {
namespace {

TEST(CameraFit, ReadAsTrueOrWithAMarginAndRememberingTheGivenClipPlanes) {
  EXPECT_FALSE(parseScene("{}").camera.fit.has_value());
  const Camera plain = parseScene(R"({"camera": {"fit": true}})").camera;
  ASSERT_TRUE(plain.fit.has_value());
  EXPECT_EQ(plain.fit->margin, 0.05f);
  EXPECT_FALSE(plain.fit->near_given);
  EXPECT_FALSE(plain.fit->far_given);
  const Camera margin = parseScene(R"({"camera": {"fit": {"margin": 0.25}, "near": 2}})").camera;
  EXPECT_EQ(margin.fit->margin, 0.25f);
  EXPECT_TRUE(margin.fit->near_given);
  EXPECT_FALSE(margin.fit->far_given);
  EXPECT_EQ(parseScene(R"({"camera": {"fit": {}}})").camera.fit->margin, 0.05f);
  // --fit reads a scene as if its camera said "fit": true, keeping a fit the file gives.
  EXPECT_TRUE(parseScene("{}", SceneReadOptions{true}).camera.fit.has_value());
  EXPECT_EQ(parseScene(R"({"camera": {"fit": {"margin": 0.5}}})", SceneReadOptions{true}).camera.fit->margin, 0.5f);
  EXPECT_TRUE(parseScene(R"({"camera": {"far": 9}})", SceneReadOptions{true}).camera.fit->far_given);
}

TEST(CameraFit, RefusesWhatTheFormatDoesNotSay) {
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fit": false}})"),
            R"(camera.fit: expected true or an object {"margin": m}, got false)");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fit": 1}})"), R"(camera.fit: expected true or an object {"margin": m}, got 1)");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fit": {"margin": 1}}})"), "camera.fit.margin: 1 is not in [0, 1)");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fit": {"margin": -0.1}}})"), "camera.fit.margin: -0.1 is not in [0, 1)");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fit": {"margn": 0.1}}})"), "camera.fit.margn: unknown key; did you mean margin?");
}

TEST(CameraFit, WrittenBackWithOnlyTheGivenClipPlanes) {
  const Scene scene = parseScene(R"({"camera": {"fit": {"margin": 0.125}, "far": 50}})");
  const std::string json = sceneToJson(scene);
  EXPECT_NE(json.find(R"("fit":{"margin":0.125})"), std::string::npos) << json;
  EXPECT_EQ(json.find(R"("near")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("far":50.0)"), std::string::npos) << json;
  const Scene back = parseScene(json);
  EXPECT_EQ(back.camera.fit->margin, 0.125f);
  EXPECT_FALSE(back.camera.fit->near_given);
  EXPECT_TRUE(back.camera.fit->far_given);
  EXPECT_EQ(sceneToJson(back), json);
  EXPECT_EQ(sceneToJson(parseScene("{}")).find("fit"), std::string::npos);
}

TEST(SceneBounds, BoxOfTheTransformedVerticesAndTheSphereAboutItsCentre) {
  const Scene scene = parseScene(R"({"objects": [
      {"shape": "torus", "segments": [16, 32], "transform": [{"translate": [10, 0, 0]}]},
      {"shape": "plane", "segments": [2, 2], "evaluate": "vertex_shader",
       "transform": [{"translate": [-3, -1, 0]}, {"scale": [2, 2, 1]}]}]})");
  const PreparedScene prepared(scene);
  const std::vector<Bounds> objects = objectWorldBounds(prepared);
  ASSERT_EQ(objects.size(), 2u);
  // The torus: R 1, r 0.4; 32 segments around z reach +-1.4 on x and y, its tube +-0.4 on z.
  EXPECT_NEAR(objects[0].lo.x, 8.6, 1e-6);
  EXPECT_NEAR(objects[0].hi.x, 11.4, 1e-6);
  EXPECT_NEAR(objects[0].hi.z, 0.4, 1e-6);
  // The vertex-shader plane: the unit square scaled by 2, moved to (-3, -1).
  EXPECT_EQ(objects[1].lo, glm::dvec3(-3, -1, 0));
  EXPECT_EQ(objects[1].hi, glm::dvec3(-1, 1, 0));
  const Bounds all = worldBounds(prepared);
  EXPECT_EQ(all.lo.x, -3.0);
  EXPECT_NEAR(all.hi.x, 11.4, 1e-6);
  const BoundingSphere sphere = boundingSphere(prepared);
  EXPECT_NEAR(sphere.center.x, (11.4 - 3.0) / 2, 1e-6);
  // The plane's corners (-3, +-1, 0) are the farthest vertices.
  EXPECT_NEAR(sphere.radius, std::sqrt(std::pow(sphere.center.x + 3.0, 2) + 1.0 + sphere.center.z * sphere.center.z), 1e-9);
  EXPECT_TRUE(all.contains(glm::dvec3(0, 0, 0)));
  EXPECT_FALSE(all.contains(glm::dvec3(0, 0, 1)));
}

Camera cameraWithFit(const char* camera_json) {
  return parseScene(std::string(R"({"camera": )") + camera_json + "}").camera;
}

TEST(CameraFit, PerspectiveSphereFillsTheNarrowerHalfAngleLessTheMargin) {
  const Camera camera = cameraWithFit(R"({"eye": [0, -4, 2], "up": [0, 0, 1], "fovy": 40, "fit": {"margin": 0.1}})");
  ImageSettings image;  // 640 x 480: the vertical half-angle is the narrower
  const BoundingSphere sphere{{1, 2, 3}, 2};
  const Camera fitted = fitCamera(camera, image, sphere);
  EXPECT_FALSE(fitted.fit.has_value());
  EXPECT_EQ(fitted.center, glm::vec3(1, 2, 3));
  EXPECT_EQ(fitted.up, camera.up);
  const glm::dvec3 back = glm::dvec3(fitted.eye) - glm::dvec3(fitted.center);
  const double distance = glm::length(back);
  // Same view direction.
  EXPECT_NEAR(glm::dot(back / distance, glm::normalize(glm::dvec3(0, -4, 2))), 1.0, 1e-7);
  // The sphere's silhouette: sin(cone half-angle) = r / D, tan of it = 0.9 tan(20 degrees).
  const double cone = std::asin(sphere.radius / distance);
  EXPECT_NEAR(std::tan(cone), 0.9 * std::tan(20.0 * kPi / 180.0), 1e-6);
  EXPECT_LT(fitted.near_plane, distance - sphere.radius);
  EXPECT_GT(fitted.near_plane, 0.9 * (distance - sphere.radius));
  EXPECT_GT(fitted.far_plane, distance + sphere.radius);
  // A wide image: the horizontal half-angle is narrower when aspect < 1.
  ImageSettings tall;
  tall.width = 240;
  const Camera tall_fit = fitCamera(camera, tall, sphere);
  const double tall_distance = glm::length(glm::dvec3(tall_fit.eye) - glm::dvec3(tall_fit.center));
  EXPECT_NEAR(std::tan(std::asin(sphere.radius / tall_distance)), 0.9 * 0.5 * std::tan(20.0 * kPi / 180.0), 1e-6);
}

TEST(CameraFit, GivenClipPlanesStayAndAConflictIsRefused) {
  const BoundingSphere sphere{{0, 0, 0}, 1};
  const Camera fitted = fitCamera(cameraWithFit(R"({"fit": true, "near": 0.25, "far": 100})"), {}, sphere);
  EXPECT_EQ(fitted.near_plane, 0.25f);
  EXPECT_EQ(fitted.far_plane, 100.0f);
  try {
    fitCamera(cameraWithFit(R"({"fit": true, "far": 1})"), {}, sphere);
    FAIL() << "a far plane nearer than the fitted near plane was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("camera.fit: the fitted clip planes", 0), 0u) << e.what();
  }
}

TEST(CameraFit, RefusesWhatFloatCannotHold) {
  const Camera camera = cameraWithFit(R"({"fit": true})");
  const auto message = [&](const BoundingSphere& sphere) -> std::string {
    try {
      fitCamera(camera, {}, sphere);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(message({{0, 0, 0}, 1e38}), "camera.fit: the scene is too large for the fitted camera to be held in float");
  EXPECT_EQ(message({{1, 2, 3}, 0}), "camera.fit: every vertex of the scene is one point; there is nothing to frame");
  EXPECT_EQ(message({{1e8, 1e8, 1e8}, 1e-6}),
            "camera.fit: the sphere is too small for float to place the eye apart from its centre");
}

TEST(CameraFit, FrustumKeepsItsAnglesAndUsesItsNearestEdge) {
  const Camera camera = cameraWithFit(R"({"frustum": [-0.1, 0.3, -0.2, 0.15], "near": 0.5, "fit": {"margin": 0}})");
  EXPECT_TRUE(camera.fit->near_given);
  const BoundingSphere sphere{{0, 0, 0}, 3};
  const Camera kept_near = fitCamera(camera, {}, sphere);
  EXPECT_EQ(kept_near.frustum, camera.frustum);
  const double distance = glm::length(glm::dvec3(kept_near.eye));
  EXPECT_NEAR(std::tan(std::asin(3.0 / distance)), 0.1 / 0.5, 1e-6);  // left is the nearest edge
  Camera free_near = camera;
  free_near.fit->near_given = false;
  const Camera moved = fitCamera(free_near, {}, sphere);
  EXPECT_NE(moved.near_plane, 0.5f);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR((*moved.frustum)[k] / moved.near_plane, (*camera.frustum)[k] / camera.near_plane, 1e-6) << k;
  }
  Camera off_axis = free_near;
  off_axis.frustum = glm::vec4(0.1f, 0.3f, -0.2f, 0.15f);
  try {
    fitCamera(off_axis, {}, sphere);
    FAIL() << "a frustum beside its axis was fitted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), "camera.fit: camera.frustum does not contain the view axis, so the sphere cannot be centred in it");
  }
}

TEST(CameraFit, OrthoScalesItsWindowToTheSphere) {
  const Camera camera = cameraWithFit(R"({"projection": "ortho", "ortho": [-2, 2, -1, 1], "fit": {"margin": 0.5}})");
  const Camera fitted = fitCamera(camera, {}, BoundingSphere{{0, 0, 5}, 3});
  // The smaller half-extent (1) becomes 3 / (1 - 0.5); the window keeps its shape.
  EXPECT_EQ(fitted.ortho, glm::vec4(-12, 12, -6, 6));
  EXPECT_NEAR(glm::length(glm::dvec3(fitted.eye) - glm::dvec3(fitted.center)), 6.0, 1e-6);
  EXPECT_LT(fitted.near_plane, 3.0f);
  EXPECT_GT(fitted.far_plane, 9.0f);
}

// Rendered: the fitted torus touches no edge of the image and fills most of its height.
TEST(CameraFit, FittedRenderShowsTheWholeObject) {
  const Scene scene = parseScene(R"({"image": {"width": 64, "height": 48}, "camera": {"eye": [30, -60, 20], "fit": true},
      "object": {"segments": [16, 32], "transform": [{"translate": [40, 7, -3]}, {"scale": [5, 5, 5]}]},
      "state": {"lighting": false}})");
  const PreparedScene prepared(scene);
  const Rgba8Image image = imageFromFramebuffer(prepared.render());
  int top = image.height, bottom = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool drawn = image.pixels[(std::size_t(y) * image.width + x) * 4 + 3] != 0;
      const bool border = x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
      EXPECT_FALSE(drawn && border) << x << ", " << y;
      if (drawn) top = std::min(top, y), bottom = std::max(bottom, y);
    }
  }
  EXPECT_GT(bottom - top, image.height / 3) << top << " " << bottom;
  // The camera the scene now holds is the fitted one: what the AOV file and stamps record.
  EXPECT_FALSE(prepared.scene().camera.fit.has_value());
  EXPECT_NEAR(prepared.scene().camera.center.x, 40.0f, 1e-4f);
}

}  // namespace
}  // namespace ffraster
