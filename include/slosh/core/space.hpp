// SPDX-License-Identifier: MIT
// The space a vehicle moves in: the rigid body's state, velocity and input types.
#pragma once

#include <array>
#include <concepts>
#include <string_view>

#include <Eigen/Core>

namespace slosh {

/// Physical inputs of the planar vehicle.
template <class Scalar>
struct Inputs {
  Scalar delta{
      0};       ///< gimbal deflection angle [rad]; thrust in body axes is F (cos delta, sin delta)
  Scalar M{0};  ///< pitching moment about the body y axis [N m], e.g. from RCS thrusters
};

/// Transformed inputs of the control transformation (3.28) / (4.23): the transverse
/// acceleration of the tank centre u1 = a_z = v_z_dot - theta_dot v_x [m/s^2] and the pitch
/// acceleration u2 = theta_ddot [rad/s^2].
template <class Scalar>
struct TransformedInputs {
  Scalar u1{0};  ///< a_z [m/s^2]
  Scalar u2{0};  ///< theta_ddot [rad/s^2]
};

/// R is inputs in the scalar S: `Inputs<S>` or `TransformedInputs<S>` (what a policy returns
/// for states of scalar S; a policy written for double states returns `Inputs<double>` for any
/// S).
template <class R, class S>
concept InputsIn =
    std::convertible_to<R, Inputs<S>> || std::convertible_to<R, TransformedInputs<S>>;

/// The pitch plane (thesis chapters 3 and 4): the rigid body has one configuration coordinate
/// (theta) and three generalized speeds nu = (v_x, v_z, theta_dot), the body-axis velocity of
/// the reference point O (the tank centre) and the pitch rate. Its rigid states lead every
/// planar state vector: [v_x, v_z, theta, theta_dot] (docs/theory.md section 1). A vehicle is
/// written against a space; the spatial space (quaternion attitude, six speeds) is the next
/// instance (docs/architecture.md, "Spaces").
struct Planar {
  /// Number of rigid-body states: [v_x, v_z, theta, theta_dot].
  static constexpr int kRigidStates = 4;
  /// Number of rigid-body configuration coordinates (theta).
  static constexpr int kConfiguration = 1;
  /// Number of rigid-body generalized speeds (v_x, v_z, theta_dot).
  static constexpr int kVelocities = 3;
  /// Number of rotational speeds (theta_dot): the size of an element's inertia coupling row.
  static constexpr int kRotations = 1;
  /// Number of body-axis components of a point's position (x, z).
  static constexpr int kPointDim = 2;

  /// Offsets of the rigid states in every planar state vector.
  static constexpr Eigen::Index kVx = 0;        ///< v_x [m/s]
  static constexpr Eigen::Index kVz = 1;        ///< v_z [m/s]
  static constexpr Eigen::Index kTheta = 2;     ///< theta [rad]
  static constexpr Eigen::Index kThetaDot = 3;  ///< theta_dot [rad/s]

  /// Column names of the rigid states, in state order.
  static constexpr std::array<std::string_view, kRigidStates> kRigidNames{"v_x", "v_z", "theta",
                                                                          "theta_dot"};

  /// Generalized speeds of the rigid body, (v_x, v_z, theta_dot) [m/s, m/s, rad/s].
  template <class Scalar>
  using Twist = Eigen::Matrix<Scalar, kVelocities, 1>;
  /// Generalized forces conjugate to the twist, (F_x, F_z, M_y) [N, N, N m], body axes.
  template <class Scalar>
  using Wrench = Eigen::Matrix<Scalar, kVelocities, 1>;
  /// The physical inputs of a planar vehicle: gimbal angle and pitching moment.
  template <class Scalar>
  using Input = slosh::Inputs<Scalar>;

  /// The twist read from a planar state.
  template <class DX>
  static Twist<typename DX::Scalar> twist(const Eigen::MatrixBase<DX>& x) {
    return Twist<typename DX::Scalar>(x(kVx), x(kVz), x(kThetaDot));
  }
};

/// A space: what a vehicle is written against (Planar now).
template <class S>
concept Space = requires {
  { S::kRigidStates } -> std::convertible_to<int>;
  { S::kVelocities } -> std::convertible_to<int>;
  { S::kRotations } -> std::convertible_to<int>;
  { S::kPointDim } -> std::convertible_to<int>;
  typename S::template Twist<double>;
  typename S::template Wrench<double>;
  typename S::template Input<double>;
};
static_assert(Space<Planar>);

}  // namespace slosh
