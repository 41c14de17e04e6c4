// SPDX-License-Identifier: MIT
// Cases (a) and (b): corrected Lyapunov law with the thesis gains, ideal transformed-input mode.
#include "instances/closed_loops.hpp"  // build-time device: shared instantiations
#include "slosh/cvode.hpp"
#include "support/cases_impl.hpp"

namespace slosh::bench::detail {
namespace {

const MassSpringLyapunov& law() {
  static const MassSpringLyapunov l{thesis_mass_spring_gains(), MassSpringLaw::kCorrected};
  return l;
}

}  // namespace

LibraryRun run_two_mass(const CvodeOptions& options, const Eigen::VectorXd& x0,
                        bool energy_balance) {
  static const auto vehicle = make_vehicle<2>(presets::avum_two_mass().parameters);
  SimulationOptions opt;
  opt.cvode = options;
  opt.energy_balance = energy_balance;
  return timed([&] { return simulate_commanded_acceleration(vehicle, law(), x0, opt); });
}

LibraryRun run_four_mass(const CvodeOptions& options, const Eigen::VectorXd& x0,
                         bool energy_balance) {
  static const auto vehicle = make_vehicle<4>(presets::avum_four_mass().parameters);
  SimulationOptions opt;
  opt.cvode = options;
  opt.energy_balance = energy_balance;
  return timed([&] { return simulate_commanded_acceleration(vehicle, law(), x0, opt); });
}

}  // namespace slosh::bench::detail

namespace slosh::bench {
namespace {

using TwoMassVehicle = MassSpringVehicle<2>;
using TwoMassLoop = ClosedLoop<CommandedAccelerationPlant<TwoMassVehicle>,
                               CommandedAccelerationPolicy<TwoMassVehicle, MassSpringLyapunov>>;

const TwoMassLoop& two_mass_loop() {
  static const TwoMassVehicle vehicle = make_vehicle<2>(presets::avum_two_mass().parameters);
  static const CommandedAccelerationPlant<TwoMassVehicle> plant(vehicle);
  static const TwoMassLoop loop(
      plant,
      CommandedAccelerationPolicy<TwoMassVehicle, MassSpringLyapunov>(vehicle, detail::law()));
  return loop;
}

}  // namespace

void two_mass_closed_loop_rhs(const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
  const Eigen::Map<const Eigen::VectorXd> xm(x.data(), x.size());
  Eigen::Map<Eigen::VectorXd> xdm(xdot.data(), xdot.size());
  two_mass_loop().rhs(0.0, xm, xdm);
}

void two_mass_closed_loop_jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) {
  const Eigen::Map<const Eigen::VectorXd> xm(x.data(), x.size());
  Eigen::Map<Eigen::MatrixXd> Jm(J.data(), J.rows(), J.cols());
  Jm.setZero();
  two_mass_loop().jacobian(0.0, xm, Jm);
}

}  // namespace slosh::bench
