// The `ladder` command line (DESIGN.md, "CLI"): results on stdout, one-sentence errors on stderr,
// exit codes 0 success, 1 runtime failure, 2 bad usage or bad input, 130 interrupted.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "error.h"
#include "ladder/plugin_abi.h"
#include "version.h"

int main(int argc, char** argv) {
  using ladder::ExitCode;
  CLI::App app{"ladder: experiments with two omnidirectional robots carrying a ladder", "ladder"};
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

  ladder::RunOptions run_options;
  CLI::App* run = app.add_subcommand("run", "Run a config and print its metrics");
  run->add_option("config", run_options.config_path, "Config file (TOML)")
      ->required()
      ->type_name("CONFIG");
  run->add_option("--set", run_options.overrides, "Override a config key: --set controller.s=2.5")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  run->add_flag("--json", run_options.json, "Print exactly one JSON object");
  run->add_flag("-q,--quiet", run_options.quiet, "Print nothing but the result");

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
