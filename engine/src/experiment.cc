#include "experiment.h"

#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "config.h"
#include "error.h"
#include "git_version.h"
#include "instance.h"
#include "results_store.h"
#include "sha256.h"
#include "sweep.h"
#include "version.h"

namespace ladder {
namespace {

constexpr const char* kDefaultResultsFolder = "results";

std::string ShortSha(const std::string& sha) {
  return sha.substr(0, 12);
}

}  // namespace

std::string ConfigFingerprint(std::string_view config_text,
                              const std::vector<std::string>& overrides,
                              const std::vector<std::string>& sweeps) {
  std::string fingerprint(config_text);
  for (const std::string& o : overrides) fingerprint += "\n--set " + o;
  for (const std::string& w : sweeps) fingerprint += "\n--sweep " + w;
  return Sha256Hex(fingerprint);
}

std::string DefaultResultsDb(const std::string& experiment_name) {
  return std::string(kDefaultResultsFolder) + "/" + experiment_name + ".db";
}

std::vector<std::string> PluginWarnings(const PluginRegistry& registry,
                                        std::vector<const PluginInfo*> used) {
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<std::string> warnings;
  for (const PluginInfo* p : used) {
    if (p == nullptr) continue;
    for (std::string w : {UnoptimisedWarning(*p), registry.ShadowWarning(*p)}) {
      if (!w.empty()) warnings.push_back(std::move(w));
    }
  }
  return warnings;
}

struct Experiment::Impl {
  const SweepInput& input;
  const PluginRegistry& registry;
  ExperimentOptions options;
  std::string db;
  int threads = 1;
  int64_t id = 0;
  uint64_t already = 0;
  std::vector<uint64_t> skip;
  std::string status = "running";
  bool ran = false;
  std::optional<ResultsStore> store;

  Impl(const SweepInput& input_in, const PluginRegistry& registry_in, ExperimentOptions options_in)
      : input(input_in), registry(registry_in), options(std::move(options_in)) {}

  // The refusal rules of --resume: the same fingerprint, the same shard, the same plugin builds.
  void CheckResumable(const StoredExperiment& last, const ExperimentRecord& record,
                      const std::vector<PluginRecord>& plugins) {
    if (last.config_sha256 != record.config_sha256) {
      throw InputError(
          "--resume: the config and its --set overrides differ from those experiment " +
          std::to_string(last.id) + " was started with (SHA-256 " + ShortSha(last.config_sha256) +
          "... stored, " + ShortSha(record.config_sha256) +
          "... now); restore them, or run without --resume to start a new experiment");
    }
    if (last.shard_index != record.shard_index || last.shard_count != record.shard_count) {
      throw InputError("--resume: experiment " + std::to_string(last.id) + " is shard " +
                       std::to_string(last.shard_index) + "/" + std::to_string(last.shard_count) +
                       "; resume it with --shard " + std::to_string(last.shard_index) + "/" +
                       std::to_string(last.shard_count));
    }
    // Rows of two versions of a scene file must not mix in one experiment either.
    for (const SceneFileRecord& stored : store->StoredSceneFiles(last.id)) {
      for (const SceneFileRecord& f : record.scene_files) {
        if (f.path != stored.path || f.sha256 == stored.sha256) continue;
        throw InputError("--resume: the scene file '" + f.path + "' has changed (SHA-256 " +
                         ShortSha(f.sha256) + "...) since experiment " + std::to_string(last.id) +
                         " was started with it (" + ShortSha(stored.sha256) +
                         "...); restore it, or run without --resume to start a new experiment");
      }
    }
    // Rows of two builds of a plugin must not mix in one experiment (merge refuses them too).
    for (const PluginRecord& stored : store->StoredPlugins(last.id)) {
      for (const PluginRecord& p : plugins) {
        if (p.kind != stored.kind || p.name != stored.name || p.sha256 == stored.sha256) continue;
        throw InputError("--resume: the " + p.kind + " plugin '" + p.name + "' ('" + p.path +
                         "') is another library (SHA-256 " + ShortSha(p.sha256) +
                         "...) than experiment " + std::to_string(last.id) + " was started with (" +
                         ShortSha(stored.sha256) +
                         "...); resume with that build, or run without --resume to start a new "
                         "experiment");
      }
    }
  }

  void Start() {
    threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    tbb::task_arena(threads).execute([&] { ValidateSweep(input.plan, input.document, registry); });
    const ExperimentConfig config = input.document.Resolve(registry, input.plan.Overrides(0));
    db = options.db;
    if (db.empty()) {
      db = DefaultResultsDb(config.name);
      if (!options.resume) {
        std::error_code ec;
        std::filesystem::create_directories(kDefaultResultsFolder, ec);
      }
    }
    // Before anything is opened or created: SQLite would put its journal beside a device.
    RefuseNonRegularFile(db, "another --db");
    std::error_code ec;
    if (options.resume && !std::filesystem::is_regular_file(db, ec)) {
      throw InputError("--resume: there is no results DB '" + db +
                       "' to resume; check --db, or run without --resume to start the sweep");
    }
    ExperimentRecord record;
    record.name = config.name;
    record.config = input.text;
    record.config_sha256 = ConfigFingerprint(input.text, input.overrides, input.sweeps);
    record.overrides_json = nlohmann::json(input.overrides).dump();
    record.sweeps_json = nlohmann::json(input.sweeps).dump();
    record.tag = options.tag;
    record.note = options.note;
    record.git_commit = LADDER_GIT_COMMIT;
    if (record.git_commit.empty()) {
      record.git_dirty = std::nullopt;
    } else {
      record.git_dirty = LADDER_GIT_DIRTY != 0;
    }
    for (const SweepAxis& axis : input.plan.axes()) record.swept_keys.push_back(axis.key);
    record.engine_version = LADDER_VERSION;
    record.git_describe = LADDER_GIT_DESCRIBE;
    char host[256] = "";
    gethostname(host, sizeof host - 1);
    record.host = host;
    record.threads = threads;
    record.points = input.plan.size();
    record.scene_files = SweepSceneFiles(input, registry);
    record.shard_index = options.shard_index;
    record.shard_count = options.shard_count;

    store.emplace(db);
    if (options.warn && !store->backup().empty()) options.warn(MigrationNote(*store));
    // Which plugins the sweep's points use, for the experiment's provenance and the warnings.
    const std::vector<PluginRecord> plugins = SweepPlugins(input, registry);
    std::vector<const PluginInfo*> used;
    used.reserve(plugins.size());
    for (const PluginRecord& p : plugins) {
      if (const std::optional<ladder_kind> kind = KindFromName(p.kind)) {
        used.push_back(registry.Find(*kind, p.name));
      }
    }
    if (options.warn) {
      for (const std::string& w : PluginWarnings(registry, used)) options.warn(w);
    }
    if (options.resume) {
      const std::optional<StoredExperiment> last = store->LatestExperiment(record.name);
      if (!last) {
        throw InputError("--resume: the results DB '" + db + "' has no experiment named '" +
                         record.name + "'; run without --resume to start one");
      }
      CheckResumable(*last, record, plugins);
      id = last->id;
      skip = store->StoredPoints(id);
      already = skip.size();
      store->FinishExperiment(id, "running");
      store->SetExperimentLabels(id, options.tag, options.note);
    } else {
      id = store->BeginExperiment(record, plugins);
    }
  }
};

Experiment::Experiment(const SweepInput& input, const PluginRegistry& registry,
                       const ExperimentOptions& options)
    : impl_(std::make_unique<Impl>(input, registry, options)) {
  impl_->Start();
}

Experiment::~Experiment() = default;

const std::string& Experiment::db() const {
  return impl_->db;
}
int64_t Experiment::id() const {
  return impl_->id;
}
int Experiment::threads() const {
  return impl_->threads;
}
uint64_t Experiment::already_stored() const {
  return impl_->already;
}
const std::string& Experiment::status() const {
  return impl_->status;
}

SweepSummary Experiment::Run() {
  if (impl_->ran) throw std::logic_error("Experiment::Run is called once");
  impl_->ran = true;
  SweepOptions sweep;
  sweep.threads = impl_->threads;
  sweep.shard_index = impl_->options.shard_index;
  sweep.shard_count = impl_->options.shard_count;
  sweep.progress = impl_->options.progress;
  sweep.on_progress = impl_->options.on_progress;
  sweep.skip = std::move(impl_->skip);
  const SweepSummary s = RunSweep(impl_->input, impl_->registry, *impl_->store, impl_->id, sweep);
  impl_->status = s.interrupted ? "interrupted" : "done";
  impl_->store->FinishExperiment(impl_->id, impl_->status, s.wall_seconds);
  return s;
}

PointResult RunSingle(const ExperimentConfig& config, bool record) {
  const PointProblem problem = BuildProblem(config);
  if (record) CheckRecordable(config.run);
  PointResult result;
  RunResolvedPoint(config, problem, record, /*cache=*/nullptr, /*stop=*/nullptr, result);
  return result;
}

}  // namespace ladder
