// SPDX-License-Identifier: MIT
// A spatial vehicle behind a rate-limited two-axis gimbal servo: the gimbal angles become states
// of the plant (the 3-D form of slosh::RateLimitedGimbal).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// A two-axis gimbal servo with a rate limit in front of the plant `Inner` (a Vehicle, a
/// DepletingVehicle or a plant wrapping one). The plant's state is the inner plant's followed
/// by the actual gimbal angles (delta_p_g, delta_y_g) [rad] (columns `delta_p_gimbal`,
/// `delta_y_gimbal`); the policy's (delta_p, delta_y) are the servo's commands. Each axis is
/// first order with time constant tau and its rate is clamped:
///   delta_i_g' = clamp((delta_i_cmd - delta_i_g) / tau, -rate_max, +rate_max),  i = p, y,
/// and the inner plant feels (delta_p_g, delta_y_g, M) (the moment is not delayed). The servo
/// stores no energy: energy and power are the inner plant's at the felt inputs. A run's outputs
/// (spatial::simulate) are the felt inputs, then the commands `delta_p_cmd`, `delta_y_cmd`.
/// The angles move per axis: a command inside the gimbal cone can be reached along a path that
/// leaves it briefly (limit the commands, e.g. with Actuated's ActuatorLimits; the servo limits
/// only the rate).
template <class Inner>
class RateLimitedGimbal : public WrappedPlant<Inner> {
 public:
  /// @param rate_max gimbal rate limit of each axis [rad/s], > 0 (infinity: a first-order servo
  /// without limit); @param tau servo time constant [s], > 0.
  RateLimitedGimbal(const Inner& inner, double rate_max, double tau = 0.05)
      : WrappedPlant<Inner>(inner), rate_max_(rate_max), tau_(tau) {
    if (!(rate_max > 0.0))
      throw_invalid("spatial::RateLimitedGimbal.rate_max", rate_max,
                    "must be > 0 rad/s (infinity: no rate limit)");
    if (!(tau > 0.0 && std::isfinite(tau)))
      throw_invalid("spatial::RateLimitedGimbal.tau", tau, "must be finite and > 0 s");
  }
  RateLimitedGimbal(const Inner&&, double, double = 0.05) = delete;  ///< keeps a pointer

  double rate_max() const { return rate_max_; }
  double tau() const { return tau_; }
  Eigen::Index state_size() const { return n_ + 2; }
  /// Index of delta_p_g (delta_y_g follows): the inner plant's state size.
  Eigen::Index gimbal_index() const { return n_; }
  std::vector<std::string> state_names() const {
    std::vector<std::string> names = vehicle_->state_names();
    names.emplace_back("delta_p_gimbal");
    names.emplace_back("delta_y_gimbal");
    return names;
  }
  /// The extra output columns of a run: the commanded angles.
  std::vector<std::string> command_names() const { return {"delta_p_cmd", "delta_y_cmd"}; }

  /// Throws std::invalid_argument naming `what` unless x is a state of the inner plant followed
  /// by two gimbal angles in [-pi/2, pi/2].
  template <class DX>
  void check_state(const Eigen::MatrixBase<DX>& x, std::string_view what) const {
    const std::string w(what);
    if (x.size() != state_size())
      throw_invalid(w + ".size()", static_cast<double>(x.size()),
                    "must equal " + std::to_string(state_size()) +
                        " (the inner plant's state, then delta_p_gimbal and delta_y_gimbal)");
    vehicle_->check_state(x.head(n_), what);
    for (int i = 0; i < 2; ++i) {
      const double a = detail::value_of(x(n_ + i));
      const std::string name = w + (i == 0 ? "[delta_p_gimbal]" : "[delta_y_gimbal]");
      require_finite(name, a);
      if (!(std::abs(a) <= std::numbers::pi / 2))
        throw_invalid(name, a, "must be in [-pi/2, pi/2] rad");
    }
  }

  /// The inputs the inner plant feels at x under the command u: the servo's angles (the last
  /// two states) and the commanded moment.
  template <class DX>
  Inputs<double> applied_inputs(const Eigen::MatrixBase<DX>& x, const Inputs<double>& u) const {
    Inputs<double> f;
    f.delta_p = x(n_);
    f.delta_y = x(n_ + 1);
    f.M = u.M;
    return f;
  }

  /// dE/dt [W]: the inner plant's power under the felt inputs.
  double power(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Inputs<double>& u) const {
    return detail::plant_power(*vehicle_, t, x.head(n_), applied_inputs(x, u));
  }
  /// The inner plant's rigid rows at (t, x): an acceleration law inverted through them commands
  /// the angles it needs (Actuated), which the servo then follows.
  template <class DX>
  RigidRows<typename DX::Scalar> rigid_rows(double t, const Eigen::MatrixBase<DX>& x) const {
    return detail::plant_rigid_rows(*vehicle_, t, x.head(n_));
  }

  /// The servo's rate of one axis.
  double rate(double command, double angle) const {
    const double r = (command - angle) / tau_;
    return r > rate_max_ ? rate_max_ : (r < -rate_max_ ? -rate_max_ : r);
  }

  /// The inner plant's derivative under the felt inputs at time t, then the clamped servo rates
  /// (allocation-free).
  template <class DX, class DXD>
  void derivative(double t, const Eigen::MatrixBase<DX>& x, const Inputs<double>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const {
    auto& xdot = const_cast<Eigen::MatrixBase<DXD>&>(xdot_out);
    auto head = xdot.head(n_);
    detail::plant_rhs(*vehicle_, t, x.head(n_), applied_inputs(x, u), head);
    xdot(n_) = rate(u.delta_p, x(n_));
    xdot(n_ + 1) = rate(u.delta_y, x(n_ + 1));
  }
  /// derivative() at t = 0, for an inner plant whose equations do not depend on time.
  template <class DX, class DXD>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<double>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const requires(!DepletingPlant<Inner>) {
    derivative(0.0, x, u, xdot_out);
  }

  /// The state with the servo at the angles (delta_p_0, delta_y_0) after the inner plant's
  /// state xv.
  Eigen::VectorXd initial_state(const Eigen::VectorXd& xv, double delta_p0 = 0.0,
                                double delta_y0 = 0.0) const {
    vehicle_->check_state(xv, "RateLimitedGimbal::initial_state.xv");
    Eigen::VectorXd x(state_size());
    x << xv, delta_p0, delta_y0;
    check_state(x, "RateLimitedGimbal::initial_state");
    return x;
  }

 private:
  using WrappedPlant<Inner>::vehicle_;
  using WrappedPlant<Inner>::n_;
  double rate_max_, tau_;
};

}  // namespace slosh::spatial
