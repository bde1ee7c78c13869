#include "sweep_runner.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <set>

#include "config.h"
#include "error.h"
#include "instance.h"
#include "interrupt.h"
#include "reference.h"
#include "sha256.h"
#include "simulation.h"

namespace ladder {
namespace {

std::vector<std::string> PointOverrides(const SweepInput& input, uint64_t index) {
  std::vector<std::string> all = input.overrides;
  const std::vector<std::string> point = input.plan.Overrides(index);
  all.insert(all.end(), point.begin(), point.end());
  return all;
}

}  // namespace

RunRecord RunPoint(const SweepInput& input, uint64_t index, const PluginRegistry& registry) {
  RunRecord row;
  row.point_key = input.plan.PointKey(index);
  try {
    const ExperimentConfig config =
        ParseConfig(input.text, input.source_name, PointOverrides(input, index), registry);
    row.controller = config.controller.plugin->name();
    row.world = config.world.plugin->name();
    if (config.solver) row.solver = config.solver->plugin->name();
    row.params_json = config.ResolvedJson().dump();
    const Instance instance = BuildInstance(config.instance, config.run.dt);
    const PaperFrame frame = DescribeForRecord(config.instance, instance);
    row.L = frame.L;
    row.alpha_deg = frame.alpha_deg;
    row.beta_deg = frame.beta_deg;
    std::optional<ReferenceResult> reference;
    if (config.solver) {
      reference = SolveReference(*config.solver->plugin, config.solver->values, instance);
    }
    const RunMetrics m = Simulate(*config.world.plugin, config.world.values,
                                  *config.controller.plugin, config.controller.values, instance,
                                  SimulationOptions{config.run.tolerance, config.run.max_steps});
    row.status = RunStatusName(m.status);
    row.steps = m.steps;
    row.reached = m.reached;
    row.max_sigma = m.max_sigma;
    row.mean_sigma = m.mean_sigma;
    row.path_length_a = m.path_length_a;
    row.path_length_b = m.path_length_b;
    row.error = m.error;
    row.wall_us = m.wall_us;
    if (reference && reference->ok) {
      row.optimal_time = reference->optimal_time;
      if (reference->optimal_time > 0.0 && m.status != RunStatus::kError) {
        row.ratio = static_cast<double>(m.steps) * instance.dt / reference->optimal_time;
      }
    }
  } catch (const std::exception& e) {
    row.status = "error";
    row.error = e.what();
    if (row.controller.empty()) row.controller = "?";
    if (row.world.empty()) row.world = "?";
    if (row.params_json.empty()) row.params_json = "{}";
  }
  return row;
}

std::vector<PluginRecord> SweepPlugins(const SweepInput& input, const PluginRegistry& registry) {
  std::set<const PluginInfo*> used;
  auto collect = [&](const std::vector<std::string>& point) {
    std::vector<std::string> all = input.overrides;
    all.insert(all.end(), point.begin(), point.end());
    const ExperimentConfig c = ParseConfig(input.text, input.source_name, all, registry);
    used.insert(c.world.plugin);
    used.insert(c.controller.plugin);
    if (c.solver) used.insert(c.solver->plugin);
  };
  const std::vector<std::string> first = input.plan.Overrides(0);
  collect(first);
  for (size_t a = 0; a < input.plan.axes().size(); ++a) {
    for (const std::string& value : input.plan.axes()[a].values) {
      std::vector<std::string> point = first;
      point[a] = input.plan.axes()[a].key + "=" + value;
      collect(point);
    }
  }
  std::vector<PluginRecord> out;
  for (const PluginInfo* p : used) {
    out.push_back({KindName(p->kind()), std::string(p->name()), std::string(p->version()), p->path,
                   Sha256OfFile(p->path)});
  }
  return out;
}

SweepSummary RunSweep(const SweepInput& input, const PluginRegistry& registry, ResultsStore& store,
                      int64_t experiment_id, const SweepOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  SweepSummary summary;
  const uint64_t total = input.plan.size();
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  std::vector<RunRecord> rows;
  for (uint64_t begin = 0; begin < total; begin += options.batch) {
    if (InterruptRequested()) {
      summary.interrupted = true;
      break;
    }
    const uint64_t end = std::min(total, begin + options.batch);
    rows.assign(end - begin, RunRecord{});
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<uint64_t>(begin, end, 1),
                        [&](const tbb::blocked_range<uint64_t>& r) {
                          for (uint64_t i = r.begin(); i != r.end(); ++i) {
                            rows[i - begin] = RunPoint(input, i, registry);
                          }
                        });
    });
    store.InsertRuns(experiment_id, rows);
    for (const RunRecord& row : rows) {
      ++summary.points;
      summary.steps += row.steps;
      if (row.status == "reached") {
        ++summary.reached;
      } else if (row.status == "timeout") {
        ++summary.timeout;
      } else {
        ++summary.error;
      }
    }
  }
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace ladder
