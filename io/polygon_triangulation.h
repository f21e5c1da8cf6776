// Polygons to triangles, as Assimp 5.2.5's aiProcess_Triangulate makes them, so that a file
// read by the project's own readers (PLY, OBJ) gives the triangles Assimp gave.
//
// Contract: `faces` is one mesh's faces in file order (`sizes[f]` corners each, their vertex
// indices one after another in `corners`, every index already checked against `positions`).
// triangulate appends three indices per triangle to `triangles`; faces of one or two corners
// (points, lines) give none. A mesh with no face of more than three corners keeps its
// triangles as they are. Otherwise, as Assimp does:
// - a quad is fanned from its first corner whose two angles to the diagonal sum to more than
//   pi (its concave corner), else from corner 0: (s, s+1, s+2), (s, s+2, s+3);
// - a polygon of five or more corners is projected on the plane of its largest Newell normal
//   coordinate and cut ear by ear (if no ear is found, the triangles cut so far are kept and
//   the rest of the polygon is dropped, with a warning from Assimp and none here);
// - the triangles come out "NGON encoded": a triangle whose first index equals the previous
//   polygon's first index is rotated (a, b, c) -> (c, a, b) (a quad's pair turns about its
//   third corner), so that consecutive polygons can be told apart.
// The arithmetic is Assimp's, in the same float and double operations, so the choice of a
// quad's fan and of ears is the same bit for bit.
// triangleBound is the number of triangles triangulate makes at most (corners - 2 a face).
#ifndef FFRASTER_IO_POLYGON_TRIANGULATION_H
#define FFRASTER_IO_POLYGON_TRIANGULATION_H

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ffraster {

struct PolygonFaces {
  std::vector<std::uint32_t> sizes;
  std::vector<std::uint32_t> corners;
};

std::uint64_t triangleBound(const PolygonFaces& faces);
void triangulate(const std::vector<glm::vec3>& positions, const PolygonFaces& faces,
                 std::vector<std::uint32_t>& triangles);

}  // namespace ffraster

#endif  // FFRASTER_IO_POLYGON_TRIANGULATION_H
