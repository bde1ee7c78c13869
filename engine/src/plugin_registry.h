// Finding, loading and checking plugin libraries.
#ifndef LADDER_ENGINE_PLUGIN_REGISTRY_H_
#define LADDER_ENGINE_PLUGIN_REGISTRY_H_

#include <sys/types.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ladder/plugin_abi.h"

namespace ladder {

/// "controller", "world" or "solver".
const char* KindName(int32_t kind);
/// Inverse of KindName; nullopt for anything else.
std::optional<ladder_kind> KindFromName(std::string_view name);
/// "double", "int", "bool" or "string".
const char* ParamTypeName(int32_t type);

/// An open shared library; dlclose()d when the last PluginInfo referring to it goes away.
class SharedLibrary {
 public:
  /// dlopen(RTLD_NOW | RTLD_LOCAL). @throws InputError naming the file and dlerror().
  explicit SharedLibrary(const std::string& path);
  ~SharedLibrary();
  SharedLibrary(const SharedLibrary&) = delete;
  SharedLibrary& operator=(const SharedLibrary&) = delete;
  /// nullptr when the symbol is absent.
  void* Symbol(const char* name) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  void* handle_;
};

/// How a plugin library was compiled, as its table says (ABI 1.2: build_flags). Each part is
/// nullopt ("unknown") for a table older than 1.2 or one that leaves build_flags 0.
struct PluginBuild {
  std::optional<bool> optimised;  ///< compiled with optimisation (__OPTIMIZE__: -O1 or higher)
  std::optional<bool> ndebug;     ///< compiled with NDEBUG (assert() off)
  /// "optimised", "not optimised" or "unknown", as `ladder plugins` shows it.
  std::string Summary() const;
};

/// One usable plugin: a validated table and the library that keeps it alive.
struct PluginInfo {
  std::string path;  ///< absolute path of the library file
  const ladder_plugin* table = nullptr;
  std::shared_ptr<SharedLibrary> library;

  ladder_kind kind() const { return static_cast<ladder_kind>(table->kind); }
  std::string_view name() const { return table->name; }
  std::string_view version() const { return table->version; }
  std::string_view description() const { return table->description; }
  const ladder_param_spec* FindParam(std::string_view name) const;
  /// Every parameter's default, in schema order (0 for string parameters).
  std::vector<double> DefaultValues() const;
  /// Every parameter's default text, in schema order ("" for the parameters that are not strings).
  std::vector<std::string> DefaultTexts() const;
  /// The default text of string parameter `index`; nullptr for the others.
  const char* DefaultText(uint32_t index) const;
  /// Whether the table is large enough to have the ABI 1.1 fields (string parameters).
  bool HasTextTable() const;
  /// The table's build_flags, read only when the table is large enough to hold them.
  PluginBuild Build() const;
  /// Whether it has its kind's functions for the paper's scene (ABI 1.0; a plugin of ABI 1.4 may
  /// have only the scene functions).
  bool HasPaperFunctions() const;
  /// Whether it has its kind's scene functions (ABI 1.4: controller_compute_scene, ...).
  bool HasSceneFunctions() const;
  /// The LADDER_SCENE_* bits it declares, 0 without scene functions (docs/scenes.md).
  uint32_t SceneSupport() const;
  /// The LADDER_REQUIRES_* bits it declares (ABI 1.5), 0 without scene functions.
  uint32_t SceneRequires() const;
  /// Whether it runs the paper's instance through its paper functions: it has them and requires
  /// nothing the paper's instance lacks (a plugin that does runs it through its scene functions).
  bool RunsPaperInstanceDirectly() const;
  /// Whether its instances may name exclusive resources (ABI 1.3: exclusive_resources is set).
  bool HasExclusiveResources() const;
};

/// Every LADDER_REQUIRES_* bit this ladder knows; a table with another is refused.
inline constexpr uint32_t kKnownSceneRequirements = LADDER_REQUIRES_MAX_ACCEL;

/// The environment variable that lets the loader use libraries it refuses as unsafe (below).
inline constexpr const char* kAllowInsecurePluginsEnv = "LADDER_ALLOW_INSECURE_PLUGINS";

/// Why loading the library at `path` would let someone else choose the code ladder runs, or
/// nullopt when it is safe: the file, or the folder it is in (as given, and after following
/// symbolic links), is writable by every user, or is owned by a user who is neither root, nor the
/// one running ladder, nor the owner of the running ladder executable (who can change that
/// anyway). Always nullopt when LADDER_ALLOW_INSECURE_PLUGINS=1. Checked before dlopen(), which
/// already runs the library's code.
std::optional<std::string> InsecureLibraryReason(const std::string& path);

/// A warning for a run that uses `plugin`, or "" when there is nothing to say: a plugin built
/// without optimisation runs many times slower than it could.
std::string UnoptimisedWarning(const PluginInfo& plugin);

/// The validated parameter values of one plugin, in schema order: `numbers[i]` is the value of a
/// double, int or bool parameter (0 for a string parameter), `texts[i]` the value of a string
/// parameter ("" for the others). `texts` may be empty when no parameter is a string.
struct ParamArguments {
  ParamArguments() = default;
  // Implicit on purpose: a plugin without string parameters is given its numbers alone.
  ParamArguments(std::vector<double> numbers_in)  // NOLINT(google-explicit-constructor)
      : numbers(std::move(numbers_in)) {}
  ParamArguments(std::vector<double> numbers_in, std::vector<std::string> texts_in)
      : numbers(std::move(numbers_in)), texts(std::move(texts_in)) {}
  std::vector<double> numbers;
  std::vector<std::string> texts;
};

/// Why a library on the search path is not in the registry.
struct SkippedLibrary {
  enum class Severity {
    kDebug,    ///< not a plugin at all (no entry symbol, not loadable): normal, say it quietly
    kWarning,  ///< looks like a plugin but is refused (ABI, malformed table, clash)
  };
  std::string path;
  Severity severity;
  std::string reason;
};

/// Checks a plugin table as the host of this ABI requires. Returns the reason it is unusable,
/// or nullopt if it is fine. Never reads past table->struct_size.
std::optional<std::string> ValidatePluginTable(const ladder_plugin* table);

/// Loads one library file and returns its plugin. @throws InputError with a sentence naming the
/// file and saying precisely why it is not a usable plugin.
PluginInfo LoadPluginLibrary(const std::string& path);

/// The plugins found on a search path. First hit wins: a plugin in an earlier folder shadows one
/// of the same kind and name in a later folder (both are kept, so that listings and runs can say
/// which copy is used); two libraries in the same folder that declare the same kind and name make
/// that name ambiguous, and asking for it is refused. A file reached twice (a folder listed twice,
/// a symbolic link) is one library, not two copies.
class PluginRegistry {
 public:
  /// The search path: `cli_dirs` in order, then LADDER_PLUGIN_PATH (colon-separated), then
  /// ../lib/ladder/plugins relative to the running executable.
  static std::vector<std::string> SearchPath(const std::vector<std::string>& cli_dirs);
  /// The same with another last folder: `default_dir` (a front end that is no executable of the
  /// install, such as the Python module, gives the folder beside its own library).
  static std::vector<std::string> SearchPath(const std::vector<std::string>& cli_dirs,
                                             const std::string& default_dir);

  /// Scans every folder in order (missing folders are noted and skipped).
  void Scan(const std::vector<std::string>& dirs);

  /// nullptr if there is no such plugin.
  const PluginInfo* Find(ladder_kind kind, std::string_view name) const;
  /// @throws InputError listing the known plugins of that kind and any refused libraries.
  const PluginInfo& Require(ladder_kind kind, std::string_view name) const;

  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  /// The copies of a plugin that a plugin of the same kind and name, found earlier on the search
  /// path, shadows; in search-path order.
  const std::vector<PluginInfo>& shadowed() const { return shadowed_; }
  /// The copies that `winner` (one of plugins()) shadows, in search-path order.
  std::vector<const PluginInfo*> ShadowedBy(const PluginInfo& winner) const;
  /// A warning for a run that uses `winner`, or "" when it is the only copy on the search path:
  /// it names the library used and those it shadows.
  std::string ShadowWarning(const PluginInfo& winner) const;
  const std::vector<SkippedLibrary>& skipped() const { return skipped_; }
  const std::vector<std::string>& searched_dirs() const { return dirs_; }
  std::vector<std::string> NamesOfKind(ladder_kind kind) const;

 private:
  struct Ambiguity {
    ladder_kind kind;
    std::string name;
    std::string first_path;
    std::string second_path;
  };
  struct LoadedFile {
    dev_t device;
    ino_t inode;
    std::string path;
  };
  std::vector<std::string> dirs_;
  std::vector<LoadedFile> loaded_files_;
  std::vector<PluginInfo> plugins_;
  std::vector<PluginInfo> shadowed_;
  std::vector<SkippedLibrary> skipped_;
  std::vector<Ambiguity> ambiguous_;
};

}  // namespace ladder

#endif  // LADDER_ENGINE_PLUGIN_REGISTRY_H_
