// SPDX-License-Identifier: MIT
// Definitions of closed loops declared in closed_loops.hpp: open loops and the pendulum LQR.
#define SLOSH_INSTANCES_DEFINING
#include "instances/closed_loops.hpp"

namespace si = slosh::instances;
SLOSH_INSTANTIATE_SIMULATE(, si::TwoMass, slosh::FixedInputs)
SLOSH_INSTANTIATE_SIMULATE(, si::FourMass, slosh::FixedInputs)
SLOSH_INSTANTIATE_SIMULATE(, si::Pendulum, slosh::FixedInputs)
SLOSH_INSTANTIATE_SIMULATE(, si::Pendulum, slosh::LqrPolicy)
SLOSH_INSTANTIATE_LINEARIZE(, si::TwoMass)
SLOSH_INSTANTIATE_LINEARIZE(, si::Pendulum)
