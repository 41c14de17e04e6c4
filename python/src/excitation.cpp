// SPDX-License-Identifier: MIT
// slosh.excitation: a tank under prescribed lateral and pitching motion (docs/excitation.md):
// the chapter-2 tank parameters and tanks, the prescribed motions (built-in ones run in C++, a
// Python callable t -> MotionSample takes the GIL at each call), the AD-linearized model and its
// frequency responses (precompiled in slosh::compiled), the corrected closed forms, the
// time-domain run with CVODE (simulate_tank: its two instances, one per element kind, come
// precompiled from slosh_instances, instances/excitation_loops.hpp; the run is a
// slosh.Trajectory with its outputs x, psi, F_x, M_y) and the harmonic fits.
#include <atomic>
#include <complex>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common.hpp"
#include "instances/excitation_loops.hpp"  // simulate_tank<.., CvodeOptions>: slosh_instances
#include "slosh/excitation/frequency_response.hpp"
#include "slosh/integrators/tank_time_response.hpp"

// The mode lists are Python sequences of references (as slosh.MassSpringModeList): with the
// default list conversion `p.modes[0].c = 0` would change a temporary copy. Only this unit
// converts these vectors.
PYBIND11_MAKE_OPAQUE(std::vector<slosh::excitation::MassSpringTankMode>)
PYBIND11_MAKE_OPAQUE(std::vector<slosh::excitation::PendulumTankMode>)

namespace slosh::python {

namespace {

namespace ex = slosh::excitation;

[[noreturn]] void raise_type_error(const std::string& message) {
  PyErr_SetString(PyExc_TypeError, message.c_str());
  throw py::error_already_set();
}

/// A Python result (a MotionSample or a 3-sequence of numbers) as a MotionSample; TypeError
/// naming the excitation otherwise. Needs the GIL.
ex::MotionSample sample_of(const py::handle& r, const std::string& name) {
  if (py::isinstance<ex::MotionSample>(r)) return r.cast<ex::MotionSample>();
  PyObject* o = r.ptr();
  if (PySequence_Check(o) != 0 && PyUnicode_Check(o) == 0 && PySequence_Size(o) == 3) {
    double v[3];
    for (Py_ssize_t i = 0; i < 3; ++i) {
      const py::object item = py::reinterpret_steal<py::object>(PySequence_GetItem(o, i));
      if (!item) throw py::error_already_set();
      v[i] = PyFloat_AsDouble(item.ptr());
      if (v[i] == -1.0 && PyErr_Occurred() != nullptr) {
        PyErr_Clear();
        raise_type_error(name + ": value, rate and acceleration must be numbers, got " +
                         Py_TYPE(item.ptr())->tp_name);
      }
    }
    return {v[0], v[1], v[2]};
  }
  PyErr_Clear();
  raise_type_error(name + " must return a MotionSample or (value, rate, acceleration), got " +
                   Py_TYPE(o)->tp_name);
}

/// Excitation::custom around a Python callable f(t) -> MotionSample: the GIL is taken at each
/// call; the reference is held by a PyHandle (the copies live in runs without the GIL).
ex::Excitation python_excitation(const py::object& f, const std::string& name) {
  if (PyCallable_Check(f.ptr()) == 0)
    raise_type_error(name +
                     ": must be a callable f(t) -> MotionSample or (value, rate, "
                     "acceleration), got " +
                     Py_TYPE(f.ptr())->tp_name);
  PyHandle h(f.ptr());
  return ex::Excitation::custom(
      [h, name](double t) -> ex::MotionSample {
        py::gil_scoped_acquire gil;
        const py::object r = py::handle(h.get())(t);
        return sample_of(r, name);
      },
      name);
}

/// An Excitation from None (no motion), an Excitation, a Sinusoid or a Python callable.
ex::Excitation excitation_of(const char* field, const py::object& given) {
  if (given.is_none()) return {};
  if (py::isinstance<ex::Excitation>(given)) return given.cast<ex::Excitation>();
  if (py::isinstance<ex::Sinusoid>(given)) {
    const auto s = given.cast<ex::Sinusoid>();
    return ex::Excitation::sinusoid(s.amplitude, s.omega, s.phase);
  }
  if (PyCallable_Check(given.ptr()) != 0) return python_excitation(given, field);
  raise_type_error(std::string("BaseMotion.") + field +
                   ": must be an Excitation, a Sinusoid, a callable f(t) -> MotionSample or "
                   "None, got " +
                   Py_TYPE(given.ptr())->tp_name);
}

std::string repr_of(const ex::Excitation& e) {
  if (e.is_none()) return "Excitation.none()";
  const auto& s = e.sinusoids();
  if (s.empty()) return "Excitation(chirp or custom)";
  std::string out = s.size() == 1 ? "Excitation.sinusoid(" : "Excitation.sum_of_sinusoids([";
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (k > 0) out += ", ";
    out += (s.size() == 1 ? "" : "(") + fmt(s[k].amplitude) + ", " + fmt(s[k].omega) + ", " +
           fmt(s[k].phase) + (s.size() == 1 ? "" : ")");
  }
  return out + (s.size() == 1 ? ")" : "])");
}

/// The motion of a run with a stop flag: its lateral excitation throws Interrupted the first
/// time it is evaluated after `*stop` became true (checked at every evaluation, i.e. every
/// right-hand side), so that Ctrl-C ends a run without the GIL within one step (SigintScope);
/// once only, so that the outputs of the partial trajectory (evaluated from the motion after
/// the failure) are still made.
ex::BaseMotion stoppable(const ex::BaseMotion& motion, const std::atomic<bool>* stop) {
  ex::BaseMotion out = motion;
  out.lateral = ex::Excitation::custom(
      [inner = motion.lateral, once = StopOnce(stop)](double t) {
        once.check();
        return inner(t);
      },
      "lateral");
  return out;
}

/// slosh.excitation.TankProblem: TankProblem<Element> of a MassSpringTank or a PendulumTank,
/// keeping the Python tank alive (the C++ problem holds a pointer to it).
class PyTankProblem {
 public:
  using Variant =
      std::variant<ex::TankProblem<MassSpringElement>, ex::TankProblem<PendulumElement>>;
  PyTankProblem(py::object tank, const ex::BaseMotion& motion)
      : tank_(std::move(tank)), p_(make(tank_, motion)) {}

  const Variant& variant() const { return p_; }
  const py::object& tank() const { return tank_; }
  Eigen::Index size() const {
    return std::visit([](const auto& p) { return p.size(); }, p_);
  }
  void check(const Eigen::VectorXd& x) const {
    if (x.size() != size())
      throw_invalid("x.size()", static_cast<double>(x.size()),
                    "must be the state size 2 nq = " + std::to_string(size()));
  }

 private:
  static Variant make(const py::object& tank, const ex::BaseMotion& motion) {
    if (py::isinstance<ex::MassSpringTank>(tank))
      return Variant(std::in_place_index<0>, tank.cast<const ex::MassSpringTank&>(), motion);
    if (py::isinstance<ex::PendulumTank>(tank))
      return Variant(std::in_place_index<1>, tank.cast<const ex::PendulumTank&>(), motion);
    raise_type_error(std::string("TankProblem: tank must be a MassSpringTank or a PendulumTank, "
                                 "got ") +
                     Py_TYPE(tank.ptr())->tp_name);
  }
  py::object tank_;
  Variant p_;
};

/// simulate_tank() with the GIL released (a Python motion takes it at each call) and Ctrl-C
/// ending the run (interruptible(): KeyboardInterrupt with the partial trajectory).
template <class Element>
py::object run_tank(const ex::PrescribedMotionTank<Element>& tank, const ex::BaseMotion& motion,
                    const CvodeOptions& options, double t0, const std::optional<Vec<"x0">>& x0) {
  Interval released{-1.0, -1.0};
  const std::optional<Eigen::VectorXd> start =
      x0 ? std::optional<Eigen::VectorXd>(x0->value) : std::nullopt;
  Trajectory tr = interruptible("simulate_tank()", [&](const std::atomic<bool>* stop) {
    const ex::BaseMotion run = stop != nullptr ? stoppable(motion, stop) : motion;
    GilRelease nogil;
    ReleasedInterval during(released);
    return ex::simulate_tank(tank, run, options, t0, start);
  });
  return py::cast(PyTrajectory(std::move(tr), released));
}

template <class Element>
void bind_tank(py::module_& m, const char* name, const char* doc, const char* q_unit) {
  using Tank = ex::PrescribedMotionTank<Element>;
  using Params = typename Tank::Parameters;
  const std::string respond_doc =
      std::string("Coordinate accelerations q_ddot [") + q_unit +
      "/s^2, then rad/s^2 for the disc], F_x [N] and M_y [N m] (a TankResponse) at coordinates q "
      "[" +
      q_unit + "], rates q_dot [" + q_unit +
      "/s] and the base state `base` (exact, nonlinear kinematics).";
  py::class_<Tank>(m, name, doc)
      .def(py::init<const Params&>(), py::arg("parameters"),
           "Builds and validates the tank (ValidationError names the offending field).")
      .def_property_readonly(
          "parameters", [](const Tank& t) { return t.parameters(); },
          "the parameters in thesis notation (a copy: tanks are immutable)")
      .def_property_readonly("slosh_modes", &Tank::slosh_modes, "number of slosh elements N")
      .def_property_readonly("has_disc", &Tank::has_disc,
                             "True for a mass-spring tank with a damped disc (I_d > 0)")
      .def_property_readonly("coordinates", &Tank::coordinates,
                             "number of coordinates nq: N, plus 1 for the disc angle gamma")
      .def_property_readonly("state_size", &Tank::state_size, "2 nq (states [q, q_dot])")
      .def_property_readonly("fuel_mass", &Tank::fuel_mass, "m_f = m0 + sum m_n [kg]")
      .def_property_readonly("gravity", &Tank::gravity, "g along the tank axis [m/s^2]")
      .def_property_readonly("coordinate_names", &Tank::coordinate_names,
                             "s_1..s_N or psi_1..psi_N, then gamma")
      .def_property_readonly("mass_matrix", &Tank::mass_matrix,
                             "mass matrix of q at rest [kg or kg m^2] (m_n, or m_n a_n^2 for "
                             "pendulums, then I_d), nq x nq")
      .def(
          "respond",
          [](const Tank& t, const Vec<"q">& q, const Vec<"q_dot">& q_dot,
             const ex::BaseState<double>& base) {
            const auto n = static_cast<double>(t.coordinates());
            const std::string rule = "must be the tank's coordinates nq = " + fmt(n);
            if (q.value.size() != t.coordinates())
              throw_invalid("q.size()", static_cast<double>(q.value.size()), rule);
            if (q_dot.value.size() != t.coordinates())
              throw_invalid("q_dot.size()", static_cast<double>(q_dot.value.size()), rule);
            return t.respond(q.value, q_dot.value, base);
          },
          py::arg("q"), py::arg("q_dot"), py::arg("base") = ex::BaseState<double>{},
          respond_doc.c_str())
      .def("__repr__", [name](const Tank& t) {
        return std::string(name) + "(" + std::to_string(t.slosh_modes()) +
               (std::string(name) == "PendulumTank" ? " pendulums" : " modes") +
               (t.has_disc() ? ", disc)" : ")");
      });

  m.def(
      "linear_model", [](const Tank& t) { return ex::linear_model(t); }, py::arg("tank"),
      "The tank linearized about rest by automatic differentiation of respond(): a "
      "LinearTankModel (M q_ddot + C q_dot + K q = F0 u + F1 u_dot + F2 u_ddot, u = [x [m], psi "
      "[rad]]).");
  m.def("simulate_tank", &run_tank<Element>, py::arg("tank"), py::arg("motion"), py::arg("options"),
        py::arg("t0") = 0.0, py::arg("x0") = py::none(),
        "Simulates the tank (full nonlinear model, CVODE) under `motion` (a BaseMotion) from t0 "
        "[s] to options.stop_time [s] (a CvodeOptions; stop_time must be set, e.g. "
        "slosh.simulation_options(t_final, dt=...).cvode), from x0 = [q, q_dot] (default: at "
        "rest). Returns a slosh.Trajectory: states [q, q_dot] [m or rad, m/s or rad/s] in `x` "
        "(columns `names`), and `outputs` x [m], psi [rad], F_x [N], M_y [N m] "
        "(`output_names`, also column('F_x')). Runs without the GIL (a Python motion takes it "
        "at each call); ValidationError for bad options or x0, IntegrationFailure (with the "
        "partial trajectory) when the run fails, the Python motion's own exception when it "
        "raises, KeyboardInterrupt on Ctrl-C.");
}

}  // namespace

void bind_excitation(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "excitation",
      "A tank's response to prescribed lateral and pitching motion (thesis chapter 2, "
      "docs/excitation.md): tanks, prescribed motions, the linear model and its frequency "
      "responses, the corrected undamped closed forms (C++ closed_form::, here undamped(), "
      "mass_spring_lateral(), ...), time-domain runs and harmonic fits. "
      "SI units: x [m], psi [rad], F_x [N], M_y [N m], frequencies [rad/s].");

  // --- Prescribed motions ---------------------------------------------------------------------
  py::class_<ex::MotionSample>(m, "MotionSample",
                               "One sample of a prescribed scalar motion: value and its first "
                               "two time derivatives ([m], [m/s], [m/s^2] for x; [rad], [rad/s], "
                               "[rad/s^2] for psi). A 3-tuple converts to it.")
      .def(py::init([](double value, double rate, double acceleration) {
             return ex::MotionSample{value, rate, acceleration};
           }),
           py::arg("value") = 0.0, py::arg("rate") = 0.0, py::arg("acceleration") = 0.0)
      .def_readwrite("value", &ex::MotionSample::value, "x [m] or psi [rad]")
      .def_readwrite("rate", &ex::MotionSample::rate, "first time derivative [m/s or rad/s]")
      .def_readwrite("acceleration", &ex::MotionSample::acceleration,
                     "second time derivative [m/s^2 or rad/s^2]")
      .def("__iter__",
           [](const ex::MotionSample& s) {
             return py::iter(py::make_tuple(s.value, s.rate, s.acceleration));
           })
      .def("__repr__", [](const ex::MotionSample& s) {
        return "MotionSample(value=" + fmt(s.value) + ", rate=" + fmt(s.rate) +
               ", acceleration=" + fmt(s.acceleration) + ")";
      });

  py::class_<ex::Sinusoid>(m, "Sinusoid", "One sinusoidal term A sin(Omega t + phi).")
      .def(py::init([](double amplitude, double omega, double phase) {
             return ex::Sinusoid{amplitude, omega, phase};
           }),
           py::arg("amplitude") = 0.0, py::arg("omega") = 0.0, py::arg("phase") = 0.0)
      .def_readwrite("amplitude", &ex::Sinusoid::amplitude, "A [m or rad], finite and >= 0")
      .def_readwrite("omega", &ex::Sinusoid::omega, "Omega [rad/s], finite and > 0")
      .def_readwrite("phase", &ex::Sinusoid::phase, "phi [rad], finite")
      .def("__repr__", [](const ex::Sinusoid& s) {
        return "Sinusoid(amplitude=" + fmt(s.amplitude) + ", omega=" + fmt(s.omega) +
               ", phase=" + fmt(s.phase) + ")";
      });

  py::class_<ex::Excitation>(
      m, "Excitation",
      "A prescribed scalar base motion q(t) with q_dot(t), q_ddot(t): none, a sinusoid, a sum "
      "of sinusoids, a linear chirp (all evaluated in C++) or a Python callable (custom). The "
      "factories raise ValidationError naming the field, e.g. 'sinusoid.omega = 0: must be > 0'. "
      "Call it: e(t) is the MotionSample at t [s].")
      .def(py::init<>(), "No motion: q = q_dot = q_ddot = 0.")
      .def_static("none", &ex::Excitation::none, "No motion.")
      .def_static("sinusoid", &ex::Excitation::sinusoid, py::arg("amplitude"), py::arg("omega"),
                  py::arg("phase") = 0.0,
                  "A sin(Omega t + phi): amplitude A [m or rad] >= 0, omega Omega [rad/s] > 0, "
                  "phase phi [rad].")
      .def_static("sum_of_sinusoids", &ex::Excitation::sum_of_sinusoids, py::arg("terms"),
                  "sum_k A_k sin(Omega_k t + phi_k) of a list of Sinusoid (at least one; errors "
                  "name e.g. 'sum_of_sinusoids.terms[1].omega', 0-based).")
      .def_static("chirp", &ex::Excitation::chirp, py::arg("amplitude"), py::arg("omega_start"),
                  py::arg("omega_end"), py::arg("duration"),
                  "Linear chirp A sin(phi(t)): the frequency goes linearly from omega_start "
                  "[rad/s] at t = 0 to omega_end [rad/s] at t = duration [s] and stays there; "
                  "amplitude A [m or rad] >= 0.")
      .def_static("custom", &python_excitation, py::arg("f"), py::arg("name") = "custom",
                  "Any Python callable f(t) -> MotionSample or (value, rate, acceleration) "
                  "[m, m/s, m/s^2 or rad, rad/s, rad/s^2], consistent with each other (not "
                  "checked). The GIL is taken at each call; a non-finite sample raises "
                  "NumericalError naming `name`.")
      .def_property_readonly("is_none", &ex::Excitation::is_none, "True for the zero motion")
      .def_property_readonly(
          "sinusoids", [](const ex::Excitation& e) { return e.sinusoids(); },
          "the Sinusoid terms of a sinusoid or a sum of sinusoids (empty otherwise)")
      .def("__call__", &ex::Excitation::operator(), py::arg("t"),
           "q(t), q_dot(t), q_ddot(t) at time t [s] (a MotionSample)")
      .def("__repr__", &repr_of);

  py::class_<ex::BaseState<double>>(m, "BaseState",
                                    "The prescribed motion of the tank at one instant: lateral "
                                    "displacement x [m] of the pitch axis O and pitch angle psi "
                                    "[rad], with their first two time derivatives.")
      .def(py::init([](double x, double x_dot, double x_ddot, double psi, double psi_dot,
                       double psi_ddot) {
             return ex::BaseState<double>{x, x_dot, x_ddot, psi, psi_dot, psi_ddot};
           }),
           py::arg("x") = 0.0, py::arg("x_dot") = 0.0, py::arg("x_ddot") = 0.0,
           py::arg("psi") = 0.0, py::arg("psi_dot") = 0.0, py::arg("psi_ddot") = 0.0)
      .def_readwrite("x", &ex::BaseState<double>::x, "lateral displacement [m]")
      .def_readwrite("x_dot", &ex::BaseState<double>::x_dot, "[m/s]")
      .def_readwrite("x_ddot", &ex::BaseState<double>::x_ddot, "[m/s^2]")
      .def_readwrite("psi", &ex::BaseState<double>::psi, "pitch angle [rad]")
      .def_readwrite("psi_dot", &ex::BaseState<double>::psi_dot, "[rad/s]")
      .def_readwrite("psi_ddot", &ex::BaseState<double>::psi_ddot, "[rad/s^2]")
      .def("__repr__", [](const ex::BaseState<double>& b) {
        return "BaseState(x=" + fmt(b.x) + ", x_dot=" + fmt(b.x_dot) + ", x_ddot=" + fmt(b.x_ddot) +
               ", psi=" + fmt(b.psi) + ", psi_dot=" + fmt(b.psi_dot) +
               ", psi_ddot=" + fmt(b.psi_ddot) + ")";
      });

  py::class_<ex::BaseMotion>(m, "BaseMotion",
                             "The prescribed motion of the tank: lateral x(t) [m] and pitch "
                             "psi(t) [rad]. Each is an Excitation, a Sinusoid, a Python "
                             "callable f(t) -> MotionSample (Excitation.custom) or None (no "
                             "motion).")
      .def(
          py::init([](const py::object& lateral, const py::object& pitch) {
            return ex::BaseMotion{excitation_of("lateral", lateral), excitation_of("pitch", pitch)};
          }),
          py::arg("lateral") = py::none(), py::arg("pitch") = py::none())
      .def_property(
          "lateral", [](const ex::BaseMotion& b) { return b.lateral; },
          [](ex::BaseMotion& b, const py::object& e) { b.lateral = excitation_of("lateral", e); },
          "x(t) [m] (an Excitation; the value read is a copy)")
      .def_property(
          "pitch", [](const ex::BaseMotion& b) { return b.pitch; },
          [](ex::BaseMotion& b, const py::object& e) { b.pitch = excitation_of("pitch", e); },
          "psi(t) [rad] (an Excitation; the value read is a copy)")
      .def("at", &ex::BaseMotion::at, py::arg("t"), "The BaseState at time t [s].")
      .def("__repr__", [](const ex::BaseMotion& b) {
        return "BaseMotion(lateral=" + repr_of(b.lateral) + ", pitch=" + repr_of(b.pitch) + ")";
      });

  // --- Tank parameters ------------------------------------------------------------------------
  py::class_<ex::MassSpringTankMode>(m, "MassSpringTankMode",
                                     "One mass-spring slosh mode of the multi-mass-spring tank "
                                     "(Fig. 2.3): a point mass m at height L above the pitch "
                                     "axis O moving laterally by s, held by a spring k and a "
                                     "damper c.")
      .def(py::init([](double mass, double k, double c, double L) {
             return ex::MassSpringTankMode{mass, k, c, L};
           }),
           py::arg("m") = 0.0, py::arg("k") = 0.0, py::arg("c") = 0.0, py::arg("L") = 0.0)
      .def_readwrite("m", &ex::MassSpringTankMode::m, "modal mass m_n [kg], > 0")
      .def_readwrite("k", &ex::MassSpringTankMode::k, "spring stiffness k_n [N/m], > 0")
      .def_readwrite("c", &ex::MassSpringTankMode::c, "damping coefficient c_n [N s/m], >= 0")
      .def_readwrite("L", &ex::MassSpringTankMode::L,
                     "height L_n of the mode above the pitch axis O [m] (thesis sign), finite")
      .def("__repr__", [](const ex::MassSpringTankMode& p) {
        return "MassSpringTankMode(m=" + fmt(p.m) + ", k=" + fmt(p.k) + ", c=" + fmt(p.c) +
               ", L=" + fmt(p.L) + ")";
      });
  py::class_<ex::DampedDisc>(m, "DampedDisc",
                             "The damped disc of Eq. (2.8): inertia I_d on the pitch axis, "
                             "coupled to the tank by the rotary damper c_d only. Absent when "
                             "I_d = 0.")
      .def(py::init([](double I_d, double c_d) {
             return ex::DampedDisc{I_d, c_d};
           }),
           py::arg("I_d") = 0.0, py::arg("c_d") = 0.0)
      .def_readwrite("I_d", &ex::DampedDisc::I_d, "disc inertia [kg m^2], >= 0 (0: no disc)")
      .def_readwrite("c_d", &ex::DampedDisc::c_d,
                     "rotary damping [N m s/rad], >= 0; must be 0 when I_d = 0")
      .def("__repr__", [](const ex::DampedDisc& d) {
        return "DampedDisc(I_d=" + fmt(d.I_d) + ", c_d=" + fmt(d.c_d) + ")";
      });
  bind_list<std::vector<ex::MassSpringTankMode>>(
      m, "MassSpringTankModeList",
      "A list of MassSpringTankMode whose items are references: p.modes[0].c = 0.0 changes p. "
      "Built from any list or tuple of modes.");

  py::class_<ex::MassSpringTankParameters>(
      m, "MassSpringTankParameters",
      "Multi-mass-spring tank of thesis section 2.1: the fixed mass m0 a distance L0 below the "
      "pitch axis O, mode n a distance L_n above it, gravity g along the tank axis.")
      .def(py::init(
               [](double m0, double I0, double L0, const std::vector<ex::MassSpringTankMode>& modes,
                  const ex::DampedDisc& disc,
                  double g) { return ex::MassSpringTankParameters{m0, I0, L0, modes, disc, g}; }),
           py::arg("m0") = 0.0, py::arg("I0") = 0.0, py::arg("L0") = 0.0,
           py::arg("modes") = std::vector<ex::MassSpringTankMode>{},
           py::arg("disc") = ex::DampedDisc{}, py::arg("g") = 9.81)
      .def_readwrite("m0", &ex::MassSpringTankParameters::m0,
                     "fixed (non-sloshing) mass [kg], >= 0")
      .def_readwrite("I0", &ex::MassSpringTankParameters::I0,
                     "its inertia about its own centre [kg m^2], >= 0")
      .def_readwrite("L0", &ex::MassSpringTankParameters::L0, "depth of m0 below O [m], finite")
      .def_readwrite("modes", &ex::MassSpringTankParameters::modes,
                     "at least one mode (MassSpringTankModeList)")
      .def_readwrite("disc", &ex::MassSpringTankParameters::disc,
                     "optional damped disc (Eq. (2.8))")
      .def_readwrite("g", &ex::MassSpringTankParameters::g,
                     "gravity along the tank axis [m/s^2], >= 0")
      .def("__repr__", [](const ex::MassSpringTankParameters& p) {
        return "MassSpringTankParameters(" + std::to_string(p.modes.size()) + " modes" +
               (p.disc.I_d > 0.0 ? ", disc)" : ")");
      });

  py::class_<ex::PendulumTankMode>(m, "PendulumTankMode",
                                   "One pendulum of the multi-pendulum tank (Fig. 2.4): a "
                                   "massless rod of length a hinged on the tank axis at height "
                                   "h/2 - L above O, bob m at its end, swing angle psi_n.")
      .def(py::init([](double mass, double a, double L, double epsilon) {
             return ex::PendulumTankMode{mass, a, L, epsilon};
           }),
           py::arg("m") = 0.0, py::arg("a") = 0.0, py::arg("L") = 0.0, py::arg("epsilon") = 0.0)
      .def_readwrite("m", &ex::PendulumTankMode::m, "bob mass m_n [kg], > 0")
      .def_readwrite("a", &ex::PendulumTankMode::a, "rod length a_n [m], > 0")
      .def_readwrite("L", &ex::PendulumTankMode::L,
                     "depth of the hinge below the tank mid-height h/2 [m], finite")
      .def_readwrite("epsilon", &ex::PendulumTankMode::epsilon,
                     "hinge damping (Rayleigh term eps psi_n_dot^2/2) [N m s/rad], >= 0")
      .def("__repr__", [](const ex::PendulumTankMode& p) {
        return "PendulumTankMode(m=" + fmt(p.m) + ", a=" + fmt(p.a) + ", L=" + fmt(p.L) +
               ", epsilon=" + fmt(p.epsilon) + ")";
      });
  bind_list<std::vector<ex::PendulumTankMode>>(
      m, "PendulumTankModeList",
      "A list of PendulumTankMode whose items are references (see MassSpringTankModeList).");

  py::class_<ex::PendulumTankParameters>(
      m, "PendulumTankParameters",
      "Multi-pendulum tank of thesis section 2.2 (potential energy made consistent, errata "
      "X11): positions measured down from the tank mid-height, h/2 above the pitch axis O.")
      .def(py::init([](double m0, double I0, double L0, double h,
                       const std::vector<ex::PendulumTankMode>& pendulums, double g) {
             return ex::PendulumTankParameters{m0, I0, L0, h, pendulums, g};
           }),
           py::arg("m0") = 0.0, py::arg("I0") = 0.0, py::arg("L0") = 0.0, py::arg("h") = 0.0,
           py::arg("pendulums") = std::vector<ex::PendulumTankMode>{}, py::arg("g") = 9.81)
      .def_readwrite("m0", &ex::PendulumTankParameters::m0, "fixed mass [kg], >= 0")
      .def_readwrite("I0", &ex::PendulumTankParameters::I0,
                     "its inertia about its own centre [kg m^2], >= 0")
      .def_readwrite("L0", &ex::PendulumTankParameters::L0,
                     "depth of m0 below the mid-height [m], finite")
      .def_readwrite("h", &ex::PendulumTankParameters::h,
                     "tank (liquid) height h [m], finite, >= 0")
      .def_readwrite("pendulums", &ex::PendulumTankParameters::pendulums,
                     "at least one pendulum (PendulumTankModeList)")
      .def_readwrite("g", &ex::PendulumTankParameters::g,
                     "gravity along the tank axis [m/s^2], > 0")
      .def("__repr__", [](const ex::PendulumTankParameters& p) {
        return "PendulumTankParameters(" + std::to_string(p.pendulums.size()) + " pendulums)";
      });

  m.def("validate", py::overload_cast<const ex::MassSpringTankParameters&>(&ex::validate),
        py::arg("parameters"),
        "Raises ValidationError naming the field, its value and the rule, e.g. "
        "'MassSpringTank.modes[1].k = 0: must be > 0' (modes counted from 0).");
  m.def("validate", py::overload_cast<const ex::PendulumTankParameters&>(&ex::validate),
        py::arg("parameters"),
        "Raises ValidationError naming the field, e.g. 'PendulumTank.pendulums[0].a = -1: must "
        "be > 0'.");
  m.def("equivalent_pendulum_tank", &ex::equivalent_pendulum_tank, py::arg("mass_spring"),
        py::arg("h"),
        "The pendulum tank with the same linear responses as a mass-spring tank (no disc, g > "
        "0): a_n = m_n g / k_n [m], epsilon_n = c_n a_n^2 [N m s/rad], tank height h [m] >= 0.");
  m.def("avum_mass_spring_tank", &ex::avum_mass_spring_tank, py::arg("damping_scale") = 1.0,
        "Chapter-2 parameters from thesis Table 3.1 (Vega AVUM, two modes): m0 = 205 kg, I0 = "
        "44.1 kg m^2, modes (m, k, c) = (195 kg, 1174 N/m, 48 N s/m), (6.5 kg, 120 N/m, 2.75 N "
        "s/m), g = 9.81 m/s^2; damping_scale >= 0 multiplies c_1, c_2.");
  m.def("avum_pendulum_tank", &ex::avum_pendulum_tank, py::arg("damping_scale") = 1.0,
        "The pendulum tank equivalent to avum_mass_spring_tank() (h = 0): a_1 = 1.6294 m, a_2 = "
        "0.5314 m.");

  // --- Tanks ----------------------------------------------------------------------------------
  py::class_<ex::TankResponse<double>>(m, "TankResponse",
                                       "What a tank's respond() returns: the coordinate "
                                       "accelerations and the generalized forces.")
      .def_readonly("q_ddot", &ex::TankResponse<double>::q_ddot,
                    "s_n_ddot [m/s^2] or psi_n_ddot [rad/s^2], then gamma_ddot [rad/s^2]")
      .def_readonly("F_x", &ex::TankResponse<double>::F_x,
                    "lateral force the fuel exerts on the tank, along +x [N]")
      .def_readonly("M_y", &ex::TankResponse<double>::M_y,
                    "moment about O the tank applies to the fuel (and disc), in the sense of psi "
                    "[N m]; gravity not included");
  bind_tank<MassSpringElement>(m, "MassSpringTank",
                               "Multi-mass-spring tank under prescribed motion (thesis section "
                               "2.1, C++ PrescribedMotionTank<MassSpringElement>): coordinates "
                               "s_1..s_N [m], then the disc angle gamma [rad].",
                               "m");
  bind_tank<PendulumElement>(m, "PendulumTank",
                             "Multi-pendulum tank under prescribed motion (thesis section 2.2, "
                             "C++ PrescribedMotionTank<PendulumElement>): coordinates "
                             "psi_1..psi_N [rad].",
                             "rad");

  // --- Linear model and frequency response ----------------------------------------------------
  py::enum_<ex::Axis>(m, "Axis", "Which base motion excites the tank.")
      .value("LATERAL", ex::Axis::kLateral, "lateral displacement x(t) [m]")
      .value("PITCH", ex::Axis::kPitch, "pitch angle psi(t) [rad]");

  using LTM = ex::LinearTankModel;
  py::class_<LTM>(m, "LinearTankModel",
                  "The tank linearized about rest (linear_model()), u = [x [m], psi [rad]]: "
                  "M q_ddot + C q_dot + K q = F0 u + F1 u_dot + F2 u_ddot, [F_x [N], M_y [N m]] = "
                  "Gq q + Gv q_dot + G0 u + G1 u_dot + G2 u_ddot (read-only numpy matrices).")
      .def_readonly("M", &LTM::M, "nq x nq mass matrix [kg or kg m^2]")
      .def_readonly("C", &LTM::C, "nq x nq damping")
      .def_readonly("K", &LTM::K, "nq x nq stiffness")
      .def_readonly("F0", &LTM::F0, "nq x 2 forcing by u")
      .def_readonly("F1", &LTM::F1, "nq x 2 forcing by u_dot")
      .def_readonly("F2", &LTM::F2, "nq x 2 forcing by u_ddot")
      .def_readonly("Gq", &LTM::Gq, "2 x nq output by q")
      .def_readonly("Gv", &LTM::Gv, "2 x nq output by q_dot")
      .def_readonly("G0", &LTM::G0, "2 x 2 output by u")
      .def_readonly("G1", &LTM::G1, "2 x 2 output by u_dot")
      .def_readonly("G2", &LTM::G2, "2 x 2 output by u_ddot")
      .def_readonly("coordinate_names", &LTM::coordinate_names, "names of q")
      .def_readonly("fuel_mass", &LTM::fuel_mass, "m_f [kg]")
      .def_property_readonly("coordinates", &LTM::coordinates, "number of coordinates nq")
      .def("__repr__", [](const LTM& l) {
        return "<slosh.excitation.LinearTankModel: " + std::to_string(l.coordinates()) +
               " coordinates, m_f = " + fmt(l.fuel_mass) + " kg>";
      });

  using FR = ex::FrequencyResponse;
  py::class_<FR>(m, "FrequencyResponse",
                 "Steady-state response to a unit harmonic base motion u = sin(Omega t) on one "
                 "axis (x = 1 m or psi = 1 rad): complex transfer functions H; the response to "
                 "A sin(Omega t + phi) is A |H| sin(Omega t + phi + arg H).")
      .def_readonly("omega", &FR::omega, "excitation frequency Omega [rad/s]")
      .def_readonly("axis", &FR::axis, "excited axis")
      .def_readonly("q", &FR::q,
                    "coordinates per unit excitation [m/m, rad/m, m/rad or rad/rad] (complex)")
      .def_readonly("q_dot", &FR::q_dot, "their rates, i Omega q [per second] (complex)")
      .def_readonly("F_x", &FR::F_x, "lateral force [N/m or N/rad] (complex)")
      .def_readonly("M_y", &FR::M_y, "pitching moment [N m/m or N m/rad] (complex)")
      .def("__repr__", [](const FR& r) {
        return "<slosh.excitation.FrequencyResponse: " +
               std::string(r.axis == ex::Axis::kLateral ? "lateral" : "pitch") +
               ", omega = " + fmt(r.omega) + " rad/s>";
      });

  m.def("frequency_response", &ex::frequency_response, py::arg("model"), py::arg("axis"),
        py::arg("omega"),
        "Solves (K - Omega^2 M + i Omega C) q = (F0 + i Omega F1 - Omega^2 F2) e_axis at Omega "
        "[rad/s] > 0: a FrequencyResponse. NumericalError at an undamped resonance (singular "
        "system).");
  m.def(
      "frequency_sweep",
      [](const LTM& model, ex::Axis axis, const Vec<"omegas">& omegas) {
        return ex::frequency_sweep(
            model, axis,
            std::span<const double>(omegas.value.data(),
                                    static_cast<std::size_t>(omegas.value.size())));
      },
      py::arg("model"), py::arg("axis"), py::arg("omegas"),
      "frequency_response() at every frequency of `omegas` [rad/s]: a list of FrequencyResponse "
      "(ValidationError names e.g. 'omegas[2]').");
  m.def("natural_frequencies", &ex::natural_frequencies, py::arg("model"),
        "Undamped natural frequencies with the tank held fixed [rad/s], ascending (sqrt(k_n/m_n) "
        "and sqrt(g/a_n) for the chapter-2 tanks; the free disc angle left out).");
  m.def("eigenvalues", &ex::eigenvalues, py::arg("model"),
        "Eigenvalues [1/s] of the free linear tank (complex array of 2 nq): their real parts are "
        "the decay rates of the transients.");
  m.def("slowest_decay_rate", &ex::slowest_decay_rate, py::arg("model"),
        "min |Re lambda| over the non-zero eigenvalues [1/s]; 0 for an undamped tank.");

  // --- Closed forms ---------------------------------------------------------------------------
  // closed_form:: is flat in slosh.excitation (its names are unique there).
  using UR = ex::closed_form::UndampedResponse;
  py::class_<UR>(m, "UndampedResponse",
                 "Undamped closed-form steady-state amplitudes per unit excitation amplitude "
                 "(real; C++ closed_form::UndampedResponse).")
      .def_readonly("q", &UR::q,
                    "s_n [m] or psi_n [rad], then gamma [rad] when the tank has a disc")
      .def_readonly("F_x", &UR::F_x, "[N]")
      .def_readonly("M_y", &UR::M_y, "[N m]")
      .def("__repr__", [](const UR& r) {
        return "<slosh.excitation.UndampedResponse: F_x = " + fmt(r.F_x) + ", M_y = " + fmt(r.M_y) +
               ">";
      });
  m.def("mass_spring_lateral", &ex::closed_form::mass_spring_lateral, py::arg("parameters"),
        py::arg("omega"),
        "Undamped closed form (closed_form::), mass-spring tank, lateral x = X0 sin(Omega t): "
        "(2.10) corrected, (2.12), (2.14) corrected; per unit X0 [m]; Omega [rad/s].");
  m.def("mass_spring_pitch", &ex::closed_form::mass_spring_pitch, py::arg("parameters"),
        py::arg("omega"),
        "Undamped closed form (closed_form::), mass-spring tank, pitch psi = psi0 sin(Omega t): "
        "(2.16), (2.18), (2.20) corrected, gamma = -1; per unit psi0 [rad]; Omega [rad/s].");
  m.def("pendulum_lateral", &ex::closed_form::pendulum_lateral, py::arg("parameters"),
        py::arg("omega"),
        "Undamped closed form (closed_form::), pendulum tank, lateral x = X0 sin(Omega t): "
        "(2.28), (2.30), (2.32) corrected; per unit X0 [m]; Omega [rad/s].");
  m.def("pendulum_pitch", &ex::closed_form::pendulum_pitch, py::arg("parameters"), py::arg("omega"),
        "Undamped closed form (closed_form::), pendulum tank, pitch psi = psi0 sin(Omega t): "
        "(2.34), (2.36), (2.38) corrected; per unit psi0 [rad]; Omega [rad/s].");
  m.def("undamped",
        py::overload_cast<const ex::MassSpringTankParameters&, ex::Axis, double>(
            &ex::closed_form::undamped),
        py::arg("parameters"), py::arg("axis"), py::arg("omega"),
        "The corrected undamped closed form (closed_form::undamped) of the tank kind and axis at "
        "Omega [rad/s] > 0, away from the natural frequencies (ValidationError naming Omega "
        "otherwise); damping ignored; per unit amplitude of x [m] or psi [rad].");
  m.def("undamped",
        py::overload_cast<const ex::PendulumTankParameters&, ex::Axis, double>(
            &ex::closed_form::undamped),
        py::arg("parameters"), py::arg("axis"), py::arg("omega"),
        "The corrected undamped closed form (closed_form::undamped) of the tank kind and axis at "
        "Omega [rad/s] > 0, away from the natural frequencies (ValidationError naming Omega "
        "otherwise); damping ignored; per unit amplitude of x [m] or psi [rad].");

  // --- Time domain ----------------------------------------------------------------------------
  py::class_<PyTankProblem>(m, "TankProblem",
                            "A tank under a prescribed motion as an initial-value problem x_dot "
                            "= rhs(t, x), x = [q, q_dot] (the full nonlinear model; e.g. for "
                            "scipy.integrate.solve_ivp). Keeps the tank alive.")
      .def(py::init<py::object, const ex::BaseMotion&>(), py::arg("tank"), py::arg("motion"))
      .def_property_readonly("size", &PyTankProblem::size, "state dimension 2 nq")
      .def(
          "rhs",
          [](const PyTankProblem& p, double t, const Vec<"x">& x) {
            p.check(x.value);
            Eigen::VectorXd xdot(x.value.size());
            std::visit([&](const auto& q) { q.rhs(t, x.value, xdot); }, p.variant());
            return xdot;
          },
          py::arg("t"), py::arg("x"),
          "x_dot = [q_dot, q_ddot] at time t [s] and state x = [q, q_dot] [m or rad, m/s or "
          "rad/s].")
      .def(
          "outputs",
          [](const PyTankProblem& p, double t, const Vec<"x">& x) {
            p.check(x.value);
            return std::visit([&](const auto& q) { return q.outputs(t, x.value); }, p.variant());
          },
          py::arg("t"), py::arg("x"),
          "The TankResponse (q_ddot, F_x [N], M_y [N m]) at time t [s] and state x.")
      .def_property_readonly("tank", &PyTankProblem::tank, "the tank")
      .def_property_readonly(
          "motion",
          [](const PyTankProblem& p) {
            return std::visit([](const auto& q) { return q.motion(); }, p.variant());
          },
          "the prescribed BaseMotion (a copy)");

  m.def("tank_output_names", &ex::tank_output_names,
        "Names of the outputs of simulate_tank(): x [m], psi [rad], F_x [N], M_y [N m].");

  py::class_<ex::SinusoidFit>(m, "SinusoidFit", "Result of fit_sinusoids().")
      .def_property_readonly(
          "amplitudes",
          [](const ex::SinusoidFit& f) {
            return Eigen::VectorXcd(Eigen::Map<const Eigen::VectorXcd>(
                f.amplitudes.data(), static_cast<Eigen::Index>(f.amplitudes.size())));
          },
          "per frequency a + i b for a sin + b cos, i.e. y = Im(Y e^{i omega t}) (the "
          "FrequencyResponse convention; complex numpy array, units of y)")
      .def_readonly("offset", &ex::SinusoidFit::offset, "constant term (units of y)")
      .def_readonly("rms_residual", &ex::SinusoidFit::rms_residual,
                    "RMS of y minus the fit (units of y)");
  m.def(
      "fit_sinusoids",
      [](const Vec<"t">& t, const Vec<"y">& y, const Vec<"omegas">& omegas, double t_begin,
         double t_end) {
        const auto span = [](const Eigen::VectorXd& v) {
          return std::span<const double>(v.data(), static_cast<std::size_t>(v.size()));
        };
        return ex::fit_sinusoids(span(t.value), span(y.value), span(omegas.value), t_begin, t_end);
      },
      py::arg("t"), py::arg("y"), py::arg("omegas"), py::arg("t_begin"), py::arg("t_end"),
      "Least-squares fit y(t) ~ c + sum_k (a_k sin(omega_k t) + b_k cos(omega_k t)) over the "
      "samples with t_begin <= t <= t_end [s]; omegas [rad/s] > 0: a SinusoidFit.");
  m.def(
      "fit_harmonic",
      [](const Vec<"t">& t, const Vec<"y">& y, double omega, double t_begin, double t_end,
         int harmonics) {
        return ex::fit_harmonic(
            std::span<const double>(t.value.data(), static_cast<std::size_t>(t.value.size())),
            std::span<const double>(y.value.data(), static_cast<std::size_t>(y.value.size())),
            omega, t_begin, t_end, harmonics);
      },
      py::arg("t"), py::arg("y"), py::arg("omega"), py::arg("t_begin"), py::arg("t_end"),
      py::arg("harmonics") = 3,
      "Steady-state complex amplitude at omega [rad/s] from the samples in [t_begin, t_end] "
      "[s] (a constant and the harmonics 2 omega .. `harmonics` omega fitted too): compare it "
      "with amplitude * FrequencyResponse.");
}

}  // namespace slosh::python
