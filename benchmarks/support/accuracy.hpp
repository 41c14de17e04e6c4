// SPDX-License-Identifier: MIT
// Accuracy at t = 660 s against a very tight reference run.
#pragma once

#include <Eigen/Core>

#include "support/cases.hpp"

namespace slosh::bench {

/// Tolerances of the reference runs: rtol 1e-12, atol 1e-14 (BDF, AD Jacobian).
inline constexpr double kReferenceRtol = 1e-12;
inline constexpr double kReferenceAtol = 1e-14;

/// Normwise relative error ||x - ref||_inf / ||ref||_inf. At 660 s every state of the three
/// cases except v_x has decayed to (near) zero, so this is in effect the relative error of v_x,
/// which integrates the axial acceleration over the whole burn.
inline double relative_error(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).lpNorm<Eigen::Infinity>() / ref.lpNorm<Eigen::Infinity>();
}

/// The library's reference state at 660 s for the case from its thesis initial state
/// (computed once, thread-safe).
const Eigen::VectorXd& reference_state(Case c);

/// The library's reference state at 660 s for the case from the initial state x0 (computed on
/// each call: about 60 ms for the two-mass case).
Eigen::VectorXd reference_state(Case c, const Eigen::VectorXd& x0);

}  // namespace slosh::bench
