// SPDX-License-Identifier: MIT
// Shared helpers of the Vega AVUM reproduction examples: options, runs, CSV files, summaries,
// plots.
//
// Conventions of every reproduction program (see docs/reproduction.md):
//   * Everything on the command line is validated before any file or directory is created; a
//     bad option prints a message naming it and exits with a non-zero status (CLI11's codes, or
//     2 for the cross-checks done here).
//   * Each run writes <out>/<run>.csv (columns: t, the state (state_names()), delta, M, the
//     controller's columns, then delta_cmd, M_cmd, saturated, infeasible, slosh_out_of_bounds).
//     A file is written under <name>.part and renamed when complete, so a file with its final
//     name is always whole; a failed run leaves nothing behind.
//   * Each program writes <out>/summary_<program>.csv (one row per run, same renaming rule) and
//     prints the same table; scripts/reproduce.sh collects all of them (reproduce_summary).
//   * Plots: examples/plots/<case>.gp run by gnuplot on the finished CSVs (one PNG per quantity),
//     unless --no-plots or gnuplot is missing.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_checks.hpp"
#include "instances/closed_loops.hpp"  // build-time device: shared instantiations
#include "plot_scripts.hpp"
#include "slosh/campaign/metrics.hpp"
#include "slosh/cvode.hpp"
#include "summary.hpp"

#ifndef SLOSH_EXAMPLES_PLOTS_DIR
#define SLOSH_EXAMPLES_PLOTS_DIR "examples/plots"
#endif

namespace slosh::examples {

namespace fs = std::filesystem;

inline constexpr double kDeg = presets::kDeg;  ///< one degree [rad]

// ------------------------------------------------------------------------------------------
// Options
// ------------------------------------------------------------------------------------------

/// The options every reproduction program takes.
struct CommonOptions {
  std::string out_dir;   ///< --out: output directory (created after validation)
  double t_end = 660.0;  ///< --t-end: final time [s] (burn time 660 s)
  double rtol = 1e-8;    ///< --rtol: CVODE relative tolerance
  double atol = 1e-10;   ///< --atol: CVODE absolute tolerance (state units)
  double dt = 0.5;  ///< --dt: output spacing after 60 s [s] (finer before, see simulation_options)
  std::string controller;         ///< --controller
  double gimbal_limit_deg = 5.0;  ///< --gimbal-limit: |delta| bound of the limited runs [deg]
  double moment_limit = 300.0;    ///< --moment-limit: |M| bound of the limited runs [N m]
  double slosh_bound = 0.0;       ///< --slosh-bound: model-validity bound (m or deg, per case)
  bool no_plots = false;          ///< --no-plots
};

/// Adds the common options to `app`. `controllers` lists the accepted --controller values
/// (including "none" and "all"); `slosh_unit` is "m" or "deg".
inline void add_common_options(CLI::App& app, CommonOptions& o,
                               const std::vector<std::string>& controllers,
                               const std::string& default_controller, double default_slosh_bound,
                               const std::string& slosh_unit) {
  o.out_dir = default_out_dir();
  o.controller = default_controller;
  o.slosh_bound = default_slosh_bound;
  app.add_option("--out", o.out_dir,
                 "output directory (created if missing; default $SLOSH_RESULTS_DIR or results)")
      ->capture_default_str();
  app.add_option("--t-end", o.t_end, "final time [s] (the burn time is 660 s)")
      ->capture_default_str()
      ->check(finite_number(0.0, 1e5, true));
  app.add_option("--rtol", o.rtol, "CVODE relative tolerance")
      ->capture_default_str()
      ->check(finite_number(0.0, 1.0, true));
  app.add_option("--atol", o.atol, "CVODE absolute tolerance (state units)")
      ->capture_default_str()
      ->check(finite_number(0.0, 1.0, true));
  app.add_option("--dt", o.dt,
                 "output spacing after t = 60 s [s] (before: log-spaced from 1e-7 s to 1 s, then "
                 "every 0.05 s)")
      ->capture_default_str()
      ->check(finite_number(1e-4, 1e4, false));
  app.add_option("--controller", o.controller, "controller to run")
      ->capture_default_str()
      ->check(CLI::IsMember(controllers));
  app.add_option("--gimbal-limit", o.gimbal_limit_deg,
                 "gimbal angle limit |delta| of the limited runs [deg]")
      ->capture_default_str()
      ->check(finite_number(0.0, 90.0, true));
  app.add_option("--moment-limit", o.moment_limit,
                 "pitching moment limit |M| of the limited runs [N m] (inf: none)")
      ->capture_default_str()
      ->check(finite_number(0.0, kInf, true, true));
  app.add_option("--slosh-bound", o.slosh_bound,
                 "model-validity bound on every slosh coordinate [" + slosh_unit + "] (tank size)")
      ->capture_default_str()
      ->check(finite_number(0.0, kInf, true, true));
  app.add_flag("--no-plots", o.no_plots, "write the CSV files only (no gnuplot)");
}

/// Cross-checks after parsing; prints the problem and returns false when there is one.
inline bool check_common(const CommonOptions& o) {
  if (o.dt > o.t_end) {
    std::cerr << "error: --dt " << o.dt << " must not exceed --t-end " << o.t_end << "\n";
    return false;
  }
  if (o.t_end / o.dt > 2e6) {
    std::cerr << "error: --t-end / --dt gives more than 2e6 output samples\n";
    return false;
  }
  if (o.out_dir.empty()) {
    std::cerr << "error: --out must not be empty\n";
    return false;
  }
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec)) {
    std::cerr << "error: --out " << o.out_dir << " exists and is not a directory\n";
    return false;
  }
  return true;
}

/// Actuator limits of the limited runs.
inline ActuatorLimits limits_of(const CommonOptions& o) {
  return {o.gimbal_limit_deg * kDeg, o.moment_limit};
}

/// Simulation options from the common options: output at log-spaced times from 1e-7 s to 1 s
/// (ten per decade: the thesis gains move v_z from 150 to below 1 m/s within 0.5 ms and the
/// moment peaks before 1e-4 s, so the samples must start well before), every min(dt, 0.05 s) up to
/// 60 s and then every dt; slosh bound in the state's units (`slosh_scale` converts the option,
/// e.g. kDeg for pendulum angles).
inline SimulationOptions simulation_options(const CommonOptions& o, double slosh_scale) {
  SimulationOptions s;
  s.cvode.rtol = o.rtol;
  s.cvode.atol = o.atol;
  s.cvode.stop_time = o.t_end;
  s.cvode.max_steps = 500000;
  std::vector<double> ts;
  const double early_end = std::min(1.0, o.t_end);
  for (int k = 0; k <= 70; ++k) {
    const double t = 1e-7 * std::pow(10.0, k / 10.0);
    if (t >= early_end) break;
    ts.push_back(t);
  }
  // The transients (thesis-gain slosh at 2.7-4.3 rad/s, attitude, saturation) are over within a
  // minute: sample them every min(dt, 0.05 s) up to 60 s, then every dt.
  const double fine = std::min(o.dt, 0.05), fine_end = std::min(60.0, o.t_end);
  for (long k = 1;; ++k) {
    const double t = static_cast<double>(k) * fine;
    if (t >= fine_end * (1.0 - 1e-12)) break;
    if (ts.empty() || t > ts.back()) ts.push_back(t);
  }
  for (long k = 1;; ++k) {
    const double t = static_cast<double>(k) * o.dt;
    if (t >= o.t_end * (1.0 - 1e-12)) break;
    if (ts.empty() || t > ts.back() * (1.0 + 1e-12)) ts.push_back(t);
  }
  s.cvode.output = OutputTimes{std::move(ts)};
  s.slosh_bound = o.slosh_bound * slosh_scale;
  return s;
}

// ------------------------------------------------------------------------------------------
// Runs, CSV files and summaries
// ------------------------------------------------------------------------------------------

/// A finished run: its file stem, how it was flown, and the trajectory.
struct Run {
  std::string name;         ///< file stem, e.g. two_mass_lyapunov_thesis
  std::string plant;        ///< "ideal" (transformed-input plant) or "physical"
  std::string description;  ///< one line: controller, tuning, limits
  Trajectory traj;
  std::string stop_note;  ///< why it stopped before --t-end (event), empty otherwise
  /// Empty when the run's verdict stands at a 10x tighter tolerance (check_verdict()); else why
  /// it does not: the run then gets no verdict and no stop note is claimed.
  std::string unresolved;
};

/// Whether the run ends with v_z and theta regulated: at most 2 % of their initial values left.
inline std::pair<bool, bool> regulated(const Trajectory& tr) {
  const Eigen::VectorXd &x0 = tr.x.front(), &x = tr.x.back();
  const auto ok = [](double end, double start) {
    return start != 0.0 ? std::abs(end / start) <= 0.02 : true;
  };
  return {ok(x(state_index::kVz), x0(state_index::kVz)),
          ok(x(state_index::kTheta), x0(state_index::kTheta))};
}

/// The events that stopped a run (index of each root that fired at its last root event).
inline std::vector<std::size_t> stop_events(const Trajectory& tr) {
  std::vector<std::size_t> fired;
  if (tr.root_events.empty()) return fired;
  const auto& d = tr.root_events.back().directions;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] != 0) fired.push_back(i);
  return fired;
}

/// Compares a run with its check run, the same run flown at a 10x tighter tolerance
/// (tighter_tolerances()): the verdict stands when both stop at the same events and agree on
/// what the verdict is made of (campaign::verdict_difference(): the end time, final attitude and
/// v_z, slosh, actuator peaks and saturated time) and on regulation. Otherwise sets
/// r.unresolved to the difference (docs/theory.md, "Is a run resolved?"). `slosh_bound` is in
/// the state's units (the simulation's bound).
inline void check_verdict(Run& r, const Trajectory& check, double slosh_bound) {
  const Eigen::Index nm = (r.traj.x.back().size() - 4) / 2;
  const Eigen::Index nc = (check.x.back().size() - 4) / 2;
  const campaign::RunMetrics a = campaign::compute_metrics(r.traj, campaign::MetricOptions{}, nm);
  const campaign::RunMetrics b = campaign::compute_metrics(check, campaign::MetricOptions{}, nc);
  const auto fired = [](const std::vector<std::size_t>& e) {
    std::string s;
    for (std::size_t i : e) s += (s.empty() ? "" : ", ") + std::to_string(i);
    return e.empty() ? std::string("none") : "event " + s;
  };
  if (stop_events(r.traj) != stop_events(check)) {
    r.unresolved = "it stops at " + fired(stop_events(r.traj)) + " here, at " +
                   fired(stop_events(check)) + " at a 10x tighter tolerance";
    return;
  }
  campaign::VerdictTolerances tol = campaign::verdict_tolerances_for(r.traj, slosh_bound);
  tol.end_slosh = stop_events(r.traj).empty();  // the verdict omits it after an event
  r.unresolved = campaign::verdict_difference(a, b, tol);
  if (!r.unresolved.empty()) return;
  if (regulated(r.traj) != regulated(check))
    r.unresolved = "v_z and theta regulated (<= 2 % left) here differ from the tighter run";
}

/// Flies `fly(options)` at `sim` and at tighter_tolerances(sim), and returns the run with its
/// verdict checked (check_verdict()). `note(trajectory)` gives the stop note (empty: none).
template <class Fly, class Note>
Run checked_run(std::string name, std::string plant, std::string description,
                const SimulationOptions& sim, Fly&& fly, Note&& note) {
  Run r{std::move(name), std::move(plant), std::move(description), fly(sim), "", ""};
  r.stop_note = note(r.traj);
  check_verdict(r, fly(tighter_tolerances(sim)), sim.slosh_bound);
  return r;
}

/// checked_run() of a run without a stop note.
template <class Fly>
Run checked_run(std::string name, std::string plant, std::string description,
                const SimulationOptions& sim, Fly&& fly) {
  return checked_run(std::move(name), std::move(plant), std::move(description), sim,
                     std::forward<Fly>(fly), [](const Trajectory&) { return std::string(); });
}

/// Time during which `flag(k)` holds (the library's metric, slosh/campaign/metrics.hpp).
using campaign::flagged_time;

/// Largest relative energy-balance residual (Trajectory::energy_balance) for which an example
/// states a verdict about its run.
inline constexpr double kResolvedResidual = campaign::kMaxResolvedEnergyResidual;

/// Is the run's energy balance off by more than kResolvedResidual (no verdict at all)?
inline bool energy_unresolved(const Run& r) {
  const EnergyBalance& b = r.traj.energy_balance;
  return b.available && !(b.max_relative_residual <= kResolvedResidual);
}

/// Does the run get no verdict: its energy balance is off, or its check run disagrees?
inline bool unresolved(const Run& r) { return energy_unresolved(r) || !r.unresolved.empty(); }

/// Summary of a run; `slosh_scale` converts state units to the reported ones (1/kDeg for
/// pendulum angles), `slosh_bound` is in reported units.
inline SummaryRow summarize(const Run& r, double slosh_scale, double slosh_bound,
                            const std::string& slosh_unit) {
  // The metrics are the library's (slosh::campaign::compute_metrics, the campaigns' too); the
  // model-validity time comes from the trajectory's own flags (simulate()'s bound).
  const Trajectory& tr = r.traj;
  const Eigen::Index nm = (tr.x.back().size() - 4) / 2;
  const campaign::RunMetrics m = campaign::compute_metrics(tr, campaign::MetricOptions{}, nm);
  SummaryRow s;
  s.run = r.name;
  s.plant = r.plant;
  s.t_reached = m.t_end;
  s.v_x = m.v_x_end;
  s.v_z = m.v_z_end;
  s.theta_deg = m.theta_end_deg;
  s.slosh_end = m.slosh_end * slosh_scale;
  s.slosh_max = m.peak_slosh * slosh_scale;
  s.slosh_bound = slosh_bound;
  s.slosh_unit = slosh_unit;
  s.out_of_bounds_s = m.out_of_bounds_s;
  s.first_out_of_bounds_s = tr.first_out_of_bounds_time;
  s.peak_delta_deg = m.peak_delta_deg;
  s.peak_M = m.peak_moment;
  s.saturated_s = m.saturated_s;
  s.infeasible_s = m.infeasible_s;
  s.steps = m.steps;
  s.rhs_calls = m.rhs_calls;
  s.wall_s = tr.stats.wall_time_seconds;
  s.energy_residual = m.energy_residual;
  s.unresolved = unresolved(r);
  return s;
}

/// What a run achieves, in words: final v_z and theta, slosh amplitude against the bound, the
/// actuators' saturated and infeasible time. A run whose energy balance is off (more than
/// kResolvedResidual) or whose verdict changes at a 10x tighter tolerance (Run::unresolved) gets
/// UNRESOLVED instead: no verdict, no stop note, only the reason and its accuracy.
inline std::string verdict(const Run& r, const SummaryRow& s) {
  std::ostringstream os;
  os << r.name << " (" << r.description << "):\n";
  // A verdict needs a resolved run. The energy balance E(t) - E(0) - W(t) is the integration
  // error: 1e-5 of the energy in play (E ~ 6e9 J for the AVUM cases: 6e4 J) is 0.4 % of the
  // transverse kinetic energy at the start (v_z = 150 m/s), below what the verdict's 2 %
  // thresholds distinguish; the default tolerances give 1e-14 to 3e-6, --rtol 1 gives 3e-2.
  // A small residual is necessary, not sufficient (a coarse run can conserve energy and still
  // be wrong): the verdict must also stand at a 10x tighter tolerance (check_verdict()).
  const EnergyBalance& b = r.traj.energy_balance;
  const auto accuracy = [&] {
    os << "  accuracy: energy balance ";
    if (b.available) {
      os << "max |E(t) - E(0) - W(t)| = " << fmt(b.max_abs_residual, 3) << " J, "
         << fmt(b.max_relative_residual, 2) << " of the energy in play.\n";
    } else {
      os << "not available (" << b.note << ").\n";
    }
  };
  if (energy_unresolved(r)) {
    os << "  by t = " << fmt(s.t_reached)
       << " s -> UNRESOLVED at this tolerance: the energy balance is off by "
       << fmt(b.max_relative_residual, 2) << " of the energy in play (> "
       << fmt(kResolvedResidual, 2) << "); no verdict: rerun with a smaller --rtol/--atol.\n";
    accuracy();
    return os.str();
  }
  if (!r.unresolved.empty()) {
    os << "  by t = " << fmt(s.t_reached)
       << " s -> UNRESOLVED at this tolerance: the verdict changes at a 10x tighter one ("
       << r.unresolved << "); no verdict: rerun with a smaller --rtol/--atol.\n";
    accuracy();
    return os.str();
  }
  if (!r.stop_note.empty())
    os << "  stopped at t = " << fmt(s.t_reached) << " s: " << r.stop_note << "\n";
  const Eigen::VectorXd& x0 = r.traj.x.front();
  const double vz0 = x0(state_index::kVz), th0 = x0(state_index::kTheta) / kDeg;
  const auto left = [](double end, double start) {
    return start != 0.0 ? 100.0 * std::abs(end / start) : 0.0;
  };
  os << "  by t = " << fmt(s.t_reached) << " s: v_z = " << fmt(s.v_z) << " m/s (from " << fmt(vz0)
     << ", " << fmt(left(s.v_z, vz0), 3) << " % left), theta = " << fmt(s.theta_deg)
     << " deg (from " << fmt(th0) << ", " << fmt(left(s.theta_deg, th0), 3) << " % left)";
  const auto [vz_ok, th_ok] = regulated(r.traj);
  os << " -> "
     << (vz_ok && th_ok ? "both regulated (<= 2 % left)"
         : vz_ok        ? "v_z regulated, theta not (<= 2 % left)"
         : th_ok        ? "theta regulated, v_z not (<= 2 % left)"
                        : "neither regulated (<= 2 % left)")
     << ".\n";
  accuracy();
  os << "  checked: the verdict stands at a 10x tighter tolerance (same events, end values, slosh "
        "and actuator figures within 1 %).\n";
  const auto inertial_z = [](const Eigen::VectorXd& x) {
    return -std::sin(x(state_index::kTheta)) * x(state_index::kVx) +
           std::cos(x(state_index::kTheta)) * x(state_index::kVz);
  };
  os << "  velocity direction: inertial transverse velocity Z = -sin(theta) v_x + cos(theta) v_z "
        "went from "
     << fmt(inertial_z(r.traj.x.front())) << " to " << fmt(inertial_z(r.traj.x.back()))
     << " m/s (v_z = theta = 0 needs Z = 0).\n";
  os << "  slosh: max |eta| = " << fmt(s.slosh_max, 3) << " " << s.slosh_unit
     << " against the bound " << fmt(s.slosh_bound, 3) << " " << s.slosh_unit;
  if (s.out_of_bounds_s > 0 || !std::isnan(s.first_out_of_bounds_s)) {
    os << ": EXCEEDED from t = " << fmt(s.first_out_of_bounds_s, 3) << " s, for "
       << fmt(s.out_of_bounds_s, 3)
       << " s -> the small-amplitude slosh model is not valid there; the result is not physical";
  } else {
    os << ": within";
  }
  // After an event (|theta| = 90 deg, burn-out) the final slosh is not judged (check_verdict()).
  if (stop_events(r.traj).empty())
    os << "; at the end " << fmt(s.slosh_end, 3) << " " << s.slosh_unit;
  os << ".\n";
  const double span = s.t_reached > 0 ? s.t_reached : 1.0;
  os << "  actuators: max |delta| = " << fmt(s.peak_delta_deg, 3)
     << " deg, max |M| = " << fmt(s.peak_M, 3) << " N m; saturated ";
  if (std::isnan(s.saturated_s))
    os << "not reported (the policy does not report its limits)";
  else
    os << fmt(s.saturated_s, 4) << " s (" << fmt(100.0 * s.saturated_s / span, 3) << " %)";
  os << ", infeasible ";
  if (std::isnan(s.infeasible_s))
    os << "not reported";
  else
    os << fmt(s.infeasible_s, 3) << " s";
  if (s.infeasible_s > 0) os << " (no real gimbal angle gives the commanded u1: not flyable)";
  os << ".\n";
  return os.str();
}

/// The status of a run's metadata: complete, stopped: <note>, or unresolved: <why>.
inline std::string run_status(const Run& r) {
  if (!r.unresolved.empty()) return "unresolved: " + r.unresolved;
  if (energy_unresolved(r))
    return "unresolved: the energy balance is off by " +
           fmt(r.traj.energy_balance.max_relative_residual, 2);
  return r.stop_note.empty() ? std::string("complete") : "stopped: " + r.stop_note;
}

/// Writes the run's CSV with the library's write_csv() (t, state, delta, M, delta_cmd, M_cmd,
/// saturated, infeasible, the controller's columns) plus the examples' slosh_out_of_bounds
/// column, and its metadata <run>.csv.meta.json (model, tolerances, status, energy balance).
inline void write_run_csv(const fs::path& dir, const Run& r, double rtol, double atol) {
  Trajectory t = r.traj;  // augmented copy
  t.extra_names.push_back("slosh_out_of_bounds");
  for (std::size_t k = 0; k < t.size(); ++k) {
    PolicySample& p = t.policy[k];
    Eigen::VectorXd e(p.extra.size() + 1);
    e << p.extra, t.slosh_out_of_bounds[k] ? 1.0 : 0.0;
    p.extra = std::move(e);
  }
  write_csv(
      (dir / (r.name + ".csv")).string(), t,
      CsvMetadata{.model = r.description, .status = run_status(r), .rtol = rtol, .atol = atol});
}

/// Writes summary_<program>.csv.
inline void write_summary_csv(const fs::path& dir, const std::string& program,
                              const std::vector<SummaryRow>& rows) {
  write_atomically(dir / ("summary_" + program + ".csv"), [&](std::ostream& os) {
    os << summary_header() << "\n";
    for (const auto& r : rows) os << summary_csv_row(r) << "\n";
  });
}

/// Writes a small key,value CSV (designs: gains, poles) atomically.
inline void write_key_values(const fs::path& path,
                             const std::vector<std::pair<std::string, double>>& kv) {
  write_atomically(path, [&](std::ostream& os) {
    os.precision(17);
    os << "key,value\n";
    for (const auto& [k, v] : kv) os << k << ',' << v << "\n";
  });
}

// ------------------------------------------------------------------------------------------
// Plots
// ------------------------------------------------------------------------------------------

/// Quotes `s` as a gnuplot single-quoted string ('' stands for ').
inline std::string gnuplot_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// Runs an external program (no shell) and returns its exit status (127: not found), in a
/// process group of its own that the library's signal handler ends and waits for before the
/// program exits (slosh::run_child_process, slosh/core/signals.hpp).
inline int run_program(const std::vector<std::string>& argv) {
  return slosh::run_child_process(argv);
}

/// Is gnuplot on the PATH?
inline bool gnuplot_available() { return run_program({"gnuplot", "-e", "exit"}) == 0; }

/// Runs examples/plots/<script> with gnuplot: dir = the output directory, runs = the run names
/// (space separated), plus extra variable assignments. Returns false (and says why) on failure.
inline bool plot(const std::string& script, const fs::path& dir,
                 const std::vector<std::string>& runs,
                 const std::vector<std::pair<std::string, std::string>>& vars = {}) {
  const fs::path path = plot_script(script, SLOSH_EXAMPLES_PLOTS_DIR);
  if (!fs::exists(path)) {
    std::cerr << "error: gnuplot script " << path << " not found\n";
    return false;
  }
  std::string joined;
  for (const auto& r : runs) joined += (joined.empty() ? "" : " ") + r;
  std::string e = "dir=" + gnuplot_quote(dir.string()) + "; runs=" + gnuplot_quote(joined);
  for (const auto& [k, v] : vars) e += "; " + k + "=" + v;
  const int rc = run_program({"gnuplot", "-e", e, path.string()});
  if (rc != 0) {
    std::cerr << "error: gnuplot " << path.string() << " failed (exit status " << rc
              << "); the CSV files are complete\n";
    return false;
  }
  return true;
}

/// Plots unless --no-plots; a missing gnuplot is reported and skipped (not an error). Passes
/// gimbal [deg], moment [N m] and bound (slosh bound, option units) to the script.
inline bool maybe_plot(const CommonOptions& o, const std::string& script,
                       const std::vector<std::string>& runs,
                       const std::vector<std::pair<std::string, std::string>>& vars = {}) {
  if (o.no_plots || runs.empty()) return true;
  if (!gnuplot_available()) {
    std::cout << "gnuplot not found: plots skipped (install gnuplot-nox)\n";
    return true;
  }
  std::vector<std::pair<std::string, std::string>> all{
      {"gimbal", fmt(o.gimbal_limit_deg, 10)},
      {"moment", std::isinf(o.moment_limit) ? std::string("1e300") : fmt(o.moment_limit, 10)},
      {"bound", std::isinf(o.slosh_bound) ? std::string("1e300") : fmt(o.slosh_bound, 10)}};
  all.insert(all.end(), vars.begin(), vars.end());
  const bool ok = plot(script, o.out_dir, runs, all);
  if (ok)
    std::cout << "plots: " << script << " -> " << o.out_dir << "/"
              << "*.png\n";
  return ok;
}

// ------------------------------------------------------------------------------------------
// Program skeleton
// ------------------------------------------------------------------------------------------

/// Creates the output directory, after validating the CVODE options the runs will use (a
/// refused run leaves no output folder behind). Throws std::invalid_argument naming the bad
/// option, std::runtime_error when the directory cannot be made.
inline void make_out_dir(const CommonOptions& o) {
  slosh::detail::validate_options_static(simulation_options(o, 1.0).cvode);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir))
    throw std::runtime_error("cannot create the output directory '" + o.out_dir + "'");
}

/// Runs `body` and turns exceptions into a message and exit status 1.
inline int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const IntegrationFailure& e) {
    std::cerr << "error: simulation failed: " << e.what() << " (partial trajectory up to t = "
              << (e.partial().t.empty() ? 0.0 : e.partial().t.back())
              << " s; no file written for this run)\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  }
  return 1;
}

/// Records, writes and reports finished runs: CSV per run, summary file and table, verdicts.
class Reporter {
 public:
  Reporter(const CommonOptions& o, std::string program, double slosh_scale, std::string slosh_unit)
      : o_(o),
        program_(std::move(program)),
        slosh_scale_(slosh_scale),
        unit_(std::move(slosh_unit)) {}

  /// Writes the run's CSV and keeps its summary row.
  void add(const Run& r) {
    write_run_csv(o_.out_dir, r, o_.rtol, o_.atol);
    rows_.push_back(summarize(r, slosh_scale_, o_.slosh_bound, unit_));
    verdicts_.push_back(verdict(r, rows_.back()));
    std::cout << "wrote " << (fs::path(o_.out_dir) / (r.name + ".csv")).string() << " ("
              << r.traj.size() << " samples)\n";
  }

  /// Writes summary_<program>.csv and prints the table and the verdicts.
  void finish() {
    if (rows_.empty()) return;
    write_summary_csv(o_.out_dir, program_, rows_);
    std::cout << "\nWhat each run achieves:\n";
    for (const auto& v : verdicts_) std::cout << v;
    std::vector<std::vector<std::string>> table{table_header()};
    for (const auto& r : rows_) table.push_back(table_row(r));
    std::cout << "\nSummary (" << program_
              << "): values at the end of each run; |eta| = largest slosh coordinate\n";
    print_summary_table(std::cout, table);
  }

  const std::vector<SummaryRow>& rows() const { return rows_; }

 private:
  const CommonOptions& o_;
  std::string program_;
  double slosh_scale_;
  std::string unit_;
  std::vector<SummaryRow> rows_;
  std::vector<std::string> verdicts_;
};

/// Prints a matrix with a title, one row per line.
inline void print_matrix(std::ostream& os, const std::string& title, const Eigen::MatrixXd& m,
                         int precision = 5) {
  os << title << "\n";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    os << "  [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%*.*g", precision + 7, precision, m(i, j));
      os << buf;
    }
    os << " ]\n";
  }
}

/// "a + bi" with a given precision.
inline std::string complex_str(std::complex<double> z, int digits = 5) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*g %c %.*gi", digits, z.real(), z.imag() < 0 ? '-' : '+',
                digits, std::abs(z.imag()));
  return buf;
}

}  // namespace slosh::examples
