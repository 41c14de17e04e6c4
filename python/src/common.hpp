// SPDX-License-Identifier: MIT
// Shared declarations of the binding units of the Python module (slosh._slosh, docs/python.md):
// the pybind11 headers (precompiled: python/CMakeLists.txt) with the opaque mode lists, the
// Python-side policy types, the trajectory wrapper, and the functions each unit defines. The
// numerics are in the compiled core (core.hpp).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl_bind.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "arrays.hpp"
#include "core.hpp"

// The mode lists are bound as Python sequences of references (slosh.MassSpringModeList,
// slosh.PendulumModeList), so that `params.modes[0].k = 2.0` changes the parameters: with the
// default list conversion it would change a temporary copy. Must be seen by every unit that
// converts these vectors.
PYBIND11_MAKE_OPAQUE(std::vector<slosh::MassSpringMode>)
PYBIND11_MAKE_OPAQUE(std::vector<slosh::PendulumMode>)

namespace slosh::python {

namespace py = pybind11;

/// A number as the library's messages write it (slosh::detail::format_value).
inline std::string fmt(double v) { return slosh::detail::format_value(v); }

/// Binds the opaque vector Vec (a parameter struct's mode list) as a Python sequence of
/// references named `name`, also made from a list or a tuple.
template <class Vec>
void bind_list(py::module_& m, const char* name, const char* doc) {
  py::bind_vector<Vec>(m, name, doc).def("__repr__", [name](const py::object& self) {
    return std::string(name) + "(" + std::string(py::repr(py::list(self))) + ")";
  });
  py::implicitly_convertible<py::list, Vec>();
  py::implicitly_convertible<py::tuple, Vec>();
}

/// Issues a Python DeprecationWarning "<old> is deprecated: use <replacement>" (raises
/// error_already_set when warnings are errors). Needs the GIL.
inline void deprecated(const char* old, const char* replacement) {
  const std::string text = std::string(old) + " is deprecated: use " + replacement;
  if (PyErr_WarnEx(PyExc_DeprecationWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

/// Ctrl-C for a run that holds no GIL (a built-in policy): Python's own SIGINT handler only
/// sets a flag that Python reads when it runs bytecode again, after the run. Constructed with
/// the GIL held in the main thread while SIGINT has Python's default handler, it installs a
/// handler that sets stop() (checked at every policy evaluation, AnyPolicy::set_stop) and puts
/// Python's back on destruction; elsewhere (another thread, a program's own SIGINT handler) it
/// does nothing and stop() stays null. python_policy.cpp.
class SigintScope {
 public:
  SigintScope();
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;
  /// The flag to give the run, or null when no handler of the module is in place. A scope
  /// opened inside a Python callback of a run (nested) shares the outer one's handler and flag.
  const std::atomic<bool>* stop() const;
  bool interrupted() const;
  /// Says that the caller raised the interruption itself (no second one is handed to Python).
  void reported() { reported_ = true; }

 private:
  bool active_ = false;
  bool reported_ = false;
  int uncaught_ = 0;
};

/// Raises KeyboardInterrupt with `partial` (the trajectory up to where the run stopped) as its
/// attributes `partial` and, as for a Python policy's exception, `slosh_failure.partial`
/// (errors.cpp). Throws error_already_set.
[[noreturn]] void raise_keyboard_interrupt(const Trajectory& partial, const std::string& where);

/// Throws Interrupted the first time check() is called after `*stop` became true (never for a
/// null `stop`); once only, so that what a failed run evaluates afterwards (the outputs or the
/// last sample of its partial trajectory) still works. Copies share the once.
class StopOnce {
 public:
  explicit StopOnce(const std::atomic<bool>* stop)
      : stop_(stop), fired_(std::make_shared<std::atomic<bool>>(false)) {}
  void check() const {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed) && !fired_->exchange(true))
      throw Interrupted();
  }

 private:
  const std::atomic<bool>* stop_;
  std::shared_ptr<std::atomic<bool>> fired_;
};

/// Runs `run(stop)` (a run without the GIL that ends once `*stop` is true, `stop` possibly null)
/// under a SigintScope, and raises KeyboardInterrupt with the whole trajectory
/// (`trajectory_of(result)`) when Ctrl-C came after the run's last check. `what` names the call
/// in the message.
template <class Run, class TrajectoryOf>
auto interruptible(const char* what, Run&& run, TrajectoryOf&& trajectory_of) {
  SigintScope sigint;
  auto result = run(sigint.stop());
  if (sigint.interrupted()) {
    sigint.reported();
    raise_keyboard_interrupt(trajectory_of(result), std::string("Ctrl-C (SIGINT) at the end of ") +
                                                        what +
                                                        "; the whole trajectory is .partial");
  }
  return result;
}
/// interruptible() of a run that returns its Trajectory.
template <class Run>
Trajectory interruptible(const char* what, Run&& run) {
  return interruptible(what, std::forward<Run>(run),
                       [](const Trajectory& t) -> const Trajectory& { return t; });
}

/// A Python event `g(t, x) -> float` as a slosh::EventFunction (GIL taken on each call); a
/// slosh.tanks.BurnoutEvent stays the C++ event, its index checked against `state_size` (the
/// run's x0.size()).
EventFunction make_event(const py::object& fn, Eigen::Index state_size);

/// Whether `obj` is an object of a class of this module (its type's __module__ is slosh or a
/// submodule): such a class with a __call__ is not a Python callable policy of the vehicle.
inline bool is_slosh_object(const py::handle& obj) {
  const std::string module = py::str(py::type::handle_of(obj).attr("__module__"));
  return module == "slosh" || module.rfind("slosh.", 0) == 0;
}

/// Converts a Python result (slosh.Inputs or a 2-sequence of numbers) to Inputs; raises a Python
/// TypeError (as error_already_set) naming `who` otherwise. Needs the GIL.
Inputs<double> to_inputs(const py::handle& result, const char* who);

/// slosh.ExactInversion: a Lyapunov law realized through the vehicle's gimbal and moment with
/// limits (the library's ExactInversion), for a MassSpringVehicle or a PendulumVehicle. Keeps the
/// Python vehicle object alive (the library's ExactInversion holds a pointer to the vehicle).
class PyActuated {
 public:
  using Variant = std::variant<ExactInversion<MassSpringV, TransformedAny>,
                               ExactInversion<PendulumV, TransformedAny>>;
  PyActuated(py::object vehicle, TransformedAny law, ActuatorLimits limits, OnLimit on_limit);

  const Variant& variant() const { return p_; }
  const py::object& vehicle() const { return vehicle_; }
  const TransformedAny& law() const;
  const ActuatorLimits& limits() const;

 private:
  py::object vehicle_;
  Variant p_;
};

/// slosh.Limited: a built-in physical policy (FixedInputs, PdAttitude, LqrPolicy: the library's
/// Limited<P>, run in C++) or any Python callable policy(t, x) behind ActuatorLimits (clamped
/// after each call, saturation reported; the callable's path: difference-quotient Jacobian).
class PyLimited {
 public:
  /// @throws std::invalid_argument for limits that validate() refuses; TypeError for a policy
  /// that is neither.
  PyLimited(py::object policy, ActuatorLimits limits);
  /// The built-in form, or null for a callable.
  const LimitedAny* builtin() const { return builtin_ ? &*builtin_ : nullptr; }
  /// The wrapped Python object (the policy or the callable as given).
  const py::object& policy() const { return policy_; }
  const ActuatorLimits& limits() const { return limits_; }
  /// The callable with its limits (for a callable policy; needs the GIL).
  PyPolicyFunction callable() const { return {PyHandle(policy_.ptr()), limits_, {}}; }

 private:
  py::object policy_;
  ActuatorLimits limits_;
  std::optional<LimitedAny> builtin_;
};

/// slosh.ActuatorErrors: a policy (built-in, or a Python callable) with actuator errors between
/// it and the plant (the library's ActuatorErrors<P>; plants.cpp binds it).
struct PyActuatorErrors {
  py::object policy;
  ActuatorErrorParameters errors;
};

/// `f` with its callable replaced by one that passes `view(x)` (a numpy array or object) in place
/// of the state x: the policy adapters OnFrozenFuel and OnDepletingVehicle around a Python
/// callable. Needs the GIL (and so does every call of the new callable, which the run takes).
template <class View>
PyPolicyFunction with_state_view(PyPolicyFunction f, View view) {
  const py::object fn = py::reinterpret_borrow<py::object>(f.fn.get());
  const py::cpp_function adapted(
      [fn, view](double t, const py::array_t<double>& x) { return fn(t, view(x)); });
  f.fn = PyHandle(adapted.ptr());
  return f;
}

/// The Python callable of `policy` as the double-only policy: a Limited around a callable (with
/// its limits), or a callable that is not a slosh policy object; nothing otherwise. Needs the
/// GIL.
std::optional<PyPolicyFunction> callable_policy_of(const py::handle& policy);

/// slosh.FrozenFuel: the vehicle with its fuel frozen (FrozenFuel<V>: the four rigid states, the
/// fuel moving rigidly with the tank), for either vehicle kind. Keeps the Python vehicle alive
/// (the C++ plant holds a pointer to it).
class PyFrozenFuel {
 public:
  using Variant = std::variant<FrozenFuel<MassSpringV>, FrozenFuel<PendulumV>>;
  explicit PyFrozenFuel(py::object vehicle);
  const Variant& variant() const { return p_; }
  const py::object& vehicle() const { return vehicle_; }

 private:
  py::object vehicle_;
  Variant p_;
};

/// slosh.OnFrozenFuel: a built-in policy of the vehicle flown on its FrozenFuel (C++
/// OnFrozenFuel<V, P>: the policy sees the rigid state with every slosh coordinate 0).
struct PyOnFrozenFuel {
  py::object plant;   ///< the slosh.FrozenFuel
  py::object policy;  ///< the built-in policy of the vehicle
};

/// The physical policy of a Python object (FixedInputs, PdAttitude, LqrPolicy), or nothing.
std::optional<PhysicalAny::Variant> physical_of(const py::handle& obj);
/// The transformed law of a Python object (MassSpringLyapunov, PendulumLyapunov), or nothing.
std::optional<TransformedAny::Variant> transformed_of(const py::handle& obj);
/// A Python object of the policy held in a variant (a copy).
py::object to_python(const PhysicalAny::Variant& p);
py::object to_python(const TransformedAny::Variant& p);
/// The built-in policy of a Python object for vehicle V, or nothing (control.cpp).
template <class V>
std::optional<AnyPolicy<V>> builtin_policy(const py::handle& obj);

/// simulate() of the plants bound in plants.cpp (RateLimitedGimbal, PadeDelay,
/// WithAttitudeIntegral, tanks.DepletingVehicle); nothing when `plant` is none of them.
std::optional<py::object> simulate_plant(const py::object& plant, const py::object& policy,
                                         const Eigen::VectorXd& x0,
                                         const SimulationOptions& options);

/// slosh.Trajectory: a finished (or partial) run; numpy arrays are made on first access and
/// cached (read-only).
class PyTrajectory {
 public:
  explicit PyTrajectory(Trajectory t, Interval released = {-1.0, -1.0})
      : tr_(std::make_shared<const Trajectory>(std::move(t))), released_(released) {}
  const Trajectory& get() const { return *tr_; }
  /// (start, end) of the run without the GIL on the steady clock [s]; (-1, -1) if not known.
  const Interval& released() const { return released_; }

  py::array t() const;
  py::array x() const;
  py::array inputs() const;     ///< the command (delta, M) per sample, after limits
  py::array requested() const;  ///< requested (delta, M) per sample, before limits
  py::array actual() const;     ///< actual (delta, M) per sample, as the vehicle felt them
  py::array saturated() const;
  py::array infeasible() const;
  py::array extra() const;    ///< samples x extra_names
  py::array outputs() const;  ///< samples x output_names
  py::array work() const;
  py::array energy_residual() const;
  py::array slosh_out_of_bounds() const;

 private:
  std::shared_ptr<const Trajectory> tr_;
  Interval released_;
  mutable py::object t_, x_, inputs_, requested_, actual_, saturated_, infeasible_, extra_,
      outputs_, work_, residual_, oob_;
};

void bind_errors(py::module_& m);       // errors.cpp
void bind_models(py::module_& m);       // models.cpp: parameters, presets, inputs
void bind_integration(py::module_& m);  // integration.cpp: options, trajectory, simulate
void bind_control(py::module_& m);      // control.cpp: lqr, designs, policies, state space
void bind_analysis(py::module_& m);     // analysis.cpp: state space, loop analysis, export, CSV
void bind_vehicles(py::module_& m);     // vehicles.cpp: both vehicle classes and their functions
void bind_tanks(py::module_& m);        // tanks.cpp
void bind_propellant(py::module_& m);   // propellant.cpp: slosh.tanks' propellant over a burn
void bind_excitation(py::module_& m);   // excitation.cpp: slosh.excitation
void bind_spatial(py::module_& m);      // spatial.cpp: slosh.spatial (the 3-D vehicle)
void bind_plants(py::module_& m);       // plants.cpp: servo, delay, PID, actuator errors, depletion
void bind_campaign(py::module_& m);     // campaign.cpp: slosh.campaign
void bind_reference(py::module_& m);    // reference.cpp: fixed-N C++ runs (slosh_instances)

}  // namespace slosh::python
