// SPDX-License-Identifier: MIT
// What the spatial rooms (simulate, actuation, attitude laws, linear analysis) ask of a plant:
// the vehicle, the depleting vehicle, and the plants that wrap either of them (the PID's
// WithAttitudeIntegral, spatial/pid.hpp; the servo RateLimitedGimbal, spatial/gimbal.hpp).
#pragma once

#include <concepts>

#include <Eigen/Core>

#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// A spatial plant whose state carries the liquid masses of draining tanks (DepletingVehicle,
/// or a plant wrapping one): its runs end at the first burn-out, and its linear models are
/// frozen-time models in which those masses are parameters (spatial/linear.hpp).
template <class P>
concept DepletingPlant = requires(const P& p, Eigen::Index i) {
  { p.tank_count() } -> std::convertible_to<Eigen::Index>;
  { p.mass_index(i) } -> std::convertible_to<Eigen::Index>;
  { p.residual_mass(i) } -> std::convertible_to<double>;
};

/// What a plant that wraps another (`Inner`: a Vehicle, a DepletingVehicle or another wrapper)
/// and appends states of its own forwards to it: the elements, excursions and energy (the
/// appended states store none) and, over a depleting plant, its draining tanks. The base of
/// WithAttitudeIntegral and RateLimitedGimbal; it holds a pointer to the inner plant.
template <class Inner>
class WrappedPlant {
 public:
  using InnerPlant = Inner;
  using SpaceType = Spatial;

  /// The inner plant.
  const Inner& vehicle() const { return *vehicle_; }
  Eigen::Index element_count() const { return vehicle_->element_count(); }
  const Element& element(Eigen::Index k) const { return vehicle_->element(k); }
  double excursion(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k) const {
    return vehicle_->excursion(x.head(n_), k);
  }
  /// The inner plant's mechanical energy [J].
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return vehicle_->energy(x.head(n_));
  }

  /// Draining tanks of a depleting inner plant (their masses keep their indices).
  Eigen::Index tank_count() const requires DepletingPlant<Inner> { return vehicle_->tank_count(); }
  Eigen::Index mass_index(Eigen::Index i) const requires DepletingPlant<Inner> {
    return vehicle_->mass_index(i);
  }
  double residual_mass(Eigen::Index i) const requires DepletingPlant<Inner> {
    return vehicle_->residual_mass(i);
  }
  const auto& tanks() const requires DepletingPlant<Inner> { return vehicle_->tanks(); }

 protected:
  explicit WrappedPlant(const Inner& inner) : vehicle_(&inner), n_(inner.state_size()) {}

  const Inner* vehicle_;
  Eigen::Index n_;  ///< the inner plant's state size (the appended states follow)
};

namespace detail {

/// xdot = f(t, x, u) of any spatial plant: `derivative(t, x, u, xdot)` when the plant's
/// equations depend on time (a depleting vehicle, a plant wrapping one), else
/// `derivative(x, u, xdot)`.
template <class P, class X, class XD>
void plant_rhs(const P& p, double t, const X& x, const Inputs<double>& u, XD& xdot) {
  if constexpr (requires { p.derivative(t, x, u, xdot); }) {
    p.derivative(t, x, u, xdot);
  } else {
    p.derivative(x, u, xdot);
  }
}

/// dE/dt [W] of any spatial plant at (t, x) under the inputs u it is given.
template <class P>
double plant_power(const P& p, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                   const Inputs<double>& u) {
  if constexpr (requires { p.power(t, x, u); }) {
    return p.power(t, x, u);
  } else {
    return p.power(x, u);
  }
}

/// The rigid rows (slosh accelerations eliminated) of any spatial plant at (t, x): what the
/// actuator inversion and the attitude laws' tuning read.
template <class P, class DX>
RigidRows<typename DX::Scalar> plant_rigid_rows(const P& p, double t,
                                                const Eigen::MatrixBase<DX>& x) {
  if constexpr (requires { p.rigid_rows(t, x); }) {
    return p.rigid_rows(t, x);
  } else {
    return p.rigid_rows(x);
  }
}

/// The inputs the vehicle inside a plant feels at x when the plant is given u (a servo's
/// angles are states): `applied_inputs(x, u)` when the plant has it, else u.
template <class P, class DX>
Inputs<double> plant_applied_inputs(const P& p, const Eigen::MatrixBase<DX>& x,
                                    const Inputs<double>& u) {
  if constexpr (requires { p.applied_inputs(x, u); }) {
    return p.applied_inputs(x, u);
  } else {
    return u;
  }
}

}  // namespace detail
}  // namespace slosh::spatial
