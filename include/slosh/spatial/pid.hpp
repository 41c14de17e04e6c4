// SPDX-License-Identifier: MIT
// A per-axis PID attitude law of the spatial vehicle (the 3-D form of slosh::PidAttitude): pitch
// and yaw through the gimbal with integral action and back-calculation anti-windup, roll through
// the body moment. The integrals of the pointing error live in the plant WithAttitudeIntegral.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// Gains of one axis of the PID: command = -(kp e + ki z + kd w), z the integral of e. Units:
/// the axis's input (rad of gimbal, or N m of roll moment) per rad, per (rad s), per (rad/s).
struct PidAxisGains {
  double kp = 0.0;  ///< [input per rad]
  double ki = 0.0;  ///< [input per (rad s)]
  double kd = 0.0;  ///< [input per (rad/s)]
};

/// The law's arithmetic, shared by the policy (its output) and by the plant that integrates its
/// states. With e = attitude_error(q, q_ref) (body axes) and z = (z_y, z_z, z_x) [rad s]:
///   u_p = -(kp_p e_y + ki_p z_y + kd_p w_y),   u_y = -(kp_y e_z + ki_y z_z + kd_y w_z),
///   (delta_p, delta_y) = clamp_gimbal(u_p, u_y, gimbal_max, gimbal_max) (per axis and cone),
///   u_r = -(kp_r e_x + ki_r z_x + kd_r w_x),   M = (clamp(u_r, +-moment_max), 0, 0),
///   z_y' = e_y - (delta_p - u_p) / (ki_p T_t),   z_z' = e_z - (delta_y - u_y) / (ki_y T_t),
///   z_x' = e_x - (M_x - u_r) / (ki_r T_t)
/// (back-calculation anti-windup with tracking time T_t; T_t = +inf or ki = 0 on an axis: z' = e
/// there). The roll integral z_x is a state only when roll.ki != 0 (integral_count() = 3).
/// The integral is of the body-axis pointing error: a body-fixed disturbance (a thrust
/// misalignment, a lateral mass-centre offset, a roll torque) is removed whatever the roll.
struct SpatialPidLaw {
  PidAxisGains pitch, yaw;
  PidAxisGains roll;  ///< the roll moment's PID [N m per rad, per (rad s), per (rad/s)]
  double gimbal_max = std::numbers::pi / 2;                        ///< per axis and cone [rad]
  double moment_max = std::numeric_limits<double>::infinity();     ///< |M_x| bound [N m]
  double tracking_time = std::numeric_limits<double>::infinity();  ///< T_t [s], > 0
  Eigen::Vector4d q_ref = Eigen::Vector4d(1, 0, 0, 0);             ///< reference attitude

  /// Throws std::invalid_argument naming the field, value and rule.
  void validate() const {
    const std::array<std::pair<const char*, double>, 9> g = {{{"pitch.kp", pitch.kp},
                                                              {"pitch.ki", pitch.ki},
                                                              {"pitch.kd", pitch.kd},
                                                              {"yaw.kp", yaw.kp},
                                                              {"yaw.ki", yaw.ki},
                                                              {"yaw.kd", yaw.kd},
                                                              {"roll.kp", roll.kp},
                                                              {"roll.ki", roll.ki},
                                                              {"roll.kd", roll.kd}}};
    for (const auto& [name, value] : g)
      require_finite(std::string("spatial::SpatialPidLaw.") + name, value);
    if (!(gimbal_max > 0.0 && gimbal_max <= std::numbers::pi / 2))
      throw_invalid("spatial::SpatialPidLaw.gimbal_max", gimbal_max, "must be in (0, pi/2] rad");
    if (!(moment_max > 0.0))
      throw_invalid("spatial::SpatialPidLaw.moment_max", moment_max,
                    "must be > 0 N m (infinity: none)");
    if (!(tracking_time > 0.0))
      throw_invalid("spatial::SpatialPidLaw.tracking_time", tracking_time,
                    "must be > 0 s (infinity: no anti-windup)");
    for (int i = 0; i < 4; ++i)
      require_finite("spatial::SpatialPidLaw.q_ref[" + std::to_string(i) + "]", q_ref(i));
    if (!(q_ref.norm() > 0.0))
      throw_invalid("spatial::SpatialPidLaw.q_ref: norm", q_ref.norm(), "must be > 0");
  }

  /// The number of integral states: 2 (z_y, z_z), 3 with a roll integral (roll.ki != 0).
  Eigen::Index integral_count() const { return roll.ki != 0.0 ? 3 : 2; }

  /// What the law computes at (vehicle state part, integrals).
  struct Evaluation {
    Inputs<double> inputs;      ///< the limited inputs
    Eigen::Vector2d command;    ///< (u_p, u_y) before the gimbal limits
    double roll_command = 0.0;  ///< u_r before the moment limit [N m]
    /// (z_y', z_z', z_x') (z_x' = 0 without a roll integral).
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  };

  /// @param xv the vehicle's state (the quaternion at Spatial::kQ, w at Spatial::kW);
  /// @param z the integrals (z_y, z_z, z_x) (z_x ignored without a roll integral).
  template <class XV>
  Evaluation evaluate(const XV& xv, const Eigen::Vector3d& z) const {
    const Eigen::Vector3d e =
        attitude_error(Eigen::Vector4d(xv.template segment<4>(Spatial::kQ)), q_ref);
    const Eigen::Vector3d w = xv.template segment<3>(Spatial::kW);
    Evaluation r;
    r.command << -(pitch.kp * e(1) + pitch.ki * z(0) + pitch.kd * w(1)),
        -(yaw.kp * e(2) + yaw.ki * z(1) + yaw.kd * w(2));
    const auto [dp, dy] = clamp_gimbal(r.command(0), r.command(1), gimbal_max, gimbal_max);
    r.inputs.delta_p = dp;
    r.inputs.delta_y = dy;
    r.roll_command = roll.ki != 0.0 ? -(roll.kp * e(0) + roll.ki * z(2) + roll.kd * w(0))
                                    : -(roll.kp * e(0) + roll.kd * w(0));
    r.inputs.M(0) = std::clamp(r.roll_command, -moment_max, moment_max);
    const bool tracking = std::isfinite(tracking_time);
    r.rate(0) =
        e(1) -
        (tracking && pitch.ki != 0.0 ? (dp - r.command(0)) / (pitch.ki * tracking_time) : 0.0);
    r.rate(1) =
        e(2) - (tracking && yaw.ki != 0.0 ? (dy - r.command(1)) / (yaw.ki * tracking_time) : 0.0);
    if (roll.ki != 0.0)
      r.rate(2) =
          e(0) - (tracking ? (r.inputs.M(0) - r.roll_command) / (roll.ki * tracking_time) : 0.0);
    return r;
  }
};

/// The plant of a spatial PID law: the state of the plant `Inner` (a Vehicle, a
/// DepletingVehicle, or a plant wrapping one such as RateLimitedGimbal) followed by the
/// pointing-error integrals (z_y, z_z) [rad s] (columns `z_y`, `z_z`) and, with a roll integral
/// (SpatialPidLaw::roll.ki != 0), the twist's z_x (column `z_x`), z' =
/// SpatialPidLaw::evaluate().rate. The inputs go to the inner plant unchanged; the energy, power,
/// elements and excursions are its own (the integrals store no energy), so spatial::simulate()
/// flies it with its energy balance and bounds, and over a depleting vehicle it ends at burn-out.
/// Build it with PidAttitude::plant(); it holds a pointer to the inner plant.
template <class Inner>
class WithAttitudeIntegral : public WrappedPlant<Inner> {
 public:
  WithAttitudeIntegral(const Inner& inner, const SpatialPidLaw& law)
      : WrappedPlant<Inner>(inner), law_(law), m_(law.integral_count()) {
    law_.validate();
  }
  WithAttitudeIntegral(const Inner&&, const SpatialPidLaw&) = delete;  ///< no temporaries

  const SpatialPidLaw& law() const { return law_; }

  Eigen::Index state_size() const { return n_ + m_; }
  /// Index of z_y (z_z, then z_x with a roll integral, follow): the inner plant's state size.
  Eigen::Index integral_index() const { return n_; }
  /// The number of integral states (2, or 3 with a roll integral).
  Eigen::Index integral_count() const { return m_; }
  std::vector<std::string> state_names() const {
    std::vector<std::string> names = vehicle_->state_names();
    names.emplace_back("z_y");
    names.emplace_back("z_z");
    if (m_ == 3) names.emplace_back("z_x");
    return names;
  }

  /// Throws std::invalid_argument naming `what` unless x is a state of the inner plant
  /// (its check_state) followed by the finite integrals.
  template <class DX>
  void check_state(const Eigen::MatrixBase<DX>& x, std::string_view what) const {
    const std::string w(what);
    if (x.size() != state_size())
      throw_invalid(w + ".size()", static_cast<double>(x.size()),
                    "must equal " + std::to_string(state_size()) +
                        (m_ == 3 ? " (the inner plant's state, then z_y, z_z and z_x)"
                                 : " (the inner plant's state, then z_y and z_z)"));
    vehicle_->check_state(x.head(n_), what);
    require_finite(w + "[z_y]", x(n_));
    require_finite(w + "[z_z]", x(n_ + 1));
    if (m_ == 3) require_finite(w + "[z_x]", x(n_ + 2));
  }

  /// dE/dt [W] at (t, x) under u: the inner plant's.
  double power(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Inputs<double>& u) const {
    return detail::plant_power(*vehicle_, t, x.head(n_), u);
  }
  /// The inputs the vehicle feels: the inner plant's (u itself unless it is a servo).
  template <class DX>
  Inputs<double> applied_inputs(const Eigen::MatrixBase<DX>& x, const Inputs<double>& u) const {
    return detail::plant_applied_inputs(*vehicle_, x.head(n_), u);
  }
  /// The commanded angles' output columns of a servo inside (RateLimitedGimbal::command_names).
  std::vector<std::string> command_names() const requires requires(const Inner& p) {
    p.command_names();
  }
  { return vehicle_->command_names(); }
  /// The inner plant's rigid rows at (t, x) (for the actuator inversion and tuning).
  template <class DX>
  RigidRows<typename DX::Scalar> rigid_rows(double t, const Eigen::MatrixBase<DX>& x) const {
    return detail::plant_rigid_rows(*vehicle_, t, x.head(n_));
  }

  /// The integrals of a state (z_x = 0 without a roll integral).
  template <class DX>
  Eigen::Vector3d integrals(const Eigen::MatrixBase<DX>& x) const {
    return Eigen::Vector3d(x(n_), x(n_ + 1), m_ == 3 ? double(x(n_ + 2)) : 0.0);
  }

  /// The inner plant's derivative under u at time t, then z' (allocation-free).
  template <class DX, class DXD>
  void derivative(double t, const Eigen::MatrixBase<DX>& x, const Inputs<double>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const {
    auto& xdot = const_cast<Eigen::MatrixBase<DXD>&>(xdot_out);
    auto head = xdot.head(n_);
    detail::plant_rhs(*vehicle_, t, x.head(n_), u, head);
    const Eigen::Vector3d zd = law_.evaluate(x.head(n_), integrals(x)).rate;
    for (Eigen::Index k = 0; k < m_; ++k) xdot(n_ + k) = zd(k);
  }
  /// derivative() at t = 0, for an inner plant whose equations do not depend on time.
  template <class DX, class DXD>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<double>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const requires(!DepletingPlant<Inner>) {
    derivative(0.0, x, u, xdot_out);
  }

  /// The state with z = z0 after the inner plant's state xv (z0 = (z_y, z_z), or (z_y, z_z,
  /// z_x) with a roll integral).
  Eigen::VectorXd initial_state(const Eigen::VectorXd& xv,
                                const Eigen::VectorXd& z0 = Eigen::VectorXd()) const {
    vehicle_->check_state(xv, "WithAttitudeIntegral::initial_state.xv");
    if (z0.size() != 0 && z0.size() != m_)
      throw_invalid("WithAttitudeIntegral::initial_state: z0.size()",
                    static_cast<double>(z0.size()),
                    "must be 0 (all zero) or the integral count " + std::to_string(m_));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(state_size());
    x.head(n_) = xv;
    if (z0.size() != 0) x.tail(m_) = z0;
    check_state(x, "WithAttitudeIntegral::initial_state");
    return x;
  }

 private:
  using WrappedPlant<Inner>::vehicle_;
  using WrappedPlant<Inner>::n_;
  SpatialPidLaw law_;
  Eigen::Index m_;
};

/// The PID law as a policy on WithAttitudeIntegral's state (the vehicle's, then z).
class PidAttitude {
 public:
  /// What tuned() aims at: each rigid gimbal axis w' = b u closed by the PID has the
  /// characteristic polynomial (s^2 + 2 zeta omega s + omega^2)(s + integral_pole):
  ///   kd = (2 zeta omega + p) / b,  kp = (omega^2 + 2 zeta omega p) / b,  ki = omega^2 p / b.
  /// Roll: rate damping by default; a PD on the twist with roll_omega > 0; a PID placing
  /// (s^2 + 2 roll_zeta roll_omega s + roll_omega^2)(s + roll_integral_pole) with both > 0.
  struct Tuning {
    double omega = 0.3;          ///< pitch and yaw bandwidth [rad/s], > 0
    double zeta = 0.7;           ///< their damping ratio, >= 0
    double integral_pole = 0.1;  ///< p [rad/s], > 0 (the integral's pole)
    /// Roll with roll_omega = 0 (default): rate damping M_x = -kd w_x of closed-loop time
    /// constant roll_time [s], > 0 (the twist left free).
    double roll_time = 10.0;
    double roll_omega = 0.0;  ///< roll bandwidth [rad/s], >= 0 (0: rate damping only)
    double roll_zeta = 0.7;   ///< roll damping ratio, >= 0 (with roll_omega > 0)
    /// The roll integral's pole [rad/s], >= 0 (0: no roll integral; > 0 needs roll_omega > 0):
    /// the state z_x then removes a constant roll torque.
    double roll_integral_pole = 0.0;
    double gimbal_max = std::numbers::pi / 2;                        ///< (0, pi/2] [rad]
    double moment_max = std::numeric_limits<double>::infinity();     ///< |M_x| bound [N m]
    double tracking_time = std::numeric_limits<double>::infinity();  ///< anti-windup T_t [s]
  };

  explicit PidAttitude(const SpatialPidLaw& law, Eigen::Index vehicle_states)
      : law_(law), n_(vehicle_states) {
    law_.validate();
    if (vehicle_states < Spatial::kRigidStates)
      throw_invalid("spatial::PidAttitude: vehicle_states", static_cast<double>(vehicle_states),
                    "must be >= 10 (the rigid states)");
  }

  /// The gains of Tuning from the authorities at x (slosh accelerations eliminated), as
  /// PdAttitude::tuned. @throws std::invalid_argument naming the field.
  /// `vehicle` is any spatial plant (a Vehicle; a DepletingVehicle, read at time t; a plant
  /// wrapping one): the authorities are its rigid rows' at (t, x), and the law is tuned for a
  /// state of its size (plant() then appends z).
  template <class Plant>
  static PidAttitude tuned(const Plant& vehicle, const Eigen::VectorXd& x, const Tuning& g,
                           double t = 0.0) {
    require_positive("spatial::PidAttitude::Tuning.omega", g.omega);
    require_non_negative("spatial::PidAttitude::Tuning.zeta", g.zeta);
    require_positive("spatial::PidAttitude::Tuning.integral_pole", g.integral_pole);
    require_non_negative("spatial::PidAttitude::Tuning.roll_omega", g.roll_omega);
    require_non_negative("spatial::PidAttitude::Tuning.roll_zeta", g.roll_zeta);
    require_non_negative("spatial::PidAttitude::Tuning.roll_integral_pole", g.roll_integral_pole);
    if (g.roll_omega == 0.0)
      require_positive("spatial::PidAttitude::Tuning.roll_time", g.roll_time);
    if (g.roll_integral_pole > 0.0 && g.roll_omega == 0.0)
      throw_invalid("spatial::PidAttitude::Tuning.roll_integral_pole", g.roll_integral_pole,
                    "needs roll_omega > 0 (a roll integral on a free twist would wind up)");
    vehicle.check_state(x, "spatial::PidAttitude::tuned.x");
    const Authorities b = authorities(detail::plant_rigid_rows(vehicle, t, x));
    for (const auto& [axis, v] : {std::pair{"pitch", b.pitch}, {"yaw", b.yaw}, {"roll", b.roll}})
      if (!std::isfinite(v) || std::abs(v) < 1e-12)
        throw_invalid(std::string("spatial::PidAttitude::tuned: the ") + axis + " authority", v,
                      "must be nonzero: the input has no authority on that axis at x");
    const auto pid = [](double w, double z, double p, double bb) {
      return PidAxisGains{(w * w + 2.0 * z * w * p) / bb, w * w * p / bb, (2.0 * z * w + p) / bb};
    };
    SpatialPidLaw law;
    law.pitch = pid(g.omega, g.zeta, g.integral_pole, b.pitch);
    law.yaw = pid(g.omega, g.zeta, g.integral_pole, b.yaw);
    law.roll = g.roll_omega > 0.0 ? pid(g.roll_omega, g.roll_zeta, g.roll_integral_pole, b.roll)
                                  : PidAxisGains{0.0, 0.0, 1.0 / (b.roll * g.roll_time)};
    law.gimbal_max = g.gimbal_max;
    law.moment_max = g.moment_max;
    law.tracking_time = g.tracking_time;
    return PidAttitude(law, vehicle.state_size());
  }

  /// The inputs at x, the state of plant(): the vehicle's, then z.
  /// @throws std::invalid_argument for a state of another size (e.g. the bare vehicle's: fly
  ///         the law on plant(vehicle)).
  Inputs<double> operator()(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Index m = law_.integral_count();
    if (x.size() != n_ + m)
      throw_invalid("spatial::PidAttitude: x.size()", static_cast<double>(x.size()),
                    "must be " + std::to_string(n_ + m) +
                        (m == 3 ? " (the vehicle's state, then z_y, z_z and z_x: fly the law on "
                                  "plant(vehicle))"
                                : " (the vehicle's state, then z_y and z_z: fly the law on "
                                  "plant(vehicle))"));
    return law_.evaluate(x.head(n_), Eigen::Vector3d(x(n_), x(n_ + 1), m == 3 ? x(n_ + 2) : 0.0))
        .inputs;
  }

  /// The plant that integrates this law's states: `vehicle` (a plant of the size tuned for:
  /// a Vehicle, a DepletingVehicle or a plant wrapping one), then z.
  template <class Inner>
  WithAttitudeIntegral<Inner> plant(const Inner& vehicle) const {
    if (vehicle.state_size() != n_)
      throw_invalid("spatial::PidAttitude::plant: vehicle.state_size()",
                    static_cast<double>(vehicle.state_size()),
                    "must equal the law's " + std::to_string(n_));
    return WithAttitudeIntegral<Inner>(vehicle, law_);
  }
  template <class Inner>
  WithAttitudeIntegral<Inner> plant(const Inner&&) const = delete;  ///< it keeps a pointer

  const SpatialPidLaw& law() const { return law_; }

 private:
  SpatialPidLaw law_;
  Eigen::Index n_;
};

}  // namespace slosh::spatial
