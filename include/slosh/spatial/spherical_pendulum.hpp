// SPDX-License-Identifier: MIT
// The spatial spherical pendulum (docs/theory-spatial.md section 3): its parameters, the
// validity limit of its chart, its kinematics and hinge damping, and its mapping from the
// planar pendulum and from a tank's equivalent mode.
#pragma once

#include <cmath>
#include <string>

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
/// RecoverableError naming the element, instead of integrating through the chart's singularity
/// (CVODE retries a trial step beyond it with a smaller one; a solution that reaches it ends
/// the run).
struct SphericalPendulumParameters {
  double m = 0.0;        ///< bob mass [kg], > 0
  double I = 0.0;        ///< rod-bob inertia about the bob, perpendicular to the rod [kg m^2], >= 0
  double a = 0.0;        ///< rod length, hinge to bob [m], > 0
  double epsilon = 0.0;  ///< hinge damping coefficient [N m s/rad], >= 0
  /// Hinge position relative to the tank's centre, body axes [m].
  Eigen::Vector3d hinge = Eigen::Vector3d::Zero();
};

/// The largest |phi| [rad] of a spherical pendulum state the vehicle accepts (85 deg; see
/// SphericalPendulumParameters).
inline constexpr double kMaxPhi = 85.0 * 3.14159265358979323846 / 180.0;

/// Validates the pendulum `field` (e.g. "tanks[0].elements[1].pendulum"); throws
/// std::invalid_argument naming the field, its value and the rule.
inline void validate(const SphericalPendulumParameters& p, const std::string& field) {
  require_positive(field + ".m", p.m);
  require_non_negative(field + ".I", p.I);
  require_positive(field + ".a", p.a);
  require_plausible_length(field + ".a", p.a);
  require_non_negative(field + ".epsilon", p.epsilon);
  for (int i = 0; i < 3; ++i)
    require_plausible_length(field + ".hinge[" + std::to_string(i) + "]", p.hinge(i));
}

/// The rod's direction e(psi, phi), its Jacobian E = de/d(psi, phi) (3 x 2) and the
/// velocity-product part of its body-relative acceleration, e'' = E eta'' + evp.
template <class T>
struct SphericalPendulumKinematics {
  Eigen::Matrix<T, 3, 1> e;
  Eigen::Matrix<T, 3, 2> E;
  Eigen::Matrix<T, 3, 1> evp;
  T cos_phi;
};

/// The kinematics of the rod at coordinates eta = (psi, phi) and rates etad.
template <class T>
SphericalPendulumKinematics<T> kinematics(const SphericalPendulumParameters& /*p*/,
                                          const Eigen::Matrix<T, 2, 1>& eta,
                                          const Eigen::Matrix<T, 2, 1>& etad) {
  using std::cos;
  using std::sin;
  const T cp = cos(eta(0)), sp = sin(eta(0)), cf = cos(eta(1)), sf = sin(eta(1));
  SphericalPendulumKinematics<T> k;
  k.cos_phi = cf;
  k.e = Eigen::Matrix<T, 3, 1>(-cp * cf, sf, sp * cf);
  k.E << sp * cf, cp * sf,  //
      T(0), cf,             //
      cp * cf, -sp * sf;
  const T pd = etad(0), fd = etad(1);
  k.evp = Eigen::Matrix<T, 3, 1>(cp * cf, T(0), -sp * cf) * (pd * pd) +
          Eigen::Matrix<T, 3, 1>(-sp * sf, T(0), -cp * sf) * (2.0 * pd * fd) +
          Eigen::Matrix<T, 3, 1>(cp * cf, -sf, -sp * cf) * (fd * fd);
  return k;
}

/// The hinge damper's generalized forces -epsilon (cos^2 phi psi_dot, phi_dot) [N m] at the
/// kinematics k and rates etad.
template <class T>
Eigen::Matrix<T, 2, 1> generalized_force(const SphericalPendulumParameters& p,
                                         const SphericalPendulumKinematics<T>& k,
                                         const Eigen::Matrix<T, 2, 1>& etad) {
  return Eigen::Matrix<T, 2, 1>(-p.epsilon * (k.cos_phi * k.cos_phi) * etad(0),
                                -p.epsilon * etad(1));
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

/// One degenerate pair of lateral modes of an axisymmetric tank (slosh::tanks) as a spherical
/// pendulum on the tank's axis: bob m_n on a rod l_n hinged at x_n + l_n, damping
/// epsilon_n = 2 zeta m_n omega_n l_n^2 (the planar PendulumElement::from_equivalent_mode, whose
/// pitch-plane motion it keeps; both lateral planes alike). Amplitude damping refused.
inline SphericalPendulumParameters pendulum_from_equivalent_mode(const EquivalentMode& e) {
  return from_planar(PendulumElement::from_equivalent_mode(e));
}

}  // namespace slosh::spatial
