// SPDX-License-Identifier: MIT
// slosh.MassSpringVehicle and slosh.PendulumVehicle (any number of modes): the classes, their
// equations of motion and energies, and the functions over a vehicle (linearize, design_lqr,
// state-space models, PdAttitude.tuned, the benchmark's C++ timing). The automatic
// differentiation behind them is in the compiled core (core_<kind>.cpp).
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"

namespace slosh::python {

namespace {

std::vector<Eigen::Index> all_states(Eigen::Index n) {
  std::vector<Eigen::Index> s(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) s[static_cast<std::size_t>(i)] = i;
  return s;
}

/// A state-space model of V under a Python policy object: a built-in policy (its gain by
/// automatic differentiation) or a Python callable (central differences).
template <class V>
StateSpace state_space(const V& v, const py::handle& policy, const Eigen::VectorXd& x0, double t0,
                       bool closed) {
  if (auto p = builtin_policy<V>(policy)) return with_policy(v, *p, x0, t0, closed);
  if (auto f = callable_policy_of(policy)) return with_policy(v, *f, x0, t0, closed);
  throw py::type_error("policy must be a slosh policy or a Python callable policy(t, x)");
}

/// Binds the vehicle class `name` for V, whose parameters are `Params`; `eta_unit` is the unit
/// of its slosh coordinates ("m" or "rad").
template <class V, class Params>
void bind_vehicle(py::module_& m, const char* name, const char* doc, const char* eta_unit) {
  using Mode = typename V::Parameters;
  const std::string eta = eta_unit;
  const std::string derivative_doc =
      "x_dot = f(x, u): state [v_x, v_z, theta, theta_dot, eta.., eta_dot..] (m/s, rad, rad/s, " +
      eta + ", " + eta + "/s), u = Inputs(delta [rad], M [N m]) or a tuple (delta, M).";
  py::class_<V>(m, name, doc)
      .def(py::init([](const Params& p) { return make_vehicle(p); }), py::arg("parameters"),
           "Builds and validates the vehicle (ValidationError names the offending field).")
      .def_property_readonly("mode_count", &V::mode_count, "number of slosh modes N")
      .def_property_readonly("state_size", &V::state_size, "4 + 2N")
      .def_property_readonly("state_names", &V::state_names,
                             "v_x, v_z, theta, theta_dot, eta_1..eta_N, eta_1_dot..eta_N_dot")
      .def_property_readonly(
          "body", [](const V& v) { return v.body(); },
          "the dry vehicle (a copy: vehicles are immutable; change the parameters and build a new "
          "one)")
      .def_property_readonly(
          "fixed", [](const V& v) { return v.fixed(); }, "the fixed fuel (a copy)")
      .def_property_readonly(
          "modes",
          [](const V& v) {
            std::vector<Mode> out;
            for (Eigen::Index n = 0; n < v.mode_count(); ++n) out.push_back(v.mode(n));
            return out;
          },
          "the slosh elements (copies)")
      .def_property_readonly(
          "parameters",
          [](const V& v) {
            std::vector<Mode> modes;
            for (Eigen::Index n = 0; n < v.mode_count(); ++n) modes.push_back(v.mode(n));
            return Params{v.body(), v.fixed(), modes};
          },
          "the parameters it was built from (a copy)")
      .def_property_readonly("fuel_mass", &V::fuel_mass, "m0 + sum m_n [kg]")
      .def_property_readonly("total_mass", &V::total_mass, "[kg]")
      .def_property_readonly("nominal_axial_acceleration", &V::nominal_axial_acceleration,
                             "F / (m + m_f) [m/s^2]")
      .def_property_readonly("fuel_first_moment_at_rest", &V::fuel_first_moment_at_rest,
                             "m0 L0 + sum m_n x_n(0) [kg m] (errata E1)")
      .def(
          "zero_state", [](const V& v) -> Eigen::VectorXd { return v.zero_state(); },
          "A zero state of the right size.")
      .def(
          "check_state",
          [](const V& v, const Vec<"x">& x, const std::string& what) {
            v.check_state(x.value, what);
          },
          py::arg("x"), py::arg("name") = "state",
          "Raises ValidationError unless x has 4 + 2N finite entries.")
      .def(
          "derivative",
          [](const V& v, const Vec<"x">& x, const Inputs<double>& u) -> Eigen::VectorXd {
            return v.derivative(x.value, u);
          },
          py::arg("x"), py::arg("u") = Inputs<double>{}, derivative_doc.c_str())
      .def(
          "mass_matrix",
          [](const V& v, const Vec<"x">& x) -> Eigen::MatrixXd { return v.mass_matrix(x.value); },
          py::arg("x"), "M(eta) over nu = [v_x, v_z, theta_dot, eta_dot], T = nu^T M nu / 2")
      .def(
          "kinetic_energy", [](const V& v, const Vec<"x">& x) { return v.kinetic_energy(x.value); },
          py::arg("x"), "T [J]")
      .def(
          "potential_energy",
          [](const V& v, const Vec<"x">& x) { return v.potential_energy(x.value); }, py::arg("x"),
          "U of the slosh springs [J] (0 for pendulums)")
      .def(
          "energy", [](const V& v, const Vec<"x">& x) { return v.energy(x.value); }, py::arg("x"),
          "T + U [J]")
      .def(
          "power",
          [](const V& v, const Vec<"x">& x, const Inputs<double>& u) {
            return v.power(x.value, u);
          },
          py::arg("x"), py::arg("u") = Inputs<double>{}, "dE/dt under inputs u [W]")
      .def(
          "dissipation_power",
          [](const V& v, const Vec<"x">& x) { return v.dissipation_power(x.value); }, py::arg("x"),
          "power removed by the slosh dampers [W]")
      .def(
          "momentum",
          [](const V& v, const Vec<"x">& x) {
            const auto p = v.momentum(x.value);
            py::dict d;
            d["body"] = Eigen::Vector2d(p.body);
            d["inertial"] = Eigen::Vector2d(p.inertial);
            d["angular_about_com"] = p.angular_about_com;
            return d;
          },
          py::arg("x"),
          "dict: linear momentum in body and inertial axes [kg m/s], angular momentum about the "
          "mass centre [kg m^2/s]")
      .def(
          "fuel_mass_centre",
          [](const V& v, const Vec<"x">& x) -> Eigen::Vector2d {
            return v.fuel_mass_centre(x.value);
          },
          py::arg("x"), "fuel mass centre in body axes from the tank centre [m]")
      .def(
          "reduced_rigid_dynamics",
          [](const V& v, const Vec<"x">& x) {
            const auto r = v.reduced_rigid_dynamics(x.value);
            return py::make_tuple(Eigen::Matrix3d(r.S), Eigen::Vector3d(r.c));
          },
          py::arg("x"),
          "(S, c): S [v_x_dot, v_z_dot, theta_ddot] = tau(delta, M) + c, slosh eliminated")
      .def("__repr__", [name](const V& v) {
        return std::string(name) + "(" + std::to_string(v.mode_count()) + " modes)";
      });

  m.def(
      "make_vehicle", [](const Params& p) { return make_vehicle(p); }, py::arg("parameters"),
      "The vehicle of a MassSpringParameters or PendulumParameters (any number of modes).");

  m.def(
      "linearize",
      [](const V& v, const Vec<"x0">& x0, const Inputs<double>& u0,
         std::optional<std::vector<Eigen::Index>> states,
         std::optional<std::vector<InputChannel>> inputs) {
        const std::vector<InputChannel> both{InputChannel::kDelta, InputChannel::kMoment};
        return linearize_vehicle(v, x0.value, u0, states ? *states : all_states(v.state_size()),
                                 inputs ? *inputs : both);
      },
      py::arg("vehicle"), py::arg("x0"), py::arg("u0") = Inputs<double>{},
      py::arg("states") = py::none(), py::arg("inputs") = py::none(),
      "Linearization by automatic differentiation at (x0, u0) over state indices `states` "
      "(default all) and `inputs` (default [DELTA, MOMENT]); other states held at x0.");

  m.def(
      "design_lqr",
      [](const V& v, const Vec<"x_ref">& x_ref, const Inputs<double>& u_ref,
         const std::vector<Eigen::Index>& states, const std::vector<InputChannel>& inputs,
         const Mat<"Q">& Q, const Mat<"R">& R) {
        return design_lqr_vehicle(v, x_ref.value, u_ref, states, inputs, Q.value, R.value);
      },
      py::arg("vehicle"), py::arg("x_ref"), py::arg("u_ref"), py::arg("states"), py::arg("inputs"),
      py::arg("Q"), py::arg("R"),
      "Linearizes at (x_ref, u_ref) over `states` and `inputs`, reports controllability and "
      "solves the LQR with weights Q and R: an LqrDesign.");

  m.def(
      "open_loop_state_space",
      [](const V& v, const Vec<"x0">& x0, const Inputs<double>& u0) {
        return open_loop(v, x0.value, u0);
      },
      py::arg("vehicle"), py::arg("x0"), py::arg("u0") = Inputs<double>{},
      "The vehicle alone at (x0, u0): outputs = states (C = I, D = 0).");
  m.def(
      "closed_loop_state_space",
      [](const V& v, const py::object& policy, const Vec<"x0">& x0, double t0) {
        return state_space(v, policy, x0.value, t0, true);
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0,
      "The closed loop at (t0, x0) with an additive input at the actuator: A = A_p + B_p K, "
      "outputs = states then (delta, M).");
  m.def(
      "loop_at_actuator_state_space",
      [](const V& v, const py::object& policy, const Vec<"x0">& x0, double t0) {
        return state_space(v, policy, x0.value, t0, false);
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0,
      "The loop broken at the actuator input: A = A_p, B = B_p, C = K = d policy/dx, D = 0.");

  auto pd = py::reinterpret_borrow<py::class_<PdAttitude>>(m.attr("PdAttitude"));
  pd.def_static(
      "tuned",
      [](const V& v, const Vec<"x">& x, double omega, double zeta, double delta_max,
         double theta_ref) { return pd_tuned(v, x.value, omega, zeta, delta_max, theta_ref); },
      py::arg("vehicle"), py::arg("x"), py::arg("omega"), py::arg("zeta"),
      py::arg("delta_max") = std::numbers::pi / 2, py::arg("theta_ref") = 0.0,
      "Gains kp = omega^2/b, kd = 2 zeta omega/b from b = d theta_ddot/d delta at x "
      "(slosh eliminated): a rigid pitch loop of bandwidth omega [rad/s], damping zeta.");

  // The C++ side of the benchmark and of the GIL test: the same run as slosh.simulate() (the
  // same instantiation of slosh::simulate, the same options), timed in C++.
  m.def(
      "_time_cpp_run",
      [](const V& v, const py::object& policy, const Vec<"x0">& x0,
         const SimulationOptions& options, int repeats, bool release_gil) {
        auto p = builtin_policy<V>(policy);
        if (!p) throw py::type_error("_time_cpp_run: needs a built-in policy");
        return time_builtin(v, *p, x0.value, options, repeats, release_gil);
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("options"),
      py::arg("repeats") = 1, py::arg("release_gil") = true,
      "Private (benchmark, tests): (start, end) times [s] on the C++ steady clock of `repeats` "
      "C++ runs of simulate(), with the GIL released (or held: release_gil=False).");
}

/// The FrozenFuel overloads of the state-space functions: the built-in policy of the vehicle
/// (or an OnFrozenFuel of it).
StateSpace rigid_state_space(const PyFrozenFuel& rigid, const py::handle& policy,
                             const Eigen::VectorXd& x0, double t0, bool closed) {
  const py::handle inner = py::isinstance<PyOnFrozenFuel>(policy)
                               ? py::handle(policy.cast<const PyOnFrozenFuel&>().policy)
                               : policy;
  return std::visit(
      [&](const auto& plant) {
        using V = std::decay_t<decltype(plant.vehicle())>;
        const std::optional<AnyPolicy<V>> p = builtin_policy<V>(inner);
        if (!p)
          throw py::type_error(
              "a FrozenFuel's loop needs a built-in policy of its vehicle (or "
              "OnFrozenFuel of one)");
        return with_policy_rigid(plant, *p, x0, t0, closed);
      },
      rigid.variant());
}

void bind_frozen_fuel(py::module_& m) {
  py::class_<PyFrozenFuel>(
      m, "FrozenFuel",
      "The vehicle with its fuel frozen: every slosh element held at rest, its mass moving "
      "rigidly with the tank (C++ FrozenFuel<V>). State [v_x, v_z, theta, theta_dot] (m/s, "
      "rad, rad/s); the same vehicle with and without slosh, e.g. for margins. Keeps the vehicle "
      "alive.")
      .def(py::init<py::object>(), py::arg("vehicle"))
      .def_property_readonly("vehicle", &PyFrozenFuel::vehicle)
      .def_property_readonly("state_size", [](const PyFrozenFuel&) { return 4; })
      .def_property_readonly("state_names",
                             [](const PyFrozenFuel& r) {
                               return std::visit([](const auto& p) { return p.state_names(); },
                                                 r.variant());
                             })
      .def(
          "derivative",
          [](const PyFrozenFuel& r, const Vec<"x">& x, const Inputs<double>& u) {
            return std::visit(
                [&](const auto& p) -> Eigen::VectorXd {
                  p.check_state(x.value, "x");
                  return p.derivative(x.value, u);
                },
                r.variant());
          },
          py::arg("x"), py::arg("u") = Inputs<double>{},
          "x_dot of the four rigid states at inputs u = (delta [rad], M [N m])");
  py::class_<PyOnFrozenFuel>(
      m, "OnFrozenFuel",
      "A built-in policy of the vehicle flown on its FrozenFuel: it sees the rigid state with "
      "every slosh coordinate 0 (C++ OnFrozenFuel<V, P>).")
      .def(py::init([](py::object plant, py::object policy) {
             if (!py::isinstance<PyFrozenFuel>(plant))
               throw py::type_error("OnFrozenFuel: plant must be a FrozenFuel");
             return PyOnFrozenFuel{std::move(plant), std::move(policy)};
           }),
           py::arg("plant"), py::arg("policy"))
      .def_readonly("plant", &PyOnFrozenFuel::plant)
      .def_readonly("policy", &PyOnFrozenFuel::policy);
  m.def(
      "open_loop_state_space",
      [](const PyFrozenFuel& r, const Vec<"x0">& x0, const Inputs<double>& u0) {
        return std::visit([&](const auto& p) { return open_loop_rigid(p, x0.value, u0); },
                          r.variant());
      },
      py::arg("vehicle"), py::arg("x0"), py::arg("u0") = Inputs<double>{},
      "The frozen-fuel vehicle alone at (x0, u0), x0 its four rigid states.");
  m.def(
      "closed_loop_state_space",
      [](const PyFrozenFuel& r, const py::object& policy, const Vec<"x0">& x0, double t0) {
        return rigid_state_space(r, policy, x0.value, t0, true);
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0);
  m.def(
      "loop_at_actuator_state_space",
      [](const PyFrozenFuel& r, const py::object& policy, const Vec<"x0">& x0, double t0) {
        return rigid_state_space(r, policy, x0.value, t0, false);
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0);
}

}  // namespace

PyFrozenFuel::PyFrozenFuel(py::object vehicle)
    : vehicle_(std::move(vehicle)), p_([&]() -> Variant {
        if (py::isinstance<MassSpringV>(vehicle_))
          return FrozenFuel<MassSpringV>(vehicle_.cast<const MassSpringV&>());
        if (py::isinstance<PendulumV>(vehicle_))
          return FrozenFuel<PendulumV>(vehicle_.cast<const PendulumV&>());
        throw py::type_error(
            "FrozenFuel: vehicle must be a MassSpringVehicle or a PendulumVehicle");
      }()) {}

void bind_vehicles(py::module_& m) {
  bind_vehicle<MassSpringV, MassSpringParameters>(
      m, "MassSpringVehicle",
      "A rigid vehicle with fixed fuel and N mass-spring slosh modes (any N), pitch plane. State "
      "[v_x, v_z, theta, theta_dot, s_1..s_N, s_1_dot..s_N_dot] (m/s, rad, rad/s, m, m/s).",
      "m");
  bind_vehicle<PendulumV, PendulumParameters>(
      m, "PendulumVehicle",
      "A rigid vehicle with optional fixed fuel and N pendulum slosh modes (any N), pitch plane. "
      "State [v_x, v_z, theta, theta_dot, psi_1..psi_N, psi_1_dot..psi_N_dot] (m/s, rad, "
      "rad/s).",
      "rad");
  bind_frozen_fuel(m);
}

}  // namespace slosh::python
