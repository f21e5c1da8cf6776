// PLY mesh files (ASCII, binary little and big endian), read by the project itself.
//
// Contract: readPlyMesh reads `bytes`, the whole file at `path`: the header (`ply`, `format`,
// `comment`, `obj_info`, `element`, scalar and list `property` lines of the PLY 1.0 types,
// `end_header`), then every element in header order. Of the first `vertex` element it keeps
// x, y, z (required) and nx, ny, nz (when all three are there), each value converted to
// float once (ASCII decimals correctly rounded with std::from_chars), the colour red, green,
// blue (all three) and alpha (optional, else 1) when uchar (c / 255) or floating point (as
// given: GL clamps colours to [0, 1] itself), and texture coordinates from the first pair
// of s t, texture_u texture_v, texture_s texture_t or u v (as given: PLY writers use GL's
// origin); of the first `face`
// element the `vertex_indices` or `vertex_index` list, a polygon per face in file order. The
// vertices are the file's, in file order, none joined or dropped. Everything else (other
// properties, other elements) is read past and named in FileMesh::not_drawn, and so is a
// header line that starts with no PLY keyword (skipped, as Assimp skips it).
// Before anything is allocated, every count in the header is checked against the bytes left
// after it (each instance of an element takes at least its scalars' bytes in binary, two
// characters a value in ASCII), and the vertex arrays against `max_bytes`; every list length
// against the bytes left when it is read; every index against the vertex count. Refused with
// MeshFileError naming the file and what is wrong: not a PLY file, a bad or unknown header
// line, an unknown format or type, a missing x, y or z, a missing face list, counts the file
// cannot hold, a truncated body, a value that is not a number of its type, an index out of
// range. Whatever follows the last element is not read.
#ifndef FFRASTER_IO_PLY_READER_H
#define FFRASTER_IO_PLY_READER_H

#include <io/mesh_reader.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace ffraster {

FileMesh readPlyMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes);

}  // namespace ffraster

#endif  // FFRASTER_IO_PLY_READER_H
