// What the shell and `man` know of the command line, made from the CLI11 definition itself so that
// they cannot drift from it: completion scripts for bash, zsh and fish (`ladder completion SHELL`)
// and the man page ladder(1) (`ladder manpage`, installed with the rest).
#ifndef LADDER_ENGINE_CLI_SHELL_DOCS_H_
#define LADDER_ENGINE_CLI_SHELL_DOCS_H_

#include <CLI/CLI.hpp>
#include <string>

namespace ladder {

/// The completion script for `shell` ("bash", "zsh" or "fish") of the command line `app`.
/// @throws InputError for another shell.
std::string CompletionScript(const CLI::App& app, const std::string& shell);

/// The man page of `app` in roff (man(7) macros), for the given version text.
std::string ManPage(const CLI::App& app, const std::string& version);

}  // namespace ladder

#endif  // LADDER_ENGINE_CLI_SHELL_DOCS_H_
