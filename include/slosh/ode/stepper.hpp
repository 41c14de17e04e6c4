// SPDX-License-Identifier: MIT
// What a stepper offers the drivers of ode/integrate.hpp (ScheduledStepper), and how options
// name their stepper (make_stepper, StepperOptionsFor). slosh::Cvode (slosh/cvode/) and
// slosh::Rk4 (ode/rk4.hpp) model them. No SUNDIALS.
#pragma once

#include <concepts>
#include <vector>

#include <Eigen/Core>

#include "slosh/ode/problem.hpp"
#include "slosh/ode/result.hpp"

namespace slosh {

/// What integrate_times() needs of a stepper (slosh::Cvode and slosh::Rk4 model it):
/// - `s.time()` current time [s], `s.state()` the state there (an Eigen::VectorXd);
/// - `s.start_time()` the t0 of the last construction / reinit [s] (the grid anchor);
/// - `s.options()` with `stop_time` [s], `stop_at_root` and `max_steps`;
/// - `s.steps()` internal steps taken since t0; `s.stats()` the statistics;
/// - `s.step_to(t_out)` advances to t_out or to the first root before it, and `s.step()` takes
///   one internal step towards stop_time (or stops at a root inside it); both return an object
///   with the time reached `t` [s] and `root_found`.
template <class S>
concept ScheduledStepper = requires(S& s, const S& cs, double t) {
  { cs.time() } -> std::convertible_to<double>;
  { cs.start_time() } -> std::convertible_to<double>;
  { cs.state() } -> std::convertible_to<const Eigen::VectorXd&>;
  { cs.options().stop_time } -> std::convertible_to<double>;
  { cs.options().stop_at_root } -> std::convertible_to<bool>;
  { cs.options().max_steps } -> std::convertible_to<long>;
  { cs.steps() } -> std::convertible_to<long>;
  { cs.stats() } -> std::convertible_to<IntegratorStats>;
  { s.step_to(t).t } -> std::convertible_to<double>;
  { s.step_to(t).root_found } -> std::convertible_to<bool>;
  { s.step().t } -> std::convertible_to<double>;
  { s.step().root_found } -> std::convertible_to<bool>;
};

/// A ScheduledStepper that also lists the root events met since t0, `s.root_events()` (a
/// std::vector<RootEvent>, empty for a stepper that locates no roots): what integrate_collect()
/// needs to fill a whole Trajectory.
template <class S>
concept EventRecordingStepper = ScheduledStepper<S> && requires(const S& cs) {
  { cs.root_events() } -> std::convertible_to<const std::vector<RootEvent>&>;
};

/// Options that name their stepper: `make_stepper(problem, t0, x0, options)`, found by
/// argument-dependent lookup, builds an EventRecordingStepper for the OdeProblem `problem`
/// from (t0, x0) (slosh::CvodeOptions gives a slosh::Cvode, slosh::Rk4Options a slosh::Rk4).
/// The stepper holds `problem` by reference. Drivers that build their own problem
/// (excitation::simulate_tank) take any such options.
template <class O, class P>
concept StepperOptionsFor = OdeProblem<P> &&
    requires(P& p, double t0, const Eigen::VectorXd& x0, const O& o) {
  { make_stepper(p, t0, x0, o) } -> EventRecordingStepper;
};

}  // namespace slosh
