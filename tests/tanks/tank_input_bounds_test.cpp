// SPDX-License-Identifier: MIT
// Absurd input to slosh::tanks gets an error up front (issue #26, "Absurd input gets an error,
// up front"): non-finite arguments of the public functions, implausible tank dimensions, mode
// counts beyond the closed form's series, finite-element meshes that overflow 32-bit counts or
// cannot fit in memory, and models that would leave the library non-finite. Every error names
// the field, the value and the rule (or the bound).
#include <chrono>
#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/expect_invalid.hpp"

#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/geometry.hpp"
#include "slosh/tanks/propellant.hpp"

namespace slosh::tanks {
namespace {

using test::expect_invalid;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

FeOptions mesh(int order, int elements, int wall_factor = 12) {
  FeOptions o;
  o.order = order;
  o.surface_elements = elements;
  o.max_wall_factor = wall_factor;
  return o;
}

// --- non-finite arguments ----------------------------------------------------------------------

TEST(NonFiniteArguments, TankShapeRefusesThem) {
  // Before: volume(NaN) was the full capacity, radius_at(NaN) the top radius, liquid(NaN) the
  // full tank's geometry.
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  const TankShape sph = TankShape::sphere(1.0);
  for (const TankShape* s : {&cyl, &sph}) {
    expect_invalid([&] { (void)s->volume(kNaN); }, {"TankShape.volume.h", "nan", "must be finite"});
    expect_invalid([&] { (void)s->volume(kInf); }, {"TankShape.volume.h", "inf", "must be finite"});
    expect_invalid([&] { (void)s->volume(-kInf); }, {"TankShape.volume.h", "-inf"});
    expect_invalid([&] { (void)s->radius_at(kNaN); },
                   {"TankShape.radius_at.z", "nan", "must be finite"});
    expect_invalid([&] { (void)s->radius_at(kInf); }, {"TankShape.radius_at.z", "inf"});
    expect_invalid([&] { (void)s->liquid(kNaN); }, {"TankShape.liquid.h", "nan", "must be finite"});
    expect_invalid([&] { (void)s->liquid(-kInf); }, {"TankShape.liquid.h", "-inf"});
    expect_invalid([&] { (void)s->height_at_volume(kNaN); }, {"volume", "nan"});
    expect_invalid([&] { (void)s->height_at_fill_fraction(kNaN); }, {"fill_fraction", "nan"});
    expect_invalid([&] { s->validate_fill_height(kNaN); }, {"fill_height", "nan"});
  }
  // Finite arguments keep their documented clamping.
  EXPECT_DOUBLE_EQ(cyl.volume(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(cyl.volume(5.0), cyl.capacity());
  EXPECT_DOUBLE_EQ(cyl.radius_at(3.0), 1.0);
}

TEST(NonFiniteArguments, ModelsAndConversions) {
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  expect_invalid([] { (void)cylinder_model(kNaN, 1.0, 1.0, 1.0, 1); }, {"radius", "nan"});
  expect_invalid([] { (void)cylinder_model(1.0, kInf, 1.0, 1.0, 1); }, {"fill_height", "inf"});
  expect_invalid([] { (void)cylinder_model(1.0, 1.0, kNaN, 1.0, 1); }, {"acceleration", "nan"});
  expect_invalid([] { (void)cylinder_model(1.0, 1.0, 1.0, kInf, 1); }, {"density", "inf"});
  expect_invalid([&] { (void)axisymmetric_model(cyl, kNaN, 1.0, 1.0, 1); }, {"fill_height", "nan"});
  expect_invalid([&] { (void)mesh_size(cyl, kNaN); }, {"fill_height", "nan"});
  expect_invalid([] { (void)viscous_damping_ratio(1.0, 1.0, kNaN, 1.0); },
                 {"kinematic_viscosity", "nan"});
  // A model with a non-finite fixed part (built by hand) is not "negative": it is not finite.
  EquivalentModel e = cylinder_model(1.0, 1.0, 1.0, 1.0, 2);
  e.fixed.inertia = kNaN;
  expect_invalid([&] { (void)e.fixed_mass(0.0); },
                 {"EquivalentModel.fixed.inertia", "nan", "must be finite"});
  // The table's exact model at a mass / acceleration that is not finite.
  const PropellantTable table = PropellantTable::cylinder(0.5, 0.8, 1000.0, 2, 10.0, 500.0, 9);
  expect_invalid([&] { (void)table.exact(200.0, kNaN); },
                 {"PropellantTable.exact.acceleration", "nan", "must be finite"});
  expect_invalid([&] { (void)table.exact(kNaN, 1.0); },
                 {"PropellantTable.exact.m", "nan", "must be finite"});
}

// --- plausibility bounds ---------------------------------------------------------------------

TEST(PlausibilityBounds, TankDimensions) {
  // Before: a radius of 1e300 gave m_F = inf and a NaN inertia ("I_0 is negative"), 1e-300 a
  // model of nothing; both are refused naming the field, the value and the bound [1e-6, 1000] m.
  for (const double r : {1e300, 1e-300, 1e4, 1e-7}) {
    const std::string v = slosh::detail::format_value(r);
    expect_invalid([&] { (void)TankShape::cylinder(r, 1.0); },
                   {"cylinder.radius", v.c_str(), "[1e-6 m, 1000 m]"});
    expect_invalid([&] { (void)TankShape::sphere(r); },
                   {"sphere.radius", v.c_str(), "[1e-6 m, 1000 m]"});
    expect_invalid([&] { (void)TankShape::capsule(r, 1.0); }, {"capsule.radius", v.c_str()});
    expect_invalid([&] { (void)TankShape::elliptical_heads(r, 1.0, 0.5); },
                   {"elliptical_heads.radius", v.c_str()});
    expect_invalid([&] { (void)TankShape::elliptical_heads(1.0, 1.0, r); },
                   {"elliptical_heads.head_height", v.c_str()});
    expect_invalid([&] { (void)TankShape::cylinder(1.0, r); }, {"cylinder.length", v.c_str()});
    expect_invalid([&] { (void)cylinder_model(r, 1.0, 1.0, 1.0, 1); },
                   {"radius", v.c_str(), "[1e-6 m, 1000 m]"});
    expect_invalid([&] { (void)cylinder_model(1.0, r, 1.0, 1.0, 1); },
                   {"fill_height", v.c_str(), "[1e-6 m, 1000 m]"});
    expect_invalid([&] { (void)viscous_damping_ratio(r, 1.0, 1e-6, 1.0); },
                   {"radius", v.c_str(), "[1e-6 m, 1000 m]"});
    expect_invalid([&] { (void)PropellantTable::cylinder(r, 1.0, 1000.0, 1, 1.0, 2.0); },
                   {"radius", v.c_str()});
  }
  // A length between two heads may be 0, not 1e300.
  EXPECT_NO_THROW((void)TankShape::capsule(1.0, 0.0));
  expect_invalid([] { (void)TankShape::capsule(1.0, 1e300); },
                 {"capsule.cylinder_length", "1e+300", "must be 0 or in [1e-6 m, 1000 m]"});
  expect_invalid([] { (void)TankShape::elliptical_heads(1.0, 1e-300, 0.5); },
                 {"elliptical_heads.cylinder_length", "1e-300"});
  // Profiles: a radius or a height beyond 1000 m, a tank smaller than a micrometre.
  expect_invalid(
      [] {
        (void)TankShape::profile({{0, 0}, {0, 1e300}, {1, 1e300}});
      },
      {"profile[1].r", "1e+300", "1000 m"});
  expect_invalid(
      [] {
        (void)TankShape::profile({{0, 0}, {0, 1}, {1e300, 1}});
      },
      {"profile[2].z", "1e+300", "1000 m"});
  expect_invalid(
      [] {
        (void)TankShape::profile({{0, 0}, {1e-300, 1e-300}, {2e-300, 0}});
      },
      {"profile[2].z", "2e-300", ">= 1e-6 m"});
  expect_invalid(
      [] {
        (void)TankShape::profile({{0, 0}, {0, 1e-300}, {1, 1e-300}});
      },
      {"profile.max_radius", "1e-300"});
  // The bounds themselves are accepted, and the model there is finite.
  for (const double r : {1e-6, 1000.0}) {
    const EquivalentModel e = cylinder_model(r, r, 1.0, 1000.0, 3);
    EXPECT_TRUE(std::isfinite(e.liquid_mass) && std::isfinite(e.fixed.inertia)) << "R = " << r;
    const TankShape s = TankShape::sphere(r);
    EXPECT_TRUE(std::isfinite(s.capacity()) && s.capacity() > 0.0) << "R = " << r;
  }
}

TEST(PlausibilityBounds, NonFiniteModelIsANumericalError) {
  // Inside the dimension bounds a density near the largest double still overflows: the model
  // is refused (NumericalError naming the quantity), not returned with m_F = inf.
  try {
    (void)cylinder_model(1000.0, 1000.0, 1.0, 1e300, 1);
    ADD_FAILURE() << "no exception for an infinite liquid mass";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("liquid_mass = inf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("density = 1e+300"), std::string::npos) << e.what();
  }
  try {
    (void)axisymmetric_model(TankShape::sphere(1000.0), 1000.0, 1.0, 1e300, 1, mesh(2, 4));
    ADD_FAILURE() << "no exception for an infinite liquid mass";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("axisymmetric_model"), std::string::npos) << e.what();
  }
}

TEST(PlausibilityBounds, ClosedFormModeCount) {
  // Before: n_modes beyond the 1000-term series made the series as long as n_modes; now the
  // closed form keeps at most 1000 modes, refused before any work.
  expect_invalid([] { (void)cylinder_model(1.0, 1.0, 1.0, 1.0, 1001); },
                 {"n_modes", "1001", "must be <= 1000"});
  expect_invalid([] { (void)bessel_j1_prime_zeros(100001); }, {"n", "must be <= 100000"});
  EXPECT_EQ(cylinder_model(1.0, 1.0, 1.0, 1.0, 1000).modes.size(), 1000u);
}

TEST(PlausibilityBounds, ClosedFormHugeModeCountIsRefusedAtOnce) {
  // Before: 1e9 modes ran until killed (1e9 Bessel roots, an 8 GB cache).
  const auto t0 = std::chrono::steady_clock::now();
  expect_invalid([] { (void)cylinder_model(1.0, 1.0, 1.0, 1.0, 1000000000); },
                 {"n_modes", "1e+09", "must be <= 1000"});
  expect_invalid([] { (void)bessel_j1_prime_zeros(INT_MAX); }, {"n", "must be <= 100000"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(PlausibilityBounds, FiniteElementModeCountDoesNotOverflow) {
  // Before: 4 * n_modes overflowed int for n_modes = 1e9 and the check passed.
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, 1000000000, mesh(2, 4)); },
                 {"n_modes", "1e+09", "must be <= 2"});
  expect_invalid([&] { (void)axisymmetric_model(cyl, 1.0, 1.0, 1.0, INT_MAX, mesh(2, 4)); },
                 {"n_modes", "2147483647"});
}

// --- finite-element mesh sizes -------------------------------------------------------------------

TEST(MeshSizeBounds, HugeMeshesAreRefusedBeforeAllocating) {
  // Before: 40000 surface elements gave total_dofs = -1258494528 (32-bit overflow), INT_MAX
  // undefined behaviour (UBSan), and axisymmetric_model answered with an n_modes message.
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  const TankShape sph = TankShape::sphere(1.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (const int n : {40000, 1686629712, INT_MAX}) {
    const std::string v = std::to_string(n);
    expect_invalid(
        [&] { (void)mesh_size(cyl, 1.0, mesh(4, n)); },
        {"FeOptions.surface_elements", v.c_str(), "GiB", "more than the bound of 8 GiB"});
    expect_invalid([&] { (void)axisymmetric_model(sph, 1.0, 1.0, 1.0, 1, mesh(4, n)); },
                   {"FeOptions.surface_elements", v.c_str(), "GiB"});
  }
  // A wall factor of INT_MAX on a slender tank: 1.2e10 wall elements, no longer a wrapped int.
  const TankShape slender = TankShape::cylinder(1e-6, 1000.0);
  expect_invalid([&] { (void)mesh_size(slender, 999.0, mesh(4, 12, INT_MAX)); },
                 {"FeOptions.surface_elements", "GiB"});
  expect_invalid([&] { (void)mesh_size(cyl, 1.0, mesh(8, 1000000, INT_MAX)); },
                 {"FeOptions.surface_elements", "GiB"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(MeshSizeBounds, SizesAreSixtyFourBitAndConsistent) {
  const TankShape cyl = TankShape::cylinder(1.0, 2.0);
  // The default mesh and a large accepted one: counts positive and consistent.
  for (const FeOptions& o : {FeOptions{}, mesh(4, 100)}) {
    const MeshSize s = mesh_size(cyl, 1.0, o);
    EXPECT_GT(s.elements_r, 0);
    EXPECT_GT(s.elements_z, 0);
    EXPECT_EQ(s.surface_dofs, o.order * s.elements_r);
    EXPECT_EQ(s.total_dofs, s.surface_dofs * (o.order * s.elements_z + 1));
    EXPECT_GT(s.memory_bytes, 8 * s.surface_dofs * s.surface_dofs);
    EXPECT_LE(static_cast<double>(s.memory_bytes), kFeMaxMemoryGiB * 1024 * 1024 * 1024);
  }
  static_assert(sizeof(MeshSize{}.total_dofs) == 8, "MeshSize counts are 64-bit");
}

}  // namespace
}  // namespace slosh::tanks
