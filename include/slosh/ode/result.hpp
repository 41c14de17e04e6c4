// SPDX-License-Identifier: MIT
// The one result (Trajectory) and the one failure (IntegrationFailure) of every integration:
// simulate_collect(), simulate() and the tank time responses, whatever the stepper; the
// stepper's statistics (IntegratorStats) and root events (RootEvent). Needs no SUNDIALS header.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/ode/policy.hpp"

namespace slosh {

/// Counters of a stepper since construction or the last reinit(). slosh::Cvode fills every
/// member; a stepper without some of them (slosh::Rk4: no Jacobian, no error test, no roots)
/// leaves those 0.
struct IntegratorStats {
  long steps = 0;                 ///< Accepted internal steps.
  long rhs_evals = 0;             ///< RHS calls made by the stepper (CVodeGetNumRhsEvals).
  long lin_rhs_evals = 0;         ///< RHS calls for the difference-quotient Jacobian.
  long total_rhs_evals = 0;       ///< rhs_evals + lin_rhs_evals.
  long jac_evals = 0;             ///< Jacobian evaluations (analytic or difference quotient).
  long lin_setups = 0;            ///< Linear solver setups (matrix factorizations).
  long error_test_failures = 0;   ///< Local error test failures.
  long nonlinear_iterations = 0;  ///< Newton iterations.
  long nonlinear_convergence_failures = 0;  ///< Newton convergence failures.
  long root_fn_evals = 0;                   ///< Root function evaluations.
  long quadrature_evals = 0;                ///< Quadrature evaluations (e.g. the power).
  long root_events = 0;                     ///< Root events returned by CVODE.
  long warnings = 0;                        ///< CVODE warnings (captured, not printed).
  /// Order reductions by BDF stability-limit detection (CvodeOptions::stability_limit_detection;
  /// CVodeGetNumStabLimOrderReds), 0 without it.
  long stability_limit_order_reductions = 0;
  double last_step = 0.0;     ///< Size of the last accepted step [s].
  int last_order = 0;         ///< Method order of the last accepted step.
  double current_time = 0.0;  ///< CVODE's internal time tn [s] (may exceed time()).
  /// Wall-clock time spent advancing the integrator (its step_to() and step(), which
  /// integrate_times() calls) [s]; the time spent in observers is not included.
  double wall_time_seconds = 0.0;
  /// How the Newton iteration's Jacobian is obtained: the problem's own (a closed loop names its
  /// automatic-differentiation scalar, e.g. "automatic differentiation (slosh::Dual<8>)"),
  /// "difference quotient (CVODE)" (Auto with a policy written for double states only, or
  /// DifferenceQuotient), or "none (fixed-point iteration)". Empty for a stepper that uses no
  /// Jacobian (slosh::Rk4).
  std::string jacobian;
};

/// Former name of IntegratorStats (the counters were first those of slosh::Cvode alone); the
/// same type (deprecated; kept one minor version).
using CvodeStats [[deprecated("use slosh::IntegratorStats")]] = IntegratorStats;

/// One root event: its time and which root functions fired.
struct RootEvent {
  double t = 0.0;               ///< Event time [s].
  std::vector<int> directions;  ///< Per root function (CVodeGetRootInfo): +1 g_i rose through
                                ///< zero, -1 g_i fell through zero, 0 g_i did not fire.
};

/// Former name of RootEvent; the same type (deprecated; kept one minor version).
using CvodeRootEvent [[deprecated("use slosh::RootEvent")]] = RootEvent;

/// The energy balance of a simulate() run: the residual r(t) = E(t) - E(0) - W(t), where E is
/// the plant's mechanical energy and W the work of thrust, gimbal moment and dampers,
/// W(t) = int_0^t power dt, integrated by CVODE with the state (carried in its state vector and
/// computed in the same right-hand side evaluation; with CvodeVector::Serial a CVODES
/// quadrature). Exact solutions have r = 0: r measures the integration error.
struct EnergyBalance {
  /// False when the plant has no energy() and power() (FrozenFuel), or
  /// SimulationOptions::energy_balance is off; `note`
  /// says which. The other members are NaN then.
  bool available = false;
  std::string note;
  double initial_energy = std::numeric_limits<double>::quiet_NaN();    ///< E(0) [J]
  double max_abs_residual = std::numeric_limits<double>::quiet_NaN();  ///< max_k |r(t_k)| [J]
  /// max_abs_residual / scale, scale = max_k max(|E(t_k)|, |W(t_k)|) (the largest energy the
  /// run holds or exchanges): the error relative to the energies in play.
  double max_relative_residual = std::numeric_limits<double>::quiet_NaN();
  double final_residual = std::numeric_limits<double>::quiet_NaN();  ///< r at the last sample [J]
};

/// A sampled trajectory: the result of simulate_collect(), simulate() and
/// excitation::simulate_tank().
///
/// Always filled: `t`, `x` (one state per sample), `stats`, `root_times`, `root_events`.
/// The other members are filled by the functions that know them and are empty otherwise:
/// state column `names` (simulate(), simulate_tank()); the per-sample policy data
/// `extra_names` / `policy` (simulate()); per-sample derived `outputs` with their
/// `output_names` (simulate_tank(): the prescribed motion and the tank loads); the slosh-bound
/// data (simulate(), see SimulationOptions::slosh_bound).
struct Trajectory {
  std::vector<std::string> names;         ///< state column names (empty if not known)
  std::vector<std::string> extra_names;   ///< policy columns (PolicySample::extra)
  std::vector<double> t;                  ///< sample times [s], non-decreasing
  std::vector<Eigen::VectorXd> x;         ///< states at the samples (x[k] belongs to t[k])
  std::vector<PolicySample> policy;       ///< requested/command/actual inputs and flags per sample
  std::vector<std::string> output_names;  ///< names of the per-sample outputs
  std::vector<Eigen::VectorXd> outputs;   ///< outputs at the samples (outputs[k] at t[k])
  std::vector<double> root_times;         ///< event times [s] (also samples in t)
  std::vector<RootEvent> root_events;     ///< root events with the roots that fired
  std::vector<bool> slosh_out_of_bounds;  ///< per sample: some |eta_n| > slosh_bound
  double max_abs_slosh = 0.0;             ///< largest |eta_n| over all samples [m or rad]
  double first_out_of_bounds_time = std::numeric_limits<double>::quiet_NaN();  ///< [s]; NaN if
                                                                               ///< never
  std::vector<double> work;             ///< W(t_k) [J] per sample (simulate(), when available)
  std::vector<double> energy_residual;  ///< r(t_k) = E(t_k) - E(0) - W(t_k) [J] per sample
  EnergyBalance energy_balance;         ///< summary of energy_residual (simulate())
  /// Whether the policy reported its limits (reports_limits()): false for a plain callable, whose
  /// PolicySample::saturated and infeasible are false whatever it did (the metrics then say "not
  /// reported"). True for a trajectory made otherwise.
  bool limits_reported = true;
  IntegratorStats stats;  ///< integrator statistics at the end (or at the failure)

  /// Number of samples.
  [[nodiscard]] std::size_t size() const { return t.size(); }

  /// Number of samples beyond the model-validity bound.
  [[nodiscard]] std::size_t out_of_bounds_samples() const {
    return static_cast<std::size_t>(
        std::count(slosh_out_of_bounds.begin(), slosh_out_of_bounds.end(), true));
  }

  /// State component i at every sample (in the state's units).
  /// @throws std::invalid_argument when i is not a state index.
  [[nodiscard]] std::vector<double> state_column(Eigen::Index i) const {
    return component(x, i, "state_column");
  }

  /// Output i at every sample (in the output's units).
  /// @throws std::invalid_argument when i is not an output index.
  [[nodiscard]] std::vector<double> output_column(Eigen::Index i) const {
    return component(outputs, i, "output_column");
  }

  /// The state or output column called `name` (looked up in `names`, then `output_names`),
  /// e.g. "theta" or, for a tank, "F_x".
  /// @throws std::invalid_argument naming the column when there is none of that name.
  [[nodiscard]] std::vector<double> column(std::string_view name) const {
    if (const auto i = std::find(names.begin(), names.end(), name); i != names.end())
      return state_column(static_cast<Eigen::Index>(i - names.begin()));
    if (const auto i = std::find(output_names.begin(), output_names.end(), name);
        i != output_names.end())
      return output_column(static_cast<Eigen::Index>(i - output_names.begin()));
    throw std::invalid_argument("column = '" + std::string(name) +
                                "': not a state or output name of this trajectory");
  }

 private:
  static std::vector<double> component(const std::vector<Eigen::VectorXd>& samples, Eigen::Index i,
                                       const char* what) {
    std::vector<double> v;
    v.reserve(samples.size());
    for (const Eigen::VectorXd& s : samples) {
      if (i < 0 || i >= s.size())
        throw std::invalid_argument(std::string(what) + "(" + std::to_string(i) +
                                    "): index out of range [0, " + std::to_string(s.size()) + ")");
      v.push_back(s(i));
    }
    return v;
  }
};

/// Thrown when the integrator (or the problem's callbacks) fails during setup or integration.
///
/// Carries the integrator's return flag, its name, the time reached, the number of steps taken
/// and a reason. what() reads e.g. "CVODE failed with CV_TOO_MUCH_WORK (-1) at t = 1.234 s
/// after 500 steps: <reason>". When the failure was an exception thrown by the problem's
/// callback, that exception is cause() and is also nested (std::rethrow_if_nested rethrows it).
class IntegrationError : public std::runtime_error {
 public:
  /// @param flag       CVODE (or CVLS) return flag, e.g. CV_TOO_MUCH_WORK.
  /// @param flag_name  Its name, e.g. "CV_TOO_MUCH_WORK".
  /// @param t          Time reached [s] (last accepted state).
  /// @param steps      Internal steps taken since construction / reinit.
  /// @param reason     Human-readable detail (slosh's diagnosis or CVODE's message); may be empty.
  /// @param cause      Exception thrown by a user callback, or null.
  IntegrationError(int flag, std::string flag_name, double t, long steps, std::string reason = {},
                   std::exception_ptr cause = nullptr)
      : std::runtime_error(make_message(flag, flag_name, t, steps, reason)),
        flag_(flag),
        t_(t),
        steps_(steps),
        info_(std::make_shared<const Info>(Info{std::move(flag_name), std::move(reason), cause})) {}

  /// CVODE return flag (negative for failures), e.g. CV_TOO_MUCH_WORK = -1.
  [[nodiscard]] int flag() const noexcept { return flag_; }
  /// Name of the flag, e.g. "CV_TOO_MUCH_WORK".
  [[nodiscard]] const std::string& flag_name() const noexcept { return info_->flag_name; }
  /// Time reached [s]: the last accepted state of the integration.
  [[nodiscard]] double time() const noexcept { return t_; }
  /// Number of internal steps taken since construction / reinit.
  [[nodiscard]] long steps() const noexcept { return steps_; }
  /// Detail of the failure (e.g. "right-hand side produced a non-finite value ..."); may be empty.
  [[nodiscard]] const std::string& reason() const noexcept { return info_->reason; }
  /// Exception thrown by the problem's rhs / jacobian / roots, or null.
  [[nodiscard]] std::exception_ptr cause() const noexcept { return info_->cause; }

  /// flag() of a failure outside CVODE: a policy's report() or an observer threw while a
  /// sample was recorded (flag_name() "none"; the exception is cause()).
  static constexpr int kSampleFailed = 0;
  /// flag() when the step budget ran out before stop_time (flag_name() "CV_TOO_MUCH_WORK"):
  /// CVODE's CV_TOO_MUCH_WORK, also used by integrate_times() and other steppers
  /// (slosh/cvode/sundials.hpp checks that the two values agree).
  static constexpr int kTooMuchWork = -1;

  /// Builds the what() text.
  static std::string make_message(int flag, std::string_view flag_name, double t, long steps,
                                  std::string_view reason) {
    std::ostringstream os;
    os << std::setprecision(12);
    if (flag == kSampleFailed) {
      os << "simulation stopped while recording the sample at t = " << t << " s after " << steps
         << " steps";
    } else {
      os << "CVODE failed with " << flag_name << " (" << flag << ") at t = " << t << " s after "
         << steps << " steps";
    }
    if (!reason.empty()) os << ": " << reason;
    return os.str();
  }

 private:
  struct Info {
    std::string flag_name;
    std::string reason;
    std::exception_ptr cause;
  };
  int flag_;
  double t_;
  long steps_;
  std::shared_ptr<const Info> info_;  // shared: copying the exception never throws
};

/// The IntegrationError thrown by simulate_collect(), simulate() and simulate_tank(): it also
/// carries the partial trajectory.
///
/// partial() holds every output sample produced before the failure, followed by the last
/// state reached (the last accepted internal step, generally not an output time) when that is
/// later than the last sample. It never contains non-finite values produced by the failure.
/// When the failure was an exception thrown by a problem callback, that exception is nested
/// (std::rethrow_if_nested rethrows it) and is cause().
class IntegrationFailure : public IntegrationError {
 public:
  /// Wraps `error` and the partial trajectory collected up to the failure.
  IntegrationFailure(const IntegrationError& error, Trajectory partial)
      : IntegrationError(error), partial_(std::make_shared<const Trajectory>(std::move(partial))) {}

  /// The trajectory up to the failure, including its statistics and root events.
  [[nodiscard]] const Trajectory& partial() const noexcept { return *partial_; }

 private:
  std::shared_ptr<const Trajectory> partial_;  // shared: copying the exception never throws
};

/// Former name of the result of simulate_collect(); the same type as Trajectory.
using Solution [[deprecated("use slosh::Trajectory")]] = Trajectory;

/// Former name of the failure of simulate(); the same type as IntegrationFailure.
using SimulationFailure [[deprecated("use slosh::IntegrationFailure")]] = IntegrationFailure;

namespace detail {

/// Records one sample of a run's energy balance: the energy E(t_k) [J] and the carried work
/// W(t_k) [J] give the residual r = E - E(0) - W, appended to traj.work and
/// traj.energy_residual and folded into traj.energy_balance (the first sample sets E(0); a NaN
/// residual makes the maximum NaN). `scale` is the run's largest |E| or |W| so far (start at 0).
inline void record_energy_balance(Trajectory& traj, double& scale, double E, double W) {
  EnergyBalance& balance = traj.energy_balance;
  if (traj.t.empty()) {
    balance.initial_energy = E;
    balance.max_abs_residual = 0.0;
  }
  const double r = E - balance.initial_energy - W;
  traj.work.push_back(W);
  traj.energy_residual.push_back(r);
  scale = std::max({scale, std::abs(E), std::abs(W)});
  balance.max_abs_residual = std::isnan(r) || std::isnan(balance.max_abs_residual)
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : std::max(balance.max_abs_residual, std::abs(r));
  balance.final_residual = r;
  balance.max_relative_residual =
      scale > 0.0 ? balance.max_abs_residual / scale : balance.max_abs_residual;
}

/// Throws `error`, nesting its cause (if any) so that std::rethrow_if_nested reaches it.
template <class E>
[[noreturn]] void throw_integration_error(E&& error) {
  if (std::exception_ptr cause = error.cause()) {
    try {
      std::rethrow_exception(cause);
    } catch (...) {
      std::throw_with_nested(std::forward<E>(error));
    }
  }
  throw std::forward<E>(error);
}

}  // namespace detail

}  // namespace slosh
