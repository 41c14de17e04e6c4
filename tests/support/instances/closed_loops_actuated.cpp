// SPDX-License-Identifier: MIT
// Definitions of closed loops declared in closed_loops.hpp: Lyapunov laws behind the actuators.
#define SLOSH_INSTANCES_DEFINING
#include "instances/closed_loops.hpp"

namespace si = slosh::instances;
SLOSH_INSTANTIATE_SIMULATE(, si::TwoMass, si::TwoMassActuated)
SLOSH_INSTANTIATE_SIMULATE(, si::FourMass, si::FourMassActuated)
SLOSH_INSTANTIATE_SIMULATE(, si::Pendulum, si::PendulumActuated)
SLOSH_INSTANTIATE_SIMULATE(, si::TwoMassServo, si::TwoMassActuated)
