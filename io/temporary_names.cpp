// Temporary names and the removal of stale ones: see temporary_names.h.
#include <io/temporary_names.h>

#include <cerrno>
#include <climits>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <mutex>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace ffraster {

namespace {

namespace fs = std::filesystem;

const std::string& hostName() {
  static const std::string name = [] {
    char buffer[HOST_NAME_MAX + 1] = {};
    if (::gethostname(buffer, sizeof buffer - 1) != 0) return std::string("localhost");
    return std::string(buffer);
  }();
  return name;
}

std::string prefixOf(const fs::path& target) { return "." + target.stem().string() + ".tmp-"; }

bool allDigits(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
}

struct Writer {
  std::string host;
  long pid = 0;
};

// The writer of `name` if it is a temporary of `target` ("<host>-<pid>-<n>" between the
// target's prefix and its extension), else a writer with pid 0.
Writer writerOf(const std::string& name, const fs::path& target) {
  const std::string prefix = prefixOf(target);
  const std::string extension = target.extension().string();
  if (name.size() <= prefix.size() + extension.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - extension.size(), extension.size(), extension) != 0) {
    return {};
  }
  const std::string middle = name.substr(prefix.size(), name.size() - prefix.size() - extension.size());
  const std::size_t counter_dash = middle.rfind('-');
  if (counter_dash == std::string::npos || counter_dash == 0 || !allDigits(middle.substr(counter_dash + 1))) return {};
  const std::size_t pid_dash = middle.rfind('-', counter_dash - 1);
  if (pid_dash == std::string::npos || pid_dash == 0) return {};
  const std::string pid = middle.substr(pid_dash + 1, counter_dash - pid_dash - 1);
  if (!allDigits(pid) || pid.size() > 9) return {};
  return {middle.substr(0, pid_dash), std::stol(pid)};
}

bool writerIsGone(const Writer& writer, const fs::path& temporary) {
  if (writer.host == hostName()) {
    return writer.pid != long(::getpid()) && ::kill(pid_t(writer.pid), 0) != 0 && errno == ESRCH;
  }
  struct stat status {};
  if (::lstat(temporary.c_str(), &status) != 0) return false;
  const auto age = std::chrono::system_clock::now() - std::chrono::system_clock::from_time_t(status.st_mtime);
  return age > kForeignTemporaryStaleAfter;
}

// Proof that no process still writes `temporary`: its writer holds an exclusive flock on
// it from creation to rename (AtomicFile), which the kernel releases when the writer dies,
// however it dies. A file that cannot be opened or locked is not proven stale.
bool nobodyHoldsItsLock(const fs::path& temporary) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

// Unlinks `temporary` if it is a temporary of `target` whose writer is gone.
bool removeIfStale(const fs::path& temporary, const fs::path& target) {
  const Writer writer = writerOf(temporary.filename().string(), target);
  if (writer.pid <= 0 || !writerIsGone(writer, temporary) || !nobodyHoldsItsLock(temporary)) return false;
  return ::unlink(temporary.c_str()) == 0;
}

bool looksLikeATemporary(const std::string& name) { return !name.empty() && name[0] == '.' && name.find(".tmp-") != std::string::npos; }

}  // namespace

std::string temporaryName(const std::string& target, unsigned n) {
  fs::path temporary(target);
  temporary.replace_filename(prefixOf(temporary) + hostName() + "-" + std::to_string(::getpid()) + "-" +
                             std::to_string(n) + temporary.extension().string());
  return temporary.string();
}

void removeStaleTemporaries(const std::string& target) noexcept {
  try {
    const fs::path path(target);
    const fs::path directory = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    std::error_code error;
    for (fs::directory_iterator entry(directory, error), end; !error && entry != end; entry.increment(error)) {
      removeIfStale(entry->path(), path);
    }
  } catch (...) {  // a name that cannot be converted, no memory: the temporary only stays
  }
}

// The directory is listed once per process (a long sequence writes thousands of files
// into one directory, perhaps over NFS): the temporaries it held then are kept in a list,
// and each write looks only at those of its own target.
void removeStaleTemporariesOnce(const std::string& target) noexcept {
  static std::mutex listing_mutex;
  static std::map<std::string, std::vector<fs::path>> temporaries_by_directory;
  try {
    const fs::path path(target);
    const fs::path directory = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    const std::lock_guard<std::mutex> lock(listing_mutex);
    auto [listed, first_time] = temporaries_by_directory.try_emplace(fs::absolute(directory).lexically_normal().string());
    if (first_time) {
      std::error_code error;
      for (fs::directory_iterator entry(directory, error), end; !error && entry != end; entry.increment(error)) {
        if (looksLikeATemporary(entry->path().filename().string())) listed->second.push_back(entry->path());
      }
    }
    std::vector<fs::path>& candidates = listed->second;
    for (std::size_t i = 0; i < candidates.size();) {
      if (removeIfStale(candidates[i], path)) {
        candidates[i] = candidates.back();
        candidates.pop_back();
      } else {
        ++i;
      }
    }
  } catch (...) {  // as removeStaleTemporaries
  }
}

}  // namespace ffraster
