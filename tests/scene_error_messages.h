// Test utility: the message a scene parse or load refuses with, for the tests that pin the
// exact error text (tests/scene_file_test.cpp, scene_objects_test.cpp, camera_frustum_test.cpp).
//
// Contract: sceneErrorOf(text) is the what() of the SceneError parseScene(text) throws, and
// sceneFileErrorOf(path) the same for loadSceneFile(path); each returns "(no error)" when the
// input is accepted, so a comparison with the expected message fails then too. Any other
// exception escapes and fails the test.
#ifndef FFRASTER_TESTS_SCENE_ERROR_MESSAGES_H
#define FFRASTER_TESTS_SCENE_ERROR_MESSAGES_H

#include <scene/scene_file.h>

#include <string>

namespace ffraster {

template <typename Load>
std::string sceneErrorFrom(Load&& load) {
  try {
    load();
  } catch (const SceneError& error) {
    return error.what();
  }
  return "(no error)";
}

inline std::string sceneErrorOf(const std::string& text) {
  return sceneErrorFrom([&] { parseScene(text); });
}

inline std::string sceneFileErrorOf(const std::string& path) {
  return sceneErrorFrom([&] { loadSceneFile(path); });
}

}  // namespace ffraster

#endif  // FFRASTER_TESTS_SCENE_ERROR_MESSAGES_H
