// SPDX-License-Identifier: MIT
// Definitions of closed loops declared in closed_loops.hpp: the ideal transformed-input plant.
#define SLOSH_INSTANCES_DEFINING
#include "instances/closed_loops.hpp"

namespace si = slosh::instances;
SLOSH_INSTANTIATE_SIMULATE_IDEAL(, si::TwoMass, slosh::MassSpringLyapunov)
SLOSH_INSTANTIATE_SIMULATE_IDEAL(, si::FourMass, slosh::MassSpringLyapunov)
SLOSH_INSTANTIATE_SIMULATE_IDEAL(, si::Pendulum, slosh::PendulumLyapunov)
