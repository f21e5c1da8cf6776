// Surface: the tutorial's torus and plane with the hemispherical bump grid (surface.h).
//
// Contract (what scene-format.md `object` / `bumps` leave to the implementation):
//  * Everything is computed in double, with detSin/detCos for the trigonometry, and
//    rounded to float only when a SurfaceVertex / Mesh entry is written.
//  * Grid: vertex (i, j) has u = 2*pi*i/segments.x, v = 2*pi*j/segments.y on the torus
//    (i, j taken modulo segments: the seam reuses row/column 0, vertex index
//    j * segments.x + i), and u = i/segments.x, v = j/segments.y on the plane (vertex
//    index j * (segments.x + 1) + i). Cell coordinates are evaluated as
//    s = (i * bumps.u) / segments.x, t = (j * bumps.v) / segments.y, which is the format's
//    s = u/2pi * bumps.u (torus) and s = u * bumps.u (plane) without rounding through u.
//  * Triangles: every quad (i, j)-(i+1, j)-(i+1, j+1)-(i, j+1) is split along its
//    diagonal (i, j)-(i+1, j+1). On the torus dP/du x dP/dv points inward, so its quads are
//    wound (i,j),(i,j+1),(i+1,j+1) and (i,j),(i+1,j+1),(i+1,j); on the plane
//    (i,j),(i+1,j),(i+1,j+1) and (i,j),(i+1,j+1),(i,j+1). Both are counter-clockwise seen
//    from outside / from +z.
//  * The normal kinds describe the bumped surface S = P + N*h even when `displace` is false
//    (then only the vertex positions stay on P: classic bump mapping).
//      base:     N.
//      tbn:      the tutorial's formula literally, B = N x T from its component formulas,
//                not normalised (its length is 1 up to rounding inside a bump).
//      analytic: normalise(dS/du x dS/dv), oriented to N's side. Inside a bump dh/du and
//                dh/dv carry a factor 1/displacement that diverges at the rim (d -> 0.5);
//                the cross product is therefore formed multiplied by the (positive)
//                displacement, which leaves its direction unchanged and makes it finite
//                everywhere: at the rim it tends to the horizontal direction pointing away
//                from the bump's centre, the true limit of the hemisphere's normal. Where
//                d >= 0.5 (or the height is 0) the result is N itself.
//      mesh:     normalise(sum over the 6 (fewer on the plane's border) triangles around
//                the vertex of (q_k - p) x (q_k+1 - p)), from the double positions of S at
//                the grid neighbours q_k. It needs no mesh, so vertex() and buildMesh give
//                the same bits. Falls back to N if the sum is zero.
//  * vertexAtParameters recovers (i, j) by rounding uv * segments (/ 2pi on the torus),
//    exact for every grid point, and returns vertex(i, j); its uv is parameters(i, j).
//  * buildMesh tabulates per-column (i) and per-row (j) values (sin, cos, cell offsets)
//    with the same functions vertex() calls, and fills the mesh with tbb::parallel_for;
//    every output element is a pure function of its indices, so the result is deterministic.
//    Its large buffers get a transparent-huge-page hint (Linux madvise) before they are
//    first touched: page faults otherwise cost more than the geometry (1024 x 2048 torus:
//    ~60 ms with the hint, ~300 ms without, on the 2-core development VM).
#include <scene/surface.h>
#include <scene/surface_vertex_shader.h>

#include <raster/det_math.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ffraster {
namespace {

using glm::dvec3;

constexpr double kTwoPi = 2.0 * kPi;

// What one grid line (fixed i, or fixed j) contributes, independent of the other index.
struct GridLine {
  double parameter = 0.0;   // u or v: radians on the torus, [0, 1] on the plane
  double cosine = 1.0;      // torus: cos(parameter)
  double sine = 0.0;        // torus: sin(parameter)
  double bumpOffset = 0.0;  // the component of dir: s - floor(s) - 0.5
};

// The undisplaced surface at a point, with the vectors the normals are built from.
struct BaseFrame {
  dvec3 position{0.0};  // P
  dvec3 normal{0.0};    // N
  dvec3 tangent{0.0};   // T (the tutorial's, = dP/du / |dP/du|)
  dvec3 alongV{0.0};    // V = dP/dv / |dP/dv|
  double speedU = 1.0;       // |dP/du|
  double speedV = 1.0;       // |dP/dv|
  double normalRateU = 0.0;  // dN/du = normalRateU * T
  double normalRateV = 0.0;  // dN/dv = normalRateV * V
};

struct BumpSample {
  double dirX = 0.0;
  double dirY = 0.0;
  bool inside = false;        // d < 0.5
  double displacement = 0.0;  // the tutorial's sqrt(0.25 - d*d), 0 outside
  double height = 0.0;        // h = displacement / 0.5 * bump height, 0 outside
};

struct SurfacePoint {
  BaseFrame frame;
  BumpSample bump;
  dvec3 bumped{0.0};  // S = P + N*h
};

// The ring of grid neighbours around a vertex, in counter-clockwise (i, j) order. Fan
// triangle k is (p, ring[k], ring[k+1]); these are exactly the mesh's 6 triangles at p.
constexpr std::array<glm::ivec2, 6> kNeighbourRing{
    {{1, 0}, {1, 1}, {0, 1}, {-1, 0}, {-1, -1}, {0, -1}}};

// value mod modulus in [0, modulus); neighbours one step outside need no division.
int positiveModulo(int value, int modulus) {
  if (value >= 0 && value < modulus) return value;
  if (value < 0 && value >= -modulus) return value + modulus;
  if (value >= modulus && value < 2 * modulus) return value - modulus;
  const int remainder = value % modulus;
  return remainder < 0 ? remainder + modulus : remainder;
}

dvec3 normalised(const dvec3& v) { return v / std::sqrt(glm::dot(v, v)); }

// The tutorial's binormal B = N x T, written component by component as it gives it.
dvec3 tutorialBinormal(const dvec3& n, const dvec3& t) {
  return {n.y * t.z - n.z * t.y, -(n.x * t.z - n.z * t.x), n.x * t.y - n.y * t.x};
}

double cellOffset(int index, int bumps, int segments) {
  const double cell = static_cast<double>(static_cast<long long>(index) * bumps) / segments;
  return cell - std::floor(cell) - 0.5;
}

// Immutable geometry of one SurfaceObject; every function is pure.
class SurfaceModel {
 public:
  explicit SurfaceModel(const SurfaceObject& object)
      : torus_(object.shape == Shape::kTorus),
        segments_(object.segments),
        majorRadius_(object.major_radius),
        minorRadius_(object.minor_radius),
        bumps_(object.bumps),
        bumpHeight_(bumpHeightOf(object)) {}

  bool isTorus() const { return torus_; }
  BumpNormals normalKind() const { return bumps_.normals; }
  bool displaces() const { return bumps_.present && bumps_.displace; }

  glm::ivec2 gridSize() const { return torus_ ? segments_ : segments_ + glm::ivec2(1); }

  // Torus: wraps; plane: (i, j) must be inside the grid.
  glm::ivec2 canonical(int i, int j) const {
    if (!torus_) return {i, j};
    return {positiveModulo(i, segments_.x), positiveModulo(j, segments_.y)};
  }
  bool contains(int i, int j) const {
    if (torus_) return true;
    return i >= 0 && j >= 0 && i <= segments_.x && j <= segments_.y;
  }
  std::uint32_t indexOf(glm::ivec2 grid) const {
    return static_cast<std::uint32_t>(grid.y) * static_cast<std::uint32_t>(gridSize().x) +
           static_cast<std::uint32_t>(grid.x);
  }

  double parameterU(int i) const { return parameterOf(i, segments_.x); }
  double parameterV(int j) const { return parameterOf(j, segments_.y); }

  // Inverse of parameterU/V for grid points (the float rounding is far below half a step).
  glm::ivec2 gridPointNearest(const glm::vec2& uv) const {
    const double period = torus_ ? kTwoPi : 1.0;
    const int i = static_cast<int>(std::floor(static_cast<double>(uv.x) * segments_.x / period + 0.5));
    const int j = static_cast<int>(std::floor(static_cast<double>(uv.y) * segments_.y / period + 0.5));
    if (torus_) return {i, j};
    return {clampToRange(i, segments_.x), clampToRange(j, segments_.y)};
  }

  // (i, j) canonical.
  GridLine lineU(int i) const { return lineOf(i, segments_.x, bumps_.u); }
  GridLine lineV(int j) const { return lineOf(j, segments_.y, bumps_.v); }

  SurfacePoint pointAt(const GridLine& u, const GridLine& v) const {
    SurfacePoint point;
    point.frame = torus_ ? torusFrame(u, v) : planeFrame(u, v);
    point.bump = bumpAt(u, v);
    point.bumped = point.frame.position + point.frame.normal * point.bump.height;
    return point;
  }

  dvec3 vertexPosition(const SurfacePoint& point) const {
    return displaces() ? point.bumped : point.frame.position;
  }

  // base, tbn and analytic normals (mesh normals need the neighbours: meshNormal).
  dvec3 localNormal(const SurfacePoint& point, BumpNormals kind) const {
    switch (kind) {
      case BumpNormals::kTbn: return tbnNormal(point);
      case BumpNormals::kAnalytic: return analyticNormal(point);
      default: return point.frame.normal;
    }
  }

  // pointAt(i, j) -> S at canonical grid point (i, j).
  template <typename BumpedAt>
  dvec3 meshNormal(int i, int j, const SurfacePoint& center, const BumpedAt& bumpedAt) const {
    std::array<dvec3, 6> ring{};
    std::array<bool, 6> present{};
    for (std::size_t k = 0; k < kNeighbourRing.size(); ++k) {
      const int ni = i + kNeighbourRing[k].x;
      const int nj = j + kNeighbourRing[k].y;
      present[k] = contains(ni, nj);
      if (present[k]) {
        const glm::ivec2 neighbour = canonical(ni, nj);
        ring[k] = bumpedAt(neighbour.x, neighbour.y) - center.bumped;
      }
    }
    dvec3 sum(0.0);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::size_t next = (k + 1) % ring.size();
      if (present[k] && present[next]) sum += glm::cross(ring[k], ring[next]);
    }
    // The ring is counter-clockwise in (i, j), which is inward on the torus.
    if (torus_) sum = -sum;
    if (glm::dot(sum, sum) == 0.0) return center.frame.normal;
    return normalised(sum);
  }

 private:
  static double bumpHeightOf(const SurfaceObject& object) {
    const Bumps& bumps = object.bumps;
    if (bumps.height_given) return bumps.height;
    // Half the cell's width along u, in world units.
    if (object.shape == Shape::kTorus) {
      return 0.5 * (kTwoPi * static_cast<double>(object.minor_radius) / bumps.u);
    }
    return 0.5 * (1.0 / bumps.u);
  }

  static int clampToRange(int value, int maximum) {
    return value < 0 ? 0 : (value > maximum ? maximum : value);
  }

  double parameterOf(int index, int segments) const {
    if (torus_) return kTwoPi * index / segments;
    return static_cast<double>(index) / segments;
  }

  GridLine lineOf(int index, int segments, int bumps) const {
    GridLine line;
    line.parameter = parameterOf(index, segments);
    if (torus_) {
      line.cosine = detCos(line.parameter);
      line.sine = detSin(line.parameter);
    }
    line.bumpOffset = cellOffset(index, bumps, segments);
    return line;
  }

  BaseFrame torusFrame(const GridLine& u, const GridLine& v) const {
    const double cu = u.cosine, su = u.sine, cv = v.cosine, sv = v.sine;
    const double big = majorRadius_, small = minorRadius_;
    BaseFrame frame;
    frame.position = {(big + small * cu) * cv, (big + small * cu) * sv, small * su};
    frame.normal = {cu * cv, cu * sv, su};
    frame.tangent = {-su * cv, -su * sv, cu};
    frame.alongV = {-sv, cv, 0.0};
    frame.speedU = small;
    frame.speedV = big + small * cu;
    frame.normalRateU = 1.0;
    frame.normalRateV = cu;
    return frame;
  }

  static BaseFrame planeFrame(const GridLine& u, const GridLine& v) {
    BaseFrame frame;
    frame.position = {u.parameter, v.parameter, 0.0};
    frame.normal = {0.0, 0.0, 1.0};
    frame.tangent = {1.0, 0.0, 0.0};
    frame.alongV = {0.0, 1.0, 0.0};
    return frame;
  }

  BumpSample bumpAt(const GridLine& u, const GridLine& v) const {
    BumpSample bump;
    if (!bumps_.present) return bump;
    bump.dirX = u.bumpOffset;
    bump.dirY = v.bumpOffset;
    const double distance = std::sqrt(bump.dirX * bump.dirX + bump.dirY * bump.dirY);
    bump.inside = distance < 0.5;
    if (bump.inside) {
      bump.displacement = std::sqrt(0.25 - distance * distance);
      bump.height = bump.displacement / 0.5 * bumpHeight_;
    }
    return bump;
  }

  // Nb = 2 (dir.x, dir.y, displacement); N' = T Nb.x + B Nb.y + N Nb.z.
  static dvec3 tbnNormal(const SurfacePoint& point) {
    const BaseFrame& f = point.frame;
    if (!point.bump.inside) return f.normal;
    const dvec3 bumpNormal = dvec3(point.bump.dirX, point.bump.dirY, point.bump.displacement) * 2.0;
    const dvec3 binormal = tutorialBinormal(f.normal, f.tangent);
    return f.tangent * bumpNormal.x + binormal * bumpNormal.y + f.normal * bumpNormal.z;
  }

  // dS/du = a T + h_u N and dS/dv = b V + h_v N, with a = |dP/du| + h |dN/du|,
  // b = |dP/dv| + h |dN/dv| (dN/du, dN/dv are along T, V). With g = displacement * h'
  // (finite at the rim), displacement * (dS/du x dS/dv) is
  // displacement a b (T x V) + a g_v (T x N) + b g_u (N x V).
  dvec3 analyticNormal(const SurfacePoint& point) const {
    const BaseFrame& f = point.frame;
    const BumpSample& bump = point.bump;
    if (!bump.inside || bumpHeight_ == 0.0) return f.normal;
    const double cellsPerU = torus_ ? bumps_.u / kTwoPi : static_cast<double>(bumps_.u);
    const double cellsPerV = torus_ ? bumps_.v / kTwoPi : static_cast<double>(bumps_.v);
    const double gu = -2.0 * bumpHeight_ * bump.dirX * cellsPerU;
    const double gv = -2.0 * bumpHeight_ * bump.dirY * cellsPerV;
    const double a = f.speedU + bump.height * f.normalRateU;
    const double b = f.speedV + bump.height * f.normalRateV;
    const dvec3 scaled = glm::cross(f.tangent, f.alongV) * (bump.displacement * a * b) +
                         glm::cross(f.tangent, f.normal) * (a * gv) +
                         glm::cross(f.normal, f.alongV) * (b * gu);
    // T x V is -N on the torus (u, v is a left-handed parametrisation there), +N on the plane.
    const dvec3 outward = torus_ ? -scaled : scaled;
    if (glm::dot(outward, outward) == 0.0) return f.normal;
    return normalised(outward);
  }

  bool torus_;
  glm::ivec2 segments_;
  double majorRadius_;
  double minorRadius_;
  Bumps bumps_;
  double bumpHeight_;
};

SurfaceVertex toSurfaceVertex(const dvec3& position, const dvec3& normal, const glm::vec2& uv) {
  SurfaceVertex vertex;
  vertex.position = glm::vec3(position);
  vertex.normal = glm::vec3(normal);
  vertex.uv = uv;
  return vertex;
}

glm::vec2 parametersOf(const SurfaceModel& model, int i, int j) {
  return {static_cast<float>(model.parameterU(i)), static_cast<float>(model.parameterV(j))};
}

// The vertex from scratch: the lines of (i, j) and, for mesh normals, of its neighbours.
SurfaceVertex evaluateVertex(const SurfaceModel& model, int i, int j) {
  const glm::ivec2 grid = model.canonical(i, j);
  const SurfacePoint point = model.pointAt(model.lineU(grid.x), model.lineV(grid.y));
  dvec3 normal;
  if (model.normalKind() == BumpNormals::kMesh) {
    const auto bumpedAt = [&model](int ni, int nj) {
      return model.pointAt(model.lineU(ni), model.lineV(nj)).bumped;
    };
    normal = model.meshNormal(grid.x, grid.y, point, bumpedAt);
  } else {
    normal = model.localNormal(point, model.normalKind());
  }
  return toSurfaceVertex(model.vertexPosition(point), normal, parametersOf(model, i, j));
}

template <typename Body>
void forEachRow(int rows, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 16), [&body](const tbb::blocked_range<int>& range) {
    for (int j = range.begin(); j != range.end(); ++j) body(j);
  });
}

std::vector<GridLine> tabulateU(const SurfaceModel& model) {
  std::vector<GridLine> lines(static_cast<std::size_t>(model.gridSize().x));
  for (std::size_t i = 0; i < lines.size(); ++i) lines[i] = model.lineU(static_cast<int>(i));
  return lines;
}

std::vector<GridLine> tabulateV(const SurfaceModel& model) {
  std::vector<GridLine> lines(static_cast<std::size_t>(model.gridSize().y));
  for (std::size_t j = 0; j < lines.size(); ++j) lines[j] = model.lineV(static_cast<int>(j));
  return lines;
}

// Asks the kernel to back [data, data + bytes) with transparent huge pages where it can.
// A 1024 x 2048 mesh is ~120 MB; with 4 KiB pages, faulting it in costs more than computing
// it (on virtual machines by far). Purely a performance hint: contents are unaffected.
void adviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// Touches [data, data + bytes) from all threads (zeroing it), so the page faults of a
// fresh buffer are taken in parallel rather than by resize()'s single-threaded fill.
void faultInParallel(void* data, std::size_t bytes) {
  constexpr std::size_t kGrain = std::size_t{2} << 20;
  auto* bytes_begin = static_cast<unsigned char*>(data);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bytes, kGrain),
                    [bytes_begin](const tbb::blocked_range<std::size_t>& range) {
                      std::memset(bytes_begin + range.begin(), 0, range.size());
                    });
}

// resize() of a large, not yet touched buffer, after the huge-page hint and a parallel
// first touch of its storage.
template <typename T>
void allocateLarge(std::vector<T>& buffer, std::size_t count) {
  buffer.reserve(count);
  adviseHugePages(buffer.data(), count * sizeof(T));
  faultInParallel(buffer.data(), count * sizeof(T));
  buffer.resize(count);
}

void writeTriangle(std::uint32_t* out, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  out[0] = a;
  out[1] = b;
  out[2] = c;
}

glm::ivec2 quadCount(const SurfaceModel& model) {
  return model.isTorus() ? model.gridSize() : model.gridSize() - glm::ivec2(1);
}

void allocateIndices(const SurfaceModel& model, std::vector<std::uint32_t>& indices) {
  const glm::ivec2 quads = quadCount(model);
  allocateLarge(indices, static_cast<std::size_t>(quads.x) * quads.y * 6);
}

// Two triangles per quad, split along (i, j)-(i+1, j+1), counter-clockwise from the front.
void writeIndices(const SurfaceModel& model, std::vector<std::uint32_t>& indices) {
  const glm::ivec2 quads = quadCount(model);
  forEachRow(quads.y, [&](int j) {
    std::uint32_t* out = indices.data() + static_cast<std::size_t>(j) * quads.x * 6;
    for (int i = 0; i < quads.x; ++i, out += 6) {
      const std::uint32_t a = model.indexOf(model.canonical(i, j));
      const std::uint32_t b = model.indexOf(model.canonical(i + 1, j));
      const std::uint32_t c = model.indexOf(model.canonical(i + 1, j + 1));
      const std::uint32_t d = model.indexOf(model.canonical(i, j + 1));
      if (model.isTorus()) {
        writeTriangle(out, a, d, c);
        writeTriangle(out + 3, a, c, b);
      } else {
        writeTriangle(out, a, b, c);
        writeTriangle(out + 3, a, c, d);
      }
    }
  });
}

}  // namespace

SurfaceEvaluator::SurfaceEvaluator(const SurfaceObject& object) : object_(object) {}

glm::ivec2 SurfaceEvaluator::gridSize() const { return SurfaceModel(object_).gridSize(); }

std::uint32_t SurfaceEvaluator::vertexIndex(int i, int j) const {
  const SurfaceModel model(object_);
  return model.indexOf(model.canonical(i, j));
}

SurfaceVertex SurfaceEvaluator::vertex(int i, int j) const {
  return evaluateVertex(SurfaceModel(object_), i, j);
}

SurfaceVertex SurfaceEvaluator::vertexAtParameters(const glm::vec2& uv) const {
  const SurfaceModel model(object_);
  const glm::ivec2 grid = model.gridPointNearest(uv);
  return evaluateVertex(model, grid.x, grid.y);
}

glm::vec2 SurfaceEvaluator::parameters(int i, int j) const {
  return parametersOf(SurfaceModel(object_), i, j);
}

struct SurfaceTables::Impl {
  SurfaceModel model;
  std::vector<GridLine> linesU;
  std::vector<GridLine> linesV;
  explicit Impl(const SurfaceObject& object)
      : model(object), linesU(tabulateU(model)), linesV(tabulateV(model)) {}

  // evaluateVertex's point, with the lines from the tables (tabulateU/V call lineU/V).
  SurfacePoint pointAt(const glm::ivec2& canonical) const {
    return model.pointAt(linesU[static_cast<std::size_t>(canonical.x)],
                         linesV[static_cast<std::size_t>(canonical.y)]);
  }
};

SurfaceTables::SurfaceTables(const SurfaceObject& object) : impl_(std::make_unique<Impl>(object)) {}

SurfaceTables::~SurfaceTables() = default;

// evaluateVertex(model, grid.x, grid.y) as vertexAtParameters calls it, from the tables.
SurfaceVertex SurfaceTables::vertexAtParameters(const glm::vec2& uv) const {
  const SurfaceModel& model = impl_->model;
  const glm::ivec2 nearest = model.gridPointNearest(uv);
  const glm::ivec2 grid = model.canonical(nearest.x, nearest.y);
  const SurfacePoint point = impl_->pointAt(grid);
  dvec3 normal;
  if (model.normalKind() == BumpNormals::kMesh) {
    const auto bumpedAt = [this](int ni, int nj) { return impl_->pointAt({ni, nj}).bumped; };
    normal = model.meshNormal(grid.x, grid.y, point, bumpedAt);
  } else {
    normal = model.localNormal(point, model.normalKind());
  }
  return toSurfaceVertex(model.vertexPosition(point), normal, parametersOf(model, nearest.x, nearest.y));
}

glm::vec3 SurfaceTables::positionAtParameters(const glm::vec2& uv) const {
  const SurfaceModel& model = impl_->model;
  const glm::ivec2 nearest = model.gridPointNearest(uv);
  const SurfacePoint point = impl_->pointAt(model.canonical(nearest.x, nearest.y));
  return glm::vec3(model.vertexPosition(point));
}

Mesh buildMesh(const SurfaceObject& object) {
  const SurfaceModel model(object);
  const glm::ivec2 size = model.gridSize();
  const std::vector<GridLine> linesU = tabulateU(model);
  const std::vector<GridLine> linesV = tabulateV(model);
  const std::size_t count = static_cast<std::size_t>(size.x) * size.y;
  const bool meshNormals = model.normalKind() == BumpNormals::kMesh;

  Mesh mesh;
  // Mesh normals need S at the neighbours: it is computed everywhere first.
  std::vector<dvec3> bumped;
  allocateLarge(mesh.positions, count);
  allocateLarge(mesh.normals, count);
  allocateLarge(mesh.uvs, count);
  allocateIndices(model, mesh.indices);
  if (meshNormals) allocateLarge(bumped, count);
  if (meshNormals) {
    forEachRow(size.y, [&](int j) {
      for (int i = 0; i < size.x; ++i) {
        bumped[static_cast<std::size_t>(j) * size.x + i] = model.pointAt(linesU[i], linesV[j]).bumped;
      }
    });
  }
  const auto bumpedAt = [&bumped, &size](int i, int j) {
    return bumped[static_cast<std::size_t>(j) * size.x + i];
  };

  forEachRow(size.y, [&](int j) {
    for (int i = 0; i < size.x; ++i) {
      const SurfacePoint point = model.pointAt(linesU[i], linesV[j]);
      const dvec3 normal = meshNormals ? model.meshNormal(i, j, point, bumpedAt)
                                       : model.localNormal(point, model.normalKind());
      const std::size_t index = static_cast<std::size_t>(j) * size.x + i;
      // (i, j) is canonical here, so the lines' parameters are parameterU(i), parameterV(j).
      const glm::vec2 uv(static_cast<float>(linesU[i].parameter), static_cast<float>(linesV[j].parameter));
      const SurfaceVertex vertex = toSurfaceVertex(model.vertexPosition(point), normal, uv);
      mesh.positions[index] = vertex.position;
      mesh.normals[index] = vertex.normal;
      mesh.uvs[index] = vertex.uv;
    }
  });

  writeIndices(model, mesh.indices);
  return mesh;
}

namespace {

// The torus of buildMesh re-indexed on a (segments + 1)^2 grid whose last row and column
// copy the first, with s = i / segments.x, t = j / segments.y.
Mesh torusWithSeamVertices(const Mesh& closed, const glm::ivec2& segments) {
  const int columns = segments.x + 1, rows = segments.y + 1;
  Mesh mesh;
  const std::size_t count = static_cast<std::size_t>(columns) * rows;
  mesh.positions.reserve(count);
  mesh.normals.reserve(count);
  mesh.uvs.reserve(count);
  mesh.texcoords.reserve(count);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const std::size_t from = static_cast<std::size_t>(j % segments.y) * segments.x + i % segments.x;
      mesh.positions.push_back(closed.positions[from]);
      mesh.normals.push_back(closed.normals[from]);
      mesh.uvs.push_back(closed.uvs[from]);
      mesh.texcoords.push_back({static_cast<float>(static_cast<double>(i) / segments.x),
                                static_cast<float>(static_cast<double>(j) / segments.y)});
    }
  }
  mesh.indices.reserve(closed.indices.size());
  const auto at = [columns](int i, int j) { return static_cast<std::uint32_t>(j * columns + i); };
  for (int j = 0; j < segments.y; ++j) {
    for (int i = 0; i < segments.x; ++i) {
      // writeIndices' torus triangles (a, d, c), (a, c, b).
      const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, d, c, a, c, b});
    }
  }
  return mesh;
}

}  // namespace

Mesh buildTexturedMesh(const SurfaceObject& object) {
  Mesh mesh = buildMesh(object);
  if (SurfaceModel(object).isTorus()) return torusWithSeamVertices(mesh, object.segments);
  mesh.texcoords = mesh.uvs;
  return mesh;
}

Mesh buildParameterGrid(const SurfaceObject& object) {
  const SurfaceModel model(object);
  const glm::ivec2 size = model.gridSize();
  Mesh grid;
  allocateLarge(grid.uvs, static_cast<std::size_t>(size.x) * size.y);
  allocateIndices(model, grid.indices);
  forEachRow(size.y, [&](int j) {
    for (int i = 0; i < size.x; ++i) {
      grid.uvs[static_cast<std::size_t>(j) * size.x + i] = parametersOf(model, i, j);
    }
  });
  writeIndices(model, grid.indices);
  return grid;
}

}  // namespace ffraster
