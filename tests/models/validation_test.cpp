// SPDX-License-Identifier: MIT
// Every invalid parameter produces an error naming the field, the value and the rule.
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "slosh/core/linearize.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"

namespace slosh {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_invalid(const std::function<void()>& build, const std::string& fragment) {
  try {
    build();
    ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message '" << e.what() << "' lacks '" << fragment << "'";
  }
}

struct MassSpringCase {
  std::function<void(MassSpringParameters&)> edit;
  std::string message;
};

TEST(Validation, MassSpringParameters) {
  const std::vector<MassSpringCase> cases = {
      {[](auto& p) { p.body.m = 0.0; }, "RigidBody.m = 0: must be > 0"},
      {[](auto& p) { p.body.m = -975.0; }, "RigidBody.m = -975: must be > 0"},
      {[](auto& p) { p.body.I = kNaN; }, "RigidBody.I = nan: must be finite"},
      {[](auto& p) { p.body.F = -1.0; }, "RigidBody.F = -1: must be >= 0"},
      {[](auto& p) { p.body.h1 = kInf; }, "RigidBody.h1 = inf: must be finite"},
      {[](auto& p) { p.body.h2 = kNaN; }, "RigidBody.h2 = nan: must be finite"},
      {[](auto& p) { p.fixed.m0 = 0.0; }, "FixedMass.m0 = 0: must be > 0"},
      {[](auto& p) { p.fixed.I0 = -1.0; }, "FixedMass.I0 = -1: must be >= 0"},
      {[](auto& p) { p.fixed.L0 = kNaN; }, "FixedMass.L0 = nan: must be finite"},
      {[](auto& p) { p.modes[1].m = 0.0; }, "modes[1].m = 0: must be > 0"},
      {[](auto& p) { p.modes[0].k = 0.0; }, "modes[0].k = 0: must be > 0"},
      {[](auto& p) { p.modes[0].k = -5.0; }, "modes[0].k = -5: must be > 0"},
      {[](auto& p) { p.modes[1].c = -0.1; }, "modes[1].c = -0.1: must be >= 0"},
      {[](auto& p) { p.modes[0].L = kInf; }, "modes[0].L = inf: must be finite"},
      // Issue #12: a slosh mass kilometres from the vehicle (a unit slip, mm for m) is refused.
      {[](auto& p) { p.modes[0].L = 2500.0; },
       "modes[0].L = 2500: is implausible: must be within +-1000 m of the tank centre"},
      {[](auto& p) { p.body.h2 = -1200.0; }, "RigidBody.h2 = -1200: is implausible"},
      {[](auto& p) { p.fixed.L0 = 1e4; }, "FixedMass.L0 = 10000: is implausible"},
      {[](auto& p) { p.modes[0].I = -1.0; }, "modes[0].I = -1: must be >= 0"},
      {[](auto& p) { p.modes.clear(); }, "modes.size() = 0: at least one slosh mode is required"},
  };
  for (const auto& c : cases) {
    auto p = presets::avum_two_mass().parameters;
    c.edit(p);
    expect_invalid([&] { (void)make_vehicle(p); }, c.message);
  }
  // A valid set builds, and zero damping is a legitimate edge case.
  auto p = presets::avum_two_mass().parameters;
  p.modes[0].c = 0.0;
  EXPECT_NO_THROW((void)make_vehicle<2>(p));
}

TEST(Validation, FixedSizeMustMatchTheData) {
  const auto p = presets::avum_four_mass().parameters;
  expect_invalid([&] { (void)make_vehicle<2>(p); },
                 "modes.size() = 4: must equal the template parameter N = 2");
}

// Both vehicles' parameters give their element list the same name, elements(), so that code
// written for any element kind reads it without naming `modes` or `pendulums`; it is the
// thesis-named member itself (editing through it edits the member the vehicle is built from).
template <class P>
void scale_first_element_mass(P& p, double factor) {
  p.elements().front().m *= factor;
}

TEST(Validation, ParametersNameTheirElementsTheSameWay) {
  MassSpringParameters ms = presets::avum_two_mass().parameters;
  PendulumParameters pd = presets::pendulum_table_4_1().parameters;
  EXPECT_EQ(&ms.elements(), &ms.modes);
  EXPECT_EQ(&pd.elements(), &pd.pendulums);
  const double fuel_ms = make_vehicle<2>(ms).fuel_mass(), m_ms = ms.modes.front().m;
  const double fuel_pd = make_vehicle<1>(pd).fuel_mass(), m_pd = pd.pendulums.front().m;
  scale_first_element_mass(ms, 2.0);
  scale_first_element_mass(pd, 0.5);
  EXPECT_EQ(ms.modes.front().m, 2.0 * m_ms);
  EXPECT_EQ(pd.pendulums.front().m, 0.5 * m_pd);
  EXPECT_DOUBLE_EQ(make_vehicle<2>(ms).fuel_mass(), fuel_ms + m_ms);
  EXPECT_DOUBLE_EQ(make_vehicle<1>(pd).fuel_mass(), fuel_pd - 0.5 * m_pd);
}

TEST(Validation, PendulumParameters) {
  const std::vector<std::pair<std::function<void(PendulumParameters&)>, std::string>> cases = {
      {[](auto& p) { p.pendulums[0].m = 0.0; }, "pendulums[0].m = 0: must be > 0"},
      {[](auto& p) { p.pendulums[0].a = 0.0; }, "pendulums[0].a = 0: must be > 0"},
      {[](auto& p) { p.pendulums[0].I = -2.0; }, "pendulums[0].I = -2: must be >= 0"},
      {[](auto& p) { p.pendulums[0].b = kNaN; }, "pendulums[0].b = nan: must be finite"},
      {[](auto& p) { p.pendulums[0].epsilon = -0.19; },
       "pendulums[0].epsilon = -0.19: must be >= 0"},
      {[](auto& p) { p.fixed.m0 = -1.0; }, "FixedMass.m0 = -1: must be >= 0"},
      {[](auto& p) { p.body.I = 0.0; }, "RigidBody.I = 0: must be > 0"},
  };
  for (const auto& [edit, message] : cases) {
    auto p = presets::pendulum_table_4_1().parameters;
    edit(p);
    expect_invalid([&] { (void)make_vehicle(p); }, message);
  }
  // No fixed mass is allowed for pendulum models.
  EXPECT_NO_THROW((void)make_vehicle<1>(presets::pendulum_table_4_1().parameters));
}

TEST(Validation, NonFiniteStatesAreRejectedAtThePublicApi) {
  const auto v = make_vehicle<2>(presets::avum_two_mass().parameters);
  Eigen::VectorXd x = presets::avum_two_mass().x0;
  x(5) = kNaN;
  expect_invalid([&] { v.check_state(x, "x0"); }, "x0[5] = nan: must be finite");
  expect_invalid([&] { v.check_state(Eigen::VectorXd::Zero(6), "x0"); },
                 "x0.size() = 6: must equal 4 + 2N = 8");
  const std::array<Eigen::Index, 1> s{1};
  const std::array<InputChannel, 1> in{InputChannel::kDelta};
  expect_invalid([&] { (void)linearize(v, x, Inputs<double>{}, s, in); }, "x0[5] = nan");
  expect_invalid(
      [&] {
        (void)linearize(v, presets::avum_two_mass().x0, Inputs<double>{kInf, 0.0}, s, in);
      },
      "u0.delta = inf: must be finite");
  // The double right-hand side refuses to return a NaN.
  EXPECT_THROW((void)v.derivative(x, Inputs<double>{}), NumericalError);
}

}  // namespace
}  // namespace slosh
