// SPDX-License-Identifier: MIT
// The README's usage example: build the two-mass AVUM vehicle, linearize it, simulate 60 s.
#include <iostream>

#include <slosh/cvode.hpp>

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
  return traj.t.back() == 60.0 ? 0 : 1;
}
