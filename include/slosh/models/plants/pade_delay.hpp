// SPDX-License-Identifier: MIT
// A vehicle whose gimbal command arrives late: a Pade approximant of a pure time delay.
#pragma once

#include <cmath>
#include <complex>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/plants/plant.hpp"
#include "slosh/models/vehicle.hpp"

namespace slosh {

/// Coefficients of the (order, order) Pade approximant of exp(-s tau):
/// exp(-s tau) ~ sum_k (-1)^k c_k (s tau)^k / sum_k c_k (s tau)^k,
/// c_k = (2n - k)! n! / ((2n)! k! (n - k)!), k = 0..n (c_0 = 1).
inline std::vector<double> pade_coefficients(int order) {
  std::vector<double> c(static_cast<std::size_t>(order) + 1);
  c[0] = 1.0;
  for (int k = 1; k <= order; ++k)  // c_k / c_{k-1} = (n - k + 1) / (k (2n - k + 1))
    c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k) - 1] * (order - k + 1) /
                                     (static_cast<double>(k) * (2 * order - k + 1));
  return c;
}

/// A vehicle whose gimbal angle is the command delayed by tau, through the (order, order) Pade
/// approximant of exp(-s tau) (error below 2e-6 for omega tau <= 1.5 at order 4;
/// the moment M is applied at once). The plant's state is the vehicle's followed by the
/// approximant's `order` states (columns delay_1 ... delay_n); the vehicle sees
/// delta_applied = C z + D delta_cmd with z' = A z + B delta_cmd (controllable canonical
/// form of the approximant, time scaled by tau). For time delays in margin checks (a delay of
/// PM / omega_c makes a loop neutrally stable) and actuator latency studies.
template <class V>
class PadeDelay {
 public:
  using ElementKind = typename V::ElementKind;
  static constexpr int kModes = V::kModes;
  static constexpr int kCoordinates = V::kCoordinates;
  using SpaceType = typename V::SpaceType;
  static constexpr int kStates = Eigen::Dynamic;
  /// The plant's name in messages.
  static constexpr const char* kPlantName = "PadeDelay";

  /// @param tau delay [s], > 0; @param order Pade order, 1..8.
  PadeDelay(const V& vehicle, double tau, int order = 4)
      : vehicle_(&vehicle), tau_(tau), order_(order) {
    require_positive("PadeDelay.tau", tau);
    if (order < 1 || order > 8) throw_invalid("PadeDelay.order", order, "must be in 1..8");
    // Transfer function N(s)/D(s), monic in s after dividing by c_n tau^n:
    // D(s) = sum c_k tau^k s^k, N(s) = sum (-1)^k c_k tau^k s^k.
    const std::vector<double> c = pade_coefficients(order);
    const double cn = c.back() * std::pow(tau, order);
    den_.resize(order);  // a_k of s^n + a_{n-1} s^{n-1} + ... + a_0
    num_.resize(order);  // numerator minus D-term times the denominator, per power k < n
    const double sign_n = (order % 2 == 0) ? 1.0 : -1.0;
    d_ = sign_n;  // the direct term: N/D -> (-1)^n as s -> infinity
    for (int k = 0; k < order; ++k) {
      const double dk = c[static_cast<std::size_t>(k)] * std::pow(tau, k) / cn;
      const double nk = ((k % 2 == 0) ? 1.0 : -1.0) * dk;
      den_(k) = dk;
      num_(k) = nk - d_ * dk;
    }
  }
  PadeDelay(const V&&, double, int = 4) = delete;  ///< keeps a pointer: no temporaries

  Eigen::Index mode_count() const { return vehicle_->mode_count(); }
  Eigen::Index state_size() const { return vehicle_->state_size() + order_; }
  const V& vehicle() const { return *vehicle_; }
  double delay() const { return tau_; }
  int order() const { return order_; }
  /// The plant's inputs: the command (delta_cmd, M) before the delay.
  template <class S>
  using Input = Inputs<S>;
  /// The vehicle's layout, then the approximant's states delay_1 .. delay_n.
  StateLayout<SpaceType> layout() const {
    std::vector<std::string> extra;
    for (int k = 1; k <= order_; ++k) extra.push_back("delay_" + std::to_string(k));
    return vehicle_->layout().with_extra(extra);
  }
  std::vector<std::string> state_names() const { return layout().names(); }
  /// The vehicle feels the approximant's output C z + D delta_cmd (applied_angle()).
  GimbalPath gimbal_path() const {
    GimbalPath p;
    p.direct = d_;
    for (int k = 0; k < order_; ++k) p.add(vehicle_->state_size() + k, num_(k));
    return p;
  }
  /// The inputs the vehicle feels at state x under the command: the delayed gimbal angle
  /// (applied_angle) and the moment, which is not delayed.
  template <class DX, class S>
  Inputs<S> actual_inputs(const Eigen::MatrixBase<DX>& x, const Inputs<S>& cmd) const {
    return {applied_angle(x, cmd.delta), cmd.M};
  }

  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    if (x.size() != state_size()) {
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal " + std::to_string(state_size()) + " (the vehicle's 4 + 2N, then " +
                        std::to_string(order_) + " delay states)");
    }
    vehicle_->check_state(x.head(vehicle_->state_size()), what);
    for (Eigen::Index k = vehicle_->state_size(); k < x.size(); ++k)
      require_finite(
          std::string(what) + "[delay_" + std::to_string(k - vehicle_->state_size() + 1) + "]",
          scalar_value(x(k)));
  }

  /// The approximant's transfer function C (j omega I - A)^-1 B + D at omega [rad/s], from its
  /// realization (to compare with exp(-j omega tau)).
  std::complex<double> transfer(double omega) const {
    using C = std::complex<double>;
    const Eigen::Index n = order_;
    Eigen::MatrixXcd M = Eigen::MatrixXcd::Zero(n, n);
    for (Eigen::Index k = 0; k + 1 < n; ++k) M(k, k + 1) = -1.0;
    for (Eigen::Index k = 0; k < n; ++k) M(n - 1, k) = den_(k);
    M.diagonal().array() += C(0.0, omega);
    Eigen::VectorXcd b = Eigen::VectorXcd::Zero(n);
    b(n - 1) = 1.0;
    const Eigen::VectorXcd z = M.partialPivLu().solve(b);
    return num_.cast<C>().dot(z) + d_;
  }

  /// The gimbal angle the vehicle sees at state x under the command delta_cmd.
  template <class DX, class S>
  S applied_angle(const Eigen::MatrixBase<DX>& x, const S& delta_cmd) const {
    const Eigen::Index n = vehicle_->state_size();
    S y = d_ * delta_cmd;
    for (int k = 0; k < order_; ++k) y += num_(k) * x(n + k);
    return y;
  }

  /// The vehicle's mechanical energy [J] (the delay states store none).
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    return vehicle_->energy(x.head(vehicle_->state_size()));
  }
  /// dE/dt [W]: the vehicle's power under the delayed gimbal angle and M.
  template <class DX>
  typename DX::Scalar power(const Eigen::MatrixBase<DX>& x,
                            const Inputs<typename DX::Scalar>& cmd) const {
    return vehicle_->power(x.head(vehicle_->state_size()),
                           Inputs<typename DX::Scalar>{applied_angle(x, cmd.delta), cmd.M});
  }

  /// State derivative as a new vector (double states; what linearize() evaluates at x0).
  Eigen::VectorXd derivative(const Eigen::VectorXd& x, const Inputs<double>& cmd) const {
    Eigen::VectorXd xdot(state_size());
    derivative(x, cmd, xdot);
    return xdot;
  }

  /// State derivative: the vehicle's under (applied angle, M), then the approximant's.
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& cmd,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    using S = typename DX::Scalar;
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);
    const Eigen::Index n = vehicle_->state_size();
    vehicle_->derivative(x.head(n), Inputs<S>{applied_angle(x, cmd.delta), cmd.M}, xdot.head(n));
    // Controllable canonical form: z_k' = z_{k+1}, z_{n-1}' = -sum a_k z_k + u.
    S last = cmd.delta;
    for (int k = 0; k < order_; ++k) {
      last -= den_(k) * x(n + k);
      if (k + 1 < order_) xdot(n + k) = x(n + k + 1);
    }
    xdot(n + order_ - 1) = last;
  }

 private:
  const V* vehicle_;
  double tau_;
  int order_;
  Eigen::VectorXd den_, num_;
  double d_ = 1.0;
};

static_assert(Plant<PadeDelay<Vehicle<PendulumElement, 1>>>);

}  // namespace slosh
