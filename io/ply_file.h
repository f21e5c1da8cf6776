// PLY export: the generated mesh exactly as drawn, for Blender, MeshLab or another GL
// program.
//
// Contract: writePly writes binary little-endian PLY 1.0: a vertex element with float
// properties x y z nx ny nz u v (positions after displacement, the chosen normals, the
// surface parameters), then s t when the mesh has texture coordinates (as the mesh holds
// them) and red green blue alpha when it has vertex colours, and a face element with a uchar-counted uint list of the triangle's
// vertex indices, counter-clockwise from the front. Written through the atomic file writer
// (io/file_writer.h): a failing file system throws IoError naming the file and the reason.
#ifndef FFRASTER_IO_PLY_FILE_H
#define FFRASTER_IO_PLY_FILE_H

#include <scene/mesh.h>

#include <string>

namespace ffraster {

void writePly(const std::string& path, const Mesh& mesh);
// Reads back what writePly wrote, texture coordinates and colours too (used by the tests
// and the oracle's PLY check). readMeshFile reads it as well: s t are its texture
// coordinates (u v are, where a file has no s t), red green blue alpha its colours.
Mesh readPly(const std::string& path);

}  // namespace ffraster

#endif  // FFRASTER_IO_PLY_FILE_H
