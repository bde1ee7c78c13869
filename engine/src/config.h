// Experiment configs: TOML files plus --set overrides, checked against the plugin schemas before
// anything runs (docs/user-guide.md, "Configs").
#ifndef LADDER_ENGINE_CONFIG_H_
#define LADDER_ENGINE_CONFIG_H_

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "instance.h"
#include "plugin_registry.h"
#include "scene_model.h"

namespace ladder {

/// A plugin chosen by a config section, with its resolved parameter values (schema order).
struct PluginChoice {
  const PluginInfo* plugin = nullptr;
  ParamArguments values;          ///< numbers and texts, one per parameter
  nlohmann::ordered_json params;  ///< name -> value, typed (bool/int/double/string), every one
};

/// The default of [run] max_points, the limit on the number of points of a sweep.
inline constexpr int64_t kDefaultMaxPoints = 10'000'000;

/// [run]. The defaults are those EngineKeys() declares (a unit test holds them equal).
struct RunSettings {
  double tolerance = 0.5;                  ///< epsilon of the arrival test |g_R - p_R| <= epsilon
  int64_t max_steps = 100000;              ///< timeout
  double dt = 1.0;                         ///< control period
  std::string record = "none";             ///< which runs keep full trajectories (results DB)
  int64_t max_points = kDefaultMaxPoints;  ///< limit on the number of points of a sweep
  double max_wall_s = 0.0;                 ///< wall-clock limit of one run in seconds (0: none)
  /// The largest max_steps of a run that [run] record selects: a recorded run keeps every state
  /// (t = 0 .. steps) in memory and in the DB, about 100 bytes each.
  int64_t max_recorded_steps = 1'000'000;
};

/// The shape of an engine key's value: one value of its ParamSpec's type, a point [x, y] of two
/// such numbers (an explicit instance's a_start, b_start, a_goal, b_goal), a list of points, a list
/// of polygons (each a list of points), a list of numbers in the ParamSpec's range, or a pose
/// [x, y, theta_deg] ([scene], docs/scenes.md).
enum class EngineKeyShape { kValue, kPoint, kPoints, kPolygons, kNumbers, kPose };

/// Whether a resolved config's params (ExperimentConfig::ResolvedJson, a row's params_json) hold an
/// engine key: always (when it has a value), only when it is not its default (so that the rows of
/// configs without it keep their params_json), or never (a limit of the engine, not of the run).
enum class InParams { kAlways, kUnlessDefault, kNever };

/// One key of the engine's own tables (the top level's name and description, [instance], [run]),
/// declared as a plugin declares a parameter: a ParamSpec gives its name, type, default, range
/// and one-line description, and a config's values are checked against it by the code that checks
/// plugin parameters, in the same words (docs/user-guide.md, "Configs"). Keys with rules that a
/// range cannot say (a [run] record filter, an instance given either as the paper's family or as
/// points) are checked further after that.
struct EngineKey {
  const char* table;  ///< "" for the top level, "instance" or "run"
  ParamSpec param;
  /// For a key without a default: what leaving it out means (e.g. the file's stem for name);
  /// nullptr for a key that has the default param declares.
  const char* absent = nullptr;
  EngineKeyShape shape = EngineKeyShape::kValue;
  InParams in_params = InParams::kAlways;

  bool has_default() const { return absent == nullptr; }
  /// "name" at the top level, else "table.name": the key as --set and [sweep] write it.
  std::string DottedName() const;
  /// "double", "int", "bool", "string", or "point", "points", "polygons", "numbers", "pose".
  std::string TypeName() const;
};

/// Every engine key, in the order of the tables' lists: what `ladder keys` prints.
const std::vector<EngineKey>& EngineKeys();

/// "[min, max]" of a number parameter as messages and listings write it (an int's bounds beyond
/// int64 as int64's own); "" for bool and string parameters.
std::string RangeText(const ladder_param_spec& spec);

/// One parsed, validated config.
struct ExperimentConfig {
  std::string name;         ///< `name`, or the file's stem
  std::string source_path;  ///< the file it came from
  /// The file's text, unmodified (ParseConfig, LoadConfig). Empty from ConfigDocument::Resolve,
  /// whose document holds it: a sweep's points would otherwise copy the whole text each.
  std::string text;
  std::vector<std::string> overrides;  ///< the --set arguments, in order
  PluginChoice world;
  PluginChoice controller;
  /// [controller_b]: robot B's own controller (a mixed pair, docs/capabilities.md); without it
  /// both robots run [controller].
  std::optional<PluginChoice> controller_b;
  std::optional<PluginChoice> solver;
  bool has_instance = true;  ///< the config has [instance] (a [scene] with a payload needs none)
  InstanceSpec instance;
  std::string instance_location;  ///< "file:line:column" of [instance], for messages
  SceneSpec scene;                ///< [scene] (scene.given: the config has one)
  RunSettings run;
  /// [instance] and [run] as resolved: name -> typed value, in EngineKeys() order, each key as its
  /// InParams says (the JSON of a plugin's values is PluginChoice::params).
  nlohmann::ordered_json instance_params;
  nlohmann::ordered_json scene_params;  ///< [scene] as resolved (only when scene.given)
  nlohmann::ordered_json run_params;
  bool has_sweep = false;

  /// The run's controller as a results row names it: [controller]'s plugin, or for a mixed pair
  /// both, robot A's then robot B's: "alg2+pacer".
  std::string ControllerName() const;
  /// Every resolved setting: plugins with all parameters, instance (when given), scene (when
  /// given), run.
  nlohmann::ordered_json ResolvedJson() const;
  /// One table of ResolvedJson(): "world", "controller", "solver", "instance", "scene" or "run";
  /// null for any other name, for "solver" without a solver, "instance" without [instance] and
  /// "scene" without [scene].
  const nlohmann::ordered_json* Table(std::string_view name) const;
  /// ResolvedJson() without run.record, dumped: what a results row stores as params_json (what
  /// to store is not a parameter of the run, and would repeat the filter in every row).
  std::string ParamsJson() const;
};

/// The largest config file ReadConfigText reads: 16 MiB, far more than any sweep of the
/// max_points limit needs written as ranges, and small enough to parse in seconds.
inline constexpr uint64_t kMaxConfigFileBytes = 16ull << 20;

/// The text of a config file. @throws InputError if it cannot be read, is not a regular file
/// (a folder, a device such as /dev/zero, a pipe) or is larger than kMaxConfigFileBytes.
std::string ReadConfigText(const std::string& path);

/// A config's text parsed once, with its --set overrides applied: every point of a sweep is read
/// from a copy of it (without [sweep]), so checking or running N points parses the text once, not
/// N times. Copies share the parsed document; Resolve may be called from several threads at once.
class ConfigDocument {
 public:
  /// @throws InputError for malformed TOML (file:line:column) or a bad --set argument.
  ConfigDocument(const std::string& text, const std::string& source_name,
                 const std::vector<std::string>& overrides);

  /// The config of one point: `sweep_point` (overrides of one point of the config's [sweep],
  /// applied after the --set overrides; messages about them point at the axis in the file).
  /// @throws InputError as ParseConfig.
  ExperimentConfig Resolve(const PluginRegistry& registry,
                           const std::vector<std::string>& sweep_point = {}) const;

  const std::string& text() const;
  const std::string& source_name() const;
  const std::vector<std::string>& overrides() const;

  /// How many times the config readers have parsed a whole config text into a document, over the
  /// process's life (a counter for tests: checking a sweep must not parse once per point).
  static uint64_t TextParses();

 private:
  friend class PointResolver;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// The points of one document, each resolved exactly as ConfigDocument::Resolve resolves it (the
/// same config, or the same error), at a fraction of the cost for a sweep: a point's [world],
/// [controller], [solver], [instance] and [run] depend only on the overrides that touch them, so
/// each is resolved once for each distinct set of those and then shared. A sweep of 14
/// controllers over 720 instances resolves 14 + 720 sections, not 10080 whole configs. A point
/// with an override outside those sections, or one that fails, is resolved as a whole
/// (ConfigDocument::Resolve), so its error is exactly that one. At most kMaxCachedSections
/// sections are kept; beyond that they are resolved for each point. Thread-safe. The registry
/// must outlive the resolver (the configs point into it).
class PointResolver {
 public:
  static constexpr size_t kMaxCachedSections = 8192;

  PointResolver(ConfigDocument document, const PluginRegistry& registry);
  ~PointResolver();
  PointResolver(const PointResolver&) = delete;
  PointResolver& operator=(const PointResolver&) = delete;

  /// ConfigDocument::Resolve(registry, sweep_point). @throws InputError as it does. With
  /// `params_json`, also the config's ParamsJson(), from the sections' JSON dumped once each.
  ExperimentConfig Resolve(const std::vector<std::string>& sweep_point = {},
                           std::string* params_json = nullptr) const;

  /// How many sections have been resolved and how many points were served from them (tests).
  struct Counts {
    uint64_t sections_resolved = 0, sections_reused = 0, whole_points = 0;
  };
  Counts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @throws InputError saying the cap and how to raise it when `run` may record more steps than
/// run.max_recorded_steps allows; call it for a run that [run] record selects.
void CheckRecordable(const RunSettings& run);

/// Reads, overrides and checks a config. @throws InputError with file:line:column (or the --set
/// argument) for malformed TOML, unknown keys, unknown plugins, bad or out-of-range values.
ExperimentConfig LoadConfig(const std::string& path, const std::vector<std::string>& overrides,
                            const PluginRegistry& registry);

/// A plugin chosen on the command line: `name` of `kind` with KEY=VALUE parameter arguments,
/// checked as a config section `[section]` would be (errors name the --param argument).
PluginChoice ResolvePluginArguments(const std::string& section, ladder_kind kind,
                                    const std::string& name,
                                    const std::vector<std::string>& key_values,
                                    const PluginRegistry& registry);

/// As LoadConfig, from text already in memory (`source_name` is used in messages).
/// `sweep_point` are the overrides of one point of the config's [sweep], applied after
/// `overrides`; messages about them point at the axis in the file.
ExperimentConfig ParseConfig(const std::string& text, const std::string& source_name,
                             const std::vector<std::string>& overrides,
                             const PluginRegistry& registry,
                             const std::vector<std::string>& sweep_point = {});

}  // namespace ladder

#endif  // LADDER_ENGINE_CONFIG_H_
