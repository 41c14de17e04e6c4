// SPDX-License-Identifier: MIT
// Campaign outputs: runs.csv (one row per run: status, drawn values, metrics), summary.json
// (statistics, failure counts, worst runs, sensitivity ranking), envelopes.csv (percentile
// bands over time) and sensitivity.csv; the output-directory check; the SIGINT stop flag and a
// terminal progress line. The files are written as one set (complete or absent, never mixed with
// an earlier campaign's: slosh::OutputSet).
#pragma once

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "slosh/campaign/campaign.hpp"
#include "slosh/core/files.hpp"
#include "slosh/version.hpp"

namespace slosh::campaign {

namespace detail {

/// A number in the outputs: the shortest form that reads back to the same double.
inline std::string num(double v) { return slosh::detail::format_value(v); }

/// A JSON number (null for NaN and infinities, which JSON has not).
inline std::string json_num(double v) { return std::isfinite(v) ? num(v) : "null"; }

/// A JSON string literal.
inline std::string json_str(std::string_view s) {
  std::string o = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

/// A CSV field: quoted, with quotes doubled, when it holds a comma, a quote or a line break.
inline std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

/// "p01", "p05", "p50", "p95", "p99".
inline std::string percentile_key(double p) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "p%02d", static_cast<int>(p));
  return buf;
}

}  // namespace detail

/// Checks, before anything runs, that `dir` can take the outputs: it is a writable directory, or
/// it does not exist and its nearest existing parent is a writable directory (it is created when
/// the results are written). `field` names the option in the message, e.g. "--out".
/// @throws std::invalid_argument naming the field, the path and the reason.
inline void check_output_directory(const std::filesystem::path& dir,
                                   std::string_view field = "out") {
  namespace fs = std::filesystem;
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument(std::string(field) + " = " + dir.string() + ": " + why);
  };
  if (dir.empty()) refuse("empty path");
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (ec) refuse(ec.message());
  while (!fs::exists(p, ec)) {
    if (!p.has_parent_path() || p.parent_path() == p) refuse("no existing parent directory");
    p = p.parent_path();
  }
  if (!fs::is_directory(p, ec))
    refuse(p == fs::absolute(dir) ? "exists and is not a directory"
                                  : p.string() + " is not a directory");
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    refuse("cannot be written (" + p.string() + ": " + std::strerror(errno) + ")");
  // access() says yes to root everywhere (and knows nothing of read-only mounts or /proc): make
  // and remove a probe directory there.
  const fs::path probe = p / (".slosh_write_probe_" + std::to_string(::getpid()));
  if (!fs::create_directory(probe, ec) || ec)
    refuse("cannot be written (" + p.string() + ": " + (ec ? ec.message() : "exists") + ")");
  fs::remove(probe, ec);
}

/// runs.csv: `run, status, cvode_flag, failure_time_s`, the drawn value of each dispersed
/// parameter (named by the parameter), the metrics (metric_names(), empty for a run without
/// metrics), and `reason`. One row per finished run, by index. Numbers in their shortest
/// round-trip form: the file is byte-identical whatever the threads or processes.
[[nodiscard]] inline std::string runs_csv(const CampaignResult& r) {
  using detail::num;
  std::ostringstream os;
  os << "run,status,cvode_flag,failure_time_s";
  for (const std::string& p : r.dispersed) os << ',' << detail::csv_field(p);
  for (const std::string& m : metric_names()) os << ',' << m;
  os << ",reason\n";
  for (const RunRecord& rec : r.records) {
    os << rec.index << ',' << status_name(rec.status) << ',' << rec.cvode_flag << ','
       << (std::isnan(rec.failure_time) ? std::string() : num(rec.failure_time));
    for (std::size_t j = 0; j < r.dispersed.size(); ++j) {  // a NaN (no draw) is an empty field
      const double d =
          j < rec.drawn.size() ? rec.drawn[j] : std::numeric_limits<double>::quiet_NaN();
      os << ',' << (std::isnan(d) ? std::string() : num(d));
    }
    const std::vector<double> m = metric_values(rec.metrics);
    // An empty field: no metrics, or a metric that is NaN (not settled, not reported).
    for (double v : m) os << ',' << (rec.has_metrics && !std::isnan(v) ? num(v) : std::string());
    os << ',' << detail::csv_field(rec.reason) << '\n';
  }
  return os.str();
}

/// envelopes.csv: `t_s`, then for each quantity (theta_deg, delta_deg, slosh) its percentiles
/// `<q>_p01 .. <q>_p99` and `<q>_count` (runs with a value at that time).
[[nodiscard]] inline std::string envelopes_csv(const CampaignSummary& s) {
  std::ostringstream os;
  os << "t_s";
  for (const EnvelopeBands& b : s.envelopes) {
    for (double p : kPercentiles) os << ',' << b.quantity << '_' << detail::percentile_key(p);
    os << ',' << b.quantity << "_count";
  }
  os << '\n';
  for (std::size_t i = 0; i < s.envelope_times.size(); ++i) {
    os << detail::num(s.envelope_times[i]);
    for (const EnvelopeBands& b : s.envelopes) {
      for (std::size_t p = 0; p < std::size(kPercentiles); ++p)
        os << ',' << detail::num(b.band[p][i]);
      os << ',' << b.count[i];
    }
    os << '\n';
  }
  return os.str();
}

/// sensitivity.csv: one row per dispersed parameter, one column per metric: Spearman's rank
/// correlation of the parameter's draws with the metric over the completed runs.
[[nodiscard]] inline std::string sensitivity_csv(const CampaignResult& r,
                                                 const CampaignSummary& s) {
  std::ostringstream os;
  os << "parameter";
  for (const std::string& m : metric_names()) os << ',' << m;
  os << '\n';
  for (std::size_t p = 0; p < r.dispersed.size(); ++p) {
    os << detail::csv_field(r.dispersed[p]);
    for (Eigen::Index j = 0; j < s.sensitivity.cols(); ++j)
      os << ',' << detail::num(s.sensitivity(static_cast<Eigen::Index>(p), j));
    os << '\n';
  }
  return os.str();
}

/// summary.json: the campaign (scenario, seed, runs requested/finished/completed, partial,
/// verdicts_checked (each status confirmed by a check run at a 10x tighter tolerance), threads,
/// processes, wall time, runs/s, library version), the dispersions, the counts by status, the
/// failed runs with their reasons, and for every metric its count, missing, mean, sd, min, max,
/// p01..p99, worst_runs (largest |value| first), most_influential parameter and its
/// rank_correlation.
[[nodiscard]] inline std::string summary_json(const CampaignResult& r, const CampaignSummary& s,
                                              std::string_view description = {}) {
  using detail::json_num;
  using detail::json_str;
  std::ostringstream os;
  os << "{\n  \"library\": " << json_str(std::string("slosh ") + SLOSH_VERSION_STRING)
     << ",\n  \"scenario\": " << json_str(r.scenario);
  if (!description.empty()) os << ",\n  \"description\": " << json_str(description);
  os << ",\n  \"seed\": " << r.seed << ",\n  \"runs_requested\": " << s.requested
     << ",\n  \"runs_finished\": " << s.finished << ",\n  \"runs_completed\": " << s.completed
     << ",\n  \"partial\": " << (s.partial ? "true" : "false")
     << ",\n  \"verdicts_checked\": " << (r.verdicts_checked ? "true" : "false")
     << ",\n  \"threads\": " << r.threads << ",\n  \"processes\": " << r.processes
     << ",\n  \"wall_s\": " << json_num(r.wall_s) << ",\n  \"runs_per_s\": "
     << json_num(r.wall_s > 0 ? static_cast<double>(s.finished) / r.wall_s : NAN)
     << ",\n  \"dispersions\": [";
  for (std::size_t i = 0; i < r.dispersed.size(); ++i)
    os << (i ? "," : "") << "\n    {\"parameter\": " << json_str(r.dispersed[i])
       << ", \"distribution\": " << json_str(r.dispersions[i]) << "}";
  os << (r.dispersed.empty() ? "]" : "\n  ]") << ",\n  \"status_counts\": {";
  for (int k = 0; k < kRunStatusCount; ++k)
    os << (k ? ", " : "") << json_str(status_name(static_cast<RunStatus>(k))) << ": "
       << s.status_counts[k];
  os << "},\n  \"failures\": [";
  for (std::size_t i = 0; i < s.failures.size(); ++i)
    os << (i ? "," : "") << "\n    {\"run\": " << s.failures[i].index
       << ", \"status\": " << json_str(status_name(s.failures[i].status))
       << ", \"reason\": " << json_str(s.failures[i].reason) << "}";
  os << (s.failures.empty() ? "]" : "\n  ]") << ",\n  \"metrics\": {";
  for (std::size_t j = 0; j < s.metrics.size(); ++j) {
    const MetricSummary& m = s.metrics[j];
    os << (j ? "," : "") << "\n    " << json_str(m.name) << ": {\"count\": " << m.stats.count
       << ", \"missing\": " << m.stats.missing << ", \"mean\": " << json_num(m.stats.mean)
       << ", \"sd\": " << json_num(m.stats.sd) << ", \"min\": " << json_num(m.stats.min)
       << ", \"max\": " << json_num(m.stats.max);
    for (std::size_t p = 0; p < std::size(kPercentiles); ++p)
      os << ", \"" << detail::percentile_key(kPercentiles[p])
         << "\": " << json_num(m.stats.percentiles[p]);
    os << ", \"worst_runs\": [";
    for (std::size_t w = 0; w < m.worst.size(); ++w) os << (w ? ", " : "") << m.worst[w];
    os << "], \"most_influential\": "
       << (m.most_influential.empty() ? std::string("null") : json_str(m.most_influential))
       << ", \"rank_correlation\": " << json_num(m.rank_correlation) << "}";
  }
  os << "\n  }\n}\n";
  return os.str();
}

/// The files write_results() writes and owns in a campaign's output folder.
inline const std::vector<std::string>& result_files() {
  static const std::vector<std::string> files = {"runs.csv", "summary.json", "envelopes.csv",
                                                 "sensitivity.csv"};
  return files;
}

/// Writes runs.csv, summary.json, sensitivity.csv and (with envelope times) envelopes.csv into
/// the staging folder of `set` (committed by the caller, with whatever else belongs to the
/// campaign's output: trajectories, plots).
/// @throws std::runtime_error naming the file that cannot be written.
inline void write_results(const OutputSet& set, const CampaignResult& r, const CampaignSummary& s,
                          std::string_view description = {}) {
  set.write("runs.csv", runs_csv(r));
  if (!s.envelope_times.empty()) set.write("envelopes.csv", envelopes_csv(s));
  set.write("sensitivity.csv", sensitivity_csv(r, s));
  set.write("summary.json", summary_json(r, s, description));
}

/// Writes runs.csv, summary.json, sensitivity.csv and (with envelope times) envelopes.csv to
/// `dir`, creating it, as one set (slosh::OutputSet owning result_files()): they replace the
/// previous campaign's together (an envelopes.csv of an earlier campaign does not stay beside
/// results without envelopes), and a failed write leaves the previous files untouched.
/// @throws std::runtime_error naming the file that cannot be written.
inline void write_results(const std::filesystem::path& dir, const CampaignResult& r,
                          const CampaignSummary& s, std::string_view description = {}) {
  OutputSet set(dir, "campaign", result_files());
  write_results(set, r, s, description);
  set.commit();
}

// ---------------------------------------------------------------------------------------------
// Interruption and progress
// ---------------------------------------------------------------------------------------------

/// The flag stop_on_interrupt() sets: pass it as CampaignOptions::stop.
inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

/// Makes the first SIGINT or SIGTERM set interrupt_flag() (the campaign starts no new run, the
/// runs in progress finish, and the results are written marked partial); a second one, or
/// SIGHUP or SIGXFSZ, ends the program as slosh::install_signal_handlers() says (children
/// ended, temporaries removed, exit status 128 + signal). The library's one signal handler
/// (slosh/core/signals.hpp); `slosh::set_interrupt_flag(nullptr)` ends this mode.
inline void stop_on_interrupt() { set_interrupt_flag(&interrupt_flag()); }

/// A progress line for CampaignOptions::progress: "  1200/10000 runs  85.3 runs/s  ETA 1 min
/// 43 s", rewritten in place on a terminal (stderr). Silent when stderr is not a terminal, so
/// logs and pipes get no carriage returns.
class TerminalProgress {
 public:
  explicit TerminalProgress(bool enabled = ::isatty(STDERR_FILENO) != 0) : enabled_(enabled) {}
  void operator()(const Progress& p) const {
    if (!enabled_) return;
    char eta[32] = "-";
    const double e = p.eta_s();
    if (std::isfinite(e)) {
      const long s = std::lround(e);
      if (s >= 60)
        std::snprintf(eta, sizeof eta, "%ld min %02ld s", s / 60, s % 60);
      else
        std::snprintf(eta, sizeof eta, "%ld s", s);
    }
    std::fprintf(stderr, "\r  %zu/%zu runs  %.1f runs/s  ETA %s   %s", p.done, p.total,
                 p.runs_per_s(), eta, p.final ? "\n" : "");
    std::fflush(stderr);
  }
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  bool enabled_;
};

}  // namespace slosh::campaign
