// SPDX-License-Identifier: MIT
// The Plant concept: what ClosedLoop and simulate() integrate.
#pragma once

#include <concepts>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace slosh {

/// A plant: a state-space model that ClosedLoop and simulate() integrate under a policy. The
/// library's plants are Vehicle (the physical vehicle; inputs Inputs{delta, M}),
/// RateLimitedGimbal (a vehicle behind a rate-limited gimbal; one more state, the gimbal angle)
/// and CommandedAccelerationPlant (the body follows TransformedInputs{u1, u2} exactly).
///
/// Requirements: `ElementKind`, compile-time `kModes` and `kStates` (or Eigen::Dynamic);
/// `state_size()`, `mode_count()` (number of slosh coordinates), `state_names()` (one column name
/// per state), `check_state(x, what)` (throws std::invalid_argument naming the entry), and
/// `derivative(x, u, xdot)` templated on the state's scalar (checked where a policy is known,
/// by simulate()). Optionally `Terms<S>`, `compute(x, terms)` and `derivative(terms, x, u,
/// xdot)`: a per-evaluation workspace the closed loop shares with policies that accept it.
template <class P>
concept Plant = requires(const P& p, const Eigen::VectorXd& x) {
  typename P::ElementKind;
  { P::kModes } -> std::convertible_to<int>;
  { P::kStates } -> std::convertible_to<int>;
  { p.state_size() } -> std::convertible_to<Eigen::Index>;
  { p.mode_count() } -> std::convertible_to<Eigen::Index>;
  { p.state_names() } -> std::convertible_to<std::vector<std::string>>;
  p.check_state(x, std::string_view{});
};

}  // namespace slosh
