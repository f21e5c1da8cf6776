// Golden-image tests: every reference/<name>.json that has a reference/<name>.png is
// rendered and compared with it exactly, pixel for pixel.
//
// On a mismatch the test writes actual.png, expected.png and an amplified diff.png to
// <build>/test-output/golden/<name>/ and prints how many pixels differ and by how much.
// Re-baselining is a deliberate, separate command that the tests never run by themselves:
//   FFRASTER_UPDATE_REFERENCES=1 build/tests/ffraster_tests --gtest_filter='Golden*'
// rewrites only the references whose image changed and lists them.
#include <scene/image_compare.h>
#include <scene/image_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> referenceNames() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(FFRASTER_SOURCE_DIR) / "reference")) {
    const fs::path p = entry.path();
    if (p.extension() == ".json" && fs::exists(fs::path(p).replace_extension(".png"))) {
      names.push_back(p.stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool updateRequested() {
  const char* value = std::getenv("FFRASTER_UPDATE_REFERENCES");
  return value && std::string(value) == "1";
}

void writeFailureImages(const std::string& name, const Rgba8Image& actual, const Rgba8Image& expected) {
  const fs::path dir = fs::path(FFRASTER_TEST_OUTPUT_DIR) / "golden" / name;
  fs::create_directories(dir);
  writeImage((dir / "actual.png").string(), actual);
  writeImage((dir / "expected.png").string(), expected);
  if (actual.width == expected.width && actual.height == expected.height) {
    writeImage((dir / "diff.png").string(), differenceImage(actual, expected));
  }
  std::printf("golden %s: wrote actual, expected and diff to %s\n", name.c_str(), dir.c_str());
}

class GoldenImage : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenImage, MatchesReferenceExactly) {
  const std::string name = GetParam();
  const fs::path base = fs::path(FFRASTER_SOURCE_DIR) / "reference" / name;
  const Scene scene = loadSceneFile(base.string() + ".json");
  const Rgba8Image actual = imageFromFramebuffer(renderScene(scene));
  const std::string expected_path = base.string() + ".png";
  const Rgba8Image expected = readImage(expected_path);
  const ImageDifference difference = compareImages(actual, expected);
  if (!difference.identical() && updateRequested()) {
    writeImage(expected_path, actual);
    std::printf("updated reference %s.png (%s)\n", name.c_str(), difference.summary().c_str());
    return;
  }
  if (!difference.identical()) writeFailureImages(name, actual, expected);
  EXPECT_TRUE(difference.identical()) << name << ": " << difference.summary();
}

INSTANTIATE_TEST_SUITE_P(Reference, GoldenImage, ::testing::ValuesIn(referenceNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ffraster
