// `ladder report DB -o DIR [--spec FILE]` and `ladder render DB --run ID -o FILE`: a results DB
// turned into pictures. A report spec (TOML, reports/specs/paper.toml by default) declares the
// figures, each an SQL query plus a plot type; the report writes one PNG per figure, the claims
// table, and a self-contained index.html beside them.
#ifndef LADDER_REPORTS_REPORT_H_
#define LADDER_REPORTS_REPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "canvas.h"

namespace ladder::reports {

struct ReportOptions {
  std::string db;
  std::string out_dir;
  std::string spec;  ///< empty: DefaultSpecPath()
  /// Empty: the newest experiment in the DB. Two or more: the report compares them (each figure
  /// draws every experiment: lines together, heat maps and trajectories side by side).
  std::vector<int64_t> experiment_ids;
};

struct ReportSummary {
  std::string index_html;
  int64_t experiment_id = 0;            ///< the first (or only) experiment reported
  std::vector<int64_t> experiment_ids;  ///< every experiment reported, in the order given
  int figures = 0;                      ///< images drawn (a compared heat map: one per experiment)
  int no_data = 0;                      ///< of them drawn as "no data"
  bool claims_checked = true;           ///< false when the spec sets claims = false
  /// Verdicts summed over the experiments reported.
  int claims_hold = 0, claims_fail = 0, claims_no_data = 0;
  double seconds = 0.0;
  std::string note;  ///< a sentence for the user (the spec chosen for them), or ""
};

/// Whether a time-optimal motion from `a_start`, `b_start` to `a_goal`, `b_goal` of duration
/// `optimal_time` at speed `max_speed` is one of many: the time attains the lower bound
/// max(|AA'|, |BB'|) / v (Theorem 1) while the nearer robot's straight distance is shorter. Only
/// the farther robot's straight path is then forced; the nearer one has time to spare and the
/// ladder may turn in many ways. A pure translation (both distances equal) is unique, and so is a
/// motion slower than the bound (Theorem 2).
bool OneOfManyOptima(double optimal_time, const Vec2& a_start, const Vec2& b_start,
                     const Vec2& a_goal, const Vec2& b_goal, double max_speed);

/// The spec used when none is given: paper.toml beside the executable's share folder if
/// installed, else the source tree's reports/specs/paper.toml.
std::string DefaultSpecPath();

/// Writes the report. @throws InputError (exit 2) for a missing or unreadable DB, an unknown
/// experiment, a bad spec (unknown plot type, bad query, missing column: naming the spec file, the
/// figure and the column), an output folder that cannot be created or written.
ReportSummary WriteReport(const ReportOptions& options);

struct RenderOptions {
  std::string db;
  int64_t run_id = 0;
  std::string out;       ///< .png, .webm, .mp4 or .avi
  bool optimal = false;  ///< overlay the reference motion
  double fps = 30.0;
  double seconds = 10.0;  ///< length of an animation (frames spread evenly over the motion)
};

/// `ladder render`. @throws InputError for an unknown run, a run without a recorded trajectory, an
/// unsupported extension, a missing codec, an unwritable output.
void RenderRun(const RenderOptions& options);

}  // namespace ladder::reports

#endif  // LADDER_REPORTS_REPORT_H_
