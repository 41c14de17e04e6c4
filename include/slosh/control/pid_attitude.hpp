// SPDX-License-Identifier: MIT
// PidAttitude: a PID attitude law through the gimbal, with back-calculation anti-windup; its
// integral state lives in the plant WithAttitudeIntegral.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/pd_attitude.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/plants/plant.hpp"

namespace slosh {

/// Gains of the PID attitude law (signs as the plant needs them: PidAttitude::tuned() returns
/// negative gains for a plant whose pitch authority d(theta_ddot)/d(delta) is negative).
struct PidGains {
  double kp = 0.0;  ///< proportional [rad of gimbal per rad]
  double ki = 0.0;  ///< integral [rad of gimbal per (rad s)]
  double kd = 0.0;  ///< derivative [rad of gimbal per (rad/s)]
};

/// The law's arithmetic, shared by the policy (its output) and by the plant that integrates its
/// state: with e = theta - theta_ref and z = integral of e [rad s],
///   u = -(kp e + ki z + kd theta_dot),   delta = clamp(u, -delta_max, +delta_max),
///   z_dot = e - (delta - u) / (ki T_t)   (back-calculation anti-windup, tracking time T_t;
///                                        T_t = +inf or ki = 0: z_dot = e, no anti-windup).
/// While the gimbal is within its limit delta = u and z_dot = e (a plain PID); in saturation
/// the second term pulls u back to the limit with time constant T_t instead of letting z grow
/// (Astrom and Hagglund, Advanced PID Control, ISA 2006, section 3.5).
struct PidLaw {
  PidGains gains;
  double delta_max = std::numbers::pi / 2;                         ///< gimbal limit [rad]
  double theta_ref = 0.0;                                          ///< attitude reference [rad]
  double tracking_time = std::numeric_limits<double>::infinity();  ///< T_t [s]

  template <class S>
  S command(const S& theta, const S& theta_dot, const S& z) const {
    return -(gains.kp * (theta - theta_ref) + gains.ki * z + gains.kd * theta_dot);
  }
  template <class S>
  S clamp(const S& u) const {
    return clamp_symmetric<S>(u, delta_max);
  }
  template <class S>
  S integral_rate(const S& theta, const S& theta_dot, const S& z) const {
    const S e = theta - theta_ref;
    if (gains.ki == 0.0 || std::isinf(tracking_time)) return e;
    const S u = command(theta, theta_dot, z);
    return e - (clamp(u) - u) / (gains.ki * tracking_time);
  }
};

/// The plant of a PID law: plant P's state followed by the attitude-error integral z [rad s]
/// (column `theta_integral`), z_dot = PidLaw::integral_rate(). The inputs go to P unchanged.
/// Build it with PidAttitude::plant(); P is any plant whose state starts with the vehicle's
/// (Vehicle, RateLimitedGimbal for a gimbal rate limit, FrozenFuel for the rigid vehicle).
template <Plant P>
class WithAttitudeIntegral {
 public:
  using ElementKind = typename P::ElementKind;
  static constexpr int kModes = P::kModes;
  static constexpr int kCoordinates = P::kCoordinates;
  using SpaceType = typename P::SpaceType;
  static constexpr int kStates = P::kStates == Eigen::Dynamic ? Eigen::Dynamic : P::kStates + 1;

  WithAttitudeIntegral(const P& inner, const PidLaw& law) : inner_(&inner), law_(law) {}
  WithAttitudeIntegral(const P&&, const PidLaw&) = delete;  ///< keeps a pointer: no temporaries

  Eigen::Index mode_count() const { return inner_->mode_count(); }
  Eigen::Index state_size() const { return inner_->state_size() + 1; }
  const P& inner() const { return *inner_; }
  const PidLaw& law() const { return law_; }
  /// The inner plant's inputs.
  template <class S>
  using Input = typename P::template Input<S>;
  /// The inner plant's layout, then `theta_integral`.
  StateLayout<SpaceType> layout() const { return inner_->layout().with_extra({"theta_integral"}); }
  /// The inner plant's column names, then `theta_integral`.
  std::vector<std::string> state_names() const { return layout().names(); }
  /// The inputs the vehicle feels: the inner plant's answer at its part of x.
  template <class DX, class S>
  Input<S> actual_inputs(const Eigen::MatrixBase<DX>& x, const Input<S>& cmd) const {
    return inner_->actual_inputs(x.head(inner_->state_size()), cmd);
  }

  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    if (x.size() != state_size()) {
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal " + std::to_string(state_size()) +
                        " (the inner plant's state, then theta_integral)");
    }
    inner_->check_state(x.head(inner_->state_size()), what);
    require_finite(std::string(what) + "[theta_integral]", scalar_value(x(state_size() - 1)));
  }

  /// The inner plant's energy [J] and power [W] (the integral stores none), when it has them.
  template <class DX, class Q = P>
  auto energy(const Eigen::MatrixBase<DX>& x) const
      -> decltype(std::declval<const Q&>().energy(x.head(1))) {
    return inner_->energy(x.head(inner_->state_size()));
  }
  template <class DX, class Q = P>
  auto power(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u) const
      -> decltype(std::declval<const Q&>().power(x.head(1), u)) {
    return inner_->power(x.head(inner_->state_size()), u);
  }

  /// State derivative: the inner plant's under the inputs, then z_dot.
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);
    const Eigen::Index n = inner_->state_size();
    inner_->derivative(x.head(n), u, xdot.head(n));
    xdot(n) = law_.integral_rate(x(Planar::kTheta), x(Planar::kThetaDot), x(n));
  }

  /// State derivative as a new vector (double states; what linearize() evaluates at x0).
  Eigen::VectorXd derivative(const Eigen::VectorXd& x, const Inputs<double>& u) const {
    Eigen::VectorXd xdot(state_size());
    derivative(x, u, xdot);
    return xdot;
  }

 private:
  const P* inner_;
  PidLaw law_;
};

/// A PID attitude law through the gimbal with an angle limit and back-calculation anti-windup
/// (PidLaw), M = 0. The integral is a state of the plant: fly the policy on plant() from
/// initial_state(). For a gimbal rate limit, let P be a RateLimitedGimbal. Like PdAttitude it
/// knows nothing of the slosh modes. Differentiable (a clamped angle is a constant for AD).
///
///   const auto pid = tuned_pid_attitude(vehicle, trim, 0.5, 0.7, 0.25, 0.1);
///   const auto plant = pid.plant();
///   simulate(plant, pid, pid.initial_state(x0), options);
template <Plant P>
class PidAttitude {
 public:
  /// @param plant the plant the law flies (kept by pointer: it must outlive the policy);
  /// @param gains finite; @param delta_max gimbal limit [rad], (0, pi/2];
  /// @param theta_ref attitude reference [rad]; @param tracking_time anti-windup T_t [s], > 0,
  /// +inf for none, NaN (the default) for sqrt(T_i T_d) with T_i = kp/ki, T_d = kd/kp (T_i when
  /// kd = 0; infinite when ki = 0).
  /// @throws std::invalid_argument naming the field, the value and the rule.
  PidAttitude(const P& plant, PidGains gains, double delta_max = std::numbers::pi / 2,
              double theta_ref = 0.0,
              double tracking_time = std::numeric_limits<double>::quiet_NaN())
      : plant_(&plant) {
    require_finite("PidAttitude.kp", gains.kp);
    require_finite("PidAttitude.ki", gains.ki);
    require_finite("PidAttitude.kd", gains.kd);
    require_finite("PidAttitude.theta_ref", theta_ref);
    if (!(delta_max > 0.0 && delta_max <= std::numbers::pi / 2))
      throw_invalid("PidAttitude.delta_max", delta_max, "must be in (0, pi/2] rad");
    if (std::isnan(tracking_time)) {
      tracking_time = default_tracking_time(gains);
    } else if (!(tracking_time > 0.0)) {
      throw_invalid("PidAttitude.tracking_time", tracking_time,
                    "must be > 0 s (+inf: no anti-windup; NaN: sqrt(T_i T_d))");
    }
    law_ = PidLaw{gains, delta_max, theta_ref, tracking_time};
  }
  PidAttitude(const P&&, PidGains, double = 0.0, double = 0.0,
              double = 0.0) = delete;  ///< keeps a pointer: no temporaries

  /// Gains that give the rigid pitch loop theta_ddot = b delta (b = d theta_ddot / d delta of
  /// `plant` at x and zero inputs, slosh accelerations eliminated, by a central difference)
  /// the characteristic polynomial (s + r omega)(s^2 + 2 zeta omega s + omega^2):
  /// kd = (2 zeta + r) omega / b, kp = (1 + 2 zeta r) omega^2 / b, ki = r omega^3 / b.
  /// @param omega bandwidth [rad/s], > 0; @param zeta damping ratio, >= 0; @param r integral
  /// pole over omega, > 0 (0.2-0.5 is usual: a slow integral). The slosh modes are not in this
  /// model: check the loop with them (loop_margins, simulate).
  static PidAttitude tuned(const P& plant, const Eigen::VectorXd& x, double omega, double zeta,
                           double r = 0.25, double delta_max = std::numbers::pi / 2,
                           double theta_ref = 0.0,
                           double tracking_time = std::numeric_limits<double>::quiet_NaN()) {
    require_positive("PidAttitude::tuned.omega", omega);
    require_finite("PidAttitude::tuned.zeta", zeta);
    if (zeta < 0.0) throw_invalid("PidAttitude::tuned.zeta", zeta, "must be >= 0");
    require_positive("PidAttitude::tuned.r", r);
    const double b = detail::pitch_authority(plant, x, "PidAttitude::tuned");
    const PidGains g{(1.0 + 2.0 * zeta * r) * omega * omega / b, r * omega * omega * omega / b,
                     (2.0 * zeta + r) * omega / b};
    return PidAttitude(plant, g, delta_max, theta_ref, tracking_time);
  }

  /// The plant to fly this policy on: the inner plant with the integral state appended.
  WithAttitudeIntegral<P> plant() const { return WithAttitudeIntegral<P>(*plant_, law_); }
  /// The inner plant's state x with the integral z0 [rad s] appended.
  Eigen::VectorXd initial_state(const Eigen::VectorXd& x, double z0 = 0.0) const {
    plant_->check_state(x, "PidAttitude::initial_state.x");
    require_finite("PidAttitude::initial_state.z0", z0);
    Eigen::VectorXd full(x.size() + 1);
    full << x, z0;
    return full;
  }

  /// @throws std::invalid_argument when x is not the state of plant() (size named).
  template <class D>
  Inputs<typename D::Scalar> operator()(double /*t*/, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    check_size(x.size());
    return {law_.clamp(command(x)), S(0.0)};
  }

  /// command (clamped) and requested (unclamped) inputs; saturated when the clamp acted.
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    return detail::clamped_gimbal_sample((*this)(t, x), command(x));
  }
  std::vector<std::string> extra_names() const { return {}; }

  const PidGains& gains() const { return law_.gains; }
  const PidLaw& law() const { return law_; }
  double delta_max() const { return law_.delta_max; }          ///< [rad]
  double theta_ref() const { return law_.theta_ref; }          ///< [rad]
  double tracking_time() const { return law_.tracking_time; }  ///< [s]

 private:
  static double default_tracking_time(const PidGains& g) {
    if (g.ki == 0.0) return std::numeric_limits<double>::infinity();
    const double ti = g.kp / g.ki, td = g.kp == 0.0 ? 0.0 : g.kd / g.kp;
    if (!(ti > 0.0) || td < 0.0) {
      throw std::invalid_argument(
          "PidAttitude.tracking_time: no default for kp = " + detail::format_value(g.kp) +
          ", ki = " + detail::format_value(g.ki) + ", kd = " + detail::format_value(g.kd) +
          " (T_i = kp/ki must be > 0 and T_d = kd/kp >= 0): give it");
    }
    return td > 0.0 ? std::sqrt(ti * td) : ti;
  }
  void check_size(Eigen::Index size) const {
    if (size != plant_->state_size() + 1) {
      throw_invalid("PidAttitude: state size", static_cast<double>(size),
                    "must equal " + std::to_string(plant_->state_size() + 1) +
                        " (the plant's state, then theta_integral: fly it on plant())");
    }
  }
  template <class D>
  typename D::Scalar command(const Eigen::MatrixBase<D>& x) const {
    return law_.command(x(Planar::kTheta), x(Planar::kThetaDot), x(x.size() - 1));
  }

  const P* plant_;
  PidLaw law_;
};

/// The static PidAttitude::tuned with the plant type P deduced.
template <Plant P>
PidAttitude<P> tuned_pid_attitude(const P& plant, const Eigen::VectorXd& x, double omega,
                                  double zeta, double r = 0.25,
                                  double delta_max = std::numbers::pi / 2, double theta_ref = 0.0,
                                  double tracking_time = std::numeric_limits<double>::quiet_NaN()) {
  return PidAttitude<P>::tuned(plant, x, omega, zeta, r, delta_max, theta_ref, tracking_time);
}
template <Plant P>
PidAttitude<P> tuned_pid_attitude(const P&&, const Eigen::VectorXd&, double, double, double = 0,
                                  double = 0, double = 0, double = 0) = delete;

static_assert(Plant<WithAttitudeIntegral<Vehicle<PendulumElement, 1>>>);

}  // namespace slosh
