// Scene file tests: defaults, the format doc's example, every error kind with its JSON path,
// the canonical writer's round trip, and hostile input (deep nesting, overflowing numbers).
//
// Contract under test: scene/scene_file.h and docs/scene-format.md, version 1.
#include <scene/scene_file.h>

#include <tests/scene_error_messages.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace ffraster {
namespace {

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// A temporary directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("ffraster_scene_file_test_" + std::to_string(getpid()) + "_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Section: field-by-field equality, so the round trip is checked independently of the writer.

void expectMaterialsEqual(const Material& a, const Material& b) {
  EXPECT_EQ(a.ambient, b.ambient);
  EXPECT_EQ(a.diffuse, b.diffuse);
  EXPECT_EQ(a.specular, b.specular);
  EXPECT_EQ(a.emission, b.emission);
  EXPECT_EQ(a.shininess, b.shininess);
}

void expectLightsEqual(const SceneLight& a, const SceneLight& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.space, b.space);
  EXPECT_EQ(a.ambient, b.ambient);
  EXPECT_EQ(a.diffuse, b.diffuse);
  EXPECT_EQ(a.specular, b.specular);
  EXPECT_EQ(a.spot_direction, b.spot_direction);
  EXPECT_EQ(a.spot_exponent, b.spot_exponent);
  EXPECT_EQ(a.spot_cutoff, b.spot_cutoff);
  EXPECT_EQ(a.constant_attenuation, b.constant_attenuation);
  EXPECT_EQ(a.linear_attenuation, b.linear_attenuation);
  EXPECT_EQ(a.quadratic_attenuation, b.quadratic_attenuation);
}

void expectObjectsEqual(const SurfaceObject& a, const SurfaceObject& b) {
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.file, b.file);
  EXPECT_EQ(a.normals, b.normals);
  expectMaterialsEqual(a.material, b.material);
  expectMaterialsEqual(a.back_material, b.back_material);
  EXPECT_EQ(a.major_radius, b.major_radius);
  EXPECT_EQ(a.minor_radius, b.minor_radius);
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(a.bumps.present, b.bumps.present);
  EXPECT_EQ(a.bumps.u, b.bumps.u);
  EXPECT_EQ(a.bumps.v, b.bumps.v);
  EXPECT_EQ(a.bumps.height_given, b.bumps.height_given);
  EXPECT_EQ(a.bumps.height, b.bumps.height);
  EXPECT_EQ(a.bumps.displace, b.bumps.displace);
  EXPECT_EQ(a.bumps.normals, b.bumps.normals);
  EXPECT_EQ(a.evaluate, b.evaluate);
  ASSERT_EQ(a.transform.size(), b.transform.size());
  for (std::size_t i = 0; i < a.transform.size(); ++i) {
    EXPECT_EQ(a.transform[i].kind, b.transform[i].kind) << i;
    EXPECT_EQ(a.transform[i].values, b.transform[i].values) << i;
  }
  EXPECT_EQ(a.color, b.color);
}

void expectScenesEqual(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.image.width, b.image.width);
  EXPECT_EQ(a.image.height, b.image.height);
  EXPECT_EQ(a.image.clear_color, b.image.clear_color);
  EXPECT_EQ(a.camera.eye, b.camera.eye);
  EXPECT_EQ(a.camera.center, b.camera.center);
  EXPECT_EQ(a.camera.up, b.camera.up);
  EXPECT_EQ(a.camera.projection, b.camera.projection);
  EXPECT_EQ(a.camera.fovy, b.camera.fovy);
  EXPECT_EQ(a.camera.ortho, b.camera.ortho);
  EXPECT_EQ(a.camera.near_plane, b.camera.near_plane);
  EXPECT_EQ(a.camera.far_plane, b.camera.far_plane);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) expectObjectsEqual(a.objects[i], b.objects[i]);
  expectMaterialsEqual(a.material, b.material);
  expectMaterialsEqual(a.back_material, b.back_material);
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (std::size_t i = 0; i < a.lights.size(); ++i) expectLightsEqual(a.lights[i], b.lights[i]);
  EXPECT_EQ(a.light_model.ambient, b.light_model.ambient);
  EXPECT_EQ(a.light_model.local_viewer, b.light_model.local_viewer);
  EXPECT_EQ(a.light_model.two_side, b.light_model.two_side);
  EXPECT_EQ(a.light_model.color_control, b.light_model.color_control);
  EXPECT_EQ(a.state.lighting, b.state.lighting);
  EXPECT_EQ(a.state.shade_model, b.state.shade_model);
  EXPECT_EQ(a.state.cull_face, b.state.cull_face);
  EXPECT_EQ(a.state.front_face, b.state.front_face);
  EXPECT_EQ(a.state.depth_test, b.state.depth_test);
  EXPECT_EQ(a.state.normalize, b.state.normalize);
  EXPECT_EQ(a.state.rescale_normal, b.state.rescale_normal);
}

// Section: defaults. The expected values are copied from the format doc's tables, not from
// the Scene struct's initialisers, so a wrong initialiser is caught too.

TEST(SceneFileDefaults, EmptyObjectTakesEveryDocumentedDefault) {
  const Scene scene = parseScene("{}");
  EXPECT_EQ(scene.version, 1);
  EXPECT_EQ(scene.image.width, 640);
  EXPECT_EQ(scene.image.height, 480);
  EXPECT_EQ(scene.image.clear_color, glm::vec4(0, 0, 0, 0));
  EXPECT_EQ(scene.camera.eye, glm::vec3(0, -4, 2));
  EXPECT_EQ(scene.camera.center, glm::vec3(0, 0, 0));
  EXPECT_EQ(scene.camera.up, glm::vec3(0, 0, 1));
  EXPECT_EQ(scene.camera.projection, Projection::kPerspective);
  EXPECT_EQ(scene.camera.fovy, 40.0f);
  EXPECT_EQ(scene.camera.ortho, glm::vec4(-2, 2, -1.5f, 1.5f));
  EXPECT_EQ(scene.camera.near_plane, 0.5f);
  EXPECT_EQ(scene.camera.far_plane, 20.0f);
  EXPECT_EQ(scene.objects.front().shape, Shape::kTorus);
  EXPECT_EQ(scene.objects.front().major_radius, 1.0f);
  EXPECT_EQ(scene.objects.front().minor_radius, 0.4f);
  EXPECT_EQ(scene.objects.front().segments, glm::ivec2(64, 128));
  EXPECT_FALSE(scene.objects.front().bumps.present);
  EXPECT_EQ(scene.objects.front().evaluate, Evaluation::kMesh);
  EXPECT_TRUE(scene.objects.front().transform.empty());
  EXPECT_EQ(scene.objects.front().color, glm::vec4(1, 1, 1, 1));
  EXPECT_TRUE(scene.lights.empty());
}

TEST(SceneFileDefaults, MaterialLightModelAndStateDefaults) {
  const Scene scene = parseScene("{}");
  for (const Material* material : {&scene.material, &scene.back_material}) {
    EXPECT_EQ(material->ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1));
    EXPECT_EQ(material->diffuse, glm::vec4(0.8f, 0.8f, 0.8f, 1));
    EXPECT_EQ(material->specular, glm::vec4(0, 0, 0, 1));
    EXPECT_EQ(material->emission, glm::vec4(0, 0, 0, 1));
    EXPECT_EQ(material->shininess, 0.0f);
  }
  EXPECT_EQ(scene.light_model.ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1));
  EXPECT_FALSE(scene.light_model.local_viewer);
  EXPECT_FALSE(scene.light_model.two_side);
  EXPECT_EQ(scene.light_model.color_control, ColorControl::kSingleColor);
  EXPECT_TRUE(scene.state.lighting);
  EXPECT_EQ(scene.state.shade_model, ShadeModel::kSmooth);
  EXPECT_EQ(scene.state.cull_face, CullMode::kNone);
  EXPECT_EQ(scene.state.front_face, FrontFace::kCcw);
  EXPECT_TRUE(scene.state.depth_test);  // the format's one deliberate non-GL default
  EXPECT_FALSE(scene.state.normalize);
  EXPECT_FALSE(scene.state.rescale_normal);
}

TEST(SceneFileDefaults, EmptySectionsEqualOmittedSections) {
  const std::string all_empty =
      R"({"image": {}, "camera": {}, "object": {}, "material": {}, "lights": [],
          "light_model": {}, "state": {}})";
  expectScenesEqual(parseScene(all_empty), parseScene("{}"));
}

TEST(SceneFileDefaults, LightZeroIsWhiteAndTheOthersBlack) {
  const Scene scene = parseScene(R"({"lights": [{}, {}, {}]})");
  ASSERT_EQ(scene.lights.size(), 3u);
  EXPECT_EQ(scene.lights[0].diffuse, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(scene.lights[0].specular, glm::vec4(1, 1, 1, 1));
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(scene.lights[i].diffuse, glm::vec4(0, 0, 0, 1)) << i;
    EXPECT_EQ(scene.lights[i].specular, glm::vec4(0, 0, 0, 1)) << i;
  }
  for (const SceneLight& light : scene.lights) {
    EXPECT_EQ(light.position, glm::vec4(0, 0, 1, 0));
    EXPECT_EQ(light.space, LightSpace::kWorld);
    EXPECT_EQ(light.ambient, glm::vec4(0, 0, 0, 1));
    EXPECT_EQ(light.spot_direction, glm::vec3(0, 0, -1));
    EXPECT_EQ(light.spot_exponent, 0.0f);
    EXPECT_EQ(light.spot_cutoff, 180.0f);
    EXPECT_EQ(light.constant_attenuation, 1.0f);
    EXPECT_EQ(light.linear_attenuation, 0.0f);
    EXPECT_EQ(light.quadratic_attenuation, 0.0f);
  }
}

TEST(SceneFileDefaults, PlaneSegmentsDefaultTo64By64) {
  EXPECT_EQ(parseScene(R"({"object": {"shape": "plane"}})").objects.front().segments, glm::ivec2(64, 64));
  EXPECT_EQ(parseScene(R"({"object": {"shape": "torus"}})").objects.front().segments, glm::ivec2(64, 128));
}

TEST(SceneFileDefaults, BumpsDefaultsAndHeightLeftToTheGeometry) {
  const Bumps bumps = parseScene(R"({"object": {"bumps": {}}})").objects.front().bumps;
  EXPECT_TRUE(bumps.present);
  EXPECT_EQ(bumps.u, 1);
  EXPECT_EQ(bumps.v, 1);
  EXPECT_FALSE(bumps.height_given);
  EXPECT_TRUE(bumps.displace);
  EXPECT_EQ(bumps.normals, BumpNormals::kTbn);
  const Bumps given = parseScene(R"({"object": {"bumps": {"height": 0}}})").objects.front().bumps;
  EXPECT_TRUE(given.height_given);
  EXPECT_EQ(given.height, 0.0f);
}

TEST(SceneFileDefaults, BackMaterialIsTheFrontMaterialUnlessGiven) {
  const Scene same = parseScene(R"({"material": {"diffuse": [1, 0, 0, 1], "shininess": 7}})");
  expectMaterialsEqual(same.back_material, same.material);
  EXPECT_EQ(same.back_material.diffuse, glm::vec4(1, 0, 0, 1));
  // A given back_material fills its omitted keys from the GL defaults, not from `material`.
  const Scene own = parseScene(
      R"({"material": {"diffuse": [1, 0, 0, 1], "shininess": 7},
          "back_material": {"ambient": [0, 0, 1, 1]}})");
  EXPECT_EQ(own.back_material.ambient, glm::vec4(0, 0, 1, 1));
  EXPECT_EQ(own.back_material.diffuse, glm::vec4(0.8f, 0.8f, 0.8f, 1));
  EXPECT_EQ(own.back_material.shininess, 0.0f);
  EXPECT_EQ(own.material.diffuse, glm::vec4(1, 0, 0, 1));
}

// Section: the format doc's example.

constexpr const char* kDocExample = R"({
  "version": 1,
  "image": {"width": 800, "height": 600, "clear_color": [0.05, 0.05, 0.08, 1]},
  "camera": {"eye": [0, -3.2, 2.2], "center": [0, 0, 0], "up": [0, 0, 1], "fovy": 40, "near": 0.5, "far": 20},
  "object": {"shape": "torus", "major_radius": 1.0, "minor_radius": 0.4, "segments": [128, 256],
             "bumps": {"u": 8, "v": 24, "height": 0.06, "normals": "tbn"}},
  "material": {"ambient": [0.2, 0.1, 0.05, 1], "diffuse": [0.8, 0.5, 0.2, 1],
               "specular": [0.6, 0.6, 0.6, 1], "shininess": 40},
  "lights": [{"position": [3, -3, 4, 1]}],
  "state": {"cull_face": "back"}
})";

TEST(SceneFileExample, DocExampleParses) {
  const Scene scene = parseScene(kDocExample);
  EXPECT_EQ(scene.image.width, 800);
  EXPECT_EQ(scene.image.height, 600);
  EXPECT_EQ(scene.image.clear_color, glm::vec4(0.05f, 0.05f, 0.08f, 1));
  EXPECT_EQ(scene.camera.eye, glm::vec3(0, -3.2f, 2.2f));
  EXPECT_EQ(scene.objects.front().segments, glm::ivec2(128, 256));
  EXPECT_TRUE(scene.objects.front().bumps.present);
  EXPECT_EQ(scene.objects.front().bumps.u, 8);
  EXPECT_EQ(scene.objects.front().bumps.v, 24);
  EXPECT_TRUE(scene.objects.front().bumps.height_given);
  EXPECT_EQ(scene.objects.front().bumps.height, 0.06f);
  EXPECT_EQ(scene.material.specular, glm::vec4(0.6f, 0.6f, 0.6f, 1));
  EXPECT_EQ(scene.material.shininess, 40.0f);
  expectMaterialsEqual(scene.back_material, scene.material);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.lights[0].position, glm::vec4(3, -3, 4, 1));
  EXPECT_EQ(scene.lights[0].diffuse, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(scene.state.cull_face, CullMode::kBack);
}

// Section: errors. Each case gives the exact message, so the path and the wording are pinned.

struct ErrorCase {
  const char* text;
  const char* message;
};

void expectErrors(const std::vector<ErrorCase>& cases) {
  for (const ErrorCase& c : cases) EXPECT_EQ(sceneErrorOf(c.text), c.message) << c.text;
}

TEST(SceneFileErrors, MessagesInTheFormatDocsStyle) {
  expectErrors({
      {R"({"lights": [{}, {}, {"spot_cutoff": 95}]})",
       "lights[2].spot_cutoff: 95 is not in [0, 90] and not 180"},
      {R"({"object": {"bumps": {"normls": "tbn"}}})", "object.bumps.normls: unknown key; did you mean normals?"},
      {R"({"camera": {"eye": [1, 2]}})", "camera.eye: expected an array of 3 numbers, got 2"},
      {R"({"image": {"width": "640"}})", R"(image.width: expected an integer, got "640")"},
  });
}

TEST(SceneFileErrors, UnknownKeysAtEveryLevel) {
  expectErrors({
      {R"({"lightz": []})", "lightz: unknown key; did you mean lights?"},
      {R"({"image": {"widht": 3}})", "image.widht: unknown key; did you mean width?"},
      {R"({"camera": {"fov": 3}})", "camera.fov: unknown key; did you mean fovy?"},
      {R"({"object": {"radius": 3}})", "object.radius: unknown key"},
      {R"({"object": {"transform": [{"rotat": [1, 0, 0, 1]}]}})",
       "object.transform[0].rotat: unknown key; did you mean rotate?"},
      {R"({"material": {"shine": 3}})", "material.shine: unknown key"},
      {R"({"back_material": {"color": 3}})", "back_material.color: unknown key"},
      {R"({"lights": [{}, {"pos": 3}]})", "lights[1].pos: unknown key"},
      {R"({"light_model": {"twoside": true}})", "light_model.twoside: unknown key; did you mean two_side?"},
      {R"({"state": {"culling": "back"}})", "state.culling: unknown key"},
  });
}

// A key one or two edits from a known one gets it suggested; one further off gets nothing.
TEST(SceneFileErrors, UnknownKeysSuggestOnlyANearKnownKey) {
  expectErrors({
      {R"({"camera": {"fovy": 40, "cneter": [0, 0, 0]}})", "camera.cneter: unknown key; did you mean center?"},
      {R"({"object": {"shpe": "plane"}})", "object.shpe: unknown key; did you mean shape?"},
      {R"({"camera": {"x": 1}})", "camera.x: unknown key"},
      {R"({"camera": {"zoom": 1}})", "camera.zoom: unknown key"},
      {R"({"material": {"shine": 3}})", "material.shine: unknown key"},
  });
}

TEST(SceneFileErrors, WrongTypes) {
  expectErrors({
      {R"({"image": {"width": 1.5}})", "image.width: expected an integer, got 1.5"},
      {R"({"image": {"width": 640.0}})", "image.width: expected an integer, got 640.0"},
      {R"({"image": {"height": true}})", "image.height: expected an integer, got true"},
      {R"({"image": []})", "image: expected an object, got an array of 0 elements"},
      {R"({"camera": {"fovy": "40"}})", R"(camera.fovy: expected a number, got "40")"},
      {R"({"camera": {"eye": [0, "a", 0]}})", R"(camera.eye[1]: expected a number, got "a")"},
      {R"({"camera": {"projection": "orthographic"}})",
       R"(camera.projection: "orthographic" is not "perspective" or "ortho")"},
      {R"({"object": {"shape": 1}})", R"(object.shape: expected "torus", "plane" or "mesh", got 1)"},
      {R"({"object": {"segments": [64, 64.5]}})",
       "object.segments[1]: expected an integer, got 64.5"},
      {R"({"object": {"bumps": {"displace": 1}}})",
       "object.bumps.displace: expected true or false, got 1"},
      {R"({"object": {"transform": {}}})",
       "object.transform: expected an array of operations, got an object with 0 keys"},
      {R"({"lights": {}})",
       "lights: expected an array of at most 8 lights, got an object with 0 keys"},
      {R"({"lights": [[]]})", "lights[0]: expected an object, got an array of 0 elements"},
      {R"({"state": {"cull_face": "both"}})",
       R"(state.cull_face: "both" is not "none", "back", "front" or "front_and_back")"},
      {R"({"state": {"lighting": null}})", "state.lighting: expected true or false, got null"},
  });
}

TEST(SceneFileErrors, WrongLengths) {
  expectErrors({
      {R"({"image": {"clear_color": [0, 0, 0]}})",
       "image.clear_color: expected an array of 4 numbers, got 3"},
      {R"({"camera": {"ortho": [1, 2, 3, 4, 5]}})",
       "camera.ortho: expected an array of 4 numbers, got 5"},
      {R"({"object": {"segments": [64]}})",
       "object.segments: expected an array of 2 integers, got 1"},
      {R"({"object": {"transform": [{"translate": [1, 2]}]}})",
       "object.transform[0].translate: expected an array of 3 numbers, got 2"},
      {R"({"lights": [{"spot_direction": [0, 0, -1, 0]}]})",
       "lights[0].spot_direction: expected an array of 3 numbers, got 4"},
      {R"({"material": {"diffuse": 1}})",
       "material.diffuse: expected an array of 4 numbers, got 1"},
  });
}

TEST(SceneFileErrors, OutOfRange) {
  expectErrors({
      {R"({"image": {"width": 0}})", "image.width: 0 is not in [1, 16384]"},
      {R"({"image": {"height": 16385}})", "image.height: 16385 is not in [1, 16384]"},
      {R"({"image": {"width": 99999999999999999999}})",
       "image.width: expected an integer, got 1e+20"},
      {R"({"image": {"width": 18446744073709551615}})",
       "image.width: 18446744073709551615 is not in [1, 16384]"},
      {R"({"camera": {"fovy": 180}})", "camera.fovy: 180 is not in (0, 180)"},
      {R"({"camera": {"fovy": 0}})", "camera.fovy: 0 is not in (0, 180)"},
      {R"({"object": {"major_radius": 0}})", "object.major_radius: 0 is not > 0"},
      {R"({"object": {"minor_radius": 1.5}})",
       "object.minor_radius: 1.5 is not in (0, major_radius] = (0, 1]"},
      {R"({"object": {"major_radius": 0.3}})",
       "object.minor_radius: 0.4 (the default) is not in (0, major_radius] = (0, 0.3]"},
      {R"({"object": {"segments": [2, 3]}})", "object.segments[0]: 2 is not in [3, 16384]"},
      {R"({"object": {"shape": "plane", "segments": [1, 0]}})",
       "object.segments[1]: 0 is not in [1, 16384]"},
      {R"({"object": {"segments": [16385, 3]}})", "object.segments[0]: 16385 is not in [3, 16384]"},
      {R"({"object": {"segments": [16384, 8192]}})",
       "object.segments: 16384 x 8192 = 134217728 quads is more than 67108864"},
      {R"({"object": {"bumps": {"u": 0}}})", "object.bumps.u: 0 is not in [1, 1000000]"},
      {R"({"object": {"bumps": {"v": 1000001}}})",
       "object.bumps.v: 1000001 is not in [1, 1000000]"},
      {R"({"object": {"bumps": {"height": -0.1}}})", "object.bumps.height: -0.1 is not >= 0"},
      {R"({"material": {"shininess": 128.5}})", "material.shininess: 128.5 is not in [0, 128]"},
      {R"({"lights": [{"spot_exponent": -1}]})", "lights[0].spot_exponent: -1 is not in [0, 128]"},
      {R"({"lights": [{"spot_cutoff": 179}]})",
       "lights[0].spot_cutoff: 179 is not in [0, 90] and not 180"},
      {R"({"lights": [{"linear_attenuation": -0.5}]})",
       "lights[0].linear_attenuation: -0.5 is not >= 0"},
  });
}

TEST(SceneFileErrors, EnumValuesOutsideTheirLists) {
  expectErrors({
      {R"({"object": {"evaluate": "gpu"}})",
       R"(object.evaluate: "gpu" is not "mesh" or "vertex_shader")"},
      {R"({"object": {"bumps": {"normals": "flat"}}})",
       R"(object.bumps.normals: "flat" is not "base", "tbn", "analytic" or "mesh")"},
      {R"({"lights": [{"space": "object"}]})",
       R"(lights[0].space: "object" is not "world" or "eye")"},
      {R"({"light_model": {"color_control": "separate"}})",
       R"(light_model.color_control: "separate" is not "single_color" or "separate_specular_color")"},
      {R"({"state": {"shade_model": "gouraud"}})",
       R"(state.shade_model: "gouraud" is not "smooth" or "flat")"},
      {R"({"state": {"front_face": "CCW"}})", R"(state.front_face: "CCW" is not "ccw" or "cw")"},
  });
}

TEST(SceneFileErrors, ClipPlanes) {
  expectErrors({
      {R"({"camera": {"near": 0}})",
       "camera.near: 0 is not > 0 (a perspective projection needs 0 < near < far)"},
      {R"({"camera": {"near": -1, "far": 5}})",
       "camera.near: -1 is not > 0 (a perspective projection needs 0 < near < far)"},
      {R"({"camera": {"near": 5, "far": 5}})", "camera.far: 5 is not > near (5)"},
      {R"({"camera": {"near": 30}})", "camera.far: 20 is not > near (30)"},
      {R"({"camera": {"projection": "ortho", "near": 2, "far": 1}})",
       "camera.far: 1 is not > near (2)"},
      {R"({"camera": {"projection": "ortho", "ortho": [1, 1, 0, 1]}})",
       "camera.ortho: left equals right or bottom equals top, so the box is empty"},
  });
  // Ortho allows near <= 0 and a mirrored box.
  const Scene ortho = parseScene(
      R"({"camera": {"projection": "ortho", "near": -5, "far": -1, "ortho": [2, -2, 1, -1]}})");
  EXPECT_EQ(ortho.camera.projection, Projection::kOrtho);
  EXPECT_EQ(ortho.camera.near_plane, -5.0f);
}

TEST(SceneFileErrors, CameraThatDefinesNoView) {
  expectErrors({
      {R"({"camera": {"eye": [1, 2, 3], "center": [1, 2, 3]}})",
       "camera.eye: [1, 2, 3] equals camera.center, so the camera has no view direction"},
      {R"({"camera": {"eye": [0, 0, 5], "up": [0, 0, 1]}})",
       "camera.up: [0, 0, 1] is zero or parallel to camera.center - camera.eye"},
      {R"({"camera": {"eye": [0, 0, 5], "up": [0, 0, -3]}})",
       "camera.up: [0, 0, -3] is zero or parallel to camera.center - camera.eye"},
      {R"({"camera": {"up": [0, 0, 0]}})",
       "camera.up: [0, 0, 0] is zero or parallel to camera.center - camera.eye"},
      {R"({"camera": {"eye": [0, 0, 5], "up": [1e-9, 0, 1]}})",
       "camera.up: [1e-09, 0, 1] is zero or parallel to camera.center - camera.eye"},
  });
  EXPECT_EQ(parseScene(R"({"camera": {"eye": [0, 0, 5], "up": [0, 1, 0]}})").camera.up,
            glm::vec3(0, 1, 0));
}

TEST(SceneFileErrors, TransformOperations) {
  expectErrors({
      {R"({"object": {"transform": [{"rotate": [90, 0, 0, 1], "scale": [1, 1, 1]}]}})",
       "object.transform[0]: expected an object with exactly one key, \"rotate\", \"translate\" "
       "or \"scale\", got an object with 2 keys"},
      {R"({"object": {"transform": [{}]}})",
       "object.transform[0]: expected an object with exactly one key, \"rotate\", \"translate\" "
       "or \"scale\", got an object with 0 keys"},
      {R"({"object": {"transform": [{"scale": [1, 1, 1]}, 5]}})",
       "object.transform[1]: expected an object, got 5"},
      {R"({"object": {"transform": [{"rotate": [90, 0, 0, 0]}]}})",
       "object.transform[0].rotate: the axis [0, 0, 0] has no direction"},
  });
  const Scene scene = parseScene(
      R"({"object": {"transform": [{"rotate": [90, 0, 0, 1]}, {"translate": [1, 2, 3]},
                                   {"scale": [2, 2, 2]}]}})");
  ASSERT_EQ(scene.objects.front().transform.size(), 3u);
  EXPECT_EQ(scene.objects.front().transform[0].kind, TransformOp::Kind::kRotate);
  EXPECT_EQ(scene.objects.front().transform[0].values, glm::vec4(90, 0, 0, 1));
  EXPECT_EQ(scene.objects.front().transform[1].kind, TransformOp::Kind::kTranslate);
  EXPECT_EQ(scene.objects.front().transform[1].values, glm::vec4(1, 2, 3, 0));
  EXPECT_EQ(scene.objects.front().transform[2].kind, TransformOp::Kind::kScale);
  EXPECT_EQ(scene.objects.front().transform[2].values, glm::vec4(2, 2, 2, 0));
}

TEST(SceneFileErrors, VersionAndTopLevel) {
  expectErrors({
      {R"({"version": 2})", "version: 2 is not 1, the only version this reader knows"},
      {R"({"version": 2, "newer_key": 1})",
       "version: 2 is not 1, the only version this reader knows"},
      {R"({"version": 1.0})", "version: expected an integer, got 1.0"},
      {R"({"version": "1"})", R"(version: expected an integer, got "1")"},
      {"[1, 2]", "scene: expected a JSON object at the top level, got an array of 2 elements"},
      {"42", "scene: expected a JSON object at the top level, got 42"},
      {"", "scene: the text is empty"},
      {" \n\t ", "scene: the text is empty"},
  });
}

// Byte positions count from 1 and name the byte at which the error was found; the end of a
// 21-byte text is byte 22.
TEST(SceneFileErrors, NotJsonReportsTheBytePosition) {
  const std::string truncated = sceneErrorOf(R"({"image": {"width": 3)");
  EXPECT_TRUE(startsWith(truncated, "scene: not valid JSON at byte 22: ")) << truncated;
  const std::string garbage = sceneErrorOf("{\"image\": nope}");
  EXPECT_TRUE(startsWith(garbage, "scene: not valid JSON at byte 12: ")) << garbage;
  const std::string trailing = sceneErrorOf("{} {}");
  EXPECT_TRUE(startsWith(trailing, "scene: not valid JSON at byte 4: ")) << trailing;
  const std::string comment = sceneErrorOf("{} // comment");
  EXPECT_TRUE(startsWith(comment, "scene: not valid JSON at byte ")) << comment;
}

TEST(SceneFileErrors, DuplicateKeysAreRefused) {
  expectErrors({
      {R"({"image": {"width": 3, "width": 4}})", "image.width: duplicate key"},
      {R"({"lights": [{}, {"position": [0, 0, 1, 0], "position": [1, 0, 0, 0]}]})",
       "lights[1].position: duplicate key"},
      {R"({"state": {}, "state": {}})", "state: duplicate key"},
  });
}

TEST(SceneFileErrors, MoreThanEightLightsRefused) {
  std::string nine = R"({"lights": [{})";
  for (int i = 1; i < 9; ++i) nine += ", {}";
  nine += "]}";
  EXPECT_EQ(sceneErrorOf(nine), "lights: expected an array of at most 8 lights, got 9");
  std::string eight = R"({"lights": [{})";
  for (int i = 1; i < 8; ++i) eight += ", {}";
  eight += "]}";
  EXPECT_EQ(parseScene(eight).lights.size(), 8u);
}

// Section: numbers at the edges.

TEST(SceneFileNumbers, FloatOverflowIsRefusedNamingTheField) {
  expectErrors({
      {R"({"camera": {"fovy": 1e39}})", "camera.fovy: 1e+39 is not a finite float"},
      {R"({"material": {"diffuse": [1, 1, -1e39, 1]}})",
       "material.diffuse[2]: -1e+39 is not a finite float"},
      {R"({"image": {"clear_color": [0, 0, 0, 340282366920938463463374607431768211456]}})",
       "image.clear_color[3]: 3.402823669209385e+38 is not a finite float"},
  });
  // Beyond a double's range the JSON itself cannot be read.
  const std::string huge = sceneErrorOf(R"({"camera": {"fovy": 1e400}})");
  EXPECT_TRUE(startsWith(huge, "scene: not valid JSON at byte ")) << huge;
  // The largest float is fine where the range allows it, and so is a number just above it
  // that rounds down to it; a little further it rounds to infinity, as IEEE 754 rounds.
  EXPECT_EQ(parseScene(R"({"camera": {"far": 3.4028234663852886e38}})").camera.far_plane,
            std::numeric_limits<float>::max());
  EXPECT_EQ(parseScene(R"({"camera": {"far": 3.4028235e38}})").camera.far_plane,
            std::numeric_limits<float>::max());
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"far": 3.4028236e38}})"),
            "camera.far: 3.4028236e+38 is not a finite float");
}

TEST(SceneFileNumbers, NegativeZeroAcceptedWhereTheRangeAllows) {
  const Scene scene = parseScene(
      R"({"material": {"shininess": -0.0},
          "lights": [{"spot_cutoff": -0.0, "spot_exponent": -0, "linear_attenuation": -0.0}],
          "object": {"bumps": {"height": -0.0}}})");
  EXPECT_EQ(scene.material.shininess, 0.0f);
  EXPECT_EQ(scene.lights[0].spot_cutoff, 0.0f);
  EXPECT_EQ(scene.lights[0].linear_attenuation, 0.0f);
  EXPECT_EQ(scene.objects.front().bumps.height, 0.0f);
  EXPECT_TRUE(std::signbit(scene.objects.front().bumps.height));
  // ... but not where zero itself is outside the range.
  EXPECT_EQ(sceneErrorOf(R"({"camera": {"near": -0.0}})"),
            "camera.near: -0 is not > 0 (a perspective projection needs 0 < near < far)");
}

TEST(SceneFileNumbers, FloatFieldsAcceptIntegers) {
  const Scene scene = parseScene(R"({"camera": {"fovy": 60, "eye": [0, -5, 1]}})");
  EXPECT_EQ(scene.camera.fovy, 60.0f);
  EXPECT_EQ(scene.camera.eye, glm::vec3(0, -5, 1));
}

// Section: hostile structure.

TEST(SceneFileHostile, DeepNestingRefusedWithoutCrashing) {
  const std::string arrays(100000, '[');
  EXPECT_EQ(sceneErrorOf(arrays), "scene: the JSON is nested deeper than 64 levels");
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  EXPECT_EQ(sceneErrorOf(objects), "scene: the JSON is nested deeper than 64 levels");
  std::string balanced = std::string(65, '[') + std::string(65, ']');
  EXPECT_EQ(sceneErrorOf(balanced), "scene: the JSON is nested deeper than 64 levels");
}

TEST(SceneFileHostile, NestingUpToTheLimitIsOnlyAFormatError) {
  // 64 levels: valid JSON structure, refused by the format (the top level is an array).
  const std::string nested = std::string(64, '[') + std::string(64, ']');
  EXPECT_EQ(sceneErrorOf(nested),
            "scene: expected a JSON object at the top level, got an array of 1 element");
}

TEST(SceneFileHostile, LongKeysAreShortenedInMessages) {
  const std::string key(1000, 'k');
  const std::string message = sceneErrorOf("{\"" + key + "\": 1}");
  EXPECT_EQ(message, std::string(64, 'k') + "...: unknown key");
}

// Section: the canonical writer.

Scene unusualScene() {
  Scene scene = parseScene(kDocExample);
  scene.image.clear_color =
      glm::vec4(0.1f, 1.0f / 3.0f, std::numeric_limits<float>::denorm_min(), -0.0f);
  scene.camera.projection = Projection::kOrtho;
  scene.camera.ortho = glm::vec4(-2.5f, 2.25f, -1e-30f, 1.7e38f);
  scene.camera.near_plane = -3.0f;
  scene.camera.far_plane = std::numeric_limits<float>::max();
  scene.objects.front().shape = Shape::kPlane;
  scene.objects.front().segments = glm::ivec2(1, 7);
  scene.objects.front().bumps.displace = false;
  scene.objects.front().bumps.normals = BumpNormals::kAnalytic;
  scene.objects.front().evaluate = Evaluation::kVertexShader;
  scene.objects.front().transform = {{TransformOp::Kind::kRotate, glm::vec4(33.3f, 0.1f, 0.7f, -0.2f)},
                            {TransformOp::Kind::kTranslate, glm::vec4(1e-7f, 2, 3, 0)},
                            {TransformOp::Kind::kScale, glm::vec4(0.5f, 0.25f, 16777217.0f, 0)}};
  scene.back_material.emission = glm::vec4(0.3f, 0.2f, 0.1f, 0.9f);
  scene.back_material.shininess = 127.99999f;
  scene.lights.push_back(SceneLight{});
  scene.lights[1].space = LightSpace::kEye;
  scene.lights[1].spot_cutoff = 12.345678f;
  scene.lights[1].quadratic_attenuation = 1e-20f;
  scene.light_model =
      LightModel{glm::vec4(0.01f), true, true, ColorControl::kSeparateSpecularColor};
  scene.state = SceneState{
      false, ShadeModel::kFlat, CullMode::kFrontAndBack, FrontFace::kCw, false, true, true};
  return scene;
}

TEST(SceneFileWriter, RoundTripsEveryField) {
  const Scene scene = unusualScene();
  const std::string json = sceneToJson(scene);
  const Scene back = parseScene(json);
  expectScenesEqual(back, scene);
  EXPECT_TRUE(std::signbit(back.image.clear_color.w));
  EXPECT_EQ(sceneToJson(back), json);  // canonical: writing again gives the same text
}

TEST(SceneFileWriter, RoundTripsDefaultsAndKeepsHeightUngiven) {
  const Scene scene = parseScene(R"({"object": {"bumps": {"u": 3}}})");
  const Scene back = parseScene(sceneToJson(scene));
  expectScenesEqual(back, scene);
  EXPECT_FALSE(back.objects.front().bumps.height_given);
  expectScenesEqual(parseScene(sceneToJson(Scene{})), Scene{});
}

TEST(SceneFileWriter, WritesFloatsInTheirShortestForm) {
  const std::string json = sceneToJson(parseScene(kDocExample));
  EXPECT_NE(json.find(R"("clear_color":[0.05,0.05,0.08,1.0])"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("eye":[0.0,-3.2,2.2])"), std::string::npos) << json;
}

// Section: files.

TEST(SceneFileLoad, ReadsAFile) {
  const TempDir dir;
  const Scene scene = loadSceneFile(dir.write("example.json", kDocExample));
  EXPECT_EQ(scene.image.width, 800);
}

TEST(SceneFileLoad, ErrorsNameTheFile) {
  const TempDir dir;
  const std::string missing = dir.path() + "/missing.json";
  EXPECT_EQ(sceneFileErrorOf(missing), missing + ": no such file");
  EXPECT_EQ(sceneFileErrorOf(dir.path()), dir.path() + ": is a directory, not a scene file");
  const std::string empty = dir.write("empty.json", "");
  EXPECT_EQ(sceneFileErrorOf(empty), empty + ": the file is empty");
  const std::string bad = dir.write("bad.json", R"({"image": {"width": 0}})");
  EXPECT_EQ(sceneFileErrorOf(bad), "image.width: 0 is not in [1, 16384]");
}

}  // namespace
}  // namespace ffraster

namespace ffraster {
namespace {

// Section: appearance and colour material (the model-look fields).

TEST(SceneFileAppearance, ColorMaterialTakesABoolOrFaceAndMode) {
  EXPECT_FALSE(parseScene("{}").state.color_material.has_value());
  const ColorMaterial off = *parseScene(R"({"state": {"color_material": false}})").state.color_material;
  EXPECT_FALSE(off.enabled);
  const ColorMaterial on = *parseScene(R"({"state": {"color_material": true}})").state.color_material;
  EXPECT_TRUE(on.enabled);
  EXPECT_EQ(on.face, MaterialFace::kFrontAndBack);
  EXPECT_EQ(on.mode, ColorMaterialMode::kAmbientAndDiffuse);
  const ColorMaterial chosen =
      *parseScene(R"({"state": {"color_material": {"face": "back", "mode": "specular"}}})").state.color_material;
  EXPECT_TRUE(chosen.enabled);
  EXPECT_EQ(chosen.face, MaterialFace::kBack);
  EXPECT_EQ(chosen.mode, ColorMaterialMode::kSpecular);
  for (const char* text : {R"({"state": {"color_material": false}})",
                           R"({"state": {"color_material": {"face": "front", "mode": "emission"}}})",
                           R"({"objects": [{"shape": "mesh", "file": "m.ply", "appearance": "scene"}]})"}) {
    const std::string json = sceneToJson(parseScene(text));
    EXPECT_EQ(sceneToJson(parseScene(json)), json) << text;
  }
  EXPECT_EQ(parseScene(sceneToJson(parseScene(R"({"state": {"color_material": {"mode": "diffuse"}}})")))
                .state.color_material->mode,
            ColorMaterialMode::kDiffuse);
}

TEST(SceneFileAppearance, AppearanceIsAMeshFieldWithTwoValues) {
  EXPECT_EQ(parseScene(R"({"object": {"shape": "mesh", "file": "m.ply"}})").objects[0].appearance, Appearance::kFile);
  EXPECT_EQ(parseScene(R"({"object": {"shape": "mesh", "file": "m.ply", "appearance": "scene"}})").objects[0].appearance,
            Appearance::kScene);
  expectErrors({
      {R"({"object": {"appearance": "scene"}})", "object.appearance: only a mesh has this field, not a torus"},
      {R"({"object": {"shape": "mesh", "file": "m.ply", "appearance": "files"}})",
       R"(object.appearance: "files" is not "file" or "scene")"},
      {R"({"state": {"color_material": "on"}})",
       R"(state.color_material: expected true, false or an object with "face" and "mode", got "on")"},
      {R"({"state": {"color_material": {"face": "both"}}})",
       R"(state.color_material.face: "both" is not "front", "back" or "front_and_back")"},
      {R"({"state": {"color_material": {"mode": "diffuse", "shininess": 1}}})",
       "state.color_material.shininess: unknown key"},
  });
}

}  // namespace
}  // namespace ffraster

namespace ffraster {
namespace {

TEST(SceneFileTexture, EveryFieldParsesAndRoundTrips) {
  const Scene scene = parseScene(R"({"object": {"shape": "plane", "texture": {"file": "checker.png",
      "min_filter": "linear_mipmap_nearest", "mag_filter": "nearest", "wrap_s": "clamp_to_edge",
      "wrap_t": "mirrored_repeat", "env_mode": "decal", "transform": [{"scale": [4, 4, 1]}]}}})");
  const ObjectTexture& texture = *scene.objects[0].texture;
  EXPECT_EQ(texture.file, "checker.png");
  EXPECT_EQ(texture.sampler.min_filter, MinFilter::LinearMipmapNearest);
  EXPECT_EQ(texture.sampler.mag_filter, MagFilter::Nearest);
  EXPECT_EQ(texture.sampler.wrap_s, TextureWrap::ClampToEdge);
  EXPECT_EQ(texture.sampler.wrap_t, TextureWrap::MirroredRepeat);
  EXPECT_EQ(texture.env_mode, TextureEnvMode::Decal);
  ASSERT_EQ(texture.transform.size(), 1u);
  const std::string json = sceneToJson(scene);
  EXPECT_EQ(sceneToJson(parseScene(json)), json);
  const ObjectTexture defaults = *parseScene(R"({"object": {"texture": {"file": "t.jpg"}}})").objects[0].texture;
  EXPECT_EQ(defaults.sampler.min_filter, MinFilter::NearestMipmapLinear);  // GL's defaults
  EXPECT_EQ(defaults.sampler.mag_filter, MagFilter::Linear);
  EXPECT_EQ(defaults.sampler.wrap_s, TextureWrap::Repeat);
  EXPECT_EQ(defaults.env_mode, TextureEnvMode::Modulate);
  EXPECT_FALSE(parseScene("{}").objects[0].texture.has_value());
}

TEST(SceneFileTexture, RefusalsNameTheField) {
  expectErrors({
      {R"({"object": {"texture": {}}})", R"(object.texture: a texture needs "file", the path of a PNG or JPEG image)"},
      {R"({"object": {"texture": {"file": "t.png", "min_filter": "mipmap"}}})",
       R"(object.texture.min_filter: "mipmap" is not "nearest", "linear", "nearest_mipmap_nearest", "linear_mipmap_nearest", "nearest_mipmap_linear" or "linear_mipmap_linear")"},
      {R"({"object": {"texture": {"file": "t.png", "wrap_s": "clamp"}}})",
       R"(object.texture.wrap_s: "clamp" is not "repeat", "clamp_to_edge" or "mirrored_repeat")"},
      {R"({"object": {"texture": {"file": "t.png", "env": "decal"}}})", "object.texture.env: unknown key"},
      {R"({"object": {"texture": "t.png"}})", R"(object.texture: expected an object, got "t.png")"},
      {R"({"object": {"evaluate": "vertex_shader", "texture": {"file": "t.png"}}})",
       R"(object.texture: a texture is drawn on "evaluate": "mesh" objects only)"},
  });
}

TEST(SceneFileTexture, TextureFileIsRelativeToTheSceneFile) {
  const TempDir dir;
  const Scene scene = loadSceneFile(dir.write("s.json", R"({"object": {"texture": {"file": "img/t.png"}}})"));
  EXPECT_EQ(scene.objects[0].texture->file, dir.path() + "/img/t.png");
}

}  // namespace
}  // namespace ffraster
