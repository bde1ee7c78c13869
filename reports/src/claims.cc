// The ten claims of the paper (sections 5.2-5.3), numbered 1 to 10 as in THE RULES below,
// evaluated from a results DB (docs/reports.md, "The claims table"). Every verdict comes from SQL
// over the runs of one experiment; nothing is hard-coded.
//
// THE SETTING. A run counts only if all of these hold (json_extract on params_json, which holds
// every resolved setting; a key that is missing means "not in the setting"):
//   world = 'ideal_spring', world.k = 10, world.normalize_by_length = true (the strain form),
//   instance.ladder_length = 100, instance.robot_radius = 10, instance.max_speed = 1,
//   status 'reached' or 'timeout' (never 'error'), 0 < alpha_deg <= 90 and beta_deg = 180 - alpha
//   (the symmetric family). Numbers compare with a tolerance of 1e-9 (1e-6 for beta).
// N is the run's time steps * run.dt (run.dt missing: 1), i.e. the paper's number of steps N when
// dt = 1. T* is the reference solver's optimal time; "ratio" is the DB's ratio = N / T* (NULL when
// the solver gave no T*; those runs are left out of the ratio rules and counted in the evidence).
// "ALG1 s = 3" is controller 'alg1' with s = 3; "ALG2" is controller 'alg2' with s = 3 (the paper
// uses s = 3 throughout section 5.3) and the given c. Several runs of the same controller, s, c,
// L and alpha (a sweep over a parameter outside the setting, e.g. run.tolerance) are averaged.
// A claim made of several parts is "does not hold" if any part fails on data, else "no data" if
// any part lacks its runs (the evidence says which), else "holds".
//
// THE RULES.
//  1. Speed limit: for every run, N - (L - eps) >= 0 with eps = run.tolerance (missing: the
//     engine's default 0.5); v = 1, so B cannot cover L - eps in fewer steps. Evidence: the minimum
//     of N - (L - eps) over all runs and where it occurs.
//  2. ALG1 insensitive to s, s = 3 good (L = 200, all alphas, all s of the sweep):
//     (a) per alpha with >= 2 values of s, spread = (max_s N - min_s N) / min_s N; holds if the
//         median spread over the alphas is <= 10 % (for most alphas s changes N by 10 % at most);
//     (b) s = 3 is within 5 % of the best s (N(3) <= 1.05 min_s N) at >= 80 % of the alphas.
//  3. ALG1 s = 3, L = 200: (a) ratio <= 1.1 at every alpha >= 20 ("sufficiently good": within
//     10 % of optimal); (b) N <= L at every alpha >= 65 (the lower bound N = L; N is at least
//     L - eps, so with integer steps N <= L means N = L). Evidence: the worst ratio, the alphas
//     breaking each part, the worst N.
//  4. ALG1 s = 3, L = 200, on the ratio N / T* (the optimal time itself grows as alpha -> 0):
//     (a) noticeably worse for alpha <= 10: the smallest ratio over alpha <= 10 is larger than the
//         largest over alpha >= 20 (every small alpha is worse than every alpha >= 20);
//     (b) degrades as alpha -> 0: walking alpha up over (0, 10], the ratio rises ("inversion") at
//         no more than max(1, pairs / 10) of the consecutive pairs;
//     (c) rapidly: the mean slope per degree from the largest alpha <= 10 down to the smallest
//         alpha exceeds the slope from the smallest alpha >= 20 down to the largest alpha <= 10.
//  5. ALG2 c = 0.5 best for alpha < 20 (L = 200): the c values tried are those of ALG2 s = 3 plus
//     c = 0 = ALG1 s = 3 (Fig. 11 draws ALG1 as c = 0). Per alpha < 20 with c = 0.5 and at least
//     one other c, c = 0.5 is best if its N is the smallest (ties count as best); holds if best at
//     >= 75 % of those alphas.
//  6. ALG1 beats ALG2 c > 0: pairs (L, alpha, c) of ALG1 s = 3 and ALG2 s = 3 with c > 0 at the
//     same L and alpha; "better" means strictly fewer steps. Two groups: (A) L = 200, alpha >= 20;
//     (B) L >= 400, every alpha (Fig. 14: "in general"). Holds if ALG1 is better in >= 75 % of the
//     pairs of each group. Evidence: better / tie / worse counts per group and per L.
//  7. Larger c increases N, as the paper states it: beyond the best c. Claim 5 makes c = 0.5 the
//     best of the c tried, so below it larger c lowers N by that claim itself; judging claim 7 over
//     every c would make 5 and 7 contradict each other by construction. Per (L, alpha) with ALG2
//     s = 3 at >= 3 values of c >= 0.5, the Spearman rank correlation of c and N (average ranks
//     for ties); groups with constant N have no correlation and are left out (counted). Holds if
//     the mean correlation is > 0. The same numbers over c <= 0.5 are shown beside it, not judged.
//  8. L = 200, alpha = 1: N(ALG2 c = 0.5) <= 0.75 N(ALG1 s = 3) ("much less time": at least 25 %
//     less).
//  9. Figs. 15-16, (L, alpha) = (200, 1) and (400, 45), ALG2 c = 0.5 vs ALG1 s = 3: max over t and
//     both robots of sigma, from the recorded trajectories when both runs have one, else from
//     runs.max_sigma (said so); holds if ALG2's max is strictly smaller in both cases. The mean
//     sigma is reported beside it.
// 10. ||x_R(t)|| <= 10: max over all runs of runs.max_sigma <= 10 % (sigma = 100 |x_R| / l with
//     l = 100, so sigma in percent equals |x_R|). Evidence: the maximum and where.
#include "claims.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "error.h"
#include "results_store.h"

namespace ladder::reports {
namespace {

constexpr double kEps = 1e-9;
constexpr double kMaxMedianSpread = 0.10;  // claim 2a
constexpr double kWithinBest = 0.05;       // claim 2b
constexpr double kMinFractionS3 = 0.80;    // claim 2b
constexpr double kGoodRatio = 1.10;        // claim 3a
constexpr double kMostFraction = 0.75;     // claims 5, 6
constexpr double kBestC = 0.5;             // claims 5 and 7: the paper's best c
constexpr double kMuchLessFactor = 0.75;   // claim 8
constexpr double kMaxSigmaPercent = 10.0;  // claim 10

// ---------------------------------------------------------------------------------------------
// Read-only access.

struct Value {
  bool null = true;
  double num = 0.0;
  std::string text;
};
using Row = std::vector<Value>;

class ReadOnlyDb {
 public:
  // The one reader's open (engine/src/results_store.h): a missing, foreign, damaged or newer DB
  // is refused as bad input, as by every other command.
  explicit ReadOnlyDb(const std::string& path)
      : reader_(path), path_(path), db_(reader_.handle()) {}
  ReadOnlyDb(const ReadOnlyDb&) = delete;
  ReadOnlyDb& operator=(const ReadOnlyDb&) = delete;

  /// Runs `sql`, binding ?1 to `experiment_id` if the statement has a parameter.
  std::vector<Row> Query(const std::string& sql, int64_t experiment_id) {
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr);
    if (rc != SQLITE_OK) Fail(rc);
    if (sqlite3_bind_parameter_count(stmt) > 0) sqlite3_bind_int64(stmt, 1, experiment_id);
    std::vector<Row> rows;
    while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
      Row row(static_cast<size_t>(sqlite3_column_count(stmt)));
      for (int i = 0; i < sqlite3_column_count(stmt); ++i) {
        Value& v = row[static_cast<size_t>(i)];
        const int type = sqlite3_column_type(stmt, i);
        if (type == SQLITE_NULL) continue;
        v.null = false;
        v.num = sqlite3_column_double(stmt, i);
        const unsigned char* text = sqlite3_column_text(stmt, i);
        if (text) v.text = reinterpret_cast<const char*>(text);
      }
      rows.push_back(std::move(row));
    }
    if (rc != SQLITE_DONE) {
      sqlite3_finalize(stmt);
      Fail(rc);
    }
    sqlite3_finalize(stmt);
    return rows;
  }

 private:
  [[noreturn]] void Fail(int rc) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    throw RuntimeFailure("claims: cannot read the results DB '" + path_ + "': " + why);
  }
  ResultsDbReader reader_;
  std::string path_;
  sqlite3* db_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// The setting, as SQL.

struct Condition {
  const char* broken;  // how a run outside the setting fails it
  const char* sql;
};

constexpr Condition kSetting[] = {
    {"world other than ideal_spring", "r.world = 'ideal_spring'"},
    {"world.k != 10", "abs(json_extract(r.params_json, '$.world.k') - 10) < 1e-9"},
    {"world.normalize_by_length not true",
     "json_extract(r.params_json, '$.world.normalize_by_length') = 1"},
    {"instance.ladder_length != 100",
     "abs(json_extract(r.params_json, '$.instance.ladder_length') - 100) < 1e-9"},
    {"instance.robot_radius != 10",
     "abs(json_extract(r.params_json, '$.instance.robot_radius') - 10) < 1e-9"},
    {"instance.max_speed != 1",
     "abs(json_extract(r.params_json, '$.instance.max_speed') - 1) < 1e-9"},
    {"status error", "r.status IN ('reached', 'timeout')"},
    {"alpha_deg outside (0, 90]", "r.alpha_deg > 0 AND r.alpha_deg <= 90 + 1e-9"},
    {"beta_deg != 180 - alpha_deg (not the symmetric family)",
     "abs(r.alpha_deg + r.beta_deg - 180) < 1e-6"},
};

std::string SettingWhere() {
  std::string where = "r.experiment_id = ?1";
  for (const Condition& c : kSetting) where += " AND (" + std::string(c.sql) + ")";
  return where;
}

/// `WITH setting AS (...)[, more] query`: the experiment's runs in the claims' setting, with s, c,
/// tol and N, then the optional further common table expressions `more`.
std::string With(const std::string& query, const std::string& more = "") {
  return "WITH setting AS (SELECT r.id, r.controller, r.L, r.alpha_deg, r.status, r.steps, "
         "r.ratio, r.optimal_time, r.max_sigma, r.mean_sigma, "
         "json_extract(r.params_json, '$.controller.s') AS s, "
         "json_extract(r.params_json, '$.controller.c') AS c, "
         "coalesce(json_extract(r.params_json, '$.run.tolerance'), 0.5) AS tol, "
         "r.steps * coalesce(json_extract(r.params_json, '$.run.dt'), 1.0) AS N "
         "FROM runs r WHERE " +
         SettingWhere() + ")" + (more.empty() ? "" : ", " + more) + " " + query;
}

const char* const kAlg1S3 = "controller = 'alg1' AND abs(s - 3) < 1e-9";
const char* const kAlg2S3 = "controller = 'alg2' AND abs(s - 3) < 1e-9";
const char* const kL200 = "abs(L - 200) < 1e-9";

// ---------------------------------------------------------------------------------------------
// Text.

std::string Num(double v) {
  char buffer[64];
  if (std::isfinite(v) && std::fabs(v - std::round(v)) < 1e-9 && std::fabs(v) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.4g", v);
  }
  return buffer;
}

std::string Pct(double fraction) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g %%", 100.0 * fraction);
  return buffer;
}

std::string Count(size_t part, size_t whole) {
  return std::to_string(part) + " of " + std::to_string(whole) + " (" +
         Pct(whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0) + ")";
}

/// "1-3, 7, 9.5": sorted values, runs of consecutive integers joined.
std::string Ranges(std::vector<double> values, size_t max_items = 12) {
  std::sort(values.begin(), values.end());
  std::string out;
  size_t items = 0;
  for (size_t i = 0; i < values.size();) {
    size_t j = i;
    while (j + 1 < values.size() && std::fabs(values[j + 1] - values[j] - 1.0) < kEps &&
           std::fabs(values[j] - std::round(values[j])) < kEps) {
      ++j;
    }
    if (items == max_items) {
      out += ", ...";
      break;
    }
    if (!out.empty()) out += ", ";
    out += Num(values[i]);
    if (j > i) out += "-" + Num(values[j]);
    ++items;
    i = j + 1;
  }
  return out;
}

std::string Controller(const Row& row, size_t controller, size_t s, size_t c) {
  const std::string name = row[controller].text;
  std::string out = name == "alg1" ? "ALG1" : name == "alg2" ? "ALG2" : name;
  if (!row[s].null) out += " s = " + Num(row[s].num);
  if (name != "alg1" && !row[c].null) out += " c = " + Num(row[c].num);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Parts of a verdict.

struct Part {
  Verdict verdict;
  std::string text;
};

Part Holds(bool ok, std::string text) {
  return {ok ? Verdict::kHolds : Verdict::kDoesNotHold, std::move(text)};
}

struct Context {
  ReadOnlyDb& db;
  int64_t experiment;
  int64_t setting_runs = 0;
  std::string empty_note;  // why the setting is empty, or ""

  std::vector<Row> Query(const std::string& query) { return db.Query(With(query), experiment); }

  Part Missing(const std::string& what) const {
    std::string text = "no data: " + what;
    if (setting_runs == 0) {
      text += " (" + empty_note + ")";
    } else {
      text += " among the " + std::to_string(setting_runs) + " runs of experiment " +
              std::to_string(experiment) + " in the claims' setting";
    }
    return {Verdict::kNoData, text};
  }
};

ClaimResult Make(int number, const char* statement, const char* figure,
                 const std::vector<Part>& parts) {
  ClaimResult r;
  r.number = number;
  r.statement = statement;
  r.figure = figure;
  bool fails = false, missing = false;
  for (const Part& p : parts) {
    fails = fails || p.verdict == Verdict::kDoesNotHold;
    missing = missing || p.verdict == Verdict::kNoData;
    if (!r.evidence.empty()) r.evidence += "; ";
    r.evidence += p.text;
  }
  r.verdict = fails ? Verdict::kDoesNotHold : missing ? Verdict::kNoData : Verdict::kHolds;
  if (!r.evidence.empty()) r.evidence += ".";
  return r;
}

const char* const kStatements[] = {
    "N >= L - eps for every run (speed limit v = 1)",
    "ALG1 is not very sensitive to s; s = 3 works well for most cases (L = 200)",
    "ALG1 is sufficiently good for alpha >= 20 deg and always achieves the lower bound N = L for "
    "alpha >= 65 deg (L = 200)",
    "ALG1 is noticeably worse for alpha <= 10 deg and degrades rapidly as alpha -> 0 (L = 200)",
    "ALG2 with c = 0.5 is the best of the c values tried for alpha < 20 deg (L = 200)",
    "ALG1 (c = 0) beats ALG2 with c > 0 for alpha >= 20 deg (L = 200), and in general for "
    "L >= 400",
    "Larger c tends to increase N (ALG2)",
    "ALG2's motion at alpha = 1 deg, L = 200 takes much less time than ALG1's",
    "ALG2 (c = 0.5) has smaller sigma than ALG1 (s = 3) in both cases of Figs. 15-16 (L = 200, "
    "alpha = 1 deg; L = 400, alpha = 45 deg)",
    "||x_R(t)|| <= 10 throughout, with k = 10 (max sigma <= 10 %)",
};
// The figure of the paper spec that draws each claim's data.
const char* const kFigures[] = {"n-minus-l",  "fig09-L200", "fig09-L200",  "fig09-L200",
                                "fig11-L200", "fig11-L200", "n-against-c", "fig13",
                                "fig15",      "max-sigma"};

ClaimResult MakeClaim(int number, const std::vector<Part>& parts) {
  return Make(number, kStatements[number - 1], kFigures[number - 1], parts);
}

// ---------------------------------------------------------------------------------------------
// The claims.

ClaimResult Claim1(Context& ctx) {
  const auto rows = ctx.Query(
      "SELECT count(*), min(N - (L - tol)), controller, s, c, L, alpha_deg, N, tol, "
      "sum(N - (L - tol) < -1e-9) FROM setting");
  const Row& r = rows.at(0);
  if (r[0].num == 0) return MakeClaim(1, {ctx.Missing("no runs")});
  const bool ok = r[1].num >= -kEps;
  std::string text = "min over " + Num(r[0].num) + " runs of N - (L - eps) = " + Num(r[1].num) +
                     " at " + Controller(r, 2, 3, 4) + ", L = " + Num(r[5].num) +
                     ", alpha = " + Num(r[6].num) + " (N = " + Num(r[7].num) +
                     ", eps = " + Num(r[8].num) + "); rule: >= 0 for every run";
  if (!ok) text += "; " + Num(r[9].num) + " runs below";
  return MakeClaim(1, {Holds(ok, text)});
}

ClaimResult Claim2(Context& ctx) {
  const auto rows = ctx.Query(std::string("SELECT alpha_deg, s, avg(N) FROM setting WHERE "
                                          "controller = 'alg1' AND s IS NOT NULL AND ") +
                              kL200 + " GROUP BY alpha_deg, s ORDER BY alpha_deg, s");
  std::map<double, std::map<double, double>> by_alpha;  // alpha -> s -> N
  std::map<double, int> s_values;
  for (const Row& r : rows) {
    by_alpha[r[0].num][r[1].num] = r[2].num;
    s_values[r[1].num] = 1;
  }
  std::string s_list;
  for (const auto& [s, unused] : s_values) s_list += (s_list.empty() ? "" : ", ") + Num(s);

  // (a) spread across s.
  std::vector<double> spreads;
  double max_spread = -1.0, max_alpha = 0.0, max_worst_s = 0.0;
  // (b) s = 3 against the best s.
  size_t with_s3 = 0, within = 0, best = 0;
  double furthest = -1.0, furthest_alpha = 0.0;
  for (const auto& [alpha, by_s] : by_alpha) {
    if (by_s.size() < 2) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, worst_s = 0.0;
    for (const auto& [s, n] : by_s) {
      lo = std::min(lo, n);
      if (n > hi) hi = n, worst_s = s;
    }
    const double spread = (hi - lo) / lo;
    spreads.push_back(spread);
    if (spread > max_spread) max_spread = spread, max_alpha = alpha, max_worst_s = worst_s;
    for (const auto& [s, n] : by_s) {
      if (std::fabs(s - 3.0) > kEps) continue;
      ++with_s3;
      if (n <= (1.0 + kWithinBest) * lo + kEps) ++within;
      if (n <= lo + kEps) ++best;
      if (n / lo - 1.0 > furthest) furthest = n / lo - 1.0, furthest_alpha = alpha;
    }
  }
  std::vector<Part> parts;
  if (spreads.empty()) {
    parts.push_back(ctx.Missing(s_values.empty()
                                    ? "no ALG1 runs at L = 200"
                                    : "ALG1 runs at L = 200 with only one value of s (" + s_list +
                                          ") at every alpha; need at least two"));
  } else {
    std::sort(spreads.begin(), spreads.end());
    const size_t n = spreads.size();
    const double median = n % 2 ? spreads[n / 2] : 0.5 * (spreads[n / 2 - 1] + spreads[n / 2]);
    parts.push_back(Holds(median <= kMaxMedianSpread + kEps,
                          "over " + std::to_string(n) +
                              " alphas at L = 200, the spread (max - min) "
                              "/ min of N across s = " +
                              s_list + " has median " + Pct(median) +
                              " (rule: <= " + Pct(kMaxMedianSpread) + "; max " + Pct(max_spread) +
                              " at alpha = " + Num(max_alpha) +
                              ", slowest s = " + Num(max_worst_s) + ")"));
  }
  if (with_s3 == 0) {
    parts.push_back(
        ctx.Missing("no ALG1 s = 3 runs at L = 200 beside another s at the same alpha"));
  } else {
    const double fraction = static_cast<double>(within) / static_cast<double>(with_s3);
    parts.push_back(Holds(fraction >= kMinFractionS3 - kEps,
                          "s = 3 is within " + Pct(kWithinBest) + " of the best s at " +
                              Count(within, with_s3) + " alphas (rule: >= " + Pct(kMinFractionS3) +
                              "), the best at " + std::to_string(best) + "; furthest +" +
                              Pct(furthest) + " at alpha = " + Num(furthest_alpha)));
  }
  return MakeClaim(2, parts);
}

ClaimResult Claim3(Context& ctx) {
  const auto rows = ctx.Query(std::string("SELECT alpha_deg, avg(N), avg(ratio), count(ratio) "
                                          "FROM setting WHERE ") +
                              kAlg1S3 + " AND " + kL200 +
                              " AND alpha_deg >= 20 - 1e-9 GROUP BY alpha_deg ORDER BY alpha_deg");
  std::vector<Part> parts;
  // (a) ratio <= 1.1 for alpha >= 20.
  size_t with_ratio = 0, without_ratio = 0;
  double worst = -1.0, worst_alpha = 0.0;
  std::vector<double> bad_a;
  for (const Row& r : rows) {
    if (r[3].num == 0) {
      ++without_ratio;
      continue;
    }
    ++with_ratio;
    if (r[2].num > worst) worst = r[2].num, worst_alpha = r[0].num;
    if (r[2].num > kGoodRatio + kEps) bad_a.push_back(r[0].num);
  }
  if (with_ratio == 0) {
    parts.push_back(ctx.Missing(rows.empty()
                                    ? "no ALG1 s = 3 runs at L = 200 with alpha >= 20"
                                    : "no ALG1 s = 3 run at L = 200 with alpha >= 20 has an "
                                      "optimal time (run with a [solver])"));
  } else {
    std::string text = "ALG1 s = 3, L = 200: max N/T* over " + std::to_string(with_ratio) +
                       " alphas >= 20 is " + Num(worst) + " at alpha = " + Num(worst_alpha) +
                       " (rule: <= " + Num(kGoodRatio) + " at every one";
    text += bad_a.empty() ? ")"
                          : "; " + std::to_string(bad_a.size()) +
                                " exceed it: alpha = " + Ranges(bad_a) + ")";
    if (without_ratio) text += " (" + std::to_string(without_ratio) + " without T* left out)";
    parts.push_back(Holds(bad_a.empty(), text));
  }
  // (b) N <= L = 200 for alpha >= 65.
  size_t high = 0;
  double worst_n = -1.0, worst_n_alpha = 0.0;
  std::vector<double> bad_b;
  for (const Row& r : rows) {
    if (r[0].num < 65.0 - kEps) continue;
    ++high;
    if (r[1].num > worst_n) worst_n = r[1].num, worst_n_alpha = r[0].num;
    if (r[1].num > 200.0 + kEps) bad_b.push_back(r[0].num);
  }
  if (high == 0) {
    parts.push_back(ctx.Missing("no ALG1 s = 3 runs at L = 200 with alpha >= 65"));
  } else if (bad_b.empty()) {
    parts.push_back(Holds(true, "N <= L = 200 at all " + std::to_string(high) +
                                    " alphas >= 65 (max N = " + Num(worst_n) +
                                    "; rule: N <= L at every one)"));
  } else {
    parts.push_back(Holds(
        false, "N > L = 200 at " + std::to_string(bad_b.size()) + " of " + std::to_string(high) +
                   " alphas >= 65 (alpha = " + Ranges(bad_b) + "), worst N = " + Num(worst_n) +
                   " at alpha = " + Num(worst_n_alpha) + " (rule: N <= L at every one)"));
  }
  return MakeClaim(3, parts);
}

ClaimResult Claim4(Context& ctx) {
  const auto rows =
      ctx.Query(std::string("SELECT alpha_deg, avg(ratio) FROM setting WHERE ") + kAlg1S3 +
                " AND " + kL200 + " AND ratio IS NOT NULL GROUP BY alpha_deg ORDER BY alpha_deg");
  std::vector<std::pair<double, double>> low, high;  // (alpha, ratio)
  for (const Row& r : rows) {
    if (r[0].num <= 10.0 + kEps) low.emplace_back(r[0].num, r[1].num);
    if (r[0].num >= 20.0 - kEps) high.emplace_back(r[0].num, r[1].num);
  }
  std::vector<Part> parts;
  const auto by_ratio = [](const auto& a, const auto& b) { return a.second < b.second; };
  if (low.empty() || high.empty()) {
    parts.push_back(ctx.Missing(std::string("no ALG1 s = 3 runs with an optimal time at L = 200 "
                                            "with alpha ") +
                                (low.empty() ? "<= 10" : "") +
                                (low.empty() && high.empty() ? " and none with alpha " : "") +
                                (high.empty() ? ">= 20" : "")));
  } else {
    const auto lo_min = *std::min_element(low.begin(), low.end(), by_ratio);
    const auto hi_max = *std::max_element(high.begin(), high.end(), by_ratio);
    double lo_mean = 0.0, hi_mean = 0.0;
    for (const auto& p : low) lo_mean += p.second / static_cast<double>(low.size());
    for (const auto& p : high) hi_mean += p.second / static_cast<double>(high.size());
    parts.push_back(Holds(lo_min.second > hi_max.second + kEps,
                          "ALG1 s = 3, L = 200: min N/T* over alpha <= 10 is " +
                              Num(lo_min.second) + " (alpha = " + Num(lo_min.first) +
                              ") vs max over alpha >= 20 " + Num(hi_max.second) +
                              " (alpha = " + Num(hi_max.first) + "), means " + Num(lo_mean) +
                              " vs " + Num(hi_mean) + " (rule: min below 10 > max above 20)"));
  }
  if (low.size() < 2) {
    parts.push_back(
        ctx.Missing("fewer than two alphas <= 10 with ALG1 s = 3 runs (and T*) at "
                    "L = 200"));
  } else {
    std::vector<std::string> inversions;
    for (size_t i = 0; i + 1 < low.size(); ++i) {
      if (low[i + 1].second > low[i].second + kEps) {
        inversions.push_back(Num(low[i].first) + " -> " + Num(low[i + 1].first));
      }
    }
    const size_t pairs = low.size() - 1;
    const size_t allowed = std::max<size_t>(1, pairs / 10);
    std::string text = "N/T* rises with alpha at " + std::to_string(inversions.size()) + " of " +
                       std::to_string(pairs) +
                       " consecutive alpha pairs in (0, 10] (rule: <= " + std::to_string(allowed) +
                       ")";
    if (!inversions.empty()) {
      text += ": alpha ";
      for (size_t i = 0; i < inversions.size() && i < 8; ++i) {
        text += (i ? ", " : "") + inversions[i];
      }
      if (inversions.size() > 8) text += ", ...";
    }
    parts.push_back(Holds(inversions.size() <= allowed, text));
    if (!high.empty()) {
      const auto& a0 = low.front();
      const auto& a10 = low.back();
      const auto& a20 = high.front();
      const double slope_low = (a0.second - a10.second) / (a10.first - a0.first);
      const double slope_mid = (a10.second - a20.second) / (a20.first - a10.first);
      parts.push_back(
          Holds(slope_low > slope_mid + kEps,
                "it grows by " + Num(slope_low) + " per degree from alpha = " + Num(a10.first) +
                    " down to " + Num(a0.first) + " (" + Num(a10.second) + " -> " + Num(a0.second) +
                    ") vs " + Num(slope_mid) + " per degree from alpha = " + Num(a20.first) +
                    " down to " + Num(a10.first) + " (rule: faster near 0)"));
    }
  }
  return MakeClaim(4, parts);
}

ClaimResult Claim5(Context& ctx) {
  const auto rows = ctx.Query(
      std::string("SELECT alpha_deg, c, avg(N) FROM (SELECT alpha_deg, 0.0 AS c, N FROM setting "
                  "WHERE ") +
      kAlg1S3 + " AND " + kL200 +
      " AND alpha_deg < 20 - 1e-9 UNION ALL SELECT alpha_deg, c, N FROM setting WHERE " + kAlg2S3 +
      " AND c IS NOT NULL AND " + kL200 +
      " AND alpha_deg < 20 - 1e-9) GROUP BY alpha_deg, c ORDER BY alpha_deg, c");
  std::map<double, std::map<double, double>> by_alpha;  // alpha -> c -> N
  std::map<double, int> c_values;
  for (const Row& r : rows) {
    by_alpha[r[0].num][r[1].num] = r[2].num;
    c_values[r[1].num] = 1;
  }
  size_t compared = 0, best = 0;
  std::vector<std::string> losses;
  for (const auto& [alpha, by_c] : by_alpha) {
    const auto half = std::find_if(
        by_c.begin(), by_c.end(), [](const auto& p) { return std::fabs(p.first - kBestC) < kEps; });
    if (half == by_c.end() || by_c.size() < 2) continue;
    ++compared;
    double other = std::numeric_limits<double>::infinity(), other_c = 0.0;
    for (const auto& [c, n] : by_c) {
      if (std::fabs(c - kBestC) >= kEps && n < other) other = n, other_c = c;
    }
    if (half->second <= other + kEps) {
      ++best;
    } else {
      losses.push_back("alpha = " + Num(alpha) + " (c = " + Num(other_c) + ": " + Num(other) +
                       " vs " + Num(half->second) + ")");
    }
  }
  if (compared == 0) {
    return MakeClaim(5, {ctx.Missing("no ALG2 s = 3 c = 0.5 runs at L = 200 with alpha < 20 "
                                     "beside runs of another c (ALG2 s = 3, or ALG1 s = 3 as "
                                     "c = 0) at the same alpha")});
  }
  std::string c_list;
  for (const auto& [c, unused] : c_values) {
    c_list += (c_list.empty() ? "" : ", ") + Num(c) + (std::fabs(c) < kEps ? " (ALG1 s = 3)" : "");
  }
  const double fraction = static_cast<double>(best) / static_cast<double>(compared);
  std::string text = "at L = 200, c = 0.5 has the smallest N (ties count) among c = " + c_list +
                     " at " + Count(best, compared) +
                     " alphas < 20 (rule: >= " + Pct(kMostFraction) + ")";
  if (!losses.empty()) {
    text += "; beaten at ";
    for (size_t i = 0; i < losses.size() && i < 5; ++i) text += (i ? ", " : "") + losses[i];
    if (losses.size() > 5) text += ", ...";
  }
  return MakeClaim(5, {Holds(fraction >= kMostFraction - kEps, text)});
}

ClaimResult Claim6(Context& ctx) {
  const auto rows = ctx.Query(
      std::string("SELECT a.L, a.alpha_deg, b.c, a.N, b.N FROM (SELECT L, alpha_deg, avg(N) AS N "
                  "FROM setting WHERE ") +
      kAlg1S3 +
      " GROUP BY L, alpha_deg) a JOIN (SELECT L, alpha_deg, c, avg(N) AS N FROM setting "
      "WHERE " +
      kAlg2S3 +
      " AND c > 1e-12 GROUP BY L, alpha_deg, c) b ON a.L = b.L AND a.alpha_deg = "
      "b.alpha_deg ORDER BY a.L, a.alpha_deg, b.c");
  struct Tally {
    size_t better = 0, tie = 0, worse = 0;
    size_t total() const { return better + tie + worse; }
    void Add(double n1, double n2) {
      if (n1 < n2 - kEps) {
        ++better;
      } else if (n1 > n2 + kEps) {
        ++worse;
      } else {
        ++tie;
      }
    }
    std::string Text() const {
      return Count(better, total()) + " pairs, " + std::to_string(tie) + " ties, " +
             std::to_string(worse) + " worse";
    }
  };
  Tally group_a, group_b;
  std::map<double, Tally> per_l;
  for (const Row& r : rows) {
    const double L = r[0].num;
    if (std::fabs(L - 200.0) < kEps && r[1].num >= 20.0 - kEps) group_a.Add(r[3].num, r[4].num);
    if (L >= 400.0 - kEps) {
      group_b.Add(r[3].num, r[4].num);
      per_l[L].Add(r[3].num, r[4].num);
    }
  }
  std::vector<Part> parts;
  const auto judge = [](const Tally& t) {
    return static_cast<double>(t.better) >= kMostFraction * static_cast<double>(t.total()) - kEps;
  };
  if (group_a.total() == 0) {
    parts.push_back(
        ctx.Missing("no ALG1 s = 3 and ALG2 s = 3 c > 0 runs at the same alpha >= 20 "
                    "with L = 200"));
  } else {
    parts.push_back(Holds(judge(group_a),
                          "L = 200, alpha >= 20: ALG1 s = 3 has fewer steps than "
                          "ALG2 c > 0 in " +
                              group_a.Text() + " (rule: better in >= " + Pct(kMostFraction) + ")"));
  }
  if (group_b.total() == 0) {
    parts.push_back(
        ctx.Missing("no ALG1 s = 3 and ALG2 s = 3 c > 0 runs at the same L >= 400 "
                    "and alpha"));
  } else {
    std::string text =
        "L >= 400, all alphas: better in " + group_b.Text() + "; per L (better/" + "tie/worse):";
    for (const auto& [L, t] : per_l) {
      text += " " + Num(L) + ": " + std::to_string(t.better) + "/" + std::to_string(t.tie) + "/" +
              std::to_string(t.worse);
    }
    parts.push_back(Holds(judge(group_b), text));
  }
  return MakeClaim(6, parts);
}

std::vector<double> Ranks(const std::vector<double>& x) {
  std::vector<size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
  std::vector<double> ranks(x.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && std::fabs(x[order[j + 1]] - x[order[i]]) < kEps) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

/// Spearman rank correlation; NaN if either side is constant.
double Spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n;
  const double my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx < kEps || syy < kEps) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

// The Spearman correlations of c and N over the (L, alpha) groups, for the c of one range.
struct CorrelationStats {
  size_t used = 0, positive = 0, negative = 0, constant = 0, small = 0;
  double sum = 0.0;
  std::map<double, std::pair<double, size_t>> per_l;  // L -> (sum, count)
  std::map<double, int> c_values;                     // the c of the range met in the data

  double Mean() const { return sum / static_cast<double>(used); }

  void Add(double L, const std::vector<double>& c, const std::vector<double>& n) {
    for (double v : c) c_values[v] = 1;
    if (c.size() < 3) {
      ++small;
      return;
    }
    const double rho = Spearman(c, n);
    if (std::isnan(rho)) {
      ++constant;
      return;
    }
    ++used;
    sum += rho;
    positive += rho > kEps;
    negative += rho < -kEps;
    per_l[L].first += rho;
    per_l[L].second += 1;
  }

  // "c = 0.5, 1, 2: mean ... over N (L, alpha) is X; positive at ..., mean per L: ...".
  std::string Text(const std::string& rule) const {
    std::string c_list;
    for (const auto& [c, unused] : c_values) c_list += (c_list.empty() ? "" : ", ") + Num(c);
    std::string text = "c = " + c_list + ": mean Spearman correlation of c and N over " +
                       std::to_string(used) + " (L, alpha) is " + Num(Mean()) + rule +
                       "; positive at " + std::to_string(positive) + ", negative at " +
                       std::to_string(negative) + ", " + std::to_string(constant) +
                       " with constant N left out";
    if (small) text += ", " + std::to_string(small) + " with < 3 values of c left out";
    text += "; mean per L:";
    for (const auto& [L, p] : per_l) {
      text += " " + Num(L) + ": " + Num(p.first / static_cast<double>(p.second));
    }
    return text;
  }
};

ClaimResult Claim7(Context& ctx) {
  const auto rows =
      ctx.Query(std::string("SELECT L, alpha_deg, c, avg(N) FROM setting WHERE ") + kAlg2S3 +
                " AND c > 1e-12 GROUP BY L, alpha_deg, c ORDER BY L, alpha_deg, c");
  // Per (L, alpha): the c at and above the best c (judged), and those up to it (shown only).
  struct Group {
    std::vector<double> c_up, n_up, c_down, n_down;
  };
  std::map<std::pair<double, double>, Group> groups;
  for (const Row& r : rows) {
    Group& g = groups[{r[0].num, r[1].num}];
    const double c = r[2].num, n = r[3].num;
    if (c >= kBestC - kEps) g.c_up.push_back(c), g.n_up.push_back(n);
    if (c <= kBestC + kEps) g.c_down.push_back(c), g.n_down.push_back(n);
  }
  CorrelationStats up, down;
  for (const auto& [key, g] : groups) {
    up.Add(key.first, g.c_up, g.n_up);
    down.Add(key.first, g.c_down, g.n_down);
  }
  const std::string best = Num(kBestC);
  if (up.used == 0) {
    std::string what =
        "no (L, alpha) with ALG2 s = 3 runs at three or more values of c >= " + best +
        " (the best c, claim 5)";
    if (up.constant) {
      what += " and N varying with c (" + std::to_string(up.constant) + " with constant N)";
    }
    return MakeClaim(7, {ctx.Missing(what)});
  }
  std::string text = "judged over c >= " + best + " (at and above the best c of claim 5), " +
                     up.Text(" (rule: > 0)");
  if (down.used > 0) {
    text += "; for comparison, not judged, over c <= " + best + ", " + down.Text("");
  }
  return MakeClaim(7, {Holds(up.Mean() > kEps, text)});
}

ClaimResult Claim8(Context& ctx) {
  const std::string where = std::string(" AND ") + kL200 + " AND abs(alpha_deg - 1) < 1e-9";
  const auto rows = ctx.Query(std::string("SELECT (SELECT avg(N) FROM setting WHERE ") + kAlg1S3 +
                              where + "), (SELECT avg(N) FROM setting WHERE " + kAlg2S3 +
                              " AND abs(c - 0.5) < 1e-9" + where + ")");
  const Row& r = rows.at(0);
  if (r[0].null || r[1].null) {
    std::string what = "no ";
    if (r[0].null) what += "ALG1 s = 3";
    if (r[0].null && r[1].null) what += " and no ";
    if (r[1].null) what += "ALG2 s = 3 c = 0.5";
    return MakeClaim(8, {ctx.Missing(what + " run at L = 200, alpha = 1")});
  }
  const double factor = r[1].num / r[0].num;
  return MakeClaim(8, {Holds(factor <= kMuchLessFactor + kEps,
                             "L = 200, alpha = 1: N = " + Num(r[1].num) + " for ALG2 c = 0.5 vs " +
                                 Num(r[0].num) + " for ALG1 s = 3, a factor " + Num(factor) +
                                 " (rule: <= " + Num(kMuchLessFactor) + ")")});
}

ClaimResult Claim9(Context& ctx) {
  struct Sigma {
    double runs = 0, run_max = 0, run_mean = 0, states = 0, traj_max = 0, traj_mean = 0;
  };
  const auto measure = [&](const std::string& who, double L, double alpha) {
    const std::string sel = "sel AS (SELECT id, max_sigma, mean_sigma FROM setting WHERE " + who +
                            " AND abs(L - " + Num(L) + ") < 1e-9 AND abs(alpha_deg - " +
                            Num(alpha) + ") < 1e-9)";
    const auto rows = ctx.db.Query(
        With("SELECT (SELECT count(*) FROM sel), (SELECT max(max_sigma) FROM sel), (SELECT "
             "avg(mean_sigma) FROM sel), count(t.run_id), max(max(t.sigma_a, t.sigma_b)), "
             "avg((t.sigma_a + t.sigma_b) / 2.0) FROM trajectories t WHERE t.run_id IN (SELECT id "
             "FROM sel)",
             sel),
        ctx.experiment);
    const Row& r = rows.at(0);
    return Sigma{r[0].num, r[1].num, r[2].num, r[3].num, r[4].num, r[5].num};
  };
  std::vector<Part> parts;
  const std::pair<double, double> cases[] = {{200.0, 1.0}, {400.0, 45.0}};
  for (const auto& [L, alpha] : cases) {
    const std::string where = "L = " + Num(L) + ", alpha = " + Num(alpha);
    const Sigma one = measure(kAlg1S3, L, alpha);
    const Sigma two = measure(std::string(kAlg2S3) + " AND abs(c - 0.5) < 1e-9", L, alpha);
    if (one.runs == 0 || two.runs == 0) {
      std::string what = "no ";
      if (one.runs == 0) what += "ALG1 s = 3";
      if (one.runs == 0 && two.runs == 0) what += " and no ";
      if (two.runs == 0) what += "ALG2 s = 3 c = 0.5";
      parts.push_back(ctx.Missing(what + " run at " + where));
      continue;
    }
    const bool traj = one.states > 0 && two.states > 0;
    const double max1 = traj ? one.traj_max : one.run_max, max2 = traj ? two.traj_max : two.run_max;
    const double mean1 = traj ? one.traj_mean : one.run_mean;
    const double mean2 = traj ? two.traj_mean : two.run_mean;
    std::string source = traj ? "from the recorded trajectories (" + Num(two.states) + " and " +
                                    Num(one.states) + " states)"
                              : std::string(
                                    "from runs.max_sigma/mean_sigma: no recorded "
                                    "trajectory for ") +
                                    (one.states == 0 && two.states == 0 ? "either run"
                                     : one.states == 0                  ? "ALG1"
                                                                        : "ALG2");
    parts.push_back(
        Holds(max2 < max1 - kEps, where + ": max sigma " + Num(max2) + " % (ALG2 c = 0.5) vs " +
                                      Num(max1) + " % (ALG1 s = 3), mean " + Num(mean2) + " vs " +
                                      Num(mean1) + ", " + source + " (rule: ALG2's max smaller)"));
  }
  return MakeClaim(9, parts);
}

ClaimResult Claim10(Context& ctx) {
  const auto rows = ctx.Query(
      "SELECT count(*), count(max_sigma), max(max_sigma), controller, s, c, L, alpha_deg, "
      "sum(max_sigma > 10 + 1e-9) FROM setting");
  const Row& r = rows.at(0);
  if (r[1].num == 0) {
    return MakeClaim(10, {ctx.Missing(r[0].num == 0 ? "no runs" : "no run with a max_sigma")});
  }
  const bool ok = r[2].num <= kMaxSigmaPercent + kEps;
  std::string text = "max over " + Num(r[1].num) + " runs of max_sigma = " + Num(r[2].num) +
                     " % (||x_R|| = " + Num(r[2].num) + " with l = 100) at " +
                     Controller(r, 3, 4, 5) + ", L = " + Num(r[6].num) +
                     ", alpha = " + Num(r[7].num) + " (rule: <= 10 %); " + Num(r[8].num) +
                     " runs above 10 %";
  return MakeClaim(10, {Holds(ok, text)});
}

/// Why no run of the experiment is in the setting.
std::string EmptySettingNote(ReadOnlyDb& db, int64_t experiment) {
  std::string sql = "SELECT count(*)";
  for (const Condition& c : kSetting) {
    sql += ", sum(CASE WHEN (" + std::string(c.sql) + ") THEN 0 ELSE 1 END)";
  }
  sql += " FROM runs r WHERE r.experiment_id = ?1";
  const Row r = db.Query(sql, experiment).at(0);
  const std::string id = std::to_string(experiment);
  if (r[0].num == 0) return "experiment " + id + " has no runs";
  std::string note =
      "experiment " + id + " has no runs in the claims' setting: of its " + Num(r[0].num) + " runs";
  bool first = true;
  for (size_t i = 0; i < std::size(kSetting); ++i) {
    if (r[i + 1].null || r[i + 1].num == 0) continue;
    note += std::string(first ? ", " : "; ") + Num(r[i + 1].num) + " have " + kSetting[i].broken;
    first = false;
  }
  return note;
}

}  // namespace

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kDoesNotHold:
      return "does not hold";
    case Verdict::kNoData:
      return "no data";
  }
  return "no data";
}

std::vector<ClaimResult> EvaluateClaims(const std::string& db_path, int64_t experiment_id) {
  ReadOnlyDb db(db_path);
  Context ctx{db, experiment_id, 0, ""};
  const auto known = db.Query("SELECT count(*) FROM experiments WHERE id = ?1", experiment_id);
  if (known.at(0)[0].num == 0) {
    const auto ids = db.Query("SELECT group_concat(id, ', ') FROM experiments", 0);
    const std::string held = ids.at(0)[0].null ? "none" : ids.at(0)[0].text;
    std::vector<ClaimResult> results;
    for (int n = 1; n <= 10; ++n) {
      results.push_back(MakeClaim(
          n,
          {{Verdict::kNoData, "no data: the DB '" + db_path + "' has no experiment " +
                                  std::to_string(experiment_id) + " (it holds: " + held + ")"}}));
    }
    return results;
  }
  ctx.setting_runs = static_cast<int64_t>(ctx.Query("SELECT count(*) FROM setting").at(0)[0].num);
  if (ctx.setting_runs == 0) ctx.empty_note = EmptySettingNote(db, experiment_id);
  return {Claim1(ctx), Claim2(ctx), Claim3(ctx), Claim4(ctx), Claim5(ctx),
          Claim6(ctx), Claim7(ctx), Claim8(ctx), Claim9(ctx), Claim10(ctx)};
}

}  // namespace ladder::reports
