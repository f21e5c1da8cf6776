// Mesh files (io/mesh_file.h): the floats drawn are the file's floats, bit for bit, faces in
// file order; every kind of bad file is refused with a message naming the file and the
// problem. The battery uses Debian's assimp-testmodels (/usr/share/assimp/models; tools/
// setup.sh installs it) and files written here.
#include <io/mesh_file.h>
#include <io/ply_file.h>
#include <io/stl_reader.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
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

std::string readFileHead(const std::string& path) {
  std::string head(256, '\0');
  std::ifstream(path, std::ios::binary).read(&head[0], std::streamsize(head.size()));
  return head;
}

// Decimal values that are not exact in binary, a negative zero and values written with an
// exponent.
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

// Decimals Assimp's fast_atof rounds one ulp away from strtof: the project's PLY, OBJ and
// ASCII STL readers give strtof's float.
const char* const kAssimpMisrounds[] = {"-2.75e-3", "3.4028235e38", "1.17549435e-38"};

TEST(MeshFile, AsciiPlyDecimalsAreCorrectlyRounded) {
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (const char* value : kAssimpMisrounds) ply += std::string(value) + " 0 0\n";
  ply += "3 0 1 2\n";
  const Mesh mesh = readMeshFile(writeFile("rounding.ply", ply));
  ASSERT_EQ(mesh.vertexCount(), 3u);
  for (int v = 0; v < 3; ++v) EXPECT_TRUE(sameBits(mesh.positions[v].x, decimal(kAssimpMisrounds[v]))) << kAssimpMisrounds[v];
}

TEST(MeshFile, AsciiObjDecimalsAreCorrectlyRounded) {
  std::string obj;
  for (const char* value : kAssimpMisrounds) obj += std::string("v ") + value + " 0 0\nvn 0 " + value + " 1\n";
  obj += "f 1//1 2//2 3//3\n";
  const Mesh mesh = readMeshFile(writeFile("rounding.obj", obj));
  ASSERT_EQ(mesh.triangleCount(), 1u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(sameBits(mesh.positions[mesh.indices[c]].x, decimal(kAssimpMisrounds[c]))) << kAssimpMisrounds[c];
    EXPECT_TRUE(sameBits(mesh.normals[mesh.indices[c]].y, decimal(kAssimpMisrounds[c]))) << kAssimpMisrounds[c];
  }
}

// A mesh of random floats (subnormals, negative zeros, large values) and random triangles.
Mesh randomMesh(unsigned seed, int vertices, int triangles) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> any_bits(0, 0xffffffffu);
  Mesh mesh;
  const auto randomFloat = [&] {
    for (;;) {
      const std::uint32_t b = any_bits(rng);
      float f;
      std::memcpy(&f, &b, sizeof f);
      if (std::isfinite(f)) return f;
    }
  };
  for (int v = 0; v < vertices; ++v) {
    mesh.positions.emplace_back(randomFloat(), randomFloat(), randomFloat());
    mesh.normals.emplace_back(randomFloat(), randomFloat(), randomFloat());
    mesh.uvs.emplace_back(randomFloat(), randomFloat());
  }
  std::uniform_int_distribution<std::uint32_t> index(0, std::uint32_t(vertices - 1));
  for (int i = 0; i < 3 * triangles; ++i) mesh.indices.push_back(index(rng));
  return mesh;
}

void expectSameMesh(const Mesh& read, const Mesh& written, const std::string& what) {
  ASSERT_EQ(read.vertexCount(), written.vertexCount()) << what;
  ASSERT_EQ(read.normals.size(), written.normals.size()) << what;
  EXPECT_EQ(read.indices, written.indices) << what;
  for (std::size_t v = 0; v < read.vertexCount(); ++v) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(sameBits(read.positions[v][k], written.positions[v][k])) << what << " vertex " << v;
      ASSERT_TRUE(sameBits(read.normals[v][k], written.normals[v][k])) << what << " normal " << v;
    }
  }
}

TEST(MeshFile, BinaryPlyRoundTripsThroughTheExportWriter) {
  const Mesh mesh = randomMesh(1, 500, 800);
  const std::string path = writeFile("export.ply", "");
  writePly(path, mesh);  // binary little endian, with u v the reader warns about
  expectSameMesh(readMeshFile(path), mesh, "little endian");
}

// The same mesh as ASCII (9 significant digits give back every float) and as big endian.
TEST(MeshFile, AsciiAndBigEndianPlyRoundTrip) {
  const Mesh mesh = randomMesh(2, 300, 400);
  const std::string header = "element vertex 300\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float nx\nproperty float ny\nproperty float nz\nelement face 400\n"
                             "property list uchar uint vertex_indices\nend_header\n";
  std::string ascii = "ply\nformat ascii 1.0\ncomment random floats\nobj_info none\n" + header;
  std::string big = "ply\nformat binary_big_endian 1.0\n" + header;
  const auto appendBig = [&big](const void* value) {
    const char* bytes = static_cast<const char*>(value);
    for (int b = 3; b >= 0; --b) big.push_back(bytes[b]);
  };
  char number[32];
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    for (const glm::vec3* values : {&mesh.positions[v], &mesh.normals[v]}) {
      for (int k = 0; k < 3; ++k) {
        std::snprintf(number, sizeof number, "%.9g ", double((*values)[k]));
        ascii += number;
        appendBig(&(*values)[k]);
      }
    }
    ascii += "\r\n";
  }
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    ascii += "3";
    big.push_back(char(3));
    for (int c = 0; c < 3; ++c) {
      ascii += " " + std::to_string(mesh.indices[3 * t + c]);
      appendBig(&mesh.indices[3 * t + c]);
    }
    ascii += "\n";
  }
  expectSameMesh(readMeshFile(writeFile("random_ascii.ply", ascii)), mesh, "ascii");
  expectSameMesh(readMeshFile(writeFile("random_big.ply", big)), mesh, "big endian");
}

bool isAsciiFile(const std::string& path) {
  if (fs::path(path).extension() == ".obj") return true;
  const std::string head = readFileHead(path);
  if (head.rfind("ply", 0) == 0) return head.find("format ascii") != std::string::npos;
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return !isBinaryStl(bytes);
}

// The project's own readers against Assimp's import (what every PLY, OBJ and STL file went
// through before) on every such file of assimp-testmodels both accept: the same
// vertices in the same order, the same triangles (Assimp's triangulation of quads and
// polygons, with its NGON encoding's rotations), the same normals; floats bit for bit in
// binary files, and in ASCII files either the same or one ulp apart where fast_atof
// misrounded (AsciiPlyDecimalsAreCorrectlyRounded and io/decimal_number_test.cpp show which
// one is right). Binary STL is read by Assimp either way.
TEST(MeshFile, OwnReadersGiveAssimpsMeshes) {
  int compared = 0;
  std::vector<fs::path> files;
  for (const char* dir : {"/PLY", "/OBJ", "/STL"}) {
    for (const auto& entry : fs::directory_iterator(kModels + dir)) files.push_back(entry.path());
  }
  for (const fs::path& file : files) {
    const std::string path = file.string();
    std::string extension = file.extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (extension != ".ply" && extension != ".obj" && extension != ".stl") continue;
    Mesh own, assimp;
    bool own_ok = true, assimp_ok = true;
    try { own = readMeshFile(path); } catch (const MeshFileError&) { own_ok = false; }
    try { assimp = readMeshFileWithAssimp(path); } catch (const MeshFileError&) { assimp_ok = false; }
    EXPECT_EQ(own_ok, assimp_ok) << path << ": accepted by one reader only";
    if (!own_ok || !assimp_ok) continue;
    ++compared;
    const bool ascii = isAsciiFile(path);
    ASSERT_EQ(own.vertexCount(), assimp.vertexCount()) << path;
    ASSERT_EQ(own.normals.size(), assimp.normals.size()) << path;
    EXPECT_EQ(own.indices, assimp.indices) << path;
    int one_ulp = 0;
    for (std::size_t v = 0; v < own.vertexCount(); ++v) {
      for (int k = 0; k < 3; ++k) {
        const float pairs[2][2] = {{own.positions[v][k], assimp.positions[v][k]},
                                   {own.normals.empty() ? 0.f : own.normals[v][k], assimp.normals.empty() ? 0.f : assimp.normals[v][k]}};
        for (const auto& pair : pairs) {
          if (sameBits(pair[0], pair[1])) continue;
          ASSERT_TRUE(ascii && sameBits(std::nextafter(pair[0], pair[1]), pair[1])) << path << " vertex " << v;
          ++one_ulp;
        }
      }
    }
    std::cout << "[ same     ] " << path << ": " << own.vertexCount() << " vertices, " << own.triangleCount()
              << " triangles, " << one_ulp << " floats one ulp from Assimp's\n";
  }
  EXPECT_GE(compared, 30);
}

TEST(MeshFile, AsciiStlDecimalsAreCorrectlyRounded) {
  std::string stl = "solid rounding\n";
  for (const char* value : kAssimpMisrounds) {
    stl += std::string("facet normal ") + value + " 0 1\nouter loop\n";
    for (int c = 0; c < 3; ++c) stl += std::string("vertex ") + value + " " + std::to_string(c) + " 0\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid rounding\n";
  const Mesh mesh = readMeshFile(writeFile("rounding.stl", stl));
  ASSERT_EQ(mesh.vertexCount(), 9u);
  for (int v = 0; v < 9; ++v) {
    EXPECT_TRUE(sameBits(mesh.positions[v].x, decimal(kAssimpMisrounds[v / 3]))) << v;
    EXPECT_TRUE(sameBits(mesh.normals[v].x, decimal(kAssimpMisrounds[v / 3]))) << v;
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
      {kModels + "/PLY/pond.0.ply", "is the file truncated?"},  // 69 bytes short of its 70051 vertices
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
      // The fuzzer's first find in the PLY reader: a header ending the file, no '\n' after it.
      {writeFile("header_only.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header"), "has no faces"},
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

// An OBJ's arrays hold a vertex a face corner: 100000 corners in 200 kB of points need 1.2 MB.
TEST(MeshFile, ObjCornersOverTheMemoryLimitAreRefusedBeforeAllocating) {
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\np";
  for (int i = 0; i < 100000; ++i) obj += " 1";
  const std::string path = writeFile("corners.obj", obj + "\n");
  EXPECT_EQ(readMeshFile(path, 2000000).vertexCount(), 100003u);
  try {
    readMeshFile(path, 1000000);
    ADD_FAILURE() << "read within a too small limit";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("100003 vertices (one a face corner) need 1200036 bytes"), std::string::npos) << e.what();
  }
}

// Ear cutting grows with the cube of a polygon's corners: a face of 2000 corners is refused
// at once, one of 1000 (a circle) is triangulated.
TEST(MeshFile, PolygonsTooLargeToTriangulateAreRefused) {
  auto circle = [](int corners) {
    std::string obj;
    for (int i = 0; i < corners; ++i) {
      const double a = 6.283185307179586 * i / corners;
      obj += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
    }
    obj += "f";
    for (int i = 1; i <= corners; ++i) obj += " " + std::to_string(i);
    return obj + "\n";
  };
  EXPECT_EQ(readMeshFile(writeFile("circle1000.obj", circle(1000))).triangleCount(), 998u);
  try {
    readMeshFile(writeFile("circle2000.obj", circle(2000)));
    ADD_FAILURE() << "a 2000-corner polygon was triangulated";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("face 0 has 2000 corners; polygons of more than 1024 corners are refused"),
              std::string::npos) << e.what();
  }
}

// An ASCII STL's arrays hold about twice its text: checked as they grow.
TEST(MeshFile, AsciiStlOverTheMemoryLimitIsRefusedWhileItIsRead) {
  std::string stl = "solid s\n";
  for (int i = 0; i < 2000; ++i) {
    stl += "facet normal 0 0 1 vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endfacet\n";
  }
  const std::string path = writeFile("many.stl", stl + "endsolid s\n");
  ASSERT_LT(stl.size(), 150000u);
  EXPECT_EQ(readMeshFile(path, 1000000).vertexCount(), 6000u);
  try {
    readMeshFile(path, 150000);  // the file fits; its 6000 vertices need 168 kB
    ADD_FAILURE() << "read within a too small limit";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("its vertices need more than the memory limit of 150000 bytes"),
              std::string::npos) << e.what();
  }
}

// A PLY face's corners take 4 bytes each however few the file spends on them: checked as
// they are read. A header of many junk lines makes one warning line, not one a line.
TEST(MeshFile, PlyFacesOverTheMemoryLimitAreRefusedWhileTheyAreRead) {
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 2000\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n";
  for (int i = 0; i < 2000; ++i) ply += "3 0 1 2\n";
  const std::string path = writeFile("faces.ply", ply);
  ASSERT_LT(ply.size(), 20000u);
  EXPECT_EQ(readMeshFile(path, 1000000).triangleCount(), 2000u);
  try {
    readMeshFile(path, 20000);  // the file fits; its 6000 corners and 2000 sizes need 32 kB
    ADD_FAILURE() << "read within a too small limit";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("its faces need more than the memory limit of 20000 bytes"), std::string::npos)
        << e.what();
  }
}

// Assimp copies a glTF accessor's elements without looking at its buffer view: one element
// more than the view holds made it read past the buffer (found by the mesh fuzzer from this
// very file). Refused before Assimp sees the file.
TEST(MeshFile, GltfAccessorsPastTheirBufferViewAreRefused) {
  std::ifstream in("/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  const std::string path = writeFile("skin.gltf", text);
  EXPECT_NO_THROW(readMeshFile(path));
  const std::size_t at = text.find("\"count\" : 12", text.find("\"count\" : 12") + 1);  // accessor 5's
  ASSERT_NE(at, std::string::npos);
  std::string longer = text;
  longer.replace(at, 12, "\"count\" : 13");
  try {
    readMeshFile(writeFile("longer.gltf", longer));
    ADD_FAILURE() << "an accessor past its buffer view was read";
  } catch (const MeshFileError& e) {
    EXPECT_NE(std::string(e.what()).find("13 elements reach past the end of bufferViews[4]"), std::string::npos) << e.what();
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
