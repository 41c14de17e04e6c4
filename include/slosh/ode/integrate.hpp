// SPDX-License-Identifier: MIT
// The drivers that run a stepper over an output schedule from outside it (in the manner of
// Boost.Odeint): integrate_times() calls an observer at every sample, integrate_collect()
// returns the Trajectory. Generic over the stepper (ode/stepper.hpp); no SUNDIALS.
#pragma once

#include <concepts>
#include <exception>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/stepper.hpp"

namespace slosh {

/// Integrates `stepper` from its current time to stop_time over `schedule`, calling
/// `observer(t, x)` at every sample: first the current point (t0 for a fresh stepper), then
/// each output time of the schedule after it, and each root event. Samples are delivered as
/// soon as they are computed, so on failure the observer has already received every accepted
/// sample. With options().stop_at_root the integration ends at the first root (its time is the
/// last sample); calling integrate_times() again continues from there (a uniform grid stays
/// anchored at start_time()). With OutputEveryStep, options().max_steps bounds the steps of
/// the whole call.
///
/// The stepper only offers step_to() and step(); the loop over the schedule lives here.
/// @param stepper   A ScheduledStepper (slosh::Cvode, slosh::Rk4).
/// @param schedule  Output schedule; validated against start_time() and stop_time
///                  (std::invalid_argument naming the field).
/// @param observer  Callable as observer(double t, const Eigen::VectorXd& x); exceptions it
///                  throws propagate unchanged.
/// @returns the stepper's statistics at the end.
/// @throws IntegrationError when the integrator fails (IntegrationError::kTooMuchWork,
///         "CV_TOO_MUCH_WORK", when the step budget of OutputEveryStep is exhausted).
template <ScheduledStepper S, class Observer>
requires std::invocable<Observer&, double, const Eigen::VectorXd&> IntegratorStats
integrate_times(S& stepper, const OutputSpec& schedule, Observer&& observer) {
  const double stop = stepper.options().stop_time;
  const OutputSchedule outputs(schedule, stepper.start_time(), stop);
  const bool stop_at_root = stepper.options().stop_at_root;
  observer(stepper.time(), stepper.state());
  if (outputs.every_step()) {
    const long steps_at_start = stepper.steps();
    const long budget = stepper.options().max_steps;
    while (stepper.time() < stop) {
      const auto r = stepper.step();
      observer(r.t, stepper.state());
      if (r.root_found && stop_at_root) break;
      if (stepper.time() < stop && stepper.steps() - steps_at_start >= budget) {
        throw IntegrationError(
            IntegrationError::kTooMuchWork, "CV_TOO_MUCH_WORK", stepper.time(), stepper.steps(),
            "max_steps = " + std::to_string(budget) +
                " internal steps taken before reaching stop_time (OutputEveryStep output)");
      }
    }
  } else {
    for (std::optional<double> next = outputs.next_after(stepper.time()); next;
         next = outputs.next_after(stepper.time())) {
      const auto r = stepper.step_to(*next);
      observer(r.t, stepper.state());
      if (r.root_found && stop_at_root) break;
    }
  }
  return stepper.stats();
}

/// integrate_times() over the stepper's own schedule, options().output.
template <ScheduledStepper S, class Observer>
requires std::invocable<Observer&, double, const Eigen::VectorXd&> IntegratorStats
integrate_times(S& stepper, Observer&& observer) {
  return integrate_times(stepper, stepper.options().output, std::forward<Observer>(observer));
}

namespace detail {

/// Runs integrate_times(stepper, record) where `record(t, x)` appends one sample to `traj`,
/// then stores the root events and the statistics in `traj`. On an IntegrationError, also
/// records the last state reached when it is later than the last sample and finite (a record
/// that throws there is ignored), and throws IntegrationFailure carrying `traj` (the cause of
/// the error stays nested).
template <EventRecordingStepper S, class Record>
void integrate_into(S& stepper, Trajectory& traj, Record&& record) {
  const auto finish = [&] {
    for (const RootEvent& e : stepper.root_events()) traj.root_times.push_back(e.t);
    traj.root_events = stepper.root_events();
    traj.stats = stepper.stats();
  };
  try {
    integrate_times(stepper, record);
  } catch (const IntegrationError& e) {
    const Eigen::VectorXd& last = stepper.state();
    if ((traj.t.empty() || stepper.time() > traj.t.back()) && last.allFinite()) {
      try {
        record(stepper.time(), last);
      } catch (...) {
        // E.g. a policy failing at the last state: keep what we have.
      }
    }
    finish();
    throw_integration_error(IntegrationFailure(e, std::move(traj)));
  } catch (...) {
    // The record itself threw (a policy's report(), a non-finite sample, an observer): not a
    // CVODE failure, but the same contract: the partial trajectory, the cause nested.
    const std::exception_ptr cause = std::current_exception();
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(cause);
    } catch (const std::exception& inner) {
      what = inner.what();
    } catch (...) {
    }
    finish();
    throw_integration_error(IntegrationFailure(
        IntegrationError(IntegrationError::kSampleFailed, "none", stepper.time(), stepper.steps(),
                         std::string("recording the sample threw: ").append(what), cause),
        std::move(traj)));
  }
  finish();
}

}  // namespace detail

/// Integrates `stepper` over its own schedule (options().output) from its current time to
/// stop_time and collects every sample.
/// @returns the Trajectory: samples `t`, `x`, statistics, root times and events (`names` and
///          the policy, output and slosh-bound members stay empty).
/// @throws IntegrationFailure (an IntegrationError) carrying the partial Trajectory when the
///         integration fails.
template <EventRecordingStepper S>
Trajectory integrate_collect(S& stepper) {
  Trajectory traj;
  detail::integrate_into(stepper, traj, [&traj](double t, const Eigen::VectorXd& x) {
    traj.t.push_back(t);
    traj.x.push_back(x);
  });
  return traj;
}

}  // namespace slosh
