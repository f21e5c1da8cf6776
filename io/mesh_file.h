// Mesh files: a scene's `"shape": "mesh"` object read from a PLY (ASCII or binary), OBJ,
// glTF (.gltf / .glb) or STL file, with the file's own floats.
//
// Contract: readMeshFile dispatches by extension (lower-cased): .ply, .obj and ASCII .stl
// go to the project's own readers (ply_reader.h, obj_reader.h, stl_reader.h), which give
// the mesh Assimp 5.2.5 gave (same vertices in the same order, same triangles, see
// polygon_triangulation.h) with correctly rounded decimals; .gltf and .glb (after
// gltf_check.h) and binary .stl go to Assimp, imported with only the post-processing steps
// that leave the data alone: triangulation of polygons (aiProcess_Triangulate) and
// Assimp's read-only validation (aiProcess_ValidateDataStructure); no vertex joining, no
// cache optimisation, no generated normals, no pre-transformed vertices. The file's meshes
// become one Mesh in the order of a depth-first walk of the node tree (children in order;
// for PLY, OBJ and STL that is the file's order), each instance under its node's
// accumulated transform (glTF node matrices). Where that transform is the identity (always
// for PLY, OBJ, STL) positions and normals are the file's floats, bit for bit; otherwise
// positions are M * p and normals normalise(inverse-transpose(M) * n), computed in double
// from the float matrix and rounded to float once. Triangle faces are kept in file order,
// their indices offset by the vertices of the meshes before; point and line primitives are
// dropped (a file with nothing else is refused). normals are filled only when every mesh
// has them; uvs stay empty. colors and texcoords are filled when the file gives them (PLY
// red green blue alpha and s t; OBJ `v x y z r g b` and vt; glTF COLOR_0 and TEXCOORD_0,
// t flipped to 1 - t), materials and draws when it defines materials (OBJ's MTL libraries,
// glTF's materials; one draw a mesh of the file, in the order above): docs/models.md says
// how each maps to GL. A file's normals that are all zero or not all finite are dropped
// (the renderer computes "mesh" normals), with one warning on stderr naming the file. What
// the file holds and the tool does not draw gets one warning on stderr
// ("ffraster: warning: <path>: not drawn: ...") when the file is drawn.
//
// Refused with MeshFileError, whose message starts with the path: a missing, empty,
// unreadable or directory path; an extension other than .ply .obj .gltf .glb .stl; what
// the readers refuse (their headers) or Assimp cannot import or imports incompletely; no
// meshes; only points or lines; no triangles; a non-finite position, colour or texture
// coordinate; an index out of range; more than 2^32 - 1 vertices; and arrays (positions,
// normals, colours, texture coordinates, indices, a glTF file's embedded images) larger than
// `max_bytes`, checked before they are allocated (and the file itself larger than
// max_bytes before it is read). Assimp's own copy of the file is freed before readMeshFile
// returns.
#ifndef FFRASTER_IO_MESH_FILE_H
#define FFRASTER_IO_MESH_FILE_H

#include <scene/mesh.h>
#include <scene/scene.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace ffraster {

struct MeshFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Mesh readMeshFile(const std::string& path,
                  std::uint64_t max_bytes = std::numeric_limits<std::uint64_t>::max());
// The same file read through Assimp whatever its extension (what readMeshFile does for
// glTF, GLB and binary STL): the tests compare the project's own readers with it.
Mesh readMeshFileWithAssimp(const std::string& path,
                            std::uint64_t max_bytes = std::numeric_limits<std::uint64_t>::max());
// The arrays a mesh takes (what max_bytes is compared with): positions, normals, colours,
// texture coordinates and indices.
std::uint64_t meshArrayBytes(std::uint64_t vertices, bool normals, std::uint64_t triangles, bool colors = false,
                             bool texcoords = false);
// readMeshFile(object.file, max_bytes): the scene/render.h MeshReader of the tool.
Mesh readMeshObject(const SurfaceObject& object,
                    std::uint64_t max_bytes = std::numeric_limits<std::uint64_t>::max());

}  // namespace ffraster

#endif  // FFRASTER_IO_MESH_FILE_H
