#include "reports_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "error.h"
#include "version.h"

namespace ladder {

std::string ReportsModulePath() {
  if (const char* env = std::getenv("LADDER_REPORTS_MODULE"); env != nullptr && *env != '\0') {
    return env;
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(".") : exe.parent_path();
  return (dir / ".." / "lib" / "ladder" / "ladder-reports.so").lexically_normal().string();
}

const ladder_reports_module& ReportsModule(const std::string& command) {
  static std::mutex mutex;
  static const ladder_reports_module* loaded = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded != nullptr) return *loaded;
  const std::string path = ReportsModulePath();
  const std::string others =
      "; every other command works without it (the module draws with OpenCV)";
  auto refuse = [&](const std::string& why, const std::string& fix) {
    return RuntimeFailure("'ladder " + command + "' needs the reports module '" + path + "', " +
                          why + "; " + fix + others);
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw refuse(
        "which does not exist",
        "build it (cmake --build BUILD --target ladder_reports_module) or reinstall ladder, or "
        "point LADDER_REPORTS_MODULE at it");
  }
  dlerror();
  // Kept open until the process ends: the module's code may still run in atexit handlers.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw refuse("which cannot be loaded (" + std::string(why ? why : "unknown error") + ")",
                 "install what it names (a missing OpenCV or codec library: scripts/deps installs "
                 "them) or rebuild the module");
  }
  auto entry =
      reinterpret_cast<ladder_reports_module_entry_fn>(dlsym(handle, LADDER_REPORTS_MODULE_ENTRY));
  const ladder_reports_module* module =
      entry == nullptr ? nullptr : entry(LADDER_REPORTS_MODULE_VERSION);
  if (module == nullptr || module->struct_size < sizeof(ladder_reports_module)) {
    dlclose(handle);
    throw refuse(
        "which is not a reports module of version " + std::to_string(LADDER_REPORTS_MODULE_VERSION),
        "rebuild or reinstall ladder so that the module and the executable match");
  }
  const std::string mine = std::string(LADDER_VERSION) + " " + LADDER_GIT_DESCRIBE;
  if (module->engine_version == nullptr || mine != module->engine_version) {
    const std::string theirs = module->engine_version ? module->engine_version : "?";
    dlclose(handle);
    throw refuse("which was built from ladder " + theirs + ", not from this ladder (" + mine + ")",
                 "rebuild or reinstall ladder so that the module and the executable match");
  }
  loaded = module;
  return *loaded;
}

}  // namespace ladder
