// SPDX-License-Identifier: MIT
// slosh.tanks: tank shapes, fill, and equivalent mechanical models (docs/tanks.md).
#include <string>
#include <vector>

#include "common.hpp"
#include "slosh/tanks/axisymmetric.hpp"  // mesh_size (precompiled in slosh::compiled)
#include "slosh/tanks/cylinder.hpp"      // viscous_damping_ratio (the models are in core_tanks.cpp)
#include "slosh/tanks/damping.hpp"
#include "slosh/tanks/equivalent.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::python {

void bind_tanks(py::module_& parent) {
  using namespace slosh::tanks;
  py::module_ m = parent.def_submodule(
      "tanks",
      "Axisymmetric tank shapes and the equivalent mechanical models of their lateral sloshing "
      "(docs/tanks.md). Heights are measured along the vehicle axis from the tank bottom [m].");

  py::class_<MeridianPoint>(m, "MeridianPoint", "A point (z [m] above the bottom, r [m]).")
      .def(py::init([](double z, double r) {
             return MeridianPoint{z, r};
           }),
           py::arg("z"), py::arg("r"))
      .def_readwrite("z", &MeridianPoint::z, "height above the tank bottom [m]")
      .def_readwrite("r", &MeridianPoint::r, "distance from the axis [m], >= 0");

  py::class_<LiquidGeometry>(m, "LiquidGeometry", "Volume and moments of the liquid below h.")
      .def_readonly("fill_height", &LiquidGeometry::fill_height, "[m]")
      .def_readonly("volume", &LiquidGeometry::volume, "[m^3]")
      .def_readonly("centroid", &LiquidGeometry::centroid, "height of the centroid [m]")
      .def_readonly("free_surface_radius", &LiquidGeometry::free_surface_radius, "[m]")
      .def_readonly("pitch_moment_about_centroid", &LiquidGeometry::pitch_moment_about_centroid,
                    "[m^5]")
      .def_readonly("free_surface_moment", &LiquidGeometry::free_surface_moment, "[m^4]");

  py::class_<TankShape>(m, "TankShape",
                        "An axisymmetric tank: build it with cylinder(), sphere(), capsule(), "
                        "elliptical_heads() or profile().")
      .def_static("cylinder", &TankShape::cylinder, py::arg("radius"), py::arg("length"),
                  "flat-bottomed cylinder of radius R [m] and wall length H [m] (open top)")
      .def_static("sphere", &TankShape::sphere, py::arg("radius"), "sphere of radius R [m]")
      .def_static("capsule", &TankShape::capsule, py::arg("radius"), py::arg("cylinder_length"),
                  "cylinder between two hemispherical heads [m]")
      .def_static("elliptical_heads", &TankShape::elliptical_heads, py::arg("radius"),
                  py::arg("cylinder_length"), py::arg("head_height"),
                  "cylinder between two semi-ellipsoidal heads of axial height b [m]")
      .def_static(
          "profile",
          [](const std::vector<std::pair<double, double>>& points) {
            std::vector<MeridianPoint> p;
            for (const auto& [z, r] : points) p.push_back({z, r});
            return TankShape::profile(p);
          },
          py::arg("points"), "a meridian profile: (z, r) points [m] from the bottom up")
      .def_property_readonly("name", &TankShape::name)
      .def_property_readonly("closed_top", &TankShape::closed_top)
      .def_property_readonly("height", &TankShape::height, "[m]")
      .def_property_readonly("geometric_centre", &TankShape::geometric_centre, "[m]")
      .def_property_readonly("max_radius", &TankShape::max_radius, "[m]")
      .def_property_readonly("capacity", &TankShape::capacity, "[m^3]")
      .def("radius_at", &TankShape::radius_at, py::arg("z"), "R(z) [m]")
      .def("volume", &TankShape::volume, py::arg("h"), "liquid volume below h [m^3]")
      .def("height_at_volume", &TankShape::height_at_volume, py::arg("volume"), "[m]")
      .def("height_at_fill_fraction", &TankShape::height_at_fill_fraction, py::arg("fill_fraction"),
           "fill height [m] for V / capacity in (0, 1]")
      .def("validate_fill_height", &TankShape::validate_fill_height, py::arg("h"))
      .def("liquid", &TankShape::liquid, py::arg("h"), "LiquidGeometry below h");

  py::class_<SloshModeProperties>(m, "SloshModeProperties",
                                  "One lateral mode and its equivalent elements.")
      .def_readonly("lambda_", &SloshModeProperties::lambda, "eigenvalue omega^2 / a [1/m]")
      .def_readonly("omega", &SloshModeProperties::omega, "natural frequency [rad/s]")
      .def_readonly("mass", &SloshModeProperties::mass, "modal mass [kg]")
      .def_readonly("position", &SloshModeProperties::position, "height of the mass [m]")
      .def_readonly("pendulum_length", &SloshModeProperties::pendulum_length, "[m]")
      .def_readonly("hinge_position", &SloshModeProperties::hinge_position, "[m]")
      .def_readonly("wave_height_ratio", &SloshModeProperties::wave_height_ratio,
                    "wave height at the wall per unit modal displacement [1]")
      .def_readonly("boundary_layer_factor", &SloshModeProperties::boundary_layer_factor,
                    "laminar boundary-layer factor [1/m]: zeta = factor sqrt(nu / (2 omega))")
      .def_readonly("damping_ratio", &SloshModeProperties::damping_ratio,
                    "wall damping ratio from with_damping [1] (0 otherwise)")
      .def_readonly("damping_amplitude", &SloshModeProperties::damping_amplitude,
                    "baffles' amplitude coefficient [m^-1/2] from with_damping (0 otherwise)");
  py::class_<RigidPart>(m, "RigidPart", "A rigid part of the liquid on the axis.")
      .def_readonly("mass", &RigidPart::mass, "[kg]")
      .def_readonly("position", &RigidPart::position, "height of its centre [m]")
      .def_readonly("inertia", &RigidPart::inertia, "pitch inertia about its centre [kg m^2]");

  py::class_<EquivalentModel>(
      m, "EquivalentModel",
      "The equivalent mechanical model of the liquid at one fill and axial acceleration. "
      "mass_spring_modes(x_bottom, zeta), pendulum_modes(x_bottom, zeta) and fixed_mass(x_bottom) "
      "give the library's parameters with the tank bottom at body x = x_bottom [m].")
      .def_readonly("method", &EquivalentModel::method)
      .def_readonly("fill_height", &EquivalentModel::fill_height, "[m]")
      .def_readonly("free_surface_radius", &EquivalentModel::free_surface_radius, "[m]")
      .def_readonly("acceleration", &EquivalentModel::acceleration, "[m/s^2]")
      .def_readonly("density", &EquivalentModel::density, "[kg/m^3]")
      .def_readonly("liquid_mass", &EquivalentModel::liquid_mass, "[kg]")
      .def_readonly("liquid_centroid", &EquivalentModel::liquid_centroid, "[m]")
      .def_readonly("frozen_inertia", &EquivalentModel::frozen_inertia, "[kg m^2]")
      .def_readonly("rotation_inertia", &EquivalentModel::rotation_inertia, "[kg m^2]")
      .def_readonly("modes", &EquivalentModel::modes)
      .def_readonly("fixed", &EquivalentModel::fixed)
      .def_readonly("impulsive", &EquivalentModel::impulsive)
      .def_readonly("all_modes_mass", &EquivalentModel::all_modes_mass, "[kg]")
      .def_readonly("all_modes_moment", &EquivalentModel::all_modes_moment, "[kg m]")
      .def_readonly("all_modes_length_moment", &EquivalentModel::all_modes_length_moment, "[kg m]")
      .def_readonly("amplitude_bound", &EquivalentModel::amplitude_bound, "[m]")
      .def_readonly("low_fill", &EquivalentModel::low_fill)
      .def("mass_spring_modes", &EquivalentModel::mass_spring_modes, py::arg("x_bottom"),
           py::arg("zeta") = std::vector<double>{})
      .def("pendulum_modes", &EquivalentModel::pendulum_modes, py::arg("x_bottom"),
           py::arg("zeta") = std::vector<double>{})
      .def("fixed_mass", &EquivalentModel::fixed_mass, py::arg("x_bottom"));

  py::class_<FeSettings>(m, "FeOptions", "Mesh controls of the finite-element solver.")
      .def(py::init([](int order, int surface_elements, int max_wall_factor) {
             return FeSettings{order, surface_elements, max_wall_factor};
           }),
           py::arg("order") = 4, py::arg("surface_elements") = 12, py::arg("max_wall_factor") = 12)
      .def_readwrite("order", &FeSettings::order, "polynomial order p, 1..8")
      .def_readwrite("surface_elements", &FeSettings::surface_elements,
                     "elements across the free-surface radius, >= 1")
      .def_readwrite("max_wall_factor", &FeSettings::max_wall_factor,
                     "cap on the wall elements as a multiple of surface_elements, >= 2");

  m.def("cylinder_model", &closed_form_cylinder, py::arg("radius"), py::arg("fill_height"),
        py::arg("acceleration"), py::arg("density"), py::arg("n_modes"),
        "Closed form for an upright flat-bottomed cylinder: R, h [m], a [m/s^2], rho [kg/m^3].");
  m.def("axisymmetric_model", &fe_model, py::arg("shape"), py::arg("fill_height"),
        py::arg("acceleration"), py::arg("density"), py::arg("n_modes"),
        py::arg("options") = FeSettings{},
        "Finite elements for any TankShape: h [m], a [m/s^2], rho [kg/m^3].");
  m.def("viscous_damping_ratio", &viscous_damping_ratio, py::arg("radius"), py::arg("fill_height"),
        py::arg("kinematic_viscosity"), py::arg("acceleration"),
        "First-mode damping ratio of a smooth cylinder (Mikishev-Dorozhkin, Dodge 2000).");
  m.def("galileo_number", &galileo_number, py::arg("radius"), py::arg("kinematic_viscosity"),
        py::arg("acceleration"), "Ga = nu / (R^1.5 a^0.5) [1].");
  m.def("stephens_damping_ratio", &stephens_damping_ratio, py::arg("radius"),
        py::arg("fill_height"), py::arg("kinematic_viscosity"), py::arg("acceleration"),
        "First-mode damping ratio of a smooth cylinder (Stephens, Leonard & Perry 1962).");
  m.def("sphere_damping_ratio", &sphere_damping_ratio, py::arg("radius"), py::arg("fill_height"),
        py::arg("kinematic_viscosity"), py::arg("acceleration"),
        "First-mode damping ratio of a sphere (Mikishev-Dorozhkin, NASA SP-106 ch. 4).");
  m.def("boundary_layer_damping_ratio", &boundary_layer_damping_ratio, py::arg("factor"),
        py::arg("omega"), py::arg("kinematic_viscosity"),
        "Laminar boundary-layer damping ratio factor sqrt(nu / (2 omega)).");
  m.def("boundary_layer_calibration", &boundary_layer_calibration,
        "Mikishev-Dorozhkin deep cylinder over the boundary-layer theory (1.417).");
  m.def("miles_baffle_coefficient", &miles_baffle_coefficient, py::arg("radius"), py::arg("depth"),
        py::arg("width"),
        "Miles' ring-baffle K: zeta = K sqrt(eta / R), K = 2.83 exp(-4.6 d/R) alpha^1.5.");
  m.def("damping_acceleration_exponent", &damping_acceleration_exponent, py::arg("shape"),
        "p in zeta ~ a^-p for the shape's wall damping.");
  py::class_<RingBaffle>(m, "RingBaffle", "A horizontal ring baffle on the wall.")
      .def(py::init([](double height, double width) {
             return RingBaffle{height, width};
           }),
           py::arg("height"), py::arg("width"))
      .def_readwrite("height", &RingBaffle::height, "height above the tank bottom [m]")
      .def_readwrite("width", &RingBaffle::width, "radial width from the wall [m]");
  py::class_<DampingOptions>(m, "DampingOptions", "The liquid's viscosity and the ring baffles.")
      .def(py::init([](double nu, std::vector<RingBaffle> baffles) {
             DampingOptions o;
             o.kinematic_viscosity = nu;
             o.baffles = std::move(baffles);
             return o;
           }),
           py::arg("kinematic_viscosity"), py::arg("baffles") = std::vector<RingBaffle>{})
      .def_readwrite("kinematic_viscosity", &DampingOptions::kinematic_viscosity, "[m^2/s]")
      .def_readwrite("baffles", &DampingOptions::baffles)
      .def_readwrite("baffle_depth_factor", &DampingOptions::baffle_depth_factor,
                     "x in Miles' exp(-4.6 x d / R), [1, 3] (Coogan & Green: 1.55)");
  py::class_<ModeDamping>(m, "ModeDamping",
                          "A mode's damping: ratio wall + amplitude sqrt(A), A [m] the modal "
                          "mass's amplitude.")
      .def_readonly("wall", &ModeDamping::wall, "wall damping ratio [1]")
      .def_readonly("amplitude", &ModeDamping::amplitude, "baffles' coefficient [m^-1/2]")
      .def_readonly("baffle_at_bound", &ModeDamping::baffle_at_bound,
                    "baffles' ratio at the amplitude bound [1]")
      .def_readonly("wall_method", &ModeDamping::wall_method)
      .def_readonly("wall_estimate", &ModeDamping::wall_estimate)
      .def_readonly("wall_in_range", &ModeDamping::wall_in_range)
      .def_readonly("baffle_near_surface", &ModeDamping::baffle_near_surface)
      .def_readonly("baffle_estimate", &ModeDamping::baffle_estimate);
  m.def("mode_damping", &mode_damping, py::arg("shape"), py::arg("model"), py::arg("options"),
        "The damping of every retained mode of model (docs/tanks.md, Damping).");
  m.def("with_damping", &with_damping, py::arg("model"), py::arg("shape"), py::arg("options"),
        "model with each mode's damping_ratio and damping_amplitude set.");

  // --- Plausibility bounds, mesh size, Bessel roots, wall pieces ------------------------------
  m.attr("MIN_TANK_DIMENSION") = kMinTankDimension;  // [m]
  m.attr("MAX_TANK_DIMENSION") = kMaxTankDimension;  // [m]
  m.attr("CYLINDER_SERIES_TERMS") = kCylinderSeriesTerms;
  m.attr("MAX_BESSEL_ZEROS") = kMaxBesselZeros;
  m.attr("FE_MAX_MEMORY_GIB") = kFeMaxMemoryGiB;  // [GiB]
  m.def(
      "require_tank_dimension",
      [](const std::string& field, double value) { require_tank_dimension(field, value); },
      py::arg("field"), py::arg("value"),
      "Raises ValidationError naming `field` unless value is a tank dimension in "
      "[MIN_TANK_DIMENSION, MAX_TANK_DIMENSION] = [1e-6 m, 1000 m].");
  m.def(
      "require_tank_dimension_or_zero",
      [](const std::string& field, double value) { require_tank_dimension_or_zero(field, value); },
      py::arg("field"), py::arg("value"), "As require_tank_dimension, but 0 is allowed too [m].");
  m.def(
      "bessel_j1_prime_zeros",
      [](int n) {
        const std::vector<double> z = bessel_j1_prime_zeros(n);
        return Eigen::VectorXd(
            Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size())));
      },
      py::arg("n"),
      "The first n positive roots of J1'(xi) = 0 (1.841184, 5.331443, 8.536316, ...) [1], as a "
      "numpy array; 1 <= n <= MAX_BESSEL_ZEROS.");
  py::class_<MeshSize>(m, "MeshSize", "Size of the finite-element mesh for a fill (mesh_size()).")
      .def_readonly("elements_r", &MeshSize::elements_r,
                    "elements along the bottom/free-surface direction")
      .def_readonly("elements_z", &MeshSize::elements_z,
                    "elements along the axis/side-wall direction")
      .def_readonly("order", &MeshSize::order, "polynomial order p")
      .def_readonly("surface_dofs", &MeshSize::surface_dofs,
                    "free-surface degrees of freedom p * elements_r")
      .def_readonly("total_dofs", &MeshSize::total_dofs, "unknowns after removing the axis")
      .def_readonly("memory_bytes", &MeshSize::memory_bytes,
                    "estimated peak memory of the solver [bytes] (at most FE_MAX_MEMORY_GIB GiB)")
      .def("__repr__", [](const MeshSize& s) {
        return "MeshSize(elements_r=" + std::to_string(s.elements_r) +
               ", elements_z=" + std::to_string(s.elements_z) +
               ", order=" + std::to_string(s.order) +
               ", total_dofs=" + std::to_string(s.total_dofs) +
               ", memory_bytes=" + std::to_string(s.memory_bytes) + ")";
      });
  m.def(
      "mesh_size",
      [](const TankShape& shape, double fill_height, const FeSettings& o) {
        return mesh_size(shape, fill_height,
                         FeOptions{o.order, o.surface_elements, o.max_wall_factor});
      },
      py::arg("shape"), py::arg("fill_height"), py::arg("options") = FeSettings{},
      "The mesh axisymmetric_model() builds for fill height h [m] (cheap: no assembly); "
      "ValidationError naming FeOptions.surface_elements when it needs more than "
      "FE_MAX_MEMORY_GIB GiB.");
  py::class_<WallPiece>(m, "WallPiece",
                        "One piece of the tank wall in the meridian plane, t in [0, 1] from its "
                        "lower to its upper end: a line (z0, r0)-(z1, r1) or an elliptical arc "
                        "z = zc - b cos(alpha), r = a sin(alpha), alpha0 <= alpha <= alpha1.")
      .def(py::init([](bool arc, double z0, double r0, double z1, double r1, double zc, double b,
                       double a, double alpha0, double alpha1) {
             return WallPiece{arc, z0, r0, z1, r1, zc, b, a, alpha0, alpha1};
           }),
           py::arg("arc") = false, py::arg("z0") = 0.0, py::arg("r0") = 0.0, py::arg("z1") = 0.0,
           py::arg("r1") = 0.0, py::arg("zc") = 0.0, py::arg("b") = 0.0, py::arg("a") = 0.0,
           py::arg("alpha0") = 0.0, py::arg("alpha1") = 0.0)
      .def_readwrite("arc", &WallPiece::arc, "False: straight line; True: elliptical arc")
      .def_readwrite("z0", &WallPiece::z0, "line: lower end height [m]")
      .def_readwrite("r0", &WallPiece::r0, "line: lower end radius [m]")
      .def_readwrite("z1", &WallPiece::z1, "line: upper end height [m]")
      .def_readwrite("r1", &WallPiece::r1, "line: upper end radius [m]")
      .def_readwrite("zc", &WallPiece::zc, "arc: axial position of the ellipse centre [m]")
      .def_readwrite("b", &WallPiece::b, "arc: axial semi-axis (head height) [m], > 0")
      .def_readwrite("a", &WallPiece::a, "arc: radial semi-axis (head radius) [m], > 0")
      .def_readwrite("alpha0", &WallPiece::alpha0, "arc: start angle [rad]")
      .def_readwrite("alpha1", &WallPiece::alpha1, "arc: end angle [rad]")
      .def("at", &WallPiece::at, py::arg("t"), "The MeridianPoint at parameter t in [0, 1].")
      .def("z_begin", &WallPiece::z_begin, "height of the lower end [m]")
      .def("z_end", &WallPiece::z_end, "height of the upper end [m]")
      .def("flat", &WallPiece::flat, "True for a flat (constant-z) piece, i.e. a flat bottom")
      .def("parameter_at_height", &WallPiece::parameter_at_height, py::arg("z"),
           "The parameter where the piece reaches height z [m] (clamped to [0, 1]); not for "
           "flat pieces.")
      .def("radius_squared", &WallPiece::radius_squared, py::arg("z"),
           "Squared radius at height z [m] inside the piece [m^2].")
      .def("length", &WallPiece::length, py::arg("t0") = 0.0, py::arg("t1") = 1.0,
           "Arc length of the part t in [t0, t1] [m].")
      .def("__repr__", [](const WallPiece& p) {
        const auto f = [](double v) { return slosh::detail::format_value(v); };
        if (!p.arc)
          return "WallPiece(z0=" + f(p.z0) + ", r0=" + f(p.r0) + ", z1=" + f(p.z1) +
                 ", r1=" + f(p.r1) + ")";
        return "WallPiece(arc=True, zc=" + f(p.zc) + ", b=" + f(p.b) + ", a=" + f(p.a) +
               ", alpha0=" + f(p.alpha0) + ", alpha1=" + f(p.alpha1) + ")";
      });
  py::reinterpret_borrow<py::class_<TankShape>>(m.attr("TankShape"))
      .def_property_readonly(
          "pieces", [](const TankShape& s) { return s.pieces(); },
          "the wall pieces from the bottom up (WallPiece copies)");
}

}  // namespace slosh::python
