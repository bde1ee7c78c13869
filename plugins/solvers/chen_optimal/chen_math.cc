#include "chen_math.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_ellint.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace ladder::chen {
namespace {

constexpr double kPi = std::numbers::pi;

double Check(int status, const gsl_sf_result& r, const char* what, double phi, double k) {
  if (status != GSL_SUCCESS || !std::isfinite(r.val)) {
    throw std::domain_error(std::string(what) + "(phi = " + std::to_string(phi) +
                            ", k = " + std::to_string(k) + "): " + gsl_strerror(status));
  }
  return r.val;
}

// Splits phi = n pi + r with |r| <= pi/2: every one of F, E, D grows by twice its complete
// integral per half turn, because its integrand has period pi.
struct Reduced {
  double n;
  double r;
};
Reduced ReducePhi(double phi) {
  const double n = std::nearbyint(phi / kPi);
  return {n, phi - n * kPi};
}

}  // namespace

namespace {

using PartIntegral = int (*)(double phi, double k, gsl_mode_t mode, gsl_sf_result* result);
using WholeIntegral = int (*)(double k, gsl_mode_t mode, gsl_sf_result* result);

enum class Kind { kF, kE, kD };

// F, E or D of any phi, with the complete integral of the last modulus remembered per kind.
// Both ends of an interval, and the grid's deltas at one c, need the same complete integral;
// GSL computes it (another Carlson integral) in full every time. Reuse gives the same bits: it is
// the same function of the same k.
class Integrals {
 public:
  double Value(Kind kind, double phi, double k) {
    static constexpr std::array<PartIntegral, 3> kPart = {&gsl_sf_ellint_F_e, &gsl_sf_ellint_E_e,
                                                          &gsl_sf_ellint_D_e};
    static constexpr std::array<const char*, 3> kName = {"F", "E", "D"};
    const auto i = static_cast<size_t>(kind);
    const Reduced p = ReducePhi(phi);
    gsl_sf_result r;
    const double value = Check(kPart[i](p.r, k, GSL_PREC_DOUBLE, &r), r, kName[i], phi, k);
    if (p.n == 0.0) return value;
    return value + 2.0 * p.n * Complete(i, phi, k);
  }

 private:
  double Complete(size_t i, double phi, double k) {
    static constexpr std::array<WholeIntegral, 3> kWhole = {
        &gsl_sf_ellint_Kcomp_e, &gsl_sf_ellint_Ecomp_e, &gsl_sf_ellint_Dcomp_e};
    static constexpr std::array<const char*, 3> kName = {"F", "E", "D"};
    Entry& e = complete_[i];
    if (!(e.k == k)) {  // also when nothing is remembered yet (NaN)
      gsl_sf_result complete{0.0, 0.0};
      e.value = Check(kWhole[i](k, GSL_PREC_DOUBLE, &complete), complete, kName[i], phi, k);
      e.k = k;
    }
    return e.value;
  }

  struct Entry {
    double k = std::numeric_limits<double>::quiet_NaN();
    double value = 0.0;
  };
  std::array<Entry, 3> complete_;
};

}  // namespace

double EllipticF(double phi, double k) {
  return Integrals().Value(Kind::kF, phi, k);
}

double EllipticE(double phi, double k) {
  return Integrals().Value(Kind::kE, phi, k);
}

double EllipticD(double phi, double k) {
  return Integrals().Value(Kind::kD, phi, k);
}

bool Theorem1Holds(double a, double b, double L) {
  if (!(0.0 < a && a < b && b < kPi)) return false;
  // Compare logarithms: e^{2L} overflows for long instances long before the comparison matters.
  return std::log(std::tan(b / 2.0)) <= std::log(std::tan(a / 2.0)) + 2.0 * L;
}

namespace {

double WrapAngle(double x) {
  double w = std::remainder(x, 2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

// For k >= 1 the integrands are real only where k |sin(phi)| < 1, so an interval must lie inside
// one cell (m pi - asin(1/k), m pi + asin(1/k)); its ends shifted by m pi (the integrands have
// period pi) are then in GSL's range |phi| <= pi/2.
struct Cell {
  bool inside;
  double r1, r2;
};
Cell CellOf(double phi1, double phi2, double k) {
  const double m = std::nearbyint(0.5 * (phi1 + phi2) / kPi);
  const double r1 = phi1 - m * kPi, r2 = phi2 - m * kPi;
  const double edge = std::asin(1.0 / k);
  return {r1 > -edge && r2 < edge, r1, r2};
}

// Equations (12)-(14) of one instance (a, b, L), in the cancellation-free form of
// docs/reference-solver.md section 8. The search evaluates them about a thousand times per
// instance; what does not depend on (c, delta) is computed once, and the complete integrals are
// shared, with the same arithmetic in the same order as a single evaluation, so every value is
// the same to the last bit.
class Equations {
 public:
  Equations(double a, double b, double L)
      : a_(a),
        b_(b),
        L_(L),
        half_cos_(0.5 * (std::cos(a) - std::cos(b))),
        half_sin_(0.5 * (std::sin(a) - std::sin(b))) {}

  double a() const { return a_; }
  double b() const { return b_; }
  double L() const { return L_; }
  double half_cos() const { return half_cos_; }
  double half_sin() const { return half_sin_; }

  Eigen::Vector2d Residual(double c, double delta) {
    const double sa = std::sin(a_ + delta), sb = std::sin(b_ + delta);
    const double root_a = std::sqrt(std::max(0.0, 1.0 - c * c * sa * sa));
    const double root_b = std::sqrt(std::max(0.0, 1.0 - c * c * sb * sb));
    // P = [sqrt(1 - c^2 sin^2(a+d)) - sqrt(1 - c^2 sin^2(b+d))] / (2c), rationalised.
    const double P = c * (sb * sb - sa * sa) / (2.0 * (root_a + root_b));
    // Q = [F(b+d) - F(a+d) - E(b+d) + E(a+d)] / (2c) = c [D(b+d) - D(a+d)] / 2.
    const double Q = 0.5 * c * Interval(Kind::kD, a_ + delta, b_ + delta, c);
    const double cd = std::cos(delta), sd = std::sin(delta);
    return Eigen::Vector2d(half_cos_ + cd * P + sd * Q - L_, half_sin_ - sd * P + cd * Q);
  }

  double Time(double c, double delta) {
    return 0.5 * Interval(Kind::kF, a_ + delta, b_ + delta, c);
  }

 private:
  // F, E or D integrated from phi1 to phi2 (phi1 < phi2) with modulus k > 0.
  double Interval(Kind kind, double phi1, double phi2, double k) {
    if (k < 1.0) return integrals_.Value(kind, phi2, k) - integrals_.Value(kind, phi1, k);
    const Cell cell = CellOf(phi1, phi2, k);
    // Outside the cell the ladder would reach theta' = 0: no such motion. Reported as NaN, not
    // as an exception, because the root finder probes such points all the time.
    if (!cell.inside) return std::numeric_limits<double>::quiet_NaN();
    return integrals_.Value(kind, cell.r2, k) - integrals_.Value(kind, cell.r1, k);
  }

  double a_, b_, L_;
  double half_cos_, half_sin_;  // 0.5 (cos a - cos b), 0.5 (sin a - sin b)
  Integrals integrals_;
};

}  // namespace

Eigen::Vector2d Theorem2Residual(double c, double delta, double a, double b, double L) {
  return Equations(a, b, L).Residual(c, delta);
}

double Theorem2Time(double c, double delta, double a, double b) {
  return Equations(a, b, 0.0).Time(c, delta);
}

namespace {

// The unknowns of the root finder are w and delta, with c = 1 + side * e^w: the side of c = 1 is
// fixed per start (side -1: 0 < c < 1, side +1: c > 1). Near the Theorem 1 boundary the roots
// have 1 - c of 1e-6 or less, and the equations are smooth in log|1 - c|, not in c.
double CFromW(double w, double side) {
  return 1.0 + side * std::exp(w);
}
double WFromC(double c) {
  return std::log(std::abs(1.0 - c));
}

// A starting point of the root finder. `r` is the residual at (c, delta) when the grid has
// evaluated it (`known`).
struct Start {
  double norm, c, delta;
  Eigen::Vector2d r = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool known = false;
};

bool SameBits(double x, double y) {
  return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y);
}

struct RootProblem {
  Equations* equations;
  double side;
  // The solver's first evaluation is at the start, and c = 1 - e^w of w = log(1 - c) gives c
  // back exactly for most grid values: the grid's residual there is then the same value.
  const Start* start;
};

int RootFunction(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto* p = static_cast<const RootProblem*>(params);
  const double c = CFromW(gsl_vector_get(x, 0), p->side);
  if (!(c > 0.0 && std::isfinite(c) && c != 1.0)) return GSL_EDOM;
  const double delta = gsl_vector_get(x, 1);
  try {
    const bool at_start = p->start != nullptr && p->start->known && SameBits(c, p->start->c) &&
                          SameBits(delta, p->start->delta);
    const Eigen::Vector2d r = at_start ? p->start->r : p->equations->Residual(c, delta);
    if (!std::isfinite(r.x()) || !std::isfinite(r.y())) return GSL_EDOM;
    gsl_vector_set(f, 0, r.x());
    gsl_vector_set(f, 1, r.y());
    return GSL_SUCCESS;
  } catch (const std::domain_error&) {
    return GSL_EDOM;
  }
}

bool ByNorm(const Start& x, const Start& y) {
  return x.norm < y.norm;
}

// (12)-(13) at a grid point with its max norm; the norm is NaN when the point is not a start (no
// motion, or GSL refused).
Start GridPoint(Equations& eq, double c, double delta) {
  Start s{std::numeric_limits<double>::quiet_NaN(), c, delta};
  try {
    s.r = eq.Residual(c, delta);
    s.norm = s.r.lpNorm<Eigen::Infinity>();
    s.known = true;
  } catch (const std::domain_error&) {
  }
  return s;
}

// The grid of starting points (c values times equally spaced deltas), and which of its points
// have the smallest residuals: the search refines those. The plain way evaluates the residual
// at every point and sorts; that is most of the search's time, and nearly every point is far
// from a root. Here a point is evaluated only if a lower bound on its residual, cheap and proven
// (below), does not already exceed the residual of `starts` points evaluated exactly. The
// points kept, their residuals and their order are the plain way's, unless two of them have
// the same residual (the plain way's sort then orders them in a way only the whole grid
// decides); the caller checks whether such an order can matter, and asks for the plain way.
class Grid {
 public:
  Grid(Equations& eq, const SearchGrid& search)
      : eq_(eq), search_(search), columns_(static_cast<size_t>(search.delta_count)) {
    points_.assign(search.c_values.size() * columns_, Start{kNotEvaluated, 0.0, 0.0});
  }

  double Delta(size_t j) const {
    return -kPi + 2.0 * kPi * static_cast<int>(j) / search_.delta_count;
  }

  // The plain way: every point, in order, sorted by residual; the best `starts`.
  std::vector<Start> Plain() {
    std::vector<Start> grid;
    grid.reserve(points_.size());
    for (size_t i = 0; i < search_.c_values.size(); ++i) {
      for (size_t j = 0; j < columns_; ++j) {
        const Start& s = Point(i, j);
        if (std::isfinite(s.norm)) grid.push_back(s);
      }
    }
    std::sort(grid.begin(), grid.end(), ByNorm);
    if (grid.size() > search_.starts) grid.resize(search_.starts);
    return grid;
  }

  // The same points found by bounds, in the same order except among points of equal residual,
  // and followed by any points whose residual equals that of the last one.
  std::vector<Start> Bounded();

 private:
  static constexpr double kNotEvaluated = -1.0;

  const Start& Point(size_t i, size_t j) {
    Start& s = points_[i * columns_ + j];
    if (s.norm == kNotEvaluated) s = GridPoint(eq_, search_.c_values[i], Delta(j));
    return s;
  }

  Equations& eq_;
  const SearchGrid& search_;
  size_t columns_;
  std::vector<Start> points_;  // norm kNotEvaluated: not yet; NaN: not a start
};

std::vector<Start> Grid::Bounded() {
  if (search_.starts == 0) return {};
  // Per delta: what the bound needs of the angles.
  struct Angles {
    double delta, cd, sd, sa, sb, s2a, s2b, span;
  };
  std::vector<Angles> angles(columns_);
  for (size_t j = 0; j < columns_; ++j) {
    Angles& g = angles[j];
    g.delta = Delta(j);
    g.cd = std::cos(g.delta);
    g.sd = std::sin(g.delta);
    const double phi1 = eq_.a() + g.delta, phi2 = eq_.b() + g.delta;
    g.sa = std::sin(phi1);
    g.sb = std::sin(phi2);
    g.s2a = std::sin(2.0 * phi1);
    g.s2b = std::sin(2.0 * phi2);
    g.span = phi2 - phi1;
  }
  // A lower bound on the max norm of (r1, r2) at every point that may be a start. For 0 < c < 1,
  // Q = (c/2) I with I = integral of sin^2 / sqrt(1 - c^2 sin^2) from a + delta to b + delta, and
  // 1 <= 1/sqrt(1 - c^2 sin^2) <= 1/sqrt(1 - c^2) gives S <= I <= S / sqrt(1 - c^2) with
  // S = integral of sin^2 = span/2 - (sin 2(b+delta) - sin 2(a+delta))/4, in closed form; P is
  // exact. So r1 = half_cos + cos(delta) P - L + sin(delta) Q and r2 = half_sin - sin(delta) P +
  // cos(delta) Q lie in intervals, and the bound is the larger distance of those from 0. A
  // margin of 1e-9 of the terms' size covers the rounding of both the bound and the residual
  // (GSL's integrals are good to about 1e-15). For c >= 1 there is no bound: a point inside its
  // cell is evaluated, and a point outside is no start (the residual is NaN there).
  struct Candidate {
    double bound;
    size_t index;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(points_.size());
  for (size_t i = 0; i < search_.c_values.size(); ++i) {
    const double c = search_.c_values[i];
    for (size_t j = 0; j < columns_; ++j) {
      const Angles& g = angles[j];
      const size_t index = i * columns_ + j;
      if (!(c > 0.0 && c < 1.0)) {
        if (c >= 1.0 && !CellOf(eq_.a() + g.delta, eq_.b() + g.delta, c).inside) {
          points_[index].norm = std::numeric_limits<double>::quiet_NaN();
          continue;
        }
        candidates.push_back({-std::numeric_limits<double>::infinity(), index});
        continue;
      }
      const double root_a = std::sqrt(std::max(0.0, 1.0 - c * c * g.sa * g.sa));
      const double root_b = std::sqrt(std::max(0.0, 1.0 - c * c * g.sb * g.sb));
      const double P = c * (g.sb * g.sb - g.sa * g.sa) / (2.0 * (root_a + root_b));
      const double S = std::max(0.0, 0.5 * g.span - 0.25 * (g.s2b - g.s2a));
      const double q_low = 0.5 * c * S, q_high = q_low / std::sqrt(1.0 - c * c);
      const double base1 = eq_.half_cos() + g.cd * P - eq_.L();
      const double base2 = eq_.half_sin() - g.sd * P;
      auto distance = [](double base, double f, double lo, double hi) {
        const double x = base + f * lo, y = base + f * hi;
        return std::max({0.0, std::min(x, y), -std::max(x, y)});
      };
      const double bound =
          std::max(distance(base1, g.sd, q_low, q_high), distance(base2, g.cd, q_low, q_high));
      const double margin = 1e-9 * (1.0 + std::abs(eq_.L()) + std::abs(P) + q_high);
      // A NaN bound (it cannot arise from the terms above, but it would break the ordering below)
      // means the point is evaluated.
      const double key = bound - margin;
      candidates.push_back(
          {std::isnan(key) ? -std::numeric_limits<double>::infinity() : key, index});
    }
  }
  // Evaluate the `starts` points of smallest bound, then every other point whose bound does not
  // exceed the residual of the `starts`-th best point evaluated so far (a threshold that only
  // falls). A point left out has a residual above that threshold, so it is not among the best.
  const size_t want = search_.starts;
  std::vector<Start> evaluated;
  std::vector<double> best;  // the smallest finite residuals so far, at most `want`, sorted
  auto evaluate = [&](const Candidate& cand) {
    const Start& s = Point(cand.index / columns_, cand.index % columns_);
    const double n = s.norm;
    if (!std::isfinite(n)) return;
    evaluated.push_back(s);
    if (best.size() < want || n < best.back()) {
      best.insert(std::upper_bound(best.begin(), best.end(), n), n);
      if (best.size() > want) best.pop_back();
    }
  };
  auto threshold = [&] {
    return best.size() < want ? std::numeric_limits<double>::infinity() : best.back();
  };
  const size_t first = std::min(want, candidates.size());
  std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(first),
                   candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
  for (size_t k = 0; k < first; ++k) evaluate(candidates[k]);
  for (size_t k = first; k < candidates.size(); ++k) {
    if (!(candidates[k].bound > threshold())) evaluate(candidates[k]);
  }
  std::sort(evaluated.begin(), evaluated.end(), ByNorm);
  // Points of the same residual as the last one kept stay too: which of them the plain way
  // keeps depends on its sort (see FindExtremals).
  size_t keep = std::min(want, evaluated.size());
  while (keep > 0 && keep < evaluated.size() && evaluated[keep].norm == evaluated[keep - 1].norm) {
    ++keep;
  }
  evaluated.resize(keep);
  return evaluated;
}

// Where one start's hybrid iteration ends: a candidate (c, delta), or nothing.
struct Outcome {
  bool candidate = false;
  double c = 0.0, delta = 0.0;
};

class RootSearch {
 public:
  RootSearch(Equations& eq, double tolerance)
      : eq_(eq),
        tolerance_(tolerance),
        problem_{&eq, -1.0, nullptr},
        function_{&RootFunction, 2, &problem_},
        solver_(gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 2),
                &gsl_multiroot_fsolver_free),
        x_(gsl_vector_alloc(2), &gsl_vector_free) {}

  // The iteration from one start is a fixed function of the start; each start's outcome is
  // remembered, so ordering the same starts again costs nothing.
  Outcome Run(const Start& s) {
    for (const auto& [c, delta, outcome] : done_) {
      if (c == s.c && delta == s.delta) return outcome;
    }
    const Outcome o = Iterate(s);
    done_.push_back({s.c, s.delta, o});
    return o;
  }

 private:
  Outcome Iterate(const Start& s) {
    Outcome o;
    problem_.side = s.c < 1.0 ? -1.0 : 1.0;
    problem_.start = &s;  // read only during this iteration, replaced by the next start
    gsl_vector_set(x_.get(), 0, WFromC(s.c));
    gsl_vector_set(x_.get(), 1, s.delta);
    if (gsl_multiroot_fsolver_set(solver_.get(), &function_, x_.get()) != GSL_SUCCESS) return o;
    int status = GSL_CONTINUE;
    for (int iteration = 0; iteration < 200 && status == GSL_CONTINUE; ++iteration) {
      if (gsl_multiroot_fsolver_iterate(solver_.get()) != GSL_SUCCESS) break;
      status = gsl_multiroot_test_residual(solver_.get()->f, tolerance_);
    }
    // Near c = 1 the equations are so steep that rounding c to a double alone leaves residuals
    // up to about 1e-7, and the solver stops there ("no progress"). Such a point is still a
    // candidate: integrating its motion decides whether it is accepted.
    if (status != GSL_SUCCESS &&
        gsl_multiroot_test_residual(solver_.get()->f, 1e-6 * std::max(1.0, eq_.L())) !=
            GSL_SUCCESS) {
      return o;
    }
    o.c = CFromW(gsl_vector_get(solver_.get()->x, 0), problem_.side);
    o.delta = WrapAngle(gsl_vector_get(solver_.get()->x, 1));
    o.candidate = o.c > 0.0 && std::isfinite(o.c) && o.c != 1.0;
    return o;
  }

  struct Done {
    double c, delta;
    Outcome outcome;
  };
  Equations& eq_;
  double tolerance_;
  RootProblem problem_;
  gsl_multiroot_function function_;
  std::unique_ptr<gsl_multiroot_fsolver, decltype(&gsl_multiroot_fsolver_free)> solver_;
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x_;
  std::vector<Done> done_;
};

// Adds a start's candidate to `found` unless it repeats one found before (c within 1e-9
// relative and delta within 1e-9) or its time is not a finite positive number. Returns whether
// it was added. The time is computed only for a candidate that is new.
bool Collect(Equations& eq, const Outcome& o, std::vector<Extremal>* found) {
  if (!o.candidate) return false;
  const bool duplicate = std::any_of(found->begin(), found->end(), [&](const Extremal& f) {
    return std::abs(f.c - o.c) < 1e-9 * std::max(1.0, o.c) &&
           std::abs(WrapAngle(f.delta - o.delta)) < 1e-9;
  });
  if (duplicate) return false;
  Extremal e;
  e.c = o.c;
  e.delta = o.delta;
  try {
    e.time = eq.Time(e.c, e.delta);
    e.residual = eq.Residual(e.c, e.delta).lpNorm<Eigen::Infinity>();
  } catch (const std::domain_error&) {
    return false;
  }
  if (!std::isfinite(e.time) || e.time <= 0.0) return false;
  found->push_back(e);
  return true;
}

}  // namespace

std::vector<Extremal> FindExtremals(double a, double b, double L, const SearchGrid& search) {
  Equations eq(a, b, L);
  // Starting points: c from pure rotation about the centre (c -> 0) through almost the Theorem 1
  // motion (c -> 1, delta -> pi/2) to motions that turn little and glide along the ladder
  // (c > 1), delta all round; the best few by residual are refined.
  Grid grid(eq, search);
  std::vector<Start> starts = search.bounded ? grid.Bounded() : grid.Plain();
  const size_t grid_starts = starts.size();
  // For c -> 1 the motion lingers, gliding along its own axis, where sin(theta + delta) = +-1;
  // the roots' basins in delta are then far narrower than any fixed grid. Start with the
  // lingering angle theta* = +-pi/2 - delta at several places between a and b.
  std::vector<Start> lingering;
  for (double gap : search.linger_gaps) {
    for (int j = 0; j <= search.linger_positions; ++j) {
      const double theta = a + (b - a) * j / search.linger_positions;
      for (double cell : {kPi / 2, -kPi / 2}) {
        const double delta = WrapAngle(cell - theta);
        const Start s = GridPoint(eq, 1.0 - gap, delta);
        if (std::isfinite(s.norm)) lingering.push_back(s);
      }
    }
  }
  std::sort(lingering.begin(), lingering.end(), ByNorm);
  if (lingering.size() > search.linger_starts) lingering.resize(search.linger_starts);
  // Near c = 0 (instances close to a pure rotation about the midpoint) the residual is
  // r0 + c g(delta) to first order; start where c g(delta) best cancels r0.
  const Eigen::Vector2d r0 = eq.Residual(0.0, 0.0);
  std::vector<Start> small;
  constexpr double kProbe = 1e-6;
  for (int j = 0; j < search.delta_count; ++j) {
    const double delta = -kPi + 2.0 * kPi * j / search.delta_count;
    const Eigen::Vector2d g = (eq.Residual(kProbe, delta) - r0) / kProbe;
    const double c = -g.dot(r0) / g.squaredNorm();
    if (std::isfinite(c) && c > 0.0 && c < 0.5) {
      small.push_back({(r0 + c * g).norm(), c, delta});
    }
  }
  std::sort(small.begin(), small.end(), ByNorm);
  if (small.size() > search.small_starts) small.resize(search.small_starts);
  auto append = [](std::vector<Start>& to, const std::vector<Start>& more) {
    to.insert(to.end(), more.begin(), more.end());
  };
  append(starts, lingering);
  append(starts, small);

  const double tolerance = 1e-12 * std::max(1.0, L);
  RootSearch roots(eq, tolerance);
  // Every start, in order; a candidate that repeats an earlier one is dropped, so the order
  // decides which of two nearly equal candidates is kept.
  auto search_all = [&](const std::vector<Start>& order, std::vector<bool>* added) {
    std::vector<Extremal> found;
    // c = 0, the pure rotation about the ladder's midpoint, is a root only on special instances
    // and lies outside the solver's c > 0; it is checked directly.
    const double r0_norm = r0.lpNorm<Eigen::Infinity>();
    if (r0_norm <= 1e3 * tolerance) {
      Extremal rotation;
      rotation.time = 0.5 * (b - a);
      rotation.residual = r0_norm;
      found.push_back(rotation);
    }
    for (const Start& s : order) {
      const bool a_new_one = Collect(eq, roots.Run(s), &found);
      if (added != nullptr) added->push_back(a_new_one);
    }
    return found;
  };
  std::vector<bool> added;
  std::vector<Extremal> found = search_all(starts, &added);
  // Grid points of equal residual are in an order of this search's own, not the plain way's,
  // and at the end all of them are taken where the plain way takes some. Neither can matter if
  // none of them added a candidate: what a start adds is a fixed function of the start and of
  // what was found before it, so each of them, taken in any order or not at all, adds nothing to
  // what was found before all of them. Otherwise the plain way's order is computed and the
  // starts are taken again in it (their outcomes are remembered).
  bool ambiguous = false;
  for (size_t k = 0; search.bounded && k + 1 < grid_starts; ++k) {
    if (starts[k].norm == starts[k + 1].norm && (added[k] || added[k + 1])) ambiguous = true;
  }
  if (ambiguous) {
    std::vector<Start> plain = grid.Plain();
    append(plain, lingering);
    append(plain, small);
    found = search_all(plain, nullptr);
  }
  std::sort(found.begin(), found.end(), [](const Extremal& x, const Extremal& y) {
    return x.time != y.time ? x.time < y.time : x.delta < y.delta;
  });
  return found;
}

namespace {

struct OdeParams {
  double c, delta;
};

// State: x, y (robot B), theta, ax, ay (robot A, integrated from its own velocity).
void Velocities(const double y[5], const OdeParams& p, double dydt[5]) {
  const double theta = y[2];
  const double s = std::sin(theta + p.delta);
  const double theta_dot = 2.0 * std::sqrt(std::max(0.0, 1.0 - p.c * p.c * s * s));  // (11)
  const double st = std::sin(theta), ct = std::cos(theta);
  dydt[0] = 0.5 * theta_dot * st + p.c * ct * s;   // (9)
  dydt[1] = -0.5 * theta_dot * ct + p.c * st * s;  // (10)
  dydt[2] = theta_dot;
  dydt[3] = dydt[0] - theta_dot * st;  // A = B + (cos theta, sin theta)
  dydt[4] = dydt[1] + theta_dot * ct;
}

int OdeFunction(double, const double y[], double dydt[], void* params) {
  Velocities(y, *static_cast<const OdeParams*>(params), dydt);
  return GSL_SUCCESS;
}

void Measure(const double y[5], const double dydt[5], MotionCheck* check) {
  const double speed_b = std::hypot(dydt[0], dydt[1]);
  const double speed_a = std::hypot(dydt[3], dydt[4]);
  check->speed_error =
      std::max({check->speed_error, std::abs(speed_b - 1.0), std::abs(speed_a - 1.0)});
  check->length_error =
      std::max(check->length_error, std::abs(std::hypot(y[3] - y[0], y[4] - y[1]) - 1.0));
}

void FinalError(const double y[5], double b, double L, MotionCheck* check) {
  check->end_error =
      std::max({std::hypot(y[0] - L, y[1]),
                std::hypot(y[3] - (L + std::cos(b)), y[4] - std::sin(b)), std::abs(y[2] - b)});
}

}  // namespace

MotionCheck IntegrateTheorem2(const Extremal& e, double a, double b, double L, double sample_dt,
                              const FrameSampler* sampler) {
  MotionCheck check;
  OdeParams params{e.c, e.delta};
  gsl_odeiv2_system system{&OdeFunction, nullptr, 5, &params};
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      gsl_odeiv2_driver_alloc_y_new(&system, gsl_odeiv2_step_rk8pd, 1e-3, 1e-12, 1e-12),
      &gsl_odeiv2_driver_free);
  gsl_odeiv2_driver_set_nmax(driver.get(), 1000000);
  double y[5] = {0.0, 0.0, a, std::cos(a), std::sin(a)};
  double dydt[5];
  double t = 0.0;
  // Check points: the samples when asked for, otherwise 64 evenly spaced ones.
  const bool sampling = sampler != nullptr && sample_dt > 0.0;
  const double step = sampling ? sample_dt : e.time / 64.0;
  const long count = static_cast<long>(std::floor(e.time / step));
  for (long i = 0; i <= count + 1; ++i) {
    const double target = std::min(e.time, static_cast<double>(i) * step);
    if (target > t) {
      const int status = gsl_odeiv2_driver_apply(driver.get(), &t, target, y);
      if (status != GSL_SUCCESS) {
        check.failure = std::string("ODE integration failed at t = ") + std::to_string(t) + ": " +
                        gsl_strerror(status);
        return check;
      }
    } else if (i > 0) {
      continue;  // the end was already sampled
    }
    Velocities(y, params, dydt);
    Measure(y, dydt, &check);
    if (sampling) (*sampler)(t, Vec2(y[3], y[4]), Vec2(y[0], y[1]));
  }
  FinalError(y, b, L, &check);
  return check;
}

MotionCheck SampleTheorem1(double a, double b, double L, double sample_dt,
                           const FrameSampler* sampler) {
  MotionCheck check;
  // theta' = 2 sin(theta) integrates to tan(theta/2) = tan(a/2) e^{2t}.
  const double turn_time = 0.5 * (std::log(std::tan(b / 2.0)) - std::log(std::tan(a / 2.0)));
  auto state = [&](double t, double out[5]) {
    const double theta = t < turn_time ? 2.0 * std::atan(std::tan(a / 2.0) * std::exp(2.0 * t)) : b;
    out[0] = t;
    out[1] = 0.0;
    out[2] = theta;
    out[3] = t + std::cos(theta);
    out[4] = std::sin(theta);
  };
  auto velocity = [&](double t, const double y[5], double dydt[5]) {
    const double theta_dot = t < turn_time ? 2.0 * std::sin(y[2]) : 0.0;
    dydt[0] = 1.0;
    dydt[1] = 0.0;
    dydt[2] = theta_dot;
    dydt[3] = 1.0 - theta_dot * std::sin(y[2]);
    dydt[4] = theta_dot * std::cos(y[2]);
  };
  const bool sampling = sampler != nullptr && sample_dt > 0.0;
  const double step = sampling ? sample_dt : L / 64.0;
  const long count = static_cast<long>(std::floor(L / step));
  double y[5], dydt[5];
  for (long i = 0; i <= count + 1; ++i) {
    const double t = std::min(L, static_cast<double>(i) * step);
    if (i > count && t <= static_cast<double>(count) * step) break;
    state(t, y);
    velocity(t, y, dydt);
    Measure(y, dydt, &check);
    if (sampling) (*sampler)(t, Vec2(y[3], y[4]), Vec2(y[0], y[1]));
  }
  state(L, y);
  FinalError(y, b, L, &check);
  return check;
}

}  // namespace ladder::chen
