// Watertightness: triangles that share vertices and edges cover each sample exactly once.
//
// Contract under test: raster/triangle_setup.h (snapping, 64-bit edge functions, the
// lower-left fill rule) with raster/rasterizer.h, used directly with the depth test off and
// a hit counter per pixel: every triangle is rasterized alone into a scratch framebuffer,
// and the pixels it wrote are counted, front and back faces apart. Then:
//  - a fan of triangles sharing a centre vertex (generic positions, and positions exactly
//    on pixel centres so that shared edges run through samples) hits each sample strictly
//    inside its outline exactly once and nothing outside: no holes, no double hits;
//  - a grid of triangles with vertices on pixel centres and both diagonal directions does
//    the same;
//  - the closed torus of scene/surface.h buildMesh, projected orthographically, is hit by
//    front and back faces equally often at every pixel (a closed surface: every line of
//    sight enters it as often as it leaves); seen along its axis, every pixel inside the
//    annulus is hit by exactly one front and exactly one back face.
#include <raster/framebuffer.h>
#include <raster/rasterizer.h>
#include <raster/triangle_setup.h>
#include <scene/surface.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ffraster {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct HitCounts {
  int width = 0;
  int height = 0;
  std::vector<int> front, back;
  HitCounts(int w, int h) : width(w), height(h), front(std::size_t(w) * h, 0), back(std::size_t(w) * h, 0) {}
  int frontAt(int x, int y) const { return front[std::size_t(y) * width + x]; }
  int backAt(int x, int y) const { return back[std::size_t(y) * width + x]; }
};

// A white vertex at window position (x, y) (y down), z = 0.5, w = 1.
RasterVertex windowVertex(double x, double y) {
  RasterVertex v;
  v.window = glm::vec4(float(x), float(y), 0.5f, 1.0f);
  v.clip = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  for (int k = 0; k < 4; ++k) v.varyings[varying::kFrontPrimary + k] = 1.0f;
  for (int k = 0; k < 4; ++k) v.varyings[varying::kBackPrimary + k] = 1.0f;
  return v;
}

// Counts the pixels one triangle covers, rasterizing it alone with the real setup and
// coverage code into `scratch` (cleared to black), then clearing what it wrote.
class HitCounter {
 public:
  HitCounter(int width, int height) : counts_(width, height), scratch_(width, height) {
    scratch_.clear(glm::vec4(0.0f));
    context_.width = width;
    context_.height = height;
    context_.raster.cull_mode = CullMode::kNone;
    fragment_.depth_test = false;
  }

  void add(const RasterVertex& a, const RasterVertex& b, const RasterVertex& c) {
    TriangleSetup setup;
    if (!setupTriangle(context_, a, b, c, c, setup)) return;
    const PixelRect box{setup.x_min, setup.y_min, setup.x_max + 1, setup.y_max + 1};
    rasterizeTriangle(setup, fragment_, box, scratch_);
    std::vector<int>& counts = setup.front_facing ? counts_.front : counts_.back;
    for (int y = box.y0; y < box.y1; ++y) {
      std::uint8_t* row = scratch_.colorRow(y);
      for (int x = box.x0; x < box.x1; ++x) {
        if (row[x * 4 + 3] != 0) ++counts[std::size_t(y) * counts_.width + x];
        for (int k = 0; k < 4; ++k) row[x * 4 + k] = 0;
      }
    }
  }

  const HitCounts& counts() const { return counts_; }

 private:
  HitCounts counts_;
  Framebuffer scratch_;
  SetupContext context_;
  FragmentState fragment_;
};

// Twice the signed area of a polygon (positive when its vertices run clockwise on a y-down screen).
double signedArea2(const std::vector<glm::dvec2>& polygon) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    area += a.x * b.y - a.y * b.x;
  }
  return area;
}

// Signed distance, in pixels, of the sample of pixel (x, y) inside a convex polygon of
// either orientation: positive inside, negative outside.
double insideDistance(const std::vector<glm::dvec2>& polygon, int x, int y) {
  const glm::dvec2 p(x + 0.5, y + 0.5);
  const double orientation = signedArea2(polygon) > 0.0 ? 1.0 : -1.0;
  double distance = 1e300;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const glm::dvec2 edge = b - a;
    const double cross = edge.x * (p.y - a.y) - edge.y * (p.x - a.x);
    distance = std::min(distance, orientation * cross / glm::length(edge));
  }
  return distance;
}

// A fan around `centre` with the given outline (convex), all triangles in one winding.
HitCounts rasterizeFan(const glm::dvec2& centre, const std::vector<glm::dvec2>& outline, int width, int height) {
  HitCounter counter(width, height);
  const RasterVertex c = windowVertex(centre.x, centre.y);
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const glm::dvec2 a = outline[i], b = outline[(i + 1) % outline.size()];
    counter.add(c, windowVertex(a.x, a.y), windowVertex(b.x, b.y));
  }
  return counter.counts();
}

// Every sample strictly inside (by more than `margin`) is hit once, every sample outside
// (by more than `margin`) never, and no sample more than once. Counts front and back
// together, since a fan's winding decides only which of the two it lands in.
void expectCoversOutlineOnce(const HitCounts& counts, const std::vector<glm::dvec2>& outline, double margin) {
  int holes = 0, doubles = 0, outside = 0, inside = 0;
  for (int y = 0; y < counts.height; ++y) {
    for (int x = 0; x < counts.width; ++x) {
      const int hits = counts.frontAt(x, y) + counts.backAt(x, y);
      const double d = insideDistance(outline, x, y);
      if (hits > 1) ++doubles;
      if (d > margin) {
        ++inside;
        if (hits == 0) ++holes;
      }
      if (d < -margin && hits != 0) ++outside;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(holes, 0) << "samples inside the outline not covered";
  EXPECT_EQ(doubles, 0) << "samples covered twice";
  EXPECT_EQ(outside, 0) << "samples outside the outline covered";
}

std::vector<glm::dvec2> regularPolygon(const glm::dvec2& centre, double radius, int sides, double phase) {
  std::vector<glm::dvec2> outline;
  for (int i = 0; i < sides; ++i) {
    const double angle = phase + 2.0 * kPi * i / sides;
    outline.push_back(centre + radius * glm::dvec2(std::cos(angle), std::sin(angle)));
  }
  return outline;
}

TEST(Watertight, FanAtGenericPositionsCoversEachSampleOnce) {
  const glm::dvec2 centre(40.37, 37.81);
  for (int sides : {3, 7, 37, 256}) {
    SCOPED_TRACE(sides);
    const auto outline = regularPolygon(centre, 29.3, sides, 0.123);
    // A sample within 1/256 pixel of the outline may go either way after snapping.
    expectCoversOutlineOnce(rasterizeFan(centre, outline, 80, 76), outline, 1.0 / 128);
  }
}

TEST(Watertight, FanOffCentreAndThinSlivers) {
  // Centre near the outline: long thin slivers meeting at a shallow angle.
  const auto outline = regularPolygon({40.0, 40.0}, 30.0, 64, 0.5);
  expectCoversOutlineOnce(rasterizeFan({12.6, 39.2}, outline, 80, 80), outline, 1.0 / 128);
}

TEST(Watertight, FanOnPixelCentresSharesEdgesThroughSamples) {
  // Vertices exactly on samples, edges horizontal, vertical and diagonal: the shared edges
  // run through rows of samples, which the fill rule must give to exactly one triangle.
  const glm::dvec2 centre(32.5, 32.5);
  const std::vector<glm::dvec2> outline = {{16.5, 16.5}, {16.5, 32.5}, {16.5, 48.5}, {32.5, 48.5},
                                           {48.5, 48.5}, {48.5, 32.5}, {48.5, 16.5}, {32.5, 16.5}};
  const HitCounts counts = rasterizeFan(centre, outline, 64, 64);
  expectCoversOutlineOnce(counts, outline, 1e-9);
  // The outline itself passes through samples: each is owned by at most one triangle
  // (checked above), and exactly the left and bottom sides of the square own theirs.
  EXPECT_EQ(counts.frontAt(16, 30) + counts.backAt(16, 30), 1);  // left side, x = 16.5
  EXPECT_EQ(counts.frontAt(48, 30) + counts.backAt(48, 30), 0);  // right side
  EXPECT_EQ(counts.frontAt(30, 48) + counts.backAt(30, 48), 1);  // bottom side, y = 48.5
  EXPECT_EQ(counts.frontAt(30, 16) + counts.backAt(30, 16), 0);  // top side
}

TEST(Watertight, GridOnPixelCentresCoversEachSampleOnce) {
  // A 12 x 10 grid of 4-pixel cells with vertices on samples, alternating diagonals.
  const int cells_x = 12, cells_y = 10, cell = 4;
  HitCounter counter(64, 64);
  auto vertex = [&](int i, int j) { return windowVertex(8.5 + cell * i, 8.5 + cell * j); };
  for (int j = 0; j < cells_y; ++j) {
    for (int i = 0; i < cells_x; ++i) {
      if ((i + j) % 2 == 0) {
        counter.add(vertex(i, j), vertex(i, j + 1), vertex(i + 1, j + 1));
        counter.add(vertex(i, j), vertex(i + 1, j + 1), vertex(i + 1, j));
      } else {
        counter.add(vertex(i, j), vertex(i, j + 1), vertex(i + 1, j));
        counter.add(vertex(i + 1, j), vertex(i, j + 1), vertex(i + 1, j + 1));
      }
    }
  }
  const std::vector<glm::dvec2> outline = {
      {8.5, 8.5}, {8.5, 8.5 + cell * cells_y}, {8.5 + cell * cells_x, 8.5 + cell * cells_y}, {8.5 + cell * cells_x, 8.5}};
  expectCoversOutlineOnce(counter.counts(), outline, 1e-9);
}

// The torus mesh, rotated by `tilt_degrees` about x, projected orthographically: object
// (x, y) to window (cx + scale x, cy - scale y).
HitCounts rasterizeTorus(const glm::ivec2& segments, double tilt_degrees, int size, double scale) {
  SurfaceObject torus;
  torus.segments = segments;
  const Mesh mesh = buildMesh(torus);
  const double c = std::cos(tilt_degrees * kPi / 180.0), s = std::sin(tilt_degrees * kPi / 180.0);
  std::vector<RasterVertex> vertices;
  for (const glm::vec3& p : mesh.positions) {
    const double y = c * p.y - s * p.z;
    vertices.push_back(windowVertex(size / 2.0 + 0.137 + scale * p.x, size / 2.0 - 0.291 - scale * y));
  }
  HitCounter counter(size, size);
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    counter.add(vertices[mesh.indices[t]], vertices[mesh.indices[t + 1]], vertices[mesh.indices[t + 2]]);
  }
  return counter.counts();
}

// Closed surface: at every pixel, as many front hits as back hits.
void expectFrontEqualsBack(const HitCounts& counts) {
  int mismatches = 0, covered = 0;
  for (std::size_t i = 0; i < counts.front.size(); ++i) {
    mismatches += counts.front[i] != counts.back[i] ? 1 : 0;
    covered += counts.front[i] > 0 ? 1 : 0;
  }
  EXPECT_GT(covered, 500);
  EXPECT_EQ(mismatches, 0) << "pixels where the closed mesh leaks (front hits != back hits)";
}

TEST(Watertight, ClosedTorusSeenAlongItsAxis) {
  const int size = 96;
  const double scale = 30.0;  // R = 1, r = 0.4: the annulus spans radii 18 to 42 pixels
  for (const glm::ivec2 segments : {glm::ivec2(16, 32), glm::ivec2(64, 128), glm::ivec2(3, 5)}) {
    SCOPED_TRACE(testing::Message() << segments.x << " x " << segments.y);
    const HitCounts counts = rasterizeTorus(segments, 0.0, size, scale);
    expectFrontEqualsBack(counts);
    // Inside the polygonal annulus (with a margin for the polygon approximating the
    // circles), exactly one front and one back hit; far outside, none.
    const double outer_min = scale * 1.4 * std::cos(kPi / segments.y) - 1.0;
    const double inner_max = scale * 0.6 / std::cos(kPi / segments.y) + 1.0;
    int wrong = 0;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const double r = std::hypot(x + 0.5 - (size / 2.0 + 0.137), y + 0.5 - (size / 2.0 - 0.291));
        const bool inside = r > inner_max && r < outer_min;
        const bool outside = r > scale * 1.4 + 1.0 || r < scale * 0.6 * std::cos(kPi / segments.y) - 1.0;
        if (inside && (counts.frontAt(x, y) != 1 || counts.backAt(x, y) != 1)) ++wrong;
        if (outside && (counts.frontAt(x, y) != 0 || counts.backAt(x, y) != 0)) ++wrong;
        if (counts.frontAt(x, y) > 1 || counts.backAt(x, y) > 1) ++wrong;
      }
    }
    if (segments.x >= 16) {
      EXPECT_EQ(wrong, 0);
    }
  }
}

TEST(Watertight, ClosedTorusSeenAtAnAngle) {
  // Tilted, the tube overlaps itself: lines of sight cross the surface 2 or 4 times, and
  // still enter it as often as they leave.
  for (double tilt : {30.0, 60.0, 89.0, 90.0}) {
    SCOPED_TRACE(tilt);
    expectFrontEqualsBack(rasterizeTorus({32, 64}, tilt, 96, 30.0));
  }
}

}  // namespace
}  // namespace ffraster
