// The ten claims of the paper (sections 5.2-5.3), each evaluated from the runs of one experiment
// of a results DB (docs/results-db.md) as holds / does not hold / no data, with the numbers that
// decide it. The claims, numbered 1 to 10, and their decision rules are documented at the top of
// claims.cc; the report's claims table is described in docs/reports.md.
#ifndef LADDER_REPORTS_CLAIMS_H_
#define LADDER_REPORTS_CLAIMS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace ladder::reports {

enum class Verdict { kHolds, kDoesNotHold, kNoData };

/// "holds", "does not hold", "no data".
const char* VerdictName(Verdict v);

struct ClaimResult {
  int number = 0;         ///< 1..10 as numbered at the top of claims.cc
  std::string statement;  ///< the claim, short, plain ASCII
  Verdict verdict = Verdict::kNoData;
  std::string evidence;  ///< the deciding numbers and the rule; for no data, which runs are missing
  std::string figure;    ///< id of the report figure to look at
};

/// Evaluates the ten claims (in order 1..10) from the runs of experiment `experiment_id` of the
/// results DB at `db_path`, opened read-only. Only runs in the claims' setting count: world
/// ideal_spring with k = 10 and normalize_by_length = true, instance ladder_length 100,
/// robot_radius 10, max_speed 1, the symmetric family with 0 < alpha <= 90, status reached or
/// timeout. An unknown experiment, or one without the runs a claim needs, gives kNoData saying
/// which runs are missing.
/// @throws std::runtime_error (ladder::RuntimeFailure) if the DB cannot be opened or read; the
/// message names the file.
std::vector<ClaimResult> EvaluateClaims(const std::string& db_path, int64_t experiment_id);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_CLAIMS_H_
