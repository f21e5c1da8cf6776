// PLY export writes the mesh exactly as drawn: reading it back gives the same bits.
#include <io/ply_file.h>
#include <scene/surface.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <fstream>

namespace ffraster {
namespace {

TEST(PlyFile, RoundTripIsBitExact) {
  SurfaceObject object;
  object.segments = {12, 20};
  object.bumps.present = true;
  object.bumps.u = 3;
  object.bumps.v = 5;
  const Mesh mesh = buildMesh(object);
  const std::string path = (std::filesystem::temp_directory_path() /
                                 ("ffraster_ply_test_" + std::to_string(getpid()) + ".ply")).string();
  writePly(path, mesh);
  const Mesh back = readPly(path);
  ASSERT_EQ(back.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(back.indices, mesh.indices);
  EXPECT_EQ(0, std::memcmp(back.positions.data(), mesh.positions.data(), mesh.positions.size() * 12));
  EXPECT_EQ(0, std::memcmp(back.normals.data(), mesh.normals.data(), mesh.normals.size() * 12));
  EXPECT_EQ(0, std::memcmp(back.uvs.data(), mesh.uvs.data(), mesh.uvs.size() * 8));
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "ply");
  std::getline(in, first);
  EXPECT_EQ(first, "format binary_little_endian 1.0");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ffraster
