// The deferred clear: whatever order tiles are prepared, drawn or left alone in, every
// accessor shows exactly what an immediate glClear would have left.
#include <raster/fragment_output.h>
#include <raster/framebuffer.h>

#include <gtest/gtest.h>

#include <cstdint>

namespace ffraster {
namespace {

// Every pixel has the clear colour `rgba`, depth 1.0 and zero AOVs.
void expectCleared(const Framebuffer& framebuffer, const std::uint8_t (&rgba)[4]) {
  const std::size_t pixels = std::size_t(framebuffer.width()) * framebuffer.height();
  ASSERT_EQ(framebuffer.color().size(), pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int k = 0; k < 4; ++k) ASSERT_EQ(framebuffer.color()[4 * i + k], rgba[k]) << "pixel " << i;
    ASSERT_EQ(framebuffer.depth()[i], kDepthMax) << "pixel " << i;
  }
  if (!framebuffer.hasAovs()) return;
  for (std::size_t i = 0; i < pixels; ++i) {
    ASSERT_EQ(framebuffer.aovs().eye_normal[i], glm::vec3(0.0f));
    ASSERT_EQ(framebuffer.aovs().eye_position[i], glm::vec3(0.0f));
    ASSERT_EQ(framebuffer.aovs().uv[i], glm::vec2(0.0f));
    ASSERT_EQ(framebuffer.aovs().object_id[i], 0u);
    ASSERT_EQ(framebuffer.aovs().primitive_id[i], 0u);
  }
}

// Writes junk into every pixel (through the resolving accessors).
void scribble(Framebuffer& framebuffer) {
  for (int y = 0; y < framebuffer.height(); ++y) {
    for (int x = 0; x < framebuffer.width() * 4; ++x) framebuffer.colorRow(y)[x] = std::uint8_t(x + y);
    for (int x = 0; x < framebuffer.width(); ++x) framebuffer.depthRow(y)[x] = std::uint32_t(x * y);
  }
  if (framebuffer.hasAovs()) {
    for (auto& n : framebuffer.aovs().eye_normal) n = glm::vec3(1.0f);
    for (auto& uv : framebuffer.aovs().uv) uv = glm::vec2(2.0f);
  }
}

// The planes are not written when allocated: a new framebuffer holds a pending clear to
// zero colour and depth 1.0, AOVs included.
TEST(FramebufferClear, ANewFramebufferIsClearedToZeroAndFarDepth) {
  const std::uint8_t zero[4] = {0, 0, 0, 0};
  Framebuffer plain(130, 67);
  expectCleared(plain, zero);
  Framebuffer with_aovs(130, 67);
  with_aovs.enableAovs();
  expectCleared(with_aovs, zero);
}

// AOVs enabled after some tiles were drawn start at zero there too (no pending clear
// covers those tiles any more).
TEST(FramebufferClear, AovsEnabledAfterADrawStartAtZero) {
  {  // leaves junk in the blocks the next framebuffer of this size reuses
    Framebuffer junk(2 * kTileSize + 5, kTileSize + 3);
    junk.enableAovs();
    scribble(junk);
    for (auto& id : junk.aovs().object_id) id = 9;
  }
  Framebuffer framebuffer(2 * kTileSize + 5, kTileSize + 3);
  framebuffer.clear(glm::vec4(0.0f));
  const RasterTarget target = framebuffer.prepareRect({kTileSize + 1, 1, kTileSize + 2, 2});
  target.depthRow(1)[kTileSize + 1] = 7;  // a "fragment" in tile (1, 0)
  framebuffer.enableAovs();
  const std::size_t pixels = std::size_t(framebuffer.width()) * framebuffer.height();
  for (std::size_t i = 0; i < pixels; ++i) {
    ASSERT_EQ(framebuffer.aovs().eye_normal[i], glm::vec3(0.0f)) << "pixel " << i;
    ASSERT_EQ(framebuffer.aovs().eye_position[i], glm::vec3(0.0f)) << "pixel " << i;
    ASSERT_EQ(framebuffer.aovs().uv[i], glm::vec2(0.0f)) << "pixel " << i;
    ASSERT_EQ(framebuffer.aovs().object_id[i], 0u) << "pixel " << i;
    ASSERT_EQ(framebuffer.aovs().primitive_id[i], 0u) << "pixel " << i;
  }
  EXPECT_EQ(framebuffer.depth()[std::size_t(framebuffer.width()) + kTileSize + 1], 7u);
}

TEST(FramebufferClear, EveryAccessorSeesTheClearBeforeAnyDraw) {
  Framebuffer framebuffer(130, 67);  // partial tiles on the right and at the bottom
  framebuffer.enableAovs();
  scribble(framebuffer);
  framebuffer.clear(glm::vec4(1.0f, 0.5f, 0.0f, 0.25f));
  const std::uint8_t rgba[4] = {255, 128, 0, 64};
  expectCleared(framebuffer, rgba);
}

TEST(FramebufferClear, PrepareRectClearsOnlyTheTilesItMeets) {
  Framebuffer framebuffer(3 * kTileSize, 2 * kTileSize);
  scribble(framebuffer);
  framebuffer.clear(glm::vec4(0.0f));
  // A rectangle inside tile (1, 0): that tile is cleared whole, tile (0, 0) not yet.
  const RasterTarget target = framebuffer.prepareRect({kTileSize + 3, 5, kTileSize + 9, 7});
  EXPECT_EQ(target.depthRow(kTileSize - 1)[2 * kTileSize - 1], kDepthMax);
  EXPECT_EQ(target.depthRow(0)[kTileSize], kDepthMax);
  EXPECT_EQ(target.depthRow(1)[1], 1u);  // scribbled x * y, tile (0, 0) still pending
  target.depthRow(5)[kTileSize + 3] = 7;  // a "fragment"
  // Preparing again must not clear the drawn tile a second time.
  framebuffer.prepareRect({kTileSize, 0, kTileSize + 1, 1});
  EXPECT_EQ(framebuffer.depth()[5 * framebuffer.width() + kTileSize + 3], 7u);
  EXPECT_EQ(framebuffer.depth()[1 * framebuffer.width() + 1], kDepthMax);  // resolved by depth()
}

TEST(FramebufferClear, RectangleAcrossTilesClearsEachOfThem) {
  Framebuffer framebuffer(2 * kTileSize + 5, 2 * kTileSize + 5);
  scribble(framebuffer);
  framebuffer.clear(glm::vec4(0.0f));
  const RasterTarget target = framebuffer.prepareRect({0, 0, framebuffer.width(), framebuffer.height()});
  for (int y = 0; y < framebuffer.height(); ++y) {
    for (int x = 0; x < framebuffer.width(); ++x) ASSERT_EQ(target.depthRow(y)[x], kDepthMax);
  }
}

TEST(FramebufferClear, TheLastOfTwoClearsWins) {
  Framebuffer framebuffer(70, 70);
  framebuffer.clear(glm::vec4(1.0f));
  framebuffer.prepareRect({0, 0, 1, 1});  // one tile takes the first clear
  framebuffer.clear(glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  const std::uint8_t rgba[4] = {0, 0, 255, 255};
  expectCleared(framebuffer, rgba);
}

TEST(FramebufferClear, CopiesOfAPendingClearResolveToTheSamePixels) {
  Framebuffer framebuffer(100, 90);
  framebuffer.enableAovs();
  scribble(framebuffer);
  framebuffer.clear(glm::vec4(0.2f, 0.4f, 0.6f, 0.8f));
  Framebuffer copy(1, 1);
  copy = framebuffer;
  const Framebuffer constructed(framebuffer);
  const std::uint8_t rgba[4] = {colorToUnorm8(0.2f), colorToUnorm8(0.4f), colorToUnorm8(0.6f),
                                colorToUnorm8(0.8f)};
  expectCleared(copy, rgba);
  expectCleared(constructed, rgba);
  expectCleared(framebuffer, rgba);
}

}  // namespace
}  // namespace ffraster
