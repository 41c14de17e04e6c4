// SPDX-License-Identifier: MIT
// slosh.spatial: the 3-D vehicle (docs/theory-spatial.md): a 6-DOF rigid body with spherical
// pendulums and 2-D spring-masses in several tanks, its depleting form, the plants that wrap it
// (the PID's WithAttitudeIntegral, the RateLimitedGimbal servo), its policies (PdAttitude,
// LqrPolicy, the SpatialLyapunov law through Actuated, PidAttitude, PitchPlanePolicy, any Python
// callable), simulate(), the linear analysis and the AVUM preset.
//
// Compile cost: nothing here is differentiated automatically (the spatial closed loop uses
// CVODE's difference quotients and the linear models of the wrapped plants central
// differences); the CVODE steppers of the five plants come precompiled from slosh_instances
// (instances/spatial_loops.hpp), the Vehicle's automatic-differentiation linearization and LQR
// from slosh::compiled. Policies are type-erased (spatial::Policy), so one stepper per plant
// serves built-in policies and Python callables alike.
#include <atomic>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "common.hpp"
#include "instances/spatial_loops.hpp"  // extern simulate_plant<> of the five plants
#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/excitation.hpp"
#include "slosh/spatial/gimbal.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/lqr.hpp"
#include "slosh/spatial/lyapunov.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/planar.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::python {
namespace {

namespace ss = slosh::spatial;
using SInputs = ss::Inputs<double>;
using SCommand = ss::AccelerationCommand<double>;
using GimbalV = ss::RateLimitedGimbal<ss::Vehicle>;
using PidV = ss::WithAttitudeIntegral<ss::Vehicle>;
using PidD = ss::WithAttitudeIntegral<ss::DepletingVehicle>;
using XRef = Eigen::Ref<const Eigen::VectorXd>;

// ---------------------------------------------------------------------------------------------
// Plants that wrap another: the Python object keeps the inner plant alive (the C++ wrapper holds
// a pointer to it).
// ---------------------------------------------------------------------------------------------

/// slosh.spatial.RateLimitedGimbal over a Vehicle.
struct SpGimbal {
  py::object inner;
  std::shared_ptr<const GimbalV> plant;
};

/// slosh.spatial.WithAttitudeIntegral over a Vehicle or a DepletingVehicle.
struct SpIntegral {
  py::object inner;
  std::shared_ptr<const std::variant<PidV, PidD>> plant;
};

/// Calls f(plant) with the C++ plant of a Python plant object; TypeError otherwise.
template <class F>
decltype(auto) visit_plant(const py::handle& obj, const char* who, F&& f) {
  if (py::isinstance<ss::Vehicle>(obj)) return f(obj.cast<const ss::Vehicle&>());
  if (py::isinstance<ss::DepletingVehicle>(obj)) return f(obj.cast<const ss::DepletingVehicle&>());
  if (py::isinstance<SpGimbal>(obj)) return f(*obj.cast<const SpGimbal&>().plant);
  if (py::isinstance<SpIntegral>(obj)) {
    const auto& v = *obj.cast<const SpIntegral&>().plant;
    if (const auto* p = std::get_if<PidV>(&v)) return f(*p);
    return f(std::get<PidD>(v));
  }
  throw py::type_error(std::string(who) +
                       ": the plant must be a slosh.spatial Vehicle, DepletingVehicle, "
                       "RateLimitedGimbal or WithAttitudeIntegral, not " +
                       std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
}

// ---------------------------------------------------------------------------------------------
// Policies
// ---------------------------------------------------------------------------------------------

py::array_t<double> state_array(const XRef& x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::memcpy(a.mutable_data(), x.data(), static_cast<std::size_t>(x.size()) * sizeof(double));
  return a;
}

/// A Python result as spatial inputs: a slosh.spatial.Inputs or five numbers (delta_p, delta_y,
/// M_x, M_y, M_z). Needs the GIL.
SInputs to_spatial_inputs(const py::handle& r, const char* who) {
  if (py::isinstance<SInputs>(r)) return r.cast<SInputs>();
  if (py::isinstance<py::sequence>(r) && !py::isinstance<py::str>(r) && py::len(r) == 5) {
    try {
      const auto s = r.cast<py::sequence>();
      SInputs u;
      u.delta_p = s[0].cast<double>();
      u.delta_y = s[1].cast<double>();
      for (int i = 0; i < 3; ++i) u.M(i) = s[static_cast<std::size_t>(2 + i)].cast<double>();
      return u;
    } catch (const py::cast_error&) {
    }
  }
  PyErr_SetString(PyExc_TypeError,
                  (std::string(who) +
                   " must return a slosh.spatial.Inputs or five numbers (delta_p [rad], delta_y "
                   "[rad], M_x, M_y, M_z [N m]), not " +
                   std::string(py::str(py::repr(r))))
                      .c_str());
  throw py::error_already_set();
}

/// A Python callable policy(t, x) -> Inputs as a spatial::Policy: takes the GIL for each call
/// (the run holds none), x a copy (1-D float64).
struct PySpatialPolicy {
  PyHandle fn;
  SInputs operator()(double t, const XRef& x) const {
    py::gil_scoped_acquire gil;
    const py::object r = py::reinterpret_borrow<py::object>(fn.get())(t, state_array(x));
    return to_spatial_inputs(r, "a spatial policy");
  }
};

/// A Python acceleration law law(t, x) -> AccelerationCommand, for Actuated.
struct PyLaw {
  PyHandle fn;
  SCommand operator()(double t, const XRef& x) const {
    py::gil_scoped_acquire gil;
    const py::object r = py::reinterpret_borrow<py::object>(fn.get())(t, state_array(x));
    if (!py::isinstance<SCommand>(r)) {
      PyErr_SetString(PyExc_TypeError,
                      ("an acceleration law must return a slosh.spatial.AccelerationCommand, not " +
                       std::string(py::str(py::repr(r))))
                          .c_str());
      throw py::error_already_set();
    }
    return r.cast<SCommand>();
  }
};

/// The law of an Actuated: the SpatialLyapunov law (no Python in the loop) or a callable.
struct SpatialLaw {
  std::variant<ss::SpatialLyapunov, PyLaw> law;
  template <class DX>
  SCommand operator()(double t, const Eigen::MatrixBase<DX>& x) const {
    const Eigen::VectorXd xv = x;
    return std::visit([&](const auto& l) { return l(t, xv); }, law);
  }
  bool python() const { return law.index() == 1; }
};

/// slosh.spatial.Actuated: an acceleration law through the exact inversion on a plant (a Vehicle,
/// a DepletingVehicle or a RateLimitedGimbal over a Vehicle), kept alive by `plant`.
struct SpActuated {
  using Variant = std::variant<ss::Actuated<ss::Vehicle, SpatialLaw>,
                               ss::Actuated<ss::DepletingVehicle, SpatialLaw>,
                               ss::Actuated<GimbalV, SpatialLaw>>;
  py::object plant;
  py::object law_object;
  std::shared_ptr<const Variant> actuated;
  bool python = false;

  ss::Actuation<double> actuation(double t, const Eigen::VectorXd& x) const {
    return std::visit([&](const auto& a) { return a.actuation(t, x); }, *actuated);
  }
};

/// The planar policies PitchPlanePolicy flies: a built-in physical policy (FixedInputs,
/// PdAttitude, LqrPolicy), a Limited of one, or a Python callable (t, x_planar) -> (delta, M).
struct PlanarAny {
  std::variant<PhysicalAny, LimitedAny, PyPolicyFunction> p;
  slosh::Inputs<double> operator()(double t, const Eigen::VectorXd& x) const {
    return std::visit([&](const auto& q) -> slosh::Inputs<double> { return q(t, x); }, p);
  }
};

/// slosh.spatial.PitchPlanePolicy.
struct SpPitchPlane {
  py::object planar_object;
  ss::PitchPlanePolicy<PlanarAny> policy;
  bool python = false;
};

/// A policy as the type-erased spatial::Policy; `python` when calling it runs Python code.
struct PolicyOf {
  ss::Policy fn;
  bool python = false;
};

PolicyOf policy_of(const py::handle& obj) {
  if (py::isinstance<ss::PdAttitude>(obj)) return {ss::Policy(obj.cast<ss::PdAttitude>()), false};
  if (py::isinstance<ss::LqrPolicy>(obj)) return {ss::Policy(obj.cast<ss::LqrPolicy>()), false};
  if (py::isinstance<ss::PidAttitude>(obj)) return {ss::Policy(obj.cast<ss::PidAttitude>()), false};
  if (py::isinstance<SInputs>(obj)) {
    const SInputs u = obj.cast<SInputs>();
    return {ss::Policy([u](double, const XRef&) { return u; }), false};
  }
  if (py::isinstance<SpActuated>(obj)) {
    const SpActuated& a = obj.cast<const SpActuated&>();
    std::shared_ptr<const SpActuated::Variant> act = a.actuated;
    return {ss::Policy([act](double t, const XRef& x) {
              return std::visit([&](const auto& p) { return p(t, x); }, *act);
            }),
            a.python};
  }
  if (py::isinstance<SpPitchPlane>(obj)) {
    const SpPitchPlane& p = obj.cast<const SpPitchPlane&>();
    const ss::PitchPlanePolicy<PlanarAny> pp = p.policy;
    return {ss::Policy([pp](double t, const XRef& x) { return pp(t, Eigen::VectorXd(x)); }),
            p.python};
  }
  if (py::isinstance<ss::SpatialLyapunov>(obj))
    throw py::type_error(
        "a SpatialLyapunov is an acceleration law, not a policy: fly it through "
        "slosh.spatial.Actuated(plant, law, limits)");
  if (physical_of(obj) || py::isinstance<PyLimited>(obj))
    throw py::type_error(
        "a planar policy is no spatial policy: fly it in the pitch plane through "
        "slosh.spatial.PitchPlanePolicy(policy)");
  if (PyCallable_Check(obj.ptr()) != 0)
    return {ss::Policy(PySpatialPolicy{PyHandle(obj.ptr())}), true};
  throw py::type_error(
      "a spatial policy is a slosh.spatial PdAttitude, LqrPolicy, PidAttitude, Actuated, "
      "PitchPlanePolicy or Inputs (constant), or a Python callable policy(t, x) -> Inputs; not " +
      std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
}

// ---------------------------------------------------------------------------------------------
// Runs
// ---------------------------------------------------------------------------------------------

/// slosh.spatial.Run: the trajectory and the spatial diagnostics.
struct SpRun {
  py::object trajectory;
  double max_quaternion_norm_error = 0.0;
  std::vector<double> max_excursion;
  std::vector<bool> out_of_bounds;
  double first_out_of_bounds_time = 0.0;
  Eigen::Index burned_out_tank = -1;
};

SpRun to_python_run(ss::Run r, Interval released) {
  SpRun out;
  out.max_quaternion_norm_error = r.max_quaternion_norm_error;
  out.max_excursion = std::move(r.max_excursion);
  out.out_of_bounds = std::move(r.out_of_bounds);
  out.first_out_of_bounds_time = r.first_out_of_bounds_time;
  out.burned_out_tank = r.burned_out_tank;
  out.trajectory = py::cast(PyTrajectory(std::move(r.trajectory), released));
  return out;
}

/// An Actuated inverts through the plant it was made for: flying it on another one would invert
/// with the wrong rigid rows. std::invalid_argument (ValidationError) when it is not `plant`.
void check_policy_plant(const py::handle& policy, const py::handle& plant) {
  if (py::isinstance<SpActuated>(policy) && !policy.cast<const SpActuated&>().plant.is(plant))
    throw std::invalid_argument(
        "Actuated.plant: the policy was made for another plant than the one given (it inverts "
        "through that plant's rigid rows): make it with Actuated(this plant, law)");
}

SpRun simulate_any(const py::object& plant, const py::object& policy, const Eigen::VectorXd& x0,
                   const ss::SimulationOptions& options) {
  check_policy_plant(policy, plant);
  const PolicyOf p = policy_of(policy);
  Interval released{-1.0, -1.0};
  const auto run = [&](const ss::Policy& fn) {
    return visit_plant(plant, "spatial.simulate", [&](const auto& pl) {
      const GilRelease release;  // a Python policy takes the GIL for each call
      const ReleasedInterval stamp(released);
      return ss::simulate_policy(pl, fn, x0, options);
    });
  };
  if (p.python) return to_python_run(run(p.fn), released);  // Ctrl-C: Python's, in the callable
  ss::Run r = interruptible(
      "spatial.simulate()",
      [&](const std::atomic<bool>* stop) {
        if (stop == nullptr) return run(p.fn);
        return run(ss::Policy([inner = p.fn, once = StopOnce(stop)](double t, const XRef& x) {
          once.check();
          return inner(t, x);
        }));
      },
      [](const ss::Run& done) -> const Trajectory& { return done.trajectory; });
  return to_python_run(std::move(r), released);
}

std::string vec_str(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v(i);
  s << ")";
  return s.str();
}

}  // namespace

void bind_spatial(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "spatial",
      "The 3-D vehicle (docs/theory-spatial.md): a 6-DOF rigid body with a two-axis gimbaled "
      "engine and a body moment, carrying tanks of spherical pendulums and 2-D spring-masses; "
      "its depleting form, servo and PID plants, policies, simulate(), linear analysis and the "
      "AVUM preset. State: [v (3) | w (3) | q (4) | eta (2 per element) | eta_dot]; SI units.");

  // --- Space, inputs, attitude helpers ---------------------------------------------------------
  py::class_<SInputs>(m, "Inputs",
                      "Physical inputs: gimbal angles delta_p (thrust towards +z) and delta_y "
                      "(towards +y) [rad], body moment M = (M_x, M_y, M_z) [N m]. Also a constant "
                      "policy of simulate().")
      .def(py::init([](double dp, double dy, const Eigen::Vector3d& M) {
             SInputs u;
             u.delta_p = dp;
             u.delta_y = dy;
             u.M = M;
             return u;
           }),
           py::arg("delta_p") = 0.0, py::arg("delta_y") = 0.0,
           py::arg("M") = Eigen::Vector3d::Zero().eval())
      .def_readwrite("delta_p", &SInputs::delta_p, "pitch-plane gimbal angle [rad]")
      .def_readwrite("delta_y", &SInputs::delta_y, "yaw-plane gimbal angle [rad]")
      .def_readwrite("M", &SInputs::M,
                     "body moment (roll, pitch, yaw) [N m] (assign a whole array)")
      .def("__repr__", [](const SInputs& u) {
        std::ostringstream s;
        s << "slosh.spatial.Inputs(delta_p=" << u.delta_p << ", delta_y=" << u.delta_y
          << ", M=" << vec_str(u.M) << ")";
        return s.str();
      });

  py::class_<ss::Spatial>(m, "Spatial", "The spatial state layout's constants.")
      .def_property_readonly_static("RIGID_STATES",
                                    [](py::object) { return ss::Spatial::kRigidStates; })
      .def_property_readonly_static(
          "V", [](py::object) { return ss::Spatial::kV; }, "offset of v_x (v_y, v_z follow) [m/s]")
      .def_property_readonly_static(
          "W", [](py::object) { return ss::Spatial::kW; },
          "offset of w_x (w_y, w_z follow) [rad/s]")
      .def_property_readonly_static(
          "Q", [](py::object) { return ss::Spatial::kQ; }, "offset of q_w (q_x, q_y, q_z follow)")
      .def_property_readonly_static("RIGID_NAMES", [](py::object) {
        return std::vector<std::string>(ss::Spatial::kRigidNames.begin(),
                                        ss::Spatial::kRigidNames.end());
      });

  m.def(
      "thrust_direction",
      [](double dp, double dy) -> Eigen::Vector3d { return ss::thrust_direction(dp, dy); },
      py::arg("delta_p"), py::arg("delta_y"),
      "the thrust's unit direction in body axes (cos dp cos dy, cos dp sin dy, sin dp)");
  m.def("gimbal_deflection", &ss::gimbal_deflection, py::arg("delta_p"), py::arg("delta_y"),
        "total deflection from the axis, arccos(cos dp cos dy) [rad]");
  m.def(
      "rotation",
      [](const Eigen::Vector4d& q) -> Eigen::Matrix3d { return ss::rotation<double>(q); },
      py::arg("q"), "R(q), body to inertial, of the quaternion (w, x, y, z), normalized first");
  m.def("axis_angle_quaternion", &ss::axis_angle_quaternion, py::arg("axis"), py::arg("angle"),
        "the unit quaternion of a rotation by angle [rad] about axis");
  m.def("quaternion_product", &ss::quaternion_product, py::arg("a"), py::arg("b"),
        "the Hamilton product a (x) b");
  m.def("quaternion_from_euler", &ss::quaternion_from_euler, py::arg("roll"), py::arg("pitch"),
        py::arg("yaw"), "the quaternion of yaw-pitch-roll (z-y-x) Euler angles [rad]");
  m.def("rotation_vector", &ss::rotation_vector, py::arg("q"),
        "the rotation vector (axis times angle, |.| <= pi) of q [rad]");
  m.def(
      "clamp_gimbal",
      [](double dp, double dy, double axis_limit, double cone_limit) {
        const auto [a, b] = ss::clamp_gimbal(dp, dy, axis_limit, cone_limit);
        return py::make_tuple(a, b);
      },
      py::arg("delta_p"), py::arg("delta_y"), py::arg("axis_limit"), py::arg("cone_limit"),
      "the gimbal angles limited per axis, then to the cone keeping the azimuth [rad]");
  m.def(
      "limit_gimbal",
      [](double dp, double dy, double axis_max, double cone_max) {
        const auto [a, b] = ss::limit_gimbal(dp, dy, axis_max, cone_max);
        return py::make_tuple(a, b);
      },
      py::arg("delta_p"), py::arg("delta_y"), py::arg("axis_max"), py::arg("cone_max"),
      "clamp_gimbal() as the actuator layer applies it [rad]");
  m.def("euler_angles", &ss::euler_angles, py::arg("q"),
        "(roll, pitch, yaw) z-y-x Euler angles of q [rad]");
  m.def(
      "attitude_error",
      [](const Eigen::Vector4d& q, const Eigen::Vector4d& q_ref) {
        return ss::attitude_error(q, q_ref);
      },
      py::arg("q"), py::arg("q_ref") = Eigen::Vector4d(1, 0, 0, 0).eval(),
      "(e_x twist, e_y, e_z pointing error) of q from q_ref in body axes [rad]");

  // --- Elements, tanks, vehicle ----------------------------------------------------------------
  py::enum_<ss::ElementKind>(m, "ElementKind", "The kinds of spatial slosh element.")
      .value("SPHERICAL_PENDULUM", ss::ElementKind::SphericalPendulum)
      .value("SPRING_MASS_2D", ss::ElementKind::SpringMass2D)
      .def("__str__", [](ss::ElementKind k) { return std::string(ss::to_string(k)); });
  m.def(
      "to_string", [](ss::ElementKind k) { return std::string(ss::to_string(k)); }, py::arg("kind"),
      "'spherical_pendulum' or 'spring_mass_2d'");

  py::class_<ss::SphericalPendulumParameters>(
      m, "SphericalPendulumParameters",
      "A spherical pendulum: bob mass m at hinge + a e(psi, phi), hanging towards -x.")
      .def(py::init([](double m_, double a, double I, double eps, const Eigen::Vector3d& hinge) {
             return ss::SphericalPendulumParameters{m_, I, a, eps, hinge};
           }),
           py::arg("m"), py::arg("a"), py::arg("I") = 0.0, py::arg("epsilon") = 0.0,
           py::arg("hinge") = Eigen::Vector3d::Zero().eval())
      .def_readwrite("m", &ss::SphericalPendulumParameters::m, "bob mass [kg], > 0")
      .def_readwrite("I", &ss::SphericalPendulumParameters::I,
                     "rod-bob inertia about the bob, perpendicular to the rod [kg m^2], >= 0")
      .def_readwrite("a", &ss::SphericalPendulumParameters::a, "rod length [m], > 0")
      .def_readwrite("epsilon", &ss::SphericalPendulumParameters::epsilon,
                     "hinge damping coefficient [N m s/rad], >= 0")
      .def_readwrite("hinge", &ss::SphericalPendulumParameters::hinge,
                     "hinge position relative to the tank's centre, body axes [m]")
      .def(
          "validate",
          [](const ss::SphericalPendulumParameters& p, const std::string& field) {
            ss::validate(p, field);
          },
          py::arg("field") = "pendulum", "ValidationError naming the field unless valid");
  m.attr("MAX_PHI") = ss::kMaxPhi;
  m.attr("MAX_ELEMENTS") = ss::kMaxElements;

  py::class_<ss::SpringMass2DParameters>(
      m, "SpringMass2DParameters",
      "A 2-D spring-mass: mass m at rest + (0, s_y, s_z) held by springs k_z, k_y.")
      .def(py::init([](double m_, double k_z, double k_y, double c_z, double c_y, double I,
                       const Eigen::Vector3d& rest) {
             return ss::SpringMass2DParameters{m_, k_z, k_y, c_z, c_y, I, rest};
           }),
           py::arg("m"), py::arg("k_z"), py::arg("k_y"), py::arg("c_z") = 0.0, py::arg("c_y") = 0.0,
           py::arg("I") = 0.0, py::arg("rest") = Eigen::Vector3d::Zero().eval())
      .def_readwrite("m", &ss::SpringMass2DParameters::m, "modal mass [kg], > 0")
      .def_readwrite("k_z", &ss::SpringMass2DParameters::k_z, "stiffness along z [N/m], > 0")
      .def_readwrite("k_y", &ss::SpringMass2DParameters::k_y, "stiffness along y [N/m], > 0")
      .def_readwrite("c_z", &ss::SpringMass2DParameters::c_z, "damping along z [N s/m], >= 0")
      .def_readwrite("c_y", &ss::SpringMass2DParameters::c_y, "damping along y [N s/m], >= 0")
      .def_readwrite("I", &ss::SpringMass2DParameters::I,
                     "lateral inertia of the modal mass [kg m^2], >= 0")
      .def_readwrite("rest", &ss::SpringMass2DParameters::rest,
                     "rest position relative to the tank's centre, body axes [m]")
      .def(
          "validate",
          [](const ss::SpringMass2DParameters& p, const std::string& field) {
            ss::validate(p, field);
          },
          py::arg("field") = "spring", "ValidationError naming the field unless valid");

  py::class_<ss::Element>(m, "Element",
                          "One slosh element: make_pendulum(p) or make_spring_mass(p).")
      .def_static("make_pendulum", &ss::Element::make_pendulum, py::arg("parameters"))
      .def_static("make_spring_mass", &ss::Element::make_spring_mass, py::arg("parameters"))
      .def_readwrite("kind", &ss::Element::kind)
      .def_readwrite("pendulum", &ss::Element::pendulum, "the parameters of a SPHERICAL_PENDULUM")
      .def_readwrite("spring", &ss::Element::spring, "the parameters of a SPRING_MASS_2D")
      .def("mass", &ss::Element::mass, "the moving mass [kg]")
      .def(
          "names",
          [](const ss::Element& e) {
            const auto n = e.names();
            return py::make_tuple(std::string(n[0]), std::string(n[1]));
          },
          "column prefixes of its two coordinates")
      .def(
          "validate",
          [](const ss::Element& e, const std::string& field) { ss::validate(e, field); },
          py::arg("field") = "element", "ValidationError naming the field unless valid")
      .def("__repr__", [](const ss::Element& e) {
        return "<slosh.spatial.Element " + std::string(ss::to_string(e.kind)) +
               ", m = " + std::to_string(e.mass()) + " kg>";
      });

  py::class_<ss::RigidBody>(m, "RigidBody",
                            "The dry vehicle; positions are body points from the reference "
                            "point O (x along the axis, the thrust at zero gimbal).")
      .def(py::init([](double m_, const Eigen::Matrix3d& inertia, const Eigen::Vector3d& centre,
                       double F, const Eigen::Vector3d& engine) {
             return ss::RigidBody{m_, inertia, centre, F, engine};
           }),
           py::arg("m"), py::arg("inertia"), py::arg("centre") = Eigen::Vector3d::Zero().eval(),
           py::arg("F") = 0.0, py::arg("engine") = Eigen::Vector3d::Zero().eval())
      .def_readwrite("m", &ss::RigidBody::m, "dry mass [kg], > 0")
      .def_readwrite("inertia", &ss::RigidBody::inertia,
                     "inertia tensor about the dry mass centre, body axes [kg m^2]")
      .def_readwrite("centre", &ss::RigidBody::centre, "dry mass centre [m]")
      .def_readwrite("F", &ss::RigidBody::F, "thrust magnitude [N]")
      .def_readwrite("engine", &ss::RigidBody::engine, "gimbal point (where thrust acts) [m]");

  py::class_<ss::FixedMass>(m, "FixedMass", "A tank's fuel that does not slosh.")
      .def(py::init([](double m0, const Eigen::Vector3d& position, const Eigen::Matrix3d& inertia) {
             return ss::FixedMass{m0, position, inertia};
           }),
           py::arg("m0") = 0.0, py::arg("position") = Eigen::Vector3d::Zero().eval(),
           py::arg("inertia") = Eigen::Matrix3d::Zero().eval())
      .def_readwrite("m0", &ss::FixedMass::m0, "mass [kg], >= 0")
      .def_readwrite("position", &ss::FixedMass::position, "relative to the tank's centre [m]")
      .def_readwrite("inertia", &ss::FixedMass::inertia,
                     "inertia tensor about its own centre, body axes [kg m^2]");

  py::class_<ss::Tank>(m, "Tank", "A tank: centre, fixed mass and slosh elements.")
      .def(py::init([](std::string name, const Eigen::Vector3d& centre, const ss::FixedMass& fixed,
                       std::vector<ss::Element> elements) {
             return ss::Tank{std::move(name), centre, fixed, std::move(elements)};
           }),
           py::arg("name") = "tank", py::arg("centre") = Eigen::Vector3d::Zero().eval(),
           py::arg("fixed") = ss::FixedMass{}, py::arg("elements") = std::vector<ss::Element>{})
      .def_readwrite("name", &ss::Tank::name)
      .def_readwrite("centre", &ss::Tank::centre, "tank centre, body point [m]")
      .def_readwrite("fixed", &ss::Tank::fixed, "non-sloshing fuel")
      .def_property(
          "elements", [](const ss::Tank& t) { return py::tuple(py::cast(t.elements)); },
          [](ss::Tank& t, std::vector<ss::Element> e) { t.elements = std::move(e); },
          "the slosh elements in state order (a tuple of copies: assign a whole list)");
  m.def("tank_from_model", &ss::tank_from_model, py::arg("model"), py::arg("centre"),
        py::arg("x_bottom"), py::arg("kind"), py::arg("name") = "tank",
        py::arg("zeta") = std::vector<double>{},
        "A Tank of a tank's equivalent model (slosh.tanks.EquivalentModel) whose axis is along "
        "body x through `centre` [m], bottom at x_bottom [m] from it; each mode one element of "
        "`kind`, damping ratio zeta (empty: the model's).");
  m.def("planar_tank", &ss::planar_tank, py::arg("fixed"),
        "the tank of a planar fixed mass (slosh.FixedMass)");

  py::class_<ss::Momentum>(m, "Momentum", "Momenta of the whole vehicle.")
      .def_readonly("body", &ss::Momentum::body, "linear momentum, body axes [kg m/s]")
      .def_readonly("inertial", &ss::Momentum::inertial, "linear momentum, inertial axes [kg m/s]")
      .def_readonly("angular_body", &ss::Momentum::angular_body,
                    "angular momentum about the mass centre, body axes [kg m^2/s]")
      .def_readonly("angular_inertial", &ss::Momentum::angular_inertial,
                    "angular momentum about the mass centre, inertial axes [kg m^2/s]");

  py::class_<ss::RigidRows<double>>(
      m, "RigidRows",
      "S nu_dot = [f; r_E x f + M] + c for nu = [v, w], the slosh accelerations eliminated")
      .def_readonly("S", &ss::RigidRows<double>::S, "6 x 6, symmetric positive definite")
      .def_readonly("c", &ss::RigidRows<double>::c, "velocity products, springs, dampers (6)")
      .def_readonly("F", &ss::RigidRows<double>::F, "thrust [N]")
      .def_readonly("engine", &ss::RigidRows<double>::engine, "gimbal point [m]");

  const auto derivative_of = [](const auto& plant, double t, const Eigen::VectorXd& x,
                                const SInputs& u) {
    plant.check_state(x, "x");
    Eigen::VectorXd xdot(plant.state_size());
    ss::detail::plant_rhs(plant, t, x, u, xdot);
    return xdot;
  };

  py::class_<ss::Vehicle>(
      m, "Vehicle",
      "The spatial vehicle: RigidBody and tanks. Immutable (build a new one to change it).")
      .def(py::init<ss::RigidBody, std::vector<ss::Tank>>(), py::arg("body"), py::arg("tanks"))
      .def_property_readonly("body", &ss::Vehicle::body, py::return_value_policy::copy)
      .def_property_readonly("tanks",
                             [](const ss::Vehicle& v) { return py::tuple(py::cast(v.tanks())); })
      .def_property_readonly("element_count", &ss::Vehicle::element_count)
      .def_property_readonly("coordinate_count", &ss::Vehicle::coordinate_count)
      .def_property_readonly("state_size", &ss::Vehicle::state_size, "10 + 4 element_count")
      .def_property_readonly("mass", &ss::Vehicle::mass, "total mass [kg]")
      .def_property_readonly("state_names", &ss::Vehicle::state_names,
                             "v_x .. q_z, the elements' coordinates (psi_n, phi_n or s_z_n, "
                             "s_y_n), their rates (_dot)")
      .def("element", &ss::Vehicle::element, py::arg("k"), "element k (0-based, state order)")
      .def("tank_of", &ss::Vehicle::tank_of, py::arg("k"), "the tank index of element k")
      .def("rest_state", &ss::Vehicle::rest_state,
           py::arg("q") = Eigen::Vector4d(1, 0, 0, 0).eval(),
           "the state at rest with attitude q (w, x, y, z)")
      .def(
          "check_state",
          [](const ss::Vehicle& v, const Vec<"x">& x, const std::string& what) {
            v.check_state(x.value, what);
          },
          py::arg("x"), py::arg("name") = "state",
          "ValidationError unless x is a valid state (size, finite, |q| near 1, |phi| < 85 deg)")
      .def(
          "derivative",
          [derivative_of](const ss::Vehicle& v, const Vec<"x">& x, const SInputs& u) {
            return derivative_of(v, 0.0, x.value, u);
          },
          py::arg("x"), py::arg("u") = SInputs{}, "xdot = f(x, u)")
      .def(
          "rigid_rows",
          [](const ss::Vehicle& v, const Vec<"x">& x) { return v.rigid_rows(x.value); },
          py::arg("x"))
      .def(
          "mass_matrix",
          [](const ss::Vehicle& v, const Vec<"x">& x) -> Eigen::MatrixXd {
            v.check_state(x.value, "x");
            return v.mass_matrix(x.value);
          },
          py::arg("x"), "M(eta) over [v, w, eta_dot], symmetric positive definite")
      .def("kinetic_energy", &ss::Vehicle::kinetic_energy, py::arg("x"), "T [J]")
      .def("potential_energy", &ss::Vehicle::potential_energy, py::arg("x"), "U [J]")
      .def("energy", &ss::Vehicle::energy, py::arg("x"), "E = T + U [J]")
      .def("dissipation", &ss::Vehicle::dissipation, py::arg("x"), "dampers' power [W], >= 0")
      .def("input_power", &ss::Vehicle::input_power, py::arg("x"), py::arg("u"),
           "power of thrust and moment [W]")
      .def("power", &ss::Vehicle::power, py::arg("x"), py::arg("u"),
           "dE/dt = input_power - dissipation [W]")
      .def("mass_centre", &ss::Vehicle::mass_centre, py::arg("x"), "body axes [m]")
      .def("momentum", &ss::Vehicle::momentum, py::arg("x"))
      .def("excursion", &ss::Vehicle::excursion, py::arg("x"), py::arg("k"),
           "element k's swing angle [rad] (pendulum) or displacement [m] (spring-mass)")
      .def("__repr__", [](const ss::Vehicle& v) {
        return "<slosh.spatial.Vehicle: " + std::to_string(v.tanks().size()) + " tanks, " +
               std::to_string(v.element_count()) + " elements, m = " + std::to_string(v.mass()) +
               " kg>";
      });

  py::class_<EquivalentMode>(parent, "EquivalentMode",
                             "One lateral mode of a tank's equivalent model in body axes (what "
                             "the tank solvers hand an element kind), SI units.")
      .def(py::init([](double mass, double stiffness, double omega, double position, double length,
                       double hinge, double zeta, double zeta_amplitude) {
             return EquivalentMode{mass,   stiffness, omega, position,
                                   length, hinge,     zeta,  zeta_amplitude};
           }),
           py::arg("mass"), py::arg("stiffness"), py::arg("omega"), py::arg("position"),
           py::arg("length"), py::arg("hinge"), py::arg("zeta") = 0.0,
           py::arg("zeta_amplitude") = 0.0)
      .def_readwrite("mass", &EquivalentMode::mass, "modal mass m_n [kg]")
      .def_readwrite("stiffness", &EquivalentMode::stiffness, "k_n = m_n omega_n^2 [N/m]")
      .def_readwrite("omega", &EquivalentMode::omega, "natural frequency [rad/s]")
      .def_readwrite("position", &EquivalentMode::position, "body x of the modal mass [m]")
      .def_readwrite("length", &EquivalentMode::length, "pendulum length a / omega_n^2 [m]")
      .def_readwrite("hinge", &EquivalentMode::hinge, "body x of the pendulum hinge [m]")
      .def_readwrite("zeta", &EquivalentMode::zeta, "damping ratio [1]")
      .def_readwrite("zeta_amplitude", &EquivalentMode::zeta_amplitude,
                     "amplitude coefficient of the damping ratio [m^-1/2]");
  m.def(
      "from_planar", [](const PendulumMode& p) { return ss::from_planar(p); }, py::arg("mode"),
      "the spherical pendulum of a planar pendulum mode (slosh.PendulumMode)");
  m.def(
      "from_planar", [](const MassSpringMode& p) { return ss::from_planar(p); }, py::arg("mode"),
      "the isotropic 2-D spring-mass of a planar mass-spring mode (slosh.MassSpringMode)");
  m.def(
      "from_planar",
      [](const slosh::RigidBody& b, double roll_inertia) {
        return ss::from_planar(b, roll_inertia);
      },
      py::arg("body"), py::arg("roll_inertia"),
      "the dry body of a planar one with roll inertia [kg m^2] (pitch and yaw inertia I)");
  m.def(
      "from_planar",
      [](const MassSpringParameters& p, double roll_inertia) {
        return ss::from_planar(p, roll_inertia);
      },
      py::arg("parameters"), py::arg("roll_inertia"),
      "the spatial Vehicle of planar mass-spring parameters: one tank, its modes as 2-D "
      "spring-masses; in the pitch plane it is the planar vehicle exactly");
  m.def(
      "from_planar",
      [](const PendulumParameters& p, double roll_inertia) {
        return ss::from_planar(p, roll_inertia);
      },
      py::arg("parameters"), py::arg("roll_inertia"),
      "the spatial Vehicle of planar pendulum parameters: one tank, its modes as spherical "
      "pendulums");
  m.def("pendulum_from_equivalent_mode", &ss::pendulum_from_equivalent_mode, py::arg("mode"),
        "the spherical pendulum of a tank's equivalent mode (slosh.EquivalentMode)");
  m.def("spring_mass_from_equivalent_mode", &ss::spring_mass_from_equivalent_mode, py::arg("mode"),
        "the 2-D spring-mass of a tank's equivalent mode");

  // --- Depletion -------------------------------------------------------------------------------
  py::class_<ss::DepletingTank>(m, "DepletingTank",
                                "A draining tank: axis along body x, bottom at `bottom`, liquid "
                                "from a tanks.PropellantTable, outflow tanks.PropellantFlow.")
      .def(py::init<std::string, Eigen::Vector3d, tanks::PropellantTable, tanks::PropellantFlow,
                    ss::ElementKind>(),
           py::arg("name"), py::arg("bottom"), py::arg("table"), py::arg("flow"),
           py::arg("kind") = ss::ElementKind::SphericalPendulum)
      .def_readwrite("name", &ss::DepletingTank::name)
      .def_readwrite("bottom", &ss::DepletingTank::bottom, "body point of the tank bottom [m]")
      .def_readwrite("table", &ss::DepletingTank::table)
      .def_readwrite("flow", &ss::DepletingTank::flow)
      .def_readwrite("kind", &ss::DepletingTank::kind)
      .def_readwrite("modes", &ss::DepletingTank::modes, "modes kept as elements; 0: all")
      .def_readwrite("zeta", &ss::DepletingTank::zeta,
                     "damping ratios: empty (the table's), one for all, or one per mode")
      .def_readwrite("residual_mass", &ss::DepletingTank::residual_mass,
                     "burn-out mass [kg]; NaN: the table's min_mass plus one spacing");
  py::class_<ss::DepletionOptions>(m, "DepletionOptions")
      .def(py::init([](bool jet) { return ss::DepletionOptions{jet}; }),
           py::arg("jet_damping") = true)
      .def_readwrite("jet_damping", &ss::DepletionOptions::jet_damping,
                     "include the draining streams' jet damping");
  py::class_<ss::DepletingVehicle>(
      m, "DepletingVehicle",
      "The spatial vehicle with its propellant draining: state = the vehicle's, then m_F of "
      "each draining tank [kg]. Runs end at the first burn-out.")
      .def(py::init<ss::RigidBody, std::vector<ss::DepletingTank>, std::vector<ss::Tank>,
                    ss::DepletionOptions>(),
           py::arg("dry"), py::arg("tanks"), py::arg("fixed_tanks") = std::vector<ss::Tank>{},
           py::arg("options") = ss::DepletionOptions{})
      .def_property_readonly("dry_body", &ss::DepletingVehicle::dry_body,
                             py::return_value_policy::copy)
      .def_property_readonly(
          "tanks", [](const ss::DepletingVehicle& v) { return py::tuple(py::cast(v.tanks())); })
      .def_property_readonly(
          "fixed_tanks",
          [](const ss::DepletingVehicle& v) { return py::tuple(py::cast(v.fixed_tanks())); })
      .def_property_readonly("options", &ss::DepletingVehicle::options,
                             py::return_value_policy::copy)
      .def_property_readonly("tank_count", &ss::DepletingVehicle::tank_count)
      .def_property_readonly("element_count", &ss::DepletingVehicle::element_count)
      .def_property_readonly("coordinate_count", &ss::DepletingVehicle::coordinate_count)
      .def_property_readonly("vehicle_state_size", &ss::DepletingVehicle::vehicle_state_size)
      .def_property_readonly("state_size", &ss::DepletingVehicle::state_size)
      .def_property_readonly("state_names", &ss::DepletingVehicle::state_names)
      .def("mass_index", &ss::DepletingVehicle::mass_index, py::arg("i"))
      .def("residual_mass", &ss::DepletingVehicle::residual_mass, py::arg("i"), "[kg]")
      .def("element", &ss::DepletingVehicle::element, py::arg("k"))
      .def(
          "vehicle_state",
          [](const ss::DepletingVehicle& v, const Vec<"x">& x) -> Eigen::VectorXd {
            v.check_state(x.value, "x");
            return v.vehicle_state(x.value);
          },
          py::arg("x"))
      .def(
          "liquid_masses",
          [](const ss::DepletingVehicle& v, const Vec<"x">& x) -> Eigen::VectorXd {
            v.check_state(x.value, "x");
            return v.liquid_masses(x.value);
          },
          py::arg("x"), "[kg]")
      .def(
          "initial_state",
          [](const ss::DepletingVehicle& v, const Vec<"x0">& x0,
             const Vec<"liquid_masses">& masses) {
            return v.initial_state(x0.value, masses.value);
          },
          py::arg("x0"), py::arg("liquid_masses"))
      .def("full_masses", &ss::DepletingVehicle::full_masses, "[kg]")
      .def(
          "check_state",
          [](const ss::DepletingVehicle& v, const Vec<"x">& x, const std::string& what) {
            v.check_state(x.value, what);
          },
          py::arg("x"), py::arg("name") = "state")
      .def("vehicle_at", &ss::DepletingVehicle::vehicle_at, py::arg("liquid_masses"),
           "the constant-mass Vehicle at these liquid masses [kg]")
      .def("acceleration", &ss::DepletingVehicle::acceleration, py::arg("liquid_masses"),
           "F / M [m/s^2]")
      .def("total_mass", &ss::DepletingVehicle::total_mass, py::arg("liquid_masses"), "[kg]")
      .def(
          "derivative",
          [derivative_of](const ss::DepletingVehicle& v, double t, const Vec<"x">& x,
                          const SInputs& u) { return derivative_of(v, t, x.value, u); },
          py::arg("t"), py::arg("x"), py::arg("u") = SInputs{})
      .def(
          "rigid_rows",
          [](const ss::DepletingVehicle& v, double t, const Vec<"x">& x) {
            return v.rigid_rows(t, x.value);
          },
          py::arg("t"), py::arg("x"))
      .def("energy", &ss::DepletingVehicle::energy, py::arg("x"), "[J]")
      .def("power", &ss::DepletingVehicle::power, py::arg("t"), py::arg("x"), py::arg("u"),
           "dE/dt [W], with the energy the leaving propellant carries")
      .def("momentum", &ss::DepletingVehicle::momentum, py::arg("x"))
      .def("excursion", &ss::DepletingVehicle::excursion, py::arg("x"), py::arg("k"));

  py::class_<ss::PidAxisGains>(m, "PidAxisGains", "command = -(kp e + ki z + kd w)")
      .def(py::init([](double kp, double ki, double kd) {
             return ss::PidAxisGains{kp, ki, kd};
           }),
           py::arg("kp") = 0.0, py::arg("ki") = 0.0, py::arg("kd") = 0.0)
      .def_readwrite("kp", &ss::PidAxisGains::kp, "[input per rad]")
      .def_readwrite("ki", &ss::PidAxisGains::ki, "[input per (rad s)]")
      .def_readwrite("kd", &ss::PidAxisGains::kd, "[input per (rad/s)]");
  auto pid_law = py::class_<ss::SpatialPidLaw>(m, "SpatialPidLaw",
                                               "The PID's arithmetic (pitch, yaw gimbal; roll "
                                               "moment) with back-calculation anti-windup.");
  py::class_<ss::SpatialPidLaw::Evaluation>(pid_law, "Evaluation")
      .def_readonly("inputs", &ss::SpatialPidLaw::Evaluation::inputs, "the limited inputs")
      .def_readonly("command", &ss::SpatialPidLaw::Evaluation::command,
                    "(u_p, u_y) before the limits [rad]")
      .def_readonly("roll_command", &ss::SpatialPidLaw::Evaluation::roll_command, "[N m]")
      .def_readonly("rate", &ss::SpatialPidLaw::Evaluation::rate, "(z_y', z_z', z_x') [rad]");
  pid_law
      .def(py::init([](ss::PidAxisGains pitch, ss::PidAxisGains yaw, ss::PidAxisGains roll,
                       double gimbal_max, double moment_max, double tracking_time,
                       const Eigen::Vector4d& q_ref) {
             ss::SpatialPidLaw l{pitch, yaw, roll, gimbal_max, moment_max, tracking_time, q_ref};
             l.validate();
             return l;
           }),
           py::arg("pitch"), py::arg("yaw"), py::arg("roll") = ss::PidAxisGains{},
           py::arg("gimbal_max") = std::numbers::pi / 2,
           py::arg("moment_max") = std::numeric_limits<double>::infinity(),
           py::arg("tracking_time") = std::numeric_limits<double>::infinity(),
           py::arg("q_ref") = Eigen::Vector4d(1, 0, 0, 0).eval())
      .def_readwrite("pitch", &ss::SpatialPidLaw::pitch)
      .def_readwrite("yaw", &ss::SpatialPidLaw::yaw)
      .def_readwrite("roll", &ss::SpatialPidLaw::roll, "[N m per rad, per (rad s), per (rad/s)]")
      .def_readwrite("gimbal_max", &ss::SpatialPidLaw::gimbal_max, "[rad]")
      .def_readwrite("moment_max", &ss::SpatialPidLaw::moment_max, "|M_x| bound [N m]")
      .def_readwrite("tracking_time", &ss::SpatialPidLaw::tracking_time,
                     "anti-windup T_t [s] (inf: none)")
      .def_readwrite("q_ref", &ss::SpatialPidLaw::q_ref, "reference attitude")
      .def("validate", &ss::SpatialPidLaw::validate)
      .def("integral_count", &ss::SpatialPidLaw::integral_count)
      .def(
          "evaluate",
          [](const ss::SpatialPidLaw& l, const Vec<"xv">& xv, const Eigen::Vector3d& z) {
            return l.evaluate(xv.value, z);
          },
          py::arg("xv"), py::arg("z"));

  // --- Wrapped plants --------------------------------------------------------------------------
  py::class_<SpGimbal>(m, "RateLimitedGimbal",
                       "A two-axis gimbal servo (time constant tau, rate limit rate_max) in "
                       "front of a Vehicle: the plant's state is the vehicle's, then "
                       "delta_p_gimbal, delta_y_gimbal [rad]; the policy's angles are commands.")
      .def(py::init([](const py::object& inner, double rate_max, double tau) {
             if (!py::isinstance<ss::Vehicle>(inner))
               throw py::type_error(
                   "spatial.RateLimitedGimbal: the inner plant must be a slosh.spatial.Vehicle "
                   "(a servo over a DepletingVehicle is C++ only: its closed loop is not "
                   "compiled into the module)");
             return SpGimbal{inner, std::make_shared<const GimbalV>(
                                        inner.cast<const ss::Vehicle&>(), rate_max, tau)};
           }),
           py::arg("inner"), py::arg("rate_max"), py::arg("tau") = 0.05,
           "rate_max [rad/s], > 0 (inf: none); tau [s], > 0")
      .def_property_readonly("vehicle", [](const SpGimbal& g) { return g.inner; })
      .def_property_readonly("rate_max", [](const SpGimbal& g) { return g.plant->rate_max(); })
      .def_property_readonly("tau", [](const SpGimbal& g) { return g.plant->tau(); })
      .def_property_readonly("state_size", [](const SpGimbal& g) { return g.plant->state_size(); })
      .def_property_readonly("gimbal_index",
                             [](const SpGimbal& g) { return g.plant->gimbal_index(); })
      .def_property_readonly("state_names",
                             [](const SpGimbal& g) { return g.plant->state_names(); })
      .def(
          "initial_state",
          [](const SpGimbal& g, const Vec<"xv">& xv, double dp, double dy) {
            return g.plant->initial_state(xv.value, dp, dy);
          },
          py::arg("xv"), py::arg("delta_p0") = 0.0, py::arg("delta_y0") = 0.0)
      .def(
          "check_state",
          [](const SpGimbal& g, const Vec<"x">& x, const std::string& what) {
            g.plant->check_state(x.value, what);
          },
          py::arg("x"), py::arg("name") = "state")
      .def(
          "derivative",
          [derivative_of](const SpGimbal& g, const Vec<"x">& x, const SInputs& u) {
            return derivative_of(*g.plant, 0.0, x.value, u);
          },
          py::arg("x"), py::arg("u") = SInputs{})
      .def(
          "energy", [](const SpGimbal& g, const Vec<"x">& x) { return g.plant->energy(x.value); },
          py::arg("x"), "the vehicle's [J]");

  const auto integral = [](const SpIntegral& p, auto&& f) {
    return std::visit([&](const auto& q) { return f(q); }, *p.plant);
  };
  const auto make_integral = [](const py::object& inner, const ss::SpatialPidLaw& law) {
    if (py::isinstance<ss::Vehicle>(inner))
      return SpIntegral{inner, std::make_shared<const std::variant<PidV, PidD>>(
                                   PidV(inner.cast<const ss::Vehicle&>(), law))};
    if (py::isinstance<ss::DepletingVehicle>(inner))
      return SpIntegral{inner, std::make_shared<const std::variant<PidV, PidD>>(
                                   PidD(inner.cast<const ss::DepletingVehicle&>(), law))};
    throw py::type_error(
        "spatial.WithAttitudeIntegral: the inner plant must be a slosh.spatial Vehicle or "
        "DepletingVehicle (over a RateLimitedGimbal it is C++ only: that closed loop is not "
        "compiled into the module)");
  };
  py::class_<SpIntegral>(m, "WithAttitudeIntegral",
                         "The plant of a PID law: the inner plant's state, then the pointing-"
                         "error integrals z_y, z_z (and z_x with a roll integral) [rad s].")
      .def(py::init(make_integral), py::arg("inner"), py::arg("law"))
      .def_property_readonly("vehicle", [](const SpIntegral& p) { return p.inner; })
      .def_property_readonly("law",
                             [integral](const SpIntegral& p) {
                               return integral(p, [](const auto& q) { return q.law(); });
                             })
      .def_property_readonly("state_size",
                             [integral](const SpIntegral& p) {
                               return integral(p, [](const auto& q) { return q.state_size(); });
                             })
      .def_property_readonly("integral_index",
                             [integral](const SpIntegral& p) {
                               return integral(p, [](const auto& q) { return q.integral_index(); });
                             })
      .def_property_readonly("integral_count",
                             [integral](const SpIntegral& p) {
                               return integral(p, [](const auto& q) { return q.integral_count(); });
                             })
      .def_property_readonly("state_names",
                             [integral](const SpIntegral& p) {
                               return integral(p, [](const auto& q) { return q.state_names(); });
                             })
      .def(
          "initial_state",
          [integral](const SpIntegral& p, const Vec<"xv">& xv, const std::optional<Vec<"z0">>& z0) {
            return integral(p, [&](const auto& q) {
              return q.initial_state(xv.value, z0 ? z0->value : Eigen::VectorXd());
            });
          },
          py::arg("xv"), py::arg("z0") = py::none())
      .def(
          "check_state",
          [integral](const SpIntegral& p, const Vec<"x">& x, const std::string& what) {
            integral(p, [&](const auto& q) {
              q.check_state(x.value, what);
              return 0;
            });
          },
          py::arg("x"), py::arg("name") = "state")
      .def(
          "derivative",
          [integral, derivative_of](const SpIntegral& p, double t, const Vec<"x">& x,
                                    const SInputs& u) {
            return integral(p, [&](const auto& q) { return derivative_of(q, t, x.value, u); });
          },
          py::arg("t"), py::arg("x"), py::arg("u") = SInputs{})
      .def(
          "energy",
          [integral](const SpIntegral& p, const Vec<"x">& x) {
            return integral(p, [&](const auto& q) { return q.energy(x.value); });
          },
          py::arg("x"), "the inner plant's [J]");

  // --- Actuator layer --------------------------------------------------------------------------
  py::class_<SCommand>(m, "AccelerationCommand",
                       "What an acceleration law commands: a_y, a_z [m/s^2] (lateral inertial "
                       "acceleration of O), alpha [rad/s^2] (w_dot), body axes.")
      .def(py::init([](double a_y, double a_z, const Eigen::Vector3d& alpha) {
             SCommand c;
             c.a_y = a_y;
             c.a_z = a_z;
             c.alpha = alpha;
             return c;
           }),
           py::arg("a_y") = 0.0, py::arg("a_z") = 0.0,
           py::arg("alpha") = Eigen::Vector3d::Zero().eval())
      .def_readwrite("a_y", &SCommand::a_y, "[m/s^2]")
      .def_readwrite("a_z", &SCommand::a_z, "[m/s^2]")
      .def_readwrite("alpha", &SCommand::alpha, "[rad/s^2]");
  py::class_<ss::Inversion<double>>(m, "Inversion", "The exact inversion of a command.")
      .def_readonly("inputs", &ss::Inversion<double>::inputs)
      .def_readonly("vx_dot", &ss::Inversion<double>::vx_dot, "the resulting v_x_dot [m/s^2]")
      .def_readonly("discriminant", &ss::Inversion<double>::discriminant,
                    "< 0: no thrust direction realizes the lateral command")
      .def_readonly("feasible", &ss::Inversion<double>::feasible);
  m.def(
      "invert_acceleration",
      [](const ss::RigidRows<double>& rows, const Vec<"x">& x, const SCommand& cmd) {
        return ss::invert_acceleration(rows, x.value, cmd);
      },
      py::arg("rows"), py::arg("x"), py::arg("command"),
      "gimbal angles and moment that realize the command at the state (its rigid rows)");
  m.def(
      "moment_for_attitude",
      [](const ss::RigidRows<double>& rows, double dp, double dy, const Eigen::Vector3d& alpha) {
        return Eigen::Vector3d(ss::moment_for_attitude(rows, dp, dy, alpha));
      },
      py::arg("rows"), py::arg("delta_p"), py::arg("delta_y"), py::arg("alpha"),
      "the body moment [N m] giving alpha [rad/s^2] with the gimbal at (delta_p, delta_y)");
  py::class_<ss::ActuatorLimits>(m, "ActuatorLimits",
                                 "Gimbal per-axis and cone limits [rad], moment bounds [N m].")
      .def(py::init([](double axis_max, double cone_max, const Eigen::Vector3d& moment_max) {
             ss::ActuatorLimits l{axis_max, cone_max, moment_max};
             ss::validate(l);
             return l;
           }),
           py::arg("axis_max") = std::numbers::pi / 2, py::arg("cone_max") = std::numbers::pi / 2,
           py::arg("moment_max") =
               Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()).eval())
      .def_readwrite("axis_max", &ss::ActuatorLimits::axis_max, "|delta_p|, |delta_y| bound [rad]")
      .def_readwrite("cone_max", &ss::ActuatorLimits::cone_max, "total deflection bound [rad]")
      .def_readwrite("moment_max", &ss::ActuatorLimits::moment_max,
                     "|M_x|, |M_y|, |M_z| bounds [N m] (inf: none)")
      .def("validate", [](const ss::ActuatorLimits& l) { ss::validate(l); });
  py::class_<ss::Actuation<double>>(m, "Actuation", "The actuated inputs of a command.")
      .def_readonly("inputs", &ss::Actuation<double>::inputs, "what the actuators apply")
      .def_readonly("exact", &ss::Actuation<double>::exact, "the unlimited inversion")
      .def_readonly("gimbal_limited", &ss::Actuation<double>::gimbal_limited)
      .def_property_readonly("moment_limited",
                             [](const ss::Actuation<double>& a) {
                               return py::make_tuple(a.moment_limited[0], a.moment_limited[1],
                                                     a.moment_limited[2]);
                             })
      .def("feasible", &ss::Actuation<double>::feasible)
      .def("limited", &ss::Actuation<double>::limited);
  m.def(
      "actuate",
      [](const ss::RigidRows<double>& rows, const Vec<"x">& x, const SCommand& cmd,
         const ss::ActuatorLimits& limits) {
        ss::validate(limits);
        return ss::actuate(rows, x.value, cmd, limits);
      },
      py::arg("rows"), py::arg("x"), py::arg("command"), py::arg("limits"),
      "invert_acceleration() within the limits (attitude priority)");

  py::class_<ss::SpatialLyapunov>(
      m, "SpatialLyapunov",
      "The thesis's mass-spring Lyapunov law (errata C1) in three axes: an acceleration law for "
      "Actuated.")
      .def(py::init<MassSpringLyapunovGains, const Eigen::Vector4d&>(),
           py::arg("gains") = thesis_mass_spring_gains(),
           py::arg("q_ref") = Eigen::Vector4d(1, 0, 0, 0).eval())
      .def(
          "__call__",
          [](const ss::SpatialLyapunov& l, double t, const Vec<"x">& x) { return l(t, x.value); },
          py::arg("t"), py::arg("x"))
      .def(
          "phi", [](const ss::SpatialLyapunov& l, const Vec<"x">& x) { return l.phi(x.value); },
          py::arg("x"), "attitude error [rad]")
      .def(
          "V", [](const ss::SpatialLyapunov& l, const Vec<"x">& x) { return l.V(x.value); },
          py::arg("x"))
      .def(
          "V_dot",
          [](const ss::SpatialLyapunov& l, const Vec<"x">& x, const Vec<"xdot">& xd) {
            return l.V_dot(x.value, xd.value);
          },
          py::arg("x"), py::arg("xdot"))
      .def(
          "V_dot_guaranteed",
          [](const ss::SpatialLyapunov& l, const Vec<"x">& x) {
            return l.V_dot_guaranteed(x.value);
          },
          py::arg("x"))
      .def_property_readonly("gains", &ss::SpatialLyapunov::gains, py::return_value_policy::copy)
      .def_property_readonly("reference", &ss::SpatialLyapunov::reference,
                             py::return_value_policy::copy);

  py::class_<SpActuated>(m, "Actuated",
                         "A policy: an acceleration law (SpatialLyapunov, or a Python callable "
                         "law(t, x) -> AccelerationCommand) through the exact inversion and the "
                         "limits on a Vehicle, a DepletingVehicle or a RateLimitedGimbal.")
      .def(py::init([](const py::object& plant, const py::object& law,
                       const ss::ActuatorLimits& limits) {
             SpatialLaw sl{ss::SpatialLyapunov()};
             if (py::isinstance<ss::SpatialLyapunov>(law)) {
               sl.law = law.cast<ss::SpatialLyapunov>();
             } else if (PyCallable_Check(law.ptr()) != 0) {
               sl.law = PyLaw{PyHandle(law.ptr())};
             } else {
               throw py::type_error(
                   "spatial.Actuated: law must be a SpatialLyapunov or a callable law(t, x) -> "
                   "AccelerationCommand");
             }
             SpActuated a{plant, law, nullptr, sl.python()};
             if (py::isinstance<ss::Vehicle>(plant)) {
               a.actuated = std::make_shared<const SpActuated::Variant>(
                   ss::Actuated<ss::Vehicle, SpatialLaw>(plant.cast<const ss::Vehicle&>(), sl,
                                                         limits));
             } else if (py::isinstance<ss::DepletingVehicle>(plant)) {
               a.actuated = std::make_shared<const SpActuated::Variant>(
                   ss::Actuated<ss::DepletingVehicle, SpatialLaw>(
                       plant.cast<const ss::DepletingVehicle&>(), sl, limits));
             } else if (py::isinstance<SpGimbal>(plant)) {
               a.actuated =
                   std::make_shared<const SpActuated::Variant>(ss::Actuated<GimbalV, SpatialLaw>(
                       *plant.cast<const SpGimbal&>().plant, sl, limits));
             } else {
               throw py::type_error(
                   "spatial.Actuated: the plant must be a slosh.spatial Vehicle, "
                   "DepletingVehicle or RateLimitedGimbal");
             }
             return a;
           }),
           py::arg("plant"), py::arg("law"), py::arg("limits") = ss::ActuatorLimits{})
      .def_property_readonly("plant", [](const SpActuated& a) { return a.plant; })
      .def_property_readonly("law", [](const SpActuated& a) { return a.law_object; })
      .def_property_readonly("limits",
                             [](const SpActuated& a) {
                               return std::visit([](const auto& p) { return p.limits(); },
                                                 *a.actuated);
                             })
      .def(
          "__call__",
          [](const SpActuated& a, double t, const Vec<"x">& x) {
            return a.actuation(t, x.value).inputs;
          },
          py::arg("t"), py::arg("x"))
      .def(
          "actuation",
          [](const SpActuated& a, double t, const Vec<"x">& x) { return a.actuation(t, x.value); },
          py::arg("t"), py::arg("x"), "inputs, the exact inversion and the limit flags");

  // --- Attitude laws ---------------------------------------------------------------------------
  py::class_<ss::Authorities>(m, "Authorities",
                              "Angular accelerations per unit input at zero gimbal, slosh "
                              "accelerations eliminated.")
      .def_readonly("pitch", &ss::Authorities::pitch, "d w_y_dot / d delta_p [1/s^2]")
      .def_readonly("yaw", &ss::Authorities::yaw, "d w_z_dot / d delta_y [1/s^2]")
      .def_readonly("roll", &ss::Authorities::roll, "d w_x_dot / d M_x [1/(kg m^2)]");
  m.def("authorities", &ss::authorities, py::arg("rows"), "the authorities of the rigid rows");
  py::class_<ss::AxisGains>(m, "AxisGains", "command = -(kp e + kd w)")
      .def(py::init([](double kp, double kd) {
             return ss::AxisGains{kp, kd};
           }),
           py::arg("kp") = 0.0, py::arg("kd") = 0.0)
      .def_readwrite("kp", &ss::AxisGains::kp, "[input unit per rad]")
      .def_readwrite("kd", &ss::AxisGains::kd, "[input unit per rad/s]");

  auto pd = py::class_<ss::PdAttitude>(
      m, "PdAttitude",
      "Per-axis PD: delta_p = -(kp e_y + kd w_y), delta_y = -(kp e_z + kd w_z), M_x = -(kp e_x + "
      "kd w_x); gimbal limited per axis and cone, |M_x| <= moment_max.");
  py::class_<ss::PdAttitude::Tuning>(pd, "Tuning", "What PdAttitude.tuned() aims at.")
      .def(py::init([](double omega, double zeta, double roll_omega, double roll_zeta,
                       double roll_time, double gimbal_max, double moment_max) {
             return ss::PdAttitude::Tuning{omega,     zeta,       roll_omega, roll_zeta,
                                           roll_time, gimbal_max, moment_max};
           }),
           py::arg("omega") = 0.3, py::arg("zeta") = 0.7, py::arg("roll_omega") = 0.0,
           py::arg("roll_zeta") = 0.7, py::arg("roll_time") = 10.0,
           py::arg("gimbal_max") = std::numbers::pi / 2,
           py::arg("moment_max") = std::numeric_limits<double>::infinity())
      .def_readwrite("omega", &ss::PdAttitude::Tuning::omega, "pitch/yaw bandwidth [rad/s]")
      .def_readwrite("zeta", &ss::PdAttitude::Tuning::zeta)
      .def_readwrite("roll_omega", &ss::PdAttitude::Tuning::roll_omega,
                     "roll bandwidth [rad/s]; 0: rate damping only")
      .def_readwrite("roll_zeta", &ss::PdAttitude::Tuning::roll_zeta)
      .def_readwrite("roll_time", &ss::PdAttitude::Tuning::roll_time,
                     "roll rate damping time constant [s]")
      .def_readwrite("gimbal_max", &ss::PdAttitude::Tuning::gimbal_max, "[rad]")
      .def_readwrite("moment_max", &ss::PdAttitude::Tuning::moment_max, "[N m]");
  pd.def(py::init<ss::AxisGains, ss::AxisGains, ss::AxisGains, double, double, Eigen::Vector4d>(),
         py::arg("pitch"), py::arg("yaw"), py::arg("roll"),
         py::arg("gimbal_max") = std::numbers::pi / 2,
         py::arg("moment_max") = std::numeric_limits<double>::infinity(),
         py::arg("q_ref") = Eigen::Vector4d(1, 0, 0, 0).eval())
      .def_static(
          "tuned",
          [](const py::object& plant, const Vec<"x">& x, const ss::PdAttitude::Tuning& g,
             double t) {
            return visit_plant(plant, "spatial.PdAttitude.tuned", [&](const auto& p) {
              return ss::PdAttitude::tuned(p, x.value, g, t);
            });
          },
          py::arg("plant"), py::arg("x"), py::arg("tuning") = ss::PdAttitude::Tuning{},
          py::arg("t") = 0.0,
          "gains placing each rigid axis at s^2 + 2 zeta omega s + omega^2 (authorities at x)")
      .def(
          "__call__",
          [](const ss::PdAttitude& p, double t, const Vec<"x">& x) { return p(t, x.value); },
          py::arg("t"), py::arg("x"))
      .def_property_readonly("pitch", &ss::PdAttitude::pitch, py::return_value_policy::copy)
      .def_property_readonly("yaw", &ss::PdAttitude::yaw, py::return_value_policy::copy)
      .def_property_readonly("roll", &ss::PdAttitude::roll, py::return_value_policy::copy)
      .def_property_readonly("gimbal_max", &ss::PdAttitude::gimbal_max)
      .def_property_readonly("moment_max", &ss::PdAttitude::moment_max)
      .def_property_readonly("reference", &ss::PdAttitude::reference,
                             py::return_value_policy::copy);

  auto pid = py::class_<ss::PidAttitude>(
      m, "PidAttitude",
      "The PID law as a policy on WithAttitudeIntegral's state (fly it on plant(vehicle)).");
  py::class_<ss::PidAttitude::Tuning>(pid, "Tuning", "What PidAttitude.tuned() aims at.")
      .def(py::init([](double omega, double zeta, double integral_pole, double roll_time,
                       double roll_omega, double roll_zeta, double roll_integral_pole,
                       double gimbal_max, double moment_max, double tracking_time) {
             return ss::PidAttitude::Tuning{
                 omega,      zeta,         integral_pole,      roll_time,
                 roll_omega, roll_zeta,    roll_integral_pole, gimbal_max,
                 moment_max, tracking_time};
           }),
           py::arg("omega") = 0.3, py::arg("zeta") = 0.7, py::arg("integral_pole") = 0.1,
           py::arg("roll_time") = 10.0, py::arg("roll_omega") = 0.0, py::arg("roll_zeta") = 0.7,
           py::arg("roll_integral_pole") = 0.0, py::arg("gimbal_max") = std::numbers::pi / 2,
           py::arg("moment_max") = std::numeric_limits<double>::infinity(),
           py::arg("tracking_time") = std::numeric_limits<double>::infinity())
      .def_readwrite("omega", &ss::PidAttitude::Tuning::omega, "[rad/s]")
      .def_readwrite("zeta", &ss::PidAttitude::Tuning::zeta)
      .def_readwrite("integral_pole", &ss::PidAttitude::Tuning::integral_pole, "[rad/s]")
      .def_readwrite("roll_time", &ss::PidAttitude::Tuning::roll_time, "[s]")
      .def_readwrite("roll_omega", &ss::PidAttitude::Tuning::roll_omega, "[rad/s]")
      .def_readwrite("roll_zeta", &ss::PidAttitude::Tuning::roll_zeta)
      .def_readwrite("roll_integral_pole", &ss::PidAttitude::Tuning::roll_integral_pole, "[rad/s]")
      .def_readwrite("gimbal_max", &ss::PidAttitude::Tuning::gimbal_max, "[rad]")
      .def_readwrite("moment_max", &ss::PidAttitude::Tuning::moment_max, "[N m]")
      .def_readwrite("tracking_time", &ss::PidAttitude::Tuning::tracking_time, "[s]");
  pid.def(py::init<const ss::SpatialPidLaw&, Eigen::Index>(), py::arg("law"),
          py::arg("vehicle_states"))
      .def_static(
          "tuned",
          [](const py::object& plant, const Vec<"x">& x, const ss::PidAttitude::Tuning& g,
             double t) {
            return visit_plant(plant, "spatial.PidAttitude.tuned", [&](const auto& p) {
              return ss::PidAttitude::tuned(p, x.value, g, t);
            });
          },
          py::arg("plant"), py::arg("x"), py::arg("tuning") = ss::PidAttitude::Tuning{},
          py::arg("t") = 0.0)
      .def(
          "plant",
          [make_integral](const ss::PidAttitude& p, const py::object& vehicle) {
            SpIntegral out = make_integral(vehicle, p.law());
            // PidAttitude::plant() refuses a vehicle of another size than the law's.
            std::visit([&](const auto& q) { (void)p.plant(q.vehicle()); }, *out.plant);
            return out;
          },
          py::arg("vehicle"), "the WithAttitudeIntegral plant over `vehicle` (kept alive)")
      .def(
          "__call__",
          [](const ss::PidAttitude& p, double t, const Vec<"x">& x) { return p(t, x.value); },
          py::arg("t"), py::arg("x"))
      .def_property_readonly("law", &ss::PidAttitude::law, py::return_value_policy::copy);

  // --- LQR -------------------------------------------------------------------------------------
  py::enum_<ss::Channel>(m, "Channel", "Actuator channels, in the input vector's order.")
      .value("PITCH_GIMBAL", ss::Channel::kPitchGimbal, "delta_p [rad]")
      .value("YAW_GIMBAL", ss::Channel::kYawGimbal, "delta_y [rad]")
      .value("ROLL_MOMENT", ss::Channel::kRollMoment, "M_x [N m]")
      .value("PITCH_MOMENT", ss::Channel::kPitchMoment, "M_y [N m]")
      .value("YAW_MOMENT", ss::Channel::kYawMoment, "M_z [N m]");
  m.attr("CHANNELS") = ss::kChannels;
  m.def("channel_name", &ss::channel_name, py::arg("channel"));
  m.def(
      "input_vector", [](const SInputs& u) -> Eigen::VectorXd { return ss::input_vector(u); },
      py::arg("u"), "(delta_p, delta_y, M_x, M_y, M_z)");
  py::class_<ss::LqrDesign>(m, "LqrDesign", "An LQR design at one operating point.")
      .def_readonly("model", &ss::LqrDesign::model, "open_loop_state_space at (x_ref, u_ref)")
      .def_readonly("states", &ss::LqrDesign::states, "z indices designed over")
      .def_readonly("inputs", &ss::LqrDesign::inputs, "channels designed over")
      .def_readonly("lqr", &ss::LqrDesign::lqr, "K, S, closed-loop poles, residual")
      .def_readonly("controllability", &ss::LqrDesign::controllability)
      .def_readonly("x_ref", &ss::LqrDesign::x_ref)
      .def_readonly("u_ref", &ss::LqrDesign::u_ref);
  m.def(
      "design_lqr",
      [](const ss::Vehicle& v, const Vec<"x_ref">& x_ref, const SInputs& u_ref,
         std::vector<Eigen::Index> states, std::vector<ss::Channel> inputs, const Mat<"Q">& Q,
         const Mat<"R">& R, const std::optional<Vec<"state_scale">>& state_scale,
         const std::optional<Vec<"input_scale">>& input_scale) {
        ControllabilityOptions c;
        if (state_scale) c.state_scale = state_scale->value;
        if (input_scale) c.input_scale = input_scale->value;
        return ss::design_lqr(v, x_ref.value, u_ref, std::move(states), std::move(inputs), Q.value,
                              R.value, c);
      },
      py::arg("vehicle"), py::arg("x_ref"), py::arg("u_ref"), py::arg("states"), py::arg("inputs"),
      py::arg("Q"), py::arg("R"), py::arg("state_scale") = py::none(),
      py::arg("input_scale") = py::none(),
      "LQR on the linear model in attitude-error coordinates, restricted to `states` (z "
      "indices: 0-2 v, 3-5 w, 6-8 theta, then the slosh states) and `inputs` (Channel); "
      "state_scale, input_scale: the controllability report's characteristic magnitudes.");
  py::class_<ss::LqrPolicy>(m, "LqrPolicy",
                            "u = u_ref - K (z(x) - z(x_ref)), limited; with a schedule K is "
                            "interpolated in t.")
      .def(py::init<const ss::LqrDesign&, ss::ActuatorLimits>(), py::arg("design"),
           py::arg("limits") = ss::ActuatorLimits{})
      .def(py::init<const std::vector<ss::LqrDesign>&, std::vector<double>, ss::ActuatorLimits>(),
           py::arg("designs"), py::arg("times"), py::arg("limits") = ss::ActuatorLimits{})
      .def(
          "__call__",
          [](const ss::LqrPolicy& p, double t, const Vec<"x">& x) { return p(t, x.value); },
          py::arg("t"), py::arg("x"))
      .def_property_readonly("gains", &ss::LqrPolicy::gains)
      .def_property_readonly("states", &ss::LqrPolicy::states)
      .def_property_readonly("inputs", &ss::LqrPolicy::inputs);

  // --- Planar special case ---------------------------------------------------------------------
  m.def(
      "spatial_state", [](const Vec<"xp">& xp) { return ss::spatial_state(xp.value); },
      py::arg("xp"), "the spatial state of a planar state");
  m.def(
      "planar_state", [](const Vec<"x">& x) { return ss::planar_state(x.value); }, py::arg("x"),
      "the pitch-plane components of a spatial state");
  m.def(
      "planar_pitch", [](const Vec<"x">& x) { return ss::planar_pitch(x.value); }, py::arg("x"),
      "2 atan2(q_y, q_w) [rad]");
  m.def("spatial_inputs", &ss::spatial_inputs, py::arg("u"),
        "planar (delta, M) as spatial inputs (delta_p = delta, M = (0, M, 0))");
  py::class_<SpPitchPlane>(m, "PitchPlanePolicy",
                           "A planar policy (FixedInputs, PdAttitude, LqrPolicy, Limited, or a "
                           "callable (t, x_planar) -> (delta, M)) flown on the spatial vehicle in "
                           "its pitch plane: it sees planar_state(x).")
      .def(py::init([](const py::object& planar) {
             std::optional<PlanarAny> any;
             bool python = false;
             if (auto v = physical_of(planar)) {
               any = PlanarAny{PhysicalAny(*v)};
             } else if (py::isinstance<PyLimited>(planar) &&
                        planar.cast<const PyLimited&>().builtin() != nullptr) {
               any = PlanarAny{*planar.cast<const PyLimited&>().builtin()};
             } else if (auto c = callable_policy_of(planar)) {
               any = PlanarAny{*c};
               python = true;
             } else {
               throw py::type_error(
                   "spatial.PitchPlanePolicy: planar must be a slosh FixedInputs, PdAttitude, "
                   "LqrPolicy, Limited or a callable policy(t, x) -> (delta, M)");
             }
             SpPitchPlane p{planar, ss::PitchPlanePolicy<PlanarAny>{std::move(*any)}, python};
             return p;
           }),
           py::arg("planar"))
      .def_property_readonly("planar", [](const SpPitchPlane& p) { return p.planar_object; })
      .def(
          "__call__",
          [](const SpPitchPlane& p, double t, const Vec<"x">& x) { return p.policy(t, x.value); },
          py::arg("t"), py::arg("x"));

  // --- Simulation ------------------------------------------------------------------------------
  py::class_<ss::SimulationOptions>(m, "SimulationOptions",
                                    "Options of spatial.simulate(): cvode (slosh.CvodeOptions; "
                                    "stop_time must be set), swing_bound [rad], "
                                    "displacement_bound [m], energy_balance.")
      .def(py::init([](const CvodeOptions& cvode, double swing, double disp, bool energy) {
             return ss::SimulationOptions{cvode, swing, disp, energy};
           }),
           py::arg("cvode") = CvodeOptions{},
           py::arg("swing_bound") = std::numeric_limits<double>::infinity(),
           py::arg("displacement_bound") = std::numeric_limits<double>::infinity(),
           py::arg("energy_balance") = true)
      .def_readwrite("cvode", &ss::SimulationOptions::cvode, "slosh.CvodeOptions")
      .def_readwrite("swing_bound", &ss::SimulationOptions::swing_bound,
                     "pendulums' swing-angle bound [rad] (inf: none)")
      .def_readwrite("displacement_bound", &ss::SimulationOptions::displacement_bound,
                     "spring-masses' displacement bound [m] (inf: none)")
      .def_readwrite("energy_balance", &ss::SimulationOptions::energy_balance);
  py::class_<SpRun>(m, "Run", "A spatial run: the trajectory and the spatial diagnostics.")
      .def_readonly("trajectory", &SpRun::trajectory,
                    "slosh.Trajectory: states, outputs (delta_p, delta_y [rad], M_x, M_y, M_z "
                    "[N m] as the vehicle felt them; a servo's commands after them), energy "
                    "balance, statistics")
      .def_readonly("max_quaternion_norm_error", &SpRun::max_quaternion_norm_error,
                    "max | |q| - 1 | over the samples")
      .def_readonly("max_excursion", &SpRun::max_excursion,
                    "per element, largest swing [rad] or displacement [m]")
      .def_property_readonly(
          "out_of_bounds",
          [](const SpRun& r) {
            py::array_t<bool> a(static_cast<py::ssize_t>(r.out_of_bounds.size()));
            for (std::size_t i = 0; i < r.out_of_bounds.size(); ++i)
              a.mutable_data()[i] = r.out_of_bounds[i];
            return a;
          },
          "per sample: some element beyond its bound")
      .def_readonly("first_out_of_bounds_time", &SpRun::first_out_of_bounds_time,
                    "[s]; NaN when none")
      .def_readonly("burned_out_tank", &SpRun::burned_out_tank,
                    "the draining tank whose burn-out ended the run; -1 when none");
  m.def(
      "_simulate",
      [](const py::object& plant, const py::object& policy, const Vec<"x0">& x0,
         const ss::SimulationOptions& options) {
        return simulate_any(plant, policy, x0.value, options);
      },
      py::arg("plant"), py::arg("policy"), py::arg("x0"), py::arg("options"),
      "The C++ spatial::simulate(); use slosh.spatial.simulate().");
  m.def(
      "_time_cpp_run",
      [](const py::object& plant, const py::object& policy, const Vec<"x0">& x0,
         const ss::SimulationOptions& options, int repeats) {
        check_policy_plant(policy, plant);
        const PolicyOf p = policy_of(policy);
        if (p.python) throw py::type_error("_time_cpp_run: a built-in policy only");
        std::vector<std::pair<double, double>> times;
        visit_plant(plant, "_time_cpp_run", [&](const auto& pl) {
          const GilRelease release;
          for (int k = 0; k < repeats; ++k) {
            const double start = steady_seconds();
            { const ss::Run r = ss::simulate_policy(pl, p.fn, x0.value, options); }
            times.emplace_back(start, steady_seconds());
          }
          return 0;
        });
        return times;
      },
      py::arg("plant"), py::arg("policy"), py::arg("x0"), py::arg("options"), py::arg("repeats"),
      "Private (benchmarks/python/bench_python.py): (start, end) on the clock of "
      "time.perf_counter() of `repeats` runs of the same spatial::simulate() in C++, no Python "
      "in between.");

  // --- Linear analysis -------------------------------------------------------------------------
  m.def(
      "attitude_error_names", [](const ss::Vehicle& v) { return ss::attitude_error_names(v); },
      py::arg("vehicle"), "the names of the attitude-error coordinates z");
  m.def(
      "state_of_attitude_error",
      [](const Vec<"x0">& x0, const Vec<"z">& z) {
        return ss::state_of_attitude_error(x0.value, z.value);
      },
      py::arg("x0"), py::arg("z"), "x(z) about x0 (q = q0 (x) exp(theta / 2))");
  m.def(
      "attitude_error_of_state",
      [](const Vec<"x0">& x0) { return ss::attitude_error_of_state(x0.value); }, py::arg("x0"));
  m.def(
      "open_loop_state_space",
      [](const py::object& plant, const Vec<"x0">& x0, const SInputs& u0, double t0) {
        return visit_plant(plant, "spatial.open_loop_state_space",
                           [&](const auto& p) -> StateSpace {
                             if constexpr (std::is_same_v<std::decay_t<decltype(p)>, ss::Vehicle>)
                               return ss::open_loop_state_space(p, x0.value, u0);
                             else
                               return ss::open_loop_state_space(p, x0.value, u0, t0);
                           });
      },
      py::arg("plant"), py::arg("x0"), py::arg("u0") = SInputs{}, py::arg("t0") = 0.0,
      "The plant alone at (x0, u0) in attitude-error coordinates (5 inputs; a Vehicle by "
      "automatic differentiation, time-invariant; any other plant by central differences at "
      "t0 [s]).");
  const auto with_policy = [](const py::object& plant, const py::object& policy,
                              const Eigen::VectorXd& x0, double t0, bool closed) {
    check_policy_plant(policy, plant);
    const PolicyOf p = policy_of(policy);
    return visit_plant(plant, "spatial state space", [&](const auto& pl) -> StateSpace {
      return closed ? ss::closed_loop_state_space(pl, p.fn, x0, t0)
                    : ss::loop_at_actuator_state_space(pl, p.fn, x0, t0);
    });
  };
  m.def(
      "loop_at_actuator_state_space",
      [with_policy](const py::object& plant, const py::object& policy, const Vec<"x0">& x0,
                    double t0) { return with_policy(plant, policy, x0.value, t0, false); },
      py::arg("plant"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0,
      "The loop broken at all five actuator inputs at (t0, x0) (K by central differences).");
  m.def(
      "closed_loop_state_space",
      [with_policy](const py::object& plant, const py::object& policy, const Vec<"x0">& x0,
                    double t0) { return with_policy(plant, policy, x0.value, t0, true); },
      py::arg("plant"), py::arg("policy"), py::arg("x0"), py::arg("t0") = 0.0,
      "The closed loop at (t0, x0): outputs the states and the five applied inputs.");
  m.def(
      "closed_loop_state_space",
      [](const StateSpace& loop) { return ss::closed_loop_state_space(loop); },
      py::arg("loop_at_actuators"), "the closed loop of a loop_at_actuator_state_space()");
  m.def("loop_transfer", &ss::loop_transfer, py::arg("loop_at_actuators"), py::arg("channel"),
        "the SISO loop broken at one channel, the others closed (for slosh.loop_margins)");
  py::class_<ss::ChannelMargins>(m, "ChannelMargins")
      .def_readonly("channel", &ss::ChannelMargins::channel)
      .def_readonly("margins", &ss::ChannelMargins::margins, "slosh.LoopMargins");
  m.def("channel_margins", &ss::channel_margins, py::arg("loop_at_actuators"),
        py::arg("options") = MarginOptions{},
        "the margins of every channel the policy uses, one at a time, the others closed");
  py::class_<ss::DiskMarginMimo>(m, "DiskMarginMimo",
                                 "Symmetric multi-loop disk margin, bounded on a grid.")
      .def_readonly("channels", &ss::DiskMarginMimo::channels)
      .def_readonly("defined", &ss::DiskMarginMimo::defined)
      .def_readonly("undefined_reason", &ss::DiskMarginMimo::undefined_reason)
      .def_readonly("alpha_lower", &ss::DiskMarginMimo::alpha_lower, "guaranteed margin")
      .def_readonly("alpha_upper", &ss::DiskMarginMimo::alpha_upper,
                    "a destabilizing perturbation of this size exists")
      .def_readonly("omega", &ss::DiskMarginMimo::omega, "[rad/s]")
      .def_readonly("worst_omega", &ss::DiskMarginMimo::worst_omega, "[rad/s]")
      .def_readonly("gain_low", &ss::DiskMarginMimo::gain_low)
      .def_readonly("gain_high", &ss::DiskMarginMimo::gain_high)
      .def_readonly("phase_deg", &ss::DiskMarginMimo::phase_deg, "[deg]")
      .def_readonly("worst_delta", &ss::DiskMarginMimo::worst_delta);
  m.def("disk_margin_mimo", &ss::disk_margin_mimo, py::arg("loop_at_actuators"),
        py::arg("channels") = std::vector<ss::Channel>{}, py::arg("options") = MarginOptions{},
        "the multi-loop disk margin of the loop broken at `channels` (empty: all it uses)");
  py::class_<ss::SpatialPole>(m, "SpatialPole", "A closed-loop pole and what it belongs to.")
      .def_readonly("value", &ss::SpatialPole::value, "[1/s]")
      .def_readonly("frequency", &ss::SpatialPole::frequency, "[rad/s]")
      .def_readonly("damping", &ss::SpatialPole::damping)
      .def_readonly("mode", &ss::SpatialPole::mode,
                    "'rigid pitch', 'rigid yaw', 'rigid roll', 'axial', 'slosh n (pitch|yaw)', "
                    "'actuator', 'integral' or 'other'")
      .def_readonly("participation", &ss::SpatialPole::participation);
  m.def("label_poles", &ss::label_poles, py::arg("closed_loop"),
        "the poles of a spatial closed loop, labelled, sorted by frequency");

  // --- Tank under prescribed motion ------------------------------------------------------------
  py::class_<ss::ExcitedTank>(m, "ExcitedTank",
                              "A tank whose centre moves laterally, y(t) and z(t) "
                              "(slosh.excitation.Excitation), under axial acceleration [m/s^2].")
      .def(py::init<ss::Tank, double, excitation::Excitation, excitation::Excitation>(),
           py::arg("tank"), py::arg("axial_acceleration"), py::arg("y"), py::arg("z"))
      .def(py::init([](ss::Tank tank, double g, excitation::Excitation y) {
             return ss::ExcitedTank(std::move(tank), g, std::move(y));
           }),
           py::arg("tank"), py::arg("axial_acceleration"), py::arg("y"), "z(t) = 0")
      .def_property_readonly("tank", &ss::ExcitedTank::tank, py::return_value_policy::copy)
      .def_property_readonly("axial_acceleration", &ss::ExcitedTank::axial_acceleration)
      .def_property_readonly("element_count", &ss::ExcitedTank::element_count)
      .def_property_readonly("state_size", &ss::ExcitedTank::state_size)
      .def_property_readonly("state_names", &ss::ExcitedTank::state_names)
      .def("lateral_acceleration", &ss::ExcitedTank::lateral_acceleration, py::arg("t"),
           "(0, y'', z'') [m/s^2]")
      .def(
          "derivative",
          [](const ss::ExcitedTank& e, double t, const Vec<"x">& x) {
            Eigen::VectorXd xd(e.state_size());
            e.derivative(t, x.value, xd);
            return xd;
          },
          py::arg("t"), py::arg("x"))
      .def("energy", &ss::ExcitedTank::energy, py::arg("x"), "in the tank's frame [J]")
      .def("power", &ss::ExcitedTank::power, py::arg("t"), py::arg("x"), "dE/dt [W]");

  // --- The AVUM preset -------------------------------------------------------------------------
  py::class_<ss::AvumOptions>(m, "AvumOptions",
                              "The assumptions of the 3-D AVUM case (docs/reproduction.md "
                              "section 9), SI units.")
      .def(py::init<>())
      .def_readwrite("fuel_tank", &ss::AvumOptions::fuel_tank, "'sphere' or 'cylinder'")
      .def_readwrite("fuel_mass", &ss::AvumOptions::fuel_mass, "[kg]")
      .def_readwrite("ox_mass", &ss::AvumOptions::ox_mass, "[kg]")
      .def_readwrite("fuel_density", &ss::AvumOptions::fuel_density, "[kg/m^3]")
      .def_readwrite("ox_density", &ss::AvumOptions::ox_density, "[kg/m^3]")
      .def_readwrite("fuel_sphere_radius", &ss::AvumOptions::fuel_sphere_radius, "[m]")
      .def_readwrite("fuel_cylinder_radius", &ss::AvumOptions::fuel_cylinder_radius, "[m]")
      .def_readwrite("ox_radius", &ss::AvumOptions::ox_radius, "[m]")
      .def_readwrite("fuel_centre", &ss::AvumOptions::fuel_centre, "[m]")
      .def_readwrite("ox_centre", &ss::AvumOptions::ox_centre, "[m]")
      .def_readwrite("roll_inertia", &ss::AvumOptions::roll_inertia, "[kg m^2]")
      .def_readwrite("slosh_zeta", &ss::AvumOptions::slosh_zeta)
      .def_readwrite("modes", &ss::AvumOptions::modes, "modes per tank, >= 1")
      .def_readwrite("balance", &ss::AvumOptions::balance)
      .def_readwrite("dry_centre_y", &ss::AvumOptions::dry_centre_y, "[m]; NaN: Table 3.1's")
      .def_readwrite("dry_centre_z", &ss::AvumOptions::dry_centre_z, "[m]; NaN: Table 3.1's")
      .def_readwrite("body", &ss::AvumOptions::body, "a RigidBody replacing Table 3.1's, or None");
  py::class_<ss::AvumLiquid>(m, "AvumLiquid", "A tank's liquid: its model and bottom.")
      .def_readonly("model", &ss::AvumLiquid::model, "slosh.tanks.EquivalentModel")
      .def_readonly("x_bottom", &ss::AvumLiquid::x_bottom,
                    "liquid bottom relative to the tank centre [m]")
      .def_readonly("shape", &ss::AvumLiquid::shape);
  py::class_<ss::AvumCase>(m, "AvumCase", "The 3-D AVUM vehicle and how it was made.")
      .def_readonly("vehicle", &ss::AvumCase::vehicle)
      .def_readonly("fuel", &ss::AvumCase::fuel)
      .def_readonly("ox", &ss::AvumCase::ox)
      .def_readonly("accel", &ss::AvumCase::accel, "axial acceleration of the models [m/s^2]");
  m.def("avum_case", &ss::avum_case, py::arg("options") = ss::AvumOptions{},
        "the 3-D AVUM case (fuel modes as spherical pendulums, oxidizer as 2-D spring-masses)");
  m.def("avum_initial_state", &ss::avum_initial_state, py::arg("vehicle"),
        "the example's initial state: 3 deg pitch, -2 deg yaw, 0.05 rad/s roll rate, v = (3000, "
        "20, 150) m/s, fuel mode 1 swung 5 deg");
}

}  // namespace slosh::python
