// SPDX-License-Identifier: MIT
// The options of the built-in campaign scenarios (slosh/campaign/scenarios.hpp, and the spatial
// one of slosh/spatial/campaign.hpp) and their output times: apart from the scenarios, so that a
// unit that needs only these does not compile the planar scenarios' closed loops.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "slosh/core/errors.hpp"

namespace slosh::campaign {

/// Options of the built-in scenarios.
struct ScenarioOptions {
  double t_end = 660.0;  ///< burn length [s] (section 3.2)
  /// Model-validity bound on |eta_n| (m for mass-spring, rad for pendulums); NaN: the examples'
  /// defaults, 0.5 m and 30 deg.
  double slosh_bound = std::numeric_limits<double>::quiet_NaN();
  double delta_max = 5.0 * std::numbers::pi / 180.0;  ///< nominal gimbal limit [rad]
  double moment_max = 300.0;                          ///< nominal moment limit [N m]
  double rtol = 1e-8;                                 ///< CVODE relative tolerance
  double atol = 1e-10;                                ///< CVODE absolute tolerance
  bool energy_balance = true;  ///< integrate the energy balance (the run's accuracy residual)
  long max_steps = 500000;     ///< CVODE steps between two output times
  /// Fly each run again at a 10x tighter tolerance (rtol / 10, atol / 10) and report a run whose
  /// verdict changes as unresolved (Scenario::check; about 2.5x the cost of a campaign). false
  /// gives unchecked statuses, marked so in summary.json ("verdicts_checked": false).
  bool check_verdicts = true;
};

/// Throws std::invalid_argument naming the field, value and rule.
inline void validate(const ScenarioOptions& o) {
  require_positive("ScenarioOptions.t_end", o.t_end);
  if (!std::isnan(o.slosh_bound)) require_positive("ScenarioOptions.slosh_bound", o.slosh_bound);
  require_positive("ScenarioOptions.rtol", o.rtol);
  require_positive("ScenarioOptions.atol", o.atol);
  require_positive("ScenarioOptions.delta_max", o.delta_max);
  require_positive("ScenarioOptions.moment_max", o.moment_max);
  if (o.max_steps <= 0)
    throw_invalid("ScenarioOptions.max_steps", static_cast<double>(o.max_steps), "must be > 0");
}

/// The output (and envelope) times of the built-in scenarios: every 0.1 s to 10 s, every 0.5 s
/// to 60 s, then every 5 s to t_end (321 samples for 660 s), t_end included.
inline std::vector<double> scenario_output_times(double t_end) {
  std::vector<double> t;
  const auto fill = [&](double step, double until) {
    for (;;) {
      const double ti = t.back() + step;
      if (ti > std::min(until, t_end) * (1.0 + 1e-12)) break;
      t.push_back(ti);
    }
  };
  t.push_back(0.0);
  fill(0.1, 10.0);
  fill(0.5, 60.0);
  fill(5.0, t_end);
  if (t.back() < t_end * (1.0 - 1e-12)) t.push_back(t_end);
  // Round the accumulated sums to the grid they stand for (0.30000000000000004 -> 0.3).
  for (double& x : t) x = std::round(x * 1e9) / 1e9;
  return t;
}

}  // namespace slosh::campaign
