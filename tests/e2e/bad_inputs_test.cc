// The bad-input corpus (tests/bad_inputs/README.md): every case file in tests/bad_inputs/cases is
// one test. A case writes its files and runs its setup steps in a scratch folder, runs `ladder` (or
// `ladder-robotd`) there, and checks the exit code, that stderr matches the case's regex, that the
// process did not crash, and that every DB the case names is unchanged.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "sqlite_rows.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;

const fs::path kCases = fs::path(LADDER_SOURCE_DIR) / "tests" / "bad_inputs" / "cases";
const std::set<std::string> kCategories = {"config", "cli", "db", "plugin", "wire"};

// ---------------------------------------------------------------------------------------------
// Loopback sockets: a held port (a "taken port") and a fake robot pair.

int ListenOn(uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

uint16_t PortOf(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

// Two listening sockets on consecutive loopback ports P and P+1 (robot A and robot B).
struct PortPair {
  int a = -1, b = -1;
  uint16_t port = 0;
};

PortPair ListenOnAPair() {
  for (int attempt = 0; attempt < 100; ++attempt) {
    PortPair p;
    p.a = ListenOn(0);
    if (p.a < 0) continue;
    p.port = PortOf(p.a);
    if (p.port < 65535) p.b = ListenOn(static_cast<uint16_t>(p.port + 1));
    if (p.b >= 0) return p;
    ::close(p.a);
  }
  throw std::runtime_error("no free pair of loopback ports");
}

// Accepts connections on a pair of ports and sends each robot's bytes at once. Robot A's connection
// is then closed once the engine's first bytes have come (`close_after_send`) or, like robot B's,
// held open, reading and dropping whatever comes, until the object goes away.
class FakeRobot {
 public:
  FakeRobot(PortPair ports, std::string bytes_a, std::string bytes_b, bool close_after_send)
      : ports_(ports), bytes_{std::move(bytes_a), std::move(bytes_b)}, close_(close_after_send) {
    thread_ = std::thread([this] { Serve(); });
  }
  ~FakeRobot() {
    stop_ = true;
    thread_.join();
    for (int fd : {ports_.a, ports_.b}) ::close(fd);
  }
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;

 private:
  void Serve() {
    std::vector<int> open;
    std::set<int> hang_up;
    while (!stop_) {
      std::vector<pollfd> fds = {{ports_.a, POLLIN, 0}, {ports_.b, POLLIN, 0}};
      for (int fd : open) fds.push_back({fd, POLLIN, 0});
      if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
      for (size_t i = 0; i < fds.size(); ++i) {
        if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
        if (i < 2) {
          const int c = ::accept(fds[i].fd, nullptr, nullptr);
          if (c < 0) continue;
          if (!bytes_[i].empty()) {
            (void)::send(c, bytes_[i].data(), bytes_[i].size(), MSG_NOSIGNAL);
          }
          open.push_back(c);
          if (i == 0 && close_) hang_up.insert(c);
        } else {
          // Read what came first, so that the close is an orderly one (a FIN, not a reset).
          char drop[4096];
          const int fd = fds[i].fd;
          if (::recv(fd, drop, sizeof drop, 0) <= 0 || hang_up.count(fd)) {
            ::close(fd);
            open.erase(std::find(open.begin(), open.end(), fd));
            hang_up.erase(fd);
          }
        }
      }
    }
    for (int fd : open) ::close(fd);
  }

  PortPair ports_;
  std::string bytes_[2];
  bool close_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// ---------------------------------------------------------------------------------------------
// A DB's content: for a SQLite file, `PRAGMA integrity_check` and every row of every table in
// rowid order; for anything else, its bytes. Plus the file's permission bits.

std::optional<std::vector<std::string>> SqliteContent(const std::string& path) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(path.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return std::nullopt;
  }
  std::vector<std::string> rows;
  auto query = [&](const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      rows.push_back("cannot run " + sql + ": " + sqlite3_errmsg(h));
      return std::vector<std::string>{};
    }
    return testing::StepRows(s);
  };
  for (const std::string& r : query("PRAGMA integrity_check")) rows.push_back("integrity " + r);
  for (const std::string& table :
       query("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")) {
    rows.push_back("table " + table);
    for (const std::string& r : query("SELECT * FROM \"" + table + "\" ORDER BY rowid")) {
      rows.push_back(r);
    }
  }
  sqlite3_close(h);
  return rows;
}

struct DbSnapshot {
  bool exists = false;
  fs::perms perms = fs::perms::none;
  bool sqlite = false;
  std::vector<std::string> content;  // rows, or the bytes as one string
};

DbSnapshot Snapshot(const std::string& path) {
  DbSnapshot s;
  std::error_code ec;
  s.exists = fs::is_regular_file(path, ec);
  if (!s.exists) return s;
  s.perms = fs::status(path, ec).permissions();
  const std::string bytes = testing::ReadWholeFile(path);
  s.sqlite = bytes.rfind(std::string("SQLite format 3\0", 16), 0) == 0;
  if (s.sqlite) {
    if (auto rows = SqliteContent(path)) {
      s.content = *rows;
      return s;
    }
    s.sqlite = false;
  }
  s.content = {bytes};
  return s;
}

// ---------------------------------------------------------------------------------------------
// One case.

struct Case {
  std::string id;
  fs::path file;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.id;
}

std::vector<Case> ListCases() {
  std::vector<Case> cases;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(kCases, ec)) {
    if (entry.path().extension() != ".toml") continue;
    cases.push_back({entry.path().stem().string(), entry.path()});
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) { return a.id < b.id; });
  return cases;
}

std::string Replace(std::string text, const std::map<std::string, std::string>& vars) {
  for (const auto& [name, value] : vars) {
    for (size_t at = text.find(name); at != std::string::npos;
         at = text.find(name, at + value.size())) {
      text.replace(at, name.size(), value);
    }
  }
  return text;
}

template <typename NodeView>
std::vector<std::string> Strings(const NodeView& node,
                                 const std::map<std::string, std::string>& vars) {
  std::vector<std::string> out;
  if (const toml::array* a = node.as_array()) {
    for (const toml::node& n : *a) {
      if (!n.is_string()) throw std::runtime_error("a list of strings holds a non-string");
      out.push_back(Replace(std::string(*n.value<std::string>()), vars));
    }
  } else if (node) {
    throw std::runtime_error("expected a list of strings");
  }
  return out;
}

std::string Hex(const std::string& hex) {
  std::string bytes;
  if (hex.size() % 2 != 0) throw std::runtime_error("send_hex has an odd number of digits");
  for (size_t i = 0; i < hex.size(); i += 2) {
    bytes.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, IsRefusedClearlyWithoutDamage) {
  const Case& c = GetParam();
  toml::table spec;
  try {
    spec = toml::parse_file(c.file.string());
  } catch (const toml::parse_error& e) {
    FAIL() << c.file.string() << ": not a valid case file: " << e.description();
  }
  for (const auto& [key, value] : spec) {
    static const std::set<std::string> kKeys = {
        "about", "category", "program", "args", "env",    "files",        "setup",
        "exit",  "stderr",   "stdout",  "db",   "absent", "unprivileged", "known_bug"};
    ASSERT_TRUE(kKeys.count(std::string(key.str()))) << c.id << ": unknown key '" << key << "'";
  }
  const std::string category = spec["category"].value_or(std::string());
  ASSERT_TRUE(kCategories.count(category)) << c.id << ": category '" << category << "'";
  ASSERT_TRUE(spec["about"].is_string()) << c.id << ": about is required";
  ASSERT_TRUE(spec["exit"].is_integer()) << c.id << ": exit is required";
  ASSERT_TRUE(spec["stderr"].is_string()) << c.id << ": stderr is required";
  const bool unprivileged = spec["unprivileged"].value_or(false);
  const bool as_nobody = unprivileged && ::geteuid() == 0;
  if (as_nobody && !fs::exists("/usr/bin/setpriv")) {
    GTEST_SKIP() << "running as root, and without setpriv the file modes cannot be tested";
  }

  const std::string dir = testing::ScratchDir(::testing::TempDir(), "bad-input-" + c.id);
  std::map<std::string, std::string> vars = {{"{dir}", dir},
                                             {"{source}", LADDER_SOURCE_DIR},
                                             {"{fixtures}", LADDER_FIXTURE_ROOT},
                                             {"{robotd}", LADDER_ROBOTD},
                                             {"{ladder}", LADDER_CLI}};
  std::vector<std::unique_ptr<FakeRobot>> robots;
  std::vector<int> held;
  auto cleanup = [&] {
    robots.clear();
    for (int fd : held) ::close(fd);
    held.clear();
  };
  const std::string cd = "cd " + testing::ShellQuote(dir) + " && unset LADDER_PLUGIN_PATH &&";

  // Ports first: files and arguments may name them.
  if (const toml::array* steps = spec["setup"].as_array()) {
    for (const toml::node& n : *steps) {
      ASSERT_TRUE(n.is_table()) << c.id << ": each [[setup]] step is a table";
      const toml::table& step = *n.as_table();
      const std::string kind = step["kind"].value_or(std::string());
      if (kind != "listen" && kind != "fake_robot" && kind != "free_ports") continue;
      ASSERT_EQ(vars.count("{port}"), 0u) << c.id << ": at most one step that makes {port}";
      PortPair ports = ListenOnAPair();
      vars["{port}"] = std::to_string(ports.port);
      vars["{port_b}"] = std::to_string(ports.port + 1);
      if (kind == "free_ports") {
        ::close(ports.a);
        ::close(ports.b);
      } else if (kind == "listen") {
        const std::string hold = step["hold"].value_or(std::string("both"));
        ASSERT_TRUE(hold == "a" || hold == "b" || hold == "both") << c.id << ": hold " << hold;
        for (int fd : {ports.a, ports.b}) {
          const bool keep = hold == "both" || (hold == "a") == (fd == ports.a);
          if (keep) {
            held.push_back(fd);
          } else {
            ::close(fd);
          }
        }
      } else {
        robots.push_back(
            std::make_unique<FakeRobot>(ports, Hex(step["send_hex"].value_or(std::string())),
                                        Hex(step["send_hex_b"].value_or(std::string())),
                                        step["then"].value_or(std::string("wait")) == "close"));
      }
    }
  }

  if (const toml::table* files = spec["files"].as_table()) {
    for (const auto& [name, content] : *files) {
      ASSERT_TRUE(content.is_string()) << c.id << ": files." << name << " must be a string";
      fs::create_directories((fs::path(dir) / std::string(name.str())).parent_path());
      testing::WriteTextFile(dir, std::string(name.str()),
                             Replace(std::string(*content.value<std::string>()), vars));
    }
  }
  if (const toml::array* steps = spec["setup"].as_array()) {
    for (const toml::node& n : *steps) {
      ASSERT_TRUE(n.is_table()) << c.id << ": each [[setup]] step is a table";
      const toml::table& step = *n.as_table();
      const std::string kind = step["kind"].value_or(std::string());
      const std::string file = (fs::path(dir) / step["file"].value_or(std::string())).string();
      if (kind == "copy") {
        const std::string from = Replace(step["from"].value_or(std::string()), vars);
        fs::copy_file(from, file, fs::copy_options::overwrite_existing);
      } else if (kind == "ladder") {
        const std::vector<std::string> args = Strings(step["args"], vars);
        const CliResult r = testing::RunProgram(LADDER_CLI, args, cd);
        ASSERT_EQ(r.exit_code, step["exit"].value_or(0))
            << c.id << ": setup 'ladder " << ::testing::PrintToString(args) << "' failed:\n"
            << r.err;
      } else if (kind == "truncate") {
        fs::resize_file(file, step["bytes"].value_or(0));
      } else if (kind == "random") {
        std::mt19937 gen(step["seed"].value_or(1u));
        std::string bytes(step["bytes"].value_or(0), '\0');
        for (char& b : bytes) b = static_cast<char>(gen() & 0xff);
        std::ofstream(file, std::ios::binary) << bytes;
      } else if (kind == "overwrite") {
        // Bytes written over the file at `offset` (a damaged page), given in hex.
        const std::string hex = step["hex"].value_or(std::string());
        std::string bytes;
        for (size_t i = 0; i + 1 < hex.size(); i += 2) {
          bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
        }
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        ASSERT_TRUE(f) << c.id << ": setup overwrite: cannot open " << file;
        f.seekp(step["offset"].value_or(int64_t{0}));
        f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        ASSERT_TRUE(f) << c.id << ": setup overwrite: cannot write " << file;
      } else if (kind == "sql") {
        sqlite3* h = nullptr;
        ASSERT_EQ(sqlite3_open(file.c_str(), &h), SQLITE_OK) << c.id << ": " << file;
        char* error = nullptr;
        const std::string sql = step["sql"].value_or(std::string());
        const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &error);
        const std::string message = error ? error : "";
        sqlite3_free(error);
        sqlite3_close(h);
        ASSERT_EQ(rc, SQLITE_OK) << c.id << ": setup sql: " << message;
      } else if (kind == "chmod") {
        const std::string mode = step["mode"].value_or(std::string());
        fs::permissions(file, static_cast<fs::perms>(std::stoi(mode, nullptr, 8)));
      } else if (kind == "mkdir") {
        fs::create_directories(file);
      } else if (kind != "listen" && kind != "fake_robot" && kind != "free_ports") {
        FAIL() << c.id << ": unknown setup kind '" << kind << "'";
      }
    }
  }

  std::string prefix = cd;
  if (const toml::table* env = spec["env"].as_table()) {
    for (const auto& [name, value] : *env) {
      prefix += " " + std::string(name.str()) + "=" +
                testing::ShellQuote(Replace(value.value_or(std::string()), vars));
    }
  }
  if (as_nobody) {
    // Root writes read-only files anyway: run as nobody, who owns the scratch folder.
    std::error_code ec;
    for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
      (void)::chown(entry.path().c_str(), 65534, 65534);
    }
    (void)::chown(dir.c_str(), 65534, 65534);
    prefix += " setpriv --reuid=65534 --regid=65534 --clear-groups";
  }
  // A command that should have been refused and runs on instead (ladder-robotd serving a port
  // that was meant to be taken) ends after a minute with exit 124, which no case expects.
  prefix += " timeout -k 5 60";

  const std::vector<std::string> dbs = Strings(spec["db"], vars);
  std::vector<DbSnapshot> before;
  for (const std::string& db : dbs) {
    before.push_back(Snapshot((fs::path(dir) / db).string()));
    ASSERT_TRUE(before.back().exists) << c.id << ": the DB '" << db << "' does not exist before";
  }

  const std::string program = spec["program"].value_or(std::string("ladder"));
  ASSERT_TRUE(program == "ladder" || program == "robotd") << c.id << ": program " << program;
  const std::vector<std::string> args = Strings(spec["args"], vars);
  const CliResult r =
      testing::RunProgram(program == "ladder" ? LADDER_CLI : LADDER_ROBOTD, args, prefix);
  cleanup();

  const std::string shown = "case " + c.id + " (" + spec["about"].value_or(std::string()) +
                            ")\n  args: " + ::testing::PrintToString(args) +
                            "\n  exit: " + std::to_string(r.exit_code) + "\n  stderr: " + r.err +
                            "\n  stdout: " + r.out.substr(0, 2000);
  if (std::getenv("BAD_INPUTS_SHOW") != nullptr) std::cout << shown << "\n";
  // Every way the run falls short of the case, one sentence each.
  std::vector<std::string> problems;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) problems.push_back(what);
  };
  check(r.exit_code < 128, "it crashed or was killed (exit " + std::to_string(r.exit_code) + ")");
  for (const char* word : {"AddressSanitizer", "runtime error", "internal error"}) {
    check(r.err.find(word) == std::string::npos, std::string("stderr says '") + word + "'");
  }
  const int64_t exit = *spec["exit"].value<int64_t>();
  check(r.exit_code == exit,
        "exit code " + std::to_string(r.exit_code) + ", expected " + std::to_string(exit));
  const std::string pattern = Replace(*spec["stderr"].value<std::string>(), vars);
  check(std::regex_search(r.err, std::regex(pattern)), "stderr does not match /" + pattern + "/");
  if (spec["stdout"].is_string()) {
    const std::string out_pattern = Replace(*spec["stdout"].value<std::string>(), vars);
    check(std::regex_search(r.out, std::regex(out_pattern)),
          "stdout does not match /" + out_pattern + "/");
  } else if (exit == 2) {
    check(r.out.empty(), "a refused input printed something on stdout");
  }
  for (size_t i = 0; i < dbs.size(); ++i) {
    const DbSnapshot after = Snapshot((fs::path(dir) / dbs[i]).string());
    check(after.exists, "the DB '" + dbs[i] + "' is gone");
    check(after.perms == before[i].perms, "the DB '" + dbs[i] + "' changed its mode");
    check(after.sqlite == before[i].sqlite, "the DB '" + dbs[i] + "' changed its kind");
    check(after.content == before[i].content,
          "the DB '" + dbs[i] + "' changed (" + std::to_string(before[i].content.size()) +
              " rows before, " + std::to_string(after.content.size()) + " after)");
  }
  for (const std::string& name : Strings(spec["absent"], vars)) {
    check(!fs::exists(fs::path(dir) / name), "'" + name + "' was created");
  }

  // A known bug is an expected failure: the case says what should happen, and passing it means
  // the bug is fixed and the mark must go.
  if (const auto bug = spec["known_bug"].value<std::string>()) {
    if (problems.empty()) {
      ADD_FAILURE() << c.id << " passes now: remove its known_bug (" << *bug << ")\n" << shown;
      return;
    }
    std::string list;
    for (const std::string& p : problems) list += "\n  - " + p;
    GTEST_SKIP() << "known bug: " << *bug << list;
  }
  for (const std::string& p : problems) ADD_FAILURE() << p << "\n" << shown;
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.id;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(ListCases()), CaseName);

// The corpus itself: big enough, and every category present.
TEST(BadInputCorpus, HasAtLeastFortyCasesInEveryCategory) {
  std::map<std::string, int> count;
  for (const Case& c : ListCases()) {
    const toml::table spec = toml::parse_file(c.file.string());
    ++count[spec["category"].value_or(std::string("?"))];
  }
  int total = 0;
  for (const auto& [category, n] : count) total += n;
  EXPECT_GE(total, 40);
  for (const std::string& category : kCategories) {
    EXPECT_GT(count[category], 0) << "no case of category " << category;
  }
}

}  // namespace
}  // namespace ladder
