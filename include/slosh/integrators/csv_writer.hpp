// SPDX-License-Identifier: MIT
// The CSV writer for simulate(): CsvWriter, a streaming observer that flushes every row, and
// write_csv() with a metadata file. (Former header name: slosh/integrators/observers.hpp.)
#pragma once

#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/files.hpp"
#include "slosh/ode/policy.hpp"
#include "slosh/version.hpp"

namespace slosh {

/// Which columns CsvWriter writes after `t`, the state, `delta` and `M` (PolicySample::command).
struct CsvColumns {
  /// `delta_cmd, M_cmd, saturated, infeasible` (PolicySample::requested and its flags, 0/1),
  /// before the policy's extra columns. Default true.
  bool commanded = true;
};

/// Writes one CSV row per sample: `t`, the state columns (state_names()), `delta`, `M`
/// (PolicySample::command), with CsvColumns::commanded `delta_cmd, M_cmd, saturated,
/// infeasible` (PolicySample::requested and its flags), then the policy's extra columns. SI units
/// throughout: t [s], v_x, v_z [m/s], theta [rad], theta_dot [rad/s], s_n [m] / psi_n [rad] and
/// their rates, delta [rad], M [N m]. Every row is flushed, so an interrupted run keeps the rows
/// already written; a run that failed is marked by mark_failed(), a `#` comment line that no CSV
/// reader takes for a row. Values are written with 17 significant digits (lossless for double).
class CsvWriter {
 public:
  /// Writes the header line to `out` (which must outlive the writer).
  CsvWriter(std::ostream& out, const std::vector<std::string>& state_names,
            const std::vector<std::string>& extra_names = {}, CsvColumns columns = {})
      : out_(&out),
        commanded_(columns.commanded),
        columns_(state_names.size() + 3 + (columns.commanded ? 4 : 0) + extra_names.size()) {
    *out_ << "t";
    for (const auto& n : state_names) *out_ << ',' << n;
    *out_ << ",delta,M";
    if (commanded_) *out_ << ",delta_cmd,M_cmd,saturated,infeasible";
    for (const auto& n : extra_names) *out_ << ',' << n;
    *out_ << '\n' << std::flush;
    out_->precision(std::numeric_limits<double>::max_digits10);
    if (!*out_) throw std::runtime_error("CsvWriter: could not write the header");
  }

  /// Appends the row for one sample and flushes it.
  void operator()(double t, const Eigen::VectorXd& x, const PolicySample& s) {
    const std::size_t n = static_cast<std::size_t>(x.size()) + 3 + (commanded_ ? 4 : 0) +
                          static_cast<std::size_t>(s.extra.size());
    if (n != columns_) {
      throw std::invalid_argument(std::string("CsvWriter: row has ")
                                      .append(std::to_string(n))
                                      .append(" columns, header has ")
                                      .append(std::to_string(columns_)));
    }
    *out_ << t;
    for (Eigen::Index i = 0; i < x.size(); ++i) *out_ << ',' << x(i);
    *out_ << ',' << s.command.delta << ',' << s.command.M;
    if (commanded_) {
      *out_ << ',' << s.requested.delta << ',' << s.requested.M << ',' << (s.saturated ? 1 : 0)
            << ',' << (s.infeasible ? 1 : 0);
    }
    for (Eigen::Index i = 0; i < s.extra.size(); ++i) *out_ << ',' << s.extra(i);
    *out_ << '\n' << std::flush;
    if (!*out_) throw std::runtime_error("CsvWriter: write failed");
  }

  /// Ends a streamed file of a run that failed with a comment line `# FAILED: <reason>`, so
  /// that its last row is not taken for the end of a complete run (pandas: comment='#').
  void mark_failed(const std::string& reason) {
    std::string line = reason;
    for (char& c : line)
      if (c == '\n' || c == '\r') c = ' ';
    *out_ << "# FAILED: " << line << '\n' << std::flush;
  }

  /// Number of columns of every row.
  std::size_t columns() const { return columns_; }

 private:
  std::ostream* out_;
  bool commanded_;
  std::size_t columns_;
};

/// What write_csv() records about the run in `<path>.meta.json` beside the CSV (the trajectory
/// itself supplies the samples, the statistics and the energy balance).
struct CsvMetadata {
  std::string model;                ///< free text, e.g. "two-mass vehicle, Table 3.1"
  std::string status = "complete";  ///< "complete", or why the run ended early
  double rtol = std::numeric_limits<double>::quiet_NaN();  ///< the run's CVODE rtol
  double atol = std::numeric_limits<double>::quiet_NaN();  ///< the run's CVODE atol
};

namespace detail {
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}
inline std::string json_number(double v) {  // JSON has no NaN or infinity: null
  return std::isfinite(v) ? format_value(v) : std::string("null");
}
}  // namespace detail

/// Writes a complete trajectory of simulate() to a CSV file (CsvWriter's format, with the
/// commanded columns) and its metadata to `<path>.meta.json`: {"library": "slosh <version>",
/// "model", "status", "samples", "t_start", "t_end" [s], "rtol", "atol", "steps", "rhs_evals",
/// "jacobian", "energy_balance": {"available", "max_abs_residual_J", "max_relative_residual",
/// "final_residual_J", "note"}, "columns": [...]}. Both files are written atomically
/// (write_file_atomically): complete or absent.
/// @throws std::invalid_argument when the trajectory has no policy sample per state sample
///         (e.g. one of simulate_collect() or simulate_tank()); std::runtime_error naming the
///         path when it cannot be written.
template <class Traj>
void write_csv(const std::string& path, const Traj& traj, const CsvMetadata& meta = {}) {
  if (traj.policy.size() != traj.size() || traj.x.size() != traj.size()) {
    throw std::invalid_argument(std::string("write_csv: the trajectory has ")
                                    .append(std::to_string(traj.size()))
                                    .append(" samples but ")
                                    .append(std::to_string(traj.policy.size()))
                                    .append(" policy samples (only simulate() trajectories are "
                                            "written)"));
  }
  std::ostringstream csv;
  CsvWriter w(csv, traj.names, traj.extra_names);
  for (std::size_t k = 0; k < traj.size(); ++k) w(traj.t[k], traj.x[k], traj.policy[k]);

  std::ostringstream j;
  const auto& b = traj.energy_balance;
  j << "{\n  \"library\": \"slosh " << SLOSH_VERSION_STRING << "\",\n"
    << "  \"model\": " << detail::json_string(meta.model) << ",\n"
    << "  \"status\": " << detail::json_string(meta.status) << ",\n"
    << "  \"samples\": " << traj.size() << ",\n"
    << "  \"t_start\": "
    << detail::json_number(traj.t.empty() ? std::numeric_limits<double>::quiet_NaN()
                                          : traj.t.front())
    << ",\n"
    << "  \"t_end\": "
    << detail::json_number(traj.t.empty() ? std::numeric_limits<double>::quiet_NaN()
                                          : traj.t.back())
    << ",\n"
    << "  \"rtol\": " << detail::json_number(meta.rtol) << ",\n"
    << "  \"atol\": " << detail::json_number(meta.atol) << ",\n"
    << "  \"steps\": " << traj.stats.steps << ",\n"
    << "  \"rhs_evals\": " << traj.stats.total_rhs_evals << ",\n"
    << "  \"jacobian\": " << detail::json_string(traj.stats.jacobian) << ",\n"
    << "  \"energy_balance\": {\"available\": " << (b.available ? "true" : "false")
    << ", \"max_abs_residual_J\": " << detail::json_number(b.max_abs_residual)
    << ", \"max_relative_residual\": " << detail::json_number(b.max_relative_residual)
    << ", \"final_residual_J\": " << detail::json_number(b.final_residual)
    << ", \"note\": " << detail::json_string(b.note) << "},\n  \"columns\": [\"t\"";
  for (const auto& n : traj.names) j << ", " << detail::json_string(n);
  j << R"(, "delta", "M", "delta_cmd", "M_cmd", "saturated", "infeasible")";
  for (const auto& n : traj.extra_names) j << ", " << detail::json_string(n);
  j << "]\n}\n";
  write_file_atomically(path, csv.str());
  write_file_atomically(path + ".meta.json", j.str());
}

}  // namespace slosh
