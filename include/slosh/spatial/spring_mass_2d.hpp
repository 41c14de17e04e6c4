// SPDX-License-Identifier: MIT
// The spatial two-dimensional spring-mass (docs/theory-spatial.md section 3): its parameters,
// springs and dampers, and its mapping from the planar mass-spring mode and from a tank's
// equivalent mode.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/parameters.hpp"

namespace slosh::spatial {

/// A two-dimensional spring-mass (docs/theory-spatial.md section 3): a point mass m at the body
/// point rest + (0, s_y, s_z) (rest relative to its tank's centre), moving in the body's lateral
/// plane, held by springs k_z, k_y and dampers c_z, c_y (isotropic when equal). Its inertia I
/// turns with the vehicle about the lateral axes (kinetic energy I (w_y^2 + w_z^2) / 2, none in
/// roll: the liquid does not spin with the tank). Coordinates (s_z, s_y).
struct SpringMass2DParameters {
  double m = 0.0;    ///< modal mass [kg], > 0
  double k_z = 0.0;  ///< stiffness along z [N/m], > 0
  double k_y = 0.0;  ///< stiffness along y [N/m], > 0
  double c_z = 0.0;  ///< damping along z [N s/m], >= 0
  double c_y = 0.0;  ///< damping along y [N s/m], >= 0
  double I = 0.0;    ///< lateral inertia of the modal mass [kg m^2], >= 0
  /// Rest position relative to the tank's centre, body axes [m].
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
};

/// Validates the spring-mass `field` (e.g. "tanks[0].elements[1].spring"); throws
/// std::invalid_argument naming the field, its value and the rule.
inline void validate(const SpringMass2DParameters& p, const std::string& field) {
  require_positive(field + ".m", p.m);
  require_positive(field + ".k_z", p.k_z);
  require_positive(field + ".k_y", p.k_y);
  require_non_negative(field + ".c_z", p.c_z);
  require_non_negative(field + ".c_y", p.c_y);
  require_non_negative(field + ".I", p.I);
  for (int i = 0; i < 3; ++i)
    require_plausible_length(field + ".rest[" + std::to_string(i) + "]", p.rest(i));
}

/// The mass's body position at (s_z, s_y) (rest relative to the reference point O).
template <class T>
Eigen::Matrix<T, 3, 1> position(const SpringMass2DParameters& p,
                                const Eigen::Matrix<T, 2, 1>& eta) {
  return Eigen::Matrix<T, 3, 1>(T(p.rest(0)), p.rest(1) + eta(1), p.rest(2) + eta(0));
}

/// d position / d(s_z, s_y) (3 x 2): s_z moves the mass along z, s_y along y.
template <class T>
Eigen::Matrix<T, 3, 2> position_jacobian(const SpringMass2DParameters& /*p*/) {
  Eigen::Matrix<T, 3, 2> J;
  J << T(0), T(0), T(0), T(1), T(1), T(0);
  return J;
}

/// The springs' and dampers' generalized forces at (s_z, s_y) and their rates [N].
template <class T>
Eigen::Matrix<T, 2, 1> generalized_force(const SpringMass2DParameters& p,
                                         const Eigen::Matrix<T, 2, 1>& eta,
                                         const Eigen::Matrix<T, 2, 1>& etad) {
  return Eigen::Matrix<T, 2, 1>(-p.k_z * eta(0) - p.c_z * etad(0),
                                -p.k_y * eta(1) - p.c_y * etad(1));
}

/// The planar mass-spring mode as an isotropic two-dimensional spring-mass at (L, 0, 0). Its
/// motion restricted to s_y = 0 is MassSpringElement's. Amplitude-dependent damping refused.
inline SpringMass2DParameters from_planar(const MassSpringMode& p) {
  if (p.c_amplitude != 0.0)
    throw_invalid("MassSpringMode.c_amplitude", p.c_amplitude,
                  "must be 0 for a spatial spring-mass (amplitude-dependent damping is planar "
                  "only)");
  SpringMass2DParameters s;
  s.m = p.m;
  s.k_z = s.k_y = p.k;
  s.c_z = s.c_y = p.c;
  s.I = p.I;
  s.rest = Eigen::Vector3d(p.L, 0.0, 0.0);
  return s;
}

/// One degenerate pair of lateral modes of an axisymmetric tank as an isotropic spring-mass at
/// x_n: k_n = m_n omega_n^2, c_n = 2 zeta m_n omega_n in both lateral directions.
inline SpringMass2DParameters spring_mass_from_equivalent_mode(const EquivalentMode& e) {
  return from_planar(MassSpringElement::from_equivalent_mode(e));
}

}  // namespace slosh::spatial
