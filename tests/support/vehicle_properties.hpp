// SPDX-License-Identifier: MIT
// The vehicle property suite, a type-parameterized GoogleTest suite run over every vehicle kind
// and size: energy and momentum conservation, monotone dissipation, the power and impulse
// balances of thrust and moment, a symmetric positive definite mass matrix, AD Jacobians against
// finite differences, rigid translation at rest, rest positions against the kinematics.
//
// A configuration C provides `using V = <vehicle type>;`, `static V make(bool damped, double F)`
// and `static constexpr double kEta` (the scale of random slosh coordinates), optionally
// `static constexpr bool kAxiallyRigid = false` when an element moves along the axis at rest
// under thrust. Instantiate with
//   using Configs = ::testing::Types<C1, C2>;
//   INSTANTIATE_TYPED_TEST_SUITE_P(Name, VehicleProperties, Configs);
// (tests/models/vehicle_properties_test.cpp for the library's elements,
// tests/models/two_coordinate_element_test.cpp for a test-only element).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <type_traits>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "slosh/core/dual.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"
#include "support/finite_difference.hpp"
#include "support/rk4.hpp"
#include "support/sanitized.hpp"

namespace slosh::test {

template <class C>
class VehicleProperties : public ::testing::Test {};
TYPED_TEST_SUITE_P(VehicleProperties);

template <class V>
auto free_rhs(const V& v) {
  return [&v](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return v.derivative(x, Inputs<double>{});
  };
}

/// The RK4 step of the conservation test: 1e-3 s, or the configuration's kStep (a faster element
/// needs a smaller step for the same integration error).
template <class C>
constexpr double rk4_step_of() {
  if constexpr (requires { C::kStep; }) {
    return C::kStep;
  } else {
    return 1e-3;
  }
}

// Without thrust, moment and damping the energy T + U is conserved: relative drift below 1e-8
// at every sample over 100 s of RK4 at h = 1e-3 s (or kStep), and inertial linear momentum and
// angular momentum about the mass centre are conserved too.
TYPED_TEST_P(VehicleProperties, ConservesEnergyAndMomentumWithoutThrustOrDamping) {
  const auto v = TypeParam::make(false, 0.0);
  constexpr double h = rk4_step_of<TypeParam>();
  const long steps = static_cast<long>(std::lround(100.0 / h));
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::VectorXd x0 = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
    const double E0 = v.energy(x0);
    const auto P0 = v.momentum(x0);
    const double Pscale = P0.inertial.norm();
    const double Hscale = std::max(std::abs(P0.angular_about_com), 1.0);
    double worst_e = 0.0, worst_p = 0.0, worst_h = 0.0;
    // 100 s of RK4 (5 s under a sanitizer: support/sanitized.hpp).
    test::rk4_integrate(
        free_rhs(v), x0, h, test::sanitized_steps(steps), [&](long i, const Eigen::VectorXd& x) {
          if (i % std::lround(0.05 / h) != 0) return;
          worst_e = std::max(worst_e, std::abs(v.energy(x) - E0) / E0);
          const auto P = v.momentum(x);
          worst_p = std::max(worst_p, (P.inertial - P0.inertial).norm() / Pscale);
          worst_h =
              std::max(worst_h, std::abs(P.angular_about_com - P0.angular_about_com) / Hscale);
        });
    EXPECT_LT(worst_e, 1e-8) << "trial " << trial;
    EXPECT_LT(worst_p, 1e-9) << "trial " << trial;
    EXPECT_LT(worst_h, 1e-9) << "trial " << trial;
  }
}

// With damping (and no thrust or moment) energy never rises between samples, falls overall,
// and the loss equals the integrated damper power (trapezoid rule on the samples).
TYPED_TEST_P(VehicleProperties, DampingRemovesEnergyMonotonically) {
  const auto v = TypeParam::make(true, 0.0);
  std::mt19937 rng(11);
  const Eigen::VectorXd x0 = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
  const double E0 = v.energy(x0), h = 1e-3;
  double prev = E0, worst_rise = 0.0, dissipated = 0.0, prev_power = v.dissipation_power(x0);
  const Eigen::VectorXd x_end =
      test::rk4_integrate(free_rhs(v), x0, h, 30000, [&](long i, const Eigen::VectorXd& x) {
        const double power = v.dissipation_power(x);
        dissipated += 0.5 * h * (power + prev_power);
        prev_power = power;
        if (i % 10 != 0) return;
        const double E = v.energy(x);
        worst_rise = std::max(worst_rise, (E - prev) / E0);
        prev = E;
      });
  EXPECT_LE(worst_rise, 1e-13);
  const double loss = E0 - v.energy(x_end);
  EXPECT_GT(loss, 0.0);
  EXPECT_GT(dissipated, 0.0);
  EXPECT_NEAR(loss, dissipated, 1e-6 * dissipated + 1e-9 * E0);
}

// Power balance at random states: dE/dt (by AD along f) equals minus the damper power when
// F = 0 and M = 0. This catches a missing moment arm that conservation alone would not.
TYPED_TEST_P(VehicleProperties, EnergyRateEqualsMinusDissipation) {
  const auto v = TypeParam::make(true, 0.0);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
    const Eigen::VectorXd xd = v.derivative(x, Inputs<double>{});
    const Eigen::MatrixXd g = ad_jacobian(
        [&](const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>& xa) {
          Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> e(1);
          e(0) = v.energy(xa);
          return e;
        },
        x);
    const double dEdt = (g * xd)(0);
    const double P = v.dissipation_power(x);
    EXPECT_NEAR(dEdt, -P, 1e-9 * (std::abs(P) + v.energy(x))) << "trial " << trial;
    EXPECT_GT(P, 0.0);
  }
}

// With thrust and moment, the power and impulse balances of the whole vehicle hold at random
// states: dE/dt = F cos(delta) v_x + F sin(delta) (v_z + (h1 + h2) theta_dot) + M theta_dot - P
// (thrust applied at the thruster, x = -(h1 + h2)), d/dt P_inertial = R(theta) F (cos, sin),
// and dH_com/dt = the moment of the thrust about the mass centre + M. These pin the thrust's
// moment arm independently of the equations' own generalized forces.
TYPED_TEST_P(VehicleProperties, PowerAndImpulseOfThrustAndMoment) {
  const auto v = TypeParam::make(true, 2400.0);
  const auto& b = v.body();
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  using ADVec = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
    const Inputs<double> u{0.3 * uni(rng), 80.0 * uni(rng)};
    const Eigen::VectorXd xd = v.derivative(x, u);
    const Eigen::MatrixXd g = ad_jacobian(
        [&](const ADVec& xa) {
          ADVec out(4);
          const auto mom = v.momentum(xa);
          out << v.energy(xa), mom.inertial(0), mom.inertial(1), mom.angular_about_com;
          return out;
        },
        x);
    const Eigen::Vector4d rates = g * xd;
    const double Fx = b.F * std::cos(u.delta), Fz = b.F * std::sin(u.delta), th = x(2);
    const double power =
        Fx * x(0) + Fz * (x(1) + (b.h1 + b.h2) * x(3)) + u.M * x(3) - v.dissipation_power(x);
    EXPECT_NEAR(rates(0), power, 1e-9 * (std::abs(power) + b.F));
    // The vehicle's own power (what the energy balance integrates) is the same formula.
    EXPECT_NEAR(v.power(x, u), power, 1e-12 * (std::abs(power) + b.F));
    EXPECT_NEAR(rates(1), std::cos(th) * Fx + std::sin(th) * Fz, 1e-9 * b.F);
    EXPECT_NEAR(rates(2), -std::sin(th) * Fx + std::cos(th) * Fz, 1e-9 * b.F);
    // Mass centre of the whole vehicle in body axes.
    double mass = b.m + v.fixed().m0, sx = -b.m * b.h1 + v.fixed().m0 * v.fixed().L0, sz = 0.0;
    const Eigen::Vector2d rf = v.fuel_mass_centre(x);
    const double mslosh = v.fuel_mass() - v.fixed().m0;
    sx += v.fuel_mass() * rf(0) - v.fixed().m0 * v.fixed().L0;
    sz += v.fuel_mass() * rf(1);
    mass += mslosh;
    const double xc = sx / mass, zc = sz / mass, xt = -(b.h1 + b.h2);
    const double torque = (0.0 - zc) * Fx - (xt - xc) * Fz + u.M;
    EXPECT_NEAR(rates(3), torque, 1e-9 * (std::abs(torque) + b.F));
  }
}

// The mass matrix is symmetric positive definite and T = nu^T M nu / 2.
TYPED_TEST_P(VehicleProperties, MassMatrixSymmetricPositiveDefinite) {
  const auto v = TypeParam::make(true, 1000.0);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x =
        samples::random_state(v.coordinate_count(), rng, 3.0 * TypeParam::kEta);
    const Eigen::MatrixXd M = v.mass_matrix(x);
    ASSERT_EQ(M.rows(), 3 + v.coordinate_count());
    EXPECT_LE((M - M.transpose()).norm(), 1e-14 * M.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    Eigen::VectorXd nu(3 + v.coordinate_count());
    nu << x(0), x(1), x(3), x.tail(v.coordinate_count());
    EXPECT_NEAR(0.5 * nu.dot(M * nu), v.kinetic_energy(x), 1e-12 * v.kinetic_energy(x));
  }
}

// The AD Jacobian of f(x, delta, M) equals central finite differences at several points.
TYPED_TEST_P(VehicleProperties, AutodiffJacobianMatchesFiniteDifferences) {
  const auto v = TypeParam::make(true, 2400.0);
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = v.state_size();
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd z(n + 2);
    z.head(n) = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
    z(n) = 0.2 * u(rng);
    z(n + 1) = 50.0 * u(rng);
    auto f_ad = [&](const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>& za) {
      Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xd(n);
      v.derivative(za.head(n), Inputs<AutoDiff>{za(n), za(n + 1)}, xd);
      return xd;
    };
    auto f_d = [&](const Eigen::VectorXd& zz) -> Eigen::VectorXd {
      return v.derivative(zz.head(n), Inputs<double>{zz(n), zz(n + 1)});
    };
    const Eigen::MatrixXd Jad = ad_jacobian(f_ad, z);
    const Eigen::MatrixXd Jfd = test::central_difference(f_d, z, 1e-6, 1e-2);
    const Eigen::MatrixXd tol = 1e-6 * (1.0 + Jad.array().abs()).matrix();
    EXPECT_EIGEN_NEAR(Jad, Jfd, tol) << "trial " << trial;
  }
}

/// Checks v.derivative over slosh::Dual<M> against Eigen::AutoDiffScalar under the same dense
/// random seed of the state and the inputs (every direction moves every input, so a chain rule
/// that drops or misplaces a term shows), and its values against the double evaluation.
template <int M, class V>
void expect_dual_matches_autodiff(const V& v, const Eigen::VectorXd& z, std::mt19937& rng) {
  const Eigen::Index n = v.state_size();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::MatrixXd seed = Eigen::MatrixXd::NullaryExpr(n + 2, M, [&] { return u(rng); });
  using D = Dual<M>;
  Eigen::Matrix<D, V::kStates, 1> xd(n), xdd(n);
  Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xa(n), xad(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    xd(i) = D(z(i), seed.row(i).transpose());
    xa(i) = AutoDiff(z(i), seed.row(i).transpose());
  }
  v.derivative(
      xd, Inputs<D>{D(z(n), seed.row(n).transpose()), D(z(n + 1), seed.row(n + 1).transpose())},
      xdd);
  v.derivative(xa,
               Inputs<AutoDiff>{AutoDiff(z(n), seed.row(n).transpose()),
                                AutoDiff(z(n + 1), seed.row(n + 1).transpose())},
               xad);
  const Eigen::VectorXd f = v.derivative(z.head(n), Inputs<double>{z(n), z(n + 1)});
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(xdd(i).value(), f(i)) << "M = " << M << ", row " << i;
    const Eigen::VectorXd ref = xad(i).derivatives();
    const double tol = 1e-12 * (1.0 + ref.cwiseAbs().maxCoeff());
    EXPECT_EIGEN_NEAR(Eigen::VectorXd(xdd(i).derivatives()), ref, tol)
        << "M = " << M << ", row " << i;
  }
  // A state passed as an expression (not stored) gives the same sweep.
  Eigen::Matrix<D, V::kStates, 1> xde(n);
  v.derivative(
      xd.unaryExpr([](const D& a) { return a; }),
      Inputs<D>{D(z(n), seed.row(n).transpose()), D(z(n + 1), seed.row(n + 1).transpose())}, xde);
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(xde(i).value(), xdd(i).value()) << "M = " << M << ", expression, row " << i;
    EXPECT_EQ(Eigen::VectorXd(xde(i).derivatives()), Eigen::VectorXd(xdd(i).derivatives()))
        << "M = " << M << ", expression, row " << i;
  }
  // The mass matrix reads the element terms B, D (and A) filled from their local form.
  const auto Md = v.mass_matrix(xd);
  const auto Ma = v.mass_matrix(xa);
  for (Eigen::Index i = 0; i < Md.rows(); ++i) {
    for (Eigen::Index j = 0; j < Md.cols(); ++j) {
      const Eigen::VectorXd ref = Ma(i, j).derivatives().size() > 0
                                      ? Eigen::VectorXd(Ma(i, j).derivatives())
                                      : Eigen::VectorXd::Zero(M);
      const double tol = 1e-12 * (1.0 + ref.cwiseAbs().maxCoeff() + std::abs(Ma(i, j).value()));
      EXPECT_EQ(Md(i, j).value(), Ma(i, j).value()) << "M = " << M << ", mass matrix";
      EXPECT_EIGEN_NEAR(Eigen::VectorXd(Md(i, j).derivatives()), ref, tol)
          << "M = " << M << ", mass matrix (" << i << ", " << j << ")";
    }
  }
}

// slosh::Dual's forward sweep equals Eigen::AutoDiffScalar's under a dense seed, with few
// directions (each element differentiated in place) and with many (each element in its own
// local directions, carried over by the chain rule: fuel.hpp, detail::kLocalDirections).
TYPED_TEST_P(VehicleProperties, DualMatchesAutoDiffUnderADenseSeed) {
  const auto v = TypeParam::make(true, 2400.0);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = v.state_size();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd z(n + 2);
    z.head(n) = samples::random_state(v.coordinate_count(), rng, TypeParam::kEta);
    z(n) = 0.2 * u(rng);
    z(n + 1) = 50.0 * u(rng);
    expect_dual_matches_autodiff<5>(v, z, rng);
    expect_dual_matches_autodiff<40>(v, z, rng);
  }
}

// Rigid translation: with every slosh coordinate at rest and no rotation, the thrust gives the
// whole vehicle a_x = F/(m + m_f) and nothing else moves (for elements that cannot move along
// the axis; a configuration with `static constexpr bool kAxiallyRigid = false` skips it).
TYPED_TEST_P(VehicleProperties, UniformAccelerationAtRest) {
  if constexpr (requires { TypeParam::kAxiallyRigid; }) {
    if (!TypeParam::kAxiallyRigid) GTEST_SKIP() << "an element moves along the axis";
  }
  const auto v = TypeParam::make(true, 2300.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(v.state_size());
  x(0) = 1234.0;
  const Eigen::VectorXd xd = v.derivative(x, Inputs<double>{});
  EXPECT_NEAR(xd(0), v.nominal_axial_acceleration(), 1e-12);
  EXPECT_NEAR(xd.tail(v.state_size() - 1).norm(), 0.0, 1e-12);
}

// The rest position every element reports (rest_x, summed into fuel_first_moment_at_rest())
// is where its own kinematics put its point at zero coordinates, and that point is on the axis
// (z = 0): per element, and for the whole fuel against its mass centre at the zero state (which
// the vehicle computes from the kinematics). Without this, a wrong rest_x (e.g. a pendulum's
// b - a written b + a) is seen only by the mass-spring vehicles' checks of the first moment.
TYPED_TEST_P(VehicleProperties, RestPositionIsTheKinematicsAtZeroCoordinates) {
  const auto v = TypeParam::make(true, 2400.0);
  double first_moment = v.fixed().m0 * v.fixed().L0;
  Eigen::Index elements = 0;
  v.fuel().for_each_element(
      [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index n, Eigen::Index) {
        ElementVector<double, E::kDof> zero{};
        if constexpr (E::kDof > 1) zero.setZero();
        const auto kin = E::kinematics(p, zero);
        EXPECT_EQ(E::rest_x(p), kin.x) << "element " << n;
        EXPECT_EQ(kin.z, 0.0) << "element " << n;
        first_moment += E::mass(p) * kin.x;
        ++elements;
      });
  EXPECT_EQ(elements, v.mode_count());
  const double scale = v.fuel_mass() * 1.0;  // kg m: 1 m arm
  EXPECT_NEAR(v.fuel_first_moment_at_rest(), first_moment, 1e-14 * scale);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(v.state_size());
  const Eigen::Vector2d centre = v.fuel_mass_centre(x0);
  EXPECT_NEAR(v.fuel_mass() * centre(0), v.fuel_first_moment_at_rest(), 1e-13 * scale);
  EXPECT_NEAR(centre(1), 0.0, 1e-15);
}

REGISTER_TYPED_TEST_SUITE_P(VehicleProperties, ConservesEnergyAndMomentumWithoutThrustOrDamping,
                            DampingRemovesEnergyMonotonically, EnergyRateEqualsMinusDissipation,
                            PowerAndImpulseOfThrustAndMoment, MassMatrixSymmetricPositiveDefinite,
                            AutodiffJacobianMatchesFiniteDifferences,
                            DualMatchesAutoDiffUnderADenseSeed, UniformAccelerationAtRest,
                            RestPositionIsTheKinematicsAtZeroCoordinates);

}  // namespace slosh::test
