// The vertex-shader path ("evaluate": "vertex_shader") gives the same image as the mesh
// path, bit for bit, for every normal kind and on dense meshes (issue: the whole tutorial).
#include <apps/image_compare.h>
#include <scene/render.h>
#include <scene/scene_file.h>

#include <gtest/gtest.h>

#include <string>

namespace ffraster {
namespace {

Scene sceneWith(const std::string& object_json) {
  return parseScene(R"({"image": {"width": 160, "height": 120},
    "material": {"specular": [0.6, 0.6, 0.6, 1], "shininess": 40},
    "lights": [{"position": [3, -3, 4, 1]}], "object": )" + object_json + "}");
}

void expectPathsIdentical(Scene scene) {
  scene.objects.front().evaluate = Evaluation::kMesh;
  const Rgba8Image mesh = imageFromFramebuffer(renderScene(scene));
  scene.objects.front().evaluate = Evaluation::kVertexShader;
  const Rgba8Image shader = imageFromFramebuffer(renderScene(scene));
  const ImageDifference difference = compareImages(mesh, shader);
  EXPECT_TRUE(difference.identical()) << difference.summary();
  EXPECT_GT(compareImages(mesh, Rgba8Image{mesh.width, mesh.height,
                                           std::vector<std::uint8_t>(mesh.pixels.size(), 0)})
                .differing_pixels,
            1000u)
      << "the scene should show the object";
}

TEST(VertexShaderPath, TbnTorusMatchesMesh) {
  expectPathsIdentical(sceneWith(R"({"bumps": {"u": 8, "v": 24, "normals": "tbn"}})"));
}

TEST(VertexShaderPath, EveryNormalKindMatchesMesh) {
  for (const char* kind : {"base", "tbn", "analytic", "mesh"}) {
    SCOPED_TRACE(kind);
    expectPathsIdentical(sceneWith(std::string(R"({"bumps": {"u": 5, "v": 13, "normals": ")") + kind + "\"}}"));
  }
}

TEST(VertexShaderPath, DenseTorusMatchesMesh) {
  expectPathsIdentical(sceneWith(R"({"segments": [512, 1024], "bumps": {"u": 8, "v": 24}})"));
}

TEST(VertexShaderPath, PlaneMatchesMesh) {
  expectPathsIdentical(sceneWith(R"({"shape": "plane", "segments": [40, 30], "bumps": {"u": 3, "v": 2},
      "transform": [{"scale": [3, 3, 3]}, {"translate": [-0.5, -0.5, 0]}]})"));
}

}  // namespace
}  // namespace ffraster
