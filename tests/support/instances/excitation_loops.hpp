// SPDX-License-Identifier: MIT
// Explicit-instantiation declarations of the tank's time-domain run under CVODE
// (slosh::excitation::simulate_tank with CvodeOptions, for both element kinds), defined once in
// closed_loops_spatial.cpp (slosh_instances). Include it in every project unit that calls
// simulate_tank() with CvodeOptions (the tests of slosh/excitation, the Python module): its
// CVODE stepper is about 13 s of -O1 to -O3 per unit (docs/development.md, "Session 21").
#pragma once

#include <optional>

#include <Eigen/Core>

#include "slosh/excitation/time_domain.hpp"
#include "slosh/integrators/tank_time_response.hpp"

#define SLOSH_INSTANTIATE_SIMULATE_TANK(EXTERN, ELEMENT)                            \
  EXTERN template ::slosh::Trajectory                                               \
  slosh::excitation::simulate_tank<ELEMENT, ::slosh::CvodeOptions>(                 \
      const ::slosh::excitation::PrescribedMotionTank<ELEMENT>&,                    \
      const ::slosh::excitation::BaseMotion&, const ::slosh::CvodeOptions&, double, \
      const std::optional<Eigen::VectorXd>&);

#define SLOSH_SIMULATE_TANK_INSTANCES(X) \
  X(::slosh::MassSpringElement)          \
  X(::slosh::PendulumElement)

#if !defined(SLOSH_INSTANCES_DEFINING)
#define SLOSH_EXTERN_SIMULATE_TANK(ELEMENT) SLOSH_INSTANTIATE_SIMULATE_TANK(extern, ELEMENT)
SLOSH_SIMULATE_TANK_INSTANCES(SLOSH_EXTERN_SIMULATE_TANK)
#undef SLOSH_EXTERN_SIMULATE_TANK
#endif
