// SPDX-License-Identifier: MIT
// Axisymmetric tank shapes: the meridian wall r = R(z), the volume-height relation V(h) and its
// inverse, and the mass properties of the liquid at a fill height (docs/tanks.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "slosh/core/errors.hpp"

namespace slosh::tanks {

/// Smallest tank dimension the tanks module accepts (a radius, a length, a head height, the
/// height of a profile, the fill height of the closed-form cylinder) [m]: below a micrometre the
/// liquid is held by surface tension, not by the axial acceleration, and the linear sloshing
/// theory of this module does not apply (docs/tanks.md, "Plausibility bounds").
inline constexpr double kMinTankDimension = 1e-6;
/// Largest tank dimension [m]: the library's bound on any length or position,
/// kMaxPlausibleLength = 1000 m (a launcher is under 100 m long; a larger value is a unit slip).
/// Within [kMinTankDimension, kMaxTankDimension] the liquid's mass and inertia stay finite for
/// any finite density below 1e280 kg/m^3.
inline constexpr double kMaxTankDimension = kMaxPlausibleLength;

/// Requires a finite tank dimension in [kMinTankDimension, kMaxTankDimension] [m]; throws
/// std::invalid_argument naming the field, the value and the bound.
inline void require_tank_dimension(std::string_view field, double value) {
  require_positive(field, value);
  if (!(value >= kMinTankDimension && value <= kMaxTankDimension))
    throw_invalid(field, value,
                  "is implausible: a tank dimension must be in [1e-6 m, 1000 m] (SI units, "
                  "metres; tanks::kMinTankDimension, tanks::kMaxTankDimension)");
}

/// As require_tank_dimension, but 0 is allowed (e.g. no cylindrical part between two heads).
inline void require_tank_dimension_or_zero(std::string_view field, double value) {
  require_non_negative(field, value);
  if (value != 0.0 && !(value >= kMinTankDimension && value <= kMaxTankDimension))
    throw_invalid(field, value,
                  "is implausible: must be 0 or in [1e-6 m, 1000 m] (SI units, metres; "
                  "tanks::kMinTankDimension, tanks::kMaxTankDimension)");
}

/// A point of the meridian plane: axial height z above the tank bottom and radius r.
struct MeridianPoint {
  double z = 0.0;  ///< axial height above the tank bottom (along +x of the body axes) [m]
  double r = 0.0;  ///< distance from the tank axis [m], >= 0
};

/// One piece of the tank wall in the meridian plane, parameterised by t in [0, 1] from its
/// lower end to its upper end.
///
/// A line runs from (z0, r0) to (z1, r1) (z1 >= z0; z1 == z0 only for a flat bottom). An arc is a
/// quarter (or part) of the ellipse z = zc - b cos(alpha), r = a sin(alpha) for alpha from
/// alpha0 to alpha1 (0 <= alpha0 < alpha1 <= pi): a head of axial height b and radius a.
struct WallPiece {
  bool arc = false;     ///< false: straight line; true: elliptical arc
  double z0 = 0.0;      ///< line: lower end height [m]
  double r0 = 0.0;      ///< line: lower end radius [m]
  double z1 = 0.0;      ///< line: upper end height [m]
  double r1 = 0.0;      ///< line: upper end radius [m]
  double zc = 0.0;      ///< arc: axial position of the ellipse centre [m]
  double b = 0.0;       ///< arc: axial semi-axis (head height) [m], > 0
  double a = 0.0;       ///< arc: radial semi-axis (head radius) [m], > 0
  double alpha0 = 0.0;  ///< arc: start angle [rad]
  double alpha1 = 0.0;  ///< arc: end angle [rad]

  /// The point at parameter t in [0, 1].
  [[nodiscard]] MeridianPoint at(double t) const {
    if (!arc) return {z0 + t * (z1 - z0), r0 + t * (r1 - r0)};
    const double al = alpha0 + t * (alpha1 - alpha0);
    return {zc - b * std::cos(al), a * std::sin(al)};
  }
  /// Height of the lower end [m].
  [[nodiscard]] double z_begin() const { return at(0.0).z; }
  /// Height of the upper end [m].
  [[nodiscard]] double z_end() const { return at(1.0).z; }
  /// True for a flat (constant-z) piece, i.e. a flat bottom.
  [[nodiscard]] bool flat() const { return !arc && z1 == z0; }
  /// The parameter where the piece reaches height z (clamped to [0, 1]); not for flat pieces.
  [[nodiscard]] double parameter_at_height(double z) const {
    double t = 0.0;
    if (!arc) {
      t = (z - z0) / (z1 - z0);
    } else {
      const double c = std::clamp((zc - z) / b, -1.0, 1.0);
      t = (std::acos(c) - alpha0) / (alpha1 - alpha0);
    }
    return std::clamp(t, 0.0, 1.0);
  }
  /// Squared radius at height z inside the piece [m^2] (a polynomial in z of degree <= 2).
  [[nodiscard]] double radius_squared(double z) const {
    if (!arc) {
      const double r = r0 + (z - z0) / (z1 - z0) * (r1 - r0);
      return r * r;
    }
    const double u = (z - zc) / b;
    return std::max(0.0, a * a * (1.0 - u * u));
  }
  /// Arc length of the part t in [t0, t1] [m] (8-point Gauss-Legendre on each half).
  [[nodiscard]] double length(double t0 = 0.0, double t1 = 1.0) const {
    if (!arc) return (t1 - t0) * std::hypot(z1 - z0, r1 - r0);
    // 8-point Gauss-Legendre nodes/weights on [-1, 1], applied on two halves.
    static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                    0.9602898564975363};
    static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                    0.1012285362903763};
    double s = 0.0;
    const double da = (alpha1 - alpha0);
    for (int half = 0; half < 2; ++half) {
      const double lo = t0 + (t1 - t0) * 0.5 * half;
      const double hi = lo + (t1 - t0) * 0.5;
      const double mid = 0.5 * (lo + hi);
      const double rad = 0.5 * (hi - lo);
      for (int k = 0; k < 4; ++k) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
          const double al = alpha0 + (mid + sgn * rad * x[k]) * da;
          s += w[k] * rad * da * std::hypot(b * std::sin(al), a * std::cos(al));
        }
      }
    }
    return s;
  }
};

/// Volume and mass-distribution integrals of the liquid below a fill height (geometry only,
/// per unit density).
struct LiquidGeometry {
  double fill_height = 0.0;          ///< h, free-surface height above the tank bottom [m]
  double volume = 0.0;               ///< V = pi int_0^h R(z)^2 dz [m^3]
  double centroid = 0.0;             ///< axial centroid height above the bottom [m]
  double free_surface_radius = 0.0;  ///< R(h) [m]
  /// pitch second moment int (z - centroid)^2 + y^2 dV about the centroid [m^5] (y lateral)
  double pitch_moment_about_centroid = 0.0;
  /// free-surface area moment I_F = int_F y^2 dS = pi R(h)^4 / 4 [m^4]
  double free_surface_moment = 0.0;
};

/// An axisymmetric tank: its meridian wall as pieces from the bottom (on the axis, z = 0) up.
///
/// Heights z are measured along the vehicle axis (+x of the body axes) from the tank bottom, the
/// aft-most wetted point, onto which the thrust acceleration presses the liquid.
class TankShape {
 public:
  /// Upright circular cylinder of radius R [m] with a flat bottom and a straight wall of length
  /// H [m] (the top is not modelled; a fill up to h = H is allowed).
  static TankShape cylinder(double radius, double length) {
    require_tank_dimension("cylinder.radius", radius);
    require_tank_dimension("cylinder.length", length);
    TankShape s;
    s.name_ = "cylinder";
    s.pieces_.push_back(line(0.0, 0.0, 0.0, radius));
    s.pieces_.push_back(line(0.0, radius, length, radius));
    s.closed_top_ = false;
    return s;
  }
  /// Sphere of radius R [m].
  static TankShape sphere(double radius) {
    require_tank_dimension("sphere.radius", radius);
    TankShape s = headed("sphere", radius, 0.0, radius);
    return s;
  }
  /// Cylinder of radius R [m] and straight length Lc >= 0 [m] between two hemispherical heads.
  static TankShape capsule(double radius, double cylinder_length) {
    require_tank_dimension("capsule.radius", radius);
    require_tank_dimension_or_zero("capsule.cylinder_length", cylinder_length);
    return headed("capsule", radius, cylinder_length, radius);
  }
  /// Cylinder of radius R [m] and straight length Lc >= 0 [m] between two elliptical (semi-
  /// ellipsoidal) heads of axial height b [m] (b = R: hemispheres).
  static TankShape elliptical_heads(double radius, double cylinder_length, double head_height) {
    require_tank_dimension("elliptical_heads.radius", radius);
    require_tank_dimension_or_zero("elliptical_heads.cylinder_length", cylinder_length);
    require_tank_dimension("elliptical_heads.head_height", head_height);
    return headed("elliptical_heads", radius, cylinder_length, head_height);
  }
  /// A user meridian profile: points (z, r) from the bottom up, joined by straight lines.
  ///
  /// Rules (std::invalid_argument otherwise): at least 2 points; all finite; r >= 0; the first
  /// point on the axis (r = 0: the bottom is closed); z strictly increasing, except that the
  /// first segment may be flat (a flat bottom); r > 0 at every interior point; the last point
  /// either on the axis (a closed top) or off it (an open top, fill up to the last z). Heights
  /// are re-measured from the first point, which becomes the tank bottom z = 0. Plausibility
  /// (docs/tanks.md): every r and every height above the first point at most kMaxTankDimension,
  /// the tank height and its largest radius at least kMinTankDimension.
  static TankShape profile(const std::vector<MeridianPoint>& points) {
    if (points.size() < 2)
      throw_invalid("profile.size", static_cast<double>(points.size()), "must be >= 2");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string f = indexed("profile", static_cast<long>(i));
      require_finite(std::string(f).append(".z"), points[i].z);
      require_non_negative(std::string(f).append(".r"), points[i].r);
    }
    if (points[0].r != 0.0)
      throw_invalid("profile[0].r", points[0].r, "must be 0 (the bottom must be closed)");
    for (std::size_t i = 1; i < points.size(); ++i) {
      const std::string f = indexed("profile", static_cast<long>(i)).append(".z");
      const bool flat_bottom_ok = (i == 1);
      if (flat_bottom_ok ? !(points[i].z >= points[i - 1].z) : !(points[i].z > points[i - 1].z))
        throw_invalid(f, points[i].z,
                      "must be > the previous z (r = R(z) must be a function of height; only "
                      "the first segment may be flat)");
      if (i + 1 < points.size() && !(points[i].r > 0.0))
        throw_invalid(indexed("profile", static_cast<long>(i)).append(".r"), points[i].r,
                      "must be > 0 at an interior point (the tank would pinch off)");
    }
    if (points.size() == 2 && points[1].z == points[0].z)
      throw_invalid("profile[1].z", points[1].z, "a flat bottom alone encloses no volume");
    double r_max = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string f = indexed("profile", static_cast<long>(i));
      if (!(points[i].z - points[0].z <= kMaxTankDimension))
        throw_invalid(std::string(f).append(".z"), points[i].z,
                      "is implausible: the tank height above the first point must be <= 1000 m "
                      "(SI units, metres; tanks::kMaxTankDimension)");
      if (!(points[i].r <= kMaxTankDimension))
        throw_invalid(std::string(f).append(".r"), points[i].r,
                      "is implausible: must be <= 1000 m (SI units, metres; "
                      "tanks::kMaxTankDimension)");
      r_max = std::max(r_max, points[i].r);
    }
    const std::string last = indexed("profile", static_cast<long>(points.size() - 1));
    if (!(points.back().z - points[0].z >= kMinTankDimension))
      throw_invalid(std::string(last).append(".z"), points.back().z,
                    "is implausible: the tank height above the first point must be >= 1e-6 m "
                    "(tanks::kMinTankDimension)");
    if (!(r_max >= kMinTankDimension))
      throw_invalid("profile.max_radius", r_max,
                    "is implausible: the largest radius must be >= 1e-6 m "
                    "(tanks::kMinTankDimension)");
    TankShape s;
    s.name_ = "profile";
    const double z0 = points[0].z;
    for (std::size_t i = 1; i < points.size(); ++i)
      s.pieces_.push_back(
          line(points[i - 1].z - z0, points[i - 1].r, points[i].z - z0, points[i].r));
    s.closed_top_ = (points.back().r == 0.0);
    return s;
  }

  /// The wall pieces from the bottom up.
  [[nodiscard]] const std::vector<WallPiece>& pieces() const { return pieces_; }
  /// Shape name ("cylinder", "sphere", "capsule", "elliptical_heads", "profile").
  [[nodiscard]] const std::string& name() const { return name_; }
  /// True when the top end is closed on the axis (a full tank then has no free surface).
  [[nodiscard]] bool closed_top() const { return closed_top_; }
  /// Tank height from bottom to top [m].
  [[nodiscard]] double height() const { return pieces_.back().z_end(); }
  /// Height of the geometric centre, half the tank height, above the bottom [m].
  [[nodiscard]] double geometric_centre() const { return 0.5 * height(); }
  /// Largest radius of the wall [m].
  [[nodiscard]] double max_radius() const {
    double r = 0.0;
    for (const auto& p : pieces_)
      for (int k = 0; k <= 64; ++k) r = std::max(r, p.at(k / 64.0).r);
    return r;
  }

  /// Wall radius R(z) at height z in [0, height()] [m] (z below 0: R(0); above the top: the top
  /// radius). Throws std::invalid_argument for a non-finite z.
  [[nodiscard]] double radius_at(double z) const {
    require_finite("TankShape.radius_at.z", z);
    return radius_unchecked(z);
  }

  /// Liquid volume below the fill height h [m^3] (h clamped to [0, height()]). Throws
  /// std::invalid_argument for a non-finite h.
  [[nodiscard]] double volume(double h) const {
    require_finite("TankShape.volume.h", h);
    return liquid_unchecked(h).volume;
  }
  /// Total tank volume [m^3].
  [[nodiscard]] double capacity() const { return liquid_unchecked(height()).volume; }

  /// Fill height h [m] holding the volume V [m^3], 0 <= V <= capacity() (the inverse of
  /// volume(); Newton steps dV/dh = pi R(h)^2 safeguarded by bisection).
  [[nodiscard]] double height_at_volume(double v) const {
    require_non_negative("volume", v);
    const double cap = capacity();
    if (v > cap)
      throw_invalid("volume", v,
                    std::string("must be <= the tank capacity ")
                        .append(slosh::detail::format_value(cap))
                        .append(" m^3"));
    double lo = 0.0;
    double hi = height();
    double h = hi * (v / cap);
    for (int it = 0; it < 200; ++it) {
      const double f = liquid_unchecked(h).volume - v;
      if (f > 0.0)
        hi = h;
      else
        lo = h;
      const double area = std::numbers::pi * std::pow(radius_unchecked(h), 2);
      double next = area > 0.0 ? h - f / area : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - h) <= 1e-15 * height()) return next;
      h = next;
      if (hi - lo <= 1e-15 * height()) break;
    }
    return h;
  }
  /// Fill height [m] for a fill fraction f = V / capacity(), 0 < f <= 1 (f < 1 for a closed top).
  [[nodiscard]] double height_at_fill_fraction(double f) const {
    require_finite("fill_fraction", f);
    if (!(f > 0.0 && f <= 1.0)) throw_invalid("fill_fraction", f, "must be in (0, 1]");
    if (closed_top_ && f == 1.0)
      throw_invalid("fill_fraction", f,
                    "must be < 1 for a tank with a closed top (a full tank has no free surface)");
    return height_at_volume(f * capacity());
  }

  /// Checks a fill height h [m]: 0 < h <= height() and a free surface of positive radius.
  void validate_fill_height(double h) const {
    require_positive("fill_height", h);
    if (h > height())
      throw_invalid("fill_height", h,
                    std::string("must be <= the tank height ")
                        .append(slosh::detail::format_value(height()))
                        .append(" m"));
    if (!(radius_unchecked(h) > 0.0))
      throw_invalid("fill_height", h,
                    "must leave a free surface of positive radius (not at a closed end)");
  }

  /// Volume, centroid and second moments of the liquid below h (exact Gauss quadrature: R^2 is
  /// a polynomial of degree <= 2 in z on every piece; h clamped to [0, height()]). Throws
  /// std::invalid_argument for a non-finite h.
  [[nodiscard]] LiquidGeometry liquid(double h) const {
    require_finite("TankShape.liquid.h", h);
    return liquid_unchecked(h);
  }

 private:
  // radius_at() and liquid() for a finite argument (the public functions check it): the inner
  // loop of height_at_volume(), which its own check covers.
  [[nodiscard]] double radius_unchecked(double z) const {
    for (const auto& p : pieces_) {
      if (p.flat()) continue;
      if (z <= p.z_end()) return std::sqrt(p.radius_squared(std::max(z, p.z_begin())));
    }
    return pieces_.back().at(1.0).r;
  }
  [[nodiscard]] LiquidGeometry liquid_unchecked(double h) const {
    static constexpr double x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static constexpr double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    h = std::clamp(h, 0.0, height());
    double v = 0.0, q = 0.0, zz = 0.0, yy = 0.0;
    for (const auto& p : pieces_) {
      if (p.flat()) continue;
      const double lo = p.z_begin();
      const double hi = std::min(p.z_end(), h);
      if (!(hi > lo)) continue;
      const double mid = 0.5 * (lo + hi), rad = 0.5 * (hi - lo);
      for (int k = 0; k < 3; ++k) {
        const double z = mid + rad * x[k];
        const double r2 = p.radius_squared(z);
        const double wk = w[k] * rad * std::numbers::pi;
        v += wk * r2;
        q += wk * r2 * z;
        zz += wk * r2 * z * z;
        yy += wk * r2 * r2 / 4.0;
      }
    }
    LiquidGeometry g;
    g.fill_height = h;
    g.volume = v;
    g.centroid = v > 0.0 ? q / v : 0.0;
    g.free_surface_radius = radius_unchecked(h);
    g.pitch_moment_about_centroid = zz - v * g.centroid * g.centroid + yy;
    g.free_surface_moment = std::numbers::pi * std::pow(g.free_surface_radius, 4) / 4.0;
    return g;
  }

  static WallPiece line(double z0, double r0, double z1, double r1) {
    WallPiece p;
    p.z0 = z0;
    p.r0 = r0;
    p.z1 = z1;
    p.r1 = r1;
    return p;
  }
  static WallPiece head(double zc, double b, double a, double alpha0, double alpha1) {
    WallPiece p;
    p.arc = true;
    p.zc = zc;
    p.b = b;
    p.a = a;
    p.alpha0 = alpha0;
    p.alpha1 = alpha1;
    return p;
  }
  static TankShape headed(const char* name, double radius, double cyl, double b) {
    TankShape s;
    s.name_ = name;
    const double half = std::numbers::pi / 2.0;
    s.pieces_.push_back(head(b, b, radius, 0.0, half));
    if (cyl > 0.0) s.pieces_.push_back(line(b, radius, b + cyl, radius));
    s.pieces_.push_back(head(b + cyl, b, radius, half, std::numbers::pi));
    s.closed_top_ = true;
    return s;
  }

  std::vector<WallPiece> pieces_;
  std::string name_;
  bool closed_top_ = true;
};

}  // namespace slosh::tanks
