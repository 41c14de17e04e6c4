// SPDX-License-Identifier: MIT
// Metrics of one closed-loop run, computed from its trajectory: what a dispersion campaign
// judges a controller by (peak gimbal angle, time in saturation, peak slosh against the
// model-validity bound, attitude and transverse-velocity error at the end, settling times,
// integrator statistics), and the run's status. The example programs' summary rows use them too.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/core/state_layout.hpp"
#include "slosh/integrators/result.hpp"

namespace slosh::campaign {

/// How a run ended, in the order of the outputs. A run that failed has the status of its failure;
/// a completed run the first of completed_status() that applies.
enum class RunStatus {
  kOk = 0,                 ///< reached the end inside the model's validity, every command realized
  kInfeasibleCommand,      ///< some sample asked for a gimbal angle no real angle realizes
  kModelValidityExceeded,  ///< some |eta_n| beyond the scenario's slosh bound
  kBurnOut,                ///< the propellant ran out before the end (a depleting plant's event)
  /// The verdict changes when the run is flown again at a 10x tighter tolerance (the scenario's
  /// check run, Scenario::check): the run is too coarse to judge, so it has no verdict and its
  /// metrics do not enter the statistics (verdict_difference(), docs/theory.md).
  kUnresolved,
  kIntegrationFailure,  ///< CVODE failed (flag and time in the record)
  kInvalidParameters,   ///< the drawn values make no valid model (e.g. a negative mass)
  kError,               ///< any other exception thrown by the run
};

/// Number of RunStatus values.
inline constexpr int kRunStatusCount = 8;

/// The status's name in the outputs: ok, infeasible_command, model_validity_exceeded,
/// burn_out, unresolved, integration_failure, invalid_parameters, error.
[[nodiscard]] inline const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kInfeasibleCommand:
      return "infeasible_command";
    case RunStatus::kModelValidityExceeded:
      return "model_validity_exceeded";
    case RunStatus::kBurnOut:
      return "burn_out";
    case RunStatus::kUnresolved:
      return "unresolved";
    case RunStatus::kIntegrationFailure:
      return "integration_failure";
    case RunStatus::kInvalidParameters:
      return "invalid_parameters";
    case RunStatus::kError:
      return "error";
  }
  return "?";
}

/// Thresholds of the settling-time metrics.
struct MetricOptions {
  double theta_tolerance = 0.1 * std::numbers::pi / 180.0;       ///< |theta| band [rad] (0.1 deg)
  double vz_tolerance = 0.1;                                     ///< |v_z| band [m/s]
  double slosh_bound = std::numeric_limits<double>::infinity();  ///< [m or rad], > 0
};

/// The metrics of one run. Angles in degrees, as the outputs report them; slosh amplitudes in
/// the state's units (m for mass-spring modes, rad for pendulums).
struct RunMetrics {
  double t_end = 0;             ///< time reached [s]
  double theta_end_deg = 0;     ///< attitude at the end [deg] (the reference is 0)
  double theta_dot_end = 0;     ///< pitch rate at the end [rad/s]
  double v_z_end = 0;           ///< transverse velocity at the end [m/s]
  double v_x_end = 0;           ///< axial velocity at the end [m/s]
  double slosh_end = 0;         ///< max_n |eta_n| at the end
  double peak_slosh = 0;        ///< max over samples of max_n |eta_n|
  double peak_slosh_ratio = 0;  ///< peak_slosh / slosh bound (0 with no bound)
  /// Time with some |eta_n| beyond the bound [s]: from the trajectory's own flags
  /// (Trajectory::slosh_out_of_bounds, set by simulate() with SimulationOptions::slosh_bound)
  /// when it has them, else against MetricOptions::slosh_bound.
  double out_of_bounds_s = 0;
  double peak_delta_deg = 0;  ///< max |gimbal angle the vehicle felt| [deg] (felt_inputs():
                              ///< behind a rate-limited servo, its actual angle)
  double peak_moment = 0;     ///< max |pitching moment the vehicle felt| [N m]
  /// Time in which a limit changed the command [s]; NaN ("not reported") when the policy does
  /// not report its limits (Trajectory::limits_reported: e.g. a plain lambda that clamps itself).
  double saturated_s = 0;
  /// Time in which the command had no real gimbal angle [s]; NaN as saturated_s.
  double infeasible_s = 0;
  /// Time after which |theta| stays within MetricOptions::theta_tolerance [s] (0 if it always
  /// was; NaN if it is outside at the last sample).
  double settle_theta_s = 0;
  /// Time after which |v_z| stays within MetricOptions::vz_tolerance [s] (as settle_theta_s).
  double settle_vz_s = 0;
  long steps = 0;                ///< CVODE steps
  long rhs_calls = 0;            ///< right-hand-side calls, Jacobian ones included
  long jacobian_evals = 0;       ///< Jacobian evaluations
  long error_test_failures = 0;  ///< local error test failures
  /// The energy balance's max |E(t) - E(0) - W(t)| relative to the energies in play (NaN when
  /// the run has none): the integration error of the run.
  double energy_residual = std::numeric_limits<double>::quiet_NaN();
};

/// Time during which `flag(k)` holds, counting each sample for the interval to the next one.
template <class Flag>
double flagged_time(const Trajectory& tr, Flag&& flag) {
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < tr.size(); ++k)
    if (flag(k)) total += tr.t[k + 1] - tr.t[k];
  return total;
}

/// The first time after which |value(k)| <= tol at every sample (0 if always, NaN if not at the
/// last sample).
template <class Value>
double settling_time(const Trajectory& tr, double tol, Value&& value) {
  if (tr.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  std::size_t k = tr.size();
  while (k > 0 && std::abs(value(k - 1)) <= tol) --k;
  if (k == tr.size()) return std::numeric_limits<double>::quiet_NaN();
  return k == 0 ? tr.t.front() : tr.t[k];
}

/// The metrics of a trajectory of a vehicle's closed loop (state layout v_x, v_z, theta,
/// theta_dot, q_1..q_nq, rates, then the plant's own states); `modes` is the number of slosh
/// coordinates nq (StateLayout::coordinate_count(); see the StateLayout overload).
/// @throws std::invalid_argument when the trajectory is empty or its states are shorter than 6.
[[nodiscard]] inline RunMetrics compute_metrics(const Trajectory& tr, const MetricOptions& o,
                                                Eigen::Index modes) {
  if (tr.size() == 0) throw std::invalid_argument("compute_metrics: the trajectory is empty");
  if (modes < 1 || tr.x.back().size() < Planar::kRigidStates + 2 * modes)
    throw std::invalid_argument("compute_metrics: modes = " + std::to_string(modes) +
                                " does not fit states of size " +
                                std::to_string(tr.x.back().size()));
  using si = Planar;
  constexpr double deg = 180.0 / std::numbers::pi;
  RunMetrics m;
  const Eigen::VectorXd& x = tr.x.back();
  m.t_end = tr.t.back();
  m.theta_end_deg = x(si::kTheta) * deg;
  m.theta_dot_end = x(si::kThetaDot);
  m.v_z_end = x(si::kVz);
  m.v_x_end = x(si::kVx);
  m.slosh_end = x.segment(Planar::kRigidStates, modes).cwiseAbs().maxCoeff();
  for (const Eigen::VectorXd& s : tr.x)
    m.peak_slosh =
        std::max(m.peak_slosh, s.segment(Planar::kRigidStates, modes).cwiseAbs().maxCoeff());
  const bool bounded = std::isfinite(o.slosh_bound);
  m.peak_slosh_ratio = bounded ? m.peak_slosh / o.slosh_bound : 0.0;
  if (tr.slosh_out_of_bounds.size() == tr.size()) {  // simulate() flagged them (its bound)
    m.out_of_bounds_s = flagged_time(
        tr, [&](std::size_t k) { return static_cast<bool>(tr.slosh_out_of_bounds[k]); });
  } else if (bounded) {
    m.out_of_bounds_s = flagged_time(tr, [&](std::size_t k) {
      return tr.x[k].segment(Planar::kRigidStates, modes).cwiseAbs().maxCoeff() > o.slosh_bound;
    });
  }
  for (const PolicySample& p : tr.policy) {
    const Inputs<double>& felt = felt_inputs(p);
    m.peak_delta_deg = std::max(m.peak_delta_deg, std::abs(felt.delta) * deg);
    m.peak_moment = std::max(m.peak_moment, std::abs(felt.M));
  }
  if (!tr.limits_reported) {
    m.saturated_s = m.infeasible_s = std::numeric_limits<double>::quiet_NaN();
  } else if (tr.policy.size() == tr.size()) {
    m.saturated_s = flagged_time(tr, [&](std::size_t k) { return tr.policy[k].saturated; });
    m.infeasible_s = flagged_time(tr, [&](std::size_t k) { return tr.policy[k].infeasible; });
  }
  m.settle_theta_s =
      settling_time(tr, o.theta_tolerance, [&](std::size_t k) { return tr.x[k](si::kTheta); });
  m.settle_vz_s =
      settling_time(tr, o.vz_tolerance, [&](std::size_t k) { return tr.x[k](si::kVz); });
  m.steps = tr.stats.steps;
  m.rhs_calls = tr.stats.total_rhs_evals;
  m.jacobian_evals = tr.stats.jac_evals;
  m.error_test_failures = tr.stats.error_test_failures;
  m.energy_residual = tr.energy_balance.max_relative_residual;
  return m;
}

/// compute_metrics() with the slosh coordinates of the plant's StateLayout (plant.layout()).
[[nodiscard]] inline RunMetrics compute_metrics(const Trajectory& tr, const MetricOptions& o,
                                                const StateLayout<Planar>& layout) {
  return compute_metrics(tr, o, layout.coordinate_count());
}

/// The status of a run that completed (no exception): model-validity exceeded, then infeasible
/// command, then burn-out when `burned_out`, else ok. A breach of the slosh bound or a command
/// no gimbal angle realizes is a verdict on the run that a burn-out must not hide (issue #26:
/// draining runs that breached the bound were reported as burn_out only).
[[nodiscard]] inline RunStatus completed_status(const RunMetrics& m, bool burned_out) {
  if (m.out_of_bounds_s > 0.0 || m.peak_slosh_ratio > 1.0) return RunStatus::kModelValidityExceeded;
  if (m.infeasible_s > 0.0) return RunStatus::kInfeasibleCommand;
  if (burned_out) return RunStatus::kBurnOut;
  return RunStatus::kOk;
}

/// How closely a run and its check run (the same run at a 10x tighter tolerance) must agree for
/// the run's verdict to stand (verdict_difference()). A quantity a and its check value b agree
/// when |a - b| <= relative max(|a|, |b|) + the quantity's floor.
struct VerdictTolerances {
  /// Relative agreement of every judged quantity: 1 %, finer than the 2 % thresholds the
  /// examples' verdicts distinguish and than the 3 significant digits they print.
  double relative = 1e-2;
  /// Agreement of the end time, where an event (burn-out, loss of attitude) stops a run:
  /// |a - b| <= 1e-3 max(|a|, |b|) + end_time [s]. Root finding places an event to within the
  /// integration error, far inside this.
  double end_time = 1e-3;
  /// Floor of the durations (saturated, infeasible, beyond the bound) [s]:
  /// they are sums of sample intervals, so a switch that moves past a sample changes them by one
  /// interval. verdict_tolerances_for() gives switch_interval().
  double duration = 0.0;
  double angle_deg = 1e-3;  ///< floor of the attitude and gimbal angles [deg]
  double velocity = 1e-3;   ///< floor of the transverse velocity [m/s]
  double slosh = 1e-6;      ///< floor of the slosh amplitudes [m or rad]
  double moment = 1e-3;     ///< floor of the pitching moment [N m]
  /// Judge the slosh amplitude at the end. Not meaningful where an event stops a diverging run
  /// (|theta| = 90 deg): there the slosh changes by tens of percent within the event time's own
  /// error, so a program that stops runs at such events sets it false and does not report it.
  bool end_slosh = true;
};

/// The largest sample interval next to a switch of a judged flag (saturated, infeasible, beyond
/// the slosh bound) [s]: how much a duration summed over samples changes when one switch moves
/// past a sample (0 when no flag switches).
[[nodiscard]] inline double switch_interval(const Trajectory& tr) {
  const bool policy = tr.policy.size() == tr.size();
  const bool bound = tr.slosh_out_of_bounds.size() == tr.size();
  const auto flags = [&](std::size_t k) {
    return std::array<bool, 3>{policy && tr.policy[k].saturated, policy && tr.policy[k].infeasible,
                               bound && tr.slosh_out_of_bounds[k]};
  };
  double h = 0.0;
  for (std::size_t k = 1; k < tr.size(); ++k) {
    if (flags(k) == flags(k - 1)) continue;
    h = std::max(h, tr.t[k] - tr.t[k - 1]);
    if (k + 1 < tr.size()) h = std::max(h, tr.t[k + 1] - tr.t[k]);
  }
  return h;
}

/// The energy residual (RunMetrics::energy_residual) above which a run is not resolved,
/// whatever its check run says: 1e-5 of the energy in play (for the AVUM cases, E ~ 6e9 J, that
/// is 6e4 J, 0.4 % of the transverse kinetic energy at the start), below what the verdicts'
/// 2 % thresholds distinguish. Necessary, not sufficient (docs/theory.md, section 12).
inline constexpr double kMaxResolvedEnergyResidual = 1e-5;

/// The tolerances for judging a run whose trajectory is `tr` (verdict_difference()): durations
/// to the largest sample interval next to a switch of a flag (switch_interval()), the slosh to 1e-3
/// of the bound (when finite), the final transverse velocity to 1e-4 of its initial value (at least
/// 1e-3 m/s: the verdicts judge v_z against its start, e.g. "2 % left", so a residual of 0.8 m/s
/// out of 350 m/s that moves by 0.03 m/s is resolved).
[[nodiscard]] inline VerdictTolerances verdict_tolerances_for(
    const Trajectory& tr, double slosh_bound = std::numeric_limits<double>::infinity()) {
  VerdictTolerances tol;
  tol.duration = switch_interval(tr);
  if (std::isfinite(slosh_bound) && slosh_bound > 0) tol.slosh = 1e-3 * slosh_bound;
  if (tr.size() > 0 && tr.x.front().size() > Planar::kVz)
    tol.velocity = std::max(tol.velocity, 1e-4 * std::abs(tr.x.front()(Planar::kVz)));
  return tol;
}

/// Whether a run's verdict stands: compares the metrics a verdict is made of (the end time, the
/// final attitude and transverse velocity, the peak and final slosh, the time beyond the slosh
/// bound, the peak gimbal angle and moment, the saturated and infeasible time, and whether each
/// of the last three happened at all) between the run and its check run, flown again at a
/// tighter tolerance. Returns an empty string when they agree, else the first difference,
/// named ("peak_slosh: 1.01 here, 0.152 at the tighter tolerance"). A NaN ("not reported")
/// agrees with NaN only. The energy residual is not compared: it is necessary, not sufficient
/// (issue #26); docs/theory.md, "Is a run resolved?", gives the argument.
[[nodiscard]] inline std::string verdict_difference(const RunMetrics& run, const RunMetrics& check,
                                                    const VerdictTolerances& tol = {}) {
  const auto differs_by = [](double a, double b, double relative, double floor) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) != std::isnan(b);
    if (std::isinf(a) || std::isinf(b)) return a != b;
    return std::abs(a - b) > relative * std::max(std::abs(a), std::abs(b)) + floor;
  };
  const auto differs = [&](double a, double b, double floor) {
    return differs_by(a, b, tol.relative, floor);
  };
  const auto say = [](const char* name, double a, double b) {
    return std::string(name) + ": " + slosh::detail::format_value(a) + " here, " +
           slosh::detail::format_value(b) + " at the tighter tolerance";
  };
  const auto happened = [](double d) { return d > 0.0; };
  for (const auto& [name, a, b] :
       {std::tuple{"out_of_bounds_s", run.out_of_bounds_s, check.out_of_bounds_s},
        std::tuple{"infeasible_s", run.infeasible_s, check.infeasible_s},
        std::tuple{"saturated_s", run.saturated_s, check.saturated_s}})
    if (!std::isnan(a) && !std::isnan(b) && happened(a) != happened(b)) return say(name, a, b);
  if (differs_by(run.t_end, check.t_end, 1e-3, tol.end_time))
    return say("t_end_s", run.t_end, check.t_end);
  const struct {
    const char* name;
    double a, b, floor;
  } judged[] = {
      {"theta_end_deg", run.theta_end_deg, check.theta_end_deg, tol.angle_deg},
      {"v_z_end_mps", run.v_z_end, check.v_z_end, tol.velocity},
      {"peak_slosh", run.peak_slosh, check.peak_slosh, tol.slosh},
      {"slosh_end", run.slosh_end, check.slosh_end, tol.slosh},
      {"out_of_bounds_s", run.out_of_bounds_s, check.out_of_bounds_s, tol.duration},
      {"peak_delta_deg", run.peak_delta_deg, check.peak_delta_deg, tol.angle_deg},
      {"peak_moment_Nm", run.peak_moment, check.peak_moment, tol.moment},
      {"saturated_s", run.saturated_s, check.saturated_s, tol.duration},
      {"infeasible_s", run.infeasible_s, check.infeasible_s, tol.duration},
  };
  for (const auto& q : judged) {
    if (!tol.end_slosh && std::string_view(q.name) == "slosh_end") continue;
    if (differs(q.a, q.b, q.floor)) return say(q.name, q.a, q.b);
  }
  return {};
}

/// The metrics' names in the outputs (CSV columns, JSON keys), with their units, in the order of
/// metric_values().
[[nodiscard]] inline const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {
      "t_end_s",         "theta_end_deg",  "theta_dot_end_radps", "v_z_end_mps",
      "v_x_end_mps",     "slosh_end",      "peak_slosh",          "peak_slosh_ratio",
      "out_of_bounds_s", "peak_delta_deg", "peak_moment_Nm",      "saturated_s",
      "infeasible_s",    "settle_theta_s", "settle_vz_s",         "steps",
      "rhs_calls",       "jacobian_evals", "error_test_failures", "energy_residual_rel"};
  return names;
}

/// The metrics as numbers, in the order of metric_names().
[[nodiscard]] inline std::vector<double> metric_values(const RunMetrics& m) {
  return {m.t_end,
          m.theta_end_deg,
          m.theta_dot_end,
          m.v_z_end,
          m.v_x_end,
          m.slosh_end,
          m.peak_slosh,
          m.peak_slosh_ratio,
          m.out_of_bounds_s,
          m.peak_delta_deg,
          m.peak_moment,
          m.saturated_s,
          m.infeasible_s,
          m.settle_theta_s,
          m.settle_vz_s,
          static_cast<double>(m.steps),
          static_cast<double>(m.rhs_calls),
          static_cast<double>(m.jacobian_evals),
          static_cast<double>(m.error_test_failures),
          m.energy_residual};
}

/// The inverse of metric_values().
/// @throws std::invalid_argument when v has the wrong size.
[[nodiscard]] inline RunMetrics metrics_from_values(const std::vector<double>& v) {
  if (v.size() != metric_names().size())
    throw std::invalid_argument("metrics_from_values: " + std::to_string(v.size()) +
                                " values for " + std::to_string(metric_names().size()) +
                                " metrics");
  RunMetrics m;
  std::size_t i = 0;
  for (double* p :
       {&m.t_end, &m.theta_end_deg, &m.theta_dot_end, &m.v_z_end, &m.v_x_end, &m.slosh_end,
        &m.peak_slosh, &m.peak_slosh_ratio, &m.out_of_bounds_s, &m.peak_delta_deg, &m.peak_moment,
        &m.saturated_s, &m.infeasible_s, &m.settle_theta_s, &m.settle_vz_s})
    *p = v[i++];
  for (long* p : {&m.steps, &m.rhs_calls, &m.jacobian_evals, &m.error_test_failures})
    *p = static_cast<long>(v[i++]);
  m.energy_residual = v[i];
  return m;
}

}  // namespace slosh::campaign
