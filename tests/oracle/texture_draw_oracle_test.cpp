// Textured draws (GL 2.1 section 3.8, one unit) against OpenGL on llvmpipe.
//
// Contract: the conformance torus (seam vertices duplicated, s = u / 2 pi, t = v / 2 pi)
// and a plane reaching to the horizon, textured with generated textures (a checker, a
// gradient with an alpha ramp, a non-power-of-two noise), under every min filter, both mag
// filters, each wrap mode, each environment mode, lit with separate specular, unlit, and
// with a projective texture matrix, must meet the conformance thresholds
// (conformance_suite.h) against the oracle drawing the same arrays and texture levels.
#include <tests/oracle/conformance_suite.h>
#include <tests/oracle/expect_conformance.h>

#include <raster/texture_object.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>
#include <scene/surface.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace ffraster::oracle {
namespace {

const std::string kConformanceDir = FFRASTER_CONFORMANCE_DIR;
const std::string kOutputDir = FFRASTER_CONFORMANCE_OUTPUT_DIR;

std::shared_ptr<const TextureObject> checker(int size, int square) {
  std::vector<std::uint8_t> rgba;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const bool dark = ((x / square) + (y / square)) % 2 == 0;
      const std::uint8_t texel[4] = {std::uint8_t(dark ? 30 : 240), std::uint8_t(dark ? 60 : 220),
                                     std::uint8_t(dark ? 150 : 40), 255};
      rgba.insert(rgba.end(), texel, texel + 4);
    }
  }
  return std::make_shared<TextureObject>(size, size, rgba.data());
}

// Red along s, green along t, blue across, alpha ramping (DECAL shows it).
std::shared_ptr<const TextureObject> gradient(int width, int height) {
  std::vector<std::uint8_t> rgba;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint8_t texel[4] = {std::uint8_t(x * 255 / (width - 1)), std::uint8_t(y * 255 / (height - 1)),
                                     std::uint8_t(255 - (x + y) * 255 / (width + height - 2)),
                                     std::uint8_t(40 + x * 200 / (width - 1))};
      rgba.insert(rgba.end(), texel, texel + 4);
    }
  }
  return std::make_shared<TextureObject>(width, height, rgba.data());
}

std::shared_ptr<const TextureObject> noise(int width, int height) {
  std::vector<std::uint8_t> rgba(std::size_t(width) * height * 4);
  std::uint32_t state = 12345u;
  for (std::uint8_t& v : rgba) {
    state = state * 1664525u + 1013904223u;
    v = std::uint8_t(state >> 24);
  }
  return std::make_shared<TextureObject>(width, height, rgba.data());
}

struct NamedTexture {
  std::shared_ptr<const TextureObject> object;
  const char* name;
};

std::vector<NamedTexture> textures() {
  return {{checker(64, 8), "checker64"}, {gradient(32, 32), "gradient32"}, {noise(13, 7), "noise13x7"}};
}

const std::pair<MinFilter, const char*> kMinFilters[] = {
    {MinFilter::Nearest, "nearest"},
    {MinFilter::Linear, "linear"},
    {MinFilter::NearestMipmapNearest, "nearest_mipmap_nearest"},
    {MinFilter::LinearMipmapNearest, "linear_mipmap_nearest"},
    {MinFilter::NearestMipmapLinear, "nearest_mipmap_linear"},
    {MinFilter::LinearMipmapLinear, "linear_mipmap_linear"}};

glm::mat4 scaleMatrix(float s, float t) {
  glm::mat4 m(1.0f);
  m[0][0] = s;
  m[1][1] = t;
  return m;
}

TextureState textureState(const NamedTexture& texture, MinFilter min_filter, const glm::mat4& matrix) {
  TextureState state;
  state.enabled = true;
  state.object = texture.object;
  state.sampler.min_filter = min_filter;
  state.matrix = matrix;
  return state;
}

void expectMatches(const Scene& scene, const Mesh& mesh, const TextureState& texture, const std::string& name) {
  expectConformance(runTexturedMesh(scene, mesh, texture), name, kOutputDir);
}

// The conformance torus, lit, with separate specular (highlights stay white on the texture).
Scene litTorusScene() {
  Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  scene.light_model.color_control = ColorControl::kSeparateSpecularColor;
  return scene;
}

// A plane 80 units on a side seen from just above it, so that it reaches the horizon: every
// mip level and both sides of every LOD branch.
Scene horizonPlaneScene() {
  Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  SurfaceObject& plane = scene.objects.front();
  plane.shape = Shape::kPlane;
  plane.segments = {16, 16};
  plane.bumps = Bumps{};
  plane.transform = {{TransformOp::Kind::kTranslate, glm::vec4(-40.0f, -10.0f, 0.0f, 0.0f)},
                     {TransformOp::Kind::kScale, glm::vec4(80.0f, 80.0f, 1.0f, 0.0f)}};
  scene.camera.eye = {0.3f, -9.0f, 0.6f};
  scene.camera.center = {0.0f, 10.0f, 0.0f};
  scene.camera.far_plane = 200.0f;
  scene.state.cull_face = CullMode::kNone;
  return scene;
}

TEST(TextureDrawOracle, TorusEveryMinFilterAndTextureModulatedLitWithSeparateSpecular) {
  const Scene scene = litTorusScene();
  const Mesh mesh = buildTexturedMesh(scene.objects.front());
  for (const NamedTexture& texture : textures()) {
    for (const auto& [filter, filter_name] : kMinFilters) {
      expectMatches(scene, mesh, textureState(texture, filter, scaleMatrix(2.0f, 8.0f)),
                    std::string("textured_torus_") + texture.name + "_" + filter_name);
    }
  }
}

TEST(TextureDrawOracle, HorizonPlaneEveryMinFilterAndTexture) {
  const Scene scene = horizonPlaneScene();
  const Mesh mesh = buildTexturedMesh(scene.objects.front());
  for (const NamedTexture& texture : textures()) {
    for (const auto& [filter, filter_name] : kMinFilters) {
      expectMatches(scene, mesh, textureState(texture, filter, scaleMatrix(40.0f, 40.0f)),
                    std::string("textured_horizon_") + texture.name + "_" + filter_name);
    }
  }
}

TEST(TextureDrawOracle, TorusEveryWrapModeAndMagFilter) {
  const Scene scene = litTorusScene();
  const Mesh mesh = buildTexturedMesh(scene.objects.front());
  const std::pair<TextureWrap, const char*> wraps[] = {
      {TextureWrap::Repeat, "repeat"}, {TextureWrap::ClampToEdge, "clamp_to_edge"},
      {TextureWrap::MirroredRepeat, "mirrored_repeat"}};
  // s, t from -1.5 to 1.5 around the tube and the axis: every wrap reaches past both edges.
  glm::mat4 matrix = scaleMatrix(3.0f, 3.0f);
  matrix[3] = glm::vec4(-1.5f, -1.5f, 0.0f, 1.0f);
  for (const NamedTexture& texture : textures()) {
    for (const auto& [wrap_s, s_name] : wraps) {
      for (const auto& [wrap_t, t_name] : wraps) {
        for (const MagFilter mag : {MagFilter::Linear, MagFilter::Nearest}) {
          TextureState state = textureState(texture, MinFilter::LinearMipmapLinear, matrix);
          state.sampler.wrap_s = wrap_s;
          state.sampler.wrap_t = wrap_t;
          state.sampler.mag_filter = mag;
          expectMatches(scene, mesh, state,
                        std::string("textured_wrap_") + texture.name + "_" + s_name + "_" + t_name +
                            (mag == MagFilter::Linear ? "_mag_linear" : "_mag_nearest"));
        }
      }
    }
  }
}

TEST(TextureDrawOracle, EveryEnvironmentModeLitAndUnlit) {
  const std::pair<TextureEnvMode, const char*> modes[] = {
      {TextureEnvMode::Modulate, "modulate"}, {TextureEnvMode::Replace, "replace"},
      {TextureEnvMode::Decal, "decal"}};
  for (const bool lit : {true, false}) {
    Scene scene = litTorusScene();
    scene.state.lighting = lit;
    scene.objects.front().color = {0.9f, 0.6f, 0.3f, 0.8f};
    const Mesh mesh = buildTexturedMesh(scene.objects.front());
    for (const NamedTexture& texture : textures()) {
      for (const auto& [mode, mode_name] : modes) {
        TextureState state = textureState(texture, MinFilter::LinearMipmapLinear, scaleMatrix(2.0f, 8.0f));
        state.env_mode = mode;
        expectMatches(scene, mesh, state,
                      std::string("textured_env_") + (lit ? "lit_" : "unlit_") + texture.name + "_" + mode_name);
      }
    }
  }
}

// q varies over the plane (the texture matrix's last row): s * (1 / q) per fragment.
TEST(TextureDrawOracle, ProjectiveTextureMatrixOnTheHorizonPlane) {
  const Scene scene = horizonPlaneScene();
  const Mesh mesh = buildTexturedMesh(scene.objects.front());
  glm::mat4 matrix = scaleMatrix(30.0f, 30.0f);
  matrix[0][3] = 0.8f;  // q = 0.8 s + 0.3 t + 1
  matrix[1][3] = 0.3f;
  for (const NamedTexture& texture : textures()) {
    for (const MinFilter filter : {MinFilter::LinearMipmapLinear, MinFilter::NearestMipmapNearest}) {
      expectMatches(scene, mesh, textureState(texture, filter, matrix),
                    std::string("textured_projective_") + texture.name +
                        (filter == MinFilter::LinearMipmapLinear ? "_linear_mipmap_linear" : "_nearest_mipmap_nearest"));
    }
  }
}

}  // namespace
}  // namespace ffraster::oracle
