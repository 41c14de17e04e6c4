// SPDX-License-Identifier: MIT
// Linear analysis of the spatial vehicle: state-space models in attitude-error coordinates
// (open loop, closed loop, the loop broken at the actuators), the loop broken at one channel
// (pitch gimbal, yaw gimbal, a moment axis), the multi-loop disk margin of the loop broken at
// all of them at once, and closed-loop poles labelled rigid pitch / yaw / roll or slosh.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/analysis/state_space.hpp"
#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// An actuator channel of the spatial vehicle, in the order of the input vector
/// u = (delta_p, delta_y, M_x, M_y, M_z).
enum class Channel : int {
  kPitchGimbal = 0,  ///< delta_p [rad]
  kYawGimbal = 1,    ///< delta_y [rad]
  kRollMoment = 2,   ///< M_x [N m]
  kPitchMoment = 3,  ///< M_y [N m]
  kYawMoment = 4,    ///< M_z [N m]
};
/// Number of input channels.
inline constexpr int kChannels = 5;

/// The name of a channel's input ("delta_p", "delta_y", "M_x", "M_y", "M_z").
SLOSH_DECL std::string channel_name(Channel c);

/// The inputs as a vector (delta_p, delta_y, M_x, M_y, M_z).
inline Eigen::Matrix<double, kChannels, 1> input_vector(const Inputs<double>& u) {
  Eigen::Matrix<double, kChannels, 1> out;
  out << u.delta_p, u.delta_y, u.M(0), u.M(1), u.M(2);
  return out;
}

/// The linear-analysis state of a spatial state: the attitude as a small rotation theta (body
/// axes [rad]) from the operating attitude q0 instead of the quaternion,
///   z = [v (3), w (3), theta (3), eta (nq), eta_dot (nq)],  q = q0 (x) exp(theta / 2)
/// (docs/theory-spatial.md section 10). Its layout: the names of attitude_error_names().
SLOSH_DECL std::vector<std::string> attitude_error_names(const Vehicle& vehicle);

/// The spatial state x(z) of attitude-error coordinates z about the operating state x0
/// (q = q0 (x) exp(theta / 2); the other entries copied).
SLOSH_DECL Eigen::VectorXd state_of_attitude_error(const Eigen::VectorXd& x0,
                                                   const Eigen::VectorXd& z);

/// The attitude-error coordinates z of x0 itself (theta = 0).
SLOSH_DECL Eigen::VectorXd attitude_error_of_state(const Eigen::VectorXd& x0);

/// The plant alone at (x0, u0) in attitude-error coordinates: dz/dt = A dz + B du with the five
/// inputs (delta_p, delta_y, M_x, M_y, M_z), outputs the states (C = I, D = 0). The rows of v,
/// w and the slosh coordinates are the Jacobian of Vehicle::derivative (automatic
/// differentiation, slosh::Dual); the attitude error follows the rotating operating attitude
/// q0 (x) exp(w0 (t - t0) / 2): d theta/dt = dw - w0 x theta (exact to first order; the
/// vehicle's equations do not depend on its attitude, no gravity acting). With w0 = 0 and
/// motion in the pitch plane it is the planar open_loop_state_space() with the yaw and roll
/// rows added (test SpatialLinear.PlanarSpecialCase).
/// @throws std::invalid_argument for a bad x0 or u0 (named).
SLOSH_DECL StateSpace open_loop_state_space(const Vehicle& vehicle, const Eigen::VectorXd& x0,
                                            const Inputs<double>& u0 = {});

namespace detail {
/// K = d policy(t0, x(z)) / dz at z0 (5 x nz), by central differences with steps h_j = 1e-6
/// max(1, |z0_j|) (theta's: 1e-6 rad).
template <class P>
Eigen::MatrixXd spatial_policy_gain(const P& policy, double t0, const Eigen::VectorXd& x0) {
  const Eigen::VectorXd z0 = attitude_error_of_state(x0);
  Eigen::MatrixXd K(kChannels, z0.size());
  Eigen::VectorXd z = z0;
  for (Eigen::Index j = 0; j < z0.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(z0(j)));
    z(j) = z0(j) + h;
    const Eigen::Matrix<double, kChannels, 1> up =
        input_vector(Inputs<double>(policy(t0, state_of_attitude_error(x0, z))));
    z(j) = z0(j) - h;
    const Eigen::Matrix<double, kChannels, 1> down =
        input_vector(Inputs<double>(policy(t0, state_of_attitude_error(x0, z))));
    z(j) = z0(j);
    K.col(j) = (up - down) / (2.0 * h);
  }
  return K;
}
SLOSH_DECL StateSpace loop_at_actuators(const Vehicle& vehicle, const Eigen::VectorXd& x0,
                                        const Inputs<double>& u0, const Eigen::MatrixXd& K,
                                        double t0);
/// The loop broken at the actuators from a plant's open loop `open` and the policy's gain K.
SLOSH_DECL StateSpace with_policy_gain(StateSpace open, const Eigen::MatrixXd& K, double t0);

/// Which entries of a plant's attitude-error coordinates z (attitude_error_of_state()) its
/// linear model keeps: all but a depleting plant's liquid masses, which a frozen-time model
/// holds at their values at t0 (their rates do not depend on the state).
template <class Plant>
std::vector<bool> kept_coordinates(const Plant& plant, Eigen::Index nz) {
  std::vector<bool> keep(static_cast<std::size_t>(nz), true);
  if constexpr (DepletingPlant<Plant>) {
    for (Eigen::Index i = 0; i < plant.tank_count(); ++i)
      keep[static_cast<std::size_t>(plant.mass_index(i) - 1)] = false;  // z drops one entry
  }
  return keep;
}

/// The open loop of any plant from its Jacobian J = d zdot / d [z, u] (nz x (nz + 5), the rows
/// of theta left for this function: d theta/dt = dw - w0 x theta), dropping the coordinates not
/// in `keep`: names and units from the plant's state names.
SLOSH_DECL StateSpace plant_open_loop(const std::vector<std::string>& state_names,
                                      const std::vector<bool>& keep, const Eigen::VectorXd& x0,
                                      const Inputs<double>& u0, Eigen::MatrixXd J, double t0);

/// d f / d [z, u] of any spatial plant at (t0, x0, u0) by central differences (steps 1e-6
/// max(1, |.|); theta's 1e-6 rad), f mapped to z's rows (those of theta left zero).
template <class Plant>
Eigen::MatrixXd plant_jacobian(const Plant& plant, const Eigen::VectorXd& x0,
                               const Inputs<double>& u0, double t0, const std::vector<bool>& keep) {
  const Eigen::Index n = x0.size(), nz = n - 1;
  const Eigen::VectorXd z0 = attitude_error_of_state(x0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nz, nz + kChannels);
  Eigen::VectorXd fp(n), fm(n), z = z0;
  const auto at = [&](const Eigen::VectorXd& zz, const Inputs<double>& u, Eigen::VectorXd& f) {
    plant_rhs(plant, t0, state_of_attitude_error(x0, zz), u, f);
  };
  const Eigen::Matrix<double, kChannels, 1> uv = input_vector(u0);
  const auto inputs_of = [](const Eigen::Matrix<double, kChannels, 1>& v) {
    Inputs<double> u;
    u.delta_p = v(0);
    u.delta_y = v(1);
    u.M = v.tail<3>();
    return u;
  };
  for (Eigen::Index j = 0; j < nz + kChannels; ++j) {
    if (j < nz && !keep[static_cast<std::size_t>(j)]) continue;
    double h = 0.0;
    if (j < nz) {
      h = 1e-6 * std::max(1.0, std::abs(z0(j)));
      z(j) = z0(j) + h;
      at(z, u0, fp);
      z(j) = z0(j) - h;
      at(z, u0, fm);
      z(j) = z0(j);
    } else {
      Eigen::Matrix<double, kChannels, 1> v = uv;
      const Eigen::Index c = j - nz;
      h = 1e-6 * std::max(1.0, std::abs(uv(c)));
      v(c) = uv(c) + h;
      at(z0, inputs_of(v), fp);
      v(c) = uv(c) - h;
      at(z0, inputs_of(v), fm);
    }
    for (Eigen::Index r = 0; r < nz; ++r) {
      if (r >= 6 && r < 9) continue;  // theta: plant_open_loop()
      const Eigen::Index xr = r < 6 ? r : r + 1;
      J(r, j) = (fp(xr) - fm(xr)) / (2.0 * h);
    }
  }
  return J;
}

/// K = d policy / dz over the kept coordinates (spatial_policy_gain() with the others fixed).
template <class P>
Eigen::MatrixXd spatial_policy_gain(const P& policy, double t0, const Eigen::VectorXd& x0,
                                    const std::vector<bool>& keep) {
  const Eigen::MatrixXd full = spatial_policy_gain(policy, t0, x0);
  if (static_cast<Eigen::Index>(keep.size()) != full.cols())
    throw_invalid("spatial::detail::spatial_policy_gain: keep.size()",
                  static_cast<double>(keep.size()),
                  "must equal x0.size() - 1 = " + std::to_string(full.cols()));
  Eigen::Index kept = 0;
  for (bool k : keep) kept += k ? 1 : 0;
  Eigen::MatrixXd K(kChannels, kept);
  for (Eigen::Index j = 0, c = 0; j < full.cols(); ++j)
    if (keep[static_cast<std::size_t>(j)]) K.col(c++) = full.col(j);
  return K;
}
}  // namespace detail

/// The open loop of any other spatial plant at (t0, x0, u0) in attitude-error coordinates:
/// a DepletingVehicle (a frozen-time model: the liquid masses are parameters at their values in
/// x0, and the jet damping and the parameters at m_F(x0) enter A), the PID's
/// WithAttitudeIntegral (its integrals are states, z' the pointing error), the servo
/// RateLimitedGimbal (its angles are states, the inputs its commands), or a plant wrapping one
/// of them. A and B by central differences of the plant's derivative (steps 1e-6 max(1, |.|));
/// the rows of theta as for the Vehicle (d theta/dt = dw - w0 x theta). For a Vehicle, the
/// overload above differentiates automatically (the two agree to 1e-6 per row: test
/// SpatialPlants.DifferencesEqualTheAutomaticJacobian).
/// @throws std::invalid_argument for a bad x0 or u0 (named).
template <class Plant>
requires(!std::is_same_v<Plant, Vehicle>) StateSpace
    open_loop_state_space(const Plant& plant, const Eigen::VectorXd& x0,
                          const Inputs<double>& u0 = {}, double t0 = 0.0) {
  plant.check_state(x0, "x0");
  require_finite("u0.delta_p", u0.delta_p);
  require_finite("u0.delta_y", u0.delta_y);
  for (int i = 0; i < 3; ++i) require_finite("u0.M[" + std::to_string(i) + "]", u0.M(i));
  require_finite("t0", t0);
  const std::vector<bool> keep = detail::kept_coordinates(plant, x0.size() - 1);
  return detail::plant_open_loop(plant.state_names(), keep, x0, u0,
                                 detail::plant_jacobian(plant, x0, u0, t0, keep), t0);
}

/// The loop broken at all five actuator inputs, at (t0, x0): A and B of
/// open_loop_state_space() at u0 = policy(t0, x0), C = K = d policy / dz (5 x nz, central
/// differences), D = 0; inputs delta_p_in .. M_z_in, outputs delta_p .. M_z. The return ratio
/// of the loop broken at all inputs is L(s) = -K (sI - A)^-1 B (5 x 5).
template <class P>
StateSpace loop_at_actuator_state_space(const Vehicle& vehicle, const P& policy,
                                        const Eigen::VectorXd& x0, double t0 = 0.0) {
  vehicle.check_state(x0, "x0");
  const Inputs<double> u0 = policy(t0, x0);
  return detail::loop_at_actuators(vehicle, x0, u0, detail::spatial_policy_gain(policy, t0, x0),
                                   t0);
}

/// loop_at_actuator_state_space() of any other spatial plant (open_loop_state_space() of that
/// plant; K over the coordinates it keeps): a DepletingVehicle at time t0, the PID loop through
/// WithAttitudeIntegral, a loop through the RateLimitedGimbal servo.
template <class Plant, class P>
requires(!std::is_same_v<Plant, Vehicle>) StateSpace
    loop_at_actuator_state_space(const Plant& plant, const P& policy, const Eigen::VectorXd& x0,
                                 double t0 = 0.0) {
  plant.check_state(x0, "x0");
  const Inputs<double> u0 = policy(t0, x0);
  const std::vector<bool> keep = detail::kept_coordinates(plant, x0.size() - 1);
  return detail::with_policy_gain(open_loop_state_space(plant, x0, u0, t0),
                                  detail::spatial_policy_gain(policy, t0, x0, keep), t0);
}

/// The closed loop at (t0, x0): A = A_p + B_p K, B = B_p (an additive input at the actuators,
/// u = policy + u_ext), outputs the states and the five applied inputs (C = [I; K], D = [0; I]).
SLOSH_DECL StateSpace closed_loop_state_space(const StateSpace& loop_at_actuators);

/// The closed loop of `policy` on `vehicle` (any spatial plant) at (t0, x0)
/// (closed_loop_state_space() of loop_at_actuator_state_space()).
template <class Plant, class P>
StateSpace closed_loop_state_space(const Plant& vehicle, const P& policy, const Eigen::VectorXd& x0,
                                   double t0 = 0.0) {
  return closed_loop_state_space(loop_at_actuator_state_space(vehicle, policy, x0, t0));
}

/// The SISO loop transfer of the loop broken at one channel with the others closed (negative
/// feedback): A = A_p + sum_{o != c} B_o K_o, B = B_c, C = -K_c, D = 0, for loop_margins().
/// @throws std::invalid_argument for a model that is not a loop_at_actuator_state_space().
SLOSH_DECL StateSpace loop_transfer(const StateSpace& loop_at_actuators, Channel channel);

/// The margins of every channel the policy uses (a nonzero row of K), one at a time with the
/// others closed.
struct ChannelMargins {
  Channel channel = Channel::kPitchGimbal;
  LoopMargins margins;
};
SLOSH_DECL std::vector<ChannelMargins> channel_margins(const StateSpace& loop_at_actuators,
                                                       const MarginOptions& options = {});

/// The symmetric multi-loop disk margin of the loop broken at several channels at once
/// (Seiler, Packard and Gahinet, "An introduction to disk margins", IEEE Control Systems 40(5),
/// 2020, section "Multiloop disk margins"; skew 0): independent complex perturbations
/// f_i = (1 + delta_i / 2) / (1 - delta_i / 2), |delta_i| < alpha, at every broken input keep the
/// loop stable for alpha < alpha_max = 1 / max_omega mu(S - I / 2), S = (I + L)^-1 and mu the
/// structured singular value for diagonal complex delta. mu is bounded on the frequency grid:
/// above by min over positive diagonal D of sigma_max(D M D^-1) (exact for up to three
/// channels, Doyle 1982), below by rho(M U) maximized over diagonal unitary U; so
/// alpha_lower <= alpha_max <= alpha_upper at the grid's frequencies.
struct DiskMarginMimo {
  std::vector<Channel> channels;  ///< the broken channels
  bool defined = false;           ///< the nominal closed loop is stable
  std::string undefined_reason;
  double alpha_lower = 0.0;  ///< guaranteed margin (1 / the upper bound of mu)
  double alpha_upper = 0.0;  ///< 1 / the lower bound of mu: a perturbation of this size exists
  /// Where the upper bound of mu peaks (alpha_lower is read) [rad/s]: the grid's largest local
  /// maxima, each refined between its neighbours.
  double omega = std::numeric_limits<double>::quiet_NaN();
  /// Where the lower bound's destabilizing perturbation acts [rad/s] (worst_delta).
  double worst_omega = std::numeric_limits<double>::quiet_NaN();
  double gain_low = 1.0, gain_high = 1.0;  ///< simultaneous gain factors of alpha_lower
  double phase_deg = 0.0;                  ///< simultaneous phase change of alpha_lower [deg]
  /// The destabilizing perturbation of the lower bound: delta_i (|delta_i| = alpha_upper), one
  /// per broken channel: with it the loop has a pole at j worst_omega.
  std::vector<std::complex<double>> worst_delta;
};

/// The multi-loop disk margin of `loop_at_actuators` broken at `channels` (empty: every
/// channel the policy uses), on the grid of `options` (omega_min, omega_max, points).
/// @throws std::invalid_argument for a bad grid or channel list.
SLOSH_DECL DiskMarginMimo disk_margin_mimo(const StateSpace& loop_at_actuators,
                                           std::vector<Channel> channels = {},
                                           const MarginOptions& options = {});

/// A closed-loop pole of the spatial loop with what it belongs to.
struct SpatialPole {
  std::complex<double> value;  ///< [1/s]
  double frequency = 0.0;      ///< |lambda| [rad/s]
  double damping = 0.0;        ///< -Re lambda / |lambda|; 0 for lambda = 0
  /// "rigid pitch" (v_z, w_y, theta_y), "rigid yaw" (v_y, w_z, theta_z), "rigid roll" (w_x,
  /// theta_x), "axial" (v_x), "slosh n (pitch)" or "slosh n (yaw)" (element n's coordinates,
  /// 1-based; pitch when its pitch-plane coordinate psi_n / s_z_n has the larger share),
  /// "actuator" (a servo's angles, delta_p_gimbal and delta_y_gimbal), "integral" (a PID's z_y,
  /// z_z, z_x), or "other" (states of another augmented model): the group with the largest
  /// participation factor |v_ik w_ki|.
  std::string mode;
  double participation = 0.0;  ///< that group's share, in (0, 1]
};
/// The poles of a spatial closed loop (closed_loop_state_space()), labelled, sorted by
/// frequency.
SLOSH_DECL std::vector<SpatialPole> label_poles(const StateSpace& closed_loop);

}  // namespace slosh::spatial

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/spatial/impl/linear.ipp"
#endif
