// Temporary names and the removal of stale ones: see temporary_names.h.
#include <io/temporary_names.h>

#include <cerrno>
#include <climits>
#include <filesystem>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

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
      const Writer writer = writerOf(entry->path().filename().string(), path);
      if (writer.pid > 0 && writerIsGone(writer, entry->path())) ::unlink(entry->path().c_str());
    }
  } catch (...) {  // a name that cannot be converted, no memory: the temporary only stays
  }
}

}  // namespace ffraster
