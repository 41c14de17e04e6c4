// SPDX-License-Identifier: MIT
// Must NOT compile: the closed loop's AD Jacobian asked of a policy written for double states
// only. (simulate() flies such a policy with CVODE's difference quotient; a user integrator
// that calls ClosedLoop::jacobian() needs a policy that can be differentiated.) ctest
// (policy_contract.message) checks that the compiler names the problem in one line
// (tests/CMakeLists.txt).
#include "slosh/cvode.hpp"
#include "slosh/models/presets.hpp"

int main() {
  const auto preset = slosh::presets::avum_two_mass();
  const auto v = slosh::make_vehicle<2>(preset.parameters);
  const auto policy = [](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return slosh::Inputs<double>{-0.1 * x(2), 0.0};
  };
  const slosh::ClosedLoop loop(v, policy);
  Eigen::MatrixXd J(8, 8);
  loop.jacobian(0.0, preset.x0, J);
  return 0;
}
