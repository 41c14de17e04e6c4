// SPDX-License-Identifier: MIT
// Explicit-instantiation declarations of the closed loops that tests, examples and benchmarks
// share, so that each (vehicle, policy) pair is compiled once per build (slosh_instances).
#pragma once

/// @file
/// Every translation unit that simulates one of the pairs below includes this header: the
/// `extern template` declarations stop the compiler from instantiating simulate() (and with it
/// the closed loop's automatic-differentiation Jacobian, the heaviest code of the library)
/// in that unit; the definitions are compiled once into the `slosh_instances` library
/// (closed_loops_*.cpp). Users' code does not need this: it is a build-time device of the
/// project's own targets. A pair not listed here still works; it is instantiated where used.

#include <cstddef>

#include <Eigen/Core>

#include "slosh/control/actuation.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"

namespace slosh::instances {

using TwoMass = MassSpringVehicle<2>;   ///< Table 3.1 (two mass-spring modes)
using FourMass = MassSpringVehicle<4>;  ///< Table 3.2 (four mass-spring modes)
using Pendulum = PendulumVehicle<1>;    ///< Table 4.1 (one pendulum)

using TwoMassActuated = ExactInversion<TwoMass, MassSpringLyapunov>;
using FourMassActuated = ExactInversion<FourMass, MassSpringLyapunov>;
using PendulumActuated = ExactInversion<Pendulum, PendulumLyapunov>;
using TwoMassServo = RateLimitedGimbal<TwoMass>;

}  // namespace slosh::instances

/// X(Vehicle, Policy) for every physical-plant pair simulate() is instantiated for.
#define SLOSH_SIMULATE_INSTANCES(X)                                     \
  X(::slosh::instances::TwoMass, ::slosh::FixedInputs)                  \
  X(::slosh::instances::FourMass, ::slosh::FixedInputs)                 \
  X(::slosh::instances::Pendulum, ::slosh::FixedInputs)                 \
  X(::slosh::instances::Pendulum, ::slosh::LqrPolicy)                   \
  X(::slosh::instances::TwoMass, ::slosh::instances::TwoMassActuated)   \
  X(::slosh::instances::FourMass, ::slosh::instances::FourMassActuated) \
  X(::slosh::instances::Pendulum, ::slosh::instances::PendulumActuated) \
  X(::slosh::instances::TwoMassServo, ::slosh::instances::TwoMassActuated)

/// X(Vehicle, TransformedPolicy) for every pair simulate_commanded_acceleration() is instantiated
/// for.
#define SLOSH_SIMULATE_IDEAL_INSTANCES(X)                      \
  X(::slosh::instances::TwoMass, ::slosh::MassSpringLyapunov)  \
  X(::slosh::instances::FourMass, ::slosh::MassSpringLyapunov) \
  X(::slosh::instances::Pendulum, ::slosh::PendulumLyapunov)

/// X(Vehicle) for every vehicle linearize() and design_lqr() are instantiated for.
#define SLOSH_LINEARIZE_INSTANCES(X) \
  X(::slosh::instances::TwoMass)     \
  X(::slosh::instances::Pendulum)

// The declarations (EXTERN = extern) and, in closed_loops_*.cpp, the definitions (EXTERN empty).
#define SLOSH_INSTANTIATE_SIMULATE(EXTERN, V, P)                                     \
  EXTERN template ::slosh::Trajectory slosh::simulate<V, P, std::nullptr_t>(         \
      const V&, const P&, const Eigen::VectorXd&, const ::slosh::SimulationOptions&, \
      std::nullptr_t&&);
#define SLOSH_INSTANTIATE_SIMULATE_IDEAL(EXTERN, V, P)                               \
  EXTERN template ::slosh::Trajectory                                                \
  slosh::simulate_commanded_acceleration<V, P, std::nullptr_t>(                      \
      const V&, const P&, const Eigen::VectorXd&, const ::slosh::SimulationOptions&, \
      std::nullptr_t&&);
#define SLOSH_INSTANTIATE_LINEARIZE(EXTERN, V)                                \
  EXTERN template ::slosh::LinearModel slosh::linearize<V>(                   \
      const V&, const Eigen::VectorXd&, const ::slosh::Inputs<double>&,       \
      std::span<const Eigen::Index>, std::span<const ::slosh::InputChannel>); \
  EXTERN template ::slosh::LqrDesign slosh::design_lqr<V>(                    \
      const V&, const Eigen::VectorXd&, const ::slosh::Inputs<double>&,       \
      std::span<const Eigen::Index>, std::span<const ::slosh::InputChannel>,  \
      const Eigen::MatrixXd&, const Eigen::MatrixXd&, const ::slosh::ControllabilityOptions&);

#define SLOSH_EXTERN_SIMULATE(V, P) SLOSH_INSTANTIATE_SIMULATE(extern, V, P)
#define SLOSH_EXTERN_SIMULATE_IDEAL(V, P) SLOSH_INSTANTIATE_SIMULATE_IDEAL(extern, V, P)
#define SLOSH_EXTERN_LINEARIZE(V) SLOSH_INSTANTIATE_LINEARIZE(extern, V)

#if !defined(SLOSH_INSTANCES_DEFINING)
SLOSH_SIMULATE_INSTANCES(SLOSH_EXTERN_SIMULATE)
SLOSH_SIMULATE_IDEAL_INSTANCES(SLOSH_EXTERN_SIMULATE_IDEAL)
SLOSH_LINEARIZE_INSTANCES(SLOSH_EXTERN_LINEARIZE)
#endif
