// What model files define for their look (io/mesh_file.h, scene/mesh.h): vertex colours,
// texture coordinates, materials and their draws, read from assimp-testmodels' files and
// files written here; unusable normals fall back to the faces' with one warning.
#include <io/mesh_file.h>
#include <io/ply_file.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace ffraster {
namespace {

namespace fs = std::filesystem;
const std::string kModels = "/usr/share/assimp/models";

fs::path testDirectory() {
  const fs::path dir = fs::temp_directory_path() / ("ffraster_appearance_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = (testDirectory() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// readMeshFile's stderr (its warnings) while it reads `path`.
std::string warningsOf(const std::string& path, Mesh* mesh = nullptr) {
  testing::internal::CaptureStderr();
  Mesh read = readMeshFile(path);
  if (mesh) *mesh = std::move(read);
  return testing::internal::GetCapturedStderr();
}

// Every index once, in order, in draws of whole triangles.
void expectDrawsCoverTheIndices(const Mesh& mesh, const std::string& what) {
  std::size_t next = 0;
  for (const MeshDraw& draw : mesh.draws) {
    EXPECT_EQ(draw.first_index, next) << what;
    EXPECT_EQ(draw.index_count % 3, 0u) << what;
    EXPECT_GT(draw.index_count, 0u) << what;
    EXPECT_LT(draw.material, int(mesh.materials.size())) << what;
    next += draw.index_count;
  }
  EXPECT_EQ(next, mesh.indices.size()) << what;
}

TEST(ModelAppearance, PlyFloatColoursAreTheFiles) {
  const Mesh mesh = readMeshFile(kModels + "/PLY/float-color.ply");
  ASSERT_EQ(mesh.colors.size(), 3u);
  for (const glm::vec4& c : mesh.colors) EXPECT_EQ(c, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
  EXPECT_TRUE(mesh.texcoords.empty());
  EXPECT_TRUE(mesh.draws.empty());
}

TEST(ModelAppearance, PlyUcharColoursAreOver255AndTexcoordsAsGiven) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float s\nproperty float t\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0 255 0 51 0.25 0.75\n1 0 0 0 128 0 1 0\n0 1 0 1 2 3 0 1\n3 0 1 2\n";
  Mesh mesh;
  const std::string warnings = warningsOf(writeFile("uchar.ply", ply), &mesh);
  EXPECT_EQ(warnings, "");  // colours and texture coordinates are the mesh's now
  ASSERT_EQ(mesh.colors.size(), 3u);
  EXPECT_EQ(mesh.colors[0], glm::vec4(1.0f, 0.0f, 51.0f / 255.0f, 1.0f));
  EXPECT_EQ(mesh.colors[1], glm::vec4(0.0f, 128.0f / 255.0f, 0.0f, 1.0f));
  ASSERT_EQ(mesh.texcoords.size(), 3u);
  EXPECT_EQ(mesh.texcoords[0], glm::vec2(0.25f, 0.75f));
}

TEST(ModelAppearance, PlyNonFiniteColoursAreRefused) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                          "property float red\nproperty float green\nproperty float blue\n"
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0 1 1 1\n1 0 0 nan 0 0\n0 1 0 1 2 3\n3 0 1 2\n";
  const std::string path = writeFile("nan_colour.ply", ply);
  try {
    readMeshFile(path);
    ADD_FAILURE() << "a NaN colour was read";
  } catch (const MeshFileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": vertex 1: a colour is NaN or infinite");
  }
}

TEST(ModelAppearance, ObjVertexColoursFollowEachCorner) {
  const Mesh mesh = readMeshFile(kModels + "/OBJ/cube_with_vertexcolors.obj");
  ASSERT_EQ(mesh.colors.size(), mesh.vertexCount());
  EXPECT_EQ(mesh.colors[0], glm::vec4(0.48627f, 0.43137f, 0.47059f, 1.0f));  // f 1//2 7//2 5//2
  EXPECT_EQ(mesh.colors[1], glm::vec4(0.30588f, 0.03922f, 0.19608f, 1.0f));
  EXPECT_TRUE(mesh.draws.empty());
}

TEST(ModelAppearance, SpiderHasItsMtlMaterialsTexturesAndDraws) {
  Mesh mesh;
  const std::string path = kModels + "/OBJ/spider.obj";
  const std::string warnings = warningsOf(path, &mesh);
  EXPECT_EQ(warnings, "");
  ASSERT_EQ(mesh.texcoords.size(), mesh.vertexCount());
  ASSERT_EQ(mesh.materials.size(), 5u);
  // The same vertices as Assimp's, in the same order, with its texture coordinates (one ulp
  // apart at most: Assimp's fast_atof misrounds some decimals).
  const Mesh assimp = readMeshFileWithAssimp(path);
  ASSERT_EQ(assimp.vertexCount(), mesh.vertexCount());
  ASSERT_EQ(assimp.texcoords.size(), mesh.texcoords.size());
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    for (int k = 0; k < 2; ++k) {
      const float own = mesh.texcoords[v][k], theirs = assimp.texcoords[v][k];
      ASSERT_TRUE(own == theirs || std::nextafter(own, theirs) == theirs) << "vertex " << v;
    }
  }
  // Materials in the order spider.mtl defines them (Brusttex is used by no face).
  const char* const names[] = {"Skin", "Brusttex", "HLeibTex", "BeinTex", "Augentex"};
  const char* const maps[] = {"wal67ar_small.jpg", "wal69ar_small.jpg", "SpiderTex.jpg", "drkwood2.jpg", "engineflare1.jpg"};
  for (std::size_t m = 0; m < 5; ++m) {
    EXPECT_EQ(mesh.materials[m].name, names[m]);
    ASSERT_TRUE(mesh.materials[m].base_color_texture) << names[m];
    EXPECT_EQ(mesh.materials[m].base_color_texture->path, kModels + "/OBJ/" + maps[m]);
    EXPECT_TRUE(fs::exists(mesh.materials[m].base_color_texture->path));
  }
  const Material& skin = mesh.materials[0].material;
  EXPECT_EQ(skin.ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
  EXPECT_EQ(skin.diffuse, glm::vec4(0.827451f, 0.792157f, 0.772549f, 1.0f));
  EXPECT_EQ(skin.specular, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(skin.shininess, 0.0f);
  EXPECT_EQ(mesh.materials[2].material.diffuse, glm::vec4(0.690196f, 0.639216f, 0.615686f, 1.0f));
  expectDrawsCoverTheIndices(mesh, path);
  EXPECT_EQ(mesh.draws.size(), 19u);  // a mesh each usemtl, as Assimp split the file
  EXPECT_EQ(mesh.draws.front().material, 2);  // usemtl HLeibTex
  // The vt of the first corner (f 1/1/1): vt 1.
  const std::string text = fileText(path);
  const std::size_t vt = text.find("\nvt ");
  ASSERT_NE(vt, std::string::npos);
  float s = 0, t = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + vt, "\nvt %f %f", &s, &t), 2);
  EXPECT_EQ(mesh.texcoords[0], glm::vec2(s, t));
}

TEST(ModelAppearance, MtlColoursOpacityShininessAndMapOptions) {
  writeFile("look.mtl",
            "# a library\nnewmtl shiny\nKa 0.1 0.2 0.3\nKd 0.5\nKs 1 1 1\nKe 0 0.25 0\nNs 900\nTr 0.25\n"
            "map_Kd -s 2 2 1 -clamp on sub\\dir\\my image.png\nmap_Bump bump.png\n"
            "newmtl clear\nd 0.5\nTr 0.9\nillum 2\n");
  const std::string obj = "mtllib look.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0 0\nvt 0 1\n"
                          "usemtl shiny\nf 1/1 2/2 3/3\nusemtl clear\nf 2/2 4/1 3/3\nusemtl nowhere\nf 1 2 4\n";
  Mesh mesh;
  const std::string path = writeFile("look.obj", obj);
  const std::string warnings = warningsOf(path, &mesh);
  ASSERT_EQ(mesh.materials.size(), 2u);
  const Material& shiny = mesh.materials[0].material;
  EXPECT_EQ(shiny.ambient, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_EQ(shiny.diffuse, glm::vec4(0.5f, 0.5f, 0.5f, 0.75f));  // 1 - Tr without d
  EXPECT_EQ(shiny.specular, glm::vec4(1.0f));
  EXPECT_EQ(shiny.emission, glm::vec4(0.0f, 0.25f, 0.0f, 1.0f));
  EXPECT_EQ(shiny.shininess, 128.0f);  // GL's largest
  ASSERT_TRUE(mesh.materials[0].base_color_texture);
  EXPECT_EQ(mesh.materials[0].base_color_texture->path, (testDirectory() / "sub/dir/my image.png").string());
  EXPECT_EQ(mesh.materials[1].material.diffuse.a, 0.5f);  // d wins over Tr
  ASSERT_EQ(mesh.draws.size(), 3u);
  EXPECT_EQ(mesh.draws[0].material, 0);
  EXPECT_EQ(mesh.draws[1].material, 1);
  EXPECT_EQ(mesh.draws[2].material, -1);  // unknown: the scene's material
  expectDrawsCoverTheIndices(mesh, path);
  ASSERT_EQ(mesh.texcoords.size(), 9u);
  EXPECT_EQ(mesh.texcoords[3], glm::vec2(1.0f, 0.0f));
  EXPECT_EQ(mesh.texcoords[4], glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(mesh.texcoords[6], glm::vec2(0.0f, 0.0f));  // a corner without a vt index
  EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 1) << warnings;
  EXPECT_NE(warnings.find(path + ": not drawn: "), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("material 'nowhere'"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("map_Kd options"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("MTL map_Bump maps"), std::string::npos) << warnings;
}

TEST(ModelAppearance, MissingMtlIsOneWarningAndTheScenesMaterial) {
  const std::string path = writeFile("lost.obj", "mtllib lost.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  Mesh mesh;
  const std::string warnings = warningsOf(path, &mesh);
  EXPECT_TRUE(mesh.materials.empty());
  EXPECT_TRUE(mesh.draws.empty());
  EXPECT_NE(warnings.find("material library 'lost.mtl' (no such file; the scene's material is drawn)"), std::string::npos)
      << warnings;
  EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 1) << warnings;
}

TEST(ModelAppearance, ObjTextureIndexOutOfRangeIsRefused) {
  const std::string path = writeFile("vt_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
  try {
    readMeshFile(path);
    ADD_FAILURE() << "a vt index out of range was read";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": texture coordinate index 2 of a face is out of range (1 vt)"),
              std::string::npos) << e.what();
  }
}

// Unusable normals: all zero (Wuson.stl's facets) or one not finite. The faces' normals are
// drawn ("mesh"), with one warning naming the file.
TEST(ModelAppearance, UnusableNormalsFallBackWithOneWarning) {
  const std::string wuson = kModels + "/STL/Wuson.stl";
  Mesh mesh;
  std::string warnings = warningsOf(wuson, &mesh);
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_GT(mesh.triangleCount(), 0u);
  EXPECT_EQ(warnings, "ffraster: warning: " + wuson + ": every vertex normal is zero; drawn with normals computed from the faces\n");
  const std::string nan = writeFile("nan_normal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn nan 0 1\nf 1//1 2//2 3//1\n");
  warnings = warningsOf(nan, &mesh);
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_EQ(warnings, "ffraster: warning: " + nan + ": the normal of vertex 1 is NaN or infinite; drawn with normals computed from the faces\n");
  warnings = warningsOf(kModels + "/STL/Spider_binary.stl", &mesh);
  EXPECT_FALSE(mesh.normals.empty());
  EXPECT_EQ(warnings, "");
}

TEST(ModelAppearance, GltfBaseColourTextureByPathAndEmbedded) {
  Mesh mesh = readMeshFile(kModels + "/glTF2/BoxTextured-glTF/BoxTextured.gltf");
  ASSERT_EQ(mesh.materials.size(), 1u);
  ASSERT_TRUE(mesh.materials[0].base_color_texture);
  EXPECT_EQ(mesh.materials[0].base_color_texture->path, kModels + "/glTF2/BoxTextured-glTF/CesiumLogoFlat.png");
  EXPECT_TRUE(mesh.materials[0].base_color_texture->encoded.empty());
  // The file's first TEXCOORD_0 is (6, 0): t is flipped to GL's origin.
  ASSERT_EQ(mesh.texcoords.size(), mesh.vertexCount());
  EXPECT_EQ(mesh.texcoords[0], glm::vec2(6.0f, 1.0f));
  ASSERT_EQ(mesh.draws.size(), 1u);
  EXPECT_EQ(mesh.draws[0].material, 0);
  expectDrawsCoverTheIndices(mesh, "BoxTextured.gltf");
  const std::string png = fileText(kModels + "/glTF2/BoxTextured-glTF/CesiumLogoFlat.png");
  for (const char* file : {"BoxTextured-glTF-Embedded/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb"}) {
    mesh = readMeshFile(kModels + "/glTF2/" + file);
    ASSERT_EQ(mesh.materials.size(), 1u) << file;
    ASSERT_TRUE(mesh.materials[0].base_color_texture) << file;
    const FileTexture& texture = *mesh.materials[0].base_color_texture;
    EXPECT_EQ(texture.path, "") << file;
    EXPECT_EQ(std::string(texture.encoded.begin(), texture.encoded.end()), png) << file;
    EXPECT_EQ(texture.label, kModels + "/glTF2/" + file + ": image 0");
    EXPECT_EQ(texture.mag_filter, 0x2601) << file;  // GL_LINEAR
    EXPECT_EQ(texture.min_filter, 0x2702) << file;  // GL_NEAREST_MIPMAP_LINEAR
    EXPECT_EQ(texture.wrap_s, 0x2901) << file;      // GL_REPEAT
    EXPECT_EQ(texture.wrap_t, 0x2901) << file;
    // metallic 0, roughness 1: a matte surface, no highlight.
    EXPECT_EQ(mesh.materials[0].material.diffuse, glm::vec4(1.0f));
    EXPECT_EQ(mesh.materials[0].material.specular, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    EXPECT_EQ(mesh.materials[0].material.shininess, 0.0f);
  }
}

TEST(ModelAppearance, EngineHasItsThirtyFourMaterials) {
  const std::string path = kModels + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  const Mesh mesh = readMeshFile(path);
  EXPECT_EQ(mesh.materials.size(), 34u);
  EXPECT_EQ(mesh.draws.size(), 115u);  // one a mesh instance of the node walk
  expectDrawsCoverTheIndices(mesh, path);
  std::vector<bool> used(mesh.materials.size());
  for (const MeshDraw& draw : mesh.draws) {
    ASSERT_GE(draw.material, 0);
    used[std::size_t(draw.material)] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), true), 34);
}

// A triangle with COLOR_0, two UV sets, a blended double-sided material with every factor,
// a texture by a percent-encoded uri with its own sampler, a normal map and an extension.
std::string writeColouredTriangle() {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float colors[12] = {1, 0, 0, 1, 0, 1, 0, 0.5f, 0.25f, 0.5f, 0.75f, 1};
  const float uv0[6] = {0, 0, 1, 0.25f, 0.5f, 1};
  const float uv1[6] = {0};
  std::string bin;
  for (const auto& [data, bytes] : {std::pair<const float*, std::size_t>{positions, 36}, {colors, 48}, {uv0, 24}, {uv1, 24}}) {
    bin.append(reinterpret_cast<const char*>(data), bytes);
  }
  writeFile("tri.bin", bin);
  const std::string gltf = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_unlit"],
    "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1, "TEXCOORD_0": 2, "TEXCOORD_1": 3}, "material": 0}]}],
    "materials": [{"name": "painted", "alphaMode": "BLEND", "doubleSided": true, "emissiveFactor": [0.125, 0.25, 0.375], "normalTexture": {"index": 0},
      "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1], "metallicFactor": 1, "roughnessFactor": 0.5,
                               "baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0, "sampler": 0}], "images": [{"uri": "my%20image.png"}],
    "samplers": [{"magFilter": 9728, "minFilter": 9729, "wrapS": 33071, "wrapT": 33648}],
    "buffers": [{"uri": "tri.bin", "byteLength": 132}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 84, "byteLength": 24}, {"buffer": 0, "byteOffset": 108, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"},
                  {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
                  {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC2"}]})";
  return writeFile("tri.gltf", gltf);
}

TEST(ModelAppearance, GltfColoursTexcoordsMaterialAndWhatIsNotDrawn) {
  const std::string path = writeColouredTriangle();
  Mesh mesh;
  const std::string warnings = warningsOf(path, &mesh);
  ASSERT_EQ(mesh.colors.size(), 3u);
  EXPECT_EQ(mesh.colors[1], glm::vec4(0.0f, 1.0f, 0.0f, 0.5f));
  ASSERT_EQ(mesh.texcoords.size(), 3u);
  EXPECT_EQ(mesh.texcoords[1], glm::vec2(1.0f, 0.75f));  // t = 1 - 0.25
  ASSERT_EQ(mesh.materials.size(), 1u);
  const FileMaterial& painted = mesh.materials[0];
  EXPECT_EQ(painted.name, "painted");
  EXPECT_EQ(painted.material.ambient, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(painted.material.diffuse, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(painted.material.specular, glm::vec4(0.25f, 0.125f, 0.5f, 1.0f));  // a metal: its base colour, halved by roughness 0.5
  EXPECT_EQ(painted.material.shininess, 30.0f);  // 2 / 0.5^4 - 2
  EXPECT_EQ(painted.material.emission, glm::vec4(0.125f, 0.25f, 0.375f, 1.0f));
  ASSERT_TRUE(painted.base_color_texture);
  EXPECT_EQ(painted.base_color_texture->path, (testDirectory() / "my image.png").string());
  EXPECT_EQ(painted.base_color_texture->mag_filter, 9728);
  EXPECT_EQ(painted.base_color_texture->min_filter, 9729);
  EXPECT_EQ(painted.base_color_texture->wrap_s, 0x812F);  // GL_CLAMP_TO_EDGE
  EXPECT_EQ(painted.base_color_texture->wrap_t, 0x8370);  // GL_MIRRORED_REPEAT
  ASSERT_EQ(mesh.draws.size(), 1u);
  EXPECT_EQ(mesh.draws[0].material, 0);
  EXPECT_EQ(std::count(warnings.begin(), warnings.end(), '\n'), 1) << warnings;
  for (const char* item : {"not drawn: ", "normal maps", "a second UV set", "extension KHR_materials_unlit",
                           "alphaMode BLEND (drawn opaque)", "doubleSided"}) {
    EXPECT_NE(warnings.find(item), std::string::npos) << item << " in " << warnings;
  }
}

// RGB colours (COLOR_0 a VEC3) are opaque: Assimp 5.2.5 gives them alpha 0.
TEST(ModelAppearance, GltfRgbColoursHaveAlphaOne) {
  std::string gltf = fileText(writeColouredTriangle());
  const std::string vec4 = R"({"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"})";
  const std::size_t at = gltf.find(vec4);
  ASSERT_NE(at, std::string::npos);
  gltf.replace(at, vec4.size(), R"({"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"})");
  testing::internal::CaptureStderr();
  const Mesh mesh = readMeshFile(writeFile("rgb.gltf", gltf));
  testing::internal::GetCapturedStderr();
  ASSERT_EQ(mesh.colors.size(), 3u);
  // The view's floats read three at a time: 1 0 0 | 1 0 1 | 0 0.5 0.25.
  EXPECT_EQ(mesh.colors[0], glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(mesh.colors[1], glm::vec4(1.0f, 0.0f, 1.0f, 1.0f));
  EXPECT_EQ(mesh.colors[2], glm::vec4(0.0f, 0.5f, 0.25f, 1.0f));
}

TEST(ModelAppearance, NonFiniteMaterialsAreRefused) {
  writeFile("nan.mtl", "newmtl a\nKd 1 nan 0\n");
  const std::string obj = writeFile("nan_material.obj", "mtllib nan.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  std::string gltf = fileText(writeColouredTriangle());
  const std::string factor = "\"baseColorFactor\": [0.5, 0.25, 1, 1]";
  ASSERT_NE(gltf.find(factor), std::string::npos);
  gltf.replace(gltf.find(factor), factor.size(), "\"baseColorFactor\": [1e39, 0.25, 1, 1]");
  const std::string huge = writeFile("huge_factor.gltf", gltf);
  const std::pair<std::string, std::string> cases[] = {
      {obj, obj + ": material library " + (testDirectory() / "nan.mtl").string() + ", line 2: 'nan' is not a finite number"},
      {huge, huge + ": materials[0]: a factor is too large for a float"}};
  for (const auto& [path, message] : cases) {
    try {
      readMeshFile(path);
      ADD_FAILURE() << path << " was read";
    } catch (const MeshFileError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

// A .glb whose buffer (its BIN chunk) is declared longer than the chunk: the image's buffer
// view would be read from past the end of the file. Refused before Assimp reads it.
TEST(ModelAppearance, GlbImageOutsideTheFileIsRefused) {
  std::string glb = fileText(kModels + "/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  // Digits for digits: the JSON chunk keeps its length.
  const std::pair<std::string, std::string> edits[] = {
      {"\"buffers\":[{\"byteLength\":3273}]", "\"buffers\":[{\"byteLength\":9273}]"},
      {"\"byteOffset\":840,\"byteLength\":2433", "\"byteOffset\":840,\"byteLength\":8433"}};
  for (const auto& [from, to] : edits) {
    const std::size_t at = glb.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    glb.replace(at, from.size(), to);
  }
  const std::string path = writeFile("outside.glb", glb);
  try {
    readMeshFile(path);
    ADD_FAILURE() << "an image outside the file was read";
  } catch (const MeshFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": buffers[0] is 9273 bytes, the GLB file's BIN chunk 3276: its buffer views would lie outside the file");
  }
}

// --export-mesh writes texture coordinates and colours; both readers give them back bit for bit.
TEST(ModelAppearance, ExportedTexcoordsAndColoursRoundTrip) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  mesh.normals = {{0, 0, 1}, {0, 0.6f, 0.8f}, {0, 0, 1}};
  mesh.uvs = {{0, 0}, {1, 0}, {0, 1}};
  mesh.texcoords = {{0.1f, 0.2f}, {-3.5f, 1e-7f}, {1, 1}};
  mesh.colors = {{1, 0, 0, 1}, {0.3f, 0.6f, 0.9f, 0.25f}, {2, -1, 0, 1}};
  mesh.indices = {0, 1, 2};
  const std::string path = (testDirectory() / "export.ply").string();
  writePly(path, mesh);
  for (const Mesh& back : {readPly(path), readMeshFile(path)}) {
    EXPECT_EQ(back.positions, mesh.positions);
    EXPECT_EQ(back.normals, mesh.normals);
    EXPECT_EQ(back.texcoords, mesh.texcoords);
    EXPECT_EQ(back.colors, mesh.colors);
    EXPECT_EQ(back.indices, mesh.indices);
  }
  const std::string text = fileText(path);
  EXPECT_NE(text.find("property float u\nproperty float v\nproperty float s\nproperty float t\nproperty float red\n"
                      "property float green\nproperty float blue\nproperty float alpha\nelement face 1\n"),
            std::string::npos);
  mesh.texcoords.clear();
  mesh.colors.clear();
  writePly(path, mesh);
  const Mesh plain = readPly(path);
  EXPECT_TRUE(plain.texcoords.empty());
  EXPECT_TRUE(plain.colors.empty());
  EXPECT_EQ(plain.uvs, mesh.uvs);
}

TEST(ModelAppearance, ColoursAndTexcoordsCountAgainstTheMemoryLimit) {
  EXPECT_EQ(meshArrayBytes(10, true, 2, true, true), 10u * (12 + 12 + 16 + 8) + 2u * 12);
  const std::string path = kModels + "/PLY/float-color.ply";
  const std::uint64_t needed = meshArrayBytes(3, false, 1, true, false);
  EXPECT_NO_THROW(readMeshFile(path, std::max<std::uint64_t>(needed, fs::file_size(path))));
  const std::string big = writeFile("colours.obj", [] {
    std::string obj;
    for (int i = 0; i < 300; ++i) obj += "v 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf -3 -2 -1\n";
    return obj;
  }());
  const std::uint64_t obj_bytes = meshArrayBytes(900, false, 300, true, false);
  EXPECT_NO_THROW(readMeshFile(big, obj_bytes));
  EXPECT_THROW(readMeshFile(big, obj_bytes - 1), MeshFileError);
}

}  // namespace
}  // namespace ffraster
