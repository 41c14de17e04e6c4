// SPDX-License-Identifier: MIT
// The planar model as a special case of the spatial one: a planar vehicle's parameters as a
// spatial vehicle, and planar states, inputs and policies mapped into the spatial space.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/space.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// The dry planar body as a spatial one: mass centre at (-h1, 0, 0), engine at
/// (-(h1 + h2), 0, 0), inertia diag(roll_inertia, I, I) (the pitch inertia I also in yaw: an
/// axisymmetric vehicle; the thesis gives no roll inertia, so the caller states it, > 0).
inline RigidBody from_planar(const slosh::RigidBody& b, double roll_inertia) {
  require_positive("roll_inertia", roll_inertia);
  RigidBody s;
  s.m = b.m;
  s.inertia = Eigen::Vector3d(roll_inertia, b.I, b.I).asDiagonal();
  s.centre = Eigen::Vector3d(-b.h1, 0.0, 0.0);
  s.F = b.F;
  s.engine = Eigen::Vector3d(-(b.h1 + b.h2), 0.0, 0.0);
  return s;
}

/// The planar fixed mass as a tank centred at the reference point: m0 at (L0, 0, 0) with
/// inertia diag(0, I0, I0) (no roll inertia: the liquid does not spin with the tank).
inline Tank planar_tank(const slosh::FixedMass& f) {
  Tank t;
  t.name = "tank";
  t.fixed.m0 = f.m0;
  t.fixed.position = Eigen::Vector3d(f.L0, 0.0, 0.0);
  t.fixed.inertia = Eigen::Vector3d(0.0, f.I0, f.I0).asDiagonal();
  return t;
}

/// A planar mass-spring vehicle as a spatial one (one tank at the reference point, each mode an
/// isotropic two-dimensional spring-mass; see from_planar(MassSpringMode)).
inline Vehicle from_planar(const MassSpringParameters& p, double roll_inertia) {
  Tank t = planar_tank(p.fixed);
  for (const MassSpringMode& m : p.modes)
    t.elements.push_back(Element::make_spring_mass(from_planar(m)));
  return Vehicle(from_planar(p.body, roll_inertia), {t});
}

/// A planar pendulum vehicle as a spatial one (one tank at the reference point, each pendulum a
/// spherical pendulum hinged on the axis).
inline Vehicle from_planar(const PendulumParameters& p, double roll_inertia) {
  Tank t = planar_tank(p.fixed);
  for (const PendulumMode& m : p.pendulums)
    t.elements.push_back(Element::make_pendulum(from_planar(m)));
  return Vehicle(from_planar(p.body, roll_inertia), {t});
}

/// The spatial state of a planar state [v_x, v_z, theta, theta_dot, eta, eta_dot] (nq planar
/// coordinates, one per element): v = (v_x, 0, v_z), w = (0, theta_dot, 0),
/// q = (cos(theta/2), 0, sin(theta/2), 0) (a rotation by theta about y), each element's first
/// coordinate the planar one and its second (phi or s_y) 0.
inline Eigen::VectorXd spatial_state(const Eigen::VectorXd& xp) {
  if (xp.size() < 4 || xp.size() % 2 != 0)
    throw_invalid("planar state size", static_cast<double>(xp.size()),
                  "must be 4 + 2 nq (one coordinate per element)");
  const Eigen::Index nq = (xp.size() - 4) / 2;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(10 + 4 * nq);
  x(0) = xp(Planar::kVx);
  x(2) = xp(Planar::kVz);
  x(4) = xp(Planar::kThetaDot);
  x(6) = std::cos(0.5 * xp(Planar::kTheta));
  x(8) = std::sin(0.5 * xp(Planar::kTheta));
  for (Eigen::Index k = 0; k < nq; ++k) {
    x(10 + 2 * k) = xp(4 + k);
    x(10 + 4 * nq - 2 * nq + 2 * k) = xp(4 + nq + k);
  }
  return x;
}

/// The pitch angle of a spatial state's attitude when it is a rotation about y alone,
/// 2 atan2(q_y, q_w) [rad].
inline double planar_pitch(const Eigen::VectorXd& x) {
  return 2.0 * std::atan2(x(Spatial::kQ + 2), x(Spatial::kQ));
}

/// The planar state of a spatial state (the pitch-plane components; the others are dropped,
/// not checked): [v_x, v_z, 2 atan2(q_y, q_w), w_y, first coordinates, their rates].
inline Eigen::VectorXd planar_state(const Eigen::VectorXd& x) {
  if (x.size() < 10 || (x.size() - 10) % 4 != 0)
    throw_invalid("spatial state size", static_cast<double>(x.size()), "must be 10 + 4 n_elements");
  const Eigen::Index ne = (x.size() - 10) / 4;
  Eigen::VectorXd xp(4 + 2 * ne);
  xp(Planar::kVx) = x(0);
  xp(Planar::kVz) = x(2);
  xp(Planar::kTheta) = planar_pitch(x);
  xp(Planar::kThetaDot) = x(4);
  for (Eigen::Index k = 0; k < ne; ++k) {
    xp(4 + k) = x(10 + 2 * k);
    xp(4 + ne + k) = x(10 + 2 * ne + 2 * k);
  }
  return xp;
}

/// Planar inputs {delta, M} as spatial ones: delta_p = delta, delta_y = 0, M = (0, M, 0).
inline Inputs<double> spatial_inputs(const slosh::Inputs<double>& u) {
  Inputs<double> s;
  s.delta_p = u.delta;
  s.delta_y = 0.0;
  s.M = Eigen::Vector3d(0.0, u.M, 0.0);
  return s;
}

/// A planar policy `p(t, x_planar) -> slosh::Inputs<double>` flown on the spatial vehicle in
/// its pitch plane: the policy sees planar_state(x) and its command becomes spatial_inputs().
template <class P>
struct PitchPlanePolicy {
  P planar;
  Inputs<double> operator()(double t, const Eigen::VectorXd& x) const {
    return spatial_inputs(planar(t, planar_state(x)));
  }
};

}  // namespace slosh::spatial
