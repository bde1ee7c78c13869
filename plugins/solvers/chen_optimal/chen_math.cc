#include "chen_math.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_ellint.h>

#include <algorithm>
#include <array>
#include <cmath>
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

double ReducedIntegral(PartIntegral part, WholeIntegral whole, const char* name, double phi,
                       double k) {
  const Reduced p = ReducePhi(phi);
  gsl_sf_result r, complete{0.0, 0.0};
  const double value = Check(part(p.r, k, GSL_PREC_DOUBLE, &r), r, name, phi, k);
  if (p.n == 0.0) return value;
  return value + 2.0 * p.n * Check(whole(k, GSL_PREC_DOUBLE, &complete), complete, name, phi, k);
}

}  // namespace

double EllipticF(double phi, double k) {
  return ReducedIntegral(&gsl_sf_ellint_F_e, &gsl_sf_ellint_Kcomp_e, "F", phi, k);
}

double EllipticE(double phi, double k) {
  return ReducedIntegral(&gsl_sf_ellint_E_e, &gsl_sf_ellint_Ecomp_e, "E", phi, k);
}

double EllipticD(double phi, double k) {
  return ReducedIntegral(&gsl_sf_ellint_D_e, &gsl_sf_ellint_Dcomp_e, "D", phi, k);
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

// F, E or D integrated from phi1 to phi2 (phi1 < phi2) with modulus k > 0. For k < 1 any
// interval works. For k >= 1 the integrands are real only where k |sin(phi)| < 1, so the
// interval must lie inside one cell (m pi - asin(1/k), m pi + asin(1/k)); both ends are then
// shifted by m pi (the integrands have period pi) into GSL's range |phi| <= pi/2.
enum class Kind { kF, kE, kD };
double Integral(Kind kind, double phi, double k) {
  switch (kind) {
    case Kind::kF:
      return EllipticF(phi, k);
    case Kind::kE:
      return EllipticE(phi, k);
    default:
      return EllipticD(phi, k);
  }
}
double IntervalIntegral(Kind kind, double phi1, double phi2, double k) {
  if (k < 1.0) return Integral(kind, phi2, k) - Integral(kind, phi1, k);
  const double m = std::nearbyint(0.5 * (phi1 + phi2) / kPi);
  const double r1 = phi1 - m * kPi, r2 = phi2 - m * kPi;
  const double edge = std::asin(1.0 / k);
  // Outside the cell the ladder would reach theta' = 0: no such motion. Reported as NaN, not as
  // an exception, because the root finder probes such points all the time.
  if (!(r1 > -edge && r2 < edge)) return std::numeric_limits<double>::quiet_NaN();
  return Integral(kind, r2, k) - Integral(kind, r1, k);
}

}  // namespace

Eigen::Vector2d Theorem2Residual(double c, double delta, double a, double b, double L) {
  const double sa = std::sin(a + delta), sb = std::sin(b + delta);
  const double root_a = std::sqrt(std::max(0.0, 1.0 - c * c * sa * sa));
  const double root_b = std::sqrt(std::max(0.0, 1.0 - c * c * sb * sb));
  // P = [sqrt(1 - c^2 sin^2(a+d)) - sqrt(1 - c^2 sin^2(b+d))] / (2c), rationalised.
  const double P = c * (sb * sb - sa * sa) / (2.0 * (root_a + root_b));
  // Q = [F(b+d) - F(a+d) - E(b+d) + E(a+d)] / (2c) = c [D(b+d) - D(a+d)] / 2.
  const double Q = 0.5 * c * IntervalIntegral(Kind::kD, a + delta, b + delta, c);
  const double cd = std::cos(delta), sd = std::sin(delta);
  return Eigen::Vector2d(0.5 * (std::cos(a) - std::cos(b)) + cd * P + sd * Q - L,
                         0.5 * (std::sin(a) - std::sin(b)) - sd * P + cd * Q);
}

double Theorem2Time(double c, double delta, double a, double b) {
  return 0.5 * IntervalIntegral(Kind::kF, a + delta, b + delta, c);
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

struct RootProblem {
  double a, b, L, side;
};

int RootFunction(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto* p = static_cast<const RootProblem*>(params);
  const double c = CFromW(gsl_vector_get(x, 0), p->side);
  if (!(c > 0.0 && std::isfinite(c) && c != 1.0)) return GSL_EDOM;
  try {
    const Eigen::Vector2d r = Theorem2Residual(c, gsl_vector_get(x, 1), p->a, p->b, p->L);
    if (!std::isfinite(r.x()) || !std::isfinite(r.y())) return GSL_EDOM;
    gsl_vector_set(f, 0, r.x());
    gsl_vector_set(f, 1, r.y());
    return GSL_SUCCESS;
  } catch (const std::domain_error&) {
    return GSL_EDOM;
  }
}

}  // namespace

std::vector<Extremal> FindExtremals(double a, double b, double L, const SearchGrid& search) {
  // Starting points: c from pure rotation about the centre (c -> 0) through almost the Theorem 1
  // motion (c -> 1, delta -> pi/2) to motions that turn little and glide along the ladder
  // (c > 1), delta all round; the best few by residual are refined.
  struct Start {
    double norm, c, delta;
  };
  std::vector<Start> grid;
  grid.reserve(search.c_values.size() * static_cast<size_t>(search.delta_count));
  for (double c : search.c_values) {
    for (int j = 0; j < search.delta_count; ++j) {
      const double delta = -kPi + 2.0 * kPi * j / search.delta_count;
      try {
        const double n = Theorem2Residual(c, delta, a, b, L).lpNorm<Eigen::Infinity>();
        if (std::isfinite(n)) grid.push_back({n, c, delta});
      } catch (const std::domain_error&) {
      }
    }
  }
  std::sort(grid.begin(), grid.end(),
            [](const Start& x, const Start& y) { return x.norm < y.norm; });
  if (grid.size() > search.starts) grid.resize(search.starts);
  // For c -> 1 the motion lingers, gliding along its own axis, where sin(theta + delta) = +-1;
  // the roots' basins in delta are then far narrower than any fixed grid. Start with the
  // lingering angle theta* = +-pi/2 - delta at several places between a and b.
  std::vector<Start> lingering;
  for (double gap : search.linger_gaps) {
    for (int j = 0; j <= search.linger_positions; ++j) {
      const double theta = a + (b - a) * j / search.linger_positions;
      for (double cell : {kPi / 2, -kPi / 2}) {
        const double delta = WrapAngle(cell - theta);
        try {
          const double n = Theorem2Residual(1.0 - gap, delta, a, b, L).lpNorm<Eigen::Infinity>();
          if (std::isfinite(n)) lingering.push_back({n, 1.0 - gap, delta});
        } catch (const std::domain_error&) {
        }
      }
    }
  }
  std::sort(lingering.begin(), lingering.end(),
            [](const Start& x, const Start& y) { return x.norm < y.norm; });
  if (lingering.size() > search.linger_starts) lingering.resize(search.linger_starts);
  grid.insert(grid.end(), lingering.begin(), lingering.end());
  // Near c = 0 (instances close to a pure rotation about the midpoint) the residual is
  // r0 + c g(delta) to first order; start where c g(delta) best cancels r0.
  const Eigen::Vector2d r0 = Theorem2Residual(0.0, 0.0, a, b, L);
  std::vector<Start> small;
  constexpr double kProbe = 1e-6;
  for (int j = 0; j < search.delta_count; ++j) {
    const double delta = -kPi + 2.0 * kPi * j / search.delta_count;
    const Eigen::Vector2d g = (Theorem2Residual(kProbe, delta, a, b, L) - r0) / kProbe;
    const double c = -g.dot(r0) / g.squaredNorm();
    if (std::isfinite(c) && c > 0.0 && c < 0.5) {
      small.push_back({(r0 + c * g).norm(), c, delta});
    }
  }
  std::sort(small.begin(), small.end(),
            [](const Start& x, const Start& y) { return x.norm < y.norm; });
  if (small.size() > search.small_starts) small.resize(search.small_starts);
  grid.insert(grid.end(), small.begin(), small.end());

  RootProblem problem{a, b, L, -1.0};
  gsl_multiroot_function function{&RootFunction, 2, &problem};
  std::unique_ptr<gsl_multiroot_fsolver, decltype(&gsl_multiroot_fsolver_free)> solver(
      gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 2), &gsl_multiroot_fsolver_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x(gsl_vector_alloc(2), &gsl_vector_free);

  std::vector<Extremal> found;
  const double tolerance = 1e-12 * std::max(1.0, L);
  // c = 0, the pure rotation about the ladder's midpoint, is a root only on special instances
  // and lies outside the solver's c > 0; it is checked directly.
  if (Theorem2Residual(0.0, 0.0, a, b, L).lpNorm<Eigen::Infinity>() <= 1e3 * tolerance) {
    Extremal rotation;
    rotation.time = 0.5 * (b - a);
    rotation.residual = Theorem2Residual(0.0, 0.0, a, b, L).lpNorm<Eigen::Infinity>();
    found.push_back(rotation);
  }
  for (const Start& s : grid) {
    problem.side = s.c < 1.0 ? -1.0 : 1.0;
    gsl_vector_set(x.get(), 0, WFromC(s.c));
    gsl_vector_set(x.get(), 1, s.delta);
    if (gsl_multiroot_fsolver_set(solver.get(), &function, x.get()) != GSL_SUCCESS) continue;
    int status = GSL_CONTINUE;
    for (int iteration = 0; iteration < 200 && status == GSL_CONTINUE; ++iteration) {
      if (gsl_multiroot_fsolver_iterate(solver.get()) != GSL_SUCCESS) break;
      status = gsl_multiroot_test_residual(solver.get()->f, tolerance);
    }
    // Near c = 1 the equations are so steep that rounding c to a double alone leaves residuals
    // up to about 1e-7, and the solver stops there ("no progress"). Such a point is still a
    // candidate: integrating its motion decides whether it is accepted.
    if (status != GSL_SUCCESS &&
        gsl_multiroot_test_residual(solver.get()->f, 1e-6 * std::max(1.0, L)) != GSL_SUCCESS) {
      continue;
    }
    Extremal e;
    e.c = CFromW(gsl_vector_get(solver.get()->x, 0), problem.side);
    e.delta = WrapAngle(gsl_vector_get(solver.get()->x, 1));
    if (!(e.c > 0.0 && std::isfinite(e.c) && e.c != 1.0)) continue;
    try {
      e.time = Theorem2Time(e.c, e.delta, a, b);
      e.residual = Theorem2Residual(e.c, e.delta, a, b, L).lpNorm<Eigen::Infinity>();
    } catch (const std::domain_error&) {
      continue;
    }
    if (!std::isfinite(e.time) || e.time <= 0.0) continue;
    const bool duplicate = std::any_of(found.begin(), found.end(), [&](const Extremal& f) {
      return std::abs(f.c - e.c) < 1e-9 * std::max(1.0, e.c) &&
             std::abs(WrapAngle(f.delta - e.delta)) < 1e-9;
    });
    if (!duplicate) found.push_back(e);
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
