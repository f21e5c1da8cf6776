// Renders a scene file with the installed ffraster library: the README's few lines.
#include <io/image_file.h>
#include <scene/render.h>
#include <scene/scene_file.h>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const ffraster::Scene scene = ffraster::loadSceneFile(argv[1]);
  ffraster::writeImage(argv[2], ffraster::renderScene(scene));
  return 0;
}
