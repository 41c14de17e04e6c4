// SPDX-License-Identifier: MIT
// Actuator errors between a controller and the vehicle: a thrust misalignment (an angle
// added to the gimbal angle the thrust acts at), a gimbal gain error and the same for the pitching
// moment. The dispersion campaigns draw them; a policy wrapper, so any physical policy gets them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"

namespace slosh {

/// The errors: the vehicle receives delta_scale delta + delta_bias and moment_scale M +
/// moment_bias for the controller's (delta, M). The defaults are no error.
struct ActuatorErrorParameters {
  double delta_bias = 0.0;    ///< thrust misalignment [rad], |.| < pi/2
  double delta_scale = 1.0;   ///< gimbal gain (1 + gain error), > 0
  double moment_bias = 0.0;   ///< pitching-moment bias [N m]
  double moment_scale = 1.0;  ///< pitching-moment gain, > 0
};

/// Throws std::invalid_argument naming the field, its value and the rule.
inline void validate(const ActuatorErrorParameters& e) {
  require_finite("ActuatorErrorParameters.delta_bias", e.delta_bias);
  if (!(std::abs(e.delta_bias) < 1.5707963267948966))
    throw_invalid("ActuatorErrorParameters.delta_bias", e.delta_bias,
                  "must satisfy |.| < pi/2 rad");
  require_positive("ActuatorErrorParameters.delta_scale", e.delta_scale);
  require_finite("ActuatorErrorParameters.moment_bias", e.moment_bias);
  require_positive("ActuatorErrorParameters.moment_scale", e.moment_scale);
}

/// Wraps a physical policy P: the plant receives P's inputs with the actuator errors applied.
/// Differentiable when P is; allocation-free when P is. Its report() is P's with `applied`
/// replaced by what the plant receives (the limits' `saturated` and `infeasible` flags stay
/// those of the command).
template <PhysicalPolicy P>
class ActuatorErrors {
 public:
  /// Its samples say when a limit acted only if the wrapped policy's do (reports_limits()).
  static constexpr bool kReportsLimits = reports_limits<P>();

  ActuatorErrors(P policy, ActuatorErrorParameters errors)
      : policy_(std::move(policy)), errors_(errors) {
    validate(errors_);
  }

  template <class D>
  requires PhysicalPolicyFor<P, Eigen::MatrixBase<D>> Inputs<typename D::Scalar>
  operator()(double t, const Eigen::MatrixBase<D>& x) const {
    Inputs<typename D::Scalar> u = policy_(t, x);
    u.delta = u.delta * errors_.delta_scale + errors_.delta_bias;
    u.M = u.M * errors_.moment_scale + errors_.moment_bias;
    return u;
  }

  PolicySample report(double t, const Eigen::VectorXd& x) const {
    PolicySample s;
    if constexpr (ReportingPolicy<P>) {
      s = policy_.report(t, x);
    } else {
      s.command = policy_(t, x);
      s.requested = s.command;
    }
    s.command.delta = s.command.delta * errors_.delta_scale + errors_.delta_bias;
    s.command.M = s.command.M * errors_.moment_scale + errors_.moment_bias;
    return s;
  }
  std::vector<std::string> extra_names() const {
    if constexpr (ReportingPolicy<P>)
      return policy_.extra_names();
    else
      return {};
  }

  [[nodiscard]] const P& policy() const { return policy_; }
  [[nodiscard]] const ActuatorErrorParameters& errors() const { return errors_; }

 private:
  P policy_;
  ActuatorErrorParameters errors_;
};

}  // namespace slosh
