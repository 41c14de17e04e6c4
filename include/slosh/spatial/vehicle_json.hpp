// SPDX-License-Identifier: MIT
// A spatial vehicle described in a JSON file: the body, the engine and the tanks, each tank
// with explicit elements or a shape, fill and density (its equivalent model from slosh::tanks).
// Needs nlohmann-json (Debian: nlohmann-json3-dev).
//
// Format (units SI; vectors [x, y, z] in body axes; an inertia is [Ixx, Iyy, Izz] or a
// symmetric 3 x 3 array of rows):
//   {
//     "body": {"m": 975, "inertia": [150, 400, 400], "centre": [-0.6, 0, 0],
//              "F": 2450, "engine": [-1.8, 0, 0]},
//     "tanks": [
//       {"name": "fuel", "centre": [0, 0, 0],
//        "fixed": {"m0": 205, "position": [0.135, 0, 0], "inertia": [0, 44.1, 44.1]},
//        "elements": [
//          {"kind": "spherical_pendulum", "m": 195, "I": 10, "a": 0.3, "epsilon": 0.5,
//           "hinge": [0.1, 0, 0]},
//          {"kind": "spring_mass_2d", "m": 6.5, "k_z": 120, "k_y": 120, "c_z": 2.75,
//           "c_y": 2.75, "I": 1, "rest": [0.035, 0, 0]}]},
//       {"name": "oxidizer", "centre": [0.1, 0.45, 0],
//        "shape": {"type": "cylinder", "radius": 0.3, "fill_height": 0.5, "x_bottom": -0.25,
//                  "density": 1440, "modes": 2, "element": "spring_mass_2d",
//                  "damping_ratio": 0.005}}]
//   }
// The keys are the C++ fields' names (RigidBody, FixedMass, SphericalPendulumParameters,
// SpringMass2DParameters); omitted numbers are 0 and omitted vectors the origin. A tank has either
// "fixed" and "elements" (both optional) or "shape". Shapes: "cylinder" (radius, closed form),
// "sphere" (radius), "capsule" (radius, cylinder_length), "elliptical_heads" (radius,
// cylinder_length, head_height), the last three by finite elements; "fill_height" from the tank's
// bottom, "x_bottom" the bottom's body x relative to the tank's centre, "element" the modes' kind:
// spherical_pendulum (the default) or spring_mass_2d. The shapes' slosh
// parameters follow the axial acceleration F / (total mass), which depends on the liquid masses:
// solved by one fixed-point pass (the liquid mass does not depend on the acceleration).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "slosh/core/errors.hpp"
#include "slosh/core/files.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/spatial/vehicle.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::spatial {

namespace json_detail {
using json = nlohmann::json;

[[noreturn]] inline void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

inline std::string got(const json& j) {
  std::string g = j.type_name();
  if (j.is_primitive() && !j.is_null()) (g += ' ') += j.dump();
  return g;
}

inline void keys(const std::string& field, const json& j,
                 std::initializer_list<std::string_view> allowed) {
  if (!j.is_object()) fail(field, "expected an object, got " + got(j));
  for (const auto& item : j.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || item.key() == a;
    if (known) continue;
    std::string list;
    for (std::string_view a : allowed) (list += list.empty() ? "" : ", ") += a;
    fail(field + (field.empty() ? "" : ".") + item.key(), "unknown key (allowed: " + list + ")");
  }
}

inline const json& at(const std::string& field, const json& j, const char* key) {
  if (!j.contains(key)) fail(field + (field.empty() ? "" : ".") + key, "missing");
  return j.at(key);
}

inline double number(const std::string& field, const json& j) {
  if (!j.is_number()) fail(field, "expected a number, got " + got(j));
  const double v = j.get<double>();
  require_finite(field, v);
  return v;
}

inline double number(const std::string& field, const json& j, const char* key, double fallback) {
  return j.contains(key) ? number(field + "." + key, j.at(key)) : fallback;
}

inline Eigen::Vector3d vec3(const std::string& field, const json& j) {
  if (!j.is_array() || j.size() != 3) fail(field, "expected an array of 3 numbers, got " + got(j));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v(i) = number(field + "[" + std::to_string(i) + "]", j[static_cast<std::size_t>(i)]);
  return v;
}

inline Eigen::Vector3d vec3(const std::string& field, const json& j, const char* key) {
  return j.contains(key) ? vec3(field + "." + key, j.at(key)) : Eigen::Vector3d::Zero();
}

/// [Ixx, Iyy, Izz] or [[...], [...], [...]].
inline Eigen::Matrix3d inertia(const std::string& field, const json& j) {
  if (j.is_array() && j.size() == 3 && j[0].is_number()) return vec3(field, j).asDiagonal();
  if (!j.is_array() || j.size() != 3)
    fail(field, "expected [Ixx, Iyy, Izz] or a 3 x 3 array of rows, got " + got(j));
  Eigen::Matrix3d I;
  for (int r = 0; r < 3; ++r)
    I.row(r) =
        vec3(field + "[" + std::to_string(r) + "]", j[static_cast<std::size_t>(r)]).transpose();
  return I;
}

inline Eigen::Matrix3d inertia(const std::string& field, const json& j, const char* key) {
  return j.contains(key) ? inertia(field + "." + key, j.at(key)) : Eigen::Matrix3d::Zero();
}

inline ElementKind kind(const std::string& field, const json& j) {
  if (!j.is_string())
    fail(field, "expected \"spherical_pendulum\" or \"spring_mass_2d\", got " + got(j));
  const std::string s = j.get<std::string>();
  if (s == "spherical_pendulum") return ElementKind::SphericalPendulum;
  if (s == "spring_mass_2d") return ElementKind::SpringMass2D;
  fail(field, "unknown element kind \"" + s + "\" (allowed: spherical_pendulum, spring_mass_2d)");
}

/// Validates element `e` and names its JSON path in the message (the vehicle's C++ path has a
/// `.pendulum` or `.spring` level the file does not).
inline Element validated(Element e, const std::string& field) {
  try {
    validate(e, field);
  } catch (const std::invalid_argument& ex) {
    std::string what = ex.what();
    for (const char* level : {".pendulum.", ".spring."}) {
      const std::string from = field + level;
      if (what.compare(0, from.size(), from) == 0) what = field + "." + what.substr(from.size());
    }
    throw std::invalid_argument(what);
  }
  return e;
}

inline Element element(const std::string& field, const json& j) {
  if (!j.is_object()) fail(field, "expected an object, got " + got(j));
  const ElementKind k = kind(field + ".kind", at(field, j, "kind"));
  if (k == ElementKind::SphericalPendulum) {
    keys(field, j, {"kind", "m", "I", "a", "epsilon", "hinge"});
    SphericalPendulumParameters p;
    p.m = number(field + ".m", at(field, j, "m"));
    p.I = number(field, j, "I", 0.0);
    p.a = number(field + ".a", at(field, j, "a"));
    p.epsilon = number(field, j, "epsilon", 0.0);
    p.hinge = vec3(field, j, "hinge");
    return validated(Element::make_pendulum(p), field);
  }
  keys(field, j, {"kind", "m", "k_z", "k_y", "c_z", "c_y", "I", "rest"});
  SpringMass2DParameters p;
  p.m = number(field + ".m", at(field, j, "m"));
  p.k_z = number(field + ".k_z", at(field, j, "k_z"));
  p.k_y = number(field + ".k_y", at(field, j, "k_y"));
  p.c_z = number(field, j, "c_z", 0.0);
  p.c_y = number(field, j, "c_y", 0.0);
  p.I = number(field, j, "I", 0.0);
  p.rest = vec3(field, j, "rest");
  return validated(Element::make_spring_mass(p), field);
}

/// A shape-described tank's equivalent model at the axial acceleration `a`.
inline tanks::EquivalentModel shape_model(const std::string& field, const json& s, double a) {
  const json& type = at(field, s, "type");
  if (!type.is_string()) fail(field + ".type", "expected a string, got " + got(type));
  const std::string t = type.get<std::string>();
  if (t == "capsule") {
    keys(field, s,
         {"type", "radius", "cylinder_length", "fill_height", "x_bottom", "density", "modes",
          "element", "damping_ratio"});
  } else if (t == "elliptical_heads") {
    keys(field, s,
         {"type", "radius", "cylinder_length", "head_height", "fill_height", "x_bottom", "density",
          "modes", "element", "damping_ratio"});
  } else {
    keys(field, s,
         {"type", "radius", "fill_height", "x_bottom", "density", "modes", "element",
          "damping_ratio"});
  }
  const double radius = number(field + ".radius", at(field, s, "radius"));
  const double fill = number(field + ".fill_height", at(field, s, "fill_height"));
  const double density = number(field + ".density", at(field, s, "density"));
  const json& modes_j = at(field, s, "modes");
  if (!modes_j.is_number_integer())
    fail(field + ".modes", "expected an integer, got " + got(modes_j));
  const std::int64_t modes64 = modes_j.get<std::int64_t>();
  if (modes64 < 1 || modes64 > 1000)
    fail(field + ".modes", "= " + std::to_string(modes64) + ": must be in [1, 1000]");
  const int modes = static_cast<int>(modes64);
  // The tank solvers name their own arguments (n_modes, fill_height, ...): the file's keys.
  const auto prefixed = [&](auto&& build) {
    try {
      return build();
    } catch (const std::invalid_argument& e) {
      std::string what = e.what();
      if (what.compare(0, 7, "n_modes") == 0) what = "modes" + what.substr(7);
      throw std::invalid_argument(field + "." + what);
    }
  };
  if (t == "cylinder")
    return prefixed([&] { return tanks::cylinder_model(radius, fill, a, density, modes); });
  tanks::TankShape shape = [&] {
    if (t == "sphere") return prefixed([&] { return tanks::TankShape::sphere(radius); });
    if (t == "capsule")
      return prefixed([&] {
        return tanks::TankShape::capsule(
            radius, number(field + ".cylinder_length", at(field, s, "cylinder_length")));
      });
    if (t == "elliptical_heads")
      return prefixed([&] {
        return tanks::TankShape::elliptical_heads(
            radius, number(field + ".cylinder_length", at(field, s, "cylinder_length")),
            number(field + ".head_height", at(field, s, "head_height")));
      });
    fail(field + ".type",
         "unknown shape \"" + t + "\" (allowed: cylinder, sphere, capsule, elliptical_heads)");
  }();
  return prefixed([&] { return tanks::axisymmetric_model(shape, fill, a, density, modes); });
}

/// The model `m` at the axial acceleration a: lambda_n, the masses and positions do not depend
/// on a; omega_n = sqrt(a lambda_n), as the tank solvers form it (so bit for bit the model
/// solved at a).
inline tanks::EquivalentModel at_acceleration(tanks::EquivalentModel m, double a) {
  m.acceleration = a;
  for (auto& md : m.modes) md.omega = std::sqrt(a * md.lambda);
  return m;
}

/// The spatial tank of a shape-described tank's model (solved at any acceleration) at the
/// axial acceleration a.
inline Tank shape_tank(const std::string& field, const json& s,
                       const tanks::EquivalentModel& solved, const std::string& name,
                       const Eigen::Vector3d& centre, double a) {
  const tanks::EquivalentModel m = at_acceleration(solved, a);
  const ElementKind k = s.contains("element") ? kind(field + ".element", s.at("element"))
                                              : ElementKind::SphericalPendulum;
  std::vector<double> zeta;
  if (s.contains("damping_ratio")) {
    zeta.push_back(number(field + ".damping_ratio", s.at("damping_ratio")));
    if (!(zeta[0] >= 0.0))
      fail(field + ".damping_ratio",
           "= " + slosh::detail::format_value(zeta[0]) + ": must be >= 0");
  }
  const double x_bottom = number(field + ".x_bottom", at(field, s, "x_bottom"));
  try {
    return tank_from_model(m, centre, x_bottom, k, name, zeta);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(field + ": " + e.what());
  }
}
}  // namespace json_detail

/// The spatial vehicle described by JSON text (format in the file comment).
/// @param source names the text in error messages (a file name).
/// @throws std::invalid_argument "<source>: <field>: <problem>" for invalid JSON (line and
///         column), an unknown or missing key, a value of the wrong type, or a parameter the
///         vehicle refuses (then the vehicle's field, e.g. "tanks[1].elements[0].pendulum.a").
inline Vehicle parse_vehicle_json(std::string_view text, const std::string& source = "<string>") {
  using json_detail::json;
  try {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      std::string what = e.what();
      if (!what.empty() && what.front() == '[') what.erase(0, what.find("] ") + 2);
      throw std::invalid_argument("invalid JSON: " + what);
    }
    json_detail::keys("", j, {"body", "tanks"});
    const json& b = json_detail::at("", j, "body");
    json_detail::keys("body", b, {"m", "inertia", "centre", "F", "engine"});
    RigidBody body;
    body.m = json_detail::number("body.m", json_detail::at("body", b, "m"));
    body.inertia = json_detail::inertia("body.inertia", json_detail::at("body", b, "inertia"));
    body.centre = json_detail::vec3("body", b, "centre");
    body.F = json_detail::number("body", b, "F", 0.0);
    body.engine = json_detail::vec3("body", b, "engine");
    const json none = json::array();
    const json& tanks_j = j.contains("tanks") ? j.at("tanks") : none;
    if (!tanks_j.is_array())
      json_detail::fail("tanks", "expected an array, got " + json_detail::got(tanks_j));
    // Explicit tanks first (their masses are known), then the shapes at a = F / total mass.
    std::vector<Tank> tanks(tanks_j.size());
    double known_mass = body.m;
    std::vector<std::size_t> shaped;
    for (std::size_t t = 0; t < tanks_j.size(); ++t) {
      const std::string f = "tanks[" + std::to_string(t) + "]";
      const json& tj = tanks_j[t];
      json_detail::keys(f, tj, {"name", "centre", "fixed", "elements", "shape"});
      Tank& tk = tanks[t];
      if (tj.contains("name") && !tj.at("name").is_string())
        json_detail::fail(f + ".name", "expected a string, got " + json_detail::got(tj.at("name")));
      tk.name =
          tj.contains("name") ? tj.at("name").get<std::string>() : "tank_" + std::to_string(t + 1);
      tk.centre = json_detail::vec3(f, tj, "centre");
      if (tj.contains("shape")) {
        if (tj.contains("fixed") || tj.contains("elements"))
          json_detail::fail(f + ".shape", "a tank has either a shape or fixed/elements, not both");
        shaped.push_back(t);
        continue;
      }
      if (tj.contains("fixed")) {
        const json& fj = tj.at("fixed");
        json_detail::keys(f + ".fixed", fj, {"m0", "position", "inertia"});
        tk.fixed.m0 = json_detail::number(f + ".fixed", fj, "m0", 0.0);
        tk.fixed.position = json_detail::vec3(f + ".fixed", fj, "position");
        tk.fixed.inertia = json_detail::inertia(f + ".fixed", fj, "inertia");
      }
      if (tj.contains("elements")) {
        const json& ej = tj.at("elements");
        if (!ej.is_array())
          json_detail::fail(f + ".elements", "expected an array, got " + json_detail::got(ej));
        for (std::size_t e = 0; e < ej.size(); ++e)
          tk.elements.push_back(
              json_detail::element(f + ".elements[" + std::to_string(e) + "]", ej[e]));
      }
      known_mass += tk.fixed.m0;
      for (const Element& e : tk.elements) known_mass += e.mass();
    }
    // The models are solved once at a = 1 (the liquid masses, lambda_n and the mode shapes do
    // not depend on a); their frequencies follow a = F / total mass (at_acceleration).
    double liquid = 0.0;
    std::vector<tanks::EquivalentModel> solved;
    for (std::size_t t : shaped) {
      const std::string f = "tanks[" + std::to_string(t) + "].shape";
      solved.push_back(json_detail::shape_model(f, tanks_j[t].at("shape"), 1.0));
      liquid += solved.back().liquid_mass;
    }
    const double a = body.F / (known_mass + liquid);
    if (!shaped.empty() && !(a > 0.0))
      json_detail::fail("body.F",
                        "must be > 0 for a tank given by its shape (its slosh "
                        "parameters follow the axial acceleration F / mass)");
    for (std::size_t k = 0; k < shaped.size(); ++k) {
      const std::size_t t = shaped[k];
      const std::string f = "tanks[" + std::to_string(t) + "].shape";
      tanks[t] = json_detail::shape_tank(f, tanks_j[t].at("shape"), solved[k], tanks[t].name,
                                         tanks[t].centre, a);
    }
    return Vehicle(body, std::move(tanks));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

/// Reads and parses a vehicle file; as parse_vehicle_json() with the file name as source.
/// @throws std::invalid_argument also when the file cannot be read.
inline Vehicle read_vehicle_file(const std::filesystem::path& path) {
  return parse_vehicle_json(read_text_file(path, "vehicle file"), path.string());
}

}  // namespace slosh::spatial
