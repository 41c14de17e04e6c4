// SPDX-License-Identifier: MIT
// slosh.tanks, the propellant over a burn (slosh/tanks/propellant.hpp): the outflow
// (PropellantFlow: constant, from the engine, or a Python schedule q(t)), the tank's equivalent
// model tabulated over its liquid mass (PropellantTable: the closed-form cylinder, the
// finite-element axisymmetric tank, or any Python model(h)), and the mass properties at rest.
// The finite-element and closed-form models come from the compiled core (core_tanks.cpp).
#include <string>

#include "common.hpp"
#include "slosh/tanks/damping.hpp"
#include "slosh/tanks/propellant.hpp"

namespace slosh::python {
namespace {

/// A Python callable q(t) -> float as a PropellantFlow schedule (the GIL taken for each call:
/// the run that calls it holds none).
struct PyFlowSchedule {
  PyHandle fn;
  double operator()(double t) const {
    py::gil_scoped_acquire gil;
    const py::object r = py::reinterpret_borrow<py::object>(fn.get())(t);
    const double q = PyFloat_AsDouble(r.ptr());
    if (q == -1.0 && PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      PyErr_SetString(PyExc_TypeError, ("PropellantFlow.schedule: q(t) must return a number "
                                        "[kg/s], not " +
                                        std::string(Py_TYPE(r.ptr())->tp_name))
                                           .c_str());
      throw py::error_already_set();
    }
    return q;
  }
};

/// A Python callable model(h) -> slosh.tanks.EquivalentModel for a PropellantTable.
struct PyModelAtHeight {
  PyHandle fn;
  tanks::EquivalentModel operator()(double h) const {
    py::gil_scoped_acquire gil;
    const py::object r = py::reinterpret_borrow<py::object>(fn.get())(h);
    if (!py::isinstance<tanks::EquivalentModel>(r)) {
      PyErr_SetString(PyExc_TypeError,
                      ("PropellantTable: model(h) must return a slosh.tanks.EquivalentModel, not " +
                       std::string(py::str(py::repr(r))))
                          .c_str());
      throw py::error_already_set();
    }
    return r.cast<tanks::EquivalentModel>();
  }
};

template <class V>
void def_rest_mass_properties(py::module_& m) {
  m.def(
      "rest_mass_properties", [](const V& v) { return tanks::rest_mass_properties(v); },
      py::arg("vehicle"),
      "Total mass, mass centre (body x from the tank centre), pitch inertia about it and F / m of "
      "a planar vehicle with its slosh masses at rest.");
}

}  // namespace

void bind_propellant(py::module_& parent) {
  using namespace slosh::tanks;
  py::module_ m = parent.attr("tanks").cast<py::module_>();

  m.attr("STANDARD_GRAVITY") = kStandardGravity;

  py::class_<PropellantFlow>(m, "PropellantFlow",
                             "The propellant mass flow out of a tank, q(t) >= 0 [kg/s]: "
                             "constant(), engine() or schedule().")
      .def_static("constant", &PropellantFlow::constant, py::arg("mass_flow"),
                  "a constant flow q >= 0 [kg/s] (0: no depletion)")
      .def_static("engine", &PropellantFlow::engine, py::arg("thrust"), py::arg("specific_impulse"),
                  py::arg("g0") = kStandardGravity,
                  "q = F / (I_sp g0) for thrust F [N] and specific impulse I_sp [s]")
      .def_static(
          "schedule",
          [](const py::object& fn, std::string description) {
            if (PyCallable_Check(fn.ptr()) == 0)
              throw std::invalid_argument("PropellantFlow.schedule: must be a callable q(t)");
            return PropellantFlow::schedule(PyFlowSchedule{PyHandle(fn.ptr())},
                                            std::move(description));
          },
          py::arg("mass_flow"), py::arg("description") = "user schedule q(t)",
          "a Python schedule q(t) [kg/s] (t [s] from the start of the run), called with the GIL "
          "at every evaluation; a value that is not finite and >= 0 stops the run")
      .def("rate", &PropellantFlow::rate, py::arg("t"), "q(t) [kg/s]")
      .def_property_readonly("is_constant", &PropellantFlow::is_constant)
      .def_property_readonly("description", &PropellantFlow::description)
      .def("__repr__", [](const PropellantFlow& f) {
        return "<slosh.tanks.PropellantFlow: " + f.description() + ">";
      });

  py::class_<ModeAtMass>(m, "ModeAtMass", "One lateral mode at a liquid mass, with its rates.")
      .def_readonly("lambda_", &ModeAtMass::lambda, "lambda_n = omega_n^2 / a [1/m]")
      .def_readonly("mass", &ModeAtMass::mass, "slosh mass m_n [kg]")
      .def_readonly("position", &ModeAtMass::position, "height z_n above the bottom [m]")
      .def_readonly("dlambda", &ModeAtMass::dlambda, "d lambda_n / d m_F [1/(m kg)]")
      .def_readonly("dmass", &ModeAtMass::dmass, "d m_n / d m_F [-]")
      .def_readonly("dposition", &ModeAtMass::dposition, "d z_n / d m_F [m/kg]")
      .def_readonly("zeta_unit", &ModeAtMass::zeta_unit,
                    "wall damping ratio at unit axial acceleration [1]")
      .def_readonly("zeta_amplitude", &ModeAtMass::zeta_amplitude,
                    "baffles' amplitude coefficient of the damping ratio [m^-1/2]");
  py::class_<LiquidAtMass>(m, "LiquidAtMass", "The liquid and its fixed part at a liquid mass.")
      .def_readonly("liquid_mass", &LiquidAtMass::liquid_mass, "m_F [kg]")
      .def_readonly("fill_height", &LiquidAtMass::fill_height, "h above the tank bottom [m]")
      .def_readonly("centroid", &LiquidAtMass::centroid, "liquid mass centre height [m]")
      .def_readonly("fixed_mass", &LiquidAtMass::fixed_mass, "m_0 = m_F - sum m_n [kg]")
      .def_readonly("fixed_position", &LiquidAtMass::fixed_position, "z_0 [m]")
      .def_readonly("fixed_inertia", &LiquidAtMass::fixed_inertia, "I_0 [kg m^2] (may be < 0)")
      .def_readonly("dfixed_inertia", &LiquidAtMass::dfixed_inertia, "d I_0 / d m_F [m^2]");

  py::class_<PropellantTable>(
      m, "PropellantTable",
      "A tank's equivalent model as functions of its liquid mass m_F over [min_mass, max_mass] "
      "(samples interpolated by C1 cubics): cylinder(), axisymmetric(), or from any Python "
      "model(h) at unit axial acceleration.")
      .def(py::init([](const TankShape& shape, double density, double min_mass, double max_mass,
                       int samples, const py::object& model) {
             if (PyCallable_Check(model.ptr()) == 0)
               throw std::invalid_argument("PropellantTable.model: must be a callable model(h)");
             return PropellantTable(shape, density, min_mass, max_mass, samples,
                                    PyModelAtHeight{PyHandle(model.ptr())});
           }),
           py::arg("shape"), py::arg("density"), py::arg("min_mass"), py::arg("max_mass"),
           py::arg("samples"), py::arg("model"),
           "model(h) -> EquivalentModel at fill height h [m] and unit acceleration, sampled at "
           "`samples` >= 5 masses [kg] (density [kg/m^3])")
      .def_static(
          "cylinder",
          [](double radius, double length, double density, int modes, double min_mass,
             double max_mass, int samples, const DampingOptions& damping) {
            // PropellantTable::cylinder with the closed forms of the compiled core.
            require_positive("PropellantTable.radius", radius);
            const TankShape shape = TankShape::cylinder(radius, length);
            return PropellantTable(shape, density, min_mass, max_mass, samples, [=](double h) {
              return with_damping(closed_form_cylinder(radius, h, 1.0, density, modes), shape,
                                  damping);
            });
          },
          py::arg("radius"), py::arg("length"), py::arg("density"), py::arg("modes"),
          py::arg("min_mass"), py::arg("max_mass"), py::arg("samples") = 257,
          py::arg("damping") = DampingOptions{},
          "an upright flat-bottomed cylinder [m] by the closed forms")
      .def_static(
          "axisymmetric",
          [](const TankShape& shape, double density, int modes, double min_mass, double max_mass,
             int samples, const FeSettings& options, const DampingOptions& damping) {
            return PropellantTable(shape, density, min_mass, max_mass, samples, [=](double h) {
              return with_damping(fe_model(shape, h, 1.0, density, modes, options), shape, damping);
            });
          },
          py::arg("shape"), py::arg("density"), py::arg("modes"), py::arg("min_mass"),
          py::arg("max_mass"), py::arg("samples") = 33, py::arg("options") = FeSettings{},
          py::arg("damping") = DampingOptions{},
          "any axisymmetric tank by the finite-element solver (each sample a solve)")
      .def_property_readonly("mode_count", &PropellantTable::mode_count)
      .def_property_readonly("min_mass", &PropellantTable::min_mass, "[kg]")
      .def_property_readonly("max_mass", &PropellantTable::max_mass, "[kg]")
      .def_property_readonly("density", &PropellantTable::density, "[kg/m^3]")
      .def_property_readonly("shape", &PropellantTable::shape)
      .def_property_readonly("spacing", &PropellantTable::spacing, "mass spacing [kg]")
      .def_property_readonly("damped", &PropellantTable::damped)
      .def_property_readonly("damping_exponent", &PropellantTable::damping_exponent)
      .def("height", &PropellantTable::height, py::arg("m"), "fill height of liquid mass m [m]")
      .def(
          "mode",
          [](const PropellantTable& t, int n, double mass) {
            if (n < 0 || n >= t.mode_count())
              throw std::invalid_argument("PropellantTable.mode: n = " + std::to_string(n) +
                                          ": must be in [0, " + std::to_string(t.mode_count()) +
                                          ")");
            return t.mode(n, mass);
          },
          py::arg("n"), py::arg("m"), "mode n (0-based) at liquid mass m [kg], interpolated")
      .def("liquid", &PropellantTable::liquid, py::arg("m"), "the liquid at mass m [kg]")
      .def("exact", &PropellantTable::exact, py::arg("m"), py::arg("acceleration"),
           "the sampled model at h(m) and axial acceleration [m/s^2] (what is interpolated)");

  py::class_<MassProperties>(m, "MassProperties", "Mass properties with the slosh at rest.")
      .def_readonly("total_mass", &MassProperties::total_mass, "[kg]")
      .def_readonly("mass_centre", &MassProperties::mass_centre,
                    "body x of the mass centre (tank centre at 0) [m]")
      .def_readonly("pitch_inertia", &MassProperties::pitch_inertia, "about it [kg m^2]")
      .def_readonly("acceleration", &MassProperties::acceleration, "F / total_mass [m/s^2]");
  def_rest_mass_properties<MassSpringV>(m);
  def_rest_mass_properties<PendulumV>(m);
}

}  // namespace slosh::python
