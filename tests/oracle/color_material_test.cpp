// Colour material and per-draw materials against OpenGL on llvmpipe.
//
// Contract: the conformance torus drawn with a colour array (a smooth colour field over the
// surface, some channels above 1 and alpha below 1) under every glColorMaterial face and
// mode, lit and unlit, and split into three draws with their own materials, must meet the
// conformance thresholds (conformance_suite.h) against the oracle drawing the same arrays.
#include <tests/oracle/conformance_suite.h>
#include <tests/oracle/expect_conformance.h>

#include <scene/scene_file.h>
#include <scene/surface.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

namespace ffraster::oracle {
namespace {

const std::string kConformanceDir = FFRASTER_CONFORMANCE_DIR;
const std::string kOutputDir = FFRASTER_CONFORMANCE_OUTPUT_DIR;

// The torus of the conformance scene with a colour per vertex.
Mesh colouredTorus(const Scene& scene) {
  Mesh mesh = buildMesh(scene.objects.front());
  for (const glm::vec3& p : mesh.positions) {
    mesh.colors.push_back({0.5f + 0.5f * std::sin(3.0f * p.x), 0.6f + 0.6f * std::cos(2.0f * p.y),
                           0.5f + 0.5f * std::sin(5.0f * p.z + p.x), 0.25f + 0.5f * std::fabs(p.y)});
  }
  return mesh;
}

void expectMatches(const Scene& scene, const Mesh& mesh, const std::string& name) {
  expectConformance(runMesh(scene, mesh), name, kOutputDir);
}

struct Tracking {
  MaterialFace face;
  ColorMaterialMode mode;
  const char* name;
};

TEST(ColorMaterialOracle, EveryFaceAndModeMatchesOpenGL) {
  Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  scene.state.cull_face = CullMode::kNone;  // back faces show (two-sided light model below)
  scene.light_model.two_side = true;
  scene.material.emission = {0.05f, 0.02f, 0.0f, 1.0f};
  scene.objects.front().material = scene.material;
  scene.objects.front().back_material = scene.material;
  scene.objects.front().back_material.diffuse = {0.2f, 0.4f, 0.9f, 0.5f};
  const Mesh mesh = colouredTorus(scene);
  const Tracking cases[] = {{MaterialFace::kFrontAndBack, ColorMaterialMode::kAmbientAndDiffuse, "front_and_back_ambient_and_diffuse"},
                            {MaterialFace::kFront, ColorMaterialMode::kDiffuse, "front_diffuse"},
                            {MaterialFace::kBack, ColorMaterialMode::kAmbient, "back_ambient"},
                            {MaterialFace::kFrontAndBack, ColorMaterialMode::kEmission, "emission"},
                            {MaterialFace::kFrontAndBack, ColorMaterialMode::kSpecular, "specular"}};
  for (const Tracking& t : cases) {
    ColorMaterial tracking;
    tracking.enabled = true;
    tracking.face = t.face;
    tracking.mode = t.mode;
    scene.state.color_material = tracking;
    expectMatches(scene, mesh, std::string("color_material_") + t.name);
  }
}

TEST(ColorMaterialOracle, UnlitColourArrayMatchesOpenGL) {
  Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  scene.state.lighting = false;
  expectMatches(scene, colouredTorus(scene), "color_array_unlit");
}

TEST(ColorMaterialOracle, DrawsWithTheirOwnMaterialsMatchOpenGL) {
  Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  Mesh mesh = buildMesh(scene.objects.front());
  FileMaterial red, glossy;
  red.material.diffuse = {0.9f, 0.1f, 0.1f, 1.0f};
  glossy.material.diffuse = {0.1f, 0.3f, 0.8f, 1.0f};
  glossy.material.specular = {0.9f, 0.9f, 0.9f, 1.0f};
  glossy.material.shininess = 90.0f;
  mesh.materials = {red, glossy};
  const std::size_t third = mesh.triangleCount() / 3 * 3;
  mesh.draws = {{0, third, 0}, {third, third, -1}, {2 * third, mesh.indices.size() - 2 * third, 1}};
  expectMatches(scene, mesh, "draws_with_materials");
}

}  // namespace
}  // namespace ffraster::oracle
