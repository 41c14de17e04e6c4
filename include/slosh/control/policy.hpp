// SPDX-License-Identifier: MIT
// Policy objects: u = policy(t, x). The policy concepts and PolicySample are in
// slosh/ode/policy.hpp (included here); this header adds the policy "none", FixedInputs.
#pragma once

#include <Eigen/Core>

#include "slosh/ode/policy.hpp"

namespace slosh {

/// The policy "none": constant physical inputs (default delta = 0, M = 0).
struct FixedInputs {
  double delta = 0.0;  ///< gimbal angle [rad]
  double M = 0.0;      ///< pitching moment [N m]

  template <class Derived>
  Inputs<typename Derived::Scalar> operator()(double /*t*/,
                                              const Eigen::MatrixBase<Derived>& /*x*/) const {
    using S = typename Derived::Scalar;
    return {S(delta), S(M)};
  }
};

static_assert(DifferentiablePolicy<FixedInputs>);

}  // namespace slosh
