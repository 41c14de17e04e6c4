// SPDX-License-Identifier: MIT
// Monte Carlo dispersion campaigns: a scenario (a vehicle, its controller and its run as a
// function of named parameters), a DispersionSpec, and run_campaign(), which draws every run's
// values from (seed, run index), flies the runs on a pool of threads, and records each run's
// metrics and status. A failing run never stops a campaign: it is recorded with its reason.
// Results do not depend on the number of threads (or, with campaign/mpi.hpp, of processes).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/campaign/dispersion.hpp"
#include "slosh/campaign/metrics.hpp"
#include "slosh/campaign/statistics.hpp"
#include "slosh/integrators/result.hpp"

namespace slosh::campaign {

/// A parameter a scenario can disperse: its name, nominal value and unit.
struct Parameter {
  std::string name;         ///< e.g. "body.F", "modes[0].omega", "x0.theta"
  double nominal = 0.0;     ///< the value of the undispersed run
  std::string unit;         ///< SI unit, e.g. "N", "rad/s", "1"
  std::string description;  ///< one line
};

/// What a scenario's run returns.
struct RunOutcome {
  Trajectory trajectory;
  bool burned_out = false;  ///< the run ended at a burn-out event (a depleting plant)
};

/// A scenario: how one run is flown from the values of its parameters.
///
/// `run` receives one value per entry of `parameters`, in that order: the nominal value, or the
/// run's draw when the parameter is dispersed. It is called concurrently from several threads
/// and must be thread-safe (build the vehicle and policy from the values inside the call, share
/// only read-only data). It may throw: the run is then recorded as failed, with the reason.
struct Scenario {
  std::string name;         ///< e.g. "two_mass_lyapunov"
  std::string description;  ///< one line
  std::vector<Parameter> parameters;
  /// number of slosh coordinates nq of the plant's state (its layout().coordinate_count(); the
  /// number of modes for one-coordinate elements), for the metrics
  Eigen::Index modes = 0;
  std::string slosh_unit = "m";  ///< unit of the slosh coordinates: "m" or "rad"
  MetricOptions metrics;         ///< slosh bound and settling bands
  /// Times of the envelope samples (theta, delta, slosh amplitude per run) [s], increasing.
  std::vector<double> envelope_times;
  std::function<RunOutcome(std::span<const double> values)> run;
  /// Optional, and set by the built-in scenarios (ScenarioOptions::check_verdicts): the same run
  /// flown at a 10x tighter tolerance. run_one() then flies it too and reports a run whose status
  /// or judged metrics change (verdict_difference()) as RunStatus::kUnresolved, so that no
  /// verdict comes from a run too coarse to give it (issue #26; docs/theory.md, section 12). It
  /// makes a campaign about 2.5x as costly. Without it only the energy gate applies (a residual
  /// above kMaxResolvedEnergyResidual is unresolved), and summary.json says
  /// "verdicts_checked": false.
  std::function<RunOutcome(std::span<const double> values)> check;
  /// Optional: checks a set of values without flying (builds the model and throws
  /// std::invalid_argument naming the parameter, e.g. "modes[0].zeta = -0.1: must be >= 0").
  /// validate_campaign() calls it with the nominal values and every `fixed` dispersion applied,
  /// so that a fixed value no model accepts is refused before any run instead of failing all.
  std::function<void(std::span<const double> values)> validate;

  /// Optional, for a plant whose state is not the planar layout (v_x, v_z, theta, theta_dot,
  /// slosh coordinates, rates), e.g. the spatial vehicle (slosh/spatial/campaign.hpp): how its
  /// runs are measured. Each member left empty keeps the planar default, which reads the planar
  /// layout: a plant off that layout sets all three (CampaignMeasures::install does).
  struct Measures {
    /// The metrics of a trajectory (default compute_metrics(tr, metrics, modes)). The fields keep
    /// their meaning as far as the plant allows; the scenario documents its reading of them.
    std::function<RunMetrics(const Trajectory&)> metrics;
    /// The envelope samples, kEnvelopeCount blocks of envelope_times.size() values in the order
    /// of kEnvelopeQuantities (default: theta [deg], the felt gimbal angle [deg], max |eta_n|).
    std::function<std::vector<float>(const Trajectory&)> envelope;
    /// The tolerances of the verdict check (default verdict_tolerances_for(tr, slosh_bound)).
    std::function<VerdictTolerances(const Trajectory&)> tolerances;
  } measures;

  /// Position of the parameter called `name`, or -1.
  [[nodiscard]] long find(std::string_view parameter) const {
    for (std::size_t i = 0; i < parameters.size(); ++i)
      if (parameters[i].name == parameter) return static_cast<long>(i);
    return -1;
  }
};

/// Checks that every dispersed parameter is one of the scenario's.
/// @throws std::invalid_argument naming the unknown parameter and listing the known ones.
inline void check_parameters(const Scenario& s, const DispersionSpec& spec) {
  for (const Dispersion& d : spec.items()) {
    if (s.find(d.parameter) >= 0) continue;
    std::string known;
    for (const Parameter& p : s.parameters) known += (known.empty() ? "" : ", ") + p.name;
    throw std::invalid_argument("dispersions[" + d.parameter +
                                "]: unknown parameter of scenario '" + s.name +
                                "' (its parameters: " + known + ")");
  }
}

/// The envelope quantities recorded per run at Scenario::envelope_times.
inline constexpr const char* kEnvelopeQuantities[] = {"theta_deg", "delta_deg", "slosh"};
inline constexpr std::size_t kEnvelopeCount = std::size(kEnvelopeQuantities);

/// The record of one run.
struct RunRecord {
  std::uint64_t index = 0;  ///< run index k: its draws depend on (seed, k) only
  RunStatus status = RunStatus::kOk;
  std::string reason;  ///< empty for ok; else why (the exception's message, the event)
  int cvode_flag = 0;  ///< the CVODE flag of an integration failure (0 otherwise)
  double failure_time = std::numeric_limits<double>::quiet_NaN();  ///< its time [s]
  std::vector<double> drawn;  ///< the run's value of each dispersion, in the spec's order
  bool has_metrics = false;   ///< metrics are those of a completed run
  RunMetrics metrics;
  /// theta [deg], applied delta [deg] and max_n |eta_n| at each envelope time,
  /// quantity-major (kEnvelopeCount x times); NaN after the run's last sample. Single
  /// precision: 12 bytes per time and run.
  std::vector<float> envelope;

  /// True for the statuses of a run that reached its end (ok, infeasible command, model validity
  /// exceeded, burn-out): its metrics enter the statistics. An unresolved run has metrics (in
  /// runs.csv, for diagnosis) but is not completed: its verdict is not known.
  [[nodiscard]] bool completed() const { return has_metrics && status != RunStatus::kUnresolved; }
};

/// Progress of a campaign, reported to CampaignOptions::progress.
struct Progress {
  std::size_t done = 0, total = 0;
  double elapsed_s = 0.0;
  bool final = false;  ///< the last report, after every worker stopped
  [[nodiscard]] double runs_per_s() const {
    return elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
  }
  /// Estimated time to completion [s] (NaN before the first run is done).
  [[nodiscard]] double eta_s() const {
    return done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done)
                    : std::numeric_limits<double>::quiet_NaN();
  }
};

/// Options of run_campaign().
struct CampaignOptions {
  long runs = 0;                       ///< runs 0 .. runs - 1 (ignored when `indices` is not empty)
  std::uint64_t seed = 0;              ///< the campaign's seed
  std::vector<std::uint64_t> indices;  ///< run only these indices (e.g. to repeat a few runs)
  int threads = 0;                     ///< worker threads; 0: std::thread::hardware_concurrency()
  bool envelopes = true;               ///< record the envelope samples
  /// Called on the calling thread about every `progress_interval_s` and once at the end.
  std::function<void(const Progress&)> progress;
  double progress_interval_s = 0.5;
  /// When set and true, no further run is started (the runs in progress finish): the result is
  /// then partial. E.g. interrupt_flag() of output.hpp, set by SIGINT.
  const std::atomic<bool>* stop = nullptr;
};

/// The result of a campaign (or, under MPI, of one rank's share before the gather).
struct CampaignResult {
  std::string scenario;
  std::uint64_t seed = 0;
  std::vector<std::string> dispersed;    ///< the dispersed parameters, in the spec's order
  std::vector<std::string> dispersions;  ///< their distributions, described
  std::size_t requested = 0;             ///< runs asked for
  bool partial = false;                  ///< stopped before every requested run finished
  std::vector<RunRecord> records;        ///< the finished runs, by increasing index
  std::vector<double> envelope_times;
  /// Each run's verdict was checked against its check run (Scenario::check was set).
  bool verdicts_checked = false;
  int threads = 1;
  int processes = 1;
  double wall_s = 0.0;
};

/// The parameter values of run `index`: the nominal ones with the dispersed ones drawn.
/// `drawn` receives the draws in the spec's order.
inline std::vector<double> parameter_values(const Scenario& s, const DispersionSpec& spec,
                                            std::uint64_t seed, std::uint64_t index,
                                            std::vector<double>& drawn) {
  std::vector<double> v(s.parameters.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = s.parameters[i].nominal;
  drawn = spec.draw_all(seed, index);
  for (std::size_t j = 0; j < spec.size(); ++j) {
    const long i = s.find(spec.items()[j].parameter);
    if (i < 0) check_parameters(s, spec);  // throws, naming it
    v[static_cast<std::size_t>(i)] = drawn[j];
  }
  return v;
}

namespace detail {

/// Linear interpolation of samples (t_k, y_k) at t; NaN beyond the last sample.
template <class Y>
float interpolate_sample(const std::vector<double>& ts, double t, Y&& y) {
  if (ts.empty() || t > ts.back() * (1.0 + 1e-12) + 1e-300 || t < ts.front())
    return std::numeric_limits<float>::quiet_NaN();
  const auto it = std::lower_bound(ts.begin(), ts.end(), t);
  const std::size_t k = it == ts.end() ? ts.size() - 1 : static_cast<std::size_t>(it - ts.begin());
  if (k == 0 || ts[k] == t) return static_cast<float>(y(k));
  const double w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return static_cast<float>((1.0 - w) * y(k - 1) + w * y(k));
}

inline std::vector<float> envelope_of(const Scenario& s, const Trajectory& tr) {
  if (s.measures.envelope) return s.measures.envelope(tr);
  const std::size_t n = s.envelope_times.size();
  std::vector<float> e(kEnvelopeCount * n, std::numeric_limits<float>::quiet_NaN());
  constexpr double deg = 180.0 / 3.14159265358979323846;
  const bool has_policy = tr.policy.size() == tr.size();
  for (const Eigen::VectorXd& x : tr.x)  // a state without the scenario's modes: no envelope
    if (x.size() < Planar::kRigidStates + 2 * s.modes) return e;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = s.envelope_times[i];
    e[i] = interpolate_sample(tr.t, t, [&](std::size_t k) { return tr.x[k](2) * deg; });
    if (has_policy)
      e[n + i] = interpolate_sample(
          tr.t, t, [&](std::size_t k) { return felt_inputs(tr.policy[k]).delta * deg; });
    e[2 * n + i] = interpolate_sample(tr.t, t, [&](std::size_t k) {
      return tr.x[k].segment(Planar::kRigidStates, s.modes).cwiseAbs().maxCoeff();
    });
  }
  return e;
}

/// The metrics of a run of the scenario (Scenario::measures.metrics, else compute_metrics()).
inline RunMetrics metrics_of(const Scenario& s, const Trajectory& tr) {
  return s.measures.metrics ? s.measures.metrics(tr) : compute_metrics(tr, s.metrics, s.modes);
}

/// Flies the scenario's check run (Scenario::check) and compares it with the run: returns why
/// the verdict is unresolved (a different status, a judged metric that moved, or a check run
/// that failed), or an empty string when it stands.
inline std::string check_verdict(const Scenario& s, std::span<const double> values,
                                 const RunOutcome& out, const RunMetrics& m, RunStatus status) {
  RunOutcome chk;
  try {
    chk = s.check(values);
  } catch (const std::exception& e) {
    return std::string("the check run at a 10x tighter tolerance failed: ") + e.what();
  }
  const RunMetrics mc = metrics_of(s, chk.trajectory);
  const RunStatus sc = completed_status(mc, chk.burned_out);
  if (sc != status)
    return std::string("status ") + status_name(status) + " here, " + status_name(sc) +
           " at a 10x tighter tolerance";
  return verdict_difference(m, mc,
                            s.measures.tolerances
                                ? s.measures.tolerances(out.trajectory)
                                : verdict_tolerances_for(out.trajectory, s.metrics.slosh_bound));
}

}  // namespace detail

/// Flies run `index` of a campaign and records it; never throws for a failing run (the failure
/// is the record's status). `keep`, when given, receives the trajectory (the partial one of an
/// integration failure).
inline RunRecord run_one(const Scenario& s, const DispersionSpec& spec, std::uint64_t seed,
                         std::uint64_t index, bool envelopes = true, Trajectory* keep = nullptr) {
  RunRecord r;
  r.index = index;
  auto fail = [&](RunStatus st, const std::string& why) {
    r.status = st;
    r.reason = why;
    r.has_metrics = false;
  };
  std::vector<double> values;
  try {
    values = parameter_values(s, spec, seed, index, r.drawn);
  } catch (const std::exception& e) {
    fail(RunStatus::kInvalidParameters, e.what());
    // One value per dispersion in every record (runs.csv keeps its columns): NaN, written empty.
    r.drawn.assign(spec.size(), std::numeric_limits<double>::quiet_NaN());
    return r;
  }
  const auto record_partial = [&](const Trajectory& tr) {
    if (envelopes && tr.size() > 0) r.envelope = detail::envelope_of(s, tr);
    if (keep) *keep = tr;
  };
  try {
    RunOutcome out = s.run(values);
    r.metrics = detail::metrics_of(s, out.trajectory);
    r.has_metrics = true;
    r.status = completed_status(r.metrics, out.burned_out);
    if (r.status == RunStatus::kBurnOut)
      r.reason = "burn-out at t = " + slosh::detail::format_value(r.metrics.t_end) + " s";
    else if (r.status == RunStatus::kModelValidityExceeded)
      r.reason = "max |eta| = " + slosh::detail::format_value(r.metrics.peak_slosh) + " " +
                 s.slosh_unit + " > bound " + slosh::detail::format_value(s.metrics.slosh_bound);
    else if (r.status == RunStatus::kInfeasibleCommand)
      r.reason =
          "no real gimbal angle for " + slosh::detail::format_value(r.metrics.infeasible_s) + " s";
    if (out.burned_out && r.status != RunStatus::kBurnOut)
      r.reason += "; then burn-out at t = " + slosh::detail::format_value(r.metrics.t_end) + " s";
    if (!std::isfinite(r.metrics.t_end))
      throw NumericalError("the run's last time is " +
                           slosh::detail::format_value(r.metrics.t_end));
    // No verdict from a run too coarse to give one: an energy balance that is off, or a check
    // run (Scenario::check) that disagrees (docs/theory.md, section 12).
    std::string why;
    if (r.metrics.energy_residual > kMaxResolvedEnergyResidual)
      why = "the energy balance is off by " +
            slosh::detail::format_value(r.metrics.energy_residual) +
            " of the energy in play (> 1e-5)";
    else if (s.check)
      why = detail::check_verdict(s, values, out, r.metrics, r.status);
    if (!why.empty()) {
      r.status = RunStatus::kUnresolved;
      r.reason = "no verdict: " + why;
    }
    record_partial(out.trajectory);
  } catch (const IntegrationFailure& e) {
    fail(RunStatus::kIntegrationFailure, e.what());
    r.cvode_flag = e.flag();
    r.failure_time = e.time();
    record_partial(e.partial());
  } catch (const IntegrationError& e) {
    fail(RunStatus::kIntegrationFailure, e.what());
    r.cvode_flag = e.flag();
    r.failure_time = e.time();
  } catch (const std::invalid_argument& e) {
    fail(RunStatus::kInvalidParameters, e.what());
  } catch (const std::exception& e) {
    fail(RunStatus::kError, e.what());
  } catch (...) {
    fail(RunStatus::kError, "unknown exception");
  }
  return r;
}

/// The checks run_campaign() makes before the first run: the options (runs > 0 unless indices
/// are given, threads >= 0, a positive progress interval), the scenario (a run function,
/// increasing envelope times) and every dispersed parameter's name.
/// @throws std::invalid_argument naming the field, value and rule.
inline void validate_campaign(const Scenario& s, const DispersionSpec& spec,
                              const CampaignOptions& o) {
  if (!s.run) throw std::invalid_argument("Scenario.run: empty function");
  if (s.modes < 1)
    throw_invalid("Scenario.modes", static_cast<double>(s.modes), "must be >= 1 (slosh modes)");
  if (o.indices.empty() && o.runs <= 0)
    throw_invalid("CampaignOptions.runs", static_cast<double>(o.runs), "must be > 0");
  if (o.threads < 0)
    throw_invalid("CampaignOptions.threads", o.threads, "must be >= 0 (0: one per core)");
  require_positive("CampaignOptions.progress_interval_s", o.progress_interval_s);
  for (std::size_t i = 1; i < s.envelope_times.size(); ++i)
    if (!(s.envelope_times[i] > s.envelope_times[i - 1]))
      throw_invalid(indexed("Scenario.envelope_times", static_cast<int>(i)), s.envelope_times[i],
                    "must be increasing");
  check_parameters(s, spec);
  if (s.validate) {
    std::vector<double> v(s.parameters.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = s.parameters[i].nominal;
    for (const Dispersion& d : spec.items())
      if (d.distribution.kind() == Distribution::Kind::kFixed)
        v[static_cast<std::size_t>(s.find(d.parameter))] = d.distribution.mean();
    try {
      s.validate(v);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) +
                                  " (the nominal values with the fixed dispersions applied: no "
                                  "run could fly)");
    }
  }
}

/// The run indices a campaign flies: 0 .. runs - 1, or CampaignOptions::indices sorted without
/// repeats.
inline std::vector<std::uint64_t> campaign_indices(const CampaignOptions& o) {
  std::vector<std::uint64_t> indices = o.indices;
  if (indices.empty()) {
    indices.resize(static_cast<std::size_t>(o.runs));
    for (std::size_t k = 0; k < indices.size(); ++k) indices[k] = k;
  } else {
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  }
  return indices;
}

/// Runs a campaign on a pool of threads, after validate_campaign(): nothing is run when that
/// throws.
/// @throws std::invalid_argument naming the field, value and rule.
inline CampaignResult run_campaign(const Scenario& s, const DispersionSpec& spec,
                                   const CampaignOptions& o) {
  validate_campaign(s, spec, o);
  const std::vector<std::uint64_t> indices = campaign_indices(o);
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(indices.size())));

  CampaignResult res;
  res.scenario = s.name;
  res.verdicts_checked = static_cast<bool>(s.check);
  res.seed = o.seed;
  for (const Dispersion& d : spec.items()) {
    res.dispersed.push_back(d.parameter);
    res.dispersions.push_back(d.distribution.describe());
  }
  res.requested = indices.size();
  res.envelope_times = o.envelopes ? s.envelope_times : std::vector<double>{};
  res.threads = threads;

  std::vector<RunRecord> records(indices.size());
  std::vector<char> finished(indices.size(), 0);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex m;
  std::condition_variable cv;
  const auto start = std::chrono::steady_clock::now();
  // An exception that escapes a worker (out of memory while recording a failure), the progress
  // callback or a thread's creation stops the campaign; the threads are joined and the first
  // such exception is rethrown.
  std::atomic<bool> abort{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto keep_failure = [&] {
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::current_exception();
    abort = true;
  };
  auto worker = [&] {
    try {
      for (;;) {
        if (abort.load() || (o.stop && o.stop->load())) break;
        const std::size_t i = next.fetch_add(1);
        if (i >= indices.size()) break;
        records[i] = run_one(s, spec, o.seed, indices[i], o.envelopes);
        finished[i] = 1;
        done.fetch_add(1);
      }
    } catch (...) {
      keep_failure();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  std::atomic<int> running{0};
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  try {
    for (int t = 0; t < threads; ++t) {
      ++running;
      try {
        pool.emplace_back([&] {
          worker();
          if (running.fetch_sub(1) == 1) {
            std::lock_guard<std::mutex> lock(m);
            cv.notify_all();
          }
        });
      } catch (...) {
        --running;
        throw;
      }
    }
    std::unique_lock<std::mutex> lock(m);
    while (running.load() > 0) {
      cv.wait_for(lock, std::chrono::duration<double>(o.progress_interval_s));
      if (o.progress && running.load() > 0) {
        lock.unlock();
        o.progress({done.load(), indices.size(), elapsed(), false});
        lock.lock();
      }
    }
  } catch (...) {
    keep_failure();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  res.wall_s = elapsed();
  if (o.progress) o.progress({done.load(), indices.size(), res.wall_s, true});
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (finished[i]) res.records.push_back(std::move(records[i]));
  res.partial = res.records.size() < indices.size();
  return res;
}

// ---------------------------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------------------------

/// How many worst runs a summary lists per metric.
inline constexpr std::size_t kWorstRuns = 5;

/// The statistics of one metric over the completed runs.
struct MetricSummary {
  std::string name;
  SampleStatistics stats;
  std::vector<std::uint64_t> worst;  ///< indices of the runs with the largest |value|
  /// The dispersed parameter with the largest |rank correlation| with this metric (empty when
  /// nothing is dispersed or every correlation is NaN), and that correlation.
  std::string most_influential;
  double rank_correlation = std::numeric_limits<double>::quiet_NaN();
};

/// Percentile bands of one envelope quantity: band[p][i] at kPercentiles[p], time i.
struct EnvelopeBands {
  std::string quantity;
  std::vector<std::vector<double>> band;  ///< std::size(kPercentiles) x times
  std::vector<std::size_t> count;         ///< runs with a value at each time
};

/// One failed run, as the summary lists it.
struct FailedRun {
  std::uint64_t index = 0;
  RunStatus status = RunStatus::kError;
  std::string reason;
};

/// The summary of a campaign.
struct CampaignSummary {
  std::size_t requested = 0, finished = 0, completed = 0;
  bool partial = false;
  std::size_t status_counts[kRunStatusCount] = {};
  std::vector<MetricSummary> metrics;  ///< in metric_names() order
  /// Spearman rank correlations: rows the dispersed parameters, columns the metrics.
  Eigen::MatrixXd sensitivity;
  std::vector<double> envelope_times;
  std::vector<EnvelopeBands> envelopes;  ///< one per kEnvelopeQuantities (empty without times)
  std::vector<FailedRun> failures;       ///< runs without metrics, by index (at most 1000)
};

/// Statistics, failure counts, worst runs, sensitivity ranking and envelopes of a result.
inline CampaignSummary summarize(const CampaignResult& r) {
  CampaignSummary s;
  s.requested = r.requested;
  s.finished = r.records.size();
  s.partial = r.partial;
  const std::vector<std::string>& names = metric_names();
  std::vector<std::vector<double>> values(names.size());
  std::vector<std::vector<double>> drawn(r.dispersed.size());
  std::vector<std::uint64_t> index;
  for (const RunRecord& rec : r.records) {
    ++s.status_counts[static_cast<int>(rec.status)];
    if (!rec.completed()) {
      if (s.failures.size() < 1000) s.failures.push_back({rec.index, rec.status, rec.reason});
      continue;
    }
    ++s.completed;
    index.push_back(rec.index);
    const std::vector<double> v = metric_values(rec.metrics);
    for (std::size_t j = 0; j < names.size(); ++j) values[j].push_back(v[j]);
    for (std::size_t j = 0; j < drawn.size() && j < rec.drawn.size(); ++j)
      drawn[j].push_back(rec.drawn[j]);
  }
  s.sensitivity.setConstant(static_cast<Eigen::Index>(r.dispersed.size()),
                            static_cast<Eigen::Index>(names.size()),
                            std::numeric_limits<double>::quiet_NaN());
  for (std::size_t j = 0; j < names.size(); ++j) {
    MetricSummary ms;
    ms.name = names[j];
    ms.stats = sample_statistics(values[j]);
    std::vector<std::size_t> order(values[j].size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto key = [&](std::size_t i) {
      const double v = std::abs(values[j][i]);
      return std::isfinite(v) ? v : -1.0;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key(a) > key(b); });
    for (std::size_t i = 0; i < order.size() && ms.worst.size() < kWorstRuns; ++i)
      if (key(order[i]) >= 0.0) ms.worst.push_back(index[order[i]]);
    double best = -1.0;
    for (std::size_t p = 0; p < drawn.size(); ++p) {
      const double rho = rank_correlation(drawn[p], values[j]);
      s.sensitivity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(j)) = rho;
      if (std::isfinite(rho) && std::abs(rho) > best) {
        best = std::abs(rho);
        ms.most_influential = r.dispersed[p];
        ms.rank_correlation = rho;
      }
    }
    s.metrics.push_back(std::move(ms));
  }
  s.envelope_times = r.envelope_times;
  const std::size_t n = r.envelope_times.size();
  if (n > 0) {
    for (std::size_t q = 0; q < kEnvelopeCount; ++q) {
      EnvelopeBands b;
      b.quantity = kEnvelopeQuantities[q];
      b.band.assign(std::size(kPercentiles), std::vector<double>(n));
      b.count.assign(n, 0);
      std::vector<double> col;
      for (std::size_t i = 0; i < n; ++i) {
        col.clear();
        for (const RunRecord& rec : r.records)
          if (rec.completed() && rec.envelope.size() == kEnvelopeCount * n) {
            const float v = rec.envelope[q * n + i];
            if (std::isfinite(v)) col.push_back(v);
          }
        std::sort(col.begin(), col.end());
        b.count[i] = col.size();
        for (std::size_t p = 0; p < std::size(kPercentiles); ++p)
          b.band[p][i] = percentile_sorted(col, kPercentiles[p]);
      }
      s.envelopes.push_back(std::move(b));
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Records as bytes (to gather them across processes, campaign/mpi.hpp)
// ---------------------------------------------------------------------------------------------

/// Appends a record to `out` in a portable-enough binary form (the host's byte order: the
/// processes of one MPI job share it).
inline void serialize(const RunRecord& r, std::string& out) {
  const auto put = [&](const void* p, std::size_t n) {
    if (n > 0) out.append(static_cast<const char*>(p), n);  // an empty vector's data() may be null
  };
  const auto put_u64 = [&](std::uint64_t v) { put(&v, sizeof v); };
  put_u64(r.index);
  put_u64(static_cast<std::uint64_t>(r.status));
  put_u64(r.reason.size());
  out += r.reason;
  const std::int64_t flag = r.cvode_flag;
  put(&flag, sizeof flag);
  put(&r.failure_time, sizeof(double));
  put_u64(r.drawn.size());
  put(r.drawn.data(), r.drawn.size() * sizeof(double));
  put_u64(r.has_metrics ? 1 : 0);
  const std::vector<double> m = metric_values(r.metrics);
  put_u64(m.size());
  put(m.data(), m.size() * sizeof(double));
  put_u64(r.envelope.size());
  put(r.envelope.data(), r.envelope.size() * sizeof(float));
}

/// Reads one record written by serialize() from `in` at `pos` (advanced past it).
/// @throws std::runtime_error on truncated or malformed bytes.
inline RunRecord deserialize(std::string_view in, std::size_t& pos) {
  const auto get = [&](void* p, std::size_t n) {
    if (n > in.size() || pos > in.size() - n)
      throw std::runtime_error("campaign record: truncated at byte " + std::to_string(pos));
    if (n == 0) return;  // an empty vector's data() may be null: no memcpy from or to it
    std::memcpy(p, in.data() + pos, n);
    pos += n;
  };
  const auto get_u64 = [&] {
    std::uint64_t v;
    get(&v, sizeof v);
    return v;
  };
  const auto get_count = [&](std::size_t element) {  // a length that the bytes left can hold
    const std::uint64_t n = get_u64();
    if (n > (in.size() - pos) / element)
      throw std::runtime_error("campaign record: length " + std::to_string(n) + " at byte " +
                               std::to_string(pos) + " exceeds the bytes left");
    return static_cast<std::size_t>(n);
  };
  RunRecord r;
  r.index = get_u64();
  const std::uint64_t st = get_u64();
  if (st >= static_cast<std::uint64_t>(kRunStatusCount))
    throw std::runtime_error("campaign record: bad status " + std::to_string(st));
  r.status = static_cast<RunStatus>(st);
  r.reason.resize(get_count(1));
  get(r.reason.data(), r.reason.size());
  std::int64_t flag;
  get(&flag, sizeof flag);
  r.cvode_flag = static_cast<int>(flag);
  get(&r.failure_time, sizeof(double));
  r.drawn.resize(get_count(sizeof(double)));
  get(r.drawn.data(), r.drawn.size() * sizeof(double));
  r.has_metrics = get_u64() != 0;
  std::vector<double> m(get_count(sizeof(double)));
  get(m.data(), m.size() * sizeof(double));
  r.metrics = metrics_from_values(m);
  r.envelope.resize(get_count(sizeof(float)));
  get(r.envelope.data(), r.envelope.size() * sizeof(float));
  return r;
}

}  // namespace slosh::campaign
