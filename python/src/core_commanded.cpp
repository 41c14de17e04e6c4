// SPDX-License-Identifier: MIT
// The compiled core (core.hpp) of the thesis two-mass closed loop on the commanded-acceleration
// plant, as plain functions (the right-hand side and the AD Jacobian that CVODE calls in
// simulate_commanded_acceleration()), for the scipy LSODA benchmark
// (benchmarks/python/bench_lsoda.py). Compiled at the core's optimization level (-O3 in
// release builds), like the library's own closed loops.
#include <stdexcept>
#include <string>
#include <vector>

#include "core_commanded.hpp"
#include "slosh/control/actuation.hpp"
#include "slosh/models/plants/commanded_acceleration.hpp"
#include "slosh/ode/closed_loop.hpp"

namespace slosh::python {

namespace {

using TwoMass = MassSpringVehicle<2>;
using Plant = CommandedAccelerationPlant<TwoMass>;
using Policy = CommandedAccelerationPolicy<TwoMass, MassSpringLyapunov>;
using Loop = ClosedLoop<Plant, Policy>;

TwoMass fixed_two_mass(const MassSpringV& v) {
  if (v.mode_count() != 2)
    throw std::invalid_argument("vehicle.mode_count = " + std::to_string(v.mode_count()) +
                                ": the commanded two-mass loop needs 2 mass-spring modes");
  std::vector<MassSpringMode> modes;
  for (Eigen::Index n = 0; n < v.mode_count(); ++n) modes.push_back(v.mode(n));
  return TwoMass(v.body(), v.fuel().fixed(), modes,
                 kRequiresFixedMass<typename MassSpringV::ElementKind>);
}

}  // namespace

struct CommandedTwoMassLoop::Impl {
  // Each member holds a pointer to the previous one: built in place, never moved.
  TwoMass vehicle;
  Plant plant;
  Loop loop;
  Impl(const MassSpringV& v, const MassSpringLyapunov& law)
      : vehicle(fixed_two_mass(v)), plant(vehicle), loop(plant, Policy(vehicle, law)) {}
};

CommandedTwoMassLoop::CommandedTwoMassLoop(const MassSpringV& vehicle,
                                           const MassSpringLyapunov& law)
    : impl_(std::make_unique<Impl>(vehicle, law)) {}

CommandedTwoMassLoop::~CommandedTwoMassLoop() = default;

void CommandedTwoMassLoop::rhs(double t, const double* x, double* xdot) const {
  const Eigen::Map<const Eigen::VectorXd> xm(x, kStates);
  Eigen::Map<Eigen::VectorXd> xdm(xdot, kStates);
  impl_->loop.rhs(t, xm, xdm);
}

void CommandedTwoMassLoop::jacobian(double t, const double* x, double* J_row_major) const {
  const Eigen::Map<const Eigen::VectorXd> xm(x, kStates);
  Eigen::Matrix<double, kStates, kStates> J;  // the loop writes it whole
  impl_->loop.jacobian(t, xm, J);
  using RowMajor = Eigen::Matrix<double, kStates, kStates, Eigen::RowMajor>;
  Eigen::Map<RowMajor> out(J_row_major);
  out = J;
}

}  // namespace slosh::python
