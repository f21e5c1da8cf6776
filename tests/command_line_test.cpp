// The tool's command line as a user first meets it: bare `ffraster`, --help, --version, and
// the messages of options given a bad value (apps/option_text.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

struct Output {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `ffraster ARGS` in a fresh directory, capturing stdout and stderr in files of this
// process's own (ctest runs tests in parallel processes: shared names would mix outputs).
Output runFfraster(const std::string& args) {
  const fs::path directory = fs::temp_directory_path() / ("ffraster_command_line_" + std::to_string(getpid()));
  const fs::path run = directory / "run";
  fs::remove_all(directory);
  fs::create_directories(run);
  const std::string command = "cd '" + run.string() + "' && '" FFRASTER_TOOL_PATH "' " + args +
                              " > ../stdout 2> ../stderr";
  const int raw = std::system(command.c_str());
  Output output;
  output.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  output.out = slurp(directory / "stdout");
  output.err = slurp(directory / "stderr");
  fs::remove_all(directory);
  return output;
}

TEST(CommandLine, BareToolPrintsTheHelpAndExitsZero) {
  const Output bare = runFfraster("");
  EXPECT_EQ(bare.status, 0);
  EXPECT_EQ(bare.out, runFfraster("--help").out);
  EXPECT_NE(bare.out.find("Usage: ffraster [OPTIONS] SUBCOMMAND"), std::string::npos) << bare.out;
  EXPECT_NE(bare.out.find("render"), std::string::npos);
  EXPECT_EQ(bare.err, "");
}

TEST(CommandLine, VersionNamesTheProjectVersionAndTheSimdTarget) {
  const Output version = runFfraster("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_TRUE(std::regex_match(version.out, std::regex("ffraster [0-9]+\\.[0-9]+\\.[0-9]+\nSIMD target: [A-Z0-9_]+ \\(.*\\)\n")))
      << version.out;
}

TEST(CommandLine, HelpShowsChoicesAndRangesWithoutTypeTags) {
  const Output help = runFfraster("render --help");
  EXPECT_EQ(help.status, 0);
  for (const char* shown : {"--normal-space eye|world", "--aov-type float|half", "--threads N (0 to 1024)",
                            "--png-compression N (0 to 9)", "--max-memory SIZE", "--orbit DEGREES"}) {
    EXPECT_NE(help.out.find(shown), std::string::npos) << shown << " in\n" << help.out;
  }
  for (const char* tag : {"ENUM", "INT", "UINT", "FLOAT", "TEXT", "->", "kb(=1024b)"}) {
    EXPECT_EQ(help.out.find(tag), std::string::npos) << tag << " in\n" << help.out;
  }
  // --aovs lists every channel group the AOV file has.
  for (const char* group : {"RGBA", "N,", "Z,", "depth.window", "P,", "uv", "id (", "CryptoObject"}) {
    EXPECT_NE(help.out.find(group), std::string::npos) << group;
  }
}

TEST(CommandLine, BadValuesNameTheOptionAndWhatItTakes) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"render -o a.png --aovs a.exr --normal-space World", "--normal-space: 'World' is not one of eye, world"},
      {"render -o a.png --aovs a.exr --aov-type 1", "--aov-type: '1' is not one of float, half"},
      // By name only: 7 was once b44a's enumerator.
      {"render -o a.png --aovs a.exr --exr-compression 7",
       "--exr-compression: '7' is not one of b44, b44a, dwaa, dwab, none, piz, pxr24, rle, zip, zips"},
      {"render -o a.png --aovs a.exr --aov-channels N,Q",
       "--aov-channels: 'Q' is not one of R, G, B, A, N, Z, depth.window, P, uv, id, CryptoObject"},
      {"render -o a.png --threads 2000", "--threads: '2000' is not a whole number from 0 to 1024"},
      {"render -o a.png --png-compression 1.5", "--png-compression: '1.5' is not a whole number from 0 to 9"},
      {"bench --frames 0", "--frames: '0' is not a whole number from 1 to 100000"},
      {"render -o a.png --aov-channels N", "--aov-channels requires --aovs"},
  };
  for (const auto& c : cases) {
    const Output run = runFfraster(c.args);
    EXPECT_EQ(run.status, 2) << c.args;
    EXPECT_EQ(run.err, std::string("ffraster: error: ") + c.message + "\n") << c.args;
  }
}

TEST(CommandLine, ChoicesByNameStillWork) {
  const Output run = runFfraster("render -q -o a.png --aovs a.exr --exr-compression b44a --normal-space world "
                                 "--aov-type half --aov-channels N,Z");
  EXPECT_EQ(run.status, 0) << run.err;
}

}  // namespace
}  // namespace ffraster
