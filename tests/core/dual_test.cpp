// SPDX-License-Identifier: MIT
// slosh::Dual: every operation and elementary function against its analytic derivative and
// against Eigen::AutoDiffScalar (the type it replaces in the closed-loop Jacobian), Eigen
// matrices of Dual, and the unrolled 3x3 SPD solve of Vehicle against Eigen's LLT.
#include "slosh/core/dual.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/models/vehicle.hpp"

namespace {

using D3 = slosh::Dual<3>;
using A3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;

// A scalar-generic function using every operator and elementary function of Dual.
template <class S>
S mix(const S& a, const S& b, const S& c) {
  using std::acos;
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::log;
  using std::sin;
  using std::sqrt;
  using std::tan;
  using std::tanh;
  S r = sin(a) * cos(b) + tan(c) / (1.0 + a * a);
  r += sqrt(b) * exp(-c) - log(b) * 2.0;
  r -= atan2(a, b) + acos(c / 2.0) * asin(a / 2.0);
  r *= 1.5 - tanh(b);
  r /= 3.0 + c * c;
  r = 2.0 / r + r * (a - 1.0) - (4.0 - b);
  return -r;
}

TEST(Dual, GradientOfCompositeEqualsAutoDiffScalar) {
  // Reference: Eigen's AutoDiffScalar on the same function (an independent implementation).
  const double a = 0.3, b = 1.7, c = -0.4;
  const D3 r = mix(D3::variable(a, 0), D3::variable(b, 1), D3::variable(c, 2));
  const A3 ra = mix(A3(a, 3, 0), A3(b, 3, 1), A3(c, 3, 2));
  EXPECT_NEAR(r.value(), ra.value(), 1e-15 * std::abs(ra.value()));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(r.derivative(i), ra.derivatives()(i), 1e-13 * std::abs(ra.derivatives()(i)))
        << "direction " << i;
}

TEST(Dual, GradientOfCompositeEqualsCentralDifferences) {
  const double x[3] = {0.3, 1.7, -0.4};
  const D3 r = mix(D3::variable(x[0], 0), D3::variable(x[1], 1), D3::variable(x[2], 2));
  for (int i = 0; i < 3; ++i) {
    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
    const double h = 1e-6;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (mix(xp[0], xp[1], xp[2]) - mix(xm[0], xm[1], xm[2])) / (2.0 * h);
    EXPECT_NEAR(r.derivative(i), fd, 1e-7 * (1.0 + std::abs(fd))) << "direction " << i;
  }
}

TEST(Dual, ElementaryDerivativesAreAnalytic) {
  const double v = 0.35;
  const slosh::Dual<1> x = slosh::Dual<1>::variable(v, 0);
  EXPECT_DOUBLE_EQ(sin(x).derivative(0), std::cos(v));
  EXPECT_DOUBLE_EQ(cos(x).derivative(0), -std::sin(v));
  EXPECT_DOUBLE_EQ(tan(x).derivative(0), 1.0 / (std::cos(v) * std::cos(v)));
  EXPECT_DOUBLE_EQ(asin(x).derivative(0), 1.0 / std::sqrt(1.0 - v * v));
  EXPECT_DOUBLE_EQ(acos(x).derivative(0), -1.0 / std::sqrt(1.0 - v * v));
  EXPECT_DOUBLE_EQ(atan(x).derivative(0), 1.0 / (1.0 + v * v));
  EXPECT_DOUBLE_EQ(sqrt(x).derivative(0), 0.5 / std::sqrt(v));
  EXPECT_DOUBLE_EQ(exp(x).derivative(0), std::exp(v));
  EXPECT_DOUBLE_EQ(log(x).derivative(0), 1.0 / v);
  EXPECT_DOUBLE_EQ(pow(x, 2.5).derivative(0), 2.5 * std::pow(v, 1.5));
  EXPECT_DOUBLE_EQ(abs(-x).derivative(0), 1.0);
  EXPECT_DOUBLE_EQ(abs(x).derivative(0), 1.0);
  EXPECT_DOUBLE_EQ(abs(-x).value(), v);
  EXPECT_DOUBLE_EQ(hypot(x, slosh::Dual<1>(2.0)).derivative(0), v / std::hypot(v, 2.0));
  EXPECT_DOUBLE_EQ((1.0 / x).derivative(0), -1.0 / (v * v));
}

TEST(Dual, ComparisonsLookAtTheValueOnly) {
  const D3 a(1.0, Eigen::Vector3d(5.0, 0.0, 0.0)), b(1.0, Eigen::Vector3d(-5.0, 1.0, 0.0));
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a < b);
  EXPECT_TRUE(a <= 1.0 && 1.0 >= a && a > 0.5 && 2.0 > a && a != 2.0);
}

TEST(Dual, NonFiniteDerivativesAreDetected) {
  const slosh::Dual<2> ok = slosh::Dual<2>::variable(1.0, 1);
  EXPECT_TRUE(isfinite(ok));
  const slosh::Dual<2> bad = sqrt(slosh::Dual<2>::variable(0.0, 0));  // d sqrt(0) = inf
  EXPECT_EQ(bad.value(), 0.0);
  EXPECT_FALSE(isfinite(bad));
}

TEST(Dual, EigenMatrixOfDualSolvesWithTheRightDerivative) {
  // d/dp of x(p) = A(p)^-1 b with A = A0 + p E: dx/dp = -A^-1 E x (matrix calculus).
  Eigen::Matrix3d A0;
  A0 << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2;
  Eigen::Matrix3d E;
  E << 1, 0, 0, 0, 2, 0.1, 0, 0.1, 0;
  const Eigen::Vector3d b(1.0, -2.0, 0.5);
  using S = slosh::Dual<1>;
  const S p = S::variable(0.0, 0);
  Eigen::Matrix<S, 3, 3> A = A0.cast<S>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) += p * E(i, j);
  const Eigen::Matrix<S, 3, 1> x = A.partialPivLu().solve(b.cast<S>());
  const Eigen::Vector3d x0 = A0.lu().solve(b);
  const Eigen::Vector3d dx = -A0.lu().solve(E * x0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x(i).value(), x0(i), 1e-14);
    EXPECT_NEAR(x(i).derivative(0), dx(i), 1e-13);
  }
  // Mixed double and Dual expressions (a double matrix times a Dual vector).
  const Eigen::Matrix<S, 3, 1> y = A0 * x;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(y(i).value(), b(i), 1e-13);
}

TEST(SolveSpd3, AgreesWithEigenLltOnRandomSpdMatrices) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d G;
    for (int i = 0; i < 9; ++i) G(i / 3, i % 3) = u(gen);
    // Badly scaled on purpose (kg, kg m, kg m^2 rows of the vehicle's Schur complement).
    const Eigen::Vector3d scale(1e4, 3e4, 1e6);
    const Eigen::Matrix3d S = scale.asDiagonal() *
                              (G * G.transpose() + 0.1 * Eigen::Matrix3d::Identity()) *
                              scale.asDiagonal();
    const Eigen::Vector3d b(u(gen), u(gen), u(gen));
    const Eigen::Vector3d x = slosh::detail::solve_spd3(S, b);
    const Eigen::Vector3d ref = S.llt().solve(b);
    EXPECT_LE((x - ref).norm(), 1e-10 * ref.norm()) << "trial " << trial;
    EXPECT_LE((S * x - b).norm(), 1e-9 * b.norm()) << "trial " << trial;
  }
}

}  // namespace
