// SPDX-License-Identifier: MIT
// Explicit-instantiation declarations of the spatial closed loops (slosh/spatial/simulate.hpp;
// the constant-mass and depleting vehicles, the PID's WithAttitudeIntegral over either, the
// rate-limited gimbal servo),
// defined once in closed_loops_spatial.cpp (slosh_instances). Include it in every project unit
// that flies a spatial vehicle (it includes slosh/spatial/simulate.hpp, pid.hpp and gimbal.hpp;
// the instantiations a unit would make are deferred to its end, after these declarations).
#pragma once

/// @file
/// spatial::simulate_policy() type-erases the policy, so one CVODE stepper per plant type
/// serves every policy; without these declarations each unit that calls it compiles that
/// stepper (and the vehicle's right-hand side) again, about 20 s of -O3 per unit. A build-time
/// device of the project's own targets, as closed_loops.hpp; users' code does not need it.

#include <Eigen/Core>

#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/gimbal.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/vehicle.hpp"

#define SLOSH_INSTANTIATE_SPATIAL_SIMULATE(PREFIX, PLANT)                                        \
  namespace slosh::spatial::detail {                                                             \
  PREFIX template Run simulate_plant<PLANT>(const PLANT&, const Policy&, const Eigen::VectorXd&, \
                                            const SimulationOptions&);                           \
  }

// Each plant the project's tests, examples and benchmarks fly (a new one goes here and into
// closed_loops_spatial.cpp).
#define SLOSH_SPATIAL_PLANTS(X)                                                 \
  X(::slosh::spatial::Vehicle)                                                  \
  X(::slosh::spatial::DepletingVehicle)                                         \
  X(::slosh::spatial::WithAttitudeIntegral<::slosh::spatial::Vehicle>)          \
  X(::slosh::spatial::WithAttitudeIntegral<::slosh::spatial::DepletingVehicle>) \
  X(::slosh::spatial::RateLimitedGimbal<::slosh::spatial::Vehicle>)

#if !defined(SLOSH_INSTANCES_DEFINING)
#define SLOSH_SPATIAL_EXTERN(PLANT) SLOSH_INSTANTIATE_SPATIAL_SIMULATE(extern, PLANT)
SLOSH_SPATIAL_PLANTS(SLOSH_SPATIAL_EXTERN)
#undef SLOSH_SPATIAL_EXTERN
#endif
