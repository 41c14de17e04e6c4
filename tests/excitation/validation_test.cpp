// SPDX-License-Identifier: MIT
// Chapter-2 tanks and excitations: invalid parameters throw naming the field, value and rule;
// the excitation signals' derivatives are consistent.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "instances/excitation_loops.hpp"  // simulate_tank<.., CvodeOptions>: slosh_instances
#include "slosh/excitation/frequency_response.hpp"
#include "slosh/integrators/tank_time_response.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"

namespace slosh::excitation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_invalid(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message '" << e.what() << "' lacks '" << fragment << "'";
  }
}

TEST(ExcitationValidation, MassSpringTank) {
  const std::vector<std::pair<std::function<void(MassSpringTankParameters&)>, std::string>> cases =
      {
          {[](auto& p) { p.m0 = -1.0; }, "MassSpringTank.m0 = -1: must be >= 0"},
          {[](auto& p) { p.I0 = kNaN; }, "MassSpringTank.I0 = nan: must be finite"},
          {[](auto& p) { p.L0 = kInf; }, "MassSpringTank.L0 = inf: must be finite"},
          {[](auto& p) { p.modes.clear(); },
           "MassSpringTank.modes.size() = 0: at least one slosh mode"},
          {[](auto& p) { p.modes[0].m = 0.0; }, "MassSpringTank.modes[0].m = 0: must be > 0"},
          {[](auto& p) { p.modes[1].k = -120.0; }, "MassSpringTank.modes[1].k = -120: must be > 0"},
          {[](auto& p) { p.modes[1].c = -1.0; }, "MassSpringTank.modes[1].c = -1: must be >= 0"},
          {[](auto& p) { p.modes[0].L = kNaN; }, "MassSpringTank.modes[0].L = nan: must be finite"},
          {[](auto& p) { p.disc.I_d = -5.0; }, "MassSpringTank.disc.I_d = -5: must be >= 0"},
          {[](auto& p) { p.disc.c_d = -2.0; }, "MassSpringTank.disc.c_d = -2: must be >= 0"},
          {[](auto& p) {
             p.disc = {0.0, 3.0};
           },
           "MassSpringTank.disc.c_d = 3: must be 0 when disc.I_d = 0"},
          {[](auto& p) { p.g = -9.81; }, "MassSpringTank.g = -9.81: must be >= 0"},
      };
  for (const auto& [edit, message] : cases) {
    MassSpringTankParameters p = samples::mass_spring_tank_with_disc();
    edit(p);
    expect_invalid([&] { (void)MassSpringTank(p); }, message);
    expect_invalid([&] { (void)closed_form::mass_spring_lateral(p, 1.0); }, message);
  }
  // Valid edge cases: no fixed mass, no gravity, no damping, no disc.
  MassSpringTankParameters p = avum_mass_spring_tank(0.0);
  p.m0 = 0.0;
  p.g = 0.0;
  EXPECT_NO_THROW((void)MassSpringTank(p));
  expect_invalid([] { (void)avum_mass_spring_tank(-1.0); }, "damping_scale = -1: must be >= 0");
}

TEST(ExcitationValidation, PendulumTank) {
  const std::vector<std::pair<std::function<void(PendulumTankParameters&)>, std::string>> cases = {
      {[](auto& p) { p.m0 = -3.0; }, "PendulumTank.m0 = -3: must be >= 0"},
      {[](auto& p) { p.I0 = -1.0; }, "PendulumTank.I0 = -1: must be >= 0"},
      {[](auto& p) { p.L0 = kNaN; }, "PendulumTank.L0 = nan: must be finite"},
      {[](auto& p) { p.h = -1.0; }, "PendulumTank.h = -1: must be >= 0"},
      {[](auto& p) { p.pendulums.clear(); },
       "PendulumTank.pendulums.size() = 0: at least one pendulum"},
      {[](auto& p) { p.pendulums[2].m = 0.0; }, "PendulumTank.pendulums[2].m = 0: must be > 0"},
      {[](auto& p) { p.pendulums[0].a = 0.0; }, "PendulumTank.pendulums[0].a = 0: must be > 0"},
      {[](auto& p) { p.pendulums[1].L = kInf; },
       "PendulumTank.pendulums[1].L = inf: must be finite"},
      {[](auto& p) { p.pendulums[1].epsilon = -0.5; },
       "PendulumTank.pendulums[1].epsilon = -0.5: must be >= 0"},
      {[](auto& p) { p.g = 0.0; }, "PendulumTank.g = 0: must be > 0"},
  };
  for (const auto& [edit, message] : cases) {
    PendulumTankParameters p = samples::three_pendulum_tank();
    edit(p);
    expect_invalid([&] { (void)PendulumTank(p); }, message);
    expect_invalid([&] { (void)closed_form::pendulum_pitch(p, 1.0); }, message);
  }
  MassSpringTankParameters ms = samples::mass_spring_tank_with_disc();
  expect_invalid([&] { (void)equivalent_pendulum_tank(ms, 1.0); }, "MassSpringTank.disc.I_d = 5");
  ms.disc = {};
  expect_invalid([&] { (void)equivalent_pendulum_tank(ms, -1.0); }, "h = -1: must be >= 0");
  ms.g = 0.0;
  expect_invalid([&] { (void)equivalent_pendulum_tank(ms, 1.0); },
                 "MassSpringTank.g (pendulum equivalent) = 0");
}

TEST(ExcitationValidation, Excitations) {
  expect_invalid([] { (void)Excitation::sinusoid(-1.0, 2.0); },
                 "sinusoid.amplitude = -1: must be >= 0");
  expect_invalid([] { (void)Excitation::sinusoid(1.0, 0.0); }, "sinusoid.omega = 0: must be > 0");
  expect_invalid([] { (void)Excitation::sinusoid(1.0, kInf); },
                 "sinusoid.omega = inf: must be finite");
  expect_invalid([] { (void)Excitation::sinusoid(kNaN, 1.0); },
                 "sinusoid.amplitude = nan: must be finite");
  expect_invalid([] { (void)Excitation::sinusoid(1.0, 1.0, kNaN); },
                 "sinusoid.phase = nan: must be finite");
  expect_invalid([] { (void)Excitation::sum_of_sinusoids({}); },
                 "sum_of_sinusoids.terms.size() = 0");
  expect_invalid(
      [] {
        (void)Excitation::sum_of_sinusoids({{1.0, 1.0, 0.0}, {1.0, -2.0, 0.0}});
      },
      "sum_of_sinusoids.terms[1].omega = -2: must be > 0");
  expect_invalid([] { (void)Excitation::chirp(-1.0, 1.0, 2.0, 10.0); }, "chirp.amplitude = -1");
  expect_invalid([] { (void)Excitation::chirp(1.0, 0.0, 2.0, 10.0); },
                 "chirp.omega_start = 0: must be > 0");
  expect_invalid([] { (void)Excitation::chirp(1.0, 1.0, kNaN, 10.0); }, "chirp.omega_end = nan");
  expect_invalid([] { (void)Excitation::chirp(1.0, 1.0, 2.0, 0.0); },
                 "chirp.duration = 0: must be > 0");
  expect_invalid([] { (void)Excitation::custom({}, "my_motion"); },
                 "my_motion: the callable is empty");
  const Excitation bad = Excitation::custom(
      [](double) {
        return MotionSample{kNaN, 0.0, 0.0};
      },
      "bad_motion");
  EXPECT_THROW((void)bad(1.0), NumericalError);
  // ... and inside a simulation it surfaces as an integration failure caused by that error.
  const PendulumTank tank(samples::three_pendulum_tank());
  BaseMotion m;
  m.lateral = bad;
  try {
    (void)simulate_tank(tank, m, CvodeOptions{.stop_time = 1.0});
    ADD_FAILURE() << "no exception";
  } catch (const IntegrationError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_motion"), std::string::npos) << e.what();
  }
}

TEST(ExcitationValidation, FrequencyResponseArguments) {
  const LinearTankModel m = linear_model(PendulumTank(samples::three_pendulum_tank()));
  expect_invalid([&] { (void)frequency_response(m, Axis::kLateral, 0.0); },
                 "Omega = 0: must be > 0");
  expect_invalid([&] { (void)frequency_response(m, Axis::kPitch, kNaN); },
                 "Omega = nan: must be finite");
  const std::vector<double> w = {1.0, -2.0};
  expect_invalid([&] { (void)frequency_sweep(m, Axis::kPitch, w); }, "omegas[1] = -2");
  const PendulumTankParameters p = samples::three_pendulum_tank(0.0);
  expect_invalid([&] { (void)closed_form::pendulum_lateral(p, std::sqrt(p.g / 0.35)); },
                 "must differ from the undamped natural frequency omega_2");
  // An undamped tank excited exactly at resonance: singular, reported as a numerical error.
  const LinearTankModel u = linear_model(PendulumTank(p));
  EXPECT_THROW((void)frequency_response(u, Axis::kLateral, std::sqrt(p.g / 0.9)), NumericalError);
  const std::vector<double> t = {0.0, 1.0, 2.0}, y = {1.0, 2.0};
  const std::vector<double> om = {1.0};
  expect_invalid([&] { (void)fit_sinusoids(t, y, om, 0.0, 2.0); },
                 "y.size() = 2: must equal t.size() = 3");
  expect_invalid([&] { (void)fit_sinusoids(t, t, om, 5.0, 6.0); },
                 "samples in [t_begin, t_end] = 0");
}

// value, rate and acceleration of every built-in excitation are consistent (central differences).
TEST(ExcitationSignals, DerivativesAreConsistent) {
  const std::vector<std::pair<std::string, Excitation>> signals = {
      {"sinusoid", Excitation::sinusoid(0.3, 2.0, 0.4)},
      {"sum", Excitation::sum_of_sinusoids({{0.1, 1.0, 0.0}, {0.05, 7.0, 1.0}, {0.2, 0.3, -2.0}})},
      {"chirp", Excitation::chirp(0.2, 1.0, 6.0, 10.0)},
      {"falling chirp", Excitation::chirp(0.2, 5.0, 0.5, 4.0)},
  };
  const double h = 1e-5;
  for (const auto& [name, e] : signals) {
    for (double t : {-1.3, 0.7, 2.2, 3.9, 8.5, 11.0, 25.0}) {
      const MotionSample s = e(t), sp = e(t + h), sm = e(t - h);
      EXPECT_NEAR((sp.value - sm.value) / (2 * h), s.rate, 1e-7) << name << " t = " << t;
      EXPECT_NEAR((sp.rate - sm.rate) / (2 * h), s.acceleration, 1e-6) << name << " t = " << t;
    }
  }
  // The chirp's instantaneous frequency runs from omega_start to omega_end.
  const Excitation c = Excitation::chirp(1.0, 1.0, 6.0, 10.0);
  EXPECT_NEAR(c(0.0).rate, 1.0, 1e-15);
  const MotionSample end = c(10.0);
  EXPECT_NEAR(std::hypot(end.value, end.rate / 6.0), 1.0, 1e-12);  // A sin, A w cos with w = 6
  EXPECT_TRUE(Excitation::none().is_none());
  EXPECT_EQ(Excitation()(3.0).acceleration, 0.0);
  EXPECT_EQ(Excitation::sinusoid(1.0, 2.0).sinusoids().size(), 1u);
}

}  // namespace
}  // namespace slosh::excitation
