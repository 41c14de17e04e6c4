// SPDX-License-Identifier: MIT
// Policies that are just functions (no AD: CVODE's difference quotient), the PD attitude
// baseline, and Limited.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "slosh/control/callable_policy.hpp"
#include "slosh/control/limited.hpp"
#include "slosh/control/pd_attitude.hpp"
#include "slosh/cvode.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

using instances::TwoMass;

// The PD law of the README's usage section as a lambda written for double states.
auto pd_lambda(double kp, double kd, double delta_max) {
  return [=](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    const double d = -(kp * x(state_index::kTheta) + kd * x(state_index::kThetaDot));
    return Inputs<double>{std::clamp(d, -delta_max, delta_max), 0.0};
  };
}
using PdLambda = decltype(pd_lambda(1.0, 1.0, 1.0));

static_assert(ClosedLoop<TwoMass, PdAttitude>::kDifferentiable);
static_assert(!ClosedLoop<TwoMass, PdLambda>::kDifferentiable);
static_assert(!OdeProblemWithJacobian<ClosedLoop<TwoMass, PdLambda>>);
static_assert(OdeProblemWithJacobian<ClosedLoop<TwoMass, PdAttitude>>);

SimulationOptions options(double stop) {
  SimulationOptions o;
  o.cvode.stop_time = stop;
  o.cvode.output = CvodeGrid{.dt = 0.5, .count = 0};
  return o;
}

double normwise_relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// The same PD law as a differentiable struct (AD Jacobian) and as a double-only lambda (CVODE's
// difference quotient, no AD instantiated): the same trajectory to the integration tolerance,
// and the statistics say which Jacobian each used.
TEST(CallablePolicy, DoubleOnlyLambdaFliesWithTheDifferenceQuotient) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const double limit = 5.0 * presets::kDeg;
  const PdAttitude pd = PdAttitude::tuned(v, preset.x0, 0.5, 0.7, limit);
  const Trajectory ad = simulate(v, pd, preset.x0, options(30.0));
  const Trajectory dq = simulate(v, pd_lambda(pd.kp(), pd.kd(), limit), preset.x0, options(30.0));
  EXPECT_EQ(ad.stats.jacobian, "automatic differentiation (slosh::Dual<8>)");
  EXPECT_EQ(dq.stats.jacobian, "difference quotient (CVODE)");
  EXPECT_GT(dq.stats.lin_rhs_evals, 0);  // CVODE's difference quotient did the work
  EXPECT_EQ(ad.stats.lin_rhs_evals, 0);
  ASSERT_EQ(ad.size(), dq.size());
  for (std::size_t k = 0; k < ad.size(); ++k) {
    // rtol 1e-8 per step over ~1e3 steps: both within ~1e-6 of the exact solution.
    EXPECT_LT(normwise_relative(dq.x[k], ad.x[k]), 1e-6) << "t = " << ad.t[k];
    EXPECT_NEAR(dq.policy[k].applied.delta, ad.policy[k].applied.delta, 1e-6 * limit);
  }
  // Asking for the analytic Jacobian of a double-only policy is refused with the reason.
  SimulationOptions o = options(1.0);
  o.cvode.jacobian = CvodeJacobian::Analytic;
  try {
    (void)simulate(v, pd_lambda(pd.kp(), pd.kd(), limit), preset.x0, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("written for double states only"), std::string::npos)
        << e.what();
  }
}

// PdAttitude::tuned: the gains from the rigid pitch effectiveness b = d theta_ddot / d delta
// (central difference) equal omega^2 / b and 2 zeta omega / b with b from the AD linear model
// (linearize, an independent derivative), and the loop settles the attitude within the gimbal
// limit.
TEST(PdAttitude, TunedGainsAndSettling) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const Eigen::Index theta_dot[] = {state_index::kThetaDot};
  const InputChannel delta[] = {InputChannel::kDelta};
  const LinearModel lm = linearize(v, preset.x0, Inputs<double>{0.0, 0.0}, theta_dot, delta);
  const double b = lm.B(0, 0), omega = 1.5, zeta = 0.7, limit = 1.5 * presets::kDeg;
  ASSERT_GT(std::abs(b), 0.0);
  const PdAttitude pd = PdAttitude::tuned(v, preset.x0, omega, zeta, limit);
  EXPECT_NEAR(pd.kp(), omega * omega / b, 1e-7 * std::abs(pd.kp()));
  EXPECT_NEAR(pd.kd(), 2.0 * zeta * omega / b, 1e-7 * std::abs(pd.kd()));

  const Trajectory tr = simulate(v, pd, preset.x0, options(60.0));
  ASSERT_EQ(tr.t.back(), 60.0);
  double worst = 0.0;
  bool saturated = false;
  for (const PolicySample& s : tr.policy) {
    worst = std::max(worst, std::abs(s.applied.delta));
    saturated = saturated || s.saturated;
    if (!s.saturated) {
      EXPECT_EQ(s.applied.delta, s.commanded.delta);
    }
  }
  EXPECT_LE(worst, limit);
  // kp = omega^2 / b = 0.41: the first command, 0.41 * 5 deg = 2.0 deg, is beyond the limit.
  EXPECT_TRUE(saturated);
  const double theta0 = preset.x0(state_index::kTheta);
  EXPECT_LT(std::abs(tr.x.back()(state_index::kTheta)), 0.02 * theta0);
}

TEST(PdAttitude, RefusesBadParameters) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { PdAttitude(std::nan(""), 1.0); }).find("PdAttitude.kp"),
            std::string::npos);
  EXPECT_NE(message([] { PdAttitude(1.0, 1.0, 0.0); }).find("PdAttitude.delta_max"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)PdAttitude::tuned(v, preset.x0, 0.0, 0.7); }).find("omega"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)PdAttitude::tuned(v, preset.x0, 1.0, -0.1); }).find("zeta"),
            std::string::npos);
}

// A callable that reports: commanded, saturated and one named extra column reach the
// trajectory; simulate() wraps a bare reporting callable itself; a count of extra values that
// does not match the names is refused.
TEST(CallablePolicy, ReportingCallableFillsTheTrajectory) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const PdAttitude pd = PdAttitude::tuned(v, preset.x0, 0.5, 0.7);
  const double limit = 0.1 * presets::kDeg;  // below the first command, kp 5 deg = 0.23 deg
  auto reporting = [&pd, limit](double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                PolicySample& report) {
    const Inputs<double> u = pd(t, x);
    report.commanded = u;
    report.saturated = std::abs(u.delta) > limit;
    report.extra.resize(1);
    report.extra(0) = x(state_index::kTheta);
    return Inputs<double>{std::clamp(u.delta, -limit, limit), 0.0};
  };
  const Trajectory tr =
      simulate(v, CallablePolicy(reporting, {"theta_seen"}), preset.x0, options(10.0));
  ASSERT_EQ(tr.extra_names, std::vector<std::string>{"theta_seen"});
  bool saturated = false;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    EXPECT_EQ(tr.policy[k].extra(0), tr.x[k](state_index::kTheta));
    EXPECT_LE(std::abs(tr.policy[k].applied.delta), limit);
    if (tr.policy[k].saturated) {
      saturated = true;
      EXPECT_GT(std::abs(tr.policy[k].commanded.delta), limit);
    }
  }
  EXPECT_TRUE(saturated);
  EXPECT_EQ(tr.stats.jacobian, "difference quotient (CVODE)");

  auto quiet = [limit](double, const Eigen::Ref<const Eigen::VectorXd>& x, PolicySample&) {
    return Inputs<double>{std::clamp(-x(state_index::kTheta), -limit, limit), 0.0};
  };
  const Trajectory bare = simulate(v, quiet, preset.x0, options(1.0));  // wrapped by simulate()
  EXPECT_TRUE(bare.extra_names.empty());
  EXPECT_EQ(bare.policy.front().commanded.delta, bare.policy.front().applied.delta);

  EXPECT_THROW(CallablePolicy(pd_lambda(1.0, 1.0, 1.0), {"x"}), std::invalid_argument);
  try {
    (void)simulate(v, CallablePolicy(reporting), preset.x0, options(1.0));
    ADD_FAILURE() << "no exception";
  } catch (const std::exception& e) {
    std::string all = e.what();
    try {
      std::rethrow_if_nested(e);
    } catch (const std::exception& inner) {
      all += inner.what();
    }
    EXPECT_NE(all.find("extra_names"), std::string::npos) << all;
  }
}

TEST(Limited, ClampsAndReports) {
  const Limited lim(FixedInputs{0.2, -5e5}, ActuatorLimits{0.1, 1e5});
  const Eigen::VectorXd x = presets::avum_two_mass().x0;
  const Inputs<double> u = lim(0.0, x);
  EXPECT_EQ(u.delta, 0.1);
  EXPECT_EQ(u.M, -1e5);
  const PolicySample s = lim.report(0.0, x);
  EXPECT_TRUE(s.saturated);
  EXPECT_EQ(s.commanded.delta, 0.2);
  EXPECT_EQ(s.commanded.M, -5e5);
  const PolicySample free = Limited(FixedInputs{0.05, 0.0}, ActuatorLimits{0.1}).report(0.0, x);
  EXPECT_FALSE(free.saturated);
  EXPECT_THROW(Limited(FixedInputs{}, ActuatorLimits{-1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace slosh
