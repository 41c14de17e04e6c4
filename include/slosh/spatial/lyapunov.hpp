// SPDX-License-Identifier: MIT
// The thesis's Lyapunov approach carried to the spatial vehicle: the mass-spring law of section
// 3.3.2 (with errata C1) in three axes, an acceleration law for the exact actuator inversion
// (docs/theory.md section 13).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/space.hpp"

namespace slosh::spatial {

/// The Lyapunov law of the thesis (MassSpringLyapunov, Eqs. (3.39)-(3.43) as corrected by
/// errata C1) in three axes, an acceleration law `(t, x) -> AccelerationCommand` for Actuated
/// (docs/theory.md section 13). With v_perp = (v_y, v_z), phi = rotation_vector(q_ref^-1 (x) q)
/// (body axes, |phi| < pi) and w the body rates,
///   V = p1/2 |v_perp|^2 + p2/2 |phi|^2 + p3/2 |w|^2.
/// Along any motion d(|phi|^2/2)/dt = phi . w (phi is an eigenvector of the inverse right
/// Jacobian of SO(3)), and the commanded accelerations give v_perp' = a_perp - (w x v)_perp,
/// w' = alpha, where v_perp . (w x v)_perp = w . c with c = v_x (0, -v_z, v_y). So
///   a_perp = -M1 v_perp,   alpha = (p1 c - p2 phi - M2 w) / p3
/// make V_dot = -p1 M1 |v_perp|^2 - M2 |w|^2 <= 0 wherever the actuators realize the command
/// (the exact inversion is feasible and no limit acts): on the vehicle with its slosh, since the
/// inversion eliminates the slosh accelerations exactly. In the pitch plane (v_y = 0, a rotation
/// about y, w = (0, theta_dot, 0)) a_z and alpha_y are the planar law's u1 and u2 (test
/// SpatialLyapunov.PitchPlaneIsThePlanarLaw); roll is damped and brought to q_ref with the same
/// weights. The slosh states do not enter V: the law is the thesis's ideal-plant design, which
/// leaves the slosh modes to their own damping (docs/theory.md section 13 says why the pendulum
/// law's energy-shaping term does not carry over).
class SpatialLyapunov {
 public:
  /// @param gains the planar law's weights and gains (all > 0); @param q_ref the reference
  /// attitude (norm > 0). @throws std::invalid_argument naming the field.
  explicit SpatialLyapunov(MassSpringLyapunovGains gains = thesis_mass_spring_gains(),
                           const Eigen::Vector4d& q_ref = Eigen::Vector4d(1, 0, 0, 0))
      : g_(gains), q_ref_(q_ref) {
    validate(g_);
    for (int i = 0; i < 4; ++i)
      require_finite("spatial::SpatialLyapunov.q_ref[" + std::to_string(i) + "]", q_ref(i));
    if (!(q_ref.norm() > 0.0))
      throw_invalid("spatial::SpatialLyapunov.q_ref: norm", q_ref.norm(), "must be > 0");
    q_ref_ /= q_ref_.norm();
  }

  /// The attitude error phi of state x [rad] (body axes).
  Eigen::Vector3d phi(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector4d r(q_ref_(0), -q_ref_(1), -q_ref_(2), -q_ref_(3));
    return rotation_vector(quaternion_product(r, Eigen::Vector4d(x.segment<4>(Spatial::kQ))));
  }

  /// The commanded accelerations at x (see the class comment).
  AccelerationCommand<double> operator()(double /*t*/,
                                         const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d v = x.segment<3>(Spatial::kV), w = x.segment<3>(Spatial::kW);
    const Eigen::Vector3d c(0.0, -v(0) * v(2), v(0) * v(1));
    AccelerationCommand<double> cmd;
    cmd.a_y = -g_.M1 * v(1);
    cmd.a_z = -g_.M1 * v(2);
    cmd.alpha = (g_.p1 * c - g_.p2 * phi(x) - g_.M2 * w) / g_.p3;
    return cmd;
  }

  /// V(x).
  double V(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d v = x.segment<3>(Spatial::kV), w = x.segment<3>(Spatial::kW);
    return 0.5 * (g_.p1 * (v(1) * v(1) + v(2) * v(2)) + g_.p2 * phi(x).squaredNorm() +
                  g_.p3 * w.squaredNorm());
  }
  /// dV/dt along the motion x' = xdot: p1 v_perp . v_perp' + p2 phi . w + p3 w . w'.
  double V_dot(const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& xdot) const {
    const Eigen::Vector3d w = x.segment<3>(Spatial::kW);
    return g_.p1 * (x(Spatial::kV + 1) * xdot(Spatial::kV + 1) +
                    x(Spatial::kV + 2) * xdot(Spatial::kV + 2)) +
           g_.p2 * phi(x).dot(w) + g_.p3 * w.dot(Eigen::Vector3d(xdot.segment<3>(Spatial::kW)));
  }
  /// The value the law guarantees where the command is realized: -p1 M1 |v_perp|^2 - M2 |w|^2.
  double V_dot_guaranteed(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const double vy = x(Spatial::kV + 1), vz = x(Spatial::kV + 2);
    return -g_.p1 * g_.M1 * (vy * vy + vz * vz) -
           g_.M2 * Eigen::Vector3d(x.segment<3>(Spatial::kW)).squaredNorm();
  }

  const MassSpringLyapunovGains& gains() const { return g_; }
  const Eigen::Vector4d& reference() const { return q_ref_; }

 private:
  MassSpringLyapunovGains g_;
  Eigen::Vector4d q_ref_;
};

}  // namespace slosh::spatial
