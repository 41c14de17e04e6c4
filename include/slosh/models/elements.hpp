// SPDX-License-Identifier: MIT
// Slosh element kinds: each maps one slosh coordinate eta to a body-frame point and forces.
#pragma once

#include <cmath>
#include <string_view>

#include "slosh/models/parameters.hpp"

namespace slosh {

/// Body-frame position of a slosh point mass as a function of its coordinate eta, with the
/// first and second derivatives d/deta and d2/deta2 (all in m per unit of eta).
template <class Scalar>
struct PointKinematics {
  Scalar x, z;      ///< position (x along the axis, z transverse) [m]
  Scalar dx, dz;    ///< d(x, z)/d(eta)
  Scalar ddx, ddz;  ///< d2(x, z)/d(eta)^2
};

/// Mass-spring mode: the point mass at (L, s); its inertia turns with the vehicle only.
///
/// An element kind provides: `Mode` (its parameter aggregate), `kName` (prefix of its
/// coordinate in CSV columns), `kKappa` (d(absolute angle of the element's inertia)/d(eta_dot)
/// beyond theta_dot), `kinematics`, `generalized_force` (spring/damper/hinge terms acting on
/// eta), `potential`, `dissipation` (power removed, >= 0), `mass`, `inertia`, `rest_x`
/// (axial position at eta = 0) and `validate`.
struct MassSpringElement {
  using Mode = MassSpringMode;
  static constexpr std::string_view kName = "s";
  static constexpr double kKappa = 0.0;

  template <class Scalar>
  static PointKinematics<Scalar> kinematics(const Mode& p, const Scalar& s) {
    return {Scalar(p.L), s, Scalar(0), Scalar(1), Scalar(0), Scalar(0)};
  }
  /// Generalized force on s from the spring and the damper, -k s - c s_dot [N] (Eq. (3.19)).
  template <class Scalar>
  static Scalar generalized_force(const Mode& p, const Scalar& s, const Scalar& s_dot) {
    return -p.k * s - p.c * s_dot;
  }
  /// Spring energy k s^2 / 2 [J] (Eq. (3.13)).
  template <class Scalar>
  static Scalar potential(const Mode& p, const Scalar& s) {
    return 0.5 * p.k * s * s;
  }
  /// Power dissipated by the damper, c s_dot^2 [W] (twice Rayleigh's function (3.15)).
  template <class Scalar>
  static Scalar dissipation(const Mode& p, const Scalar& s_dot) {
    return p.c * s_dot * s_dot;
  }
  static double mass(const Mode& p) { return p.m; }
  static double inertia(const Mode& p) { return p.I; }
  static double rest_x(const Mode& p) { return p.L; }
  static void validate(const Mode& p, long n) { slosh::validate(p, n); }
};

/// Pendulum mode: bob at (b - a cos psi, a sin psi); its inertia turns with theta + psi.
/// No gravity acts (chapter 4 of the thesis): the restoring effect comes from the axial
/// acceleration produced by the thrust.
struct PendulumElement {
  using Mode = PendulumMode;
  static constexpr std::string_view kName = "psi";
  static constexpr double kKappa = 1.0;

  template <class Scalar>
  static PointKinematics<Scalar> kinematics(const Mode& p, const Scalar& psi) {
    using std::cos;
    using std::sin;
    const Scalar c = cos(psi);
    const Scalar s = sin(psi);
    return {p.b - p.a * c, p.a * s, p.a * s, p.a * c, p.a * c, -p.a * s};
  }
  /// Hinge damping torque -epsilon psi_dot [N m] (Rayleigh function (4.10)).
  template <class Scalar>
  static Scalar generalized_force(const Mode& p, const Scalar& /*psi*/, const Scalar& psi_dot) {
    return -p.epsilon * psi_dot;
  }
  template <class Scalar>
  static Scalar potential(const Mode& /*p*/, const Scalar& /*psi*/) {
    return Scalar(0);
  }
  template <class Scalar>
  static Scalar dissipation(const Mode& p, const Scalar& psi_dot) {
    return p.epsilon * psi_dot * psi_dot;
  }
  static double mass(const Mode& p) { return p.m; }
  static double inertia(const Mode& p) { return p.I; }
  static double rest_x(const Mode& p) { return p.b - p.a; }
  static void validate(const Mode& p, long n) { slosh::validate(p, n); }
};

}  // namespace slosh
