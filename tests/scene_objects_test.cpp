// Scenes of several objects (scene/scene.h, scene_file.h, render.h): parsing, defaults,
// errors with JSON paths, the canonical round trip and the world-space export.
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <tests/scene_error_messages.h>

#include <gtest/gtest.h>

#include <string>

namespace ffraster {
namespace {

TEST(SceneObjects, NamesAndMaterialsDefault) {
  const Scene scene = parseScene(R"({"material": {"diffuse": [1, 0, 0, 1]},
    "objects": [{}, {"shape": "plane", "name": "floor", "material": {"diffuse": [0, 1, 0, 1]}},
                {"shape": "mesh", "file": "m.ply", "normals": "mesh"}]})");
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[0].name, "object0");
  EXPECT_EQ(scene.objects[1].name, "floor");
  EXPECT_EQ(scene.objects[2].name, "object2");
  EXPECT_EQ(scene.objects[0].material.diffuse, glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(scene.objects[0].back_material.diffuse, glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(scene.objects[1].material.diffuse, glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(scene.objects[1].back_material.diffuse, glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(scene.objects[2].shape, Shape::kMesh);
  EXPECT_EQ(scene.objects[2].normals, MeshNormals::kMesh);
  const Scene back = parseScene(sceneToJson(scene));
  EXPECT_EQ(sceneToJson(back), sceneToJson(scene));
  EXPECT_EQ(back.objects[1].name, "floor");
  EXPECT_EQ(back.objects[2].file, "m.ply");
}

TEST(SceneObjects, ErrorsNameTheJsonPath) {
  EXPECT_EQ(sceneErrorOf(R"({"object": {}, "objects": [{}]})"),
            R"(objects: a scene has either "object" or "objects", never both)");
  EXPECT_EQ(sceneErrorOf(R"({"objects": []})"), "objects: expected an array of 1 to 4096 objects, got 0");
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{}, {"shape": "mesh", "file": "a.ply", "segments": [3, 3]}]})"),
            "objects[1].segments: only a torus or a plane has this field, not a mesh");
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{"shape": "mesh", "file": "a.ply", "bumps": {}}]})"),
            "objects[0].bumps: only a torus or a plane has this field, not a mesh");
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{"shape": "mesh", "file": "a.ply", "evaluate": "mesh"}]})"),
            "objects[0].evaluate: only a torus or a plane has this field, not a mesh");
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{"shape": "mesh"}]})"),
            R"(objects[0]: a mesh needs "file", the path of its model file)");
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{"file": "a.ply"}]})"), "objects[0].file: only a mesh has this field, not a torus");
  EXPECT_EQ(sceneErrorOf(R"({"object": {"material": {}}})").rfind("object.material: ", 0), 0u);
  EXPECT_EQ(sceneErrorOf(R"({"objects": [{"shape": "mesh", "file": "a.ply", "normals": "tbn"}]})"),
            R"(objects[0].normals: "tbn" is not "file" or "mesh")");
}

TEST(SceneObjects, OldObjectIsTheSameAsAOneObjectList) {
  const std::string torus = R"("shape": "torus", "segments": [8, 12], "transform": [{"rotate": [30, 1, 0, 0]}])";
  const Scene a = parseScene("{\"object\": {" + torus + "}}");
  const Scene b = parseScene("{\"objects\": [{" + torus + "}]}");
  EXPECT_EQ(sceneToJson(a), sceneToJson(b));
  EXPECT_EQ(renderScene(a).color(), renderScene(b).color());
}

TEST(SceneObjects, WorldGeometryAppliesEachTransform) {
  const Scene scene = parseScene(R"({"objects": [
    {"shape": "plane", "segments": [1, 1]},
    {"shape": "plane", "segments": [1, 1], "transform": [{"translate": [10, 0, 0]}, {"scale": [2, 2, 2]}]}]})");
  const PreparedScene prepared(scene);
  const Mesh world = prepared.worldGeometry();
  const Mesh plane = buildMesh(scene.objects[0]);
  ASSERT_EQ(world.vertexCount(), 2 * plane.vertexCount());
  ASSERT_EQ(world.triangleCount(), 2 * plane.triangleCount());
  for (std::size_t v = 0; v < plane.vertexCount(); ++v) {
    EXPECT_EQ(world.positions[v], plane.positions[v]);  // identity: the same floats
    EXPECT_EQ(world.positions[plane.vertexCount() + v], glm::vec3(10, 0, 0) + 2.0f * plane.positions[v]);
    EXPECT_EQ(world.normals[plane.vertexCount() + v], glm::vec3(0, 0, 1));
  }
  for (std::size_t i = 0; i < plane.indices.size(); ++i) {
    EXPECT_EQ(world.indices[plane.indices.size() + i], plane.indices[i] + plane.vertexCount());
  }
}

}  // namespace
}  // namespace ffraster
