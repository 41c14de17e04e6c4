// SPDX-License-Identifier: MIT
// LQR, designs, controllability, the library's policies, actuator limits and state-space models.
#include <complex>
#include <numbers>
#include <string>

#include "common.hpp"
#include "slosh/analysis/state_space.hpp"
#include "slosh/control/callable_policy.hpp"
#include "slosh/control/controllability.hpp"
#include "slosh/control/lqr.hpp"

namespace slosh::python {

std::optional<PhysicalAny::Variant> physical_of(const py::handle& obj) {
  if (py::isinstance<FixedInputs>(obj)) return obj.cast<FixedInputs>();
  if (py::isinstance<PdAttitude>(obj)) return obj.cast<PdAttitude>();
  if (py::isinstance<LqrPolicy>(obj)) return obj.cast<LqrPolicy>();
  return std::nullopt;
}

std::optional<TransformedAny::Variant> transformed_of(const py::handle& obj) {
  if (py::isinstance<MassSpringLyapunov>(obj)) return obj.cast<MassSpringLyapunov>();
  if (py::isinstance<PendulumLyapunov>(obj)) return obj.cast<PendulumLyapunov>();
  return std::nullopt;
}

py::object to_python(const PhysicalAny::Variant& p) {
  return std::visit([](const auto& q) { return py::cast(q); }, p);
}
py::object to_python(const TransformedAny::Variant& p) {
  return std::visit([](const auto& q) { return py::cast(q); }, p);
}

namespace {

template <class V>
ExactInversion<V, TransformedAny> make_actuated(const py::object& vehicle,
                                                const TransformedAny& law,
                                                const ActuatorLimits& limits, OnLimit on_limit) {
  return ExactInversion<V, TransformedAny>(vehicle.cast<const V&>(), law, limits, on_limit);
}

PyActuated::Variant actuated_variant(const py::object& vehicle, const TransformedAny& law,
                                     const ActuatorLimits& limits, OnLimit on_limit) {
  if (py::isinstance<MassSpringV>(vehicle))
    return make_actuated<MassSpringV>(vehicle, law, limits, on_limit);
  if (py::isinstance<PendulumV>(vehicle))
    return make_actuated<PendulumV>(vehicle, law, limits, on_limit);
  throw py::type_error("ExactInversion: vehicle must be a MassSpringVehicle or a PendulumVehicle");
}

TransformedAny law_of(const py::handle& obj) {
  if (auto t = transformed_of(obj)) return TransformedAny(*t);
  throw py::type_error("ExactInversion: law must be a MassSpringLyapunov or a PendulumLyapunov");
}

/// Binds policy(t, x) and report(t, x) on a policy class.
template <class Cls>
void callable_policy(Cls& cls) {
  using P = typename Cls::type;
  cls.def(
         "__call__",
         [](const P& p, double t, const Vec<"x">& x) -> Inputs<double> { return p(t, x.value); },
         py::arg("t"), py::arg("x"), "The inputs (delta [rad], M [N m]) at time t [s], state x.")
      .def(
          "report",
          [](const P& p, double t, const Vec<"x">& x) { return sample_policy(p, t, x.value); },
          py::arg("t"), py::arg("x"), "The PolicySample at (t, x): requested, command, flags.")
      .def_property_readonly("extra_names", [](const P& p) { return policy_extra_names(p); });
}

}  // namespace

PyLimited::PyLimited(py::object policy, ActuatorLimits limits)
    : policy_(std::move(policy)), limits_(limits) {
  validate(limits_);
  if (auto p = physical_of(policy_)) {
    builtin_.emplace(PhysicalAny(*p), limits_);
    return;
  }
  const bool slosh_object = is_slosh_object(policy_);
  if (slosh_object || PyCallable_Check(policy_.ptr()) == 0) {
    throw py::type_error(
        "Limited: policy must be a FixedInputs, PdAttitude, LqrPolicy or a Python callable "
        "policy(t, x) -> (delta, M); got " +
        std::string(py::str(py::type::handle_of(policy_).attr("__name__"))) +
        (!slosh_object                        ? ""
         : py::isinstance<PyLimited>(policy_) ? " (already limited)"
                                              : " (a slosh object: Limited wraps the three; "
                                                "ExactInversion takes limits itself, "
                                                "ActuatorErrors goes around a Limited, a PID "
                                                "has its delta_max)"));
  }
}

std::optional<PyPolicyFunction> callable_policy_of(const py::handle& policy) {
  if (py::isinstance<PyLimited>(policy)) {
    const PyLimited& l = policy.cast<const PyLimited&>();
    if (l.builtin() != nullptr) return std::nullopt;
    return l.callable();
  }
  if (py::isinstance<PyActuatorErrors>(policy)) {
    const PyActuatorErrors& e = policy.cast<const PyActuatorErrors&>();
    std::optional<PyPolicyFunction> inner = callable_policy_of(e.policy);
    if (!inner) return std::nullopt;    // a built-in policy inside: builtin_policy()
    inner->errors.push_back(e.errors);  // after the inner ActuatorErrors' own
    return inner;
  }
  if (physical_of(policy) || py::isinstance<PyActuated>(policy)) return std::nullopt;
  if (transformed_of(policy)) {
    throw py::type_error(
        "policy: a transformed-input law (MassSpringLyapunov, PendulumLyapunov) is not a policy "
        "of the physical plant: fly it through ExactInversion(vehicle, law, limits), or on the "
        "ideal plant with simulate_commanded_acceleration()");
  }
  // not a callable, or a slosh object that is no policy of the vehicle (a PidAttitude, an
  // OnDepletingVehicle: the caller's TypeError lists what it flies)
  if (PyCallable_Check(policy.ptr()) == 0 || is_slosh_object(policy)) return std::nullopt;
  return PyPolicyFunction{PyHandle(policy.ptr()), std::nullopt, {}};
}

PyActuated::PyActuated(py::object vehicle, TransformedAny law, ActuatorLimits limits,
                       OnLimit on_limit)
    : vehicle_(std::move(vehicle)),
      p_(actuated_variant(vehicle_, std::move(law), limits, on_limit)) {}

const TransformedAny& PyActuated::law() const {
  return std::visit([](const auto& a) -> const TransformedAny& { return a.transformed_policy(); },
                    p_);
}
const ActuatorLimits& PyActuated::limits() const {
  return std::visit([](const auto& a) -> const ActuatorLimits& { return a.limits(); }, p_);
}

template <class V>
std::optional<AnyPolicy<V>> builtin_policy(const py::handle& obj) {
  using Var = typename AnyPolicy<V>::Variant;
  if (auto p = physical_of(obj)) {
    return std::visit([](const auto& q) { return AnyPolicy<V>(Var(q)); }, *p);
  }
  if (py::isinstance<PyLimited>(obj)) {
    if (const LimitedAny* l = obj.cast<const PyLimited&>().builtin()) return AnyPolicy<V>(Var(*l));
    return std::nullopt;  // a callable behind limits: callable_policy_of()
  }
  if (py::isinstance<PyActuated>(obj)) {
    const PyActuated& a = obj.cast<const PyActuated&>();
    if (const auto* q = std::get_if<ExactInversion<V, TransformedAny>>(&a.variant()))
      return AnyPolicy<V>(Var(*q));
    throw std::invalid_argument(
        "ExactInversion.vehicle: this ExactInversion was built for the other kind of vehicle "
        "(mass-spring or pendulum) than the one simulated: build it from the vehicle it flies");
  }
  if (py::isinstance<PyActuatorErrors>(obj)) {
    const PyActuatorErrors& e = obj.cast<const PyActuatorErrors&>();
    std::optional<AnyPolicy<V>> inner = builtin_policy<V>(e.policy);
    if (!inner) return std::nullopt;  // a callable inside: callable_policy_of()
    return AnyPolicy<V>(Var(ActuatorErrors<ErrorsInner<V>>(
        ErrorsInner<V>(std::make_shared<const AnyPolicy<V>>(std::move(*inner))), e.errors)));
  }
  return std::nullopt;
}
template std::optional<AnyPolicy<MassSpringV>> builtin_policy<MassSpringV>(const py::handle&);
template std::optional<AnyPolicy<PendulumV>> builtin_policy<PendulumV>(const py::handle&);

void bind_control(py::module_& m) {
  // --- LQR ------------------------------------------------------------------------------------
  py::class_<LqrResult>(m, "LqrResult", "Result of lqr().")
      .def_readonly("K", &LqrResult::K, "gain K = R^-1 B^T S (inputs x states): u = -K x")
      .def_readonly("S", &LqrResult::S, "stabilizing CARE solution")
      .def_readonly("closed_loop_poles", &LqrResult::closed_loop_poles,
                    "eigenvalues of A - B K, ascending real part")
      .def_readonly("residual", &LqrResult::residual, "Frobenius norm of the CARE residual")
      .def_readonly("relative_residual", &LqrResult::relative_residual);
  m.def(
      "lqr",
      [](const Mat<"A">& A, const Mat<"B">& B, const Mat<"Q">& Q, const Mat<"R">& R) {
        return lqr(A.value, B.value, Q.value, R.value);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
      "Infinite-horizon continuous LQR of dx/dt = A x + B u, cost int x'Qx + u'Ru dt. Raises "
      "ValidationError for bad shapes or weights, (A, B) not stabilizable, (A, Q) not "
      "detectable.");

  py::class_<LinearModel>(m, "LinearModel",
                          "x_dot ~= A (x - x0) + B (u - u0) + f0 over the chosen states/inputs.")
      .def_readonly("A", &LinearModel::A)
      .def_readonly("B", &LinearModel::B)
      .def_readonly("f0", &LinearModel::f0)
      .def_readonly("states", &LinearModel::states, "state indices")
      .def_readonly("inputs", &LinearModel::inputs, "InputChannel list");

  py::class_<ModeControllability>(m, "ModeControllability", "Controllability of one eigenvalue.")
      .def_readonly("eigenvalue", &ModeControllability::eigenvalue)
      .def_readonly("pbh_sigma_min", &ModeControllability::pbh_sigma_min)
      .def_readonly("normalized_sigma_min", &ModeControllability::normalized_sigma_min)
      .def_readonly("weak", &ModeControllability::weak)
      .def_readonly("uncontrollable", &ModeControllability::uncontrollable)
      .def_readonly("left_eigenvector", &ModeControllability::left_eigenvector);
  py::class_<ControllabilityReport>(m, "ControllabilityReport",
                                    "Kalman rank and scaled PBH test per mode of (A, B).")
      .def_readonly("states", &ControllabilityReport::states)
      .def_readonly("inputs", &ControllabilityReport::inputs)
      .def_readonly("kalman_rank", &ControllabilityReport::kalman_rank)
      .def_readonly("kalman_singular_values", &ControllabilityReport::kalman_singular_values)
      .def_readonly("modes", &ControllabilityReport::modes)
      .def_readonly("weakest_eigenvalue", &ControllabilityReport::weakest_eigenvalue)
      .def_readonly("weakest_normalized_sigma_min",
                    &ControllabilityReport::weakest_normalized_sigma_min)
      .def_readonly("any_weak", &ControllabilityReport::any_weak)
      .def_readonly("any_uncontrollable", &ControllabilityReport::any_uncontrollable)
      .def("__str__", [](const ControllabilityReport& r) { return to_string(r); });
  m.def(
      "controllability",
      [](const Mat<"A">& A, const Mat<"B">& B, const Vec<"state_scale">& state_scale,
         const Vec<"input_scale">& input_scale) {
        ControllabilityOptions o;
        o.state_scale = state_scale.value;
        o.input_scale = input_scale.value;
        return controllability(A.value, B.value, o);
      },
      py::arg("A"), py::arg("B"), py::arg("state_scale") = Eigen::VectorXd(),
      py::arg("input_scale") = Eigen::VectorXd(),
      "Controllability diagnostics of (A, B), states and inputs scaled by the given "
      "characteristic magnitudes (empty: ones).");

  py::class_<LqrDesign>(m, "LqrDesign", "An LQR design at one operating point (design_lqr()).")
      .def_readonly("model", &LqrDesign::model, "LinearModel")
      .def_readonly("lqr", &LqrDesign::lqr, "LqrResult")
      .def_readonly("controllability", &LqrDesign::controllability, "ControllabilityReport")
      .def_readonly("x_ref", &LqrDesign::x_ref, "the operating point (full state)")
      .def_readonly("u_ref", &LqrDesign::u_ref, "reference inputs");

  // --- Policies -------------------------------------------------------------------------------
  auto fixed = py::class_<FixedInputs>(m, "FixedInputs", "Constant inputs (the policy 'none').");
  fixed
      .def(py::init([](double delta, double M) {
             require_gimbal_angle("FixedInputs.delta", delta);  // |delta| <= pi/2 (issue #26)
             require_finite("FixedInputs.M", M);
             return FixedInputs{delta, M};
           }),
           py::arg("delta") = 0.0, py::arg("M") = 0.0)
      .def_readwrite("delta", &FixedInputs::delta, "gimbal angle [rad]")
      .def_readwrite("M", &FixedInputs::M, "pitching moment [N m]")
      .def("__repr__", [](const FixedInputs& f) {
        return "FixedInputs(delta=" + fmt(f.delta) + ", M=" + fmt(f.M) + ")";
      });
  callable_policy(fixed);

  auto pd = py::class_<PdAttitude>(
      m, "PdAttitude",
      "The TVC baseline: delta = clamp(-(kp (theta - theta_ref) + kd theta_dot), +-delta_max), "
      "M = 0; kp [rad/rad], kd [rad/(rad/s)]. PdAttitude.tuned(vehicle, x, omega, zeta) picks "
      "the gains for a rigid pitch loop of bandwidth omega [rad/s] and damping zeta.");
  pd.def(py::init<double, double, double, double>(), py::arg("kp"), py::arg("kd"),
         py::arg("delta_max") = std::numbers::pi / 2, py::arg("theta_ref") = 0.0)
      .def_property_readonly("kp", &PdAttitude::kp)
      .def_property_readonly("kd", &PdAttitude::kd)
      .def_property_readonly("delta_max", &PdAttitude::delta_max, "[rad]")
      .def_property_readonly("theta_ref", &PdAttitude::theta_ref, "[rad]")
      .def("__repr__", [](const PdAttitude& p) {
        return "PdAttitude(kp=" + fmt(p.kp()) + ", kd=" + fmt(p.kd()) +
               ", delta_max=" + fmt(p.delta_max()) + ", theta_ref=" + fmt(p.theta_ref()) + ")";
      });
  callable_policy(pd);

  auto lqrp = py::class_<LqrPolicy>(
      m, "LqrPolicy",
      "LQR state feedback u = u_ref - K (x_S - x_ref,S) of a design; with several designs and "
      "increasing axial speeds, K is interpolated in v_x (gain schedule).");
  lqrp.def(py::init<const LqrDesign&>(), py::arg("design"))
      .def(py::init<const std::vector<LqrDesign>&, std::vector<double>>(), py::arg("designs"),
           py::arg("speeds"))
      .def_property_readonly("gains", &LqrPolicy::gains);
  callable_policy(lqrp);

  py::class_<ActuatorLimits>(m, "ActuatorLimits", "Limits of the actuators.")
      .def(py::init([](double delta_max, double moment_max) {
             return ActuatorLimits{delta_max, moment_max};
           }),
           py::arg("delta_max") = std::numbers::pi / 2,
           py::arg("moment_max") = std::numeric_limits<double>::infinity())
      .def_readwrite("delta_max", &ActuatorLimits::delta_max, "|delta| bound [rad], (0, pi/2]")
      .def_readwrite("moment_max", &ActuatorLimits::moment_max, "|M| bound [N m], > 0 (inf: none)")
      .def("validate", [](const ActuatorLimits& l) { validate(l); })
      .def("__repr__", [](const ActuatorLimits& l) {
        return "ActuatorLimits(delta_max=" + fmt(l.delta_max) +
               ", moment_max=" + fmt(l.moment_max) + ")";
      });

  py::class_<PyLimited>(
      m, "Limited",
      "A policy with its gimbal angle clamped to +-limits.delta_max [rad] and its moment to "
      "+-limits.moment_max [N m] (C++ Limited<P>); reports the saturated samples. The policy is a "
      "FixedInputs, PdAttitude or LqrPolicy (run in C++, the GIL released, the automatic-"
      "differentiation Jacobian) or any Python callable policy(t, x) -> (delta, M) (clamped "
      "after each call; CVODE's difference-quotient Jacobian).")
      .def(py::init<py::object, ActuatorLimits>(), py::arg("policy"), py::arg("limits"))
      .def_property_readonly("policy", &PyLimited::policy,
                             "the wrapped policy, as given (a built-in one is copied when the "
                             "Limited is made: changing it afterwards does not change this one)")
      .def_property_readonly(
          "limits", [](const PyLimited& l) { return l.limits(); },
          "the limits (a copy: make a new Limited to change them)")
      .def(
          "__call__",
          [](const PyLimited& l, double t, const Vec<"x">& x) -> Inputs<double> {
            if (const LimitedAny* b = l.builtin()) return (*b)(t, x.value);
            return l.callable()(t, x.value);
          },
          py::arg("t"), py::arg("x"),
          "The clamped inputs (delta [rad], M [N m]) at time t [s], state x.")
      .def(
          "report",
          [](const PyLimited& l, double t, const Vec<"x">& x) {
            if (const LimitedAny* b = l.builtin()) return sample_policy(*b, t, x.value);
            return CallablePolicy<PyPolicyFunction>(l.callable()).report(t, x.value);
          },
          py::arg("t"), py::arg("x"), "The PolicySample at (t, x): requested, command, saturated.")
      .def_property_readonly("extra_names",
                             [](const PyLimited&) { return std::vector<std::string>{}; });

  py::enum_<OnLimit>(m, "OnLimit",
                     "What an ExactInversion policy does when a command cannot be met.")
      .value("SATURATE", OnLimit::kSaturate, "apply the nearest realizable input (default)")
      .value("THROW", OnLimit::kThrow, "raise ActuatorLimitError");

  py::enum_<MassSpringLaw>(m, "MassSpringLaw", "Which u2 the mass-spring Lyapunov law uses.")
      .value("CORRECTED", MassSpringLaw::kCorrected,
             "u2 = -(p1 v_x v_z + p2 theta + M2 theta_dot)/p3")
      .value("PRINTED", MassSpringLaw::kPrinted, "(3.43) as printed: destabilizing");

  py::class_<MassSpringLyapunovGains>(m, "MassSpringLyapunovGains",
                                      "Weights and gains of the mass-spring Lyapunov law "
                                      "(3.39)-(3.43); the defaults are Table 3.3.")
      .def(py::init([](double p1, double p2, double p3, double M1, double M2) {
             return MassSpringLyapunovGains{p1, p2, p3, M1, M2};
           }),
           py::arg("p1") = 8e-7, py::arg("p2") = 2500.0, py::arg("p3") = 500.0, py::arg("M1") = 1e4,
           py::arg("M2") = 1e4)
      .def_readwrite("p1", &MassSpringLyapunovGains::p1,
                     "weight of v_z^2/2 in V [1/(m/s)^2 in units of V]")
      .def_readwrite("p2", &MassSpringLyapunovGains::p2, "weight of theta^2/2 [1/rad^2]")
      .def_readwrite("p3", &MassSpringLyapunovGains::p3, "weight of theta_dot^2/2 [1/(rad/s)^2]")
      .def_readwrite("M1", &MassSpringLyapunovGains::M1, "gain of u1 = -M1 v_z [1/s]")
      .def_readwrite("M2", &MassSpringLyapunovGains::M2, "damping gain on theta_dot");

  py::class_<PendulumLyapunovGains>(m, "PendulumLyapunovGains",
                                    "Weights and gains of the pendulum Lyapunov law "
                                    "(4.34)-(4.38); the defaults are Table 4.2.")
      .def(py::init([](double q1, double q2, double q3, double T1, double T2) {
             return PendulumLyapunovGains{q1, q2, q3, T1, T2};
           }),
           py::arg("q1") = 1e-7, py::arg("q2") = 10.0, py::arg("q3") = 1e-2, py::arg("T1") = 1e3,
           py::arg("T2") = 1.0)
      .def_readwrite("q1", &PendulumLyapunovGains::q1)
      .def_readwrite("q2", &PendulumLyapunovGains::q2)
      .def_readwrite("q3", &PendulumLyapunovGains::q3)
      .def_readwrite("T1", &PendulumLyapunovGains::T1)
      .def_readwrite("T2", &PendulumLyapunovGains::T2);

  auto transformed_methods = [](auto& cls) {
    using P = typename std::decay_t<decltype(cls)>::type;
    cls.def(
           "__call__",
           [](const P& p, double t, const Vec<"x">& x) -> TransformedInputs<double> {
             return p(t, x.value);
           },
           py::arg("t"), py::arg("x"), "The transformed inputs (u1 [m/s^2], u2 [rad/s^2]).")
        .def("V", &P::V, py::arg("x"), "the Lyapunov function")
        .def("V_dot", &P::V_dot, py::arg("x"), py::arg("xdot"), "dV/dt along x_dot")
        .def("V_dot_guaranteed", &P::V_dot_guaranteed, py::arg("x"),
             "what the law guarantees in the transformed-input loop")
        .def_property_readonly("extra_names", &P::extra_names);
  };
  auto msl = py::class_<MassSpringLyapunov>(
      m, "MassSpringLyapunov",
      "Mass-spring Lyapunov law, a transformed-input policy (u1 = a_z, u2 = theta_ddot): fly it "
      "through ExactInversion(vehicle, law, limits) or simulate_commanded_acceleration().");
  msl.def(py::init<MassSpringLyapunovGains, MassSpringLaw>(),
          py::arg("gains") = thesis_mass_spring_gains(), py::arg("law") = MassSpringLaw::kCorrected)
      .def_property_readonly("gains", &MassSpringLyapunov::gains);
  transformed_methods(msl);

  auto pl = py::class_<PendulumLyapunov>(
      m, "PendulumLyapunov",
      "Pendulum Lyapunov law (4.37)-(4.38) with V corrected by theta_dot^2/2 (errata C2), for a "
      "PendulumVehicle with one pendulum hinged at the tank centre.");
  pl.def(py::init([](const PendulumV& v, const PendulumLyapunovGains& g) {
           return PendulumLyapunov(v, g);
         }),
         py::arg("vehicle"), py::arg("gains") = thesis_pendulum_gains())
      .def_property_readonly("k_ax", &PendulumLyapunov::k_ax)
      .def_property_readonly("k", &PendulumLyapunov::k)
      .def_property_readonly("eps_over_J", &PendulumLyapunov::eps_over_J);
  transformed_methods(pl);

  auto exact_inversion = py::class_<PyActuated>(
      m, "ExactInversion",
      "A Lyapunov law (MassSpringLyapunov or PendulumLyapunov) realized on `vehicle` by exact "
      "inversion of (u1, u2) into (delta, M) with actuator limits; extra columns u1, u2, "
      "sin_required, V, V_dot. Keeps the vehicle alive. Former name: Actuated (slosh.Actuated "
      "is this same class, deprecated, kept one minor version).");
  exact_inversion
      .def(py::init(
               [](const py::object& vehicle, const py::object& law, const ActuatorLimits& limits,
                  OnLimit on_limit) { return PyActuated(vehicle, law_of(law), limits, on_limit); }),
           py::arg("vehicle"), py::arg("law"), py::arg("limits") = ActuatorLimits{},
           py::arg("on_limit") = OnLimit::kSaturate)
      .def_property_readonly("vehicle", &PyActuated::vehicle)
      .def_property_readonly("law",
                             [](const PyActuated& a) { return to_python(a.law().variant()); })
      .def_property_readonly("limits", &PyActuated::limits)
      .def(
          "__call__",
          [](const PyActuated& a, double t, const Vec<"x">& x) {
            return std::visit([&](const auto& q) -> Inputs<double> { return q(t, x.value); },
                              a.variant());
          },
          py::arg("t"), py::arg("x"))
      .def(
          "report",
          [](const PyActuated& a, double t, const Vec<"x">& x) {
            return std::visit([&](const auto& q) { return q.report(t, x.value); }, a.variant());
          },
          py::arg("t"), py::arg("x"))
      .def_property_readonly("extra_names", [](const PyActuated& a) {
        return std::visit([](const auto& q) { return q.extra_names(); }, a.variant());
      });
  // Former name (deprecated, kept one minor version): slosh.Actuated is slosh.ExactInversion.
  m.attr("Actuated") = exact_inversion;
}

}  // namespace slosh::python
