// SPDX-License-Identifier: MIT
// Vehicle with N pendulum slosh modes and an optional fixed fuel mass (thesis chapter 4).
#pragma once

#include <vector>

#include "slosh/models/vehicle.hpp"

namespace slosh {

/// Vehicle with N pendulums. One pendulum hinged at the tank centre (b = 0) with no fixed mass
/// gives exactly Eqs. (4.11)-(4.14) with m_f = m_1, I_f = I_1, a = a_1, epsilon = epsilon_1.
template <int N = Eigen::Dynamic>
using PendulumVehicle = Vehicle<PendulumElement, N>;

/// Parameters of a pendulum vehicle (thesis Table 4.1 notation, generalized to N pendulums).
struct PendulumParameters {
  RigidBody body;                       ///< m, I, F, h1, h2
  FixedMass fixed;                      ///< optional: m0 = 0 means no fixed mass
  std::vector<PendulumMode> pendulums;  ///< m_n, I_n, a_n, b_n, epsilon_n

  /// The element parameters under the name every vehicle's parameters share (the member keeps
  /// the thesis name `pendulums`, which is also the field path in error messages and campaign
  /// parameter names such as "pendulums[0].a").
  std::vector<PendulumMode>& elements() { return pendulums; }
  const std::vector<PendulumMode>& elements() const { return pendulums; }
};

/// Builds a validated pendulum vehicle; throws std::invalid_argument on bad parameters.
template <int N = Eigen::Dynamic>
PendulumVehicle<N> make_vehicle(const PendulumParameters& p) {
  return PendulumVehicle<N>(p.body, p.fixed, p.elements(), /*fixed_required=*/false);
}

}  // namespace slosh
