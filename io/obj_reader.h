// OBJ mesh files, read by the project itself with Assimp 5.2.5's layout.
//
// Contract: readObjMesh reads the file as Assimp's OBJ importer does, so that a scene draws
// the triangles it drew through Assimp, now with correctly rounded numbers (std::from_chars
// on each number's longest prefix, which Assimp also reads alone: `3.1+e2` is 3.1):
// - lines are taken by their first character: `v` (3 numbers: a position; 4: x/w, y/w, z/w;
//   6: a position and a colour r g b, alpha 1; other counts: no vertex), `vn`, `vt` (its
//   first two numbers: s, t), `f`, `l`, `p`, `g`, `o`, `usemtl`, `mtllib` (the rest of the
//   line names one MTL file, beside the OBJ file), `cstype ... end` (skipped); lines starting
//   otherwise, with a space among them, are skipped; a backslash at a line's end joins the
//   next line;
// - meshes are made where Assimp makes them: a new one for each `o` of a new name and each
//   `g` that changes the group (a new object), and at a `usemtl` naming another material
//   once the current mesh has faces; they come out object by object, in creation order;
// - each corner of a face (each point, each end of each line segment) is a vertex of its
//   own, in file order, with its position's colour and its own texture coordinate (a corner
//   without a vt index gets (0, 0)); a mesh has normals when one of its faces gave a normal
//   index (a corner without one gets (0, 0, 0)), and none if any of its normal indices is out
//   of range; FileMesh::normals is kept only when every mesh has them; colours are there when
//   a `v` line gave one (vertices without one are white, GL's current colour), texture
//   coordinates when the file has `vt` lines;
// - face indices: 1-based, negative ones counted back from the vertices read so far, a `/`
//   moving on to the texture and then the normal index (straight to the normal when the file
//   has given no `vt` before the face);
// - materials: each mesh's `usemtl` name looked up in the `mtllib` files (mtl_reader.h);
//   FileMesh::materials holds those the meshes use, in order of first use. A missing
//   library or a name no library defines is named in not_drawn and draws with the scene's
//   material (-1), as GL programs and Assimp do.
// Refused with MeshFileError: a face index 0 or not a number, a vertex or texture index beyond
// the file's, a word where a number must be, `vt` without 2 or 3 numbers, w = 0, what the MTL
// reader refuses, an MTL file over `max_bytes`, and output vertex arrays larger than
// `max_bytes` (checked before they are allocated).
#ifndef FFRASTER_IO_OBJ_READER_H
#define FFRASTER_IO_OBJ_READER_H

#include <io/mesh_reader.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace ffraster {

FileMesh readObjMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes);

}  // namespace ffraster

#endif  // FFRASTER_IO_OBJ_READER_H
