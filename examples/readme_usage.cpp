// SPDX-License-Identifier: MIT
// The README's usage example: build the two-mass AVUM vehicle, simulate 60 s with the gimbal
// held, then with a policy of one's own, written both ways (differentiable and double only).
#include <algorithm>
#include <cmath>
#include <iostream>

#include <slosh/cvode.hpp>

// A PD attitude law as a template over the state: CVODE's Newton Jacobian goes through it by
// automatic differentiation.
struct PdLaw {
  double kp, kd, limit;
  template <class D>
  slosh::Inputs<typename D::Scalar> operator()(double, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    S delta = -(kp * x(slosh::state_index::kTheta) + kd * x(slosh::state_index::kThetaDot));
    if (slosh::scalar_value(delta) > limit) delta = S(limit);  // a clamped input is a constant
    if (slosh::scalar_value(delta) < -limit) delta = S(-limit);
    return {delta, S(0.0)};
  }
};

int main() {
  // Table 3.1 of the thesis (two mass-spring modes) with its initial state and burn time.
  const auto preset = slosh::presets::avum_two_mass();
  const auto vehicle = slosh::make_vehicle<2>(preset.parameters);  // N = 2, fixed size

  // Physics at a glance: fuel mass, and the state derivative at the initial state.
  std::cout << "fuel mass " << vehicle.fuel_mass() << " kg, a_x at rest "
            << vehicle.nominal_axial_acceleration() << " m/s^2\n";
  const Eigen::VectorXd xdot = vehicle.derivative(preset.x0, slosh::Inputs<double>{0.0, 0.0});
  std::cout << "theta_ddot(0) = " << xdot(slosh::state_index::kThetaDot) << " rad/s^2\n";

  // Simulate 60 s with the gimbal held at 0.1 deg (BDF, automatic-differentiation Jacobian).
  slosh::SimulationOptions options;
  options.cvode.stop_time = 60.0;
  const slosh::Trajectory traj = slosh::simulate(
      vehicle, slosh::FixedInputs{0.1 * slosh::presets::kDeg, 0.0}, preset.x0, options);
  std::cout << "theta(60 s) = " << traj.x.back()(slosh::state_index::kTheta) << " rad after "
            << traj.stats.steps << " steps and " << traj.stats.total_rhs_evals << " RHS calls\n";

  // A policy of one's own, as in the README: the PD law with a 5 deg gimbal limit, as the
  // struct above and as a lambda written for double states (CVODE's difference quotient).
  const double limit = 5.0 * slosh::presets::kDeg;
  const auto with_ad = slosh::simulate(vehicle, PdLaw{0.4, 0.5, limit}, preset.x0, options);
  const auto pd = [limit](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    const double d =
        -(0.4 * x(slosh::state_index::kTheta) + 0.5 * x(slosh::state_index::kThetaDot));
    return slosh::Inputs<double>{std::clamp(d, -limit, limit), 0.0};
  };
  const auto with_dq = slosh::simulate(vehicle, pd, preset.x0, options);
  const double theta_ad = with_ad.x.back()(slosh::state_index::kTheta);
  const double theta_dq = with_dq.x.back()(slosh::state_index::kTheta);
  std::cout << "PD, " << with_ad.stats.jacobian << ": theta(60 s) = " << theta_ad << " rad, "
            << with_ad.stats.steps << " steps\n"
            << "PD, " << with_dq.stats.jacobian << ": theta(60 s) = " << theta_dq << " rad, "
            << with_dq.stats.steps << " steps\n";

  // The program is a test too: both runs reach 60 s, the PD law settles the 5 deg attitude
  // error, and the two Jacobians give the same trajectory to the integration tolerance.
  const double theta0 = preset.x0(slosh::state_index::kTheta);
  const bool ok = traj.t.back() == 60.0 && with_ad.t.back() == 60.0 && with_dq.t.back() == 60.0 &&
                  std::abs(theta_ad) < 0.05 * theta0 &&
                  std::abs(theta_dq - theta_ad) < 1e-6 * theta0 &&
                  with_dq.stats.jacobian == "difference quotient (CVODE)";
  return ok ? 0 : 1;
}
