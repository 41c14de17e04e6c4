// SPDX-License-Identifier: MIT
// Limited: a physical policy with its gimbal angle and moment clamped to the actuator limits.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/actuation.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// Clamps the gimbal angle of a physical policy to +-limits.delta_max [rad] and its moment to
/// +-limits.moment_max [N m]; reports the command, the applied inputs and the saturated
/// samples. Works on AD scalars when the wrapped policy does (a clamped input is a constant:
/// its derivative is zero). For a gimbal rate limit, fly it behind a RateLimitedGimbal.
template <PhysicalPolicy P>
class Limited {
 public:
  /// @throws std::invalid_argument for limits that validate() refuses.
  Limited(P policy, ActuatorLimits limits) : policy_(std::move(policy)), limits_(limits) {
    validate(limits_);
  }

  template <class D>
  requires PhysicalPolicyFor<P, Eigen::MatrixBase<D>> Inputs<typename D::Scalar>
  operator()(double t, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    const Inputs<S> u = policy_(t, x);
    return {clamp_symmetric<S>(u.delta, limits_.delta_max),
            clamp_symmetric<S>(u.M, limits_.moment_max)};
  }

  PolicySample report(double t, const Eigen::VectorXd& x) const {
    PolicySample s;
    s.requested = policy_(t, x);
    s.command = (*this)(t, x);
    s.saturated = s.command.delta != s.requested.delta || s.command.M != s.requested.M;
    return s;
  }
  std::vector<std::string> extra_names() const { return {}; }

  const P& policy() const { return policy_; }
  const ActuatorLimits& limits() const { return limits_; }

 private:
  P policy_;
  ActuatorLimits limits_;
};

}  // namespace slosh
