// SPDX-License-Identifier: MIT
// Tank geometry to equivalent mechanical models (include/slosh/tanks, docs/tanks.md): the
// closed-form cylinder against the literature, the finite-element solver against the closed
// forms, its convergence order, sum rules for every shape, the sphere and capsule against
// analytic limits and published values, damping, validity flags and bad input.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/expect_invalid.hpp"

#include "slosh/models/mass_spring.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/geometry.hpp"

namespace slosh::tanks {
namespace {

constexpr double kPi = std::numbers::pi;

using test::expect_invalid;

FeOptions mesh(int order, int elements) {
  FeOptions o;
  o.order = order;
  o.surface_elements = elements;
  return o;
}

// --- cylinder closed forms -------------------------------------------------------------------

TEST(CylinderClosedForm, BesselJ1PrimeRoots) {
  // Abramowitz & Stegun (1964), Table 9.5, zeros j'_{1,s} of J1' (5 decimals printed).
  const double table[5] = {1.84118, 5.33144, 8.53632, 11.70600, 14.86359};
  const std::vector<double> xi = bessel_j1_prime_zeros(5);
  ASSERT_EQ(xi.size(), 5u);
  for (int s = 0; s < 5; ++s) {
    EXPECT_NEAR(xi[s], table[s], 6e-6) << "root " << s + 1;
    const double d = std::cyl_bessel_j(0.0, xi[s]) - std::cyl_bessel_j(1.0, xi[s]) / xi[s];
    EXPECT_LT(std::abs(d), 1e-14) << "J1'(xi_" << s + 1 << ")";
  }
  // More roots: strictly increasing, spacing tends to pi.
  const std::vector<double> many = bessel_j1_prime_zeros(200);
  for (std::size_t s = 1; s < many.size(); ++s) EXPECT_GT(many[s] - many[s - 1], 3.0);
  EXPECT_NEAR(many[199] - many[198], kPi, 1e-4);
}

TEST(CylinderClosedForm, MatchesPrintedFormulas) {
  // Literature forms (Abramson, NASA SP-106, 1966, ch. 6; Dodge 2000, ch. 3), written out here
  // independently of cylinder.hpp: omega_n^2 = (a/R) xi tanh(xi h/R), m_n/m_F = 2 tanh(xi h/R) /
  // (xi (xi^2 - 1) h/R), spring-mass height above the liquid c.g. h/2 - (2R/xi) tanh(xi h/2R),
  // pendulum length a/omega^2 = R / (xi tanh(xi h/R)).
  const double R = 1.3, h = 2.1, a = 7.5, rho = 800.0;
  const EquivalentModel e = cylinder_model(R, h, a, rho, 3);
  const std::vector<double> xi = bessel_j1_prime_zeros(3);
  const double mF = rho * kPi * R * R * h;
  EXPECT_NEAR(e.liquid_mass, mF, 1e-9 * mF);
  for (int n = 0; n < 3; ++n) {
    const double x = xi[n], t = std::tanh(x * h / R);
    const auto& md = e.modes[n];
    EXPECT_NEAR(md.omega * md.omega, a / R * x * t, 1e-12 * a);
    EXPECT_NEAR(md.mass / mF, 2.0 * t / (x * (x * x - 1.0) * h / R), 1e-13);
    EXPECT_NEAR(md.position - h / 2, h / 2 - 2 * R / x * std::tanh(x * h / (2 * R)), 1e-13);
    EXPECT_NEAR(md.pendulum_length, R / (x * t), 1e-13);
    EXPECT_NEAR(md.hinge_position, md.position + md.pendulum_length, 1e-13);
  }
}

TEST(CylinderClosedForm, SumRules) {
  const double R = 1.0, rho = 1.0;
  for (double h : {0.2, 1.0, 3.0}) {
    const EquivalentModel e = cylinder_model(R, h, 1.0, rho, 2);
    // sum m_n l_n = rho I_F = rho pi R^4 / 4, i.e. sum 1/(xi^2 (xi^2 - 1)) = 1/8 (the identity
    // sum 1/xi_n^2 = 3/8 of the J1' zeros; docs/tanks.md): a check of completeness.
    EXPECT_NEAR(e.all_modes_length_moment, rho * kPi / 4.0, 1e-9);
    // Every mode together sloshes less than the whole liquid: m_0 > 0 (tanh x < x and
    // sum 2/(xi^2 - 1) = 1, docs/tanks.md), and the fixed part with all modes is `impulsive`.
    EXPECT_LT(e.all_modes_mass, e.liquid_mass);
    EXPECT_GT(e.impulsive.mass, 0.0);
    EXPECT_NEAR(e.impulsive.mass + e.all_modes_mass, e.liquid_mass, 1e-12 * e.liquid_mass);
    // Retained-mode fixed part: mass and first moment.
    double m = e.fixed.mass, mz = e.fixed.mass * e.fixed.position;
    for (const auto& md : e.modes) {
      m += md.mass;
      mz += md.mass * md.position;
    }
    EXPECT_NEAR(m, e.liquid_mass, 1e-12 * e.liquid_mass);
    EXPECT_NEAR(mz, e.liquid_mass * h / 2, 1e-12 * e.liquid_mass * h);
    EXPECT_GT(e.fixed.inertia, 0.0);
  }
  // Shallow limit: every mode's tanh(x) ~ x, sum m_n / m_F -> sum 2/(xi^2-1) = 1 (m_0 -> 0).
  const EquivalentModel shallow = cylinder_model(R, 1e-4, 1.0, rho, 1);
  EXPECT_NEAR(shallow.all_modes_mass / shallow.liquid_mass, 1.0, 2e-3);
}

// --- finite elements vs closed forms -----------------------------------------------------------

TEST(FiniteElements, CylinderReproducesClosedForms) {
  const double R = 1.0, a = 9.81, rho = 1000.0;
  const TankShape tank = TankShape::cylinder(R, 3.0);
  for (double h : {0.5, 1.0, 2.0}) {
    const EquivalentModel c = cylinder_model(R, h, a, rho, 3);
    const EquivalentModel f = axisymmetric_model(tank, h, a, rho, 3, mesh(4, 8));
    ASSERT_EQ(f.modes.size(), 3u);
    for (int n = 0; n < 3; ++n) {
      EXPECT_NEAR(f.modes[n].omega / c.modes[n].omega - 1.0, 0.0, 1e-6) << "h=" << h << " n=" << n;
      EXPECT_NEAR(f.modes[n].mass / c.modes[n].mass - 1.0, 0.0, 1e-5) << "h=" << h << " n=" << n;
      EXPECT_NEAR(f.modes[n].position, c.modes[n].position, 1e-5 * R) << "h=" << h << " n=" << n;
      EXPECT_NEAR(f.modes[n].hinge_position, c.modes[n].hinge_position, 1e-5 * R);
    }
    // The rotation coefficient J (closed-form series) and I_0 derived from it.
    EXPECT_NEAR(f.rotation_inertia / c.rotation_inertia - 1.0, 0.0, 1e-5) << "h=" << h;
    EXPECT_NEAR(f.fixed.inertia / c.fixed.inertia - 1.0, 0.0, 1e-5) << "h=" << h;
    EXPECT_NEAR(f.fixed.mass / c.fixed.mass - 1.0, 0.0, 1e-5);
    EXPECT_NEAR(f.fixed.position, c.fixed.position, 1e-5 * R);
    // Impulsive limit: a separate Dirichlet solve in the FE, a mode series in the closed form;
    // slower convergence (the phi = 0 / d phi/dn = n_y corner at the wall-surface contact line).
    EXPECT_NEAR(f.impulsive.mass / c.impulsive.mass - 1.0, 0.0, 2e-4) << "h=" << h;
    EXPECT_NEAR(f.impulsive.inertia / c.impulsive.inertia - 1.0, 0.0, 2e-4) << "h=" << h;
  }
}

TEST(FiniteElements, ConvergenceOrder) {
  // Eigenvalue error under refinement (elements 4, 8, 16 across the radius): expected order
  // 2p (quadratic elements: 4; linear: 2); the observed orders must lie in the stated band.
  const TankShape tank = TankShape::cylinder(1.0, 2.0);
  const EquivalentModel c = cylinder_model(1.0, 1.0, 1.0, 1.0, 3);
  struct Case {
    int order;
    double lo, hi;
    int n0;
  };
  for (const Case k : {Case{2, 3.7, 4.3, 4}, Case{1, 1.8, 2.2, 12}}) {
    double err[3];
    for (int i = 0; i < 3; ++i) {
      const EquivalentModel f =
          axisymmetric_model(tank, 1.0, 1.0, 1.0, 1, mesh(k.order, k.n0 << i));
      err[i] = f.modes[0].lambda / c.modes[0].lambda - 1.0;
      EXPECT_GT(err[i], 0.0) << "Rayleigh-Ritz: the FE eigenvalue is an upper bound";
    }
    const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
    EXPECT_GT(p1, k.lo) << "order p=" << k.order;
    EXPECT_LT(p1, k.hi) << "order p=" << k.order;
    EXPECT_GT(p2, k.lo) << "order p=" << k.order;
    EXPECT_LT(p2, k.hi) << "order p=" << k.order;
  }
}

// --- sum rules for every shape -------------------------------------------------------------------

TEST(FiniteElements, SumRulesEveryShape) {
  struct Case {
    const char* name;
    TankShape shape;
    double h;
  };
  const std::vector<Case> cases = {
      {"cylinder", TankShape::cylinder(1.0, 2.0), 1.2},
      {"sphere 30%", TankShape::sphere(1.0), 0.6},
      {"sphere 80%", TankShape::sphere(1.0), 1.6},
      {"capsule", TankShape::capsule(0.8, 1.5), 1.9},
      {"elliptical heads", TankShape::elliptical_heads(1.0, 1.0, 0.5), 1.3},
      {"cone profile", TankShape::profile({{0, 0}, {1, 1}, {2, 1.2}, {3, 0}}), 1.5},
      {"flat-bottom profile", TankShape::profile({{0, 0}, {0, 0.7}, {1.0, 1.0}, {2.0, 1.0}}), 1.4},
  };
  const double rho = 1100.0;
  for (const auto& c : cases) {
    const EquivalentModel e = axisymmetric_model(c.shape, c.h, 3.0, rho, 3, mesh(4, 8));
    const double mF = e.liquid_mass, H = c.shape.height();
    // Mass: all discrete modes + the impulsive mass (a separate Dirichlet solve) = m_F (analytic
    // volume).
    EXPECT_NEAR(e.all_modes_mass + e.impulsive.mass, mF, 1e-8 * mF) << c.name;
    // First moment: about the liquid's mass centre (analytic).
    EXPECT_NEAR(e.all_modes_moment + e.impulsive.mass * e.impulsive.position,
                mF * e.liquid_centroid, 1e-8 * mF * H)
        << c.name;
    // Second: sum m_n l_n = rho I_F, I_F = pi R(h)^4 / 4.
    EXPECT_NEAR(e.all_modes_length_moment, rho * kPi * std::pow(e.free_surface_radius, 4) / 4,
                1e-9 * mF * H)
        << c.name;
    // The retained modes and the fixed part: total mass and mass centre.
    double m = e.fixed.mass, mz = e.fixed.mass * e.fixed.position;
    for (const auto& md : e.modes) {
      m += md.mass;
      mz += md.mass * md.position;
      EXPECT_GT(md.mass, 0.0) << c.name;
    }
    EXPECT_NEAR(m, mF, 1e-12 * mF) << c.name;
    EXPECT_NEAR(mz, mF * e.liquid_centroid, 1e-12 * mF * H) << c.name;
    EXPECT_GT(e.fixed.mass, 0.0) << c.name;
    EXPECT_LT(e.modes[0].lambda, e.modes[1].lambda) << c.name;
  }
}

// --- sphere and capsule ----------------------------------------------------------------------

TEST(FiniteElements, SpherePublishedAndAnalytic) {
  const double R = 2.0, a = 4.0, rho = 500.0;
  const TankShape sphere = TankShape::sphere(R);
  // Half fill, first lateral mode: lambda_1 R = omega^2 R / a = 1.5601572 (+-1e-9) and
  // m_1 / m_F = 0.57969303, from an independent Trefftz-Ritz solution (harmonic polynomials
  // about the centre, inertial formulation: tests/reference/tanks/sphere_ritz.py); the
  // literature's 1.560 (Budiansky 1960) agrees to its printed digits.
  const EquivalentModel half = axisymmetric_model(sphere, R, a, rho, 3, mesh(4, 10));
  EXPECT_NEAR(half.modes[0].lambda * R, 1.5601572, 2e-7);
  EXPECT_NEAR(half.modes[0].mass / half.liquid_mass, 0.57969303, 2e-7);
  // Mesh independence (refinement changes lambda_1 by < 1e-7 relative).
  const EquivalentModel fine = axisymmetric_model(sphere, R, a, rho, 3, mesh(4, 20));
  EXPECT_NEAR(half.modes[0].lambda / fine.modes[0].lambda - 1.0, 0.0, 1e-7);
  for (double f : {0.2, 0.5, 0.8}) {
    const EquivalentModel e = axisymmetric_model(sphere, 2 * R * f, a, rho, 3, mesh(4, 10));
    // Every wall normal passes through the centre: the pressure of each mode has no moment
    // about it, so every pendulum is hinged at the centre z = R (analytic, any fill).
    for (int n = 0; n < 3; ++n)
      EXPECT_NEAR(e.modes[n].hinge_position, R, 2e-6 * R) << "fill " << f << " mode " << n;
    // ... and J about the liquid centre is -x_c (m_F x_c + rho I_F) = 0 (x_c from the centre;
    // m_F x_c = -rho pi R(h)^4/4 for a spherical segment), so the fixed inertia is ~ 0 compared
    // with the frozen liquid's: the inviscid liquid does not turn with the sphere.
    EXPECT_NEAR(e.rotation_inertia, 0.0, 1e-8 * e.frozen_inertia) << "fill " << f;
    EXPECT_LT(std::abs(e.fixed.inertia), 1e-3 * e.frozen_inertia) << "fill " << f;
  }
  // Shallow limit: a thin liquid layer in a spherical bowl is a pendulum of length R hinged at
  // the centre, lambda_1 R -> 1 and m_1 -> m_F.
  const EquivalentModel shallow = axisymmetric_model(sphere, 0.01 * R, a, rho, 1, mesh(4, 8));
  EXPECT_NEAR(shallow.modes[0].lambda * R, 1.0, 0.01);
  EXPECT_GT(shallow.modes[0].mass / shallow.liquid_mass, 0.99);
  EXPECT_TRUE(shallow.low_fill);
}

TEST(FiniteElements, CapsuleApproachesCylinder) {
  // Hemispherical bottom head far below the free surface (depth 5R above the head): the modes
  // decay as exp(-xi_n depth / R), so the capsule's modes tend to the cylinder's of depth 5R.
  const double R = 0.7, depth = 5 * R;
  const TankShape cap = TankShape::capsule(R, 8 * R);
  const EquivalentModel e = axisymmetric_model(cap, R + depth, 2.0, 900.0, 3, mesh(4, 8));
  const EquivalentModel c = cylinder_model(R, depth, 2.0, 900.0, 3);
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(e.modes[n].lambda / c.modes[n].lambda - 1.0, 0.0, 1e-6) << n;
    EXPECT_NEAR(e.modes[n].mass / c.modes[n].mass - 1.0, 0.0, 1e-6) << n;
    // heights measured from the head's top (the cylinder's bottom); the bottom-pressure moment
    // decays only as 1/sinh(xi depth/R), hence the looser tolerance.
    EXPECT_NEAR(e.modes[n].position - R, c.modes[n].position, 1e-3 * R) << n;
  }
  // Elliptical heads with b = R are the capsule.
  const TankShape ell = TankShape::elliptical_heads(R, 8 * R, R);
  const EquivalentModel e2 = axisymmetric_model(ell, 2 * R, 2.0, 900.0, 2, mesh(4, 8));
  const EquivalentModel e3 = axisymmetric_model(cap, 2 * R, 2.0, 900.0, 2, mesh(4, 8));
  EXPECT_NEAR(e2.modes[0].lambda, e3.modes[0].lambda, 1e-12);
}

// --- geometry ----------------------------------------------------------------------------------

TEST(Geometry, VolumeHeightRelation) {
  const double R = 1.5;
  const TankShape sphere = TankShape::sphere(R);
  for (double h : {0.1, 1.0, 2.0, 2.9})
    EXPECT_NEAR(sphere.volume(h), kPi * h * h * (3 * R - h) / 3, 1e-12);  // spherical cap
  EXPECT_NEAR(sphere.capacity(), 4.0 / 3.0 * kPi * R * R * R, 1e-12);
  const double b = 0.4, lc = 2.0;
  const TankShape ell = TankShape::elliptical_heads(R, lc, b);
  EXPECT_NEAR(ell.capacity(), kPi * R * R * (4.0 * b / 3.0 + lc), 1e-12);  // ellipsoid + cylinder
  EXPECT_NEAR(ell.height(), 2 * b + lc, 1e-15);
  const TankShape cone = TankShape::profile({{1, 0}, {2, 1}, {3, 1}});  // heights re-measured
  EXPECT_NEAR(cone.capacity(), kPi / 3 + kPi, 1e-12);
  for (const TankShape* s : {&sphere, &ell, &cone}) {
    for (double f : {0.01, 0.3, 0.5, 0.77, 0.999}) {
      const double h = s->height_at_fill_fraction(f);
      EXPECT_NEAR(s->volume(h) / s->capacity(), f, 1e-12) << s->name();
    }
  }
  EXPECT_NEAR(TankShape::cylinder(R, 2.0).height_at_fill_fraction(1.0), 2.0, 1e-12);
  const LiquidGeometry g = TankShape::cylinder(R, 3.0).liquid(2.0);
  EXPECT_NEAR(g.centroid, 1.0, 1e-14);
  EXPECT_NEAR(g.pitch_moment_about_centroid, kPi * R * R * 2.0 * (4.0 / 12 + R * R / 4), 1e-12);
}

// --- conversion, damping, validity -----------------------------------------------------------

TEST(Conversion, LibraryParameterTypes) {
  const double a = 6.0, x_bottom = -1.25;
  const EquivalentModel e = cylinder_model(1.0, 1.5, a, 700.0, 2);
  const std::vector<double> zeta = {0.01, 0.03};
  const auto springs = e.mass_spring_modes(x_bottom, zeta);
  const auto pend = e.pendulum_modes(x_bottom, zeta);
  ASSERT_EQ(springs.size(), 2u);
  ASSERT_EQ(pend.size(), 2u);
  for (int n = 0; n < 2; ++n) {
    const auto& md = e.modes[n];
    EXPECT_DOUBLE_EQ(springs[n].m, md.mass);
    EXPECT_NEAR(std::sqrt(springs[n].k / springs[n].m), md.omega, 1e-12);
    EXPECT_NEAR(springs[n].c / (2 * std::sqrt(springs[n].k * springs[n].m)), zeta[n], 1e-14);
    EXPECT_DOUBLE_EQ(springs[n].L, x_bottom + md.position);
    // Library pendulum (docs/theory.md): (I + m a^2) psi'' + eps psi' + m a a_x psi = 0 with
    // I = 0: omega^2 = a_x / a and damping ratio eps / (2 m a^2 omega).
    EXPECT_NEAR(std::sqrt(a / pend[n].a), md.omega, 1e-12);
    EXPECT_NEAR(pend[n].epsilon / (2 * pend[n].m * pend[n].a * pend[n].a * md.omega), zeta[n],
                1e-14);
    // The bob (at b - a) sits where the spring mass does; the hinge is on the +x side.
    EXPECT_NEAR(pend[n].b - pend[n].a, springs[n].L, 1e-12);
    EXPECT_GT(pend[n].b, springs[n].L);
    validate(springs[n], n);
    validate(pend[n], n);
  }
  const FixedMass fm = e.fixed_mass(x_bottom);
  EXPECT_DOUBLE_EQ(fm.L0, x_bottom + e.fixed.position);
  validate(fm, true);
  for (const auto& s : e.mass_spring_modes(x_bottom)) EXPECT_EQ(s.c, 0.0);  // default undamped
  const auto one = e.pendulum_modes(x_bottom, {0.02});
  EXPECT_NEAR(one[1].epsilon / (2 * one[1].m * one[1].a * one[1].a * e.modes[1].omega), 0.02,
              1e-14);
}

TEST(Damping, ViscousCorrelationScaling) {
  const double R = 1.0, h = 2.0, nu = 1e-6, a = 9.81;
  const double z0 = viscous_damping_ratio(R, h, nu, a);
  EXPECT_NEAR(viscous_damping_ratio(R, h, 4 * nu, a) / z0, 2.0, 1e-12);          // sqrt(nu)
  EXPECT_NEAR(viscous_damping_ratio(16 * R, 16 * h, nu, a) / z0, 0.125, 1e-12);  // R^-3/4
  EXPECT_NEAR(viscous_damping_ratio(R, h, nu, 16 * a) / z0, 0.5, 1e-12);         // a^-1/4
  // Deep fill: 0.79 sqrt(nu / (R^1.5 a^0.5)) (Stephens et al. 1962: log decrement 4.98 sqrt(Ga)
  // = 2 pi 0.7926 sqrt(Ga), NASA SP-106 ch. 4).
  const double ga = nu / (std::pow(R, 1.5) * std::sqrt(a));
  EXPECT_NEAR(viscous_damping_ratio(R, 20 * R, nu, a), 0.79 * std::sqrt(ga), 1e-12);
  EXPECT_NEAR(4.98 / (2 * kPi), 0.79, 3e-3);
  EXPECT_GT(viscous_damping_ratio(R, 0.5 * R, nu, a), viscous_damping_ratio(R, 2 * R, nu, a));
}

TEST(Validity, AmplitudeBoundAndLowFill) {
  const EquivalentModel deep = cylinder_model(2.0, 1.0, 1.0, 1.0, 1);
  EXPECT_FALSE(deep.low_fill);
  EXPECT_DOUBLE_EQ(deep.amplitude_bound, 0.1 * 2.0);
  const EquivalentModel shallow = cylinder_model(2.0, 0.1, 1.0, 1.0, 1);
  EXPECT_TRUE(shallow.low_fill);  // h / R = 0.05 < 0.1
  const EquivalentModel fe =
      axisymmetric_model(TankShape::sphere(1.0), 1.0, 1.0, 1.0, 1, mesh(4, 6));
  EXPECT_FALSE(fe.low_fill);
  EXPECT_DOUBLE_EQ(fe.amplitude_bound, 0.1 * fe.free_surface_radius);
}

// --- bad input ---------------------------------------------------------------------------------

TEST(BadInput, EveryCaseNamesTheField) {
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  const TankShape sph = TankShape::sphere(1.0);
  expect_invalid([] { (void)TankShape::cylinder(0.0, 1.0); }, "cylinder.radius");
  expect_invalid([] { (void)TankShape::cylinder(1.0, -1.0); }, "cylinder.length");
  expect_invalid([] { (void)TankShape::sphere(-2.0); }, "sphere.radius");
  expect_invalid([] { (void)TankShape::capsule(1.0, -0.1); }, "capsule.cylinder_length");
  expect_invalid([] { (void)TankShape::elliptical_heads(1.0, 1.0, 0.0); },
                 "elliptical_heads.head_height");
  expect_invalid([] { (void)cylinder_model(0.0, 1.0, 1.0, 1.0, 1); }, "radius");
  expect_invalid([] { (void)cylinder_model(1.0, 0.0, 1.0, 1.0, 1); }, "fill_height");
  // fill height outside the tank, or at a closed end (no free surface)
  expect_invalid([&] { (void)axisymmetric_model(cyl, 2.5, 1.0, 1.0, 1); }, "fill_height");
  expect_invalid([&] { (void)axisymmetric_model(cyl, -0.5, 1.0, 1.0, 1); }, "fill_height");
  expect_invalid([&] { (void)axisymmetric_model(sph, 2.0, 1.0, 1.0, 1); }, "fill_height");
  // fill fraction outside (0, 1]; 1 has no free surface in a closed tank
  expect_invalid([&] { (void)sph.height_at_fill_fraction(0.0); }, "fill_fraction");
  expect_invalid([&] { (void)cyl.height_at_fill_fraction(1.2); }, "fill_fraction");
  expect_invalid([&] { (void)sph.height_at_fill_fraction(1.0); }, "fill_fraction");
  expect_invalid([&] { (void)sph.height_at_volume(100.0); }, "volume");
  // profiles: not a function of height, not closed, negative r, pinched, too short
  expect_invalid(
      [] {
        (void)TankShape::profile({{0, 0}, {1, 1}, {0.5, 1}, {2, 0}});
      },
      "profile[2].z");
  expect_invalid([] { (void)TankShape::profile({{0, 0}, {1, 1}, {1, 1.2}}); }, "profile[2].z");
  expect_invalid([] { (void)TankShape::profile({{0, 0.5}, {1, 1}}); }, "profile[0].r");
  expect_invalid([] { (void)TankShape::profile({{0, 0}, {1, -1}, {2, 0}}); }, "profile[1].r");
  expect_invalid([] { (void)TankShape::profile({{0, 0}, {1, 0}, {2, 1}}); }, "profile[1].r");
  expect_invalid([] { (void)TankShape::profile({{0, 0}}); }, "profile.size");
  expect_invalid([] { (void)TankShape::profile({{0, 0}, {std::nan(""), 1}}); }, "profile[1].z");
  // physics and mesh
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 0.0, 1.0, 1); }, "acceleration");
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, -1.0, 1); }, "density");
  expect_invalid([&] { (void)cylinder_model(1.0, 1.0, -9.81, 1.0, 1); }, "acceleration");
  expect_invalid([&] { (void)cylinder_model(1.0, 1.0, 1.0, 0.0, 1); }, "density");
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, 0); }, "n_modes");
  // 4 x 2 = 8 free-surface unknowns resolve at most 2 modes
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, 3, mesh(2, 4)); }, "n_modes");
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, 1, mesh(0, 4)); },
                 "FeOptions.order");
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, 1, mesh(2, 0)); },
                 "FeOptions.surface_elements");
  expect_invalid([] { (void)viscous_damping_ratio(1.0, 1.0, 0.0, 1.0); }, "kinematic_viscosity");
  const EquivalentModel e = cylinder_model(1.0, 1.0, 1.0, 1.0, 2);
  expect_invalid([&] { (void)e.mass_spring_modes(0.0, {0.01, -0.02}); }, "zeta[1]");
  expect_invalid([&] { (void)e.pendulum_modes(0.0, {0.01, 0.02, 0.03}); }, "zeta.size");
  expect_invalid([&] { (void)e.fixed_mass(std::nan("")); }, "x_bottom");
  EquivalentModel neg = e;
  neg.fixed.inertia = -1.0;
  expect_invalid([&] { (void)neg.fixed_mass(0.0); }, "fixed.inertia");
}

// The README's "From tank geometry to a simulation" snippet, as printed there: the vehicle it
// builds carries the tank's liquid (its fuel mass centre at rest is the liquid's, placed in the
// vehicle), and its slosh modes are the tank's.
TEST(Conversion, ReadmeSnippetBuildsTheVehicle) {
  namespace tk = slosh::tanks;
  const slosh::RigidBody body = slosh::presets::avum_two_mass().parameters.body;  // Table 3.1
  const tk::TankShape tank = tk::TankShape::capsule(/*R=*/0.5, /*cylinder length=*/1.0);
  const double h = tank.height_at_fill_fraction(0.5), rho = 1000.0;  // half full [m, kg/m^3]
  const double a = body.F / (body.m + rho * tank.volume(h));         // axial acceleration
  const tk::EquivalentModel e = tk::axisymmetric_model(tank, h, a, rho, /*modes=*/2);
  const double x_bottom = -tank.geometric_centre();  // the tank centre at body x = 0
  const slosh::MassSpringParameters p{body, e.fixed_mass(x_bottom),
                                      e.mass_spring_modes(x_bottom, {0.01})};
  const auto vehicle = slosh::make_vehicle<2>(p);

  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(vehicle.state_size());
  const Eigen::Vector2d centre = vehicle.fuel_mass_centre(rest);
  EXPECT_NEAR(centre(0), x_bottom + e.liquid_centroid, 1e-12);  // first-moment sum rule
  EXPECT_NEAR(centre(1), 0.0, 1e-15);
  double fuel = p.fixed.m0;
  for (const auto& m : p.modes) fuel += m.m;
  EXPECT_NEAR(fuel, rho * tank.volume(h), 1e-9 * fuel);  // mass sum rule
  for (int n = 0; n < 2; ++n)
    EXPECT_NEAR(std::sqrt(p.modes[n].k / p.modes[n].m), e.modes[n].omega, 1e-12);
}

}  // namespace
}  // namespace slosh::tanks
