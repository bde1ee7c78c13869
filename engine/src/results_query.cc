#include "results_query.h"

#include <sqlite3.h>

#include <filesystem>
#include <system_error>

#include "error.h"
#include "results_store.h"
#include "text.h"

namespace ladder {

const char* const kExperimentSummarySql =
    "SELECT e.id, e.name, e.created_at, e.status, e.threads, count(r.id) AS runs, "
    "coalesce(sum(r.reached), 0) AS reached, coalesce(sum(r.status = 'error'), 0) AS errors "
    "FROM experiments e LEFT JOIN runs r ON r.experiment_id = e.id GROUP BY e.id ORDER BY e.id";

QueryResult QueryResultsDb(const std::string& db, const std::string& sql) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db, ec)) {
    throw InputError("results DB '" + db + "' does not exist; check the path");
  }
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string why = h ? sqlite3_errmsg(h) : "out of memory";
    sqlite3_close(h);
    throw InputError("cannot open the results DB '" + db + "': " + why);
  }
  sqlite3_busy_timeout(h, 5000);
  struct Closer {
    sqlite3* h;
    ~Closer() { sqlite3_close(h); }
  } closer{h};
  // Like run and merge: a DB of a newer schema may mean other things by the same columns.
  RefuseNewerSchema(h, db, "");
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &stmt, &tail) != SQLITE_OK) {
    throw InputError("query on '" + db + "' refused: " + sqlite3_errmsg(h));
  }
  struct Finalizer {
    sqlite3_stmt* s;
    ~Finalizer() { sqlite3_finalize(s); }
  } finalizer{stmt};
  if (stmt == nullptr) throw InputError("the query is empty; give one SQL statement");
  if (!Trim(tail).empty() && Trim(tail) != ";") {
    throw InputError("give one SQL statement at a time; this query continues with '" +
                     std::string(Trim(tail)).substr(0, 40) + "'");
  }
  if (!sqlite3_stmt_readonly(stmt)) {
    throw InputError(
        "'ladder query' opens the DB read-only and this statement would change it; "
        "the DB is untouched (use the sqlite3 shell to edit a DB)");
  }
  QueryResult result;
  for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
    result.columns.emplace_back(sqlite3_column_name(stmt, c));
  }
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    std::vector<nlohmann::ordered_json> row;
    for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
      switch (sqlite3_column_type(stmt, c)) {
        case SQLITE_INTEGER:
          row.emplace_back(static_cast<int64_t>(sqlite3_column_int64(stmt, c)));
          break;
        case SQLITE_FLOAT:
          row.emplace_back(sqlite3_column_double(stmt, c));
          break;
        case SQLITE_NULL:
          row.emplace_back(nullptr);
          break;
        default:
          row.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, c)),
                                       static_cast<size_t>(sqlite3_column_bytes(stmt, c))));
      }
    }
    result.rows.push_back(std::move(row));
  }
  if (rc != SQLITE_DONE) {
    throw InputError("query on '" + db + "' failed: " + sqlite3_errmsg(h) +
                     " (is it a results DB written by ladder?)");
  }
  return result;
}

}  // namespace ladder
