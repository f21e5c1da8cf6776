// What the project's own mesh readers (PLY, OBJ, ASCII STL) hand to readMeshFile.
//
// Contract: a FileMesh is one file's vertices and its faces, not yet triangulated, every
// index already checked against its mesh's vertices. `meshes` splits the faces into the
// meshes Assimp would have made of the file (triangulation's NGON encoding restarts with
// each; PLY and STL have one); their indices address `positions` directly. `normals` is
// empty or as long as `positions`, and so are `colors` (RGBA in [0, 1] as the file gives them)
// and `texcoords` (s, t with GL's origin). `materials` are the file's materials the faces
// use, and `mesh_materials` gives each of `meshes` its material (an index into `materials`,
// -1: the scene's); both empty when the file names no material. `not_drawn` lists what the
// file holds and the tool does not draw (other properties, other elements, maps), for one
// warning.
// Readers throw MeshFileError ("<path>: <what>") for a malformed file.
#ifndef FFRASTER_IO_MESH_READER_H
#define FFRASTER_IO_MESH_READER_H

#include <io/mesh_file.h>
#include <io/polygon_triangulation.h>

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace ffraster {

struct FileMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> colors;
  std::vector<glm::vec2> texcoords;
  std::vector<PolygonFaces> meshes;
  std::vector<FileMaterial> materials;
  std::vector<int> mesh_materials;
  std::vector<std::string> not_drawn;
};

[[noreturn]] inline void refuseMeshFile(const std::string& path, const std::string& what) {
  throw MeshFileError(path + ": " + what);
}

}  // namespace ffraster

#endif  // FFRASTER_IO_MESH_READER_H
