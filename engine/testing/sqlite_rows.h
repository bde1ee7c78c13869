// Test support: read a results DB directly with SQLite (read-only), one string per row.
#ifndef LADDER_TESTING_SQLITE_ROWS_H_
#define LADDER_TESTING_SQLITE_ROWS_H_

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

namespace ladder::testing {

/// Steps the prepared statement `s` to its end and finalizes it: each row as its columns joined
/// by '|' (NULL as "NULL").
inline std::vector<std::string> StepRows(sqlite3_stmt* s) {
  std::vector<std::string> rows;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      const unsigned char* v = sqlite3_column_text(s, c);
      row += (c ? "|" : "") + std::string(v ? reinterpret_cast<const char*>(v) : "NULL");
    }
    rows.push_back(row);
  }
  sqlite3_finalize(s);
  return rows;
}

/// The rows of `sql` on `db`, as StepRows gives them. Waits for a lock as `ladder query` does (up
/// to 5 s) rather than failing at once.
inline std::vector<std::string> QueryRows(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK) << db;
  sqlite3_busy_timeout(h, 5000);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  std::vector<std::string> rows = StepRows(s);
  sqlite3_close(h);
  return rows;
}

}  // namespace ladder::testing

#endif  // LADDER_TESTING_SQLITE_ROWS_H_
