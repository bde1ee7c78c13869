// The paper's own case, bit for bit: configs/paper.toml run by the real CLI must give exactly the
// rows it gave when this digest was taken. Every generalisation of the engine keeps this test
// green; a change that moves one bit of one number of one row (or of a recorded trajectory, or of
// the sampled optimal motion) fails it. Update the digest only for a change that is meant to alter
// the paper's results, and say so in the commit and in docs/model.md.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "sha256.h"

namespace ladder {
namespace {

namespace fs = std::filesystem;

// Every column of every row of `sql`, typed: reals as their IEEE-754 bits, integers and text as
// they are, NULL as its own marker. Rows and columns are separated so no two tables hash alike.
std::string Serialize(sqlite3* db, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      switch (sqlite3_column_type(s, c)) {
        case SQLITE_NULL:
          out += "N";
          break;
        case SQLITE_INTEGER:
          out += "I" + std::to_string(sqlite3_column_int64(s, c));
          break;
        case SQLITE_FLOAT: {
          const auto bits = std::bit_cast<uint64_t>(sqlite3_column_double(s, c));
          out += "F" + std::to_string(bits);
          break;
        }
        default: {
          const unsigned char* t = sqlite3_column_text(s, c);
          out += "T" + std::to_string(sqlite3_column_bytes(s, c)) + ":" +
                 reinterpret_cast<const char*>(t);
        }
      }
      out += '\x1f';
    }
    out += '\x1e';
  }
  sqlite3_finalize(s);
  return out;
}

TEST(PaperDigest, ThePaperConfigGivesTheSameRowsBitForBit) {
  const fs::path dir = testing::ScratchDir(::testing::TempDir(), "ladder-paper-digest");
  const std::string db = (dir / "paper.db").string();
  fs::remove(db);
  const testing::CliResult r = testing::RunProgram(
      LADDER_CLI, {"run", std::string(LADDER_SOURCE_DIR) + "/configs/paper.toml", "--db", db,
                   "--quiet", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  // params_json is left out on purpose: it lists every resolved config key, so it grows when the
  // engine gains a key; the point itself is point_key, and the results are the other columns.
  const std::string runs = Serialize(
      h,
      "SELECT point_index, point_key, controller, world, solver, L, alpha_deg, beta_deg, status, "
      "steps, reached, optimal_time, ratio, max_sigma, mean_sigma, path_length_a, path_length_b, "
      "error FROM runs ORDER BY point_index");
  const std::string trajectories = Serialize(
      h,
      "SELECT r.point_index, t.t, t.ax, t.ay, t.bx, t.by, t.eax, t.eay, t.ebx, t.eby, t.sigma_a, "
      "t.sigma_b FROM trajectories t JOIN runs r ON r.id = t.run_id ORDER BY r.point_index, t.t");
  const std::string optimal = Serialize(
      h,
      "SELECT r.point_index, o.t, o.ax, o.ay, o.bx, o.by FROM optimal_trajectories o JOIN runs r "
      "ON r.id = o.run_id ORDER BY r.point_index, o.t");
  sqlite3_close(h);
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\x1e'), 10080);
  EXPECT_EQ(Sha256Hex(runs), "921e9ec4592b008fc0cc3232498674d08c72016ffd2bc7f25bbebb645b89691b")
      << "the paper's rows changed";
  EXPECT_EQ(Sha256Hex(trajectories),
            "54c18b8a2f6f4f79364472f1eac8d04920a2161aaad0ead634985bc43e0092b7")
      << "the paper's recorded trajectories changed";
  EXPECT_EQ(Sha256Hex(optimal), "ebedc7f0d1ea0bd494c53ee70ee4a1e8356c6ef177338c85f53020eb8bce1ac4")
      << "the paper's sampled optimal motions changed";
}

}  // namespace
}  // namespace ladder
