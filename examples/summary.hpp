// SPDX-License-Identifier: MIT
// Summary rows of the reproduction runs: CSV format, printed table, atomic file writing (no slosh
// headers).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "slosh/core/files.hpp"

namespace slosh::examples {

namespace fs = std::filesystem;

/// One row of the summary table.
struct SummaryRow {
  std::string run, plant;
  double t_reached = 0, v_x = 0, v_z = 0, theta_deg = 0;
  double slosh_end = 0, slosh_max = 0, slosh_bound = 0;  ///< in slosh_unit
  std::string slosh_unit;
  double out_of_bounds_s = 0, first_out_of_bounds_s = 0;
  double peak_delta_deg = 0, peak_M = 0, saturated_s = 0, infeasible_s = 0;
  long steps = 0, rhs_calls = 0;
  double wall_s = 0;
  /// The run's energy balance: max |E(t) - E(0) - W(t)| / max(|E|, |W|) (NaN if the plant has
  /// none, e.g. the commanded-acceleration runs): its integration error, relative.
  double energy_residual = std::numeric_limits<double>::quiet_NaN();
  /// The run's verdict did not stand at a 10x tighter tolerance (or its energy balance is off):
  /// the table marks the run, its verdict says UNRESOLVED and gives none.
  bool unresolved = false;
};

/// Column names of the summary CSV (units in the names).
inline const char* summary_header() {
  return "run,plant,t_reached_s,v_x_mps,v_z_mps,theta_deg,slosh_end,slosh_max,slosh_bound,slosh_"
         "unit,"
         "out_of_bounds_s,first_out_of_bounds_s,peak_delta_deg,peak_M_Nm,saturated_s,infeasible_s,"
         "steps,"
         "rhs_calls,wall_s,energy_residual_rel";
}

inline std::string summary_csv_row(const SummaryRow& s) {
  std::ostringstream os;
  os.precision(10);
  os << s.run << ',' << s.plant << ',' << s.t_reached << ',' << s.v_x << ',' << s.v_z << ','
     << s.theta_deg << ',' << s.slosh_end << ',' << s.slosh_max << ',' << s.slosh_bound << ','
     << s.slosh_unit << ',' << s.out_of_bounds_s << ',' << s.first_out_of_bounds_s << ','
     << s.peak_delta_deg << ',' << s.peak_M << ',' << s.saturated_s << ',' << s.infeasible_s << ','
     << s.steps << ',' << s.rhs_calls << ',' << s.wall_s << ',' << s.energy_residual;
  return os.str();
}

/// Short number formatting for the printed tables: %.4g, and "-" for NaN.
inline std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// Prints rows as an aligned table (the same layout reproduce_summary uses).
inline void print_summary_table(std::ostream& os,
                                const std::vector<std::vector<std::string>>& rows) {
  if (rows.empty()) return;
  std::vector<std::size_t> w(rows.front().size(), 0);
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (std::size_t i = 0; i < rows[k].size(); ++i) {
      if (i == 0) {
        os << std::left << std::setw(static_cast<int>(w[i])) << rows[k][i];
      } else {
        os << "  " << std::right << std::setw(static_cast<int>(w[i])) << rows[k][i];
      }
    }
    os << "\n";
    if (k == 0) {
      std::size_t total = 0;
      for (auto x : w) total += x + 2;
      os << std::string(total - 2, '-') << "\n";
    }
  }
  os << std::left;
}

/// Header of the printed table.
inline std::vector<std::string> table_header() {
  return {"run",       "plant",       "t [s]", "v_x [m/s]",  "v_z [m/s]",        "theta [deg]",
          "|eta| end", "max |eta|",   "bound", "beyond [s]", "max|delta| [deg]", "max|M| [N m]",
          "sat. [s]",  "infeas. [s]", "steps", "RHS",        "wall [s]",         "energy res."};
}

/// One printed row.
inline std::vector<std::string> table_row(const SummaryRow& s) {
  const auto reported = [](double v, int digits) {
    return std::isnan(v) ? std::string("not reported") : fmt(v, digits);
  };
  return {s.unresolved ? s.run + " (UNRESOLVED)" : s.run,
          s.plant,
          fmt(s.t_reached, 6),
          fmt(s.v_x, 6),
          fmt(s.v_z),
          fmt(s.theta_deg),
          fmt(s.slosh_end, 3) + " " + s.slosh_unit,
          fmt(s.slosh_max, 3) + " " + s.slosh_unit,
          fmt(s.slosh_bound, 3) + " " + s.slosh_unit,
          fmt(s.out_of_bounds_s, 3),
          fmt(s.peak_delta_deg, 3),
          fmt(s.peak_M, 3),
          reported(s.saturated_s, 4),
          reported(s.infeasible_s, 3),
          std::to_string(s.steps),
          std::to_string(s.rhs_calls),
          fmt(s.wall_s, 2),
          fmt(s.energy_residual, 2)};
}

/// Writes what `content` streams to `path` atomically (slosh::write_file_atomically: a
/// temporary and a rename; nothing is left behind on failure or, with
/// slosh::remove_temporaries_on_signals(), on SIGINT/SIGTERM). Throws std::runtime_error.
inline void write_atomically(const fs::path& path,
                             const std::function<void(std::ostream&)>& content) {
  std::ostringstream os;  // default precision, as the std::ofstream it replaces
  content(os);
  write_file_atomically(path, os.str());
}

}  // namespace slosh::examples
