// Image comparison (apps/image_compare.h): the statistics, and idiff's verdict rules as
// `ffraster diff` applies them (-fail, -failpercent, -warn, -warnpercent in [0, 1] units).
#include <apps/image_compare.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace ffraster {
namespace {

Rgba8Image grey(int width, int height, std::uint8_t value) {
  return {width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4, value)};
}

void setChannel(Rgba8Image& image, int x, int y, int c, std::uint8_t value) {
  image.pixels[(std::size_t(y) * image.width + x) * 4 + c] = value;
}

// 10 x 10 grey image; pixel (3, 2) blue +5 steps, pixel (7, 9) green +1 step.
struct TwoDifferences : ::testing::Test {
  Rgba8Image a = grey(10, 10, 100);
  Rgba8Image b = grey(10, 10, 100);
  void SetUp() override {
    setChannel(b, 3, 2, 2, 105);
    setChannel(b, 7, 9, 1, 101);
  }
};

TEST_F(TwoDifferences, StatisticsNameTheLargestDifferenceAndWhere) {
  const ImageDifference d = compareImages(a, b);
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(d.pixels, 100u);
  EXPECT_EQ(d.differing_pixels, 2u);
  EXPECT_EQ(d.max_difference, 5);
  EXPECT_EQ(d.max_x, 3);
  EXPECT_EQ(d.max_y, 2);
  EXPECT_EQ(d.max_channel, 2);
  EXPECT_DOUBLE_EQ(d.mean_difference, 6.0 / 400.0);
  EXPECT_EQ(d.histogram[0], 98u);
  EXPECT_EQ(d.histogram[1], 1u);
  EXPECT_EQ(d.histogram[5], 1u);
  EXPECT_EQ(d.summary(),
            "2 of 100 pixels differ; largest difference 5/255 at (3, 2, B); mean channel difference 0.015");
}

TEST_F(TwoDifferences, PixelsAboveCountsStrictlyGreaterIn01Units) {
  const ImageDifference d = compareImages(a, b);
  EXPECT_EQ(d.pixelsAbove(1e-6), 2u);
  EXPECT_EQ(d.pixelsAbove(1.0 / 255.0), 1u);  // 1 step is not more than 1/255
  EXPECT_EQ(d.pixelsAbove(4.5 / 255.0), 1u);
  EXPECT_EQ(d.pixelsAbove(5.0 / 255.0), 0u);
}

TEST_F(TwoDifferences, DefaultThresholdsAreExact) {
  EXPECT_EQ(judgeDifference(compareImages(a, b), {}), CompareVerdict::kFailure);
  EXPECT_EQ(judgeDifference(compareImages(a, a), {}), CompareVerdict::kPass);
}

TEST_F(TwoDifferences, FailAndWarnFollowIdiff) {
  const ImageDifference d = compareImages(a, b);
  CompareThresholds t;
  t.fail = 0.1;  // nothing fails; the default warn threshold still sees both pixels
  EXPECT_EQ(judgeDifference(d, t), CompareVerdict::kWarning);
  t.warn = 0.1;
  EXPECT_EQ(judgeDifference(d, t), CompareVerdict::kPass);
  t = {};
  t.fail_percent = 2.0;  // 2 of 100 pixels fail: not more than 2 %
  EXPECT_EQ(judgeDifference(d, t), CompareVerdict::kWarning);
  t.fail_percent = 1.9;
  EXPECT_EQ(judgeDifference(d, t), CompareVerdict::kFailure);
  t = {};
  t.fail = 2.0 / 255.0;  // only the 5-step pixel fails: 1 %
  t.fail_percent = 1.0;
  t.warn_percent = 2.0;
  EXPECT_EQ(judgeDifference(d, t), CompareVerdict::kPass);
}

TEST(ImageCompare, DifferentSizesAreTheirOwnVerdict) {
  const ImageDifference d = compareImages(grey(4, 4, 0), grey(4, 5, 0));
  EXPECT_FALSE(d.same_size);
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(judgeDifference(d, {}), CompareVerdict::kDifferentSize);
  EXPECT_STREQ(verdictName(CompareVerdict::kWarning), "WARNING");
}

TEST(ImageCompare, DifferenceImageAmplifiesAndShowsAlpha) {
  Rgba8Image a = grey(2, 1, 10), b = grey(2, 1, 10);
  setChannel(b, 0, 0, 0, 12);   // red +2 -> 32 at gain 16
  setChannel(b, 1, 0, 3, 11);   // alpha +1 -> 16 in every colour channel
  const Rgba8Image d = differenceImage(a, b);
  EXPECT_EQ(std::vector<std::uint8_t>(d.pixels.begin(), d.pixels.end()),
            (std::vector<std::uint8_t>{32, 0, 0, 255, 16, 16, 16, 255}));
}

}  // namespace
}  // namespace ffraster
