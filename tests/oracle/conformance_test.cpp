// Conformance tests: ffraster against OpenGL 2.1 on Mesa's llvmpipe (the oracle).
//
// Contract: every scene listed in tests/conformance/index.json is drawn by ffraster
// (renderSceneMesh) and by the oracle (renderWithOpenGL) from the same mesh, and must meet
// the thresholds: identical >= 99.5 %, within 1 of 255 >= 99.99 %, coverage
// mismatch <= 0.01 % of the pixels. The fill-rule tests draw triangles given directly in
// GL window coordinates (an exact ortho mapping, lighting off) whose edges pass through
// pixel centres, and demand the same coverage, pixel for pixel. On failure the images go to
// <build>/test-output/conformance/<case>/ (ffraster.png, opengl.png, diff.png).
#include <tests/oracle/compare.h>
#include <tests/oracle/conformance_suite.h>
#include <tests/oracle/gl_context.h>
#include <tests/oracle/gl_oracle.h>
#include <io/ply_file.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <array>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace ffraster::oracle {
namespace {

const std::string kConformanceDir = FFRASTER_CONFORMANCE_DIR;
const std::string kOutputDir = FFRASTER_CONFORMANCE_OUTPUT_DIR;

// Scenes ---------------------------------------------------------------------------------

std::vector<SceneEntry> sceneEntriesOrEmpty() {
  try {
    return loadSceneIndex(kConformanceDir);
  } catch (const std::exception& e) {
    std::cerr << "conformance index: " << e.what() << "\n";
    return {};
  }
}

TEST(ConformanceOracle, RunsOnLlvmpipe) {
  const OracleImage image = renderWithOpenGL(windowAlignedScene(4, 4), Mesh{});
  std::cout << "[ oracle   ] GL_RENDERER: " << image.renderer << "\n";
  EXPECT_TRUE(isLlvmpipe(image.renderer)) << "GL_RENDERER is " << image.renderer;
  ASSERT_EQ(image.rgba.size(), 4u * 4u * 4u);
  EXPECT_TRUE(std::all_of(image.rgba.begin(), image.rgba.end(), [](auto v) { return v == 0; }));
}

// `--export-mesh` promises that feeding the PLY file to a GL program reproduces the
// conformance results: draw the main scene from the mesh read back from its PLY file.
TEST(ConformanceOracle, ExportedPlyMeshReproducesTheResults) {
  const Scene scene = loadSceneFile(kConformanceDir + "/bumpy_torus.json");
  const std::string path = (std::filesystem::temp_directory_path() /
                                 ("ffraster_conformance_" + std::to_string(getpid()) + ".ply")).string();
  writePly(path, buildMesh(scene.objects.front()));
  const SceneRun run = runMesh(scene, readPly(path));
  std::filesystem::remove(path);
  EXPECT_GE(run.comparison.percentIdentical(), kMinPercentIdentical);
  EXPECT_GE(run.comparison.percentWithinOne(), kMinPercentWithinOne);
  EXPECT_LE(run.comparison.percentCoverageMismatch(), kMaxPercentCoverageMismatch);
}

TEST(ConformanceIndex, ListsEverySceneFileOnce) {
  const std::vector<SceneEntry> entries = sceneEntriesOrEmpty();
  std::vector<std::string> listed;
  for (const SceneEntry& e : entries) listed.push_back(e.name + ".json");
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, sceneFilesOnDisk(kConformanceDir));
  EXPECT_GE(entries.size(), 14u);
}


}  // namespace

// gtest prints parameters with these (instead of their bytes).
void PrintTo(const SceneEntry& entry, std::ostream* out) { *out << entry.name; }

namespace {

class ConformanceScene : public ::testing::TestWithParam<SceneEntry> {};

TEST_P(ConformanceScene, MatchesOpenGL) {
  const SceneRun run = runScene(GetParam());
  const ImageComparison& c = run.comparison;
  std::cout << "[ scene    ] " << run.entry.name << " " << run.width << "x" << run.height
            << ", " << run.triangles << " triangles: " << summarize(c) << "\n";
  EXPECT_GE(c.percentIdentical(), kMinPercentIdentical);
  EXPECT_GE(c.percentWithinOne(), kMinPercentWithinOne);
  EXPECT_LE(c.percentCoverageMismatch(), kMaxPercentCoverageMismatch);
  EXPECT_GT(c.covered_both, 0) << "the scene draws nothing: check the camera";
  if (!run.passes()) {
    std::cout << describeExamples(c);
    writeComparisonImages(run, kOutputDir + "/" + run.entry.name);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ConformanceScene, ::testing::ValuesIn(sceneEntriesOrEmpty()),
                         [](const ::testing::TestParamInfo<SceneEntry>& info) {
                           return info.param.name;
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ConformanceScene);

// Fill rule ------------------------------------------------------------------------------
// Triangles in GL window coordinates: origin at the bottom-left corner, y up, pixel (x, y)
// has its sample at (x + 0.5, y + 0.5). Images are top row first, so GL row y is image row
// height - 1 - y.

using Triangle = std::array<glm::vec2, 3>;

struct FillCase {
  std::string name;
  int width = 32;
  int height = 32;
  std::vector<Triangle> triangles;
};

Mesh windowMesh(const std::vector<Triangle>& triangles) {
  Mesh mesh;
  for (const Triangle& t : triangles) {
    for (const glm::vec2& p : t) {
      mesh.indices.push_back(std::uint32_t(mesh.positions.size()));
      mesh.positions.emplace_back(p.x, p.y, 0.0f);
      mesh.normals.emplace_back(0.0f, 0.0f, 1.0f);
      mesh.uvs.emplace_back(0.0f, 0.0f);
    }
  }
  return mesh;
}

float cross2(const glm::vec2& a, const glm::vec2& b) { return a.x * b.y - a.y * b.x; }

// How sample s relates to edge p -> q of a triangle whose third vertex is r: "" when not
// on it, otherwise the edge's kind in GL's y-up window sense.
std::string edgeKind(const glm::vec2& p, const glm::vec2& q, const glm::vec2& r,
                     const glm::vec2& s) {
  if (cross2(q - p, s - p) != 0.0f) return "";
  const float lo_x = std::min(p.x, q.x), hi_x = std::max(p.x, q.x);
  const float lo_y = std::min(p.y, q.y), hi_y = std::max(p.y, q.y);
  if (s.x < lo_x || s.x > hi_x || s.y < lo_y || s.y > hi_y) return "";
  const bool vertex = s == p || s == q;
  std::string kind;
  if (p.y == q.y) {
    kind = r.y > p.y ? "bottom edge (horizontal)" : "top edge (horizontal)";
  } else {
    // Interior to the +x side of the edge: a left edge.
    const float interior_x = p.x + (r.y - p.y) * (q.x - p.x) / (q.y - p.y);
    const std::string side = r.x > interior_x ? "left" : "right";
    kind = side + (p.x == q.x ? " edge (vertical)" : " edge (sloped)");
  }
  return vertex ? kind + ", at a vertex" : kind;
}

std::string describeSample(const std::vector<Triangle>& triangles, const glm::vec2& s) {
  std::ostringstream out;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    const bool ccw = cross2(t[1] - t[0], t[2] - t[0]) > 0.0f;
    for (int e = 0; e < 3; ++e) {
      const std::string kind = edgeKind(t[e], t[(e + 1) % 3], t[(e + 2) % 3], s);
      if (kind.empty()) continue;
      out << " [triangle " << i << (ccw ? " ccw" : " cw") << ", edge (" << t[e].x << ","
          << t[e].y << ")->(" << t[(e + 1) % 3].x << "," << t[(e + 1) % 3].y << "): " << kind
          << "]";
    }
  }
  return out.str();
}

// Every coverage mismatch, with the sample's GL window coordinates and the edges it is on.
std::string coverageReport(const FillCase& fill, const SceneRun& run) {
  std::ostringstream out;
  int listed = 0;
  for (int row = 0; row < run.height && listed < 24; ++row) {
    for (int x = 0; x < run.width && listed < 24; ++x) {
      const std::size_t i = (std::size_t(row) * run.width + x) * 4 + 3;
      const bool a = run.ffraster[i] != 0, b = run.opengl[i] != 0;
      if (a == b) continue;
      const int gl_y = run.height - 1 - row;
      const glm::vec2 s(float(x) + 0.5f, float(gl_y) + 0.5f);
      out << "  sample (" << s.x << ", " << s.y << ") [image row " << row << "]: "
          << (a ? "only ffraster" : "only OpenGL") << " covers it;"
          << describeSample(fill.triangles, s) << "\n";
      ++listed;
    }
  }
  return out.str();
}

// Axis-aligned right triangles with the right angle at each corner, both windings, legs
// through pixel centres.
std::vector<FillCase> rightTriangleCases() {
  const glm::vec2 lo(4.5f, 6.5f), hi(20.5f, 25.5f);
  const std::array<std::pair<const char*, Triangle>, 4> corners = {{
      {"bottom_left", Triangle{glm::vec2(lo.x, lo.y), glm::vec2(hi.x, lo.y), glm::vec2(lo.x, hi.y)}},
      {"bottom_right", Triangle{glm::vec2(hi.x, lo.y), glm::vec2(hi.x, hi.y), glm::vec2(lo.x, lo.y)}},
      {"top_right", Triangle{glm::vec2(hi.x, hi.y), glm::vec2(lo.x, hi.y), glm::vec2(hi.x, lo.y)}},
      {"top_left", Triangle{glm::vec2(lo.x, hi.y), glm::vec2(lo.x, lo.y), glm::vec2(hi.x, hi.y)}},
  }};
  std::vector<FillCase> cases;
  for (const auto& [name, ccw] : corners) {
    cases.push_back({std::string("right_angle_") + name + "_ccw", 32, 32, {ccw}});
    cases.push_back({std::string("right_angle_") + name + "_cw", 32, 32,
                     {Triangle{ccw[0], ccw[2], ccw[1]}}});
  }
  return cases;
}

// A rectangle split along either diagonal, and a fan of eight triangles around a pixel
// centre: shared edges (axis-aligned and 45 degrees) through pixel centres.
std::vector<FillCase> sharedEdgeCases() {
  const glm::vec2 a(3.5f, 5.5f), b(27.5f, 5.5f), c(27.5f, 21.5f), d(3.5f, 21.5f);
  std::vector<FillCase> cases;
  cases.push_back({"rectangle_diagonal_up", 32, 32, {Triangle{a, b, c}, Triangle{a, c, d}}});
  cases.push_back({"rectangle_diagonal_down", 32, 32, {Triangle{a, b, d}, Triangle{b, c, d}}});
  cases.push_back({"rectangle_pixel_corners", 32, 32,
                   {Triangle{glm::vec2(3, 5), glm::vec2(27, 5), glm::vec2(27, 21)},
                    Triangle{glm::vec2(3, 5), glm::vec2(27, 21), glm::vec2(3, 21)}}});
  const glm::vec2 centre(16.5f, 16.5f);
  const std::array<glm::vec2, 8> ring = {glm::vec2(28.5f, 16.5f), glm::vec2(28.5f, 28.5f),
                                         glm::vec2(16.5f, 28.5f), glm::vec2(4.5f, 28.5f),
                                         glm::vec2(4.5f, 16.5f),  glm::vec2(4.5f, 4.5f),
                                         glm::vec2(16.5f, 4.5f),  glm::vec2(28.5f, 4.5f)};
  FillCase fan{"fan_around_pixel_centre", 32, 32, {}};
  for (int i = 0; i < 8; ++i) fan.triangles.push_back(Triangle{centre, ring[i], ring[(i + 1) % 8]});
  cases.push_back(fan);
  return cases;
}

// One small triangle in each 16 x 16 cell of a 256 x 128 image, vertices on the 1/256
// sub-pixel grid, a third of them moved onto pixel centres and a sixth onto pixel corners,
// random winding. Deterministic: a 64-bit LCG, floats made from its bits (no <random>
// distributions, whose output differs between standard libraries).
std::vector<FillCase> randomTriangleCases() {
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&state]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return std::uint32_t(state >> 33);
  };
  auto coordinate = [&](float origin) {
    const std::uint32_t r = next();
    const float steps = float(256 + r % (14 * 256));  // [1, 15) pixels, 1/256 steps
    const float offset = steps / 256.0f;
    switch ((r >> 16) % 6) {
      case 0:
      case 1: return origin + float(int(offset)) + 0.5f;  // a pixel centre
      case 2: return origin + float(int(offset));         // a pixel corner
      default: return origin + offset;
    }
  };
  FillCase soup{"random_small_triangles", 256, 128, {}};
  for (int cy = 0; cy < 128 / 16; ++cy) {
    for (int cx = 0; cx < 256 / 16; ++cx) {
      Triangle t;
      for (glm::vec2& p : t) p = glm::vec2(coordinate(16.0f * cx), coordinate(16.0f * cy));
      if (next() & 1u) std::swap(t[1], t[2]);
      soup.triangles.push_back(t);
    }
  }
  return {soup};
}

std::vector<FillCase> fillCases() {
  std::vector<FillCase> cases = rightTriangleCases();
  for (const FillCase& c : sharedEdgeCases()) cases.push_back(c);
  for (const FillCase& c : randomTriangleCases()) cases.push_back(c);
  return cases;
}

SceneRun runFillCase(const FillCase& fill) {
  return runMesh(windowAlignedScene(fill.width, fill.height), windowMesh(fill.triangles));
}

// gtest prints parameters with PrintTo (instead of their bytes).
void PrintTo(const FillCase& fill, std::ostream* out) { *out << fill.name; }

class FillRule : public ::testing::TestWithParam<FillCase> {};

TEST_P(FillRule, CoverageMatchesOpenGL) {
  const FillCase& fill = GetParam();
  const SceneRun run = runFillCase(fill);
  const ImageComparison& c = run.comparison;
  std::cout << "[ fill     ] " << fill.name << ": " << summarize(c) << "\n";
  EXPECT_GT(c.covered_both, 0);
  EXPECT_EQ(c.coverage_mismatch, 0) << coverageReport(fill, run);
  if (c.coverage_mismatch != 0) {
    writeComparisonImages(run, kOutputDir + "/fill_rule_" + fill.name);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, FillRule, ::testing::ValuesIn(fillCases()),
                         [](const ::testing::TestParamInfo<FillCase>& info) {
                           return info.param.name;
                         });

// The oracle's own convention, stated once so a driver change is noticed: samples on a
// left edge and on a bottom edge (GL y up) are covered, on a right or top edge not.
TEST(OracleFillConvention, LeftAndBottomEdgesOwnTheirSamples) {
  const FillCase rectangle = sharedEdgeCases()[0];  // x in [3.5, 27.5], y in [5.5, 21.5]
  const OracleImage gl = renderWithOpenGL(windowAlignedScene(32, 32),
                                          windowMesh(rectangle.triangles));
  int covered = 0;
  for (int row = 0; row < 32; ++row) {
    for (int x = 0; x < 32; ++x) {
      const int gl_y = 31 - row;
      const bool inside = x >= 3 && x <= 26 && gl_y >= 5 && gl_y <= 20;
      const bool is_covered = gl.rgba[(std::size_t(row) * 32 + x) * 4 + 3] != 0;
      covered += is_covered;
      EXPECT_EQ(is_covered, inside) << "GL pixel (" << x << ", " << gl_y << ")";
    }
  }
  EXPECT_EQ(covered, 24 * 16);
}

}  // namespace
}  // namespace ffraster::oracle
