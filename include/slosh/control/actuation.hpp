// SPDX-License-Identifier: MIT
// Actuator layer: exact inversion of (u1, u2) into (delta, M), limits, and the ideal mode.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/plants/commanded_acceleration.hpp"
#include "slosh/models/plants/pade_delay.hpp"
#include "slosh/models/plants/rate_limited_gimbal.hpp"
#include "slosh/models/vehicle.hpp"

namespace slosh {

/// Limits of the actuators. Validated by validate(); defaults impose nothing but the geometric
/// |delta| <= 90 deg.
struct ActuatorLimits {
  double delta_max = std::numbers::pi / 2;                      ///< |delta| bound [rad], (0, pi/2]
  double moment_max = std::numeric_limits<double>::infinity();  ///< |M| bound [N m], > 0
};

/// What to do when a command cannot be realized (no gimbal angle with the required sine, or
/// beyond a limit).
enum class OnLimit {
  kSaturate,  ///< apply the nearest realizable input and record it (default)
  kThrow,     ///< throw ActuatorLimitError naming the time, the command and the limit
};

/// Thrown by an actuator with OnLimit::kThrow.
class ActuatorLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline void validate(const ActuatorLimits& l) {
  require_positive("ActuatorLimits.delta_max", l.delta_max);
  if (l.delta_max > std::numbers::pi / 2)
    throw_invalid("ActuatorLimits.delta_max", l.delta_max, "must be <= pi/2");
  if (std::isnan(l.moment_max) || !(l.moment_max > 0.0))
    throw_invalid("ActuatorLimits.moment_max", l.moment_max, "must be > 0 (infinity: no limit)");
}

/// Exact inversion of the transformed inputs at one state.
template <class Scalar>
struct Inversion {
  Inputs<Scalar> inputs;    ///< (delta, M) that realize (u1, u2) exactly when feasible
  Scalar vx_dot{0};         ///< the axial acceleration v_x_dot that results [m/s^2]
  Scalar required_sine{0};  ///< sin(delta - phi) needed; |.| > 1 means infeasible
  bool feasible = true;     ///< a real gimbal angle exists
};

/// Gimbal angle and pitching moment that give the tank centre the transverse acceleration
/// u1 = a_z and the vehicle the pitch acceleration u2 exactly, for any state and parameters.
///
/// With the reduced rigid-body rows S r = tau(delta, M) + c (Vehicle::reduced_rigid_dynamics),
/// r = (v_x_dot, v_z_dot, theta_ddot), v_z_dot = u1 + theta_dot v_x and theta_ddot = u2, the
/// first two rows give F (sin delta - rho cos delta) = rho alpha - beta with rho = S10/S00,
/// so delta = atan(rho) + asin((rho alpha - beta) / (F sqrt(1 + rho^2))) (the root nearest
/// zero), v_x_dot follows from row 0 and M from row 2. This generalizes (3.30)-(3.31) and
/// (4.24)-(4.25), which take a_x = F/(m + m_f) (errata E6). When no real angle exists,
/// `feasible` is false and delta is the angle nearest to realizing u1.
///
/// `red` holds the reduced rows (members S and c: Vehicle::ReducedDynamics or the VehicleTerms
/// of Vehicle::compute() at x), so that one evaluation of the elements serves the inversion,
/// the limits and the state derivative.
template <class V, class R, class DX>
Inversion<typename DX::Scalar> invert_transformed(const V& vehicle, const R& red,
                                                  const Eigen::MatrixBase<DX>& x,
                                                  const TransformedInputs<typename DX::Scalar>& u) {
  using S = typename DX::Scalar;
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double F = vehicle.body().F, arm = vehicle.body().h1 + vehicle.body().h2;
  const S vzd = u.u1 + x(Planar::kThetaDot) * x(Planar::kVx);
  const S thdd = u.u2;
  const S alpha = red.c(0) - red.S(0, 1) * vzd - red.S(0, 2) * thdd;
  const S beta = red.c(1) - red.S(1, 1) * vzd - red.S(1, 2) * thdd;
  const S rho = red.S(1, 0) / red.S(0, 0);
  const S phi = atan2(red.S(1, 0), red.S(0, 0));  // = atan(rho), S00 > 0
  Inversion<S> out;
  const S amplitude = F * sqrt(1.0 + rho * rho);
  const double amp = scalar_value(amplitude);
  out.required_sine = amp > 0.0 ? S((rho * alpha - beta) / amplitude) : S(0);
  const double rs = scalar_value(out.required_sine);
  out.feasible = amp > 0.0 ? std::abs(rs) <= 1.0 : scalar_value(rho * alpha - beta) == 0.0;
  // Infeasible: the nearest angle, phi +- 90 deg, without asin(+-1) (whose derivative is
  // infinite and would put NaN into the AD Jacobian).
  const S delta = out.feasible ? S(phi + asin(out.required_sine))
                               : S(phi + std::copysign(std::numbers::pi / 2, rs));
  out.inputs.delta = delta;
  out.vx_dot = (alpha + F * cos(delta)) / red.S(0, 0);
  out.inputs.M = red.S(2, 0) * out.vx_dot + red.S(2, 1) * vzd + red.S(2, 2) * thdd - red.c(2) -
                 F * arm * sin(delta);
  return out;
}

/// invert_transformed() at state x (evaluates the vehicle's terms).
template <class V, class DX>
Inversion<typename DX::Scalar> invert_transformed(const V& vehicle, const Eigen::MatrixBase<DX>& x,
                                                  const TransformedInputs<typename DX::Scalar>& u) {
  return invert_transformed(vehicle, vehicle.reduced_rigid_dynamics(x), x, u);
}

/// Pitching moment that gives theta_ddot = u2 with the gimbal at `delta` (v_x_dot and v_z_dot
/// then follow from the first two reduced rows): used when the gimbal angle is saturated so
/// that attitude keeps priority.
/// `red`: the reduced rows at x, as for invert_transformed().
template <class V, class R, class S>
requires requires(const R& r) {
  r.S;
  r.c;
}
S moment_for_pitch(const V& vehicle, const R& red, const S& delta, const S& u2) {
  using std::cos;
  using std::sin;
  const double F = vehicle.body().F, arm = vehicle.body().h1 + vehicle.body().h2;
  Eigen::Matrix<S, 2, 2> A;
  A << red.S(0, 0), red.S(0, 1), red.S(1, 0), red.S(1, 1);
  Eigen::Matrix<S, 2, 1> b;
  b << F * cos(delta) + red.c(0) - red.S(0, 2) * u2, F * sin(delta) + red.c(1) - red.S(1, 2) * u2;
  const Eigen::Matrix<S, 2, 1> v = A.inverse() * b;  // 2x2 SPD block: closed-form inverse
  return red.S(2, 0) * v(0) + red.S(2, 1) * v(1) + red.S(2, 2) * u2 - red.c(2) -
         F * arm * sin(delta);
}

/// moment_for_pitch() at state x (evaluates the vehicle's terms).
template <class V, class DX>
typename DX::Scalar moment_for_pitch(const V& vehicle, const Eigen::MatrixBase<DX>& x,
                                     const typename DX::Scalar& delta,
                                     const typename DX::Scalar& u2) {
  return moment_for_pitch(vehicle, vehicle.reduced_rigid_dynamics(x), delta, u2);
}

/// Result of realizing a transformed command through limited actuators.
template <class Scalar>
struct Realization {
  Inversion<Scalar> exact;  ///< the unlimited inversion (the command)
  Inputs<Scalar> command;   ///< what the actuators deliver (after the limits)
  bool saturated = false;   ///< a limit (or infeasibility) changed the command
};

/// Exact inversion followed by the limits: the gimbal angle is clamped to +-delta_max (and to
/// the nearest realizable angle when infeasible); the moment is then recomputed so that the
/// pitch acceleration u2 is still met, and clamped to +-moment_max.
/// `red`: the reduced rows at x, as for invert_transformed().
template <class V, class R, class DX>
Realization<typename DX::Scalar> realize(const V& vehicle, const R& red,
                                         const Eigen::MatrixBase<DX>& x,
                                         const TransformedInputs<typename DX::Scalar>& u,
                                         const ActuatorLimits& limits) {
  using S = typename DX::Scalar;
  Realization<S> r;
  r.exact = invert_transformed(vehicle, red, x, u);
  r.command = r.exact.inputs;
  const double d = scalar_value(r.exact.inputs.delta);
  const bool delta_changed = !r.exact.feasible || std::abs(d) > limits.delta_max;
  r.command.delta = clamp_symmetric<S>(r.exact.inputs.delta, limits.delta_max);
  if (delta_changed) r.command.M = moment_for_pitch(vehicle, red, r.command.delta, u.u2);
  const double m = scalar_value(r.command.M);
  r.command.M = clamp_symmetric<S>(r.command.M, limits.moment_max);
  r.saturated = delta_changed || std::abs(m) > limits.moment_max;
  return r;
}

/// realize() at state x (evaluates the vehicle's terms).
template <class V, class DX>
Realization<typename DX::Scalar> realize(const V& vehicle, const Eigen::MatrixBase<DX>& x,
                                         const TransformedInputs<typename DX::Scalar>& u,
                                         const ActuatorLimits& limits) {
  return realize(vehicle, vehicle.reduced_rigid_dynamics(x), x, u, limits);
}

/// A transformed-input policy: callable tp(t, x) -> TransformedInputs (template over the state
/// expression). It may also provide `extra_names()` and `extra_values(t, x, xdot)` (e.g. V and
/// V_dot of a Lyapunov law), which the actuator wrappers report as trajectory columns.
template <class TP>
concept TransformedPolicy = std::copy_constructible<TP> &&
    requires(const TP& p, double t, const Eigen::VectorXd& x) {
  { p(t, x) } -> std::convertible_to<TransformedInputs<double>>;
};

template <class TP>
concept HasExtraColumns = requires(const TP& p, double t, const Eigen::VectorXd& x) {
  { p.extra_names() } -> std::convertible_to<std::vector<std::string>>;
  { p.extra_values(t, x, x) } -> std::convertible_to<Eigen::VectorXd>;
};

/// Extra trajectory columns of the actuator wrappers: u1, u2, sin_required, then the
/// transformed policy's own.
template <class TP>
std::vector<std::string> transformed_extra_names(const TP& policy) {
  std::vector<std::string> n{"u1", "u2", "sin_required"};
  if constexpr (HasExtraColumns<TP>) {
    for (auto& e : policy.extra_names()) n.push_back(e);
  }
  return n;
}

/// A physical policy for a slosh::Vehicle built from a transformed-input policy: exact
/// inversion plus limits (OnLimit::kSaturate records every saturated sample in the trajectory;
/// OnLimit::kThrow throws ActuatorLimitError naming the time, the command and the limit).
/// Extra columns: u1, u2 (commanded), sin_required (|.| > 1: no real angle), then the
/// transformed policy's own columns.
///
/// The plant it drives is fixed at construction: built from a Vehicle, it drives that vehicle
/// (states of the vehicle's size); built from any plant that exposes the vehicle and its gimbal
/// path (`vehicle()` and `gimbal_path()`: RateLimitedGimbal, PadeDelay), it drives the vehicle
/// behind that plant: its delta is then the command the plant receives, and the moment M is
/// computed for the angle the vehicle actually has (the servo's state, the delay's output), so
/// that theta_ddot = u2 still holds while the gimbal lags. A state of any other size is refused
/// (std::invalid_argument naming both sizes).
template <class V, TransformedPolicy TP>
class ExactInversion {
 public:
  /// Drives `vehicle` directly (held by pointer: it must outlive the policy).
  ExactInversion(const V& vehicle, TP policy, ActuatorLimits limits = {},
                 OnLimit on_limit = OnLimit::kSaturate)
      : vehicle_(&vehicle), policy_(std::move(policy)), limits_(limits), on_limit_(on_limit) {
    validate(limits_);
  }
  /// Drives the vehicle behind `plant` (RateLimitedGimbal<V>, PadeDelay<V> or any plant with
  /// `const V& vehicle()`, `gimbal_path()` and `state_size()`), held by pointer: it must
  /// outlive the policy.
  template <class P>
  requires(!std::is_same_v<P, V> &&
           requires(const P& p) {
             { p.vehicle() } -> std::same_as<const V&>;
             { p.gimbal_path() } -> std::same_as<GimbalPath>;
             { p.state_size() } -> std::convertible_to<Eigen::Index>;
           }) ExactInversion(const P& plant, TP policy, ActuatorLimits limits = {},
                             OnLimit on_limit = OnLimit::kSaturate)
      : ExactInversion(plant.vehicle(), std::move(policy), limits, on_limit) {
    path_ = plant.gimbal_path();
    state_size_ = plant.state_size();
    if constexpr (requires { P::kPlantName; }) plant_name_ = P::kPlantName;
  }

  /// Temporaries are not accepted: the policy keeps a pointer to the vehicle.
  ExactInversion(const V&&, TP, ActuatorLimits = {}, OnLimit = OnLimit::kSaturate) = delete;
  template <class P>
  requires(!std::is_same_v<P, V> && requires(const P& p) { p.gimbal_path(); })
      ExactInversion(const P&&, TP, ActuatorLimits = {}, OnLimit = OnLimit::kSaturate)
  = delete;

  /// True when built from a plant whose vehicle does not feel the command itself (a
  /// rate-limited gimbal, a delay).
  bool behind_gimbal() const { return !path_.is_direct(); }
  /// How the vehicle's gimbal angle follows from the plant state and the command.
  const GimbalPath& gimbal_path() const { return path_; }
  /// The vehicle whose model the actuator inverts (the controller's model of the plant).
  const V& vehicle() const { return *vehicle_; }
  /// Size of the states it accepts: the plant's (the vehicle's when built from the vehicle).
  Eigen::Index state_size() const { return state_size_ < 0 ? vehicle_->state_size() : state_size_; }

  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    if (x.size() != state_size()) throw_wrong_plant(x.size());
    VehicleTerms<typename D::Scalar, V::kCoordinates> terms;
    vehicle_->compute(x.head(vehicle_->state_size()), terms);
    return apply(t, x, terms);
  }

  /// The same from the vehicle's terms at x (Vehicle::compute() of the vehicle's part of x):
  /// the closed loop evaluates the elements once and shares them with the plant.
  template <class D>
  Inputs<typename D::Scalar> operator()(
      double t, const Eigen::MatrixBase<D>& x,
      const VehicleTerms<typename D::Scalar, V::kCoordinates>& terms) const {
    if (x.size() != state_size()) throw_wrong_plant(x.size());
    return apply(t, x, terms);
  }

  PolicySample report(double t, const Eigen::VectorXd& x) const {
    if (x.size() != state_size()) throw_wrong_plant(x.size());
    const TransformedInputs<double> u = policy_(t, x);
    VehicleTerms<double, V::kCoordinates> terms;
    vehicle_->compute(x.head(vehicle_->state_size()), terms);
    const auto r = realize_at(terms, x, u);
    PolicySample s;
    s.command = r.command;
    s.requested = r.exact.inputs;
    if (!r.exact.feasible) s.requested.delta = std::numeric_limits<double>::quiet_NaN();
    s.saturated = r.saturated;
    s.infeasible = !r.exact.feasible;
    Eigen::VectorXd own;
    if constexpr (HasExtraColumns<TP>) {
      const Eigen::Index n = vehicle_->state_size();
      const Eigen::VectorXd xv = x.head(n);
      Inputs<double> seen = r.command;
      seen.delta = path_.angle(x, r.command.delta);  // the angle the vehicle actually has
      const Eigen::VectorXd xdot = vehicle_->derivative(xv, seen);
      own = policy_.extra_values(t, xv, xdot);
    }
    s.extra.resize(3 + own.size());
    s.extra << u.u1, u.u2, r.exact.required_sine, own;
    return s;
  }

  std::vector<std::string> extra_names() const { return transformed_extra_names(policy_); }

  const TP& transformed_policy() const { return policy_; }
  const ActuatorLimits& limits() const { return limits_; }

 private:
  // The command at a state whose size has been checked.
  template <class D>
  Inputs<typename D::Scalar> apply(
      double t, const Eigen::MatrixBase<D>& x,
      const VehicleTerms<typename D::Scalar, V::kCoordinates>& terms) const {
    const auto r = realize_at(terms, x, policy_(t, x));
    if (on_limit_ == OnLimit::kThrow && r.saturated) throw_limit(t, r);
    return r.command;
  }

  // realize(); behind a plant whose vehicle does not feel the command itself (a servo, a delay)
  // the moment is recomputed for the angle the vehicle actually has, so that theta_ddot = u2
  // still holds.
  template <class D>
  Realization<typename D::Scalar> realize_at(
      const VehicleTerms<typename D::Scalar, V::kCoordinates>& terms, const Eigen::MatrixBase<D>& x,
      const TransformedInputs<typename D::Scalar>& u) const {
    using S = typename D::Scalar;
    auto r = realize(*vehicle_, terms, x, u, limits_);
    if (!path_.is_direct()) {
      r.command.M = clamp_symmetric<S>(
          moment_for_pitch(*vehicle_, terms, path_.angle(x, r.command.delta), u.u2),
          limits_.moment_max);
    }
    return r;
  }

  [[noreturn]] void throw_wrong_plant(Eigen::Index size) const {
    throw std::invalid_argument(
        "ExactInversion: state.size() = " + std::to_string(size) +
        ", but this policy was built for " +
        (behind_gimbal() ? std::string("a vehicle behind a ") + plant_name_ + " (state size " +
                               std::to_string(state_size()) + ")"
                         : "a vehicle (state size " + std::to_string(state_size()) + ")") +
        ": construct ExactInversion from the plant it drives (the Vehicle, the RateLimitedGimbal "
        "or the PadeDelay)");
  }

  template <class R>
  void throw_limit(double t, const R& r) const {
    std::ostringstream os;
    os.precision(10);
    os << "actuator limit at t = " << t << " s: commanded delta = "
       << (r.exact.feasible ? scalar_value(r.exact.inputs.delta)
                            : std::numeric_limits<double>::quiet_NaN())
       << " rad (required sine " << scalar_value(r.exact.required_sine)
       << "), M = " << scalar_value(r.exact.inputs.M)
       << " N m; limits delta_max = " << limits_.delta_max
       << " rad, moment_max = " << limits_.moment_max << " N m";
    throw ActuatorLimitError(os.str());
  }

  const V* vehicle_;
  TP policy_;
  ActuatorLimits limits_;
  OnLimit on_limit_;
  GimbalPath path_{};
  Eigen::Index state_size_ = -1;               // the plant's; -1: the vehicle's
  const char* plant_name_ = "wrapping plant";  // the plant's kPlantName, for messages
};

/// Built from a plant that wraps the vehicle (a RateLimitedGimbal, a PadeDelay), ExactInversion
/// inverts that vehicle: ExactInversion act(servo, law) is an ExactInversion<Vehicle, Law>.
template <class P>
concept WrapsVehicle = requires(const P& p) {
  p.vehicle();
  { p.gimbal_path() } -> std::same_as<GimbalPath>;
};
template <class P>
using wrapped_vehicle_t = std::remove_cvref_t<decltype(std::declval<const P&>().vehicle())>;
template <WrapsVehicle P, class TP>
ExactInversion(const P&, TP) -> ExactInversion<wrapped_vehicle_t<P>, TP>;
template <WrapsVehicle P, class TP>
ExactInversion(const P&, TP, ActuatorLimits) -> ExactInversion<wrapped_vehicle_t<P>, TP>;
template <WrapsVehicle P, class TP>
ExactInversion(const P&, TP, ActuatorLimits, OnLimit) -> ExactInversion<wrapped_vehicle_t<P>, TP>;

/// Former name of ExactInversion (deprecated; kept one minor version, CHANGELOG "Deprecated").
template <class V, TransformedPolicy TP>
using Actuated [[deprecated("use slosh::ExactInversion")]] = ExactInversion<V, TP>;

/// Policy wrapper for CommandedAccelerationPlant: passes the transformed inputs through and reports
/// the (delta, M) that would realize them. `infeasible` flags every sample where no real
/// gimbal angle exists; delta is then the nearest angle (+-90 deg about atan(rho)) and M is the
/// moment of (3.31)/(4.25) evaluated with the required (impossible) sine, as the thesis did.
/// Extra columns: u1, u2, sin_required, then the policy's own.
template <class V, TransformedPolicy TP>
class CommandedAccelerationPolicy {
 public:
  CommandedAccelerationPolicy(const V& vehicle, TP policy)
      : vehicle_(&vehicle), policy_(std::move(policy)) {}
  CommandedAccelerationPolicy(const V&&, TP) = delete;  ///< keeps a pointer: no temporaries

  template <class D>
  TransformedInputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return policy_(t, x);
  }

  PolicySample report(double t, const Eigen::VectorXd& x) const {
    const TransformedInputs<double> u = policy_(t, x);
    const auto inv = invert_transformed(*vehicle_, x, u);
    PolicySample s;
    s.command = inv.inputs;
    s.infeasible = !inv.feasible;
    if (!inv.feasible) {
      // (3.31) with sin(delta) replaced by the required value (no real angle has it; exact
      // when rho = S10/S00 = 0, as at every state with the slosh masses on the axis) and with
      // the axial acceleration the ideal plant integrates, F/(m + m_f) - theta_dot v_z (3.20).
      const auto& b = vehicle_->body();
      const double S20 = vehicle_->reduced_rigid_dynamics(x).S(2, 0);
      const double vx_dot =
          vehicle_->nominal_axial_acceleration() - x(Planar::kThetaDot) * x(Planar::kVz);
      s.command.M = inv.inputs.M + S20 * (vx_dot - inv.vx_dot) +
                    b.F * (b.h1 + b.h2) * (std::sin(inv.inputs.delta) - inv.required_sine);
    }
    s.requested = s.command;
    Eigen::VectorXd own;
    if constexpr (HasExtraColumns<TP>) {
      Eigen::VectorXd xdot(x.size());
      CommandedAccelerationPlant<V>(*vehicle_).derivative(x, u, xdot);
      own = policy_.extra_values(t, x, xdot);
    }
    s.extra.resize(3 + own.size());
    s.extra << u.u1, u.u2, inv.required_sine, own;
    return s;
  }

  std::vector<std::string> extra_names() const { return transformed_extra_names(policy_); }

 private:
  const V* vehicle_;
  TP policy_;
};

/// Former name of CommandedAccelerationPlant (models/plants/commanded_acceleration.hpp).
template <class V>
using IdealTransformedPlant [[deprecated("use CommandedAccelerationPlant")]] =
    CommandedAccelerationPlant<V>;
/// Former name of CommandedAccelerationPolicy (deprecated; kept one minor version, CHANGELOG
/// "Deprecated").
template <class V, TransformedPolicy TP>
using CommandedAcceleration [[deprecated("use slosh::CommandedAccelerationPolicy")]] =
    CommandedAccelerationPolicy<V, TP>;
/// Older former name of CommandedAccelerationPolicy.
template <class V, class TP>
using IdealMode [[deprecated("use CommandedAccelerationPolicy")]] =
    CommandedAccelerationPolicy<V, TP>;
/// Former name of RateLimitedGimbal (models/plants/rate_limited_gimbal.hpp).
template <class V>
using GimbalServo [[deprecated("use RateLimitedGimbal")]] = RateLimitedGimbal<V>;

}  // namespace slosh
