// Default scene: the tutorial's final image, a bumpy torus with the tutorial's TBN
// normals, rendered when the command line names no scene file.
//
// Contract: the text is reference/default_scene.json, embedded at build time.
#ifndef FFRASTER_SCENE_DEFAULT_SCENE_H
#define FFRASTER_SCENE_DEFAULT_SCENE_H

#include <scene/scene.h>

#include <string>

namespace ffraster {

const std::string& defaultSceneJson();
Scene defaultScene();

}  // namespace ffraster

#endif  // FFRASTER_SCENE_DEFAULT_SCENE_H
