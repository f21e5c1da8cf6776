// ffraster: the command-line tool. Thin: CLI11 parses the command line and each
// subcommand (apps/*_command.cpp) calls the library.
#include "command_line.h"

#include <apps/version_text.h>
#include <io/file_writer.h>

#include <cstdio>
#include <exception>
#include <string>

namespace ffraster {

int fail(int status, const std::string& message) {
  std::fprintf(stderr, "ffraster: error: %s\n", message.c_str());
  return status;
}

}  // namespace ffraster

int main(int argc, char** argv) {
  using namespace ffraster;
  // An interrupted run removes its half-written temporaries and exits 128 + the signal.
  installTemporaryCleanupOnSignals();
  CLI::App app{"ffraster: OpenGL 2.1 fixed-function lighting on the CPU, bit for bit", "ffraster"};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionText(), "print the version and the SIMD target this CPU runs, and exit");
  CommandResult result;
  addRenderCommand(app, result);
  addBenchCommand(app, result);
  addDiffCommand(app, result);
  // Bare `ffraster` asks what the tool is: the help on stdout, exit status 0, as cargo does.
  if (argc <= 1) return app.exit(CLI::CallForHelp());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0: CLI11 prints them.
    if (e.get_exit_code() == 0) return app.exit(e);
    // CLI11 asks for the subcommand before it looks at what it was given: say what is wrong.
    const std::string first = argv[1];
    if (dynamic_cast<const CLI::RequiredError*>(&e)) {
      const char* const kSubcommands = "the subcommands are render, bench and diff (ffraster SUBCOMMAND --help)";
      if (!first.empty() && first[0] == '-') return fail(kExitBadInput, first + ": not an option of ffraster; " + kSubcommands);
      return fail(kExitBadInput, "'" + first + "' is not a subcommand; " + kSubcommands);
    }
    return fail(kExitBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  }
  return result.exit_status;
}
