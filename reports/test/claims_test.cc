// The claims evaluator on small synthetic results DBs written with the engine's ResultsStore (the
// real schema): a paper-like data set where every claim holds, then one change at a time that
// makes one claim fail or lose its data.
#include "claims.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "results_store.h"

namespace ladder::reports {
namespace {

const double kNoC = std::numeric_limits<double>::quiet_NaN();

/// One synthetic run.
struct Spec {
  std::string controller;  // "alg1" or "alg2"
  double s = 3.0;
  double c = kNoC;  // alg2 only
  double L = 200.0;
  double alpha = 1.0;
  int64_t steps = 0;
  std::optional<double> optimal;
  double max_sigma = 1.0, mean_sigma = 0.5;
  std::string status = "reached";
  double k = 10.0;
  double tolerance = 0.5;
  std::vector<double> sigma_trajectory;  // recorded: sigma_a = sigma_b = these values
};

/// The optimal time of the synthetic data: L, a little more below 15 degrees.
double Optimal(double L, double alpha) {
  return L * (1.0 + 0.05 * std::max(0.0, 15.0 - alpha) / 15.0);
}

/// ALG1 s = 3: ratio 1 + 10 / alpha^2, exactly L from 65 degrees.
int64_t Alg1Steps(double L, double alpha) {
  if (alpha >= 65.0) return static_cast<int64_t>(L);
  return static_cast<int64_t>(std::ceil(Optimal(L, alpha) * (1.0 + 10.0 / (alpha * alpha))));
}

/// ALG2 s = 3: below 20 degrees it removes 70 % of ALG1's excess over T*, c = 0.5 best; from 20
/// degrees it is slower than ALG1 and slower for larger c.
int64_t Alg2Steps(double L, double alpha, double c) {
  const int64_t n1 = Alg1Steps(L, alpha);
  if (alpha < 20.0) {
    const double t = Optimal(L, alpha);
    return std::max(static_cast<int64_t>(L),
                    static_cast<int64_t>(std::ceil(t + 0.3 * (static_cast<double>(n1) - t)))) +
           static_cast<int64_t>(std::round(20.0 * std::fabs(c - 0.5)));
  }
  return n1 + 1 + static_cast<int64_t>(std::round(10.0 * c));
}

const double kSValues[] = {0.0, 1.0, 2.0, 3.0, 4.0};
const double kCValues[] = {0.1, 0.25, 0.5, 1.0, 2.0};

/// L = 200, 400; alpha = 1..90; ALG1 s = 0..4 step 1, ALG2 s = 3 with five c. Every claim holds.
std::vector<Spec> PaperLike() {
  std::vector<Spec> specs;
  for (double L : {200.0, 400.0}) {
    for (int a = 1; a <= 90; ++a) {
      const double alpha = a;
      for (double s : kSValues) {
        Spec x;
        x.controller = "alg1";
        x.s = s;
        x.L = L;
        x.alpha = alpha;
        const double n1 = static_cast<double>(Alg1Steps(L, alpha));
        x.steps = static_cast<int64_t>(std::ceil(n1 * (1.0 + 0.01 * std::fabs(s - 3.0))));
        x.optimal = Optimal(L, alpha);
        x.max_sigma = 5.0;
        x.mean_sigma = 2.0;
        specs.push_back(x);
      }
      for (double c : kCValues) {
        Spec x;
        x.controller = "alg2";
        x.c = c;
        x.L = L;
        x.alpha = alpha;
        x.steps = Alg2Steps(L, alpha, c);
        x.optimal = Optimal(L, alpha);
        x.max_sigma = 2.0;
        x.mean_sigma = 1.0;
        specs.push_back(x);
      }
    }
  }
  // Figs. 15-16: recorded sigma(t) of ALG1 s = 3 and ALG2 c = 0.5 at (200, 1) and (400, 45).
  for (Spec& x : specs) {
    const bool drawn = (x.L == 200.0 && x.alpha == 1.0) || (x.L == 400.0 && x.alpha == 45.0);
    if (!drawn) continue;
    if (x.controller == "alg1" && x.s == 3.0) x.sigma_trajectory = {0.0, 3.0, 5.0, 4.0, 1.0};
    if (x.controller == "alg2" && x.c == 0.5) x.sigma_trajectory = {0.0, 1.0, 2.0, 1.5, 0.5};
  }
  return specs;
}

bool Is(const Spec& x, const std::string& controller, double s_or_c, double L, double alpha) {
  if (x.controller != controller || x.L != L || x.alpha != alpha) return false;
  return controller == "alg1" ? x.s == s_or_c : x.c == s_or_c;
}

/// The one run of `controller` (alg1: with s = s_or_c; alg2: with c = s_or_c) at (L, alpha).
Spec& Find(std::vector<Spec>& specs, const std::string& controller, double s_or_c, double L,
           double alpha) {
  for (Spec& x : specs) {
    if (Is(x, controller, s_or_c, L, alpha)) return x;
  }
  throw std::logic_error("no such synthetic run");
}

void Erase(std::vector<Spec>& specs, const std::function<bool(const Spec&)>& which) {
  specs.erase(std::remove_if(specs.begin(), specs.end(), which), specs.end());
}

RunRecord ToRecord(const Spec& x, uint64_t index) {
  nlohmann::json controller = {{"plugin", x.controller}, {"s", x.s}};
  if (!std::isnan(x.c)) controller["c"] = x.c;
  const nlohmann::json params = {
      {"world", {{"plugin", "ideal_spring"}, {"k", x.k}, {"normalize_by_length", true}}},
      {"controller", controller},
      {"solver", {{"plugin", "chen_optimal"}, {"end_tolerance", 1e-6}}},
      {"instance",
       {{"ladder_length", 100.0},
        {"robot_radius", 10.0},
        {"max_speed", 1.0},
        {"L", x.L},
        {"alpha_deg", x.alpha}}},
      {"run", {{"tolerance", x.tolerance}, {"max_steps", 100000}, {"dt", 1.0}}}};
  RunRecord r;
  r.point_index = index;
  r.point_key = "point " + std::to_string(index);
  r.controller = x.controller;
  r.world = "ideal_spring";
  r.solver = "chen_optimal";
  r.L = x.L;
  r.alpha_deg = x.alpha;
  r.beta_deg = 180.0 - x.alpha;
  r.params_json = params.dump();
  r.status = x.status;
  r.steps = x.steps;
  r.reached = x.status == "reached";
  r.optimal_time = x.optimal;
  if (x.optimal) r.ratio = static_cast<double>(x.steps) / *x.optimal;
  r.max_sigma = x.max_sigma;
  r.mean_sigma = x.mean_sigma;
  if (x.status == "error") r.error = "synthetic failure";
  for (size_t i = 0; i < x.sigma_trajectory.size(); ++i) {
    const double sigma = x.sigma_trajectory[i];
    r.trajectory.push_back(TrajectorySample{static_cast<double>(i), Vec2(0.0, 0.0),
                                            Vec2(100.0, 0.0), Vec2(0.0, 0.0), Vec2(100.0, 0.0),
                                            sigma, sigma});
  }
  return r;
}

std::string Dir() {
  return testing::ScratchDir(::testing::TempDir(), "ladder-claims-test");
}

/// Writes `experiments` (each a list of runs) into a new DB; returns its path.
std::string WriteDb(const std::string& name, const std::vector<std::vector<Spec>>& experiments) {
  std::string path = Dir() + "/" + name + ".db";
  std::filesystem::remove(path);
  ResultsStore store(path);
  for (const auto& specs : experiments) {
    ExperimentRecord e;
    e.name = name;
    e.config = "# synthetic";
    e.config_sha256 = "0";
    e.engine_version = "test";
    e.points = specs.size();
    const int64_t id = store.BeginExperiment(e, {});
    std::vector<RunRecord> runs;
    for (size_t i = 0; i < specs.size(); ++i) runs.push_back(ToRecord(specs[i], i));
    store.InsertRuns(id, runs);
    store.FinishExperiment(id, "done");
  }
  return path;
}

std::vector<ClaimResult> Evaluate(const std::string& name, const std::vector<Spec>& specs) {
  return EvaluateClaims(WriteDb(name, {specs}), 1);
}

std::string Describe(const std::vector<ClaimResult>& results) {
  std::string out;
  for (const ClaimResult& r : results) {
    out += std::to_string(r.number) + " [" + VerdictName(r.verdict) + "] " + r.evidence + "\n";
  }
  return out;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST(Claims, VerdictNames) {
  EXPECT_STREQ(VerdictName(Verdict::kHolds), "holds");
  EXPECT_STREQ(VerdictName(Verdict::kDoesNotHold), "does not hold");
  EXPECT_STREQ(VerdictName(Verdict::kNoData), "no data");
}

TEST(Claims, PaperLikeDataMakesEveryClaimHoldWithItsNumbers) {
  const auto results = Evaluate("paper-like", PaperLike());
  ASSERT_EQ(results.size(), 10u);
  const char* figures[] = {"n-minus-l",  "fig09-L200",  "fig09-L200", "fig09-L200", "fig11-L200",
                           "fig11-L200", "n-against-c", "fig13",      "fig15",      "max-sigma"};
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(results[i].number, i + 1);
    EXPECT_EQ(results[i].verdict, Verdict::kHolds) << Describe(results);
    EXPECT_FALSE(results[i].statement.empty());
    EXPECT_EQ(results[i].figure, figures[i]);
  }
  // 1: N >= L everywhere, so the margin is the tolerance.
  EXPECT_CONTAINS(results[0].evidence, "min over 1800 runs of N - (L - eps) = 0.5");
  // 2: s = 3 is the best (1 % steps per unit of s elsewhere).
  EXPECT_CONTAINS(results[1].evidence, "at 90 of 90 (100 %) alphas");
  // 3: ratio at alpha = 20 is ceil(200 * 1.025) / 200.
  EXPECT_CONTAINS(results[2].evidence, "max N/T* over 71 alphas >= 20 is 1.025 at alpha = 20");
  EXPECT_CONTAINS(results[2].evidence, "N <= L = 200 at all 26 alphas >= 65");
  EXPECT_CONTAINS(results[3].evidence, "at 0 of 9 consecutive alpha pairs");
  EXPECT_CONTAINS(results[4].evidence, "at 19 of 19 (100 %) alphas < 20");
  EXPECT_CONTAINS(results[4].evidence, "c = 0 (ALG1 s = 3), 0.1, 0.25, 0.5, 1, 2");
  EXPECT_CONTAINS(results[5].evidence, "in 355 of 355 (100 %) pairs");
  EXPECT_CONTAINS(results[5].evidence, "400: 368/1/81");
  // 7: over c >= 0.5, N rises with c at every (L, alpha); below it, N falls towards c = 0.5 under
  // 20 degrees and rises from 20 degrees.
  EXPECT_CONTAINS(results[6].evidence,
                  "judged over c >= 0.5 (at and above the best c of claim 5), c = 0.5, 1, 2: mean "
                  "Spearman correlation of c and N over 180 (L, alpha) is 1 (rule: > 0)");
  const double mean_below = (2 * 71 * 1.0 - 2 * 19 * 1.0) / 180.0;
  char rho[32];
  std::snprintf(rho, sizeof rho, "%.4g", mean_below);
  EXPECT_CONTAINS(results[6].evidence,
                  std::string("not judged, over c <= 0.5, c = 0.1, 0.25, 0.5: mean Spearman "
                              "correlation of c and N over 180 (L, alpha) is ") +
                      rho);
  // 8: N(ALG2 c = 0.5) = 838 and N(ALG1 s = 3) = 2303 at L = 200, alpha = 1.
  EXPECT_CONTAINS(results[7].evidence, "N = 838 for ALG2 c = 0.5 vs 2303 for ALG1 s = 3");
  EXPECT_CONTAINS(results[8].evidence, "max sigma 2 % (ALG2 c = 0.5) vs 5 % (ALG1 s = 3)");
  EXPECT_CONTAINS(results[8].evidence, "from the recorded trajectories");
  EXPECT_CONTAINS(results[9].evidence, "max_sigma = 5 %");
}

TEST(Claims, Claim1FailsForARunFasterThanTheSpeedLimitAndCountsTimeouts) {
  auto specs = PaperLike();
  Find(specs, "alg2", 2.0, 400.0, 80.0).steps = 398;
  Spec& timeout = Find(specs, "alg1", 0.0, 200.0, 3.0);
  timeout.status = "timeout";
  timeout.steps = 100000;
  const auto results = Evaluate("claim1-fails", specs);
  EXPECT_EQ(results[0].verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(results[0].evidence, "= -1.5 at ALG2 s = 3 c = 2, L = 400, alpha = 80");
  EXPECT_CONTAINS(results[0].evidence, "1 runs below");
  EXPECT_CONTAINS(results[0].evidence, "over 1800 runs");
}

TEST(Claims, ErrorRunsAndRunsOutsideTheSettingDoNotCount) {
  auto specs = PaperLike();
  Spec broken = Find(specs, "alg1", 3.0, 200.0, 80.0);
  broken.status = "error";
  broken.steps = 0;  // would break claim 1
  specs.push_back(broken);
  Spec other_world = Find(specs, "alg1", 3.0, 200.0, 70.0);
  other_world.k = 5.0;
  other_world.steps = 1;
  other_world.max_sigma = 50.0;  // would break claim 10
  specs.push_back(other_world);
  const auto results = Evaluate("outside-setting", specs);
  EXPECT_EQ(results[0].verdict, Verdict::kHolds) << results[0].evidence;
  EXPECT_CONTAINS(results[0].evidence, "over 1800 runs");
  EXPECT_EQ(results[9].verdict, Verdict::kHolds) << results[9].evidence;
}

TEST(Claims, Claim2FailsWhenS3IsFarFromTheBestS) {
  auto specs = PaperLike();
  for (Spec& x : specs) {
    if (x.controller == "alg1" && x.s == 3.0 && x.L == 200.0) {
      x.steps = static_cast<int64_t>(std::ceil(static_cast<double>(x.steps) * 1.2));
    }
  }
  const auto r = Evaluate("claim2-s3", specs)[1];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "s = 3 is within 5 % of the best s at 0 of 90 (0 %) alphas");
}

TEST(Claims, Claim2FailsWhenNIsSensitiveToS) {
  auto specs = PaperLike();
  for (Spec& x : specs) {
    if (x.controller == "alg1" && x.s == 0.0 && x.L == 200.0) x.steps *= 2;
  }
  const auto r = Evaluate("claim2-spread", specs)[1];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "has median 107 % (rule: <= 10 %");
  EXPECT_CONTAINS(r.evidence, "slowest s = 0");
  EXPECT_CONTAINS(r.evidence, "at 90 of 90 (100 %) alphas");  // part (b) still holds
}

TEST(Claims, Claim3FailsWhenAlg1MissesTheLowerBoundAt65) {
  auto specs = PaperLike();
  Find(specs, "alg1", 3.0, 200.0, 65.0).steps = 202;
  const auto r = Evaluate("claim3-65", specs)[2];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "N > L = 200 at 1 of 26 alphas >= 65 (alpha = 65), worst N = 202");
  EXPECT_CONTAINS(r.evidence, "max N/T* over 71 alphas >= 20 is 1.025");  // part (a) holds
}

TEST(Claims, Claim3FailsWhenAlg1IsSlowAt30AndThatBeatsMissingData) {
  auto specs = PaperLike();
  Find(specs, "alg1", 3.0, 200.0, 30.0).steps = 240;
  Erase(specs, [](const Spec& x) { return x.controller == "alg1" && x.alpha >= 65.0; });
  const auto r = Evaluate("claim3-30", specs)[2];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "is 1.2 at alpha = 30");
  EXPECT_CONTAINS(r.evidence, "1 exceed it: alpha = 30");
  EXPECT_CONTAINS(r.evidence, "no data: no ALG1 s = 3 runs at L = 200 with alpha >= 65");
}

TEST(Claims, Claim3WithoutTheRunsFrom65DegreesHasNoData) {
  auto specs = PaperLike();
  Erase(specs, [](const Spec& x) { return x.controller == "alg1" && x.alpha >= 65.0; });
  const auto r = Evaluate("claim3-nodata", specs)[2];
  EXPECT_EQ(r.verdict, Verdict::kNoData);
  EXPECT_CONTAINS(r.evidence, "no data: no ALG1 s = 3 runs at L = 200 with alpha >= 65 among the");
}

/// Sets ALG1 s = 3 at L = 200 and `alpha` to the steps closest to ratio * T*.
void SetRatio(std::vector<Spec>& specs, double alpha, double ratio) {
  Spec& x = Find(specs, "alg1", 3.0, 200.0, alpha);
  x.steps = static_cast<int64_t>(std::round(ratio * *x.optimal));
}

TEST(Claims, Claim4FailsWhenSmallAnglesAreNotWorse) {
  auto specs = PaperLike();
  for (int a = 1; a <= 10; ++a) SetRatio(specs, a, 1.02 - 0.001 * a);
  const auto r = Evaluate("claim4-flat", specs)[3];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "vs max over alpha >= 20 1.025 (alpha = 20)");
}

TEST(Claims, Claim4FailsWithInversionsAndSaysWhere) {
  auto specs = PaperLike();
  std::swap(Find(specs, "alg1", 3.0, 200.0, 3.0).steps, Find(specs, "alg1", 3.0, 200.0, 7.0).steps);
  const auto r = Evaluate("claim4-inversions", specs)[3];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence,
                  "at 2 of 9 consecutive alpha pairs in (0, 10] (rule: <= 1): alpha 3 "
                  "-> 4, 6 -> 7");
}

TEST(Claims, Claim4FailsWhenTheDegradationIsNotRapid) {
  auto specs = PaperLike();
  // Linear and slow below 10 degrees (0.01 per degree), against 0.0175 per degree from 20 to 10.
  for (int a = 1; a <= 10; ++a) SetRatio(specs, a, 1.2 + 0.01 * (10 - a));
  const auto r = Evaluate("claim4-slow", specs)[3];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "at 0 of 9 consecutive");
  EXPECT_CONTAINS(r.evidence, "per degree from alpha = 10 down to 1 (1.2 -> 1.29) vs");
}

TEST(Claims, Claim5FailsWhenAnotherCIsBetterBelow20Degrees) {
  auto specs = PaperLike();
  for (int a = 1; a < 20; ++a) {
    Find(specs, "alg2", 1.0, 200.0, a).steps = Find(specs, "alg2", 0.5, 200.0, a).steps - 1;
  }
  const auto r = Evaluate("claim5", specs)[4];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "at 0 of 19 (0 %) alphas < 20 (rule: >= 75 %)");
  EXPECT_CONTAINS(r.evidence, "beaten at alpha = 1 (c = 1: 837 vs 838)");
}

TEST(Claims, Claim6FailsWhenAlg2TiesAlg1) {
  auto specs = PaperLike();
  for (Spec& x : specs) {
    if (x.controller == "alg2" && x.alpha >= 20.0) x.steps = Alg1Steps(x.L, x.alpha);
  }
  const auto r = Evaluate("claim6", specs)[5];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "in 0 of 355 (0 %) pairs, 355 ties, 0 worse");
  EXPECT_CONTAINS(r.evidence, "400: 13/356/81");
}

TEST(Claims, Claim7FailsWhenLargerCIsFaster) {
  auto specs = PaperLike();
  for (Spec& x : specs) {
    if (x.controller == "alg2") {
      x.steps = Alg1Steps(x.L, x.alpha) + 40 - static_cast<int64_t>(std::round(10.0 * x.c));
    }
  }
  const auto r = Evaluate("claim7", specs)[6];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence,
                  "over 180 (L, alpha) is -1 (rule: > 0); positive at 0, negative at "
                  "180");
}

/// Sets every ALG2 run's steps to its ALG1 s = 3 steps plus offset(c) (ALG1 as c = 0 stays the
/// slowest below 20 degrees, so claim 5 compares c = 0.5 with the other c only).
void SetAlg2Offsets(std::vector<Spec>& specs, const std::function<int64_t(double)>& offset) {
  for (Spec& x : specs) {
    if (x.controller != "alg2") continue;
    const int64_t base =
        x.alpha < 20.0 ? Alg2Steps(x.L, x.alpha, 0.5) : Alg1Steps(x.L, x.alpha) + 1;
    x.steps = base + offset(x.c);
  }
}

// The paper's picture: N falls as c grows towards the best c = 0.5, then rises. Over every c the
// rank correlation is negative (-0.6), which made claims 5 and 7 contradict each other by
// construction; judged at and above the best c, as the paper states it, both hold.
TEST(Claims, Claim7IsJudgedAtAndAboveTheBestCSoClaims5And7BothHold) {
  auto specs = PaperLike();
  SetAlg2Offsets(specs, [](double c) {
    return c < 0.2 ? 8 : c < 0.3 ? 5 : c < 0.6 ? 0 : c < 1.5 ? 2 : 4;  // c = 0.1, 0.25, 0.5, 1, 2
  });
  const auto results = Evaluate("claim7-valley", specs);
  EXPECT_EQ(results[4].verdict, Verdict::kHolds) << results[4].evidence;
  EXPECT_EQ(results[6].verdict, Verdict::kHolds) << results[6].evidence;
  EXPECT_CONTAINS(results[6].evidence,
                  "c = 0.5, 1, 2: mean Spearman correlation of c and N over 180 (L, alpha) is 1 "
                  "(rule: > 0); positive at 180, negative at 0");
  EXPECT_CONTAINS(results[6].evidence,
                  "over c <= 0.5, c = 0.1, 0.25, 0.5: mean Spearman correlation of c and N over "
                  "180 (L, alpha) is -1; positive at 0, negative at 180");
}

// The other way round: N rises with c up to 0.5 and falls beyond it. Over every c the correlation
// is positive (0.3), but larger c does not increase N beyond the best c: the claim fails.
TEST(Claims, Claim7FailsWhenNFallsAboveTheBestCWhateverItDoesBelow) {
  auto specs = PaperLike();
  SetAlg2Offsets(specs, [](double c) {
    return c < 0.2 ? 0 : c < 0.3 ? 2 : c < 0.6 ? 4 : c < 1.5 ? 3 : 1;
  });
  const auto r = Evaluate("claim7-peak", specs)[6];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold) << r.evidence;
  EXPECT_CONTAINS(r.evidence, "over 180 (L, alpha) is -1 (rule: > 0)");
  EXPECT_CONTAINS(r.evidence,
                  "over c <= 0.5, c = 0.1, 0.25, 0.5: mean Spearman correlation of c "
                  "and N over 180 (L, alpha) is 1");
}

TEST(Claims, Claim7LeavesOutConstantGroups) {
  auto specs = PaperLike();
  for (Spec& x : specs) {
    if (x.controller == "alg2" && x.L == 400.0) x.steps = 400;
  }
  const auto r = Evaluate("claim7-constant", specs)[6];
  EXPECT_EQ(r.verdict, Verdict::kHolds);
  EXPECT_CONTAINS(r.evidence, "over 90 (L, alpha)");
  EXPECT_CONTAINS(r.evidence, "90 with constant N left out");
}

TEST(Claims, Claim8FailsWhenAlg2IsOnlyABitFaster) {
  auto specs = PaperLike();
  Find(specs, "alg2", 0.5, 200.0, 1.0).steps = 2073;  // 0.9 * 2303
  const auto r = Evaluate("claim8", specs)[7];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "N = 2073 for ALG2 c = 0.5 vs 2303 for ALG1 s = 3, a factor 0.9001");
}

TEST(Claims, Claim9FailsWhenAlg2HasTheLargerSigmaInOneCase) {
  auto specs = PaperLike();
  Find(specs, "alg2", 0.5, 400.0, 45.0).sigma_trajectory = {0.0, 6.0, 1.0};
  const auto r = Evaluate("claim9", specs)[8];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence, "L = 200, alpha = 1: max sigma 2 % (ALG2 c = 0.5) vs 5 %");
  EXPECT_CONTAINS(r.evidence, "L = 400, alpha = 45: max sigma 6 % (ALG2 c = 0.5) vs 5 %");
}

TEST(Claims, Claim9WithoutTrajectoriesUsesTheRunsMaxSigmaAndSaysSo) {
  auto specs = PaperLike();
  for (Spec& x : specs) x.sigma_trajectory.clear();
  Find(specs, "alg2", 0.5, 200.0, 1.0).max_sigma = 1.5;
  const auto r = Evaluate("claim9-runs", specs)[8];
  EXPECT_EQ(r.verdict, Verdict::kHolds);
  EXPECT_CONTAINS(r.evidence, "max sigma 1.5 % (ALG2 c = 0.5) vs 5 % (ALG1 s = 3)");
  EXPECT_CONTAINS(r.evidence, "from runs.max_sigma/mean_sigma: no recorded trajectory for either");
}

TEST(Claims, Claim10FailsForOneRunAbove10PercentAndSaysWhere) {
  auto specs = PaperLike();
  Find(specs, "alg1", 1.0, 400.0, 2.0).max_sigma = 12.5;
  const auto r = Evaluate("claim10", specs)[9];
  EXPECT_EQ(r.verdict, Verdict::kDoesNotHold);
  EXPECT_CONTAINS(r.evidence,
                  "max_sigma = 12.5 % (||x_R|| = 12.5 with l = 100) at ALG1 s = 1, "
                  "L = 400, alpha = 2");
  EXPECT_CONTAINS(r.evidence, "1 runs above 10 %");
}

TEST(Claims, WithoutAlg2TheAlg2ClaimsHaveNoDataAndTheOthersStillHold) {
  auto specs = PaperLike();
  Erase(specs, [](const Spec& x) { return x.controller == "alg2"; });
  const auto results = Evaluate("no-alg2", specs);
  for (int n : {1, 2, 3, 4, 10}) EXPECT_EQ(results[n - 1].verdict, Verdict::kHolds) << n;
  for (int n : {5, 6, 7, 8, 9}) {
    EXPECT_EQ(results[n - 1].verdict, Verdict::kNoData) << n;
    EXPECT_CONTAINS(results[n - 1].evidence, "no data: no ");
  }
  EXPECT_CONTAINS(results[7].evidence,
                  "no ALG2 s = 3 c = 0.5 run at L = 200, alpha = 1 among "
                  "the 900 runs of experiment 1 in the claims' setting");
  EXPECT_CONTAINS(results[8].evidence, "no ALG2 s = 3 c = 0.5 run at L = 400, alpha = 45");
}

TEST(Claims, WithoutTheAlpha1RunsClaims8And9SayWhatIsMissing) {
  auto specs = PaperLike();
  Erase(specs, [](const Spec& x) { return x.alpha == 1.0 && x.L == 200.0; });
  const auto results = Evaluate("no-alpha1", specs);
  EXPECT_EQ(results[7].verdict, Verdict::kNoData);
  EXPECT_CONTAINS(results[7].evidence,
                  "no ALG1 s = 3 and no ALG2 s = 3 c = 0.5 run at L = 200, alpha = 1");
  EXPECT_EQ(results[8].verdict, Verdict::kNoData);  // the other case holds, this one is missing
  EXPECT_CONTAINS(results[8].evidence, "L = 400, alpha = 45: max sigma 2 %");
}

TEST(Claims, WithoutOptimalTimesTheRatioClaimsHaveNoData) {
  auto specs = PaperLike();
  for (Spec& x : specs) x.optimal.reset();
  const auto results = Evaluate("no-solver", specs);
  EXPECT_EQ(results[2].verdict, Verdict::kNoData);
  EXPECT_CONTAINS(results[2].evidence, "has an optimal time");
  EXPECT_EQ(results[3].verdict, Verdict::kNoData);
  EXPECT_CONTAINS(results[3].evidence, "no ALG1 s = 3 runs with an optimal time at L = 200");
  EXPECT_EQ(results[0].verdict, Verdict::kHolds);
  EXPECT_EQ(results[7].verdict, Verdict::kHolds);
}

TEST(Claims, AnExperimentWithoutRunsHasNoDataEverywhere) {
  const auto results = Evaluate("empty", {});
  for (const ClaimResult& r : results) {
    EXPECT_EQ(r.verdict, Verdict::kNoData) << r.number;
    EXPECT_CONTAINS(r.evidence, "experiment 1 has no runs");
  }
}

TEST(Claims, RunsOfAnotherSettingGiveNoDataNamingWhy) {
  auto specs = PaperLike();
  for (Spec& x : specs) x.k = 5.0;
  const auto results = Evaluate("k5", specs);
  for (const ClaimResult& r : results) {
    EXPECT_EQ(r.verdict, Verdict::kNoData) << r.number;
    EXPECT_CONTAINS(r.evidence,
                    "experiment 1 has no runs in the claims' setting: of its 1800 runs, "
                    "1800 have world.k != 10");
  }
}

TEST(Claims, OnlyTheGivenExperimentCountsAndAnUnknownOneHasNoData) {
  auto bad = PaperLike();
  Find(bad, "alg1", 0.0, 200.0, 50.0).steps = 10;
  const std::string db = WriteDb("two-experiments", {PaperLike(), bad});
  EXPECT_EQ(EvaluateClaims(db, 1)[0].verdict, Verdict::kHolds);
  EXPECT_EQ(EvaluateClaims(db, 2)[0].verdict, Verdict::kDoesNotHold);
  const auto unknown = EvaluateClaims(db, 42);
  ASSERT_EQ(unknown.size(), 10u);
  for (const ClaimResult& r : unknown) {
    EXPECT_EQ(r.verdict, Verdict::kNoData);
    EXPECT_CONTAINS(r.evidence, "has no experiment 42 (it holds: 1, 2)");
  }
}

TEST(Claims, AMissingOrForeignFileThrowsNamingIt) {
  const std::string missing = Dir() + "/does-not-exist.db";
  try {
    EvaluateClaims(missing, 1);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_CONTAINS(e.what(), missing);
  }
  EXPECT_FALSE(std::filesystem::exists(missing));  // read-only: nothing created
  const std::string text = Dir() + "/not-a-db.db";
  std::ofstream(text) << "this is not an SQLite file, just some text that is long enough\n";
  try {
    EvaluateClaims(text, 1);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_CONTAINS(e.what(), text);
  }
}

}  // namespace
}  // namespace ladder::reports
