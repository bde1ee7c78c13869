// Read-only SQL over a results DB, for `ladder query`.
#ifndef LADDER_ENGINE_RESULTS_QUERY_H_
#define LADDER_ENGINE_RESULTS_QUERY_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ladder {

/// Columns and rows of one query; each cell is a JSON null, integer, number or string.
struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::ordered_json>> rows;
};

/// The query `ladder query DB` runs when no SQL is given: one line per experiment.
extern const char* const kExperimentSummarySql;

/// Opens `db` read-only and runs one statement. @throws InputError if the file does not exist or
/// is not SQLite, its schema is newer than this engine's (RefuseNewerSchema), the SQL is malformed
/// (SQLite's message), holds more than one statement, or would write (the DB is never changed).
QueryResult QueryResultsDb(const std::string& db, const std::string& sql);

}  // namespace ladder

#endif  // LADDER_ENGINE_RESULTS_QUERY_H_
