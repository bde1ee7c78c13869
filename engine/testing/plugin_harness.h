// Test support: load a built plugin library and drive it through the real C ABI, exactly as the
// engine does. Used by every plugin's tests and by the engine's own tests.
#ifndef LADDER_TESTING_PLUGIN_HARNESS_H_
#define LADDER_TESTING_PLUGIN_HARNESS_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ladder/plugin.h"
#include "plugin_registry.h"
#include "scene_model.h"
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

/// Random states of the paper's pair seen by one robot: a ladder of random length anywhere, its
/// goal pose anywhere within eight lengths, a random speed and step, random springs and forces,
/// and now and then the robot at its goal.
inline std::vector<ladder_observation> RandomPairStates(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ladder_observation> out;
  for (int k = 0; k < count; ++k) {
    const double l = 20 + 200 * u(rng), turn = 6.283185307179586 * u(rng);
    const Vec2 self(1000 * u(rng) - 500, 1000 * u(rng) - 500);
    const Vec2 other = self + l * Vec2(std::cos(turn), std::sin(turn));
    const double heading = 6.283185307179586 * u(rng), goal_turn = 6.283185307179586 * u(rng);
    Vec2 self_goal = self + 8 * l * u(rng) * Vec2(std::cos(heading), std::sin(heading));
    if (k % 7 == 3) self_goal = self;
    const Vec2 other_goal = self_goal + l * Vec2(std::cos(goal_turn), std::sin(goal_turn));
    ladder_observation o =
        Observe(self, other, self_goal, other_goal, l, 0.2 + 2 * u(rng), k % 2 ? 1.0 : 0.25);
    o.spring = ToC(Vec2(u(rng) - 0.5, u(rng) - 0.5));
    o.force = ToC(Vec2(u(rng) - 0.5, u(rng) - 0.5));
    out.push_back(o);
  }
  return out;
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
  /// The same state as `observation`, seen through the scene function (ABI 1.4) as robot 0 of a
  /// scene of two robots of speeds v_self and v_other (robot 1 is the other), the payload the
  /// paper's segment. @throws std::runtime_error as Compute, or if there is no scene function.
  Vec2 ComputeScene(const ladder_observation& observation, double v_self, double v_other) {
    const double half = observation.ladder_length / 2;
    return ComputeSceneC(0, {Vec2(-half, 0.0), Vec2(half, 0.0)},
                         {{v_self, HUGE_VAL, observation.robot_radius},
                          {v_other, HUGE_VAL, observation.robot_radius}},
                         {ToVec2(observation.self_position), ToVec2(observation.other_position)},
                         {ToVec2(observation.self_goal), ToVec2(observation.other_goal)},
                         observation.ladder_length, observation.dt, ToVec2(observation.spring),
                         ToVec2(observation.force));
  }
  /// Robot `self`'s command in a scene of n = positions.size() robots through the scene function
  /// (ABI 1.4): the robots at `positions`, their goals and speeds, the payload's attachment points
  /// the positions (the laws of ALG1 and ALG2 read positions and goals only), no spring or
  /// force. @throws std::runtime_error as ComputeScene.
  Vec2 ComputeSceneOf(size_t self, const std::vector<Vec2>& positions,
                      const std::vector<Vec2>& goals, const std::vector<double>& speeds,
                      double reference_length, double dt) {
    std::vector<ladder_robot_spec> robots(speeds.size());
    for (size_t i = 0; i < speeds.size(); ++i)
      robots[i] = ladder_robot_spec{speeds[i], HUGE_VAL, 0.0};
    return ComputeSceneC(self, positions, robots, positions, goals, reference_length, dt,
                         Vec2::Zero(), Vec2::Zero());
  }
  /// Both robots' commands for one state through the scene function: robot self's from
  /// `observation`, the other's from the same state as the other robot sees it. `away`: both
  /// robots are more than four steps from their goals (no arrival rule shortens a command).
  struct PairCommands {
    Vec2 self, other;
    bool away;
  };
  PairCommands ComputeBothScene(const ladder_observation& observation, double v_self,
                                double v_other) {
    ladder_observation mirror = observation;
    std::swap(mirror.self_position, mirror.other_position);
    std::swap(mirror.self_goal, mirror.other_goal);
    const auto far = [&](const Vec2& at, const Vec2& goal, double v) {
      return (goal - at).norm() > 4 * observation.dt * v;
    };
    return {ComputeScene(observation, v_self, v_other), ComputeScene(mirror, v_other, v_self),
            far(ToVec2(observation.self_position), ToVec2(observation.self_goal), v_self) &&
                far(ToVec2(observation.other_position), ToVec2(observation.other_goal), v_other)};
  }
  const PluginInfo& info() const { return info_; }
  const std::vector<double>& values() const { return values_; }

 private:
  // Robot `self`'s command through the scene function for a scene of n robots whose start is
  // where they are now.
  Vec2 ComputeSceneC(size_t self, const std::vector<Vec2>& attachments,
                     const std::vector<ladder_robot_spec>& robots_in,
                     const std::vector<Vec2>& positions, const std::vector<Vec2>& goals,
                     double reference_length, double dt, const Vec2& spring, const Vec2& force) {
    if (info_.table->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_4 ||
        info_.table->controller_compute_scene == nullptr) {
      throw std::runtime_error("the controller has no scene function");
    }
    const size_t n = positions.size();
    std::vector<ladder_vec2> attachment_c(n), position_c(n), goal_c(n);
    for (size_t i = 0; i < n; ++i) {
      attachment_c[i] = ToC(attachments[i]);
      position_c[i] = ToC(positions[i]);
      goal_c[i] = ToC(goals[i]);
    }
    const ladder_vec2* attachment = attachment_c.data();
    const ladder_vec2* position = position_c.data();
    const ladder_vec2* goal = goal_c.data();
    const ladder_robot_spec* robots = robots_in.data();
    ladder_scene scene{};
    scene.struct_size = sizeof scene;
    scene.robot_count = static_cast<uint32_t>(n);
    scene.attachment = attachment;
    scene.robots = robots;
    scene.start = position;
    scene.goal = goal;
    scene.reference_length = reference_length;
    scene.dt = dt;
    ladder_scene_observation o{};
    o.struct_size = sizeof o;
    o.self = static_cast<uint32_t>(self);
    o.robot_count = static_cast<uint32_t>(n);
    o.position = position;
    o.attachment = position;
    o.goal = goal;
    o.robots = robots;
    o.spring = ToC(spring);
    o.force = ToC(force);
    o.scene = &scene;
    ladder_vec2 out{};
    char error[512] = "";
    if (info_.table->controller_compute_scene(object_.get(), &o, &out, error, sizeof error) !=
        LADDER_OK) {
      throw std::runtime_error(error);
    }
    return ToVec2(out);
  }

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

/// `scene` with its reference_length (l_ref) set to the payload's diameter: the largest distance
/// between two of its attachment points, as BuildScene sets it (l for a segment, 0 when they all
/// coincide).
inline Scene WithDiameter(Scene scene) {
  double diameter = 0.0;
  for (const Vec2& a : scene.attachment) {
    for (const Vec2& b : scene.attachment) diameter = std::max(diameter, (a - b).norm());
  }
  scene.reference_length = diameter;
  return scene;
}

/// Robots' commands held as the C array a world's world_step_scene receives, for calling a
/// physics model's Step(SceneCommands) directly. The view points into this holder: keep it alive
/// while the view is used.
class CommandArray {
 public:
  /// commands[i] is robot i's target velocity.
  explicit CommandArray(const std::vector<Vec2>& commands) {
    c_.reserve(commands.size());
    for (const Vec2& v : commands) c_.push_back(ToC(v));
  }
  /// The view a model's Step(SceneCommands) takes.
  SceneCommands view() const { return SceneCommands(c_.data(), c_.size()); }
  /// The C array, as a table's world_step_scene takes it.
  const ladder_vec2* data() const { return c_.data(); }
  size_t size() const { return c_.size(); }

 private:
  std::vector<ladder_vec2> c_;
};

/// What a world reported after a scene's reset or step (ladder_scene_state), in C++ terms: one
/// entry per robot in each list.
struct SceneWorldResult {
  std::vector<Vec2> position;    ///< robot centres p_i
  std::vector<Vec2> attachment;  ///< P_i: where the payload's point i is
  std::vector<Vec2> spring;      ///< x_i = P_i - p_i, as the world reported it
  std::vector<Vec2> force;       ///< h_i: force on robot i from the payload
  Pose payload;                  ///< the payload's pose
  int32_t contact = -1;          ///< -1, a robot's index, or robot_count for the payload
};

/// One instance of a world plugin driven through its scene functions (world_reset_scene,
/// world_step_scene), as the engine drives it (engine/src/simulation.cc, SimulateScene): the
/// scene's C view (SceneC) and the state's arrays live here, from one Reset to the next. Before
/// Reset every array of the state is NaN and the contact kUnwrittenContact, so what a world leaves
/// unwritten shows in the result.
class SceneWorldUnderTest {
 public:
  /// The contact the state holds before Reset (the world must set -1 or a part's index).
  static constexpr int32_t kUnwrittenContact = std::numeric_limits<int32_t>::min();

  /// An instance of world `info` with the plugin's defaults, some replaced by name (ParamArgs).
  /// @throws std::invalid_argument if `info` is not a world with scene functions or names a
  /// parameter it does not declare; std::runtime_error (RuntimeFailure) if creation fails.
  explicit SceneWorldUnderTest(const PluginInfo& info,
                               const std::map<std::string, double>& params = {},
                               const std::map<std::string, std::string>& texts = {})
      : info_(RequireSceneWorld(info)),
        arguments_(ParamArgs(info_, params, texts)),
        object_(info_, arguments_) {}
  /// The world called `name` in `registry`. @throws as the other constructor, and as
  /// PluginRegistry::Require for a name it does not have.
  SceneWorldUnderTest(const PluginRegistry& registry, std::string_view name,
                      const std::map<std::string, double>& params = {},
                      const std::map<std::string, std::string>& texts = {})
      : SceneWorldUnderTest(registry.Require(LADDER_KIND_WORLD, name), params, texts) {}
  SceneWorldUnderTest(const SceneWorldUnderTest&) = delete;
  SceneWorldUnderTest& operator=(const SceneWorldUnderTest&) = delete;

  /// world_reset_scene with `scene` as given (its reference_length too; see WithDiameter).
  /// @throws std::runtime_error with the plugin's message if it reports an error.
  SceneWorldResult Reset(const Scene& scene) {
    scene_ = std::make_unique<SceneC>(scene);
    const size_t n = scene.robot_count();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    position_.assign(n, ToC(Vec2(nan, nan)));
    attachment_ = spring_ = force_ = position_;
    state_ = ladder_scene_state{};
    state_.struct_size = sizeof state_;
    state_.robot_count = static_cast<uint32_t>(n);
    state_.position = position_.data();
    state_.attachment = attachment_.data();
    state_.spring = spring_.data();
    state_.force = force_.data();
    state_.payload = ToC(Pose{Vec2(nan, nan), nan});
    state_.contact = kUnwrittenContact;
    Check(info_.table->world_reset_scene(object_.get(), &scene_->c(), &state_, error_,
                                         sizeof error_));
    return Result();
  }
  /// world_step_scene with robot i's target velocity commands[i].
  /// @throws std::logic_error before Reset; std::invalid_argument unless there is one command per
  /// robot; std::runtime_error with the plugin's message if it reports an error.
  SceneWorldResult Step(const std::vector<Vec2>& commands) {
    if (scene_ == nullptr) throw std::logic_error("SceneWorldUnderTest: Step before Reset");
    if (commands.size() != state_.robot_count) {
      throw std::invalid_argument("SceneWorldUnderTest: " + std::to_string(commands.size()) +
                                  " commands for " + std::to_string(state_.robot_count) +
                                  " robots");
    }
    const CommandArray c(commands);
    Check(info_.table->world_step_scene(object_.get(), c.data(), &state_, error_, sizeof error_));
    return Result();
  }
  const PluginInfo& info() const { return info_; }
  const std::vector<double>& values() const { return arguments_.numbers; }
  const ParamArguments& arguments() const { return arguments_; }

 private:
  static const PluginInfo& RequireSceneWorld(const PluginInfo& info) {
    if (info.table == nullptr || info.kind() != LADDER_KIND_WORLD || !info.HasSceneFunctions()) {
      throw std::invalid_argument("SceneWorldUnderTest: " + info.path +
                                  " is not a world with scene functions");
    }
    return info;
  }
  SceneWorldResult Result() const {
    SceneWorldResult r;
    for (size_t i = 0; i < state_.robot_count; ++i) {
      r.position.push_back(ToVec2(position_[i]));
      r.attachment.push_back(ToVec2(attachment_[i]));
      r.spring.push_back(ToVec2(spring_[i]));
      r.force.push_back(ToVec2(force_[i]));
    }
    r.payload = FromC(state_.payload);
    r.contact = state_.contact;
    return r;
  }
  void Check(int32_t rc) const {
    if (rc != LADDER_OK) throw std::runtime_error(error_);
  }
  PluginInfo info_;
  ParamArguments arguments_;
  PluginObject object_;
  std::unique_ptr<SceneC> scene_;
  std::vector<ladder_vec2> position_, attachment_, spring_, force_;
  ladder_scene_state state_{};
  char error_[512] = "";
};

}  // namespace ladder::testing

#endif  // LADDER_TESTING_PLUGIN_HARNESS_H_
