// SPDX-License-Identifier: MIT
// Tests of slosh::lqr, including the thesis pendulum case (section 4.2.1).
#include "slosh/control/lqr.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"

namespace {

using Eigen::MatrixXd;

// Section 4.2.1 as printed (slosh/sample_models.hpp), with A(2,4) = a24 (printed -0.00025).
MatrixXd pendulum_A(double a24) {
  MatrixXd A = slosh::samples::printed_pendulum_lqr_A();
  A(1, 3) = a24;
  return A;
}

MatrixXd pendulum_B() { return slosh::samples::printed_pendulum_lqr_B(); }

MatrixXd pendulum_Q() { return slosh::samples::pendulum_lqr_Q(); }

MatrixXd pendulum_R() { return slosh::samples::pendulum_lqr_R(); }

MatrixXd printed_K() { return slosh::samples::printed_pendulum_lqr_K(); }

// Tolerance for comparing with the thesis' printed gains, per entry:
//   5e-5 (the print rounds to 4 decimals) + 1e-3 |K_printed| (the printed model data A, B are
//   themselves rounded to 2-4 significant digits; a fit within that rounding reproduces the
//   printed K exactly for A(2,4) = +0.00025, see docs/control-riccati.md).
double k_tolerance(double printed) { return 5e-5 + 1e-3 * std::abs(printed); }

// Count of K entries outside k_tolerance.
int k_mismatches(const MatrixXd& K) {
  const MatrixXd Kp = printed_K();
  int bad = 0;
  for (Eigen::Index i = 0; i < Kp.rows(); ++i)
    for (Eigen::Index j = 0; j < Kp.cols(); ++j)
      if (std::abs(K(i, j) - Kp(i, j)) > k_tolerance(Kp(i, j))) ++bad;
  return bad;
}

TEST(lqr, ThesisPendulumReproducesPrintedGainAndPoles) {
  const slosh::LqrResult r =
      slosh::lqr(pendulum_A(+0.00025), pendulum_B(), pendulum_Q(), pendulum_R());
  const MatrixXd Kp = printed_K();
  const MatrixXd K_tol = Kp.unaryExpr([](double p) { return k_tolerance(p); });
  EXPECT_EIGEN_NEAR(r.K, Kp, K_tol);
  // Printed poles -0.3312 +- 0.8233i, -0.3298 +- 0.3295i: the poles are insensitive to the data
  // rounding, so only the 4-decimal print rounding (5e-5) plus a margin applies.
  const double pole_tol = 6e-5;
  ASSERT_EQ(r.closed_loop_poles.size(), 4);
  const auto printed = slosh::samples::printed_pendulum_lqr_poles();
  const Eigen::Vector4cd expected = Eigen::Map<const Eigen::Vector4cd>(printed.data());
  EXPECT_EIGEN_NEAR(r.closed_loop_poles.real(), expected.real(), pole_tol);
  EXPECT_EIGEN_NEAR(r.closed_loop_poles.imag(), expected.imag(), pole_tol);
  EXPECT_LT(r.relative_residual, 1e-13);
}

TEST(lqr, ThesisPendulumPrintedSignDoesNotReproduceK) {
  // The printed A(2,4) = -0.00025 gives the same poles (to 4 decimals) but a K that misses the
  // printed one by up to ~9e-3 relative in 3 entries: the printed sign is a typo.
  const slosh::LqrResult r =
      slosh::lqr(pendulum_A(-0.00025), pendulum_B(), pendulum_Q(), pendulum_R());
  EXPECT_GE(k_mismatches(r.K), 3);
  EXPECT_EQ(
      k_mismatches(slosh::lqr(pendulum_A(+0.00025), pendulum_B(), pendulum_Q(), pendulum_R()).K),
      0);
}

TEST(lqr, GainAndPolesAreConsistent) {
  std::mt19937 gen(42);
  std::normal_distribution<double> dist(0.0, 1.0);
  MatrixXd A(6, 6), B(6, 2);
  for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = dist(gen);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = dist(gen);
  const MatrixXd Q = MatrixXd::Identity(6, 6);
  const MatrixXd R = (MatrixXd(2, 2) << 2.0, 0.5, 0.5, 1.0).finished();
  const slosh::LqrResult r = slosh::lqr(A, B, Q, R);
  EXPECT_LE((R * r.K - B.transpose() * r.S).norm(), 1e-12 * r.S.norm());
  EXPECT_LT(r.relative_residual, 1e-10);
  // Poles: Hurwitz, sorted, and eigenvalues of A - B K.
  for (Eigen::Index i = 0; i < r.closed_loop_poles.size(); ++i) {
    EXPECT_LT(r.closed_loop_poles(i).real(), 0.0);
    if (i > 0) {
      EXPECT_LE(r.closed_loop_poles(i - 1).real(), r.closed_loop_poles(i).real());
    }
    // sigma_min(A - B K - pole I) = 0 (pbh_test with no input columns).
    EXPECT_LT(slosh::pbh_test(A - B * r.K, MatrixXd(6, 0), r.closed_loop_poles(i)).sigma_min,
              1e-10);
  }
  // Optimal cost: x0^T S x0 equals the integral of x^T (Q + K^T R K) x along the closed loop,
  // i.e. S solves the closed-loop Lyapunov equation.
  const MatrixXd Acl = A - B * r.K;
  const MatrixXd Slyap = slosh::solve_lyapunov(Acl, Q + r.K.transpose() * R * r.K);
  EXPECT_EIGEN_REL_NEAR(Slyap, r.S, 1e-10);
}

TEST(lqr, DoubleIntegratorClosedForm) {
  // x'' = u, Q = diag(q1, q2), R = r: K = [sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))].
  const MatrixXd A = (MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  const double q1 = 4.0, q2 = 1.0, r = 0.25;
  const slosh::LqrResult res =
      slosh::lqr(A, B, Eigen::Vector2d(q1, q2).asDiagonal(), MatrixXd::Constant(1, 1, r));
  const double k1 = std::sqrt(q1 / r);
  const double k2 = std::sqrt(q2 / r + 2.0 * k1);
  EXPECT_NEAR(res.K(0, 0), k1, 1e-12 * k1);
  EXPECT_NEAR(res.K(0, 1), k2, 1e-12 * k2);
}

TEST(lqr, PropagatesInvalidArgument) {
  const MatrixXd A = (MatrixXd(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  EXPECT_THROW(slosh::lqr(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(
      slosh::lqr(A, MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), -MatrixXd::Identity(2, 2)),
      std::invalid_argument);
}

}  // namespace
