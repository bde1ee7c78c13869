#include "sweep_runner.h"

#include <tbb/concurrent_hash_map.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

#include "config.h"
#include "error.h"
#include "exclusive_scheduler.h"
#include "instance.h"
#include "interrupt.h"
#include "record_filter.h"
#include "reference.h"
#include "scene_templates.h"
#include "sha256.h"
#include "simulation.h"
#include "text.h"

namespace ladder {
namespace {

// A run's solver_status: the solver's status when it gave a time, "unsolved" when it said so,
// "failed" when it failed or its answer was refused (the reason is in the run's error, or
// ladder solve tells it).
std::string StoredSolverStatus(const ReferenceResult& r) {
  if (r.ok) return SolutionStatusName(r.status);
  return r.status == LADDER_SOLUTION_UNSOLVED ? "unsolved" : "failed";
}

template <typename T>
void AppendBytes(std::string& key, const T& value) {
  key.append(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

struct ReferenceCache::Impl {
  tbb::concurrent_hash_map<std::string, ReferenceResult> solved;
};

ReferenceCache::ReferenceCache() : impl_(std::make_unique<Impl>()) {}
ReferenceCache::~ReferenceCache() = default;

namespace {

// The start of a cache key: the solver, identified by its registry entry (the same library's
// same solver), and its parameter values.
std::string SolverKey(const PluginInfo& solver, const ParamArguments& values) {
  std::string key;
  AppendBytes(key, reinterpret_cast<std::uintptr_t>(&solver));
  for (double v : values.numbers) AppendBytes(key, v);
  for (const std::string& text : values.texts) {
    AppendBytes(key, text.size());
    key += text;
  }
  return key;
}

}  // namespace

ReferenceResult ReferenceCache::SolveScene(const PluginInfo& solver, const ParamArguments& values,
                                           const Scene& scene, const std::string& scene_sha256) {
  // The scene's hash covers everything a solver is given (docs/results-db.md, scene_sha256).
  const std::string key = SolverKey(solver, values) + "scene " + scene_sha256;
  {
    tbb::concurrent_hash_map<std::string, ReferenceResult>::const_accessor found;
    if (impl_->solved.find(found, key)) return found->second;
  }
  ReferenceResult r = SolveSceneReference(solver, values, scene);
  impl_->solved.insert({key, r});
  return r;
}

ReferenceResult ReferenceCache::Solve(const PluginInfo& solver, const ParamArguments& values,
                                      const Instance& instance) {
  std::string key = SolverKey(solver, values) + "paper ";
  for (const Vec2& p : {instance.a_start, instance.b_start, instance.a_goal, instance.b_goal}) {
    AppendBytes(key, p.x());
    AppendBytes(key, p.y());
  }
  AppendBytes(key, instance.ladder_length);
  AppendBytes(key, instance.robot_radius);
  AppendBytes(key, instance.max_speed);
  AppendBytes(key, instance.dt);
  {
    tbb::concurrent_hash_map<std::string, ReferenceResult>::const_accessor found;
    if (impl_->solved.find(found, key)) return found->second;
  }
  // Two threads may solve the same instance at once; the solver is deterministic, so either
  // answer is the answer.
  ReferenceResult r = SolveReference(solver, values, instance);
  impl_->solved.insert({key, r});
  return r;
}

PointProblem BuildProblem(const ExperimentConfig& config) {
  PointProblem problem;
  // With a [scene] template, [instance] gives only the ladder and the robots, which the template
  // places (docs/scenes.md, "The scene library"): the point is then a scene of its own.
  if (config.has_instance && config.instance.placed) {
    try {
      problem.instance = BuildInstance(config.instance, config.run.dt);
    } catch (const InputError& e) {
      throw InputError(config.instance_location + ": " + e.what());
    }
  }
  const std::string& where = config.scene.location;
  try {
    problem.scene =
        config.scene.has_template()
            ? BuildTemplateScene(config.scene, config.has_instance ? &config.instance : nullptr,
                                 config.run.dt)
            : BuildScene(config.scene, problem.instance ? &*problem.instance : nullptr,
                         config.run.dt);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  if (problem.instance && config.instance.unequal_speeds()) {
    // instance.max_speed_a / max_speed_b: the paper's instance with robots of different speeds.
    const Scene two = SceneOfInstance(*problem.instance, config.instance);
    problem.scene.robots = two.robots;
  }
  const uint32_t needs = problem.scene.Needs();
  if (config.controller_b && problem.scene.robot_count() != 2) {
    throw InputError((config.scene.given ? where : config.instance_location) +
                     ": [controller_b] gives robot B of a pair its own controller, but this scene "
                     "has " +
                     std::to_string(problem.scene.robot_count()) +
                     " robots; remove [controller_b] (every robot runs [controller])");
  }
  problem.paper =
      problem.instance && needs == 0 && config.world.plugin->RunsPaperInstanceDirectly() &&
      config.controller.plugin->RunsPaperInstanceDirectly() &&
      (!config.controller_b || config.controller_b->plugin->RunsPaperInstanceDirectly());
  if (problem.paper) return problem;
  std::vector<std::pair<const PluginInfo*, std::string>> plugins = {
      {config.world.plugin, "world"}, {config.controller.plugin, "controller"}};
  if (config.controller_b) plugins.emplace_back(config.controller_b->plugin, "controller");
  if (config.solver) plugins.emplace_back(config.solver->plugin, "solver");
  for (const auto& [plugin, kind] : plugins) {
    // A solver of the paper's instance still serves a paper-shaped scene.
    if (kind == "solver" && needs == 0 && plugin->RunsPaperInstanceDirectly()) continue;
    const std::string role = kind + " '" + std::string(plugin->name()) + "'";
    if (auto why = WhyPluginCannotRun(*plugin, problem.scene, role)) {
      throw InputError((config.scene.given ? where : config.instance_location) + ": " + *why);
    }
  }
  return problem;
}

namespace {

// The row's columns of a run's metrics, both paths alike.
void FillRow(const RunMetrics& m, PointResult& result) {
  RunRecord& row = result.row;
  row.status = RunStatusName(m.status);
  row.steps = m.steps;
  row.reached = m.reached;
  row.max_sigma = m.max_sigma;
  row.mean_sigma = m.mean_sigma;
  row.path_length_a = m.path_length_a;
  row.path_length_b = m.path_length_b;
  row.error = m.error;
  row.wall_us = m.wall_us;
  result.final_error_a = m.final_error_a;
  result.final_error_b = m.final_error_b;
}

// The paper's instance of a two-robot scene: robot 0 is A, robot 1 is B.
Instance InstanceOfTwo(const Scene& scene) {
  return Instance{scene.start[0],
                  scene.start[1],
                  scene.goal[0],
                  scene.goal[1],
                  scene.reference_length,
                  scene.robots[0].radius,
                  scene.robots[0].max_speed,
                  scene.dt};
}

}  // namespace

ReferenceResult SolveProblemReference(const ExperimentConfig& config, const PointProblem& problem,
                                      double sample_dt) {
  const PluginInfo& solver = *config.solver->plugin;
  const ParamArguments& values = config.solver->values;
  if (problem.paper) return SolveReference(solver, values, *problem.instance, sample_dt);
  const Scene& scene = problem.scene;
  if (scene.Needs() == 0 && solver.RunsPaperInstanceDirectly()) {
    return SolveReference(solver, values,
                          problem.instance ? *problem.instance : InstanceOfTwo(scene), sample_dt);
  }
  return SolveSceneReference(solver, values, scene, sample_dt);
}

namespace {

// A run of a scene (SimulateScene) into the row: the paper's columns hold robots 0 and 1, L,
// alpha_deg and beta_deg the paper's frame of a two-robot scene (NULL for more robots).
void RunScenePoint(const ExperimentConfig& config, const PointProblem& problem, bool record,
                   ReferenceCache* cache, const std::atomic<bool>* stop, PointResult& result) {
  RunRecord& row = result.row;
  const Scene& scene = problem.scene;
  const uint32_t needs = scene.Needs();
  if (problem.instance) {
    const PaperFrame frame = DescribeForRecord(config.instance, *problem.instance);
    row.L = frame.L;
    row.alpha_deg = frame.alpha_deg;
    row.beta_deg = frame.beta_deg;
  } else if (scene.robot_count() == 2) {
    const PaperFrame frame = DescribeInstance(InstanceOfTwo(scene));
    row.L = frame.L;
    row.alpha_deg = frame.alpha_deg;
    row.beta_deg = frame.beta_deg;
  } else {
    row.L = row.alpha_deg = row.beta_deg = std::nan("");
  }
  row.scene_sha256 = SceneSha256(scene);
  std::optional<ReferenceResult>& reference = result.reference;
  if (config.solver) {
    const PluginInfo& solver = *config.solver->plugin;
    const ParamArguments& values = config.solver->values;
    // The paper's instance goes to a solver of the paper's functions as such; anything else is
    // solved as a scene (by a solver that declares it, as the checks before ensured).
    const bool as_paper = needs == 0 && solver.RunsPaperInstanceDirectly();
    const Instance two =
        as_paper ? (problem.instance ? *problem.instance : InstanceOfTwo(scene)) : Instance{};
    if (as_paper) {
      reference = cache != nullptr ? cache->Solve(solver, values, two)
                                   : SolveReference(solver, values, two);
    } else {
      reference = cache != nullptr ? cache->SolveScene(solver, values, scene, row.scene_sha256)
                                   : SolveSceneReference(solver, values, scene);
    }
    // A recorded run of two robots keeps the optimal motion beside its own, as the paper's
    // instance does (robot 0 as a, robot 1 as b), sampled on the run's time grid, through the
    // same entry point of the solver.
    if (record && reference->ok && scene.robot_count() == 2) {
      const double per_dt = reference->optimal_time / scene.dt;
      const double k = std::max(1.0, std::ceil(per_dt / static_cast<double>(kMaxReferenceSamples)));
      const ReferenceResult sampled =
          as_paper ? SolveReference(solver, values, two, k * scene.dt)
                   : SolveSceneReference(solver, values, scene, k * scene.dt);
      if (sampled.ok && as_paper) {
        row.optimal.assign(sampled.trajectory.begin(), sampled.trajectory.end());
      } else if (sampled.ok) {
        row.optimal.reserve(sampled.scene_trajectory.size());
        for (const SceneReferenceSample& p : sampled.scene_trajectory) {
          if (p.positions.size() == 2) row.optimal.push_back({p.t, p.positions[0], p.positions[1]});
        }
      }
    }
  }
  std::vector<RobotController> controllers(
      scene.robot_count(), RobotController{config.controller.plugin, &config.controller.values});
  if (config.controller_b) {
    controllers[1] = RobotController{config.controller_b->plugin, &config.controller_b->values};
  }
  const RunMetrics m = SimulateScene(
      *config.world.plugin, config.world.values, controllers, scene,
      SimulationOptions{config.run.tolerance, config.run.max_steps, config.run.max_wall_s, stop},
      record && scene.robot_count() == 2 ? &row.trajectory : nullptr,
      record ? &row.scene_trajectory : nullptr);
  row.robot_count = static_cast<int64_t>(scene.robot_count());
  row.scene_json = SceneJson(scene);
  if (std::isfinite(m.clearance)) row.clearance = m.clearance;
  if (m.collision_step >= 0) row.collision_step = m.collision_step;
  row.collision_part = m.collision_part;
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    row.robots.push_back({m.path_length[i], m.robot_max_sigma[i], m.final_error[i]});
  }
  FillRow(m, result);
  SceneRunMetrics& sm = result.scene.emplace();
  sm.robot_count = scene.robot_count();
  sm.obstacle_count = scene.obstacles.size();
  sm.path_length = m.path_length;
  sm.final_error = m.final_error;
  sm.max_sigma = m.robot_max_sigma;
  sm.clearance = m.clearance;
  sm.collision_step = m.collision_step;
  sm.collision_part = m.collision_part;
  if (reference) row.solver_status = StoredSolverStatus(*reference);
  if (reference && reference->ok) {
    row.optimal_time = reference->optimal_time;
    if (reference->optimal_time > 0.0 && m.status == RunStatus::kReached) {
      const double ratio = static_cast<double>(m.steps) * scene.dt / reference->optimal_time;
      if (std::isfinite(ratio)) row.ratio = ratio;
    }
  }
}

}  // namespace

void RunResolvedPoint(const ExperimentConfig& config, const PointProblem& problem, bool record,
                      ReferenceCache* cache, const std::atomic<bool>* stop, PointResult& result) {
  if (!problem.paper) {
    RunScenePoint(config, problem, record, cache, stop, result);
    return;
  }
  const Instance& instance = *problem.instance;
  RunRecord& row = result.row;
  row.robot_count = 2;
  row.scene_sha256 = SceneSha256(problem.scene);
  const PaperFrame frame = DescribeForRecord(config.instance, instance);
  row.L = frame.L;
  row.alpha_deg = frame.alpha_deg;
  row.beta_deg = frame.beta_deg;
  std::optional<ReferenceResult>& reference = result.reference;
  if (config.solver) {
    const PluginInfo& solver = *config.solver->plugin;
    const ParamArguments& values = config.solver->values;
    // The time is solved as for any run, recorded or not, so recording changes no number.
    reference = cache != nullptr ? cache->Solve(solver, values, instance)
                                 : SolveReference(solver, values, instance);
    if (record && reference->ok) {
      // The motion is sampled every dt, or every k dt when dt would give more than
      // kMaxReferenceSamples samples: bounded memory, and still on the run's time grid.
      const double per_dt = reference->optimal_time / instance.dt;
      const double k = std::max(1.0, std::ceil(per_dt / static_cast<double>(kMaxReferenceSamples)));
      const ReferenceResult sampled = SolveReference(solver, values, instance, k * instance.dt);
      if (sampled.ok) {
        row.optimal.reserve(sampled.trajectory.size());
        for (const ReferenceSample& p : sampled.trajectory) row.optimal.push_back(p);
      }
    }
  }
  const RobotController a{config.controller.plugin, &config.controller.values};
  const RobotController b = config.controller_b ? RobotController{config.controller_b->plugin,
                                                                  &config.controller_b->values}
                                                : a;
  const RunMetrics m = Simulate(
      *config.world.plugin, config.world.values, {a, b}, instance,
      SimulationOptions{config.run.tolerance, config.run.max_steps, config.run.max_wall_s, stop},
      record ? &row.trajectory : nullptr);
  FillRow(m, result);
  row.robots = {{m.path_length_a, m.max_sigma_a, m.final_error_a},
                {m.path_length_b, m.max_sigma_b, m.final_error_b}};
  if (reference) row.solver_status = StoredSolverStatus(*reference);
  if (reference && reference->ok) {
    row.optimal_time = reference->optimal_time;
    if (reference->optimal_time > 0.0 && m.status != RunStatus::kError) {
      const double ratio = static_cast<double>(m.steps) * instance.dt / reference->optimal_time;
      if (std::isfinite(ratio)) {
        row.ratio = ratio;
      } else {
        row.status = "error";
        row.error = "ratio = steps * dt / optimal_time = " + std::to_string(m.steps) + " * " +
                    FormatNumber(instance.dt) + " / " + FormatNumber(reference->optimal_time) +
                    " overflows double precision; rescale the instance";
      }
    }
  }
}

namespace {

// A point whose config is resolved, not yet run: its row holds the point, the plugin names and
// params_json, or is already the error row when resolving failed (then config is empty).
struct ResolvedPoint {
  PointResult result;
  std::optional<ExperimentConfig> config;
  bool record = false;
};

void MakeErrorRow(RunRecord& row, const std::exception& e) {
  row.status = "error";
  row.error = e.what();
  if (row.controller.empty()) row.controller = "?";
  if (row.world.empty()) row.world = "?";
  if (row.params_json.empty()) row.params_json = "{}";
}

// Reads the points of one sweep: the config of each from a PointResolver, which resolves each
// section once for the points that share it, and each [run] record filter parsed once.
class PointReader {
 public:
  PointReader(const SweepInput& input, const PluginRegistry& registry)
      : input_(input), resolver_(input.document, registry) {}

  ResolvedPoint Resolve(uint64_t index) const {
    ResolvedPoint p;
    RunRecord& row = p.result.row;
    row.point_index = index;
    try {
      row.point_key = input_.plan.PointKey(index);
      ExperimentConfig& config =
          p.config.emplace(resolver_.Resolve(input_.plan.Overrides(index), &row.params_json));
      row.controller = config.ControllerName();
      row.world = config.world.plugin->name();
      if (config.solver) row.solver = config.solver->plugin->name();
      p.record = config.run.record != "none" &&
                 Filter(config.run.record).Matches([&](std::string_view table) {
                   return config.Table(table);
                 });
    } catch (const std::exception& e) {
      p.config.reset();
      MakeErrorRow(row, e);
    }
    return p;
  }

 private:
  // The filter `text` parsed, once for each of a few distinct texts (a sweep has one, as a rule).
  RecordFilter Filter(const std::string& text) const {
    {
      const std::lock_guard lock(mutex_);
      const auto it = filters_.find(text);
      if (it != filters_.end()) return it->second;
    }
    RecordFilter filter = RecordFilter::Parse(text);
    const std::lock_guard lock(mutex_);
    if (filters_.size() < kMaxCachedFilters) filters_.emplace(text, filter);
    return filter;
  }

  static constexpr size_t kMaxCachedFilters = 64;
  const SweepInput& input_;
  PointResolver resolver_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, RecordFilter> filters_;
};

RunRecord FinishPoint(ResolvedPoint&& p, ReferenceCache* cache, const std::atomic<bool>* stop) {
  if (p.config) {
    try {
      const ExperimentConfig& config = *p.config;
      if (p.record) CheckRecordable(config.run);  // ValidateSweep refuses this before a sweep
      RunResolvedPoint(config, BuildProblem(config), p.record, cache, stop, p.result);
    } catch (const std::exception& e) {
      MakeErrorRow(p.result.row, e);
    }
  }
  return std::move(p.result.row);
}

// A point of a sweep whose plugins name exclusive resources, as the scheduler holds it.
struct ExclusivePoint {
  uint64_t ordinal = 0, index = 0;
  std::vector<std::string> resources;
  ResolvedPoint point;
};

// The exclusive resources of a point's plugins (ABI 1.3), each once. Asked of instances made for
// the purpose: the run makes its own.
std::vector<std::string> PointResources(const ExperimentConfig& config) {
  std::vector<std::string> out;
  auto add = [&](const PluginInfo& info, const ParamArguments& values) {
    if (!info.HasExclusiveResources()) return;
    for (std::string& r : PluginObject(info, values).ExclusiveResources()) {
      if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(std::move(r));
    }
  };
  add(*config.world.plugin, config.world.values);
  add(*config.controller.plugin, config.controller.values);
  if (config.controller_b) add(*config.controller_b->plugin, config.controller_b->values);
  if (config.solver) add(*config.solver->plugin, config.solver->values);
  return out;
}

}  // namespace

RunRecord RunPoint(const SweepInput& input, uint64_t index, const PluginRegistry& registry,
                   ReferenceCache* cache, const std::atomic<bool>* stop) {
  return FinishPoint(PointReader(input, registry).Resolve(index), cache, stop);
}

namespace {

// Calls `visit` with the config of the sweep's first point and of each value of each axis (the
// other axes at their first value): every plugin and scene file the sweep names.
void ForEachAxisValue(const SweepInput& input, const PluginRegistry& registry,
                      const std::function<void(const ExperimentConfig&)>& visit) {
  const PointResolver resolver(input.document, registry);
  const std::vector<std::string> first = input.plan.Overrides(0);
  visit(resolver.Resolve(first));
  for (size_t a = 0; a < input.plan.axes().size(); ++a) {
    for (const std::string& value : input.plan.axes()[a].values) {
      std::vector<std::string> point = first;
      point[a] = input.plan.axes()[a].key + "=" + value;
      visit(resolver.Resolve(point));
    }
  }
}

}  // namespace

std::vector<SceneFileRecord> SweepSceneFiles(const SweepInput& input,
                                             const PluginRegistry& registry) {
  std::set<SceneFileRecord> files;
  ForEachAxisValue(input, registry, [&](const ExperimentConfig& c) {
    if (!c.scene.file.empty()) files.insert({c.scene.file, c.scene.file_sha256});
  });
  return {files.begin(), files.end()};
}

std::vector<PluginRecord> SweepPlugins(const SweepInput& input, const PluginRegistry& registry) {
  std::set<const PluginInfo*> used;
  ForEachAxisValue(input, registry, [&](const ExperimentConfig& c) {
    used.insert(c.world.plugin);
    used.insert(c.controller.plugin);
    if (c.controller_b) used.insert(c.controller_b->plugin);
    if (c.solver) used.insert(c.solver->plugin);
  });
  std::vector<PluginRecord> out;
  out.reserve(used.size());
  for (const PluginInfo* p : used) {
    const PluginBuild build = p->Build();
    out.push_back({KindName(p->kind()), std::string(p->name()), std::string(p->version()), p->path,
                   Sha256OfFile(p->path), build.optimised, build.ndebug});
  }
  return out;
}

namespace {

// The in-place progress line: points done, rate, ETA.
class ProgressLine {
 public:
  ProgressLine(bool enabled, uint64_t planned) : enabled_(enabled), planned_(planned) {}
  void Update(uint64_t done, double elapsed_s, bool force) {
    if (!enabled_ || (!force && elapsed_s - last_s_ < 0.25)) return;
    last_s_ = elapsed_s;
    const double rate = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
    const double pct = planned_ > 0 ? 100.0 * static_cast<double>(done) / planned_ : 100.0;
    char eta[32] = "?";
    if (rate > 0.0) {
      const double left = static_cast<double>(planned_ - done) / rate;
      std::snprintf(eta, sizeof eta, "%.0f s", std::ceil(left));
    }
    std::fprintf(stderr, "\r\033[Kladder: %llu/%llu points (%.1f %%), %.0f points/s, ETA %s",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(planned_),
                 pct, rate, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void Finish() {
    if (drawn_) {
      std::fprintf(stderr, "\r\033[K");
      std::fflush(stderr);
    }
  }

 private:
  bool enabled_;
  uint64_t planned_;
  double last_s_ = -1.0;
  bool drawn_ = false;
};

struct Chunk {
  uint64_t first_ordinal = 0;  ///< position of points[0] among the points this call runs
  std::vector<uint64_t> points;
};

using Clock = std::chrono::steady_clock;

// A finished row waits at most this long for the rows before it (in point order) before it is
// written without them, and no row waits longer than this for its commit; with the writer's wake
// period, every finished row is stored well within a second.
constexpr auto kHoldBack = std::chrono::milliseconds(500);
constexpr auto kWakePeriod = std::chrono::milliseconds(50);
// After the first signal: how long the runs in flight may take to stop before stderr says that a
// second signal stops at once.
constexpr auto kStopHint = std::chrono::seconds(1);

// The point a worker thread is running (index + 1; 0: none), for the message when a plugin calls
// exit() on that thread.
thread_local uint64_t t_running_point = 0;

// What a running sweep has finished, between the workers that compute its rows and the DB. One
// writer thread stores the rows: in point order as long as no point holds the others up, and a
// row that has waited kHoldBack for a slower point before it is written anyway, so a slow point
// never keeps finished work out of the DB. The same thread is the sweep's watchdog: the first
// SIGINT/SIGTERM sets the stop flag that the runs in flight check at every step, a second one
// stores what is finished and ends the process at once (ExitNow), as does a plugin calling exit()
// (through an atexit handler). Lock order: store_mutex_, then mutex_; workers take only mutex_.
class SweepWriter {
 public:
  SweepWriter(const SweepInput& input, ResultsStore& store, int64_t experiment_id,
              const SweepOptions& options, uint64_t planned)
      : input_(input),
        store_(store),
        experiment_id_(experiment_id),
        commit_rows_(std::max<uint64_t>(1, options.commit_rows)),
        progress_(options.progress, planned),
        on_progress_(options.on_progress),
        planned_(planned) {}

  const std::atomic<bool>& stop() const { return stop_; }
  bool stopping() const { return stop_.load(); }

  void Started(uint64_t index) {
    const std::lock_guard lock(mutex_);
    running_.insert(index);
  }

  /// A finished row, stored later by the writer. Waits while the writer is far behind, so that
  /// rows (and their trajectories) do not pile up in memory.
  void Finished(uint64_t ordinal, uint64_t index, RunRecord row) {
    std::unique_lock lock(mutex_);
    running_.erase(index);
    ++summary_.points;
    summary_.steps += row.steps;
    if (row.status == "reached") {
      ++summary_.reached;
    } else if (row.status == "timeout") {
      ++summary_.timeout;
    } else if (row.status == "collision") {
      ++summary_.collision;
    } else {
      ++summary_.error;
    }
    waiting_.emplace(ordinal, Waiting{std::move(row), Clock::now()});
    room_.wait(lock, [&] {
      return waiting_.size() + pending_.size() < 2 * commit_rows_ || closing_ || failed_;
    });
  }

  /// A point whose run was stopped (or never started) by the stop flag: not stored.
  void Abandoned(uint64_t ordinal, uint64_t index) {
    const std::lock_guard lock(mutex_);
    running_.erase(index);
    left_early_.insert(ordinal);
  }

  /// The writer thread: stores rows and watches the signals until Close().
  void Run() {
    std::unique_lock lock(mutex_);
    bool signalled = false, said_stopping = false;
    Clock::time_point signalled_at;
    for (;;) {
      wake_.wait_for(lock, kWakePeriod);
      const Clock::time_point now = Clock::now();
      const int signals = InterruptCount();
      if (signals >= 2) {
        lock.unlock();
        ExitNow(Why::kSecondSignal, InterruptExitCode());
      }
      if (signals == 1 && !signalled) {
        signalled = true;
        signalled_at = now;
        stop_ = true;
      }
      if (signalled && !said_stopping && !closing_ && now - signalled_at >= kStopHint &&
          !running_.empty()) {
        said_stopping = true;
        progress_.Finish();
        std::fprintf(stderr,
                     "ladder: stopping: waiting for the run of %s to reach its next step; send "
                     "the signal again (Ctrl-C) to store what is finished and stop at once\n",
                     RunningText().c_str());
        std::fflush(stderr);
      }
      Collect(now, closing_);
      const bool due = !pending_.empty() &&
                       (closing_ || pending_.size() >= commit_rows_ || now - oldest_ >= kHoldBack);
      if (due) {
        lock.unlock();
        Commit();
        lock.lock();
      }
      progress_.Update(summary_.points, std::chrono::duration<double>(now - started_).count(),
                       false);
      if (closing_ && pending_.empty() && waiting_.empty()) break;
      if (on_progress_ && summary_.points != reported_ && now - reported_at_ >= kReportPeriod) {
        reported_at_ = now;
        lock.unlock();
        Report();
        lock.lock();
      }
    }
    progress_.Finish();
    const bool unreported = summary_.points != reported_;
    lock.unlock();
    if (on_progress_ && unreported) Report();
  }

  /// Whether on_progress stopped the sweep.
  bool cancelled() const { return cancelled_.load(); }

  /// Called once the workers are done: the writer stores what is left and returns.
  void Close() {
    const std::lock_guard lock(mutex_);
    closing_ = true;
    wake_.notify_all();
    room_.notify_all();
  }

  enum class Why { kSecondSignal, kExitCalled };

  /// Stores every finished row, marks the experiment interrupted, says why on stderr, naming the
  /// points still running (not stored: --resume runs them), and ends the process with `code`
  /// without waiting for the runs in flight.
  [[noreturn]] void ExitNow(Why why, int code) {
    std::string message;
    {
      const std::lock_guard store_lock(store_mutex_);
      std::vector<RunRecord> batch;
      std::string running;
      {
        const std::lock_guard lock(mutex_);
        Collect(Clock::now(), /*all=*/true);
        batch.swap(pending_);
        running = RunningText();
        progress_.Finish();
      }
      std::string outcome;
      try {
        if (failure_ == nullptr && !batch.empty()) {
          store_.InsertRuns(experiment_id_, batch);
          stored_ += batch.size();
        }
        store_.FinishExperiment(experiment_id_, "interrupted");
        outcome = "the " + std::to_string(stored_) +
                  " runs finished so far are stored and the experiment is marked interrupted";
      } catch (const std::exception& e) {
        outcome = "storing the finished runs failed (" + std::string(e.what()) + "); the " +
                  std::to_string(stored_) + " runs committed before are intact";
      }
      if (why == Why::kExitCalled) {
        message = "ladder: error: a plugin ended the process (it called exit()) while " +
                  (running.empty() ? std::string("the sweep ran") : "running " + running) + "; " +
                  outcome +
                  "; a plugin must report failures through its return codes: fix or replace it, "
                  "then continue with --resume\n";
      } else {
        message = "ladder: stopped at once by a second signal: " + outcome +
                  (running.empty() ? std::string() : "; the run of " + running + " was abandoned") +
                  " (continue it with --resume)\n";
      }
    }
    std::fflush(stdout);
    std::fputs(message.c_str(), stderr);
    std::fflush(stderr);
    std::_Exit(code);
  }

  /// The points running, by index and point key (mutex_ held): the calling thread's point if it
  /// runs one, else all of them.
  std::string RunningText() const {
    auto describe = [&](uint64_t index) {
      return "point " + std::to_string(index) + " (" + input_.plan.PointKey(index) + ")";
    };
    if (t_running_point != 0) return describe(t_running_point - 1);
    std::vector<std::string> parts;
    for (uint64_t index : running_) {
      if (parts.size() == 4) {
        parts.push_back("and " + std::to_string(running_.size() - 4) + " more");
        break;
      }
      parts.push_back(describe(index));
    }
    return Join(parts, ", ");
  }

  /// After the writer thread has returned.
  SweepSummary summary() const { return summary_; }
  std::exception_ptr failure() const { return failure_; }

 private:
  struct Waiting {
    RunRecord row;
    Clock::time_point finished;
  };

  // Moves rows that are due from waiting_ to pending_ (mutex_ held): the rows next in point
  // order, and those that have waited kHoldBack for a point before them (or all of them).
  void Collect(Clock::time_point now, bool all) {
    auto take = [&](std::map<uint64_t, Waiting>::iterator it) {
      if (pending_.empty()) oldest_ = it->second.finished;
      oldest_ = std::min(oldest_, it->second.finished);
      pending_.push_back(std::move(it->second.row));
      return waiting_.erase(it);
    };
    for (;;) {
      if (left_early_.erase(next_ordinal_) != 0) {
        ++next_ordinal_;
      } else if (!waiting_.empty() && waiting_.begin()->first == next_ordinal_) {
        take(waiting_.begin());
        ++next_ordinal_;
      } else {
        break;
      }
    }
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (all || now - it->second.finished >= kHoldBack) {
        left_early_.insert(it->first);
        it = take(it);
      } else {
        ++it;
      }
    }
  }

  // Tells on_progress how many points are finished (no lock held); a false answer, or a throw,
  // stops the sweep as a first signal does.
  void Report() {
    uint64_t done = 0;
    {
      const std::lock_guard lock(mutex_);
      done = summary_.points;
    }
    reported_ = done;
    bool go_on = false;
    try {
      go_on = on_progress_(done, planned_);
    } catch (...) {
      go_on = false;
    }
    if (!go_on && !cancelled_.exchange(true)) stop_ = true;
  }

  // Writes pending_ in one transaction (store_mutex_ held throughout, so that ExitNow never
  // misses a batch taken out of pending_).
  void Commit() {
    const std::lock_guard store_lock(store_mutex_);
    std::vector<RunRecord> batch;
    {
      const std::lock_guard lock(mutex_);
      batch.swap(pending_);
      room_.notify_all();
    }
    if (batch.empty() || failure_ != nullptr) return;
    try {
      store_.InsertRuns(experiment_id_, batch);
      stored_ += batch.size();
    } catch (...) {
      // The DB failed: what was committed stays; the sweep stops and RunSweep rethrows.
      const std::lock_guard lock(mutex_);
      failure_ = std::current_exception();
      failed_ = true;
      stop_ = true;
      room_.notify_all();
    }
  }

  const SweepInput& input_;
  ResultsStore& store_;
  const int64_t experiment_id_;
  const uint64_t commit_rows_;
  const Clock::time_point started_ = Clock::now();
  std::atomic<bool> stop_{false};

  std::mutex store_mutex_;  // the store, stored_, failure_
  uint64_t stored_ = 0;
  std::exception_ptr failure_;

  mutable std::mutex mutex_;  // everything below
  std::condition_variable wake_, room_;
  std::map<uint64_t, Waiting> waiting_;  // finished rows by ordinal, not yet in pending_
  uint64_t next_ordinal_ = 0;            // every ordinal below it has left waiting_
  std::set<uint64_t> left_early_;        // ordinals above next_ordinal_ that left (or never came)
  std::vector<RunRecord> pending_;       // the next transaction
  Clock::time_point oldest_;             // when the oldest row in pending_ finished
  std::set<uint64_t> running_;           // point indices being computed
  SweepSummary summary_;
  bool closing_ = false;
  bool failed_ = false;
  ProgressLine progress_;
  // on_progress, called by the writer thread alone (Report): what it was told last, and when.
  static constexpr auto kReportPeriod = std::chrono::milliseconds(100);
  const std::function<bool(uint64_t, uint64_t)> on_progress_;
  const uint64_t planned_;
  uint64_t reported_ = UINT64_MAX;  // none yet: the first call comes at once, with 0 if need be
  Clock::time_point reported_at_;
  std::atomic<bool> cancelled_{false};
};

// The sweep whose rows a plugin's exit() must not lose, and the handler that stores them.
std::atomic<SweepWriter*> g_running_sweep{nullptr};

extern "C" void StoreFinishedRunsAtExit() {
  if (SweepWriter* writer = g_running_sweep.exchange(nullptr)) {
    writer->ExitNow(SweepWriter::Why::kExitCalled, static_cast<int>(ExitCode::kRuntimeFailure));
  }
}

// Makes a sweep the one the atexit handler and the signal watchdog act for, while it runs.
class ActiveSweep {
 public:
  explicit ActiveSweep(SweepWriter& writer) {
    static std::once_flag registered;
    std::call_once(registered, [] { std::atexit(&StoreFinishedRunsAtExit); });
    g_running_sweep = &writer;
    SetInterruptWatchdog(true);
  }
  ~ActiveSweep() {
    SetInterruptWatchdog(false);
    g_running_sweep = nullptr;
  }
  ActiveSweep(const ActiveSweep&) = delete;
  ActiveSweep& operator=(const ActiveSweep&) = delete;
};

// Whether a point of the sweep may use a plugin that names exclusive resources. When the sweep's
// plugins cannot be listed (a point fails to resolve), yes: asking costs time, not correctness.
bool MayNameExclusiveResources(const SweepInput& input, const PluginRegistry& registry) {
  try {
    for (const PluginRecord& p : SweepPlugins(input, registry)) {
      const std::optional<ladder_kind> kind = KindFromName(p.kind);
      const PluginInfo* info = kind ? registry.Find(*kind, p.name) : nullptr;
      if (info == nullptr || info->HasExclusiveResources()) return true;
    }
    return false;
  } catch (const std::exception&) {
    return true;
  }
}

}  // namespace

SweepSummary RunSweep(const SweepInput& input, const PluginRegistry& registry, ResultsStore& store,
                      int64_t experiment_id, const SweepOptions& options) {
  const auto started = Clock::now();
  const uint64_t total = input.plan.size();
  const uint64_t shards = std::max<uint32_t>(1, options.shard_count);
  std::vector<bool> stored(total, false);
  for (uint64_t i : options.skip) {
    if (i < total) stored[i] = true;
  }
  uint64_t planned = 0;
  for (uint64_t i = options.shard_index; i < total; i += shards) {
    if (!stored[i]) ++planned;
  }
  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  // Small chunks keep the threads busy to the end; each is a handful of points at most.
  const uint64_t chunk_size =
      std::clamp<uint64_t>(planned / (static_cast<uint64_t>(threads) * 64), 1, 32);
  ReferenceCache cache;
  const PointReader points(input, registry);
  SweepWriter writer(input, store, experiment_id, options, planned);
  // Only a sweep with a plugin that may name exclusive resources pays for asking each point.
  const bool exclusive = MayNameExclusiveResources(input, registry);
  ExclusiveScheduler<ExclusivePoint> scheduler;
  // Runs a point whose resources (if any) the caller holds, and stores or abandons its row.
  auto run = [&](uint64_t ordinal, uint64_t index, ResolvedPoint&& point) {
    if (writer.stopping()) {
      writer.Abandoned(ordinal, index);
      return;
    }
    writer.Started(index);
    t_running_point = index + 1;
    RunRecord row = FinishPoint(std::move(point), &cache, &writer.stop());
    t_running_point = 0;
    // A run stopped by the stop flag is no result: --resume runs it again.
    if (row.status == RunStatusName(RunStatus::kInterrupted)) {
      writer.Abandoned(ordinal, index);
    } else {
      writer.Finished(ordinal, index, std::move(row));
    }
  };
  // A point of a sweep with exclusive resources: run now, or left to the worker holding one of
  // its resources; then the points this worker's release makes runnable, until there are none.
  auto run_exclusive = [&](uint64_t ordinal, uint64_t index) {
    ExclusivePoint w{ordinal, index, {}, points.Resolve(index)};
    if (w.point.config) {
      try {
        w.resources = PointResources(*w.point.config);
      } catch (const std::exception& e) {
        w.point.config.reset();
        MakeErrorRow(w.point.result.row, e);
      }
    }
    if (w.resources.empty()) {
      run(ordinal, index, std::move(w.point));
      return;
    }
    if (!scheduler.AcquireOrWait(w)) return;
    std::vector<ExclusivePoint> mine;
    mine.push_back(std::move(w));
    while (!mine.empty()) {
      ExclusivePoint next = std::move(mine.back());
      mine.pop_back();
      run(next.ordinal, next.index, std::move(next.point));
      for (ExclusivePoint& handed : scheduler.Release(next.resources)) {
        mine.push_back(std::move(handed));
      }
    }
  };
  uint64_t next = options.shard_index;
  uint64_t next_ordinal = 0;
  {
    const ActiveSweep active(writer);
    std::thread writer_thread([&] { writer.Run(); });
    // Nothing here throws: RunPoint turns every failure of a point into an error row, and the
    // writer keeps a DB failure to itself (it stops the sweep; it is rethrown below).
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_pipeline(
          static_cast<size_t>(threads) * 4,
          tbb::make_filter<void, std::shared_ptr<Chunk>>(
              tbb::filter_mode::serial_in_order,
              [&](tbb::flow_control& flow) -> std::shared_ptr<Chunk> {
                auto chunk = std::make_shared<Chunk>();
                chunk->first_ordinal = next_ordinal;
                while (!InterruptRequested() && !writer.stopping() && next < total &&
                       chunk->points.size() < chunk_size) {
                  if (!stored[next]) chunk->points.push_back(next);
                  next += shards;
                }
                if (chunk->points.empty()) {
                  flow.stop();
                  return nullptr;
                }
                next_ordinal += chunk->points.size();
                return chunk;
              }) &
              tbb::make_filter<std::shared_ptr<Chunk>, void>(
                  tbb::filter_mode::parallel, [&](const std::shared_ptr<Chunk>& chunk) {
                    for (size_t j = 0; j < chunk->points.size(); ++j) {
                      const uint64_t index = chunk->points[j];
                      const uint64_t ordinal = chunk->first_ordinal + j;
                      if (exclusive) {
                        run_exclusive(ordinal, index);
                      } else if (writer.stopping()) {
                        writer.Abandoned(ordinal, index);
                      } else {
                        run(ordinal, index, points.Resolve(index));
                      }
                    }
                  }));
    });
    writer.Close();
    writer_thread.join();
  }
  if (writer.failure()) std::rethrow_exception(writer.failure());
  SweepSummary summary = writer.summary();
  summary.planned = planned;
  summary.cancelled = writer.cancelled();
  summary.interrupted =
      (InterruptRequested() || summary.cancelled) && summary.points < summary.planned;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return summary;
}

}  // namespace ladder
