// The compiled part of the Python module `ladder` (docs/python.md): the engine's plugin listing,
// single run and sweep, called with the GIL released. Values cross as JSON text (parsed by
// python/ladder/__init__.py) and numpy arrays; the pure-Python parts (arguments, results DB as
// pandas DataFrames) are in python/ladder/.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config.h"
#include "error.h"
#include "experiment.h"
#include "interrupt.h"
#include "plugin_registry.h"
#include "results_store.h"
#include "simulation.h"
#include "summary_json.h"
#include "sweep.h"
#include "sweep_runner.h"
#include "text.h"

namespace py = pybind11;

namespace ladder {
namespace {

using Json = nlohmann::ordered_json;

// JSON text that holds whatever bytes a plugin or the file system gave (as the CLI writes it).
std::string Dump(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

PluginRegistry Scan(const std::vector<std::string>& plugin_path, const std::string& default_dir) {
  PluginRegistry registry;
  registry.Scan(PluginRegistry::SearchPath(plugin_path, default_dir));
  return registry;
}

// The refused libraries of a scan (those that look like plugins): Python warns about each.
std::vector<std::string> SkippedWarnings(const PluginRegistry& registry) {
  std::vector<std::string> out;
  for (const SkippedLibrary& s : registry.skipped()) {
    if (s.severity == SkippedLibrary::Severity::kWarning) {
      out.push_back("skipped '" + s.path + "': " + s.reason);
    }
  }
  return out;
}

// plugins(plugin_path, default_dir) -> JSON text: {"plugins": [...as `ladder plugins --json`],
// "searched": [folders], "warnings": [...]}.
std::string Plugins(const std::vector<std::string>& plugin_path, const std::string& default_dir) {
  Json out;
  {
    const py::gil_scoped_release release;
    const PluginRegistry registry = Scan(plugin_path, default_dir);
    out["plugins"] = PluginListJson(registry);
    out["searched"] = registry.searched_dirs();
    out["warnings"] = SkippedWarnings(registry);
  }
  return Dump(out);
}

std::vector<std::string> SearchPath(const std::vector<std::string>& plugin_path,
                                    const std::string& default_dir) {
  return PluginRegistry::SearchPath(plugin_path, default_dir);
}

// Robot r at one state of a motion.
struct RobotState {
  Vec2 position, end;  // the robot and its attachment point
  double sigma = 0.0;
};

// A motion of n states of `robots` robots as a dict of numpy arrays: t (n), positions and ends
// (n, robots, 2), sigma (n, robots); `time(i)` is state i's time and `robot(i, r)` its robot r.
template <typename Time, typename Robot>
py::dict StateArrays(size_t n, size_t robots, Time&& time, Robot&& robot) {
  const auto sn = static_cast<py::ssize_t>(n);
  const auto sr = static_cast<py::ssize_t>(robots);
  py::array_t<double> t({sn}), positions({sn, sr, py::ssize_t{2}}), ends({sn, sr, py::ssize_t{2}}),
      sigma({sn, sr});
  auto tv = t.mutable_unchecked<1>();
  auto p = positions.mutable_unchecked<3>();
  auto e = ends.mutable_unchecked<3>();
  auto s = sigma.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < sn; ++i) {
    tv(i) = time(static_cast<size_t>(i));
    for (py::ssize_t r = 0; r < sr; ++r) {
      const RobotState state = robot(static_cast<size_t>(i), static_cast<size_t>(r));
      p(i, r, 0) = state.position.x();
      p(i, r, 1) = state.position.y();
      e(i, r, 0) = state.end.x();
      e(i, r, 1) = state.end.y();
      s(i, r) = state.sigma;
    }
  }
  py::dict out;
  out["t"] = t;
  out["positions"] = positions;
  out["ends"] = ends;
  out["sigma"] = sigma;
  return out;
}

// The visited states of a recorded run: t, positions, ends (attachment points), sigma; every
// robot of a scene, robots A and B (0 and 1) of the paper's instance.
py::dict TrajectoryArrays(const RunRecord& row) {
  if (!row.scene_trajectory.empty()) {
    const std::vector<SceneSample>& states = row.scene_trajectory;
    return StateArrays(
        states.size(), states.front().position.size(), [&](size_t i) { return states[i].t; },
        [&](size_t i, size_t r) {
          const SceneSample& s = states[i];
          if (r >= s.position.size()) {
            const double nan = std::numeric_limits<double>::quiet_NaN();
            return RobotState{Vec2(nan, nan), Vec2(nan, nan), nan};
          }
          return RobotState{s.position[r], s.attachment[r], s.sigma[r]};
        });
  }
  const std::vector<TrajectorySample>& states = row.trajectory;
  return StateArrays(
      states.size(), 2, [&](size_t i) { return states[i].t; },
      [&](size_t i, size_t r) {
        const TrajectorySample& s = states[i];
        return r == 0 ? RobotState{s.a, s.end_a, s.sigma_a} : RobotState{s.b, s.end_b, s.sigma_b};
      });
}

// The optimal motion of a recorded run with a solved reference: t and positions (m, 2, 2).
py::object OptimalArrays(const RunRecord& row) {
  if (row.optimal.empty()) return py::none();
  const auto m = static_cast<py::ssize_t>(row.optimal.size());
  py::array_t<double> t({m});
  py::array_t<double> positions({m, py::ssize_t{2}, py::ssize_t{2}});
  auto tv = t.mutable_unchecked<1>();
  auto pv = positions.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < m; ++i) {
    const ReferenceSample& s = row.optimal[static_cast<size_t>(i)];
    tv(i) = s.t;
    pv(i, 0, 0) = s.a.x();
    pv(i, 0, 1) = s.a.y();
    pv(i, 1, 0) = s.b.x();
    pv(i, 1, 1) = s.b.y();
  }
  py::dict out;
  out["t"] = t;
  out["positions"] = positions;
  return out;
}

// run(text or None (read source_name), source_name, overrides, plugin_path, default_dir, record) ->
// (JSON text of the summary as `ladder run --json` prints it, with "warnings"; trajectory dict or
// None; optimal dict or None).
py::tuple Run(const std::optional<std::string>& given_text, const std::string& source_name,
              const std::vector<std::string>& overrides,
              const std::vector<std::string>& plugin_path, const std::string& default_dir,
              bool record) {
  std::optional<PointResult> result;
  Json summary;
  {
    const py::gil_scoped_release release;
    const std::string text = given_text ? *given_text : ReadConfigText(source_name);
    const PluginRegistry registry = Scan(plugin_path, default_dir);
    const SweepPlan plan =
        SweepPlan::Parse(text, source_name, SweepPlan::kDefaultMaxPoints, overrides);
    if (!plan.axes().empty()) {
      throw InputError(source_name + " has a [sweep] of " + std::to_string(plan.size()) +
                       " points; ladder.run() runs one instance: use ladder.sweep() to run them "
                       "into a results DB");
    }
    const ExperimentConfig config = ParseConfig(text, source_name, overrides, registry);
    std::vector<std::string> warnings = SkippedWarnings(registry);
    for (std::string& w :
         PluginWarnings(registry, {config.world.plugin, config.controller.plugin,
                                   config.controller_b ? config.controller_b->plugin : nullptr,
                                   config.solver ? config.solver->plugin : nullptr})) {
      warnings.push_back(std::move(w));
    }
    result = RunSingle(config, record);
    summary = SingleRunJson(config, *result);
    summary["warnings"] = warnings;
  }
  if (!record) return py::make_tuple(Dump(summary), py::none(), py::none());
  return py::make_tuple(Dump(summary), TrajectoryArrays(result->row), OptimalArrays(result->row));
}

// While a sweep runs on the main thread: the engine's SIGINT and SIGTERM handlers (the sweep's
// writer stops it at the first signal and stores what is finished; a second one ends the process
// as `ladder run` does), then Python's own again.
class EngineSignalHandlers {
 public:
  explicit EngineSignalHandlers(bool active) : active_(active) {
    if (!active_) return;
    sigaction(SIGINT, nullptr, &old_int_);
    sigaction(SIGTERM, nullptr, &old_term_);
    ResetInterrupts();
    InstallInterruptHandlers();
  }
  ~EngineSignalHandlers() { Restore(); }
  EngineSignalHandlers(const EngineSignalHandlers&) = delete;
  EngineSignalHandlers& operator=(const EngineSignalHandlers&) = delete;

  /// Puts Python's handlers back and returns the signal that arrived meanwhile (0: none).
  int Restore() {
    if (!active_) return 0;
    active_ = false;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    const int signal = InterruptSignal();
    ResetInterrupts();
    return signal;
  }

 private:
  bool active_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// sweep(...) -> JSON text of the summary. `progress(done, planned)` is called on the sweep's
// writer thread with the GIL held; an exception it raises stops the sweep (as Ctrl-C does) and is
// raised here once what is finished is stored.
std::string Sweep(const std::optional<std::string>& given_text, const std::string& source_name,
                  const std::vector<std::string>& overrides, const std::vector<std::string>& sweeps,
                  const std::vector<std::string>& plugin_path, const std::string& default_dir,
                  const std::string& db, int threads, bool resume, const std::string& tag,
                  const std::string& note, uint32_t shard_index, uint32_t shard_count,
                  const py::object& progress, bool progress_line, bool handle_signals) {
  std::optional<py::error_already_set> callback_error;
  std::string callback_failure;  // a C++ exception of the call (a bad answer's conversion)
  Json out;
  int signal = 0;
  {
    EngineSignalHandlers handlers(handle_signals);
    {
      const py::gil_scoped_release release;
      const std::string text = given_text ? *given_text : ReadConfigText(source_name);
      const PluginRegistry registry = Scan(plugin_path, default_dir);
      ExperimentOptions settings;
      settings.db = db;
      settings.threads = threads;
      settings.resume = resume;
      settings.tag = tag;
      settings.note = note;
      settings.progress = progress_line;
      settings.shard_index = shard_index;
      settings.shard_count = shard_count;
      std::vector<std::string> warnings = SkippedWarnings(registry);
      settings.warn = [&warnings](const std::string& w) { warnings.push_back(w); };
      if (!progress.is_none()) {
        settings.on_progress = [&](uint64_t done, uint64_t planned) {
          const py::gil_scoped_acquire acquire;
          if (callback_error || !callback_failure.empty()) return false;
          try {
            const py::object answer = progress(done, planned);
            return answer.is_none() || py::bool_(answer).cast<bool>();
          } catch (py::error_already_set& e) {
            callback_error.emplace(std::move(e));
          } catch (const std::exception& e) {
            callback_failure = e.what();
          }
          return false;
        };
      }
      const SweepPlan plan =
          SweepPlan::Parse(text, source_name, SweepPlan::kDefaultMaxPoints, overrides, sweeps);
      const SweepInput input{text, source_name, overrides, plan, sweeps};
      Experiment experiment(input, registry, settings);
      const SweepSummary s = experiment.Run();
      out = Json{{"db", experiment.db()},
                 {"experiment_id", experiment.id()},
                 {"status", experiment.status()},
                 {"points", s.points},
                 {"planned", s.planned},
                 {"reached", s.reached},
                 {"timeout", s.timeout},
                 {"error", s.error},
                 {"collision", s.collision},
                 {"steps", s.steps},
                 {"threads", experiment.threads()},
                 {"wall_s", s.wall_seconds},
                 {"already_stored", experiment.already_stored()},
                 {"interrupted", s.interrupted},
                 {"cancelled", s.cancelled},
                 {"warnings", warnings}};
    }
    signal = handlers.Restore();
  }
  if (callback_error) throw std::move(*callback_error);
  if (!callback_failure.empty()) throw std::runtime_error(callback_failure);
  if (signal != 0) {
    // Delivered again to Python's own handler: KeyboardInterrupt for SIGINT (or whatever handler
    // the program installed), raised here.
    std::raise(signal);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return Dump(out);
}

}  // namespace
}  // namespace ladder

PYBIND11_MODULE(_ladder, m) {
  m.doc() = "The compiled part of the ladder module (docs/python.md); use `import ladder`.";
  py::register_exception<ladder::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<ladder::RuntimeFailure>(m, "RuntimeFailure", PyExc_RuntimeError);
  m.def("plugins", &ladder::Plugins, py::arg("plugin_path"), py::arg("default_dir"));
  m.def("search_path", &ladder::SearchPath, py::arg("plugin_path"), py::arg("default_dir"));
  m.def("run", &ladder::Run, py::arg("text"), py::arg("source_name"), py::arg("overrides"),
        py::arg("plugin_path"), py::arg("default_dir"), py::arg("record"));
  m.def("sweep", &ladder::Sweep, py::arg("text"), py::arg("source_name"), py::arg("overrides"),
        py::arg("sweeps"), py::arg("plugin_path"), py::arg("default_dir"), py::arg("db"),
        py::arg("threads"), py::arg("resume"), py::arg("tag"), py::arg("note"),
        py::arg("shard_index"), py::arg("shard_count"), py::arg("progress"),
        py::arg("progress_line"), py::arg("handle_signals"));
}
