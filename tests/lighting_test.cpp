// Tests for VertexLighting: the GL 2.1 lighting equation (2.14.1) and clamping (2.14.6),
// one term at a time, against values worked out by hand.
//
// Contract: each test builds a LightingState with only the term under test non-zero and
// pins the lit colour. Values that are exact in binary32 (powers of two, products of
// them, N.L = 0.5 from a unit normal) are compared with EXPECT_EQ; the rest (square roots,
// 0.8 = 4/5, powers) with EXPECT_FLOAT_EQ (4 ulps), their exact values in the comments.
#include <raster/lighting.h>

#include <gtest/gtest.h>

#include <cmath>

namespace ffraster {
namespace {

// A state with every colour term zero: no emission, no global ambient, black materials.
LightingState darkState() {
  LightingState state;
  state.model.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  for (Material* material : {&state.front_material, &state.back_material}) {
    material->ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    material->diffuse = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    material->specular = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    material->emission = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    material->shininess = 0.0f;
  }
  return state;
}

Light& enableLight(LightingState& state, int index, const glm::vec4& eye_position) {
  Light& light = state.lights[index];
  light.enabled = true;
  light.eye_position = eye_position;
  return light;
}

// A white diffuse light shining along +z onto a diffuse-only material.
LightingState diffuseState(const glm::vec4& light_position) {
  LightingState state = darkState();
  state.front_material.diffuse = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  enableLight(state, 0, light_position).diffuse = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  return state;
}

// A white specular light along (0, 0.6, 0.8) onto a specular-only material, shininess 2.
LightingState specularState() {
  LightingState state = darkState();
  state.front_material.specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  state.front_material.shininess = 2.0f;
  enableLight(state, 0, glm::vec4(0.0f, 3.0f, 4.0f, 0.0f)).specular =
      glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  return state;
}

const glm::vec3 kOrigin{0.0f, 0.0f, 0.0f};
const glm::vec3 kFacingViewer{0.0f, 0.0f, 1.0f};
const glm::vec4 kLightAlongZ{0.0f, 0.0f, 1.0f, 0.0f};  // directional, towards +z

void expectRgbEq(const glm::vec4& actual, float r, float g, float b) {
  EXPECT_EQ(actual.x, r);
  EXPECT_EQ(actual.y, g);
  EXPECT_EQ(actual.z, b);
}

TEST(Lighting, EmissionOnly) {
  LightingState state = darkState();
  state.front_material.emission = glm::vec4(0.25f, 0.5f, 0.75f, 1.0f);
  const FaceColors colors = VertexLighting(state).front(kOrigin, kFacingViewer);
  EXPECT_EQ(colors.primary, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  EXPECT_EQ(colors.secondary, glm::vec4(0.0f));
}

TEST(Lighting, GlobalAmbientTimesMaterialAmbient) {
  LightingState state = darkState();
  state.model.ambient = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  state.front_material.ambient = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  state.front_material.emission = glm::vec4(0.125f, 0.0f, 0.0f, 1.0f);
  const FaceColors colors = VertexLighting(state).front(kOrigin, kFacingViewer);
  expectRgbEq(colors.primary, 0.25f + 0.125f, 0.125f, 0.5f);
}

TEST(Lighting, GlDefaultsGiveGlobalAmbientTimesDefaultAmbient) {
  // No light enabled, default material and light model: 0.2 * 0.2 = 0.04.
  const FaceColors colors = VertexLighting(LightingState{}).front(kOrigin, kFacingViewer);
  EXPECT_FLOAT_EQ(colors.primary.x, 0.04f);
  EXPECT_FLOAT_EQ(colors.primary.y, 0.04f);
  EXPECT_FLOAT_EQ(colors.primary.z, 0.04f);
  EXPECT_EQ(colors.primary.w, 1.0f);
}

TEST(Lighting, LightAmbientIndependentOfNormal) {
  LightingState state = darkState();
  state.front_material.ambient = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  enableLight(state, 0, kLightAlongZ).ambient = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  const VertexLighting lighting(state);
  expectRgbEq(lighting.front(kOrigin, kFacingViewer).primary, 0.25f, 0.125f, 0.5f);
  expectRgbEq(lighting.front(kOrigin, -kFacingViewer).primary, 0.25f, 0.125f, 0.5f);
}

TEST(Lighting, DiffuseScalesWithNDotL) {
  LightingState state = diffuseState(kLightAlongZ);
  state.front_material.diffuse = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  const VertexLighting lighting(state);
  expectRgbEq(lighting.front(kOrigin, kFacingViewer).primary, 0.5f, 0.25f, 1.0f);
  // N = (0, sqrt(3)/2, 1/2): N.L = 1/2 exactly.
  const glm::vec3 tilted{0.0f, std::sqrt(0.75f), 0.5f};
  expectRgbEq(lighting.front(kOrigin, tilted).primary, 0.25f, 0.125f, 0.5f);
}

TEST(Lighting, NegativeNDotLGivesNoDiffuseAndNoSpecular) {
  LightingState state = diffuseState(kLightAlongZ);
  state.front_material.specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  state.front_material.shininess = 10.0f;
  state.front_material.emission = glm::vec4(0.125f, 0.125f, 0.125f, 1.0f);
  state.lights[0].specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  const FaceColors colors = VertexLighting(state).front(kOrigin, -kFacingViewer);
  expectRgbEq(colors.primary, 0.125f, 0.125f, 0.125f);
  // Grazing (N.L = 0) is also unlit: LIT's specular is 0 unless N.L > 0.
  const glm::vec3 grazing{1.0f, 0.0f, 0.0f};
  expectRgbEq(VertexLighting(state).front(kOrigin, grazing).primary, 0.125f, 0.125f, 0.125f);
}

TEST(Lighting, SpecularWithInfiniteViewer) {
  // L = (0, 0.6, 0.8), H = normalize(L + (0,0,1)) = (0, 1, 3) / sqrt(10);
  // N = (0,0,1): (N.H)^2 = 9/10.
  const FaceColors colors = VertexLighting(specularState()).front(kOrigin, kFacingViewer);
  EXPECT_FLOAT_EQ(colors.primary.x, 0.9f);
  EXPECT_FLOAT_EQ(colors.primary.y, 0.9f);
  EXPECT_FLOAT_EQ(colors.primary.z, 0.9f);
  // The infinite viewer ignores where the vertex is.
  const FaceColors moved =
      VertexLighting(specularState()).front({1.0f, 0.0f, -1.0f}, kFacingViewer);
  EXPECT_EQ(moved.primary, colors.primary);
}

TEST(Lighting, SpecularWithLocalViewer) {
  // Vertex (1, 0, -1): direction to the eye -(1,0,-1)/sqrt(2); H = normalize(L + that)
  // = normalize(-0.70711, 0.6, 1.50711); N.H = 0.851681, squared 0.725360.
  LightingState state = specularState();
  state.model.local_viewer = true;
  const FaceColors colors = VertexLighting(state).front({1.0f, 0.0f, -1.0f}, kFacingViewer);
  EXPECT_FLOAT_EQ(colors.primary.x, 0.72535990f);
  EXPECT_FLOAT_EQ(colors.primary.z, 0.72535990f);
}

TEST(Lighting, PositionalLightDirectionDependsOnVertex) {
  // Light at (0,0,5): from (3,0,1) VP = (-3,0,4)/5, N.L = 0.8; from (0,0,1) N.L = 1.
  const VertexLighting positional(diffuseState({0.0f, 0.0f, 5.0f, 1.0f}));
  EXPECT_FLOAT_EQ(positional.front({3.0f, 0.0f, 1.0f}, kFacingViewer).primary.x, 0.8f);
  EXPECT_EQ(positional.front({0.0f, 0.0f, 1.0f}, kFacingViewer).primary.x, 1.0f);
  // A directional light along +z lights both vertices fully.
  const VertexLighting directional(diffuseState(kLightAlongZ));
  EXPECT_EQ(directional.front({3.0f, 0.0f, 1.0f}, kFacingViewer).primary.x, 1.0f);
}

TEST(Lighting, DirectionalLightIsNormalised) {
  // GL_POSITION (0, 0, 8, 0) is the same direction as (0, 0, 1, 0).
  const VertexLighting lighting(diffuseState({0.0f, 0.0f, 8.0f, 0.0f}));
  EXPECT_EQ(lighting.front(kOrigin, kFacingViewer).primary.x, 1.0f);
}

// Diffuse of a light 2 units above the vertex with the given attenuation.
float attenuatedDiffuse(float constant, float linear, float quadratic) {
  LightingState state = diffuseState({0.0f, 0.0f, 3.0f, 1.0f});
  state.lights[0].constant_attenuation = constant;
  state.lights[0].linear_attenuation = linear;
  state.lights[0].quadratic_attenuation = quadratic;
  return VertexLighting(state).front({0.0f, 0.0f, 1.0f}, kFacingViewer).primary.x;
}

TEST(Lighting, ConstantLinearQuadraticAttenuation) {
  // d = 2: 1 / (k0 + k1 d + k2 d^2).
  EXPECT_EQ(attenuatedDiffuse(2.0f, 0.0f, 0.0f), 0.5f);
  EXPECT_EQ(attenuatedDiffuse(0.0f, 1.0f, 0.0f), 0.5f);
  EXPECT_EQ(attenuatedDiffuse(0.0f, 0.0f, 1.0f), 0.25f);
  EXPECT_FLOAT_EQ(attenuatedDiffuse(1.0f, 0.5f, 0.25f), 1.0f / 3.0f);
}

TEST(Lighting, AttenuationAlsoScalesLightAmbient) {
  LightingState state = darkState();
  state.front_material.ambient = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  Light& light = enableLight(state, 0, {0.0f, 0.0f, 3.0f, 1.0f});
  light.ambient = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  light.quadratic_attenuation = 1.0f;  // 1 / (1 + 4)
  EXPECT_FLOAT_EQ(VertexLighting(state).front({0.0f, 0.0f, 1.0f}, kFacingViewer).primary.x,
                  0.1f);
}

TEST(Lighting, AttenuationDoesNotApplyToDirectionalLights) {
  LightingState state = diffuseState(kLightAlongZ);
  state.lights[0].constant_attenuation = 4.0f;
  state.lights[0].quadratic_attenuation = 2.0f;
  EXPECT_EQ(VertexLighting(state).front({0.0f, 0.0f, 1.0f}, kFacingViewer).primary.x, 1.0f);
}

// A spotlight at the origin pointing down -z, seen from vertex (1, 0, -1): the vertex is
// 45 degrees off the axis (spot cosine 1/sqrt(2)) and N.L = 1/sqrt(2).
float spotDiffuse(float cutoff, float exponent) {
  LightingState state = diffuseState({0.0f, 0.0f, 0.0f, 1.0f});
  state.lights[0].eye_spot_direction = glm::vec3(0.0f, 0.0f, -2.0f);  // normalised by GL
  state.lights[0].spot_cutoff = cutoff;
  state.lights[0].spot_exponent = exponent;
  return VertexLighting(state).front({1.0f, 0.0f, -1.0f}, kFacingViewer).primary.x;
}

TEST(Lighting, SpotlightInsideCutoffWithExponent) {
  EXPECT_FLOAT_EQ(spotDiffuse(60.0f, 0.0f), 0.70710677f);   // spot factor 1
  EXPECT_FLOAT_EQ(spotDiffuse(60.0f, 2.0f), 0.35355339f);   // (1/sqrt 2)^2 * 1/sqrt 2
  EXPECT_FLOAT_EQ(spotDiffuse(180.0f, 50.0f), 0.70710677f); // 180: not a spotlight
}

TEST(Lighting, SpotlightOutsideCutoffIsDark) {
  EXPECT_EQ(spotDiffuse(30.0f, 0.0f), 0.0f);
  EXPECT_EQ(spotDiffuse(44.0f, 1.0f), 0.0f);
}

TEST(Lighting, SpotlightOutsideCutoffRemovesLightAmbientToo) {
  LightingState state = darkState();
  state.front_material.ambient = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  Light& light = enableLight(state, 0, {0.0f, 0.0f, 0.0f, 1.0f});
  light.ambient = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  light.eye_spot_direction = glm::vec3(0.0f, 0.0f, -1.0f);
  light.spot_cutoff = 30.0f;
  EXPECT_EQ(VertexLighting(state).front({1.0f, 0.0f, -1.0f}, kFacingViewer).primary.x, 0.0f);
  EXPECT_EQ(VertexLighting(state).front({0.0f, 0.0f, -1.0f}, kFacingViewer).primary.x, 0.5f);
}

TEST(Lighting, SeparateSpecularMovesSpecularToSecondary) {
  LightingState state = specularState();
  state.front_material.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  state.lights[0].diffuse = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  state.model.color_control = ColorControl::kSeparateSpecularColor;
  const FaceColors colors = VertexLighting(state).front(kOrigin, kFacingViewer);
  EXPECT_FLOAT_EQ(colors.primary.x, 0.4f);  // 0.5 * N.L = 0.5 * 0.8
  EXPECT_FLOAT_EQ(colors.secondary.x, 0.9f);
  EXPECT_FLOAT_EQ(colors.secondary.z, 0.9f);
  EXPECT_EQ(colors.secondary.w, 0.0f);
  // Single colour: both in primary.
  state.model.color_control = ColorControl::kSingleColor;
  const FaceColors single = VertexLighting(state).front(kOrigin, kFacingViewer);
  EXPECT_FLOAT_EQ(single.primary.x, 1.0f);  // 0.4 + 0.9 clamped
  EXPECT_EQ(single.secondary, glm::vec4(0.0f));
}

TEST(Lighting, ZeroShininessGivesFullSpecularWhenLit) {
  // GL: (N.H)^0 = 1 whenever N.L > 0, 0 otherwise.
  LightingState state = specularState();
  state.front_material.shininess = 0.0f;
  state.front_material.specular = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  const VertexLighting lighting(state);
  EXPECT_EQ(lighting.front(kOrigin, kFacingViewer).primary.x, 0.25f);
  EXPECT_EQ(lighting.front(kOrigin, -kFacingViewer).primary.x, 0.0f);
}

TEST(Lighting, ZeroShininessWithAttenuationFollowsMesaLit) {
  // Mesa 22.3 quirk (ffvertex_prog.c): with every shininess 0 an attenuated light's LIT
  // gets N.L as its exponent, so the specular weight is att * (N.L)^(N.L), not att.
  // Light at (0,0,5), vertex (3,0,1): N.L = 0.8, k0 = 2 -> att 0.5; 0.8^0.8 = 0.836512.
  LightingState state = darkState();
  state.front_material.specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  Light& light = enableLight(state, 0, {0.0f, 0.0f, 5.0f, 1.0f});
  light.specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  light.constant_attenuation = 2.0f;
  EXPECT_FLOAT_EQ(VertexLighting(state).front({3.0f, 0.0f, 1.0f}, kFacingViewer).primary.x,
                  0.41825582f);
}

TEST(Lighting, LightsAccumulate) {
  LightingState state = diffuseState(kLightAlongZ);
  state.front_material.diffuse = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  enableLight(state, 3, kLightAlongZ).diffuse = glm::vec4(1.0f, 2.0f, 0.0f, 1.0f);
  expectRgbEq(VertexLighting(state).front(kOrigin, kFacingViewer).primary, 0.5f, 0.75f, 0.25f);
}

TEST(Lighting, TwoSidedBackUsesNegatedNormalAndBackMaterial) {
  LightingState state = diffuseState(kLightAlongZ);
  state.model.two_side = true;
  state.front_material.diffuse = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
  state.back_material.diffuse = glm::vec4(0.0f, 0.5f, 0.0f, 1.0f);
  state.back_material.emission = glm::vec4(0.0f, 0.0f, 0.25f, 1.0f);
  const VertexLighting lighting(state);
  EXPECT_TRUE(lighting.twoSided());
  // The normal points away from the light: the front is unlit, the back (-N) fully lit.
  const glm::vec3 away = -kFacingViewer;
  expectRgbEq(lighting.front(kOrigin, away).primary, 0.0f, 0.0f, 0.0f);
  expectRgbEq(lighting.back(kOrigin, away).primary, 0.0f, 0.5f, 0.25f);
  // Facing the light: the back sees only its scene colour.
  expectRgbEq(lighting.front(kOrigin, kFacingViewer).primary, 1.0f, 0.0f, 0.0f);
  expectRgbEq(lighting.back(kOrigin, kFacingViewer).primary, 0.0f, 0.0f, 0.25f);
}

TEST(Lighting, TwoSidedBackSpecularUsesBackShininess) {
  // Back shininess 2 with the light along (0,0.6,0.8) and -N = (0,0,1): 9/10 as above.
  LightingState state = specularState();
  state.model.two_side = true;
  state.back_material.specular = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
  state.back_material.shininess = 2.0f;
  state.front_material.shininess = 64.0f;
  const FaceColors back = VertexLighting(state).back(kOrigin, -kFacingViewer);
  EXPECT_FLOAT_EQ(back.primary.x, 0.9f);
}

TEST(Lighting, ColoursAreClampedToUnitRange) {
  LightingState state = diffuseState(kLightAlongZ);
  state.front_material.emission = glm::vec4(-0.5f, 0.5f, 0.0f, 1.0f);
  state.lights[0].diffuse = glm::vec4(0.0f, 4.0f, 0.75f, 1.0f);
  state.front_material.diffuse = glm::vec4(1.0f, 1.0f, 1.0f, 3.0f);
  const FaceColors colors = VertexLighting(state).front(kOrigin, kFacingViewer);
  EXPECT_EQ(colors.primary, glm::vec4(0.0f, 1.0f, 0.75f, 1.0f));
}

TEST(Lighting, AlphaIsMaterialDiffuseAlphaOfEachFace) {
  LightingState state = diffuseState(kLightAlongZ);
  state.model.two_side = true;
  state.front_material.diffuse.w = 0.25f;
  state.front_material.ambient.w = 0.75f;
  state.front_material.emission.w = 0.5f;
  state.front_material.specular.w = 0.125f;
  state.back_material.diffuse.w = 0.375f;
  state.lights[0].diffuse.w = 0.5f;
  const VertexLighting lighting(state);
  EXPECT_EQ(lighting.front(kOrigin, kFacingViewer).primary.w, 0.25f);
  EXPECT_EQ(lighting.back(kOrigin, kFacingViewer).primary.w, 0.375f);
}

}  // namespace
}  // namespace ffraster
