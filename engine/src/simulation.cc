#include "simulation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iterator>
#include <optional>

#include "error.h"
#include "instance.h"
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

RunMetrics Simulate(const PluginInfo& world_info, const ParamArguments& world_values,
                    const PluginInfo& controller_info, const ParamArguments& controller_values,
                    const Instance& instance, const SimulationOptions& options,
                    std::vector<TrajectorySample>* trajectory) {
  RunMetrics m;
  const auto started = std::chrono::steady_clock::now();
  auto finish = [&](RunStatus status, std::string error) {
    m.status = status;
    m.reached = status == RunStatus::kReached;
    m.error = std::move(error);
    m.wall_us = std::chrono::duration_cast<std::chrono::microseconds>(
                    std::chrono::steady_clock::now() - started)
                    .count();
    return m;
  };

  std::optional<PluginObject> world, ctrl_a, ctrl_b;
  try {
    world.emplace(world_info, world_values);
    ctrl_a.emplace(controller_info, controller_values);
    ctrl_b.emplace(controller_info, controller_values);
  } catch (const Error& e) {
    return finish(RunStatus::kError, e.what());
  }
  const ladder_plugin& wt = world->table();
  const ladder_plugin& ct = controller_info.table[0];
  const std::string world_name = std::string("world '") + wt.name + "'";
  const std::string ctrl_name = std::string("controller '") + ct.name + "'";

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
  const auto compute = ct.controller_compute;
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
  // The stop flag is read at every step (a relaxed load: nothing else is shared). The clock is read
  // only when there is a wall-clock limit, and then at a stride that adapts to the steps: fast
  // steps are checked every few thousand, slow ones (a plugin that waits) at every step.
  const std::atomic<bool>* const stop = options.stop;
  const bool wall_limited = options.max_wall_s > 0.0;
  int64_t next_clock_check = 0;
  int64_t clock_stride = 1;
  double last_clock_check_s = 0.0;
  std::string timeout_message;
  int64_t t = 0;
  for (;; ++t) {
    const double sigma_a = sigma_scale * ToVec2(state.spring[0]).norm();
    const double sigma_b = sigma_scale * ToVec2(state.spring[1]).norm();
    sigma_sum += sigma_a + sigma_b;
    sigma_max = std::max(sigma_max, std::max(sigma_a, sigma_b));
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
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      m.status = RunStatus::kInterrupted;
      break;
    }
    if (wall_limited && t >= next_clock_check) {
      const double elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (elapsed_s >= options.max_wall_s) {
        m.status = RunStatus::kTimeout;
        timeout_message =
            "the run took longer than run.max_wall_s = " + FormatNumber(options.max_wall_s) +
            " s and was stopped after " + std::to_string(t) +
            " steps; raise run.max_wall_s, or set it to 0 for no limit";
        break;
      }
      clock_stride = elapsed_s - last_clock_check_s < 1e-4
                         ? std::min<int64_t>(clock_stride * 2, 4096)
                         : std::max<int64_t>(clock_stride / 2, 1);
      last_clock_check_s = elapsed_s;
      next_clock_check = t + clock_stride;
    }
    for (int r = 0; r < 2 && failure.empty(); ++r) {
      obs[r].self_position = state.position[r];
      obs[r].other_position = state.position[1 - r];
      obs[r].spring = state.spring[r];
      obs[r].force = state.force[r];
      if (compute(controllers[r], &obs[r], &commands[r], error, sizeof error) != LADDER_OK) {
        failure = ctrl_name + robot(r) + " failed at step " + std::to_string(t) + ": " + error;
      } else if (!ToVec2(commands[r]).allFinite()) {
        failure = ctrl_name + robot(r) + " returned the non-finite velocity " +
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
  // A plugin can drive a sum or a square past double range with every position finite; an
  // infinite or NaN metric is no result, so the run ends with an error saying which, and the
  // metric is NaN (stored as NULL, printed as null).
  double* const metrics[] = {&m.max_sigma,     &m.mean_sigma,    &m.path_length_a,
                             &m.path_length_b, &m.final_error_a, &m.final_error_b};
  const char* const names[] = {"max_sigma",     "mean_sigma",    "path_length_a",
                               "path_length_b", "final_error_a", "final_error_b"};
  for (size_t i = 0; i < std::size(metrics); ++i) {
    if (std::isfinite(*metrics[i])) continue;
    if (failure.empty()) {
      failure = std::string("the run's ") + names[i] + " came out as " + FormatNumber(*metrics[i]) +
                " after " + std::to_string(t) +
                " steps: the numbers overflowed double precision; rescale the instance "
                "(ladder_length, max_speed, run.dt) or check the world plugin";
    }
    *metrics[i] = std::nan("");
  }
  if (!failure.empty()) return finish(RunStatus::kError, std::move(failure));
  return finish(m.status, std::move(timeout_message));
}

}  // namespace ladder
