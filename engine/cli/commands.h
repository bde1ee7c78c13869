// The subcommands of the `ladder` CLI, one function each; main.cc only parses flags.
#ifndef LADDER_CLI_COMMANDS_H_
#define LADDER_CLI_COMMANDS_H_

#include <string>
#include <vector>

namespace ladder {

struct GlobalOptions {
  std::vector<std::string> plugin_dirs;
  bool verbose = false;
};

struct PluginsOptions {
  bool json = false;
};

struct RunOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  bool json = false;
  bool quiet = false;
};

/// `ladder plugins [--json]`. Returns the exit code.
int RunPluginsCommand(const GlobalOptions& global, const PluginsOptions& options);
/// `ladder run CONFIG [--set K=V]... [--json]`. Returns the exit code.
int RunRunCommand(const GlobalOptions& global, const RunOptions& options);

}  // namespace ladder

#endif  // LADDER_CLI_COMMANDS_H_
