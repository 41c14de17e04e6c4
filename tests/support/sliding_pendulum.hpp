// SPDX-License-Identifier: MIT
// A test-only slosh element with two coordinates: a pendulum whose hinge slides along the body
// axis on a spring. It exists to prove that an element with more than one coordinate (and a
// coupled, configuration-dependent 2x2 mass block) plugs into the vehicle, written in this file
// alone (docs/architecture.md, "How to add an element"); it is not a physical slosh model of
// the library.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/models/elements.hpp"

namespace slosh::test {

/// Parameters of the sliding-hinge pendulum (SI units).
struct SlidingPendulumParameters {
  double m = 0.0;        ///< bob mass [kg], > 0
  double I = 0.0;        ///< bob inertia about its centre [kg m^2], >= 0
  double a = 0.0;        ///< rod length, hinge to bob [m], > 0
  double b = 0.0;        ///< hinge position at u = 0, on the axis from the tank centre [m]
  double k = 0.0;        ///< stiffness of the hinge's axial spring [N/m], > 0
  double c = 0.0;        ///< damping of the hinge's axial slide [N s/m], >= 0
  double epsilon = 0.0;  ///< hinge damping [N m s/rad], >= 0
};

/// Coordinates q = (phi, u): the rod angle and the hinge's axial slide. The bob sits at
/// (b + u - a cos phi, a sin phi) in body axes; its inertia turns with theta + phi. Forces:
/// -epsilon phi_dot on phi, -k u - c u_dot on u; potential k u^2 / 2.
struct SlidingPendulum {
  using Parameters = SlidingPendulumParameters;
  static constexpr int kDof = 2;
  static constexpr std::array<std::string_view, 2> kNames{"phi", "u"};
  static std::array<double, 2> inertia_coupling(const Parameters&) { return {1.0, 0.0}; }

  template <class S>
  static PointKinematicsN<S, 2> kinematics(const Parameters& p, const Eigen::Matrix<S, 2, 1>& q) {
    using std::cos;
    using std::sin;
    const S c = cos(q(0)), s = sin(q(0));
    PointKinematicsN<S, 2> k;
    k.x = p.b + q(1) - p.a * c;
    k.z = p.a * s;
    k.J << p.a * s, S(1), p.a * c, S(0);
    k.Hx << p.a * c, S(0), S(0), S(0);
    k.Hz << -p.a * s, S(0), S(0), S(0);
    return k;
  }
  template <class S>
  static Eigen::Matrix<S, 2, 1> generalized_force(const Parameters& p,
                                                  const Eigen::Matrix<S, 2, 1>& q,
                                                  const Eigen::Matrix<S, 2, 1>& q_dot) {
    return Eigen::Matrix<S, 2, 1>(-p.epsilon * q_dot(0), -p.k * q(1) - p.c * q_dot(1));
  }
  template <class S>
  static S potential(const Parameters& p, const Eigen::Matrix<S, 2, 1>& q) {
    return 0.5 * p.k * q(1) * q(1);
  }
  template <class S>
  static S dissipation(const Parameters& p, const Eigen::Matrix<S, 2, 1>& q_dot) {
    return p.epsilon * q_dot(0) * q_dot(0) + p.c * q_dot(1) * q_dot(1);
  }
  static double mass(const Parameters& p) { return p.m; }
  static double inertia(const Parameters& p) { return p.I; }
  /// Axial position of the bob at q = 0 [m].
  static double rest_x(const Parameters& p) { return p.b - p.a; }
  static void validate(const Parameters& p, long n) {
    const std::string f = indexed("sliding_pendulums", n);
    require_positive(f + ".m", p.m);
    require_non_negative(f + ".I", p.I);
    require_positive(f + ".a", p.a);
    require_plausible_length(f + ".a", p.a);
    require_plausible_length(f + ".b", p.b);
    require_positive(f + ".k", p.k);
    require_non_negative(f + ".c", p.c);
    require_non_negative(f + ".epsilon", p.epsilon);
  }
};

static_assert(SloshElement<SlidingPendulum>);

}  // namespace slosh::test
