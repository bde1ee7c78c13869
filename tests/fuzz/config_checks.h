// The properties of a config that ParseConfig returned, shared by the config_loader and set_parser
// targets (README.md here).
#ifndef LADDER_TESTS_FUZZ_CONFIG_CHECKS_H_
#define LADDER_TESTS_FUZZ_CONFIG_CHECKS_H_

#include <cstdint>
#include <string>

#include "config.h"
#include "fuzz_support.h"
#include "instance.h"
#include "record_filter.h"
#include "sweep_runner.h"

namespace ladder::fuzz {

/// A plugin choice names a plugin of `kind` and has one value per parameter it declares; its
/// params are "plugin" and then every parameter.
inline void CheckChoice(const PluginChoice& p, ladder_kind kind) {
  FUZZ_CHECK(p.plugin != nullptr && p.plugin->kind() == kind);
  const uint32_t n = p.plugin->table->param_count;
  FUZZ_CHECK(p.values.numbers.size() == n);
  FUZZ_CHECK(p.values.texts.size() == n);
  FUZZ_CHECK(p.params.size() == n + 1);
  FUZZ_CHECK(p.params.contains("plugin") && p.params.at("plugin") == std::string(p.plugin->name()));
  FUZZ_NO_THROW("PluginChoice::params.dump()", (void)p.params.dump());
}

/// What the engine relies on in a config it accepted, and what it does next with it: the plugins
/// are of the right kinds, [run] holds valid settings, the resolved settings serialise (a sweep
/// stores them as params_json), and BuildInstance, BuildProblem and RecordFilter::Parse of [run]
/// record either succeed or throw InputError.
inline void CheckConfig(const ExperimentConfig& c) {
  CheckChoice(c.world, LADDER_KIND_WORLD);
  CheckChoice(c.controller, LADDER_KIND_CONTROLLER);
  if (c.solver) CheckChoice(*c.solver, LADDER_KIND_SOLVER);
  FUZZ_CHECK(!c.run.record.empty());
  FUZZ_CHECK(c.run.tolerance > 0 && c.run.dt > 0 && c.run.max_points >= 1);
  FUZZ_CHECK(c.run.max_steps >= 0);
  FUZZ_NO_THROW("ResolvedJson().dump()", (void)c.ResolvedJson().dump());
  if (c.has_instance && c.instance.placed) {
    FUZZ_ONLY_INPUT_ERROR("BuildInstance", (void)BuildInstance(c.instance, c.run.dt));
  }
  // The scene (docs/scenes.md), its checks and the plugins' refusals: InputError or a problem.
  FUZZ_ONLY_INPUT_ERROR("BuildProblem", (void)BuildProblem(c));
  FUZZ_ONLY_INPUT_ERROR("RecordFilter::Parse of [run] record",
                        (void)RecordFilter::Parse(c.run.record));
}

}  // namespace ladder::fuzz

#endif  // LADDER_TESTS_FUZZ_CONFIG_CHECKS_H_
