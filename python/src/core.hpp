// SPDX-License-Identifier: MIT
// The compiled core of the Python bindings, without pybind11: the policy types simulate()
// dispatches to, and the numerics (closed loops, automatic differentiation, the tank solver)
// behind plain functions. The core_*.cpp units that define them are compiled apart from the
// binding code (which includes pybind11 and a precompiled header), each vehicle kind in its own
// unit, so that the heavy code compiles once and in parallel.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "slosh/analysis/state_space.hpp"
#include "slosh/control/actuation.hpp"
#include "slosh/control/actuator_errors.hpp"
#include "slosh/control/limited.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/control/pd_attitude.hpp"
#include "slosh/control/pid_attitude.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/integrators/result.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/plants/frozen_fuel.hpp"
#include "slosh/models/plants/pade_delay.hpp"
#include "slosh/models/plants/rate_limited_gimbal.hpp"
#include "slosh/tanks/depletion.hpp"
#include "slosh/tanks/equivalent.hpp"
#include "slosh/tanks/geometry.hpp"

struct _object;  // CPython's PyObject (typedef struct _object PyObject)

namespace slosh::python {

/// The vehicles bound to Python: any number of modes (N = Eigen::Dynamic), double parameters.
using MassSpringV = MassSpringVehicle<Eigen::Dynamic>;
using PendulumV = PendulumVehicle<Eigen::Dynamic>;

// ---------------------------------------------------------------------------------------------
// Python objects held by C++ code that may run without the GIL
// ---------------------------------------------------------------------------------------------

/// Shared ownership of a Python object that C++ code may copy and destroy without holding the
/// GIL (the closed loop copies its policy and its events while the integration runs with the
/// GIL released): copies share one reference, and the last owner drops it under the GIL.
class PyHandle {
 public:
  PyHandle() = default;
  /// Takes a new reference to `borrowed`; call with the GIL held (python_policy.cpp).
  explicit PyHandle(_object* borrowed);
  /// The object (borrowed); use with the GIL held.
  _object* get() const { return obj_.get(); }

 private:
  std::shared_ptr<_object> obj_;
};

/// The steady-clock time [s] (std::chrono::steady_clock: CLOCK_MONOTONIC on Linux, the clock
/// of Python's time.perf_counter()).
double steady_seconds();

/// (start, end) of the part of a run that the GIL was released for, on the steady clock [s].
using Interval = std::pair<double, double>;

/// Releases the GIL for its lifetime (PyEval_SaveThread / PyEval_RestoreThread); construct it
/// with the GIL held. Defined in python_policy.cpp, so that the core units need no Python
/// header.
class GilRelease {
 public:
  GilRelease();
  ~GilRelease();
  GilRelease(const GilRelease&) = delete;
  GilRelease& operator=(const GilRelease&) = delete;

 private:
  void* state_;
};

/// Writes (start, end) on the steady clock into `out` over its lifetime (construct it after a
/// GilRelease: it then spans exactly the time without the GIL).
class ReleasedInterval {
 public:
  explicit ReleasedInterval(Interval& out) : out_(out) { out_.first = steady_seconds(); }
  ~ReleasedInterval() { out_.second = steady_seconds(); }
  ReleasedInterval(const ReleasedInterval&) = delete;
  ReleasedInterval& operator=(const ReleasedInterval&) = delete;

 private:
  Interval& out_;
};

/// A Python callable `policy(t, x) -> (delta, M)` as a double-only slosh policy (the
/// CallablePolicy path: CVODE's difference-quotient Jacobian). Each call takes the GIL, passes
/// t [s] and a copy of x (a 1-D float64 array) and reads two floats (a 2-sequence, or an
/// slosh.Inputs); a Python exception propagates as pybind11::error_already_set. With `limits`
/// (slosh.Limited around a callable) the result is clamped to them, as Limited<P> clamps, and
/// the reporting form says what was requested and whether a limit acted. One type for both, so
/// that the callable closed loop is compiled once per vehicle kind (core_callable.cpp); whether
/// limits were reported is the trajectory's runtime field (simulate_callable sets it). With
/// `errors` (slosh.ActuatorErrors around it) the plant receives the result with them applied.
struct PyPolicyFunction {
  PyHandle fn;
  std::optional<ActuatorLimits> limits;
  /// slosh.ActuatorErrors around the callable (or its Limited), innermost first: applied in
  /// turn to the clamped result, as nested ActuatorErrors<P> apply them (the report's
  /// `requested` stays the callable's).
  std::vector<ActuatorErrorParameters> errors;
  Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The ReportingCallable form: fills report.requested and report.saturated.
  Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            PolicySample& report) const;

 private:
  Inputs<double> call(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const;  ///< unclamped
  Inputs<double> clamped(const Inputs<double>& u) const;
  Inputs<double> with_errors(const Inputs<double>& u) const;
};

/// Thrown from a built-in policy's evaluation when Ctrl-C (SIGINT) arrived during a run from
/// the main thread (SigintScope, python_policy.cpp): the integration ends as an
/// IntegrationFailure with this as its cause, which the binding raises as KeyboardInterrupt
/// with the partial trajectory.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted by SIGINT (Ctrl-C)") {}
};

// ---------------------------------------------------------------------------------------------
// Policies
// ---------------------------------------------------------------------------------------------

/// The physical policies that slosh.Limited wraps: FixedInputs, PdAttitude, LqrPolicy.
/// Differentiable (its call operator is a template over the state).
class PhysicalAny {
 public:
  using Variant = std::variant<FixedInputs, PdAttitude, LqrPolicy>;
  explicit PhysicalAny(Variant p) : p_(std::move(p)) {}

  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return std::visit([&](const auto& q) -> Inputs<typename D::Scalar> { return q(t, x); }, p_);
  }
  const Variant& variant() const { return p_; }

 private:
  Variant p_;
};

/// The transformed-input (u1 = a_z, u2 = theta_ddot) laws: the two Lyapunov laws.
class TransformedAny {
 public:
  using Variant = std::variant<MassSpringLyapunov, PendulumLyapunov>;
  explicit TransformedAny(Variant p) : p_(std::move(p)) {}

  template <class D>
  TransformedInputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return std::visit(
        [&](const auto& q) -> TransformedInputs<typename D::Scalar> { return q(t, x); }, p_);
  }
  std::vector<std::string> extra_names() const {
    return std::visit([](const auto& q) { return q.extra_names(); }, p_);
  }
  Eigen::VectorXd extra_values(double t, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& xdot) const {
    return std::visit([&](const auto& q) { return q.extra_values(t, x, xdot); }, p_);
  }
  const Variant& variant() const { return p_; }

 private:
  Variant p_;
};

/// slosh.Limited: a physical built-in policy behind actuator limits.
using LimitedAny = Limited<PhysicalAny>;

template <class V>
class AnyPolicy;

/// The policy inside slosh.ActuatorErrors: a built-in policy of V (which may itself carry
/// actuator errors), shared by the copies the closed loop makes. A PhysicalPolicy, so that the
/// library's ActuatorErrors<P> wraps it.
template <class V>
class ErrorsInner {
 public:
  explicit ErrorsInner(std::shared_ptr<const AnyPolicy<V>> p) : p_(std::move(p)) {}
  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return (*p_)(t, x);
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const { return p_->report(t, x); }
  std::vector<std::string> extra_names() const { return p_->extra_names(); }
  const AnyPolicy<V>& policy() const { return *p_; }

 private:
  std::shared_ptr<const AnyPolicy<V>> p_;
};

/// Every built-in policy, for one vehicle type V: what simulate() integrates with the GIL
/// released and the automatic-differentiation Jacobian. Dispatches with std::visit; shares the
/// vehicle's per-evaluation terms with ExactInversion (as the library's closed loop does).
/// Flown on V and on the plants around it whose state starts with V's (RateLimitedGimbal,
/// PadeDelay; a DepletingVehicle through OnDepletingVehicle).
template <class V>
class AnyPolicy {
 public:
  using Variant = std::variant<FixedInputs, PdAttitude, LqrPolicy, LimitedAny,
                               ExactInversion<V, TransformedAny>, ActuatorErrors<ErrorsInner<V>>>;
  explicit AnyPolicy(Variant p) : p_(std::move(p)) {}

  /// Makes every evaluation throw Interrupted once `*stop` is true (null: never). The flag
  /// must outlive the runs of this policy (simulate_builtin: the run's SigintScope).
  void set_stop(const std::atomic<bool>* stop) { stop_ = stop; }

  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    check_stop();
    return std::visit([&](const auto& q) -> Inputs<typename D::Scalar> { return q(t, x); }, p_);
  }
  template <class D>
  Inputs<typename D::Scalar> operator()(
      double t, const Eigen::MatrixBase<D>& x,
      const VehicleTerms<typename D::Scalar, V::kCoordinates>& terms) const {
    check_stop();
    return std::visit(
        [&](const auto& q) -> Inputs<typename D::Scalar> {
          if constexpr (std::is_same_v<std::decay_t<decltype(q)>,
                                       ExactInversion<V, TransformedAny>>) {
            return q(t, x, terms);
          } else {
            return q(t, x);
          }
        },
        p_);
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    return std::visit([&](const auto& q) { return sample_policy(q, t, x); }, p_);
  }
  std::vector<std::string> extra_names() const {
    return std::visit([](const auto& q) { return policy_extra_names(q); }, p_);
  }
  /// Whether the held policy's samples say when a limit acted (slosh::reports_limits() of its
  /// type: false for FixedInputs, PdAttitude and LqrPolicy, as in C++). The closed loop always
  /// sees a reporting policy (this class), so the run's Trajectory::limits_reported is set from
  /// this afterwards (simulate_builtin, simulate_rigid).
  bool reports_limits() const {
    return std::visit(
        [](const auto& q) {
          using Q = std::decay_t<decltype(q)>;
          if constexpr (std::is_same_v<Q, ActuatorErrors<ErrorsInner<V>>>) {
            return q.policy().policy().reports_limits();  // as the wrapped policy's
          } else {
            return slosh::reports_limits<Q>();
          }
        },
        p_);
  }

 private:
  // One relaxed load per evaluation (the right-hand side costs microseconds): Ctrl-C stops a
  // run within one step, however long its output intervals are.
  void check_stop() const {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) throw Interrupted();
  }
  Variant p_;
  const std::atomic<bool>* stop_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// The compiled core (core_vehicle.hpp, core_*.cpp): explicit instantiations for MassSpringV
// and PendulumV
// ---------------------------------------------------------------------------------------------

/// simulate() under a built-in policy, with the GIL released; `released` receives when it was.
/// The run ends (IntegrationFailure caused by Interrupted) once `*stop` is true; null: never.
template <class V>
Trajectory simulate_builtin(const V& vehicle, const AnyPolicy<V>& policy, const Eigen::VectorXd& x0,
                            const SimulationOptions& options, Interval& released,
                            const std::atomic<bool>* stop);
/// (start, end) of `repeats` runs of the same simulate() in C++, on the steady clock [s] (the
/// benchmark's reference, and the GIL test's timestamps).
template <class V>
std::vector<std::pair<double, double>> time_builtin(const V& vehicle, const AnyPolicy<V>& policy,
                                                    const Eigen::VectorXd& x0,
                                                    const SimulationOptions& options, int repeats,
                                                    bool release_gil);
/// simulate() under a Python callable: the GIL is released and re-acquired at every call (and
/// Ctrl-C is Python's: a KeyboardInterrupt raised in the callable). The trajectory's
/// limits_reported is whether the callable has limits (slosh.Limited around it).
template <class V>
Trajectory simulate_callable(const V& vehicle, const PyPolicyFunction& policy,
                             const Eigen::VectorXd& x0, const SimulationOptions& options,
                             Interval& released);

template <class V>
LinearModel linearize_vehicle(const V& vehicle, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                              const std::vector<Eigen::Index>& states,
                              const std::vector<InputChannel>& inputs);
template <class V>
LqrDesign design_lqr_vehicle(const V& vehicle, const Eigen::VectorXd& x_ref,
                             const Inputs<double>& u_ref, const std::vector<Eigen::Index>& states,
                             const std::vector<InputChannel>& inputs, const Eigen::MatrixXd& Q,
                             const Eigen::MatrixXd& R);
template <class V>
StateSpace open_loop(const V& vehicle, const Eigen::VectorXd& x0, const Inputs<double>& u0);
/// closed_loop_state_space (closed = true) or loop_at_actuator_state_space.
template <class V>
StateSpace with_policy(const V& vehicle, const AnyPolicy<V>& policy, const Eigen::VectorXd& x0,
                       double t0, bool closed);
template <class V>
StateSpace with_policy(const V& vehicle, const PyPolicyFunction& policy, const Eigen::VectorXd& x0,
                       double t0, bool closed);
template <class V>
PdAttitude pd_tuned(const V& vehicle, const Eigen::VectorXd& x, double omega, double zeta,
                    double delta_max, double theta_ref);

/// The vehicle with its fuel frozen (FrozenFuel<V>, the four rigid states) under a built-in
/// policy of the vehicle, which sees the rigid state with every slosh coordinate 0
/// (OnFrozenFuel<V, AnyPolicy<V>>): simulate() with the GIL released, and the state spaces.
template <class V>
Trajectory simulate_rigid(const FrozenFuel<V>& plant, const AnyPolicy<V>& policy,
                          const Eigen::VectorXd& x0, const SimulationOptions& options,
                          Interval& released, const std::atomic<bool>* stop);
template <class V>
StateSpace open_loop_rigid(const FrozenFuel<V>& plant, const Eigen::VectorXd& x0,
                           const Inputs<double>& u0);
template <class V>
StateSpace with_policy_rigid(const FrozenFuel<V>& plant, const AnyPolicy<V>& policy,
                             const Eigen::VectorXd& x0, double t0, bool closed);

// ---------------------------------------------------------------------------------------------
// The planar plants around a vehicle (core_vehicle.hpp, core_callable.cpp): the servo, the
// delay, the PID's integral, the depleting tank
// ---------------------------------------------------------------------------------------------

/// The depleting vehicle of V's element kind, with every mode of its table (N = Dynamic).
template <class V>
using DepletingOf = tanks::DepletingVehicle<typename V::ElementKind>;

/// A policy P with AnyPolicy's Ctrl-C check: every evaluation throws Interrupted once `*stop` is
/// true (null: never). The rest is P's (report, columns, whether it reports its limits).
template <class P>
class StopChecked {
 public:
  static constexpr bool kReportsLimits = slosh::reports_limits<P>();
  StopChecked(const P& policy, const std::atomic<bool>* stop) : p_(policy), stop_(stop) {}
  template <class D>
  auto operator()(double t, const Eigen::MatrixBase<D>& x) const {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) throw Interrupted();
    return p_(t, x);
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const { return sample_policy(p_, t, x); }
  std::vector<std::string> extra_names() const { return policy_extra_names(p_); }

 private:
  P p_;
  const std::atomic<bool>* stop_;
};

/// simulate(plant, policy) with the GIL released, stopped by `*stop` (null: never); `released`
/// receives when the GIL was released. P, Pol: RateLimitedGimbal<V> or PadeDelay<V> under
/// AnyPolicy<V>; WithAttitudeIntegral<Q> under PidAttitude<Q> for Q = V, FrozenFuel<V>,
/// RateLimitedGimbal<V>.
template <class P, class Pol>
Trajectory simulate_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0,
                       const SimulationOptions& options, Interval& released,
                       const std::atomic<bool>* stop);
/// (start, end) on the steady clock [s] of `repeats` runs of the same simulate() as simulate_on()
/// (the same instantiation, no stop flag), with the GIL released: the plants' benchmark
/// reference (benchmarks/python/bench_python.py).
template <class P, class Pol>
std::vector<Interval> time_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0,
                              const SimulationOptions& options, int repeats);
/// The loop of `policy` on `plant` broken at the actuators (closed = false) or closed (true):
/// PadeDelay<V> under AnyPolicy<V>, WithAttitudeIntegral<Q> under PidAttitude<Q> (Q = V,
/// FrozenFuel<V>).
template <class P, class Pol>
StateSpace state_space_on(const P& plant, const Pol& policy, const Eigen::VectorXd& x0, double t0,
                          bool closed);
/// open_loop_state_space(plant, x0, u0) for the same plants.
template <class P>
StateSpace open_loop_on(const P& plant, const Eigen::VectorXd& x0, const Inputs<double>& u0);
/// PidAttitude<Q>::tuned (Q = V, FrozenFuel<V>, RateLimitedGimbal<V>).
template <class Q>
PidAttitude<Q> pid_tuned(const Q& plant, const Eigen::VectorXd& x, double omega, double zeta,
                         double r, double delta_max, double theta_ref, double tracking_time);
/// simulate() of a DepletingOf<V> under a built-in policy of V's state (OnDepletingVehicle).
template <class V>
Trajectory simulate_depleting(const DepletingOf<V>& plant, const AnyPolicy<V>& policy,
                              const Eigen::VectorXd& x0, const SimulationOptions& options,
                              Interval& released, const std::atomic<bool>* stop);
/// simulate() of a plant around a vehicle (RateLimitedGimbal<V>, PadeDelay<V>, DepletingOf<V>,
/// FrozenFuel<V>) under a Python callable that sees the plant's whole state (core_callable.cpp).
template <class P>
Trajectory simulate_callable_on(const P& plant, const PyPolicyFunction& policy,
                                const Eigen::VectorXd& x0, const SimulationOptions& options,
                                Interval& released);

/// The tank models (core_tanks.cpp).
struct FeSettings {
  int order = 4, surface_elements = 12, max_wall_factor = 12;
};
tanks::EquivalentModel fe_model(const tanks::TankShape& shape, double fill_height,
                                double acceleration, double density, int n_modes,
                                const FeSettings& options);
tanks::EquivalentModel closed_form_cylinder(double radius, double fill_height, double acceleration,
                                            double density, int n_modes);

}  // namespace slosh::python
