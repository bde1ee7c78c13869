// The `ladder` command line (docs/user-guide.md): results on stdout, one-sentence errors on stderr,
// exit codes 0 success, 1 runtime failure, 2 bad usage or bad input, 130 interrupted.
#include <CLI/CLI.hpp>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "error.h"
#include "ladder/plugin_abi.h"
#include "shell_docs.h"
#include "version.h"

namespace {

// CLI11 reads an integer beyond int64 as int64's maximum, an id the user never wrote: refuse it,
// quoting what was typed (run before the range check, on the text).
CLI::Validator FitsInt64(const std::string& what) {
  return CLI::Validator(
      [what](std::string& input) -> std::string {
        int64_t value = 0;
        const auto [end, ec] = std::from_chars(input.data(), input.data() + input.size(), value);
        if (ec != std::errc::result_out_of_range) return "";
        return input + " is not " + what + ": ids go from 1 to " +
               std::to_string(std::numeric_limits<int64_t>::max());
      },
      "", "FITS_INT64");
}

}  // namespace

int main(int argc, char** argv) {
  using ladder::ExitCode;
  // A file-size limit (ulimit -f) must fail the write with an error the results DB reports
  // ("disk full", rows stored so far intact), not kill the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "ladder: experiments with omnidirectional robots carrying a ladder or another payload",
      "ladder"};
  app.require_subcommand(0, 1);
  app.fallthrough();
  ladder::GlobalOptions global;
  bool show_version = false;
  app.add_flag("--version", show_version, "Print the engine and plugin ABI versions");
  app.add_option("--plugin-path", global.plugin_dirs,
                 "Folder to search for plugins before LADDER_PLUGIN_PATH (repeatable)")
      ->allow_extra_args(false)
      ->type_name("DIR");
  app.add_flag("-v,--verbose", global.verbose, "Say which libraries were skipped and why");

  ladder::PluginsOptions plugins_options;
  CLI::App* plugins = app.add_subcommand("plugins", "List the plugins found on the search path");
  plugins->add_flag("--json", plugins_options.json, "Print a JSON array instead of a table");
  plugins
      ->add_option("--check", plugins_options.check,
                   "Load one library and report its plugin table, or why it is not a plugin")
      ->type_name("LIB.so");

  ladder::KeysOptions keys_options;
  CLI::App* keys = app.add_subcommand(
      "keys", "List the engine's own config keys: [instance], [run] and the top level's");
  keys->add_flag("--json", keys_options.json, "Print a JSON array instead of a table");

  ladder::NewPluginOptions new_plugin_options;
  CLI::App* new_plugin = app.add_subcommand(
      "new-plugin", "Write a plugin project (CMake, source, test, config) for the installed SDK");
  new_plugin->add_option("kind", new_plugin_options.kind, "controller, world or solver")
      ->required()
      ->type_name("KIND");
  new_plugin->add_option("name", new_plugin_options.name, "The plugin's name (an identifier)")
      ->required()
      ->type_name("NAME");
  new_plugin->add_option("-o,--out", new_plugin_options.out_dir, "Project folder (default ./NAME)")
      ->type_name("DIR");

  ladder::RunOptions run_options;
  CLI::App* run = app.add_subcommand("run", "Run a config and print its metrics");
  run->add_option("config", run_options.config_path, "Config file (TOML)")
      ->required()
      ->type_name("CONFIG");
  run->add_option("--set", run_options.overrides, "Override a config key: --set controller.s=2.5")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  run->add_option(
         "--sweep", run_options.sweeps,
         "Sweep a key without editing the config: a range --sweep "
         "instance.alpha_deg=1:90:1 (from:to:step) or a list --sweep controller.c=0,0.5,1; "
         "replaces the config's own axis of that key")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUES");
  run->add_option("--tag", run_options.tag, "A label stored with the sweep's experiment")
      ->type_name("TEXT");
  run->add_option("--note", run_options.note, "A note stored with the sweep's experiment")
      ->type_name("TEXT");
  run->add_flag("--json", run_options.json, "Print exactly one JSON object");
  run->add_flag("-q,--quiet", run_options.quiet,
                "Print nothing but the result (no header lines, no progress line)");
  run->add_option("--db", run_options.db,
                  "Results DB for a sweep (default results/<name>.db); a new experiment is added")
      ->type_name("PATH");
  run->add_option("--threads", run_options.threads,
                  "Worker threads for a sweep (default: all cores)")
      ->check(CLI::Range(0, 1024))
      ->type_name("N");
  run->add_option("--shard", run_options.shard,
                  "Run only the I-th of N deterministic slices of the sweep (I = 0..N-1)")
      ->type_name("I/N");
  run->add_flag("--resume", run_options.resume,
                "Continue the newest experiment of this config in the DB, skipping stored points");
  run->add_flag("--dry-run", run_options.dry_run,
                "Check the config and every sweep point, print the number of points and the "
                "first few, run nothing");

  ladder::SolveOptions solve_options;
  CLI::App* solve = app.add_subcommand(
      "solve", "Optimal time of one instance from a solver plugin (default: chen_optimal)");
  solve
      ->add_option("config", solve_options.config_path,
                   "Config file (TOML): solve its scene with its [solver], instead of the "
                   "instance flags")
      ->type_name("CONFIG");
  solve
      ->add_option("--set", solve_options.overrides,
                   "With CONFIG: override a config key, e.g. --set scene.width_a=120")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  solve->add_option("--L", solve_options.L, "Paper family: distance robot B travels")
      ->type_name("X");
  solve->add_option("--alpha-deg", solve_options.alpha_deg, "Paper family: alpha in degrees")
      ->type_name("A");
  solve->add_option("--a-start", solve_options.a_start, "Explicit instance: A's start")
      ->type_name("X,Y");
  solve->add_option("--b-start", solve_options.b_start, "Explicit instance: B's start")
      ->type_name("X,Y");
  solve->add_option("--a-goal", solve_options.a_goal, "Explicit instance: A's goal")
      ->type_name("X,Y");
  solve->add_option("--b-goal", solve_options.b_goal, "Explicit instance: B's goal")
      ->type_name("X,Y");
  solve->add_option("--ladder-length", solve_options.ladder_length, "Ladder length l (default 100)")
      ->type_name("X");
  solve->add_option("--max-speed", solve_options.max_speed, "Robot speed v (default 1)")
      ->type_name("X");
  solve
      ->add_option("--max-speed-a", solve_options.max_speed_a,
                   "Robot A's speed (default --max-speed; unequal speeds need a solver of scenes)")
      ->type_name("X");
  solve->add_option("--max-speed-b", solve_options.max_speed_b, "Robot B's speed (likewise)")
      ->type_name("X");
  solve->add_option("--solver", solve_options.solver, "Solver plugin (default chen_optimal)")
      ->type_name("NAME");
  solve->add_option("--param", solve_options.solver_params, "Solver parameter KEY=VALUE")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  solve
      ->add_option("--trajectory-dt", solve_options.trajectory_dt,
                   "Also print the optimal motion sampled every DT time units")
      ->type_name("DT");
  solve->add_flag("--json", solve_options.json, "Print exactly one JSON object");

  ladder::QueryOptions query_options;
  CLI::App* query = app.add_subcommand("query", "Read-only SQL over a results DB");
  query->add_option("db", query_options.db, "Results DB")->required()->type_name("DB");
  query->add_option("sql", query_options.sql, "One SQL statement (default: the experiments)")
      ->type_name("SQL");
  query->add_option("--format", query_options.format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->type_name("FORMAT");
  query
      ->add_option("--max-rows", query_options.max_rows,
                   "Print at most N rows (a note on stderr says when there are more)")
      ->check(CLI::Range(uint64_t{1}, std::numeric_limits<uint64_t>::max()))
      ->type_name("N");
  query
      ->add_option("--experiment", query_options.experiment_id,
                   "Experiment the SQL's :experiment stands for (default: the newest)")
      ->check(FitsInt64("an experiment id"))
      ->check(CLI::Range(int64_t{1}, std::numeric_limits<int64_t>::max()))
      ->type_name("ID");

  ladder::MergeOptions merge_options;
  CLI::App* merge = app.add_subcommand(
      "merge", "Merge the shards of one sweep (--shard I/N) into one experiment of OUT.db");
  merge->add_option("out", merge_options.out, "Output results DB (created if missing)")
      ->required()
      ->type_name("OUT.db");
  merge->add_option("inputs", merge_options.inputs, "Shard DBs; the newest experiment of each")
      ->required()
      ->type_name("IN.db...");
  merge->add_flag("--json", merge_options.json, "Print exactly one JSON object");

  ladder::MigrateOptions migrate_options;
  CLI::App* migrate = app.add_subcommand(
      "migrate",
      "Bring a results DB of an older schema to this ladder's, keeping a copy of it as it was");
  migrate->add_option("db", migrate_options.db, "Results DB")->required()->type_name("DB");
  migrate->add_flag("--json", migrate_options.json, "Print exactly one JSON object");

  ladder::ReportOptions report_options;
  CLI::App* report = app.add_subcommand(
      "report", "Render a results DB as the paper's figures and claims table (PNGs + index.html)");
  report->add_option("db", report_options.db, "Results DB")->required()->type_name("DB");
  report->add_option("-o,--out", report_options.out_dir, "Output folder (created if missing)")
      ->required()
      ->type_name("DIR");
  report
      ->add_option("--spec", report_options.spec, "Report spec (default: reports/specs/paper.toml)")
      ->type_name("FILE");
  report
      ->add_option("--experiment", report_options.experiment_ids,
                   "Experiment to report (default: the newest); give it two or more times to "
                   "compare experiments in every figure")
      ->check(FitsInt64("an experiment id"))
      ->check(CLI::Range(int64_t{1}, std::numeric_limits<int64_t>::max()))
      ->type_name("ID");

  ladder::RenderOptions render_options;
  CLI::App* render = app.add_subcommand(
      "render", "Draw one run's motion as a PNG or an SVG, or animate it (.webm, .mp4, .avi)");
  render->add_option("db", render_options.db, "Results DB")->required()->type_name("DB");
  render->add_option("--run", render_options.run_id, "Run id (runs.id)")
      ->required()
      ->check(FitsInt64("a run id"))
      ->check(CLI::Range(int64_t{1}, std::numeric_limits<int64_t>::max()))
      ->type_name("ID");
  render->add_option("-o,--out", render_options.out, "Output file: .png, .svg, .webm, .mp4 or .avi")
      ->required()
      ->type_name("FILE");
  render->add_flag("--optimal", render_options.optimal, "Overlay the reference (optimal) motion");
  render->add_option("--fps", render_options.fps, "Frames per second of an animation (30)")
      ->type_name("N");
  render->add_option("--seconds", render_options.seconds, "Length of an animation (10)")
      ->type_name("S");

  std::string completion_shell;
  CLI::App* completion = app.add_subcommand(
      "completion", "Print the shell's completion script: source <(ladder completion bash)");
  completion->add_option("shell", completion_shell, "bash, zsh or fish")
      ->required()
      ->type_name("SHELL");
  std::string manpage_out;
  CLI::App* manpage =
      app.add_subcommand("manpage", "Print the man page ladder(1) (man -l <(ladder manpage))");
  manpage->add_option("-o,--out", manpage_out, "Write it to this file instead")->type_name("FILE");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "ladder: error: " << e.what() << "; run 'ladder --help' for usage\n";
    return static_cast<int>(ExitCode::kBadInput);
  }

  try {
    if (show_version) {
      std::cout << "ladder " << LADDER_VERSION << " (plugin ABI " << LADDER_ABI_MAJOR << "."
                << LADDER_ABI_MINOR << ")\n";
      return 0;
    }
    if (plugins->parsed()) return ladder::RunPluginsCommand(global, plugins_options);
    if (run->parsed()) return ladder::RunRunCommand(global, run_options);
    if (keys->parsed()) return ladder::RunKeysCommand(keys_options);
    if (new_plugin->parsed()) return ladder::RunNewPluginCommand(global, new_plugin_options);
    if (solve->parsed()) {
      for (const char* flag : {"--L", "--alpha-deg", "--a-start", "--b-start", "--a-goal",
                               "--b-goal", "--ladder-length", "--max-speed", "--max-speed-a",
                               "--max-speed-b", "--solver", "--param"}) {
        if (solve->count(flag) > 0) solve_options.instance_flags.emplace_back(flag);
      }
      return ladder::RunSolveCommand(global, solve_options);
    }
    if (query->parsed()) return ladder::RunQueryCommand(query_options);
    if (merge->parsed()) return ladder::RunMergeCommand(merge_options);
    if (migrate->parsed()) return ladder::RunMigrateCommand(migrate_options);
    if (report->parsed()) return ladder::RunReportCommand(report_options);
    if (render->parsed()) return ladder::RunRenderCommand(render_options);
    if (completion->parsed()) {
      std::cout << ladder::CompletionScript(app, completion_shell);
      return 0;
    }
    if (manpage->parsed()) {
      const std::string page = ladder::ManPage(app, LADDER_VERSION);
      if (manpage_out.empty()) {
        std::cout << page;
        return 0;
      }
      std::ofstream out(manpage_out, std::ios::binary);
      out << page;
      if (!out.flush()) {
        throw ladder::InputError("manpage: cannot write '" + manpage_out +
                                 "'; check the folder exists and is writable");
      }
      return 0;
    }
    std::cout << app.help();
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const ladder::Error& e) {
    std::cerr << "ladder: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "ladder: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
}
