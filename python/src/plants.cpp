// SPDX-License-Identifier: MIT
// The planar plants around a vehicle and what flies them: the rate-limited gimbal servo
// (RateLimitedGimbal), the actuator delay (PadeDelay, pade_coefficients), the thesis's ideal
// plant (CommandedAccelerationPlant), the PID attitude law
// and its integral state (PidGains, PidLaw, PidAttitude, WithAttitudeIntegral,
// tuned_pid_attitude), actuator errors (ActuatorErrorParameters, ActuatorErrors), and the
// depleting tank (slosh.tanks: DepletingVehicle, OnDepletingVehicle, BurnoutEvent,
// DepletionOptions, DepletionStatus, depletion_status). Their closed loops come precompiled from
// the compiled core (core_vehicle.hpp: simulate_on, state_space_on, simulate_depleting;
// core_callable.cpp: simulate_callable_on); this unit converts and dispatches.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <variant>

#include "common.hpp"
#include "slosh/models/plants/commanded_acceleration.hpp"

namespace slosh::python {
namespace {

using GimbalMS = RateLimitedGimbal<MassSpringV>;
using GimbalP = RateLimitedGimbal<PendulumV>;
using DelayMS = PadeDelay<MassSpringV>;
using DelayP = PadeDelay<PendulumV>;
using RigidMS = FrozenFuel<MassSpringV>;
using RigidP = FrozenFuel<PendulumV>;
using DepletingMS = DepletingOf<MassSpringV>;
using DepletingP = DepletingOf<PendulumV>;

/// The inner plants of a PID: a vehicle, its FrozenFuel, or a RateLimitedGimbal over it (by
/// pointer: the Python object that holds the plant is kept alive next to it).
using InnerRef = std::variant<const MassSpringV*, const PendulumV*, const RigidMS*, const RigidP*,
                              const GimbalMS*, const GimbalP*>;
template <class Q>
using IntegralOf = WithAttitudeIntegral<Q>;
using IntegralVariant =
    std::variant<IntegralOf<MassSpringV>, IntegralOf<PendulumV>, IntegralOf<RigidMS>,
                 IntegralOf<RigidP>, IntegralOf<GimbalMS>, IntegralOf<GimbalP>>;
using PidVariant =
    std::variant<PidAttitude<MassSpringV>, PidAttitude<PendulumV>, PidAttitude<RigidMS>,
                 PidAttitude<RigidP>, PidAttitude<GimbalMS>, PidAttitude<GimbalP>>;

/// slosh.RateLimitedGimbal: keeps the Python vehicle alive (the C++ plant holds a pointer).
struct PyGimbal {
  py::object vehicle;
  std::variant<GimbalMS, GimbalP> plant;
};
/// slosh.PadeDelay, likewise.
struct PyDelay {
  py::object vehicle;
  std::variant<DelayMS, DelayP> plant;
};
/// slosh.WithAttitudeIntegral: keeps its inner plant's Python object alive.
struct PyIntegral {
  py::object inner;
  IntegralVariant plant;
};
/// slosh.PidAttitude: keeps the Python object of the plant it was made for alive.
struct PyPid {
  py::object plant;
  PidVariant pid;
};
/// slosh.CommandedAccelerationPlant: keeps the Python vehicle alive.
struct PyCommanded {
  py::object vehicle;
  std::variant<CommandedAccelerationPlant<MassSpringV>, CommandedAccelerationPlant<PendulumV>>
      plant;
};
/// slosh.tanks.DepletingVehicle (owns its table and flow).
struct PyDepleting {
  std::variant<DepletingMS, DepletingP> plant;
};
/// slosh.tanks.OnDepletingVehicle: a policy of the vehicle's state flown on a DepletingVehicle.
struct PyOnDepleting {
  py::object plant;
  py::object policy;
};

/// The C++ plant (or policy) variant a Python object of this unit holds.
const auto& held(const PyGimbal& o) { return o.plant; }
const auto& held(const PyDelay& o) { return o.plant; }
const auto& held(const PyCommanded& o) { return o.plant; }
const auto& held(const PyIntegral& o) { return o.plant; }
const auto& held(const PyPid& o) { return o.pid; }
const auto& held(const PyDepleting& o) { return o.plant; }

/// A property getter of Python class Py: get(q) of the alternative q its object holds.
template <class Py, class Get>
auto held_property(Get get) {
  return [get](const Py& o) { return std::visit(get, held(o)); };
}

/// A method (x) of Python class Py: f(q, x) on the alternative q its object holds, x checked as
/// q's state first (named "x").
template <class Py, class F>
auto state_method(F f) {
  return [f](const Py& o, const Vec<"x">& x) {
    return std::visit(
        [&](const auto& q) {
          q.check_state(x.value, "x");
          return f(q, x.value);
        },
        held(o));
  };
}
/// A method (x, u) of Python class Py likewise, u of type U.
template <class Py, class U, class F>
auto state_input_method(F f) {
  return [f](const Py& o, const Vec<"x">& x, const U& u) {
    return std::visit(
        [&](const auto& q) {
          q.check_state(x.value, "x");
          return f(q, x.value, u);
        },
        held(o));
  };
}

std::string type_name(const py::handle& obj) {
  return std::string(py::str(py::type::handle_of(obj).attr("__name__")));
}

/// The C++ plant a PID (or WithAttitudeIntegral) may be built over; TypeError otherwise.
InnerRef inner_of(const py::handle& obj, const char* who) {
  if (py::isinstance<MassSpringV>(obj)) return &obj.cast<const MassSpringV&>();
  if (py::isinstance<PendulumV>(obj)) return &obj.cast<const PendulumV&>();
  if (py::isinstance<PyFrozenFuel>(obj)) {
    return std::visit([](const auto& p) -> InnerRef { return &p; },
                      obj.cast<const PyFrozenFuel&>().variant());
  }
  if (py::isinstance<PyGimbal>(obj)) {
    return std::visit([](const auto& p) -> InnerRef { return &p; },
                      obj.cast<const PyGimbal&>().plant);
  }
  throw py::type_error(std::string(who) +
                       ": the plant must be a MassSpringVehicle, a PendulumVehicle, a FrozenFuel "
                       "or a RateLimitedGimbal, not " +
                       type_name(obj));
}

/// The vehicle of a Python vehicle object as the plant P = RateLimitedGimbal or PadeDelay of it.
template <template <class> class P, class... Args>
std::variant<P<MassSpringV>, P<PendulumV>> around(const py::object& vehicle, const char* who,
                                                  Args... args) {
  if (py::isinstance<MassSpringV>(vehicle))
    return P<MassSpringV>(vehicle.cast<const MassSpringV&>(), args...);
  if (py::isinstance<PendulumV>(vehicle))
    return P<PendulumV>(vehicle.cast<const PendulumV&>(), args...);
  throw py::type_error(std::string(who) +
                       ": vehicle must be a MassSpringVehicle or a PendulumVehicle, not " +
                       type_name(vehicle));
}

/// What the plants' derivative, energy and power methods evaluate (x already checked).
constexpr auto derivative_in = [](const auto& p, const Eigen::VectorXd& x, const auto& u) {
  Eigen::VectorXd xdot(p.state_size());
  p.derivative(x, u, xdot);
  return xdot;
};
constexpr auto energy_in = [](const auto& p, const Eigen::VectorXd& x) -> double {
  return p.energy(x);
};
constexpr auto power_in = [](const auto& p, const Eigen::VectorXd& x, const auto& u) -> double {
  return p.power(x, u);
};

py::object trajectory(Trajectory tr, const Interval& released) {
  return py::cast(PyTrajectory(std::move(tr), released));
}

// --- simulate() ------------------------------------------------------------------------------

/// Whether `policy` is an ExactInversion, or one inside ActuatorErrors.
bool is_inversion(const py::handle& policy) {
  if (py::isinstance<PyActuated>(policy)) return true;
  if (py::isinstance<PyActuatorErrors>(policy))
    return is_inversion(policy.cast<const PyActuatorErrors&>().policy);
  return false;
}

/// ExactInversion is built from a bare vehicle and takes that vehicle's state only: on a servo or
/// a delay it is C++ only (ExactInversion constructed from the plant it drives).
void refuse_inversion(const py::handle& policy, const char* kind) {
  if (is_inversion(policy))
    throw py::type_error(std::string("an ExactInversion flies the vehicle it was built from (its "
                                     "state only); on a ") +
                         kind +
                         " it is C++ only (ExactInversion constructed from the plant it drives)");
}

/// A RateLimitedGimbal or a PadeDelay under a built-in policy of its vehicle (the policy sees
/// the plant's state, which starts with the vehicle's) or a Python callable (the whole state).
template <class Variant>
py::object run_around(const Variant& plant, const char* kind, const py::handle& policy,
                      const Eigen::VectorXd& x0, const SimulationOptions& options) {
  return std::visit(
      [&](const auto& p) -> py::object {
        using V = std::decay_t<decltype(p.vehicle())>;
        refuse_inversion(policy, kind);
        Interval released{-1.0, -1.0};
        if (auto b = builtin_policy<V>(policy)) {
          Trajectory tr = interruptible("simulate()", [&](const std::atomic<bool>* stop) {
            return simulate_on(p, *b, x0, options, released, stop);
          });
          return trajectory(std::move(tr), released);
        }
        if (auto f = callable_policy_of(policy))
          return trajectory(simulate_callable_on(p, *f, x0, options, released), released);
        throw py::type_error(std::string("simulate: a ") + kind +
                             " flies a built-in policy of its vehicle (FixedInputs, PdAttitude, "
                             "LqrPolicy, Limited, ActuatorErrors of one) or a Python callable "
                             "policy(t, x) -> (delta, M); got " +
                             type_name(policy));
      },
      plant);
}

/// The PidAttitude<Q> of `pid` for the WithAttitudeIntegral<Q> `w`, checked to be made for the
/// same plant object.
template <class W>
const auto& pid_for(const W& w, const PyIntegral& integral, const py::handle& policy,
                    const char* who) {
  using Q = std::decay_t<decltype(std::declval<const W&>().inner())>;
  if (!py::isinstance<PyPid>(policy))
    throw py::type_error(
        std::string(who) +
        ": a WithAttitudeIntegral flies the PidAttitude whose plant() it is (other "
        "policies on it are C++ only); got " +
        type_name(policy));
  const PyPid& pid = policy.cast<const PyPid&>();
  const auto* p = std::get_if<PidAttitude<Q>>(&pid.pid);
  if (p == nullptr || !pid.plant.is(integral.inner))
    throw std::invalid_argument(std::string(who) +
                                ": PidAttitude.plant: the PID was made for another plant than "
                                "this WithAttitudeIntegral's inner plant (fly it on pid.plant())");
  // The integral's rate is the plant's law: it must be the policy's (fly it on pid.plant()).
  const PidLaw& a = w.law();
  const PidLaw& b = p->law();
  const auto differs = [&](const char* field, double mine, double theirs) {
    if (!(mine == theirs || (std::isinf(mine) && std::isinf(theirs) && mine == theirs)))
      throw std::invalid_argument(std::string(who) + ": WithAttitudeIntegral.law." + field + " = " +
                                  fmt(mine) + " differs from the PidAttitude's " + fmt(theirs) +
                                  ": fly the PID on pid.plant()");
  };
  differs("gains.kp", a.gains.kp, b.gains.kp);
  differs("gains.ki", a.gains.ki, b.gains.ki);
  differs("gains.kd", a.gains.kd, b.gains.kd);
  differs("delta_max", a.delta_max, b.delta_max);
  differs("theta_ref", a.theta_ref, b.theta_ref);
  differs("tracking_time", a.tracking_time, b.tracking_time);
  return *p;
}

py::object run_pid(const PyIntegral& integral, const py::handle& policy, const Eigen::VectorXd& x0,
                   const SimulationOptions& options) {
  return std::visit(
      [&](const auto& w) -> py::object {
        const auto& pid = pid_for(w, integral, policy, "simulate");
        Interval released{-1.0, -1.0};
        Trajectory tr = interruptible("simulate()", [&](const std::atomic<bool>* stop) {
          return simulate_on(w, pid, x0, options, released, stop);
        });
        return trajectory(std::move(tr), released);
      },
      integral.plant);
}

/// A DepletingVehicle under OnDepletingVehicle(plant, policy) or a bare policy: a built-in
/// policy of the vehicle's state (through OnDepletingVehicle either way), a callable (bare: the
/// whole state, the liquid mass last; in OnDepletingVehicle: the vehicle's state).
py::object run_depleting(const py::object& plant_obj, const PyDepleting& d,
                         const py::handle& policy, const Eigen::VectorXd& x0,
                         const SimulationOptions& options) {
  py::handle inner = policy;
  bool adapted = false;
  if (py::isinstance<PyOnDepleting>(policy)) {
    const PyOnDepleting& on = policy.cast<const PyOnDepleting&>();
    if (!on.plant.is(plant_obj))
      throw std::invalid_argument(
          "OnDepletingVehicle.plant: the policy was made for another DepletingVehicle than the "
          "one simulated");
    inner = on.policy;
    adapted = true;
  }
  return std::visit(
      [&](const auto& p) -> py::object {
        using V = typename std::decay_t<decltype(p)>::VehicleType;
        Interval released{-1.0, -1.0};
        if (auto b = builtin_policy<V>(inner)) {
          Trajectory tr = interruptible("simulate()", [&](const std::atomic<bool>* stop) {
            return simulate_depleting(p, *b, x0, options, released, stop);
          });
          return trajectory(std::move(tr), released);
        }
        if (auto f = callable_policy_of(inner)) {
          if (adapted) {  // OnDepletingVehicle: the callable sees the vehicle's state
            const auto n = static_cast<py::ssize_t>(p.state_size() - 1);
            f = with_state_view(*f, [n](const py::array_t<double>& x) -> py::object {
              return x[py::slice(0, n, 1)];
            });
          }
          return trajectory(simulate_callable_on(p, *f, x0, options, released), released);
        }
        throw py::type_error(
            "simulate: a tanks.DepletingVehicle flies a built-in policy of its vehicle "
            "(FixedInputs, PdAttitude, LqrPolicy, Limited, ExactInversion, ActuatorErrors) or a "
            "Python callable, bare or in OnDepletingVehicle(plant, policy); got " +
            type_name(inner));
      },
      d.plant);
}

// --- state spaces ----------------------------------------------------------------------------

StateSpace delay_loop(const PyDelay& d, const py::handle& policy, const Eigen::VectorXd& x0,
                      double t0, bool closed) {
  return std::visit(
      [&](const auto& p) {
        using V = std::decay_t<decltype(p.vehicle())>;
        refuse_inversion(policy, "PadeDelay");
        const std::optional<AnyPolicy<V>> b = builtin_policy<V>(policy);
        if (!b)
          throw py::type_error(
              "a PadeDelay's loop needs a built-in policy of its vehicle (FixedInputs, "
              "PdAttitude, "
              "LqrPolicy, Limited, ActuatorErrors of one); got " +
              type_name(policy));
        return state_space_on(p, *b, x0, t0, closed);
      },
      d.plant);
}

[[noreturn]] void no_gimbal_linearization() {
  throw py::type_error(
      "the state space of a PID over a RateLimitedGimbal: not available (C++ linearize() needs "
      "the plant's derivative(x, u), which RateLimitedGimbal, a rate-limited servo, does not "
      "have); use PadeDelay for an actuator lag in the linear analysis");
}

StateSpace pid_loop(const PyIntegral& integral, const py::handle& policy, const Eigen::VectorXd& x0,
                    double t0, bool closed) {
  return std::visit(
      [&](const auto& w) -> StateSpace {
        using Q = std::decay_t<decltype(w.inner())>;
        const auto& pid = pid_for(w, integral, policy, "state space");
        if constexpr (std::is_same_v<Q, GimbalMS> || std::is_same_v<Q, GimbalP>) {
          no_gimbal_linearization();
        } else {
          return state_space_on(w, pid, x0, t0, closed);
        }
      },
      integral.plant);
}

// --- construction ----------------------------------------------------------------------------

PyPid make_pid(const py::object& plant, const PidGains& gains, double delta_max, double theta_ref,
               double tracking_time) {
  const InnerRef q = inner_of(plant, "PidAttitude");
  return PyPid{plant, std::visit(
                          [&](const auto* p) -> PidVariant {
                            using Q = std::decay_t<decltype(*p)>;
                            return PidAttitude<Q>(*p, gains, delta_max, theta_ref, tracking_time);
                          },
                          q)};
}

PyPid tuned_pid(const py::object& plant, const Eigen::VectorXd& x, double omega, double zeta,
                double r, double delta_max, double theta_ref, double tracking_time) {
  const InnerRef q = inner_of(plant, "PidAttitude.tuned");
  return PyPid{plant, std::visit(
                          [&](const auto* p) -> PidVariant {
                            return pid_tuned(*p, x, omega, zeta, r, delta_max, theta_ref,
                                             tracking_time);
                          },
                          q)};
}

PyIntegral make_integral(const py::object& inner, const PidLaw& law) {
  const InnerRef q = inner_of(inner, "WithAttitudeIntegral");
  return PyIntegral{inner, std::visit(
                               [&](const auto* p) -> IntegralVariant {
                                 using Q = std::decay_t<decltype(*p)>;
                                 return IntegralOf<Q>(*p, law);
                               },
                               q)};
}

PyDepleting make_depleting(const RigidBody& dry, tanks::PropellantTable table,
                           tanks::PropellantFlow flow, double x_bottom,
                           tanks::DepletionOptions options, const std::string& element) {
  if (element == "mass_spring")
    return PyDepleting{
        DepletingMS(dry, std::move(table), std::move(flow), x_bottom, std::move(options))};
  if (element == "pendulum")
    return PyDepleting{
        DepletingP(dry, std::move(table), std::move(flow), x_bottom, std::move(options))};
  throw std::invalid_argument("DepletingVehicle.element = '" + element +
                              "': must be 'mass_spring' or 'pendulum'");
}

// --- binding helpers -------------------------------------------------------------------------

/// Binds what RateLimitedGimbal and PadeDelay share: the vehicle, sizes, names, the state
/// check, x_dot, the inputs the vehicle feels, energy and power.
template <class Py>
void bind_around_common(py::class_<Py>& c) {
  const auto with = [](const Py& g, auto&& f) {
    return std::visit([&](const auto& p) { return f(p); }, g.plant);
  };
  c.def_property_readonly("vehicle", [](const Py& g) { return g.vehicle; })
      .def_property_readonly("mode_count",
                             held_property<Py>([](const auto& p) { return p.mode_count(); }))
      .def_property_readonly("state_size",
                             held_property<Py>([](const auto& p) { return p.state_size(); }))
      .def_property_readonly("state_names",
                             held_property<Py>([](const auto& p) { return p.state_names(); }))
      .def(
          "check_state",
          [with](const Py& g, const Vec<"x">& x, const std::string& name) {
            with(g, [&](const auto& p) {
              p.check_state(x.value, name);
              return 0;
            });
          },
          py::arg("x"), py::arg("name") = "state",
          "ValidationError naming the field unless x is a valid state of the plant")
      .def("derivative", state_input_method<Py, Inputs<double>>(derivative_in), py::arg("x"),
           py::arg("u") = Inputs<double>{},
           "x_dot at x under the command u = (delta_cmd [rad], M [N m])")
      .def("actual_inputs",
           state_input_method<Py, Inputs<double>>(
               [](const auto& p, const Eigen::VectorXd& x, const Inputs<double>& u) {
                 return p.actual_inputs(x, u);
               }),
           py::arg("x"), py::arg("u"), "the inputs the vehicle feels at x under the command u")
      .def("energy", state_method<Py>(energy_in), py::arg("x"),
           "the vehicle's mechanical energy [J] (the actuator stores none)")
      .def("power", state_input_method<Py, Inputs<double>>(power_in), py::arg("x"), py::arg("u"),
           "dE/dt [W] under the command u");
}

void bind_actuators(py::module_& m) {
  auto gimbal = py::class_<PyGimbal>(
      m, "RateLimitedGimbal",
      "A vehicle behind a rate-limited gimbal servo (C++ RateLimitedGimbal<V>): the state is the "
      "vehicle's, then the actual gimbal angle delta_g [rad] (column gimbal_angle); the policy's "
      "delta is the servo command, delta_g_dot = clamp((delta_cmd - delta_g) / tau, +-rate_max). "
      "Keeps the vehicle alive.");
  gimbal
      .def(py::init([](py::object vehicle, double rate_max, double tau) {
             auto plant = around<RateLimitedGimbal>(vehicle, "RateLimitedGimbal", rate_max, tau);
             return PyGimbal{std::move(vehicle), std::move(plant)};
           }),
           py::arg("vehicle"), py::arg("rate_max"), py::arg("tau") = 0.05,
           "rate_max: gimbal rate limit [rad/s], > 0; tau: servo time constant [s], > 0")
      .def_property_readonly("rate_max", [](const PyGimbal& g) {
        return std::visit([](const auto& p) { return p.rate_max(); }, g.plant);
      });
  bind_around_common(gimbal);

  auto delay = py::class_<PyDelay>(
      m, "PadeDelay",
      "A vehicle whose gimbal angle is the command delayed by tau [s], through the (order, "
      "order) "
      "Pade approximant of exp(-s tau) (C++ PadeDelay<V>; error below 2e-6 for omega tau <= 1.5 "
      "at order 4; M applied at once). The state is the vehicle's, then the approximant's order "
      "states (delay_1 ... delay_n). Keeps the vehicle alive.");
  delay
      .def(py::init([](py::object vehicle, double tau, int order) {
             auto plant = around<PadeDelay>(vehicle, "PadeDelay", tau, order);
             return PyDelay{std::move(vehicle), std::move(plant)};
           }),
           py::arg("vehicle"), py::arg("tau"), py::arg("order") = 4,
           "tau: delay [s], > 0; order: Pade order, 1..8")
      .def_property_readonly(
          "delay",
          [](const PyDelay& d) {
            return std::visit([](const auto& p) { return p.delay(); }, d.plant);
          },
          "tau [s]")
      .def_property_readonly("order", [](const PyDelay& d) {
        return std::visit([](const auto& p) { return p.order(); }, d.plant);
      });
  bind_around_common(delay);
  m.def("pade_coefficients", &pade_coefficients, py::arg("order"),
        "c_k of the (order, order) Pade approximant of exp(-s tau), k = 0..order (c_0 = 1): "
        "exp(-s tau) ~ sum (-1)^k c_k (s tau)^k / sum c_k (s tau)^k");

  py::class_<ActuatorErrorParameters>(
      m, "ActuatorErrorParameters",
      "Actuator errors: the vehicle receives delta_scale delta + delta_bias and moment_scale M + "
      "moment_bias for the controller's (delta, M). The defaults are no error.")
      .def(py::init(
               [](double delta_bias, double delta_scale, double moment_bias, double moment_scale) {
                 ActuatorErrorParameters e{delta_bias, delta_scale, moment_bias, moment_scale};
                 validate(e);
                 return e;
               }),
           py::arg("delta_bias") = 0.0, py::arg("delta_scale") = 1.0, py::arg("moment_bias") = 0.0,
           py::arg("moment_scale") = 1.0)
      .def_readwrite("delta_bias", &ActuatorErrorParameters::delta_bias,
                     "thrust misalignment [rad], |.| < pi/2")
      .def_readwrite("delta_scale", &ActuatorErrorParameters::delta_scale,
                     "gimbal gain (1 + gain error), > 0")
      .def_readwrite("moment_bias", &ActuatorErrorParameters::moment_bias,
                     "pitching-moment bias [N m]")
      .def_readwrite("moment_scale", &ActuatorErrorParameters::moment_scale,
                     "pitching-moment gain, > 0")
      .def("validate", [](const ActuatorErrorParameters& e) { validate(e); })
      .def("__repr__", [](const ActuatorErrorParameters& e) {
        return "ActuatorErrorParameters(delta_bias=" + fmt(e.delta_bias) +
               ", delta_scale=" + fmt(e.delta_scale) + ", moment_bias=" + fmt(e.moment_bias) +
               ", moment_scale=" + fmt(e.moment_scale) + ")";
      });

  py::class_<PyActuatorErrors>(
      m, "ActuatorErrors",
      "A policy with actuator errors between it and the plant (C++ ActuatorErrors<P>): the plant "
      "receives the policy's inputs with ActuatorErrorParameters applied; its samples report the "
      "policy's request and the errored command. The policy: a built-in one (run in C++, the GIL "
      "released) or a Python callable (or a Limited of one).")
      .def(py::init([](py::object policy, const ActuatorErrorParameters& errors) {
             validate(errors);
             const bool wraps = physical_of(policy) || py::isinstance<PyLimited>(policy) ||
                                py::isinstance<PyActuated>(policy) ||
                                py::isinstance<PyActuatorErrors>(policy);
             if (!wraps && (PyCallable_Check(policy.ptr()) == 0 || is_slosh_object(policy)))
               throw py::type_error(
                   "ActuatorErrors: policy must be a FixedInputs, PdAttitude, LqrPolicy, "
                   "Limited, ExactInversion, ActuatorErrors or a Python callable policy(t, x) -> "
                   "(delta, M), not " +
                   type_name(policy));
             return PyActuatorErrors{std::move(policy), errors};
           }),
           py::arg("policy"), py::arg("errors"))
      .def_readonly("policy", &PyActuatorErrors::policy)
      .def_property_readonly(
          "errors", [](const PyActuatorErrors& e) { return e.errors; }, "a copy")
      .def(
          "__call__",
          [](const PyActuatorErrors& e, double t, const Vec<"x">& x) {
            const py::object r = e.policy(t, x.value);
            Inputs<double> u = to_inputs(r, "ActuatorErrors.policy");
            u.delta = u.delta * e.errors.delta_scale + e.errors.delta_bias;
            u.M = u.M * e.errors.moment_scale + e.errors.moment_bias;
            return u;
          },
          py::arg("t"), py::arg("x"), "the inputs the plant receives at (t, x)");
}

void bind_commanded(py::module_& m) {
  using U = TransformedInputs<double>;
  py::class_<PyCommanded>(
      m, "CommandedAccelerationPlant",
      "The thesis's ideal plant (C++ CommandedAccelerationPlant<V>, sections 3.2, 4.2): the body "
      "follows the transformed inputs (u1 = a_z [m/s^2], u2 = theta_ddot [rad/s^2]) exactly, the "
      "slosh responds to that motion; v_x_dot is the exact inversion's where a real gimbal angle "
      "exists, else F/(m + m_f). Keeps the vehicle alive. simulate(plant, law, x0) flies a "
      "Lyapunov law on it (= simulate_commanded_acceleration: the thesis cases).")
      .def(py::init([](py::object vehicle) {
             auto plant = around<CommandedAccelerationPlant>(vehicle, "CommandedAccelerationPlant");
             return PyCommanded{std::move(vehicle), std::move(plant)};
           }),
           py::arg("vehicle"))
      .def_property_readonly("vehicle", [](const PyCommanded& c) { return c.vehicle; })
      .def_property_readonly(
          "mode_count", held_property<PyCommanded>([](const auto& p) { return p.mode_count(); }))
      .def_property_readonly(
          "state_size", held_property<PyCommanded>([](const auto& p) { return p.state_size(); }))
      .def_property_readonly(
          "state_names", held_property<PyCommanded>([](const auto& p) { return p.state_names(); }))
      .def("derivative", state_input_method<PyCommanded, U>(derivative_in), py::arg("x"),
           py::arg("u"), "x_dot at x under the transformed inputs u")
      .def("body_accelerations",
           state_input_method<PyCommanded, U>(
               [](const auto& p, const Eigen::VectorXd& x, const U& u) -> Eigen::Vector3d {
                 typename std::decay_t<decltype(p)>::template Terms<double> terms;
                 p.compute(x, terms);
                 return p.body_accelerations(terms, x, u);
               }),
           py::arg("x"), py::arg("u"),
           "(v_x_dot, v_z_dot, theta_ddot) the body follows [m/s^2, m/s^2, rad/s^2]")
      .def("energy", state_method<PyCommanded>(energy_in), py::arg("x"),
           "the vehicle's mechanical energy [J]")
      .def("power", state_input_method<PyCommanded, U>(power_in), py::arg("x"), py::arg("u"),
           "dE/dt [W]: the power of the forces that make the body follow u, minus the dampers'");
}

void bind_pid(py::module_& m) {
  py::class_<PidGains>(
      m, "PidGains",
      "Gains of the PID attitude law (signs as the plant needs them: "
      "PidAttitude.tuned() returns negative gains for a negative pitch authority).")
      .def(py::init([](double kp, double ki, double kd) {
             return PidGains{kp, ki, kd};
           }),
           py::arg("kp") = 0.0, py::arg("ki") = 0.0, py::arg("kd") = 0.0)
      .def_readwrite("kp", &PidGains::kp, "proportional [rad of gimbal per rad]")
      .def_readwrite("ki", &PidGains::ki, "integral [rad of gimbal per (rad s)]")
      .def_readwrite("kd", &PidGains::kd, "derivative [rad of gimbal per (rad/s)]")
      .def("__repr__", [](const PidGains& g) {
        return "PidGains(kp=" + fmt(g.kp) + ", ki=" + fmt(g.ki) + ", kd=" + fmt(g.kd) + ")";
      });

  py::class_<PidLaw>(
      m, "PidLaw",
      "The PID law's arithmetic: with e = theta - theta_ref and z the integral of e [rad s], "
      "u = -(kp e + ki z + kd theta_dot), delta = clamp(u, +-delta_max), z_dot = e - (delta - u) "
      "/ "
      "(ki T_t) (back-calculation anti-windup; T_t = inf or ki = 0: z_dot = e).")
      .def(py::init(
               [](const PidGains& gains, double delta_max, double theta_ref, double tracking_time) {
                 return PidLaw{gains, delta_max, theta_ref, tracking_time};
               }),
           py::arg("gains") = PidGains{}, py::arg("delta_max") = std::numbers::pi / 2,
           py::arg("theta_ref") = 0.0,
           py::arg("tracking_time") = std::numeric_limits<double>::infinity())
      .def_readwrite("gains", &PidLaw::gains)
      .def_readwrite("delta_max", &PidLaw::delta_max, "gimbal limit [rad]")
      .def_readwrite("theta_ref", &PidLaw::theta_ref, "attitude reference [rad]")
      .def_readwrite("tracking_time", &PidLaw::tracking_time, "T_t [s]")
      .def(
          "command",
          [](const PidLaw& l, double theta, double theta_dot, double z) {
            return l.command(theta, theta_dot, z);
          },
          py::arg("theta"), py::arg("theta_dot"), py::arg("z"), "u [rad], before the clamp")
      .def(
          "clamp", [](const PidLaw& l, double u) { return l.clamp(u); }, py::arg("u"),
          "clamp(u, +-delta_max) [rad]")
      .def(
          "integral_rate",
          [](const PidLaw& l, double theta, double theta_dot, double z) {
            return l.integral_rate(theta, theta_dot, z);
          },
          py::arg("theta"), py::arg("theta_dot"), py::arg("z"), "z_dot [rad]");

  const auto integral = [](const PyIntegral& p, auto&& f) {
    return std::visit([&](const auto& w) { return f(w); }, p.plant);
  };
  py::class_<PyIntegral>(
      m, "WithAttitudeIntegral",
      "The plant of a PID law (C++ WithAttitudeIntegral<P>): the inner plant's state, then the "
      "attitude-error integral z [rad s] (column theta_integral), z_dot = "
      "PidLaw.integral_rate(); "
      "the inputs go to the inner plant. The inner plant: a vehicle, its FrozenFuel or a "
      "RateLimitedGimbal (kept alive). Usually made by PidAttitude.plant().")
      .def(py::init(&make_integral), py::arg("inner"), py::arg("law"))
      .def_property_readonly("inner", [](const PyIntegral& p) { return p.inner; })
      .def_property_readonly("law",
                             held_property<PyIntegral>([](const auto& w) { return w.law(); }))
      .def_property_readonly(
          "mode_count", held_property<PyIntegral>([](const auto& w) { return w.mode_count(); }))
      .def_property_readonly(
          "state_size", held_property<PyIntegral>([](const auto& w) { return w.state_size(); }))
      .def_property_readonly(
          "state_names", held_property<PyIntegral>([](const auto& w) { return w.state_names(); }))
      .def(
          "check_state",
          [integral](const PyIntegral& p, const Vec<"x">& x, const std::string& name) {
            integral(p, [&](const auto& w) {
              w.check_state(x.value, name);
              return 0;
            });
          },
          py::arg("x"), py::arg("name") = "state")
      .def("derivative", state_input_method<PyIntegral, Inputs<double>>(derivative_in),
           py::arg("x"), py::arg("u") = Inputs<double>{},
           "x_dot: the inner plant's under u, then z_dot")
      .def(
          "energy",
          [integral](const PyIntegral& p, const Vec<"x">& x) {
            return integral(p, [&](const auto& w) -> double {
              w.check_state(x.value, "x");
              if constexpr (requires { w.energy(x.value); }) {
                return w.energy(x.value);
              } else {
                throw py::type_error("WithAttitudeIntegral.energy: the inner plant (" +
                                     std::string(py::str(py::repr(p.inner))) + ") has no energy");
              }
            });
          },
          py::arg("x"), "the inner plant's mechanical energy [J] (the integral stores none)");

  auto pid = py::class_<PyPid>(
      m, "PidAttitude",
      "A PID attitude law through the gimbal with an angle limit and back-calculation "
      "anti-windup "
      "(C++ PidAttitude<P>; PidLaw), M = 0. Its integral is a state of the plant: fly it on "
      "plant() from initial_state(x). The plant it is made for: a vehicle, its FrozenFuel or a "
      "RateLimitedGimbal (kept alive). Run in C++ with the GIL released.");
  const auto with = [](const PyPid& p, auto&& f) {
    return std::visit([&](const auto& q) { return f(q); }, p.pid);
  };
  pid.def(py::init(&make_pid), py::arg("plant"), py::arg("gains"),
          py::arg("delta_max") = std::numbers::pi / 2, py::arg("theta_ref") = 0.0,
          py::arg("tracking_time") = std::numeric_limits<double>::quiet_NaN(),
          "delta_max: gimbal limit [rad], (0, pi/2]; theta_ref [rad]; tracking_time: anti-windup "
          "T_t [s], > 0, inf for none, NaN (the default) for sqrt(T_i T_d)")
      .def_static(
          "tuned",
          [](const py::object& plant, const Vec<"x">& x, double omega, double zeta, double r,
             double delta_max, double theta_ref, double tracking_time) {
            return tuned_pid(plant, x.value, omega, zeta, r, delta_max, theta_ref, tracking_time);
          },
          py::arg("plant"), py::arg("x"), py::arg("omega"), py::arg("zeta"), py::arg("r") = 0.25,
          py::arg("delta_max") = std::numbers::pi / 2, py::arg("theta_ref") = 0.0,
          py::arg("tracking_time") = std::numeric_limits<double>::quiet_NaN(),
          "Gains that give the rigid pitch loop theta_ddot = b delta (b at x, slosh eliminated) "
          "the poles (s + r omega)(s^2 + 2 zeta omega s + omega^2): omega [rad/s] > 0, zeta >= "
          "0, "
          "r > 0 (the integral pole over omega).")
      .def_property_readonly(
          "plant_object", [](const PyPid& p) { return p.plant; },
          "the Python plant the law was made for")
      .def(
          "plant",
          [with](const PyPid& p) {
            return PyIntegral{p.plant,
                              with(p, [](const auto& q) -> IntegralVariant { return q.plant(); })};
          },
          "the plant to fly this policy on: the inner plant with the integral state appended")
      .def(
          "initial_state",
          [with](const PyPid& p, const Vec<"x">& x, double z0) {
            return with(p, [&](const auto& q) { return q.initial_state(x.value, z0); });
          },
          py::arg("x"), py::arg("z0") = 0.0, "the inner plant's state x with z0 [rad s] appended")
      .def_property_readonly("gains", held_property<PyPid>([](const auto& q) { return q.gains(); }))
      .def_property_readonly("law", held_property<PyPid>([](const auto& q) { return q.law(); }))
      .def_property_readonly(
          "delta_max", held_property<PyPid>([](const auto& q) { return q.delta_max(); }), "[rad]")
      .def_property_readonly(
          "theta_ref", held_property<PyPid>([](const auto& q) { return q.theta_ref(); }), "[rad]")
      .def_property_readonly("tracking_time",
                             held_property<PyPid>([](const auto& q) { return q.tracking_time(); }),
                             "[s]")
      .def(
          "__call__",
          [with](const PyPid& p, double t, const Vec<"x">& x) {
            return with(p, [&](const auto& q) { return q(t, x.value); });
          },
          py::arg("t"), py::arg("x"), "the inputs at (t, x), x a state of plant()")
      .def(
          "report",
          [with](const PyPid& p, double t, const Vec<"x">& x) {
            return with(p, [&](const auto& q) { return q.report(t, x.value); });
          },
          py::arg("t"), py::arg("x"), "the PolicySample at (t, x) (requested: before the clamp)")
      .def("extra_names", [](const PyPid&) { return std::vector<std::string>{}; });
  m.def(
      "tuned_pid_attitude",
      [](const py::object& plant, const Vec<"x">& x, double omega, double zeta, double r,
         double delta_max, double theta_ref, double tracking_time) {
        return tuned_pid(plant, x.value, omega, zeta, r, delta_max, theta_ref, tracking_time);
      },
      py::arg("plant"), py::arg("x"), py::arg("omega"), py::arg("zeta"), py::arg("r") = 0.25,
      py::arg("delta_max") = std::numbers::pi / 2, py::arg("theta_ref") = 0.0,
      py::arg("tracking_time") = std::numeric_limits<double>::quiet_NaN(),
      "PidAttitude.tuned(plant, x, omega, zeta, r, ...)");
}

void bind_depletion(py::module_& tanks) {
  py::class_<tanks::BurnoutEvent>(tanks, "BurnoutEvent",
                                  "The burn-out event of a DepletingVehicle, g(t, x) = x[index] "
                                  "- residual [kg] (a C++ event: "
                                  "no GIL in a run).")
      .def(py::init([](double residual, Eigen::Index index) {
             require_finite("BurnoutEvent.residual", residual);
             if (index < 0)
               throw_invalid("BurnoutEvent.index", static_cast<double>(index), "must be >= 0");
             return tanks::BurnoutEvent{residual, index};
           }),
           py::arg("residual"), py::arg("index"))
      .def_readonly("residual", &tanks::BurnoutEvent::residual, "the burn-out mass [kg]")
      .def_readonly("index", &tanks::BurnoutEvent::index, "the liquid mass's index in the state")
      .def(
          "__call__",
          [](const tanks::BurnoutEvent& e, double t, const Vec<"x">& x) {
            if (e.index < 0 || e.index >= x.value.size())
              throw std::invalid_argument(
                  "BurnoutEvent: x.size() = " + std::to_string(x.value.size()) + " has no index " +
                  std::to_string(e.index));
            return e(t, x.value);
          },
          py::arg("t"), py::arg("x"));

  py::class_<tanks::DepletionOptions>(tanks, "DepletionOptions", "Options of a DepletingVehicle.")
      .def(py::init([](double residual_mass, bool jet_damping, std::vector<double> zeta) {
             return tanks::DepletionOptions{residual_mass, jet_damping, std::move(zeta)};
           }),
           py::arg("residual_mass") = std::numeric_limits<double>::quiet_NaN(),
           py::arg("jet_damping") = true, py::arg("zeta") = std::vector<double>{})
      .def_readwrite("residual_mass", &tanks::DepletionOptions::residual_mass,
                     "burn-out mass [kg]; NaN: the table's min_mass plus one sample spacing")
      .def_readwrite("jet_damping", &tanks::DepletionOptions::jet_damping,
                     "include the jet-damping forces of the draining propellant")
      .def_readwrite("zeta", &tanks::DepletionOptions::zeta,
                     "damping ratios: empty (the table's), one for all, or one per mode");

  py::class_<tanks::DepletionStatus>(tanks, "DepletionStatus", "How a depleting run ended.")
      .def_readonly("burned_out", &tanks::DepletionStatus::burned_out,
                    "the burn-out event stopped the run")
      .def_readonly("burnout_time", &tanks::DepletionStatus::burnout_time, "[s] (NaN if not)")
      .def_readonly("initial_mass", &tanks::DepletionStatus::initial_mass,
                    "liquid mass at the first sample [kg]")
      .def_readonly("final_mass", &tanks::DepletionStatus::final_mass, "at the last sample [kg]")
      .def_readonly("final_time", &tanks::DepletionStatus::final_time, "last sample [s]")
      .def_readonly("left_table", &tanks::DepletionStatus::left_table,
                    "the run went on below the table's min_mass")
      .def("__repr__", [](const tanks::DepletionStatus& s) {
        return "DepletionStatus(burned_out=" + std::string(s.burned_out ? "True" : "False") +
               ", burnout_time=" + fmt(s.burnout_time) + ", initial_mass=" + fmt(s.initial_mass) +
               ", final_mass=" + fmt(s.final_mass) + ", final_time=" + fmt(s.final_time) + ")";
      });

  const auto with = [](const PyDepleting& d, auto&& f) {
    return std::visit([&](const auto& p) { return f(p); }, d.plant);
  };
  py::class_<PyDepleting>(
      tanks, "DepletingVehicle",
      "The planar vehicle with its propellant depleting (C++ tanks::DepletingVehicle<E>, every "
      "mode of the table): the dry vehicle, the tank's liquid as a PropellantTable, the tank "
      "bottom at body x = x_bottom [m], the flow q(t). State: the vehicle's, then the liquid "
      "mass m_F [kg] (m_F_dot = -q). Every run ends at burn-out. element: 'mass_spring' or "
      "'pendulum'.")
      .def(py::init(&make_depleting), py::arg("dry"), py::arg("table"), py::arg("flow"),
           py::arg("x_bottom"), py::arg("options") = tanks::DepletionOptions{},
           py::arg("element") = "mass_spring")
      .def_property_readonly(
          "element",
          [](const PyDepleting& d) {
            return std::string(d.plant.index() == 0 ? "mass_spring" : "pendulum");
          })
      .def_property_readonly("dry_body",
                             held_property<PyDepleting>([](const auto& p) { return p.dry_body(); }))
      .def_property_readonly("table",
                             held_property<PyDepleting>([](const auto& p) { return p.table(); }))
      .def_property_readonly("flow",
                             held_property<PyDepleting>([](const auto& p) { return p.flow(); }))
      .def_property_readonly("x_bottom",
                             held_property<PyDepleting>([](const auto& p) { return p.x_bottom(); }))
      .def_property_readonly("options",
                             held_property<PyDepleting>([](const auto& p) { return p.options(); }))
      .def_property_readonly("residual_mass", held_property<PyDepleting>([](const auto& p) {
                               return p.residual_mass();
                             }),
                             "the burn-out mass [kg]")
      .def_property_readonly(
          "mode_count", held_property<PyDepleting>([](const auto& p) { return p.mode_count(); }))
      .def_property_readonly("coordinate_count", held_property<PyDepleting>([](const auto& p) {
                               return p.coordinate_count();
                             }))
      .def_property_readonly(
          "state_size", held_property<PyDepleting>([](const auto& p) { return p.state_size(); }),
          "4 + 2N + 1")
      .def_property_readonly(
          "mass_index", held_property<PyDepleting>([](const auto& p) { return p.mass_index(); }),
          "index of the liquid mass in the state")
      .def_property_readonly(
          "state_names", held_property<PyDepleting>([](const auto& p) { return p.state_names(); }))
      .def(
          "initial_state",
          [with](const PyDepleting& d, const Vec<"x0">& x0, double liquid_mass) {
            return with(d, [&](const auto& p) { return p.initial_state(x0.value, liquid_mass); });
          },
          py::arg("x0"), py::arg("liquid_mass"),
          "the vehicle's state x0 (4 + 2N entries) and the liquid mass m_F0 [kg]")
      .def(
          "check_state",
          [with](const PyDepleting& d, const Vec<"x">& x, const std::string& name) {
            with(d, [&](const auto& p) {
              p.check_state(x.value, name);
              return 0;
            });
          },
          py::arg("x"), py::arg("name") = "state")
      .def(
          "vehicle_at",
          [with](const PyDepleting& d, double m) {
            return with(d, [&](const auto& p) { return py::cast(p.vehicle_at(m)); });
          },
          py::arg("liquid_mass"),
          "the constant-mass vehicle (MassSpringVehicle or PendulumVehicle) at the liquid mass "
          "[kg], the springs at a = F / (m_dry + m)")
      .def(
          "mass_properties",
          [with](const PyDepleting& d, double m) {
            return with(d, [&](const auto& p) { return p.mass_properties(m); });
          },
          py::arg("liquid_mass"), "mass properties at the liquid mass [kg], slosh at rest")
      .def(
          "jet_damping_forces",
          [with](const PyDepleting& d, double w, double q, double m) -> Eigen::Vector3d {
            return with(
                d, [&](const auto& p) -> Eigen::Vector3d { return p.jet_damping_forces(w, q, m); });
          },
          py::arg("w"), py::arg("q"), py::arg("liquid_mass"),
          "generalized jet-damping forces on (v_x, v_z, theta_dot) at pitch rate w [rad/s], flow "
          "q [kg/s], liquid mass [kg]")
      .def(
          "derivative",
          [with](const PyDepleting& d, double t, const Vec<"x">& x, const Inputs<double>& u) {
            return with(d, [&](const auto& p) {
              p.check_state(x.value, "x");
              Eigen::VectorXd xdot(p.state_size());
              p.derivative(t, x.value, u, xdot);
              return xdot;
            });
          },
          py::arg("t"), py::arg("x"), py::arg("u") = Inputs<double>{}, "x_dot at time t [s]")
      .def(
          "energy",
          [with](const PyDepleting& d, const Vec<"x">& x) {
            return with(d, [&](const auto& p) { return p.energy(x.value); });
          },
          py::arg("x"), "mechanical energy [J] at the current liquid mass")
      .def(
          "power",
          [with](const PyDepleting& d, double t, const Vec<"x">& x, const Inputs<double>& u) {
            return with(d, [&](const auto& p) { return p.power(t, x.value, u); });
          },
          py::arg("t"), py::arg("x"), py::arg("u"),
          "dE/dt [W]: thrust, moment, dampers, jet damping and the propellant carried away")
      .def(
          "burnout_event",
          [with](const PyDepleting& d) {
            return with(d, [](const auto& p) {
              return tanks::BurnoutEvent{p.residual_mass(), p.mass_index()};
            });
          },
          "the burn-out event (given in events=, it sits at that index of root_events)")
      .def(
          "vehicle_state",
          [with](const PyDepleting& d, const Vec<"x">& x) -> Eigen::VectorXd {
            return with(d, [&](const auto& p) -> Eigen::VectorXd {
              p.check_state(x.value, "x");
              return p.vehicle_state(x.value);
            });
          },
          py::arg("x"), "every entry of x but the liquid mass");

  py::class_<PyOnDepleting>(
      tanks, "OnDepletingVehicle",
      "A policy written for the vehicle's state (4 + 2N entries) flown on a DepletingVehicle: it "
      "sees every state but the liquid mass (C++ tanks::OnDepletingVehicle). The policy: a "
      "built-in one or a Python callable.")
      .def(py::init([](py::object plant, py::object policy) {
             if (!py::isinstance<PyDepleting>(plant))
               throw py::type_error("OnDepletingVehicle: plant must be a tanks.DepletingVehicle");
             return PyOnDepleting{std::move(plant), std::move(policy)};
           }),
           py::arg("plant"), py::arg("policy"))
      .def_readonly("plant", &PyOnDepleting::plant)
      .def_readonly("policy", &PyOnDepleting::policy)
      .def(
          "__call__",
          [](const PyOnDepleting& on, double t, const Vec<"x">& x) {
            const PyDepleting& d = on.plant.cast<const PyDepleting&>();
            const Eigen::VectorXd xv = std::visit(
                [&](const auto& p) -> Eigen::VectorXd {
                  p.check_state(x.value, "x");
                  return p.vehicle_state(x.value);
                },
                d.plant);
            return to_inputs(on.policy(t, xv), "OnDepletingVehicle.policy");
          },
          py::arg("t"), py::arg("x"), "the policy's inputs at (t, x), x the plant's state");

  tanks.def(
      "depletion_status",
      [](const PyDepleting& d, const PyTrajectory& tr, int event_index) {
        return std::visit(
            [&](const auto& p) {
              const Trajectory& t = tr.get();
              if (!t.x.empty() && t.x.front().size() != p.state_size())
                throw_invalid("depletion_status: trajectory state size",
                              static_cast<double>(t.x.front().size()),
                              "must equal the plant's state_size = " +
                                  std::to_string(p.state_size()) + " (a run of this plant)");
              return tanks::depletion_status(p, t, event_index);
            },
            d.plant);
      },
      py::arg("plant"), py::arg("trajectory"), py::arg("event_index") = -1,
      "How a run of the plant ended; its burn-out event is root event event_index (-1: "
      "wherever it is).");
}

void bind_state_spaces(py::module_& m) {
  // Overloads of the module's state-space functions (vehicles.cpp binds the vehicle ones).
  m.def(
      "open_loop_state_space",
      [](const PyDelay& d, const Vec<"x0">& x0, const Inputs<double>& u0) {
        return std::visit([&](const auto& p) { return open_loop_on(p, x0.value, u0); }, d.plant);
      },
      py::arg("vehicle"), py::arg("x0"), py::arg("u0") = Inputs<double>{});
  m.def(
      "open_loop_state_space",
      [](const PyIntegral& w, const Vec<"x0">& x0, const Inputs<double>& u0) {
        return std::visit(
            [&](const auto& p) -> StateSpace {
              using Q = std::decay_t<decltype(p.inner())>;
              if constexpr (std::is_same_v<Q, GimbalMS> || std::is_same_v<Q, GimbalP>) {
                no_gimbal_linearization();
              } else {
                return open_loop_on(p, x0.value, u0);
              }
            },
            w.plant);
      },
      py::arg("vehicle"), py::arg("x0"), py::arg("u0") = Inputs<double>{});
  for (const bool closed : {true, false}) {
    const char* name = closed ? "closed_loop_state_space" : "loop_at_actuator_state_space";
    m.def(
        name,
        [closed](const PyDelay& d, const py::object& policy, const Vec<"x0">& x0, double t0) {
          return delay_loop(d, policy, x0.value, t0, closed);
        },
        py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0);
    m.def(
        name,
        [closed](const PyIntegral& w, const py::object& policy, const Vec<"x0">& x0, double t0) {
          return pid_loop(w, policy, x0.value, t0, closed);
        },
        py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0);
  }
  // Last: what no overload above takes, with the reason (pybind11 would say only "incompatible
  // function arguments").
  for (const char* name :
       {"open_loop_state_space", "closed_loop_state_space", "loop_at_actuator_state_space"}) {
    m.def(name, [name](const py::args& args, const py::kwargs& kwargs) -> StateSpace {
      const py::object plant = args.size() > 0              ? py::object(args[0])
                               : kwargs.contains("vehicle") ? py::object(kwargs["vehicle"])
                                                            : py::object(py::none());
      if (py::isinstance<PyGimbal>(plant))
        throw py::type_error(std::string(name) +
                             ": a RateLimitedGimbal has no state space (C++ linearize() needs the "
                             "plant's derivative(x, u), which the rate-limited servo does not "
                             "have); use PadeDelay for an actuator lag");
      if (py::isinstance<PyDepleting>(plant) || py::isinstance<PyCommanded>(plant))
        throw py::type_error(std::string(name) + ": a " + type_name(plant) +
                             " has no state space (in C++ neither): linearize "
                             "vehicle_at(m) or the vehicle");
      throw py::type_error(std::string(name) +
                           ": the arguments match no form: (vehicle, x0, u0) for "
                           "open_loop_state_space, (vehicle, policy, x0, t0) for the loops; "
                           "vehicle a MassSpringVehicle, PendulumVehicle, FrozenFuel, PadeDelay "
                           "or WithAttitudeIntegral, x0 a 1-D float array of its state; got " +
                           type_name(plant));
    });
  }
}

}  // namespace

std::optional<py::object> simulate_plant(const py::object& plant, const py::object& policy,
                                         const Eigen::VectorXd& x0,
                                         const SimulationOptions& options) {
  if (py::isinstance<PyGimbal>(plant))
    return run_around(plant.cast<const PyGimbal&>().plant, "RateLimitedGimbal", policy, x0,
                      options);
  if (py::isinstance<PyDelay>(plant))
    return run_around(plant.cast<const PyDelay&>().plant, "PadeDelay", policy, x0, options);
  if (py::isinstance<PyIntegral>(plant))
    return run_pid(plant.cast<const PyIntegral&>(), policy, x0, options);
  if (py::isinstance<PyDepleting>(plant))
    return run_depleting(plant, plant.cast<const PyDepleting&>(), policy, x0, options);
  if (py::isinstance<PyCommanded>(plant)) {
    // the thesis cases' precompiled loops (reference.cpp), the events already in `options`
    return py::module_::import("slosh._slosh")
        .attr("_simulate_commanded_acceleration")(plant.cast<const PyCommanded&>().vehicle, policy,
                                                  x0, options, py::list());
  }
  return std::nullopt;
}

void bind_plants(py::module_& m) {
  // The C++ side of the plants' benchmark (benchmarks/python/bench_python.py): the same run as
  // slosh.simulate() (the same instantiation of slosh::simulate, the same options), timed in C++.
  m.def(
      "_time_cpp_plant_run",
      [](const py::object& plant, const py::object& policy, const Vec<"x0">& x0,
         const SimulationOptions& options, int repeats) -> std::vector<Interval> {
        const auto around_vehicle = [&](const auto& variant) {
          return std::visit(
              [&](const auto& p) {
                using V = std::decay_t<decltype(p.vehicle())>;
                const std::optional<AnyPolicy<V>> b = builtin_policy<V>(policy);
                if (!b) throw py::type_error("_time_cpp_plant_run: needs a built-in policy");
                return time_on(p, *b, x0.value, options, repeats);
              },
              variant);
        };
        if (py::isinstance<PyGimbal>(plant))
          return around_vehicle(held(plant.cast<const PyGimbal&>()));
        if (py::isinstance<PyDelay>(plant))
          return around_vehicle(held(plant.cast<const PyDelay&>()));
        if (py::isinstance<PyIntegral>(plant)) {
          const PyIntegral& integral = plant.cast<const PyIntegral&>();
          return std::visit(
              [&](const auto& w) {
                return time_on(w, pid_for(w, integral, policy, "_time_cpp_plant_run"), x0.value,
                               options, repeats);
              },
              integral.plant);
        }
        throw py::type_error(
            "_time_cpp_plant_run: plant must be a RateLimitedGimbal, PadeDelay or "
            "WithAttitudeIntegral");
      },
      py::arg("plant"), py::arg("policy"), py::arg("x0"), py::arg("options"),
      py::arg("repeats") = 1,
      "Private (benchmark): (start, end) times [s] on the C++ steady clock of `repeats` C++ runs "
      "of simulate() on a plant, with the GIL released.");
  bind_actuators(m);
  bind_commanded(m);
  bind_pid(m);
  bind_state_spaces(m);
  py::module_ tanks = m.attr("tanks");
  bind_depletion(tanks);
}

}  // namespace slosh::python
