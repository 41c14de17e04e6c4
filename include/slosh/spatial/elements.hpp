// SPDX-License-Identifier: MIT
// The spatial slosh elements: a spherical pendulum and a two-dimensional spring-mass, each with
// two coordinates (first the one that moves its mass towards +z, the pitch plane's, then the
// one towards +y), their parameters, kinematics, forces and energies, and their mapping from a
// tank's equivalent mode and from the planar elements.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/parameters.hpp"

namespace slosh::spatial {

/// A spherical pendulum (docs/theory-spatial.md section 3): a rod of length a hinged at the body
/// point `hinge` (relative to its tank's centre), a bob of mass m at hinge + a e(psi, phi) with
///   e = (-cos psi cos phi, sin phi, sin psi cos phi),
/// hanging aft (towards -x, where the thrust's acceleration pulls it) at psi = phi = 0. psi
/// swings the bob towards +z (the planar PendulumElement's psi), phi towards +y. The rod-bob has
/// an inertia I about every axis through the bob perpendicular to the rod and none about the rod
/// (kinetic energy I |de/dt|_inertial^2 / 2; planar: I (theta_dot + psi_dot)^2 / 2). A viscous
/// hinge damper opposes the rod's rate relative to the body: Rayleigh function
/// epsilon |de/dt|_body^2 / 2, i.e. generalized forces -epsilon (cos^2 phi psi_dot, phi_dot).
///
/// Chart: the coordinates are regular wherever cos phi != 0, i.e. for every swing whose bob is
/// not at 90 deg sideways in the x-y plane; in particular for every swing angle below 90 deg
/// from the hanging position (the swing angle is arccos(cos psi cos phi) >= |phi|). The
/// element's mass matrix block is (m a^2 + I) diag(cos^2 phi, 1): the vehicle refuses a state
/// with |phi| >= kMaxPhi (85 deg, where the block's condition number passes 130) with a
/// NumericalError naming the element, instead of integrating through the chart's singularity.
struct SphericalPendulumParameters {
  double m = 0.0;        ///< bob mass [kg], > 0
  double I = 0.0;        ///< rod-bob inertia about the bob, perpendicular to the rod [kg m^2], >= 0
  double a = 0.0;        ///< rod length, hinge to bob [m], > 0
  double epsilon = 0.0;  ///< hinge damping coefficient [N m s/rad], >= 0
  /// Hinge position relative to the tank's centre, body axes [m].
  Eigen::Vector3d hinge = Eigen::Vector3d::Zero();
};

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

/// The kinds of spatial slosh element.
enum class ElementKind { SphericalPendulum, SpringMass2D };

/// The name of an element kind ("spherical_pendulum", "spring_mass_2d").
inline std::string_view to_string(ElementKind k) {
  return k == ElementKind::SphericalPendulum ? "spherical_pendulum" : "spring_mass_2d";
}

/// One spatial slosh element: its kind and the parameters of that kind (the other kind's
/// parameters are ignored). Build it with pendulum() or spring_mass().
struct Element {
  ElementKind kind = ElementKind::SphericalPendulum;
  SphericalPendulumParameters pendulum{};
  SpringMass2DParameters spring{};

  /// A spherical pendulum element.
  static Element make_pendulum(const SphericalPendulumParameters& p) {
    Element e;
    e.kind = ElementKind::SphericalPendulum;
    e.pendulum = p;
    return e;
  }
  /// A two-dimensional spring-mass element.
  static Element make_spring_mass(const SpringMass2DParameters& p) {
    Element e;
    e.kind = ElementKind::SpringMass2D;
    e.spring = p;
    return e;
  }
  /// The moving mass [kg].
  double mass() const { return kind == ElementKind::SphericalPendulum ? pendulum.m : spring.m; }
  /// Column prefixes of its two coordinates (pendulum: psi, phi; spring-mass: s_z, s_y).
  std::array<std::string_view, 2> names() const {
    if (kind == ElementKind::SphericalPendulum) return {"psi", "phi"};
    return {"s_z", "s_y"};
  }
};

/// The largest |phi| [rad] of a spherical pendulum state the vehicle accepts (85 deg; see
/// SphericalPendulumParameters).
inline constexpr double kMaxPhi = 85.0 * 3.14159265358979323846 / 180.0;

/// Validates element `field` (e.g. "tanks[0].elements[1]"); throws std::invalid_argument naming
/// the field, its value and the rule.
inline void validate(const Element& e, const std::string& field) {
  const auto finite3 = [](const std::string& f, const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) require_plausible_length(f + "[" + std::to_string(i) + "]", v(i));
  };
  if (e.kind == ElementKind::SphericalPendulum) {
    const SphericalPendulumParameters& p = e.pendulum;
    const std::string f = field + ".pendulum";
    require_positive(f + ".m", p.m);
    require_non_negative(f + ".I", p.I);
    require_positive(f + ".a", p.a);
    require_plausible_length(f + ".a", p.a);
    require_non_negative(f + ".epsilon", p.epsilon);
    finite3(f + ".hinge", p.hinge);
  } else {
    const SpringMass2DParameters& p = e.spring;
    const std::string f = field + ".spring";
    require_positive(f + ".m", p.m);
    require_positive(f + ".k_z", p.k_z);
    require_positive(f + ".k_y", p.k_y);
    require_non_negative(f + ".c_z", p.c_z);
    require_non_negative(f + ".c_y", p.c_y);
    require_non_negative(f + ".I", p.I);
    finite3(f + ".rest", p.rest);
  }
}

/// The planar pendulum mode as a spherical pendulum (hinge on the axis at b; the same m, I, a,
/// epsilon). Its motion restricted to phi = 0 is PendulumElement's. A ring baffle's
/// amplitude-dependent damping (epsilon_amplitude) has no spatial form yet: refused.
inline SphericalPendulumParameters from_planar(const PendulumMode& p) {
  if (p.epsilon_amplitude != 0.0)
    throw_invalid("PendulumMode.epsilon_amplitude", p.epsilon_amplitude,
                  "must be 0 for a spatial pendulum (amplitude-dependent damping is planar only)");
  SphericalPendulumParameters s;
  s.m = p.m;
  s.I = p.I;
  s.a = p.a;
  s.epsilon = p.epsilon;
  s.hinge = Eigen::Vector3d(p.b, 0.0, 0.0);
  return s;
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

/// One degenerate pair of lateral modes of an axisymmetric tank (slosh::tanks) as a spherical
/// pendulum on the tank's axis: bob m_n on a rod l_n hinged at x_n + l_n, damping
/// epsilon_n = 2 zeta m_n omega_n l_n^2 (the planar PendulumElement::from_equivalent_mode, whose
/// pitch-plane motion it keeps; both lateral planes alike). Amplitude damping refused.
inline SphericalPendulumParameters pendulum_from_equivalent_mode(const EquivalentMode& e) {
  return from_planar(PendulumElement::from_equivalent_mode(e));
}

/// One degenerate pair of lateral modes of an axisymmetric tank as an isotropic spring-mass at
/// x_n: k_n = m_n omega_n^2, c_n = 2 zeta m_n omega_n in both lateral directions.
inline SpringMass2DParameters spring_mass_from_equivalent_mode(const EquivalentMode& e) {
  return from_planar(MassSpringElement::from_equivalent_mode(e));
}

}  // namespace slosh::spatial
