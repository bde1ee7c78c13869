// Test support: load a built plugin library and drive it through the real C ABI, exactly as the
// engine does. Used by every plugin's tests and by the engine's own tests.
#ifndef LADDER_TESTING_PLUGIN_HARNESS_H_
#define LADDER_TESTING_PLUGIN_HARNESS_H_

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ladder/plugin.h"
#include "plugin_registry.h"
#include "simulation.h"

namespace ladder::testing {

/// The plugin's defaults with some values replaced by name. @throws std::invalid_argument for a
/// name the plugin does not declare.
inline std::vector<double> ParamVector(const PluginInfo& info,
                                       const std::map<std::string, double>& overrides = {}) {
  std::vector<double> values = info.DefaultValues();
  for (const auto& [name, value] : overrides) {
    bool found = false;
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      if (name == info.table->params[i].name) {
        values[i] = value;
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("no parameter " + name);
  }
  return values;
}

/// As ParamVector, plus the texts of string parameters (their defaults, some replaced by name).
/// @throws std::invalid_argument for a name that is not a declared string parameter.
inline ParamArguments ParamArgs(const PluginInfo& info,
                                const std::map<std::string, double>& numbers = {},
                                const std::map<std::string, std::string>& texts = {}) {
  ParamArguments args(ParamVector(info, numbers), info.DefaultTexts());
  for (const auto& [name, text] : texts) {
    bool found = false;
    for (uint32_t i = 0; i < info.table->param_count; ++i) {
      if (name == info.table->params[i].name && info.table->params[i].type == LADDER_PARAM_STRING) {
        args.texts[i] = text;
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("no string parameter " + name);
  }
  return args;
}

inline ladder_observation Observe(const Vec2& self, const Vec2& other, const Vec2& self_goal,
                                  const Vec2& other_goal, double ladder_length = 100.0,
                                  double max_speed = 1.0, double dt = 1.0) {
  ladder_observation o{};
  o.self_position = ToC(self);
  o.other_position = ToC(other);
  o.self_goal = ToC(self_goal);
  o.other_goal = ToC(other_goal);
  o.ladder_length = ladder_length;
  o.robot_radius = 10.0;
  o.max_speed = max_speed;
  o.dt = dt;
  return o;
}

/// A registry of the plugins in `dir`, scanned once per process and kept for all tests.
inline const PluginRegistry& RegistryOf(const std::string& dir) {
  static std::map<std::string, std::unique_ptr<PluginRegistry>> registries;
  std::unique_ptr<PluginRegistry>& r = registries[dir];
  if (!r) {
    r = std::make_unique<PluginRegistry>();
    r->Scan({dir});
  }
  return *r;
}

/// One controller instance created from a library file.
class ControllerUnderTest {
 public:
  explicit ControllerUnderTest(const std::string& path,
                               const std::map<std::string, double>& params = {})
      : info_(LoadPluginLibrary(path)),
        values_(ParamVector(info_, params)),
        object_(info_, values_) {}

  /// @throws std::runtime_error with the plugin's message if compute() reports an error.
  Vec2 Compute(const ladder_observation& observation) {
    ladder_vec2 out{};
    char error[512] = "";
    if (info_.table->controller_compute(object_.get(), &observation, &out, error, sizeof error) !=
        LADDER_OK) {
      throw std::runtime_error(error);
    }
    return ToVec2(out);
  }
  const PluginInfo& info() const { return info_; }
  const std::vector<double>& values() const { return values_; }

 private:
  PluginInfo info_;
  std::vector<double> values_;
  PluginObject object_;
};

/// One world instance created from a library file.
class WorldUnderTest {
 public:
  explicit WorldUnderTest(const std::string& path, const std::map<std::string, double>& params = {},
                          const std::map<std::string, std::string>& texts = {})
      : info_(LoadPluginLibrary(path)),
        values_(ParamArgs(info_, params, texts)),
        object_(info_, values_) {}

  ladder_world_state Reset(const Instance& instance) {
    const ladder_instance c = ToC(instance);
    ladder_world_state state{};
    Check(info_.table->world_reset(object_.get(), &c, &state, error_, sizeof error_));
    return state;
  }
  ladder_world_state Step(const Vec2& a, const Vec2& b) {
    const ladder_vec2 commands[2] = {ToC(a), ToC(b)};
    ladder_world_state state{};
    Check(info_.table->world_step(object_.get(), commands, &state, error_, sizeof error_));
    return state;
  }
  const PluginInfo& info() const { return info_; }
  const std::vector<double>& values() const { return values_.numbers; }
  const ParamArguments& arguments() const { return values_; }

 private:
  void Check(int32_t rc) {
    if (rc != LADDER_OK) throw std::runtime_error(error_);
  }
  PluginInfo info_;
  ParamArguments values_;
  PluginObject object_;
  char error_[512] = "";
};

}  // namespace ladder::testing

#endif  // LADDER_TESTING_PLUGIN_HARNESS_H_
