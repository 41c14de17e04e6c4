// SPDX-License-Identifier: MIT
// slosh::Cvode: the generic RAII, move-only stepper around the SUNDIALS 6.4 CVODE integrator
// (serial, dense), which models ScheduledStepper (ode/stepper.hpp); make_stepper() for
// CvodeOptions and simulate_collect(). Its options, linear solvers, callbacks and statistics are
// the other headers of slosh/cvode/.
#pragma once

#include <cmath>
#include <concepts>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/cvode/callbacks.hpp"
#include "slosh/cvode/linear_solvers.hpp"
#include "slosh/cvode/nvector.hpp"
#include "slosh/cvode/options.hpp"
#include "slosh/cvode/statistics.hpp"
#include "slosh/cvode/sundials.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/stepper.hpp"
#include "slosh/ode/stepper_support.hpp"

namespace slosh {

/// Result of Cvode::step_to() and Cvode::step().
struct CvodeStepResult {
  double t = 0.0;             ///< Time reached [s].
  bool root_found = false;    ///< True when a root event stopped the step (before t_out).
  bool stop_reached = false;  ///< True when t == stop_time.
};

/// RAII, move-only CVODE integrator for an OdeProblem P (serial N_Vector; Newton iteration
/// with a dense matrix and the dense direct linear solver, or fixed-point iteration).
///
/// Lifetime: the integrator keeps a pointer to `problem`; the problem must outlive the
/// integrator (and every integrator moved from it). Temporaries are rejected.
///
/// Owned resources: SUNContext, N_Vector, SUNMatrix, SUNLinearSolver (or SUNNonlinearSolver
/// for FixedPoint) and the CVODE memory, each in a std::unique_ptr with its SUNDIALS deleter,
/// freed in the right order. Each Cvode has its
/// own SUNContext, so distinct integrators may run on distinct threads.
///
/// Move: moving transfers all resources; the moved-from object is left empty: every member
/// function except destruction, assignment and valid() throws std::logic_error.
///
/// Failures: every SUNDIALS return flag is checked; failures throw slosh::IntegrationError.
/// After a failure, time(), state() and stats() describe the last accepted internal step, and
/// the integrator may be used again (e.g. after CV_TOO_MUCH_WORK) or reinit().
///
/// Stepping: the integrator offers step_to() (to a given time) and step() (one internal step);
/// the loop over an output schedule is the free function integrate_times()
/// (ode/integrate.hpp), of which integrate() is the shorthand. Cvode models
/// EventRecordingStepper (ode/stepper.hpp), so every driver over a stepper takes it.
template <OdeProblem P>
class Cvode {
 public:
  /// Sets up CVODE for `problem` from (t0, x0).
  /// @param problem  The problem; held by pointer, must outlive the integrator.
  /// @param t0       Initial time [s], finite and < options.stop_time.
  /// @param x0       Initial state, length problem.size(), all finite.
  /// @param options  Solver options; validated (std::invalid_argument naming the field).
  /// @throws std::invalid_argument on invalid input; IntegrationError if SUNDIALS setup fails.
  Cvode(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
        CvodeOptions options = {})
      : options_(std::move(options)) {
    setup(problem, t0, x0);
  }

  /// Temporaries are not accepted: the integrator would hold a dangling pointer.
  Cvode(P&& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
        CvodeOptions options = {}) = delete;

  Cvode(const Cvode&) = delete;             ///< Not copyable (owns SUNDIALS memory).
  Cvode& operator=(const Cvode&) = delete;  ///< Not copyable.
  /// Transfers all resources; `other` becomes empty (valid() == false).
  Cvode(Cvode&& other) noexcept = default;
  /// Frees this integrator's resources, then takes over `other`'s; `other` becomes empty.
  Cvode& operator=(Cvode&& other) noexcept = default;
  ~Cvode() = default;  ///< Frees CVODE memory, solver, matrix, vector, then context.

  /// False for a moved-from integrator.
  [[nodiscard]] bool valid() const noexcept { return core_ != nullptr; }

  /// Current time [s]: the last output, root or failure time.
  [[nodiscard]] double time() const {
    require_valid();
    return t_;
  }

  /// Initial time t0 [s] of the construction or of the last reinit(): the anchor of a
  /// uniform output grid.
  [[nodiscard]] double start_time() const {
    require_valid();
    return origin_;
  }

  /// Internal steps taken since construction / reinit() (CVodeGetNumSteps; cheaper than
  /// stats()).
  [[nodiscard]] long steps() const {
    require_valid();
    return num_steps();
  }

  /// Current state at time() (a view of the integrator's buffer, valid until the next call).
  [[nodiscard]] const Eigen::VectorXd& state() const {
    require_valid();
    return core_->x;
  }

  /// The problem's quadratures Q at time() (OdeProblemWithQuadratures; Q(t0) = 0), a view of
  /// the integrator's buffer valid until the next call; empty without quadratures.
  [[nodiscard]] const Eigen::VectorXd& quadratures() const {
    require_valid();
    return core_->q;
  }

  /// The (validated) options in use.
  [[nodiscard]] const CvodeOptions& options() const {
    require_valid();
    return options_;
  }

  /// Root events since construction / reinit().
  [[nodiscard]] const std::vector<RootEvent>& root_events() const {
    require_valid();
    return root_events_;
  }

  /// Advances to `t_out` (CV_NORMAL, interpolated) or to the first root event before it,
  /// whichever comes first. Ignores stop_at_root and the output schedule.
  /// @param t_out  Target time [s], time() <= t_out <= options().stop_time.
  /// @throws std::invalid_argument for a bad t_out; IntegrationError when CVODE fails.
  CvodeStepResult step_to(double t_out) {
    require_valid();
    detail::validate_step_target(t_out, t_, options_.stop_time);
    if (t_out == t_) return {t_, false, t_ == options_.stop_time};
    const detail::WallClock clock(wall_time_);
    return advance(t_out, CV_NORMAL);
  }

  /// Takes one internal step towards stop_time (CV_ONE_STEP), or stops at a root event inside
  /// it; the state is the exact internal state, not an interpolated one. Ignores stop_at_root
  /// and the output schedule; a call at stop_time does nothing.
  /// @throws IntegrationError when CVODE fails.
  CvodeStepResult step() {
    require_valid();
    if (t_ >= options_.stop_time) return {t_, false, true};
    const detail::WallClock clock(wall_time_);
    return advance(options_.stop_time, CV_ONE_STEP);
  }

  /// integrate_times(*this, options().output, observer): integrates from time() to stop_time
  /// over the options' output schedule, calling `observer(t, x)` at every sample (the current
  /// point first, then each output time, each root event); with stop_at_root it ends at the
  /// first root, and calling it again continues from there. See integrate_times().
  /// @param observer  Callable as observer(double t, const Eigen::VectorXd& x); exceptions it
  ///                  throws propagate unchanged.
  /// @returns the statistics at the end.
  /// @throws IntegrationError when CVODE fails.
  template <class Observer>
  requires std::invocable<Observer&, double, const Eigen::VectorXd&> IntegratorStats
  integrate(Observer&& observer) {
    require_valid();
    return integrate_times(*this, options_.output, observer);
  }

  /// Restarts the integration from (t0, x0) with the same problem and options
  /// (CVodeReInit). Statistics, root events and wall time are reset.
  /// @throws std::invalid_argument for invalid t0 / x0 (same rules as the constructor).
  void reinit(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
    require_valid();
    detail::validate_options_at(options_, t0, core_->n);
    detail::validate_state(x0, core_->n);
    Core& c = *core_;
    c.x = x0;
    c.clear_fault();
    c.quad_evals = 0;
    if (c.own_vector) load_vector();
    check(CVodeReInit(c.mem.get(), t0, c.y.get()), "CVodeReInit");
    if (c.num_quad > 0) {
      c.q.setZero();
      if (!c.carried) check(CVodeQuadReInit(c.mem.get(), c.yq.get()), "CVodeQuadReInit");
    }
    check(CVodeSetStopTime(core_->mem.get(), options_.stop_time), "CVodeSetStopTime");
    start_at(t0);
  }

  /// Current statistics (queried from CVODE, cvode/statistics.hpp).
  [[nodiscard]] IntegratorStats stats() const {
    require_valid();
    IntegratorStats s = detail::cvode_counters(*core_, t_);
    s.root_events = static_cast<long>(root_events_.size());
    s.wall_time_seconds = wall_time_;
    s.jacobian = jacobian_source_;
    return s;
  }

 private:
  using Core = detail::CvodeCore<P>;

  void require_valid() const {
    if (!core_) throw std::logic_error("slosh::Cvode: use of a moved-from integrator");
  }

  [[nodiscard]] long num_steps() const {
    long n = 0;
    check(CVodeGetNumSteps(core_->mem.get(), &n), "CVodeGetNumSteps");
    return n;
  }

  /// Throws IntegrationError for a failed setup / query call returning a CV_* flag.
  void check(int flag, const char* call) const { detail::check_cvode(core_.get(), flag, call, t_); }
  /// Same for CVLS functions (CVLS_* flags).
  void check_ls(int flag, const char* call) const {
    detail::check_cvls(core_.get(), flag, call, t_);
  }
  [[noreturn]] void fail_setup(int flag, std::string name, const char* call) const {
    detail::fail_setup(core_.get(), flag, std::move(name), call, t_);
  }

  void setup(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) {
    detail::validate_options_static(options_);
    const auto n_raw = static_cast<Eigen::Index>(problem.size());
    if (n_raw <= 0) throw_invalid("problem.size()", static_cast<double>(n_raw), "must be > 0");
    detail::validate_options_at(options_, t0, n_raw);
    detail::validate_state(x0, n_raw);

    int num_roots = 0;
    if constexpr (OdeProblemWithRoots<P>) {
      num_roots = static_cast<int>(problem.num_roots());
      if (num_roots < 0) throw_invalid("problem.num_roots()", num_roots, "must be >= 0");
    }
    int num_quad = 0;
    if constexpr (OdeProblemWithQuadratures<P>) {
      num_quad = static_cast<int>(problem.num_quadratures());
      if (num_quad < 0) throw_invalid("problem.num_quadratures()", num_quad, "must be >= 0");
    }
    [[maybe_unused]] bool analytic = false;
    if constexpr (OdeProblemWithJacobian<P>) {
      analytic = options_.jacobian != CvodeJacobian::DifferenceQuotient;
    } else if (options_.jacobian == CvodeJacobian::Analytic &&
               options_.iteration == CvodeIteration::Newton) {
      throw std::invalid_argument(
          "CvodeOptions.jacobian = Analytic: the problem provides no usable jacobian(t, x, J) "
          "(for a closed loop: the policy is written for double states only, so no automatic "
          "differentiation goes through it); use CvodeJacobian::Auto or DifferenceQuotient, or "
          "make the policy's call operator a template over the state");
    }
    if (options_.iteration != CvodeIteration::Newton) {
      jacobian_source_ = "none (fixed-point iteration)";
    } else if (analytic) {
      if constexpr (requires { std::string(P::jacobian_method()); }) {
        jacobian_source_ = P::jacobian_method();
      } else {
        jacobian_source_ = "analytic (the problem's jacobian())";
      }
    } else {
      jacobian_source_ = "difference quotient (CVODE)";
    }

    t_ = t0;
    auto core = std::make_unique<Core>();
    core->problem = &problem;
    core->n = n_raw;
    core->num_roots = num_roots;
    core->num_quad = num_quad;
    core->x = x0;
    core->q = Eigen::VectorXd::Zero(num_quad);
    core->rootsfound.assign(static_cast<std::size_t>(num_roots), 0);
    core_ = std::move(core);  // from here on check() can report CVODE's messages
    Core& c = *core_;

    SUNContext ctx = nullptr;
    const int ctx_flag = SUNContext_Create(nullptr, &ctx);
    if (ctx_flag != 0 || ctx == nullptr) {
      throw IntegrationError(ctx_flag, "SUNContext_Create", t0, 0, "SUNContext_Create failed");
    }
    c.ctx.reset(ctx);

    // slosh's N_Vector (its own storage; quadratures carried behind the state), or
    // NVECTOR_SERIAL wrapping the state buffer.
    c.own_vector = options_.vector == CvodeVector::Slosh;
    c.carried = c.own_vector && num_quad > 0;
    const Eigen::Index total = c.n + (c.carried ? num_quad : 0);
    if (c.own_vector) {
      c.y.reset(make_problem_vector(total));
      if (!c.y) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "make_nvector");
      load_vector();
    } else {
      c.y.reset(N_VMake_Serial(static_cast<sunindextype>(c.n), c.x.data(), ctx));
      if (!c.y) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "N_VMake_Serial");
    }

    c.mem.reset(CVodeCreate(options_.method == CvodeMethod::Bdf ? CV_BDF : CV_ADAMS, ctx));
    if (!c.mem) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "CVodeCreate");
    void* mem = c.mem.get();
    check(CVodeSetErrHandlerFn(mem, &detail::CvodeCoreBase::error_handler,
                               static_cast<detail::CvodeCoreBase*>(&c)),
          "CVodeSetErrHandlerFn");
    check(CVodeSetUserData(mem, &c), "CVodeSetUserData");
    check(CVodeInit(mem, &Core::rhs, t0, c.y.get()), "CVodeInit");

    // The quadratures' tolerances: relative quadrature_rtol_factor() (default 10) times rtol,
    // absolute quadrature_atol() (default 1).
    double qatol = 1.0, qfactor = 10.0;
    if constexpr (requires { problem.quadrature_atol(); }) qatol = problem.quadrature_atol();
    if constexpr (requires { problem.quadrature_rtol_factor(); })
      qfactor = problem.quadrature_rtol_factor();
    if (c.own_vector) {
      // slosh's vector: the weights of the scalar or vector tolerances, computed by
      // error_weights() (the same numbers), with the carried quadratures' own.
      c.rtol = options_.rtol;
      c.atol = options_.atol;
      if (options_.atol_vector) c.atol_vector = *options_.atol_vector;
      c.quad_rtol = qfactor * options_.rtol;
      c.quad_atol = qatol;
      check(CVodeWFtolerances(mem, &detail::CvodeCoreBase::error_weights), "CVodeWFtolerances");
    } else if (options_.atol_vector) {
      Eigen::VectorXd atol = *options_.atol_vector;  // CVODE copies it (CVodeSVtolerances)
      detail::UniqueNVector v(N_VMake_Serial(static_cast<sunindextype>(c.n), atol.data(), ctx));
      if (!v) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "N_VMake_Serial");
      check(CVodeSVtolerances(mem, options_.rtol, v.get()), "CVodeSVtolerances");
    } else {
      check(CVodeSStolerances(mem, options_.rtol, options_.atol), "CVodeSStolerances");
    }

    if (options_.iteration == CvodeIteration::Newton) {
      // The matrix: n x n when CVODE never forms the carried quadratures' rows (the problem's
      // Jacobian leaves them 0, so their rows of I - gamma J are the identity's, which the Eigen
      // LU applies itself): less of CVODE's matrix work per setup. A difference-quotient
      // Jacobian or SUNDIALS' dense solver needs the whole (n + m) x (n + m) matrix.
      const bool block = analytic && options_.linear_solver == CvodeLinearSolver::EigenLu;
      const auto nn = static_cast<sunindextype>(block ? c.n : total);
      c.A.reset(SUNDenseMatrix(nn, nn, ctx));
      if (!c.A) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "SUNDenseMatrix");
      c.LS.reset(detail::make_linear_solver<P>(options_.linear_solver, c.n, total, c.y.get(),
                                               c.A.get(), ctx));
      if (!c.LS) {
        fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL",
                   options_.linear_solver == CvodeLinearSolver::SundialsDense
                       ? "SUNLinSol_Dense"
                       : "make_eigen_lu_solver");
      }
      check_ls(CVodeSetLinearSolver(mem, c.LS.get(), c.A.get()), "CVodeSetLinearSolver");
      if constexpr (OdeProblemWithJacobian<P>) {
        if (analytic) check_ls(CVodeSetJacFn(mem, &Core::jacobian), "CVodeSetJacFn");
      }
    } else {
      c.NLS.reset(SUNNonlinSol_FixedPoint(c.y.get(), 0, ctx));
      if (!c.NLS) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(mem, c.NLS.get()), "CVodeSetNonlinearSolver");
    }

    check(CVodeSetMaxNumSteps(mem, options_.max_steps), "CVodeSetMaxNumSteps");
    if (options_.max_order > 0) check(CVodeSetMaxOrd(mem, options_.max_order), "CVodeSetMaxOrd");
    if (options_.stability_limit_detection) {  // Bdf only (validated)
      check(CVodeSetStabLimDet(mem, SUNTRUE), "CVodeSetStabLimDet");
      c.stability_limit_detection = true;
    }
    if (options_.initial_step > 0.0) {
      check(CVodeSetInitStep(mem, options_.initial_step), "CVodeSetInitStep");
    }
    if (options_.max_step > 0.0) check(CVodeSetMaxStep(mem, options_.max_step), "CVodeSetMaxStep");
    if (options_.max_nonlinear_iterations > 0) {
      check(CVodeSetMaxNonlinIters(mem, options_.max_nonlinear_iterations),
            "CVodeSetMaxNonlinIters");
    }
    if (options_.max_error_test_failures > 0) {
      check(CVodeSetMaxErrTestFails(mem, options_.max_error_test_failures),
            "CVodeSetMaxErrTestFails");
    }
    if (options_.max_convergence_failures > 0) {
      check(CVodeSetMaxConvFails(mem, options_.max_convergence_failures), "CVodeSetMaxConvFails");
    }
    check(CVodeSetStopTime(mem, options_.stop_time), "CVodeSetStopTime");
    if constexpr (OdeProblemWithRoots<P>) {
      if (num_roots > 0) check(CVodeRootInit(mem, num_roots, &Core::roots), "CVodeRootInit");
    }
    if constexpr (OdeProblemWithQuadratures<P>) {
      // The quadratures take part in the error test (carried: through the norm of slosh's
      // vector, the larger of the state's and theirs; CVODES: CVodeSetQuadErrCon, the same
      // rule): without it, once the state settles and CVODE's steps grow to minutes, an
      // uncontrolled quadrature drifts (the section 4.2.1 LQR burn lost 0.9 % of its work that
      // way). Their tolerances are those above (docs/api.md, "Energy balance").
      if (num_quad > 0 && !c.carried) {
        c.yq.reset(N_VMake_Serial(static_cast<sunindextype>(num_quad), c.q.data(), ctx));
        if (!c.yq) fail_setup(CV_MEM_FAIL, "CV_MEM_FAIL", "N_VMake_Serial");
        check(CVodeQuadInit(mem, &Core::quadrature, c.yq.get()), "CVodeQuadInit");
        check(CVodeSetQuadErrCon(mem, SUNTRUE), "CVodeSetQuadErrCon");
        check(CVodeQuadSStolerances(mem, qfactor * options_.rtol, qatol), "CVodeQuadSStolerances");
      }
    }

    start_at(t0);
  }

  /// slosh's N_Vector for this problem: fixed-length operations when the problem's fixed size
  /// (plus one carried quadrature, simulate()'s work) is the vector's length, else run-time.
  N_Vector make_problem_vector(Eigen::Index total) const {
    const auto len = static_cast<sunindextype>(total);
    const auto states = static_cast<sunindextype>(core_->n);
    SUNContext ctx = core_->ctx.get();
    constexpr int k = detail::fixed_problem_size<P>();
    if constexpr (k != Eigen::Dynamic) {
      if (total == k) return detail::make_nvector<k>(len, states, ctx);
      if (total == k + 1) return detail::make_nvector<k + 1>(len, states, ctx);
    }
    return detail::make_nvector<Eigen::Dynamic>(len, states, ctx);
  }

  /// Writes x (and zero quadratures) into slosh's N_Vector.
  void load_vector() {
    Core& c = *core_;
    double* d = N_VGetArrayPointer(c.y.get());
    for (Eigen::Index i = 0; i < c.n; ++i) d[i] = c.x[i];
    if (c.carried)
      for (int j = 0; j < c.num_quad; ++j) d[c.n + j] = 0.0;
  }

  /// Resets the bookkeeping for a (re)start at t0.
  void start_at(double t0) {
    t_ = t0;
    origin_ = t0;
    x_start_ = core_->x;
    wall_time_ = 0.0;
    root_events_.clear();
  }

  /// One call to CVode(); updates t_, the state buffer and the root events; throws on failure.
  CvodeStepResult advance(double t_out, int itask) {
    Core& c = *core_;
    c.clear_fault();
    double tret = t_;
    const int flag = CVode(c.mem.get(), t_out, c.y.get(), &tret, itask);
    if (flag < 0) fail_integration(flag);
    t_ = tret;
    c.sync();
    if (c.num_quad > 0 && !c.carried) {
      double tq = t_;
      check(CVodeGetQuad(c.mem.get(), &tq, c.yq.get()), "CVodeGetQuad");
    }
    CvodeStepResult r{t_, false, t_ == options_.stop_time};
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(c.mem.get(), c.rootsfound.data()), "CVodeGetRootInfo");
      root_events_.push_back(RootEvent{t_, c.rootsfound});
      r.root_found = true;
    }
    return r;
  }

  /// Moves the state to the last accepted internal step and throws the IntegrationError.
  [[noreturn]] void fail_integration(int flag) {
    Core& c = *core_;
    void* mem = c.mem.get();
    long steps = 0;
    double tn = t_;
    if (CVodeGetNumSteps(mem, &steps) == CV_SUCCESS && steps > 0 &&
        CVodeGetCurrentTime(mem, &tn) == CV_SUCCESS && std::isfinite(tn)) {
      // Interpolating at tn itself returns the last accepted state zn[0] exactly.
      if (CVodeGetDky(mem, tn, 0, c.y.get()) == CV_SUCCESS) {
        t_ = tn;
        c.sync();
      } else if (c.carried) {
        c.q.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
      if (c.num_quad > 0 && !c.carried && CVodeGetQuadDky(mem, t_, 0, c.yq.get()) != CV_SUCCESS)
        c.q.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      // No step accepted yet: CVODE may have used the output vector as scratch space.
      c.x = x_start_;
      c.q.setZero();
      t_ = origin_;
    }
    std::string reason = c.recoverable_reason(flag);
    std::exception_ptr cause = reason.empty() ? nullptr : c.recoverable_exception;
    if (reason.empty()) {
      reason = c.reason();
      cause = c.fault == detail::CallbackFault::Exception ? c.fault_exception : nullptr;
    }
    detail::throw_integration_error(
        IntegrationError(flag, detail::cvode_flag_name(flag), t_, steps, std::move(reason), cause));
  }

  CvodeOptions options_;
  std::string jacobian_source_;  // IntegratorStats::jacobian
  std::unique_ptr<Core> core_;
  double t_ = 0.0;       // current (output) time
  double origin_ = 0.0;  // t0 of the last construction / reinit, the grid anchor
  double wall_time_ = 0.0;
  Eigen::VectorXd x_start_;  // state at origin_
  std::vector<RootEvent> root_events_;
};

/// The stepper of CvodeOptions (StepperOptionsFor): slosh::Cvode for `problem` from (t0, x0).
template <OdeProblem P>
Cvode<P> make_stepper(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
                      const CvodeOptions& options) {
  return Cvode<P>(problem, t0, x0, options);
}

/// Integrates `problem` from (t0, x0) with `options` and collects every output sample
/// (integrate_collect() over a slosh::Cvode).
/// @param problem  The problem (see Cvode); must outlive the call.
/// @param t0       Initial time [s].
/// @param x0       Initial state, length problem.size().
/// @param options  Solver options; `stop_time` must be set.
/// @returns the Trajectory: samples `t`, `x`, statistics, root times and events (`names` and
///          the policy, output and slosh-bound members stay empty).
/// @throws std::invalid_argument for invalid input; IntegrationFailure (an IntegrationError)
///         carrying the partial Trajectory when the integration fails.
template <OdeProblem P>
Trajectory simulate_collect(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
                            const CvodeOptions& options = {}) {
  Cvode<P> cvode(problem, t0, x0, options);
  return integrate_collect(cvode);
}

/// Temporaries are not accepted (same reason as for Cvode).
template <OdeProblem P>
requires(!std::is_lvalue_reference_v<P>) Trajectory
    simulate_collect(P&& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
                     const CvodeOptions& options = {})
= delete;

}  // namespace slosh
