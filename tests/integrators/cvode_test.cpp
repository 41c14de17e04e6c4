// SPDX-License-Identifier: MIT
// Test suites are named cvode* so that `ctest -R cvode` selects them.
// Tests of slosh::Cvode: accuracy, statistics, failures, partial trajectories, roots, moves.

// Must come first: routes Eigen allocations to slosh::test::EigenAssertion (no_alloc.hpp).
#include "support/no_alloc.hpp"

#include "slosh/integrators/cvode.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace {

using slosh::Cvode;
using slosh::CvodeJacobian;
using slosh::CvodeMethod;
using slosh::CvodeOptions;
using slosh::IntegrationError;
using slosh::IntegrationFailure;
using slosh::OutputEveryStep;
using slosh::OutputGrid;
using slosh::OutputTimes;

using Vec = Eigen::VectorXd;
using ConstRef = const Eigen::Ref<const Eigen::VectorXd>&;
using OutRef = Eigen::Ref<Eigen::VectorXd>;

/// Damped oscillator x'' + 2 zeta omega x' + omega^2 x = 0 as state (x, v); zeta = 0 is the
/// harmonic oscillator. Provides an analytic Jacobian.
struct Oscillator {
  double omega = 2.0;  // natural frequency [rad/s]
  double zeta = 0.1;   // damping ratio (< 1)

  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double /*t*/, ConstRef x, OutRef xdot) const {
    xdot[0] = x[1];
    xdot[1] = -omega * omega * x[0] - 2.0 * zeta * omega * x[1];
  }
  void jacobian(double /*t*/, ConstRef /*x*/, Eigen::Ref<Eigen::MatrixXd> J) const {
    J(0, 1) = 1.0;
    J(1, 0) = -omega * omega;
    J(1, 1) = -2.0 * zeta * omega;
  }
  /// Exact solution for x(0) = 1, v(0) = 0.
  [[nodiscard]] Vec exact(double t) const {
    const double wd = omega * std::sqrt(1.0 - zeta * zeta);
    const double s = zeta * omega;
    const double b = s / wd;
    const double e = std::exp(-s * t);
    const double c = std::cos(wd * t);
    const double sn = std::sin(wd * t);
    Vec x(2);
    x[0] = e * (c + b * sn);
    x[1] = e * (-s * (c + b * sn) + (-wd * sn + b * wd * c));
    return x;
  }
};

/// The same oscillator without a Jacobian (CVODE's difference quotient is the only option).
struct OscillatorNoJac {
  Oscillator o;
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const { o.rhs(t, x, xdot); }
};

/// Harmonic oscillator with the root function g = x(0).
struct OscillatorWithRoot {
  Oscillator o{.omega = 3.0, .zeta = 0.0};
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const { o.rhs(t, x, xdot); }
  void jacobian(double t, ConstRef x, Eigen::Ref<Eigen::MatrixXd> J) const { o.jacobian(t, x, J); }
  [[nodiscard]] int num_roots() const { return 1; }
  void roots(double /*t*/, ConstRef x, OutRef g) const { g[0] = x[0]; }
};

/// Stiff linear system x' = A x with eigenvalues -1 and -1e4.
struct StiffLinear {
  Eigen::MatrixXd A;
  StiffLinear() : A(2, 2) {
    // A = Q diag(-1, -1e4) Q^T with Q the 45-degree rotation.
    A << -5000.5, 4999.5, 4999.5, -5000.5;
  }
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double /*t*/, ConstRef x, OutRef xdot) const { xdot.noalias() = A * x; }
  void jacobian(double /*t*/, ConstRef /*x*/, Eigen::Ref<Eigen::MatrixXd> J) const { J = A; }
};

Vec initial() {
  Vec x0(2);
  x0 << 1.0, 0.0;
  return x0;
}

double max_abs_error(const Vec& a, const Vec& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---------------------------------------------------------------------------------------------

/// A method / iteration pair for the parameterized accuracy test.
struct MethodConfig {
  CvodeMethod method;
  slosh::CvodeIteration iteration;
  const char* name;
};
void PrintTo(const MethodConfig& c, std::ostream* os) { *os << c.name; }

class cvodeAccuracy : public ::testing::TestWithParam<MethodConfig> {};

// Global error at t = 10 s (about 3 periods, amplitude decays to ~0.14) falls as rtol is tightened
// and stays within 100 x rtol. CVODE controls the *local* error per step to about rtol (weighted
// RMS norm, atol = 1e-3 rtol is negligible here); the global error is the sum of the propagated
// local errors over the steps. For this stable, damped problem the propagation does not amplify
// and local errors partially cancel, so the global error is a modest multiple of rtol; 100x
// leaves room for the usual one-order-of-magnitude scatter of tolerance proportionality without
// letting a real accuracy bug (which gives errors orders of magnitude larger) pass.
TEST_P(cvodeAccuracy, GlobalErrorFollowsTolerance) {
  const Oscillator p;
  double previous_error = 1.0;
  for (const double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    const CvodeOptions opts{.method = GetParam().method,
                            .iteration = GetParam().iteration,
                            .rtol = rtol,
                            .atol = 1e-3 * rtol,
                            .stop_time = 10.0,
                            .output = OutputGrid{.count = 10}};
    const slosh::Trajectory sol = slosh::simulate_collect(p, 0.0, initial(), opts);
    ASSERT_EQ(sol.t.back(), 10.0);
    double err = 0.0;
    for (std::size_t k = 0; k < sol.t.size(); ++k) {
      err = std::max(err, max_abs_error(sol.x[k], p.exact(sol.t[k])));
    }
    EXPECT_LT(err, 100.0 * rtol) << "rtol = " << rtol;
    EXPECT_LT(err, previous_error) << "rtol = " << rtol;
    previous_error = err;
  }
}

// rtol and atol reach CVODE as given (relative and absolute). CVODE weighs the local error of
// state i by 1 / (rtol |x_i| + atol). For a linear problem, scaling the initial state by s and
// atol by s scales that weight by exactly 1/s and leaves every weighted norm, hence every step,
// unchanged, so the solution is s times the unscaled one with the same step count; with s a
// power of 2 the scaling is exact in binary arithmetic. This holds only if the tolerance given
// as atol is the absolute one: with the two exchanged, the scaled run's relative tolerance
// would be s * atol (here up to 1e2) and its step count would differ by a factor of ten or
// more. Both regimes: atol dominant (rtol |x| << atol) and rtol dominant (atol << rtol |x|).
// GlobalErrorFollowsTolerance does not see an exchange: with atol = 1e-3 rtol on O(1) states
// the exchanged pair controls the error about as tightly.
TEST_P(cvodeAccuracy, TolerancesAreRelativeAndAbsoluteAsGiven) {
  const Oscillator p;
  constexpr double s = 0x1.0p20;  // 2^20 ~ 1e6
  struct Tolerances {
    double rtol, atol;
  };
  for (const Tolerances tol : {Tolerances{1e-8, 1e-4}, Tolerances{1e-5, 1e-12}}) {
    const CvodeOptions unscaled{.method = GetParam().method,
                                .iteration = GetParam().iteration,
                                .rtol = tol.rtol,
                                .atol = tol.atol,
                                .stop_time = 10.0,
                                .output = OutputGrid{.count = 10}};
    CvodeOptions scaled = unscaled;
    scaled.atol = s * tol.atol;
    const slosh::Trajectory a = slosh::simulate_collect(p, 0.0, initial(), unscaled);
    const slosh::Trajectory b = slosh::simulate_collect(p, 0.0, Vec(s * initial()), scaled);
    ASSERT_EQ(a.t.size(), b.t.size()) << "rtol " << tol.rtol << ", atol " << tol.atol;
    EXPECT_EQ(b.stats.steps, a.stats.steps) << "rtol " << tol.rtol << ", atol " << tol.atol;
    for (std::size_t k = 0; k < a.t.size(); ++k) {
      EXPECT_LE(max_abs_error(b.x[k], s * a.x[k]), 1e-13 * s)
          << "t = " << a.t[k] << ", rtol " << tol.rtol << ", atol " << tol.atol;
    }
    // And the error follows the tolerance that governs: about atol (first case) or rtol times
    // the amplitude (second case), within the factor 100 of GlobalErrorFollowsTolerance.
    double err = 0.0;
    for (std::size_t k = 0; k < a.t.size(); ++k)
      err = std::max(err, max_abs_error(a.x[k], p.exact(a.t[k])));
    EXPECT_LT(err, 100.0 * std::max(tol.atol, tol.rtol)) << "rtol " << tol.rtol;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, cvodeAccuracy,
    ::testing::Values(
        MethodConfig{CvodeMethod::Bdf, slosh::CvodeIteration::Newton, "BdfNewton"},
        MethodConfig{CvodeMethod::Adams, slosh::CvodeIteration::Newton, "AdamsNewton"},
        MethodConfig{CvodeMethod::Adams, slosh::CvodeIteration::FixedPoint, "AdamsFixedPoint"}),
    [](const ::testing::TestParamInfo<MethodConfig>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(cvode, AnalyticAndDifferenceQuotientJacobiansAgree) {
  const Oscillator p;
  CvodeOptions opts{
      .rtol = 1e-9, .atol = 1e-12, .stop_time = 10.0, .output = OutputGrid{.dt = 0.5}};
  opts.jacobian = CvodeJacobian::Analytic;
  const slosh::Trajectory a = slosh::simulate_collect(p, 0.0, initial(), opts);
  opts.jacobian = CvodeJacobian::DifferenceQuotient;
  const slosh::Trajectory d = slosh::simulate_collect(p, 0.0, initial(), opts);
  const OscillatorNoJac q;
  opts.jacobian = CvodeJacobian::Auto;  // falls back to the difference quotient
  const slosh::Trajectory n = slosh::simulate_collect(q, 0.0, initial(), opts);

  ASSERT_EQ(a.t.size(), 21U);
  ASSERT_EQ(d.t, a.t);
  ASSERT_EQ(n.t, a.t);
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    EXPECT_LT(max_abs_error(a.x[k], d.x[k]), 1e-7) << "t = " << a.t[k];
    EXPECT_LT(max_abs_error(a.x[k], p.exact(a.t[k])), 1e-7) << "t = " << a.t[k];
    EXPECT_EQ(n.x[k], d.x[k]);  // identical configuration, identical arithmetic
  }
  EXPECT_EQ(a.stats.lin_rhs_evals, 0);  // analytic: no RHS calls for the Jacobian
  EXPECT_GT(d.stats.lin_rhs_evals, 0);
  EXPECT_EQ(d.stats.total_rhs_evals, d.stats.rhs_evals + d.stats.lin_rhs_evals);
}

TEST(cvode, AnalyticJacobianRequiredButMissingIsRejected) {
  const OscillatorNoJac q;
  const CvodeOptions opts{.stop_time = 1.0, .jacobian = CvodeJacobian::Analytic};
  EXPECT_THROW(Cvode(q, 0.0, initial(), opts), std::invalid_argument);
}

TEST(cvode, StiffProblemBdfTakesFarFewerStepsThanAdams) {
  const StiffLinear p;
  Vec x0(2);
  x0 << 1.0, 2.0;
  CvodeOptions opts{
      .rtol = 1e-6, .atol = 1e-9, .stop_time = 10.0, .output = OutputGrid{.count = 10}};
  opts.method = CvodeMethod::Bdf;
  const slosh::Trajectory bdf = slosh::simulate_collect(p, 0.0, x0, opts);
  opts.method = CvodeMethod::Adams;
  opts.iteration = slosh::CvodeIteration::FixedPoint;  // the classical non-stiff configuration
  const slosh::Trajectory adams = slosh::simulate_collect(p, 0.0, x0, opts);
  // Fixed-point Adams is stability-limited to h ~ 1/|lambda_fast| = 1e-4 s: O(1e4..1e5) steps
  // over 10 s, against O(100) for BDF, whose step follows the slow mode once the fast one decayed.
  EXPECT_LT(50 * bdf.stats.steps, adams.stats.steps)
      << "bdf " << bdf.stats.steps << " adams " << adams.stats.steps;
  EXPECT_EQ(adams.stats.jac_evals, 0);
  // With Newton iteration, Adams orders 1-2 are A-stable, so it copes, but restricted to those
  // low orders it still needs several times more steps than BDF.
  opts.iteration = slosh::CvodeIteration::Newton;
  const slosh::Trajectory adams_newton = slosh::simulate_collect(p, 0.0, x0, opts);
  EXPECT_LT(3 * bdf.stats.steps, adams_newton.stats.steps)
      << "bdf " << bdf.stats.steps << " adams/newton " << adams_newton.stats.steps;
  // Exact: the slow mode (eigenvector (1,1)/sqrt2, eigenvalue -1) carries 1.5 e^{-t} per component.
  const double slow = 1.5 * std::exp(-10.0);
  EXPECT_NEAR(bdf.x.back()[0], slow, 1e-8);
  EXPECT_NEAR(bdf.x.back()[1], slow, 1e-8);
}

// Stability-limit detection reaches CVODE (its counter moves only when it is on) and keeps the
// solution. A damped oscillator (zeta = 0.05) that has decayed below atol is where BDF's steps
// at orders 3-5 grow to the formulas' stability limit on the complex pair: there CVODE's
// detection lowers the order (9 times here at rtol 1e-6; independent of slosh's models).
TEST(cvode, StabilityLimitDetectionLowersTheOrderOnlyWhenAsked) {
  const Oscillator p{.omega = 2.0, .zeta = 0.05};
  Vec x0(2);
  x0 << 1.0, 0.0;
  CvodeOptions opts{
      .rtol = 1e-6, .atol = 1e-8, .stop_time = 200.0, .output = OutputGrid{.count = 4}};
  const slosh::Trajectory off = slosh::simulate_collect(p, 0.0, x0, opts);
  opts.stability_limit_detection = true;
  const slosh::Trajectory on = slosh::simulate_collect(p, 0.0, x0, opts);
  EXPECT_EQ(off.stats.stability_limit_order_reductions, 0);
  EXPECT_GT(on.stats.stability_limit_order_reductions, 0);
  EXPECT_NE(on.stats.steps, off.stats.steps);  // a different step sequence, both accurate:
  for (std::size_t k = 0; k < on.t.size(); ++k) {
    const Vec exact = p.exact(on.t[k]);
    EXPECT_LT((on.x[k] - exact).lpNorm<Eigen::Infinity>(), 1e-5) << "t = " << on.t[k];
    EXPECT_LT((off.x[k] - exact).lpNorm<Eigen::Infinity>(), 1e-5) << "t = " << off.t[k];
  }
}

TEST(cvode, StatisticsAreConsistent) {
  const Oscillator p;
  Cvode cvode(p, 0.0, initial(), CvodeOptions{.stop_time = 5.0, .output = OutputGrid{.dt = 0.3}});
  std::vector<double> times;
  const slosh::IntegratorStats s =
      cvode.integrate([&](double t, const Vec&) { times.push_back(t); });
  EXPECT_GT(s.steps, 0);
  EXPECT_GE(s.rhs_evals, s.steps);
  EXPECT_GE(s.jac_evals, 1);  // BDF with Newton iteration
  EXPECT_GE(s.lin_setups, s.jac_evals);
  EXPECT_GE(s.nonlinear_iterations, s.steps);
  EXPECT_EQ(s.total_rhs_evals, s.rhs_evals + s.lin_rhs_evals);
  EXPECT_GT(s.last_step, 0.0);
  EXPECT_GE(s.last_order, 1);
  EXPECT_LE(s.last_order, 5);
  EXPECT_EQ(s.current_time, 5.0);  // the stop time is never overstepped
  EXPECT_GE(s.wall_time_seconds, 0.0);
  EXPECT_EQ(s.root_events, 0);
  ASSERT_FALSE(times.empty());
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_EQ(times.back(), 5.0);  // exactly the stop time
  EXPECT_EQ(cvode.time(), 5.0);
  // dt grid: 0, 0.3, ..., 4.8, then 5.0.
  ASSERT_EQ(times.size(), 18U);
  EXPECT_DOUBLE_EQ(times[16], 4.8);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GT(times[k], times[k - 1]);
}

TEST(cvode, TooFewMaxStepsThrowsWithPartialSolution) {
  const Oscillator p;
  const CvodeOptions opts{.max_steps = 50, .stop_time = 100.0, .output = OutputGrid{.count = 4}};
  try {
    (void)slosh::simulate_collect(p, 0.0, initial(), opts);
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_EQ(e.flag(), CV_TOO_MUCH_WORK);
    EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
    const std::string what = e.what();
    EXPECT_NE(what.find("CVODE failed with CV_TOO_MUCH_WORK (-1) at t = "), std::string::npos)
        << what;
    EXPECT_NE(what.find(" steps"), std::string::npos) << what;
    const slosh::Trajectory& partial = e.partial();
    ASSERT_GE(partial.t.size(), 2U);  // t0 plus at least the last state reached
    EXPECT_EQ(partial.t.front(), 0.0);
    EXPECT_LT(partial.t.back(), 100.0);
    EXPECT_GT(partial.t.back(), 0.0);
    EXPECT_EQ(partial.t.back(), e.time());
    EXPECT_EQ(partial.t.size(), partial.x.size());
    EXPECT_GE(partial.stats.steps, 50);
    // The last state reached is still accurate.
    EXPECT_LT(max_abs_error(partial.x.back(), p.exact(partial.t.back())), 1e-5);
  }
}

TEST(cvode, MaxStepsBoundsEveryStepOutput) {
  const Oscillator p;
  Cvode cvode(p, 0.0, initial(),
              CvodeOptions{.max_steps = 30, .stop_time = 100.0, .output = OutputEveryStep{}});
  std::size_t samples = 0;
  EXPECT_THROW(cvode.integrate([&](double, const Vec&) { ++samples; }), IntegrationError);
  EXPECT_EQ(samples, 31U);  // t0 plus 30 steps
  EXPECT_EQ(cvode.stats().steps, 30);
}

struct NanAfterOne {
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const {
    xdot[0] = x[1];
    xdot[1] = t > 1.0 ? std::numeric_limits<double>::quiet_NaN() : -x[0];
  }
};

TEST(cvode, NonFiniteRhsThrowsNamingValueAndTime) {
  const NanAfterOne p;
  const CvodeOptions opts{.stop_time = 3.0, .output = OutputGrid{.dt = 0.1}};
  try {
    (void)slosh::simulate_collect(p, 0.0, initial(), opts);
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.flag(), CV_RHSFUNC_FAIL) << what;
    EXPECT_NE(what.find("right-hand side produced a non-finite value at t = 1."), std::string::npos)
        << what;
    EXPECT_NE(what.find("component 1"), std::string::npos) << what;
    EXPECT_EQ(e.cause(), nullptr);
    const slosh::Trajectory& partial = e.partial();
    ASSERT_FALSE(partial.t.empty());
    EXPECT_LE(partial.t.back(), 1.0 + 1e-12);
    EXPECT_GE(partial.t.back(), 0.9);
    for (const Vec& x : partial.x) EXPECT_TRUE(x.allFinite());
  }
}

struct ThrowsAfterOne {
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const {
    if (t > 1.0) throw std::domain_error("model left its domain");
    xdot[0] = x[1];
    xdot[1] = -x[0];
  }
};

TEST(cvode, RhsExceptionComesOutOfIntegrateNested) {
  const ThrowsAfterOne p;
  Cvode cvode(p, 0.0, initial(), CvodeOptions{.stop_time = 3.0, .output = OutputGrid{.dt = 0.1}});
  std::vector<double> times;
  try {
    cvode.integrate([&](double t, const Vec&) { times.push_back(t); });
    FAIL() << "expected IntegrationError";
  } catch (const IntegrationError& e) {
    EXPECT_NE(std::string(e.what()).find("model left its domain"), std::string::npos) << e.what();
    ASSERT_NE(e.cause(), nullptr);
    try {
      std::rethrow_if_nested(e);
      FAIL() << "expected a nested exception";
    } catch (const std::domain_error& inner) {
      EXPECT_STREQ(inner.what(), "model left its domain");
    }
  }
  ASSERT_FALSE(times.empty());
  EXPECT_LE(times.back(), 1.0 + 1e-12);
  EXPECT_LE(cvode.time(), 1.0 + 1e-12);  // last accepted state
}

TEST(cvode, RhsExceptionThroughSimulateCollectKeepsNesting) {
  const ThrowsAfterOne p;
  try {
    (void)slosh::simulate_collect(p, 0.0, initial(), CvodeOptions{.stop_time = 3.0});
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_FALSE(e.partial().t.empty());
    EXPECT_THROW(std::rethrow_if_nested(e), std::domain_error);
  }
}

// A RecoverableError (e.g. a trial state beyond a coordinate chart's limit) makes CVODE retry
// with a smaller step: refused once past t = 1, the run goes on and stays accurate.
struct RefusesOnceAfterOne {
  mutable int refusals = 0;
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const {
    if (t > 1.0 && refusals == 0) {
      ++refusals;
      throw slosh::RecoverableError("trial state refused");
    }
    xdot[0] = x[1];
    xdot[1] = -x[0];
  }
};

TEST(cvode, RecoverableRhsErrorIsRetriedWithASmallerStep) {
  const RefusesOnceAfterOne p;
  const CvodeOptions opts{.rtol = 1e-10, .atol = 1e-12, .stop_time = 3.0};
  const slosh::Trajectory tr = slosh::simulate_collect(p, 0.0, initial(), opts);
  EXPECT_EQ(p.refusals, 1);
  ASSERT_EQ(tr.t.back(), 3.0);
  // x = cos t (initial() is (1, 0)), to the tolerance's scale.
  EXPECT_NEAR(tr.x.back()(0), std::cos(3.0), 1e-8);
  EXPECT_NEAR(tr.x.back()(1), -std::sin(3.0), 1e-8);
}

// When no smaller step avoids it (the solution itself reaches the refused region), the run
// fails, naming the error (nested), instead of creeping towards the wall until max_steps: CVODE
// gives up after repeated recoverable failures in one step (CV_REPTD_RHSFUNC_ERR), or slosh does
// after 20 failures ever closer to one time (CV_RHSFUNC_FAIL).
struct RefusesAfterOne {
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const {
    if (t > 1.0) throw slosh::RecoverableError("state beyond the chart");
    xdot[0] = x[1];
    xdot[1] = -x[0];
  }
};

TEST(cvode, PersistentRecoverableErrorFailsNamingIt) {
  const RefusesAfterOne p;
  try {
    (void)slosh::simulate_collect(p, 0.0, initial(), CvodeOptions{.stop_time = 3.0});
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.flag() == CV_REPTD_RHSFUNC_ERR || e.flag() == CV_RHSFUNC_FAIL) << what;
    EXPECT_LT(e.steps(), 1000) << what;
    for (const char* part : {"recoverable failures", "state beyond the chart", "t = 1"})
      EXPECT_NE(what.find(part), std::string::npos) << what;
    EXPECT_THROW(std::rethrow_if_nested(e), slosh::RecoverableError);
    ASSERT_FALSE(e.partial().t.empty());
    EXPECT_LE(e.partial().t.back(), 1.0 + 1e-12);
  }
}

TEST(cvode, ObserverExceptionPropagatesUnchanged) {
  const Oscillator p;
  Cvode cvode(p, 0.0, initial(), CvodeOptions{.stop_time = 1.0});
  int calls = 0;
  EXPECT_THROW(cvode.integrate([&](double, const Vec&) {
    if (++calls == 3) throw std::out_of_range("observer");
  }),
               std::out_of_range);
}

TEST(cvode, RootStopsAtQuarterPeriod) {
  const OscillatorWithRoot p;  // x = cos(3 t): first zero at pi / 6
  const CvodeOptions opts{
      .rtol = 1e-10, .atol = 1e-12, .stop_time = 10.0, .output = OutputGrid{.dt = 0.1}};
  const slosh::Trajectory sol = slosh::simulate_collect(p, 0.0, initial(), opts);
  const double expected = std::numbers::pi / (2.0 * p.o.omega);
  ASSERT_EQ(sol.root_times.size(), 1U);
  EXPECT_NEAR(sol.root_times[0], expected, 1e-8);
  EXPECT_EQ(sol.t.back(), sol.root_times[0]);  // the root is the last sample
  EXPECT_NEAR(sol.x.back()[0], 0.0, 1e-8);
  EXPECT_NEAR(sol.x.back()[1], -p.o.omega, 1e-7);
  ASSERT_EQ(sol.root_events.size(), 1U);
  ASSERT_EQ(sol.root_events[0].directions.size(), 1U);
  EXPECT_EQ(sol.root_events[0].directions[0], -1);  // falling through zero
  EXPECT_EQ(sol.stats.root_events, 1);
  EXPECT_GT(sol.stats.root_fn_evals, 0);
  // Samples before the root are the grid 0, 0.1, ..., 0.5.
  ASSERT_EQ(sol.t.size(), 7U);
  EXPECT_DOUBLE_EQ(sol.t[5], 0.5);
}

TEST(cvode, RootsRecordedWhenContinuing) {
  const OscillatorWithRoot p;
  const CvodeOptions opts{.rtol = 1e-10,
                          .atol = 1e-12,
                          .stop_time = 3.0,
                          .output = OutputGrid{.dt = 0.25},
                          .stop_at_root = false};
  const slosh::Trajectory sol = slosh::simulate_collect(p, 0.0, initial(), opts);
  // Zeros of cos(3 t) in (0, 3]: pi/6, pi/2, 5 pi/6 (and 7 pi/6 > 3? 3.665 > 3, yes).
  ASSERT_EQ(sol.root_times.size(), 3U);
  const int expected_direction[] = {-1, +1, -1};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(sol.root_times[k], (2.0 * static_cast<double>(k) + 1.0) * std::numbers::pi / 6.0,
                1e-8);
    EXPECT_EQ(sol.root_events[k].directions[0], expected_direction[k]);
  }
  EXPECT_EQ(sol.t.back(), 3.0);
  EXPECT_EQ(sol.t.size(), 13U + 3U);  // grid 0..3 step 0.25 plus three roots
  for (std::size_t k = 1; k < sol.t.size(); ++k) EXPECT_GT(sol.t[k], sol.t[k - 1]);
}

TEST(cvode, RootEventsWithEveryStepOutput) {
  const OscillatorWithRoot p;
  std::vector<double> times;
  Cvode cvode(p, 0.0, initial(),
              CvodeOptions{.rtol = 1e-10,
                           .atol = 1e-12,
                           .stop_time = 3.0,
                           .output = OutputEveryStep{},
                           .stop_at_root = false});
  const slosh::IntegratorStats s =
      cvode.integrate([&](double t, const Vec&) { times.push_back(t); });
  ASSERT_EQ(cvode.root_events().size(), 3U);
  EXPECT_EQ(s.root_events, 3);
  EXPECT_EQ(static_cast<long>(times.size()), 1 + s.steps + 3);  // t0, every step, every root
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GT(times[k], times[k - 1]);
  for (const slosh::RootEvent& e : cvode.root_events()) {
    EXPECT_NE(std::find(times.begin(), times.end(), e.t), times.end());
  }
  EXPECT_EQ(times.back(), 3.0);
}

TEST(cvode, IntegrateResumesAfterRoot) {
  const OscillatorWithRoot p;
  Cvode cvode(
      p, 0.0, initial(),
      CvodeOptions{
          .rtol = 1e-10, .atol = 1e-12, .stop_time = 2.0, .output = OutputGrid{.dt = 0.25}});
  std::vector<double> first;
  std::vector<double> second;
  cvode.integrate([&](double t, const Vec&) { first.push_back(t); });
  EXPECT_NEAR(first.back(), std::numbers::pi / 6.0, 1e-8);
  cvode.integrate([&](double t, const Vec&) { second.push_back(t); });
  EXPECT_EQ(second.front(), first.back());  // the current point is emitted first
  EXPECT_NEAR(second.back(), std::numbers::pi / 2.0, 1e-8);
  EXPECT_DOUBLE_EQ(second[1], 0.75);  // the grid stays anchored at t0
  EXPECT_EQ(cvode.root_events().size(), 2U);
}

TEST(cvode, MovedFromIsUnusableAndMovedToContinues) {
  const Oscillator p;
  const CvodeOptions opts{.rtol = 1e-10, .atol = 1e-12, .stop_time = 4.0};
  Cvode a(p, 0.0, initial(), opts);
  EXPECT_FALSE(a.step_to(1.0).root_found);
  Cvode b(std::move(a));
  EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): documented moved-from state
  EXPECT_THROW((void)a.state(), std::logic_error);
  EXPECT_THROW((void)a.step_to(2.0), std::logic_error);
  ASSERT_TRUE(b.valid());
  EXPECT_EQ(b.time(), 1.0);
  const slosh::CvodeStepResult r = b.step_to(4.0);
  EXPECT_TRUE(r.stop_reached);
  EXPECT_LT(max_abs_error(b.state(), p.exact(4.0)), 1e-8);

  Cvode c(p, 0.0, initial(), opts);
  c = std::move(b);         // frees c's own resources, takes b's
  EXPECT_FALSE(b.valid());  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(c.time(), 4.0);
  c.reinit(0.0, initial());
  std::vector<double> times;
  c.integrate([&](double t, const Vec&) { times.push_back(t); });
  EXPECT_EQ(times.back(), 4.0);
  EXPECT_LT(max_abs_error(c.state(), p.exact(4.0)), 1e-8);
}

TEST(cvode, ReinitRestartsAndResetsStatistics) {
  const Oscillator p;
  Cvode cvode(p, 0.0, initial(), CvodeOptions{.stop_time = 2.0});
  const slosh::IntegratorStats first = cvode.integrate([](double, const Vec&) {});
  const Vec end_first = cvode.state();
  cvode.reinit(0.0, initial());
  EXPECT_EQ(cvode.time(), 0.0);
  EXPECT_EQ(cvode.stats().steps, 0);
  const slosh::IntegratorStats second = cvode.integrate([](double, const Vec&) {});
  EXPECT_EQ(second.steps, first.steps);
  EXPECT_EQ(cvode.state(), end_first);  // deterministic
  // Restart from a later time with another state (the uniform grid is re-anchored).
  cvode.reinit(1.0, p.exact(1.0));
  std::vector<double> times;
  cvode.integrate([&](double t, const Vec&) { times.push_back(t); });
  EXPECT_EQ(times.front(), 1.0);
  EXPECT_EQ(times.back(), 2.0);
  EXPECT_EQ(times.size(), 1001U);
  EXPECT_LT(max_abs_error(cvode.state(), p.exact(2.0)), 1e-7);
}

TEST(cvode, ExplicitTimesAndEveryStepOutput) {
  const Oscillator p;
  std::vector<double> times;
  Cvode listed(p, 0.0, initial(),
               CvodeOptions{.stop_time = 2.0, .output = OutputTimes{{0.0, 0.25, 1.0, 1.5}}});
  listed.integrate([&](double t, const Vec&) { times.push_back(t); });
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.25, 1.0, 1.5, 2.0}));  // t0 once, stop appended

  std::vector<double> steps;
  Cvode every(p, 0.0, initial(), CvodeOptions{.stop_time = 2.0, .output = OutputEveryStep{}});
  const slosh::IntegratorStats s = every.integrate([&](double t, const Vec& x) {
    steps.push_back(t);
    EXPECT_TRUE(x.allFinite());
  });
  EXPECT_EQ(static_cast<long>(steps.size()), s.steps + 1);
  EXPECT_EQ(steps.back(), 2.0);
  for (std::size_t k = 1; k < steps.size(); ++k) EXPECT_GT(steps[k], steps[k - 1]);
}

TEST(cvode, StepToValidatesTarget) {
  const Oscillator p;
  Cvode cvode(p, 0.0, initial(), CvodeOptions{.stop_time = 1.0});
  (void)cvode.step_to(0.5);
  EXPECT_THROW((void)cvode.step_to(0.25), std::invalid_argument);
  EXPECT_THROW((void)cvode.step_to(1.5), std::invalid_argument);
  EXPECT_THROW((void)cvode.step_to(std::nan("")), std::invalid_argument);
  EXPECT_EQ(cvode.step_to(0.5).t, 0.5);
  EXPECT_TRUE(cvode.step_to(1.0).stop_reached);
}

/// Expects `f` to throw std::invalid_argument whose message starts with `field`.
template <class F>
void expect_invalid(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(field, 0), 0U) << e.what();
  }
}

TEST(cvode, InvalidInputIsRejectedNamingTheField) {
  const Oscillator p;
  const Vec x0 = initial();
  // Every case but the stop_time ones sets a valid stop time, so that the field under test is
  // the one reported.
  const auto make = [&](CvodeOptions o) {
    if (std::isnan(o.stop_time)) o.stop_time = 10.0;
    return [&p, &x0, o] { Cvode c(p, 0.0, x0, o); };
  };
  expect_invalid(make(CvodeOptions{.rtol = 0.0}), "rtol");
  expect_invalid(make(CvodeOptions{.rtol = -1e-6}), "rtol");
  expect_invalid(make(CvodeOptions{.rtol = std::nan("")}), "rtol");
  expect_invalid(make(CvodeOptions{.atol = -1e-12}), "atol");
  // atol = 0 fails at t = 0 for a state that starts at 0 (infinite error weight): refused with
  // the reason, before CVODE sees it.
  expect_invalid(make(CvodeOptions{.atol = 0.0}), "atol = 0: must be finite and > 0");
  expect_invalid(make(CvodeOptions{.atol_vector = Vec::Constant(2, 0.0)}),
                 "atol_vector[0] = 0: must be finite and > 0");
  expect_invalid(make(CvodeOptions{.atol_vector = Vec::Constant(3, 1e-9)}), "atol_vector.size()");
  expect_invalid(make(CvodeOptions{.atol_vector = Vec::Constant(2, -1.0)}), "atol_vector[0]");
  expect_invalid(make(CvodeOptions{.max_steps = 0}), "max_steps");
  expect_invalid(make(CvodeOptions{.max_order = 6}), "max_order");
  expect_invalid(
      make(CvodeOptions{.method = CvodeMethod::Adams, .stability_limit_detection = true}),
      "stability_limit_detection = 1: applies to the Bdf method only");
  expect_invalid(make(CvodeOptions{.initial_step = -1.0}), "initial_step");
  expect_invalid(make(CvodeOptions{.max_step = std::nan("")}), "max_step");
  expect_invalid(make(CvodeOptions{.stop_time = -1.0}), "stop_time");
  expect_invalid(make(CvodeOptions{.stop_time = 0.0}), "stop_time");
  expect_invalid(make(CvodeOptions{.stop_time = std::numeric_limits<double>::infinity()}),
                 "stop_time");
  expect_invalid(make(CvodeOptions{.output = OutputGrid{}}), "output.dt");
  expect_invalid(make(CvodeOptions{.output = OutputGrid{.dt = 0.1, .count = 3}}), "output.dt");
  expect_invalid(make(CvodeOptions{.output = OutputGrid{.dt = -0.1}}), "output.dt");
  expect_invalid(make(CvodeOptions{.output = OutputGrid{.count = -3}}), "output.count");
  expect_invalid(make(CvodeOptions{.output = OutputTimes{{0.5, 1.0, 1.0}}}), "output.times[2]");
  expect_invalid(make(CvodeOptions{.output = OutputTimes{{0.5, 0.25}}}), "output.times[1]");
  expect_invalid(make(CvodeOptions{.output = OutputTimes{{-1.0}}}), "output.times[0]");
  expect_invalid(make(CvodeOptions{.stop_time = 1.0, .output = OutputTimes{{2.0}}}),
                 "output.times[0]");
  expect_invalid(make(CvodeOptions{.max_nonlinear_iterations = -1}), "max_nonlinear_iterations");

  Vec bad = x0;
  bad[1] = std::nan("");
  expect_invalid([&] { Cvode c(p, 0.0, bad, CvodeOptions{.stop_time = 1.0}); }, "x0[1]");
  expect_invalid([&] { Cvode c(p, 0.0, Vec::Zero(3), CvodeOptions{.stop_time = 1.0}); },
                 "x0.size()");
  expect_invalid([&] { Cvode c(p, std::nan(""), x0, CvodeOptions{.stop_time = 1.0}); }, "t0");

  Cvode ok(p, 0.0, x0, CvodeOptions{.stop_time = 1.0});
  expect_invalid([&] { ok.reinit(2.0, x0); }, "stop_time");
  expect_invalid([&] { ok.reinit(0.0, bad); }, "x0[1]");
}

// The generic integrator has no mission default: an unset stop time (NaN) is refused, naming
// the field, the value and the rule, by Cvode and by simulate_collect().
TEST(cvode, StopTimeHasNoDefault) {
  const Oscillator p;
  EXPECT_TRUE(std::isnan(CvodeOptions{}.stop_time));
  for (const auto& run : std::vector<std::function<void()>>{
           [&] { Cvode c(p, 0.0, initial(), CvodeOptions{}); }, [&] { Cvode c(p, 0.0, initial()); },
           [&] { (void)slosh::simulate_collect(p, 0.0, initial()); },
           [&] { (void)slosh::simulate_collect(p, 0.0, initial(), CvodeOptions{.rtol = 1e-6}); }}) {
    try {
      run();
      ADD_FAILURE() << "expected std::invalid_argument for stop_time";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("stop_time = nan: must be set", 0), 0U) << e.what();
      EXPECT_NE(std::string(e.what()).find("> t0"), std::string::npos) << e.what();
    }
  }
}

// integrate_times() drives the stepper from outside: any schedule over the same integrator,
// with the same samples as integrate() (which uses the options' schedule).
TEST(cvode, IntegrateTimesDrivesTheStepperOverAnySchedule) {
  const Oscillator p;
  const CvodeOptions opts{.rtol = 1e-10, .atol = 1e-12, .stop_time = 2.0};  // default grid
  Cvode own(p, 0.0, initial(), opts);
  std::vector<double> via_member;
  own.integrate([&](double t, const Vec&) { via_member.push_back(t); });
  Cvode other(p, 0.0, initial(), opts);
  std::vector<double> via_free;
  (void)slosh::integrate_times(other, [&](double t, const Vec&) { via_free.push_back(t); });
  EXPECT_EQ(via_free, via_member);
  EXPECT_EQ(via_free.size(), 1001U);

  // An explicit list instead of the options' grid, on a fresh integrator.
  Cvode listed(p, 0.0, initial(), opts);
  std::vector<double> times;
  std::vector<Vec> states;
  const slosh::IntegratorStats s =
      slosh::integrate_times(listed, slosh::OutputTimes{{0.5, 1.25}}, [&](double t, const Vec& x) {
        times.push_back(t);
        states.push_back(x);
      });
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.5, 1.25, 2.0}));
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LT(max_abs_error(states[k], p.exact(times[k])), 1e-8) << times[k];
  }
  EXPECT_EQ(s.steps, listed.steps());
  EXPECT_EQ(listed.time(), 2.0);
  // The schedule is validated against start_time() and stop_time.
  Cvode fresh(p, 0.0, initial(), opts);
  expect_invalid(
      [&] { slosh::integrate_times(fresh, slosh::OutputTimes{{3.0}}, [](double, const Vec&) {}); },
      "output.times[0]");
  expect_invalid(
      [&] { slosh::integrate_times(fresh, slosh::OutputGrid{}, [](double, const Vec&) {}); },
      "output.dt");
}

// step() takes exactly one internal step and returns the exact internal state; start_time()
// and steps() are what integrate_times() reads.
TEST(cvode, StepTakesOneInternalStep) {
  const Oscillator p;
  Cvode cvode(p, 0.5, p.exact(0.5), CvodeOptions{.rtol = 1e-10, .atol = 1e-12, .stop_time = 1.0});
  EXPECT_EQ(cvode.start_time(), 0.5);
  EXPECT_EQ(cvode.steps(), 0);
  double previous = cvode.time();
  long taken = 0;
  while (!cvode.step().stop_reached) {
    ++taken;
    EXPECT_EQ(cvode.steps(), taken);
    EXPECT_GT(cvode.time(), previous);
    EXPECT_EQ(cvode.stats().current_time, cvode.time());  // not interpolated: CVODE's own tn
    EXPECT_LT(max_abs_error(cvode.state(), p.exact(cvode.time())), 1e-8);
    previous = cvode.time();
  }
  EXPECT_EQ(cvode.time(), 1.0);
  EXPECT_EQ(cvode.steps(), taken + 1);
  EXPECT_TRUE(cvode.step().stop_reached);  // at stop_time: nothing more to do
  EXPECT_EQ(cvode.steps(), taken + 1);
  EXPECT_EQ(cvode.start_time(), 0.5);
}

// ---------------------------------------------------------------------------------------------
// No Eigen heap allocation in the RHS / Jacobian path.

struct GuardedStiff {
  StiffLinear s;
  mutable long rhs_calls = 0;
  mutable long jac_calls = 0;
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double t, ConstRef x, OutRef xdot) const {
    const slosh::test::NoEigenAlloc guard;
    s.rhs(t, x, xdot);
    ++rhs_calls;
  }
  void jacobian(double t, ConstRef x, Eigen::Ref<Eigen::MatrixXd> J) const {
    const slosh::test::NoEigenAlloc guard;
    s.jacobian(t, x, J);
    ++jac_calls;
  }
};

TEST(cvode, EigenMallocGuardIsLive) {
  const slosh::test::NoEigenAlloc guard;
  EXPECT_THROW(Vec(16), slosh::test::EigenAssertion);
}

TEST(cvode, NoEigenAllocationInRhsOrJacobian) {
  Vec x0(2);
  x0 << 1.0, 2.0;
  for (const CvodeJacobian jac : {CvodeJacobian::Analytic, CvodeJacobian::DifferenceQuotient}) {
    const GuardedStiff p;
    CvodeOptions opts{.stop_time = 5.0, .output = OutputGrid{.count = 5}};
    opts.jacobian = jac;
    // An allocation inside the guarded callbacks would throw EigenAssertion, which the
    // trampoline turns into an IntegrationError.
    EXPECT_NO_THROW((void)slosh::simulate_collect(p, 0.0, x0, opts));
    EXPECT_GT(p.rhs_calls, 0);
    if (jac == CvodeJacobian::Analytic) {
      EXPECT_GT(p.jac_calls, 0);
    } else {
      EXPECT_EQ(p.jac_calls, 0);
    }
  }
}

struct AllocatingRhs {
  [[nodiscard]] Eigen::Index size() const { return 2; }
  void rhs(double /*t*/, ConstRef x, OutRef xdot) const {
    const slosh::test::NoEigenAlloc guard;
    const Vec copy = x;  // heap allocation
    xdot = -copy;
  }
};

TEST(cvode, AllocationInRhsIsDetected) {
  const AllocatingRhs p;
  EXPECT_THROW((void)slosh::simulate_collect(p, 0.0, initial(), CvodeOptions{.stop_time = 1.0}),
               IntegrationError);
}

// --- Linear solvers ---------------------------------------------------------------------------

/// StiffLinear with a compile-time size: the integrator then uses the fixed-size Eigen LU.
struct StiffLinearFixed : StiffLinear {
  static constexpr int kFixedSize = 2;
};
static_assert(slosh::detail::fixed_problem_size<StiffLinearFixed>() == 2);
static_assert(slosh::detail::fixed_problem_size<StiffLinear>() == Eigen::Dynamic);

/// A non-symmetric stiff linear system (eigenvalues -1, -1e3, -1e4) with a fixed size.
struct NonSymmetricStiff {
  static constexpr int kFixedSize = 3;
  Eigen::Matrix3d A;
  NonSymmetricStiff() { A << -1.0, 100.0, 0.0, 0.0, -1e3, 50.0, 3.0, 0.0, -1e4; }
  [[nodiscard]] Eigen::Index size() const { return 3; }
  void rhs(double /*t*/, ConstRef x, OutRef xdot) const { xdot.noalias() = A * x; }
  void jacobian(double /*t*/, ConstRef /*x*/, Eigen::Ref<Eigen::MatrixXd> J) const { J = A; }
};

// Both dense linear solvers factor I - gamma J with partial pivoting; on the stiff linear problem
// (exact solution known) both meet the tolerance, with the fixed-size and the dynamic Eigen LU,
// the analytic and the difference-quotient Jacobian.
TEST(cvode, EigenLuAndSundialsDenseAgree) {
  Vec x0(2);
  x0 << 1.0, 2.0;
  const double slow = 1.5 * std::exp(-10.0);  // see StiffProblemBdfTakesFarFewerStepsThanAdams
  for (const CvodeJacobian jac : {CvodeJacobian::Analytic, CvodeJacobian::DifferenceQuotient}) {
    CvodeOptions opts{
        .rtol = 1e-8, .atol = 1e-12, .stop_time = 10.0, .output = OutputGrid{.count = 10}};
    opts.jacobian = jac;
    opts.linear_solver = slosh::CvodeLinearSolver::SundialsDense;
    const StiffLinear plain;
    const StiffLinearFixed fixed_size;
    const slosh::Trajectory dense = slosh::simulate_collect(plain, 0.0, x0, opts);
    opts.linear_solver = slosh::CvodeLinearSolver::EigenLu;
    const slosh::Trajectory dyn = slosh::simulate_collect(plain, 0.0, x0, opts);
    const slosh::Trajectory fixed = slosh::simulate_collect(fixed_size, 0.0, x0, opts);
    for (const auto* s : {&dense, &dyn, &fixed}) {
      EXPECT_NEAR(s->x.back()[0], slow, 1e-9);
      EXPECT_NEAR(s->x.back()[1], slow, 1e-9);
      EXPECT_GT(s->stats.lin_setups, 0);
    }
    // The same factorization up to rounding: the step sequences agree within a few steps.
    EXPECT_NEAR(static_cast<double>(fixed.stats.steps), static_cast<double>(dense.stats.steps),
                0.05 * static_cast<double>(dense.stats.steps) + 2.0);
    EXPECT_NEAR(fixed.x.back()[0], dense.x.back()[0], 1e-10);
  }
  // Non-symmetric: a transposed factorization would change the Newton iteration and the result.
  const NonSymmetricStiff ns;
  Vec y0(3);
  y0 << 1.0, -2.0, 3.0;
  CvodeOptions opts{
      .rtol = 1e-10, .atol = 1e-14, .stop_time = 2.0, .output = OutputGrid{.count = 4}};
  opts.linear_solver = slosh::CvodeLinearSolver::SundialsDense;
  const slosh::Trajectory dense = slosh::simulate_collect(ns, 0.0, y0, opts);
  opts.linear_solver = slosh::CvodeLinearSolver::EigenLu;
  const slosh::Trajectory eigen = slosh::simulate_collect(ns, 0.0, y0, opts);
  // Exact: x(2) = exp(2 A) x0 by the eigen-decomposition of A.
  const Eigen::EigenSolver<Eigen::Matrix3d> es(ns.A);
  const Eigen::Vector3cd lam = es.eigenvalues();
  const Eigen::Matrix3cd V = es.eigenvectors();
  const Eigen::Vector3cd c = V.lu().solve(y0.cast<std::complex<double>>());
  const Eigen::Vector3d exact = (V * (c.array() * (2.0 * lam.array()).exp()).matrix()).real();
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_NEAR(eigen.x.back()[i], exact(i), 1e-8 * (1.0 + std::abs(exact(i)))) << i;
    EXPECT_NEAR(dense.x.back()[i], exact(i), 1e-8 * (1.0 + std::abs(exact(i)))) << i;
  }
}

/// Owns a SUNContext, an n x n SUNDenseMatrix and the Eigen LU solver for one direct test.
template <int K>
struct DirectLu {
  SUNContext ctx = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  N_Vector x = nullptr, b = nullptr;
  explicit DirectLu(Eigen::Index n) {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
    A = SUNDenseMatrix(n, n, ctx);
    x = N_VNew_Serial(n, ctx);
    b = N_VNew_Serial(n, ctx);
    LS = slosh::detail::make_eigen_lu_solver<K>(n, ctx);
    if (!A || !x || !b || !LS) throw std::runtime_error("SUNDIALS allocation");
  }
  DirectLu(const DirectLu&) = delete;
  DirectLu& operator=(const DirectLu&) = delete;
  ~DirectLu() {
    SUNLinSolFree(LS);
    N_VDestroy(b);
    N_VDestroy(x);
    SUNMatDestroy(A);
    SUNContext_Free(&ctx);
  }
  Eigen::Map<Eigen::MatrixXd> matrix() {
    return {SUNDenseMatrix_Data(A), SUNDenseMatrix_Rows(A), SUNDenseMatrix_Columns(A)};
  }
};

template <int K>
void expect_direct_solve(Eigen::Index n) {
  DirectLu<K> d(n);
  EXPECT_EQ(SUNLinSolGetType(d.LS), SUNLINEARSOLVER_DIRECT);
  EXPECT_EQ(SUNLinSolGetID(d.LS), SUNLINEARSOLVER_CUSTOM);
  EXPECT_EQ(SUNLinSolInitialize(d.LS), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSolve(d.LS, d.A, d.x, d.b, 0.0), SUNLS_ILL_INPUT);  // no setup yet
  long lenrw = 0, leniw = 0;
  EXPECT_EQ(SUNLinSolSpace(d.LS, &lenrw, &leniw), SUNLS_SUCCESS);
  EXPECT_EQ(lenrw, static_cast<long>(n * n + n));
  // A matrix that needs pivoting: a zero leading entry.
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n) + 3.0 * Eigen::MatrixXd::Identity(n, n);
  a(0, 0) = 0.0;
  const Vec rhs = Vec::LinSpaced(n, -1.0, 2.0);
  d.matrix() = a;
  Eigen::Map<Vec>(N_VGetArrayPointer(d.b), n) = rhs;
  {
    const slosh::test::NoEigenAlloc
        guard;  // setup and solve reuse the storage made at construction
    EXPECT_EQ(SUNLinSolSetup(d.LS, d.A), SUNLS_SUCCESS);
    EXPECT_EQ(SUNLinSolSolve(d.LS, d.A, d.x, d.b, 0.0), SUNLS_SUCCESS);
  }
  const Vec expected = a.fullPivLu().solve(rhs);
  const Eigen::Map<const Vec> got(N_VGetArrayPointer(d.x), n);
  EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << "n = " << n;
  // The solution may overwrite the right-hand side (x and b the same vector).
  EXPECT_EQ(SUNLinSolSolve(d.LS, d.A, d.b, d.b, 0.0), SUNLS_SUCCESS);
  EXPECT_LT((Eigen::Map<const Vec>(N_VGetArrayPointer(d.b), n) - expected).norm(),
            1e-12 * expected.norm());
  // A singular matrix (column 3 zero) is a recoverable failure naming the column, as with
  // SUNLinSol_Dense, so that CVODE retries with a smaller step.
  a.col(2).setZero();
  d.matrix() = a;
  EXPECT_EQ(SUNLinSolSetup(d.LS, d.A), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(d.LS), 3);  // the 1-based column of the first zero pivot
  EXPECT_EQ(SUNLinSolSolve(d.LS, d.A, d.x, d.b, 0.0), SUNLS_ILL_INPUT);  // not factored
  // A matrix of the wrong size is refused.
  SUNMatrix wrong = SUNDenseMatrix(n + 1, n + 1, d.ctx);
  EXPECT_EQ(SUNLinSolSetup(d.LS, wrong), SUNLS_ILL_INPUT);
  SUNMatDestroy(wrong);
}

TEST(cvode, EigenLuSolverSolvesPivotsAndFlagsSingularMatrices) {
  expect_direct_solve<6>(6);
  expect_direct_solve<Eigen::Dynamic>(6);
  expect_direct_solve<Eigen::Dynamic>(13);
  expect_direct_solve<Eigen::Dynamic>(40);  // Eigen's blocked LU (n > 16)
  // The fixed-size solver refuses another size.
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  EXPECT_EQ(slosh::detail::make_eigen_lu_solver<6>(5, ctx), nullptr);
  SUNContext_Free(&ctx);
}

}  // namespace
