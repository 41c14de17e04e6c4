// SPDX-License-Identifier: MIT
// Definitions of the spatial closed loops declared in spatial_loops.hpp: the CVODE run of a
// constant-mass and of a depleting spatial vehicle, of either with a PID's integrals, and of the
// vehicle behind the rate-limited gimbal servo, under a type-erased policy; and the tank's
// time-domain run under CVODE (excitation_loops.hpp).
#define SLOSH_INSTANCES_DEFINING
#include "instances/excitation_loops.hpp"
#include "instances/spatial_loops.hpp"

#define SLOSH_SIMULATE_TANK_DEFINE(ELEMENT) SLOSH_INSTANTIATE_SIMULATE_TANK(, ELEMENT)
SLOSH_SIMULATE_TANK_INSTANCES(SLOSH_SIMULATE_TANK_DEFINE)

#define SLOSH_SPATIAL_DEFINE(PLANT) SLOSH_INSTANTIATE_SPATIAL_SIMULATE(, PLANT)
SLOSH_SPATIAL_PLANTS(SLOSH_SPATIAL_DEFINE)
