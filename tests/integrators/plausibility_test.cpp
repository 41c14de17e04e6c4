// Plausibility bounds on thrust and gimbal angles (issue #26, "Absurd input gets an error, up
// front"): a thrust of 1e12 N (a run of 8 minutes that held off SIGINT) and a gimbal angle of
// 1e300 rad (which flew silently) are refused naming the field, the value and the rule; a
// policy that returns such an angle at run time fails the run naming the angle and the time.
// (Part of simulate_test; the campaign's draws: campaign_test.)
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "slosh/cvode.hpp"
#include "slosh/models/plants/rate_limited_gimbal.hpp"
#include "support/expect_invalid.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

using test::expect_invalid;

TEST(Plausibility, ThrustBeyondOneBillionNewtonsIsRefused) {
  auto p = presets::avum_two_mass().parameters;
  p.body.F = 1e12;
  expect_invalid([&] { (void)make_vehicle<2>(p); },
                 {"RigidBody.F = 1e+12", "is implausible", "<= 1e9 N"});
  p.body.F = std::numeric_limits<double>::infinity();
  expect_invalid([&] { (void)make_vehicle<2>(p); }, {"RigidBody.F", "must be finite"});
  // The largest engines (about 8e6 N) and the bound itself are accepted.
  p.body.F = 8e6;
  (void)make_vehicle<2>(p);
  p.body.F = kMaxPlausibleThrust;
  (void)make_vehicle<2>(p);
}

SimulationOptions short_run() {
  SimulationOptions o;
  o.cvode.stop_time = 2.0;
  o.cvode.output = OutputGrid{.dt = 0.0, .count = 4};
  return o;
}

TEST(Plausibility, AGimbalAngleBeyondNinetyDegreesFailsTheRunNamingItAndTheTime) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  try {
    (void)simulate(v, FixedInputs{1e300, 0.0}, preset.x0, short_run());
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("delta = 1e+300 rad at t = 0 s"), std::string::npos) << what;
    EXPECT_NE(what.find("|delta| must be <= pi/2"), std::string::npos) << what;
    EXPECT_EQ(e.partial().size(), 0u);  // nothing flown
  }
  // A policy that goes beyond pi/2 later fails there, the samples before it kept.
  const auto late = [](double t, const Eigen::Ref<const Eigen::VectorXd>&) {
    return Inputs<double>{t < 1.0 ? 0.01 : 2.0, 0.0};
  };
  try {
    (void)simulate(v, late, preset.x0, short_run());
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("delta = 2 rad at t = 1 s"), std::string::npos) << what;
    EXPECT_EQ(e.partial().size(), 2u);  // t = 0 and 0.5 s
  }
  // pi/2 itself flies; a Limited policy clamps the same command and flies.
  (void)simulate(v, FixedInputs{std::numbers::pi / 2, 0.0}, preset.x0, short_run());
  const Trajectory limited =
      simulate(v, Limited<FixedInputs>(FixedInputs{1e300, 0.0}, ActuatorLimits{0.1}), preset.x0,
               short_run());
  EXPECT_EQ(limited.policy.back().command.delta, 0.1);
}

TEST(Plausibility, AServoStateBeyondNinetyDegreesIsRefused) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const RateLimitedGimbal<MassSpringVehicle<2>> g(v, 0.5);
  Eigen::VectorXd x0(preset.x0.size() + 1);
  x0 << preset.x0, 1e300;
  expect_invalid([&] { (void)simulate(g, FixedInputs{}, x0, short_run()); },
                 {"x0[gimbal_angle] = 1e+300", "|delta| <= pi/2"});
  x0(x0.size() - 1) = 0.05;
  EXPECT_EQ(simulate(g, FixedInputs{}, x0, short_run()).size(), 5u);
}

}  // namespace
}  // namespace slosh
