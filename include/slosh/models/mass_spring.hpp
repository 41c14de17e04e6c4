// SPDX-License-Identifier: MIT
// Vehicle with N mass-spring slosh modes and a fixed fuel mass (thesis chapter 3).
#pragma once

#include <vector>

#include "slosh/models/vehicle.hpp"

namespace slosh {

/// Vehicle with N mass-spring modes (Eqs. (3.14)-(3.19) without the assumption (3.5)).
template <int N = Eigen::Dynamic>
using MassSpringVehicle = Vehicle<MassSpringElement, N>;

/// Parameters of a mass-spring vehicle (thesis Tables 3.1, 3.2 notation).
struct MassSpringParameters {
  RigidBody body;                     ///< m, I, F, h1, h2
  FixedMass fixed;                    ///< m0 > 0, I0, L0
  std::vector<MassSpringMode> modes;  ///< m_n, k_n, c_n, L_n, I_n

  /// The element parameters under the name every vehicle's parameters share (the member keeps
  /// the thesis name `modes`, which is also the field path in error messages and campaign
  /// parameter names such as "modes[0].k").
  std::vector<MassSpringMode>& elements() { return modes; }
  const std::vector<MassSpringMode>& elements() const { return modes; }
};

/// Builds a validated mass-spring vehicle; throws std::invalid_argument on bad parameters.
template <int N = Eigen::Dynamic>
MassSpringVehicle<N> make_vehicle(const MassSpringParameters& p) {
  return MassSpringVehicle<N>(p.body, p.fixed, p.elements(), /*fixed_required=*/true);
}

}  // namespace slosh
