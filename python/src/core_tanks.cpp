// SPDX-License-Identifier: MIT
// The compiled core (core.hpp) of slosh.tanks: the closed-form cylinder and the finite-element
// solver (Eigen's sparse Cholesky and eigensolvers, compiled here only).
#include "core.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"

namespace slosh::python {

tanks::EquivalentModel fe_model(const tanks::TankShape& shape, double fill_height,
                                double acceleration, double density, int n_modes,
                                const FeSettings& o) {
  return tanks::axisymmetric_model(
      shape, fill_height, acceleration, density, n_modes,
      tanks::FeOptions{o.order, o.surface_elements, o.max_wall_factor});
}

tanks::EquivalentModel closed_form_cylinder(double radius, double fill_height, double acceleration,
                                            double density, int n_modes) {
  return tanks::cylinder_model(radius, fill_height, acceleration, density, n_modes);
}

}  // namespace slosh::python
