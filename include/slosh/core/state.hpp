// SPDX-License-Identifier: MIT
// State and generalized-velocity layout shared by every rigid-body-plus-slosh model.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "slosh/core/space.hpp"

namespace slosh {

/// The plain double value of a scalar: the value itself for arithmetic types, the (innermost)
/// value of an Eigen::AutoDiffScalar. Used where a decision (a branch, a limit, a check) must
/// not depend on the derivative part.
template <class S>
double scalar_value(const S& s) {
  if constexpr (std::is_arithmetic_v<S>) {
    return static_cast<double>(s);
  } else {
    return scalar_value(s.value());
  }
}

/// v clamped to [-bound, bound] by its value: the bound itself (an AD scalar with zero
/// derivatives) outside, v unchanged inside; NaN passes through (the caller's finiteness checks
/// report it). The one clamp of the actuator layer and the policies (gimbal angle, moment).
template <class S>
S clamp_symmetric(const S& v, double bound) {
  const double d = scalar_value(v);
  if (d > bound) return S(bound);
  if (d < -bound) return S(-bound);
  return v;
}

/// Number of states for N slosh coordinates: [v_x, v_z, theta, theta_dot, eta_1..eta_N,
/// eta_dot_1..eta_dot_N], i.e. 4 + 2N (Eigen::Dynamic when N is).
template <int N>
inline constexpr int kStateSize = (N == Eigen::Dynamic) ? Eigen::Dynamic
                                                        : Planar::kRigidStates + 2 * N;

/// Number of generalized velocities [v_x, v_z, theta_dot, eta_dot_1..eta_dot_N], i.e. 3 + N.
template <int N>
inline constexpr int kDofSize = (N == Eigen::Dynamic) ? Eigen::Dynamic : Planar::kVelocities + N;

/// State vector of a vehicle with N slosh coordinates (see kStateSize for the layout).
/// Units: v_x, v_z in m/s (velocity of the tank centre in body axes), theta in rad,
/// theta_dot in rad/s, eta_n in m (mass-spring s_n) or rad (pendulum psi_n), eta_dot_n in
/// m/s or rad/s.
template <class Scalar, int N>
using StateVector = Eigen::Matrix<Scalar, kStateSize<N>, 1>;

/// Generalized-velocity vector nu = [v_x, v_z, theta_dot, eta_dot_1..eta_dot_N].
template <class Scalar, int N>
using DofVector = Eigen::Matrix<Scalar, kDofSize<N>, 1>;

/// Mass matrix over the generalized velocities nu, (3+N) x (3+N).
template <class Scalar, int N>
using DofMatrix = Eigen::Matrix<Scalar, kDofSize<N>, kDofSize<N>>;

/// Index helpers for the planar state of a vehicle with one coordinate per element (the former
/// way to address states; the library reads Planar's constants and the plant's StateLayout,
/// core/state_layout.hpp, which also handle elements with several coordinates).
namespace state_index {
inline constexpr Eigen::Index kVx = Planar::kVx;              ///< v_x [m/s]
inline constexpr Eigen::Index kVz = Planar::kVz;              ///< v_z [m/s]
inline constexpr Eigen::Index kTheta = Planar::kTheta;        ///< theta [rad]
inline constexpr Eigen::Index kThetaDot = Planar::kThetaDot;  ///< theta_dot [rad/s]
/// Index of eta_n (0-based n).
constexpr Eigen::Index eta(Eigen::Index n) { return 4 + n; }
/// Index of eta_dot_n (0-based n) for a model with `modes` slosh coordinates.
constexpr Eigen::Index eta_dot(Eigen::Index modes, Eigen::Index n) { return 4 + modes + n; }
}  // namespace state_index

}  // namespace slosh
