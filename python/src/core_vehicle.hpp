// SPDX-License-Identifier: MIT
// Definitions of the compiled core for one vehicle type V (core.hpp): simulate() under the
// built-in policies, linearization, LQR design and state-space models. Everything here shares
// one automatic-differentiation scalar (Eigen::AutoDiffScalar<VectorXd>: the dynamic-N closed
// loop's Jacobian and linearize() use the same), so the vehicle's AD code is compiled once per
// unit. Included by core_mass_spring.cpp and core_pendulum.cpp only.
#pragma once

#include "core.hpp"
#include "slosh/analysis/state_space.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/integrators/simulate.hpp"

namespace slosh::python {

/// run() with the trajectory's limits_reported (also a failed run's partial one) set to whether
/// the held policy reports its limits (AnyPolicy::reports_limits: the variant always does).
template <class V, class Run>
Trajectory with_reported_limits(const AnyPolicy<V>& policy, Run&& run) {
  const bool reports = policy.reports_limits();
  try {
    Trajectory tr = run();
    tr.limits_reported = reports;
    return tr;
  } catch (const IntegrationFailure& e) {
    Trajectory partial = e.partial();
    partial.limits_reported = reports;
    throw IntegrationFailure(e, std::move(partial));
  }
}

template <class V>
Trajectory simulate_builtin(const V& vehicle, const AnyPolicy<V>& policy, const Eigen::VectorXd& x0,
                            const SimulationOptions& options, Interval& released,
                            const std::atomic<bool>* stop) {
  AnyPolicy<V> run_policy = policy;
  run_policy.set_stop(stop);
  const GilRelease release;  // the built-in policies run without Python
  const ReleasedInterval stamp(released);
  return with_reported_limits(policy, [&] { return simulate(vehicle, run_policy, x0, options); });
}

template <class V>
std::vector<std::pair<double, double>> time_builtin(const V& vehicle, const AnyPolicy<V>& policy,
                                                    const Eigen::VectorXd& x0,
                                                    const SimulationOptions& options, int repeats,
                                                    bool release_gil) {
  std::vector<std::pair<double, double>> times;
  times.reserve(static_cast<std::size_t>(std::max(repeats, 0)));
  auto runs = [&] {
    for (int k = 0; k < repeats; ++k) {
      const double start = steady_seconds();
      { const Trajectory tr = simulate(vehicle, policy, x0, options); }  // made and dropped
      times.emplace_back(start, steady_seconds());
    }
  };
  if (release_gil) {
    const GilRelease release;
    runs();
  } else {
    runs();  // holding the GIL: the control case of the GIL test
  }
  return times;
}

template <class V>
LinearModel linearize_vehicle(const V& vehicle, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                              const std::vector<Eigen::Index>& states,
                              const std::vector<InputChannel>& inputs) {
  return linearize(vehicle, x0, u0, states, inputs);
}

template <class V>
LqrDesign design_lqr_vehicle(const V& vehicle, const Eigen::VectorXd& x_ref,
                             const Inputs<double>& u_ref, const std::vector<Eigen::Index>& states,
                             const std::vector<InputChannel>& inputs, const Eigen::MatrixXd& Q,
                             const Eigen::MatrixXd& R) {
  return design_lqr(vehicle, x_ref, u_ref, states, inputs, Q, R);
}

template <class V>
StateSpace open_loop(const V& vehicle, const Eigen::VectorXd& x0, const Inputs<double>& u0) {
  return open_loop_state_space(vehicle, x0, u0);
}

template <class V>
StateSpace with_policy(const V& vehicle, const AnyPolicy<V>& policy, const Eigen::VectorXd& x0,
                       double t0, bool closed) {
  return closed ? closed_loop_state_space(vehicle, policy, x0, t0)
                : loop_at_actuator_state_space(vehicle, policy, x0, t0);
}

template <class V>
StateSpace with_policy(const V& vehicle, const PyPolicyFunction& policy, const Eigen::VectorXd& x0,
                       double t0, bool closed) {
  return closed ? closed_loop_state_space(vehicle, policy, x0, t0)
                : loop_at_actuator_state_space(vehicle, policy, x0, t0);
}

template <class V>
PdAttitude pd_tuned(const V& vehicle, const Eigen::VectorXd& x, double omega, double zeta,
                    double delta_max, double theta_ref) {
  return PdAttitude::tuned(vehicle, x, omega, zeta, delta_max, theta_ref);
}

template <class V>
Trajectory simulate_rigid(const FrozenFuel<V>& plant, const AnyPolicy<V>& policy,
                          const Eigen::VectorXd& x0, const SimulationOptions& options,
                          Interval& released, const std::atomic<bool>* stop) {
  AnyPolicy<V> run_policy = policy;
  run_policy.set_stop(stop);
  const OnFrozenFuel<V, AnyPolicy<V>> on_rigid(plant, run_policy);
  const GilRelease release;
  const ReleasedInterval stamp(released);
  return with_reported_limits(policy, [&] { return simulate(plant, on_rigid, x0, options); });
}

template <class V>
StateSpace open_loop_rigid(const FrozenFuel<V>& plant, const Eigen::VectorXd& x0,
                           const Inputs<double>& u0) {
  return open_loop_state_space(plant, x0, u0);
}

template <class V>
StateSpace with_policy_rigid(const FrozenFuel<V>& plant, const AnyPolicy<V>& policy,
                             const Eigen::VectorXd& x0, double t0, bool closed) {
  const OnFrozenFuel<V, AnyPolicy<V>> on_rigid(plant, policy);
  return closed ? closed_loop_state_space(plant, on_rigid, x0, t0)
                : loop_at_actuator_state_space(plant, on_rigid, x0, t0);
}

template <class T>
struct IsAnyPolicy : std::false_type {};
template <class V>
struct IsAnyPolicy<AnyPolicy<V>> : std::true_type {};

template <class P, class Pol>
Trajectory simulate_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0,
                       const SimulationOptions& options, Interval& released,
                       const std::atomic<bool>* stop) {
  if constexpr (IsAnyPolicy<Pol>::value) {
    Pol run_policy = policy;
    run_policy.set_stop(stop);
    const GilRelease release;
    const ReleasedInterval stamp(released);
    return with_reported_limits(policy, [&] { return simulate(plant, run_policy, x0, options); });
  } else {
    const StopChecked<Pol> run_policy(policy, stop);
    const GilRelease release;
    const ReleasedInterval stamp(released);
    return simulate(plant, run_policy, x0, options);
  }
}

template <class P, class Pol>
std::vector<Interval> time_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0,
                              const SimulationOptions& options, int repeats) {
  std::vector<Interval> times;
  times.reserve(static_cast<std::size_t>(std::max(repeats, 0)));
  const GilRelease release;
  for (int k = 0; k < repeats; ++k) {
    const double start = steady_seconds();
    if constexpr (IsAnyPolicy<Pol>::value) {
      const Trajectory tr = simulate(plant, policy, x0, options);  // made and dropped
    } else {
      const StopChecked<Pol> run_policy(policy, nullptr);
      const Trajectory tr = simulate(plant, run_policy, x0, options);
    }
    times.emplace_back(start, steady_seconds());
  }
  return times;
}

template <class P, class Pol>
StateSpace state_space_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0, double t0,
                          bool closed) {
  return closed ? closed_loop_state_space(plant, policy, x0, t0)
                : loop_at_actuator_state_space(plant, policy, x0, t0);
}

template <class P>
StateSpace open_loop_on(const P& plant, const Eigen::VectorXd& x0, const Inputs<double>& u0) {
  return open_loop_state_space(plant, x0, u0);
}

template <class Q>
PidAttitude<Q> pid_tuned(const Q& plant, const Eigen::VectorXd& x, double omega, double zeta,
                         double r, double delta_max, double theta_ref, double tracking_time) {
  return PidAttitude<Q>::tuned(plant, x, omega, zeta, r, delta_max, theta_ref, tracking_time);
}

template <class V>
Trajectory simulate_depleting(const DepletingOf<V>& plant, const AnyPolicy<V>& policy,
                              const Eigen::VectorXd& x0, const SimulationOptions& options,
                              Interval& released, const std::atomic<bool>* stop) {
  AnyPolicy<V> run_policy = policy;
  run_policy.set_stop(stop);
  const tanks::OnDepletingVehicle<typename V::ElementKind, Eigen::Dynamic, AnyPolicy<V>> on(
      plant, run_policy);
  const GilRelease release;
  const ReleasedInterval stamp(released);
  return with_reported_limits(policy, [&] { return simulate(plant, on, x0, options); });
}

}  // namespace slosh::python

/// Explicit instantiations of the core for vehicle type V (in core_<kind>.cpp).
#define SLOSH_PYTHON_CORE_INSTANCES(V)                                                             \
  template ::slosh::Trajectory slosh::python::simulate_builtin<V>(                                 \
      const V&, const AnyPolicy<V>&, const Eigen::VectorXd&, const SimulationOptions&, Interval&,  \
      const std::atomic<bool>*);                                                                   \
  template std::vector<std::pair<double, double>> slosh::python::time_builtin<V>(                  \
      const V&, const AnyPolicy<V>&, const Eigen::VectorXd&, const SimulationOptions&, int, bool); \
  template ::slosh::LinearModel slosh::python::linearize_vehicle<V>(                               \
      const V&, const Eigen::VectorXd&, const Inputs<double>&, const std::vector<Eigen::Index>&,   \
      const std::vector<InputChannel>&);                                                           \
  template ::slosh::LqrDesign slosh::python::design_lqr_vehicle<V>(                                \
      const V&, const Eigen::VectorXd&, const Inputs<double>&, const std::vector<Eigen::Index>&,   \
      const std::vector<InputChannel>&, const Eigen::MatrixXd&, const Eigen::MatrixXd&);           \
  template ::slosh::StateSpace slosh::python::open_loop<V>(const V&, const Eigen::VectorXd&,       \
                                                           const Inputs<double>&);                 \
  template ::slosh::StateSpace slosh::python::with_policy<V>(                                      \
      const V&, const AnyPolicy<V>&, const Eigen::VectorXd&, double, bool);                        \
  template ::slosh::StateSpace slosh::python::with_policy<V>(                                      \
      const V&, const PyPolicyFunction&, const Eigen::VectorXd&, double, bool);                    \
  template ::slosh::PdAttitude slosh::python::pd_tuned<V>(const V&, const Eigen::VectorXd&,        \
                                                          double, double, double, double);         \
  template ::slosh::Trajectory slosh::python::simulate_rigid<V>(                                   \
      const ::slosh::FrozenFuel<V>&, const AnyPolicy<V>&, const Eigen::VectorXd&,                  \
      const SimulationOptions&, Interval&, const std::atomic<bool>*);                              \
  template ::slosh::StateSpace slosh::python::open_loop_rigid<V>(                                  \
      const ::slosh::FrozenFuel<V>&, const Eigen::VectorXd&, const Inputs<double>&);               \
  template ::slosh::StateSpace slosh::python::with_policy_rigid<V>(                                \
      const ::slosh::FrozenFuel<V>&, const AnyPolicy<V>&, const Eigen::VectorXd&, double, bool);   \
  SLOSH_PYTHON_PLANT_INSTANCES(V)

/// The plants around vehicle V (core.hpp: simulate_on and the rest).
#define SLOSH_PYTHON_SIMULATE_ON(P, Pol)                                                 \
  template ::slosh::Trajectory slosh::python::simulate_on<P, Pol>(                       \
      const P&, const Pol&, const Eigen::VectorXd&, const SimulationOptions&, Interval&, \
      const std::atomic<bool>*);                                                         \
  template std::vector<::slosh::python::Interval> slosh::python::time_on<P, Pol>(        \
      const P&, const Pol&, const Eigen::VectorXd&, const SimulationOptions&, int);
#define SLOSH_PYTHON_LOOP_ON(P, Pol)                                                            \
  SLOSH_PYTHON_SIMULATE_ON(P, Pol)                                                              \
  template ::slosh::StateSpace slosh::python::state_space_on<P, Pol>(                           \
      const P&, const Pol&, const Eigen::VectorXd&, double, bool);                              \
  template ::slosh::StateSpace slosh::python::open_loop_on<P>(const P&, const Eigen::VectorXd&, \
                                                              const Inputs<double>&);
#define SLOSH_PYTHON_PID_TUNED(Q)                               \
  template ::slosh::PidAttitude<Q> slosh::python::pid_tuned<Q>( \
      const Q&, const Eigen::VectorXd&, double, double, double, double, double, double);
#define SLOSH_PYTHON_PLANT_INSTANCES(V)                                                  \
  SLOSH_PYTHON_SIMULATE_ON(::slosh::RateLimitedGimbal<V>, ::slosh::python::AnyPolicy<V>) \
  SLOSH_PYTHON_LOOP_ON(::slosh::PadeDelay<V>, ::slosh::python::AnyPolicy<V>)             \
  SLOSH_PYTHON_LOOP_ON(::slosh::WithAttitudeIntegral<V>, ::slosh::PidAttitude<V>)        \
  SLOSH_PYTHON_LOOP_ON(::slosh::WithAttitudeIntegral<::slosh::FrozenFuel<V>>,            \
                       ::slosh::PidAttitude<::slosh::FrozenFuel<V>>)                     \
  SLOSH_PYTHON_SIMULATE_ON(::slosh::WithAttitudeIntegral<::slosh::RateLimitedGimbal<V>>, \
                           ::slosh::PidAttitude<::slosh::RateLimitedGimbal<V>>)          \
  SLOSH_PYTHON_PID_TUNED(V)                                                              \
  SLOSH_PYTHON_PID_TUNED(::slosh::FrozenFuel<V>)                                         \
  SLOSH_PYTHON_PID_TUNED(::slosh::RateLimitedGimbal<V>)                                  \
  template ::slosh::Trajectory slosh::python::simulate_depleting<V>(                     \
      const DepletingOf<V>&, const AnyPolicy<V>&, const Eigen::VectorXd&,                \
      const SimulationOptions&, Interval&, const std::atomic<bool>*);
