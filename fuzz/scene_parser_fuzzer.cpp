// libFuzzer target: the scene parser (scene/scene_file.h) on arbitrary bytes.
//
// Contract: for every input, parseScene either returns a Scene or throws SceneError; any
// other exception, crash, hang or sanitizer report is a bug. When it returns a Scene, the
// canonical writer must round-trip it: parseScene(sceneToJson(s)) is accepted and writes
// back the very same text (sceneToJson is canonical, so equal text means an equal Scene).
#include <scene/scene_file.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

void checkRoundTrip(const ffraster::Scene& scene) {
  const std::string canonical = ffraster::sceneToJson(scene);
  std::string again;
  try {
    again = ffraster::sceneToJson(ffraster::parseScene(canonical));
  } catch (const ffraster::SceneError& e) {
    std::fprintf(stderr, "round trip refused: %s\ncanonical: %s\n", e.what(), canonical.c_str());
    std::abort();
  }
  if (again != canonical) {
    std::fprintf(stderr, "round trip changed the scene\nfirst:  %s\nsecond: %s\n",
                 canonical.c_str(), again.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    checkRoundTrip(ffraster::parseScene(text));
  } catch (const ffraster::SceneError&) {
    // A clean refusal is the expected outcome for most inputs.
  }
  return 0;
}
