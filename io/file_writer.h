// The one writer for every output file (PNG, EXR, PLY and the formats through OpenImageIO).
//
// Contract: an AtomicFile writes to a hidden temporary beside the target
// (".<stem>.tmp-<host>-<pid>-<n><extension>", io/temporary_names.h: same directory so the
// rename cannot cross file systems, same extension for writers that choose by it), after
// removing the temporaries of the same target that a killed writer left behind. Every write and seek is checked
// (short writes and EINTR retried). Every few megabytes a background thread fdatasyncs what
// is written so far, so the disk works while the caller encodes the rest and commit() waits
// only for the tail; an error of such a flush fails the next write or the commit.
// commit() fsyncs the file, closes it (checked), renames it over the target and fsyncs the
// directory. On any failure, or when the AtomicFile is
// destroyed without commit(), the temporary is removed and an existing target is left
// byte-identical. Failures throw IoError whose message names the target file and the
// system's reason (strerror: "No space left on device", "File too large", ...).
//
// Temporaries in flight are kept in a fixed registry: installTemporaryCleanupOnSignals()
// makes SIGINT and SIGTERM (taken by a thread of their own, with sigwait) unlink them and
// _exit(128 + signal), so an interrupted run leaves no temporary behind (the finished files
// stay as they are); a temporary is created, and renamed into place, under a lock the
// cleanup takes first, so none is created or renamed behind its back. It must be called before any other thread is started (the
// signals are blocked in the threads it starts later). The tool installs it first thing
// in main; a library user may or may not.
#ifndef FFRASTER_IO_FILE_WRITER_H
#define FFRASTER_IO_FILE_WRITER_H

#include <cstddef>
#include <cstdint>
#include <future>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ffraster {

// A failure of the file system while writing or reading a file: retryable (exit status 3),
// unlike a bad input. The message starts with the file's name.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  // Creates the temporary (mode 0666 less the umask, like any new file). Throws IoError.
  explicit AtomicFile(std::string target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Without commit(): closes and removes the temporary; never throws.
  ~AtomicFile();

  void write(const void* data, std::size_t size);
  void write(std::string_view bytes) { write(bytes.data(), bytes.size()); }
  // Random access, for formats that patch a table after the data (OpenEXR's line offsets).
  void seek(std::uint64_t offset);
  std::uint64_t tell() const { return position_; }

  // fsync, close, rename into place, fsync the directory. Throws IoError (the temporary is
  // removed, the target untouched unless the rename itself succeeded).
  void commit();

  const std::string& target() const { return target_; }
  const std::string& temporaryPath() const { return temporary_; }

 private:
  [[noreturn]] void fail(const char* what, int error_number);
  void startFlush();
  void finishFlush();
  void discard() noexcept;

  std::string target_;
  std::string temporary_;
  int fd_ = -1;
  int slot_ = -1;  // registry slot, -1 when not registered
  std::uint64_t position_ = 0;
  std::uint64_t flushed_ = 0;  // bytes before this were flushed or are being flushed
  std::future<int> flush_;          // the background fdatasync in flight: its errno, or 0
  bool committed_ = false;
};

// The whole file at once.
void writeFileAtomically(const std::string& target, const void* data, std::size_t size);
inline void writeFileAtomically(const std::string& target, std::string_view bytes) {
  writeFileAtomically(target, bytes.data(), bytes.size());
}

// SIGINT and SIGTERM: unlink every temporary in flight, then _exit(128 + signal).
void installTemporaryCleanupOnSignals();

// "<path>: <strerror(error_number)>", the message every IoError carries.
std::string systemErrorMessage(const std::string& path, int error_number);

}  // namespace ffraster

#endif  // FFRASTER_IO_FILE_WRITER_H
