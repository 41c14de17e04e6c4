// SPDX-License-Identifier: MIT
// Explicit-instantiation declarations of the spatial closed loops (slosh/spatial/simulate.hpp;
// the constant-mass and depleting vehicles and the PID's WithAttitudeIntegral),
// defined once in closed_loops_spatial.cpp (slosh_instances). Include it in every project unit
// that flies a spatial vehicle (it includes slosh/spatial/simulate.hpp and pid.hpp; the
// instantiations a unit would make are deferred to its end, after these declarations).
#pragma once

/// @file
/// spatial::simulate_policy() type-erases the policy, so one CVODE stepper per plant type
/// serves every policy; without these declarations each unit that calls it compiles that
/// stepper (and the vehicle's right-hand side) again, about 20 s of -O3 per unit. A build-time
/// device of the project's own targets, as closed_loops.hpp; users' code does not need it.

#include <Eigen/Core>

#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/vehicle.hpp"

#define SLOSH_INSTANTIATE_SPATIAL_SIMULATE(PREFIX, PLANT)                                        \
  namespace slosh::spatial::detail {                                                             \
  PREFIX template Run simulate_plant<PLANT>(const PLANT&, const Policy&, const Eigen::VectorXd&, \
                                            const SimulationOptions&);                           \
  }

namespace slosh::spatial {
class WithAttitudeIntegral;  // spatial/pid.hpp, included below
}  // namespace slosh::spatial

#if !defined(SLOSH_INSTANCES_DEFINING)
SLOSH_INSTANTIATE_SPATIAL_SIMULATE(extern, ::slosh::spatial::Vehicle)
SLOSH_INSTANTIATE_SPATIAL_SIMULATE(extern, ::slosh::spatial::DepletingVehicle)
SLOSH_INSTANTIATE_SPATIAL_SIMULATE(extern, ::slosh::spatial::WithAttitudeIntegral)
#endif

#include "slosh/spatial/pid.hpp"
