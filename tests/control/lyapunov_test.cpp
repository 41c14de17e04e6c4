// SPDX-License-Identifier: MIT
// Lyapunov laws in closed loop: V_dot <= 0 and V decreasing along unsaturated trajectories, the
// printed mass-spring law destabilizes, and limits hold on the physical plant.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "slosh/cvode.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

// Checks V_dot <= tol * scale at every sample and V non-increasing (to tol) and falling.
void expect_lyapunov_decrease(const Trajectory& tr, double tol) {
  ASSERT_EQ(tr.extra_names.size(), 5u);  // u1, u2, sin_required, V, V_dot
  const double V0 = tr.policy.front().extra(3);
  double worst_vdot = -1e300, worst_rise = -1e300;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const double V = tr.policy[k].extra(3), Vdot = tr.policy[k].extra(4);
    worst_vdot = std::max(worst_vdot, Vdot / V0);
    if (k > 0) worst_rise = std::max(worst_rise, (V - tr.policy[k - 1].extra(3)) / V0);
  }
  EXPECT_LE(worst_vdot, tol);
  EXPECT_LE(worst_rise, tol);
  EXPECT_LT(tr.policy.back().extra(3), 0.5 * V0);
}

TEST(Lyapunov, MassSpringCorrectedLawIdealModeThesisGains) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const MassSpringLyapunov law(thesis_mass_spring_gains());
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 660};
  opt.slosh_bound = 1.0;  // m: the AVUM tank is of order a metre
  const Trajectory tr = simulate_commanded_acceleration(v, law, preset.x0, opt);
  ASSERT_EQ(tr.t.back(), 660.0);
  expect_lyapunov_decrease(tr, 1e-9);
  // The guaranteed rate holds exactly in the transformed-input loop.
  for (std::size_t k = 0; k < tr.size(); k += 50)
    EXPECT_NEAR(tr.policy[k].extra(4), law.V_dot_guaranteed(tr.x[k]), 1e-9 * law.V(preset.x0));
  // What the thesis gains cost: infeasible at t = 0 (no gimbal angle), and slosh amplitudes far
  // outside the small-amplitude model, which the validity check flags.
  EXPECT_TRUE(tr.policy.front().infeasible);
  EXPECT_LT(tr.policy.front().extra(2), -1e4);  // required sine
  EXPECT_GT(tr.max_abs_slosh, 1.0);
  EXPECT_GT(tr.out_of_bounds_samples(), 0u);
  EXPECT_FALSE(std::isnan(tr.first_out_of_bounds_time));
  EXPECT_LT(std::abs(tr.x.back()(1)), 1e-3);  // v_z driven to zero
}

TEST(Lyapunov, PrintedMassSpringLawIsDestabilizing) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const MassSpringLyapunov printed(thesis_mass_spring_gains(), MassSpringLaw::kPrinted);
  SimulationOptions opt;
  opt.cvode.stop_time = 0.5;
  const Trajectory tr = simulate_commanded_acceleration(v, printed, preset.x0, opt);
  // theta_ddot = 5 theta + 20 theta_dot: an eigenvalue near +20.2 1/s.
  EXPECT_GT(std::abs(tr.x.back()(2)), 100.0 * std::abs(preset.x0(2)));
  EXPECT_GT(tr.policy.back().extra(3), 100.0 * tr.policy.front().extra(3));
}

TEST(Lyapunov, PendulumLawReproducesPrintedCoefficients) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const PendulumLyapunov law(v);
  const auto g = thesis_pendulum_gains();
  EXPECT_NEAR(g.T1 * g.q3 * law.k(), 2.128, 5e-4);        // u1 coefficient, section 4.2.2
  EXPECT_NEAR(g.q3 * law.k_ax(), 6.991e-3, 5e-7);         // u2: sin(psi) coefficient
  EXPECT_NEAR(g.q3 * law.eps_over_J(), 2.0213e-5, 5e-9);  // u2: psi_dot coefficient
}

template <class Run>
void pendulum_closed_loop(Run&& run) {
  const auto preset = presets::pendulum_table_4_1();
  const auto v = make_vehicle<1>(preset.parameters);
  const PendulumLyapunov law(v);
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 660};
  const Trajectory tr = run(v, law, preset.x0, opt);
  ASSERT_EQ(tr.t.back(), 660.0);
  // The law's a_x is the nominal F/(m+m_f); the plant's differs slightly when the gimbal works,
  // which bounds V_dot by a small positive amount relative to V(0).
  expect_lyapunov_decrease(tr, 1e-6);
  for (const auto& s : tr.policy) EXPECT_FALSE(s.infeasible);
  EXPECT_LT(std::abs(tr.x.back()(2)), 1e-3);  // theta
  EXPECT_LT(std::abs(tr.x.back()(4)), 1e-2);  // psi
}

TEST(Lyapunov, PendulumCorrectedLawIdealMode) {
  pendulum_closed_loop([](const auto& v, const auto& law, const auto& x0, const auto& opt) {
    return simulate_commanded_acceleration(v, law, x0, opt);
  });
}

TEST(Lyapunov, PendulumCorrectedLawPhysicalPlant) {
  pendulum_closed_loop([](const auto& v, const auto& law, const auto& x0, const auto& opt) {
    return simulate(v, ExactInversion(v, law), x0, opt);
  });
}

// On the physical plant with a gimbal limit, the applied angle never exceeds it and the
// saturation is recorded.
TEST(Lyapunov, GimbalLimitHoldsOnThePhysicalPlant) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const double limit = 5.0 * presets::kDeg;
  const ExactInversion act(v, MassSpringLyapunov(thesis_mass_spring_gains()),
                           ActuatorLimits{limit});
  SimulationOptions opt;
  opt.cvode.stop_time = 60.0;
  const Trajectory tr = simulate(v, act, preset.x0, opt);
  ASSERT_EQ(tr.t.back(), 60.0);
  std::size_t saturated = 0;
  for (const auto& s : tr.policy) {
    EXPECT_LE(std::abs(s.command.delta), limit + 1e-15);
    saturated += s.saturated ? 1 : 0;
  }
  EXPECT_GT(saturated, tr.size() / 2);
  EXPECT_TRUE(tr.policy.front().saturated);
}

// With a gimbal rate limit the gimbal angle is a state: it never moves faster than the limit
// and never leaves the angle limit, whatever the controller commands.
TEST(Lyapunov, GimbalRateLimitHolds) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const double limit = 5.0 * presets::kDeg, rate = 2.0 * presets::kDeg;  // 2 deg/s
  const RateLimitedGimbal servo(v, rate, 0.05);
  const ExactInversion act(servo, MassSpringLyapunov(thesis_mass_spring_gains()),
                           ActuatorLimits{limit});
  ASSERT_TRUE(act.behind_gimbal());
  Eigen::VectorXd x0(9);
  x0 << preset.x0, 0.0;
  SimulationOptions opt;
  opt.cvode.stop_time = 20.0;
  opt.cvode.output = OutputGrid{.dt = 0.01, .count = 0};
  const Trajectory tr = simulate(servo, act, x0, opt);
  ASSERT_EQ(tr.t.back(), 20.0);
  EXPECT_EQ(tr.names.back(), "gimbal_angle");
  double fastest = 0.0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    fastest = std::max(fastest, std::abs(tr.x[k](8) - tr.x[k - 1](8)) / (tr.t[k] - tr.t[k - 1]));
    EXPECT_LE(std::abs(tr.x[k](8)), limit + 1e-9);
  }
  // The exact state derivative is clamped to the rate; the sampled difference quotient also
  // carries the integration error of the two samples it differences (CVODE controls the
  // local error to atol + rtol |delta_g|; allow ten times that, accumulated, per sample).
  const double sample_error = 2.0 * 10.0 * (opt.cvode.atol + opt.cvode.rtol * limit) / 0.01;
  EXPECT_LE(fastest, rate + sample_error);
  EXPECT_GT(fastest, 0.9 * rate);  // the limit is active: the command asks for more
  EXPECT_THROW(RateLimitedGimbal(v, 0.0), std::invalid_argument);
}

// ExactInversion drives the plant it was built from: the vehicle (8 states) or the vehicle behind a
// gimbal (9 states, the last the actual gimbal angle, for which the moment is computed). A
// state of the other plant is refused with both sizes named, not silently reinterpreted.
template <class F>
void expect_invalid_argument(F f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  }
}

TEST(Lyapunov, ActuatedRefusesTheStateOfAnotherPlant) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const RateLimitedGimbal servo(v, 2.0 * presets::kDeg, 0.05);
  const MassSpringLyapunov law(thesis_mass_spring_gains());
  const ExactInversion direct(v, law), behind(servo, law);
  EXPECT_FALSE(direct.behind_gimbal());
  EXPECT_EQ(direct.state_size(), 8);
  EXPECT_EQ(behind.state_size(), 9);
  Eigen::VectorXd xg(9);
  xg << preset.x0, 0.01;
  const Eigen::VectorXd xv = preset.x0;
  expect_invalid_argument([&] { (void)direct(0.0, xg); }, {"state.size() = 9", "state size 8"});
  expect_invalid_argument([&] { (void)behind(0.0, xv); },
                          {"state.size() = 8", "RateLimitedGimbal (state size 9)"});
  expect_invalid_argument([&] { (void)direct.report(0.0, xg); }, {"state.size() = 9"});
  // Behind the gimbal the vehicle sees delta_g = x(8): the moment is that of the actual angle,
  // so the pitch acceleration is the commanded u2 whatever the lag (thesis (3.31) inverted at
  // delta_g instead of delta).
  const Inputs<double> u = behind(0.0, xg);
  Eigen::VectorXd xdot(9);
  servo.derivative(xg, u, xdot);
  const TransformedInputs<double> tu = law(0.0, xg);
  EXPECT_NEAR(xdot(state_index::kThetaDot), tu.u2, 1e-9 * std::max(1.0, std::abs(tu.u2)));
}

// With the default limits (|delta| <= 90 deg) an infeasible command puts the gimbal at the
// nearest angle; the AD Newton Jacobian must stay finite there (no asin(+-1)).
TEST(Lyapunov, InfeasibleCommandsKeepTheJacobianFinite) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const ExactInversion act(v, MassSpringLyapunov(thesis_mass_spring_gains()));
  SimulationOptions opt;
  opt.cvode.stop_time = 5.0;
  const Trajectory tr = simulate(v, act, preset.x0, opt);
  ASSERT_EQ(tr.t.back(), 5.0);
  EXPECT_TRUE(tr.policy.front().infeasible);
  EXPECT_NEAR(std::abs(tr.policy.front().command.delta), std::numbers::pi / 2, 1e-9);
  ClosedLoop<decltype(v), decltype(act)> loop(v, act);
  Eigen::MatrixXd J(8, 8);
  loop.jacobian(0.0, preset.x0, J);
  EXPECT_TRUE(J.allFinite());
}

TEST(Lyapunov, InvalidGainsAndVehiclesThrow) {
  EXPECT_THROW(MassSpringLyapunov(MassSpringLyapunovGains{0.0, 1, 1, 1, 1}), std::invalid_argument);
  auto p = presets::pendulum_table_4_1().parameters;
  p.pendulums[0].b = 0.1;
  const auto v = make_vehicle<1>(p);
  EXPECT_THROW(PendulumLyapunov{v}, std::invalid_argument);
}

}  // namespace
}  // namespace slosh
