// SPDX-License-Identifier: MIT
// The commanded-acceleration plant: the body follows (u1, u2) exactly (the thesis's "ideal" mode).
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

namespace detail {
/// The axial acceleration of the exact inversion (invert_transformed) from the reduced rows,
/// without trigonometric functions: with s = sin(delta - phi) the required sine and
/// phi = atan2(S10, S00), cos(delta) = (S00 sqrt(1 - s^2) - S10 s) / hypot(S00, S10). Same
/// feasibility test as invert_transformed.
template <class S>
struct IdealAxial {
  S vx_dot{0};
  bool feasible = true;
};

template <class S, class R, class DX>
IdealAxial<S> ideal_axial(const R& red, double F, const Eigen::MatrixBase<DX>& x,
                          const TransformedInputs<S>& u) {
  using std::sqrt;
  const S vzd = u.u1 + x(Planar::kThetaDot) * x(Planar::kVx);
  const S alpha = red.c(0) - red.S(0, 1) * vzd - red.S(0, 2) * u.u2;
  const S beta = red.c(1) - red.S(1, 1) * vzd - red.S(1, 2) * u.u2;
  const S rho = red.S(1, 0) / red.S(0, 0);
  const S amplitude = F * sqrt(1.0 + rho * rho);
  const double amp = scalar_value(amplitude);
  IdealAxial<S> out;
  const S sine = amp > 0.0 ? S((rho * alpha - beta) / amplitude) : S(0);
  const double rs = scalar_value(sine);
  out.feasible = amp > 0.0 ? std::abs(rs) <= 1.0 : scalar_value(rho * alpha - beta) == 0.0;
  if (out.feasible) {
    const S hyp = sqrt(red.S(0, 0) * red.S(0, 0) + red.S(1, 0) * red.S(1, 0));
    // cos(asin(s)) = sqrt((1 - s)(1 + s)): accurate near |s| = 1, and 0 (not an infinite AD
    // derivative) where s rounds to exactly +-1.
    const S c2 = (1.0 - sine) * (1.0 + sine);
    const S root = scalar_value(c2) > 0.0 ? S(sqrt(c2)) : S(0);
    const S cos_delta = (red.S(0, 0) * root - red.S(1, 0) * sine) / hyp;
    out.vx_dot = (alpha + F * cos_delta) / red.S(0, 0);
  }
  return out;
}
}  // namespace detail

/// The thesis's way of simulating (sections 3.2, 4.2): the plant follows the transformed inputs
/// exactly, v_z_dot = u1 + theta_dot v_x and theta_ddot = u2, and the slosh coordinates respond
/// to that motion. The axial acceleration is the one the exact inversion gives when a real
/// gimbal angle exists, else the thesis's a_x = F/(m + m_f) (Eq. (3.20)). Never the default:
/// it ignores what the actuators can do. Use with CommandedAccelerationPolicy (or
/// simulate_commanded_acceleration()). Formerly IdealTransformedPlant.
template <class V>
class CommandedAccelerationPlant {
 public:
  using ElementKind = typename V::ElementKind;
  static constexpr int kModes = V::kModes;
  static constexpr int kCoordinates = V::kCoordinates;
  using SpaceType = typename V::SpaceType;
  static constexpr int kStates = V::kStates;
  /// The plant's per-evaluation workspace (the vehicle's, see Vehicle::compute()).
  template <class S>
  using Terms = VehicleTerms<S, V::kCoordinates>;

  explicit CommandedAccelerationPlant(const V& vehicle) : vehicle_(&vehicle) {}
  explicit CommandedAccelerationPlant(const V&&) = delete;  ///< keeps a pointer: no temporaries

  /// Number of slosh coordinates.
  Eigen::Index mode_count() const { return vehicle_->mode_count(); }
  /// Former name of mode_count().
  [[deprecated("use mode_count()")]] Eigen::Index modes() const { return mode_count(); }
  Eigen::Index state_size() const { return vehicle_->state_size(); }
  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    vehicle_->check_state(x, what);
  }
  const V& vehicle() const { return *vehicle_; }
  /// The plant's inputs: the transformed inputs (u1, u2) the body follows exactly.
  template <class S>
  using Input = TransformedInputs<S>;
  /// The vehicle's layout.
  StateLayout<SpaceType> layout() const { return vehicle_->layout(); }
  /// The vehicle's column names.
  std::vector<std::string> state_names() const { return vehicle_->state_names(); }
  /// The inputs the plant follows: the command itself (an ideal plant).
  template <class DX, class S>
  TransformedInputs<S> actual_inputs(const Eigen::MatrixBase<DX>& /*x*/,
                                     const TransformedInputs<S>& cmd) const {
    return cmd;
  }

  /// State derivative under the transformed inputs into `xdot` (which must not alias x).
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const TransformedInputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    VehicleTerms<typename DX::Scalar, V::kCoordinates> terms;
    vehicle_->compute(x, terms);
    derivative(terms, x, u, xdot_out);
  }

  /// The same from the vehicle's terms at x (one pass over the elements): v_x_dot of the exact
  /// inversion (or the thesis's a_x when no real gimbal angle exists), then the slosh response
  /// to that motion.
  template <class DX, class S, class DXd>
  void derivative(const VehicleTerms<S, V::kCoordinates>& terms, const Eigen::MatrixBase<DX>& x,
                  const TransformedInputs<S>& u, const Eigen::MatrixBase<DXd>& xdot_out) const {
    vehicle_->derivative_for_accelerations(terms, x, body_accelerations(terms, x, u), xdot_out);
  }

  /// The vehicle's mechanical energy [J].
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    return vehicle_->energy(x);
  }

  /// dE/dt [W] under the commanded motion: the power of the generalized forces that make the
  /// body follow it, tau = S r - c on the rigid rows (S r = c + tau, Vehicle::compute()), at the
  /// body's speeds, minus the dampers'. Real when a gimbal angle realizes the command, the
  /// fictitious actuator's otherwise: either way the balance E(t) - E(0) - int power dt
  /// measures the integration error.
  template <class DX>
  typename DX::Scalar power(const Eigen::MatrixBase<DX>& x,
                            const TransformedInputs<typename DX::Scalar>& u) const {
    VehicleTerms<typename DX::Scalar, V::kCoordinates> terms;
    vehicle_->compute(x, terms);
    return power(terms, x, u);
  }

  /// The same from the vehicle's terms at x (the closed loop's fused evaluation, which has
  /// them already).
  template <class DX, class S>
  S power(const VehicleTerms<S, V::kCoordinates>& terms, const Eigen::MatrixBase<DX>& x,
          const TransformedInputs<S>& u) const {
    const Eigen::Matrix<S, 3, 1> tau = terms.S * body_accelerations(terms, x, u) - terms.c;
    return vehicle_->power_of_forces(tau, x);
  }

  /// derivative(terms, x, u, xdot) and power(terms, x, u) with one evaluation of the body
  /// accelerations (the closed loop's fused right-hand side with the work integral); returns
  /// the power [W].
  template <class DX, class S, class DXd>
  S derivative_and_power(const VehicleTerms<S, V::kCoordinates>& terms,
                         const Eigen::MatrixBase<DX>& x, const TransformedInputs<S>& u,
                         const Eigen::MatrixBase<DXd>& xdot_out) const {
    const Eigen::Matrix<S, 3, 1> r = body_accelerations(terms, x, u);
    vehicle_->derivative_for_accelerations(terms, x, r, xdot_out);
    const Eigen::Matrix<S, 3, 1> tau = terms.S * r - terms.c;
    return vehicle_->power_of_forces(tau, x);
  }

  /// The same from x alone (one evaluation of the vehicle's terms).
  template <class DX, class DXd>
  typename DX::Scalar derivative_and_power(const Eigen::MatrixBase<DX>& x,
                                           const TransformedInputs<typename DX::Scalar>& u,
                                           const Eigen::MatrixBase<DXd>& xdot_out) const {
    VehicleTerms<typename DX::Scalar, V::kCoordinates> terms;
    vehicle_->compute(x, terms);
    return derivative_and_power(terms, x, u, xdot_out);
  }

  /// The body accelerations (v_x_dot, v_z_dot, theta_ddot) the plant follows: v_x_dot of the
  /// exact inversion (or the thesis's a_x when no real gimbal angle exists), the commanded rest.
  template <class DX, class S>
  Eigen::Matrix<S, 3, 1> body_accelerations(const VehicleTerms<S, V::kCoordinates>& terms,
                                            const Eigen::MatrixBase<DX>& x,
                                            const TransformedInputs<S>& u) const {
    const S w = x(Planar::kThetaDot);
    const auto a = detail::ideal_axial(terms, vehicle_->body().F, x, u);
    Eigen::Matrix<S, 3, 1> r;
    r << (a.feasible ? a.vx_dot : S(vehicle_->nominal_axial_acceleration() - w * x(Planar::kVz))),
        u.u1 + w * x(Planar::kVx), u.u2;
    return r;
  }

  /// The vehicle's terms at x (the plant's workspace: see Vehicle::compute()).
  template <class DX, class S>
  void compute(const Eigen::MatrixBase<DX>& x, VehicleTerms<S, V::kCoordinates>& terms) const {
    vehicle_->compute(x, terms);
  }

 private:
  const V* vehicle_;
};

static_assert(Plant<CommandedAccelerationPlant<Vehicle<MassSpringElement, 2>>>);

}  // namespace slosh
