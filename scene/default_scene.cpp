// Default scene: see default_scene.h for the contract.
#include <scene/default_scene.h>

#include <scene/default_scene_json.h>
#include <scene/scene_file.h>

namespace ffraster {

const std::string& defaultSceneJson() {
  static const std::string text(kDefaultSceneJson);
  return text;
}

Scene defaultScene() { return parseScene(defaultSceneJson()); }

}  // namespace ffraster
