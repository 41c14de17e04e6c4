// SPDX-License-Identifier: MIT
// A vehicle behind a rate-limited gimbal: the gimbal angle becomes a state of the plant.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/plants/plant.hpp"
#include "slosh/models/vehicle.hpp"

namespace slosh {

/// A gimbal with a rate limit: the gimbal angle becomes a state. The plant's state is the
/// vehicle's followed by the actual gimbal angle delta_g [rad]; the policy's delta is the servo
/// command. The servo is first order with time constant tau and its rate is clamped:
///   delta_g_dot = clamp((delta_cmd - delta_g) / tau, -rate_max, +rate_max),
/// and the vehicle sees (delta_g, M). CSV files gain the column `gimbal_angle` after the
/// vehicle states; their `delta` column is then the command.
template <class V>
class RateLimitedGimbal {
 public:
  using ElementKind = typename V::ElementKind;
  static constexpr int kModes = V::kModes;
  static constexpr int kCoordinates = V::kCoordinates;
  using SpaceType = typename V::SpaceType;
  static constexpr int kStates = V::kStates == Eigen::Dynamic ? Eigen::Dynamic : V::kStates + 1;
  /// The plant's name in messages.
  static constexpr const char* kPlantName = "RateLimitedGimbal";
  /// The plant's per-evaluation workspace (the vehicle's, see Vehicle::compute()).
  template <class S>
  using Terms = VehicleTerms<S, V::kCoordinates>;

  /// @param rate_max gimbal rate limit [rad/s], > 0; @param tau servo time constant [s], > 0.
  RateLimitedGimbal(const V& vehicle, double rate_max, double tau = 0.05)
      : vehicle_(&vehicle), rate_max_(rate_max), tau_(tau) {
    require_positive("RateLimitedGimbal.rate_max", rate_max);
    require_positive("RateLimitedGimbal.tau", tau);
  }
  RateLimitedGimbal(const V&&, double,
                    double = 0.05) = delete;  ///< keeps a pointer: no temporaries

  /// Number of slosh coordinates.
  Eigen::Index mode_count() const { return vehicle_->mode_count(); }
  /// Former name of mode_count().
  [[deprecated("use mode_count()")]] Eigen::Index modes() const { return mode_count(); }
  Eigen::Index state_size() const { return vehicle_->state_size() + 1; }
  const V& vehicle() const { return *vehicle_; }
  /// The plant's inputs: the servo command (delta_cmd, M).
  template <class S>
  using Input = Inputs<S>;
  /// The vehicle's layout, then the extra state `gimbal_angle`.
  StateLayout<SpaceType> layout() const { return vehicle_->layout().with_extra({"gimbal_angle"}); }
  /// The vehicle's column names, then `gimbal_angle`.
  std::vector<std::string> state_names() const { return layout().names(); }
  /// The vehicle feels the servo's angle, the last state.
  GimbalPath gimbal_path() const {
    GimbalPath p;
    p.direct = 0.0;
    return p.add(vehicle_->state_size(), 1.0);
  }
  /// The inputs the vehicle feels at state x under the command: the actual gimbal angle (the
  /// last state) and the commanded moment.
  template <class DX, class S>
  Inputs<S> actual_inputs(const Eigen::MatrixBase<DX>& x, const Inputs<S>& cmd) const {
    return {S(x(vehicle_->state_size())), cmd.M};
  }
  double rate_max() const { return rate_max_; }

  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    if (x.size() != state_size()) {
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal 5 + 2N = " + std::to_string(state_size()) +
                        " (vehicle state + gimbal angle)");
    }
    vehicle_->check_state(x.head(vehicle_->state_size()), what);
    require_gimbal_angle(std::string(what) + "[gimbal_angle]", scalar_value(x(state_size() - 1)));
  }

  /// The vehicle's mechanical energy [J] (the servo stores none).
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    return vehicle_->energy(x.head(vehicle_->state_size()));
  }
  /// dE/dt [W]: the vehicle's power under the actual gimbal angle and M.
  template <class DX>
  typename DX::Scalar power(const Eigen::MatrixBase<DX>& x,
                            const Inputs<typename DX::Scalar>& cmd) const {
    const Eigen::Index n = vehicle_->state_size();
    return vehicle_->power(x.head(n), Inputs<typename DX::Scalar>{x(n), cmd.M});
  }

  /// State derivative: the vehicle's under (delta_g, M), then the clamped servo rate.
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& cmd,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    VehicleTerms<typename DX::Scalar, V::kCoordinates> terms;
    compute(x, terms);
    derivative(terms, x, cmd, xdot_out);
  }

  /// The vehicle's terms at the vehicle part of x (the plant's workspace).
  template <class DX, class S>
  void compute(const Eigen::MatrixBase<DX>& x, VehicleTerms<S, V::kCoordinates>& terms) const {
    vehicle_->compute(x.head(vehicle_->state_size()), terms);
  }

  /// derivative() from the terms of compute() at the same x.
  template <class DX, class S, class DXd>
  void derivative(const VehicleTerms<S, V::kCoordinates>& terms, const Eigen::MatrixBase<DX>& x,
                  const Inputs<S>& cmd, const Eigen::MatrixBase<DXd>& xdot_out) const {
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);
    const Eigen::Index n = vehicle_->state_size();
    const S dg = x(n);
    S rate = (cmd.delta - dg) / tau_;
    if (scalar_value(rate) > rate_max_) rate = S(rate_max_);
    if (scalar_value(rate) < -rate_max_) rate = S(-rate_max_);
    vehicle_->derivative(terms, x.head(n), Inputs<S>{dg, cmd.M}, xdot.head(n));
    xdot(n) = rate;
  }

 private:
  const V* vehicle_;
  double rate_max_, tau_;
};

static_assert(Plant<RateLimitedGimbal<Vehicle<MassSpringElement, 2>>>);

}  // namespace slosh
