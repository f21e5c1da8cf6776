// The on-demand loader of the OpenImageIO module: see oiio_loader.h.
#include <io/oiio_loader.h>

#include <io/image_file.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#ifndef FFRASTER_INSTALL_LIBDIR
#define FFRASTER_INSTALL_LIBDIR "/usr/local/lib"
#endif
#ifndef FFRASTER_RELATIVE_LIBDIR
#define FFRASTER_RELATIVE_LIBDIR "lib"
#endif

namespace ffraster {

namespace {

constexpr const char* kModuleFile = "libffraster_oiio.so";

std::vector<std::string> candidatePaths() {
  std::vector<std::string> paths;
  if (const char* explicit_path = std::getenv("FFRASTER_OIIO_MODULE"); explicit_path && *explicit_path) {
    paths.push_back(explicit_path);
  }
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path directory = executable.parent_path();
    paths.push_back((directory / kModuleFile).string());
    paths.push_back((directory / ".." / FFRASTER_RELATIVE_LIBDIR / kModuleFile).lexically_normal().string());
  }
  paths.push_back((std::filesystem::path(FFRASTER_INSTALL_LIBDIR) / kModuleFile).string());
  return paths;
}

using ModuleEntry = const OiioModule* (*)();

const OiioModule* tryOpen(const std::string& path, std::string& reasons) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* reason = ::dlerror();
    reasons += "\n  " + (reason ? std::string(reason) : path + ": cannot open");
    return nullptr;
  }
  auto entry = reinterpret_cast<ModuleEntry>(::dlsym(handle, "ffraster_oiio_module"));
  const OiioModule* module = entry ? entry() : nullptr;
  if (!module || module->abi_version != kOiioModuleAbiVersion) {
    reasons += "\n  " + path + ": not a module of this ffraster build";
    ::dlclose(handle);
    return nullptr;
  }
  return module;  // kept open for the rest of the process
}

const OiioModule* openModule(std::string& reasons) {
  for (const std::string& path : candidatePaths()) {
    if (const OiioModule* module = tryOpen(path, reasons)) return module;
  }
  return nullptr;
}

}  // namespace

const OiioModule& oiioModule() {
  static std::once_flag once;
  static const OiioModule* module = nullptr;
  static std::string reasons;
  std::call_once(once, [] { module = openModule(reasons); });
  if (!module) {
    throw ImageFileError("formats other than PNG need OpenImageIO through " + std::string(kModuleFile) +
                         ", which could not be loaded:" + reasons);
  }
  return *module;
}

}  // namespace ffraster
