// Read-only SQL over a results DB, for `ladder query` and the reports.
#ifndef LADDER_ENGINE_RESULTS_QUERY_H_
#define LADDER_ENGINE_RESULTS_QUERY_H_

#include <cstdint>
#include <functional>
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

/// A cell of a query's row as text: "" for NULL, a float in its shortest exact form, a text as
/// it is (what `ladder query --format csv` and a report's data files write).
std::string QueryCellText(const nlohmann::ordered_json& value);

/// A field of a CSV row (RFC 4180): quoted, its quotes doubled, where it holds a comma, a quote
/// or a line break.
std::string CsvField(const std::string& text);

/// What a query's parameters are bound to. `:experiment` is the only parameter: the id of the
/// experiment asked for, or of the newest in the DB when `experiment_id` is 0.
struct QueryBindings {
  int64_t experiment_id = 0;
};

/// Receives the column names once, before any row.
using QueryColumnsSink = std::function<void(const std::vector<std::string>&)>;
/// Receives one row (valid only during the call); returns false to stop the query there.
using QueryRowSink = std::function<bool(const std::vector<nlohmann::ordered_json>&)>;

/// Opens `db` read-only, checks it (VerifyResultsDb), runs one statement and hands its rows to
/// `row` one at a time as SQLite steps to them, so memory stays bounded whatever the number of
/// rows. @throws InputError if the file does not exist, is not a regular file or not SQLite, is
/// damaged, its schema is newer than this engine's (RefuseNewerSchema), the SQL is malformed
/// (SQLite's message), holds more than one statement, would write (the DB is never changed), or
/// uses a parameter other than `:experiment`, or `:experiment` on a DB without that experiment
/// (or without any), or `bindings` asks for an experiment the SQL does not use.
void StreamResultsQuery(const std::string& db, const std::string& sql,
                        const QueryBindings& bindings, const QueryColumnsSink& columns,
                        const QueryRowSink& row);

/// StreamResultsQuery with every row collected (`:experiment` is the newest experiment).
QueryResult QueryResultsDb(const std::string& db, const std::string& sql);

}  // namespace ladder

#endif  // LADDER_ENGINE_RESULTS_QUERY_H_
