// SPDX-License-Identifier: MIT
// A tank's equivalent mechanical model (slosh::tanks) as a spatial tank: each degenerate pair of
// lateral modes of an axisymmetric tank is one spherical pendulum or one 2-D spring-mass.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/models/elements.hpp"
#include "slosh/spatial/elements.hpp"
#include "slosh/spatial/vehicle.hpp"
#include "slosh/tanks/equivalent.hpp"

namespace slosh::spatial {

/// The spatial tank of an axisymmetric tank's equivalent model `model` (tanks::cylinder_model,
/// tanks::axisymmetric_model, ...) whose axis is parallel to the body x axis through the body
/// point `centre`, its bottom at x = x_bottom relative to `centre` (the model's heights run
/// along +x from the bottom). The fixed part becomes the fixed mass (on the tank's axis, inertia
/// diag(0, I_0, I_0): no roll inertia, the liquid does not spin with the tank); each retained
/// mode m_n (both of its lateral planes) becomes one element of `kind`: a spherical pendulum of
/// length l_n hinged at z_n + l_n, or an isotropic spring-mass k_n = m_n omega_n^2 at z_n, with
/// the damping ratio zeta (empty: each mode's damping_ratio; see
/// EquivalentModel::element_parameters). Throws std::invalid_argument naming the field for a
/// negative I_0 or amplitude-dependent (baffle) damping, which has no spatial form yet.
inline Tank tank_from_model(const tanks::EquivalentModel& model, const Eigen::Vector3d& centre,
                            double x_bottom, ElementKind kind, std::string name = "tank",
                            const std::vector<double>& zeta = {}) {
  Tank t;
  t.name = std::move(name);
  t.centre = centre;
  const slosh::FixedMass fixed = model.fixed_mass(x_bottom);
  t.fixed.m0 = fixed.m0;
  t.fixed.position = Eigen::Vector3d(fixed.L0, 0.0, 0.0);
  t.fixed.inertia = Eigen::Vector3d(0.0, fixed.I0, fixed.I0).asDiagonal();
  if (kind == ElementKind::SphericalPendulum) {
    for (const PendulumMode& p : model.pendulum_modes(x_bottom, zeta))
      t.elements.push_back(Element::make_pendulum(from_planar(p)));
  } else {
    for (const MassSpringMode& m : model.mass_spring_modes(x_bottom, zeta))
      t.elements.push_back(Element::make_spring_mass(from_planar(m)));
  }
  return t;
}

}  // namespace slosh::spatial
