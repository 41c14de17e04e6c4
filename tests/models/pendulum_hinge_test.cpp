// SPDX-License-Identifier: MIT
// The sign of a pendulum's hinge offset b (hinge at x = b on the axis, off the tank centre),
// against closed forms derived here, for b > 0 and b < 0: the fuel's mass centre at any
// pendulum angle, and the pendulum's angular acceleration on a vehicle spinning at a constant
// pitch rate (centrifugal restoring or overturning moment, whose sign is that of b + h1). The
// thesis pendulum hinges at the tank centre (b = 0), where the sign cannot show.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Core>

#include "slosh/models/pendulum.hpp"

namespace slosh {
namespace {

constexpr double kM = 12.0;    // bob mass [kg]
constexpr double kIp = 0.05;   // bob inertia about its centre [kg m^2]
constexpr double kA = 0.2;     // rod length [m]
constexpr double kH1 = 0.1;    // tank centre to the dry mass centre [m]: at x = -0.1
constexpr double kM0 = 50.0;   // fixed fuel [kg]
constexpr double kL0 = -0.25;  // at x = -0.25 m

/// One pendulum hinged at x = b; the dry body heavy (1e12 kg, 1e12 kg m^2) when `heavy`.
PendulumVehicle<1> vehicle(double b, bool heavy) {
  PendulumParameters p;
  p.body = heavy ? RigidBody{1e12, 1e12, 0.0, kH1, 1.0} : RigidBody{600.0, 700.0, 0.0, kH1, 1.0};
  p.fixed = heavy ? FixedMass{} : FixedMass{kM0, 0.0, kL0};
  p.pendulums = {PendulumMode{kM, kIp, kA, b, 0.0}};
  return make_vehicle<1>(p);
}

Eigen::VectorXd state(double psi, double theta_dot) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);  // v_x, v_z, theta, theta_dot, psi, psi_dot
  x(3) = theta_dot;
  x(4) = psi;
  return x;
}

// The bob sits at (b - a cos psi, a sin psi), so the fuel's first moment about the tank centre
// is m0 L0 + m (b - a cos psi) along the axis and m a sin psi across it: b enters with its sign.
TEST(PendulumHinge, FuelMassCentreFollowsTheHingeOffsetsSign) {
  for (const double b : {0.3, -0.3}) {
    const auto v = vehicle(b, false);
    const double mf = kM0 + kM;
    EXPECT_NEAR(v.fuel_first_moment_at_rest(), kM0 * kL0 + kM * (b - kA), 1e-13) << "b = " << b;
    for (const double psi : {0.0, 0.4, -1.1}) {
      const Eigen::Vector2d c = v.fuel_mass_centre(state(psi, 0.0));
      EXPECT_NEAR(c(0), (kM0 * kL0 + kM * (b - kA * std::cos(psi))) / mf, 1e-14)
          << "b = " << b << ", psi = " << psi;
      EXPECT_NEAR(c(1), kM * kA * std::sin(psi) / mf, 1e-14) << "b = " << b << ", psi = " << psi;
    }
  }
}

// Without thrust, a vehicle much heavier than its pendulum spinning at pitch rate W turns at a
// constant rate about its own mass centre C (x = -h1): every body point P has the centripetal
// acceleration -W^2 (P - C). In the frame turning with the body the bob (mass m, inertia I_p
// about itself, at r(psi) = (b - a cos psi, a sin psi) from the tank centre) feels the
// centrifugal potential -m W^2 |r - r_C|^2 / 2, with
//   |r - r_C|^2 = (b + h1 - a cos psi)^2 + (a sin psi)^2 = (b + h1)^2 + a^2 - 2 a (b + h1) cos psi,
// the Coriolis force does no work on its one coordinate, and its inertia's kinetic energy
// I_p (W + psi_dot)^2 / 2 adds I_p psi_ddot. Lagrange's equation for psi:
//   (m a^2 + I_p) psi_ddot = m W^2 a (b + h1) sin psi,
// overturning (psi = 0 unstable) when the hinge is ahead of C (b + h1 > 0) and restoring, at
// omega^2 = -m W^2 a (b + h1) / (m a^2 + I_p), when it is behind. The heavy body's own motion
// changes this by O(m / 1e12).
TEST(PendulumHinge, SpinningVehicleTurnsThePendulumByTheSignOfTheHingeOffset) {
  constexpr double W = 0.7;  // pitch rate [rad/s]
  for (const double b : {0.3, -0.3}) {
    const auto v = vehicle(b, true);
    for (const double psi : {0.05, 0.5, -0.9}) {
      const Eigen::VectorXd xd = v.derivative(state(psi, W), Inputs<double>{});
      const double expected = kM * W * W * kA * (b + kH1) * std::sin(psi) / (kM * kA * kA + kIp);
      EXPECT_NEAR(xd(5), expected, 1e-9 * std::abs(expected)) << "b = " << b << ", psi = " << psi;
      EXPECT_EQ(xd(5) > 0.0, (b + kH1) * psi > 0.0) << "b = " << b << ", psi = " << psi;
    }
  }
}

}  // namespace
}  // namespace slosh
