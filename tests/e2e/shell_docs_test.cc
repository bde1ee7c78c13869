// The shell completion scripts (ladder completion bash|zsh|fish), run in the real shells, and the
// man page (ladder manpage), rendered by groff: both made from the command line's own definition,
// so every command and option of `ladder --help` is in them; and the user guide's synopsis names
// every command.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

CliResult Ladder(const std::vector<std::string>& args) {
  return testing::RunProgram(LADDER_CLI, args);
}

fs::path Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-shell-docs");
}

std::string Script(const std::string& shell) {
  const CliResult r = Ladder({"completion", shell});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string path = (Dir() / ("ladder." + shell)).string();
  std::ofstream(path) << r.out;
  return path;
}

bool Have(const std::string& program) {
  return testing::RunProgram("/bin/sh", {"-c", "command -v " + program}).exit_code == 0;
}

// The commands `ladder --help` lists.
std::vector<std::string> Commands() {
  const CliResult help = Ladder({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  std::vector<std::string> out;
  const size_t at = help.out.find("Subcommands:");
  EXPECT_NE(at, std::string::npos) << help.out;
  std::istringstream lines(help.out.substr(at));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"(\s+([a-z-]+)\s+.*)"))) out.push_back(m[1]);
  }
  return out;
}

// The long options `ladder COMMAND --help` lists.
std::vector<std::string> OptionsOf(const std::string& command) {
  const CliResult help = Ladder({command, "--help"});
  EXPECT_EQ(help.exit_code, 0) << command;
  // The first column of the option lines: "  -q,--quiet   ...", "  --db PATH   ...".
  std::set<std::string> out;
  std::istringstream lines(help.out);
  std::string line;
  const std::regex names(R"(^  (-[^ ]+))");
  while (std::getline(lines, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, names)) continue;
    std::istringstream parts(m[1].str());
    std::string part;
    while (std::getline(parts, part, ',')) {
      if (part.rfind("--", 0) == 0) out.insert(part);
    }
  }
  EXPECT_FALSE(out.empty()) << command;
  return {out.begin(), out.end()};
}

// What bash completes for the words (the last one being completed).
std::string Bash(const std::string& script, const std::string& words) {
  const CliResult r = testing::RunProgram(
      "bash", {"-c", "source " + script + "; COMP_WORDS=(" + words +
                         "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _ladder; echo "
                         "\"${COMPREPLY[*]}\""});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  return r.out.substr(0, r.out.find('\n'));
}

TEST(Completion, BashCompletesCommandsOptionsAndTheirValues) {
  const std::string script = Script("bash");
  EXPECT_EQ(Bash(script, "ladder r"), "run report render");
  EXPECT_EQ(Bash(script, "ladder run --s"), "--set --sweep --shard");
  EXPECT_EQ(Bash(script, "ladder query x.db --format ''"), "table csv json");
  EXPECT_EQ(Bash(script, "ladder completion ''"), "bash zsh fish");
  EXPECT_EQ(Bash(script, "ladder new-plugin ''"), "controller world solver");
  EXPECT_EQ(Bash(script, "ladder new-plugin controller ''"), "");  // a name: nothing to offer
  EXPECT_EQ(Bash(script, "ladder -v ru"), "run");                  // after a global option
  EXPECT_EQ(Bash(script, "ladder run --threads ''"), "");          // a number
  // A config, a DB, a folder: the files there.
  const fs::path here = Dir() / "files";
  fs::create_directories(here / "sub");
  std::ofstream(here / "quick.toml") << "";
  EXPECT_EQ(Bash(script, "ladder run " + (here / "qu").string()), (here / "quick.toml").string());
  EXPECT_EQ(Bash(script, "ladder --plugin-path " + (here / "s").string()), (here / "sub").string());
  // Every command and every long option of every command is offered.
  for (const std::string& c : Commands()) {
    EXPECT_NE((" " + Bash(script, "ladder ''") + " ").find(" " + c + " "), std::string::npos) << c;
    const std::string offered = " " + Bash(script, "ladder " + c + " --") + " ";
    for (const std::string& o : OptionsOf(c)) {
      EXPECT_NE(offered.find(" " + o + " "), std::string::npos) << c << " " << o;
    }
  }
}

TEST(Completion, FishCompletesCommandsOptionsAndTheirValues) {
  if (!Have("fish")) GTEST_SKIP() << "fish is not installed (scripts/deps installs it)";
  const std::string script = Script("fish");
  const auto complete = [&](const std::string& line) {
    const CliResult r =
        testing::RunProgram("fish", {"-c", "source " + script + "; complete -C '" + line + "'"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    std::string words;
    std::istringstream lines(r.out);
    std::string l;
    while (std::getline(lines, l)) words += (words.empty() ? "" : " ") + l.substr(0, l.find('\t'));
    return words;
  };
  EXPECT_EQ(complete("ladder ru"), "run");
  EXPECT_EQ(complete("ladder run --s"), "--set --shard --sweep");
  EXPECT_EQ(complete("ladder query x.db --format "), "csv json table");
  EXPECT_EQ(complete("ladder completion "), "bash fish zsh");
  for (const std::string& c : Commands()) {
    const std::string offered = " " + complete("ladder " + c + " --") + " ";
    for (const std::string& o : OptionsOf(c)) {
      EXPECT_NE(offered.find(" " + o + " "), std::string::npos) << c << " " << o;
    }
  }
}

// zsh completes only inside its line editor: the test types into an interactive zsh on a
// pseudo-terminal (zsh/zpty) and reads back the line.
TEST(Completion, ZshCompletesCommandsAndOptionValuesInItsLineEditor) {
  if (!Have("zsh")) GTEST_SKIP() << "zsh is not installed (scripts/deps installs it)";
  const std::string script = Script("zsh");
  ASSERT_EQ(testing::RunProgram("zsh", {"-n", script}).exit_code, 0);
  // The screen after typing `keys` and two tabs, read until every word of `expected` is on it
  // (or 15 s have passed: a loaded machine may take seconds to complete).
  const auto typed = [&](const std::string& keys, const std::vector<std::string>& expected) {
    const std::string driver = (Dir() / "drive.zsh").string();
    std::string done = "-n $keys";
    for (const std::string& word : expected) done += " && $out == *\"" + word + "\"*";
    std::ofstream(driver) << "zmodload zsh/zpty\n"
                          << "zpty z zsh -f -i\n"
                          << "zpty -w z 'PS1=\"> \"; autoload -U compinit; compinit -u -D; "
                             "source "
                          << script << "; echo LOADED'\n"
                          << "zpty -r z line '*LOADED*'\n"
                          << "keys=$'" << keys << "'\n"
                          << "zpty -w -n z $'" << keys << "\\t\\t'\n"
                          << "out=\"\"\n"
                          << "for i in {1..150}; do\n"
                          << "  while zpty -r -t z chunk; do out+=$chunk; done\n"
                          << "  [[ " << done << " ]] && break\n"
                          << "  sleep 0.1\n"
                          << "done\n"
                          << "zpty -w -n z $'\\x03'\n"
                          << "while zpty -r -t z chunk; do out+=$chunk; done\n"
                          << "print -r -- $out\n"
                          << "zpty -d z\n";
    const CliResult r = testing::RunProgram("timeout", {"30", "zsh", "-f", driver});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  EXPECT_NE(typed("ladder ru", {"ladder run"}).find("ladder run"), std::string::npos);
  const std::string formats = typed("ladder query x.db --format ", {"table", "csv", "json"});
  for (const char* f : {"table", "csv", "json"}) {
    EXPECT_NE(formats.find(f), std::string::npos) << formats;
  }
}

TEST(Completion, AnotherShellIsRefused) {
  const CliResult r = Ladder({"completion", "tcsh"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "ladder: error: completion: no completion for the shell 'tcsh'; give bash, zsh or "
            "fish\n");
  EXPECT_EQ(r.out, "");
}

// groff renders the page without a warning; it has every command and every long option.
TEST(ManPage, HasEveryCommandAndOptionAndRendersWithoutWarnings) {
  if (!Have("groff")) GTEST_SKIP() << "groff is not installed (scripts/deps installs it)";
  const std::string page = (Dir() / "ladder.1").string();
  ASSERT_EQ(Ladder({"manpage", "-o", page}).exit_code, 0);
  const CliResult r = testing::RunProgram("groff", {"-man", "-Tutf8", "-ww", "-P-c", page});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // Bold and italics are overstrikes on a terminal: read the text without them.
  const std::string text = std::regex_replace(r.out, std::regex(".\b"), "");
  for (const std::string& c : Commands()) {
    EXPECT_NE(text.find("ladder " + c), std::string::npos) << c;
    const size_t section = text.find("   ladder " + c + "\n");
    ASSERT_NE(section, std::string::npos) << c;
    const std::string body = text.substr(section, text.find("\n   ladder ", section + 1) - section);
    for (const std::string& o : OptionsOf(c)) {
      EXPECT_NE(body.find(o), std::string::npos) << c << " " << o;
    }
  }
  for (const char* part : {"EXIT STATUS", "ENVIRONMENT", "LADDER_PLUGIN_PATH", "SEE ALSO"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part;
  }
  // The page the build wrote (and cmake --install installs) is this one.
  EXPECT_EQ(testing::ReadWholeFile(std::string(LADDER_BUILD_DIR) + "/share/man/man1/ladder.1"),
            testing::ReadWholeFile(page));
  EXPECT_EQ(Ladder({"manpage", "-o", (Dir() / "no" / "such" / "ladder.1").string()}).exit_code, 2);
}

// The user guide's synopsis has a line for every command of `ladder --help`.
TEST(UserGuide, TheSynopsisNamesEveryCommand) {
  const std::string guide =
      testing::ReadWholeFile(std::string(LADDER_SOURCE_DIR) + "/docs/user-guide.md");
  const size_t at = guide.find("## The command line\n\n```\n");
  ASSERT_NE(at, std::string::npos);
  const size_t begin = guide.find("```\n", at) + 4;
  const std::string synopsis = guide.substr(begin, guide.find("```", begin) - begin);
  for (const std::string& c : Commands()) {
    EXPECT_TRUE(std::regex_search(synopsis, std::regex("(^|\n)ladder [^\n]*\\b" + c + "( |\n)")))
        << "docs/user-guide.md's synopsis has no line for 'ladder " << c << "'";
  }
}

}  // namespace
}  // namespace ladder
