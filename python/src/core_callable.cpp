// SPDX-License-Identifier: MIT
// The compiled core (core.hpp) of a Python callable as the policy: the library's double-only
// policy path (CallablePolicy, CVODE's difference-quotient Jacobian; no automatic
// differentiation is compiled), for both vehicle kinds and the plants around them that fly a
// policy of the whole plant state (the servo, the delay, the depleting tank, the frozen fuel).
#include "core.hpp"
#include "slosh/control/callable_policy.hpp"

namespace slosh::python {

template <class V>
Trajectory simulate_callable(const V& vehicle, const PyPolicyFunction& f, const Eigen::VectorXd& x0,
                             const SimulationOptions& options, Interval& released) {
  return simulate_callable_on(vehicle, f, x0, options, released);
}

template <class P>
Trajectory simulate_callable_on(const P& vehicle, const PyPolicyFunction& f,
                                const Eigen::VectorXd& x0, const SimulationOptions& options,
                                Interval& released) {
  const CallablePolicy<PyPolicyFunction> policy(f);
  const GilRelease release;  // taken back by every call of the policy
  const ReleasedInterval stamp(released);
  // One closed loop for both (PyPolicyFunction always reports): a bare callable's own clamping,
  // if any, is not seen, so its saturated samples are "not reported", not "none" (also in the
  // partial trajectory of a failed or interrupted run).
  try {
    Trajectory tr = simulate(vehicle, policy, x0, options);
    tr.limits_reported = f.limits.has_value();
    return tr;
  } catch (const IntegrationFailure& e) {
    Trajectory partial = e.partial();
    partial.limits_reported = f.limits.has_value();
    throw IntegrationFailure(e, std::move(partial));
  }
}

#define SLOSH_PYTHON_CALLABLE_ON(P)                                                             \
  template Trajectory simulate_callable_on<P>(const P&, const PyPolicyFunction&,                \
                                              const Eigen::VectorXd&, const SimulationOptions&, \
                                              Interval&);
SLOSH_PYTHON_CALLABLE_ON(RateLimitedGimbal<MassSpringV>)
SLOSH_PYTHON_CALLABLE_ON(RateLimitedGimbal<PendulumV>)
SLOSH_PYTHON_CALLABLE_ON(PadeDelay<MassSpringV>)
SLOSH_PYTHON_CALLABLE_ON(PadeDelay<PendulumV>)
SLOSH_PYTHON_CALLABLE_ON(DepletingOf<MassSpringV>)
SLOSH_PYTHON_CALLABLE_ON(DepletingOf<PendulumV>)
SLOSH_PYTHON_CALLABLE_ON(FrozenFuel<MassSpringV>)
SLOSH_PYTHON_CALLABLE_ON(FrozenFuel<PendulumV>)
#undef SLOSH_PYTHON_CALLABLE_ON
template Trajectory simulate_callable<MassSpringV>(const MassSpringV&, const PyPolicyFunction&,
                                                   const Eigen::VectorXd&, const SimulationOptions&,
                                                   Interval&);
template Trajectory simulate_callable<PendulumV>(const PendulumV&, const PyPolicyFunction&,
                                                 const Eigen::VectorXd&, const SimulationOptions&,
                                                 Interval&);

}  // namespace slosh::python
