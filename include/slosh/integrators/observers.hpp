// SPDX-License-Identifier: MIT
// Streaming observers for simulate(): a CSV writer that flushes every row.
#pragma once

#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/policy.hpp"

namespace slosh {

/// Writes one CSV row per sample: `t`, the state columns (state_names()), `delta`, `M`, then the
/// policy's extra columns. SI units throughout: t [s], v_x, v_z [m/s], theta [rad],
/// theta_dot [rad/s], s_n [m] / psi_n [rad] and their rates, delta [rad], M [N m].
/// Every row is flushed, so an interrupted run keeps the rows already written. Values are
/// written with 17 significant digits (lossless for double).
class CsvWriter {
 public:
  /// Writes the header line to `out` (which must outlive the writer).
  CsvWriter(std::ostream& out, const std::vector<std::string>& state_names,
            const std::vector<std::string>& extra_names = {})
      : out_(&out), columns_(state_names.size() + 3 + extra_names.size()) {
    *out_ << "t";
    for (const auto& n : state_names) *out_ << ',' << n;
    *out_ << ",delta,M";
    for (const auto& n : extra_names) *out_ << ',' << n;
    *out_ << '\n' << std::flush;
    out_->precision(std::numeric_limits<double>::max_digits10);
    if (!*out_) throw std::runtime_error("CsvWriter: could not write the header");
  }

  /// Appends the row for one sample and flushes it.
  void operator()(double t, const Eigen::VectorXd& x, const PolicySample& s) {
    if (static_cast<std::size_t>(x.size()) + 3 + static_cast<std::size_t>(s.extra.size()) !=
        columns_) {
      throw std::invalid_argument("CsvWriter: row has " +
                                  std::to_string(x.size() + 3 + s.extra.size()) +
                                  " columns, header has " + std::to_string(columns_));
    }
    *out_ << t;
    for (Eigen::Index i = 0; i < x.size(); ++i) *out_ << ',' << x(i);
    *out_ << ',' << s.applied.delta << ',' << s.applied.M;
    for (Eigen::Index i = 0; i < s.extra.size(); ++i) *out_ << ',' << s.extra(i);
    *out_ << '\n' << std::flush;
    if (!*out_) throw std::runtime_error("CsvWriter: write failed");
  }

  /// Number of columns of every row.
  std::size_t columns() const { return columns_; }

 private:
  std::ostream* out_;
  std::size_t columns_;
};

/// Writes a complete trajectory of simulate() to a CSV file (same format as CsvWriter).
/// @throws std::invalid_argument when the trajectory has no policy sample per state sample
///         (e.g. one of simulate_collect() or simulate_tank()); std::runtime_error naming the
///         path when it cannot be opened or written.
template <class Traj>
void write_csv(const std::string& path, const Traj& traj) {
  if (traj.policy.size() != traj.size() || traj.x.size() != traj.size()) {
    throw std::invalid_argument("write_csv: the trajectory has " + std::to_string(traj.size()) +
                                " samples but " + std::to_string(traj.policy.size()) +
                                " policy samples (only simulate() trajectories are written)");
  }
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  CsvWriter w(f, traj.names, traj.extra_names);
  for (std::size_t k = 0; k < traj.size(); ++k) w(traj.t[k], traj.x[k], traj.policy[k]);
}

}  // namespace slosh
