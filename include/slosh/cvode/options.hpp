// SPDX-License-Identifier: MIT
// The options of slosh::Cvode (CvodeOptions and its enumerations) and their validation. No
// SUNDIALS header: a driver that only names the options (or fills them from a file) does not
// need SUNDIALS to compile.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/ode/output_schedule.hpp"

namespace slosh {

/// Linear multistep method used by CVODE.
enum class CvodeMethod {
  Bdf,    ///< Backward differentiation formulas, orders 1..5 (stiff problems). Default.
  Adams,  ///< Adams-Moulton formulas, orders 1..12 (non-stiff problems).
};

/// Iteration solving the implicit corrector equation of each step.
enum class CvodeIteration {
  Newton,      ///< Newton iteration with the dense direct linear solver. Default.
  FixedPoint,  ///< Functional (fixed-point) iteration, no Jacobian: the classical partner of
               ///< Adams for non-stiff problems; converges only for h * |df/dx| small.
};

/// Source of the Jacobian used by the Newton iteration.
enum class CvodeJacobian {
  Auto,                ///< Analytic if the problem provides `jacobian()`, else DifferenceQuotient.
  Analytic,            ///< The problem's `jacobian()`; an error if the problem has none.
  DifferenceQuotient,  ///< CVODE's internal dense difference-quotient approximation.
};

/// Dense linear solver of the Newton iteration (ignored with FixedPoint).
enum class CvodeLinearSolver {
  EigenLu,        ///< Eigen's partial-pivoting LU behind a custom SUNLinearSolver; fixed-size
                  ///< (stack, unrolled) when the problem declares `static constexpr int
                  ///< kFixedSize` equal to its size(), e.g. ClosedLoop for fixed N. Default.
  SundialsDense,  ///< SUNDIALS' own SUNLinSol_Dense (LAPACK-style GETRF/GETRS in C).
};

/// The N_Vector implementation CVODE computes with.
enum class CvodeVector {
  /// slosh's own (cvode/nvector.hpp): inline C++ operations compiled with the program, with
  /// fixed-length loops for a problem of fixed size, CVODE's fused and vector-array
  /// operations, no allocation after set-up; a problem's quadratures (simulate()'s work
  /// integral) ride in the same vector behind the state, computed in the same right-hand side
  /// evaluation. The same arithmetic as NVECTOR_SERIAL on the state. Default.
  Slosh,
  /// SUNDIALS' NVECTOR_SERIAL, with quadratures integrated by CVODES (CVodeQuadInit), as in
  /// slosh 0.x: for comparison (benchmarks) and as a fallback.
  Serial,
};

/// Options of slosh::Cvode. An aggregate: use designated initializers, e.g.
/// `CvodeOptions{.rtol = 1e-6, .stop_time = 10.0}`. Every field is validated at construction;
/// a violation throws std::invalid_argument naming the field, its value and the rule.
/// "0 = default" fields leave CVODE's own default in place. `stop_time` has no default and
/// must always be set (e.g. to Preset::burn_time for a mission burn).
struct CvodeOptions {
  /// Integration method. Default Bdf.
  CvodeMethod method = CvodeMethod::Bdf;
  /// Corrector iteration. Default Newton (for either method).
  CvodeIteration iteration = CvodeIteration::Newton;
  /// Relative tolerance (dimensionless), finite and > 0. Default 1e-8.
  double rtol = 1e-8;
  /// Scalar absolute tolerance, in the units of each state component, finite and > 0.
  /// Ignored when atol_vector is set. Default 1e-10.
  double atol = 1e-10;
  /// Optional per-state absolute tolerances (length n, each finite and > 0). Default unset.
  std::optional<Eigen::VectorXd> atol_vector{};
  /// Maximum number of internal steps between two consecutive requested output times (this is
  /// CVODE's per-call limit, CVodeSetMaxNumSteps). With OutputEveryStep the only requested output
  /// time is stop_time, so it bounds the number of steps of the whole integrate() call.
  /// Must be > 0. Default 100000.
  long max_steps = 100000;
  /// Maximum method order: 0 = CVODE default (5 for Bdf, 12 for Adams); else 1..5 (Bdf) or
  /// 1..12 (Adams). Default 0.
  int max_order = 0;
  /// BDF stability-limit detection (CVodeSetStabLimDet): at orders 3..5 CVODE watches the
  /// Nordsieck history for the growth that marks a step limited by the BDF formula's stability
  /// on a lightly damped oscillatory mode rather than by accuracy, and lowers the order (the
  /// count: IntegratorStats::stability_limit_order_reductions). Bdf only. Default false: it
  /// saves steps where a lightly damped slosh mode is tracked loosely, but costs per step and
  /// error elsewhere (docs/benchmarks.md section 0.8 measures where it pays).
  bool stability_limit_detection = false;
  /// Initial step size [s]: 0 = estimated by CVODE; else finite and > 0. Default 0.
  double initial_step = 0.0;
  /// Maximum step size [s]: 0 = unlimited; else finite and > 0. Default 0.
  double max_step = 0.0;
  /// Final time [s], finite and > t0. CVODE never steps past it (CVodeSetStopTime).
  /// No default: NaN means "not set" and is refused by the validation, so every caller states
  /// the end of its integration (a mission's burn time is Preset::burn_time).
  double stop_time = std::numeric_limits<double>::quiet_NaN();
  /// Output schedule. Default: a uniform grid of 1000 intervals between t0 and stop_time.
  OutputSpec output = OutputGrid{.dt = 0.0, .count = 1000};
  /// Jacobian source for the Newton iteration (ignored with FixedPoint). Default Auto.
  CvodeJacobian jacobian = CvodeJacobian::Auto;
  /// Dense linear solver of the Newton iteration (ignored with FixedPoint). Default EigenLu;
  /// both factor the same matrix I - gamma J with partial pivoting (docs/benchmarks.md).
  CvodeLinearSolver linear_solver = CvodeLinearSolver::EigenLu;
  /// N_Vector implementation. Default Slosh (docs/benchmarks.md: its cost against Serial).
  CvodeVector vector = CvodeVector::Slosh;
  /// integrate(): stop at the first root event (true) or record it and continue (false).
  /// Default true.
  bool stop_at_root = true;
  /// Maximum Newton iterations per step attempt: 0 = CVODE default (3); else > 0.
  int max_nonlinear_iterations = 0;
  /// Maximum error test failures per step: 0 = CVODE default (7); else > 0.
  int max_error_test_failures = 0;
  /// Maximum nonlinear convergence failures per step: 0 = CVODE default (10); else > 0.
  int max_convergence_failures = 0;
};

namespace detail {

/// Validates everything in `o` that does not depend on the problem dimension or t0.
inline void validate_options_static(const CvodeOptions& o) {
  require_positive("rtol", o.rtol);
  if (!(o.atol > 0.0) || !std::isfinite(o.atol)) {
    throw_invalid("atol", o.atol,
                  "must be finite and > 0: CVODE's error weight 1/(rtol |x_i| + atol) needs it for "
                  "every state that is or passes through 0 (per-state values: atol_vector)");
  }
  if (o.max_steps <= 0) throw_invalid("max_steps", static_cast<double>(o.max_steps), "must be > 0");
  const int max_allowed_order = o.method == CvodeMethod::Bdf ? 5 : 12;
  if (o.max_order < 0 || o.max_order > max_allowed_order) {
    throw_invalid("max_order", o.max_order,
                  o.method == CvodeMethod::Bdf ? "must be 0 (default) or 1..5 for Bdf"
                                               : "must be 0 (default) or 1..12 for Adams");
  }
  if (o.stability_limit_detection && o.method != CvodeMethod::Bdf) {
    throw_invalid("stability_limit_detection", 1.0,
                  "applies to the Bdf method only (CVodeSetStabLimDet): set it false for Adams");
  }
  require_non_negative("initial_step", o.initial_step);
  require_non_negative("max_step", o.max_step);
  if (o.max_step > 0.0 && o.initial_step > o.max_step) {
    throw_invalid("initial_step", o.initial_step, "must be <= max_step when max_step is set");
  }
  if (std::isnan(o.stop_time)) {
    throw_invalid("stop_time", o.stop_time,
                  "must be set: there is no default end time (finite, > t0; a mission's burn "
                  "time is Preset::burn_time)");
  }
  require_finite("stop_time", o.stop_time);
  if (o.max_nonlinear_iterations < 0) {
    throw_invalid("max_nonlinear_iterations", o.max_nonlinear_iterations,
                  "must be >= 0 (0 = CVODE default)");
  }
  if (o.max_error_test_failures < 0) {
    throw_invalid("max_error_test_failures", o.max_error_test_failures,
                  "must be >= 0 (0 = CVODE default)");
  }
  if (o.max_convergence_failures < 0) {
    throw_invalid("max_convergence_failures", o.max_convergence_failures,
                  "must be >= 0 (0 = CVODE default)");
  }
  validate_output(o.output);
}

/// Validates the parts of `o` that depend on t0 and on the state dimension n.
inline void validate_options_at(const CvodeOptions& o, double t0, Eigen::Index n) {
  require_finite("t0", t0);
  if (!(o.stop_time > t0)) {
    throw_invalid("stop_time", o.stop_time,
                  "must be > t0 = " + detail::format_value(t0) + " (forward integration only)");
  }
  if (o.atol_vector) {
    const Eigen::VectorXd& a = *o.atol_vector;
    if (a.size() != n) {
      throw_invalid("atol_vector.size()", static_cast<double>(a.size()),
                    "must equal the state dimension " + std::to_string(n));
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(a[i] > 0.0) || !std::isfinite(a[i]))
        throw_invalid(indexed("atol_vector", i), a[i], "must be finite and > 0");
    }
  }
  validate_output_at(o.output, t0, o.stop_time);
}

/// Validates an initial state: right size, all finite.
inline void validate_state(const Eigen::Ref<const Eigen::VectorXd>& x0, Eigen::Index n) {
  if (x0.size() != n) {
    throw_invalid("x0.size()", static_cast<double>(x0.size()),
                  "must equal the state dimension " + std::to_string(n));
  }
  for (Eigen::Index i = 0; i < n; ++i) require_finite(indexed("x0", i), x0[i]);
}

}  // namespace detail

}  // namespace slosh
