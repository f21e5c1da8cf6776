// Polygons to triangles as Assimp makes them: see polygon_triangulation.h for the contract.
#include <io/polygon_triangulation.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace ffraster {

namespace {

constexpr float kAssimpPi = 3.1415926538f;  // Assimp's AI_MATH_PI_F

using Triangle = std::array<std::uint32_t, 3>;

// Assimp's NGONEncoder: a triangle starting where the previous polygon started is rotated.
class NgonEncoder {
 public:
  void triangle(Triangle& t) {
    if (t[0] == last_first_) t = {t[2], t[0], t[1]};
    last_first_ = t[0];
  }
  void quad(Triangle& a, Triangle& b) {
    if (a[0] == last_first_) {
      a = {a[2], a[0], a[1]};
      b = {b[1], b[2], b[0]};
    }
    last_first_ = a[0];
  }

 private:
  std::uint32_t last_first_ = 0xffffffffu;
};

// aiVector3D::Normalize in float.
glm::vec3 normalizeAsAssimp(glm::vec3 v) {
  const float length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (length == 0.0f) return v;
  const float inverse = 1.0f / length;
  return glm::vec3(v.x * inverse, v.y * inverse, v.z * inverse);
}

float dotAsAssimp(glm::vec3 a, glm::vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// The corner a quad is fanned from: its concave one, if any.
unsigned quadFanCorner(const std::vector<glm::vec3>& positions, const std::uint32_t* q) {
  for (unsigned i = 0; i < 4; ++i) {
    const glm::vec3 v = positions[q[i]];
    const glm::vec3 left = normalizeAsAssimp(positions[q[(i + 3) % 4]] - v);
    const glm::vec3 diagonal = normalizeAsAssimp(positions[q[(i + 2) % 4]] - v);
    const glm::vec3 right = normalizeAsAssimp(positions[q[(i + 1) % 4]] - v);
    const float angle = std::acos(dotAsAssimp(left, diagonal)) + std::acos(dotAsAssimp(right, diagonal));
    if (angle > kAssimpPi) return i;
  }
  return 0;
}

void appendQuad(const std::vector<glm::vec3>& positions, const std::uint32_t* q, NgonEncoder& encoder,
                std::vector<std::uint32_t>& out) {
  const unsigned s = quadFanCorner(positions, q);
  Triangle a = {q[s], q[(s + 1) % 4], q[(s + 2) % 4]};
  Triangle b = {q[s], q[(s + 2) % 4], q[(s + 3) % 4]};
  encoder.quad(a, b);
  out.insert(out.end(), a.begin(), a.end());
  out.insert(out.end(), b.begin(), b.end());
}

// Assimp's GetArea2D, OnLeftSideOfLine2D and PointInTriangle2D (PolyTools.h).
double area2D(glm::vec2 v1, glm::vec2 v2, glm::vec2 v3) {
  return 0.5 * (v1.x * (double(v3.y) - v2.y) + v2.x * (double(v1.y) - v3.y) + v3.x * (double(v2.y) - v1.y));
}

bool onLeftSide(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2) { return area2D(p0, p2, p1) > 0; }

bool pointInTriangle(glm::vec2 p0, glm::vec2 p1, glm::vec2 p2, glm::vec2 pp) {
  const glm::vec2 v0 = p1 - p0, v1 = p2 - p0, v2 = pp - p0;
  double dot00 = v0.x * v0.x + v0.y * v0.y;
  double dot11 = v1.x * v1.x + v1.y * v1.y;
  const double dot01 = v0.x * v1.x + v0.y * v1.y;
  const double dot02 = v0.x * v2.x + v0.y * v2.y;
  const double dot12 = v1.x * v2.x + v1.y * v2.y;
  const double denominator = dot00 * dot11 - dot01 * dot01;
  if (denominator == 0.0) return false;
  const double inverse = 1.0 / denominator;
  dot11 = (dot11 * dot02 - dot01 * dot12) * inverse;
  dot00 = (dot00 * dot12 - dot01 * dot02) * inverse;
  return dot11 > 0 && dot00 > 0 && dot11 + dot00 < 1;
}

// The polygon's corners in 2D, on the plane Assimp projects it to (NewellNormal in float).
std::vector<glm::vec2> projectAsAssimp(const std::vector<glm::vec3>& positions, const std::uint32_t* idx, int n) {
  float sum_xy = 0, sum_yz = 0, sum_zx = 0;
  for (int k = 0; k < n; ++k) {
    const glm::vec3 low = positions[idx[k]], mid = positions[idx[(k + 1) % n]], high = positions[idx[(k + 2) % n]];
    sum_xy += mid.x * (high.y - low.y);
    sum_yz += mid.y * (high.z - low.z);
    sum_zx += mid.z * (high.x - low.x);
  }
  const glm::vec3 normal(sum_yz, sum_zx, sum_xy);
  const float ax = std::fabs(normal.x), ay = std::fabs(normal.y), az = std::fabs(normal.z);
  int ac = 0, bc = 1;
  float inv = normal.z;
  if (ax > ay) {
    if (ax > az) { ac = 1; bc = 2; inv = normal.x; }
  } else if (ay > az) {
    ac = 2; bc = 0; inv = normal.y;
  }
  if (inv < 0.f) std::swap(ac, bc);
  std::vector<glm::vec2> flat(n);
  for (int k = 0; k < n; ++k) flat[k] = glm::vec2(positions[idx[k]][ac], positions[idx[k]][bc]);
  return flat;
}

bool isEar(const std::vector<glm::vec2>& flat, int prev, int ear, int next) {
  const glm::vec2 p0 = flat[prev], p1 = flat[ear], p2 = flat[next];
  if (onLeftSide(p0, p2, p1)) return false;  // not convex (counter-clockwise winding)
  for (const glm::vec2 other : flat) {
    if (other != p1 && other != p2 && other != p0 && pointInTriangle(p0, p1, p2, other)) return false;
  }
  return true;
}

// Assimp's ear cutting loop, corner numbers local to the polygon.
std::vector<Triangle> cutEars(const std::vector<glm::vec2>& flat) {
  const int max = int(flat.size());
  std::vector<char> done(max, 0);
  std::vector<Triangle> cut;
  int num = max, ear = 0, prev = max - 1, next = 0;
  while (num > 3) {
    int num_found = 0;
    for (ear = next;; prev = ear, ear = next) {
      for (next = ear + 1; done[(next >= max ? next = 0 : next)]; ++next) {}
      if (next < ear && ++num_found == 2) break;
      if (isEar(flat, prev, ear, next)) break;
    }
    if (num_found == 2) return cut;  // no ear: Assimp keeps what it has cut
    cut.push_back({std::uint32_t(prev), std::uint32_t(ear), std::uint32_t(next)});
    done[ear] = 1;
    --num;
  }
  Triangle last{};
  int k = 0;
  for (int c = 0; c < 3; ++c, ++k) {
    while (done[k]) ++k;
    last[c] = std::uint32_t(k);
  }
  cut.push_back(last);
  return cut;
}

void appendPolygon(const std::vector<glm::vec3>& positions, const std::uint32_t* idx, std::uint32_t n,
                   NgonEncoder& encoder, std::vector<std::uint32_t>& out) {
  for (Triangle t : cutEars(projectAsAssimp(positions, idx, int(n)))) {
    t = {idx[t[0]], idx[t[1]], idx[t[2]]};
    encoder.triangle(t);
    out.insert(out.end(), t.begin(), t.end());
  }
}

}  // namespace

std::uint64_t triangleBound(const PolygonFaces& faces) {
  std::uint64_t count = 0;
  for (std::uint32_t size : faces.sizes) count += size >= 3 ? size - 2 : 0;
  return count;
}

void triangulate(const std::vector<glm::vec3>& positions, const PolygonFaces& faces,
                 std::vector<std::uint32_t>& triangles) {
  const bool polygons = std::any_of(faces.sizes.begin(), faces.sizes.end(), [](std::uint32_t n) { return n > 3; });
  NgonEncoder encoder;
  const std::uint32_t* corner = faces.corners.data();
  for (const std::uint32_t n : faces.sizes) {
    if (n == 3) {
      Triangle t = {corner[0], corner[1], corner[2]};
      if (polygons) encoder.triangle(t);
      triangles.insert(triangles.end(), t.begin(), t.end());
    } else if (n == 4) {
      appendQuad(positions, corner, encoder, triangles);
    } else if (n > 4) {
      appendPolygon(positions, corner, n, encoder, triangles);
    }
    corner += n;
  }
}

}  // namespace ffraster
