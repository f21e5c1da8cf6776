// Temporary names: the hidden files the atomic file writer (file_writer.h) writes before
// renaming them into place, and the removal of those a killed writer left behind.
//
// Contract: temporaryName(target, n) is ".<stem>.tmp-<host>-<pid>-<n><extension>" beside the
// target (the host name as gethostname gives it). removeStaleTemporaries(target) unlinks the
// temporaries of that target (exactly that stem and extension) whose writer is gone: written
// on this host by a process id that no longer exists, or written elsewhere and unmodified for
// kForeignTemporaryStaleAfter. A SIGKILL (Slurm after KillWait, the out-of-memory killer)
// cannot be caught, so its temporary stays until the next run that writes the same file.
// Safe: a temporary of a live process on this host is never touched (a reused process id
// only leaves a stale one in place); if a writer elsewhere were still writing after an hour
// without a byte, its rename fails (exit status 3) and no finished file changes. Other
// files, and temporaries of other targets, are left alone. Never throws.
#ifndef FFRASTER_IO_TEMPORARY_NAMES_H
#define FFRASTER_IO_TEMPORARY_NAMES_H

#include <chrono>
#include <string>

namespace ffraster {

inline constexpr std::chrono::hours kForeignTemporaryStaleAfter{1};

std::string temporaryName(const std::string& target, unsigned n);
void removeStaleTemporaries(const std::string& target) noexcept;

}  // namespace ffraster

#endif  // FFRASTER_IO_TEMPORARY_NAMES_H
