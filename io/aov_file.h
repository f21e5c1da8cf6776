// AOV files: the beauty and the geometric passes of one render as a single OpenEXR file,
// written through the OpenEXR library, for compositors and data-generation pipelines.
//
// Contract: writeAovFile writes a scan-line OpenEXR file, data window = display window =
// the whole image, row 0 on top (EXR's y grows downward, like the framebuffer), with FLOAT
// channels (see docs/aovs.md for the full listing; options.channels keeps only some groups,
// options.type = kHalf stores N and uv as HALF):
//   R G B        the beauty: scene-linear Rec.709, the sRGB decode of the 8-bit image's
//                values (options.beauty = kLinear), or those values / 255 (kDisplay); tagged
//                as io/exr_beauty.h says (chromaticities, oiio:ColorSpace)
//   A            coverage: 1 where the surface was drawn, 0 on the background
//   N.X N.Y N.Z  the unit normal used for lighting (eye space, or world space)
//   Z            positive eye-space depth -P.z; background: options.depth_background
//   depth.window the 24-bit z-buffer value / (2^24 - 1) as the depth test saw it
//   P.X P.Y P.Z  eye-space position (GL eye space: camera at 0 looking down -z)
//   uv.U uv.V    the surface parameters
//   id.object    UINT: the object's index in the scene's objects + 1; 0 on the background
//   id.primitive UINT: the triangle's index in its object (file order for a mesh); 0 on
//                the background (read it with id.object: triangle 0 is 0 too)
//   CryptoObject00.R/G/B/A  the Cryptomatte object layer (io/cryptomatte.h): the hashed
//                object name and coverage 1, rank 1 empty; attributes
//                cryptomatte/<key>/name|hash|conversion|manifest
// Every channel is computed row by row from the framebuffer's planes as the writer packs
// its chunks (io/exr_file.h: ZIP, ZIPS and none deflated in parallel by libdeflate, the
// other compressions through OpenEXR's C++ library). A pixel is covered when its eye-space
// position is not (0, 0, 0) (the rasterizer leaves the cleared AOV planes untouched elsewhere). Background: A = 0, N = P = uv = 0, depth.window
// as the buffer holds it (1 after the clear). Attributes: worldToCamera and worldToNDC
// (OpenEXR's conventions, see docs/aovs.md), "ffraster/near", "ffraster/far",
// "ffraster/projection" ("perspective" or "orthographic"), then "ffraster/fovy" (vertical,
// degrees), "ffraster/frustum" (a camera.frustum; box2f at the near plane: left, bottom - right,
// top) or "ffraster/orthoWindow" (box2f: left, bottom - right, top), and the scene as
// "ffraster/scene" (scene_file.h's canonical JSON), then, when any of R G B is written, the
// beauty's colour attributes, then each metadata pair as a string
// attribute (io/file_metadata.h). Written through the atomic file writer
// (io/file_writer.h): a failing file system throws IoError naming the file and the reason;
// other errors ImageFileError naming the path. The framebuffer must have its AOV planes
// (RenderOptions.aovs).
#ifndef FFRASTER_IO_AOV_FILE_H
#define FFRASTER_IO_AOV_FILE_H

#include <io/exr_beauty.h>
#include <io/exr_file.h>
#include <io/file_metadata.h>
#include <raster/framebuffer.h>
#include <scene/scene.h>

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace ffraster {

enum class NormalSpace { kEye, kWorld };
// kHalf stores N and uv as HALF (as Cycles does); every other channel stays FLOAT.
enum class AovType { kFloat, kHalf };

struct AovFileOptions {
  NormalSpace normal_space = NormalSpace::kEye;
  float depth_background = std::numeric_limits<float>::infinity();
  ExrCompression compression = ExrCompression::kZip;
  std::vector<std::string> channels;  // aovChannelNames() entries; empty: all
  AovType type = AovType::kFloat;
  ExrBeauty beauty = ExrBeauty::kLinear;
};

// The channel groups --aov-channels takes: R G B A N (N.X N.Y N.Z) Z depth.window
// P (P.X P.Y P.Z) uv (uv.U uv.V).
const std::vector<std::string>& aovChannelNames();

// "none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab".
const std::map<std::string, ExrCompression>& exrCompressionNames();

// Refuses (ImageFileError) a path that does not end in .exr or whose directory is missing
// or not writable.
void checkAovOutputPath(const std::string& path);
void writeAovFile(const std::string& path, const Scene& scene, const Framebuffer& framebuffer,
                  const AovFileOptions& options = {}, const FileMetadata& metadata = {});

}  // namespace ffraster

#endif  // FFRASTER_IO_AOV_FILE_H
