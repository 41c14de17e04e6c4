// SPDX-License-Identifier: MIT
// What every stepper of the library shares (the CVODE stepper in cvode/stepper.hpp, the RK4
// stepper in ode/rk4.hpp): the check of a step_to() target and the wall-clock accumulator of
// IntegratorStats::wall_time_seconds. Not on the hot path.
#pragma once

#include <chrono>
#include <string>

#include "slosh/core/errors.hpp"

namespace slosh::detail {

/// Checks a step_to() target: finite and time <= t_out <= stop_time (all [s]).
/// @throws std::invalid_argument naming "t_out", its value and the rule.
inline void validate_step_target(double t_out, double time, double stop_time) {
  require_finite("t_out", t_out);
  if (t_out < time) throw_invalid("t_out", t_out, "must be >= time() = " + format_value(time));
  if (t_out > stop_time) {
    throw_invalid("t_out", t_out, "must be <= stop_time = " + format_value(stop_time));
  }
}

/// Adds the wall-clock time of a scope to an accumulator [s].
class WallClock {
 public:
  explicit WallClock(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  WallClock(const WallClock&) = delete;
  WallClock& operator=(const WallClock&) = delete;
  ~WallClock() {
    total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace slosh::detail
