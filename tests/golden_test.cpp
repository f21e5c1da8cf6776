// Golden-image tests: every reference/<name>.json that has a reference/<name>.png is
// rendered and compared with it exactly, pixel for pixel.
//
// On a mismatch the test writes actual.png, expected.png, an amplified diff.png and
// summary.txt to <build>/test-output/golden/<name>/ and prints how many pixels differ and
// by how much. After every golden test (pass or fail) <build>/test-output/golden/index.html
// is regenerated from the failure folders present, so it shows actual, expected and diff
// side by side for every current failure; a passing test removes its stale folder. Built
// from the file system, not from in-process state, it is right whether the tests run in
// one process or one process each (ctest).
// Re-baselining is a deliberate, separate command that the tests never run by themselves:
//   tools/update-references.sh
// (FFRASTER_UPDATE_REFERENCES=1 <build>/tests/ffraster_tests --gtest_filter='Reference/GoldenImage.*')
// rewrites only the references whose image changed and lists them.
#include <apps/image_compare.h>
#include <io/image_file.h>
#include <io/mesh_file.h>
#include <io/texture_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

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

// A one-step difference shows as 128 of 255 in diff.png: golden failures are usually tiny.
constexpr int kDiffGain = 128;

fs::path goldenOutputDir() { return fs::path(FFRASTER_TEST_OUTPUT_DIR) / "golden"; }

// Through a temporary file of this process's own: CTest runs the golden tests as parallel
// processes, and with one shared temporary name one process's rename could take the
// other's file away (fs::rename threw, and a golden test failed with identical pixels).
void writeTextFile(const fs::path& path, const std::string& text) {
  const fs::path temporary = fs::path(path).concat(".tmp." + std::to_string(getpid()));
  { std::ofstream(temporary) << text; }
  fs::rename(temporary, path);
}

std::string readTextFile(const fs::path& path) {
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

void writeFailureImages(const std::string& name, const Rgba8Image& actual, const Rgba8Image& expected,
                        const ImageDifference& difference) {
  const fs::path dir = goldenOutputDir() / name;
  fs::create_directories(dir);
  writeImage((dir / "actual.png").string(), actual);
  writeImage((dir / "expected.png").string(), expected);
  if (actual.width == expected.width && actual.height == expected.height) {
    writeImage((dir / "diff.png").string(), differenceImage(actual, expected, kDiffGain));
  }
  writeTextFile(dir / "summary.txt", difference.summary());
  std::printf("golden %s: wrote actual, expected and diff to %s\n", name.c_str(), dir.c_str());
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

// One table row: the name and statistics, then actual, expected and diff side by side.
std::string failureRow(const std::string& name, const std::string& summary) {
  std::ostringstream row;
  row << "<tr><th colspan=3>" << htmlEscape(name) << "<br><small>" << htmlEscape(summary)
      << "</small></th></tr>\n<tr>";
  for (const char* image : {"actual", "expected", "diff"}) {
    row << "<td><a href=\"" << name << "/" << image << ".png\"><img src=\"" << name << "/" << image
        << ".png\"></a><br>" << image << "</td>";
  }
  row << "</tr>\n";
  return row.str();
}

// The failure folders now present, sorted by name.
std::vector<std::string> failureNames() {
  std::vector<std::string> names;
  if (!fs::exists(goldenOutputDir())) return names;
  for (const auto& entry : fs::directory_iterator(goldenOutputDir())) {
    if (fs::exists(entry.path() / "summary.txt")) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void writeFailureIndex() {
  const std::vector<std::string> names = failureNames();
  std::ostringstream html;
  html << "<!doctype html>\n<meta charset=utf-8><title>ffraster golden failures</title>\n"
       << "<style>body{font-family:sans-serif;background:#333;color:#eee}td,th{padding:4px;"
       << "text-align:center;vertical-align:top}img{max-width:32vw;image-rendering:pixelated}"
       << "a{color:#9cf}</style>\n<h1>Golden-image failures: " << names.size() << "</h1>\n"
       << "<p>actual (this build), expected (reference/), diff (|actual - expected| x " << kDiffGain << ", alpha "
       << "in every colour). Re-baseline with <code>tools/update-references.sh</code>.</p>\n<table>\n";
  for (const std::string& name : names) {
    html << failureRow(name, readTextFile(goldenOutputDir() / name / "summary.txt"));
  }
  html << "</table>\n";
  fs::create_directories(goldenOutputDir());
  writeTextFile(goldenOutputDir() / "index.html", html.str());
}

class GoldenImage : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenImage, MatchesReferenceExactly) {
  const std::string name = GetParam();
  const fs::path base = fs::path(FFRASTER_SOURCE_DIR) / "reference" / name;
  const Scene scene = loadSceneFile(base.string() + ".json");
  const Rgba8Image actual = imageFromFramebuffer(renderScene(scene, {}, [](const SurfaceObject& o) { return readMeshObject(o); },
                                                                 [](const FileTexture& t) { return readTextureObject(t, ~std::uint64_t(0)); }));
  const std::string expected_path = base.string() + ".png";
  const Rgba8Image expected = readImage(expected_path);
  const ImageDifference difference = compareImages(actual, expected);
  const bool updated = !difference.identical() && updateRequested();
  if (updated) {
    writeImage(expected_path, actual);
    std::printf("updated reference %s.png (%s)\n", name.c_str(), difference.summary().c_str());
  }
  if (difference.identical() || updated) {
    fs::remove_all(goldenOutputDir() / name);  // a failure of an earlier run, now fixed
  } else {
    writeFailureImages(name, actual, expected, difference);
  }
  writeFailureIndex();
  EXPECT_TRUE(difference.identical() || updated) << name << ": " << difference.summary();
}

INSTANTIATE_TEST_SUITE_P(Reference, GoldenImage, ::testing::ValuesIn(referenceNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ffraster
