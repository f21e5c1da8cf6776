// ASCII STL files, read by the project itself; binary STL stays with Assimp, which copies
// its float bits exactly.
//
// Contract: isBinaryStl tells the two apart as Assimp 5.2.5 does: a file of exactly
// 84 + 50 * (the little-endian count at byte 80) bytes is binary, whatever its first word.
// readAsciiStlMesh reads every `solid ... endsolid` block in order as Assimp's ASCII loader
// does, one mesh each: a vertex per `vertex` line (a facet's fourth and later ones are
// skipped), each facet's `facet normal` as the normal of its three vertices, unknown words
// skipped; numbers correctly rounded (std::from_chars). A file that does not start with
// `solid` (after spaces) or, at 500 bytes or more, has a byte above 127 in its first 500
// is neither kind and is refused, and so is, with the solid's number: a solid without
// vertices, a vertex count that is not a multiple of three, a facet without its normal, a
// word where a number must be, and a file that ends inside a facet line.
#ifndef FFRASTER_IO_STL_READER_H
#define FFRASTER_IO_STL_READER_H

#include <io/mesh_reader.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace ffraster {

bool isBinaryStl(std::string_view bytes);
FileMesh readAsciiStlMesh(const std::string& path, std::string_view bytes, std::uint64_t max_bytes);

}  // namespace ffraster

#endif  // FFRASTER_IO_STL_READER_H
