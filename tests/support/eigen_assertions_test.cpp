// SPDX-License-Identifier: MIT
// EXPECT_EIGEN_NEAR / EXPECT_EIGEN_REL_NEAR (support/eigen_assertions.hpp): they pass when they
// should, fail when they should (sizes, NaN, one element off), and say why.
#include "support/eigen_assertions.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Core>

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd sample() { return (MatrixXd(2, 3) << 1.0, -2.0, 3.0, 4.0, 5.0, -6.0).finished(); }

TEST(EigenAssertions, AbsolutePassesWithinTolerance) {
  const MatrixXd a = sample();
  MatrixXd b = a;
  EXPECT_EIGEN_NEAR(a, b, 0.0);  // equal
  b(1, 2) += 0.5e-9;
  EXPECT_EIGEN_NEAR(a, b, 1e-9);
  ASSERT_EIGEN_NEAR(a, b, 1e-9);
  // Fixed and dynamic sizes, expressions, vectors, a per-element tolerance.
  const Eigen::Matrix<double, 2, 3> fixed = a;
  EXPECT_EIGEN_NEAR(fixed, b, 1e-9);
  EXPECT_EIGEN_NEAR(a.row(1), b.row(1), 1e-9);
  EXPECT_EIGEN_NEAR(2.0 * a, a + a, 0.0);
  EXPECT_EIGEN_NEAR(a.array(), b.array(), 1e-9);
  const MatrixXd tol = (MatrixXd(2, 3) << 0, 0, 0, 0, 0, 1e-9).finished();
  EXPECT_EIGEN_NEAR(a, b, tol);
  // Equal infinities are equal, as in EXPECT_DOUBLE_EQ.
  const VectorXd inf = VectorXd::Constant(2, std::numeric_limits<double>::infinity());
  EXPECT_EIGEN_NEAR(inf, inf, 1e-9);
  // Complex operands.
  const Eigen::Vector2cd z(std::complex<double>(1.0, 2.0), std::complex<double>(-3.0, 0.5));
  const Eigen::Vector2cd dz = Eigen::Vector2cd::Constant(std::complex<double>(0.0, 1e-12));
  EXPECT_EIGEN_NEAR(z, z + dz, 1e-11);
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(z, z + dz, 1e-13), "at 2 of 2 elements");
}

TEST(EigenAssertions, AbsoluteFailsOneElementOffAndNamesIt) {
  const MatrixXd a = sample();
  MatrixXd b = a;
  b(1, 2) += 0.5;  // -5.5: every number below is exact in binary
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "largest |a - b| = 0.5 at (1, 2)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "a = -6, b = -5.5, tolerance 0.25");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "exceeds 0.25 (absolute) at 1 of 6");
  // Both matrices and their sizes are printed.
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "a (2 x 3) =");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "b (2 x 3) =");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 0.25), "-5.5]");
  // Vectors are indexed by one number.
  const VectorXd u = VectorXd::Zero(4);
  VectorXd v = u;
  v(2) = -1.0;
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(u, v, 0.5), "at (2)");
  // The largest difference is reported even when another element fails first.
  MatrixXd c = a;
  c(0, 0) += 1.0;
  c(1, 1) += 3.0;
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, c, 0.5), "largest |a - b| = 3 at (1, 1)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, c, 0.5), "first failing element (0, 0)");
  // A user message is appended.
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, c, 0.5) << "trial 7", "trial 7");
}

TEST(EigenAssertions, AbsoluteToleranceIsInclusiveAndPerElement) {
  const VectorXd a = VectorXd::Zero(3);
  const VectorXd b = (VectorXd(3) << 0.25, 0.5, 0.125).finished();
  EXPECT_EIGEN_NEAR(a, b, 0.5);  // |a - b| <= tol, like EXPECT_NEAR
  const VectorXd tol = (VectorXd(3) << 0.25, 0.5, 0.1).finished();
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, tol), "first failing element (2)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, VectorXd::Constant(2, 1.0)),
                          "The tolerance VectorXd::Constant(2, 1.0) is 2 x 1");
}

TEST(EigenAssertions, SizeMismatchIsAFailureNotACrash) {
  const MatrixXd a = sample();
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, a.transpose(), 1.0),
                          "The sizes of a (2 x 3) and a.transpose() (3 x 2) differ");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(VectorXd::Zero(3), VectorXd::Zero(4), 1.0), "differ");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, a.transpose(), 1.0), "(3 x 2) differ");
  EXPECT_FATAL_FAILURE(ASSERT_EIGEN_NEAR(VectorXd::Zero(3), VectorXd::Zero(4), 1.0), "differ");
  // Empty operands of equal size are equal.
  EXPECT_EIGEN_NEAR(VectorXd(), VectorXd(), 0.0);
}

TEST(EigenAssertions, NanAlwaysFails) {
  const VectorXd a = VectorXd::Zero(3);
  VectorXd b = a;
  b(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(a, b, 1e300), "largest |a - b| = nan at (1)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(b, b, 1e300), "at 1 of 3 elements");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, b, 1e300), "nan");
}

// ||(3, 4.5) - (3, 4)||_F / ||(3, 4)||_F = 0.5 / 5 = 0.1.
void assert_relative_near_fails() {
  ASSERT_EIGEN_REL_NEAR(Eigen::Vector2d(3.0, 4.5), Eigen::Vector2d(3.0, 4.0), 0.05);
}

TEST(EigenAssertions, RelativeIsNormwiseAgainstTheSecondOperand) {
  const Eigen::Vector2d b(3.0, 4.0);  // ||b||_F = 5
  const Eigen::Vector2d a(3.0, 4.5);  // ||a - b||_F = 0.5
  EXPECT_EIGEN_REL_NEAR(a, b, 0.1);   // inclusive: 0.5 <= 0.1 * 5
  ASSERT_EIGEN_REL_NEAR(a, b, 0.2);
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, b, 0.05),
                          "||a - b||_F = 0.5 exceeds 0.05 * ||b||_F");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, b, 0.05), " * 5 = 0.25 (relative error 0.1");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, b, 0.05), "largest |a - b| = 0.5 at (1)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_REL_NEAR(a, b, 0.05), "a (2 x 1) =");
  EXPECT_FATAL_FAILURE(assert_relative_near_fails(), "exceeds 0.05 * ||");
  // Normwise, not elementwise: a small element may be far off relative to itself.
  const Eigen::Vector2d big_small(1000.0, 1e-3);
  EXPECT_EIGEN_REL_NEAR(Eigen::Vector2d(1000.0, 2e-3), big_small, 1e-5);
  // A zero reference asks for equality.
  EXPECT_EIGEN_REL_NEAR(VectorXd::Zero(2), VectorXd::Zero(2), 1e-6);
  EXPECT_NONFATAL_FAILURE(
      EXPECT_EIGEN_REL_NEAR(VectorXd::Constant(2, 1e-9), VectorXd::Zero(2), 1e-6), "exceeds");
}

TEST(EigenAssertions, RelErrOfScalars) {
  EXPECT_DOUBLE_EQ(slosh::test::rel_err({3.0, 4.5}, {3.0, 4.0}), 0.1);
  EXPECT_DOUBLE_EQ(slosh::test::rel_err({1e-13, 0.0}, {0.0, 0.0}), 1e-13);  // below the floor
}

}  // namespace
