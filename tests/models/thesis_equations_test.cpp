// SPDX-License-Identifier: MIT
// The assembled equations against the printed thesis equations (3.16)-(3.19) and (4.11)-(4.14),
// and the printed linearization of section 4.2.1.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "slosh/core/linearize.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"

namespace slosh {
namespace {

struct Accelerations {
  double ax, az, thdd;
};

Accelerations body_accelerations(const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
  // a_x = v_x_dot + theta_dot v_z, a_z = v_z_dot - theta_dot v_x (below Eq. (3.19)).
  return {xd(0) + x(3) * x(1), xd(1) - x(3) * x(0), xd(3)};
}

// Residuals of the printed Eqs. (3.16)-(3.19) (left side minus right side).
Eigen::VectorXd printed_mass_spring_residuals(const MassSpringParameters& p,
                                              const Eigen::VectorXd& x, const Eigen::VectorXd& xd,
                                              const Inputs<double>& u) {
  const auto N = static_cast<Eigen::Index>(p.modes.size());
  const auto [ax, az, thdd] = body_accelerations(x, xd);
  const double m = p.body.m, h1 = p.body.h1, F = p.body.F, thd = x(3);
  double mf = p.fixed.m0,
         IT = p.body.I + p.fixed.I0 + m * h1 * h1 + p.fixed.m0 * p.fixed.L0 * p.fixed.L0;
  for (Eigen::Index n = 0; n < N; ++n) {
    const auto& q = p.modes[static_cast<std::size_t>(n)];
    mf += q.m;
    IT += q.m * (q.L * q.L + x(4 + n) * x(4 + n)) + q.I;
  }
  Eigen::VectorXd r(3 + N);
  r(0) = (m + mf) * ax + m * h1 * thd * thd - F * std::cos(u.delta);
  r(1) = (m + mf) * az + m * h1 * thdd - F * std::sin(u.delta);
  r(2) = IT * thdd + m * h1 * az - u.M - F * (h1 + p.body.h2) * std::sin(u.delta);
  for (Eigen::Index n = 0; n < N; ++n) {
    const auto& q = p.modes[static_cast<std::size_t>(n)];
    const double s = x(4 + n), sd = x(4 + N + n), sdd = xd(4 + N + n);
    r(0) += q.m * (s * thdd + 2.0 * sd * thd);
    r(1) += q.m * (sdd - s * thd * thd);
    r(2) += q.m * (s * ax - q.L * sdd + 2.0 * s * sd * thd);
    r(3 + n) = q.m * (sdd + az - q.L * thdd - s * thd * thd) + q.k * s + q.c * sd;
  }
  return r;
}

Inputs<double> random_inputs(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {0.3 * u(rng), 200.0 * u(rng)};
}

// With the fuel mass centre at the tank centre (m0 L0 + sum m_n L_n = 0) the general model
// satisfies the printed (3.16)-(3.19) exactly.
TEST(ThesisEquations, MassSpringReducesToPrintedEquationsWhenFuelCentred) {
  auto p = presets::avum_four_mass().parameters;
  double moment = 0.0;
  for (const auto& q : p.modes) moment += q.m * q.L;
  p.fixed.L0 = -moment / p.fixed.m0;
  const auto v = make_vehicle(p);
  ASSERT_NEAR(v.fuel_first_moment_at_rest(), 0.0, 1e-12);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 0.3);
    const auto u = random_inputs(rng);
    const Eigen::VectorXd xd = v.derivative(x, u);
    const Eigen::VectorXd r = printed_mass_spring_residuals(p, x, xd, u);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * p.body.F) << r.transpose();
  }
}

// With the printed Table 3.1 (offset -0.37 kg m) the printed equations miss exactly the terms
// the general model keeps: residuals offset*theta_dot^2, offset*theta_ddot, offset*a_z
// (errata E1).
TEST(ThesisEquations, MassSpringPrintedEquationsMissTheOffsetTerms) {
  const auto p = presets::avum_two_mass().parameters;
  const auto v = make_vehicle<2>(p);
  const double off = v.fuel_first_moment_at_rest();
  EXPECT_NEAR(off, 205.0 * 0.135 + 195.0 * -0.145 + 6.5 * 0.035, 1e-12);
  EXPECT_NEAR(off, -0.37, 0.005);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 0.3);
    const auto u = random_inputs(rng);
    const Eigen::VectorXd xd = v.derivative(x, u);
    const Eigen::VectorXd r = printed_mass_spring_residuals(p, x, xd, u);
    const auto acc = body_accelerations(x, xd);
    EXPECT_NEAR(r(0), off * x(3) * x(3), 1e-9 * p.body.F);
    EXPECT_NEAR(r(1), off * acc.thdd, 1e-9 * p.body.F);
    EXPECT_NEAR(r(2), off * acc.az, 1e-9 * p.body.F);
    EXPECT_NEAR(r(3), 0.0, 1e-9 * p.body.F);
    EXPECT_NEAR(r(4), 0.0, 1e-9 * p.body.F);
  }
}

// One pendulum hinged at the tank centre, no fixed mass: exactly Eqs. (4.11)-(4.14).
TEST(ThesisEquations, PendulumReducesToPrintedEquations) {
  const auto p = presets::pendulum_table_4_1().parameters;
  const auto v = make_vehicle<1>(p);
  const double m = p.body.m, I = p.body.I, F = p.body.F, h1 = p.body.h1, h2 = p.body.h2;
  const double mf = p.pendulums[0].m, If = p.pendulums[0].I, a = p.pendulums[0].a,
               eps = p.pendulums[0].epsilon;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = samples::random_state(1, rng, 1.2);
    const auto u = random_inputs(rng);
    const Eigen::VectorXd xd = v.derivative(x, u);
    const auto [ax, az, thdd] = body_accelerations(x, xd);
    const double psi = x(4), psid = x(5), psidd = xd(5), thd = x(3);
    const double w2 = (thd + psid) * (thd + psid);
    const double r411 = (m + mf) * ax + mf * a * (thdd + psidd) * std::sin(psi) +
                        m * h1 * thd * thd + mf * a * w2 * std::cos(psi) - F * std::cos(u.delta);
    const double r412 = (m + mf) * az + mf * a * (thdd + psidd) * std::cos(psi) + m * h1 * thdd -
                        mf * a * w2 * std::sin(psi) - F * std::sin(u.delta);
    const double r413 = (I + m * h1 * h1) * thdd + m * h1 * az - eps * psid - u.M -
                        F * (h1 + h2) * std::sin(u.delta);
    const double r414 = (If + mf * a * a) * (thdd + psidd) +
                        mf * a * (ax * std::sin(psi) + az * std::cos(psi)) + eps * psid;
    EXPECT_NEAR(r411, 0.0, 1e-9 * F);
    EXPECT_NEAR(r412, 0.0, 1e-9 * F);
    EXPECT_NEAR(r413, 0.0, 1e-9 * F);
    EXPECT_NEAR(r414, 0.0, 1e-9 * F);
  }
}

// Section 4.2.1: the linearization over [theta, theta_dot, psi, psi_dot] with inputs
// [delta, M] reproduces the printed A and B to their printed rounding, except A(2,4), printed
// -0.00025, which the derivation gives as +0.00025 (errata E5).
TEST(ThesisEquations, PendulumLinearizationMatchesSection421) {
  const auto preset = presets::pendulum_table_4_1();
  const auto v = make_vehicle<1>(preset.parameters);
  for (double vx : {0.0, 3000.0, 10000.0}) {  // v_x does not enter the pitch/slosh block
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
    x0(0) = vx;
    const auto lm = linearize(v, x0, Inputs<double>{}, samples::kPendulumLqrStates,
                              samples::kPendulumLqrInputs);
    Eigen::Matrix4d A_printed = samples::printed_pendulum_lqr_A();
    A_printed(1, 3) = +0.00025;  // the sign the derivation gives (errata E5)
    const Eigen::Matrix<double, 4, 2> B_printed = samples::printed_pendulum_lqr_B();
    // Half a unit in the last printed digit (A(2,4) is printed to 5 decimals, the rest to 4).
    Eigen::Matrix4d A_tol = Eigen::Matrix4d::Constant(5e-5);
    A_tol(1, 3) = 5e-6;
    EXPECT_EIGEN_NEAR(lm.A, A_printed, A_tol) << "v_x = " << vx;
    EXPECT_EIGEN_NEAR(lm.B, B_printed, 5e-5) << "v_x = " << vx;
    EXPECT_GT(lm.A(1, 3), 0.0) << "the printed sign of A(2,4) is negative; the derivation gives +";
    // Unrounded values; an independent plain linear solve of (4.11)-(4.14) by a reviewer gave
    // the same digits (docs/theory.md section 8).
    EXPECT_NEAR(lm.A(1, 2), -0.004972704, 1e-8);
    EXPECT_NEAR(lm.A(1, 3), 0.0002468155, 1e-9);
    EXPECT_NEAR(lm.A(3, 2), -0.6986649, 1e-6);
    EXPECT_NEAR(lm.A(3, 3), -0.002266868, 1e-8);
    EXPECT_NEAR(lm.B(1, 0), 0.7628957, 1e-6);
    EXPECT_NEAR(lm.B(1, 1), 0.0013747, 1e-7);
    EXPECT_NEAR(lm.B(3, 0), -1.424265, 1e-6);
    EXPECT_NEAR(lm.B(3, 1), -0.001299029, 1e-8);
  }
}

}  // namespace
}  // namespace slosh
