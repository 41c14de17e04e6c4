// SPDX-License-Identifier: MIT
// Must NOT compile: a "policy" of the wrong shape (it returns a bare double, not the plant's
// inputs). ctest (policy_contract.shape_message) checks that simulate() says in one line what
// a policy is (tests/CMakeLists.txt).
#include "slosh/cvode.hpp"
#include "slosh/models/presets.hpp"

int main() {
  const auto preset = slosh::presets::avum_two_mass();
  const auto v = slosh::make_vehicle<2>(preset.parameters);
  const auto not_a_policy = [](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return -0.1 * x(2);
  };
  slosh::SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  return static_cast<int>(slosh::simulate(v, not_a_policy, preset.x0, opt).size());
}
