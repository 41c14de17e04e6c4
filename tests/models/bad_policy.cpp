// SPDX-License-Identifier: MIT
// Must NOT compile: a policy written for double states only, simulated with the default
// automatic-differentiation Jacobian. ctest (policy_contract.message) checks that the compiler
// names the problem in one line (tests/CMakeLists.txt).
#include "slosh/cvode.hpp"
#include "slosh/models/presets.hpp"

int main() {
  const auto preset = slosh::presets::avum_two_mass();
  const auto v = slosh::make_vehicle<2>(preset.parameters);
  const auto policy = [](double, const Eigen::VectorXd& x) {
    return slosh::Inputs<double>{-0.1 * x(2), 0.0};
  };
  slosh::SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  return static_cast<int>(slosh::simulate(v, policy, preset.x0, opt).size());
}
