// SPDX-License-Identifier: MIT
// simulate(vehicle, policy, x0, options): closed-loop CVODE runs with trajectories and failures.
// The top of the integrator stack: it joins the CVODE stepper (slosh/cvode/) and the ODE room
// (slosh/ode/) with actuation and callable policies (slosh/control/), the one header of
// slosh/integrators/ that includes control/.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include <unistd.h>

#include "slosh/control/actuation.hpp"
#include "slosh/control/callable_policy.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/cvode/options.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/ode/closed_loop.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/policy.hpp"
#include "slosh/ode/result.hpp"

namespace slosh {

/// Options of simulate(): the integrator options (cvode.stop_time must be set, e.g. to a
/// preset's burn_time) and optional events.
struct SimulationOptions {
  CvodeOptions cvode{};                 ///< see CvodeOptions for every default (none for stop_time)
  std::vector<EventFunction> events{};  ///< root functions; see CvodeOptions::stop_at_root
  /// Model-validity bound on every slosh coordinate, |eta_n| <= slosh_bound (m for mass-spring
  /// s_n, rad for pendulum psi_n), e.g. a tank dimension. Samples beyond it are flagged in the
  /// trajectory: the small-amplitude equivalent model no longer describes the fuel there.
  /// Default: infinity (no check).
  double slosh_bound = std::numeric_limits<double>::infinity();
  /// Integrate the work of thrust, moment and dampers alongside the state and report the
  /// energy balance (Trajectory::energy_residual, energy_balance) when the plant has one.
  /// The work rides in CVODE's state vector, its integrand computed in the same right-hand side
  /// evaluation: it costs 3-5 % of a burn and no steps (docs/benchmarks.md section 0.7; with
  /// CvodeVector::Serial it is a CVODES quadrature, +32 %). Default true.
  bool energy_balance = true;
};

/// Options for a conservative run (no thrust, no damping: a coasting or spinning vehicle whose
/// energy and momenta are invariants), to `stop_time` [s]: Adams-Moulton formulas (orders up to
/// 12; such a run is not stiff, the slosh modes are undamped oscillators) at rtol 1e-11 and atol
/// 1e-13. Measured on the undamped two-mass AVUM vehicle without thrust, at rest and spinning at
/// 0.5 rad/s (test EnergyBalance.ConservativeOptionsConserve): the energy balance drifts
/// 1.6e-11 of the energy over 100 s and 1.3e-10 over 660 s, in half the steps of the default
/// BDF at rtol 1e-8, which drifts 6.6e-7 and 5.5e-6; linear and angular momentum drift below
/// 2e-9 of their magnitude (the pendulum of Table 4.1 alike). Other fields are the defaults
/// (output at every step unless set).
[[nodiscard]] inline SimulationOptions conservative_options(double stop_time) {
  SimulationOptions o;
  o.cvode.method = CvodeMethod::Adams;
  o.cvode.rtol = 1e-11;
  o.cvode.atol = 1e-13;
  o.cvode.stop_time = stop_time;
  return o;
}

/// The options of a run's check run: the same run with rtol, atol and atol_vector divided by
/// `factor` (default 10). The examples and the built-in campaign scenarios fly it beside every
/// run whose verdict they print, and print none where the two differ (campaign::
/// verdict_difference(); docs/theory.md, "Is a run resolved?").
/// @throws std::invalid_argument when factor is not finite and > 1.
[[nodiscard]] inline SimulationOptions tighter_tolerances(const SimulationOptions& o,
                                                          double factor = 10.0) {
  if (!(factor > 1.0) || !std::isfinite(factor))
    throw_invalid("tighter_tolerances: factor", factor, "must be finite and > 1");
  SimulationOptions t = o;
  t.cvode.rtol /= factor;
  t.cvode.atol /= factor;
  if (t.cvode.atol_vector) *t.cvode.atol_vector /= factor;
  return t;
}

/// Column names of the state of a plant (Plant::state_names()): v_x, v_z, theta, theta_dot,
/// then eta_1..eta_N named by the element kind (s_n or psi_n), their rates, then the plant's
/// own states (e.g. `gimbal_angle` of a RateLimitedGimbal).
template <Plant V>
std::vector<std::string> state_names(const V& plant) {
  return plant.state_names();
}

namespace detail {
/// This machine's physical memory [bytes] (POSIX sysconf), or +inf when it cannot be read.
inline double physical_memory_bytes() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return static_cast<double>(pages) * static_cast<double>(page);
#endif
  return std::numeric_limits<double>::infinity();
}

/// Refuses, before anything is allocated, an output schedule whose trajectory cannot fit in
/// this machine's memory (samples x (8 n + about 200) bytes: the state, the policy sample, the
/// time and the energy balance of each sample).
inline void check_trajectory_fits(const CvodeOptions& o, double t0, Eigen::Index n) {
  double samples = 0.0;
  const char* field = "output.count";
  double value = 0.0;
  if (const auto* grid = std::get_if<OutputGrid>(&o.output)) {
    samples = grid->count > 0 ? static_cast<double>(grid->count) + 1.0
                              : (o.stop_time - t0) / grid->dt + 2.0;
    field = grid->count > 0 ? "output.count" : "output.dt";
    value = grid->count > 0 ? static_cast<double>(grid->count) : grid->dt;
  } else if (std::holds_alternative<OutputEveryStep>(o.output)) {
    return;  // bounded by max_steps only as the run goes; an observer can stream it
  }
  const double bytes = samples * (8.0 * static_cast<double>(n) + 200.0);
  const double memory = physical_memory_bytes();
  if (bytes > memory) {
    throw_invalid(field, value,
                  std::string("gives ")
                      .append(format_value(samples))
                      .append(" samples, a trajectory of about ")
                      .append(format_value(std::round(bytes / 1e9)))
                      .append(" GB, more than this machine's ")
                      .append(format_value(std::round(memory / 1e9)))
                      .append(" GB of memory: use fewer output samples"));
  }
}

/// simulate() for a policy P that is callable as `p(t, x)` on the plant's state.
template <Plant V, class P, class Observer>
Trajectory simulate_policy(const V& vehicle, const P& policy, const Eigen::VectorXd& x0,
                           const SimulationOptions& options, Observer&& observer) {
  vehicle.check_state(x0, "x0");
  detail::validate_options_static(options.cvode);
  check_trajectory_fits(options.cvode, 0.0, vehicle.state_size());
  if constexpr (ClosedLoop<V, P>::kRequiredEvents) {
    // E.g. a DepletingVehicle's burn-out: past it the run would go on with a negative liquid mass.
    if (!options.cvode.stop_at_root)
      throw_invalid("cvode.stop_at_root", 0.0,
                    "must be true for a plant with required stop events (a DepletingVehicle's "
                    "burn-out, added by the closed loop: a run that went on past it would fly "
                    "with the liquid mass below the propellant table)");
    // A run that starts at or past such a stop would never see it cross zero and go on past it.
    const std::vector<EventFunction> none;
    for (const EventFunction& g : vehicle.required_events(none)) {
      const double g0 = g(0.0, x0);
      if (!(g0 > 0.0))
        throw_invalid("x0: the plant's stop event g(0, x0)", g0,
                      "must be > 0: the run starts at or past its stop (a DepletingVehicle: the "
                      "liquid mass at or below its burn-out mass, residual_mass())");
    }
  }
  ClosedLoop<V, P> loop(vehicle, policy, options.events);
  loop.set_energy_balance(options.energy_balance);
  Trajectory traj;
  traj.names = state_names(vehicle);
  traj.extra_names = policy_extra_names(policy);
  traj.limits_reported = reports_limits<P>();
  if (!(options.slosh_bound > 0.0))
    throw_invalid("SimulationOptions.slosh_bound", options.slosh_bound,
                  "must be > 0 (infinity: no check)");
  const auto layout = vehicle.layout();  // the slosh coordinates, whatever the plant appends
  constexpr bool kBalance = ClosedLoop<V, P>::kEnergyBalance;
  EnergyBalance& balance = traj.energy_balance;
  balance.available = kBalance && options.energy_balance;
  if (!kBalance) {
    balance.note = "the plant has no energy balance (energy(x) and power(x, u))";
  } else if (!options.energy_balance) {
    balance.note = "off (SimulationOptions::energy_balance = false)";
  }
  double scale = 0.0;
  Cvode<ClosedLoop<V, P>> cvode(loop, 0.0, x0, options.cvode);
  auto record = [&](double t, const Eigen::VectorXd& x) {
    PolicySample sample = sample_policy(policy, t, x);  // first: it may throw
    // What the vehicle felt (behind a servo or a delay, the gimbal angle it has).
    if constexpr (std::is_same_v<typename V::template Input<double>, Inputs<double>>) {
      sample.actual = vehicle.actual_inputs(x, sample.command);
    } else {
      sample.actual = sample.command;  // an ideal plant follows its command
    }
    if (!std::isfinite(sample.command.delta) || !std::isfinite(sample.command.M)) {
      throw NumericalError(std::string("the policy returned non-finite inputs at t = ")
                               .append(detail::format_value(t))
                               .append(" s: delta = ")
                               .append(detail::format_value(sample.command.delta))
                               .append(" rad, M = ")
                               .append(detail::format_value(sample.command.M))
                               .append(" N m"));
    }
    if (!(std::abs(sample.command.delta) <= kMaxGimbalAngle)) {
      // A finite but absurd angle (1e300 rad flew silently, issue #26): the run fails here, as
      // for a non-finite one. A limited policy (Limited, ExactInversion) clamps before this.
      throw NumericalError(std::string("the policy returned the gimbal angle delta = ")
                               .append(detail::format_value(sample.command.delta))
                               .append(" rad at t = ")
                               .append(detail::format_value(t))
                               .append(" s: |delta| must be <= pi/2 rad (a gimbal beyond 90 deg "
                                       "is not a gimbal; limit the policy, e.g. with Limited)"));
    }
    if constexpr (kBalance) {
      if (balance.available)
        record_energy_balance(traj, scale, vehicle.energy(x), cvode.quadratures()(0));
    }
    const double eta_max = layout.max_abs_coordinate(x);
    traj.t.push_back(t);
    traj.x.push_back(x);
    traj.policy.push_back(std::move(sample));
    traj.max_abs_slosh = std::max(traj.max_abs_slosh, eta_max);
    traj.slosh_out_of_bounds.push_back(eta_max > options.slosh_bound);
    if (eta_max > options.slosh_bound && std::isnan(traj.first_out_of_bounds_time))
      traj.first_out_of_bounds_time = t;
    if constexpr (!std::is_same_v<std::decay_t<Observer>, std::nullptr_t>)
      observer(t, x, traj.policy.back());
  };
  detail::integrate_into(cvode, traj, record);
  return traj;
}
}  // namespace detail

/// Simulates `vehicle` under `policy` from x0 (at t = 0) to options.cvode.stop_time.
///
/// @param observer optional callable `observer(double t, const Eigen::VectorXd& x,
///        const PolicySample& s)`, called at every sample as soon as it is computed (e.g. a
///        CsvWriter), so an interrupted run keeps what was already written.
/// @returns the Trajectory (names, samples, per-sample policy data, root times and events,
///          slosh-bound data, statistics).
/// @throws std::invalid_argument for a bad x0 (size, non-finite) or bad options (including an
///         unset options.cvode.stop_time); IntegrationFailure (an IntegrationError naming the
///         SUNDIALS flag, the time reached and the step count) with the partial trajectory when
///         CVODE fails, including when the right-hand side produces a non-finite value (an
///         exception thrown by the plant or the policy is nested in it).
template <Plant V, class P, class Observer = std::nullptr_t>
Trajectory simulate(const V& vehicle, const P& policy, const Eigen::VectorXd& x0,
                    const SimulationOptions& options = {}, Observer&& observer = nullptr) {
  if constexpr (ReportingCallable<P> && !Policy<P>) {
    return simulate(vehicle, CallablePolicy<P>(policy), x0, options,
                    std::forward<Observer>(observer));
  } else {
    constexpr bool kCallable =
        requires(const V& v, const P& p, const Eigen::VectorXd& x, Eigen::VectorXd& xd) {
      v.derivative(x, p(0.0, x), xd);
    }
    || requires(const V& v, const P& p, const Eigen::VectorXd& x, Eigen::VectorXd& xd) {
      v.derivative(0.0, x, p(0.0, x), xd);  // a time-varying plant
    };
    static_assert(
        kCallable,
        "slosh: a policy is a copyable callable `policy(double t, x)` returning the plant's "
        "inputs (slosh::Inputs<double> for a Vehicle), e.g. `[](double t, const "
        "Eigen::Ref<const Eigen::VectorXd>& x) { return slosh::Inputs<double>{delta, M}; }`, or "
        "`policy(t, x, slosh::PolicySample& report)`; a template over the state "
        "(`const Eigen::MatrixBase<D>&` returning Inputs<typename D::Scalar>) also gives the AD "
        "Jacobian");
    if constexpr (kCallable) {
      return detail::simulate_policy(vehicle, policy, x0, options,
                                     std::forward<Observer>(observer));
    } else {
      return Trajectory{};  // not reached: the static_assert above has failed
    }
  }
}

/// The thesis's way of simulating a transformed-input policy (CommandedAccelerationPlant with
/// CommandedAccelerationPolicy): the plant follows (u1, u2) exactly; delta and M are computed and
/// reported and every sample where no real gimbal angle realizes the command is flagged
/// `infeasible`. Never the default; see ExactInversion for the physical plant with actuator limits.
template <Plant V, TransformedPolicy TP, class Observer = std::nullptr_t>
Trajectory simulate_commanded_acceleration(const V& vehicle, const TP& policy,
                                           const Eigen::VectorXd& x0,
                                           const SimulationOptions& options = {},
                                           Observer&& observer = nullptr) {
  const CommandedAccelerationPlant<V> plant(vehicle);
  return simulate(plant, CommandedAccelerationPolicy<V, TP>(vehicle, policy), x0, options,
                  std::forward<Observer>(observer));
}

/// Former name of simulate_commanded_acceleration().
template <Plant V, TransformedPolicy TP, class Observer = std::nullptr_t>
[[deprecated("use simulate_commanded_acceleration")]] Trajectory simulate_ideal(
    const V& vehicle, const TP& policy, const Eigen::VectorXd& x0,
    const SimulationOptions& options = {}, Observer&& observer = nullptr) {
  return simulate_commanded_acceleration(vehicle, policy, x0, options,
                                         std::forward<Observer>(observer));
}

}  // namespace slosh
