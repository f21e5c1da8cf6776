// Scene files: reading and writing the JSON scene format (docs/scene-format.md, version 1).
//
// Contract: parseScene accepts exactly the documented format and nothing else. Every field the
// text leaves out takes the format's default; every unknown key, duplicate key, wrong type,
// wrong length or out-of-range value throws SceneError, whose what() starts with the JSON path
// of the offending value, e.g. `lights[2].spot_cutoff: 95 is not in [0, 90] and not 180`.
// Errors about the text as a whole (empty, not JSON, too deeply nested, not an object) start
// with `scene:` (a syntax error gives the byte, counting from 1, at which it was found, then
// line and column); errors about a file start with its path. A Scene returned by parseScene is
// always one the renderer can draw.
//
// sceneToJson writes every field of a Scene as canonical (compact, fixed key order) JSON, with
// each float written in the fewest digits that read back to the same float, so that
// parseScene(sceneToJson(s)) equals s for every valid s. A Scene that parseScene would refuse
// is written as it is (non-finite floats become null), and reading it back reports the error.
#ifndef FFRASTER_SCENE_SCENE_FILE_H
#define FFRASTER_SCENE_SCENE_FILE_H

#include <scene/scene.h>

#include <stdexcept>
#include <string>

namespace ffraster {

// A scene text or file that does not follow the format, or a file that cannot be read.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Maximum nesting of JSON arrays and objects accepted; the format itself needs 4 levels.
inline constexpr int kMaxSceneJsonDepth = 64;

// How a scene text is read. fit_camera: as if the camera said "fit": true when it has no
// `fit` of its own (the command line's --fit).
struct SceneReadOptions {
  bool fit_camera = false;
};

// Parses a scene from JSON text. Throws SceneError.
Scene parseScene(const std::string& json_text, const SceneReadOptions& options = {});

// Reads and parses a scene file. Throws SceneError when the file is missing, is a directory,
// cannot be read, is larger than 64 MiB, is empty, or does not follow the format.
Scene loadSceneFile(const std::string& path, const SceneReadOptions& options = {});

// Writes every field of the scene as canonical JSON; see the contract above.
std::string sceneToJson(const Scene& scene);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_SCENE_FILE_H
