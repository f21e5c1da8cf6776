// Template part of image_file.h: the write-then-rename used by every output file.
#ifndef FFRASTER_IO_IMAGE_FILE_IMPL_H
#define FFRASTER_IO_IMAGE_FILE_IMPL_H

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace ffraster {

// The temporary keeps the target's extension so writers that choose by extension still work.
inline std::string temporaryPathFor(const std::string& path) {
  const std::filesystem::path target(path);
  std::filesystem::path temporary = target;
  temporary.replace_filename("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                             target.extension().string());
  return temporary.string();
}

template <typename WriteFn>
void writeAtomically(const std::string& path, WriteFn&& write) {
  const std::string temporary = temporaryPathFor(path);
  try {
    write(temporary);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw ImageFileError(path + ": cannot rename the finished file into place");
  }
}

}  // namespace ffraster

#endif  // FFRASTER_IO_IMAGE_FILE_IMPL_H
