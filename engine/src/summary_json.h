// What a front end shows of a plugin and of a single run, as JSON: `ladder plugins --json`,
// `ladder run --json` and the Python module (python/) build their output here, so that both say
// the same thing in the same words and numbers.
#ifndef LADDER_ENGINE_SUMMARY_JSON_H_
#define LADDER_ENGINE_SUMMARY_JSON_H_

#include <cstdint>
#include <nlohmann/json.hpp>

#include "config.h"
#include "plugin_registry.h"
#include "sweep_runner.h"

namespace ladder {

/// The default of parameter `i` of a plugin as JSON: ints as integers, bools as booleans, the
/// text of a string parameter, an infinite value as null.
nlohmann::ordered_json PluginDefaultJson(const PluginInfo& info, uint32_t i);

/// How the library was built (PluginBuild): summary, optimised, ndebug (null when unknown).
nlohmann::ordered_json PluginBuildJson(const PluginInfo& info);

/// One plugin: kind, name, version, description, path, build, scenes, and its parameter schema
/// (params: name, type, default, min, max, doc; a string parameter has no min and max). The
/// plugin's texts are escaped where they are not UTF-8 (\xNN), so the JSON is always valid.
nlohmann::ordered_json PluginJson(const PluginInfo& info);

/// Every plugin of `registry`, sorted by kind and name, each as PluginJson plus `shadowed`: the
/// other copies of the same kind and name in search-path order (path, version, build), which
/// this one wins over. What `ladder plugins --json` prints.
nlohmann::ordered_json PluginListJson(const PluginRegistry& registry);

/// The summary of a single run (RunSingle) of `config`: what `ladder run --json` prints.
nlohmann::ordered_json SingleRunJson(const ExperimentConfig& config, const PointResult& result);

}  // namespace ladder

#endif  // LADDER_ENGINE_SUMMARY_JSON_H_
