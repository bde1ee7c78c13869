// The subcommands of the `ladder` CLI, one function each; main.cc only parses flags.
#ifndef LADDER_CLI_COMMANDS_H_
#define LADDER_CLI_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ladder {

struct GlobalOptions {
  std::vector<std::string> plugin_dirs;
  bool verbose = false;
};

struct PluginsOptions {
  bool json = false;
  std::string check;  ///< --check LIB.so: inspect one library instead of listing
};

struct NewPluginOptions {
  std::string kind;     ///< controller, world or solver
  std::string name;     ///< the plugin's name, an identifier
  std::string out_dir;  ///< default: ./<name>
};

struct RunOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::vector<std::string> sweeps;  ///< --sweep KEY=VALUES
  std::string tag, note;            ///< --tag, --note (sweeps only)
  bool json = false;
  bool quiet = false;
  bool dry_run = false;
  std::string db;                    ///< results DB; default results/<name>.db for sweeps
  int threads = 0;                   ///< 0: all cores
  std::optional<std::string> shard;  ///< "I/N"
  bool resume = false;
};

struct SolveOptions {
  std::string config_path;             ///< non-empty: solve this config's scene with its [solver]
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, with a config
  std::vector<std::string> instance_flags;  ///< the instance and solver flags given (by name)
  std::string solver = "chen_optimal";
  std::vector<std::string> solver_params;  ///< KEY=VALUE for the solver's own parameters
  std::optional<double> L, alpha_deg;
  std::optional<std::string> a_start, b_start, a_goal, b_goal;  ///< "X,Y"
  double ladder_length = 100.0;
  double max_speed = 1.0;
  std::optional<double> max_speed_a, max_speed_b;  ///< per robot; unequal: a scene's solve
  double trajectory_dt = 0.0;  ///< > 0: include the sampled motion in the output
  bool json = false;
};

struct QueryOptions {
  std::string db;
  std::string sql;               ///< empty: a summary of the experiments
  std::string format = "table";  ///< table, csv or json
  uint64_t max_rows = 0;         ///< 0: every row; else stop after this many (a note on stderr)
  int64_t experiment_id = 0;     ///< what :experiment binds; 0: the newest experiment
};

struct ReportOptions {
  std::string db;
  std::string out_dir;
  std::string spec;                     ///< empty: the paper's spec
  std::vector<int64_t> experiment_ids;  ///< empty: the newest experiment; several: compared
};

struct RenderOptions {
  std::string db;
  int64_t run_id = 0;
  std::string out;       ///< .png, .svg, .webm, .mp4 or .avi
  bool optimal = false;  ///< overlay the reference motion
  double fps = 30.0;
  double seconds = 10.0;  ///< length of an animation
};

struct MergeOptions {
  std::string out;
  std::vector<std::string> inputs;
  bool json = false;
};

/// `ladder merge OUT.db IN.db... [--json]`. Returns the exit code.
int RunMergeCommand(const MergeOptions& options);

struct MigrateOptions {
  std::string db;
  bool json = false;
};

/// `ladder migrate DB [--json]`: brings an existing results DB to this ladder's schema, keeping a
/// copy of it as it was (docs/results-db.md). Returns the exit code.
int RunMigrateCommand(const MigrateOptions& options);

/// `ladder report DB -o DIR [--spec FILE] [--experiment ID]...`, through the reports module
/// (reports_loader.h). Returns the exit code.
int RunReportCommand(const ReportOptions& options);
/// `ladder render DB --run ID -o FILE [--optimal]`, through the reports module. Returns the exit
/// code.
int RunRenderCommand(const RenderOptions& options);

/// `ladder query DB [SQL] [--format table|csv|json] [--max-rows N] [--experiment ID]`. Returns
/// the exit code.
int RunQueryCommand(const QueryOptions& options);

/// `ladder new-plugin KIND NAME [-o DIR]`. Returns the exit code.
int RunNewPluginCommand(const GlobalOptions& global, const NewPluginOptions& options);

/// `ladder plugins [--json] [--check LIB.so]`. Returns the exit code.
int RunPluginsCommand(const GlobalOptions& global, const PluginsOptions& options);
/// `ladder run CONFIG [--set K=V]... [--json]`. Returns the exit code.
int RunRunCommand(const GlobalOptions& global, const RunOptions& options);
/// `ladder solve (--L X --alpha-deg A | --a-start X,Y ...) [--json]`. Returns the exit code.
int RunSolveCommand(const GlobalOptions& global, const SolveOptions& options);

struct KeysOptions {
  bool json = false;
};
/// `ladder keys [--json]`: every engine key with its type, default, range and description.
/// Returns the exit code.
int RunKeysCommand(const KeysOptions& options);

}  // namespace ladder

#endif  // LADDER_CLI_COMMANDS_H_
