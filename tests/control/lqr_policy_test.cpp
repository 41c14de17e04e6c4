// SPDX-License-Identifier: MIT
// LQR on the vehicle models: section 4.2.1 (pendulum) reproduced and flown on the nonlinear
// plant; the thesis's mass-spring LQR state (3.33) is uncontrollable; the proper mass-spring
// linearization has a weak mode; gain scheduling over v_x.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "slosh/control/lqr_policy.hpp"
#include "slosh/cvode.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

const std::array<InputChannel, 2> kBothInputs{InputChannel::kDelta, InputChannel::kMoment};

/// Section 4.2.1 (states, inputs, Q, R, operating point): slosh/sample_models.hpp.
LqrDesign pendulum_design() { return samples::pendulum_lqr_design(); }

// Section 4.2.1 with Q = I, R = diag(10, 0.01) on our (unrounded) A and B. The closed-loop
// eigenvalues are the printed ones to their rounding. The delta row of K is the printed one to
// its rounding; the M row differs by ~2 % in its first three entries and by 13 % in K(2,4)
// (0.0764 against 0.0878), because the thesis solved the Riccati equation with B rounded to 4
// decimals (B(2,2) printed 0.0014 for 0.0013747) and that row is 100 B(:,2)^T S.
TEST(LqrPolicy, PendulumSection421) {
  const auto d = pendulum_design();
  const Eigen::Matrix<double, 2, 4> K_printed = samples::printed_pendulum_lqr_K();
  EXPECT_EIGEN_NEAR(d.lqr.K.row(0), K_printed.row(0), 5e-4);
  // M row: its first three entries to 3 % of the printed values.
  const Eigen::RowVector3d m_row_tol = 0.03 * K_printed.row(1).head<3>().cwiseAbs();
  EXPECT_EIGEN_NEAR(d.lqr.K.row(1).head<3>(), K_printed.row(1).head<3>(), m_row_tol);
  const auto poles_printed = samples::printed_pendulum_lqr_poles();
  for (const auto& p : poles_printed) {
    double best = 1e9;
    for (Eigen::Index i = 0; i < 4; ++i)
      best = std::min(best, std::abs(d.lqr.closed_loop_poles(i) - p));
    EXPECT_LT(best, 1e-4) << p;
  }
  EXPECT_LT(d.lqr.relative_residual, 1e-12);
  EXPECT_FALSE(d.controllability.any_weak);
}

// The LQR flown on the nonlinear pendulum plant from the thesis initial conditions settles
// theta and psi. v_z is not a design state: it ends near the inertial transverse velocity the
// vehicle started with (about 0.8 m/s here, since v_z0 = 350 m/s at theta_0 = 2 deg and
// v_x0 = 1e4 m/s is almost along the inertial axis), not at a regulated value.
TEST(LqrPolicy, PendulumClosedLoopSettles) {
  const auto preset = presets::pendulum_table_4_1();
  const auto v = make_vehicle<1>(preset.parameters);
  const LqrPolicy policy(pendulum_design());
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 660};
  const Trajectory tr = simulate(v, policy, preset.x0, opt);
  ASSERT_EQ(tr.t.back(), 660.0);
  // Slowest pole -0.33 1/s: after 60 s the transient is down by exp(-20).
  for (std::size_t k = 0; k < tr.size(); ++k) {
    if (tr.t[k] < 60.0) continue;
    EXPECT_LT(std::abs(tr.x[k](2)), 1e-6) << "theta at t = " << tr.t[k];
    EXPECT_LT(std::abs(tr.x[k](4)), 1e-6) << "psi at t = " << tr.t[k];
  }
  const double th0 = preset.x0(2),
               Z0 = -std::sin(th0) * preset.x0(0) + std::cos(th0) * preset.x0(1);
  EXPECT_NEAR(tr.x.back()(1), Z0, 0.2);
}

// The thesis's state (3.33) carries v_z_dot as a state with no dynamics (its row of A and B is
// zero, section 3.2.1): the pair is uncontrollable by construction and LQR must refuse it,
// naming the mode, rather than "chaos".
TEST(LqrPolicy, ThesisMassSpringStateIsUncontrollable) {
  const double vx = 3000.0;
  const Eigen::MatrixXd A = samples::printed_mass_spring_lqr_A(vx);
  const Eigen::MatrixXd B = samples::printed_mass_spring_lqr_B();
  const auto rep = controllability(A, B);
  EXPECT_TRUE(rep.any_uncontrollable);
  EXPECT_LT(rep.kalman_rank, 6);
  const Eigen::Matrix2d R = samples::mass_spring_lqr_R();
  try {
    (void)lqr(A, B, Eigen::MatrixXd::Identity(6, 6), R);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stabilizable"), std::string::npos) << e.what();
  }
}

// The proper linearization [v_z, theta, theta_dot, s_1, s_1_dot] at frozen v_x is controllable
// in exact arithmetic, but the unscaled PBH test flags a mode at lambda ~ 0 (the direction
// theta - v_z / v_x of the velocity vector) as weak, and LQR with Q = I leaves it with a time
// constant of order 1e6 s, far beyond the 660 s burn.
TEST(LqrPolicy, ProperMassSpringLinearizationHasAWeakMode) {
  auto p = presets::avum_two_mass().parameters;
  p.modes.resize(1);
  const auto v = make_vehicle<1>(p);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  x0(0) = 3000.0;
  const std::array<Eigen::Index, 5> states{1, 2, 3, 4, 5};
  const Eigen::Matrix2d R = samples::mass_spring_lqr_R();
  const auto d =
      design_lqr(v, x0, Inputs<double>{}, states, kBothInputs, Eigen::MatrixXd::Identity(5, 5), R);
  EXPECT_TRUE(d.controllability.any_weak);
  EXPECT_FALSE(d.controllability.any_uncontrollable);
  EXPECT_LT(std::abs(d.controllability.weakest_eigenvalue), 1e-9);
  // The weak direction, in original units, is theta - v_z / v_x.
  const Eigen::VectorXcd w = d.controllability.weakest_left_eigenvector_unscaled;
  EXPECT_NEAR(std::abs(w(0) / w(1)), 1.0 / 3000.0, 1e-2 / 3000.0);
  double slowest = -1e9;
  for (Eigen::Index i = 0; i < 5; ++i)
    slowest = std::max(slowest, d.lqr.closed_loop_poles(i).real());
  EXPECT_LT(slowest, 0.0);
  EXPECT_GT(-1.0 / slowest, 1e5);  // time constant [s]
}

// A schedule over v_x interpolates K linearly between the designs. The designs over
// [v_z, theta, theta_dot] differ because v_x enters A through a_z = v_z_dot - theta_dot v_x.
TEST(LqrPolicy, ScheduleInterpolatesBetweenDesigns) {
  const auto v = make_vehicle<2>(presets::avum_two_mass().parameters);
  const std::array<Eigen::Index, 3> states{1, 2, 3};
  const Eigen::Matrix2d R = samples::mass_spring_lqr_R();
  std::vector<LqrDesign> designs;
  const std::vector<double> speeds{2000.0, 4000.0};
  for (double s : speeds) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
    x(0) = s;
    designs.push_back(
        design_lqr(v, x, Inputs<double>{}, states, kBothInputs, Eigen::Matrix3d::Identity(), R));
  }
  ASSERT_GT((designs[0].lqr.K - designs[1].lqr.K).norm(), 1e-3 * designs[0].lqr.K.norm());
  const LqrPolicy policy(designs, speeds);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
  x(1) = 2.0;   // v_z
  x(2) = 0.01;  // theta
  auto expected = [&](const Eigen::MatrixXd& K) -> Eigen::Vector2d {
    return -K * Eigen::Vector3d(2.0, 0.01, 0.0);
  };
  x(0) = 3000.0;
  const Eigen::Vector2d mid = 0.5 * (expected(designs[0].lqr.K) + expected(designs[1].lqr.K));
  EXPECT_NEAR(policy(0.0, x).delta, mid(0), 1e-12);
  EXPECT_NEAR(policy(0.0, x).M, mid(1), 1e-12);
  x(0) = 1000.0;  // held below the first speed
  EXPECT_NEAR(policy(0.0, x).M, expected(designs[0].lqr.K)(1), 1e-12);
  x(0) = 9000.0;  // held above the last
  EXPECT_NEAR(policy(0.0, x).delta, expected(designs[1].lqr.K)(0), 1e-12);
  EXPECT_THROW(LqrPolicy(designs, std::vector<double>{4000.0, 2000.0}), std::invalid_argument);

  // A schedule shares one reference over the design states and inputs: a design linearized
  // about another v_z, or another u_ref, is refused with the field named.
  auto other = designs;
  other[1].x_ref(1) = 5.0;
  try {
    const LqrPolicy bad(other, speeds);
    ADD_FAILURE() << "a differing x_ref was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("designs[1].x_ref(1) = 5"), std::string::npos) << e.what();
  }
  other = designs;
  other[1].u_ref.M = 1.0;
  try {
    const LqrPolicy bad(other, speeds);
    ADD_FAILURE() << "a differing u_ref was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("designs[1].u_ref.M = 1"), std::string::npos) << e.what();
  }
  // v_x is not a design state here, so the designs' differing x_ref(0) is fine (above).
}

TEST(LqrPolicy, LinearizeRefusesRepeatedStatesAndInputs) {
  const auto v = make_vehicle<2>(presets::avum_two_mass().parameters);
  const Eigen::VectorXd x = presets::avum_two_mass().x0;
  const std::array<Eigen::Index, 3> repeated{1, 2, 1};
  try {
    (void)linearize(v, x, Inputs<double>{}, repeated, kBothInputs);
    ADD_FAILURE() << "a repeated state index was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("states[2] = 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("states[0]"), std::string::npos) << e.what();
  }
  const std::array<InputChannel, 2> twice{InputChannel::kMoment, InputChannel::kMoment};
  const std::array<Eigen::Index, 2> fine{1, 2};
  EXPECT_THROW((void)linearize(v, x, Inputs<double>{}, fine, twice), std::invalid_argument);
  EXPECT_NO_THROW((void)linearize(v, x, Inputs<double>{}, fine, kBothInputs));
  const std::array<InputChannel, 1> bogus{static_cast<InputChannel>(2)};
  EXPECT_THROW((void)linearize(v, x, Inputs<double>{}, fine, bogus), std::invalid_argument);
}

}  // namespace
}  // namespace slosh
