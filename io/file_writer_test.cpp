// The atomic file writer: the target appears whole or not at all, no temporary is left,
// failures name the file and the system's reason.
#include <io/file_writer.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

fs::path scratchDirectory(const std::string& name) {
  const fs::path directory = fs::temp_directory_path() / ("ffraster_writer_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int entriesIn(const fs::path& directory) {
  return int(std::distance(fs::directory_iterator(directory), fs::directory_iterator()));
}

TEST(FileWriter, WritesAndReplacesWholeFiles) {
  const fs::path directory = scratchDirectory("replace");
  const fs::path target = directory / "out.bin";
  writeFileAtomically(target.string(), std::string("first"));
  EXPECT_EQ(fileBytes(target), "first");
  writeFileAtomically(target.string(), std::string("second, longer"));
  EXPECT_EQ(fileBytes(target), "second, longer");
  EXPECT_EQ(entriesIn(directory), 1);
  fs::remove_all(directory);
}

TEST(FileWriter, AbandonedFileLeavesTargetAndNoTemporary) {
  const fs::path directory = scratchDirectory("abandon");
  const fs::path target = directory / "out.png";
  writeFileAtomically(target.string(), std::string("good"));
  {
    AtomicFile file(target.string());
    EXPECT_EQ(fs::path(file.temporaryPath()).parent_path(), directory);
    EXPECT_EQ(fs::path(file.temporaryPath()).extension(), ".png");
    EXPECT_EQ(fs::path(file.temporaryPath()).filename().string()[0], '.');
    file.write(std::string("half"));
  }
  EXPECT_EQ(fileBytes(target), "good");
  EXPECT_EQ(entriesIn(directory), 1);
  fs::remove_all(directory);
}

TEST(FileWriter, SeekPatchesEarlierBytes) {
  const fs::path directory = scratchDirectory("seek");
  const fs::path target = directory / "out.bin";
  AtomicFile file(target.string());
  file.write(std::string("xxxx-tail"));
  EXPECT_EQ(file.tell(), 9u);
  file.seek(0);
  file.write(std::string("head"));
  file.commit();
  EXPECT_EQ(fileBytes(target), "head-tail");
  fs::remove_all(directory);
}

TEST(FileWriter, MissingDirectoryNamesFileAndReason) {
  const std::string target = "/nonexistent-ffraster-dir/out.png";
  try {
    writeFileAtomically(target, std::string("x"));
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

TEST(FileWriter, TargetThatIsADirectoryFailsAndLeavesNoTemporary) {
  const fs::path directory = scratchDirectory("isdir");
  const fs::path target = directory / "out.png";
  fs::create_directory(target);
  try {
    writeFileAtomically(target.string(), std::string("x"));
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Is a directory"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(entriesIn(directory), 1);
  fs::remove_all(directory);
}

}  // namespace
}  // namespace ffraster
