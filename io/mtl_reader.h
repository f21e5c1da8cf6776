// MTL material libraries (an OBJ file's `mtllib`), as fixed-function materials.
//
// Contract: readMtlLibrary reads `bytes`, the MTL file at `mtl_path`, into `library`: each
// `newmtl <name>` (the rest of the line, trimmed) starts a material that begins as GL's
// default material and takes from the file
//   Ka -> ambient, Kd -> diffuse, Ks -> specular, Ke -> emission (r g b; one value: grey),
//   Ns -> shininess, clamped to GL's [0, 128] (both are the Phong exponent; MTL allows 1000),
//   d -> the diffuse alpha (GL's lit alpha), or 1 - Tr when the material has no d,
//   map_Kd -> the base-colour texture: the file name after the options, backslashes read as
//     '/', joined to the MTL file's directory.
// A later material of an existing name replaces it (in its place). Options on a map_Kd line (-s, -o, -clamp,
// ...), other maps (map_Ks, map_Bump, bump, disp, decal, refl, norm, ...) and colours given
// as `spectral` or `xyz` are not drawn: named once each in `library.not_drawn`. illum, Ni,
// Tf and sharpness have no fixed-function meaning and are not read. Refused with MeshFileError
// ("<model>: material library <mtl>, line <n>: <what>"): a colour or number that is not one,
// or is NaN or infinite.
#ifndef FFRASTER_IO_MTL_READER_H
#define FFRASTER_IO_MTL_READER_H

#include <scene/mesh.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ffraster {

struct MtlLibrary {
  std::vector<FileMaterial> materials;  // in the order the libraries define them
  std::map<std::string, std::size_t> index;  // by name
  std::vector<std::string> not_drawn;
};

void readMtlLibrary(const std::string& model_path, const std::string& mtl_path, std::string_view bytes, MtlLibrary& library);

}  // namespace ffraster

#endif  // FFRASTER_IO_MTL_READER_H
