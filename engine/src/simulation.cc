#include "simulation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iterator>
#include <memory>
#include <optional>

#include "error.h"
#include "instance.h"
#include "pose_query.h"
#include "text.h"

namespace ladder {

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kReached:
      return "reached";
    case RunStatus::kTimeout:
      return "timeout";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kCollision:
      return "collision";
    default:
      return "error";
  }
}

PluginObject::PluginObject(const PluginInfo& info, const ParamArguments& arguments)
    : table_(info.table) {
  char error[512] = "";
  const auto count = static_cast<uint32_t>(arguments.numbers.size());
  if (info.HasTextTable() && table_->create_with_texts != nullptr) {
    // One pointer per parameter: the text of a string parameter, NULL for the others.
    std::vector<const char*> texts(count, nullptr);
    for (uint32_t i = 0; i < count && i < arguments.texts.size(); ++i) {
      if (table_->params[i].type == LADDER_PARAM_STRING) texts[i] = arguments.texts[i].c_str();
    }
    for (uint32_t i = 0; i < count; ++i) {
      if (table_->params[i].type == LADDER_PARAM_STRING && texts[i] == nullptr) {
        texts[i] = info.DefaultText(i) != nullptr ? info.DefaultText(i) : "";
      }
    }
    self_ = table_->create_with_texts(arguments.numbers.data(), texts.data(), count, error,
                                      sizeof error);
  } else {
    self_ = table_->create(arguments.numbers.data(), count, error, sizeof error);
  }
  if (self_ == nullptr) {
    throw RuntimeFailure(std::string(KindName(table_->kind)) + " '" + table_->name +
                         "' could not be created: " + (error[0] ? error : "no reason given"));
  }
}

PluginObject::~PluginObject() {
  table_->destroy(self_);
}

std::vector<std::string> PluginObject::ExclusiveResources() const {
  if (table_->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_3 || table_->exclusive_resources == nullptr) {
    return {};
  }
  auto fail = [&](const std::string& why) {
    return RuntimeFailure(std::string(KindName(table_->kind)) + " '" + table_->name +
                          "' could not name its exclusive resources: " + why);
  };
  // Far more than a few endpoints need; a plugin that needs more says so in its error.
  std::string names(4096, '\0');
  char error[512] = "";
  if (table_->exclusive_resources(self_, names.data(), names.size(), error, sizeof error) !=
      LADDER_OK) {
    throw fail(error[0] != '\0' ? error : "no reason given");
  }
  const size_t end = names.find('\0');
  if (end == std::string::npos) throw fail("the list of names is not NUL-terminated");
  names.resize(end);
  std::vector<std::string> out;
  size_t start = 0;
  while (start < names.size()) {
    const size_t newline = names.find('\n', start);
    if (newline == std::string::npos) throw fail("the last name is not ended by a newline");
    std::string name = names.substr(start, newline - start);
    if (name.empty()) throw fail("an empty name");
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(std::move(name));
    start = newline + 1;
  }
  return out;
}

namespace {

// The limits of a run besides its steps: the stop flag, read at every step (a relaxed load:
// nothing else is shared), and the wall clock, read only when there is a limit, and then at a
// stride that adapts to the steps: fast steps are checked every few thousand, slow ones (a plugin
// that waits) at every step.
class LoopLimits {
 public:
  LoopLimits(const SimulationOptions& options, std::chrono::steady_clock::time_point started)
      : stop_(options.stop), max_wall_s_(options.max_wall_s), started_(started) {}

  // Whether the run ends before step t, with its status and (for a timeout) the message. The
  // test of every step is this inline one; the clock is read out of line.
  [[gnu::always_inline]] bool Reached(int64_t t, RunStatus* status, std::string* message) {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) {
      *status = RunStatus::kInterrupted;
      return true;
    }
    if (max_wall_s_ <= 0.0 || t < next_check_) return false;
    return ClockReached(t, status, message);
  }

 private:
  [[gnu::noinline]] bool ClockReached(int64_t t, RunStatus* status, std::string* message) {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (elapsed_s >= max_wall_s_) {
      *status = RunStatus::kTimeout;
      *message = "the run took longer than run.max_wall_s = " + FormatNumber(max_wall_s_) +
                 " s and was stopped after " + std::to_string(t) +
                 " steps; raise run.max_wall_s, or set it to 0 for no limit";
      return true;
    }
    stride_ = elapsed_s - last_check_s_ < 1e-4 ? std::min<int64_t>(stride_ * 2, 4096)
                                               : std::max<int64_t>(stride_ / 2, 1);
    last_check_s_ = elapsed_s;
    next_check_ = t + stride_;
    return false;
  }

  const std::atomic<bool>* stop_;
  double max_wall_s_;
  std::chrono::steady_clock::time_point started_;
  int64_t next_check_ = 0;
  int64_t stride_ = 1;
  double last_check_s_ = 0.0;
};

// The run's end: its status, message and wall time.
RunMetrics Finish(RunMetrics& m, RunStatus status, std::string error,
                  std::chrono::steady_clock::time_point started) {
  m.status = status;
  m.reached = status == RunStatus::kReached;
  m.error = std::move(error);
  m.wall_us = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::steady_clock::now() - started)
                  .count();
  return m;
}

// A plugin can drive a sum or a square past double range with every position finite; an
// infinite or NaN metric is no result, so the run ends with an error saying which (unless it
// failed already), and the metric is NaN (stored as NULL, printed as null).
void CheckMetricsFinite(RunMetrics& m, int64_t t, std::string* failure) {
  double* const metrics[] = {&m.max_sigma,     &m.mean_sigma,    &m.path_length_a,
                             &m.path_length_b, &m.final_error_a, &m.final_error_b};
  const char* const names[] = {"max_sigma",     "mean_sigma",    "path_length_a",
                               "path_length_b", "final_error_a", "final_error_b"};
  auto check = [&](double* metric, const std::string& name) {
    if (std::isfinite(*metric)) return;
    if (failure->empty()) {
      *failure = "the run's " + name + " came out as " + FormatNumber(*metric) + " after " +
                 std::to_string(t) +
                 " steps: the numbers overflowed double precision; rescale the instance "
                 "(ladder_length, max_speed, run.dt) or check the world plugin";
    }
    *metric = std::nan("");
  };
  for (size_t i = 0; i < std::size(metrics); ++i) check(metrics[i], names[i]);
  for (size_t i = 0; i < m.path_length.size(); ++i) {
    check(&m.path_length[i], "path length of robot " + std::to_string(i));
    check(&m.final_error[i], "final error of robot " + std::to_string(i));
    check(&m.robot_max_sigma[i], "max sigma of robot " + std::to_string(i));
  }
}

}  // namespace

RunMetrics Simulate(const PluginInfo& world_info, const ParamArguments& world_values,
                    const PluginInfo& controller_info, const ParamArguments& controller_values,
                    const Instance& instance, const SimulationOptions& options,
                    std::vector<TrajectorySample>* trajectory) {
  const RobotController both{&controller_info, &controller_values};
  return Simulate(world_info, world_values, {both, both}, instance, options, trajectory);
}

RunMetrics Simulate(const PluginInfo& world_info, const ParamArguments& world_values,
                    const std::array<RobotController, 2>& robot_controllers,
                    const Instance& instance, const SimulationOptions& options,
                    std::vector<TrajectorySample>* trajectory) {
  RunMetrics m;
  const auto started = std::chrono::steady_clock::now();
  auto finish = [&](RunStatus status, std::string error) {
    return Finish(m, status, std::move(error), started);
  };

  std::optional<PluginObject> world, ctrl_a, ctrl_b;
  try {
    world.emplace(world_info, world_values);
    ctrl_a.emplace(*robot_controllers[0].plugin, *robot_controllers[0].values);
    ctrl_b.emplace(*robot_controllers[1].plugin, *robot_controllers[1].values);
  } catch (const Error& e) {
    return finish(RunStatus::kError, e.what());
  }
  const ladder_plugin& wt = world->table();
  const std::string world_name = std::string("world '") + wt.name + "'";
  const std::string ctrl_name[2] = {
      std::string("controller '") + robot_controllers[0].plugin->table->name + "'",
      std::string("controller '") + robot_controllers[1].plugin->table->name + "'"};

  const ladder_instance c_instance = ToC(instance);
  const Vec2 goal[2] = {instance.a_goal, instance.b_goal};
  char error[512] = "";
  ladder_world_state state{};
  if (wt.world_reset(world->get(), &c_instance, &state, error, sizeof error) != LADDER_OK) {
    return finish(RunStatus::kError, world_name + " failed to reset: " + error);
  }

  // Observations: the constant parts are filled once.
  ladder_observation obs[2];
  for (int r = 0; r < 2; ++r) {
    obs[r].self_goal = r == 0 ? c_instance.a_goal : c_instance.b_goal;
    obs[r].other_goal = r == 0 ? c_instance.b_goal : c_instance.a_goal;
    obs[r].ladder_length = instance.ladder_length;
    obs[r].robot_radius = instance.robot_radius;
    obs[r].max_speed = instance.max_speed;
    obs[r].dt = instance.dt;
  }
  void* const controllers[2] = {ctrl_a->get(), ctrl_b->get()};
  const decltype(ladder_plugin::controller_compute) compute[2] = {
      robot_controllers[0].plugin->table->controller_compute,
      robot_controllers[1].plugin->table->controller_compute};
  const auto step = wt.world_step;
  const double tolerance2 = options.tolerance * options.tolerance;
  const double sigma_scale = 100.0 / instance.ladder_length;
  double sigma_sum = 0.0;
  double sigma_max = 0.0;
  ladder_vec2 commands[2];

  // Errors inside the loop end it like arrival or timeout do, so an error run still reports the
  // metrics of the states it visited.
  std::string failure;
  auto robot = [](int r) { return r == 0 ? " (robot A)" : " (robot B)"; };
  LoopLimits limits(options, started);
  std::string timeout_message;
  int64_t t = 0;
  for (;; ++t) {
    const double sigma_a = sigma_scale * ToVec2(state.spring[0]).norm();
    const double sigma_b = sigma_scale * ToVec2(state.spring[1]).norm();
    sigma_sum += sigma_a + sigma_b;
    sigma_max = std::max(sigma_max, std::max(sigma_a, sigma_b));
    m.max_sigma_a = std::max(m.max_sigma_a, sigma_a);
    m.max_sigma_b = std::max(m.max_sigma_b, sigma_b);
    if (trajectory != nullptr) {
      trajectory->push_back({static_cast<double>(t) * instance.dt, ToVec2(state.position[0]),
                             ToVec2(state.position[1]), ToVec2(state.ladder_end[0]),
                             ToVec2(state.ladder_end[1]), sigma_a, sigma_b});
    }
    if ((ToVec2(state.position[0]) - goal[0]).squaredNorm() <= tolerance2 &&
        (ToVec2(state.position[1]) - goal[1]).squaredNorm() <= tolerance2) {
      m.status = RunStatus::kReached;
      break;
    }
    if (t >= options.max_steps) {
      m.status = RunStatus::kTimeout;
      break;
    }
    if (limits.Reached(t, &m.status, &timeout_message)) break;
    for (int r = 0; r < 2 && failure.empty(); ++r) {
      obs[r].self_position = state.position[r];
      obs[r].other_position = state.position[1 - r];
      obs[r].spring = state.spring[r];
      obs[r].force = state.force[r];
      if (compute[r](controllers[r], &obs[r], &commands[r], error, sizeof error) != LADDER_OK) {
        failure = ctrl_name[r] + robot(r) + " failed at step " + std::to_string(t) + ": " + error;
      } else if (!ToVec2(commands[r]).allFinite()) {
        failure = ctrl_name[r] + robot(r) + " returned the non-finite velocity " +
                  PointText(ToVec2(commands[r])) + " at step " + std::to_string(t);
      }
    }
    if (!failure.empty()) break;
    const Vec2 before[2] = {ToVec2(state.position[0]), ToVec2(state.position[1])};
    if (step(world->get(), commands, &state, error, sizeof error) != LADDER_OK) {
      failure = world_name + " failed at step " + std::to_string(t) + ": " + error;
      break;
    }
    const Vec2 after[2] = {ToVec2(state.position[0]), ToVec2(state.position[1])};
    if (!after[0].allFinite() || !after[1].allFinite()) {
      failure = world_name + " reported a non-finite position after step " + std::to_string(t);
      break;
    }
    m.path_length_a += (after[0] - before[0]).norm();
    m.path_length_b += (after[1] - before[1]).norm();
  }
  m.steps = t;
  m.max_sigma = sigma_max;
  m.mean_sigma = sigma_sum / (2.0 * static_cast<double>(t + 1));
  m.final_error_a = (ToVec2(state.position[0]) - goal[0]).norm();
  m.final_error_b = (ToVec2(state.position[1]) - goal[1]).norm();
  CheckMetricsFinite(m, t, &failure);
  if (!failure.empty()) return finish(RunStatus::kError, std::move(failure));
  return finish(m.status, std::move(timeout_message));
}

namespace {

// The host's answers to a controller's scene queries (ladder_scene_query).
double QueryDistance(void* context, ladder_vec2 point) {
  return SceneDistance(*static_cast<const Scene*>(context), ToVec2(point));
}
double QueryRay(void* context, ladder_vec2 origin, ladder_vec2 direction, double max_distance) {
  return SceneRay(*static_cast<const Scene*>(context), ToVec2(origin), ToVec2(direction),
                  max_distance);
}

}  // namespace

RunMetrics SimulateScene(const PluginInfo& world_info, const ParamArguments& world_values,
                         const PluginInfo& controller_info, const ParamArguments& controller_values,
                         const Scene& scene, const SimulationOptions& options,
                         std::vector<TrajectorySample>* trajectory,
                         std::vector<SceneSample>* scene_trajectory) {
  const std::vector<RobotController> all(scene.robot_count(),
                                         RobotController{&controller_info, &controller_values});
  return SimulateScene(world_info, world_values, all, scene, options, trajectory, scene_trajectory);
}

RunMetrics SimulateScene(const PluginInfo& world_info, const ParamArguments& world_values,
                         const std::vector<RobotController>& robot_controllers, const Scene& scene,
                         const SimulationOptions& options,
                         std::vector<TrajectorySample>* trajectory,
                         std::vector<SceneSample>* scene_trajectory) {
  RunMetrics m;
  const auto started = std::chrono::steady_clock::now();
  auto finish = [&](RunStatus status, std::string error) {
    return Finish(m, status, std::move(error), started);
  };
  const size_t n = scene.robot_count();
  if (robot_controllers.size() != n) {
    return finish(RunStatus::kError, "the scene has " + std::to_string(n) + " robots but " +
                                         std::to_string(robot_controllers.size()) +
                                         " controllers were given");
  }
  std::vector<const PluginInfo*> plugins = {&world_info};
  for (const RobotController& c : robot_controllers) plugins.push_back(c.plugin);
  for (const PluginInfo* plugin : plugins) {
    const std::string role =
        std::string(KindName(plugin->kind())) + " '" + std::string(plugin->name()) + "'";
    if (auto why = WhyPluginCannotRun(*plugin, scene, role)) return finish(RunStatus::kError, *why);
  }
  std::optional<PluginObject> world;
  std::vector<std::unique_ptr<PluginObject>> controllers;
  try {
    world.emplace(world_info, world_values);
    for (size_t i = 0; i < n; ++i) {
      controllers.push_back(std::make_unique<PluginObject>(*robot_controllers[i].plugin,
                                                           *robot_controllers[i].values));
    }
  } catch (const Error& e) {
    return finish(RunStatus::kError, e.what());
  }
  const ladder_plugin& wt = world->table();
  const std::string world_name = std::string("world '") + wt.name + "'";
  const bool scene_world = world_info.HasSceneFunctions();
  std::vector<const ladder_plugin*> tables(n);
  std::vector<char> scene_controller(n);  // the controller of robot i has scene functions
  for (size_t i = 0; i < n; ++i) {
    tables[i] = robot_controllers[i].plugin->table;
    scene_controller[i] = robot_controllers[i].plugin->HasSceneFunctions() ? 1 : 0;
  }

  const SceneC c_scene(scene);
  const ladder_scene_query query{const_cast<Scene*>(&scene), &QueryDistance, &QueryRay};
  PoseQuery pose_query(scene);
  std::vector<ladder_vec2> position(n), attachment(n), spring(n), force(n), commands(n);
  ladder_scene_state state{};
  state.struct_size = sizeof state;
  state.robot_count = static_cast<uint32_t>(n);
  state.position = position.data();
  state.attachment = attachment.data();
  state.spring = spring.data();
  state.force = force.data();
  state.contact = -1;
  // A world with only the paper's functions (a paper-shaped scene: n = 2) is run through them.
  ladder_world_state paper_state{};
  auto from_paper = [&] {
    for (size_t r = 0; r < 2; ++r) {
      position[r] = paper_state.position[r];
      attachment[r] = paper_state.ladder_end[r];
      spring[r] = paper_state.spring[r];
      force[r] = paper_state.force[r];
    }
    state.payload = ToC(RigidFit(
        2, [&](size_t i) { return scene.attachment[i]; },
        [&](size_t i) { return ToVec2(attachment[i]); }));
    state.contact = -1;
  };
  char error[512] = "";
  if (scene_world) {
    if (wt.world_reset_scene(world->get(), &c_scene.c(), &state, error, sizeof error) !=
        LADDER_OK) {
      return finish(RunStatus::kError, world_name + " failed to reset: " + error);
    }
  } else {
    const ladder_instance instance{c_scene.c().start[0],      c_scene.c().start[1],
                                   c_scene.c().goal[0],       c_scene.c().goal[1],
                                   scene.reference_length,    scene.robots[0].radius,
                                   scene.robots[0].max_speed, scene.dt};
    if (wt.world_reset(world->get(), &instance, &paper_state, error, sizeof error) != LADDER_OK) {
      return finish(RunStatus::kError, world_name + " failed to reset: " + error);
    }
    from_paper();
  }

  ladder_scene_observation obs{};
  obs.struct_size = sizeof obs;
  obs.robot_count = static_cast<uint32_t>(n);
  obs.position = position.data();
  obs.attachment = attachment.data();
  obs.goal = c_scene.c().goal;
  obs.robots = c_scene.c().robots;
  obs.scene = &c_scene.c();
  obs.query = &query;
  obs.pose_query = pose_query.c();
  const double tolerance2 = options.tolerance * options.tolerance;
  const double sigma_scale = 100.0 / scene.reference_length;
  double sigma_sum = 0.0;
  m.path_length.assign(n, 0.0);
  m.final_error.assign(n, 0.0);
  m.robot_max_sigma.assign(n, 0.0);
  std::vector<Vec2> placed(n), at(n), before(n);
  std::string failure;
  LoopLimits limits(options, started);
  std::string message;
  int64_t t = 0;
  for (;; ++t) {
    bool arrived = true;
    for (size_t i = 0; i < n; ++i) {
      placed[i] = ToVec2(position[i]);
      at[i] = ToVec2(attachment[i]);
      const double sigma = sigma_scale * ToVec2(spring[i]).norm();
      sigma_sum += sigma;
      m.robot_max_sigma[i] = std::max(m.robot_max_sigma[i], sigma);
      arrived = arrived && (placed[i] - ToVec2(obs.goal[i])).squaredNorm() <= tolerance2;
    }
    if (scene_trajectory != nullptr) {
      std::vector<double> sigmas(n);
      for (size_t i = 0; i < n; ++i) sigmas[i] = sigma_scale * ToVec2(spring[i]).norm();
      scene_trajectory->push_back({static_cast<double>(t) * scene.dt, placed, at, sigmas});
    }
    if (trajectory != nullptr && n == 2) {
      trajectory->push_back({static_cast<double>(t) * scene.dt, placed[0], placed[1], at[0], at[1],
                             sigma_scale * ToVec2(spring[0]).norm(),
                             sigma_scale * ToVec2(spring[1]).norm()});
    }
    if (!scene.obstacles.empty() || scene.has_bounds || state.contact >= 0) {
      std::optional<Collision> hit;
      if (state.contact >= 0) {
        hit = Collision{std::min(static_cast<size_t>(state.contact), n),
                        "something (a contact the world reported)"};
      } else {
        hit = FindCollision(scene, placed, at);
        m.clearance = std::min(m.clearance, hit ? 0.0 : ClearanceOfFreeState(scene, placed, at));
      }
      if (hit) {
        m.status = RunStatus::kCollision;
        m.collision_step = t;
        m.collision_part = PartName(scene, hit->part);
        message = m.collision_part + " met " + hit->with + " at step " + std::to_string(t);
        break;
      }
    }
    if (arrived) {
      m.status = RunStatus::kReached;
      break;
    }
    if (t >= options.max_steps) {
      m.status = RunStatus::kTimeout;
      break;
    }
    if (limits.Reached(t, &m.status, &message)) break;
    obs.step = t;
    obs.payload = state.payload;
    for (size_t r = 0; r < n && failure.empty(); ++r) {
      obs.self = static_cast<uint32_t>(r);
      obs.spring = spring[r];
      obs.force = force[r];
      int32_t rc = LADDER_OK;
      const ladder_plugin& ct = *tables[r];
      if (scene_controller[r] != 0) {
        rc = ct.controller_compute_scene(controllers[r]->get(), &obs, &commands[r], error,
                                         sizeof error);
      } else {
        // The paper's observation of a paper-shaped scene (n = 2): "other" is the partner.
        const size_t o = 1 - r;
        const ladder_observation paper{position[r],
                                       position[o],
                                       obs.goal[r],
                                       obs.goal[o],
                                       spring[r],
                                       force[r],
                                       scene.reference_length,
                                       scene.robots[r].radius,
                                       scene.robots[r].max_speed,
                                       scene.dt};
        rc =
            ct.controller_compute(controllers[r]->get(), &paper, &commands[r], error, sizeof error);
      }
      if (rc != LADDER_OK) {
        failure = std::string("controller '") + ct.name + "' (robot " + std::to_string(r) +
                  ") failed at step " + std::to_string(t) + ": " + error;
      } else if (!ToVec2(commands[r]).allFinite()) {
        failure = std::string("controller '") + ct.name + "' (robot " + std::to_string(r) +
                  ") returned the non-finite velocity " + PointText(ToVec2(commands[r])) +
                  " at step " + std::to_string(t);
      }
    }
    if (!failure.empty()) break;
    before = placed;
    const int32_t rc =
        scene_world
            ? wt.world_step_scene(world->get(), commands.data(), &state, error, sizeof error)
            : wt.world_step(world->get(), commands.data(), &paper_state, error, sizeof error);
    if (rc != LADDER_OK) {
      failure = world_name + " failed at step " + std::to_string(t) + ": " + error;
      break;
    }
    if (!scene_world) from_paper();
    bool finite = true;
    for (size_t i = 0; i < n; ++i) {
      const Vec2 after = ToVec2(position[i]);
      finite = finite && after.allFinite() && ToVec2(attachment[i]).allFinite();
      m.path_length[i] += (after - before[i]).norm();
    }
    if (!finite) {
      failure = world_name + " reported a non-finite position after step " + std::to_string(t);
      break;
    }
  }
  m.steps = t;
  for (size_t i = 0; i < n; ++i) {
    m.final_error[i] = (ToVec2(position[i]) - ToVec2(obs.goal[i])).norm();
    m.max_sigma = std::max(m.max_sigma, m.robot_max_sigma[i]);
  }
  m.mean_sigma = sigma_sum / (static_cast<double>(n) * static_cast<double>(t + 1));
  m.path_length_a = m.path_length[0];
  m.path_length_b = m.path_length[1];
  m.max_sigma_a = m.robot_max_sigma[0];
  m.max_sigma_b = m.robot_max_sigma[1];
  m.final_error_a = m.final_error[0];
  m.final_error_b = m.final_error[1];
  CheckMetricsFinite(m, t, &failure);
  if (!failure.empty()) return finish(RunStatus::kError, std::move(failure));
  return finish(m.status, std::move(message));
}

}  // namespace ladder
