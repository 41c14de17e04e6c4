// SPDX-License-Identifier: MIT
// The library's fixed-step RK4 (slosh/ode/rk4.hpp): order 4 against analytic solutions (the
// error falls by about 2^4 = 16 when the step halves), exact output times over a schedule, the
// same arithmetic as the tests' reference RK4, no Eigen allocation per step, and the stepper
// concept shared with slosh::Cvode (integrate_collect, simulate_tank over either stepper).
#include "support/no_alloc.hpp"  // first: arms Eigen's allocation check before any Eigen header

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/excitation/time_domain.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/ode/closed_loop.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/rk4.hpp"
#include "slosh/sample_models.hpp"
#include "support/rk4.hpp"

namespace slosh {
namespace {

/// y' = -y + sin t, y(0) = 1: y(t) = 3/2 e^{-t} + (sin t - cos t) / 2 (time-dependent forcing,
/// so the stage times matter). Dynamic size.
struct ForcedDecay {
  Eigen::Index size() const { return 1; }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    xdot(0) = -x(0) + std::sin(t);
  }
  static double exact(double t) { return 1.5 * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t)); }
};

/// x'' = -omega^2 x, x(0) = 1, x'(0) = 0: x = cos(omega t). Fixed size 2.
struct Oscillator {
  static constexpr int kFixedSize = 2;
  double omega = 2.0;
  Eigen::Index size() const { return 2; }
  void rhs(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    xdot(0) = x(1);
    xdot(1) = -omega * omega * x(0);
  }
};

static_assert(EventRecordingStepper<Rk4<ForcedDecay>>);
static_assert(EventRecordingStepper<Rk4<Oscillator>>);
static_assert(EventRecordingStepper<Cvode<ForcedDecay>>);
static_assert(StepperOptionsFor<Rk4Options, ForcedDecay>);
static_assert(StepperOptionsFor<CvodeOptions, ForcedDecay>);
static_assert(Rk4<Oscillator>::kSize == 2);
static_assert(Rk4<ForcedDecay>::kSize == Eigen::Dynamic);

/// Error at T of an Rk4 integration with step h (one output interval).
template <class P, class Exact>
double error_at(P& problem, const Eigen::VectorXd& x0, double T, double h, Exact&& exact) {
  Rk4<P> rk4(problem, 0.0, x0,
             Rk4Options{.step = h, .stop_time = T, .output = OutputGrid{.count = 1}});
  (void)integrate_times(rk4, [](double, const Eigen::VectorXd&) {});
  EXPECT_EQ(rk4.time(), T);
  EXPECT_EQ(rk4.steps(), std::lround(T / h));
  return exact(rk4.state());
}

void expect_order_four(const std::vector<double>& errors) {
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double ratio = errors[k] / errors[k + 1];
    EXPECT_GT(ratio, 15.0) << "halving " << k << ": errors " << errors[k] << ", " << errors[k + 1];
    EXPECT_LT(ratio, 17.0) << "halving " << k << ": errors " << errors[k] << ", " << errors[k + 1];
  }
}

TEST(Rk4, ConvergesAtOrderFourOnAForcedProblem) {
  ForcedDecay p;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  const double T = 5.0;  // (at T = 2 the leading error term nearly vanishes: ratios 10..15)
  std::vector<double> errors;
  for (const double h : {0.1, 0.05, 0.025, 0.0125}) {
    errors.push_back(error_at(p, x0, T, h, [&](const Eigen::VectorXd& x) {
      return std::abs(x(0) - ForcedDecay::exact(T));
    }));
  }
  expect_order_four(errors);
}

TEST(Rk4, ConvergesAtOrderFourOnAFixedSizeOscillator) {
  Oscillator p;
  const Eigen::VectorXd x0 = Eigen::Vector2d(1.0, 0.0);
  const double T = 3.0;
  std::vector<double> errors;
  for (const double h : {0.1, 0.05, 0.025, 0.0125}) {
    errors.push_back(error_at(p, x0, T, h, [&](const Eigen::VectorXd& x) {
      return std::hypot(x(0) - std::cos(p.omega * T), x(1) + p.omega * std::sin(p.omega * T));
    }));
  }
  expect_order_four(errors);
}

// The tests' reference RK4 (tests/support/rk4.hpp) forwards to slosh::rk4_step: the same
// values, bit for bit, as the formula it used to spell out.
TEST(Rk4, TestSupportKeepsTheArithmeticOfTheFormula) {
  const auto f = [](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    Eigen::VectorXd d(3);
    d << y(1), -std::sin(y(0)) - 0.1 * y(1), y(0) * y(1) - y(2);
    return d;
  };
  Eigen::VectorXd x(3), ref(3);
  x << 0.7, -0.3, 0.2;
  ref = x;
  const double h = 0.0137;
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd k1 = f(ref);
    const Eigen::VectorXd k2 = f(ref + 0.5 * h * k1);
    const Eigen::VectorXd k3 = f(ref + 0.5 * h * k2);
    const Eigen::VectorXd k4 = f(ref + h * k3);
    ref = ref + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x = test::rk4_step(f, x, h);
  }
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_EQ(x(i), ref(i)) << i;
}

// Output times that are not multiples of the step are hit exactly (the step before them is
// shortened); the first sample is t0, the last stop_time.
TEST(Rk4, ReachesEveryOutputTimeExactly) {
  ForcedDecay p;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  Rk4<ForcedDecay> rk4(
      p, 0.0, x0,
      Rk4Options{.step = 0.01, .stop_time = 1.0, .output = OutputTimes{{0.123, 0.5, 0.777}}});
  const Trajectory traj = integrate_collect(rk4);
  ASSERT_EQ(traj.t, (std::vector<double>{0.0, 0.123, 0.5, 0.777, 1.0}));
  for (std::size_t k = 0; k < traj.size(); ++k)
    EXPECT_NEAR(traj.x[k](0), ForcedDecay::exact(traj.t[k]), 1e-9) << traj.t[k];
  EXPECT_EQ(traj.stats.steps, rk4.steps());
  EXPECT_EQ(traj.stats.rhs_evals, 4 * rk4.steps());
  EXPECT_EQ(traj.stats.last_order, 4);
  EXPECT_TRUE(traj.root_events.empty());
  // A uniform grid of 10 steps of 0.1: exactly 10 steps, no sliver step from rounding.
  Rk4<ForcedDecay> grid(
      p, 0.0, x0, Rk4Options{.step = 0.01, .stop_time = 1.0, .output = OutputGrid{.dt = 0.1}});
  EXPECT_EQ(integrate_collect(grid).size(), 11U);
  EXPECT_EQ(grid.steps(), 100);
}

TEST(Rk4, EveryStepOutputAndItsBudget) {
  ForcedDecay p;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  Rk4<ForcedDecay> rk4(p, 0.0, x0,
                       Rk4Options{.step = 0.25, .stop_time = 1.0, .output = OutputEveryStep{}});
  EXPECT_EQ(integrate_collect(rk4).t, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  Rk4<ForcedDecay> short_budget(
      p, 0.0, x0,
      Rk4Options{.step = 0.25, .stop_time = 1.0, .output = OutputEveryStep{}, .max_steps = 2});
  try {
    (void)integrate_collect(short_budget);
    ADD_FAILURE() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_EQ(e.flag(), IntegrationError::kTooMuchWork);
    EXPECT_EQ(e.partial().t, (std::vector<double>{0.0, 0.25, 0.5}));
  }
}

TEST(Rk4, RejectsBadOptions) {
  ForcedDecay p;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(Rk4<ForcedDecay>(p, 0.0, x0, Rk4Options{.stop_time = 1.0}), std::invalid_argument);
  EXPECT_THROW(Rk4<ForcedDecay>(p, 0.0, x0, Rk4Options{.step = 0.1}), std::invalid_argument);
  EXPECT_THROW(Rk4<ForcedDecay>(p, 1.0, x0, Rk4Options{.step = 0.1, .stop_time = 1.0}),
               std::invalid_argument);
  EXPECT_THROW(
      Rk4<ForcedDecay>(p, 0.0, Eigen::VectorXd::Zero(2), Rk4Options{.step = 0.1, .stop_time = 1.0}),
      std::invalid_argument);
  Rk4<ForcedDecay> rk4(p, 0.0, x0, Rk4Options{.step = 0.1, .stop_time = 1.0});
  EXPECT_THROW(rk4.step_to(1.5), std::invalid_argument);
}

// With the stages fixed-size (a closed loop of a two-mode vehicle declares kFixedSize = 8) and
// with dynamic stages made once at construction, a step allocates nothing.
TEST(Rk4, StepsAllocateNothing) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  ClosedLoop<MassSpringVehicle<2>, FixedInputs> loop(v, FixedInputs{0.01, 3.0});
  Rk4<decltype(loop)> fixed(loop, 0.0, preset.x0, Rk4Options{.step = 1e-3, .stop_time = 1.0});
  static_assert(Rk4<decltype(loop)>::kSize == 8);
  ForcedDecay p;
  Rk4<ForcedDecay> dynamic(p, 0.0, Eigen::VectorXd::Constant(1, 1.0),
                           Rk4Options{.step = 1e-3, .stop_time = 1.0});
  {
    const test::NoEigenAlloc guard;
    for (int i = 0; i < 100; ++i) {
      EXPECT_NO_THROW((void)fixed.step());
      EXPECT_NO_THROW((void)dynamic.step());
    }
    EXPECT_NO_THROW((void)fixed.step_to(0.25));
  }
  EXPECT_TRUE(fixed.state().allFinite());
  EXPECT_EQ(dynamic.steps(), 100);
}

// One driver, two steppers: integrate_collect() over Rk4 and over Cvode agree on the forced
// problem, and simulate_tank() takes either's options.
TEST(Rk4, AgreesWithCvodeThroughTheSameDrivers) {
  ForcedDecay p;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  auto rk4 = make_stepper(
      p, 0.0, x0, Rk4Options{.step = 1e-3, .stop_time = 2.0, .output = OutputGrid{.count = 4}});
  auto cvode = make_stepper(
      p, 0.0, x0,
      CvodeOptions{
          .rtol = 1e-12, .atol = 1e-14, .stop_time = 2.0, .output = OutputGrid{.count = 4}});
  const Trajectory a = integrate_collect(rk4), b = integrate_collect(cvode);
  ASSERT_EQ(a.t, b.t);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a.x[k](0), b.x[k](0), 1e-10);

  const excitation::MassSpringTank tank(samples::mass_spring_tank_with_disc());
  const excitation::BaseMotion motion{excitation::Excitation::sinusoid(1e-3, 3.0), {}};
  const Trajectory r = excitation::simulate_tank(
      tank, motion, Rk4Options{.step = 1e-3, .stop_time = 2.0, .output = OutputGrid{.count = 20}});
  const Trajectory c = excitation::simulate_tank(
      tank, motion,
      CvodeOptions{
          .rtol = 1e-11, .atol = 1e-14, .stop_time = 2.0, .output = OutputGrid{.count = 20}});
  ASSERT_EQ(r.t, c.t);
  ASSERT_EQ(r.output_names, c.output_names);
  const std::vector<double> fr = r.column("F_x"), fc = c.column("F_x");
  double scale = 0.0;
  for (const double f : fc) scale = std::max(scale, std::abs(f));
  ASSERT_GT(scale, 0.0);
  for (std::size_t k = 0; k < fr.size(); ++k) EXPECT_NEAR(fr[k], fc[k], 1e-7 * scale) << k;
}

}  // namespace
}  // namespace slosh
