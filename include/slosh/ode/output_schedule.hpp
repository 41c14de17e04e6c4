// SPDX-License-Identifier: MIT
// Output schedules (uniform grid, explicit times, every step): which samples an integration
// delivers. integrate_times() (ode/integrate.hpp) drives a stepper over one. No SUNDIALS.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "slosh/core/errors.hpp"

namespace slosh {

/// Output on a uniform grid anchored at the initial time t0 (set at construction or reinit).
///
/// Set exactly one of `dt` and `count`:
/// - `dt` > 0 [s]: samples at t0 + k*dt while that is before stop_time, then stop_time itself
///   (the last interval may be shorter than dt; an interval shorter than 1e-9*dt is merged).
/// - `count` > 0: `count` equal intervals between t0 and stop_time (count + 1 samples).
struct OutputGrid {
  double dt = 0.0;  ///< Sample spacing [s]; 0 = not used.
  long count = 0;   ///< Number of equal output intervals; 0 = not used.
};

/// Output at an explicit list of times [s]: strictly increasing, finite, within [t0, stop_time].
/// A listed t0 is not duplicated; stop_time is appended when the list ends before it.
struct OutputTimes {
  std::vector<double> times;  ///< Requested output times [s].
};

/// Output after every internal step of the stepper (CVODE's CV_ONE_STEP mode); the samples
/// are the exact internal states, not interpolated values.
struct OutputEveryStep {};

/// Output schedule: a uniform grid, an explicit list of times, or every internal step.
/// Whatever the schedule, the initial point is the first sample, root events add samples,
/// and the last sample of a completed integration is exactly stop_time.
using OutputSpec = std::variant<OutputGrid, OutputTimes, OutputEveryStep>;

// The former names of the output schedules, which were first slosh::Cvode's: the same types
// (deprecated; kept one minor version, CHANGELOG "Deprecated").
/// Former name of OutputGrid.
using CvodeGrid [[deprecated("use slosh::OutputGrid")]] = OutputGrid;
/// Former name of OutputTimes.
using CvodeTimes [[deprecated("use slosh::OutputTimes")]] = OutputTimes;
/// Former name of OutputEveryStep.
using CvodeEveryStep [[deprecated("use slosh::OutputEveryStep")]] = OutputEveryStep;
/// Former name of OutputSpec.
using CvodeOutput [[deprecated("use slosh::OutputSpec")]] = OutputSpec;

namespace detail {

/// Validates what of `output` depends neither on t0 nor on stop_time.
inline void validate_output(const OutputSpec& output) {
  if (const auto* grid = std::get_if<OutputGrid>(&output)) {
    const bool has_dt = grid->dt != 0.0;
    const bool has_count = grid->count != 0;
    if (has_dt == has_count) {
      throw_invalid("output.dt", grid->dt, "exactly one of output.dt and output.count must be set");
    }
    if (has_dt) require_positive("output.dt", grid->dt);
    if (has_count && grid->count < 0) {
      throw_invalid("output.count", static_cast<double>(grid->count), "must be > 0");
    }
  }
}

/// Validates `output` against the anchor t0 [s] and the stop time [s] (t0 < stop_time).
inline void validate_output_at(const OutputSpec& output, double t0, double stop_time) {
  if (const auto* grid = std::get_if<OutputGrid>(&output); grid != nullptr && grid->dt > 0.0) {
    if ((stop_time - t0) / grid->dt > 1e12) {
      throw_invalid("output.dt", grid->dt, "gives more than 1e12 output intervals");
    }
  }
  if (const auto* list = std::get_if<OutputTimes>(&output)) {
    const std::vector<double>& ts = list->times;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const auto field = [i] { return indexed("output.times", static_cast<long>(i)); };
      if (!std::isfinite(ts[i])) require_finite(field(), ts[i]);
      if (ts[i] < t0) throw_invalid(field(), ts[i], "must be >= t0 = " + format_value(t0));
      if (ts[i] > stop_time) {
        throw_invalid(field(), ts[i], "must be <= stop_time = " + format_value(stop_time));
      }
      if (i > 0 && !(ts[i] > ts[i - 1])) {
        throw_invalid(field(), ts[i],
                      "must be > output.times[" + std::to_string(i - 1) +
                          "] = " + format_value(ts[i - 1]) + " (strictly increasing)");
      }
    }
  }
}

}  // namespace detail

/// The output times of an OutputSpec between an anchor t0 and a stop time: answers "which is
/// the next output time after t?". Built once per integrate_times() call (it copies a
/// OutputTimes list); next_after() does not allocate.
class OutputSchedule {
 public:
  /// @param output     The schedule; validated (std::invalid_argument naming the field).
  /// @param origin     Anchor t0 of a uniform grid, and lower bound of listed times [s].
  /// @param stop_time  End of the integration [s], > origin; always the last output time.
  OutputSchedule(const OutputSpec& output, double origin, double stop_time)
      : output_(&output), origin_(origin), stop_(stop_time) {
    detail::validate_output(output);
    detail::validate_output_at(output, origin, stop_time);
    if (const auto* list = std::get_if<OutputTimes>(&output)) times_ = list->times;
    if (times_.empty() || times_.back() < stop_) times_.push_back(stop_);
  }

  /// True for OutputEveryStep: the samples are the internal steps, not given times.
  [[nodiscard]] bool every_step() const noexcept {
    return std::holds_alternative<OutputEveryStep>(*output_);
  }

  /// The first output time strictly after t [s] (none when t >= stop_time). For
  /// OutputEveryStep, stop_time.
  [[nodiscard]] std::optional<double> next_after(double t) const {
    if (t >= stop_) return std::nullopt;
    if (const auto* grid = std::get_if<OutputGrid>(output_)) {
      const double span = stop_ - origin_;
      long n = 0;
      double h = 0.0;
      if (grid->count > 0) {
        n = grid->count;
        h = span / static_cast<double>(n);
      } else {
        h = grid->dt;
        n = std::max(1L, static_cast<long>(std::ceil(span / h - 1e-9)));
      }
      const auto at = [&](long k) {
        if (k >= n) return stop_;
        return grid->count > 0 ? origin_ + span * (static_cast<double>(k) / static_cast<double>(n))
                               : origin_ + static_cast<double>(k) * h;
      };
      long k = std::clamp(static_cast<long>(std::floor((t - origin_) / h)) + 1, 1L, n);
      while (k > 1 && at(k - 1) > t) --k;
      while (k < n && at(k) <= t) ++k;
      return at(k);
    }
    if (std::holds_alternative<OutputTimes>(*output_)) {
      const auto it = std::upper_bound(times_.begin(), times_.end(), t);
      return it == times_.end() ? std::nullopt : std::optional<double>(*it);
    }
    return stop_;  // OutputEveryStep
  }

 private:
  const OutputSpec* output_;
  double origin_;
  double stop_;
  std::vector<double> times_;  // OutputTimes list with stop_time appended
};

}  // namespace slosh
