#include "commands.h"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tuple>

#include "config.h"
#include "error.h"
#include "experiment.h"
#include "instance.h"
#include "interrupt.h"
#include "plugin_registry.h"
#include "reference.h"
#include "reports_loader.h"
#include "results_merge.h"
#include "results_query.h"
#include "results_store.h"
#include "scene_model.h"
#include "simulation.h"
#include "summary_json.h"
#include "sweep.h"
#include "sweep_runner.h"
#include "text.h"

namespace ladder {
namespace {

using Json = nlohmann::ordered_json;

PluginRegistry ScanPlugins(const GlobalOptions& global, bool warn) {
  PluginRegistry registry;
  registry.Scan(PluginRegistry::SearchPath(global.plugin_dirs));
  for (const SkippedLibrary& s : registry.skipped()) {
    const bool warning = s.severity == SkippedLibrary::Severity::kWarning;
    if (global.verbose || (warn && warning)) {
      std::cerr << "ladder: " << (warning ? "warning" : "note") << ": skipped '" << s.path
                << "': " << s.reason << "\n";
    }
  }
  return registry;
}

// A text the plugin supplies (version, description, docs, default texts), as JSON can hold it:
// nothing checks that a library's strings are UTF-8, and one bad byte must not break the listing
// of every plugin, so bad bytes are written as \xNN.
std::string PluginText(std::string_view text) {
  return EscapeInvalidUtf8(text);
}

// The scenes a plugin handles (docs/scenes.md), or "" for the paper's only: "the paper's, and
// scenes with ...", or, for a plugin that requires what the paper's instance lacks, "only scenes
// that give every robot's max acceleration (not the paper's), including those with ...".
std::string ScenesText(const PluginInfo& info) {
  if (!info.HasSceneFunctions()) return "";
  const uint32_t support = info.SceneSupport();
  const uint32_t requires_bits = info.SceneRequires();
  if (requires_bits != 0) {
    return "only scenes that give " + SceneRequiresText(requires_bits) + " (not the paper's)" +
           (support == 0 ? ", of two equal robots in the empty plane"
                         : ", including those with " + SceneNeedsText(support));
  }
  return support == 0 ? "the paper's, and other scenes of two equal robots in the empty plane"
                      : "the paper's, and scenes with " + SceneNeedsText(support);
}

// Paths come from the file system, which does not promise UTF-8 either; the output is still one
// valid JSON document.
std::string DumpJson(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

// The engine's warnings for a run that uses these plugins (PluginWarnings), on stderr.
void WarnAboutPluginsUsed(const PluginRegistry& registry, std::vector<const PluginInfo*> used) {
  for (const std::string& w : PluginWarnings(registry, std::move(used))) {
    std::cerr << "ladder: warning: " << w << "\n";
  }
}

std::string ParamSummary(const Json& params) {
  std::vector<std::string> parts;
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (it.key() == "plugin") continue;
    parts.push_back(it.key() + "=" +
                    (it->is_number_float() ? FormatNumber(it->get<double>()) : it->dump()));
  }
  return parts.empty() ? "" : " (" + Join(parts, ", ") + ")";
}

Json Number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace

// `ladder plugins --check LIB.so`: one library, loaded exactly as the search path would.
// "optimised, assertions off (NDEBUG)", "not optimised, assertions on", or why it is unknown.
std::string BuildText(const PluginInfo& info) {
  const PluginBuild build = info.Build();
  if (!build.optimised) {
    return info.table->struct_size < LADDER_PLUGIN_MIN_SIZE_V1_2
               ? "unknown (the table predates ABI 1.2, which records it)"
               : "unknown (the table does not say)";
  }
  return build.Summary() + (*build.ndebug ? ", assertions off (NDEBUG)" : ", assertions on");
}

static int CheckPluginLibrary(const PluginsOptions& options) {
  const PluginInfo info = LoadPluginLibrary(options.check);
  const ladder_plugin& t = *info.table;
  const std::string unoptimised = UnoptimisedWarning(info);
  if (!unoptimised.empty()) std::cerr << "ladder: warning: " << unoptimised << "\n";
  if (options.json) {
    Json j = PluginJson(info);
    j["entry_point"] = LADDER_ENTRY_SYMBOL;
    j["abi"] = std::to_string(t.abi_major) + "." + std::to_string(t.abi_minor);
    j["struct_size"] = t.struct_size;
    std::cout << DumpJson(j, 2) << "\n";
    return 0;
  }
  std::cout << info.path << ": a usable ladder plugin\n"
            << "  entry point  " << LADDER_ENTRY_SYMBOL << "\n"
            << "  ABI          " << t.abi_major << "." << t.abi_minor << " (table of "
            << t.struct_size << " bytes; this ladder speaks " << LADDER_ABI_MAJOR << "."
            << LADDER_ABI_MINOR << ")\n"
            << "  build        " << BuildText(info) << "\n"
            << "  kind         " << KindName(t.kind) << "\n"
            << "  name         " << t.name << "\n"
            << "  version      " << PluginText(t.version) << "\n"
            << "  description  " << PluginText(t.description) << "\n"
            << "  scenes       "
            << (ScenesText(info).empty() ? "the paper's only (no scene functions of ABI 1.4)"
                                         : ScenesText(info))
            << "\n"
            << "  parameters" << (t.param_count == 0 ? "   none" : "") << "\n";
  for (uint32_t i = 0; i < t.param_count; ++i) {
    const ladder_param_spec& s = t.params[i];
    std::cout << "    " << s.name << " : " << ParamTypeName(s.type) << " = "
              << DumpJson(PluginDefaultJson(info, i));
    if (s.type != LADDER_PARAM_BOOL && s.type != LADDER_PARAM_STRING) {
      std::cout << " in [" << FormatNumber(s.min_value) << ", " << FormatNumber(s.max_value) << "]";
    }
    std::cout << "  " << PluginText(s.doc) << "\n";
  }
  return 0;
}

int RunPluginsCommand(const GlobalOptions& global, const PluginsOptions& options) {
  if (!options.check.empty()) return CheckPluginLibrary(options);
  const PluginRegistry registry = ScanPlugins(global, /*warn=*/true);
  std::vector<const PluginInfo*> sorted;
  for (const PluginInfo& p : registry.plugins()) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(), [](const PluginInfo* a, const PluginInfo* b) {
    return std::make_pair(a->kind(), a->name()) < std::make_pair(b->kind(), b->name());
  });
  if (options.json) {
    std::cout << DumpJson(PluginListJson(registry), 2) << "\n";
    return 0;
  }
  if (sorted.empty()) {
    std::cout << "no plugins found (searched: " << Join(registry.searched_dirs(), ":") << ")\n";
    return 0;
  }
  std::cout << std::left << std::setw(12) << "KIND" << std::setw(22) << "NAME" << std::setw(10)
            << "VERSION" << std::setw(15) << "BUILD"
            << "DESCRIPTION\n";
  for (const PluginInfo* p : sorted) {
    std::cout << std::left << std::setw(12) << KindName(p->kind()) << std::setw(22) << p->name()
              << std::setw(10) << PluginText(p->version()) << std::setw(15) << p->Build().Summary()
              << PluginText(p->description()) << "\n";
    if (const std::string scenes = ScenesText(*p); !scenes.empty()) {
      std::cout << "    scenes: " << scenes << "\n";
    }
    const std::vector<const PluginInfo*> copies = registry.ShadowedBy(*p);
    if (!copies.empty()) {
      std::cout << "    " << copies.size() + 1 << " copies on the search path; the first wins:\n"
                << "      used      " << p->path << "\n";
      for (const PluginInfo* copy : copies) {
        std::cout << "      shadowed  " << copy->path << " (version " << PluginText(copy->version())
                  << ", " << copy->Build().Summary() << ")\n";
      }
    }
    for (uint32_t i = 0; i < p->table->param_count; ++i) {
      const ladder_param_spec& s = p->table->params[i];
      std::ostringstream line;
      line << "    " << s.name << " : " << ParamTypeName(s.type) << " = "
           << DumpJson(PluginDefaultJson(*p, i));
      if (s.type != LADDER_PARAM_BOOL && s.type != LADDER_PARAM_STRING) {
        line << " in [" << FormatNumber(s.min_value) << ", " << FormatNumber(s.max_value) << "]";
      }
      std::string text = line.str();
      text.resize(std::max<size_t>(text.size() + 2, 50), ' ');
      std::cout << text << PluginText(s.doc) << "\n";
    }
  }
  return 0;
}

// `ladder run CONFIG --dry-run`: every point checked, nothing run.
int DryRun(const std::string& path, const std::string& text, const SweepPlan& plan,
           const std::vector<std::string>& overrides, const PluginRegistry& registry, bool json) {
  const SweepCheck check = ValidateSweep(plan, text, path, overrides, registry);
  constexpr uint64_t kShown = 5;
  if (json) {
    Json axes = Json::array();
    for (const SweepAxis& a : plan.axes()) axes.push_back({{"key", a.key}, {"values", a.values}});
    Json first = Json::array();
    for (uint64_t i = 0; i < std::min<uint64_t>(kShown, plan.size()); ++i) {
      first.push_back(plan.PointKey(i));
    }
    std::cout << Json{{"points", plan.size()},
                      {"checked", check.checked},
                      {"all_checked", check.every_point},
                      {"axes", axes},
                      {"first", first}}
                     .dump()
              << "\n";
    return 0;
  }
  std::vector<std::string> axes;
  for (const SweepAxis& a : plan.axes()) {
    axes.push_back(a.key + " x " + std::to_string(a.values.size()));
  }
  std::cout << path << ": " << plan.size() << (plan.size() == 1 ? " point" : " points");
  if (!axes.empty()) std::cout << " (" << Join(axes, ", ") << ")";
  if (check.every_point) {
    std::cout << ", all valid\n";
  } else {
    // Only what was checked is called valid.
    std::cout << "; " << check.checked
              << " of them checked and valid (the first point and every value of every key: a "
                 "sweep of more than 100000 points is not checked point by point, and a point "
                 "that turns out bad is stored as an error row when it runs)\n";
  }
  for (uint64_t i = 0; i < std::min<uint64_t>(kShown, plan.size()); ++i) {
    std::cout << "  " << i << "  " << (plan.axes().empty() ? "(no [sweep])" : plan.PointKey(i))
              << "\n";
  }
  if (plan.size() > kShown) std::cout << "  ...\n";
  return 0;
}

// "I/N" of --shard: 0 <= I < N.
std::pair<uint32_t, uint32_t> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto number = [&](const std::string& part) -> std::optional<uint32_t> {
    if (part.empty() || part.size() > 9 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return std::nullopt;
    }
    return static_cast<uint32_t>(std::stoul(part));
  };
  const auto i = slash == std::string::npos ? std::nullopt : number(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : number(text.substr(slash + 1));
  if (!i || !n || *n == 0 || *i >= *n) {
    throw InputError("--shard '" + text +
                     "' is not a shard; give I/N with 0 <= I < N, e.g. --shard 0/4 for the first "
                     "of four");
  }
  return {*i, *n};
}

// `ladder run CONFIG` for a sweep (or with --db): every point into the results DB, through the
// engine's experiment lifecycle (experiment.h); this function is its flags and its words.
int RunSweepCommand(const RunOptions& options, const std::string& text, const SweepPlan& plan,
                    const PluginRegistry& registry) {
  // Installed first: a signal during the checks below stops the sweep before its first batch.
  InstallInterruptHandlers();
  ExperimentOptions settings;
  if (options.shard)
    std::tie(settings.shard_index, settings.shard_count) = ParseShard(*options.shard);
  settings.db = options.db;
  settings.threads = options.threads;
  settings.resume = options.resume;
  settings.progress = !options.quiet && !options.json && isatty(STDERR_FILENO) == 1;
  // The config is parsed once, here; every point is checked and run from that document.
  settings.tag = options.tag;
  settings.note = options.note;
  const SweepInput input{text, options.config_path, options.overrides, plan, options.sweeps};
  settings.warn = [](const std::string& w) { std::cerr << "ladder: warning: " << w << "\n"; };
  Experiment experiment(input, registry, settings);
  const SweepSummary s = experiment.Run();
  const std::string& status = experiment.status();
  const uint32_t shard_index = settings.shard_index, shard_count = settings.shard_count;
  if (options.json) {
    Json out{{"db", experiment.db()},   {"experiment_id", experiment.id()},
             {"status", status},        {"points", s.points},
             {"reached", s.reached},    {"timeout", s.timeout},
             {"error", s.error},        {"collision", s.collision},
             {"steps", s.steps},        {"threads", experiment.threads()},
             {"wall_s", s.wall_seconds}};
    if (options.resume) out["already_stored"] = experiment.already_stored();
    if (shard_count > 1)
      out["shard"] = std::to_string(shard_index) + "/" + std::to_string(shard_count);
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "wrote " << s.points << " runs (" << s.reached << " reached, " << s.timeout
              << " timeout, " << s.error << " error"
              << (s.collision > 0 ? ", " + std::to_string(s.collision) + " collision" : "")
              << ") to " << experiment.db() << " as experiment " << experiment.id();
    if (options.resume) {
      std::cout << " (resumed; " << experiment.already_stored() << " already stored)";
    }
    if (shard_count > 1) std::cout << ", shard " << shard_index << "/" << shard_count;
    std::cout << " in " << FormatNumber(std::round(s.wall_seconds * 1000) / 1000) << " s with "
              << experiment.threads() << " thread" << (experiment.threads() == 1 ? "" : "s")
              << (s.interrupted ? ", interrupted" : "") << "\n";
  }
  if (s.interrupted) {
    std::cerr << "ladder: interrupted; the " << s.points
              << " runs finished so far are stored and the experiment is marked interrupted "
                 "(continue it with --resume)\n";
    return InterruptExitCode();  // 130 for SIGINT, 143 for SIGTERM
  }
  return 0;
}

int RunRunCommand(const GlobalOptions& global, const RunOptions& options) {
  const PluginRegistry registry = ScanPlugins(global, /*warn=*/false);
  const std::string text = ReadConfigText(options.config_path);
  const SweepPlan plan = SweepPlan::Parse(text, options.config_path, SweepPlan::kDefaultMaxPoints,
                                          options.overrides, options.sweeps);
  if (options.dry_run) {
    return DryRun(options.config_path, text, plan, options.overrides, registry, options.json);
  }
  if (!plan.axes().empty() || !options.db.empty() || options.resume || options.shard) {
    return RunSweepCommand(options, text, plan, registry);
  }
  if (!options.tag.empty() || !options.note.empty()) {
    throw InputError(std::string(options.tag.empty() ? "--note" : "--tag") +
                     " labels a sweep's experiment in a results DB, and this run stores "
                     "nothing; give --db (or sweep it) to store it");
  }
  const ExperimentConfig config =
      ParseConfig(text, options.config_path, options.overrides, registry);
  WarnAboutPluginsUsed(registry, {config.world.plugin, config.controller.plugin,
                                  config.controller_b ? config.controller_b->plugin : nullptr,
                                  config.solver ? config.solver->plugin : nullptr});
  const PointResult result = RunSingle(config);
  const RunRecord& r = result.row;
  const std::optional<ReferenceResult>& reference = result.reference;

  const Json out = SingleRunJson(config, result);

  if (options.json) {
    std::cout << out.dump() << "\n";
  } else {
    auto row = [](const std::string& key, const std::string& value) {
      std::cout << std::left << std::setw(15) << key << value << "\n";
    };
    if (!options.quiet) {
      row("config", config.name + " (" + config.source_path + ")");
      row("controller",
          std::string(config.controller.plugin->name()) + ParamSummary(config.controller.params));
      if (config.controller_b) {
        row("controller_b", std::string(config.controller_b->plugin->name()) +
                                ParamSummary(config.controller_b->params));
      }
      row("world", std::string(config.world.plugin->name()) + ParamSummary(config.world.params));
      // A scene template places [instance]'s ladder: the point is a scene of its own.
      if (result.scene && (!config.has_instance || config.scene.has_template())) {
        row("scene",
            std::to_string(result.scene->robot_count) + " robots, " +
                std::to_string(result.scene->obstacle_count) + " obstacle" +
                (result.scene->obstacle_count == 1 ? "" : "s") +
                (config.scene.has_template() ? " (template " + config.scene.template_name + ")"
                                             : std::string()));
      } else {
        row("instance", "L=" + FormatNumber(r.L) + " alpha_deg=" + FormatNumber(r.alpha_deg) +
                            " beta_deg=" + FormatNumber(r.beta_deg));
      }
    }
    row("status", r.status);
    row("steps", std::to_string(r.steps));
    if (reference) {
      row("optimal_time",
          r.optimal_time ? FormatNumber(*r.optimal_time) : "none (" + reference->message + ")");
      if (r.ratio) row("ratio", FormatNumber(*r.ratio));
    }
    row("max_sigma", FormatNumber(r.max_sigma) + " %");
    row("mean_sigma", FormatNumber(r.mean_sigma) + " %");
    row("path_length_a", FormatNumber(r.path_length_a));
    row("path_length_b", FormatNumber(r.path_length_b));
    row("final_error_a", FormatNumber(result.final_error_a));
    row("final_error_b", FormatNumber(result.final_error_b));
    if (result.scene) {
      const SceneRunMetrics& sm = *result.scene;
      auto list = [](const std::vector<double>& values) {
        std::string text;
        for (double v : values) text += (text.empty() ? "" : " ") + FormatNumber(v);
        return text;
      };
      row("path_lengths", list(sm.path_length));
      row("final_errors", list(sm.final_error));
      row("max_sigmas", list(sm.max_sigma) + " %");
      row("clearance", FormatNumber(sm.clearance));
      if (sm.collision_step >= 0) {
        row("collision", sm.collision_part + " at step " + std::to_string(sm.collision_step));
      }
    }
    row("wall_us", std::to_string(r.wall_us));
    if (!r.error.empty()) row("error", r.error);
  }
  if (r.status == RunStatusName(RunStatus::kError)) {
    std::cerr << "ladder: run ended with an error: " << r.error << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
  return 0;
}

}  // namespace ladder

namespace ladder {
namespace {

// "X,Y" as two finite numbers. @throws InputError naming the flag.
Vec2 ParsePoint(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = Split(text, ',');
  Vec2 xy = Vec2::Zero();
  bool ok = parts.size() == 2;
  for (int i = 0; ok && i < 2; ++i) {
    const std::string part(Trim(parts[static_cast<size_t>(i)]));
    size_t used = 0;
    try {
      xy[i] = std::stod(part, &used);
    } catch (const std::exception&) {
      ok = false;
      break;
    }
    ok = used == part.size() && !part.empty() && std::isfinite(xy[i]);
  }
  if (!ok) {
    throw InputError(flag + " '" + text + "' is not a point; write two finite numbers X,Y, e.g. " +
                     flag + " 0,100");
  }
  return xy;
}

void RequireFinite(const std::string& flag, double value, bool positive) {
  if (!std::isfinite(value) || (positive && value <= 0.0)) {
    throw InputError(flag + " " + FormatNumber(value) + " is not allowed; give a finite number" +
                     (positive ? " > 0" : ""));
  }
}

}  // namespace

namespace {

// --trajectory-dt `dt` of a motion of `time`: at most kMaxReferenceSamples samples, else an
// InputError saying the smallest power of ten that is enough.
void RequireFewEnoughSamples(double time, double dt) {
  const double samples = time / dt;
  if (samples <= static_cast<double>(kMaxReferenceSamples)) return;
  const double suggested =
      std::pow(10.0, std::ceil(std::log10(time / static_cast<double>(kMaxReferenceSamples))));
  throw InputError("--trajectory-dt " + FormatNumber(dt) + " would give " +
                   FormatNumber(std::floor(samples)) + " samples of the optimal motion (time " +
                   FormatNumber(time) + "), more than the limit of " +
                   std::to_string(kMaxReferenceSamples) + "; give --trajectory-dt " +
                   FormatNumber(suggested) + " or larger");
}

// `ladder solve CONFIG`: the config's problem (its scene, or the paper's instance) solved by its
// [solver], as a run of it would solve it.
int RunSolveConfig(const GlobalOptions& global, const SolveOptions& options) {
  if (!options.instance_flags.empty()) {
    std::string flags;
    for (const std::string& f : options.instance_flags) flags += (flags.empty() ? "" : ", ") + f;
    throw InputError(flags + " describe" + (options.instance_flags.size() == 1 ? "s" : "") +
                     " an instance or its solver, and " + options.config_path +
                     " already poses one; with a config, change it with --set (e.g. --set "
                     "instance.L=200, --set solver.plugin=NAME, --set solver.KEY=VALUE)");
  }
  if (!std::isfinite(options.trajectory_dt) || options.trajectory_dt < 0.0) {
    throw InputError("--trajectory-dt " + FormatNumber(options.trajectory_dt) +
                     " is not allowed; give a finite number >= 0 (0: no trajectory)");
  }
  const PluginRegistry registry = ScanPlugins(global, /*warn=*/false);
  const std::string text = ReadConfigText(options.config_path);
  const SweepPlan plan = SweepPlan::Parse(text, options.config_path, SweepPlan::kDefaultMaxPoints,
                                          options.overrides, {});
  // A swept key given by --set is fixed: the point of those values is the problem.
  std::string unset;
  for (const auto& axis : plan.axes()) {
    const bool fixed = std::any_of(
        options.overrides.begin(), options.overrides.end(),
        [&](const std::string& o) { return Trim(o.substr(0, o.find('='))) == axis.key; });
    if (!fixed) unset += (unset.empty() ? "" : ", ") + axis.key;
  }
  if (!unset.empty()) {
    throw InputError(options.config_path + " sweeps " + unset +
                     "; solve takes one problem: fix each swept key with --set KEY=VALUE, or "
                     "solve every point with ladder run CONFIG --db FILE");
  }
  const ExperimentConfig config =
      ParseConfig(text, options.config_path, options.overrides, registry);
  if (!config.solver) {
    throw InputError(options.config_path +
                     " has no [solver]; add one, or give --set solver.plugin=NAME (ladder plugins "
                     "lists the solvers and the scenes each handles)");
  }
  WarnAboutPluginsUsed(registry, {config.solver->plugin});
  const PointProblem problem = BuildProblem(config);
  const Scene& scene = problem.scene;
  ReferenceResult r = SolveProblemReference(config, problem, 0.0);
  if (options.trajectory_dt > 0.0 && r.ok) {
    RequireFewEnoughSamples(r.optimal_time, options.trajectory_dt);
    r = SolveProblemReference(config, problem, options.trajectory_dt);
  }
  // The bound every motion obeys: each robot at most at its speed, straight to its goal.
  double chord_bound = 0.0;
  for (size_t i = 0; i < scene.robot_count(); ++i) {
    chord_bound =
        std::max(chord_bound, (scene.goal[i] - scene.start[i]).norm() / scene.robots[i].max_speed);
  }
  const double lower_bound =
      std::isfinite(r.lower_bound) ? std::max(r.lower_bound, chord_bound) : chord_bound;
  // Every robot's samples, whichever function of the solver gave them.
  std::vector<SceneReferenceSample> samples = std::move(r.scene_trajectory);
  for (const ReferenceSample& s : r.trajectory) samples.push_back({s.t, {s.a, s.b}});

  Json out;
  out["config"] = config.name;
  out["solver"] = config.solver->plugin->name();
  out["status"] = SolutionStatusName(r.status);
  out["optimal_time"] = r.ok ? Number(r.optimal_time) : Json(nullptr);
  out["lower_bound"] = lower_bound;
  out["message"] = r.message;
  out["iterations"] = r.iterations >= 0 ? Json(r.iterations) : Json(nullptr);
  out["mesh_intervals"] = r.mesh_intervals >= 0 ? Json(r.mesh_intervals) : Json(nullptr);
  out["robot_count"] = scene.robot_count();
  out["obstacle_count"] = scene.obstacles.size();
  out["reference_length"] = scene.reference_length;
  out["scene_sha256"] = SceneSha256(scene);
  if (scene.robot_count() == 2) {
    const PaperFrame frame =
        problem.instance ? DescribeForRecord(config.instance, *problem.instance)
                         : DescribeInstance(Instance{scene.start[0], scene.start[1], scene.goal[0],
                                                     scene.goal[1], scene.reference_length,
                                                     scene.robots[0].radius,
                                                     scene.robots[0].max_speed, scene.dt});
    out["L"] = frame.L;
    out["alpha_deg"] = frame.alpha_deg;
    out["beta_deg"] = frame.beta_deg;
  }
  out["params"] = config.ResolvedJson();
  if (options.trajectory_dt > 0.0) {
    Json columns = Json::array({"t"});
    for (size_t i = 0; i < scene.robot_count(); ++i) {
      columns.push_back("x" + std::to_string(i));
      columns.push_back("y" + std::to_string(i));
    }
    Json rows = Json::array();
    for (const SceneReferenceSample& s : samples) {
      Json row = Json::array({s.t});
      for (const Vec2& p : s.positions) {
        row.push_back(p.x());
        row.push_back(p.y());
      }
      rows.push_back(std::move(row));
    }
    out["trajectory_columns"] = columns;
    out["trajectory"] = rows;
  }
  if (options.json) {
    std::cout << out.dump() << "\n";
  } else {
    auto row = [](const std::string& key, const std::string& value) {
      std::cout << std::left << std::setw(15) << key << value << "\n";
    };
    row("config", config.name + " (" + config.source_path + ")");
    row("solver", std::string(config.solver->plugin->name()) + ParamSummary(config.solver->params));
    row("scene", std::to_string(scene.robot_count()) + " robots, " +
                     std::to_string(scene.obstacles.size()) + " obstacle" +
                     (scene.obstacles.size() == 1 ? "" : "s") +
                     (scene.has_bounds ? ", bounds" : ""));
    row("status", SolutionStatusName(r.status));
    row("optimal_time", r.ok ? FormatNumber(r.optimal_time) : "none");
    row("lower_bound", FormatNumber(lower_bound));
    if (r.iterations >= 0) row("iterations", std::to_string(r.iterations));
    if (r.mesh_intervals >= 0) row("mesh_intervals", std::to_string(r.mesh_intervals));
    row("message", r.message);
    for (const SceneReferenceSample& s : samples) {
      std::cout << "sample " << FormatNumber(s.t);
      for (const Vec2& p : s.positions) {
        std::cout << " " << FormatNumber(p.x()) << " " << FormatNumber(p.y());
      }
      std::cout << "\n";
    }
  }
  if (!r.ok) {
    std::cerr << "ladder: the solver gave no optimal time: " << r.message << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
  return 0;
}

}  // namespace

int RunSolveCommand(const GlobalOptions& global, const SolveOptions& options) {
  if (!options.config_path.empty()) return RunSolveConfig(global, options);
  if (!options.overrides.empty()) {
    throw InputError(
        "--set overrides a config's key, and no config was given; write ladder "
        "solve CONFIG --set KEY=VALUE, or describe the instance with the flags "
        "(--L X --alpha-deg A, or the four points)");
  }
  const bool family = options.L.has_value() || options.alpha_deg.has_value();
  const bool any_point = options.a_start || options.b_start || options.a_goal || options.b_goal;
  if (family == any_point) {
    throw InputError(family
                         ? "give either --L and --alpha-deg or the four explicit points, not both"
                         : "no instance given: use --L X --alpha-deg A (the paper's family) or "
                           "--a-start X,Y --b-start X,Y --a-goal X,Y --b-goal X,Y");
  }
  RequireFinite("--ladder-length", options.ladder_length, true);
  RequireFinite("--max-speed", options.max_speed, true);
  if (!std::isfinite(options.trajectory_dt) || options.trajectory_dt < 0.0) {
    throw InputError("--trajectory-dt " + FormatNumber(options.trajectory_dt) +
                     " is not allowed; give a finite number >= 0 (0: no trajectory)");
  }
  if (options.max_speed_a) RequireFinite("--max-speed-a", *options.max_speed_a, true);
  if (options.max_speed_b) RequireFinite("--max-speed-b", *options.max_speed_b, true);
  InstanceSpec spec;
  spec.ladder_length = options.ladder_length;
  spec.max_speed = options.max_speed;
  spec.max_speed_a = options.max_speed_a;
  spec.max_speed_b = options.max_speed_b;
  if (family) {
    if (!options.L || !options.alpha_deg) {
      throw InputError("the paper's family needs both --L and --alpha-deg");
    }
    RequireFinite("--L", *options.L, false);
    RequireFinite("--alpha-deg", *options.alpha_deg, false);
    spec.paper_family = true;
    spec.L = *options.L;
    spec.alpha_deg = *options.alpha_deg;
  } else {
    if (!(options.a_start && options.b_start && options.a_goal && options.b_goal)) {
      throw InputError(
          "an explicit instance needs all of --a-start, --b-start, --a-goal, --b-goal");
    }
    spec.paper_family = false;
    spec.a_start = ParsePoint("--a-start", *options.a_start);
    spec.b_start = ParsePoint("--b-start", *options.b_start);
    spec.a_goal = ParsePoint("--a-goal", *options.a_goal);
    spec.b_goal = ParsePoint("--b-goal", *options.b_goal);
  }
  const Instance instance = BuildInstance(spec, 1.0);
  const PluginRegistry registry = ScanPlugins(global, /*warn=*/false);
  const PluginChoice solver = ResolvePluginArguments("solver", LADDER_KIND_SOLVER, options.solver,
                                                     options.solver_params, registry);
  // Robots of different speeds are a scene: solved through the solver's scene function.
  const Scene scene = SceneOfInstance(instance, spec);
  if (spec.unequal_speeds()) {
    if (auto why = WhyPluginCannotRun(*solver.plugin, scene,
                                      "solver '" + std::string(solver.plugin->name()) + "'")) {
      throw InputError("--max-speed-a " + FormatNumber(spec.speed_a()) + " and --max-speed-b " +
                       FormatNumber(spec.speed_b()) + ": " + *why + ", e.g. --solver collocation");
    }
  }
  const auto solve = [&](double sample_dt) {
    if (!spec.unequal_speeds()) {
      return SolveReference(*solver.plugin, solver.values, instance, sample_dt);
    }
    ReferenceResult r = SolveSceneReference(*solver.plugin, solver.values, scene, sample_dt);
    for (const SceneReferenceSample& s : r.scene_trajectory) {
      r.trajectory.push_back({s.t, s.positions[0], s.positions[1]});
    }
    return r;
  };
  ReferenceResult r = solve(0.0);
  if (options.trajectory_dt > 0.0 && r.ok) {
    // Solved first without samples: a tiny dt would otherwise run for minutes and print
    // hundreds of millions of samples.
    RequireFewEnoughSamples(r.optimal_time, options.trajectory_dt);
    r = solve(options.trajectory_dt);
  }
  // The family is reported with its own parameters; explicit points in the paper's frame.
  PaperFrame frame = DescribeInstance(instance);
  if (family) {
    frame.L = spec.L;
    frame.alpha_deg = spec.alpha_deg;
    frame.beta_deg = 180.0 - spec.alpha_deg;
  }
  const double lower_bound = std::max((instance.a_goal - instance.a_start).norm() / spec.speed_a(),
                                      (instance.b_goal - instance.b_start).norm() / spec.speed_b());

  Json out;
  out["status"] = SolutionStatusName(r.status);
  out["optimal_time"] = r.ok ? Number(r.optimal_time) : Json(nullptr);
  out["lower_bound"] = lower_bound;
  out["c"] = r.ok ? Number(r.c) : Json(nullptr);
  out["delta"] = r.ok ? Number(r.delta) : Json(nullptr);
  out["b_is_robot_b"] = r.ok ? Json(r.b_is_robot_b) : Json(nullptr);
  // A translation turns neither way.
  out["counterclockwise"] =
      r.ok && r.status != LADDER_SOLUTION_TRANSLATION ? Json(r.counterclockwise) : Json(nullptr);
  out["message"] = r.message;
  // ABI 1.6: a numerical solver's effort (null for a solver that gives none).
  out["iterations"] = r.iterations >= 0 ? Json(r.iterations) : Json(nullptr);
  out["mesh_intervals"] = r.mesh_intervals >= 0 ? Json(r.mesh_intervals) : Json(nullptr);
  out["solver"] = solver.plugin->name();
  out["L"] = frame.L;
  out["alpha_deg"] = frame.alpha_deg;
  out["beta_deg"] = frame.beta_deg;
  out["ladder_length"] = instance.ladder_length;
  out["max_speed"] = instance.max_speed;
  out["max_speed_a"] = spec.speed_a();
  out["max_speed_b"] = spec.speed_b();
  if (options.trajectory_dt > 0.0) {
    Json samples = Json::array();
    for (const ReferenceSample& s : r.trajectory) {
      samples.push_back({s.t, s.a.x(), s.a.y(), s.b.x(), s.b.y()});
    }
    out["trajectory_columns"] = {"t", "ax", "ay", "bx", "by"};
    out["trajectory"] = samples;
  }
  if (options.json) {
    std::cout << out.dump() << "\n";
  } else {
    auto row = [](const std::string& key, const std::string& value) {
      std::cout << std::left << std::setw(15) << key << value << "\n";
    };
    row("status", SolutionStatusName(r.status));
    row("optimal_time", r.ok ? FormatNumber(r.optimal_time) : "none");
    row("lower_bound", FormatNumber(lower_bound));
    if (r.ok && std::isfinite(r.c)) {
      row("c", FormatNumber(r.c));
      row("delta", FormatNumber(r.delta));
    }
    if (r.ok) {
      row("robot_b", r.b_is_robot_b ? "B (travels farther)" : "A (travels farther, plays B)");
      if (r.status != LADDER_SOLUTION_TRANSLATION) {
        row("rotation", r.counterclockwise ? "counterclockwise" : "clockwise");
      }
    }
    if (r.iterations >= 0) row("iterations", std::to_string(r.iterations));
    if (r.mesh_intervals >= 0) row("mesh_intervals", std::to_string(r.mesh_intervals));
    row("message", r.message);
    for (const ReferenceSample& s : r.trajectory) {
      std::cout << "sample " << FormatNumber(s.t) << " " << FormatNumber(s.a.x()) << " "
                << FormatNumber(s.a.y()) << " " << FormatNumber(s.b.x()) << " "
                << FormatNumber(s.b.y()) << "\n";
    }
  }
  if (!r.ok) {
    std::cerr << "ladder: the solver gave no optimal time: " << r.message << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
  return 0;
}

int RunMergeCommand(const MergeOptions& options) {
  const MergeSummary s = MergeShards(options.out, options.inputs);
  if (options.json) {
    std::cout << Json{{"db", options.out},  {"experiment_id", s.experiment_id},
                      {"status", s.status}, {"runs", s.runs},
                      {"points", s.points}, {"notes", s.notes}}
                     .dump()
              << "\n";
  } else {
    std::cout << "merged " << s.runs << " runs of " << s.points << " points from "
              << options.inputs.size() << " shard" << (options.inputs.size() == 1 ? "" : "s")
              << " into " << options.out << " as experiment " << s.experiment_id << " (" << s.status
              << ")\n";
  }
  for (const std::string& note : s.notes) std::cerr << "ladder: warning: " << note << "\n";
  return 0;
}

int RunMigrateCommand(const MigrateOptions& options) {
  RefuseNonRegularFile(options.db, "");
  std::error_code ec;
  if (!std::filesystem::exists(options.db, ec)) {
    throw InputError("the results DB '" + options.db +
                     "' does not exist; give the path of a results DB written by ladder");
  }
  const ResultsStore store(options.db, "another DB");
  const int from = store.opened_version();
  if (options.json) {
    std::cout << Json{{"db", options.db},
                      {"from", from},
                      {"to", kResultsSchemaVersion},
                      {"migrated", !store.backup().empty()},
                      {"backup", store.backup().empty() ? Json(nullptr) : Json(store.backup())}}
                     .dump()
              << "\n";
  } else if (store.backup().empty()) {
    std::cout << options.db << " has schema version " << kResultsSchemaVersion
              << " already; nothing to do\n";
  } else {
    std::cout << "migrated " << options.db << " from schema version " << from << " to "
              << kResultsSchemaVersion << "; its copy as it was is " << store.backup() << "\n";
  }
  return 0;
}

int RunReportCommand(const ReportOptions& options) {
  const ladder_reports_module& module = ReportsModule("report");
  const ladder_report_request request{options.db.c_str(), options.out_dir.c_str(),
                                      options.spec.c_str(), options.experiment_ids.data(),
                                      options.experiment_ids.size()};
  ladder_report_summary s{};
  char error[4096] = {};
  if (const int code = module.write_report(&request, &s, error, sizeof error); code != 0) {
    std::cerr << "ladder: error: " << error << "\n";
    return code;
  }
  if (s.note[0] != '\0') std::cerr << "ladder: " << s.note << "\n";
  std::cout << "wrote " << s.index_html << ": " << s.figures << " figures (" << s.no_data
            << " without data), claims: ";
  if (s.claims_checked != 0) {
    std::cout << s.claims_hold << " hold, " << s.claims_fail << " do not hold, " << s.claims_no_data
              << " without data";
  } else {
    std::cout << "not checked (the spec sets claims = false)";
  }
  if (s.experiment_count > 1) {
    std::vector<std::string> ids;
    for (const int64_t id : options.experiment_ids) ids.push_back(std::to_string(id));
    std::cout << "; experiments " << Join(ids, ", ") << " compared";
  } else {
    std::cout << "; experiment " << s.experiment_id;
  }
  std::cout << ", " << FormatNumber(std::round(s.seconds * 100) / 100) << " s\n";
  return 0;
}

int RunRenderCommand(const RenderOptions& options) {
  const ladder_reports_module& module = ReportsModule("render");
  const ladder_render_request request{options.db.c_str(),      options.run_id, options.out.c_str(),
                                      options.optimal ? 1 : 0, options.fps,    options.seconds};
  char error[4096] = {};
  if (const int code = module.render_run(&request, error, sizeof error); code != 0) {
    std::cerr << "ladder: error: " << error << "\n";
    return code;
  }
  std::cout << "wrote " << options.out << "\n";
  return 0;
}

int RunQueryCommand(const QueryOptions& options) {
  // Rows are printed as SQLite steps to them, so a query of millions of rows starts printing at
  // once and holds one row at a time (the table format: its first kSizingRows).
  constexpr size_t kSizingRows = 1000;  // the table's column widths come from its first rows
  constexpr size_t kMaxCell = 60;       // longer table cells are cut, ending in "..."
  std::vector<std::string> columns;
  uint64_t printed = 0;
  bool more = false;
  bool replaced = false;
  std::vector<size_t> width;
  std::vector<std::vector<std::string>> pending;  // table rows read before the widths are set
  bool widths_set = false;
  std::string line;
  auto table_line = [&](const std::vector<std::string>& cells) {
    line.clear();
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& text = cells[c];
      const size_t start = line.size();
      if (text.size() > kMaxCell) {
        line.append(text, 0, kMaxCell - 3).append("...");
      } else {
        line += text;
      }
      if (c + 1 < cells.size()) line.resize(std::max(line.size(), start + width[c]) + 2, ' ');
    }
    line += '\n';
    std::cout << line;
  };
  auto set_widths = [&] {
    width.clear();
    for (const std::string& c : columns) width.push_back(std::min(c.size(), kMaxCell));
    for (const auto& row : pending) {
      for (size_t c = 0; c < row.size(); ++c) {
        width[c] = std::max(width[c], std::min(row[c].size(), kMaxCell));
      }
    }
    table_line(columns);
    for (const auto& row : pending) table_line(row);
    pending.clear();
    widths_set = true;
  };
  std::vector<std::string> cells;
  StreamResultsQuery(
      options.db, options.sql.empty() ? kExperimentSummarySql : options.sql,
      QueryBindings{options.experiment_id},
      [&](const std::vector<std::string>& names) {
        columns = names;
        if (options.format == "json") {
          std::cout << "[";
        } else if (options.format == "csv") {
          std::vector<std::string> header;
          header.reserve(columns.size());
          for (const std::string& c : columns) header.push_back(CsvField(c));
          std::cout << Join(header, ",") << "\n";
        }
      },
      [&](const std::vector<Json>& row) {
        if (options.max_rows > 0 && printed == options.max_rows) {
          more = true;
          return false;
        }
        ++printed;
        if (options.format == "json") {
          Json object = Json::object();
          for (size_t c = 0; c < columns.size(); ++c) object[columns[c]] = row[c];
          std::string text;
          try {
            text = object.dump();
          } catch (const Json::type_error&) {
            // Bytes that are not UTF-8 (a BLOB, text written by another program): JSON cannot
            // carry them, so each bad sequence becomes U+FFFD and stderr says so once.
            text = object.dump(-1, ' ', false, Json::error_handler_t::replace);
            replaced = true;
          }
          std::cout << (printed > 1 ? "," : "") << text;
          return true;
        }
        cells.clear();
        for (const Json& v : row) cells.push_back(QueryCellText(v));
        if (options.format == "csv") {
          for (std::string& cell : cells) cell = CsvField(cell);
          std::cout << Join(cells, ",") << "\n";
        } else if (widths_set) {
          table_line(cells);
        } else {
          pending.push_back(cells);
          if (pending.size() == kSizingRows) set_widths();
        }
        return true;
      });
  if (options.format == "json") {
    std::cout << "]\n";
  } else if (options.format == "table" && !widths_set) {
    set_widths();
  }
  std::cout.flush();
  if (replaced) {
    std::cerr << "ladder: warning: some text in the result is not UTF-8; JSON shows each bad byte "
                 "sequence as U+FFFD (use --format csv for the raw bytes, or hex() in the SQL)\n";
  }
  if (more) {
    std::cerr << "ladder: note: stopped after " << options.max_rows
              << " rows (--max-rows); the query returns more\n";
  }
  return 0;
}

}  // namespace ladder
