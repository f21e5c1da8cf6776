// ffraster: the command-line tool. Thin: CLI11 parses the command line and each
// subcommand (apps/*_command.cpp) calls the library.
#include "command_line.h"

#include <io/file_writer.h>

#include <cstdio>
#include <exception>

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
  CLI::App app{"ffraster: OpenGL 2.1 fixed-function lighting on the CPU, bit for bit"};
  app.require_subcommand(1);
  CommandResult result;
  addRenderCommand(app, result);
  addBenchCommand(app, result);
  addDiffCommand(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  }
  return result.exit_status;
}
