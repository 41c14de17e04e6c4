// SPDX-License-Identifier: MIT
// The rigid vehicle: a vehicle whose slosh elements are frozen at rest (eta = 0) and move with
// the tank, for rigid-body baselines and the "without slosh" side of a comparison.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/plants/plant.hpp"
#include "slosh/models/vehicle.hpp"

namespace slosh {

/// The vehicle `V` with its fuel frozen: every slosh element held at eta = 0, eta_dot = 0, so
/// that its mass and inertia move rigidly with the tank (the constraint forces do no work).
/// State [v_x, v_z, theta, theta_dot]; the rigid rows of the vehicle's mass matrix (the fuel's
/// rigid block at rest plus the dry body) without the elimination of the slosh accelerations.
/// With the vehicle's Vehicle::derivative() this gives the same vehicle with and without
/// slosh, e.g. for stability margins (docs/control.md, section 8).
template <class V>
class FrozenFuel {
 public:
  using ElementKind = typename V::ElementKind;
  static constexpr int kModes = V::kModes;
  static constexpr int kCoordinates = V::kCoordinates;
  using SpaceType = typename V::SpaceType;
  static constexpr int kStates = 4;

  explicit FrozenFuel(const V& vehicle) : vehicle_(&vehicle) {}
  explicit FrozenFuel(const V&&) = delete;  ///< keeps a pointer: no temporaries

  /// No slosh coordinates.
  Eigen::Index mode_count() const { return 0; }
  Eigen::Index state_size() const { return 4; }
  const V& vehicle() const { return *vehicle_; }
  /// The plant's inputs: those of the vehicle.
  template <class S>
  using Input = Inputs<S>;
  /// The rigid states only (no slosh coordinates).
  StateLayout<SpaceType> layout() const {
    return StateLayout<SpaceType>(
        0, std::vector<std::string>(SpaceType::kRigidNames.begin(), SpaceType::kRigidNames.end()));
  }
  std::vector<std::string> state_names() const { return layout().names(); }
  /// The inputs the rigid vehicle feels: the command.
  template <class DX, class S>
  Inputs<S> actual_inputs(const Eigen::MatrixBase<DX>& /*x*/, const Inputs<S>& cmd) const {
    return cmd;
  }

  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    if (x.size() != 4) {
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal 4 (v_x, v_z, theta, theta_dot: the fuel is frozen)");
    }
    for (Eigen::Index i = 0; i < 4; ++i)
      require_finite(std::string(what) + "[" + std::to_string(i) + "]", scalar_value(x(i)));
  }

  /// The vehicle's state for the rigid state x: x, then every slosh coordinate and rate 0.
  template <class D>
  Eigen::Matrix<typename D::Scalar, Eigen::Dynamic, 1> vehicle_state(
      const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    Eigen::Matrix<S, Eigen::Dynamic, 1> full(vehicle_->state_size());
    // x(0) * 0 rather than S(0): a zero whose derivative vector has x's length (a dynamic AD
    // scalar cannot add derivative vectors of different lengths).
    const S zero = x(0) * 0.0;
    for (Eigen::Index i = 0; i < full.size(); ++i) full(i) = zero;
    full.head(SpaceType::kRigidStates) = x;
    return full;
  }

  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    using S = typename DX::Scalar;
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);
    const auto full = vehicle_state(x);
    VehicleTerms<S, V::kCoordinates> t;
    vehicle_->fuel().compute(full, t);  // the fuel's rigid block at rest: no folding
    Eigen::Matrix<S, 3, 3> M = t.A;
    Eigen::Matrix<S, 3, 1> c = t.b;
    const RigidBody& b = vehicle_->body();
    V::FuelType::add_fixed_point(b.m, b.I, -b.h1, S(x(Planar::kVx)), S(x(Planar::kVz)),
                                 S(x(Planar::kThetaDot)), M, c);
    const Eigen::Matrix<S, 3, 1> r = detail::solve_spd3(M, (c + vehicle_->input_forces(u)).eval());
    xdot(Planar::kVx) = r(0);
    xdot(Planar::kVz) = r(1);
    xdot(Planar::kTheta) = x(Planar::kThetaDot);
    xdot(Planar::kThetaDot) = r(2);
  }

  /// State derivative as a new vector (double states; what linearize() evaluates at x0).
  Eigen::VectorXd derivative(const Eigen::VectorXd& x, const Inputs<double>& u) const {
    Eigen::VectorXd xdot(4);
    derivative(x, u, xdot);
    return xdot;
  }

 private:
  const V* vehicle_;
};

/// A policy written for the vehicle's state, flown on FrozenFuel: it sees the rigid state with
/// every slosh coordinate 0 (template over the state when the policy is).
template <class V, class P>
class OnFrozenFuel {
 public:
  OnFrozenFuel(const FrozenFuel<V>& plant, const P& policy) : plant_(&plant), policy_(policy) {}

  /// Constrained to what the policy accepts (InputsIn the state's scalar): an adapter of a
  /// policy written for double states only is not differentiable either (ode/policy.hpp,
  /// PolicyFor).
  template <class D>
  requires InputsIn <
      std::invoke_result_t<const P&, double, Eigen::Matrix<typename D::Scalar, Eigen::Dynamic, 1>>,
  typename D::Scalar > auto operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return policy_(t, plant_->vehicle_state(x));
  }

 private:
  const FrozenFuel<V>* plant_;
  P policy_;
};

static_assert(Plant<FrozenFuel<Vehicle<MassSpringElement, 2>>>);

}  // namespace slosh
