// Frame stamps: what an output file records about how it was made, so that a resumed
// sequence (--skip-existing) re-renders exactly the frames that are missing, damaged or
// stale.
//
// Contract: a stamp is "sha256:" followed by the 64 lower-case hex digits of the SHA-256
// (GNU Nettle's, a library small enough to cost nothing at start-up, unlike OpenSSL's
// libcrypto) of a text that names the kind of file and everything its bytes
// depend on:
//   beauty: "ffraster-beauty-v1\n" + sceneToJson(frame scene), and for an .exr beauty
//           "\nexr_beauty=linear|display"
//   AOVs:   "ffraster-aovs-v1\n" + sceneToJson(frame scene) + "\nnormal_space=eye|world
//           depth_background=<float bits, hex> compression=<name> beauty=linear|display"
// where the frame scene is the scene with that frame's camera (the turntable's orbit
// applied), so the camera is part of it. The thread count is not: output never depends on
// it. Every output file carries its stamp under kSceneHashKey (PNG tEXt, EXR string
// attribute). fileHasStamp(path, stamp) is true only when the file decodes completely and
// records exactly that stamp.
#ifndef FFRASTER_APPS_FRAME_STAMP_H
#define FFRASTER_APPS_FRAME_STAMP_H

#include <io/aov_file.h>
#include <io/image_file.h>
#include <scene/scene.h>

#include <string>

namespace ffraster {

inline constexpr const char* kSceneHashKey = "ffraster:scene-hash";

std::string sha256Hex(const std::string& bytes);
std::string beautyStamp(const Scene& frame_scene, const std::string& beauty_path = "",
                        const ImageWriteOptions& options = {});
std::string aovStamp(const Scene& frame_scene, const AovFileOptions& options);
bool fileHasStamp(const std::string& path, const std::string& stamp);

}  // namespace ffraster

#endif  // FFRASTER_APPS_FRAME_STAMP_H
