// SPDX-License-Identifier: MIT
// Any callable as a policy: (t, x) -> Inputs<double>, or (t, x, PolicySample&) -> Inputs<double>.
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// A callable that reports: `f(t, x, PolicySample& report) -> Inputs<double>` (t [s], x the
/// plant's state). It returns the inputs to apply and may fill `report.requested` (what it
/// asked for before its own limits), `report.saturated`, `report.infeasible` and
/// `report.extra` (one value per name given to CallablePolicy).
template <class F>
concept ReportingCallable = std::copy_constructible<F> &&
    requires(const F& f, double t, const Eigen::Ref<const Eigen::VectorXd>& x, PolicySample& s) {
  { f(t, x, s) } -> std::convertible_to<Inputs<double>>;
};

/// A policy from a callable written for double states: `f(t, x) -> Inputs<double>` or a
/// ReportingCallable. simulate() wraps a ReportingCallable in it by itself; wrap it yourself to
/// name its extra columns. Its call operator takes `const Eigen::Ref<const Eigen::VectorXd>&`,
/// so it is not differentiable: CVODE's difference-quotient Jacobian is used
/// (IntegratorStats::jacobian says so). It allocates only what `f` allocates.
template <class F>
class CallablePolicy {
 public:
  static constexpr bool kReports = ReportingCallable<F>;
  /// Only a ReportingCallable can say when a limit acted (reports_limits()): the saturated time
  /// of a plain `f(t, x)` that clamps itself is "not reported", not 0.
  static constexpr bool kReportsLimits = kReports;

  /// @param f the callable (copied). @param extra_names names of the values a ReportingCallable
  /// writes into `report.extra` (trajectory columns); their number is checked at every sample.
  explicit CallablePolicy(F f, std::vector<std::string> extra_names = {})
      : f_(std::move(f)), names_(std::move(extra_names)) {
    if (!kReports && !names_.empty()) {
      throw std::invalid_argument(
          "CallablePolicy.extra_names: " + std::to_string(names_.size()) +
          " names given, but the callable takes no PolicySample& to write their values into");
    }
  }

  /// The inputs at (t [s], x).
  Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    if constexpr (kReports) {
      PolicySample unused;
      return f_(t, x, unused);
    } else {
      return f_(t, x);
    }
  }

  /// The sample at (t, x): command = the returned inputs; requested = what the callable wrote
  /// into `report.requested`, or the command if it wrote nothing there.
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    PolicySample s;
    constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
    s.requested = Inputs<double>{kUnset, kUnset};
    if constexpr (kReports) {
      s.command = f_(t, x, s);
    } else {
      s.command = f_(t, x);
    }
    if (std::isnan(s.requested.delta) && std::isnan(s.requested.M)) s.requested = s.command;
    if (s.extra.size() != static_cast<Eigen::Index>(names_.size())) {
      throw std::invalid_argument(
          "CallablePolicy: the callable wrote " + std::to_string(s.extra.size()) +
          " values into report.extra at t = " + std::to_string(t) + " s, but " +
          std::to_string(names_.size()) + " extra_names were given");
    }
    return s;
  }

  /// Names of the extra columns (as given).
  std::vector<std::string> extra_names() const { return names_; }
  /// The callable.
  const F& callable() const { return f_; }

 private:
  F f_;
  std::vector<std::string> names_;
};

}  // namespace slosh
