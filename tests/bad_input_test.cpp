// Bad input through the real tool (build/ffraster, FFRASTER_TOOL_PATH): broken scene files,
// cameras that define no view, bad command lines and output paths.
//
// Contract under test (README "Command line", docs/bad-input.md): every bad input makes
// the tool exit with status 2 and print to stderr a message starting with
// `ffraster: error:` that names the file, JSON path or option at fault; the output file
// is neither created nor, when it already exists, touched (same bytes, same mtime).
#include <apps/render_budget.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kToolPath = FFRASTER_TOOL_PATH;

// A small valid scene (16 x 12, coarse torus) for the cases where only one thing is wrong.
const std::string kSmallScene = R"({"version": 1, "image": {"width": 16, "height": 12},
  "object": {"segments": [8, 16]}})";

struct ToolRun {
  int exit_status = -1;  // -1: did not exit normally
  std::string error_output;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Runs the tool with `args` in `directory`, stderr captured to a file there.
ToolRun runTool(const fs::path& directory, const std::vector<std::string>& args) {
  const fs::path stderr_path = directory / "stderr.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(directory.c_str()) != 0) _exit(127);
    const int fd = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null_fd = open("/dev/null", O_WRONLY);
    if (fd < 0 || null_fd < 0) _exit(127);
    dup2(fd, STDERR_FILENO);
    dup2(null_fd, STDOUT_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kToolPath.c_str()));
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execv(kToolPath.c_str(), argv.data());
    _exit(127);
  }
  ToolRun run;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  run.error_output = readFile(stderr_path);
  fs::remove(stderr_path);
  return run;
}

// The output file's bytes and modification time, to show that a refused run left it alone.
struct FileSnapshot {
  std::string bytes;
  fs::file_time_type mtime;
};

FileSnapshot plantOutputFile(const fs::path& path) {
  writeFile(path, "pre-existing output, must survive a refused run\n");
  const auto old_time = fs::file_time_type::clock::now() - std::chrono::hours(24);
  fs::last_write_time(path, old_time);
  return FileSnapshot{readFile(path), fs::last_write_time(path)};
}

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("ffraster_bad_input_") + info->name() + "_" +
                                        std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ignored);
    fs::remove_all(dir_, ignored);
  }

  fs::path write(const std::string& name, const std::string& bytes) const {
    writeFile(dir_ / name, bytes);
    return dir_ / name;
  }

  // Runs `args` with no output file: it must be refused with status 2 and a message that
  // starts with "ffraster: error:" and contains `expected`, and `output` must not appear.
  void expectRefused(const std::vector<std::string>& args, const std::string& expected,
                     const std::string& output = "out.png") const {
    SCOPED_TRACE("ffraster " + join(args));
    fs::remove(dir_ / output);
    expectRefusedOnce(args, expected);
    EXPECT_FALSE(fs::exists(dir_ / output)) << output << " was created";
    expectNoStrayFiles(output);
  }

  // Same, over a pre-existing output file, which must keep its bytes and mtime.
  void expectRefusedLeavingOutputAlone(const std::vector<std::string>& args, const std::string& expected,
                                       const std::string& output) const {
    SCOPED_TRACE("ffraster " + join(args) + " (over an existing " + output + ")");
    const FileSnapshot before = plantOutputFile(dir_ / output);
    expectRefusedOnce(args, expected);
    EXPECT_EQ(readFile(dir_ / output), before.bytes) << output << " was changed";
    EXPECT_EQ(fs::last_write_time(dir_ / output), before.mtime) << output << " was touched";
    fs::remove(dir_ / output);
  }

  void expectSceneRefused(const std::string& scene_text, const std::string& expected) const {
    write("scene.json", scene_text);
    expectRefused({"render", "scene.json", "-o", "out.png"}, expected);
  }

  const fs::path& dir() const { return dir_; }

 private:
  static std::string join(const std::vector<std::string>& args) {
    std::ostringstream out;
    for (const std::string& arg : args) out << (out.tellp() > 0 ? " " : "") << arg;
    return out.str();
  }

  void expectRefusedOnce(const std::vector<std::string>& args, const std::string& expected) const {
    const ToolRun run = runTool(dir_, args);
    EXPECT_EQ(run.exit_status, 2) << run.error_output;
    EXPECT_EQ(run.error_output.rfind("ffraster: error: ", 0), 0u) << run.error_output;
    EXPECT_NE(run.error_output.find(expected), std::string::npos)
        << "expected \"" << expected << "\" in: " << run.error_output;
  }

  // No temporary image may be left beside the target either.
  void expectNoStrayFiles(const std::string& output) const {
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name.rfind(fs::path(output).filename().string(), 0) != 0) << "stray file " << name;
    }
  }

  fs::path dir_;
};

// Section: the tool itself works, so the refusals below are meaningful.

TEST_F(BadInputTest, ValidSceneRendersAndWritesTheImage) {
  write("scene.json", kSmallScene);
  const ToolRun run = runTool(dir(), {"render", "scene.json", "-o", "out.png"});
  EXPECT_EQ(run.exit_status, 0) << run.error_output;
  EXPECT_TRUE(fs::is_regular_file(dir() / "out.png"));
}

TEST_F(BadInputTest, RefusalLeavesAnExistingOutputUntouched) {
  write("bad.json", R"({"version": 1, "image": {"width": "big"}})");
  write("no_view.json", R"({"version": 1, "camera": {"eye": [0, 0, 0], "center": [0, 0, 0]}})");
  write("scene.json", kSmallScene);
  expectRefusedLeavingOutputAlone({"render", "bad.json", "-o", "out.png"}, "image.width", "out.png");
  expectRefusedLeavingOutputAlone({"render", "no_view.json", "-o", "out.png"}, "camera.eye", "out.png");
  expectRefusedLeavingOutputAlone({"render", "scene.json", "-o", "out.png", "--bogus"}, "--bogus", "out.png");
  expectRefusedLeavingOutputAlone({"render", "scene.json", "-o", "out.xyz"}, "'.xyz'", "out.xyz");
}

// Section: scene files that are not scenes.

TEST_F(BadInputTest, EmptyFile) { expectSceneRefused("", "scene.json: the file is empty"); }

TEST_F(BadInputTest, NotJson) { expectSceneRefused("hello, world", "scene.json: scene: not valid JSON at byte 1"); }

TEST_F(BadInputTest, TruncatedJson) {
  expectSceneRefused(R"({"version": 1, "image": {"width": 8)", "scene: not valid JSON at byte 36");
}

TEST_F(BadInputTest, BinaryGarbage) {
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage.push_back(static_cast<char>((i * 167 + 13) & 0xFF));
  expectSceneRefused(garbage, "scene: not valid JSON");
}

TEST_F(BadInputTest, NulBytes) {
  // The JSON reader would stop at a NUL as if the text ended there (regression test).
  expectSceneRefused(kSmallScene + std::string("\0{\"x\": 1}", 9), "a NUL byte");
  expectSceneRefused(std::string("{\"version\": 1\0", 15), "scene: not valid JSON at byte 14");
}

TEST_F(BadInputTest, TopLevelArray) {
  expectSceneRefused("[1, 2]", "scene: expected a JSON object at the top level, got an array");
}

TEST_F(BadInputTest, WrongTypes) {
  expectSceneRefused(R"({"version": 1, "image": {"width": "big"}})", "image.width: expected an integer");
  expectSceneRefused(R"({"version": 1, "state": {"lighting": 1}})", "state.lighting");
  expectSceneRefused(R"({"version": 1, "lights": {}})", "lights");
}

TEST_F(BadInputTest, WrongLengths) {
  expectSceneRefused(R"({"version": 1, "camera": {"eye": [0, 1]}})",
                     "camera.eye: expected an array of 3 numbers, got 2");
  expectSceneRefused(R"({"version": 1, "material": {"diffuse": [1, 1, 1, 1, 1]}})", "material.diffuse");
}

TEST_F(BadInputTest, HugeNumbers) {
  expectSceneRefused(R"({"version": 1, "camera": {"fovy": 1e39}})", "camera.fovy: 1e+39 is not a finite float");
  // Beyond a double's range: the JSON reader sees infinity; the message still names the field.
  expectSceneRefused(R"({"version": 1, "camera": {"fovy": 1e400}})", "camera.fovy");
  expectSceneRefused(R"({"version": 1, "lights": [{"position": [0, 0, -1e999, 1]}]})", "lights[0].position[2]");
}

TEST_F(BadInputTest, NegativeZeroWhereZeroIsOutOfRange) {
  expectSceneRefused(R"({"version": 1, "camera": {"near": -0.0}})", "camera.near: -0 is not > 0");
  expectSceneRefused(R"({"version": 1, "image": {"width": -0}})", "image.width: 0 is not in [1, 16384]");
}

TEST_F(BadInputTest, TinyNumbersAreValidAndRender) {
  // 1e-45 is the smallest float (a denormal): a valid value, so the scene renders.
  write("scene.json", R"({"version": 1, "image": {"width": 16, "height": 12},
    "object": {"segments": [8, 16]}, "camera": {"near": 1e-45}, "material": {"shininess": 1e-45}})");
  const ToolRun run = runTool(dir(), {"render", "scene.json", "-o", "out.png"});
  EXPECT_EQ(run.exit_status, 0) << run.error_output;
  // Below the smallest denormal a float cannot hold it: near rounds to 0, which is refused.
  expectSceneRefused(R"({"version": 1, "camera": {"near": 1e-46}})", "camera.near");
}

TEST_F(BadInputTest, UnknownKeys) {
  expectSceneRefused(R"({"version": 1, "imagez": {}})", "imagez: unknown key");
  expectSceneRefused(R"({"version": 1, "lights": [{}, {"colour": [1, 1, 1, 1]}]})", "lights[1].colour: unknown key");
  expectSceneRefused(R"({"version": 1, "camera": {"fov": 30}})", "camera.fov: unknown key; did you mean fovy?");
}

TEST_F(BadInputTest, DuplicateKeys) {
  expectSceneRefused(R"({"version": 1, "camera": {"fovy": 30, "fovy": 40}})", "camera.fovy: duplicate key");
}

TEST_F(BadInputTest, MoreThanEightLights) {
  std::string lights = "{}";
  for (int i = 1; i < 9; ++i) lights += ", {}";
  expectSceneRefused(R"({"version": 1, "lights": [)" + lights + "]}", "lights: expected an array of at most 8 lights, got 9");
}

TEST_F(BadInputTest, DeepNesting) {
  expectSceneRefused(std::string(100000, '[') + std::string(100000, ']'), "nested deeper than");
  std::string objects;
  for (int i = 0; i < 5000; ++i) objects += R"({"a": )";
  expectSceneRefused(R"({"version": 1, "x": )" + objects, "nested deeper than");
}

TEST_F(BadInputTest, SceneFileIsADirectory) {
  fs::create_directories(dir() / "scene_dir");
  expectRefused({"render", "scene_dir", "-o", "out.png"}, "scene_dir: is a directory");
}

TEST_F(BadInputTest, SceneFileMissing) {
  expectRefused({"render", "no_such_scene.json", "-o", "out.png"}, "no_such_scene.json");
}

TEST_F(BadInputTest, SceneFileUnreadable) {
  const fs::path scene = write("scene.json", kSmallScene);
  fs::permissions(scene, fs::perms::none);
  if (std::ifstream(scene).good()) {
    GTEST_SKIP() << "running as root (or with CAP_DAC_OVERRIDE): chmod 000 does not make "
                    "a file unreadable here, so this case cannot be exercised";
  }
  expectRefused({"render", "scene.json", "-o", "out.png"}, "scene.json");
}

// Section: cameras that define no view.

TEST_F(BadInputTest, EyeEqualsCenter) {
  expectSceneRefused(R"({"version": 1, "camera": {"eye": [1, 2, 3], "center": [1, 2, 3]}})",
                     "camera.eye: [1, 2, 3] equals camera.center");
}

TEST_F(BadInputTest, UpParallelToViewDirection) {
  expectSceneRefused(R"({"version": 1, "camera": {"eye": [0, 0, 3], "center": [0, 0, 0], "up": [0, 0, 2]}})",
                     "camera.up: [0, 0, 2] is zero or parallel");
  expectSceneRefused(R"({"version": 1, "camera": {"eye": [0, 0, 3], "center": [0, 0, 0], "up": [0, 0, -1]}})",
                     "camera.up");
  expectSceneRefused(R"({"version": 1, "camera": {"up": [0, 0, 0]}})", "camera.up");
}

// Section: command lines.

TEST_F(BadInputTest, UnknownOption) {
  write("scene.json", kSmallScene);
  expectRefused({"render", "scene.json", "-o", "out.png", "--bogus"}, "--bogus");
  expectRefused({"render", "scene.json", "--bogus"}, "--bogus");  // before the missing -o
}

// Bare `ffraster` prints the help and exits 0 (tests/command_line_test.cpp); an unknown
// subcommand or a top-level option that is not one is bad input.
TEST_F(BadInputTest, UnknownSubcommandOrOption) {
  expectRefused({"paint", "-o", "out.png"}, "'paint' is not a subcommand; the subcommands are render, bench and diff");
  expectRefused({"--paint"}, "--paint: not an option of ffraster; the subcommands are render");
}

TEST_F(BadInputTest, MissingValues) {
  write("scene.json", kSmallScene);
  expectRefused({"render", "scene.json", "-o"}, "--output");
  expectRefused({"render", "scene.json"}, "--output is required");
  expectRefused({"render", "scene.json", "-o", "out.png", "--threads"}, "--threads");
  expectRefused({"render", "scene.json", "-o", "out.png", "--threads", "many"}, "--threads");
  expectRefused({"render", "scene.json", "-o", "out.png", "--threads", "-1"}, "--threads");
}

TEST_F(BadInputTest, OutputInMissingDirectory) {
  write("scene.json", kSmallScene);
  expectRefused({"render", "scene.json", "-o", "missing/out.png"}, "directory missing does not exist",
                "missing/out.png");
  EXPECT_FALSE(fs::exists(dir() / "missing"));
}

TEST_F(BadInputTest, OutputInUnwritableDirectory) {
  write("scene.json", kSmallScene);
  fs::create_directories(dir() / "locked");
  fs::permissions(dir() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  if (access((dir() / "locked").c_str(), W_OK) == 0) {
    fs::permissions(dir() / "locked", fs::perms::owner_all);
    GTEST_SKIP() << "running as root: a mode 0500 directory is still writable here";
  }
  expectRefused({"render", "scene.json", "-o", "locked/out.png"}, "is not writable", "locked/out.png");
}

TEST_F(BadInputTest, OutputIsADirectory) {
  write("scene.json", kSmallScene);
  fs::create_directories(dir() / "out_dir.png");
  const ToolRun run = runTool(dir(), {"render", "scene.json", "-o", "out_dir.png"});
  EXPECT_EQ(run.exit_status, 2) << run.error_output;
  EXPECT_EQ(run.error_output.rfind("ffraster: error: ", 0), 0u) << run.error_output;
  EXPECT_TRUE(fs::is_directory(dir() / "out_dir.png"));
}

TEST_F(BadInputTest, UnknownOutputExtension) {
  write("scene.json", kSmallScene);
  expectRefused({"render", "scene.json", "-o", "out.xyz"}, "out.xyz: no image format is known for extension '.xyz'",
                "out.xyz");
  expectRefused({"render", "scene.json", "-o", "out"}, "out", "out");
}

}  // namespace

// Section: bad mesh files (the battery of tests/mesh_file_test.cpp, here through the tool:
// exit status 2, the file named, nothing written).
namespace ffraster {
namespace {

TEST_F(BadInputTest, BadMeshFilesAreRefusedAndNothingIsWritten) {
  const std::string models = "/usr/share/assimp/models";
  const std::pair<std::string, std::string> cases[] = {
      {"missing.ply", "missing.ply: no such mesh file"},
      {models + "/invalid/empty.ply", "empty.ply: the mesh file is empty"},
      {models + "/OBJ/testline.obj", "testline.obj: has only points or lines"},
      {models + "/PLY/pond.0.ply", "pond.0.ply: element 'vertex' claims 70051 instances, more than the 2171512 bytes after the header can hold"},
      {models + "/glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "NaN or infinite"},
      {models + "/glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", "AllIndicesOutOfRange.gltf: "},
  };
  for (const auto& [file, expected] : cases) {
    expectSceneRefused(R"({"objects": [{}, {"shape": "mesh", "file": ")" + file + R"("}]})", expected);
  }
  // Over --max-memory: the file (68484 bytes) fits what the framebuffer (640 x 480) and the
  // pipeline's working set leave, its arrays (4104 vertices, 1368 triangles) do not.
  write("scene.json", R"({"objects": [{"shape": "mesh", "file": ")" + models + R"(/STL/Spider_binary.stl"}]})");
  const std::uint64_t before_meshes = 640ull * 480 * 8 + kPipelineWorkingSetBytes;
  expectRefused({"render", "scene.json", "-o", "out.png", "--max-memory", std::to_string(before_meshes + 90000)},
                "1368 triangles and 4104 vertices need");
}

// A PLY header for `vertices` x y z floats and `faces` uchar-counted int index lists.
std::string plyHeader(const std::string& format, int vertices, int faces) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

template <typename T>
void append(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);  // the host is little endian
}

// One binary little-endian triangle: three vertices, one face, with `index` as its last corner.
std::string binaryTriangle(int index) {
  std::string body;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append(body, v);
  body.push_back(char(3));
  for (int i : {0, 1, index}) append(body, i);
  return body;
}

TEST_F(BadInputTest, MalformedPlyFilesAreRefusedNamingTheFileAndTheReason) {
  const std::string good = plyHeader("binary_little_endian", 3, 1) + binaryTriangle(2);
  struct BadPly {
    std::string name, bytes, expected;
  };
  const BadPly cases[] = {
      {"truncated.ply", good.substr(0, good.size() - 20),
       "truncated.ply: element 'vertex' claims 3 instances, more than the 29 bytes after the header can hold "
       "(12 bytes each at least): is the file truncated?"},
      {"cut.ply", good.substr(0, good.size() - 3),
       "cut.ply: element 'face' 0: a list of 3 items, more than the rest of the file holds"},
      {"count.ply", plyHeader("binary_little_endian", 1000000, 1) + binaryTriangle(2),
       "count.ply: element 'vertex' claims 1000000 instances, more than the 49 bytes after the header can hold"},
      {"list.ply", plyHeader("binary_little_endian", 3, 1) + binaryTriangle(2).substr(0, 36) + char(250) + std::string(12, '\0'),
       "list.ply: element 'face' 0: a list of 250 items, more than the rest of the file holds"},
      {"index.ply", plyHeader("binary_little_endian", 3, 1) + binaryTriangle(3),
       "index.ply: element 'face' 0: index 3 is out of range (3 vertices)"},
      {"negative.ply", plyHeader("binary_little_endian", 3, 1) + binaryTriangle(-1),
       "negative.ply: element 'face' 0: index -1 is out of range (3 vertices)"},
      {"header.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "header.ply: bad PLY header, line 3: a property before any element"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float3 x\nend_header\n0\n",
       "type.ply: bad PLY header, line 4: unknown property type 'float3'"},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
       "noend.ply: bad PLY header: it ends without end_header"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nelement vertex 0\nend_header\n",
       "format.ply: unknown PLY format 'binary_middle_endian' (ascii, binary_little_endian or binary_big_endian)"},
      {"noz.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n0 0\n1 0\n0 1\n",
       "noz.ply: the vertex element has no scalar 'z' property"},
      {"notply.ply", "solid cube\n", "notply.ply: not a PLY file (its first line is not \"ply\")"},
      {"word.ply", plyHeader("ascii", 3, 1) + "0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n",
       "word.ply: element 'vertex' 1: 'zero' is not a number"},
  };
  for (const BadPly& bad : cases) {
    write(bad.name, bad.bytes);
    expectSceneRefused(R"({"objects": [{"shape": "mesh", "file": ")" + bad.name + R"("}]})", bad.expected);
  }
}

// ASCII STL and OBJ (the project's readers) and glTF / GLB (checked before Assimp, which otherwise
// hands a file its glTF importers decline to whichever importer claims its content: the OFF
// file of assimp-testmodels' invalid/ makes it allocate until the process is killed).
TEST_F(BadInputTest, MalformedStlObjAndGltfFilesAreRefusedNamingTheFileAndTheReason) {
  const std::string off = readFile("/usr/share/assimp/models/invalid/OutOfMemory.off");
  ASSERT_FALSE(off.empty());
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  // glTF 1.0 (assimp-testmodels' BoxTextured, embedded) with "attributes" misspelt: Assimp
  // aborted the process on it (the fuzzer's find).
  std::string no_attributes = readFile("/usr/share/assimp/models/glTF/BoxTextured-glTF-Embedded/BoxTextured.gltf");
  const std::size_t attributes = no_attributes.find("\"attributes\"");
  ASSERT_NE(attributes, std::string::npos);
  no_attributes.replace(attributes, 12, "\"attribuEes\"");
  std::string short_glb = "glTF";
  for (std::uint32_t word : {2u, 1000u}) append(short_glb, word);
  // BoxTextured.glb with its buffer declared past its BIN chunk: the image's buffer view would
  // lie outside the file (the digits replaced keep the JSON chunk's length).
  std::string outside_glb = readFile("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"{\"byteLength\":3273}", "{\"byteLength\":9273}"},
                                 {"\"byteOffset\":840,\"byteLength\":2433", "\"byteOffset\":840,\"byteLength\":8433"}}) {
    const std::size_t at = outside_glb.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    outside_glb.replace(at, from.size(), to);
  }
  const std::pair<std::string, std::string> files[] = {
      {"off.gltf", off},
      {"off.glb", off},
      {"short.glb", short_glb},
      {"outside.glb", outside_glb},
      {"noposition.gltf", R"({"asset": {"version": "2.0"}, "accessors": [{"count": 5, "type": "VEC3", "componentType": 5126}],
        "meshes": [{"primitives": [{"attributes": {"POsITION": 0}, "mode": 3}]}], "nodes": [{"mesh": 0}]})"},
      {"no_attributes.gltf", no_attributes},
      {"text.stl", "hello\n"},
      {"empty_solid.stl", "solid a\n" + facet + "endsolid a\nsolid b\nendsolid b\n"},
      {"word.stl", "solid a\nfacet normal 0 0 one\nendfacet\nendsolid a\n"},
      {"two.stl", "solid a\nfacet normal 0 0 1\nvertex 0 0 0\nvertex 1 0 0\nendfacet\nendsolid a\n"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"word.obj", "v 0 0 0\nv 1 -one 0\nv 0 1 0\nf 1 2 3\n"},
      {"w.obj", "v 0 0 0 1\nv 1 0 0 0\nv 0 1 0 1\nf 1 2 3\n"},
  };
  const std::string expected[] = {
      "off.gltf: not a glTF file (not a JSON object)",
      "off.glb: not a GLB file (it does not start with \"glTF\")",
      "short.glb: the GLB header says 1000 bytes, the file has 12",
      "outside.glb: buffers[0] is 9273 bytes, the GLB file's BIN chunk 3276: its buffer views would lie outside the file",
      "noposition.gltf: meshes[0].primitives[0]: no POSITION attribute naming one of the file's accessors",
      "no_attributes.gltf: meshes[\"Geometry-mesh002\"].primitives[0]: no POSITION attribute naming one of the file's accessors",
      "text.stl: not an STL file: neither binary",
      "empty_solid.stl: solid 1: no vertices",
      "word.stl: solid 0: 'one' is not a number",
      "two.stl: solid 0: 2 vertices, not three a facet",
      "zero.obj: line 4: a face index must be a non-zero whole number",
      "range.obj: vertex index 4 of a face is out of range (3 vertices)",
      "word.obj: line 2: '-one' is not a number",
      "w.obj: line 2: a homogeneous vertex with w = 0",
  };
  for (std::size_t i = 0; i < std::size(files); ++i) {
    write(files[i].first, files[i].second);
    expectSceneRefused(R"({"objects": [{"shape": "mesh", "file": ")" + files[i].first + R"("}]})", expected[i]);
  }
}

// Byte-mutated copies of assimp-testmodels' cube_binary.ply (a mangled end_header among
// others) on which Assimp 5.2.5's PLY loader crashed the process with SIGSEGV; the mutations
// are applied here, each (offset, byte).
TEST_F(BadInputTest, MutatedBinaryPlyFilesThatCrashedAssimpAreRefused) {
  const std::string original = readFile("/usr/share/assimp/models/PLY/cube_binary.ply");
  ASSERT_EQ(original.size(), 447u);
  const std::vector<std::vector<std::pair<int, int>>> mutations = {
      {{87, 0xeb}, {105, 0x32}, {177, 0x66}, {193, 0x13}},
      {{33, 0x78}, {43, 0x14}, {86, 0x44}, {137, 0x6d}, {174, 0xad}, {188, 0x82}, {275, 0x55}, {307, 0xaa}},
      {{45, 0x8f}, {46, 0xe5}, {184, 0x7e}, {419, 0x29}},
      {{184, 0xe1}, {366, 0x46}, {398, 0x46}},
      {{44, 0xbf}, {187, 0x58}, {212, 0xce}, {339, 0xe0}},
      {{48, 0x58}, {193, 0xe6}, {204, 0x71}, {253, 0x77}, {313, 0x3c}},
      {{189, 0xc9}, {266, 0x53}},
  };
  for (std::size_t m = 0; m < mutations.size(); ++m) {
    std::string bytes = original;
    for (const auto& [offset, byte] : mutations[m]) bytes[offset] = char(byte);
    const std::string name = "mutated" + std::to_string(m) + ".ply";
    write(name, bytes);
    expectSceneRefused(R"({"objects": [{"shape": "mesh", "file": ")" + name + R"("}]})", name + ": ");
  }
}


// Texture images (object.texture and a model's textures): each refusal exits 2 naming the
// image and what is wrong, and writes nothing.
std::uint32_t crc32Of(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= std::uint8_t(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void putBigEndian(std::string& bytes, std::size_t at, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) bytes[at + std::size_t(k)] = char(value >> (24 - 8 * k));
}

TEST_F(BadInputTest, BadTexturesAreRefusedNamingTheImage) {
  const std::string textures = std::string(FFRASTER_SOURCE_DIR) + "/tests/conformance/textures/";
  const std::string png = readFile(textures + "checker.png");
  const std::string jpeg = readFile(textures + "checker.jpg");
  write("truncated.png", png.substr(0, png.size() / 2));
  write("truncated.jpg", jpeg.substr(0, jpeg.size() / 2));
  write("text.png", "not an image at all\n");
  // The checker's IHDR (offset 8: length, type, width, height, ...) claiming 10^6 x 10^6 texels,
  // its CRC fixed so that only the size is wrong.
  std::string huge = png;
  putBigEndian(huge, 16, 1000000);
  putBigEndian(huge, 20, 1000000);
  putBigEndian(huge, 29, crc32Of(huge.substr(12, 17)));
  write("huge.png", huge);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing.png", "missing.png"},
      {"truncated.png", "truncated.png: "},
      {"truncated.jpg", "truncated.jpg: "},
      {"text.png", "text.png: "},
      {"huge.png", "huge.png: the header says 1000000 x 1000000 texels; a texture is at most 16384 x 16384"},
  };
  for (const auto& [file, expected] : cases) {
    expectSceneRefused(R"({"image": {"width": 16, "height": 12}, "object": {"texture": {"file": ")" + file + R"("}}})",
                       expected);
  }
  // Over --max-memory: the 64 x 64 texture and its mip chain (21,844 bytes) do not fit in
  // 20,000 bytes more than the scene needs without it (what the tool reports for a limit of 1).
  const std::string plane = R"({"image": {"width": 16, "height": 12}, "object": {"shape": "plane", "segments": [1, 1])";
  write("scene.json", plane + "}}");
  const std::string report = runTool(dir(), {"render", "scene.json", "-o", "out.png", "--max-memory", "1"}).error_output;
  const std::size_t at = report.find("need about ");
  ASSERT_NE(at, std::string::npos) << report;
  const std::uint64_t without_texture = std::stoull(report.substr(at + 11));
  write("scene.json", plane + R"(, "texture": {"file": ")" + textures + R"(checker.png"}}})");
  expectRefused({"render", "scene.json", "-o", "out.png", "--max-memory", std::to_string(without_texture + 20000)},
                "checker.png: 64 x 64 texels need 21844 bytes with their mipmaps");
  EXPECT_EQ(runTool(dir(), {"render", "scene.json", "-o", "out.png"}).exit_status, 0);
}

}  // namespace
}  // namespace ffraster
