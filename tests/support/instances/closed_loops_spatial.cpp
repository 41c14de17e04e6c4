// SPDX-License-Identifier: MIT
// Definitions of the spatial closed loops declared in spatial_loops.hpp: the CVODE run of a
// constant-mass and of a depleting spatial vehicle, and of the vehicle with a PID's integrals,
// under a type-erased policy.
#define SLOSH_INSTANCES_DEFINING
#include "instances/spatial_loops.hpp"

SLOSH_INSTANTIATE_SPATIAL_SIMULATE(, ::slosh::spatial::Vehicle)
SLOSH_INSTANTIATE_SPATIAL_SIMULATE(, ::slosh::spatial::DepletingVehicle)
SLOSH_INSTANTIATE_SPATIAL_SIMULATE(, ::slosh::spatial::WithAttitudeIntegral)
