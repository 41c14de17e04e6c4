// SPDX-License-Identifier: MIT
// Case (c): the section 4.2.1 LQR on the physical pendulum plant (Table 4.1).
#include <array>

#include "slosh/control/lqr_policy.hpp"
#include "slosh/cvode.hpp"
#include "support/cases_impl.hpp"

namespace slosh::bench::detail {
namespace {

/// Section 4.2.1: states [theta, theta_dot, psi, psi_dot], inputs [delta, M], Q = I,
/// R = diag(10, 0.01), designed at rest with v_x = 10000 m/s (as in
/// tests/control/lqr_policy_test.cpp).
LqrDesign pendulum_design(const PendulumVehicle<1>& v) {
  const std::array<Eigen::Index, 4> states{2, 3, 4, 5};
  const std::array<Input, 2> inputs{Input::kDelta, Input::kMoment};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(0) = 10000.0;
  Eigen::Matrix2d R;
  R << 10.0, 0.0, 0.0, 0.01;
  return design_lqr(v, x, Inputs<double>{}, states, inputs, Eigen::Matrix4d::Identity(), R);
}

struct PendulumCase {
  PendulumVehicle<1> vehicle = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  LqrPolicy policy{pendulum_design(vehicle)};
};

}  // namespace

LibraryRun run_pendulum_lqr(const CvodeOptions& options, const Eigen::VectorXd& x0) {
  static const PendulumCase c;
  SimulationOptions opt;
  opt.cvode = options;
  return timed([&] { return simulate(c.vehicle, c.policy, x0, opt); });
}

}  // namespace slosh::bench::detail
