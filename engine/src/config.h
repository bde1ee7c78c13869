// Experiment configs: TOML files plus --set overrides, checked against the plugin schemas before
// anything runs (DESIGN.md, "Configs").
#ifndef LADDER_ENGINE_CONFIG_H_
#define LADDER_ENGINE_CONFIG_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "instance.h"
#include "plugin_registry.h"

namespace ladder {

/// A plugin chosen by a config section, with its resolved parameter values (schema order).
struct PluginChoice {
  const PluginInfo* plugin = nullptr;
  ParamArguments values;          ///< numbers and texts, one per parameter
  nlohmann::ordered_json params;  ///< name -> value, typed (bool/int/double/string), every one
};

/// [run]
struct RunSettings {
  double tolerance = 0.5;           ///< epsilon of the arrival test |g_R - p_R| <= epsilon
  int64_t max_steps = 100000;       ///< timeout
  double dt = 1.0;                  ///< control period
  std::string record = "none";      ///< which runs keep full trajectories (results DB)
  int64_t max_points = 10'000'000;  ///< limit on the number of points of a sweep
  double max_wall_s = 0.0;          ///< wall-clock limit of one run in seconds (0: none)
};

/// One parsed, validated config.
struct ExperimentConfig {
  std::string name;                    ///< `name`, or the file's stem
  std::string source_path;             ///< the file it came from
  std::string text;                    ///< the file's text, unmodified
  std::vector<std::string> overrides;  ///< the --set arguments, in order
  PluginChoice world;
  PluginChoice controller;
  std::optional<PluginChoice> solver;
  InstanceSpec instance;
  std::string instance_location;  ///< "file:line:column" of [instance], for messages
  RunSettings run;
  bool has_sweep = false;

  /// Every resolved setting: plugins with all parameters, instance, run.
  nlohmann::ordered_json ResolvedJson() const;
};

/// The text of a config file. @throws InputError if it cannot be read.
std::string ReadConfigText(const std::string& path);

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
