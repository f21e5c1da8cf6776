// Camera frustum tests: the optional `camera.frustum` (glFrustum's window at the near plane),
// how it is read, refused and written back, and the projection it gives.
//
// Contract under test: docs/scene-format.md (camera.frustum), scene/scene_file.h and
// scene/scene_setup.h (projectionMatrix).
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <tests/scene_error_messages.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ffraster {
namespace {

TEST(CameraFrustum, AbsentByDefaultAndReadWhenGiven) {
  EXPECT_FALSE(parseScene("{}").camera.frustum.has_value());
  const Scene scene = parseScene(R"({"camera": {"frustum": [-0.1, 0.3, -0.2, 0.15], "near": 0.5}})");
  ASSERT_TRUE(scene.camera.frustum.has_value());
  EXPECT_EQ(*scene.camera.frustum, glm::vec4(-0.1f, 0.3f, -0.2f, 0.15f));
}

TEST(CameraFrustum, RefusedWithOrthoWithFovyAndWhenEmpty) {
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"projection": "ortho", "frustum": [-1, 1, -1, 1]}})"),
            R"(camera.frustum: only a "perspective" camera has a frustum (this one is "ortho"; use camera.ortho))");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"fovy": 40, "frustum": [-1, 1, -1, 1]}})"),
            "camera.fovy: must be omitted when camera.frustum is given (the frustum sets the view)");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"frustum": [1, 1, -1, 1]}})"),
            "camera.frustum: left equals right or bottom equals top, so the box is empty");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"frustum": [-1, 1, 2, 2]}})"),
            "camera.frustum: left equals right or bottom equals top, so the box is empty");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"frustum": [-3e38, 3e38, -1, 1]}})"),
            "camera.frustum: right - left or top - bottom is not a finite float");
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"frustum": [-1, 1, -1]}})"),
            "camera.frustum: expected an array of 4 numbers, got 3");
}

TEST(CameraFrustum, WrittenInPlaceOfFovyAndReadBack) {
  const Scene scene = parseScene(R"({"camera": {"frustum": [-0.1, 0.3, -0.2, 0.15]}})");
  const std::string json = sceneToJson(scene);
  EXPECT_NE(json.find(R"("frustum":[-0.1,0.3,-0.2,0.15])"), std::string::npos) << json;
  EXPECT_EQ(json.find("fovy"), std::string::npos) << json;
  const Scene back = parseScene(json);
  EXPECT_EQ(back.camera.frustum, scene.camera.frustum);
  EXPECT_EQ(sceneToJson(back), json);
  EXPECT_NE(sceneToJson(parseScene("{}")).find(R"("fovy":40.0)"), std::string::npos);
}

TEST(CameraFrustum, ProjectionIsGlFrustums) {
  const Scene scene = parseScene(
      R"({"camera": {"frustum": [-0.1, 0.3, -0.2, 0.15], "near": 0.5, "far": 20}})");
  const glm::dmat4 m = projectionMatrix(scene);
  const double l = -0.1f, r = 0.3f, b = -0.2f, t = 0.15f, n = 0.5, f = 20.0;
  EXPECT_DOUBLE_EQ(m[0][0], 2 * n / (r - l));
  EXPECT_DOUBLE_EQ(m[1][1], 2 * n / (t - b));
  EXPECT_DOUBLE_EQ(m[2][0], (r + l) / (r - l));
  EXPECT_DOUBLE_EQ(m[2][1], (t + b) / (t - b));
  EXPECT_DOUBLE_EQ(m[2][2], -(f + n) / (f - n));
  EXPECT_EQ(m[2][3], -1.0);
  EXPECT_DOUBLE_EQ(m[3][2], -2 * f * n / (f - n));
  EXPECT_EQ(m[3][3], 0.0);
  // The window corners at the near plane land on the NDC corners.
  const glm::dvec4 corner = m * glm::dvec4(r, t, -n, 1.0);
  EXPECT_NEAR(corner.x / corner.w, 1.0, 1e-12);
  EXPECT_NEAR(corner.y / corner.w, 1.0, 1e-12);
  EXPECT_NEAR(corner.z / corner.w, -1.0, 1e-12);
}

TEST(CameraFrustum, ASymmetricFrustumMatchesGluPerspective) {
  // fovy 40 at aspect 4:3, near 0.5: top = near * tan(20 degrees).
  const double top = 0.5 * std::tan(20.0 * 3.14159265358979323846 / 180.0);
  const Scene perspective = parseScene(R"({"image": {"width": 800, "height": 600}})");
  Scene frustum = perspective;
  frustum.camera.frustum = glm::vec4(float(-top * 4 / 3), float(top * 4 / 3), float(-top), float(top));
  const glm::dmat4 a = projectionMatrix(perspective), b = projectionMatrix(frustum);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-6) << c << " " << r;
  }
}

}  // namespace
}  // namespace ffraster
