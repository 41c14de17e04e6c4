// SPDX-License-Identifier: MIT
// PdAttitude: the classic thrust-vector-control baseline, a PD law on the pitch attitude.
#pragma once

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

namespace detail {

/// b = d(theta_ddot)/d(delta) of `plant` at state x and zero inputs (slosh accelerations
/// eliminated), by a central difference with h = 1e-6 rad (theta_ddot is smooth in delta: sin,
/// cos). @throws std::invalid_argument for a bad x or a plant with no pitch authority at x.
template <class Plant>
double pitch_authority(const Plant& plant, const Eigen::VectorXd& x, const std::string& who) {
  plant.check_state(x, who + ".x");
  const double h = 1e-6;
  Eigen::VectorXd up(x.size()), down(x.size());
  plant.derivative(x, Inputs<double>{h, 0.0}, up);
  plant.derivative(x, Inputs<double>{-h, 0.0}, down);
  const double b = (up(Planar::kThetaDot) - down(Planar::kThetaDot)) / (2.0 * h);
  if (!std::isfinite(b) || std::abs(b) < 1e-12) {
    std::ostringstream os;
    os << who << ": d(theta_ddot)/d(delta) = " << b
       << " 1/s^2 at the given state: the gimbal has no pitch authority there (a plant whose "
          "gimbal angle is a state, such as RateLimitedGimbal or PadeDelay: tune on its "
          "vehicle() and pass the gains)";
    throw std::invalid_argument(os.str());
  }
  return b;
}

/// The report of a gimbal law that clamps its angle: the clamped command, the unclamped
/// request (M = 0 for both) and whether the clamp acted.
inline PolicySample clamped_gimbal_sample(const Inputs<double>& command, double requested_delta) {
  PolicySample s;
  s.command = command;
  s.requested = Inputs<double>{requested_delta, 0.0};
  s.saturated = command.delta != requested_delta;
  return s;
}

}  // namespace detail

/// A PD attitude law through the gimbal, the classic TVC baseline:
///   delta = clamp(-(kp (theta - theta_ref) + kd theta_dot), -delta_max, +delta_max),  M = 0,
/// with kp [rad of gimbal per rad] and kd [rad per rad/s]. It knows nothing of the slosh modes
/// (that is the point of a baseline). Gimbal rate limits: fly it behind a RateLimitedGimbal.
/// Differentiable (the clamped angle is a constant for the AD Jacobian). tuned() picks the
/// gains for a closed-loop rigid-body bandwidth and damping ratio.
class PdAttitude {
 public:
  /// @param kp, kd gains (finite); @param delta_max gimbal limit [rad], (0, pi/2];
  /// @param theta_ref attitude reference [rad] (finite).
  /// @throws std::invalid_argument naming the field, the value and the rule.
  PdAttitude(double kp, double kd, double delta_max = std::numbers::pi / 2, double theta_ref = 0.0)
      : kp_(kp), kd_(kd), delta_max_(delta_max), theta_ref_(theta_ref) {
    require_finite("PdAttitude.kp", kp);
    require_finite("PdAttitude.kd", kd);
    require_finite("PdAttitude.theta_ref", theta_ref);
    if (!(delta_max > 0.0 && delta_max <= std::numbers::pi / 2))
      throw_invalid("PdAttitude.delta_max", delta_max, "must be in (0, pi/2] rad");
  }

  /// Gains that give the rigid pitch loop theta_ddot = b delta (b = d theta_ddot / d delta of
  /// `plant` at state x and zero inputs, slosh accelerations eliminated, by a central
  /// difference) the characteristic polynomial s^2 + 2 zeta omega s + omega^2:
  /// kp = omega^2 / b, kd = 2 zeta omega / b. The slosh modes are not in this model: check the
  /// loop with them (simulate, or the linear model).
  /// @param omega closed-loop bandwidth [rad/s], > 0; @param zeta damping ratio, >= 0.
  /// @throws std::invalid_argument for a bad argument or a plant with no pitch authority
  /// through delta at x (|b| tiny or not finite).
  template <class Plant>
  static PdAttitude tuned(const Plant& plant, const Eigen::VectorXd& x, double omega, double zeta,
                          double delta_max = std::numbers::pi / 2, double theta_ref = 0.0) {
    require_positive("PdAttitude::tuned.omega", omega);
    require_finite("PdAttitude::tuned.zeta", zeta);
    if (zeta < 0.0) throw_invalid("PdAttitude::tuned.zeta", zeta, "must be >= 0");
    const double b = detail::pitch_authority(plant, x, "PdAttitude::tuned");
    return PdAttitude(omega * omega / b, 2.0 * zeta * omega / b, delta_max, theta_ref);
  }

  template <class D>
  Inputs<typename D::Scalar> operator()(double /*t*/, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    return {clamp_symmetric<S>(command(x), delta_max_), S(0.0)};
  }

  /// command (clamped) and requested (unclamped) inputs; saturated when the clamp acted.
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    return detail::clamped_gimbal_sample((*this)(t, x), command(x));
  }
  std::vector<std::string> extra_names() const { return {}; }

  double kp() const { return kp_; }                ///< [rad/rad]
  double kd() const { return kd_; }                ///< [rad/(rad/s)]
  double delta_max() const { return delta_max_; }  ///< [rad]
  double theta_ref() const { return theta_ref_; }  ///< [rad]

 private:
  /// The unclamped gimbal command -(kp (theta - theta_ref) + kd theta_dot).
  template <class D>
  typename D::Scalar command(const Eigen::MatrixBase<D>& x) const {
    return -(kp_ * (x(Planar::kTheta) - theta_ref_) + kd_ * x(Planar::kThetaDot));
  }

  double kp_, kd_, delta_max_, theta_ref_;
};

static_assert(DifferentiablePolicy<PdAttitude>);

}  // namespace slosh
