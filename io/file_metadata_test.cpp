// Text metadata round trips through PNG and OpenEXR, and readFileMetadata answers only for
// a file that decodes completely (a truncated or corrupted file gives nothing).
#include <io/aov_file.h>
#include <io/file_metadata.h>
#include <io/image_file.h>
#include <io/png_file.h>
#include <scene/render.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

fs::path scratchPath(const std::string& name) {
  return fs::temp_directory_path() / ("ffraster_metadata_" + std::to_string(::getpid()) + "_" + name);
}

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void putBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

Scene smallScene() {
  Scene scene;
  scene.image.width = 64;
  scene.image.height = 48;
  scene.object.segments = {32, 64};
  scene.lights.push_back(SceneLight{});
  return scene;
}

const FileMetadata kPairs = {{"ffraster:frame", "0007"}, {"ffraster:key", "{\"a\": [1, 2]} caf\xc3\xa9"}};

bool contains(const FileMetadata& all, const FileMetadata& wanted) {
  for (const auto& pair : wanted) {
    if (std::find(all.begin(), all.end(), pair) == all.end()) return false;
  }
  return true;
}

TEST(FileMetadata, PngTextRoundTripsAndTruncationGivesNothing) {
  const Framebuffer framebuffer = renderScene(smallScene());
  const fs::path path = scratchPath("a.png");
  writeImage(path.string(), framebuffer, {}, kPairs);
  const std::optional<FileMetadata> read = readFileMetadata(path.string());
  ASSERT_TRUE(read);
  EXPECT_EQ(*read, kPairs);
  const std::string bytes = fileBytes(path);
  putBytes(path, bytes.substr(0, bytes.size() - 20));  // IEND and the end of IDAT gone
  EXPECT_FALSE(readFileMetadata(path.string()));
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] ^= 0x55;  // inside IDAT: the CRC or the inflate fails
  putBytes(path, corrupt);
  EXPECT_FALSE(readFileMetadata(path.string()));
  fs::remove(path);
  EXPECT_FALSE(readFileMetadata(path.string()));
}

TEST(FileMetadata, ExrStringAttributesRoundTripAndTruncationGivesNothing) {
  RenderOptions options;
  options.aovs = true;
  const Scene scene = smallScene();
  const Framebuffer framebuffer = renderScene(scene, options);
  const fs::path path = scratchPath("a.exr");
  writeAovFile(path.string(), scene, framebuffer, {}, kPairs);
  const std::optional<FileMetadata> read = readFileMetadata(path.string());
  ASSERT_TRUE(read);
  EXPECT_TRUE(contains(*read, kPairs));
  EXPECT_TRUE(contains(*read, {{"ffraster/projection", "perspective"}}));
  const std::string bytes = fileBytes(path);
  putBytes(path, bytes.substr(0, bytes.size() - 100));
  EXPECT_FALSE(readFileMetadata(path.string()));
  fs::remove(path);
}

TEST(FileMetadata, PngTextKeysAreChecked) {
  const std::uint8_t pixel[4] = {1, 2, 3, 4};
  EXPECT_THROW(encodePng(1, 1, pixel, 6, {{"", "x"}}), ImageFileError);
  EXPECT_THROW(encodePng(1, 1, pixel, 6, {{std::string(80, 'k'), "x"}}), ImageFileError);
}

}  // namespace
}  // namespace ffraster
