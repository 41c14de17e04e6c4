// SPDX-License-Identifier: MIT
// What a policy offers a closed loop, u = policy(t, x): the policy concepts, what a policy
// reports about each sample (PolicySample) and the two helpers that read it. The library's
// policies themselves are in control/. Eigen only.
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/core/dual.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// A control policy: a small, copyable, const callable `policy(t, x)` returning the inputs to
/// apply at time t [s] in state x: physical inputs `Inputs` (gimbal angle delta [rad], pitching
/// moment M [N m]) for a slosh::Vehicle, or `TransformedInputs` (u1 = a_z, u2 = theta_ddot)
/// for the ideal transformed-input plant. Its call operator is a template over the state
/// expression (`const Eigen::MatrixBase<D>&`), so the same policy runs on double and on
/// automatic-differentiation scalars (the CVODE Newton Jacobian is taken through the closed
/// loop). It must not allocate for fixed-size states.
template <class P>
concept Policy = std::copy_constructible<P> &&
    requires(const P& p, double t, const Eigen::VectorXd& x) {
  p(t, x);
};

namespace detail {
using PolicyAD = Eigen::AutoDiffScalar<Eigen::VectorXd>;  ///< the dynamic-size AD scalar tried
using PolicyDual = Dual<8>;  ///< the fixed-size AD scalar tried (a two-mode vehicle's)
}  // namespace detail

/// A policy that supports automatic differentiation: its call operator also accepts states of
/// Eigen::AutoDiffScalar and of slosh::Dual (it is a template over the state expression), so the
/// Newton Jacobian of the closed loop can be taken through it. A policy written for double states
/// only (a lookup table, a std::function) is still a Policy, but not a DifferentiablePolicy.
template <class P>
concept DifferentiablePolicy = Policy<P> &&
    requires(const P& p, double t, const Eigen::Matrix<detail::PolicyAD, Eigen::Dynamic, 1>& x,
             const Eigen::Matrix<detail::PolicyDual, 8, 1>& xf) {
  requires std::convertible_to<decltype(p(t, x)), Inputs<detail::PolicyAD>> ||
      std::convertible_to<decltype(p(t, x)), TransformedInputs<detail::PolicyAD>>;
  requires std::convertible_to<decltype(p(t, xf)), Inputs<detail::PolicyDual>> ||
      std::convertible_to<decltype(p(t, xf)), TransformedInputs<detail::PolicyDual>>;
};

/// A policy that gives inputs in the scalar of the state for states of type X (an Eigen
/// expression): `Inputs<X::Scalar>` or `TransformedInputs<X::Scalar>`. The policy adapters
/// (Limited, ActuatorErrors, OnFrozenFuel, OnDepletingVehicle) constrain their call operators
/// with it, so that an adapter of a policy written for double states only (a plain lambda) is
/// not a DifferentiablePolicy either and the closed loop takes difference quotients.
template <class P, class X>
concept PolicyFor = requires(const P& p, double t, const X& x) {
  requires InputsIn<decltype(p(t, x)), typename X::Scalar>;
};

/// PolicyFor with physical inputs: `Inputs<X::Scalar>`.
template <class P, class X>
concept PhysicalPolicyFor = requires(const P& p, double t, const X& x) {
  { p(t, x) } -> std::convertible_to<Inputs<typename X::Scalar>>;
};

/// A policy whose output is the physical inputs of a slosh::Vehicle.
template <class P>
concept PhysicalPolicy = Policy<P> && requires(const P& p, double t, const Eigen::VectorXd& x) {
  { p(t, x) } -> std::convertible_to<Inputs<double>>;
};

/// What a policy reports for one output sample (not on the hot path). Three inputs, three
/// places along the actuation chain: `requested` (the controller) -> limits -> `command` (the
/// plant) -> servo/delay -> `actual` (the vehicle).
struct PolicySample {
  /// requested: what the controller asked for, before limits (from ExactInversion, delta is
  /// NaN when no real gimbal angle realizes the request) [rad, N m]
  Inputs<double> requested;
  /// command: what the plant received, after limits (saturation); equal to `requested` when
  /// no limit acted [rad, N m]
  Inputs<double> command;
  /// actual: what the vehicle felt, the plant's actual_inputs() at the sample (behind a
  /// rate-limited servo or a delay, the gimbal angle the vehicle actually has; equal to
  /// `command` for a bare vehicle); simulate() fills it, NaN when unknown (a trajectory made
  /// otherwise) [rad, N m]
  Inputs<double> actual{std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::quiet_NaN()};
  bool saturated = false;   ///< a limit changed the command at this sample
  bool infeasible = false;  ///< no real gimbal angle realizes the command at this sample
  Eigen::VectorXd extra;    ///< controller-specific columns, named by extra_names()
};

/// A policy that can describe its samples in more detail than its inputs (limits, feasibility,
/// controller columns such as V and V_dot).
template <class P>
concept ReportingPolicy = Policy<P> && requires(const P& p, double t, const Eigen::VectorXd& x) {
  { p.report(t, x) } -> std::convertible_to<PolicySample>;
  { p.extra_names() } -> std::convertible_to<std::vector<std::string>>;
};

/// The inputs the vehicle felt at a sample: `actual` when known, else `command`.
inline const Inputs<double>& felt_inputs(const PolicySample& s) {
  return std::isnan(s.actual.delta) ? s.command : s.actual;
}

/// Samples a policy: report() when it has one, else command = requested = policy(t, x).
template <Policy P>
PolicySample sample_policy(const P& policy, double t, const Eigen::VectorXd& x) {
  if constexpr (ReportingPolicy<P>) {
    return policy.report(t, x);
  } else {
    static_assert(PhysicalPolicy<P>, "a policy that does not return Inputs must provide report()");
    PolicySample s;
    s.command = policy(t, x);
    s.requested = s.command;
    return s;
  }
}

/// Whether a policy's samples say when a limit acted (PolicySample::saturated) and when no real
/// gimbal angle realized the command (PolicySample::infeasible). A ReportingPolicy does, unless
/// it declares `static constexpr bool kReportsLimits = false` (an adapter around a policy that
/// does not: ActuatorErrors, OnFrozenFuel, OnDepletingVehicle forward their policy's answer);
/// a plain callable does not: the saturation time of a lambda that clamps itself is "not
/// reported" (Trajectory::limits_reported, RunMetrics::saturated_s NaN), not 0.
template <class P>
[[nodiscard]] constexpr bool reports_limits() {
  if constexpr (requires { P::kReportsLimits; }) {
    return static_cast<bool>(P::kReportsLimits);
  } else {
    return ReportingPolicy<P>;
  }
}

/// Names of a policy's extra columns (empty unless it is a ReportingPolicy).
template <Policy P>
std::vector<std::string> policy_extra_names(const P& policy) {
  if constexpr (ReportingPolicy<P>) {
    return policy.extra_names();
  } else {
    (void)policy;
    return {};
  }
}

}  // namespace slosh
