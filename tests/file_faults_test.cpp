// Faults while writing files, through the real tool: a full disk (RLIMIT_FSIZE with SIGXFSZ
// ignored: write() fails with EFBIG, as on a full disk, also for root), a read-only
// directory (as an unprivileged user: root drops to nobody in the child), a target that is
// a directory, a golden that must survive a failed re-render, and SIGINT / SIGTERM in the
// middle of a sequence. In every case: the right exit status and message, existing files
// byte-identical, finished files whole, no temporary left. A PNG render also must not map
// OpenImageIO (it is loaded only for other formats).
#include <io/file_metadata.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

const std::string kTool = FFRASTER_TOOL_PATH;

const std::string kSceneJson = R"({"version": 1, "image": {"width": 320, "height": 240},
  "camera": {"eye": [0.5, -3.5, 1.8]}, "object": {"segments": [64, 128]}, "lights": [{"position": [3, -3, 4, 1]}]})";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh directory (mode 0755, so an unprivileged child can read it) holding scene.json.
fs::path freshDirectory(const std::string& name) {
  const fs::path directory = fs::temp_directory_path() / ("ffraster_faults_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  fs::permissions(directory, fs::perms(0755));
  std::ofstream(directory / "scene.json") << kSceneJson;
  return directory;
}

std::vector<std::string> filesIn(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool hasTemporary(const fs::path& directory) {
  for (const std::string& name : filesIn(directory)) {
    if (name[0] == '.') return true;
  }
  return false;
}

// The tool as a child process in `directory`, stderr to <directory>.stderr; `prepare` runs
// in the child before exec (limits, signals, user).
struct Child {
  pid_t pid = -1;
  fs::path stderr_path;
};

Child startTool(const fs::path& directory, const std::vector<std::string>& args,
                const std::function<void()>& prepare = {}) {
  Child child;
  child.stderr_path = directory.string() + ".stderr";
  std::vector<std::string> words = {kTool};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  child.pid = ::fork();
  if (child.pid == 0) {
    const int error_fd = ::open(child.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    ::dup2(error_fd, 2);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    if (::chdir(directory.c_str()) != 0) ::_exit(125);
    if (prepare) prepare();
    ::execv(kTool.c_str(), argv.data());
    ::_exit(126);
  }
  return child;
}

struct ToolRun {
  int status = -1;  // exit status, or -signal
  std::string error_output;
};

ToolRun waitFor(const Child& child) {
  int raw = 0;
  ::waitpid(child.pid, &raw, 0);
  ToolRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? -WTERMSIG(raw) : -1000;
  run.error_output = readFile(child.stderr_path);
  return run;
}

ToolRun runTool(const fs::path& directory, const std::vector<std::string>& args,
                const std::function<void()>& prepare = {}) {
  return waitFor(startTool(directory, args, prepare));
}

// As on a full disk: any write past `bytes` fails (EFBIG) instead of killing the process.
std::function<void()> fileSizeLimit(rlim_t bytes) {
  return [bytes] {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  };
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(FileFaults, FullDiskLeavesTheFirstFileByteIdenticalAndExitsThree) {
  const fs::path directory = freshDirectory("full");
  ASSERT_EQ(runTool(directory, {"render", "scene.json", "-q", "-o", "a.png"}).status, 0);
  const std::string first = readFile(directory / "a.png");
  ASSERT_GT(first.size(), 1000u);
  // Uncompressed the new file needs 300 KiB; 64 KiB are left.
  const ToolRun run = runTool(directory, {"render", "scene.json", "-q", "-o", "a.png", "--png-compression", "0"},
                              fileSizeLimit(64 * 1024));
  EXPECT_EQ(run.status, 3) << run.error_output;
  EXPECT_TRUE(contains(run.error_output, "a.png: File too large")) << run.error_output;
  EXPECT_EQ(readFile(directory / "a.png"), first);
  EXPECT_EQ(filesIn(directory), (std::vector<std::string>{"a.png", "scene.json"}));
}

TEST(FileFaults, GoldenSurvivesAFailedReRenderOfEveryKind) {
  const fs::path directory = freshDirectory("golden");
  ASSERT_EQ(runTool(directory, {"render", "scene.json", "-q", "-o", "golden.png", "--aovs", "golden.exr",
                                "--export-mesh", "golden.ply"}).status, 0);
  const std::string png = readFile(directory / "golden.png");
  const std::string exr = readFile(directory / "golden.exr");
  const std::string ply = readFile(directory / "golden.ply");
  // Each output alone over the limit: the PNG at level 0, the EXR uncompressed, the PLY.
  const std::vector<std::vector<std::string>> reruns = {
      {"-o", "golden.png", "--png-compression", "0"},
      {"-o", "other.png", "--aovs", "golden.exr", "--exr-compression", "none"},
      {"-o", "other.png", "--export-mesh", "golden.ply"}};
  for (const auto& rerun : reruns) {
    std::vector<std::string> args = {"render", "scene.json", "-q"};
    args.insert(args.end(), rerun.begin(), rerun.end());
    const ToolRun run = runTool(directory, args, fileSizeLimit(200 * 1024));
    EXPECT_EQ(run.status, 3) << run.error_output;
    EXPECT_TRUE(contains(run.error_output, "File too large")) << run.error_output;
    EXPECT_EQ(readFile(directory / "golden.png"), png);
    EXPECT_EQ(readFile(directory / "golden.exr"), exr);
    EXPECT_EQ(readFile(directory / "golden.ply"), ply);
    EXPECT_FALSE(hasTemporary(directory));
  }
}

// Root ignores permission bits: the child drops to nobody first (after opening its stderr).
void becomeUnprivileged() {
  if (::geteuid() != 0) return;
  if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(124);
}

TEST(FileFaults, ReadOnlyDirectoryIsRefusedBeforeRendering) {
  const fs::path directory = freshDirectory("readonly");
  fs::create_directory(directory / "out");
  fs::permissions(directory / "out", fs::perms(0555));
  const ToolRun run = runTool(directory, {"render", "scene.json", "-q", "-o", "out/a.png"}, becomeUnprivileged);
  ASSERT_NE(run.status, 124) << "cannot drop privileges";
  EXPECT_EQ(run.status, 2) << run.error_output;
  EXPECT_TRUE(contains(run.error_output, "out/a.png: directory out is not writable")) << run.error_output;
  EXPECT_TRUE(filesIn(directory / "out").empty());
  fs::permissions(directory / "out", fs::perms(0755));
}

TEST(FileFaults, TargetThatIsADirectoryIsRefused) {
  const fs::path directory = freshDirectory("isdir");
  fs::create_directory(directory / "a.png");
  const ToolRun run = runTool(directory, {"render", "scene.json", "-q", "-o", "a.png"});
  EXPECT_EQ(run.status, 2) << run.error_output;
  EXPECT_TRUE(contains(run.error_output, "a.png: is a directory")) << run.error_output;
  EXPECT_TRUE(fs::is_directory(directory / "a.png"));
  EXPECT_FALSE(hasTemporary(directory));
}

bool waitForFile(const fs::path& path, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!fs::exists(path)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::string mapsOf(pid_t pid) { return readFile("/proc/" + std::to_string(pid) + "/maps"); }

// Interrupts a long sequence once its second frame is on disk.
void interruptSequence(int signal_number) {
  const fs::path directory = freshDirectory("signal" + std::to_string(signal_number));
  const Child child = startTool(directory, {"render", "scene.json", "-q", "--frames", "1-400", "--orbit", "360",
                                            "-o", "f.####.png", "--aovs", "f.####.exr", "--exr-compression", "none"});
  ASSERT_TRUE(waitForFile(directory / "f.0002.exr", std::chrono::seconds(120)));
  // A PNG and EXR render never maps OpenImageIO's library chain, nor Assimp (no model file
  // is read) nor OpenSSL's libcrypto (the stamps' SHA-256 is Nettle's).
  const std::string maps = mapsOf(child.pid);
  EXPECT_TRUE(contains(maps, "libOpenEXR"));
  EXPECT_FALSE(contains(maps, "libOpenImageIO"));
  EXPECT_FALSE(contains(maps, "libassimp"));
  EXPECT_FALSE(contains(maps, "libcrypto"));
  ::kill(child.pid, signal_number);
  const ToolRun run = waitFor(child);
  EXPECT_EQ(run.status, 128 + signal_number) << run.error_output;
  EXPECT_FALSE(hasTemporary(directory)) << ::testing::PrintToString(filesIn(directory));
  int finished = 0;
  for (const std::string& name : filesIn(directory)) {
    if (name == "scene.json") continue;
    EXPECT_TRUE(readFileMetadata((directory / name).string())) << name << " is not whole";
    ++finished;
  }
  EXPECT_GE(finished, 3);
}

TEST(FileFaults, SigtermMidSequenceKeepsFinishedFramesAndLeavesNoTemporary) { interruptSequence(SIGTERM); }

TEST(FileFaults, SigintMidSequenceKeepsFinishedFramesAndLeavesNoTemporary) { interruptSequence(SIGINT); }

TEST(FileFaults, OpenImageIoIsLoadedOnlyForItsFormats) {
  // The same process maps it once a TIFF is asked for: the check above is not vacuous.
  const fs::path directory = freshDirectory("tiff");
  const Child child = startTool(directory, {"render", "scene.json", "-q", "--frames", "1-400", "-o", "f.####.tif"});
  ASSERT_TRUE(waitForFile(directory / "f.0002.tif", std::chrono::seconds(120)));
  EXPECT_TRUE(contains(mapsOf(child.pid), "libOpenImageIO"));
  ::kill(child.pid, SIGTERM);
  EXPECT_EQ(waitFor(child).status, 128 + SIGTERM);
  EXPECT_FALSE(hasTemporary(directory));
}

// Whether a render of `model` (a file in `directory`) maps libassimp while it runs.
bool renderMapsAssimp(const fs::path& directory, const std::string& model) {
  std::ofstream(directory / "model.json")
      << R"({"version": 1, "image": {"width": 320, "height": 240}, "camera": {"eye": [0, -3, 1]},
            "objects": [{"shape": "mesh", "file": ")" << (directory / model).string() << R"("}]})";
  const Child child = startTool(directory, {"render", "model.json", "-q", "--frames", "1-400", "-o", model + ".####.png"});
  EXPECT_TRUE(waitForFile(directory / (model + ".0002.png"), std::chrono::seconds(120))) << model;
  const bool mapped = contains(mapsOf(child.pid), "libassimp");
  ::kill(child.pid, SIGTERM);
  EXPECT_EQ(waitFor(child).status, 128 + SIGTERM);
  return mapped;
}

TEST(FileFaults, AssimpIsLoadedOnlyWhenAFileItReadsIsRead) {
  // The same kind of process maps it once a scene reads a binary STL (or glTF): the check
  // above is not vacuous. PLY, OBJ and ASCII STL have readers of their own.
  const fs::path directory = freshDirectory("model");
  std::ofstream(directory / "triangle.ply") << "ply\nformat ascii 1.0\nelement vertex 3\n"
                                               "property float x\nproperty float y\nproperty float z\n"
                                               "element face 1\nproperty list uchar int vertex_indices\n"
                                               "end_header\n-1 -1 0\n1 -1 0\n0 1 0\n3 0 1 2\n";
  std::string stl(80, ' ');
  const std::uint32_t triangles = 1;
  stl.append(reinterpret_cast<const char*>(&triangles), 4);
  const float facet[12] = {0, 0, 1, -1, -1, 0, 1, -1, 0, 0, 1, 0};
  stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
  stl.append(2, '\0');
  std::ofstream(directory / "triangle.stl", std::ios::binary) << stl;
  EXPECT_TRUE(renderMapsAssimp(directory, "triangle.stl"));
  EXPECT_FALSE(renderMapsAssimp(directory, "triangle.ply"));
}

}  // namespace
}  // namespace ffraster
