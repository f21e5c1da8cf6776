// Tests of the tutorial's surfaces (scene/surface.cpp).
//
// Contract checked: torus positions and normals are the tutorial's formulas; the torus
// mesh is closed (seam vertices shared, every edge in two triangles); triangles face
// outward / +z; tbn normals are the tutorial's formula to the last bit, including its
// binormal B = N x T, which on the torus points along -dP/dv so tbn tilts the wrong way
// along v (on the plane it tilts the right way); analytic normals match finite differences
// of the displaced surface; mesh normals of an undisplaced torus approximate N; and
// vertex(), vertexAtParameters() and buildMesh() agree bit for bit for every normal kind.
#include <scene/surface.h>

#include <raster/det_math.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <utility>

namespace ffraster {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

SurfaceObject torusObject(glm::ivec2 segments) {
  SurfaceObject object;
  object.shape = Shape::kTorus;
  object.major_radius = 1.0f;
  object.minor_radius = 0.4f;
  object.segments = segments;
  return object;
}

SurfaceObject planeObject(glm::ivec2 segments) {
  SurfaceObject object;
  object.shape = Shape::kPlane;
  object.segments = segments;
  return object;
}

SurfaceObject withBumps(SurfaceObject object, int u, int v, BumpNormals normals) {
  object.bumps.present = true;
  object.bumps.u = u;
  object.bumps.v = v;
  object.bumps.normals = normals;
  return object;
}

std::uint32_t bitsOf(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

void expectSameBits(const glm::vec3& actual, const glm::vec3& expected, const char* what) {
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(bitsOf(actual[c]), bitsOf(expected[c])) << what << " component " << c << ": "
                                                       << actual[c] << " vs " << expected[c];
  }
}

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
  const double cosine = glm::dot(a, b) / std::sqrt(glm::dot(a, a) * glm::dot(b, b));
  return std::acos(std::min(1.0, std::max(-1.0, cosine)));
}

// --- The tutorial's formulas, written out independently --------------------------------

struct TutorialTorusPoint {
  glm::dvec3 position, normal, tangent, binormal;
};

TutorialTorusPoint tutorialTorus(double big, double small, double u, double v) {
  const double cu = detCos(u), su = detSin(u), cv = detCos(v), sv = detSin(v);
  TutorialTorusPoint p;
  p.position = {(big + small * cu) * cv, (big + small * cu) * sv, small * su};
  p.normal = {cu * cv, cu * sv, su};
  p.tangent = {-su * cv, -su * sv, cu};
  const glm::dvec3& n = p.normal;
  const glm::dvec3& t = p.tangent;
  p.binormal = {n.y * t.z - n.z * t.y, -(n.x * t.z - n.z * t.x), n.x * t.y - n.y * t.x};
  return p;
}

// dir of the cell grid; the cell coordinate (index * bumps) / segments is s = u/2pi * bumps.
double tutorialDir(int index, int bumps, int segments) {
  const double s = static_cast<double>(index * bumps) / segments;
  return s - std::floor(s) - 0.5;
}

// N' = T Nb.x + B Nb.y + N Nb.z with Nb = 2 (dir.x, dir.y, displacement); N outside.
glm::dvec3 tutorialTbn(const glm::dvec3& t, const glm::dvec3& b, const glm::dvec3& n, double dirX,
                       double dirY) {
  const double distance = std::sqrt(dirX * dirX + dirY * dirY);
  if (!(distance < 0.5)) return n;
  const double displacement = std::sqrt(0.25 - distance * distance);
  const glm::dvec3 nb = glm::dvec3(dirX, dirY, displacement) * 2.0;
  return t * nb.x + b * nb.y + n * nb.z;
}

// The displaced torus S(u, v) = P + N h with continuous (u, v), for finite differences.
struct ContinuousBumpyTorus {
  double big, small, height;
  int bumpsU, bumpsV;

  double bumpHeight(double u, double v) const {
    const double s = u / kTwoPi * bumpsU, t = v / kTwoPi * bumpsV;
    const double dx = s - std::floor(s) - 0.5, dy = t - std::floor(t) - 0.5;
    const double d = std::sqrt(dx * dx + dy * dy);
    return d < 0.5 ? std::sqrt(0.25 - d * d) / 0.5 * height : 0.0;
  }
  glm::dvec3 at(double u, double v) const {
    const glm::dvec3 p((big + small * std::cos(u)) * std::cos(v), (big + small * std::cos(u)) * std::sin(v),
                       small * std::sin(u));
    const glm::dvec3 n(std::cos(u) * std::cos(v), std::cos(u) * std::sin(v), std::sin(u));
    return p + n * bumpHeight(u, v);
  }
  glm::dvec3 outwardNormal(double u, double v) const {
    const double step = 1e-6;
    const glm::dvec3 du = (at(u + step, v) - at(u - step, v)) / (2.0 * step);
    const glm::dvec3 dv = (at(u, v + step) - at(u, v - step)) / (2.0 * step);
    return glm::normalize(glm::cross(dv, du));  // dP/du x dP/dv points inward
  }
};

double cellDistance(int i, int j, int bumpsU, int bumpsV, glm::ivec2 segments) {
  const double dx = tutorialDir(i, bumpsU, segments.x), dy = tutorialDir(j, bumpsV, segments.y);
  return std::sqrt(dx * dx + dy * dy);
}

// --- Torus and plane geometry -----------------------------------------------------------

TEST(Surface, TorusPositionsAndNormalsAreTheTutorialsFormulas) {
  const glm::ivec2 segments{24, 40};
  SurfaceObject object = torusObject(segments);
  object.major_radius = 1.25f;
  object.minor_radius = 0.3f;
  const SurfaceEvaluator evaluator(object);
  for (int j = 0; j < segments.y; ++j) {
    for (int i = 0; i < segments.x; ++i) {
      const double u = kTwoPi * i / segments.x, v = kTwoPi * j / segments.y;
      const TutorialTorusPoint expected = tutorialTorus(1.25f, 0.3f, u, v);
      const SurfaceVertex vertex = evaluator.vertex(i, j);
      expectSameBits(vertex.position, glm::vec3(expected.position), "position");
      expectSameBits(vertex.normal, glm::vec3(expected.normal), "normal");
      EXPECT_EQ(vertex.uv, glm::vec2(static_cast<float>(u), static_cast<float>(v)));
    }
  }
}

TEST(Surface, PlaneIsTheUnitSquare) {
  const glm::ivec2 segments{4, 5};
  const SurfaceEvaluator evaluator(planeObject(segments));
  EXPECT_EQ(evaluator.gridSize(), glm::ivec2(5, 6));
  const Mesh mesh = buildMesh(planeObject(segments));
  EXPECT_EQ(mesh.vertexCount(), 30u);
  EXPECT_EQ(mesh.triangleCount(), 40u);
  const SurfaceVertex corner = evaluator.vertex(4, 5);
  EXPECT_EQ(corner.position, glm::vec3(1.0f, 1.0f, 0.0f));
  EXPECT_EQ(corner.normal, glm::vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(evaluator.vertex(1, 2).position, glm::vec3(0.25f, 0.4f, 0.0f));
}

TEST(Surface, TorusSeamReusesTheFirstRowAndColumn) {
  const glm::ivec2 segments{6, 9};
  const SurfaceObject object = torusObject(segments);
  const SurfaceEvaluator evaluator(object);
  const Mesh mesh = buildMesh(object);
  EXPECT_EQ(evaluator.gridSize(), segments);
  EXPECT_EQ(mesh.vertexCount(), static_cast<std::size_t>(segments.x * segments.y));
  EXPECT_EQ(mesh.triangleCount(), static_cast<std::size_t>(2 * segments.x * segments.y));
  for (std::uint32_t index : mesh.indices) EXPECT_LT(index, mesh.vertexCount());
  for (int j = 0; j < segments.y; ++j) {
    EXPECT_EQ(evaluator.vertexIndex(segments.x, j), evaluator.vertexIndex(0, j));
    expectSameBits(evaluator.vertex(segments.x, j).position, evaluator.vertex(0, j).position, "u seam");
  }
  for (int i = 0; i < segments.x; ++i) {
    EXPECT_EQ(evaluator.vertexIndex(i, segments.y), evaluator.vertexIndex(i, 0));
    EXPECT_EQ(evaluator.vertexIndex(i, -1), evaluator.vertexIndex(i, segments.y - 1));
  }
  // Closed: every directed edge appears once and its reverse once (no cracks, consistent
  // orientation).
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directedEdges;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ++directedEdges[{mesh.indices[3 * t + k], mesh.indices[3 * t + (k + 1) % 3]}];
    }
  }
  for (const auto& [edge, count] : directedEdges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directedEdges.count({edge.second, edge.first}), 1u);
  }
}

TEST(Surface, TexturedTorusDuplicatesItsSeamAndKeepsItsTriangles) {
  const glm::ivec2 segments{6, 9};
  const SurfaceObject object = torusObject(segments);
  const Mesh closed = buildMesh(object);
  const Mesh textured = buildTexturedMesh(object);
  EXPECT_TRUE(closed.texcoords.empty());
  ASSERT_EQ(textured.vertexCount(), static_cast<std::size_t>((segments.x + 1) * (segments.y + 1)));
  ASSERT_EQ(textured.texcoords.size(), textured.vertexCount());
  ASSERT_EQ(textured.indices.size(), closed.indices.size());
  for (std::size_t k = 0; k < closed.indices.size(); ++k) {
    // The same corner: same position and normal bits, in the same triangle order.
    expectSameBits(textured.positions[textured.indices[k]], closed.positions[closed.indices[k]], "corner");
    expectSameBits(textured.normals[textured.indices[k]], closed.normals[closed.indices[k]], "corner normal");
  }
  // s = u / 2 pi and t = v / 2 pi, reaching 1 at the seams; no triangle spans more than a cell.
  const auto& st = textured.texcoords;
  EXPECT_EQ(st[0], glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(st[static_cast<std::size_t>(segments.x)], glm::vec2(1.0f, 0.0f));
  EXPECT_EQ(st.back(), glm::vec2(1.0f, 1.0f));
  for (std::size_t t = 0; t < textured.triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 d = st[textured.indices[3 * t + k]] - st[textured.indices[3 * t + (k + 1) % 3]];
      EXPECT_LE(std::fabs(d.x), 1.0f / segments.x + 1e-6f);
      EXPECT_LE(std::fabs(d.y), 1.0f / segments.y + 1e-6f);
    }
  }
}

TEST(Surface, TexturedPlaneTakesItsUv) {
  const SurfaceObject object = planeObject({5, 7});
  const Mesh textured = buildTexturedMesh(object);
  const Mesh plain = buildMesh(object);
  EXPECT_EQ(textured.indices, plain.indices);
  ASSERT_EQ(textured.texcoords.size(), plain.uvs.size());
  for (std::size_t k = 0; k < plain.uvs.size(); ++k) EXPECT_EQ(textured.texcoords[k], plain.uvs[k]);
}

glm::dvec3 faceNormal(const Mesh& mesh, std::size_t triangle) {
  const glm::dvec3 p0(mesh.positions[mesh.indices[3 * triangle]]);
  const glm::dvec3 p1(mesh.positions[mesh.indices[3 * triangle + 1]]);
  const glm::dvec3 p2(mesh.positions[mesh.indices[3 * triangle + 2]]);
  return glm::cross(p1 - p0, p2 - p0);
}

TEST(Surface, TorusTrianglesAreCounterClockwiseFromOutside) {
  const Mesh mesh = buildMesh(torusObject({16, 32}));
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::dvec3 normalAtFirstVertex(mesh.normals[mesh.indices[3 * t]]);
    EXPECT_GT(glm::dot(faceNormal(mesh, t), normalAtFirstVertex), 0.0) << "triangle " << t;
  }
}

TEST(Surface, PlaneTrianglesAreCounterClockwiseFromPlusZ) {
  const Mesh mesh = buildMesh(planeObject({5, 7}));
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) EXPECT_GT(faceNormal(mesh, t).z, 0.0);
}

TEST(Surface, BumpsDisplaceAlongTheNormalByTheDefaultHeight) {
  // 64 x 128 segments, 8 x 16 bumps: 8 x 8 vertices per cell; (4, 4) is a bump's centre.
  const SurfaceObject object = withBumps(torusObject({64, 128}), 8, 16, BumpNormals::kBase);
  const SurfaceEvaluator evaluator(object);
  const double u = kTwoPi * 4 / 64, v = kTwoPi * 4 / 128;
  const TutorialTorusPoint base = tutorialTorus(1.0f, 0.4f, u, v);
  const double height = 0.5 * (kTwoPi * static_cast<double>(0.4f) / 8);  // half a cell along u
  const glm::dvec3 expected = base.position + base.normal * (0.5 / 0.5 * height);
  expectSameBits(evaluator.vertex(4, 4).position, glm::vec3(expected), "bump top");
  expectSameBits(evaluator.vertex(4, 4).normal, glm::vec3(base.normal), "base normal");
  // On a cell border nothing moves.
  expectSameBits(evaluator.vertex(0, 3).position, glm::vec3(tutorialTorus(1.0f, 0.4f, 0.0, kTwoPi * 3 / 128).position),
                 "cell border");
  // displace = false keeps the undisplaced surface.
  SurfaceObject flat = object;
  flat.bumps.displace = false;
  expectSameBits(SurfaceEvaluator(flat).vertex(4, 4).position, glm::vec3(base.position), "not displaced");
}

// --- Normals -----------------------------------------------------------------------------

TEST(Surface, TbnIsTheTutorialsFormulaToTheLastBit) {
  const glm::ivec2 segments{48, 96};
  const int bumpsU = 6, bumpsV = 10;
  const SurfaceEvaluator evaluator(withBumps(torusObject(segments), bumpsU, bumpsV, BumpNormals::kTbn));
  for (int j = 0; j < segments.y; j += 3) {
    for (int i = 0; i < segments.x; ++i) {
      const TutorialTorusPoint p =
          tutorialTorus(1.0f, 0.4f, kTwoPi * i / segments.x, kTwoPi * j / segments.y);
      const glm::dvec3 expected = tutorialTbn(p.tangent, p.binormal, p.normal, tutorialDir(i, bumpsU, segments.x),
                                              tutorialDir(j, bumpsV, segments.y));
      expectSameBits(evaluator.vertex(i, j).normal, glm::vec3(expected), "tbn");
    }
  }
}

TEST(Surface, TbnOnThePlaneIsTheTutorialsFormula) {
  const glm::ivec2 segments{40, 30};
  const SurfaceEvaluator evaluator(withBumps(planeObject(segments), 4, 3, BumpNormals::kTbn));
  const glm::dvec3 t(1, 0, 0), n(0, 0, 1);
  const glm::dvec3 b(n.y * t.z - n.z * t.y, -(n.x * t.z - n.z * t.x), n.x * t.y - n.y * t.x);
  EXPECT_EQ(b, glm::dvec3(0, 1, 0));
  for (int j = 0; j <= segments.y; ++j) {
    for (int i = 0; i <= segments.x; ++i) {
      const glm::dvec3 expected = tutorialTbn(t, b, n, tutorialDir(i, 4, segments.x), tutorialDir(j, 3, segments.y));
      expectSameBits(evaluator.vertex(i, j).normal, glm::vec3(expected), "plane tbn");
    }
  }
}

TEST(Surface, AnalyticMatchesFiniteDifferencesAwayFromTheRims) {
  const glm::ivec2 segments{96, 192};
  const int bumpsU = 6, bumpsV = 12;
  const SurfaceObject object = withBumps(torusObject(segments), bumpsU, bumpsV, BumpNormals::kAnalytic);
  const SurfaceEvaluator evaluator(object);
  const ContinuousBumpyTorus surface{1.0f, 0.4f, 0.5 * (kTwoPi * static_cast<double>(0.4f) / bumpsU), bumpsU, bumpsV};
  int checked = 0;
  double worst = 0.0;
  for (int j = 0; j < segments.y; ++j) {
    for (int i = 0; i < segments.x; ++i) {
      if (std::abs(cellDistance(i, j, bumpsU, bumpsV, segments) - 0.5) < 0.05) continue;
      const glm::dvec3 expected =
          surface.outwardNormal(kTwoPi * i / segments.x, kTwoPi * j / segments.y);
      worst = std::max(worst, angleBetween(glm::dvec3(evaluator.vertex(i, j).normal), expected));
      ++checked;
    }
  }
  EXPECT_GT(checked, segments.x * segments.y / 2);
  EXPECT_LT(worst, 1e-3);
}

TEST(Surface, AnalyticIsFiniteAndUnitEverywhereIncludingTheRims) {
  const glm::ivec2 segments{128, 256};
  const Mesh mesh = buildMesh(withBumps(torusObject(segments), 5, 11, BumpNormals::kAnalytic));
  for (const glm::vec3& normal : mesh.normals) {
    ASSERT_TRUE(std::isfinite(normal.x) && std::isfinite(normal.y) && std::isfinite(normal.z));
    ASSERT_NEAR(glm::length(glm::dvec3(normal)), 1.0, 1e-6);
  }
}

TEST(Surface, AnalyticOnThePlaneWithDefaultHeightIsTheHemisphereNormal) {
  // With height = half a cell the plane's bump is a true hemisphere in cell units, so the
  // exact normal equals the tutorial's (unit) Nb.
  const glm::ivec2 segments{60, 60};
  const SurfaceEvaluator analytic(withBumps(planeObject(segments), 3, 3, BumpNormals::kAnalytic));
  const SurfaceEvaluator tbn(withBumps(planeObject(segments), 3, 3, BumpNormals::kTbn));
  for (int j = 0; j <= segments.y; ++j) {
    for (int i = 0; i <= segments.x; ++i) {
      const glm::vec3 a = analytic.vertex(i, j).normal, b = tbn.vertex(i, j).normal;
      EXPECT_NEAR(a.x, b.x, 1e-6);
      EXPECT_NEAR(a.y, b.y, 1e-6);
      EXPECT_NEAR(a.z, b.z, 1e-6);
    }
  }
}

struct TiltAlongV {
  double tbn;
  double analytic;
};

// dot(normal - N, dP/dv) for tbn and analytic at grid point (i, j).
TiltAlongV tiltAlongV(const SurfaceObject& object, int i, int j, const glm::dvec3& alongV) {
  SurfaceObject tbnObject = object, analyticObject = object, baseObject = object;
  tbnObject.bumps.normals = BumpNormals::kTbn;
  analyticObject.bumps.normals = BumpNormals::kAnalytic;
  baseObject.bumps.normals = BumpNormals::kBase;
  const glm::dvec3 base(SurfaceEvaluator(baseObject).vertex(i, j).normal);
  const glm::dvec3 tbn(SurfaceEvaluator(tbnObject).vertex(i, j).normal);
  const glm::dvec3 analytic(SurfaceEvaluator(analyticObject).vertex(i, j).normal);
  return {glm::dot(tbn - base, alongV), glm::dot(analytic - base, alongV)};
}

TEST(Surface, TutorialBinormalTiltsTbnTheWrongWayAlongVOnTheTorus) {
  // 8 x 8 vertices per cell: (4, 6) has dir = (0, 0.25), inside a bump, off-centre along v.
  const glm::ivec2 segments{64, 128};
  const SurfaceObject object = withBumps(torusObject(segments), 8, 16, BumpNormals::kTbn);
  const double v = kTwoPi * 6 / segments.y;
  const glm::dvec3 alongV(-std::sin(v), std::cos(v), 0.0);  // direction of dP/dv
  const TutorialTorusPoint p = tutorialTorus(1.0f, 0.4f, kTwoPi * 4 / segments.x, v);
  EXPECT_LT(glm::dot(p.binormal, alongV), -0.999);  // B = N x T = -dP/dv / |dP/dv|
  const TiltAlongV tilt = tiltAlongV(object, 4, 6, alongV);
  EXPECT_GT(tilt.analytic, 0.01);  // the real bump leans away from its centre: +v
  EXPECT_LT(tilt.tbn, -0.01);      // the tutorial's formula leans towards -v
}

TEST(Surface, TbnAndAnalyticTiltTheSameWayOnThePlane) {
  const glm::ivec2 segments{32, 32};
  const SurfaceObject object = withBumps(planeObject(segments), 4, 4, BumpNormals::kTbn);
  const TiltAlongV tilt = tiltAlongV(object, 4, 6, glm::dvec3(0, 1, 0));  // dir = (0, 0.25)
  EXPECT_GT(tilt.analytic, 0.01);
  EXPECT_GT(tilt.tbn, 0.01);
}

TEST(Surface, TbnTiltsTheRightWayAlongUOnTheTorus) {
  const glm::ivec2 segments{64, 128};
  const SurfaceObject object = withBumps(torusObject(segments), 8, 16, BumpNormals::kTbn);
  SurfaceObject tbnObject = object, analyticObject = object;
  analyticObject.bumps.normals = BumpNormals::kAnalytic;
  const TutorialTorusPoint p = tutorialTorus(1.0f, 0.4f, kTwoPi * 6 / segments.x, kTwoPi * 4 / segments.y);
  const glm::dvec3 tbn(SurfaceEvaluator(tbnObject).vertex(6, 4).normal);
  const glm::dvec3 analytic(SurfaceEvaluator(analyticObject).vertex(6, 4).normal);
  EXPECT_GT(glm::dot(tbn - p.normal, p.tangent), 0.01);
  EXPECT_GT(glm::dot(analytic - p.normal, p.tangent), 0.01);
}

TEST(Surface, MeshNormalsOfAnUndisplacedDenseTorusApproximateN) {
  SurfaceObject object = withBumps(torusObject({256, 512}), 4, 8, BumpNormals::kMesh);
  object.bumps.height_given = true;
  object.bumps.height = 0.0f;
  const Mesh mesh = buildMesh(object);
  SurfaceObject baseObject = object;
  baseObject.bumps.normals = BumpNormals::kBase;
  const Mesh base = buildMesh(baseObject);
  double worst = 0.0;
  for (std::size_t k = 0; k < mesh.vertexCount(); ++k) {
    worst = std::max(worst, angleBetween(glm::dvec3(mesh.normals[k]), glm::dvec3(base.normals[k])));
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(Surface, MeshNormalsOfTheFlatPlaneArePlusZIncludingTheBorder) {
  const Mesh mesh = buildMesh(withBumps(planeObject({7, 5}), 1, 1, BumpNormals::kMesh));
  // With the default bump most vertices tilt; the corners (on cell borders, flat around the
  // corner triangle only in part) must still be unit and face +z.
  for (const glm::vec3& normal : mesh.normals) {
    EXPECT_NEAR(glm::length(glm::dvec3(normal)), 1.0, 1e-6);
    EXPECT_GT(normal.z, 0.0f);
  }
  SurfaceObject flat = withBumps(planeObject({7, 5}), 1, 1, BumpNormals::kMesh);
  flat.bumps.height_given = true;
  flat.bumps.height = 0.0f;
  for (const glm::vec3& normal : buildMesh(flat).normals) EXPECT_EQ(normal, glm::vec3(0, 0, 1));
}

// --- Bit-identity of the paths -------------------------------------------------------------

void expectAllPathsIdentical(const SurfaceObject& object) {
  const SurfaceEvaluator evaluator(object);
  const Mesh mesh = buildMesh(object);
  const glm::ivec2 size = evaluator.gridSize();
  ASSERT_EQ(mesh.vertexCount(), static_cast<std::size_t>(size.x) * size.y);
  for (int j = 0; j < size.y; ++j) {
    for (int i = 0; i < size.x; ++i) {
      const SurfaceVertex direct = evaluator.vertex(i, j);
      const SurfaceVertex viaParameters = evaluator.vertexAtParameters(evaluator.parameters(i, j));
      const std::uint32_t index = evaluator.vertexIndex(i, j);
      expectSameBits(viaParameters.position, direct.position, "vertexAtParameters position");
      expectSameBits(viaParameters.normal, direct.normal, "vertexAtParameters normal");
      EXPECT_EQ(viaParameters.uv, direct.uv);
      expectSameBits(mesh.positions[index], direct.position, "buildMesh position");
      expectSameBits(mesh.normals[index], direct.normal, "buildMesh normal");
      EXPECT_EQ(mesh.uvs[index], direct.uv);
    }
  }
}

TEST(Surface, VertexParametersAndMeshPathsAreBitIdenticalForAllNormalKinds) {
  for (BumpNormals kind : {BumpNormals::kBase, BumpNormals::kTbn, BumpNormals::kAnalytic, BumpNormals::kMesh}) {
    for (bool displace : {true, false}) {
      SCOPED_TRACE(static_cast<int>(kind) * 2 + displace);
      SurfaceObject torus = withBumps(torusObject({40, 72}), 5, 9, kind);
      torus.bumps.displace = displace;
      expectAllPathsIdentical(torus);
      SurfaceObject plane = withBumps(planeObject({33, 21}), 4, 3, kind);
      plane.bumps.displace = displace;
      expectAllPathsIdentical(plane);
    }
  }
  expectAllPathsIdentical(torusObject({3, 3}));
  expectAllPathsIdentical(planeObject({1, 1}));
}

TEST(Surface, VertexAtParametersWrapsTheTorusSeam) {
  const glm::ivec2 segments{12, 20};
  const SurfaceEvaluator evaluator(withBumps(torusObject(segments), 3, 5, BumpNormals::kMesh));
  for (int j = 0; j < segments.y; ++j) {
    const SurfaceVertex seam = evaluator.vertexAtParameters(evaluator.parameters(segments.x, j));
    expectSameBits(seam.position, evaluator.vertex(0, j).position, "seam position");
    expectSameBits(seam.normal, evaluator.vertex(0, j).normal, "seam normal");
  }
}

}  // namespace
}  // namespace ffraster
