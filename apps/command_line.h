// Command line: shared pieces of the ffraster tool's subcommands.
//
// Contract: each subcommand lives in its own apps/<name>_command.cpp and registers itself
// with an add<Name>Command(CLI::App&, CommandResult&) function; its callback stores the
// exit status in the CommandResult. Errors are printed by fail() as "ffraster: error: ...".
// Exit status, for people and for schedulers (README "Exit status"):
//   0 success; 1 an internal error; 2 bad input (scene, mesh file, command line, output
//   path, memory budget): never worth retrying; 3 an I/O failure while writing or reading
//   a file (disk full, permission, a file removed underneath): may be retried;
//   128 + N killed by signal N (130 SIGINT, 143 SIGTERM): may be retried.
#ifndef FFRASTER_APPS_COMMAND_LINE_H
#define FFRASTER_APPS_COMMAND_LINE_H

#include <CLI/CLI.hpp>

#include <string>

namespace ffraster {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitIoFailure = 3;
inline constexpr int kExitSignalBase = 128;  // + the signal number

struct CommandResult {
  int exit_status = 0;
};

int fail(int status, const std::string& message);

void addRenderCommand(CLI::App& app, CommandResult& result);
void addBenchCommand(CLI::App& app, CommandResult& result);
void addDiffCommand(CLI::App& app, CommandResult& result);

}  // namespace ffraster

#endif  // FFRASTER_APPS_COMMAND_LINE_H
