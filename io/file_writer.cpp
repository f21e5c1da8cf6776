// The atomic file writer and its registry of temporaries for the signal cleanup: see file_writer.h.
#include <io/file_writer.h>

#include <io/temporary_names.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <system_error>
#include <thread>
#include <unistd.h>

namespace ffraster {

namespace {

// The registry: a fixed array the cleanup can walk without allocation. A slot
// is claimed (kFree -> kFilling) by compare-and-swap, its path copied, then published
// (kLive). The cleanup unlinks only live slots. A slot is released after the rename, both
// under the creation lock, so the cleanup sees a finished file either still as a
// temporary (and the rename then never happens) or already released.
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };

struct TemporarySlot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX]{};  // initialised, so the registry is constant-initialised: zeros in .bss, no start-up writes (64 page faults)
};

constexpr int kSlotCount = 64;
TemporarySlot g_temporaries[kSlotCount];
static_assert(std::atomic<int>::is_always_lock_free, "the registry is read without locks");

// Returns the slot or -1 when the registry is full or the path too long; such a temporary
// is still written safely, only not removed by a signal.
int registerTemporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlotCount; ++i) {
    int expected = kFree;
    if (g_temporaries[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
      g_temporaries[i].state.store(kLive);
      return i;
    }
  }
  return -1;
}

void releaseTemporary(int slot) {
  if (slot >= 0) g_temporaries[slot].state.store(kFree);
}

// Held while a temporary is registered and created, and while a finished one is renamed
// into place and released. The cleanup thread takes it and never gives it back, so once it
// has started no other thread can be half-way through creating a temporary it would miss
// (a signal handler could not wait for that: another core may be inside open(O_CREAT)
// while the handler unlinks), nor rename one it has just unlinked.
std::mutex g_creation;

[[noreturn]] void removeTemporariesAndExit(int signal_number) {
  g_creation.lock();
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load() == kLive) ::unlink(slot.path);
  }
  ::_exit(128 + signal_number);
}

std::string uniqueTemporaryName(const std::string& target, unsigned attempt) {
  static std::atomic<unsigned> counter{0};
  return temporaryName(target, counter.fetch_add(1) + attempt);
}

std::string directoryOf(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// After the rename: makes the new directory entry durable. Some file systems cannot fsync a
// directory (EINVAL); the file itself is already synced there.
void syncDirectory(const std::string& target) {
  const std::string directory = directoryOf(target);
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError(systemErrorMessage(target, errno) + " (opening the directory to sync it)");
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0 && error != EINVAL) {
    throw IoError(systemErrorMessage(target, error) + " (syncing the directory)");
  }
}

}  // namespace

std::string systemErrorMessage(const std::string& path, int error_number) {
  return path + ": " + std::strerror(error_number);
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  removeStaleTemporariesOnce(target_);
  for (unsigned attempt = 0;; ++attempt) {
    temporary_ = uniqueTemporaryName(target_, attempt);
    int error = 0;
    {
      // Registered before it exists, and both under the creation lock, so the cleanup on a
      // signal sees every temporary that exists.
      const std::lock_guard<std::mutex> creating(g_creation);
      slot_ = registerTemporary(temporary_);
      fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) {
        // Held until the rename (commit keeps a duplicate of the descriptor across it): a
        // later run removes this temporary only once nobody holds the lock (temporary_names.h).
        ::flock(fd_, LOCK_EX | LOCK_NB);
        return;
      }
      error = errno;
      releaseTemporary(slot_);
      slot_ = -1;
    }
    if (error != EEXIST || attempt > 100) throw IoError(systemErrorMessage(target_, error));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (flush_.valid()) flush_.wait();  // the flush uses the descriptor until it returns
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  releaseTemporary(slot_);
  slot_ = -1;
}

void AtomicFile::fail(const char* what, int error_number) {
  discard();
  std::string message = systemErrorMessage(target_, error_number);
  if (what) message += std::string(" (") + what + ")";
  throw IoError(message);
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (fd_ < 0) throw IoError(target_ + ": write after the file was closed");
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd_, bytes, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail(nullptr, errno);
    }
    if (written == 0) fail(nullptr, ENOSPC);  // a regular file makes progress or says why
    bytes += written;
    size -= std::size_t(written);
    position_ += std::uint64_t(written);
  }
  startFlush();
}

// Once a few megabytes are written since the last flush began, and it has ended, flushes
// them on a thread of its own: fdatasync, not sync_file_range, because on a virtual disk
// what costs is the cache flush (about 1 ms a megabyte here, even for data the kernel has
// already written back), and only an fdatasync asks for it. A 32 MB AOV file: commit()'s
// fsync 27 ms with sync_file_range every 4 MiB, a 4 ms wait for the last flush with this.
// A flush's error is this file's error (a later fsync on the descriptor would not report
// it again), so it fails the file.
void AtomicFile::startFlush() {
  constexpr std::uint64_t kFlushBytes = std::uint64_t{4} << 20;
  if (position_ < flushed_ + kFlushBytes) return;
  if (flush_.valid()) {
    if (flush_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    finishFlush();
  }
  const int fd = fd_;
  try {
    flush_ = std::async(std::launch::async, [fd] { return ::fdatasync(fd) == 0 ? 0 : errno; });
  } catch (const std::system_error&) {
    return;  // no thread to spare: commit()'s fsync does it all
  }
  flushed_ = position_;
}

// Waits for the flush in flight, if any, and fails the file if it failed.
void AtomicFile::finishFlush() {
  if (!flush_.valid()) return;
  const int error = flush_.get();
  if (error != 0) fail("syncing", error);
}

void AtomicFile::seek(std::uint64_t offset) {
  if (fd_ < 0) throw IoError(target_ + ": seek after the file was closed");
  if (::lseek(fd_, off_t(offset), SEEK_SET) < 0) fail("seeking", errno);
  position_ = offset;
  flushed_ = std::min(flushed_, offset);
}

void AtomicFile::commit() {
  if (fd_ < 0) throw IoError(target_ + ": commit after the file was closed");
  finishFlush();
  if (::fsync(fd_) != 0) fail("syncing", errno);
  // The temporary's lock lives on in the duplicate until the file is renamed.
  const int lock_fd = ::dup(fd_);
  const int result = ::close(fd_);
  fd_ = -1;
  if (result != 0) {
    if (lock_fd >= 0) ::close(lock_fd);
    fail("closing", errno);
  }
  struct LockRelease {
    int fd;
    ~LockRelease() {
      if (fd >= 0) ::close(fd);
    }
  } release_lock{lock_fd};
  {
    // The signal cleanup takes this lock and never gives it back: it either unlinks the
    // temporary first (this thread then waits here until the process exits with the
    // signal's status) or finds the slot released. Without the lock, a SIGTERM could
    // unlink the temporary just before the rename, which then failed, and the process
    // exited 3 (an I/O error) instead of 128 + SIGTERM.
    const std::lock_guard<std::mutex> renaming(g_creation);
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) fail("renaming the finished file into place", errno);
    committed_ = true;
    releaseTemporary(slot_);
    slot_ = -1;
  }
  syncDirectory(target_);
}

void writeFileAtomically(const std::string& target, const void* data, std::size_t size) {
  AtomicFile file(target);
  file.write(data, size);
  file.commit();
}

// SIGINT and SIGTERM are blocked in the calling thread and so in every thread it starts
// later, and taken by one thread of their own with sigwait: the cleanup then runs as
// ordinary code and can take the creation lock. Called first thing in main, before any
// other thread exists.
void installTemporaryCleanupOnSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  if (::pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) return;  // keep the default actions
  std::thread([signals] {
    int signal_number = 0;
    while (::sigwait(&signals, &signal_number) != 0) {
    }
    removeTemporariesAndExit(signal_number);
  }).detach();
}

}  // namespace ffraster
