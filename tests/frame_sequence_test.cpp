// Frame sequences (apps/frame_sequence.h): range and shard syntax, the shard partition, the
// turntable angle formula and camera, and the ####/%04d file-name patterns.
#include <apps/frame_sequence.h>
#include <raster/det_math.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace ffraster {
namespace {

TEST(FrameRange, AcceptsRangesAndSingleFrames) {
  const FrameRange range = parseFrameRange("1-24");
  EXPECT_EQ(range.first, 1);
  EXPECT_EQ(range.last, 24);
  EXPECT_EQ(range.count(), 24);
  const FrameRange single = parseFrameRange("7");
  EXPECT_EQ(single.first, 7);
  EXPECT_EQ(single.last, 7);
}

TEST(FrameRange, RefusesBadRanges) {
  for (const char* text : {"5-3", "-1", "-3-5", "1--2", "a-b", "", "1-", "-", "1-2-3", " 1-2",
                           "1.5", "99999999999", "0-99999999999"}) {
    EXPECT_THROW(parseFrameRange(text), FrameSequenceError) << text;
  }
}

TEST(Shard, RefusesBadShards) {
  for (const char* text : {"2/2", "0/0", "-1/2", "1", "a/b", "1/2/3", ""}) {
    EXPECT_THROW(parseShard(text), FrameSequenceError) << text;
  }
  const Shard shard = parseShard("3/4");
  EXPECT_EQ(shard.index, 3);
  EXPECT_EQ(shard.count, 4);
}

TEST(Shard, ShardsPartitionTheRange) {
  const FrameRange range{10, 33};
  for (int count = 1; count <= 30; ++count) {
    std::map<int, int> seen;
    for (int index = 0; index < count; ++index) {
      for (int frame : shardFrames(range, Shard{index, count})) {
        ++seen[frame];
        EXPECT_EQ((frame - range.first) % count, index);
      }
    }
    ASSERT_EQ(int(seen.size()), range.count()) << count;
    for (const auto& [frame, times] : seen) {
      EXPECT_GE(frame, range.first);
      EXPECT_LE(frame, range.last);
      EXPECT_EQ(times, 1) << frame;
    }
  }
  EXPECT_EQ(shardFrames(FrameRange{5, 5}, Shard{1, 2}).size(), 0u);
}

TEST(Orbit, AngleSplitsTheTurnWithoutRepeatingTheFirstFrame) {
  const FrameRange range{1, 24};
  EXPECT_DOUBLE_EQ(orbitAngleDegrees(range, 360.0, 1), 0.0);
  EXPECT_DOUBLE_EQ(orbitAngleDegrees(range, 360.0, 2), 15.0);
  EXPECT_DOUBLE_EQ(orbitAngleDegrees(range, 360.0, 24), 345.0);
  EXPECT_DOUBLE_EQ(orbitAngleDegrees(FrameRange{0, 3}, 90.0, 2), 45.0);
  EXPECT_DOUBLE_EQ(orbitAngleDegrees(FrameRange{4, 4}, 360.0, 4), 0.0);
}

TEST(Orbit, CameraTurnsAboutUpThroughTheCentre) {
  Camera camera;
  camera.center = {1.0f, 2.0f, 0.5f};
  camera.eye = {1.0f, -2.0f, 3.0f};  // 4 units along -y from the centre
  camera.up = {0.0f, 0.0f, 1.0f};
  const Camera turned = orbitCamera(camera, 90.0);
  // Counter-clockwise seen from +z: -y turns to +x.
  EXPECT_NEAR(turned.eye.x, 5.0f, 1e-6f);
  EXPECT_NEAR(turned.eye.y, 2.0f, 1e-6f);
  EXPECT_FLOAT_EQ(turned.eye.z, 3.0f);
  EXPECT_EQ(turned.center, camera.center);
  EXPECT_EQ(turned.up, camera.up);
  EXPECT_EQ(orbitCamera(camera, 0.0).eye, camera.eye);
  // A Y-up camera turns about y: +z turns to +x, and up stays.
  Camera y_up;
  y_up.eye = {0, 1, 4};
  y_up.center = {0, 1, 0};
  y_up.up = {0, 2, 0};
  const Camera upright = orbitCamera(y_up, 90.0);
  EXPECT_NEAR(upright.eye.x, 4.0f, 1e-6f);
  EXPECT_FLOAT_EQ(upright.eye.y, 1.0f);
  EXPECT_NEAR(upright.eye.z, 0.0f, 1e-6f);
  EXPECT_EQ(upright.up, y_up.up);
}

// For up = +z the turn is bit for bit the plain turn about world z, so Z-up sequences keep
// their bytes and their stamps.
TEST(Orbit, ZUpTurnIsExactlyTheTurnAboutWorldZ) {
  Camera camera;
  camera.center = {0.25f, -0.5f, 0.125f};
  camera.eye = {0.5f, -3.5f, 1.8f};
  camera.up = {0.0f, 0.0f, 3.0f};
  for (const double degrees : {0.0, 15.0, 90.0, 137.5, 200.0, 345.0}) {
    const double radians = degrees * (kPi / 180.0);
    const double c = detCos(radians), s = detSin(radians);
    const glm::dvec3 center(camera.center);
    const glm::dvec3 v = glm::dvec3(camera.eye) - center;
    const glm::vec3 expected(center + glm::dvec3(c * v.x - s * v.y, s * v.x + c * v.y, v.z));
    EXPECT_EQ(orbitCamera(camera, degrees).eye, expected) << degrees;
  }
}

TEST(FramePattern, ExpandsHashesAndPrintfConversions) {
  EXPECT_EQ(expandFramePattern("out.####.png", 7), "out.0007.png");
  EXPECT_EQ(expandFramePattern("out.#.png", 12), "out.12.png");
  EXPECT_EQ(expandFramePattern("out.%04d.exr", 42), "out.0042.exr");
  EXPECT_EQ(expandFramePattern("out.%d.exr", 42), "out.42.exr");
  EXPECT_EQ(expandFramePattern("shots/##/beauty.###.png", 5), "shots/05/beauty.005.png");
  EXPECT_EQ(expandFramePattern("plain.png", 3), "plain.png");
  EXPECT_EQ(expandFramePattern("out.####.png", 123456), "out.123456.png");
  EXPECT_TRUE(hasFramePattern("a.####.png"));
  EXPECT_TRUE(hasFramePattern("a.%04d.png"));
  EXPECT_TRUE(hasFramePattern("a.%d.png"));
  EXPECT_FALSE(hasFramePattern("a.png"));
  EXPECT_FALSE(hasFramePattern("100%.png"));
}

}  // namespace
}  // namespace ffraster
