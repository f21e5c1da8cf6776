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

// A tile buffer's depth encoding gives back every 24-bit value and keeps their order
// (the depth test compares encoded values), for all 2^24 of them.
TEST(FramebufferTileBuffer, DepthEncodingRoundTripsAndKeepsTheOrderOfEvery24BitValue) {
  std::uint32_t previous = 0;
  for (std::uint32_t depth = 0; depth <= kDepthMax; ++depth) {
    const std::uint32_t encoded = tileDepthFromUnorm24(depth);
    ASSERT_EQ(unorm24FromTileDepth(encoded), depth);
    if (depth > 0) {
      ASSERT_GT(std::int32_t(encoded), std::int32_t(previous)) << depth;
    }
    previous = encoded;
  }
}

// A tile buffer takes its tile's pending clear (the planes are not written until
// storeTile), or the tile's pixels when none is pending; storeTile writes back exactly
// the tile's rectangle, a partial edge tile included, and nothing around it.
TEST(FramebufferTileBuffer, LoadsTheClearOrThePixelsAndStoresOnlyItsTile) {
  Framebuffer framebuffer(2 * kTileSize + 5, kTileSize + 3);  // the tiles at x 256 and y 128 are partial
  scribble(framebuffer);
  const PixelRect drawn = framebuffer.tileRect(0, 0), edge = framebuffer.tileRect(2, 1);
  TileBuffer buffer;
  // No clear pending: the tile's scribbled pixels come in; drawing and storing changes them.
  RasterTarget target = framebuffer.loadTile(drawn, buffer);
  EXPECT_EQ(target.depthRow(5)[9 - drawn.x0], tileDepthFromUnorm24(5u * 9u));
  EXPECT_EQ(target.colorRow(3)[4 * 7 + 1], std::uint8_t(4 * 7 + 1 + 3));
  target.depthRow(5)[9] = tileDepthFromUnorm24(77);
  framebuffer.storeTile(drawn, buffer);
  EXPECT_EQ(framebuffer.depthRow(5)[9], 77u);
  EXPECT_EQ(framebuffer.depthRow(6)[9], 6u * 9u);  // a pixel the "draw" left
  // A pending clear goes to the buffer, not to the planes, until the tile is stored.
  framebuffer.clear(glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  target = framebuffer.loadTile(edge, buffer);
  for (int y = edge.y0; y < edge.y1; ++y) {
    for (int x = edge.x0; x < edge.x1; ++x) {
      ASSERT_EQ(target.depthRow(y)[x - edge.x0], tileDepthFromUnorm24(kDepthMax));
      ASSERT_EQ(target.colorRow(y)[4 * (x - edge.x0) + 2], 255);
    }
  }
  target.depthRow(edge.y1 - 1)[edge.x1 - 1 - edge.x0] = tileDepthFromUnorm24(5);
  framebuffer.storeTile(edge, buffer);
  // Only now are the other tiles cleared (by the accessor): the edge tile keeps its pixel.
  const std::uint8_t* color = framebuffer.color().data();
  const std::uint32_t* depth = framebuffer.depth().data();
  for (int y = 0; y < framebuffer.height(); ++y) {
    for (int x = 0; x < framebuffer.width(); ++x) {
      const std::size_t i = std::size_t(y) * framebuffer.width() + x;
      const bool marked = x == edge.x1 - 1 && y == edge.y1 - 1;
      ASSERT_EQ(depth[i], marked ? 5u : kDepthMax) << x << ", " << y;
      ASSERT_EQ(color[4 * i + 2], 255) << x << ", " << y;
    }
  }
}

// A draw's end resolves only the colour: the depth of the tiles no triangle reached stays
// pending. The next draw to reach such a tile gets its depth cleared and its colour (the
// clear, already in the planes) copied in; a reader of depth gets the clear everywhere else.
TEST(FramebufferTileBuffer, DepthLeftPendingByAColourResolveIsClearedWhereverItIsRead) {
  Framebuffer framebuffer(2 * kTileSize + 5, kTileSize + 3);
  scribble(framebuffer);
  framebuffer.clear(glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  framebuffer.resolveColorClears();
  const PixelRect drawn = framebuffer.tileRect(1, 0);
  const int x = drawn.x0 + 3, y = 5;
  framebuffer.colorRow(y)[4 * x] = 9;  // colour now in the planes: it must come in
  TileBuffer buffer;
  RasterTarget target = framebuffer.loadTile(drawn, buffer);
  for (int ty = drawn.y0; ty < drawn.y1; ++ty) {
    for (int tx = drawn.x0; tx < drawn.x1; ++tx) {
      ASSERT_EQ(target.depthRow(ty)[tx - drawn.x0], tileDepthFromUnorm24(kDepthMax)) << tx << ", " << ty;
      ASSERT_EQ(target.colorRow(ty)[4 * (tx - drawn.x0)], tx == x && ty == y ? 9 : 0) << tx << ", " << ty;
    }
  }
  target.depthRow(y)[x - drawn.x0] = tileDepthFromUnorm24(7);  // a "fragment"
  framebuffer.storeTile(drawn, buffer);
  const std::uint8_t* color = framebuffer.color().data();
  const std::uint32_t* depth = framebuffer.depth().data();
  for (int py = 0; py < framebuffer.height(); ++py) {
    for (int px = 0; px < framebuffer.width(); ++px) {
      const std::size_t i = std::size_t(py) * framebuffer.width() + px;
      const bool marked = px == x && py == y;
      ASSERT_EQ(depth[i], marked ? 7u : kDepthMax) << px << ", " << py;
      ASSERT_EQ(color[4 * i], marked ? 9 : 0) << px << ", " << py;
      ASSERT_EQ(color[4 * i + 2], 255) << px << ", " << py;
    }
  }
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
