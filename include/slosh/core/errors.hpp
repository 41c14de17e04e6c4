// SPDX-License-Identifier: MIT
// Validation helpers and error types shared by every slosh component.
#pragma once

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace slosh {

/// Thrown when a computation produces a non-finite value (NaN or infinity) that would
/// otherwise leave the library silently.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A NumericalError from which an integrator may recover: the right-hand side (or Jacobian)
/// cannot be evaluated at this state, which may be one of the integrator's trial states rather
/// than the solution (e.g. a coordinate chart's limit, spatial::kMaxPhi). slosh's CVODE stepper
/// reports it to CVODE as a recoverable failure, so CVODE retries with a smaller step; when no
/// smaller step avoids it, the run fails (CV_REPTD_RHSFUNC_ERR, or CV_RHSFUNC_FAIL after 20
/// failures ever closer to one time: the solution itself reached what it refuses) with this
/// error's message and the error nested in the IntegrationError.
class RecoverableError : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

namespace detail {

/// The shortest decimal form that reads back to the same double (std::to_chars), so that a
/// value prints as the user wrote it: -0.1, not -0.10000000000000001; inf, -inf and nan as such.
inline std::string format_value(double value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

/// Builds the message "<field> = <value>: <rule>" used by every validation error.
inline std::string invalid_message(std::string_view field, double value, std::string_view rule) {
  std::string msg(field);
  msg += " = ";
  msg += format_value(value);
  msg += ": ";
  msg += rule;
  return msg;
}

}  // namespace detail

/// Throws std::invalid_argument naming the field, its value and the rule it breaks.
[[noreturn]] inline void throw_invalid(std::string_view field, double value,
                                       std::string_view rule) {
  throw std::invalid_argument(detail::invalid_message(field, value, rule));
}

/// Requires a finite value (not NaN, not infinite).
inline void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value)) throw_invalid(field, value, "must be finite");
}

/// Requires a finite, strictly positive value.
inline void require_positive(std::string_view field, double value) {
  require_finite(field, value);
  if (!(value > 0.0)) throw_invalid(field, value, "must be > 0");
}

/// Requires a finite, non-negative value.
inline void require_non_negative(std::string_view field, double value) {
  require_finite(field, value);
  if (!(value >= 0.0)) throw_invalid(field, value, "must be >= 0");
}

/// The largest distance from the tank centre (the body-axis origin) a position or length of
/// the models may have [m]: a launcher is under 100 m long, so a value beyond this is a unit
/// slip (mm for m) or a typo, refused rather than simulated.
inline constexpr double kMaxPlausibleLength = 1000.0;

/// Requires a finite length or position with |value| <= kMaxPlausibleLength [m].
inline void require_plausible_length(std::string_view field, double value) {
  require_finite(field, value);
  if (!(std::abs(value) <= kMaxPlausibleLength))
    throw_invalid(field, value,
                  "is implausible: must be within +-1000 m of the tank centre (SI units, metres; "
                  "a launcher is under 100 m long)");
}

/// The largest thrust a model may have [N] (issue #26): the largest engines ever built give
/// about 8e6 N (F-1, RD-171), whole first stages about 4e7 N, so a value beyond 1e9 N is a unit
/// slip or a typo. (A dispersed thrust of 1e12 N made a run so stiff that it took 8 minutes and
/// held off SIGINT.)
inline constexpr double kMaxPlausibleThrust = 1e9;

/// The largest gimbal angle [rad]: pi/2. A thrust turned by more than 90 degrees from the axis
/// is not a gimbal (and cos, sin of a huge angle are meaningless: 1e300 rad flew silently).
inline constexpr double kMaxGimbalAngle = std::numbers::pi / 2;

/// Requires a finite thrust 0 <= value <= kMaxPlausibleThrust [N].
inline void require_plausible_thrust(std::string_view field, double value) {
  require_non_negative(field, value);
  if (!(value <= kMaxPlausibleThrust))
    throw_invalid(field, value,
                  "is implausible: must be <= 1e9 N (SI units, newtons; the largest engines give "
                  "about 8e6 N)");
}

/// Requires a finite gimbal angle with |value| <= kMaxGimbalAngle = pi/2 [rad].
inline void require_gimbal_angle(std::string_view field, double value) {
  require_finite(field, value);
  if (!(std::abs(value) <= kMaxGimbalAngle))
    throw_invalid(field, value,
                  "must satisfy |delta| <= pi/2 rad (SI units, radians; a gimbal beyond 90 deg is "
                  "not a gimbal)");
}

/// Indexed field name, e.g. indexed("m", 2) == "m[2]".
inline std::string indexed(std::string_view field, long index) {
  std::string s(field);
  s += '[';
  s += std::to_string(index);
  s += ']';
  return s;
}

}  // namespace slosh
