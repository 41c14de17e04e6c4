// SPDX-License-Identifier: MIT
// The statistics of a CVODE integration: the counters CVODE keeps (CVodeGet*), read into the
// stepper-neutral IntegratorStats (ode/result.hpp).
#pragma once

#include "slosh/cvode/callbacks.hpp"
#include "slosh/cvode/sundials.hpp"
#include "slosh/ode/result.hpp"

namespace slosh::detail {

/// The counters CVODE keeps for `core` since its CVodeInit / CVodeReInit: steps, right-hand
/// side, Jacobian and root function evaluations, linear solver setups, error test and
/// nonlinear failures, quadrature evaluations, the last step and order, CVODE's internal time
/// and the warnings captured. The stepper adds what it keeps itself (root events, wall time,
/// Jacobian source).
/// @param core  The shared state of an initialized integrator.
/// @param t     The integrator's current time [s] (reported if a query fails).
/// @throws IntegrationError when a query fails.
inline IntegratorStats cvode_counters(const CvodeCoreBase& core, double t) {
  void* mem = core.mem.get();
  const auto check = [&](int flag, const char* call) { check_cvode(&core, flag, call, t); };
  IntegratorStats s;
  check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
  check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals");
  if (core.LS) {  // Newton iteration: linear solver statistics
    check_cvls(&core, CVodeGetNumLinRhsEvals(mem, &s.lin_rhs_evals), "CVodeGetNumLinRhsEvals", t);
    check_cvls(&core, CVodeGetNumJacEvals(mem, &s.jac_evals), "CVodeGetNumJacEvals", t);
  }
  s.total_rhs_evals = s.rhs_evals + s.lin_rhs_evals;
  check(CVodeGetNumLinSolvSetups(mem, &s.lin_setups), "CVodeGetNumLinSolvSetups");
  check(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
  check(CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_convergence_failures),
        "CVodeGetNumNonlinSolvConvFails");
  if (core.num_roots > 0) check(CVodeGetNumGEvals(mem, &s.root_fn_evals), "CVodeGetNumGEvals");
  if (core.carried) {
    s.quadrature_evals = core.quad_evals;
  } else if (core.num_quad > 0) {
    check(CVodeGetQuadNumRhsEvals(mem, &s.quadrature_evals), "CVodeGetQuadNumRhsEvals");
  }
  if (core.stability_limit_detection) {
    check(CVodeGetNumStabLimOrderReds(mem, &s.stability_limit_order_reductions),
          "CVodeGetNumStabLimOrderReds");
  }
  check(CVodeGetLastStep(mem, &s.last_step), "CVodeGetLastStep");
  check(CVodeGetLastOrder(mem, &s.last_order), "CVodeGetLastOrder");
  check(CVodeGetCurrentTime(mem, &s.current_time), "CVodeGetCurrentTime");
  s.warnings = core.warnings;
  return s;
}

}  // namespace slosh::detail
