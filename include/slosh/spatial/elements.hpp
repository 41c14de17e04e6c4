// SPDX-License-Identifier: MIT
// The spatial slosh elements: a spherical pendulum (spherical_pendulum.hpp) and a
// two-dimensional spring-mass (spring_mass_2d.hpp), each with two coordinates (first the one
// that moves its mass towards +z, the pitch plane's, then the one towards +y); Element holds
// either kind.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "slosh/spatial/spherical_pendulum.hpp"
#include "slosh/spatial/spring_mass_2d.hpp"

namespace slosh::spatial {

/// The kinds of spatial slosh element.
enum class ElementKind { SphericalPendulum, SpringMass2D };

/// The name of an element kind ("spherical_pendulum", "spring_mass_2d").
inline std::string_view to_string(ElementKind k) {
  return k == ElementKind::SphericalPendulum ? "spherical_pendulum" : "spring_mass_2d";
}

/// One spatial slosh element: its kind and the parameters of that kind (the other kind's
/// parameters are ignored). Build it with pendulum() or spring_mass().
struct Element {
  ElementKind kind = ElementKind::SphericalPendulum;
  SphericalPendulumParameters pendulum{};
  SpringMass2DParameters spring{};

  /// A spherical pendulum element.
  static Element make_pendulum(const SphericalPendulumParameters& p) {
    Element e;
    e.kind = ElementKind::SphericalPendulum;
    e.pendulum = p;
    return e;
  }
  /// A two-dimensional spring-mass element.
  static Element make_spring_mass(const SpringMass2DParameters& p) {
    Element e;
    e.kind = ElementKind::SpringMass2D;
    e.spring = p;
    return e;
  }
  /// The moving mass [kg].
  double mass() const { return kind == ElementKind::SphericalPendulum ? pendulum.m : spring.m; }
  /// Column prefixes of its two coordinates (pendulum: psi, phi; spring-mass: s_z, s_y).
  std::array<std::string_view, 2> names() const {
    if (kind == ElementKind::SphericalPendulum) return {"psi", "phi"};
    return {"s_z", "s_y"};
  }
};

/// Validates element `field` (e.g. "tanks[0].elements[1]"); throws std::invalid_argument naming
/// the field, its value and the rule.
inline void validate(const Element& e, const std::string& field) {
  if (e.kind == ElementKind::SphericalPendulum) {
    validate(e.pendulum, field + ".pendulum");
  } else {
    validate(e.spring, field + ".spring");
  }
}

}  // namespace slosh::spatial
