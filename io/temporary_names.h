// Temporary names: the hidden files the atomic file writer (file_writer.h) writes before
// renaming them into place, and the removal of those a killed writer left behind.
//
// Contract: temporaryName(target, n) is ".<stem>.tmp-<host>-<pid>-<n><extension>" beside the
// target (the host name as gethostname gives it). The writer holds an exclusive flock on its
// temporary from creation until it is renamed into place (AtomicFile). A SIGKILL (Slurm after
// KillWait, the out-of-memory killer) cannot be caught, so its temporary stays until the next
// run that writes the same file: removeStaleTemporaries(target) unlinks the temporaries of
// that target (exactly that stem and extension) whose writer is gone, which takes both
//   - a sign: written on this host by a process id that no longer exists, or written
//     elsewhere and unmodified for kForeignTemporaryStaleAfter; and
//   - the proof: nobody holds its lock (the kernel drops a lock when its holder dies).
// So a live writer's temporary is never removed, even from another PID namespace or a host
// of the same name; a file whose lock cannot be tested (a file system without flock) stays.
// removeStaleTemporariesOnce does the same from a listing of the target's directory made
// once per process (the file writer's call: no directory scan per file of a sequence).
// Other files, and temporaries of other targets, are left alone. Never throws.
#ifndef FFRASTER_IO_TEMPORARY_NAMES_H
#define FFRASTER_IO_TEMPORARY_NAMES_H

#include <chrono>
#include <string>

namespace ffraster {

inline constexpr std::chrono::hours kForeignTemporaryStaleAfter{1};

std::string temporaryName(const std::string& target, unsigned n);
void removeStaleTemporaries(const std::string& target) noexcept;
void removeStaleTemporariesOnce(const std::string& target) noexcept;

}  // namespace ffraster

#endif  // FFRASTER_IO_TEMPORARY_NAMES_H
