// SPDX-License-Identifier: MIT
// Parameters of both models (readable and writable fields, SI units), presets, inputs.
#include <sstream>
#include <string>

#include "common.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/models/presets.hpp"

namespace slosh::python {

namespace {}  // namespace

void bind_models(py::module_& m) {
  py::class_<RigidBody>(m, "RigidBody",
                        "The dry vehicle (thesis Table 3.1 notation). Body axes: x along the "
                        "vehicle axis, z transverse, origin at the tank centre; the vehicle mass "
                        "centre is at x = -h1 and the gimbaled thruster at x = -(h1 + h2).")
      .def(py::init([](double mass, double I, double F, double h1, double h2) {
             return RigidBody{mass, I, F, h1, h2};
           }),
           py::arg("m") = 0.0, py::arg("I") = 0.0, py::arg("F") = 0.0, py::arg("h1") = 0.0,
           py::arg("h2") = 0.0)
      .def_readwrite("m", &RigidBody::m, "dry vehicle mass [kg], > 0")
      .def_readwrite("I", &RigidBody::I,
                     "pitch moment of inertia about the vehicle's own mass centre [kg m^2], > 0")
      .def_readwrite("F", &RigidBody::F, "thrust magnitude [N], >= 0 (constant over the burn)")
      .def_readwrite("h1", &RigidBody::h1,
                     "tank centre to vehicle mass centre [m]: mass centre at x = -h1")
      .def_readwrite("h2", &RigidBody::h2,
                     "vehicle mass centre to thruster [m]: thruster at x = -(h1 + h2)")
      .def(
          "validate", [](const RigidBody& p) { validate(p); },
          "Raises ValidationError naming the field, its value and the rule it breaks.")
      .def("__repr__", [](const RigidBody& p) {
        return "RigidBody(m=" + fmt(p.m) + ", I=" + fmt(p.I) + ", F=" + fmt(p.F) +
               ", h1=" + fmt(p.h1) + ", h2=" + fmt(p.h2) + ")";
      });

  py::class_<FixedMass>(m, "FixedMass", "Fuel that does not slosh: a rigid mass on the axis.")
      .def(py::init([](double m0, double I0, double L0) {
             return FixedMass{m0, I0, L0};
           }),
           py::arg("m0") = 0.0, py::arg("I0") = 0.0, py::arg("L0") = 0.0)
      .def_readwrite("m0", &FixedMass::m0,
                     "fixed fuel mass [kg], > 0 for mass-spring models, >= 0 for pendulum models")
      .def_readwrite("I0", &FixedMass::I0, "its pitch inertia about its own centre [kg m^2], >= 0")
      .def_readwrite("L0", &FixedMass::L0, "its axial position from the tank centre [m]")
      .def("__repr__", [](const FixedMass& p) {
        return "FixedMass(m0=" + fmt(p.m0) + ", I0=" + fmt(p.I0) + ", L0=" + fmt(p.L0) + ")";
      });

  py::class_<MassSpringMode>(m, "MassSpringMode",
                             "One mass-spring slosh mode: a point mass m at axial position L "
                             "moving transversely by s, held by a spring k and a damper c.")
      .def(py::init([](double mass, double k, double c, double L, double I, double c_amplitude) {
             return MassSpringMode{mass, k, c, L, I, c_amplitude};
           }),
           py::arg("m") = 0.0, py::arg("k") = 0.0, py::arg("c") = 0.0, py::arg("L") = 0.0,
           py::arg("I") = 0.0, py::arg("c_amplitude") = 0.0)
      .def_readwrite("c_amplitude", &MassSpringMode::c_amplitude,
                     "amplitude-dependent damping [N s/m^1.5], >= 0: damper c + c_amplitude "
                     "sqrt(A)")
      .def_readwrite("m", &MassSpringMode::m, "modal mass [kg], > 0")
      .def_readwrite("k", &MassSpringMode::k, "spring stiffness [N/m], > 0")
      .def_readwrite("c", &MassSpringMode::c, "damping coefficient [N s/m], >= 0")
      .def_readwrite("L", &MassSpringMode::L, "axial position of the mode from the tank centre [m]")
      .def_readwrite("I", &MassSpringMode::I,
                     "pitch inertia of the modal mass [kg m^2], >= 0 (0: point mass)")
      .def("__repr__", [](const MassSpringMode& p) {
        return "MassSpringMode(m=" + fmt(p.m) + ", k=" + fmt(p.k) + ", c=" + fmt(p.c) +
               ", L=" + fmt(p.L) + ", I=" + fmt(p.I) + ")";
      });

  py::class_<PendulumMode>(m, "PendulumMode",
                           "One pendulum slosh mode: a pendulum of mass m and length a hinged on "
                           "the axis at x = b; its bob sits at (b - a cos psi, a sin psi).")
      .def(py::init([](double mass, double I, double a, double b, double epsilon,
                       double epsilon_amplitude, double amplitude_omega) {
             return PendulumMode{mass, I, a, b, epsilon, epsilon_amplitude, amplitude_omega};
           }),
           py::arg("m") = 0.0, py::arg("I") = 0.0, py::arg("a") = 0.0, py::arg("b") = 0.0,
           py::arg("epsilon") = 0.0, py::arg("epsilon_amplitude") = 0.0,
           py::arg("amplitude_omega") = 0.0)
      .def_readwrite("epsilon_amplitude", &PendulumMode::epsilon_amplitude,
                     "amplitude-dependent hinge damping [N m s/rad^1.5], >= 0")
      .def_readwrite("amplitude_omega", &PendulumMode::amplitude_omega,
                     "frequency forming the swing's amplitude [rad/s]")
      .def_readwrite("m", &PendulumMode::m, "pendulum (bob) mass [kg], > 0")
      .def_readwrite("I", &PendulumMode::I,
                     "inertia of the bob about its own centre [kg m^2], >= 0")
      .def_readwrite("a", &PendulumMode::a, "pendulum length, hinge to bob [m], > 0")
      .def_readwrite("b", &PendulumMode::b, "hinge position on the axis from the tank centre [m]")
      .def_readwrite("epsilon", &PendulumMode::epsilon, "hinge damping [N m s/rad], >= 0")
      .def("__repr__", [](const PendulumMode& p) {
        return "PendulumMode(m=" + fmt(p.m) + ", I=" + fmt(p.I) + ", a=" + fmt(p.a) +
               ", b=" + fmt(p.b) + ", epsilon=" + fmt(p.epsilon) + ")";
      });

  bind_list<std::vector<MassSpringMode>>(
      m, "MassSpringModeList",
      "A list of MassSpringMode whose items are references: params.modes[0].k = 2.0 changes "
      "the parameters. Built from any list or tuple of modes.");
  bind_list<std::vector<PendulumMode>>(
      m, "PendulumModeList",
      "A list of PendulumMode whose items are references (see MassSpringModeList).");

  py::class_<MassSpringParameters>(m, "MassSpringParameters",
                                   "Body, fixed fuel and mass-spring modes of a vehicle.")
      .def(py::init([](const RigidBody& body, const FixedMass& fixed,
                       const std::vector<MassSpringMode>& modes) {
             return MassSpringParameters{body, fixed, modes};
           }),
           py::arg("body") = RigidBody{}, py::arg("fixed") = FixedMass{},
           py::arg("modes") = std::vector<MassSpringMode>{})
      .def_readwrite("body", &MassSpringParameters::body, "the dry vehicle (RigidBody)")
      .def_readwrite("fixed", &MassSpringParameters::fixed, "the fixed fuel (FixedMass, m0 > 0)")
      .def_readwrite("modes", &MassSpringParameters::modes, "the slosh modes (MassSpringModeList)")
      .def("__repr__", [](const MassSpringParameters& p) {
        return "MassSpringParameters(" + std::to_string(p.modes.size()) + " modes)";
      });

  py::class_<PendulumParameters>(m, "PendulumParameters",
                                 "Body, fixed fuel and pendulums of a vehicle.")
      .def(py::init([](const RigidBody& body, const FixedMass& fixed,
                       const std::vector<PendulumMode>& pendulums) {
             return PendulumParameters{body, fixed, pendulums};
           }),
           py::arg("body") = RigidBody{}, py::arg("fixed") = FixedMass{},
           py::arg("pendulums") = std::vector<PendulumMode>{})
      .def_readwrite("body", &PendulumParameters::body, "the dry vehicle (RigidBody)")
      .def_readwrite("fixed", &PendulumParameters::fixed,
                     "the fixed fuel (FixedMass; m0 = 0: none)")
      .def_readwrite("pendulums", &PendulumParameters::pendulums,
                     "the pendulums (PendulumModeList)")
      .def("__repr__", [](const PendulumParameters& p) {
        return "PendulumParameters(" + std::to_string(p.pendulums.size()) + " pendulums)";
      });

  py::class_<Inputs<double>>(m, "Inputs",
                             "Physical inputs: gimbal angle delta [rad] (thrust in body axes "
                             "F (cos delta, sin delta)) and pitching moment M [N m]. A tuple "
                             "(delta, M) converts to it.")
      .def(py::init([](double delta, double M) {
             return Inputs<double>{delta, M};
           }),
           py::arg("delta") = 0.0, py::arg("M") = 0.0)
      .def(py::init([](const py::tuple& t) { return to_inputs(t, "Inputs"); }))
      .def_readwrite("delta", &Inputs<double>::delta, "gimbal deflection angle [rad]")
      .def_readwrite("M", &Inputs<double>::M, "pitching moment about the body y axis [N m]")
      .def("__iter__",
           [](const Inputs<double>& u) { return py::iter(py::make_tuple(u.delta, u.M)); })
      .def("__eq__", [](const Inputs<double>& a,
                        const Inputs<double>& b) { return a.delta == b.delta && a.M == b.M; })
      .def("__repr__", [](const Inputs<double>& u) {
        return "Inputs(delta=" + fmt(u.delta) + ", M=" + fmt(u.M) + ")";
      });
  py::implicitly_convertible<py::tuple, Inputs<double>>();

  py::class_<TransformedInputs<double>>(
      m, "TransformedInputs",
      "Transformed inputs of the control transformation (3.28)/(4.23): u1 = a_z = v_z_dot - "
      "theta_dot v_x [m/s^2], u2 = theta_ddot [rad/s^2].")
      .def(py::init([](double u1, double u2) {
             return TransformedInputs<double>{u1, u2};
           }),
           py::arg("u1") = 0.0, py::arg("u2") = 0.0)
      .def_readwrite("u1", &TransformedInputs<double>::u1, "a_z [m/s^2]")
      .def_readwrite("u2", &TransformedInputs<double>::u2, "theta_ddot [rad/s^2]")
      .def("__iter__",
           [](const TransformedInputs<double>& u) { return py::iter(py::make_tuple(u.u1, u.u2)); })
      .def("__repr__", [](const TransformedInputs<double>& u) {
        return "TransformedInputs(u1=" + fmt(u.u1) + ", u2=" + fmt(u.u2) + ")";
      });

  py::enum_<InputChannel>(m, "InputChannel", "Which input enters a linearization.")
      .value("DELTA", InputChannel::kDelta, "the gimbal angle delta [rad]")
      .value("MOMENT", InputChannel::kMoment, "the pitching moment M [N m]");

  // Presets: the thesis tables with their initial states and burn time.
  using MsPreset = presets::Preset<MassSpringParameters>;
  using PdPreset = presets::Preset<PendulumParameters>;
  py::class_<MsPreset>(m, "MassSpringPreset",
                       "A thesis parameter set with its initial state and burn time.")
      .def_readwrite("parameters", &MsPreset::parameters, "MassSpringParameters")
      .def_property(
          "x0", [](const MsPreset& p) { return p.x0; },
          [](MsPreset& p, const Vec<"x0">& x0) { p.x0 = x0.value; },
          "initial state [v_x, v_z, theta, theta_dot, s_1..s_N, s_1_dot..s_N_dot] "
          "(m/s, rad, rad/s, m, m/s)")
      .def_readwrite("burn_time", &MsPreset::burn_time, "fuel burn time t_b [s]")
      .def_property_readonly(
          "source", [](const MsPreset& p) { return std::string(p.source); },
          "where the numbers come from");
  py::class_<PdPreset>(m, "PendulumPreset",
                       "A thesis parameter set with its initial state and burn time.")
      .def_readwrite("parameters", &PdPreset::parameters, "PendulumParameters")
      .def_property(
          "x0", [](const PdPreset& p) { return p.x0; },
          [](PdPreset& p, const Vec<"x0">& x0) { p.x0 = x0.value; },
          "initial state [v_x, v_z, theta, theta_dot, psi_1..psi_N, "
          "psi_1_dot..psi_N_dot] (m/s, rad, rad/s)")
      .def_readwrite("burn_time", &PdPreset::burn_time, "fuel burn time t_b [s]")
      .def_property_readonly(
          "source", [](const PdPreset& p) { return std::string(p.source); },
          "where the numbers come from");

  py::module_ pre = m.def_submodule("presets", "The Vega AVUM presets of the thesis.");
  pre.attr("DEG") = presets::kDeg;
  pre.def("avum_two_mass", &presets::avum_two_mass,
          "Two inner masses, thesis Table 3.1; initial conditions of section 3.2.");
  pre.def("avum_four_mass", &presets::avum_four_mass,
          "Four inner masses, thesis Table 3.2; initial conditions of section 3.2.");
  pre.def("pendulum_table_4_1", &presets::pendulum_table_4_1,
          "One pendulum hinged at the tank centre, thesis Table 4.1; section 4.2 initial "
          "conditions.");
  m.attr("DEG") = presets::kDeg;
}

}  // namespace slosh::python
