#include "sweep_runner.h"

#include <tbb/concurrent_hash_map.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <set>

#include "config.h"
#include "error.h"
#include "instance.h"
#include "interrupt.h"
#include "record_filter.h"
#include "reference.h"
#include "sha256.h"
#include "simulation.h"
#include "text.h"

namespace ladder {
namespace {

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

ReferenceResult ReferenceCache::Solve(const PluginInfo& solver, const ParamArguments& values,
                                      const Instance& instance) {
  std::string key;
  // The solver is identified by its registry entry: the same library's same solver.
  AppendBytes(key, reinterpret_cast<std::uintptr_t>(&solver));
  for (double v : values.numbers) AppendBytes(key, v);
  for (const std::string& text : values.texts) {
    AppendBytes(key, text.size());
    key += text;
  }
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

RunRecord RunPoint(const SweepInput& input, uint64_t index, const PluginRegistry& registry,
                   ReferenceCache* cache) {
  RunRecord row;
  row.point_index = index;
  row.point_key = input.plan.PointKey(index);
  try {
    const ExperimentConfig config = input.document.Resolve(registry, input.plan.Overrides(index));
    row.controller = config.controller.plugin->name();
    row.world = config.world.plugin->name();
    if (config.solver) row.solver = config.solver->plugin->name();
    nlohmann::ordered_json resolved = config.ResolvedJson();
    const bool record =
        config.run.record != "none" && RecordFilter::Parse(config.run.record).Matches(resolved);
    // What to store is not a parameter of the run (and would repeat the filter in every row).
    resolved["run"].erase("record");
    row.params_json = resolved.dump();
    if (record) CheckRecordable(config.run);  // ValidateSweep refuses this before a sweep
    const Instance instance = BuildInstance(config.instance, config.run.dt);
    const PaperFrame frame = DescribeForRecord(config.instance, instance);
    row.L = frame.L;
    row.alpha_deg = frame.alpha_deg;
    row.beta_deg = frame.beta_deg;
    std::optional<ReferenceResult> reference;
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
        const double k =
            std::max(1.0, std::ceil(per_dt / static_cast<double>(kMaxReferenceSamples)));
        const ReferenceResult sampled = SolveReference(solver, values, instance, k * instance.dt);
        if (sampled.ok) {
          row.optimal.reserve(sampled.trajectory.size());
          for (const ReferenceSample& p : sampled.trajectory) row.optimal.push_back(p);
        }
      }
    }
    const RunMetrics m = Simulate(*config.world.plugin, config.world.values,
                                  *config.controller.plugin, config.controller.values, instance,
                                  SimulationOptions{config.run.tolerance, config.run.max_steps},
                                  record ? &row.trajectory : nullptr);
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
    const ExperimentConfig c = input.document.Resolve(registry, point);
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
  out.reserve(used.size());
  for (const PluginInfo* p : used) {
    out.push_back({KindName(p->kind()), std::string(p->name()), std::string(p->version()), p->path,
                   Sha256OfFile(p->path)});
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
  std::vector<uint64_t> points;
  std::vector<RunRecord> rows;
};

}  // namespace

SweepSummary RunSweep(const SweepInput& input, const PluginRegistry& registry, ResultsStore& store,
                      int64_t experiment_id, const SweepOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  const uint64_t total = input.plan.size();
  const uint64_t shards = std::max<uint32_t>(1, options.shard_count);
  std::vector<bool> stored(total, false);
  for (uint64_t i : options.skip) {
    if (i < total) stored[i] = true;
  }
  SweepSummary summary;
  for (uint64_t i = options.shard_index; i < total; i += shards) {
    if (!stored[i]) ++summary.planned;
  }
  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  // Small chunks keep the threads busy to the end; each is a handful of points at most.
  const uint64_t chunk_size =
      std::clamp<uint64_t>(summary.planned / (static_cast<uint64_t>(threads) * 64), 1, 32);
  ReferenceCache cache;
  ProgressLine progress(options.progress, summary.planned);
  std::vector<RunRecord> pending;
  auto last_commit = std::chrono::steady_clock::now();
  auto commit = [&] {
    if (pending.empty()) return;
    store.InsertRuns(experiment_id, pending);
    pending.clear();
    last_commit = std::chrono::steady_clock::now();
  };
  uint64_t next = options.shard_index;
  // No exception may cross the pipeline: oneTBB would drop the chunks in flight without
  // destroying them. A failure (the DB, mostly) is kept here, the input stage stops, the chunks
  // still in flight drain through, and it is rethrown after the pipeline has ended.
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_pipeline(
        static_cast<size_t>(threads) * 4,
        tbb::make_filter<void, std::shared_ptr<Chunk>>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& flow) -> std::shared_ptr<Chunk> {
              if (InterruptRequested()) summary.interrupted = true;
              std::shared_ptr<Chunk> chunk;
              if (!failed.load()) {
                chunk = std::make_shared<Chunk>();
                while (!summary.interrupted && next < total && chunk->points.size() < chunk_size) {
                  if (!stored[next]) chunk->points.push_back(next);
                  next += shards;
                }
              }
              if (chunk == nullptr || chunk->points.empty()) {
                flow.stop();
                return nullptr;
              }
              return chunk;
            }) &
            tbb::make_filter<std::shared_ptr<Chunk>, std::shared_ptr<Chunk>>(
                tbb::filter_mode::parallel,
                [&](std::shared_ptr<Chunk> chunk) {
                  if (failed.load()) return chunk;
                  chunk->rows.reserve(chunk->points.size());
                  for (uint64_t i : chunk->points) {
                    // RunPoint turns every failure of a point into an error row.
                    chunk->rows.push_back(RunPoint(input, i, registry, &cache));
                  }
                  return chunk;
                }) &
            tbb::make_filter<std::shared_ptr<Chunk>, void>(
                tbb::filter_mode::serial_in_order, [&](const std::shared_ptr<Chunk>& chunk) {
                  if (failed.load()) return;
                  try {
                    for (RunRecord& row : chunk->rows) {
                      ++summary.points;
                      summary.steps += row.steps;
                      if (row.status == "reached") {
                        ++summary.reached;
                      } else if (row.status == "timeout") {
                        ++summary.timeout;
                      } else {
                        ++summary.error;
                      }
                      pending.push_back(std::move(row));
                    }
                    // Commit by size, and at least every second so that a killed sweep loses
                    // little.
                    if (pending.size() >= options.commit_rows ||
                        std::chrono::steady_clock::now() - last_commit > std::chrono::seconds(1)) {
                      commit();
                    }
                    progress.Update(summary.points, elapsed(), false);
                  } catch (...) {
                    failure = std::current_exception();
                    failed = true;
                  }
                }));
  });
  if (!failed.load()) {
    try {
      commit();
    } catch (...) {
      failure = std::current_exception();
    }
  }
  progress.Finish();
  if (failure) std::rethrow_exception(failure);
  if (InterruptRequested() && summary.points < summary.planned) summary.interrupted = true;
  summary.wall_seconds = elapsed();
  return summary;
}

}  // namespace ladder
