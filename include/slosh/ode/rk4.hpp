// SPDX-License-Identifier: MIT
// Fixed-step classical fourth-order Runge-Kutta: the step itself (rk4_step, on a workspace that
// is allocated once) and the stepper slosh::Rk4, which models ScheduledStepper, so that
// integrate_times() and integrate_collect() drive it like slosh::Cvode. No error control, no
// root finding, no quadratures. Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/stepper_support.hpp"

namespace slosh {

/// The stage vectors of one classical RK4 step for states of compile-time size K
/// (Eigen::Dynamic: sized at construction). Made once and reused by every step, so that a step
/// allocates nothing: for fixed K the vectors live inside the workspace (no heap at all), for
/// dynamic K their storage is reused.
template <int K = Eigen::Dynamic>
struct Rk4Workspace {
  /// The vector type of the stages.
  using Vector = Eigen::Matrix<double, K, 1>;

  /// @param n  State dimension (> 0; equal to K when K is fixed).
  /// @throws std::invalid_argument for another n.
  explicit Rk4Workspace(Eigen::Index n) {
    if (n <= 0 || (K != Eigen::Dynamic && n != K)) {
      throw_invalid("n", static_cast<double>(n),
                    K == Eigen::Dynamic
                        ? "must be > 0"
                        : "must equal the workspace's fixed size " + std::to_string(K));
    }
    if constexpr (K == Eigen::Dynamic) {
      for (Vector* v : {&k1, &k2, &k3, &k4, &stage}) v->resize(n);
    }
  }

  Vector k1;     ///< f(t, x)
  Vector k2;     ///< f(t + h/2, x + h/2 k1)
  Vector k3;     ///< f(t + h/2, x + h/2 k2)
  Vector k4;     ///< f(t + h, x + h k3)
  Vector stage;  ///< the state at which the next stage is evaluated
};

/// One classical fourth-order Runge-Kutta step of size h for x' = f(t, x), in place:
/// k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1), k3 = f(t + h/2, x + h/2 k2),
/// k4 = f(t + h, x + h k3), then x += h/6 (k1 + 2 k2 + 2 k3 + k4) (summed in this order).
/// @param rhs  Callable as rhs(double t, const Y& y, Yd& ydot), writing f(t, y) into ydot
///             (a workspace vector); y is `x` or the workspace's stage vector. An
///             OdeProblem's `rhs` member fits (through a lambda).
/// @param t    Time at the start of the step [s].
/// @param x    State at t, replaced by the state at t + h.
/// @param h    Step size [s] (not checked).
/// @param w    Workspace of x's size.
/// Allocates nothing when `rhs` allocates nothing.
template <class Rhs, class Derived, int K>
void rk4_step(Rhs&& rhs, double t, Eigen::MatrixBase<Derived>& x, double h, Rk4Workspace<K>& w) {
  const auto& x0 = std::as_const(x.derived());
  rhs(t, x0, w.k1);
  w.stage = x0 + 0.5 * h * w.k1;
  rhs(t + 0.5 * h, std::as_const(w.stage), w.k2);
  w.stage = x0 + 0.5 * h * w.k2;
  rhs(t + 0.5 * h, std::as_const(w.stage), w.k3);
  w.stage = x0 + h * w.k3;
  rhs(t + h, std::as_const(w.stage), w.k4);
  x.derived() += (h / 6.0) * (w.k1 + 2.0 * w.k2 + 2.0 * w.k3 + w.k4);
}

/// Options of slosh::Rk4. An aggregate: use designated initializers, e.g.
/// `Rk4Options{.step = 1e-3, .stop_time = 10.0}`. Validated at construction of the stepper
/// (std::invalid_argument naming the field). `step` and `stop_time` have no default.
struct Rk4Options {
  /// Step size h [s], finite and > 0. Output times that are not multiples of h are reached
  /// exactly by shortening the step before them (an interval within 1e-9 h of h is one step).
  double step = std::numeric_limits<double>::quiet_NaN();
  /// Final time [s], finite and > t0.
  double stop_time = std::numeric_limits<double>::quiet_NaN();
  /// Output schedule. Default: a uniform grid of 1000 intervals between t0 and stop_time.
  OutputSpec output = OutputGrid{.dt = 0.0, .count = 1000};
  /// With OutputEveryStep, the most steps of one integrate_times() call (> 0). Default: no
  /// limit.
  long max_steps = std::numeric_limits<long>::max();
  /// Rk4 locates no roots: never stops at one.
  static constexpr bool stop_at_root = false;
};

/// Result of Rk4::step_to() and Rk4::step().
struct Rk4StepResult {
  double t = 0.0;             ///< Time reached [s].
  bool root_found = false;    ///< Always false: Rk4 locates no roots.
  bool stop_reached = false;  ///< True when t == stop_time.
};

/// Fixed-step classical RK4 stepper for an OdeProblem P; models EventRecordingStepper (with no
/// root events), so integrate_times(), integrate_collect() and every driver over a stepper
/// take it. The stage vectors are fixed-size when P declares a `kFixedSize` in 1..32 (as
/// slosh::ClosedLoop does for a fixed number of modes), else dynamic; all storage is made at
/// construction and step() / step_to() allocate nothing (provided the problem's rhs does not).
///
/// Lifetime: holds a pointer to `problem`, which must outlive the stepper; temporaries are
/// rejected. Failures: an exception thrown by the problem's rhs propagates unchanged (no
/// diagnosis of non-finite values; through integrate_collect() it becomes an
/// IntegrationFailure with the partial trajectory).
template <OdeProblem P>
class Rk4 {
 public:
  /// Compile-time state size of the stage vectors (Eigen::Dynamic for a dynamic-size problem).
  static constexpr int kSize = detail::fixed_problem_size<P>();

  /// @param problem  The problem; held by pointer, must outlive the stepper.
  /// @param t0       Initial time [s], finite and < options.stop_time.
  /// @param x0       Initial state, length problem.size(), all finite.
  /// @param options  Step size, stop time, output schedule; validated.
  /// @throws std::invalid_argument naming the field for invalid input.
  Rk4(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0, Rk4Options options)
      : problem_(&problem),
        options_(std::move(options)),
        work_(checked_size(problem, x0)),
        x_(x0),
        t_(t0),
        origin_(t0) {
    require_positive("step", options_.step);
    if (std::isnan(options_.stop_time))
      throw_invalid("stop_time", options_.stop_time, "must be set: there is no default end time");
    require_finite("stop_time", options_.stop_time);
    require_finite("t0", t0);
    if (!(options_.stop_time > t0)) {
      throw_invalid("stop_time", options_.stop_time,
                    "must be > t0 = " + detail::format_value(t0) + " (forward integration only)");
    }
    if (options_.max_steps <= 0)
      throw_invalid("max_steps", static_cast<double>(options_.max_steps), "must be > 0");
    detail::validate_output(options_.output);
    detail::validate_output_at(options_.output, t0, options_.stop_time);
    for (Eigen::Index i = 0; i < x_.size(); ++i) require_finite(indexed("x0", i), x_[i]);
  }
  /// Temporaries are not accepted: the stepper would hold a dangling pointer.
  Rk4(P&& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
      Rk4Options options) = delete;

  /// Current time [s].
  [[nodiscard]] double time() const noexcept { return t_; }
  /// Initial time t0 [s], the anchor of a uniform output grid.
  [[nodiscard]] double start_time() const noexcept { return origin_; }
  /// Current state at time() (a view of the stepper's buffer, valid until the next step).
  [[nodiscard]] const Eigen::VectorXd& state() const noexcept { return x_; }
  /// Steps taken since t0.
  [[nodiscard]] long steps() const noexcept { return steps_; }
  /// The (validated) options in use.
  [[nodiscard]] const Rk4Options& options() const noexcept { return options_; }
  /// Root events: always empty (Rk4 locates no roots).
  [[nodiscard]] const std::vector<RootEvent>& root_events() const noexcept { return no_roots_; }

  /// Steps of options().step from time() to `t_out`, the last one shortened to end exactly at
  /// t_out (one step when t_out - time() is within 1e-9 step of a step).
  /// @param t_out  Target time [s], time() <= t_out <= options().stop_time.
  /// @throws std::invalid_argument for a bad t_out.
  Rk4StepResult step_to(double t_out) {
    detail::validate_step_target(t_out, t_, options_.stop_time);
    const detail::WallClock clock(wall_time_);
    while (t_ < t_out) advance(t_out);
    return {t_, false, t_ == options_.stop_time};
  }

  /// Takes one step of options().step towards stop_time (shortened to end exactly there); a
  /// call at stop_time does nothing.
  Rk4StepResult step() {
    if (t_ >= options_.stop_time) return {t_, false, true};
    const detail::WallClock clock(wall_time_);
    advance(options_.stop_time);
    return {t_, false, t_ == options_.stop_time};
  }

  /// Statistics: steps, right-hand-side evaluations (4 per step), the last step size, order 4,
  /// the current time and the wall time spent stepping.
  [[nodiscard]] IntegratorStats stats() const {
    IntegratorStats s;
    s.steps = steps_;
    s.rhs_evals = 4 * steps_;
    s.total_rhs_evals = s.rhs_evals;
    s.last_step = last_step_;
    s.last_order = steps_ > 0 ? 4 : 0;
    s.current_time = t_;
    s.wall_time_seconds = wall_time_;
    return s;
  }

 private:
  static Eigen::Index checked_size(P& problem, const Eigen::Ref<const Eigen::VectorXd>& x0) {
    const auto n = static_cast<Eigen::Index>(problem.size());
    if (n <= 0) throw_invalid("problem.size()", static_cast<double>(n), "must be > 0");
    if (x0.size() != n) {
      throw_invalid("x0.size()", static_cast<double>(x0.size()),
                    "must equal the state dimension " + std::to_string(n));
    }
    return n;
  }

  /// One step towards `target` (> t_): a full step, or the last one, ending exactly there.
  void advance(double target) {
    const double remaining = target - t_;
    const bool last = remaining <= options_.step * (1.0 + 1e-9);
    const double h = last ? remaining : options_.step;
    rk4_step([this](double t, const auto& y, auto& ydot) { problem_->rhs(t, y, ydot); }, t_, x_, h,
             work_);
    t_ = last ? target : t_ + h;
    last_step_ = h;
    ++steps_;
  }

  P* problem_;
  Rk4Options options_;
  Rk4Workspace<kSize> work_;
  Eigen::VectorXd x_;
  double t_;
  double origin_;
  double last_step_ = 0.0;
  long steps_ = 0;
  double wall_time_ = 0.0;
  std::vector<RootEvent> no_roots_;
};

/// The stepper of Rk4Options (StepperOptionsFor): slosh::Rk4 for `problem` from (t0, x0).
template <OdeProblem P>
Rk4<P> make_stepper(P& problem, double t0, const Eigen::Ref<const Eigen::VectorXd>& x0,
                    const Rk4Options& options) {
  return Rk4<P>(problem, t0, x0, options);
}

}  // namespace slosh
