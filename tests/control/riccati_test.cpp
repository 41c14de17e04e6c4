// SPDX-License-Identifier: MIT
// Tests of slosh::care, slosh::solve_lyapunov and slosh::pbh_test.
#include "slosh/control/riccati.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "reference/care_reference.hpp"
#include "support/eigen_assertions.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Eigenvalues via the complex Schur form (the decomposition riccati.hpp instantiates anyway).
Eigen::VectorXcd eigenvalues(const MatrixXd& M) {
  return Eigen::ComplexSchur<MatrixXd>(M, false).matrixT().diagonal();
}

MatrixXd random_matrix(std::mt19937& gen, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> dist(0.0, 1.0);
  MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = dist(gen);
  return M;
}

/// The properties every stabilizing CARE solution must have.
void expect_valid_solution(const MatrixXd& A, const MatrixXd& B, const MatrixXd& R,
                           const slosh::CareResult& sol, double tol = 1e-10) {
  const MatrixXd& S = sol.S;
  ASSERT_EQ(S.rows(), A.rows());
  ASSERT_EQ(S.cols(), A.rows());
  EXPECT_TRUE(S.allFinite());
  EXPECT_LT(sol.relative_residual, tol);
  EXPECT_LE((S - S.transpose()).norm(), tol * S.norm());
  const double smin =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  EXPECT_GE(smin, -tol * S.norm());
  const MatrixXd K = R.llt().solve(B.transpose() * S);
  const Eigen::VectorXcd poles = eigenvalues(A - B * K);
  EXPECT_LT(poles.real().maxCoeff(), 0.0);
}

/// Runs fn, expects std::invalid_argument whose message contains every one of the substrings.
void expect_invalid(const std::function<void()>& fn,
                    std::initializer_list<const char*> substrings) {
  try {
    fn();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* s : substrings)
      EXPECT_NE(what.find(s), std::string::npos) << "'" << s << "' not in: " << what;
  }
}

TEST(riccati, ScalarClosedForm) {
  // a s + s a - s^2 b^2 / r + q = 0  =>  s = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  const double a = 0.7, b = 2.0, q = 3.0, r = 0.5;
  const slosh::CareResult sol =
      slosh::care(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b),
                  MatrixXd::Constant(1, 1, q), MatrixXd::Constant(1, 1, r));
  const double expected = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
  EXPECT_NEAR(sol.S(0, 0), expected, 1e-14 * expected);
  EXPECT_LT(sol.relative_residual, 1e-15);
}

TEST(riccati, RandomStabilizableSystems) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    std::mt19937 gen(seed);
    const Eigen::Index n = 1 + static_cast<Eigen::Index>(seed % 10);
    const Eigen::Index m = 1 + static_cast<Eigen::Index>(seed % 3);
    const Eigen::Index p =
        1 + static_cast<Eigen::Index>(seed % static_cast<unsigned>(n));  // rank of Q
    const MatrixXd A = random_matrix(gen, n, n);
    const MatrixXd B = random_matrix(gen, n, m);
    const MatrixXd C = random_matrix(gen, p, n);
    const MatrixXd Rf = random_matrix(gen, m, m);
    const MatrixXd Q = C.transpose() * C;
    const MatrixXd R = Rf * Rf.transpose() + 0.1 * MatrixXd::Identity(m, m);
    const slosh::CareResult sol = slosh::care(A, B, Q, R);
    expect_valid_solution(A, B, R, sol);
    EXPECT_LT(sol.relative_residual, 1e-13);
  }
}

TEST(riccati, TwentyStates) {
  std::mt19937 gen(2020);
  const MatrixXd A = random_matrix(gen, 20, 20);
  const MatrixXd B = random_matrix(gen, 20, 4);
  const MatrixXd Q = MatrixXd::Identity(20, 20);
  const MatrixXd R = MatrixXd::Identity(4, 4);
  const slosh::CareResult sol = slosh::care(A, B, Q, R);
  expect_valid_solution(A, B, R, sol);
}

TEST(riccati, IllScaledSystemsMatchTheUnscaledSolution) {
  // A' = D^-1 A D, B' = D^-1 B E, Q' = D Q D, R' = E R E has the solution S' = D S D.
  for (unsigned seed = 100; seed < 112; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    std::mt19937 gen(seed);
    const Eigen::Index n = 3 + static_cast<Eigen::Index>(seed % 5);
    const Eigen::Index m = 1 + static_cast<Eigen::Index>(seed % 2);
    const MatrixXd A = random_matrix(gen, n, n);
    const MatrixXd B = random_matrix(gen, n, m);
    const MatrixXd Q = MatrixXd::Identity(n, n);
    const MatrixXd R = MatrixXd::Identity(m, m);
    std::uniform_real_distribution<double> expo(-4.0, 4.0);
    VectorXd d(n), e(m);
    for (Eigen::Index i = 0; i < n; ++i) d(i) = std::pow(10.0, expo(gen));
    for (Eigen::Index i = 0; i < m; ++i) e(i) = std::pow(10.0, expo(gen));
    const MatrixXd As = d.cwiseInverse().asDiagonal() * A * d.asDiagonal();
    const MatrixXd Bs = d.cwiseInverse().asDiagonal() * B * e.asDiagonal();
    const MatrixXd Qs = d.asDiagonal() * Q * d.asDiagonal();
    const MatrixXd Rs = e.asDiagonal() * R * e.asDiagonal();

    const slosh::CareResult ref = slosh::care(A, B, Q, R);
    const slosh::CareResult sol = slosh::care(As, Bs, Qs, Rs);
    expect_valid_solution(As, Bs, Rs, sol);
    const MatrixXd back = d.cwiseInverse().asDiagonal() * sol.S * d.cwiseInverse().asDiagonal();
    EXPECT_EIGEN_REL_NEAR(back, ref.S, 1e-8);
  }
}

TEST(riccati, WeightsOfVeryDifferentMagnitude) {
  // q / r up to 1e12 either way. (At q / r = 1e16, cheap control with m < n, the relative residual
  // is ~3e-9 here and ~0.2 with SciPy 1.10's solve_continuous_are.)
  std::mt19937 gen(7);
  const MatrixXd A = random_matrix(gen, 4, 4);
  const MatrixXd B = random_matrix(gen, 4, 2);
  for (double q : {1e-6, 1.0, 1e6}) {
    for (double r : {1e-6, 1.0, 1e6}) {
      SCOPED_TRACE(testing::Message() << "q = " << q << ", r = " << r);
      const MatrixXd Q = q * MatrixXd::Identity(4, 4);
      const MatrixXd R = r * MatrixXd::Identity(2, 2);
      expect_valid_solution(A, B, R, slosh::care(A, B, Q, R));
    }
  }
}

TEST(riccati, StabilizableButUncontrollableSolves) {
  // Mode -0.3 is not reachable from B but stable.
  MatrixXd A(2, 2);
  A << -0.3, 0.0, 0.0, 1.0;
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  const MatrixXd R = MatrixXd::Identity(1, 1);
  const slosh::CareResult sol = slosh::care(A, B, Q, R);
  expect_valid_solution(A, B, R, sol);
  EXPECT_NEAR(sol.S(0, 0), 1.0 / 0.6, 1e-12);  // Lyapunov part: 2 a s + 1 = 0
  EXPECT_NEAR(sol.S(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(sol.S(1, 1), 1.0 + std::sqrt(2.0), 1e-12);
}

TEST(riccati, DetectableButUnobservableSolves) {
  // Mode -0.5 is invisible in Q but stable; the unstable mode is weighted.
  MatrixXd A(3, 3);
  A << -0.5, 1.0, 0.0, 0.0, 0.8, 1.0, 0.0, 0.0, -2.0;
  const MatrixXd B = MatrixXd::Identity(3, 3);
  const MatrixXd Q = (VectorXd(3) << 0.0, 1.0, 1.0).finished().asDiagonal();
  const MatrixXd R = MatrixXd::Identity(3, 3);
  const slosh::CareResult sol = slosh::care(A, B, Q, R);
  expect_valid_solution(A, B, R, sol);
  // The unobservable stable state costs nothing on its own: S(0,0) == 0.
  EXPECT_NEAR(sol.S(0, 0), 0.0, 1e-12);
}

TEST(riccati, StableUncontrollableAndUnobservableModeSolves) {
  MatrixXd A(2, 2);
  A << -1.0, 0.0, 0.0, 2.0;
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  const MatrixXd Q = (VectorXd(2) << 0.0, 1.0).finished().asDiagonal();
  const MatrixXd R = MatrixXd::Identity(1, 1);
  const slosh::CareResult sol = slosh::care(A, B, Q, R);
  expect_valid_solution(A, B, R, sol);
  EXPECT_NEAR(sol.S(1, 1), 2.0 + std::sqrt(5.0), 1e-12);
}

TEST(riccati, MatchesScipyReference) {
  for (const auto& c : slosh::test_reference::care_reference_cases) {
    SCOPED_TRACE(c.name);
    const MatrixXd A = Eigen::Map<const RowMajor>(c.A, c.n, c.n);
    const MatrixXd B = Eigen::Map<const RowMajor>(c.B, c.n, c.m);
    const MatrixXd Q = Eigen::Map<const RowMajor>(c.Q, c.n, c.n);
    const MatrixXd R = Eigen::Map<const RowMajor>(c.R, c.m, c.m);
    const MatrixXd Sref = Eigen::Map<const RowMajor>(c.S, c.n, c.n);
    const MatrixXd Kref = Eigen::Map<const RowMajor>(c.K, c.m, c.n);
    const slosh::CareResult sol = slosh::care(A, B, Q, R);
    expect_valid_solution(A, B, R, sol);
    // Diagonal-scaling invariant comparison: |dS_ij| <= tol sqrt(S_ii S_jj) (S is PSD), and
    // |dK_ij| <= tol sqrt(S_jj / R_ii) (K ~ R^-1/2 S^1/2 dimensionally).
    const double tol = 1e-11;  // measured agreement: <= 1e-13
    const MatrixXd K = R.llt().solve(B.transpose() * sol.S);
    for (int i = 0; i < c.n; ++i)
      for (int j = 0; j < c.n; ++j)
        EXPECT_LE(std::abs(sol.S(i, j) - Sref(i, j)), tol * std::sqrt(Sref(i, i) * Sref(j, j)))
            << "S(" << i << "," << j << ")";
    for (int i = 0; i < c.m; ++i)
      for (int j = 0; j < c.n; ++j)
        EXPECT_LE(std::abs(K(i, j) - Kref(i, j)), tol * std::sqrt(Sref(j, j) / R(i, i)))
            << "K(" << i << "," << j << ")";
  }
}

TEST(riccati, ResidualHelperAgrees) {
  std::mt19937 gen(3);
  const MatrixXd A = random_matrix(gen, 5, 5);
  const MatrixXd B = random_matrix(gen, 5, 2);
  const MatrixXd Q = MatrixXd::Identity(5, 5);
  const MatrixXd R = MatrixXd::Identity(2, 2);
  const slosh::CareResult sol = slosh::care(A, B, Q, R);
  EXPECT_NEAR(slosh::care_residual(A, B, Q, R, sol.S).norm(), sol.residual,
              1e-12 * sol.S.norm() * A.norm());
}

TEST(riccatiLyapunov, RandomHurwitz) {
  for (unsigned seed = 11; seed < 16; ++seed) {
    std::mt19937 gen(seed);
    const Eigen::Index n = 2 + static_cast<Eigen::Index>(seed % 7);
    MatrixXd A = random_matrix(gen, n, n);
    const double shift = eigenvalues(A).real().maxCoeff() + 0.5;
    A -= shift * MatrixXd::Identity(n, n);
    const MatrixXd F = random_matrix(gen, n, n);
    const MatrixXd C = F * F.transpose();
    const MatrixXd X = slosh::solve_lyapunov(A, C);
    EXPECT_LE((A.transpose() * X + X * A + C).norm(),
              1e-13 * (C.norm() + 2.0 * (A.transpose() * X).norm()));
    EXPECT_EQ((X - X.transpose()).norm(), 0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(X).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(riccatiLyapunov, SingularThrows) {
  MatrixXd A(2, 2);
  A << 0.0, 1.0, -1.0, 0.0;  // eigenvalues +-i: lambda_1 + conj(lambda_2) = 0
  EXPECT_THROW(slosh::solve_lyapunov(A, MatrixXd::Identity(2, 2)), slosh::NumericalError);
  EXPECT_THROW(slosh::solve_lyapunov(A, MatrixXd::Identity(3, 3)), std::invalid_argument);
}

TEST(riccatiPbh, DetectsUncontrollableMode) {
  MatrixXd A(2, 2);
  A << 0.3, 0.0, 0.0, -1.0;
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  const slosh::PbhTest t = slosh::pbh_test(A, B, {0.3, 0.0});
  EXPECT_LT(t.sigma_min, 1e-15);
  EXPECT_NEAR(std::abs(t.left_vector(0)), 1.0, 1e-12);
  EXPECT_GT(slosh::pbh_test(A, B, {-1.0, 0.0}).sigma_min, 0.1);
}

// ---- invalid inputs ---------------------------------------------------------------------------

struct Problem {
  MatrixXd A, B, Q, R;
};

Problem good_problem() {
  Problem p;
  p.A = (MatrixXd(2, 2) << 0.0, 1.0, 2.0, -0.1).finished();
  p.B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  p.Q = MatrixXd::Identity(2, 2);
  p.R = MatrixXd::Identity(1, 1);
  return p;
}

TEST(riccatiInvalid, GoodProblemSolves) {
  const Problem p = good_problem();
  expect_valid_solution(p.A, p.B, p.R, slosh::care(p.A, p.B, p.Q, p.R));
}

TEST(riccatiInvalid, UnstabilizableNamesTheMode) {
  MatrixXd A(2, 2);
  A << 0.3, 0.0, 0.0, -1.0;
  const MatrixXd B = (MatrixXd(2, 1) << 0.0, 1.0).finished();
  expect_invalid(
      [&] { slosh::care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1)); },
      {"(A, B) is not stabilizable", "lambda = 0.3+0i", "uncontrollable", "PBH sigma_min"});
}

TEST(riccatiInvalid, UncontrollableIntegratorIsUnstabilizable) {
  // Marginally stable (lambda = 0) uncontrollable mode, in rotated coordinates.
  const double c = std::cos(0.4), s = std::sin(0.4);
  const MatrixXd T = (MatrixXd(2, 2) << c, -s, s, c).finished();
  const MatrixXd A = T * (MatrixXd(2, 2) << 0.0, 0.0, 0.0, -2.0).finished() * T.transpose();
  const MatrixXd B = T * (MatrixXd(2, 1) << 0.0, 1.0).finished();
  expect_invalid([&] { slosh::care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1)); },
                 {"not stabilizable", "uncontrollable"});
}

TEST(riccatiInvalid, UndetectableNamesTheMode) {
  MatrixXd A(2, 2);
  A << 0.5, 0.0, 0.0, -1.0;
  const MatrixXd Q = (VectorXd(2) << 0.0, 1.0).finished().asDiagonal();
  expect_invalid([&] { slosh::care(A, MatrixXd::Identity(2, 2), Q, MatrixXd::Identity(2, 2)); },
                 {"(A, Q^{1/2}) is not detectable", "lambda = 0.5+0i", "unobservable"});
}

TEST(riccatiInvalid, UndetectableComplexPair) {
  // Undamped oscillator invisible in Q = 0.
  MatrixXd A(2, 2);
  A << 0.0, 1.0, -4.0, 0.0;
  expect_invalid(
      [&] {
        slosh::care(A, MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 2), MatrixXd::Identity(2, 2));
      },
      {"not detectable", "+2i is unobservable"});
}

TEST(riccatiInvalid, RNotPositiveDefinite) {
  const Problem p = good_problem();
  const MatrixXd B = MatrixXd::Identity(2, 2);
  expect_invalid(
      [&] { slosh::care(p.A, B, p.Q, (MatrixXd(2, 2) << 1.0, 2.0, 2.0, 1.0).finished()); },
      {"R is not positive definite"});
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, MatrixXd::Zero(1, 1)); },
                 {"R is not positive definite"});
  expect_invalid(
      [&] { slosh::care(p.A, B, p.Q, (MatrixXd(2, 2) << 1.0, 0.5, 0.0, 1.0).finished()); },
      {"R is not symmetric"});
}

TEST(riccatiInvalid, QIndefiniteOrAsymmetric) {
  const Problem p = good_problem();
  expect_invalid(
      [&] { slosh::care(p.A, p.B, (VectorXd(2) << 1.0, -0.01).finished().asDiagonal(), p.R); },
      {"Q is not positive semidefinite", "smallest eigenvalue = -0.01"});
  expect_invalid(
      [&] { slosh::care(p.A, p.B, (MatrixXd(2, 2) << 1.0, 0.1, 0.0, 1.0).finished(), p.R); },
      {"Q is not symmetric"});
}

TEST(riccatiInvalid, NonFiniteEntries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Problem p = good_problem();
  p.A(1, 0) = nan;
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, p.R); }, {"A(1,0)", "must be finite"});
  p = good_problem();
  p.B(1, 0) = inf;
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, p.R); }, {"B(1,0)", "must be finite"});
  p = good_problem();
  p.Q(0, 0) = -inf;
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, p.R); }, {"Q(0,0)", "must be finite"});
  p = good_problem();
  p.R(0, 0) = nan;
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, p.R); }, {"R(0,0)", "must be finite"});
}

TEST(riccatiInvalid, MismatchedShapes) {
  const Problem p = good_problem();
  expect_invalid([&] { slosh::care(MatrixXd::Zero(2, 3), p.B, p.Q, p.R); }, {"A must be square"});
  expect_invalid([&] { slosh::care(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), p.R); },
                 {"A must be square"});
  expect_invalid([&] { slosh::care(p.A, MatrixXd::Ones(3, 1), p.Q, p.R); },
                 {"B must be 2xm", "got 3x1"});
  expect_invalid([&] { slosh::care(p.A, MatrixXd(2, 0), p.Q, MatrixXd(0, 0)); }, {"B must be 2xm"});
  expect_invalid([&] { slosh::care(p.A, p.B, MatrixXd::Identity(3, 3), p.R); },
                 {"Q must be 2x2", "got 3x3"});
  expect_invalid([&] { slosh::care(p.A, p.B, p.Q, MatrixXd::Identity(2, 2)); },
                 {"R must be 1x1", "got 2x2"});
}

}  // namespace
