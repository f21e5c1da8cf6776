// Mesh files (io/mesh_file.h): the floats drawn are the file's floats, bit for bit, faces in
// file order; every kind of bad file is refused with a message naming the file and the
// problem. The battery uses Debian's assimp-testmodels (/usr/share/assimp/models; tools/
// setup.sh installs it) and files written here.
#include <io/mesh_file.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;
const std::string kModels = "/usr/share/assimp/models";

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("ffraster_mesh_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Decimal values that are not exact in binary, a negative zero and values written with an
// exponent. Assimp's ASCII number reader (fast_atof) is not correctly rounded for every
// decimal: AsciiNumbersAssimpRoundsDifferently pins the known cases, which these avoid.
const char* const kValues[] = {"0.1", "-0.3333333", "1e-3", "123456.789", "-0", "0.7071068",
                               "1e10", "-0.375", "2.5e-5", "0.30000001", "7", "-1.5"};

float decimal(const char* text) { return std::strtof(text, nullptr); }

TEST(MeshFile, AsciiPlyFloatsAreTheFilesBitForBit) {
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 4; ++v) {
    for (int k = 0; k < 6; ++k) ply += std::string(kValues[(v * 6 + k) % 12]) + (k < 5 ? " " : "\n");
  }
  ply += "3 0 1 2\n3 2 3 0\n";
  const Mesh mesh = readMeshFile(writeFile("exact.ply", ply));
  ASSERT_EQ(mesh.indices.size(), 6u);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  // Whatever Assimp does with shared vertices, corner c of triangle t is file vertex face[t][c].
  const int faces[2][3] = {{0, 1, 2}, {2, 3, 0}};
  for (int t = 0; t < 2; ++t) {
    for (int c = 0; c < 3; ++c) {
      const int v = faces[t][c];
      const glm::vec3 p = mesh.positions[mesh.indices[3 * t + c]];
      const glm::vec3 n = mesh.normals[mesh.indices[3 * t + c]];
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(sameBits(p[k], decimal(kValues[(v * 6 + k) % 12]))) << t << " " << c << " " << k;
        EXPECT_TRUE(sameBits(n[k], decimal(kValues[(v * 6 + 3 + k) % 12]))) << t << " " << c << " " << k;
      }
    }
  }
}

TEST(MeshFile, ObjQuadsAreTriangulatedInFileOrderWithTheFilesFloats) {
  std::string obj = "# two quads\n";
  for (int v = 0; v < 6; ++v) {
    obj += std::string("v ") + kValues[(3 * v) % 12] + " " + kValues[(3 * v + 1) % 12] + " " + kValues[(3 * v + 2) % 12] + "\n";
  }
  obj += "f 1 2 3 4\nf 3 4 5 6\n";
  const Mesh mesh = readMeshFile(writeFile("quads.obj", obj));
  ASSERT_EQ(mesh.triangleCount(), 4u);
  EXPECT_TRUE(mesh.normals.empty());  // the file has none; none are generated
  // Each triangle's corners come from its own quad, first quad first.
  for (std::size_t t = 0; t < 4; ++t) {
    const int quad_first = t < 2 ? 0 : 2;
    for (int c = 0; c < 3; ++c) {
      const glm::vec3 p = mesh.positions[mesh.indices[3 * t + c]];
      bool found = false;
      for (int v = quad_first; v < quad_first + 4; ++v) {
        bool same = true;
        for (int k = 0; k < 3; ++k) same = same && sameBits(p[k], decimal(kValues[(3 * v + k) % 12]));
        found = found || same;
      }
      EXPECT_TRUE(found) << "triangle " << t << " corner " << c;
    }
  }
}

// Known limit, documented in docs/scene-format.md: through Assimp an ASCII file's decimal
// may come out one ulp away from the correctly rounded float (strtof). Binary PLY, STL and
// glTF carry the float bits themselves and are exact. Should Assimp start rounding
// correctly, this test fails and the documentation can say so.
TEST(MeshFile, AsciiNumbersAssimpRoundsDifferently) {
  const char* const off[] = {"-2.75e-3", "3.4028235e38", "1.17549435e-38"};
  std::string obj;
  for (const char* value : off) obj += std::string("v ") + value + " 0 0\n";
  obj += "f 1 2 3\n";
  const Mesh mesh = readMeshFile(writeFile("rounding.obj", obj));
  ASSERT_EQ(mesh.triangleCount(), 1u);
  for (int c = 0; c < 3; ++c) {
    const float read = mesh.positions[mesh.indices[c]].x, exact = decimal(off[c]);
    EXPECT_FALSE(sameBits(read, exact)) << off[c];
    EXPECT_TRUE(sameBits(std::nextafter(exact, read), read)) << off[c] << ": more than one ulp";
  }
}

TEST(MeshFile, BinaryPlyIsReadBitForBit) {
  const float xyz[4][3] = {{0.1f, -2.5e-7f, 3.0f}, {1e30f, 0.3f, -0.0f}, {5.0f, 6.0f, 7.0f}, {1e-40f, 2.0f, 0.5f}};
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 2\n"
                    "property list uchar uint vertex_indices\nend_header\n";
  ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const unsigned faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& face : faces) {
    ply.push_back(char(3));
    ply.append(reinterpret_cast<const char*>(face), sizeof face);
  }
  const Mesh mesh = readMeshFile(writeFile("exact_binary.ply", ply));
  ASSERT_EQ(mesh.triangleCount(), 2u);
  for (int t = 0; t < 2; ++t) {
    for (int c = 0; c < 3; ++c) {
      const glm::vec3 p = mesh.positions[mesh.indices[3 * t + c]];
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(p[k], xyz[faces[t][c]][k])) << t << c << k;
    }
  }
}

TEST(MeshFile, RealModelsLoad) {
  for (const char* file : {"PLY/Wuson.ply", "OBJ/spider.obj", "STL/Spider_binary.stl", "PLY/cube_binary.ply",
                           "glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
    const Mesh mesh = readMeshFile(kModels + "/" + file);
    EXPECT_GT(mesh.triangleCount(), 0u) << file;
    for (std::uint32_t index : mesh.indices) ASSERT_LT(index, mesh.vertexCount()) << file;
  }
}

struct BadFile {
  std::string path;
  std::string says;  // a part of the message
};

std::vector<BadFile> badFiles() {
  return {
      {kModels + "/no/such/file.ply", "no such mesh file"},
      {kModels + "/PLY", "is a directory"},
      {kModels + "/invalid/empty.3ds", "is not a mesh file this tool reads"},
      {kModels + "/invalid/empty.ply", "empty"},
      {kModels + "/invalid/empty.obj", ""},
      {kModels + "/invalid/malformed.obj", ""},
      {kModels + "/PLY/pond.0.ply", ""},
      {kModels + "/PLY/points.ply", ""},
      {kModels + "/OBJ/point_cloud.obj", ""},
      {kModels + "/OBJ/testline.obj", "only points or lines"},
      {kModels + "/OBJ/testpoints.obj", ""},
      {kModels + "/glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", ""},
      {kModels + "/glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", ""},
      {kModels + "/glTF2/MissingBin/BoxTextured.gltf", ""},
      {writeFile("zero.stl", ""), "empty"},
      {writeFile("text.ply", "this is not a PLY file at all\n"), ""},
      {writeFile("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), "NaN or infinite"},
      {writeFile("inf.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"), ""},
      {writeFile("range.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), ""},
      {writeFile("nofaces.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n"), ""},
  };
}

TEST(MeshFile, BadFilesAreRefusedNamingTheFile) {
  for (const BadFile& bad : badFiles()) {
    try {
      const Mesh mesh = readMeshFile(bad.path);
      ADD_FAILURE() << bad.path << " was read: " << mesh.triangleCount() << " triangles";
    } catch (const MeshFileError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(bad.path + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(bad.says), std::string::npos) << message;
      std::cout << "[ refused  ] " << message << "\n";
    }
  }
}

TEST(MeshFile, ArraysOverTheMemoryLimitAreRefusedBeforeAllocating) {
  const std::string path = kModels + "/STL/Spider_binary.stl";  // 50 file bytes a triangle, 84 in arrays
  const Mesh mesh = readMeshFile(path);
  const std::uint64_t needed = meshArrayBytes(mesh.vertexCount(), !mesh.normals.empty(), mesh.triangleCount());
  ASSERT_LT(fs::file_size(path), needed - 1);
  EXPECT_NO_THROW(readMeshFile(path, needed));
  try {
    readMeshFile(path, needed - 1);
    ADD_FAILURE() << "read within a too small limit";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find(" triangles and "), std::string::npos) << e.what();
  }
}

TEST(MeshFile, MoreThanTheMemoryLimitIsRefusedBeforeAllocating) {
  const std::string path = kModels + "/PLY/Wuson.ply";
  const Mesh mesh = readMeshFile(path);
  const std::uint64_t needed = meshArrayBytes(mesh.vertexCount(), !mesh.normals.empty(), mesh.triangleCount());
  const std::uint64_t file_bytes = fs::file_size(path);
  // The file itself (ASCII, larger than its arrays) is checked first, then the arrays.
  ASSERT_GT(file_bytes, needed);
  EXPECT_NO_THROW(readMeshFile(kModels + "/PLY/cube_binary.ply", 4096));
  try {
    readMeshFile(path, file_bytes - 1);
    ADD_FAILURE() << "read within a too small limit";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the memory limit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ffraster
