#include "plugin_registry.h"

#include <dlfcn.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <system_error>

#include "error.h"
#include "text.h"

namespace ladder {
namespace fs = std::filesystem;

const char* KindName(int32_t kind) {
  switch (kind) {
    case LADDER_KIND_CONTROLLER:
      return "controller";
    case LADDER_KIND_WORLD:
      return "world";
    case LADDER_KIND_SOLVER:
      return "solver";
    default:
      return "unknown";
  }
}

std::optional<ladder_kind> KindFromName(std::string_view name) {
  if (name == "controller") return LADDER_KIND_CONTROLLER;
  if (name == "world") return LADDER_KIND_WORLD;
  if (name == "solver") return LADDER_KIND_SOLVER;
  return std::nullopt;
}

const char* ParamTypeName(int32_t type) {
  switch (type) {
    case LADDER_PARAM_DOUBLE:
      return "double";
    case LADDER_PARAM_INT:
      return "int";
    case LADDER_PARAM_BOOL:
      return "bool";
    case LADDER_PARAM_STRING:
      return "string";
    default:
      return "unknown";
  }
}

SharedLibrary::SharedLibrary(const std::string& path) : path_(path) {
  dlerror();
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw InputError("cannot load plugin library '" + path + "': " + (why ? why : "unknown error"));
  }
}

SharedLibrary::~SharedLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

void* SharedLibrary::Symbol(const char* name) const {
  return dlsym(handle_, name);
}

const ladder_param_spec* PluginInfo::FindParam(std::string_view name) const {
  for (uint32_t i = 0; i < table->param_count; ++i) {
    if (name == table->params[i].name) return &table->params[i];
  }
  return nullptr;
}

bool PluginInfo::HasTextTable() const {
  return table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_1;
}

const char* PluginInfo::DefaultText(uint32_t index) const {
  if (!HasTextTable() || table->param_default_texts == nullptr || index >= table->param_count) {
    return nullptr;
  }
  return table->param_default_texts[index];
}

std::vector<std::string> PluginInfo::DefaultTexts() const {
  std::vector<std::string> texts(table->param_count);
  for (uint32_t i = 0; i < table->param_count; ++i) {
    if (const char* t = DefaultText(i)) texts[i] = t;
  }
  return texts;
}

bool PluginInfo::HasPaperFunctions() const {
  switch (table->kind) {
    case LADDER_KIND_CONTROLLER:
      return table->controller_compute != nullptr;
    case LADDER_KIND_WORLD:
      return table->world_reset != nullptr;
    default:
      return table->solver_solve != nullptr;
  }
}

bool PluginInfo::HasSceneFunctions() const {
  if (table->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_4) return false;
  switch (table->kind) {
    case LADDER_KIND_CONTROLLER:
      return table->controller_compute_scene != nullptr;
    case LADDER_KIND_WORLD:
      return table->world_reset_scene != nullptr;
    default:
      return table->solver_solve_scene != nullptr;
  }
}

uint32_t PluginInfo::SceneSupport() const {
  return HasSceneFunctions() ? table->scene_support : 0u;
}

uint32_t PluginInfo::SceneRequires() const {
  return table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_5 && HasSceneFunctions()
             ? table->scene_requires
             : 0u;
}

bool PluginInfo::RunsPaperInstanceDirectly() const {
  return HasPaperFunctions() && SceneRequires() == 0;
}

bool PluginInfo::HasExclusiveResources() const {
  return table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_3 && table->exclusive_resources != nullptr;
}

PluginBuild PluginInfo::Build() const {
  PluginBuild build;
  if (table->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_2) return build;
  const uint32_t flags = table->build_flags;
  if ((flags & LADDER_BUILD_KNOWN) == 0) return build;
  build.optimised = (flags & LADDER_BUILD_OPTIMISED) != 0;
  build.ndebug = (flags & LADDER_BUILD_NDEBUG) != 0;
  return build;
}

std::string PluginBuild::Summary() const {
  if (!optimised) return "unknown";
  return *optimised ? "optimised" : "not optimised";
}

std::string UnoptimisedWarning(const PluginInfo& plugin) {
  const PluginBuild build = plugin.Build();
  if (!build.optimised || *build.optimised) return "";
  return std::string(KindName(plugin.kind())) + " '" + std::string(plugin.name()) + "' ('" +
         plugin.path +
         "') was built without optimisation and runs many times slower than it could; rebuild "
         "it with -DCMAKE_BUILD_TYPE=Release (cmake -S . -B build -DCMAKE_BUILD_TYPE=Release)";
}

std::vector<double> PluginInfo::DefaultValues() const {
  std::vector<double> values;
  for (uint32_t i = 0; i < table->param_count; ++i)
    values.push_back(table->params[i].type == LADDER_PARAM_STRING ? 0.0
                                                                  : table->params[i].default_value);
  return values;
}

namespace {

bool IsIntegral(double v) {
  return std::isfinite(v) && v == std::floor(v);
}

// `has_text_table`: the table has the ABI 1.1 fields; `default_text`: its default text for this
// parameter (nullptr if none).
std::optional<std::string> ValidateParam(const ladder_param_spec& p, uint32_t index,
                                         bool has_text_table, const char* default_text) {
  const std::string where = "parameter #" + std::to_string(index);
  if (p.name == nullptr || !IsIdentifier(p.name)) {
    return where + " has a name that is not an identifier";
  }
  const std::string name = std::string("parameter '") + p.name + "'";
  if (p.type != LADDER_PARAM_DOUBLE && p.type != LADDER_PARAM_INT && p.type != LADDER_PARAM_BOOL &&
      p.type != LADDER_PARAM_STRING) {
    return name + " has unknown type code " + std::to_string(p.type);
  }
  if (p.doc == nullptr) return name + " has no doc string";
  if (p.type == LADDER_PARAM_STRING) {
    if (!has_text_table) {
      return name + " is a string, which needs plugin ABI 1.1, but the plugin table has the 1.0 " +
             "size; rebuild the plugin against this ladder's SDK";
    }
    if (default_text == nullptr) return name + " is a string but has no default text";
    return std::nullopt;
  }
  if (std::isnan(p.min_value) || std::isnan(p.max_value) || p.min_value > p.max_value) {
    return name + " has an empty or invalid range";
  }
  if (!std::isfinite(p.default_value) || p.default_value < p.min_value ||
      p.default_value > p.max_value) {
    return name + " has default " + FormatNumber(p.default_value) + " outside its range [" +
           FormatNumber(p.min_value) + ", " + FormatNumber(p.max_value) + "]";
  }
  if (p.type == LADDER_PARAM_INT && !IsIntegral(p.default_value)) {
    return name + " is an int but its default is not an integer";
  }
  if (p.type == LADDER_PARAM_BOOL && p.default_value != 0.0 && p.default_value != 1.0) {
    return name + " is a bool but its default is not 0 or 1";
  }
  return std::nullopt;
}

std::string Octal(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

// "user 'alice' (uid 1000)", or "uid 1000" for a user without a name.
std::string UserName(uid_t uid) {
  struct passwd entry {};
  struct passwd* found = nullptr;
  char buffer[1024];
  if (getpwuid_r(uid, &entry, buffer, sizeof buffer, &found) == 0 && found != nullptr) {
    return "user '" + std::string(found->pw_name) + "' (uid " + std::to_string(uid) + ")";
  }
  return "uid " + std::to_string(uid);
}

// Root, the user running ladder, and the owner of the running executable (who could replace
// ladder itself, so trusting their plugins adds nothing): a build tree checked out by one user
// and tested by root stays usable.
bool TrustedOwner(uid_t uid) {
  if (uid == 0 || uid == geteuid()) return true;
  struct stat exe {};
  return stat("/proc/self/exe", &exe) == 0 && exe.st_uid == uid;
}

// The reason `path` (a library, or the folder holding one: `what`) must not be trusted, if any.
std::optional<std::string> UnsafeOwnerOrMode(const std::string& path, const std::string& what,
                                             const std::string& fix_mode) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return std::nullopt;  // missing: the loader says so itself
  if ((st.st_mode & S_IWOTH) != 0) {
    return what + " '" + path + "' is writable by every user (mode " + Octal(st.st_mode) +
           "), so anyone could change the code ladder would run; " + fix_mode;
  }
  if (!TrustedOwner(st.st_uid)) {
    return what + " '" + path + "' is owned by " + UserName(st.st_uid) +
           ", who is neither root nor you (" + UserName(geteuid()) +
           "), so that user could change the code ladder would run; have it owned by you or "
           "root (chown),";
  }
  return std::nullopt;
}

struct LoadOutcome {
  std::optional<PluginInfo> plugin;
  SkippedLibrary::Severity severity = SkippedLibrary::Severity::kWarning;
  std::string reason;
};

LoadOutcome TryLoad(const std::string& path) {
  LoadOutcome out;
  if (auto unsafe = InsecureLibraryReason(path)) {
    out.reason = *unsafe;
    return out;
  }
  std::shared_ptr<SharedLibrary> library;
  try {
    library = std::make_shared<SharedLibrary>(path);
  } catch (const InputError& e) {
    const std::string what = e.what();
    // A file that is not a loadable ELF object is simply not a plugin; a real library that fails
    // to load (missing dependency, undefined symbol) is worth a warning.
    const bool not_elf = what.find("invalid ELF header") != std::string::npos ||
                         what.find("file too short") != std::string::npos;
    out.severity = not_elf ? SkippedLibrary::Severity::kDebug : SkippedLibrary::Severity::kWarning;
    out.reason = not_elf ? "not a shared library" : what;
    return out;
  }
  void* symbol = library->Symbol(LADDER_ENTRY_SYMBOL);
  if (symbol == nullptr) {
    out.severity = SkippedLibrary::Severity::kDebug;
    out.reason = "not a ladder plugin: it does not export the entry symbol " +
                 std::string(LADDER_ENTRY_SYMBOL);
    return out;
  }
  auto entry = reinterpret_cast<ladder_plugin_entry_fn>(symbol);
  const ladder_plugin* table = entry(LADDER_ABI_MAJOR);
  if (auto problem = ValidatePluginTable(table)) {
    out.reason = *problem;
    return out;
  }
  PluginInfo info;
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  info.path = ec ? path : absolute.lexically_normal().string();
  info.table = table;
  info.library = std::move(library);
  out.plugin = std::move(info);
  return out;
}

}  // namespace

std::optional<std::string> InsecureLibraryReason(const std::string& path) {
  if (const char* allow = std::getenv(kAllowInsecurePluginsEnv);
      allow != nullptr && std::string_view(allow) == "1") {
    return std::nullopt;
  }
  const std::string fix = std::string(" or set ") + kAllowInsecurePluginsEnv +
                          "=1 to load it anyway (only if you trust every user of this machine)";
  auto refused = [&](const std::string& reason) { return "refused as unsafe: " + reason + fix; };
  if (auto problem = UnsafeOwnerOrMode(path, "the library",
                                       "remove that permission (chmod o-w '" + path + "'),")) {
    return refused(*problem);
  }
  std::error_code ec;
  std::set<std::string> folders;
  const fs::path given = fs::path(path).parent_path();
  folders.insert(given.empty() ? std::string(".") : given.string());
  const fs::path real = fs::canonical(path, ec);
  if (!ec) folders.insert(real.parent_path().string());
  for (const std::string& folder : folders) {
    if (auto problem = UnsafeOwnerOrMode(folder, "the folder holding it",
                                         "move the library into a folder only you can write (or "
                                         "chmod o-w '" +
                                             folder + "'),")) {
      return refused(*problem);
    }
  }
  return std::nullopt;
}

std::optional<std::string> ValidatePluginTable(const ladder_plugin* table) {
  if (table == nullptr) return std::string("its entry point returned no plugin table (NULL)");
  if (table->abi_major != LADDER_ABI_MAJOR) {
    return "it was built for plugin ABI " + std::to_string(table->abi_major) + "." +
           std::to_string(table->abi_minor) + " but this ladder speaks ABI " +
           std::to_string(LADDER_ABI_MAJOR) + "." + std::to_string(LADDER_ABI_MINOR) +
           "; rebuild the plugin against this ladder's SDK";
  }
  if (table->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_0) {
    return "its plugin table is " + std::to_string(table->struct_size) +
           " bytes, smaller than the " + std::to_string(LADDER_PLUGIN_MIN_SIZE_V1_0) +
           " bytes ABI " + std::to_string(LADDER_ABI_MAJOR) +
           ".0 requires; rebuild the plugin against this ladder's SDK";
  }
  if (table->kind != LADDER_KIND_CONTROLLER && table->kind != LADDER_KIND_WORLD &&
      table->kind != LADDER_KIND_SOLVER) {
    return "its plugin table has unknown kind code " + std::to_string(table->kind);
  }
  if (table->name == nullptr || !IsIdentifier(table->name)) {
    return std::string("its plugin name is missing or not an identifier ([A-Za-z_][A-Za-z0-9_]*)");
  }
  const std::string who = std::string(KindName(table->kind)) + " '" + table->name + "'";
  if (table->version == nullptr || table->description == nullptr) {
    return who + " has no version or description string";
  }
  if (table->create == nullptr || table->destroy == nullptr) {
    return who + " has no create or destroy function";
  }
  // ABI 1.4: a kind's scene functions may stand in for its paper functions.
  const bool scenes = table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_4;
  const bool scene_controller = scenes && table->controller_compute_scene != nullptr;
  const bool scene_world =
      scenes && table->world_reset_scene != nullptr && table->world_step_scene != nullptr;
  const bool any_scene_world =
      scenes && (table->world_reset_scene != nullptr || table->world_step_scene != nullptr);
  const bool scene_solver = scenes && table->solver_solve_scene != nullptr;
  const bool controller = table->controller_compute != nullptr;
  const bool world = table->world_reset != nullptr && table->world_step != nullptr;
  const bool any_world = table->world_reset != nullptr || table->world_step != nullptr;
  const bool solver = table->solver_solve != nullptr;
  if ((table->kind == LADDER_KIND_CONTROLLER && !controller && !scene_controller) ||
      (table->kind == LADDER_KIND_WORLD && !world && !scene_world) ||
      (table->kind == LADDER_KIND_SOLVER && !solver && !scene_solver)) {
    return who + " lacks the functions its kind requires";
  }
  if ((any_world && !world) || (any_scene_world && !scene_world)) {
    return who + " sets only one of a world's reset and step functions; set both";
  }
  if ((table->kind != LADDER_KIND_CONTROLLER && (controller || scene_controller)) ||
      (table->kind != LADDER_KIND_WORLD && (any_world || any_scene_world)) ||
      (table->kind != LADDER_KIND_SOLVER && (solver || scene_solver))) {
    return who + " sets functions of another kind; a table serves exactly one kind";
  }
  // ABI 1.5: what it requires of a scene, which only a plugin with scene functions can state.
  const uint32_t requires_bits =
      table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_5 ? table->scene_requires : 0u;
  if (requires_bits != 0) {
    const bool has_scene = table->kind == LADDER_KIND_CONTROLLER ? scene_controller
                           : table->kind == LADDER_KIND_WORLD    ? scene_world
                                                                 : scene_solver;
    if (!has_scene) {
      return who +
             " states what it requires of a scene (scene_requires) but has no scene functions; "
             "give it its kind's scene functions or set scene_requires to 0";
    }
    if ((requires_bits & ~kKnownSceneRequirements) != 0) {
      return who + " requires something of a scene this ladder does not know (scene_requires " +
             std::to_string(requires_bits) +
             "; known bits: " + std::to_string(kKnownSceneRequirements) +
             "); run it with the ladder it was built for";
    }
  }
  if (table->param_count > 0 && table->params == nullptr) {
    return who + " declares " + std::to_string(table->param_count) + " parameters but no schema";
  }
  const bool has_text_table = table->struct_size >= LADDER_PLUGIN_MIN_SIZE_V1_1;
  bool any_string = false;
  for (uint32_t i = 0; i < table->param_count; ++i) {
    any_string = any_string || table->params[i].type == LADDER_PARAM_STRING;
  }
  if (any_string && has_text_table &&
      (table->param_default_texts == nullptr || table->create_with_texts == nullptr)) {
    return who + " declares string parameters but no default texts or no create_with_texts";
  }
  std::set<std::string> seen;
  for (uint32_t i = 0; i < table->param_count; ++i) {
    const char* default_text = has_text_table && table->param_default_texts != nullptr
                                   ? table->param_default_texts[i]
                                   : nullptr;
    if (auto problem = ValidateParam(table->params[i], i, has_text_table, default_text)) {
      return who + ": " + *problem;
    }
    if (!seen.insert(table->params[i].name).second) {
      return who + " declares parameter '" + std::string(table->params[i].name) + "' twice";
    }
    if (std::string_view(table->params[i].name) == "plugin") {
      return who + " declares a parameter named 'plugin', which is reserved";
    }
  }
  return std::nullopt;
}

PluginInfo LoadPluginLibrary(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError("plugin library '" + path + "' does not exist or is not a regular file");
  }
  LoadOutcome outcome = TryLoad(path);
  if (!outcome.plugin) {
    throw InputError("'" + path + "' is not a usable ladder plugin: " + outcome.reason);
  }
  return std::move(*outcome.plugin);
}

std::vector<std::string> PluginRegistry::SearchPath(const std::vector<std::string>& cli_dirs) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return SearchPath(
      cli_dirs,
      ec ? std::string()
         : (exe.parent_path() / ".." / "lib" / "ladder" / "plugins").lexically_normal().string());
}

std::vector<std::string> PluginRegistry::SearchPath(const std::vector<std::string>& cli_dirs,
                                                    const std::string& default_dir) {
  std::vector<std::string> dirs = cli_dirs;
  if (const char* env = std::getenv("LADDER_PLUGIN_PATH")) {
    for (const std::string& part : Split(env, ':')) {
      if (!part.empty()) dirs.push_back(part);
    }
  }
  if (!default_dir.empty()) dirs.push_back(default_dir);
  return dirs;
}

void PluginRegistry::Scan(const std::vector<std::string>& dirs) {
  for (const std::string& dir : dirs) {
    dirs_.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      skipped_.push_back({dir, SkippedLibrary::Severity::kDebug, "plugin folder does not exist"});
      continue;
    }
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".so" && entry.is_regular_file(ec)) {
        files.push_back(entry.path().string());
      }
    }
    std::sort(files.begin(), files.end());
    std::vector<size_t> in_this_dir;
    for (const std::string& file : files) {
      // A folder listed twice, or a link to a library already loaded: the same library, not a
      // second copy.
      struct stat st {};
      const bool identified = stat(file.c_str(), &st) == 0;
      if (identified) {
        const auto same = std::find_if(
            loaded_files_.begin(), loaded_files_.end(),
            [&](const LoadedFile& f) { return f.device == st.st_dev && f.inode == st.st_ino; });
        if (same != loaded_files_.end()) {
          skipped_.push_back({file, SkippedLibrary::Severity::kDebug,
                              "the same file as '" + same->path + "', loaded already"});
          continue;
        }
      }
      LoadOutcome outcome = TryLoad(file);
      if (outcome.plugin && identified) {
        loaded_files_.push_back({st.st_dev, st.st_ino, outcome.plugin->path});
      }
      if (!outcome.plugin) {
        skipped_.push_back({file, outcome.severity, outcome.reason});
        continue;
      }
      PluginInfo& info = *outcome.plugin;
      const PluginInfo* same_dir = nullptr;
      for (size_t i : in_this_dir) {
        if (plugins_[i].kind() == info.kind() && plugins_[i].name() == info.name()) {
          same_dir = &plugins_[i];
        }
      }
      if (same_dir != nullptr) {
        ambiguous_.push_back({info.kind(), std::string(info.name()), same_dir->path, info.path});
        skipped_.push_back({file, SkippedLibrary::Severity::kWarning,
                            "name clash: " + std::string(KindName(info.kind())) + " '" +
                                std::string(info.name()) + "' is also declared by '" +
                                same_dir->path + "' in the same folder; remove one of them"});
        continue;
      }
      if (const PluginInfo* earlier = Find(info.kind(), info.name())) {
        skipped_.push_back(
            {file, SkippedLibrary::Severity::kDebug,
             "shadowed by '" + earlier->path + "', found earlier on the search path"});
        shadowed_.push_back(std::move(info));
        continue;
      }
      in_this_dir.push_back(plugins_.size());
      plugins_.push_back(std::move(info));
    }
  }
}

const PluginInfo* PluginRegistry::Find(ladder_kind kind, std::string_view name) const {
  for (const PluginInfo& p : plugins_) {
    if (p.kind() == kind && p.name() == name) return &p;
  }
  return nullptr;
}

std::vector<const PluginInfo*> PluginRegistry::ShadowedBy(const PluginInfo& winner) const {
  std::vector<const PluginInfo*> copies;
  for (const PluginInfo& p : shadowed_) {
    if (p.kind() == winner.kind() && p.name() == winner.name()) copies.push_back(&p);
  }
  return copies;
}

std::string PluginRegistry::ShadowWarning(const PluginInfo& winner) const {
  const std::vector<const PluginInfo*> copies = ShadowedBy(winner);
  if (copies.empty()) return "";
  std::vector<std::string> others;
  others.reserve(copies.size());
  for (const PluginInfo* p : copies) others.push_back("'" + p->path + "'");
  return std::string(KindName(winner.kind())) + " '" + std::string(winner.name()) + "' is on " +
         "the search path " + std::to_string(copies.size() + 1) + " times: '" + winner.path +
         "' is used, found first; " + Join(others, ", ") + (copies.size() == 1 ? " is" : " are") +
         " not; remove the copy you do not mean, or put the folder of the one you mean first "
         "(--plugin-path, LADDER_PLUGIN_PATH)";
}

std::vector<std::string> PluginRegistry::NamesOfKind(ladder_kind kind) const {
  std::vector<std::string> names;
  for (const PluginInfo& p : plugins_) {
    if (p.kind() == kind) names.emplace_back(p.name());
  }
  std::sort(names.begin(), names.end());
  return names;
}

const PluginInfo& PluginRegistry::Require(ladder_kind kind, std::string_view name) const {
  for (const Ambiguity& a : ambiguous_) {
    if (a.kind == kind && a.name == name) {
      throw InputError(std::string(KindName(kind)) + " plugin '" + std::string(name) +
                       "' is ambiguous: both '" + a.first_path + "' and '" + a.second_path +
                       "' declare it; remove one of them from the plugin folder");
    }
  }
  if (const PluginInfo* p = Find(kind, name)) return *p;
  std::ostringstream msg;
  msg << "unknown " << KindName(kind) << " plugin '" << name << "'";
  const std::vector<std::string> names = NamesOfKind(kind);
  if (names.empty()) {
    msg << "; no " << KindName(kind) << " plugins were found";
  } else {
    msg << "; known " << KindName(kind) << "s: " << Join(names, ", ");
  }
  msg << " (searched: " << (dirs_.empty() ? std::string("nothing") : Join(dirs_, ":")) << ")";
  std::vector<std::string> refused;
  for (const SkippedLibrary& s : skipped_) {
    if (s.severity == SkippedLibrary::Severity::kWarning)
      refused.push_back(s.path + ": " + s.reason);
  }
  if (!refused.empty()) {
    msg << "; refused on the path: " << refused.front();
    if (refused.size() > 1) {
      msg << " (and " << refused.size() - 1 << " more, see 'ladder plugins --verbose')";
    }
  }
  throw InputError(msg.str());
}

}  // namespace ladder
