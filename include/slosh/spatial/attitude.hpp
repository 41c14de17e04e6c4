// SPDX-License-Identifier: MIT
// Attitude laws of the spatial vehicle: the attitude error and a per-axis PD law (pitch and yaw
// through the two gimbal angles, roll through the body moment), tuned from the control
// authorities with the slosh accelerations eliminated.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// The attitude error of q from the reference q_ref in body axes [rad], split as a thrust
/// vector controller needs it (swing and twist of q_ref^-1 (x) q about the body x axis):
///   (e_y, e_z) = the pointing error: the angle between the body x axis and the reference's
///     (acos of n_x, n the reference axis in body axes) along n x x_hat / |n x x_hat|, the axis
///     of the shortest rotation that brings the body axis onto the reference's, in body axes
///     (a pitch-up by theta about +y gives e_y = theta), whatever the roll;
///   e_x = the twist (roll) angle about the body axis, 2 atan2(q_x, q_w) wrapped to (-pi, pi].
/// To first order it is rotation_vector(q_ref^-1 (x) q); unlike that vector's y and z
/// components, (e_y, e_z) stays the body-axis pointing error after a large roll.
inline Eigen::Vector3d attitude_error(const Eigen::Vector4d& q,
                                      const Eigen::Vector4d& q_ref = Eigen::Vector4d(1, 0, 0, 0)) {
  const Eigen::Vector4d r = q_ref / q_ref.norm();
  Eigen::Vector4d rel = quaternion_product(Eigen::Vector4d(r(0), -r(1), -r(2), -r(3)), q);
  rel /= rel.norm();
  // n = R(rel)^T x_hat: the reference axis in body axes (the first row of R).
  const Eigen::Matrix3d R = rotation<double>(rel);
  const Eigen::Vector3d n = R.row(0).transpose();
  const Eigen::Vector3d c(0.0, n(2), -n(1));  // n x x_hat
  const double s = c.norm();
  const double angle = std::atan2(s, n(0));
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  if (s > 0.0) e.tail<2>() = (angle / s) * c.tail<2>();
  double twist = 2.0 * std::atan2(rel(1), rel(0));
  if (twist > std::numbers::pi) twist -= 2.0 * std::numbers::pi;
  if (twist <= -std::numbers::pi) twist += 2.0 * std::numbers::pi;
  e(0) = twist;
  return e;
}

/// Control authorities at a state, slosh accelerations eliminated (from RigidRows): the angular
/// accelerations per unit input at zero gimbal, d w_y_dot / d delta_p (> 0 for an engine aft of
/// the mass centre: a positive delta_p pitches about +y), d w_z_dot / d delta_y (< 0 there: a
/// positive delta_y yaws about -z) [1/s^2], and d w_x_dot / d M_x [1/(kg m^2)].
struct Authorities {
  double pitch = 0.0;
  double yaw = 0.0;
  double roll = 0.0;
};

/// The authorities of the rigid rows `rows` (Vehicle::rigid_rows, DepletingVehicle::rigid_rows):
/// S^-1 times the generalized force of each unit input (thrust F along z or y at the engine,
/// a unit moment about x).
inline Authorities authorities(const RigidRows<double>& rows) {
  const auto response = [&](const Eigen::Vector3d& f, const Eigen::Vector3d& m) {
    Eigen::Matrix<double, 6, 1> tau;
    tau << f, rows.engine.cross(f) + m;
    return detail::solve_spd<double, 6>(rows.S, tau);
  };
  Authorities a;
  a.pitch = response(Eigen::Vector3d(0, 0, rows.F), Eigen::Vector3d::Zero())(4);
  a.yaw = response(Eigen::Vector3d(0, rows.F, 0), Eigen::Vector3d::Zero())(5);
  a.roll = response(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0))(3);
  return a;
}

/// Proportional and derivative gains of one axis: command = -(kp e + kd w).
struct AxisGains {
  double kp = 0.0;  ///< [input unit per rad]
  double kd = 0.0;  ///< [input unit per rad/s]
};

/// A per-axis PD attitude law, the 3-D form of slosh::PdAttitude:
///   delta_p = -(kp_p e_y + kd_p w_y),  delta_y = -(kp_y e_z + kd_y w_z),
///   M = (-(kp_r e_x + kd_r w_x), 0, 0),
/// e = attitude_error(q, q_ref); the gimbal angles limited per axis and to the cone
/// (clamp_gimbal), the roll moment to +-moment_max. It knows nothing of the slosh (a baseline).
/// tuned() picks each axis's gains for a rigid closed-loop bandwidth and damping ratio.
class PdAttitude {
 public:
  /// @param pitch, yaw gimbal gains [rad/rad, rad/(rad/s)]; @param roll moment gains [N m/rad,
  /// N m/(rad/s)] (all finite); @param gimbal_max per-axis and cone limit [rad], (0, pi/2];
  /// @param moment_max |M_x| bound [N m], > 0 (infinity: none); @param q_ref reference attitude
  /// (norm > 0). @throws std::invalid_argument naming the field.
  PdAttitude(AxisGains pitch, AxisGains yaw, AxisGains roll,
             double gimbal_max = std::numbers::pi / 2,
             double moment_max = std::numeric_limits<double>::infinity(),
             Eigen::Vector4d q_ref = Eigen::Vector4d(1, 0, 0, 0))
      : pitch_(pitch),
        yaw_(yaw),
        roll_(roll),
        gimbal_max_(gimbal_max),
        moment_max_(moment_max),
        q_ref_(q_ref) {
    const std::array<std::pair<const char*, double>, 6> g = {{{"pitch.kp", pitch.kp},
                                                              {"pitch.kd", pitch.kd},
                                                              {"yaw.kp", yaw.kp},
                                                              {"yaw.kd", yaw.kd},
                                                              {"roll.kp", roll.kp},
                                                              {"roll.kd", roll.kd}}};
    for (const auto& [name, value] : g)
      require_finite(std::string("spatial::PdAttitude.") + name, value);
    if (!(gimbal_max > 0.0 && gimbal_max <= std::numbers::pi / 2))
      throw_invalid("spatial::PdAttitude.gimbal_max", gimbal_max, "must be in (0, pi/2] rad");
    if (!(moment_max > 0.0))
      throw_invalid("spatial::PdAttitude.moment_max", moment_max,
                    "must be > 0 N m (infinity: none)");
    for (int i = 0; i < 4; ++i)
      require_finite("spatial::PdAttitude.q_ref[" + std::to_string(i) + "]", q_ref(i));
    if (!(q_ref.norm() > 0.0))
      throw_invalid("spatial::PdAttitude.q_ref: norm", q_ref.norm(), "must be > 0");
  }

  /// What tuned() aims at.
  struct Tuning {
    double omega = 0.3;  ///< rigid pitch and yaw closed-loop bandwidth [rad/s], > 0
    double zeta = 0.7;   ///< their damping ratio, >= 0
    /// Roll: a PD of bandwidth roll_omega [rad/s] and damping roll_zeta when roll_omega > 0;
    /// with roll_omega = 0 (default) rate damping only, M_x = -kd w_x, of closed-loop time
    /// constant roll_time [s] (the roll attitude is then left free).
    double roll_omega = 0.0;
    double roll_zeta = 0.7;
    double roll_time = 10.0;
    double gimbal_max = std::numbers::pi / 2;  ///< per-axis and cone limit [rad], (0, pi/2]
    double moment_max = std::numeric_limits<double>::infinity();  ///< |M_x| bound [N m]
  };

  /// Gains that give each rigid axis, w_dot = b u (b from authorities() at x, slosh
  /// accelerations eliminated, at time t for a DepletingVehicle), the characteristic polynomial
  /// s^2 + 2 zeta omega s + omega^2: kp = omega^2 / b, kd = 2 zeta omega / b (roll: see
  /// Tuning). The slosh modes are not in this model: check the loop with them (the linear
  /// analysis of spatial/linear.hpp, or simulate()).
  /// @throws std::invalid_argument for a bad argument or an axis without authority at x.
  template <class Plant>
  static PdAttitude tuned(const Plant& vehicle, const Eigen::VectorXd& x, const Tuning& g,
                          double t = 0.0) {
    require_positive("spatial::PdAttitude::Tuning.omega", g.omega);
    require_non_negative("spatial::PdAttitude::Tuning.zeta", g.zeta);
    require_non_negative("spatial::PdAttitude::Tuning.roll_omega", g.roll_omega);
    require_non_negative("spatial::PdAttitude::Tuning.roll_zeta", g.roll_zeta);
    if (g.roll_omega == 0.0) require_positive("spatial::PdAttitude::Tuning.roll_time", g.roll_time);
    vehicle.check_state(x, "spatial::PdAttitude::tuned.x");
    const Authorities b = authorities(detail::plant_rigid_rows(vehicle, t, x));
    const auto check = [](const char* axis, double v) {
      if (!std::isfinite(v) || std::abs(v) < 1e-12)
        throw_invalid(std::string("spatial::PdAttitude::tuned: the ") + axis + " authority", v,
                      "must be nonzero: the input has no authority on that axis at x");
    };
    check("pitch", b.pitch);
    check("yaw", b.yaw);
    check("roll", b.roll);
    const double w = g.omega, z = g.zeta;
    const AxisGains p{w * w / b.pitch, 2.0 * z * w / b.pitch};
    const AxisGains y{w * w / b.yaw, 2.0 * z * w / b.yaw};
    const AxisGains r = g.roll_omega > 0.0 ? AxisGains{g.roll_omega * g.roll_omega / b.roll,
                                                       2.0 * g.roll_zeta * g.roll_omega / b.roll}
                                           : AxisGains{0.0, 1.0 / (b.roll * g.roll_time)};
    return PdAttitude(p, y, r, g.gimbal_max, g.moment_max);
  }

  Inputs<double> operator()(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d e = attitude_error(x.segment<4>(Spatial::kQ), q_ref_);
    const Eigen::Vector3d w = x.segment<3>(Spatial::kW);
    const auto [dp, dy] =
        clamp_gimbal(-(pitch_.kp * e(1) + pitch_.kd * w(1)), -(yaw_.kp * e(2) + yaw_.kd * w(2)),
                     gimbal_max_, gimbal_max_);
    Inputs<double> u;
    u.delta_p = dp;
    u.delta_y = dy;
    u.M(0) = std::clamp(-(roll_.kp * e(0) + roll_.kd * w(0)), -moment_max_, moment_max_);
    return u;
  }

  const AxisGains& pitch() const { return pitch_; }
  const AxisGains& yaw() const { return yaw_; }
  const AxisGains& roll() const { return roll_; }
  double gimbal_max() const { return gimbal_max_; }
  double moment_max() const { return moment_max_; }
  const Eigen::Vector4d& reference() const { return q_ref_; }

 private:
  AxisGains pitch_, yaw_, roll_;
  double gimbal_max_, moment_max_;
  Eigen::Vector4d q_ref_;
};

}  // namespace slosh::spatial
