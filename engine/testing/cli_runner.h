// Test support: run the real `ladder` executable and capture its exit code, stdout and stderr.
#ifndef LADDER_TESTING_CLI_RUNNER_H_
#define LADDER_TESTING_CLI_RUNNER_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ladder::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The scratch folders of this process, removed when it exits after every test passed; kept when
/// a test failed (to look at), or always with LADDER_KEEP_TEST_FILES=1.
class ScratchFolders {
 public:
  ~ScratchFolders() {
    const char* keep = std::getenv("LADDER_KEEP_TEST_FILES");
    if ((keep != nullptr && std::string(keep) == "1") ||
        ::testing::UnitTest::GetInstance()->Failed()) {
      return;
    }
    for (const auto& [key, dir] : made) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  }
  std::map<std::string, std::string> made;  // <temp>/<name> -> the folder made for it
};

/// A fresh folder for this test process's files, <temp>/<name>-XXXXXX, made once per process and
/// name. Each test runs in its own process under ctest, so tests running in parallel never share
/// a file. Removed at exit unless a test failed (ScratchFolders).
inline std::string ScratchDir(const std::string& temp_root, const std::string& name) {
  static ScratchFolders folders;
  std::map<std::string, std::string>& made = folders.made;
  const std::string key = temp_root + "/" + name;
  if (auto it = made.find(key); it != made.end()) return it->second;
  std::filesystem::create_directories(temp_root);
  std::string pattern = (std::filesystem::path(temp_root) / (name + "-XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (mkdtemp(buffer.data()) == nullptr) {
    throw std::runtime_error("cannot make a scratch folder from " + pattern);
  }
  return made[key] = std::string(buffer.data());
}

/// Writes `text` to <dir>/<name> and returns the path.
inline std::string WriteTextFile(const std::string& dir, const std::string& name,
                                 const std::string& text) {
  std::string path = (std::filesystem::path(dir) / name).string();
  std::ofstream(path) << text;
  return path;
}

/// The path <dir>/<name> for a new results DB, with any DB (and its -wal and -shm files) left
/// there by an earlier run removed.
inline std::string FreshDbPath(const std::string& dir, const std::string& name) {
  std::string path = (std::filesystem::path(dir) / name).string();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
  return path;
}

/// Runs `program args...` with an optional environment prefix ("VAR=value ..."); stdin is empty.
inline CliResult RunProgram(const std::string& program, const std::vector<std::string>& args,
                            const std::string& env_prefix = "") {
  char out_path[] = "/tmp/ladder-cli-out-XXXXXX";
  char err_path[] = "/tmp/ladder-cli-err-XXXXXX";
  const int out_fd = mkstemp(out_path);
  const int err_fd = mkstemp(err_path);
  close(out_fd);
  close(err_fd);
  std::string command = env_prefix.empty() ? "" : env_prefix + " ";
  command += ShellQuote(program);
  for (const std::string& a : args) command += " " + ShellQuote(a);
  command += " </dev/null >" + std::string(out_path) + " 2>" + std::string(err_path);
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadWholeFile(out_path);
  r.err = ReadWholeFile(err_path);
  std::remove(out_path);
  std::remove(err_path);
  return r;
}

}  // namespace ladder::testing

#endif  // LADDER_TESTING_CLI_RUNNER_H_
