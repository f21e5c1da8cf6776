// TextureObject: the mipmap chain follows the scene format's rule exactly.
#include <raster/texture_object.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace ffraster {
namespace {

std::vector<std::uint8_t> greyTexture(const std::vector<int>& values) {
  std::vector<std::uint8_t> rgba;
  for (int v : values) rgba.insert(rgba.end(), {std::uint8_t(v), std::uint8_t(v), std::uint8_t(v), 255});
  return rgba;
}

TEST(TextureObject, LevelSizesHalveDownToOneByOne) {
  const std::vector<std::uint8_t> data(13 * 7 * 4, 0);
  const TextureObject tex(13, 7, data.data());
  ASSERT_EQ(tex.levelCount(), 4);
  const int expected[4][2] = {{13, 7}, {6, 3}, {3, 1}, {1, 1}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(tex.level(k).width, expected[k][0]);
    EXPECT_EQ(tex.level(k).height, expected[k][1]);
  }
  EXPECT_EQ(mipmapLevelCount(1, 1), 1);
  EXPECT_EQ(mipmapLevelCount(1, 8), 4);
  EXPECT_EQ(textureBytesNeeded(13, 7), std::size_t(13 * 7 + 6 * 3 + 3 * 1 + 1) * 4);
  EXPECT_EQ(tex.texels().size(), textureBytesNeeded(13, 7));
}

TEST(TextureObject, AveragesRoundHalfUpAndDropTheOddLastRowAndColumn) {
  // 3 x 3, bottom row first; level 1 is 1 x 1 from the lower-left 2 x 2 only.
  const std::vector<std::uint8_t> data = greyTexture({10, 11, 200, 13, 14, 200, 200, 200, 200});
  const TextureObject tex(3, 3, data.data());
  ASSERT_EQ(tex.levelCount(), 2);
  EXPECT_EQ(tex.texel(1, 0, 0)[0], (10 + 11 + 13 + 14 + 2) >> 2);  // 12
  EXPECT_EQ(tex.texel(1, 0, 0)[3], 255);
}

TEST(TextureObject, OneTexelWideAveragesPairs) {
  const std::vector<std::uint8_t> data = greyTexture({1, 2, 7, 8});  // 1 x 4
  const TextureObject tex(1, 4, data.data());
  ASSERT_EQ(tex.levelCount(), 3);
  EXPECT_EQ(tex.texel(1, 0, 0)[0], 2);  // (1 + 2 + 1) >> 1
  EXPECT_EQ(tex.texel(1, 0, 1)[0], 8);  // (7 + 8 + 1) >> 1
  EXPECT_EQ(tex.texel(2, 0, 0)[0], 5);  // (2 + 8 + 1) >> 1
}

TEST(TextureObject, RefusesAnEmptySize) {
  const std::uint8_t texel[4] = {};
  EXPECT_THROW(TextureObject(0, 1, texel), std::invalid_argument);
}

}  // namespace
}  // namespace ffraster
