// SPDX-License-Identifier: MIT
// Tests of slosh::controllability, slosh::controllability_gramian and the text report.
#include "slosh/control/controllability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "support/eigen_assertions.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// A fixed orthogonal 3x3 matrix (product of two rotations), to hide diagonal structure.
MatrixXd rotation() {
  const double c1 = std::cos(0.7), s1 = std::sin(0.7), c2 = std::cos(-1.1), s2 = std::sin(-1.1);
  MatrixXd R1 = MatrixXd::Identity(3, 3), R2 = MatrixXd::Identity(3, 3);
  R1.block(0, 0, 2, 2) << c1, -s1, s1, c1;
  R2.block(1, 1, 2, 2) << c2, -s2, s2, c2;
  return R1 * R2;
}

const slosh::ModeControllability& mode_near(const slosh::ControllabilityReport& rep,
                                            std::complex<double> lambda) {
  for (const auto& m : rep.modes)
    if (std::abs(m.eigenvalue - lambda) < 1e-9) return m;
  throw std::runtime_error("mode not found");
}

TEST(controllability, ExactlyUncontrollableModeIsFlagged) {
  const MatrixXd A = Eigen::Vector3d(-1.0, 0.5, -2.0).asDiagonal();
  const MatrixXd B = (MatrixXd(3, 1) << 1.0, 0.0, 1.0).finished();
  const slosh::ControllabilityReport rep = slosh::controllability(A, B);
  EXPECT_EQ(rep.kalman_rank, 2);
  EXPECT_TRUE(rep.any_uncontrollable);
  EXPECT_TRUE(rep.any_weak);
  const auto& m = mode_near(rep, {0.5, 0.0});
  EXPECT_TRUE(m.uncontrollable);
  EXPECT_TRUE(m.weak);
  EXPECT_FALSE(mode_near(rep, {-1.0, 0.0}).weak);
  EXPECT_FALSE(mode_near(rep, {-2.0, 0.0}).weak);
  EXPECT_NEAR(rep.weakest_eigenvalue.real(), 0.5, 1e-12);
  EXPECT_NEAR(std::abs(rep.weakest_left_eigenvector(1)), 1.0, 1e-12);
}

TEST(controllability, ExactlyUncontrollableModeInRotatedCoordinates) {
  const MatrixXd T = rotation();
  const MatrixXd A = T * Eigen::Vector3d(-1.0, 0.5, -2.0).asDiagonal() * T.transpose();
  const MatrixXd B = T * (MatrixXd(3, 1) << 1.0, 0.0, 1.0).finished();
  const slosh::ControllabilityReport rep = slosh::controllability(A, B);
  EXPECT_TRUE(rep.any_uncontrollable);
  EXPECT_TRUE(mode_near(rep, {0.5, 0.0}).uncontrollable);
  EXPECT_NEAR(rep.weakest_eigenvalue.real(), 0.5, 1e-12);
  // The left eigenvector is the rotated second axis T e2 (up to sign / phase).
  const Eigen::VectorXcd expected = T.col(1).cast<std::complex<double>>();
  EXPECT_NEAR(std::abs(expected.dot(rep.weakest_left_eigenvector)), 1.0, 1e-10);
  EXPECT_NEAR(std::abs(expected.dot(mode_near(rep, {0.5, 0.0}).pbh_direction)), 1.0, 1e-10);
}

// Mode 0.5 is reached only by the second input column, scaled by 1e-9.
MatrixXd weak_A() {
  return rotation() * Eigen::Vector3d(-1.0, -2.0, 0.5).asDiagonal() * rotation().transpose();
}
MatrixXd weak_B() {
  return rotation() * (MatrixXd(3, 2) << 1.0, 0.0, 1.0, 0.0, 0.0, 1e-9).finished();
}

TEST(controllability, WeaklyControllableModeIsFlaggedWeak) {
  slosh::ControllabilityOptions opts;
  opts.gramian_horizon = 1.0;
  const slosh::ControllabilityReport rep = slosh::controllability(weak_A(), weak_B(), opts);
  // The unscaled Kalman rank does not see it.
  EXPECT_EQ(rep.kalman_rank, 3);
  EXPECT_TRUE(rep.any_weak);
  EXPECT_FALSE(rep.any_uncontrollable);
  const auto& m = mode_near(rep, {0.5, 0.0});
  EXPECT_TRUE(m.weak);
  EXPECT_FALSE(m.uncontrollable);
  EXPECT_GT(m.normalized_sigma_min, 1e-11);
  EXPECT_LT(m.normalized_sigma_min, 1e-9);
  EXPECT_NEAR(rep.weakest_eigenvalue.real(), 0.5, 1e-12);
  EXPECT_NEAR(rep.weakest_eigenvalue.imag(), 0.0, 1e-12);
  EXPECT_NEAR(
      std::abs(rotation().col(2).cast<std::complex<double>>().dot(rep.weakest_left_eigenvector)),
      1.0, 1e-10);
  EXPECT_FALSE(mode_near(rep, {-1.0, 0.0}).weak);
  EXPECT_FALSE(mode_near(rep, {-2.0, 0.0}).weak);
  // Gramian: the weak direction gets ~1e-18 (e^{2 * 0.5} - 1) of energy, i.e. numerically nothing.
  ASSERT_TRUE(rep.gramian.has_value());
  EXPECT_GT(rep.gramian->max_eigenvalue, 0.1);
  EXPECT_LT(std::abs(rep.gramian->min_eigenvalue), 1e-14);
  EXPECT_GT(rep.gramian->condition_number, 1e12);

  const std::string text = slosh::to_string(rep);
  EXPECT_NE(text.find("Weakest mode: lambda = 0.5"), std::string::npos) << text;
  EXPECT_NE(text.find("WEAK"), std::string::npos) << text;
  EXPECT_NE(text.find("weakly"), std::string::npos) << text;
}

TEST(controllability, InputScalingRemovesTheWeakness) {
  // If the second input's characteristic magnitude is 1e9 (e.g. it is expressed in tiny units),
  // the same system is well controllable in scaled terms.
  slosh::ControllabilityOptions opts;
  opts.input_scale = Eigen::Vector2d(1.0, 1e9);
  opts.gramian_horizon = 1.0;
  const slosh::ControllabilityReport rep = slosh::controllability(weak_A(), weak_B(), opts);
  EXPECT_FALSE(rep.any_weak);
  EXPECT_GT(mode_near(rep, {0.5, 0.0}).normalized_sigma_min, 0.05);
  EXPECT_LT(rep.gramian->condition_number, 1e3);
}

TEST(controllability, StateScalingChangesTheMeasureButNotTheEigenvalues) {
  const MatrixXd A = (MatrixXd(2, 2) << 0.0, 1.0, -2.0, -0.1).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  slosh::ControllabilityOptions opts;
  opts.state_scale = Eigen::Vector2d(1e-3, 1.0);
  const slosh::ControllabilityReport plain = slosh::controllability(A, B);
  const slosh::ControllabilityReport scaled = slosh::controllability(A, B, opts);
  ASSERT_EQ(plain.modes.size(), 2u);
  EXPECT_FALSE(plain.any_weak);
  EXPECT_NEAR(std::abs(scaled.weakest_eigenvalue), std::abs(plain.weakest_eigenvalue), 1e-12);
  EXPECT_NE(scaled.weakest_normalized_sigma_min, plain.weakest_normalized_sigma_min);
  // Complex pair: the reported weakest mode is the one with Im >= 0.
  EXPECT_GT(plain.weakest_eigenvalue.imag(), 0.0);
  // Unscaled left eigenvector satisfies w^H A = lambda w^H in original coordinates.
  const Eigen::VectorXcd w = scaled.weakest_left_eigenvector_unscaled;
  const Eigen::RowVectorXcd lhs = w.adjoint() * A.cast<std::complex<double>>();
  EXPECT_LT((lhs - scaled.weakest_eigenvalue * w.adjoint()).norm(), 1e-12);
}

TEST(controllability, GramianMatchesClosedFormAndLyapunov) {
  // Scalar: W(T) = b^2 (e^{2 a T} - 1) / (2 a).
  const double a = -0.7, b = 1.5, T = 2.0;
  const slosh::GramianInfo g =
      slosh::controllability_gramian(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b), T);
  EXPECT_NEAR(g.W(0, 0), b * b * std::expm1(2.0 * a * T) / (2.0 * a), 1e-14);
  // Hurwitz A: W(T) = W_inf - e^{A T} W_inf e^{A^T T}, where A W_inf + W_inf A^T + B B^T = 0.
  const MatrixXd A = (MatrixXd(3, 3) << -1.0, 2.0, 0.0, -0.5, -1.0, 0.3, 0.0, 0.2, -0.8).finished();
  const MatrixXd B = (MatrixXd(3, 2) << 1.0, 0.0, 0.0, 0.0, 0.5, 1.0).finished();
  const double horizon = 5.0;
  const slosh::GramianInfo gT = slosh::controllability_gramian(A, B, horizon);
  const MatrixXd Winf = slosh::solve_lyapunov(A.transpose(), B * B.transpose());
  const MatrixXd E = (A * horizon).exp();
  const MatrixXd Wlyap = Winf - E * Winf * E.transpose();
  EXPECT_EIGEN_REL_NEAR(gT.W, Wlyap, 1e-13);
  EXPECT_GT(gT.min_eigenvalue, 0.0);
  EXPECT_NEAR(gT.condition_number, gT.max_eigenvalue / gT.min_eigenvalue,
              1e-9 * gT.condition_number);
}

TEST(controllability, ControllableSystemReport) {
  const MatrixXd A = (MatrixXd(2, 2) << 0.0, 1.0, 0.0, 0.0).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  slosh::ControllabilityOptions opts;
  opts.gramian_horizon = 1.0;
  const slosh::ControllabilityReport rep = slosh::controllability(A, B, opts);
  EXPECT_EQ(rep.kalman_rank, 2);
  EXPECT_FALSE(rep.any_weak);
  // Double integrator: e^{A t} B = [t; 1], so W(1) = integral_0^1 [[t^2, t], [t, 1]] dt.
  const MatrixXd expected = (MatrixXd(2, 2) << 1.0 / 3.0, 0.5, 0.5, 1.0).finished();
  EXPECT_LE((rep.gramian->W - expected).norm(), 1e-14);
  const std::string text = slosh::to_string(rep);
  EXPECT_NE(text.find("Verdict: controllable\n"), std::string::npos) << text;
  EXPECT_NE(text.find("Kalman rank (unscaled, SVD default tolerance): 2 of 2 (full)"),
            std::string::npos)
      << text;
}

TEST(controllability, InvalidInputsThrow) {
  const MatrixXd A = MatrixXd::Identity(2, 2);
  const MatrixXd B = MatrixXd::Ones(2, 1);
  EXPECT_THROW(slosh::controllability(MatrixXd::Ones(2, 3), B), std::invalid_argument);
  EXPECT_THROW(slosh::controllability(A, MatrixXd::Ones(3, 1)), std::invalid_argument);
  EXPECT_THROW(slosh::controllability(A, MatrixXd(2, 0)), std::invalid_argument);
  MatrixXd Anan = A;
  Anan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(slosh::controllability(Anan, B), std::invalid_argument);
  slosh::ControllabilityOptions opts;
  opts.state_scale = VectorXd::Ones(3);
  EXPECT_THROW(slosh::controllability(A, B, opts), std::invalid_argument);
  opts.state_scale = Eigen::Vector2d(1.0, 0.0);
  EXPECT_THROW(slosh::controllability(A, B, opts), std::invalid_argument);
  opts = {};
  opts.input_scale = Eigen::Vector2d(1.0, 1.0);
  EXPECT_THROW(slosh::controllability(A, B, opts), std::invalid_argument);
  opts = {};
  opts.gramian_horizon = 0.0;
  EXPECT_THROW(slosh::controllability(A, B, opts), std::invalid_argument);
  opts = {};
  opts.weak_threshold = -1.0;
  EXPECT_THROW(slosh::controllability(A, B, opts), std::invalid_argument);
}

}  // namespace
