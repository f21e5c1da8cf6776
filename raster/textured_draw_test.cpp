// Textured draws through the whole pipeline: every layout and every SIMD target draws the
// texture (none may fall back to an untextured draw), texels land where GL puts them, and
// the threads do not change the bytes.
#include <raster/pipeline.h>
#include <raster/simd_targets_test_util.h>
#include <raster/texture_object.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace ffraster {
namespace {

constexpr int kSize = 64;
constexpr std::uint8_t kDark[4] = {20, 90, 200, 255};
constexpr std::uint8_t kLight[4] = {250, 180, 10, 255};

// A 4 x 4 checker, bottom row first, texel (0, 0) dark.
std::shared_ptr<const TextureObject> checker4() {
  std::vector<std::uint8_t> rgba;
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::uint8_t* texel = (x + y) % 2 == 0 ? kDark : kLight;
      rgba.insert(rgba.end(), texel, texel + 4);
    }
  }
  return std::make_shared<TextureObject>(4, 4, rgba.data());
}

// The window-filling square in clip space (identity matrices), s and t from 0 to 1.
struct Square {
  std::vector<glm::vec3> positions{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  std::vector<glm::vec3> normals{4, glm::vec3(0, 0, 1)};
  std::vector<glm::vec2> texcoords{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<std::uint32_t> indices{0, 1, 2, 0, 2, 3};
};

PipelineState texturedState() {
  PipelineState state;
  state.texture.enabled = true;
  state.texture.object = checker4();
  state.texture.sampler.min_filter = MinFilter::Nearest;
  state.texture.sampler.mag_filter = MagFilter::Nearest;
  state.texture.env_mode = TextureEnvMode::Replace;
  state.lighting.lights[0].enabled = true;
  state.lighting.lights[0].diffuse = glm::vec4(1.0f);
  return state;
}

std::vector<std::uint8_t> draw(const PipelineState& state, bool aovs, int threads = 0) {
  const Square square;
  Framebuffer framebuffer(kSize, kSize);
  if (aovs) framebuffer.enableAovs();
  framebuffer.clear(glm::vec4(0.0f));
  const VertexArrays arrays{square.positions.data(), square.normals.data(), nullptr, square.positions.size(),
                            nullptr, square.texcoords.data()};
  const FixedFunctionVertexShader shader(state, arrays);
  drawTriangles(state, shader, square.indices.data(), square.indices.size(), framebuffer, {threads, 1});
  return {framebuffer.color().begin(), framebuffer.color().end()};
}

// Pixel (x, y) of the y-down window samples texel (x / 16, (63 - y) / 16): t = 0 is the
// window's bottom row.
void expectChecker(const std::vector<std::uint8_t>& rgba, const std::string& what) {
  int wrong = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const int tx = x / 16, ty = (kSize - 1 - y) / 16;
      const std::uint8_t* expected = (tx + ty) % 2 == 0 ? kDark : kLight;
      if (std::memcmp(&rgba[(std::size_t(y) * kSize + x) * 4], expected, 4) != 0 && ++wrong <= 3) {
        ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") is not its texel";
      }
    }
  }
  EXPECT_EQ(wrong, 0) << what;
}

class TexturedDraw : public PerSimdTarget {};

TEST_P(TexturedDraw, EveryLayoutDrawsTheTexture) {
  for (int bits = 0; bits < 16; ++bits) {
    PipelineState state = texturedState();
    if (bits & 1) state.lighting.model.color_control = ColorControl::kSeparateSpecularColor;
    if (bits & 2) state.lighting.model.two_side = true;
    if (bits & 4) state.raster.shade_model = ShadeModel::kFlat;
    const bool aovs = bits & 8;
    expectChecker(draw(state, aovs), "layout " + std::to_string(bits));
  }
  PipelineState unlit = texturedState();
  unlit.lighting.enabled = false;
  expectChecker(draw(unlit, false), "unlit");
}

TEST_P(TexturedDraw, TextureOffOrWithoutObjectIsUntextured) {
  PipelineState state = texturedState();
  state.lighting.enabled = false;  // every pixel the current colour, white
  state.texture.enabled = false;
  const std::vector<std::uint8_t> off = draw(state, false);
  state.texture.enabled = true;
  state.texture.object = nullptr;
  EXPECT_EQ(draw(state, false), off);
  for (std::size_t k = 0; k < off.size(); ++k) ASSERT_EQ(off[k], 255) << "byte " << k;
}

TEST_P(TexturedDraw, ThreadCountDoesNotChangeTheBytes) {
  PipelineState state = texturedState();
  state.texture.sampler.min_filter = MinFilter::LinearMipmapLinear;
  state.texture.sampler.mag_filter = MagFilter::Linear;
  state.texture.env_mode = TextureEnvMode::Modulate;
  state.texture.matrix[0][0] = 7.3f;   // minified along s, magnified along t
  state.texture.matrix[1][3] = 0.4f;   // and projective
  const std::vector<std::uint8_t> one = draw(state, false, 1);
  EXPECT_EQ(draw(state, false, 2), one);
  EXPECT_EQ(draw(state, false, 3), one);
}

FFRASTER_INSTANTIATE_PER_SIMD_TARGET(TexturedDraw);

}  // namespace
}  // namespace ffraster
