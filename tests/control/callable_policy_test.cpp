// SPDX-License-Identifier: MIT
// Policies that are just functions (no AD: CVODE's difference quotient), the PD attitude
// baseline, the PID with its integral state and anti-windup, and Limited.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/analysis/state_space.hpp"
#include "slosh/control/actuator_errors.hpp"
#include "slosh/control/callable_policy.hpp"
#include "slosh/control/limited.hpp"
#include "slosh/control/pd_attitude.hpp"
#include "slosh/control/pid_attitude.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/plants/frozen_fuel.hpp"
#include "slosh/tanks/depletion.hpp"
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
  o.cvode.output = OutputGrid{.dt = 0.5, .count = 0};
  return o;
}

double normwise_relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// Every policy adapter takes a policy written for double states only (issue #26: Limited,
// ActuatorErrors, OnFrozenFuel and OnDepletingVehicle of a plain lambda failed to compile deep
// inside the AD instantiation, because their unconstrained call operators claimed to accept AD
// states). Now an adapter is differentiable exactly when what it wraps is.
using TwoMassDepleting = tanks::DepletingVehicle<MassSpringElement, 2>;
static_assert(!DifferentiablePolicy<Limited<PdLambda>>);
static_assert(DifferentiablePolicy<Limited<PdAttitude>>);
static_assert(!DifferentiablePolicy<ActuatorErrors<PdLambda>>);
static_assert(DifferentiablePolicy<ActuatorErrors<PdAttitude>>);
static_assert(!DifferentiablePolicy<OnFrozenFuel<TwoMass, PdLambda>>);
static_assert(DifferentiablePolicy<OnFrozenFuel<TwoMass, PdAttitude>>);
static_assert(!DifferentiablePolicy<tanks::OnDepletingVehicle<MassSpringElement, 2, PdLambda>>);
static_assert(DifferentiablePolicy<tanks::OnDepletingVehicle<MassSpringElement, 2, PdAttitude>>);
static_assert(!ClosedLoop<TwoMass, Limited<PdLambda>>::kDifferentiable);
static_assert(
    !ClosedLoop<TwoMassDepleting,
                tanks::OnDepletingVehicle<MassSpringElement, 2, PdLambda>>::kDifferentiable);

TEST(CallablePolicy, EveryAdapterTakesAPlainLambda) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const double limit = 5.0 * presets::kDeg;
  const PdAttitude pd = PdAttitude::tuned(v, preset.x0, 0.5, 0.7, limit);
  const PdLambda lambda = pd_lambda(pd.kp(), pd.kd(), limit);
  // Limited and ActuatorErrors of the lambda fly with the difference quotient, like the same
  // adapters of the differentiable law (AD), to the integration tolerance.
  const ActuatorLimits limits{2.0 * presets::kDeg, 100.0};
  const ActuatorErrorParameters errors{.delta_bias = 1e-3, .delta_scale = 1.1};
  const auto compare = [&](const Trajectory& dq, const Trajectory& ad, const char* what) {
    EXPECT_EQ(dq.stats.jacobian, "difference quotient (CVODE)") << what;
    EXPECT_EQ(ad.stats.jacobian, "automatic differentiation (slosh::Dual<8>)") << what;
    ASSERT_EQ(dq.size(), ad.size()) << what;
    for (std::size_t k = 0; k < ad.size(); ++k)
      EXPECT_LT(normwise_relative(dq.x[k], ad.x[k]), 1e-6) << what << ", t = " << ad.t[k];
  };
  compare(simulate(v, Limited(lambda, limits), preset.x0, options(20.0)),
          simulate(v, Limited(pd, limits), preset.x0, options(20.0)), "Limited");
  compare(simulate(v, ActuatorErrors(lambda, errors), preset.x0, options(20.0)),
          simulate(v, ActuatorErrors(pd, errors), preset.x0, options(20.0)), "ActuatorErrors");
  // The lambda's saturation shows through Limited: the command stays inside the limit.
  const Trajectory limited = simulate(v, Limited(lambda, limits), preset.x0, options(20.0));
  for (const PolicySample& s : limited.policy)
    EXPECT_LE(std::abs(s.command.delta), limits.delta_max);
  // OnFrozenFuel: the lambda sees the vehicle's state with the slosh at rest.
  const FrozenFuel<TwoMass> rigid(v);
  const Eigen::VectorXd xr = preset.x0.head(4);
  const Trajectory frozen = simulate(rigid, OnFrozenFuel(rigid, lambda), xr, options(20.0));
  EXPECT_EQ(frozen.stats.jacobian, "difference quotient (CVODE)");
  EXPECT_LT(std::abs(frozen.x.back()(state_index::kTheta)),
            std::abs(preset.x0(state_index::kTheta)));
  // OnDepletingVehicle: the lambda sees every state but the liquid mass.
  const tanks::PropellantTable table =
      tanks::PropellantTable::cylinder(/*R=*/0.5, /*L=*/0.8, 1000.0, /*modes=*/2, 8.0, 406.0);
  const TwoMassDepleting plant(preset.parameters.body, table,
                               tanks::PropellantFlow::engine(preset.parameters.body.F, 315.0),
                               /*x_bottom=*/-0.3);
  const auto on = tanks::OnDepletingVehicle<MassSpringElement, 2, PdLambda>(plant, lambda);
  const Trajectory draining =
      simulate(plant, on, plant.initial_state(preset.x0, 406.0), options(20.0));
  EXPECT_EQ(draining.stats.jacobian, "difference quotient (CVODE)");
  EXPECT_LT(draining.x.back()(plant.state_size() - 1), 406.0);  // the liquid drains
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
    EXPECT_NEAR(dq.policy[k].command.delta, ad.policy[k].command.delta, 1e-6 * limit);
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
    worst = std::max(worst, std::abs(s.command.delta));
    saturated = saturated || s.saturated;
    if (!s.saturated) {
      EXPECT_EQ(s.command.delta, s.requested.delta);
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
    report.requested = u;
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
    EXPECT_LE(std::abs(tr.policy[k].command.delta), limit);
    if (tr.policy[k].saturated) {
      saturated = true;
      EXPECT_GT(std::abs(tr.policy[k].requested.delta), limit);
    }
  }
  EXPECT_TRUE(saturated);
  EXPECT_EQ(tr.stats.jacobian, "difference quotient (CVODE)");

  auto quiet = [limit](double, const Eigen::Ref<const Eigen::VectorXd>& x, PolicySample&) {
    return Inputs<double>{std::clamp(-x(state_index::kTheta), -limit, limit), 0.0};
  };
  const Trajectory bare = simulate(v, quiet, preset.x0, options(1.0));  // wrapped by simulate()
  EXPECT_TRUE(bare.extra_names.empty());
  EXPECT_EQ(bare.policy.front().requested.delta, bare.policy.front().command.delta);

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

// ---- PidAttitude -----------------------------------------------------------------------------

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

// tuned(): on the rigid vehicle (FrozenFuel) the closed loop's attitude poles are where the
// pole placement puts them, (s + r omega)(s^2 + 2 zeta omega s + omega^2); the poles come from
// the AD linear model of the closed loop (closed_loop_state_space), independent of the central
// difference tuned() uses. The other two (v_x, v_z) are at 0: the translation does not feed
// back into the pitch of a rigid body.
TEST(PidAttitude, TunedPolesOnTheRigidVehicle) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const FrozenFuel<TwoMass> rigid(v);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(state_index::kVx) = preset.x0(state_index::kVx);
  const double omega = 0.8, zeta = 0.6, r = 0.3;
  const auto pid = tuned_pid_attitude(rigid, x, omega, zeta, r);
  const auto plant = pid.plant();
  const StateSpace cl = closed_loop_state_space(plant, pid, pid.initial_state(x));
  ASSERT_EQ(cl.A.rows(), 5);
  EXPECT_EQ(cl.states.back().name, "theta_integral");
  EXPECT_EQ(cl.states.back().unit, "rad s");
  Eigen::VectorXcd poles = cl.A.eigenvalues();
  std::vector<std::complex<double>> expected = {
      {-r * omega, 0.0},
      {-zeta * omega, omega * std::sqrt(1.0 - zeta * zeta)},
      {-zeta * omega, -omega * std::sqrt(1.0 - zeta * zeta)},
      {0.0, 0.0},
      {0.0, 0.0}};
  for (const auto& e : expected) {
    double nearest = 1e300;
    Eigen::Index at = -1;
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      if (std::abs(poles(k) - e) < nearest) {
        nearest = std::abs(poles(k) - e);
        at = k;
      }
    }
    EXPECT_LT(nearest, 1e-6 * omega) << "expected pole " << e;
    poles(at) = 1e300;  // used
  }
}

// The integral removes the steady attitude error a constant disturbance moment leaves under PD
// (same bandwidth and damping, slosh modes in the loop): PD settles at a nonzero theta; PID
// drives it to zero.
TEST(PidAttitude, RemovesTheSteadyErrorOfAConstantDisturbance) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  Eigen::VectorXd trim = Eigen::VectorXd::Zero(v.state_size());
  trim(state_index::kVx) = preset.x0(state_index::kVx);
  const double Md = 200.0;  // [N m], a small thrust misalignment
  const PdAttitude pd = PdAttitude::tuned(v, trim, 0.5, 0.7);
  const auto pid = tuned_pid_attitude(v, trim, 0.5, 0.7, 0.3);
  auto disturbed = [Md](const auto& law) {
    return [&law, Md](double t, const auto& x) {
      auto u = law(t, x);
      u.M += Md;
      return u;
    };
  };
  const Trajectory with_pd = simulate(v, disturbed(pd), trim, options(300.0));
  const auto plant = pid.plant();
  const Trajectory with_pid =
      simulate(plant, disturbed(pid), pid.initial_state(trim), options(300.0));
  ASSERT_EQ(with_pd.t.back(), 300.0);
  ASSERT_EQ(with_pid.t.back(), 300.0);
  // PD: theta_ddot = b delta + c M = 0 with delta = -kp theta in the steady state (the slosh
  // masses' static deflection under the side force shifts it a little): theta = c Md / (b kp).
  const Eigen::Index theta_dot[] = {state_index::kThetaDot};
  const InputChannel both[] = {InputChannel::kDelta, InputChannel::kMoment};
  const LinearModel lm = linearize(v, trim, Inputs<double>{}, theta_dot, both);
  const double rigid_estimate = lm.B(0, 1) * Md / (lm.B(0, 0) * pd.kp());
  const double theta_pd = with_pd.x.back()(state_index::kTheta);
  EXPECT_NEAR(theta_pd, rigid_estimate, 0.2 * std::abs(rigid_estimate));
  const double theta_pid = with_pid.x.back()(state_index::kTheta);
  EXPECT_LT(std::abs(theta_pid), 1e-3 * std::abs(theta_pd)) << theta_pid << " vs " << theta_pd;
  // The integral holds the moment: ki z = -delta with delta balancing Md.
  EXPECT_NEAR(with_pid.policy.back().command.delta,
              -pid.gains().ki * with_pid.x.back()(v.state_size()),
              1e-3 * std::abs(with_pid.policy.back().command.delta));
}

// Back-calculation anti-windup: a large attitude error saturates the gimbal for a long time;
// without anti-windup (tracking_time = +inf) the integral winds up and the attitude
// overshoots far more than with the default tracking time.
TEST(PidAttitude, BackCalculationLimitsTheOvershootAfterSaturation) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(v.state_size());
  x0(state_index::kVx) = preset.x0(state_index::kVx);
  x0(state_index::kTheta) = 0.2;  // [rad]
  // The first command, kp 0.2 rad = 0.7 deg, is seven times the limit: about 10 s saturated.
  const double limit = 0.1 * presets::kDeg;
  const auto guarded = tuned_pid_attitude(v, x0, 0.5, 0.7, 0.3, limit);
  const auto wound =
      tuned_pid_attitude(v, x0, 0.5, 0.7, 0.3, limit, 0.0, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(guarded.tracking_time()));
  EXPECT_GT(guarded.tracking_time(), 0.0);
  auto overshoot = [&](const auto& pid) {
    const auto plant = pid.plant();
    const Trajectory tr = simulate(plant, pid, pid.initial_state(x0), options(200.0));
    EXPECT_EQ(tr.t.back(), 200.0);
    double lowest = 0.0;
    bool saturated = false;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      lowest = std::min(lowest, tr.x[k](state_index::kTheta));
      saturated = saturated || tr.policy[k].saturated;
      EXPECT_LE(std::abs(tr.policy[k].command.delta), limit);
    }
    EXPECT_TRUE(saturated);
    return -lowest / x0(state_index::kTheta);
  };
  const double with_aw = overshoot(guarded), without = overshoot(wound);
  // Measured: 0.14 with anti-windup, 0.74 without; the unsaturated loop (same gains, small
  // theta0) overshoots 0.30 (the integral's zero).
  EXPECT_LT(with_aw, 0.3 * without) << with_aw << " vs " << without;
  EXPECT_LT(with_aw, 0.3) << with_aw;
}

// Behind a rate-limited gimbal: the gimbal angle never moves faster than the limit.
TEST(PidAttitude, FliesBehindARateLimitedGimbal) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const double rate = 0.5 * presets::kDeg;  // [rad/s]
  const RateLimitedGimbal servo(v, rate);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(servo.state_size());
  x0.head(v.state_size()) = preset.x0;
  // The servo's gimbal angle is a state (no instant pitch authority at the command): tune on
  // the vehicle and fly the gains behind the servo.
  EXPECT_NE(message_of([&] {
              (void)tuned_pid_attitude(servo, x0, 0.5, 0.7);
            }).find("tune on its vehicle() and pass the gains"),
            std::string::npos);
  const PidAttitude pid(servo, tuned_pid_attitude(v, preset.x0, 0.5, 0.7, 0.3).gains(),
                        3.0 * presets::kDeg);
  const auto plant = pid.plant();
  EXPECT_EQ(plant.state_names()[static_cast<std::size_t>(v.state_size())], "gimbal_angle");
  const Trajectory tr = simulate(plant, pid, pid.initial_state(x0), options(60.0));
  ASSERT_EQ(tr.t.back(), 60.0);
  const Eigen::Index g = v.state_size();
  for (std::size_t k = 1; k < tr.size(); ++k)
    EXPECT_LE(std::abs(tr.x[k](g) - tr.x[k - 1](g)), rate * 0.5 * (1.0 + 1e-9)) << tr.t[k];
  EXPECT_LT(std::abs(tr.x.back()(state_index::kTheta)), 0.1 * preset.x0(state_index::kTheta));
}

// The loop broken at the gimbal on the rigid vehicle is L(s) = b (kd s^2 + kp s + ki) / s^3
// (-K(s) G(s) with G = b / s^2 from theta): loop_margins' phase margin and crossover equal
// those of this closed form (crossover by bisection on |L| = 1).
TEST(PidAttitude, RigidLoopMarginsMatchTheClosedForm) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const FrozenFuel<TwoMass> rigid(v);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(state_index::kVx) = preset.x0(state_index::kVx);
  const auto pid = tuned_pid_attitude(rigid, x, 0.8, 0.6, 0.3);
  const auto plant = pid.plant();
  const StateSpace L = loop_transfer(loop_at_actuator_state_space(plant, pid, pid.initial_state(x)),
                                     InputChannel::kDelta);
  const LoopMargins m = loop_margins(L);
  ASSERT_TRUE(m.classical_defined) << m.undefined_reason;
  const double b = detail::pitch_authority(rigid, x, "test");
  const PidGains g = pid.gains();
  auto l = [&](double w) {
    const std::complex<double> s(0.0, w);
    return b * (g.kd * s * s + g.kp * s + g.ki) / (s * s * s);
  };
  double lo = 1e-3, hi = 1e2;  // |L| falls through 1 once (a type-3 loop with two zeros)
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (std::abs(l(mid)) > 1.0 ? lo : hi) = mid;
  }
  const double wc = std::sqrt(lo * hi);
  const double pm = 180.0 + std::arg(l(wc)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(m.phase_margin_omega, wc, 1e-6 * wc);
  EXPECT_NEAR(m.phase_margin_deg, pm, 1e-5);
}

TEST(PidAttitude, RefusesBadInput) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const PidGains ok{1.0, 0.1, 2.0};
  EXPECT_NE(message_of([&] {
              PidAttitude(v, PidGains{std::nan(""), 0.1, 2.0});
            }).find("PidAttitude.kp = nan"),
            std::string::npos);
  EXPECT_NE(message_of([&] { PidAttitude(v, ok, 0.0); }).find("PidAttitude.delta_max = 0"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              PidAttitude(v, ok, 0.1, 0.0, -1.0);
            }).find("PidAttitude.tracking_time = -1: must be > 0 s"),
            std::string::npos);
  // No default tracking time when T_i = kp / ki < 0.
  EXPECT_NE(message_of([&] {
              PidAttitude(v, PidGains{1.0, -0.1, 2.0});
            }).find("no default for kp = 1, ki = -0.1, kd = 2"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              (void)tuned_pid_attitude(v, preset.x0, 0.5, 0.7, 0.0);
            }).find("PidAttitude::tuned.r = 0"),
            std::string::npos);
  const PidAttitude pid(v, ok);
  // The vehicle's state without the integral is not the policy's state.
  EXPECT_NE(message_of([&] {
              (void)pid(0.0, preset.x0);
            }).find("state size = 8: must equal 9 (the plant's state, then theta_integral"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              (void)pid.initial_state(Eigen::VectorXd::Zero(3));
            }).find("PidAttitude::initial_state.x.size() = 3"),
            std::string::npos);
  // With ki = 0 there is nothing to wind up: no anti-windup, a PD with an idle integral.
  EXPECT_TRUE(std::isinf(PidAttitude(v, PidGains{1.0, 0.0, 2.0}).tracking_time()));
}

TEST(Limited, ClampsAndReports) {
  const Limited lim(FixedInputs{0.2, -5e5}, ActuatorLimits{0.1, 1e5});
  const Eigen::VectorXd x = presets::avum_two_mass().x0;
  const Inputs<double> u = lim(0.0, x);
  EXPECT_EQ(u.delta, 0.1);
  EXPECT_EQ(u.M, -1e5);
  const PolicySample s = lim.report(0.0, x);
  EXPECT_TRUE(s.saturated);
  EXPECT_EQ(s.requested.delta, 0.2);
  EXPECT_EQ(s.requested.M, -5e5);
  const PolicySample free = Limited(FixedInputs{0.05, 0.0}, ActuatorLimits{0.1}).report(0.0, x);
  EXPECT_FALSE(free.saturated);
  EXPECT_THROW(Limited(FixedInputs{}, ActuatorLimits{-1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace slosh
