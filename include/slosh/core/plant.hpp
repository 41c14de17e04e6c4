// SPDX-License-Identifier: MIT
// The Plant concept (what ClosedLoop, linearize() and simulate() take) and GimbalPath.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/state_layout.hpp"

namespace slosh {

/// How the gimbal angle the vehicle feels follows from a wrapping plant's state and the
/// command, delta_actual = direct delta_cmd + sum_k weight_k x(index_k) (the moment passes
/// unchanged): the vehicle itself (direct 1), a rate-limited servo (its last state), a delay
/// approximant (its output C z + D delta_cmd). A plant exposing `vehicle()` and
/// `gimbal_path()` can be driven by ExactInversion, which then computes the moment for the angle
/// the vehicle actually has. At most kMaxTerms state terms; no allocation.
struct GimbalPath {
  static constexpr int kMaxTerms = 8;
  double direct = 1.0;  ///< weight of the command
  int count = 0;        ///< number of state terms
  std::array<Eigen::Index, kMaxTerms> index{};
  std::array<double, kMaxTerms> weight{};

  /// Adds the state term weight x(index); throws std::invalid_argument beyond kMaxTerms.
  GimbalPath& add(Eigen::Index i, double w) {
    if (count >= kMaxTerms)
      throw std::invalid_argument("GimbalPath: at most " + std::to_string(kMaxTerms) +
                                  " state terms");
    index[static_cast<std::size_t>(count)] = i;
    weight[static_cast<std::size_t>(count)] = w;
    ++count;
    return *this;
  }
  /// True when the vehicle feels the command itself.
  bool is_direct() const { return count == 0 && direct == 1.0; }
  /// The largest state index it reads plus one (0 when none).
  Eigen::Index min_state_size() const {
    Eigen::Index n = 0;
    for (int k = 0; k < count; ++k) n = std::max(n, index[static_cast<std::size_t>(k)] + 1);
    return n;
  }
  /// The angle the vehicle feels at state x under the command delta_cmd.
  template <class DX, class S>
  S angle(const Eigen::MatrixBase<DX>& x, const S& delta_cmd) const {
    if (is_direct()) return delta_cmd;
    int k = 0;
    S y;
    if (direct != 0.0) {
      y = direct * delta_cmd;
    } else if (count > 0) {  // the first state term starts the sum (exact for a weight of 1)
      y = weight[0] == 1.0 ? S(x(index[0])) : S(weight[0] * x(index[0]));
      k = 1;
    } else {
      return S(delta_cmd * 0.0);
    }
    for (; k < count; ++k)
      y += weight[static_cast<std::size_t>(k)] * x(index[static_cast<std::size_t>(k)]);
    return y;
  }
};

/// A plant: a state-space model that ClosedLoop and simulate() integrate under a policy. The
/// library's plants are Vehicle (the physical vehicle; inputs Inputs{delta, M}),
/// RateLimitedGimbal (a vehicle behind a rate-limited gimbal; one more state, the gimbal angle)
/// and CommandedAccelerationPlant (the body follows TransformedInputs{u1, u2} exactly).
///
/// Requirements: its space `SpaceType` and input type `Input<S>` (Inputs{delta, M} or
/// TransformedInputs{u1, u2} in the plane), `ElementKind` (void for a vehicle of several
/// element kinds), compile-time `kModes` and `kStates` (or Eigen::Dynamic); `state_size()`,
/// `mode_count()` (number of slosh elements), `layout()` (the named StateLayout: rigid states,
/// slosh coordinates, rates, the plant's own extra states), `state_names()` (one column name
/// per state, layout().names()), `check_state(x, what)` (throws std::invalid_argument naming
/// the entry), `actual_inputs(x, u)` (the inputs the vehicle actually feels under the command u:
/// behind a rate-limited servo or a delay, the gimbal angle it has), and `derivative(x, u,
/// xdot)` templated on the state's scalar (checked where a policy is known, by simulate()).
/// Optionally `Terms<S>`, `compute(x, terms)` and `derivative(terms, x, u, xdot)`: a
/// per-evaluation workspace the closed loop shares with policies that accept it.
template <class P>
concept Plant = requires(const P& p, const Eigen::VectorXd& x,
                         const typename P::template Input<double>& u) {
  typename P::SpaceType;
  typename P::ElementKind;
  { P::kModes } -> std::convertible_to<int>;
  { P::kStates } -> std::convertible_to<int>;
  { p.state_size() } -> std::convertible_to<Eigen::Index>;
  { p.mode_count() } -> std::convertible_to<Eigen::Index>;
  { p.layout() } -> std::convertible_to<StateLayout<typename P::SpaceType>>;
  { p.state_names() } -> std::convertible_to<std::vector<std::string>>;
  { p.actual_inputs(x, u) } -> std::convertible_to<typename P::template Input<double>>;
  p.check_state(x, std::string_view{});
};

}  // namespace slosh
