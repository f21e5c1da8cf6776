// Tests for the vertex lanes: FixedFunctionVertexProcessing::processBatch and
// clipPositions (the Highway kernels of vertex_transform_simd.cpp, lighting_simd.cpp,
// det_math_pow_lanes.h and vertex_stage_simd.cpp) against the scalar process() and
// clipPosition(), byte for byte, once per Highway target compiled in (skipped where this
// CPU lacks the target or the target has no kernel: raster/simd_targets_test_util.h).
//
// Contract: for random pipeline states covering every lighting option (up to 8 lights,
// directional / positional, spot cones and exponents, attenuation, local viewer,
// two-sided, separate specular, zero / negative / huge shininess, normalize / rescale,
// lighting off) and for random and adversarial vertices (zero, huge, tiny, denormal,
// infinite and NaN coordinates, zero normals, a vertex on a light), with and without
// colour arrays and colour material (every face and mode), every ShadedVertex
// and every clip position must have exactly the bytes of the scalar path. Batches of
// many lengths exercise the padded last group. The random stream is a fixed-seed
// mt19937 turned into floats by bit arithmetic, the same on every platform.
#include <raster/raster_vertex.h>
#include <raster/simd_targets_test_util.h>
#include <raster/triangle_setup.h>
#include <raster/vertex_stage.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ffraster {
namespace {

class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  float unit() { return static_cast<float>(engine_() >> 8) * (1.0f / 16777216.0f); }  // [0, 1)
  float uniform(float low, float high) { return low + (high - low) * unit(); }
  bool chance(float p) { return unit() < p; }
  int below(int n) { return static_cast<int>(engine_() % static_cast<std::uint32_t>(n)); }
  glm::vec3 vec3(float low, float high) { return {uniform(low, high), uniform(low, high), uniform(low, high)}; }
  glm::vec4 colour() { return {uniform(-0.25f, 1.25f), uniform(-0.25f, 1.25f), uniform(-0.25f, 1.25f), uniform(0.0f, 1.0f)}; }

 private:
  std::mt19937 engine_;
};

// A shininess that covers Mesa's zero quirk and LIT's clamp to [-128, 128].
float randomShininess(Random& random) {
  switch (random.below(6)) {
    case 0:
    case 1: return 0.0f;
    case 2: return random.uniform(0.0f, 128.0f);
    case 3: return 40.0f;
    case 4: return random.uniform(128.0f, 300.0f);
    default: return random.uniform(-200.0f, 0.0f);
  }
}

Material randomMaterial(Random& random) {
  Material material;
  material.ambient = random.colour();
  material.diffuse = random.colour();
  material.specular = random.colour();
  material.emission = random.chance(0.5f) ? glm::vec4(0.0f, 0.0f, 0.0f, 1.0f) : 0.3f * random.colour();
  material.shininess = randomShininess(random);
  return material;
}

Light randomLight(Random& random) {
  Light light;
  light.enabled = true;
  light.ambient = 0.5f * random.colour();
  light.diffuse = random.colour();
  light.specular = random.colour();
  const bool positional = random.chance(0.6f);
  light.eye_position = glm::vec4(random.vec3(-6.0f, 6.0f), positional ? 1.0f : 0.0f);
  if (random.chance(0.4f)) {
    light.spot_cutoff = random.chance(0.2f) ? 90.0f : random.uniform(1.0f, 89.0f);
    light.spot_exponent = random.chance(0.3f) ? 0.0f : random.uniform(0.0f, 128.0f);
    light.eye_spot_direction = random.vec3(-1.0f, 1.0f);
  }
  if (random.chance(0.5f)) {
    light.constant_attenuation = random.uniform(0.0f, 2.0f);
    light.linear_attenuation = random.chance(0.5f) ? 0.0f : random.uniform(0.0f, 1.0f);
    light.quadratic_attenuation = random.chance(0.5f) ? 0.0f : random.uniform(0.0f, 0.5f);
  }
  return light;
}

glm::mat4 randomModelview(Random& random) {
  glm::mat4 m(1.0f);
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m[c][r] = random.uniform(-1.5f, 1.5f);
  }
  if (random.chance(0.1f)) m[2] = glm::vec4(0.0f);  // singular: the normal matrix falls back to identity
  m[3] = glm::vec4(random.vec3(-2.0f, 2.0f) - glm::vec3(0.0f, 0.0f, 4.0f), 1.0f);
  return m;
}

glm::mat4 perspective(Random& random) {
  const float f = random.uniform(1.0f, 3.0f), near = 0.5f, far = 20.0f;
  glm::mat4 p(0.0f);
  p[0][0] = f / random.uniform(1.0f, 2.0f);
  p[1][1] = f;
  p[2][2] = (far + near) / (near - far);
  p[2][3] = -1.0f;
  p[3][2] = 2.0f * far * near / (near - far);
  return p;
}

PipelineState randomState(Random& random) {
  PipelineState state;
  state.transform.modelview = randomModelview(random);
  state.transform.projection = perspective(random);
  state.transform.normalize = random.chance(0.5f);
  state.transform.rescale_normal = random.chance(0.5f);
  LightingState& lighting = state.lighting;
  lighting.enabled = random.chance(0.9f);
  const int light_count = random.chance(0.1f) ? 0 : 1 + random.below(8);
  for (int i = 0; i < light_count; ++i) lighting.lights[random.below(8)] = randomLight(random);
  lighting.front_material = randomMaterial(random);
  lighting.back_material = randomMaterial(random);
  if (random.chance(0.2f)) lighting.back_material.shininess = lighting.front_material.shininess = 0.0f;
  lighting.model.ambient = random.colour();
  lighting.model.local_viewer = random.chance(0.5f);
  lighting.model.two_side = random.chance(0.5f);
  lighting.model.color_control =
      random.chance(0.5f) ? ColorControl::kSeparateSpecularColor : ColorControl::kSingleColor;
  state.current_color = random.colour();
  return state;
}

// GL_COLOR_MATERIAL on, for a random face and mode.
void randomColorMaterial(Random& random, PipelineState& state) {
  ColorMaterial& tracking = state.lighting.color_material;
  tracking.enabled = true;
  tracking.face = static_cast<MaterialFace>(random.below(3));
  tracking.mode = static_cast<ColorMaterialMode>(random.below(5));
}

// Values that break naive selects: signed zeros, tiny, denormal, huge, infinite, NaN.
float adversarialFloat(Random& random) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float values[] = {0.0f, -0.0f, 1e-42f, -1e-42f, 1e-20f, 1e20f, -1e20f, 3e38f, kInf, -kInf,
                          std::numeric_limits<float>::quiet_NaN(), 1.0f, -1.0f};
  return values[random.below(static_cast<int>(sizeof values / sizeof values[0]))];
}

struct Vertices {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> colors;
  std::vector<glm::vec2> texcoords;
};

Vertices randomVertices(Random& random, const PipelineState& state, std::size_t count, bool adversarial) {
  Vertices v;
  for (std::size_t k = 0; k < count; ++k) {
    glm::vec3 p = random.vec3(-2.0f, 2.0f);
    glm::vec3 n = random.chance(0.1f) ? glm::vec3(0.0f) : random.vec3(-1.5f, 1.5f);
    if (adversarial) {
      if (random.chance(0.3f)) p[random.below(3)] = adversarialFloat(random);
      if (random.chance(0.3f)) n[random.below(3)] = adversarialFloat(random);
      if (random.chance(0.05f)) {
        // On a light: the vector to it is zero (RSQ of 0 is +inf, then NaN).
        const glm::mat4 inverse = glm::inverse(state.transform.modelview);
        p = glm::vec3(inverse * glm::vec4(glm::vec3(state.lighting.lights[random.below(8)].eye_position), 1.0f));
      }
    }
    v.positions.push_back(p);
    v.normals.push_back(n);
    v.uvs.push_back({random.unit(), random.unit()});
    glm::vec4 colour = random.colour();
    if (adversarial && random.chance(0.2f)) colour[random.below(4)] = adversarialFloat(random);
    v.colors.push_back(colour);
    glm::vec2 texcoord(random.uniform(-2.0f, 2.0f), random.uniform(-2.0f, 2.0f));
    if (adversarial && random.chance(0.2f)) texcoord[random.below(2)] = adversarialFloat(random);
    v.texcoords.push_back(texcoord);
  }
  return v;
}

// Compares the batch with process() per vertex for batch lengths 1..kMaxLength.
void expectBatchMatchesScalar(const PipelineState& state, const Vertices& v, bool with_uvs,
                              bool with_colors = false, bool with_texcoords = false) {
  const glm::vec4* colors = with_colors ? v.colors.data() : nullptr;
  const glm::vec2* texcoords = with_texcoords ? v.texcoords.data() : nullptr;
  const FixedFunctionVertexProcessing processing(state);
  const std::size_t count = v.positions.size();
  std::vector<ShadedVertex> batch(count);
  std::size_t done = 0;
  for (std::size_t length = 1; done < count; length = length % 21 + 1) {
    const std::size_t n = std::min(length, count - done);
    processing.processBatch(&v.positions[done], &v.normals[done], with_uvs ? &v.uvs[done] : nullptr, n,
                            &batch[done], colors ? colors + done : nullptr, texcoords ? texcoords + done : nullptr);
    done += n;
  }
  int mismatches = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const ShadedVertex scalar = processing.process(v.positions[k], v.normals[k], with_uvs ? v.uvs[k] : glm::vec2(0.0f),
                                                   colors ? colors + k : nullptr, texcoords ? texcoords + k : nullptr);
    if (std::memcmp(&scalar, &batch[k], sizeof scalar) != 0 && ++mismatches <= 3) {
      const auto* a = reinterpret_cast<const std::uint32_t*>(&scalar);
      const auto* b = reinterpret_cast<const std::uint32_t*>(&batch[k]);
      std::ostringstream words;
      for (std::size_t w = 0; w < sizeof scalar / 4; ++w) {
        if (a[w] != b[w]) words << " [" << w << "] 0x" << std::hex << a[w] << " vs 0x" << b[w] << std::dec;
      }
      ADD_FAILURE() << "vertex " << k << " p=(" << v.positions[k].x << "," << v.positions[k].y << ","
                    << v.positions[k].z << ") n=(" << v.normals[k].x << "," << v.normals[k].y << ","
                    << v.normals[k].z << "): float" << words.str();
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// processBatchRaster (raster vertices straight from the lanes, or through ShadedVertex
// with AOVs) against toRasterVertices of process() per vertex, for every layout: in
// batches of lengths 1..21, in one batch of every vertex (runs of 64 and more), and through
// FixedFunctionVertexShader::shadeRaster from vertex 7 on. Every output starts from the
// same junk bytes, so the fields a layout leaves alone must be left alone.
void expectRasterBatchMatchesScalar(const PipelineState& state, const Vertices& v, bool with_colors = false,
                                    bool with_texcoords = false) {
  const glm::vec4* colors = with_colors ? v.colors.data() : nullptr;
  const glm::vec2* texcoords = with_texcoords ? v.texcoords.data() : nullptr;
  const FixedFunctionVertexProcessing processing(state);
  const FixedFunctionVertexShader shader(
      state, {v.positions.data(), v.normals.data(), v.uvs.data(), v.positions.size(), colors, texcoords});
  const Viewport viewport{1920, 1080};
  const std::size_t count = v.positions.size();
  auto junk = [count] {
    std::vector<RasterVertex> vertices(count);
    std::memset(static_cast<void*>(vertices.data()), 0x5A, count * sizeof(RasterVertex));
    return vertices;
  };
  for (int bits = 0; bits < 16; ++bits) {
    InterpolationLayout layout;
    layout.separate_specular = bits & 1;
    layout.two_sided = bits & 2;
    layout.aovs = bits & 4;
    layout.textured = bits & 8;
    SCOPED_TRACE("layout " + std::to_string(bits));
    std::vector<RasterVertex> scalar = junk(), batches = junk(), whole = junk(), shaded = junk();
    for (std::size_t k = 0; k < count; ++k) {
      const ShadedVertex vertex = processing.process(v.positions[k], v.normals[k], v.uvs[k], colors ? colors + k : nullptr,
                                                     texcoords ? texcoords + k : nullptr);
      toRasterVertices(&vertex, 1, viewport, layout, &scalar[k]);
    }
    for (std::size_t done = 0, length = 1; done < count; length = length % 21 + 1) {
      const std::size_t n = std::min(length, count - done);
      processing.processBatchRaster(&v.positions[done], &v.normals[done], &v.uvs[done], n, viewport, layout,
                                    &batches[done], colors ? colors + done : nullptr,
                                    texcoords ? texcoords + done : nullptr);
      done += n;
    }
    processing.processBatchRaster(v.positions.data(), v.normals.data(), v.uvs.data(), count, viewport, layout,
                                  whole.data(), colors, texcoords);
    constexpr std::size_t kFirst = 7;
    std::copy_n(scalar.begin(), kFirst, shaded.begin());
    shader.shadeRaster(kFirst, count - kFirst, viewport, layout, &shaded[kFirst]);
    for (const auto* batch : {&batches, &whole, &shaded}) {
      int mismatches = 0;
      for (std::size_t k = 0; k < count; ++k) {
        if (std::memcmp(&scalar[k], &(*batch)[k], sizeof(RasterVertex)) != 0 && ++mismatches <= 3) {
          ADD_FAILURE() << "vertex " << k << " differs";
        }
      }
      EXPECT_EQ(mismatches, 0);
    }
  }
}

class VertexLanesKernel : public PerSimdTarget {};

TEST_P(VertexLanesKernel, TakesTheLanePath) { EXPECT_TRUE(vertexLanesAvailable()); }

TEST_P(VertexLanesKernel, ProcessBatchMatchesScalarForRandomStates) {
  Random random(20240601u);
  for (int s = 0; s < 400; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const PipelineState state = randomState(random);
    expectBatchMatchesScalar(state, randomVertices(random, state, 300, false), s % 2 == 0);
  }
}

TEST_P(VertexLanesKernel, ProcessBatchMatchesScalarOnAdversarialVertices) {
  Random random(99u);
  for (int s = 0; s < 300; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const PipelineState state = randomState(random);
    expectBatchMatchesScalar(state, randomVertices(random, state, 300, true), true);
  }
}

TEST_P(VertexLanesKernel, ProcessBatchMatchesScalarWithColorArraysAndColorMaterial) {
  Random random(31337u);
  for (int s = 0; s < 400; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    PipelineState state = randomState(random);
    if (s % 4 != 3) randomColorMaterial(random, state);
    // Without a colour array, colour material reads the current colour.
    expectBatchMatchesScalar(state, randomVertices(random, state, 200, s % 5 == 4), true, s % 6 != 5);
  }
}

TEST_P(VertexLanesKernel, ProcessBatchRasterMatchesScalarWithColorMaterial) {
  Random random(4242u);
  for (int s = 0; s < 40; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    PipelineState state = randomState(random);
    randomColorMaterial(random, state);
    expectRasterBatchMatchesScalar(state, randomVertices(random, state, 150, s % 3 == 2), s % 4 != 3);
  }
}

// A texture matrix with translation, scale, shear and projective terms (q varies).
glm::mat4 randomTextureMatrix(Random& random) {
  glm::mat4 m(1.0f);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) m[c][r] = random.uniform(-2.0f, 2.0f);
  }
  return m;
}

TEST_P(VertexLanesKernel, TextureCoordinatesMatchScalarWithAndWithoutTextureMatrix) {
  Random random(2718u);
  for (int s = 0; s < 60; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    PipelineState state = randomState(random);
    if (s % 3 != 0) state.texture.matrix = randomTextureMatrix(random);
    const Vertices v = randomVertices(random, state, 150, s % 4 == 3);
    const bool with_texcoords = s % 5 != 4;  // else the current texture coordinate
    expectBatchMatchesScalar(state, v, true, false, with_texcoords);
    expectRasterBatchMatchesScalar(state, v, false, with_texcoords);
  }
}

// Mesa's fixed-function program: (s, t, 0, 1) itself without a texture matrix, else a MUL
// and three unfused MADs over the matrix columns.
TEST(TextureCoordinate, IsTheInputOrTheTextureMatrixAppliedAsMulAndMads) {
  Random random(161u);
  PipelineState state;
  const glm::vec2 st(0.3f, -1.7f);
  EXPECT_EQ(FixedFunctionVertexProcessing(state).textureCoordinate(st), glm::vec4(0.3f, -1.7f, 0.0f, 1.0f));
  state.texture.matrix = randomTextureMatrix(random);
  const glm::mat4& m = state.texture.matrix;
  const glm::vec4 got = FixedFunctionVertexProcessing(state).textureCoordinate(st);
  for (int r = 0; r < 4; ++r) {
    const float product_x = st.x * m[0][r];
    const float sum_y = product_x + st.y * m[1][r];
    const float sum_z = sum_y + 0.0f * m[2][r];
    const float expected = sum_z + 1.0f * m[3][r];
    EXPECT_EQ(got[r], expected) << "row " << r;
  }
}

TEST_P(VertexLanesKernel, ProcessBatchMatchesScalarForTheBenchmarkLight) {
  // The scenes' common case: one positional light, shininess 40, back-face culling.
  Random random(5u);
  PipelineState state;
  state.transform.modelview = randomModelview(random);
  state.transform.projection = perspective(random);
  state.lighting.lights[0].enabled = true;
  state.lighting.lights[0].diffuse = state.lighting.lights[0].specular = glm::vec4(1.0f);
  state.lighting.lights[0].eye_position = {3.0f, -3.0f, 4.0f, 1.0f};
  state.lighting.front_material.specular = {0.6f, 0.6f, 0.6f, 1.0f};
  state.lighting.front_material.shininess = 40.0f;
  expectBatchMatchesScalar(state, randomVertices(random, state, 200000, false), true);
}

TEST_P(VertexLanesKernel, ProcessBatchRasterMatchesScalarRasterVertices) {
  Random random(77u);
  for (int s = 0; s < 60; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const PipelineState state = randomState(random);
    expectRasterBatchMatchesScalar(state, randomVertices(random, state, 150, s % 3 == 2));
  }
}

TEST_P(VertexLanesKernel, ClipPositionsMatchClipPosition) {
  Random random(123u);
  for (int s = 0; s < 200; ++s) {
    const PipelineState state = randomState(random);
    const FixedFunctionVertexProcessing processing(state);
    const Vertices v = randomVertices(random, state, 257, s % 2 == 1);
    std::vector<glm::vec4> clip(v.positions.size());
    for (std::size_t done = 0, length = 1; done < clip.size(); done += length, length = length % 70 + 1) {
      length = std::min(length, clip.size() - done);
      processing.clipPositions(&v.positions[done], length, &clip[done]);
    }
    for (std::size_t k = 0; k < clip.size(); ++k) {
      const glm::vec4 expected = processing.clipPosition(v.positions[k]);
      EXPECT_EQ(std::memcmp(&expected, &clip[k], sizeof expected), 0) << "state " << s << " vertex " << k;
    }
  }
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(VertexLanesKernel);

}  // namespace
}  // namespace ffraster
