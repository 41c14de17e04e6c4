// SPDX-License-Identifier: MIT
// The three-dimensional AVUM-like case (beyond the thesis, which is planar), shared by the
// example spatial_avum, the spatial campaign scenario and the benchmarks: the Table 3.1 dry body
// with a UDMH tank on the axis and an N2O4 tank off it, the liquids' equivalent models from the
// tank geometry (slosh/tanks), and the example's initial state.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/spatial/planar.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/spatial/vehicle.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::spatial {

/// The assumptions of the 3-D AVUM case (docs/reproduction.md section 9). SI units.
struct AvumOptions {
  /// The fuel tank: "sphere" (radius fuel_sphere_radius, finite-element modes) or "cylinder"
  /// (radius fuel_cylinder_radius, closed-form modes).
  std::string fuel_tank = "sphere";
  double fuel_mass = 400.0;           ///< UDMH mass [kg] (Table 3.1: 406.5 kg of fuel), > 0
  double ox_mass = 250.0;             ///< N2O4 mass [kg], > 0
  double fuel_density = 790.0;        ///< UDMH [kg/m^3]
  double ox_density = 1440.0;         ///< N2O4 [kg/m^3]
  double fuel_sphere_radius = 0.55;   ///< [m]: about 66 % of its diameter filled
  double fuel_cylinder_radius = 0.5;  ///< [m]
  double ox_radius = 0.3;             ///< oxidizer cylinder radius [m]
  /// Fuel tank centre (mid-height of its liquid for the cylinder, the sphere's centre), body
  /// axes [m].
  Eigen::Vector3d fuel_centre = Eigen::Vector3d::Zero();
  /// Oxidizer tank centre (mid-height of its liquid), body axes [m]: 0.45 m off the axis and
  /// forward of the fuel sphere (its bottom 0.09 m ahead of the sphere's top).
  Eigen::Vector3d ox_centre = Eigen::Vector3d(0.95, 0.45, 0.0);
  double roll_inertia = 150.0;  ///< dry roll inertia [kg m^2] (assumed; the thesis gives none)
  double slosh_zeta = 0.05;     ///< damping ratio of every mode (Table 3.1's own: 0.0502, 0.0492)
  int modes = 2;                ///< modes per tank, >= 1
  /// Move the dry mass centre laterally so that the loaded vehicle's mass centre is on the
  /// thrust axis (else the oxidizer's offset needs a trim deflection of about 4 deg).
  bool balance = true;
  /// With balance = false: the dry mass centre's lateral (y, z) [m] (e.g. the balanced nominal
  /// vehicle's, for a dispersed one); NaN keeps Table 3.1's (0, 0).
  double dry_centre_y = std::numeric_limits<double>::quiet_NaN();
  double dry_centre_z = std::numeric_limits<double>::quiet_NaN();
  /// The dry body, when given: replaces Table 3.1's (from_planar with roll_inertia) whole, and
  /// then dry_centre_y and dry_centre_z are not used (balance still moves its centre).
  std::optional<RigidBody> body{};
};

/// A tank's liquid: its equivalent model and where its bottom is.
struct AvumLiquid {
  tanks::EquivalentModel model;
  double x_bottom = 0.0;  ///< liquid bottom relative to the tank centre [m]
  std::string shape;      ///< one line, e.g. "sphere R = 0.55 m (finite elements)"
};

/// The case: the vehicle and how it was made.
struct AvumCase {
  Vehicle vehicle;
  AvumLiquid fuel, ox;
  double accel = 0.0;  ///< axial acceleration F / (total mass) the models were made at [m/s^2]
};

namespace detail {
inline std::string avum_metres(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
inline AvumLiquid avum_fuel_liquid(const AvumOptions& o, double accel) {
  AvumLiquid l;
  if (o.fuel_tank == "sphere") {
    const auto shape = tanks::TankShape::sphere(o.fuel_sphere_radius);
    const double h = shape.height_at_volume(o.fuel_mass / o.fuel_density);
    l.model = tanks::axisymmetric_model(shape, h, accel, o.fuel_density, o.modes);
    l.x_bottom = -o.fuel_sphere_radius;
    l.shape = "sphere R = " + avum_metres(o.fuel_sphere_radius) + " m (finite elements)";
  } else {
    const double R = o.fuel_cylinder_radius,
                 h = o.fuel_mass / (o.fuel_density * std::numbers::pi * R * R);
    l.model = tanks::cylinder_model(R, h, accel, o.fuel_density, o.modes);
    l.x_bottom = -0.5 * h;
    l.shape = "cylinder R = " + avum_metres(R) + " m (closed form)";
  }
  return l;
}
inline AvumLiquid avum_ox_liquid(const AvumOptions& o, double accel) {
  AvumLiquid l;
  const double R = o.ox_radius, h = o.ox_mass / (o.ox_density * std::numbers::pi * R * R);
  l.model = tanks::cylinder_model(R, h, accel, o.ox_density, o.modes);
  l.x_bottom = -0.5 * h;
  l.shape = "cylinder R = " + avum_metres(R) + " m (closed form)";
  return l;
}
}  // namespace detail

/// Builds the 3-D AVUM case: the Table 3.1 dry body (spatial::from_planar with roll_inertia),
/// the fuel tank's modes as spherical pendulums and the oxidizer's as 2-D spring-masses. The
/// liquid models are made at the axial acceleration F / (total mass) of a first model at the dry
/// body's acceleration (one iteration: the modal masses and lengths do not depend on it, only
/// the frequencies do).
/// @throws std::invalid_argument naming the field for a bad option (a tank that cannot hold its
///         liquid, a non-positive mass, modes < 1, an unknown fuel_tank).
inline AvumCase avum_case(const AvumOptions& o) {
  if (o.fuel_tank != "sphere" && o.fuel_tank != "cylinder")
    throw std::invalid_argument("AvumOptions.fuel_tank = '" + o.fuel_tank +
                                "': must be \"sphere\" or \"cylinder\"");
  require_positive("AvumOptions.fuel_mass", o.fuel_mass);
  require_positive("AvumOptions.ox_mass", o.ox_mass);
  if (o.modes < 1) throw_invalid("AvumOptions.modes", o.modes, "must be >= 1");
  const slosh::RigidBody planar = slosh::presets::avum_two_mass().parameters.body;
  RigidBody body = o.body ? *o.body : from_planar(planar, o.roll_inertia);
  if (!o.balance && !o.body) {
    if (!std::isnan(o.dry_centre_y)) body.centre(1) = o.dry_centre_y;
    if (!std::isnan(o.dry_centre_z)) body.centre(2) = o.dry_centre_z;
  }
  double accel = body.F / body.m;
  {
    // The first model's liquid masses: density x the liquid's volume at the fill height, as the
    // models compute them (no finite-element solve for the sphere's, which costs about 30 ms).
    double fuel_mass = 0.0;
    if (o.fuel_tank == "sphere") {
      const auto shape = tanks::TankShape::sphere(o.fuel_sphere_radius);
      fuel_mass = o.fuel_density *
                  shape.liquid(shape.height_at_volume(o.fuel_mass / o.fuel_density)).volume;
    } else {
      fuel_mass = detail::avum_fuel_liquid(o, accel).model.liquid_mass;
    }
    const double total = body.m + fuel_mass + detail::avum_ox_liquid(o, accel).model.liquid_mass;
    accel = body.F / total;
  }
  AvumLiquid fuel = detail::avum_fuel_liquid(o, accel), ox = detail::avum_ox_liquid(o, accel);
  const std::vector<double> zeta{o.slosh_zeta};
  std::vector<Tank> tanks{tank_from_model(fuel.model, o.fuel_centre, fuel.x_bottom,
                                          ElementKind::SphericalPendulum, "fuel", zeta),
                          tank_from_model(ox.model, o.ox_centre, ox.x_bottom,
                                          ElementKind::SpringMass2D, "oxidizer", zeta)};
  if (o.balance) {
    const Vehicle unbalanced(body, tanks);
    const Eigen::Vector3d c = unbalanced.mass_centre(unbalanced.rest_state());
    body.centre(1) -= c(1) * unbalanced.mass() / body.m;
    body.centre(2) -= c(2) * unbalanced.mass() / body.m;
  }
  return AvumCase{Vehicle(body, std::move(tanks)), std::move(fuel), std::move(ox), accel};
}

/// The example's initial state: a 3 deg pitch and -2 deg yaw error (roll 0), a 0.05 rad/s roll
/// rate, v = (3000, 20, 150) m/s, and the first fuel mode swung 5 deg towards +z.
inline Eigen::VectorXd avum_initial_state(const Vehicle& v) {
  constexpr double deg = std::numbers::pi / 180.0;
  Eigen::VectorXd x0 = v.rest_state(quaternion_from_euler(0.0, 3.0 * deg, -2.0 * deg));
  x0.segment<3>(Spatial::kV) = Eigen::Vector3d(3000.0, 20.0, 150.0);
  x0(Spatial::kW) = 0.05;
  x0(Spatial::kRigidStates) = 5.0 * deg;  // psi_1: fuel mode 1, towards +z
  return x0;
}

}  // namespace slosh::spatial
