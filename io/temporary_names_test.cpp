// Temporary names: a temporary left by a killed writer is removed by the next write of the
// same target; a live writer's, another host's recent one and other files are kept.
#include <io/file_writer.h>
#include <io/temporary_names.h>

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

fs::path scratchDirectory(const std::string& name) {
  const fs::path directory = fs::temp_directory_path() / ("ffraster_temporaries_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory;
}

std::set<std::string> namesIn(const fs::path& directory) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) names.insert(entry.path().filename().string());
  return names;
}

std::string thisHost() {
  char buffer[HOST_NAME_MAX + 1] = {};
  ::gethostname(buffer, sizeof buffer - 1);
  return buffer;
}

void touch(const fs::path& path, int hours_ago = 0) {
  std::ofstream(path) << "half a frame";
  if (hours_ago == 0) return;
  const timespec old{::time(nullptr) - hours_ago * 3600, 0};
  const timespec times[2] = {old, old};
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

// A process id that exists no more: a child that exited and was reaped (-1 on failure).
pid_t goneProcessId() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  if (child < 0 || ::waitpid(child, nullptr, 0) != child) return -1;
  return child;
}

TEST(TemporaryNames, NameTheTargetHostAndProcess) {
  const std::string name = fs::path(temporaryName("/out/beauty.0001.png", 7)).filename().string();
  EXPECT_EQ(name, ".beauty.0001.tmp-" + thisHost() + "-" + std::to_string(::getpid()) + "-7.png");
  EXPECT_EQ(fs::path(temporaryName("/out/beauty.0001.png", 7)).parent_path(), "/out");
}

// A writer killed by SIGKILL half-way through its file leaves its temporary; the next write
// of that target removes it.
TEST(TemporaryNames, AKilledWritersTemporaryGoesWithTheNextWrite) {
  const fs::path directory = scratchDirectory("killed");
  const fs::path target = directory / "aovs.0003.exr";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    AtomicFile file(target.string());
    file.write(std::string(1000, 'x'));
    ::kill(::getpid(), SIGKILL);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const std::string left = ".aovs.0003.tmp-" + thisHost() + "-" + std::to_string(child) + "-";
  ASSERT_EQ(namesIn(directory).size(), 1u);
  EXPECT_EQ(namesIn(directory).begin()->rfind(left, 0), 0u) << *namesIn(directory).begin();
  writeFileAtomically(target.string(), std::string("whole"));
  EXPECT_EQ(namesIn(directory), std::set<std::string>{"aovs.0003.exr"});
  fs::remove_all(directory);
}

TEST(TemporaryNames, OnlyTheTargetsTemporariesOfGoneWritersAreRemoved) {
  const fs::path directory = scratchDirectory("kept");
  const pid_t sleeper = ::fork();
  ASSERT_GE(sleeper, 0);
  if (sleeper == 0) {
    ::pause();
    ::_exit(0);
  }
  const pid_t gone = goneProcessId();
  ASSERT_GT(gone, 0);
  const std::string host = thisHost();
  const std::string live = ".f.tmp-" + host + "-" + std::to_string(sleeper) + "-0.png";
  const std::string own = ".f.tmp-" + host + "-" + std::to_string(::getpid()) + "-0.png";
  const std::string dead = ".f.tmp-" + host + "-" + std::to_string(gone) + "-3.png";
  const std::string other_target = ".g.tmp-" + host + "-" + std::to_string(gone) + "-0.png";
  const std::string other_extension = ".f.tmp-" + host + "-" + std::to_string(gone) + "-0.exr";
  const std::string foreign_recent = ".f.tmp-render-node-07-" + std::to_string(gone) + "-0.png";
  const std::string foreign_old = ".f.tmp-render-node-08-" + std::to_string(gone) + "-0.png";
  const std::string not_a_temporary = ".f.tmp-notes.png";
  for (const std::string& name : {live, own, dead, other_target, other_extension, foreign_recent, not_a_temporary}) {
    touch(directory / name);
  }
  touch(directory / foreign_old, 2);
  removeStaleTemporaries((directory / "f.png").string());
  EXPECT_EQ(namesIn(directory), (std::set<std::string>{live, own, other_target, other_extension, foreign_recent,
                                                       not_a_temporary}));
  ::kill(sleeper, SIGKILL);
  ::waitpid(sleeper, nullptr, 0);
  removeStaleTemporaries((directory / "f.png").string());  // the sleeper is gone now
  EXPECT_EQ(namesIn(directory).count(live), 0u);
  EXPECT_EQ(namesIn(directory).count(own), 1u);
  fs::remove_all(directory);
}

// A name can lie (a process id reused, or seen from another PID namespace, a host of the
// same name): the lock its writer holds is what keeps a temporary.
TEST(TemporaryNames, ALockedTemporaryIsKeptWhateverItsNameSays) {
  const fs::path directory = scratchDirectory("locked");
  const pid_t gone = goneProcessId();
  ASSERT_GT(gone, 0);
  const fs::path temporary = directory / (".f.tmp-" + thisHost() + "-" + std::to_string(gone) + "-0.png");
  touch(temporary);
  const int holder = ::open(temporary.c_str(), O_RDONLY);
  ASSERT_GE(holder, 0);
  ASSERT_EQ(::flock(holder, LOCK_EX | LOCK_NB), 0);
  removeStaleTemporaries((directory / "f.png").string());
  EXPECT_TRUE(fs::exists(temporary));
  ::close(holder);
  removeStaleTemporaries((directory / "f.png").string());
  EXPECT_FALSE(fs::exists(temporary));
  fs::remove_all(directory);
}

// The file writer lists a directory once per process: a stale temporary found then goes
// with its target's next write, and files written later are not listed again.
TEST(TemporaryNames, TheWriterListsADirectoryOnce) {
  const fs::path directory = scratchDirectory("once");
  const pid_t gone = goneProcessId();
  ASSERT_GT(gone, 0);
  const std::string stale = ".a.tmp-" + thisHost() + "-" + std::to_string(gone) + "-0.png";
  touch(directory / stale);
  writeFileAtomically((directory / "b.png").string(), std::string("b"));  // lists the directory
  EXPECT_EQ(namesIn(directory), (std::set<std::string>{stale, "b.png"}));
  writeFileAtomically((directory / "a.png").string(), std::string("a"));
  EXPECT_EQ(namesIn(directory), (std::set<std::string>{"a.png", "b.png"}));
  fs::remove_all(directory);
}

}  // namespace
}  // namespace ffraster
