// SPDX-License-Identifier: MIT
// The bridge between CVODE's C callbacks and an OdeProblem: the state shared through CVODE's
// user_data pointer (CvodeCoreBase: buffers, owned SUNDIALS objects, the diagnosis of a failed
// callback), the callback trampolines for a problem type (CvodeCore<P>) and the checks of
// SUNDIALS return flags.
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/cvode/sundials.hpp"
#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"

namespace slosh::detail {

/// What went wrong inside a callback (recorded without allocating, formatted later).
enum class CallbackFault {
  None,
  NonFiniteRhs,
  NonFiniteJacobian,
  NonFiniteRoot,
  NonFiniteQuadrature,
  Exception
};

/// State shared with the C callbacks through CVODE's user_data pointer. Heap-allocated and never
/// moved, so the pointer handed to CVODE stays valid when the owning Cvode is moved.
/// Member order is destruction order (reverse): cvode_mem, nonlinear solver (FixedPoint only),
/// linear solver, matrix (Newton only), vector, context, then the Eigen state buffer wrapped
/// by the vector.
struct CvodeCoreBase {
  Eigen::Index n = 0;  ///< State dimension.
  int num_roots = 0;   ///< Number of root functions.
  int num_quad = 0;    ///< Number of quadratures.
  /// True when the quadratures ride in CVODE's state vector behind the state (slosh's
  /// N_Vector, CvodeVector::Slosh): entries n .. n + num_quad - 1 of `y`.
  bool carried = false;
  /// True when `y` is slosh's N_Vector with its own storage (x and q are copies of its entries,
  /// refreshed by sync()); false for NVECTOR_SERIAL, which wraps `x` itself.
  bool own_vector = false;
  bool stability_limit_detection = false;  ///< CVodeSetStabLimDet was called (its counter).
  Eigen::VectorXd x;  ///< State at the integrator's time (NVECTOR_SERIAL: `y` wraps it).
  Eigen::VectorXd q;  ///< Quadratures at that time (`yq` wraps it for CVODES' quadratures).

  // Error weights of slosh's N_Vector (error_weights()): 1 / (rtol |y_i| + atol_i) on the
  // state, 1 / (quad_rtol |Q_j| + quad_atol) on carried quadratures.
  double rtol = 0.0;
  double atol = 0.0;
  Eigen::VectorXd atol_vector;  ///< per-state atol (a copy of the options' vector) or empty
  double quad_rtol = 0.0;
  double quad_atol = 0.0;
  long quad_evals = 0;  ///< evaluations of carried quadratures

  CallbackFault fault = CallbackFault::None;
  double fault_t = 0.0;
  Eigen::Index fault_index = 0;
  Eigen::Index fault_rows = 0;  ///< rows of the Jacobian matrix a NonFiniteJacobian indexes
  double fault_value = 0.0;
  std::exception_ptr fault_exception;
  /// The last RecoverableError a callback threw (CVODE was told to retry) and its time.
  std::exception_ptr recoverable_exception;
  double recoverable_t = 0.0;
  long recoverable_count = 0;
  int recoverable_stuck = 0;  ///< consecutive recoverable failures at one time
  std::string cvode_message;  ///< Last CVODE error message (captured by the error handler).
  long warnings = 0;
  std::vector<int> rootsfound;  ///< Buffer for CVodeGetRootInfo (length num_roots).

  UniqueSunContext ctx;
  UniqueNVector y;
  UniqueNVector yq;
  UniqueSunMatrix A;
  UniqueSunLinSol LS;
  UniqueSunNonlinSol NLS;
  UniqueCvodeMem mem;

  /// Copies the state (and carried quadratures) out of slosh's N_Vector into x (and q).
  void sync() noexcept {
    if (!own_vector) return;
    const double* d = N_VGetArrayPointer(y.get());
    for (Eigen::Index i = 0; i < n; ++i) x[i] = d[i];
    if (carried)
      for (int j = 0; j < num_quad; ++j) q[j] = d[n + j];
  }

  /// CVEwtFn of slosh's N_Vector: the weights CVODE's own scalar and vector tolerances give
  /// (the same arithmetic: 1 / ((rtol |y_i|) + atol_i)), and the quadratures' on the passengers.
  static int error_weights(N_Vector yv, N_Vector wv, void* user_data) noexcept {
    const auto* self = static_cast<const CvodeCoreBase*>(user_data);
    const double* y = N_VGetArrayPointer(yv);
    double* w = N_VGetArrayPointer(wv);
    const Eigen::Index n = self->n;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double tol = self->rtol * std::abs(y[i]) +
                         (self->atol_vector.size() > 0 ? self->atol_vector[i] : self->atol);
      if (!(tol > 0.0)) return -1;
      w[i] = 1.0 / tol;
    }
    const Eigen::Index len = static_cast<Eigen::Index>(N_VGetLength(yv));
    for (Eigen::Index i = n; i < len; ++i) {
      const double tol = self->quad_rtol * std::abs(y[i]) + self->quad_atol;
      if (!(tol > 0.0)) return -1;
      w[i] = 1.0 / tol;
    }
    return 0;
  }

  void clear_fault() noexcept {
    fault = CallbackFault::None;
    fault_exception = nullptr;
    recoverable_exception = nullptr;
    recoverable_count = 0;
    recoverable_stuck = 0;
    cvode_message.clear();
  }

  /// The diagnosis of a run that CVODE gave up after recoverable callback failures (`flag` its
  /// return flag): the last RecoverableError's message, or empty when none applies.
  [[nodiscard]] std::string recoverable_reason(int flag) const {
    if (fault != CallbackFault::None || !recoverable_exception) return {};
    if (flag != CV_FIRST_RHSFUNC_ERR && flag != CV_REPTD_RHSFUNC_ERR &&
        flag != CV_UNREC_RHSFUNC_ERR && flag != CV_LSETUP_FAIL && flag != CV_CONV_FAILURE)
      return {};
    std::ostringstream os;
    os << std::setprecision(12) << "the right-hand side could not be evaluated at the trial "
       << "states of a smaller step either (" << recoverable_count
       << " recoverable failures, the last at t = " << recoverable_t << " s";
    try {
      std::rethrow_exception(recoverable_exception);
    } catch (const std::exception& e) {
      os << ": " << e.what();
    } catch (...) {
    }
    os << ")";
    if (!cvode_message.empty()) os << " [CVODE: " << cvode_message << "]";
    return os.str();
  }

  /// Records a RecoverableError at t; returns false when CVODE is stuck against it: the last
  /// kMaxStuck failures came ever closer to one time (within 1e-10 of it, relative), the
  /// solution itself having reached what the error refuses, so that retrying would only creep
  /// towards it with vanishing steps (until max_steps).
  bool record_recoverable(double t) noexcept {
    constexpr int kMaxStuck = 20;
    const bool near =
        recoverable_count > 0 && std::abs(t - recoverable_t) <= 1e-10 * std::max(1.0, std::abs(t));
    recoverable_stuck = near ? recoverable_stuck + 1 : 0;
    recoverable_exception = std::current_exception();
    recoverable_t = t;
    ++recoverable_count;
    return recoverable_stuck < kMaxStuck;
  }

  /// The diagnosis of the last callback failure, or CVODE's last error message.
  [[nodiscard]] std::string reason() const {
    std::ostringstream os;
    os << std::setprecision(12);
    switch (fault) {
      case CallbackFault::NonFiniteRhs:
        os << "right-hand side produced a non-finite value at t = " << fault_t << " s, component "
           << fault_index << " (xdot[" << fault_index << "] = " << fault_value << ")";
        break;
      case CallbackFault::NonFiniteJacobian:
        os << "Jacobian produced a non-finite value at t = " << fault_t << " s, entry ("
           << (fault_rows > 0 ? fault_index % fault_rows : 0) << ", "
           << (fault_rows > 0 ? fault_index / fault_rows : 0) << ") = " << fault_value;
        break;
      case CallbackFault::NonFiniteRoot:
        os << "root function produced a non-finite value at t = " << fault_t << " s, component "
           << fault_index << " (g[" << fault_index << "] = " << fault_value << ")";
        break;
      case CallbackFault::NonFiniteQuadrature:
        os << "quadrature produced a non-finite value at t = " << fault_t << " s, component "
           << fault_index << " (q[" << fault_index << "] = " << fault_value << ")";
        break;
      case CallbackFault::Exception: {
        if (recoverable_exception && recoverable_exception == fault_exception)
          os << "the right-hand side could not be evaluated at states ever closer to t = "
             << fault_t << " s (" << recoverable_count
             << " recoverable failures, the solution itself reaching what it refuses)";
        else
          os << "a problem callback threw at t = " << fault_t << " s";
        try {
          std::rethrow_exception(fault_exception);
        } catch (const std::exception& e) {
          os << ": " << e.what();
        } catch (...) {
          os << ": unknown exception";
        }
        break;
      }
      case CallbackFault::None:
        return cvode_message;
    }
    if (!cvode_message.empty()) os << " [CVODE: " << cvode_message << "]";
    return os.str();
  }

  /// Records the first non-finite entry of `v`, if any; returns true when one was found.
  bool record_non_finite(CallbackFault kind, double t, const double* v, Eigen::Index len) noexcept {
    for (Eigen::Index i = 0; i < len; ++i) {
      if (!std::isfinite(v[i])) {
        fault = kind;
        fault_t = t;
        fault_index = i;
        fault_value = v[i];
        return true;
      }
    }
    return false;
  }

  void record_exception(double t) noexcept {
    fault = CallbackFault::Exception;
    fault_t = t;
    fault_exception = std::current_exception();
  }

  static void error_handler(int error_code, const char* module, const char* function, char* msg,
                            void* user_data) noexcept {
    auto* self = static_cast<CvodeCoreBase*>(user_data);
    if (error_code == CV_WARNING) {
      ++self->warnings;
      return;
    }
    (void)module;  // always "CVODE" (or "CVLS"); the function name is more telling
    try {
      self->cvode_message.assign(function != nullptr ? function : "CVODE");
      self->cvode_message += ": ";
      self->cvode_message += msg != nullptr ? msg : "";
    } catch (...) {  // out of memory: keep whatever is there
    }
  }
};

/// Callback trampolines for problem type P.
template <OdeProblem P>
struct CvodeCore : CvodeCoreBase {
  P* problem = nullptr;

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto* self = static_cast<CvodeCore*>(user_data);
    // Once a callback has thrown, every further call fails too: CVODE's fixed-point solver
    // treats a failed RHS as a convergence failure and would otherwise shrink the step towards
    // the failing time for max_steps steps; now it gives up after max_convergence_failures.
    if (self->fault == CallbackFault::Exception) return -1;
    double* out = N_VGetArrayPointer(ydot);
    const double* in = N_VGetArrayPointer(y);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(in, self->n);
      Eigen::Map<Eigen::VectorXd> xdot(out, self->n);
      if constexpr (OdeProblemWithQuadratures<P>) {
        if (self->carried) {
          // The carried quadratures' integrands; a problem with the fused form computes them
          // with the terms of the same evaluation.
          Eigen::Map<Eigen::VectorXd> qdot(out + self->n, self->num_quad);
          if constexpr (requires { self->problem->rhs(t, x, xdot, qdot); }) {
            self->problem->rhs(t, x, xdot, qdot);
          } else {
            self->problem->rhs(t, x, xdot);
            self->problem->quadrature(t, x, qdot);
          }
          ++self->quad_evals;
          if (self->record_non_finite(CallbackFault::NonFiniteRhs, t, out, self->n)) return -1;
          return self->record_non_finite(CallbackFault::NonFiniteQuadrature, t, out + self->n,
                                         self->num_quad)
                     ? -1
                     : 0;
        }
      }
      self->problem->rhs(t, x, xdot);
    } catch (const slosh::RecoverableError&) {
      if (self->record_recoverable(t)) return 1;  // CVODE retries with a smaller step
      self->record_exception(t);                  // stuck against it: give up
      return -1;
    } catch (...) {
      self->record_exception(t);
      return -1;
    }
    return self->record_non_finite(CallbackFault::NonFiniteRhs, t, out, self->n) ? -1 : 0;
  }

  static int jacobian(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix Jac, void* user_data,
                      N_Vector /*tmp1*/, N_Vector /*tmp2*/,
                      N_Vector /*tmp3*/) noexcept requires OdeProblemWithJacobian<P> {
    auto* self = static_cast<CvodeCore*>(user_data);
    double* data = SUNDenseMatrix_Data(Jac);
    // With carried quadratures the matrix is (n + m) x (n + m); the problem's n x n Jacobian is
    // its leading block (outer stride n + m). The quadratures' rows stay 0: their Newton
    // correction is then the plain update with the integrands at the current iterate.
    const auto rows = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(Jac));
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::MatrixXd>(data, rows, rows).setZero();
      Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> J(data, self->n, self->n,
                                                             Eigen::OuterStride<>(rows));
      self->problem->jacobian(t, x, J);  // column-major, like SUNDIALS
    } catch (const slosh::RecoverableError&) {
      if (self->record_recoverable(t)) return 1;  // CVODE retries the step with a smaller one
      self->record_exception(t);                  // stuck against it: give up
      return -1;
    } catch (...) {
      self->record_exception(t);
      return -1;
    }
    self->fault_rows = rows;
    return self->record_non_finite(CallbackFault::NonFiniteJacobian, t, data, rows * rows) ? -1 : 0;
  }

  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout,
                   void* user_data) noexcept requires OdeProblemWithRoots<P> {
    auto* self = static_cast<CvodeCore*>(user_data);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::VectorXd> g(gout, self->num_roots);
      self->problem->roots(t, x, g);
    } catch (...) {
      self->record_exception(t);
      return -1;
    }
    return self->record_non_finite(CallbackFault::NonFiniteRoot, t, gout, self->num_roots) ? -1 : 0;
  }

  static int quadrature(sunrealtype t, N_Vector y, N_Vector qdot,
                        void* user_data) noexcept requires OdeProblemWithQuadratures<P> {
    auto* self = static_cast<CvodeCore*>(user_data);
    double* out = N_VGetArrayPointer(qdot);
    try {
      const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), self->n);
      Eigen::Map<Eigen::VectorXd> q(out, self->num_quad);
      self->problem->quadrature(t, x, q);
    } catch (...) {
      self->record_exception(t);
      return -1;
    }
    return self->record_non_finite(CallbackFault::NonFiniteQuadrature, t, out, self->num_quad) ? -1
                                                                                               : 0;
  }
};

/// Throws the IntegrationError of the setup or query call `call`, which returned `flag`
/// (named `name`), at time t [s]; the reason carries CVODE's last message when `core` has one.
[[noreturn]] inline void fail_setup(const CvodeCoreBase* core, int flag, std::string name,
                                    const char* call, double t) {
  std::string reason = std::string(call) + " failed";
  if (core != nullptr && !core->cvode_message.empty()) reason += " (" + core->cvode_message + ")";
  throw IntegrationError(flag, std::move(name), t, 0, std::move(reason));
}

/// Throws IntegrationError (fail_setup) for a failed call returning a CV_* flag.
inline void check_cvode(const CvodeCoreBase* core, int flag, const char* call, double t) {
  if (flag < 0) fail_setup(core, flag, cvode_flag_name(flag), call, t);
}

/// Same for CVLS functions (CVLS_* flags).
inline void check_cvls(const CvodeCoreBase* core, int flag, const char* call, double t) {
  if (flag < 0) fail_setup(core, flag, cvls_flag_name(flag), call, t);
}

}  // namespace slosh::detail
