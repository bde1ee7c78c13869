#include "results_query.h"

#include <sqlite3.h>

#include <cctype>
#include <string_view>
#include <system_error>

#include "error.h"
#include "results_store.h"
#include "text.h"

namespace ladder {
namespace {

// The statement of one query, finalized whatever happens (the connection is the reader's).
struct Handles {
  sqlite3* db = nullptr;
  sqlite3_stmt* stmt = nullptr;
  Handles() = default;
  Handles(const Handles&) = delete;
  Handles& operator=(const Handles&) = delete;
  ~Handles() { sqlite3_finalize(stmt); }
};

// The id `:experiment` stands for: the one asked for (checked to be stored), or the newest.
int64_t ExperimentToBind(sqlite3* h, const std::string& db, int64_t asked) {
  sqlite3_stmt* s = nullptr;
  int64_t found = 0;
  if (sqlite3_prepare_v2(h,
                         asked > 0 ? "SELECT id FROM experiments WHERE id = ?1"
                                   : "SELECT max(id) FROM experiments",
                         -1, &s, nullptr) == SQLITE_OK) {
    sqlite3_bind_int64(s, 1, asked);
    if (sqlite3_step(s) == SQLITE_ROW) found = sqlite3_column_int64(s, 0);
  }
  sqlite3_finalize(s);
  if (found > 0) return found;
  if (asked > 0) {
    throw InputError("the results DB '" + db + "' has no experiment " + std::to_string(asked) +
                     "; see them with: ladder query " + db);
  }
  throw InputError("the query uses :experiment but the results DB '" + db +
                   "' holds no experiment; run a sweep into it first");
}

// A pragma that names a setting and gives it no value (`PRAGMA journal_mode`,
// `PRAGMA main.page_size`) reads it. SQLite marks some of them as statements that may write,
// since the same pragma with a value sets it; on a connection opened read-only they cannot.
bool IsPragmaRead(const std::string& sql) {
  size_t i = 0;
  auto spaces = [&] {
    const size_t from = i;
    while (i < sql.size() && std::isspace(static_cast<unsigned char>(sql[i]))) ++i;
    return i > from;
  };
  auto identifier = [&] {
    const size_t from = i;
    while (i < sql.size() && (sql[i] == '_' || std::isalnum(static_cast<unsigned char>(sql[i])))) {
      ++i;
    }
    return i > from && std::isdigit(static_cast<unsigned char>(sql[from])) == 0;
  };
  spaces();
  constexpr std::string_view kPragma = "pragma";
  if (sql.size() - i < kPragma.size()) return false;
  for (const char c : kPragma) {
    if (std::tolower(static_cast<unsigned char>(sql[i++])) != c) return false;
  }
  if (!spaces() || !identifier()) return false;  // the setting, or its schema
  spaces();
  if (i < sql.size() && sql[i] == '.') {
    ++i;
    spaces();
    if (!identifier()) return false;
    spaces();
  }
  if (i < sql.size() && sql[i] == ';') ++i;
  spaces();
  return i == sql.size();
}

}  // namespace

std::string QueryCellText(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  return v.dump();
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

const char* const kExperimentSummarySql =
    "SELECT e.id, e.name, e.created_at, e.status, e.threads, count(r.id) AS runs, "
    "coalesce(sum(r.reached), 0) AS reached, coalesce(sum(r.status = 'error'), 0) AS errors "
    "FROM experiments e LEFT JOIN runs r ON r.experiment_id = e.id GROUP BY e.id ORDER BY e.id";

void StreamResultsQuery(const std::string& db, const std::string& sql,
                        const QueryBindings& bindings, const QueryColumnsSink& columns,
                        const QueryRowSink& row) {
  // The one reader's open: a missing, foreign, damaged or newer DB is refused before any row is
  // read or the statement is even prepared.
  const ResultsDbReader reader(db);
  Handles h;
  h.db = reader.handle();
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(h.db, sql.c_str(), -1, &h.stmt, &tail) != SQLITE_OK) {
    throw InputError("query on '" + db + "' refused: " + sqlite3_errmsg(h.db));
  }
  if (h.stmt == nullptr) throw InputError("the query is empty; give one SQL statement");
  if (!Trim(tail).empty() && Trim(tail) != ";") {
    throw InputError("give one SQL statement at a time; this query continues with '" +
                     std::string(Trim(tail)).substr(0, 40) + "'");
  }
  if (!sqlite3_stmt_readonly(h.stmt) && !IsPragmaRead(sql)) {
    throw InputError(
        "'ladder query' opens the DB read-only and this statement would change it; "
        "the DB is untouched (use the sqlite3 shell to edit a DB)");
  }
  int uses_experiment = 0;
  for (int i = 1; i <= sqlite3_bind_parameter_count(h.stmt); ++i) {
    const char* name = sqlite3_bind_parameter_name(h.stmt, i);
    if (name != nullptr && std::string(name) == ":experiment") {
      uses_experiment = i;
      continue;
    }
    throw InputError("the query has the parameter '" + std::string(name ? name : "?") +
                     "', which is never bound; the only parameter is :experiment (the newest "
                     "experiment, or --experiment ID)");
  }
  if (uses_experiment > 0) {
    sqlite3_bind_int64(h.stmt, uses_experiment, ExperimentToBind(h.db, db, bindings.experiment_id));
  } else if (bindings.experiment_id > 0) {
    throw InputError("--experiment " + std::to_string(bindings.experiment_id) +
                     " is given but the query does not use :experiment; write e.g. "
                     "WHERE experiment_id = :experiment");
  }
  const int n = sqlite3_column_count(h.stmt);
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(n));
  for (int c = 0; c < n; ++c) names.emplace_back(sqlite3_column_name(h.stmt, c));
  columns(names);
  // One row, reused: its cells are overwritten in place at each step.
  std::vector<nlohmann::ordered_json> cells(static_cast<size_t>(n));
  int rc;
  while ((rc = sqlite3_step(h.stmt)) == SQLITE_ROW) {
    for (int c = 0; c < n; ++c) {
      nlohmann::ordered_json& cell = cells[static_cast<size_t>(c)];
      switch (sqlite3_column_type(h.stmt, c)) {
        case SQLITE_INTEGER:
          cell = static_cast<int64_t>(sqlite3_column_int64(h.stmt, c));
          break;
        case SQLITE_FLOAT:
          cell = sqlite3_column_double(h.stmt, c);
          break;
        case SQLITE_NULL:
          cell = nullptr;
          break;
        default: {
          const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(h.stmt, c));
          cell =
              std::string(text ? text : "", static_cast<size_t>(sqlite3_column_bytes(h.stmt, c)));
        }
      }
    }
    if (!row(cells)) return;
  }
  if (rc != SQLITE_DONE) {
    throw InputError("query on '" + db + "' failed: " + sqlite3_errmsg(h.db) +
                     " (is it a results DB written by ladder?)");
  }
}

QueryResult QueryResultsDb(const std::string& db, const std::string& sql) {
  QueryResult result;
  StreamResultsQuery(
      db, sql, QueryBindings{},
      [&](const std::vector<std::string>& columns) { result.columns = columns; },
      [&](const std::vector<nlohmann::ordered_json>& row) {
        result.rows.push_back(row);
        return true;
      });
  return result;
}

}  // namespace ladder
