// glTF and GLB files: what is checked before Assimp reads them.
//
// Contract: Assimp picks its importer by content when the one the extension names declines
// the file, so a `.gltf` holding an OFF, PLY or other file would reach that importer (an
// OFF header claiming 35 billion vertices makes Assimp allocate until the process is
// killed). checkGltfFile refuses (MeshFileError, "<path>: <what>") a `.gltf` that is not a
// JSON object with an "asset" object whose "version" (a string, or a number in some glTF
// 1.0 files) starts with 1 or 2, and a `.glb` whose
// 12-byte header is not "glTF", version 1 or 2, and the file's length (version 2: whose
// first chunk is not JSON that passes as a `.gltf`); Assimp's glTF importers accept what
// passes, so no other importer sees it. Every mesh primitive must name an existing POSITION
// accessor: without one Assimp 5.2.5 makes 2^32 - 1 lines of a glTF 2.0 line strip and
// allocates 64 GiB for them, and aborts the process on a glTF 1.0 file (an ai_assert).
// In a glTF 2.0 `.glb`, the buffer without a uri (the file's BIN chunk) must lie inside that
// chunk, and the chunk inside the file, so that no buffer view (an image's, an accessor's)
// reaches past the file's end; every image's bufferView must exist.
// Not checked (it needs the buffers decoded): a glTF 1.0 index beyond its POSITION count,
// on which Assimp aborts the same way.
// It returns what the file's JSON says that Assimp does not pass on: how many materials the
// file defines (Assimp adds a default one after them), its extensionsUsed, and for each
// glTF 2.0 mesh primitive in file order (Assimp's meshes) whether its COLOR_0 is RGB
// (VEC3): Assimp 5.2.5 gives those colours alpha 0 where glTF means 1.
#ifndef FFRASTER_IO_GLTF_CHECK_H
#define FFRASTER_IO_GLTF_CHECK_H

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ffraster {

struct GltfFacts {
  std::size_t materials = 0;
  std::vector<std::string> extensions_used;
  std::vector<bool> rgb_colors;  // one a primitive (glTF 2.0)
};

GltfFacts checkGltfFile(const std::string& path, std::string_view extension, std::string_view bytes);

}  // namespace ffraster

#endif  // FFRASTER_IO_GLTF_CHECK_H
