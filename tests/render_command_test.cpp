// `ffraster render` through the real tool: AOV files, turntable sequences, shards, mesh
// export, the memory budget, and bad input (exit status 2, nothing written).
#include <apps/frame_sequence.h>
#include <io/ply_file.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <fstream>
#include <iterator>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

#ifdef FFRASTER_TOOL_PATH
const std::string kTool = FFRASTER_TOOL_PATH;
#else
// The tool lands beside test-output/ in the build directory (apps/CMakeLists.txt).
const std::string kTool = (std::filesystem::path(FFRASTER_TEST_OUTPUT_DIR).parent_path() / "ffraster").string();
#endif

const std::string kSceneJson = R"({"version": 1, "image": {"width": 40, "height": 30},
  "camera": {"eye": [0.5, -3.5, 1.8]}, "object": {"segments": [16, 32]}, "lights": [{"position": [3, -3, 4, 1]}]})";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh directory holding scene.json.
fs::path freshDirectory(const std::string& name, const std::string& scene_json = kSceneJson) {
  const fs::path directory = fs::temp_directory_path() /
                              ("ffraster_render_cli_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  std::ofstream(directory / "scene.json") << scene_json;
  return directory;
}

struct ToolRun {
  int status = -1;
  std::string error_output;
};

// Runs `ffraster render scene.json ARGS` in `directory`, stderr to a file outside it.
ToolRun render(const fs::path& directory, const std::string& args) {
  const fs::path stderr_path = directory.string() + ".stderr";
  const std::string command = "cd '" + directory.string() + "' && '" + kTool + "' render scene.json " + args +
                              " 2> '" + stderr_path.string() + "' > /dev/null";
  const int raw = std::system(command.c_str());
  ToolRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.error_output = readFile(stderr_path);
  return run;
}

std::vector<std::string> filesIn(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RenderCommand, WritesAnAovFileOiioCanRead) {
  const fs::path directory = freshDirectory("aovs");
  const ToolRun run = render(directory, "-o beauty.png --aovs aovs.exr --exr-compression dwab --normal-space world");
  ASSERT_EQ(run.status, 0) << run.error_output;
  EXPECT_EQ(run.error_output, "");  // no progress bar when stderr is not a terminal
  auto input = OIIO::ImageInput::open((directory / "aovs.exr").string());
  ASSERT_TRUE(input);
  EXPECT_EQ(input->spec().nchannels, 14);
  EXPECT_EQ(input->spec().get_string_attribute("compression"), "dwab");
  EXPECT_TRUE(fs::exists(directory / "beauty.png"));
}

TEST(RenderCommand, ShardsTogetherGiveTheLocalSequence) {
  const fs::path local = freshDirectory("local"), sharded = freshDirectory("sharded");
  const std::string sequence = "-o 'out.####.png' --aovs 'aov.%04d.exr' --frames 3-7 --orbit 360";
  ASSERT_EQ(render(local, sequence).status, 0);
  for (const char* shard : {"0/3", "1/3", "2/3"}) {
    ASSERT_EQ(render(sharded, sequence + " --shard " + shard).status, 0) << shard;
  }
  const std::vector<std::string> names = filesIn(local);
  ASSERT_EQ(names, filesIn(sharded));
  EXPECT_EQ(names.size(), 11u);  // 5 PNG + 5 EXR + scene.json
  EXPECT_TRUE(fs::exists(local / "out.0003.png"));
  EXPECT_TRUE(fs::exists(local / "aov.0007.exr"));
  for (const std::string& name : names) EXPECT_TRUE(readFile(local / name) == readFile(sharded / name)) << name;
}

TEST(RenderCommand, OrbitFrameEqualsTheTurnedCameraRenderedAlone) {
  const fs::path directory = freshDirectory("orbit");
  ASSERT_EQ(render(directory, "-o 'f.#.png' --frames 0-3 --orbit 90").status, 0);
  Scene turned = parseScene(kSceneJson);
  turned.camera = orbitCamera(turned.camera, orbitAngleDegrees(FrameRange{0, 3}, 90.0, 2));  // 45 degrees
  const fs::path alone = freshDirectory("orbit_alone", sceneToJson(turned));
  ASSERT_EQ(render(alone, "-o single.png").status, 0);
  EXPECT_TRUE(readFile(directory / "f.2.png") == readFile(alone / "single.png"));
  EXPECT_TRUE(readFile(directory / "f.1.png") != readFile(alone / "single.png"));
}

TEST(RenderCommand, ExportsTheMeshAsDrawn) {
  const fs::path directory = freshDirectory("mesh");
  ASSERT_EQ(render(directory, "-o beauty.png --export-mesh mesh.ply --max-memory 1GiB").status, 0);
  const Mesh expected = buildMesh(parseScene(kSceneJson).objects.front());
  const Mesh back = readPly((directory / "mesh.ply").string());
  EXPECT_EQ(back.indices, expected.indices);
  EXPECT_EQ(back.vertexCount(), expected.vertexCount());
}

TEST(RenderCommand, BadInputExitsTwoAndWritesNothing) {
  const char* const cases[] = {
      "-o out.png --frames 1-3",                       // several frames, no pattern
      "-o 'out.####.png' --aovs aovs.exr --frames 1-3",  // AOV path without a pattern
      "-o 'out.####.png' --frames 5-3",
      "-o 'out.####.png' --frames -2",
      "-o 'out.####.png' --frames 1-x",
      "-o 'out.####.png' --frames 1-3 --shard 3/3",
      "-o 'missing_#/out.png' --frames 1-2",           // frame directories do not exist
      "-o out.png --aovs aovs.png",
      "-o out.png --aovs out.png",
      "-o out.png --aovs missing/aovs.exr",
      "-o out.png --exr-compression lzma --aovs a.exr",
      "-o out.png --normal-space object --aovs a.exr",
      "-o out.png --export-mesh missing/mesh.ply",
      "-o out.png --export-mesh mesh.obj",
      "-o out.png --max-memory 1K",
      "-o out.png --max-memory lots",
  };
  for (const char* args : cases) {
    const fs::path directory = freshDirectory("bad");
    const ToolRun run = render(directory, args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_EQ(run.error_output.rfind("ffraster: error: ", 0), 0u) << args << ": " << run.error_output;
    EXPECT_EQ(filesIn(directory), std::vector<std::string>{"scene.json"}) << args;
  }
}

TEST(RenderCommand, MemoryBudgetMessageGivesBothNumbers) {
  const fs::path directory = freshDirectory("budget");
  const ToolRun run = render(directory, "-o out.png --max-memory 2M");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.error_output.find("2097152 bytes"), std::string::npos) << run.error_output;
}

}  // namespace
}  // namespace ffraster
