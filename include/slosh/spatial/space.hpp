// SPDX-License-Identifier: MIT
// The spatial space: the 6-DOF rigid body's state (body velocity, body angular velocity, unit
// quaternion), its inputs (two gimbal angles, a body moment vector) and the thrust direction.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slosh/core/errors.hpp"
#include "slosh/core/space.hpp"

namespace slosh::spatial {

/// Physical inputs of the spatial vehicle: the engine's two gimbal angles and a body moment.
///
/// Gimbal convention (docs/theory-spatial.md section 2): the thrust acts along the body unit
/// vector d = (cos delta_p cos delta_y, cos delta_p sin delta_y, sin delta_p), i.e. x rotated
/// by delta_y towards +y (azimuth in the x-y plane), then tilted by delta_p towards +z. With
/// delta_y = 0 it is the planar (cos delta, 0, sin delta) exactly; the total deflection from the
/// axis is arccos(cos delta_p cos delta_y).
template <class Scalar>
struct Inputs {
  Scalar delta_p{0};  ///< pitch-plane gimbal angle [rad] (the planar delta): thrust towards +z
  Scalar delta_y{0};  ///< yaw-plane gimbal angle [rad]: thrust towards +y
  /// Body moment (roll, pitch, yaw) about the body axes [N m], e.g. from RCS thrusters.
  Eigen::Matrix<Scalar, 3, 1> M = Eigen::Matrix<Scalar, 3, 1>::Zero();
};

/// The thrust's unit direction in body axes for gimbal angles (delta_p, delta_y) (see Inputs).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> thrust_direction(const Scalar& delta_p, const Scalar& delta_y) {
  using std::cos;
  using std::sin;
  const Scalar cp = cos(delta_p);
  return Eigen::Matrix<Scalar, 3, 1>(cp * cos(delta_y), cp * sin(delta_y), sin(delta_p));
}

/// The total gimbal deflection from the body axis, arccos(cos delta_p cos delta_y) [rad]
/// (the cone angle a gimbal cone limit bounds).
inline double gimbal_deflection(double delta_p, double delta_y) {
  return std::acos(std::clamp(std::cos(delta_p) * std::cos(delta_y), -1.0, 1.0));
}

/// Space in three dimensions: the rigid body's generalized speeds are the body components of
/// the reference point's velocity v and of the angular velocity w; its configuration is a unit
/// quaternion q (scalar first, Hamilton convention, body to inertial: a_N = R(q) a_B). Its rigid
/// states lead every spatial state vector: [v_x, v_y, v_z, w_x, w_y, w_z, q_w, q_x, q_y, q_z]
/// (docs/theory-spatial.md section 1).
struct Spatial {
  /// Number of rigid-body states.
  static constexpr int kRigidStates = 10;
  /// Number of rigid-body configuration coordinates (the quaternion's four).
  static constexpr int kConfiguration = 4;
  /// Number of rigid-body generalized speeds (v, w).
  static constexpr int kVelocities = 6;
  /// Number of rotational speeds (w).
  static constexpr int kRotations = 3;
  /// Number of body-axis components of a point's position (x, y, z).
  static constexpr int kPointDim = 3;

  static constexpr Eigen::Index kV = 0;  ///< offset of v_x (v_y, v_z follow) [m/s]
  static constexpr Eigen::Index kW = 3;  ///< offset of w_x (w_y, w_z follow) [rad/s]
  static constexpr Eigen::Index kQ = 6;  ///< offset of q_w (q_x, q_y, q_z follow)

  /// Column names of the rigid states, in state order.
  static constexpr std::array<std::string_view, kRigidStates> kRigidNames{
      "v_x", "v_y", "v_z", "w_x", "w_y", "w_z", "q_w", "q_x", "q_y", "q_z"};

  /// Generalized speeds of the rigid body (v, w) [m/s, rad/s].
  template <class Scalar>
  using Twist = Eigen::Matrix<Scalar, kVelocities, 1>;
  /// Generalized forces conjugate to the twist (force, moment about the reference point) [N, N m].
  template <class Scalar>
  using Wrench = Eigen::Matrix<Scalar, kVelocities, 1>;
  /// The physical inputs of a spatial vehicle: two gimbal angles and a body moment.
  template <class Scalar>
  using Input = spatial::Inputs<Scalar>;

  /// The twist read from a spatial state.
  template <class DX>
  static Twist<typename DX::Scalar> twist(const Eigen::MatrixBase<DX>& x) {
    return x.template segment<kVelocities>(kV);
  }
};
static_assert(Space<Spatial>);

/// The rotation matrix R(q) (body to inertial) of the quaternion q = (w, x, y, z), normalized
/// first (a quaternion integrated as four states drifts off the unit sphere; its norm error is
/// reported, not fed back).
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation(const Eigen::Matrix<Scalar, 4, 1>& q_in) {
  const Eigen::Matrix<Scalar, 4, 1> q = q_in / q_in.norm();
  const Scalar w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix<Scalar, 3, 3> R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

/// The quaternion of a rotation by `angle` [rad] about the unit body axis `axis`.
inline Eigen::Vector4d axis_angle_quaternion(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d u = axis.normalized();
  const double s = std::sin(0.5 * angle);
  return Eigen::Vector4d(std::cos(0.5 * angle), s * u(0), s * u(1), s * u(2));
}

/// The Hamilton product a (x) b of quaternions (w, x, y, z): the rotation b, then a.
inline Eigen::Vector4d quaternion_product(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return {a(0) * b(0) - a(1) * b(1) - a(2) * b(2) - a(3) * b(3),
          a(0) * b(1) + a(1) * b(0) + a(2) * b(3) - a(3) * b(2),
          a(0) * b(2) - a(1) * b(3) + a(2) * b(0) + a(3) * b(1),
          a(0) * b(3) + a(1) * b(2) - a(2) * b(1) + a(3) * b(0)};
}

/// The quaternion of the aerospace z-y-x Euler angles: R = R_z(yaw) R_y(pitch) R_x(roll) [rad]
/// (the inverse of euler_angles() for |pitch| < pi/2 and roll, yaw in (-pi, pi]).
inline Eigen::Vector4d quaternion_from_euler(double roll, double pitch, double yaw) {
  return quaternion_product(quaternion_product(axis_angle_quaternion({0, 0, 1}, yaw),
                                               axis_angle_quaternion({0, 1, 0}, pitch)),
                            axis_angle_quaternion({1, 0, 0}, roll));
}

/// The attitude of quaternion q relative to the identity as a rotation vector in body axes
/// [rad] (axis times angle, angle in [0, pi]): its y and z components are the pitch and yaw
/// errors a two-axis gimbal acts on, equal to the Euler pitch and yaw at zero roll to first
/// order, and meaningful after any roll.
inline Eigen::Vector3d rotation_vector(Eigen::Vector4d q) {
  q /= q.norm();
  if (q(0) < 0.0) q = -q;
  const Eigen::Vector3d v = q.tail<3>();
  const double s = v.norm();
  if (s == 0.0) return Eigen::Vector3d::Zero();
  return (2.0 * std::atan2(s, q(0)) / s) * v;
}

/// Gimbal angles clamped to |delta_p|, |delta_y| <= axis_limit, then to the cone
/// gimbal_deflection(delta_p, delta_y) <= cone_limit keeping the thrust's azimuth about the
/// axis [rad]. Limits in (0, pi/2].
/// @throws std::invalid_argument naming the argument for a limit outside (0, pi/2] or a
/// non-finite angle.
inline std::array<double, 2> clamp_gimbal(double delta_p, double delta_y, double axis_limit,
                                          double cone_limit) {
  constexpr double kHalfPi = 1.57079632679489661923;
  if (!(axis_limit > 0.0 && axis_limit <= kHalfPi))
    throw_invalid("clamp_gimbal: axis_limit", axis_limit, "must be in (0, pi/2] rad");
  if (!(cone_limit > 0.0 && cone_limit <= kHalfPi))
    throw_invalid("clamp_gimbal: cone_limit", cone_limit, "must be in (0, pi/2] rad");
  require_finite("clamp_gimbal: delta_p", delta_p);
  require_finite("clamp_gimbal: delta_y", delta_y);
  double dp = std::clamp(delta_p, -axis_limit, axis_limit);
  double dy = std::clamp(delta_y, -axis_limit, axis_limit);
  if (gimbal_deflection(dp, dy) <= cone_limit) return {dp, dy};
  const Eigen::Vector3d d = thrust_direction(dp, dy);
  const double beta = std::atan2(d(2), d(1));  // azimuth of the lateral part, from +y to +z
  return {std::asin(std::sin(cone_limit) * std::sin(beta)),
          std::atan2(std::sin(cone_limit) * std::cos(beta), std::cos(cone_limit))};
}

/// Roll, pitch and yaw (phi, theta, psi) [rad] of a quaternion in the aerospace z-y-x sequence
/// (R = R_z(psi) R_y(theta) R_x(phi)); for output only (the state never holds Euler angles).
/// Planar motion (a rotation about y by theta) gives (0, theta, 0).
inline Eigen::Vector3d euler_angles(const Eigen::Vector4d& q) {
  const Eigen::Matrix3d R = rotation<double>(q);
  const double theta = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double psi = std::atan2(R(1, 0), R(0, 0));
  return {phi, theta, psi};
}

}  // namespace slosh::spatial
