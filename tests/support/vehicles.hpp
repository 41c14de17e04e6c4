// SPDX-License-Identifier: MIT
// Test vehicles and random states shared by the property suites.
#pragma once

#include <random>

#include <Eigen/Core>

#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"

namespace slosh::test {

/// Table 3.2 parameters with the damping switched off or on and the thrust set to F.
inline MassSpringParameters four_mass(bool damped, double F) {
  auto p = presets::avum_four_mass().parameters;
  p.body.F = F;
  if (!damped) {
    for (auto& m : p.modes) m.c = 0.0;
  }
  return p;
}

/// Three pendulums with hinges off the tank centre, a fixed mass, and their inertias, so that
/// every term of the general pendulum element is exercised.
inline PendulumParameters three_pendulums(bool damped, double F) {
  PendulumParameters p;
  p.body = {600.0, 720.0, F, 0.3, 0.2};
  p.fixed = {40.0, 5.0, 0.1};
  p.pendulums = {{60.0, 20.0, 0.3, 0.15, damped ? 0.8 : 0.0},
                 {25.0, 4.0, 0.2, -0.1, damped ? 0.5 : 0.0},
                 {10.0, 0.0, 0.15, 0.05, damped ? 0.3 : 0.0}};
  return p;
}

/// A random state: body velocities of a few m/s, pitch rates of a few 0.1 rad/s, slosh
/// displacements of order `eta_scale` and rates of order `eta_scale` per second.
inline Eigen::VectorXd random_state(Eigen::Index modes, std::mt19937& rng, double eta_scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(4 + 2 * modes);
  x(0) = 3.0 * u(rng);
  x(1) = 2.0 * u(rng);
  x(2) = 0.5 * u(rng);
  x(3) = 0.3 * u(rng);
  for (Eigen::Index n = 0; n < modes; ++n) {
    x(4 + n) = eta_scale * u(rng);
    x(4 + modes + n) = eta_scale * u(rng);
  }
  return x;
}

}  // namespace slosh::test
