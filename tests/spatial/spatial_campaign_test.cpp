// SPDX-License-Identifier: MIT
// Campaigns of the spatial vehicle (include/slosh/spatial/campaign.hpp): the measures of a 3-D
// run against the run's own diagnostics and independent formulas, the nominal run against the
// example's closed loop flown directly, the steady pointing error of a thrust misalignment
// against the PD law's closed form, identical records on 1 and 2 threads, and the refusals.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once
#include "slosh/campaign/campaign.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/campaign.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "support/expect_invalid.hpp"

namespace {

namespace sp = slosh::spatial;
namespace sc = slosh::campaign;
constexpr double kDeg = std::numbers::pi / 180.0;

sc::ScenarioOptions short_burn(double t_end) {
  sc::ScenarioOptions so;
  so.t_end = t_end;
  return so;
}

// The nominal run equals the example's PD closed loop flown directly (presets + PdAttitude +
// spatial::simulate at the scenario's options), and its metrics read that run: the pointing
// error from the Euler angles (arccos(cos pitch cos yaw), an independent formula), the slosh
// ratio from the Run's own max_excursion (Vehicle::excursion), the gimbal cone from the outputs.
TEST(SpatialCampaign, NominalRunIsTheExamplesClosedLoopAndItsMeasures) {
  const sc::ScenarioOptions so = short_burn(60.0);
  const sc::Scenario s = sp::avum_scenario(so);
  std::vector<double> nominal;
  for (const sc::Parameter& p : s.parameters) nominal.push_back(p.nominal);
  const sc::RunOutcome out = s.run(nominal);

  const sp::AvumCase c = sp::avum_case({});
  sp::PdAttitude::Tuning tuning;
  tuning.gimbal_max = so.delta_max;
  tuning.moment_max = so.moment_max;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(c.vehicle, c.vehicle.rest_state(), tuning);
  sp::SimulationOptions opt;
  opt.cvode.rtol = so.rtol;
  opt.cvode.atol = so.atol;
  opt.cvode.stop_time = so.t_end;
  opt.cvode.max_steps = so.max_steps;
  opt.cvode.output = slosh::OutputTimes{sc::scenario_output_times(so.t_end)};
  opt.swing_bound = 30.0 * kDeg;
  opt.displacement_bound = 0.5;
  const sp::Run direct = sp::simulate(c.vehicle, pd, sp::avum_initial_state(c.vehicle), opt);
  ASSERT_EQ(out.trajectory.size(), direct.trajectory.size());
  EXPECT_EQ((out.trajectory.x.back() - direct.trajectory.x.back()).cwiseAbs().maxCoeff(), 0.0);

  const sc::RunMetrics m = s.measures.metrics(out.trajectory);
  const Eigen::VectorXd& xf = direct.trajectory.x.back();
  // Pointing: the body x axis carried to the reference axes by Eigen's quaternion (Hamilton,
  // scalar first as the state), its angle from the reference x axis by atan2.
  const Eigen::Quaterniond q(xf(sp::Spatial::kQ), xf(sp::Spatial::kQ + 1), xf(sp::Spatial::kQ + 2),
                             xf(sp::Spatial::kQ + 3));
  const Eigen::Vector3d axis = q.normalized() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(m.theta_end_deg, std::atan2(axis.tail<2>().norm(), axis(0)) / kDeg,
              1e-6 * m.theta_end_deg);
  EXPECT_NEAR(m.theta_dot_end, xf.segment<3>(sp::Spatial::kW).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(m.v_z_end, std::hypot(xf(1), xf(2)));
  double ratio = 0.0;
  for (Eigen::Index k = 0; k < c.vehicle.element_count(); ++k)
    ratio = std::max(
        ratio,
        direct.max_excursion[static_cast<std::size_t>(k)] /
            (c.vehicle.element(k).kind == sp::ElementKind::SphericalPendulum ? 30.0 * kDeg : 0.5));
  EXPECT_NEAR(m.peak_slosh, ratio, 1e-14);
  EXPECT_NEAR(m.peak_slosh, 5.0 / 30.0, 1e-12);  // the initial 5 deg swing is the peak
  // The gimbal cone: the angle of the thrust direction (cos dp cos dy, cos dp sin dy, sin dp)
  // from the body axis.
  double cone = 0.0;
  for (const Eigen::VectorXd& u : direct.trajectory.outputs)
    cone = std::max(cone, std::atan2(std::hypot(std::cos(u(0)) * std::sin(u(1)), std::sin(u(0))),
                                     std::cos(u(0)) * std::cos(u(1))));
  EXPECT_NEAR(m.peak_delta_deg * kDeg, cone, 1e-6 * cone);
  EXPECT_LE(m.peak_delta_deg, so.delta_max / kDeg * (1 + 1e-12));
  EXPECT_TRUE(std::isnan(m.saturated_s));
  EXPECT_EQ(sc::completed_status(m, false), sc::RunStatus::kOk);
  EXPECT_EQ(m.steps, direct.trajectory.stats.steps);
  // The envelope: pointing error at t = 0 is the initial 3 deg / -2 deg error's.
  const std::vector<float> env = s.measures.envelope(out.trajectory);
  ASSERT_EQ(env.size(), 3 * s.envelope_times.size());
  EXPECT_NEAR(env[0], std::acos(std::cos(3 * kDeg) * std::cos(2 * kDeg)) / kDeg, 1e-5);
}

// A constant misalignment b of the thrust: at equilibrium the PD's gimbal cancels it,
// kp e = b per axis (the loaded mass centre is on the axis), so the pointing error settles at
// |(b_p / kp_pitch, b_y / kp_yaw)| (kp from PdAttitude::tuned, the closed form of section 9).
TEST(SpatialCampaign, MisalignmentLeavesThePdClosedFormPointingError) {
  const sc::ScenarioOptions so = short_burn(400.0);
  sc::Scenario s = sp::avum_scenario(so);
  sc::DispersionSpec spec;
  const double bp = 0.2 * kDeg, by = -0.15 * kDeg;
  spec.add("actuator.delta_p_bias", sc::Distribution::fixed(bp));
  spec.add("actuator.delta_y_bias", sc::Distribution::fixed(by));
  const sc::RunRecord r = sc::run_one(s, spec, 1, 0);
  ASSERT_EQ(r.status, sc::RunStatus::kOk) << r.reason;

  const sp::AvumCase c = sp::avum_case({});
  sp::PdAttitude::Tuning tuning;
  tuning.gimbal_max = so.delta_max;
  tuning.moment_max = so.moment_max;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(c.vehicle, c.vehicle.rest_state(), tuning);
  const double expected = std::hypot(bp / pd.pitch().kp, by / pd.yaw().kp);
  EXPECT_NEAR(r.metrics.theta_end_deg * kDeg, expected, 0.01 * expected);
  EXPECT_GT(expected, 0.05 * kDeg);  // well above the unbiased run's residue
  // The thrust the vehicle feels (command + misalignment) ends through the mass centre: along
  // the axis. The transient needs more than the misalignment's |b| at some point.
  slosh::Trajectory tr;
  (void)sc::run_one(s, spec, 1, 0, false, &tr);
  const Eigen::VectorXd& u = tr.outputs.back();
  EXPECT_LT(std::hypot(u(0), u(1)), 0.01 * std::hypot(bp, by));
  EXPECT_GT(r.metrics.peak_delta_deg, 0.5 * std::hypot(bp, by) / kDeg);
}

// Dispersions of everything the issue names (fills, tank positions, inertia products, dry mass
// centre, misalignment in both planes, initial rates and attitude): the records are the same
// on 1 and 2 threads, byte for byte; every run completes inside its bounds and is resolved by
// its check run; the drawn values reach the runs (no two runs alike).
TEST(SpatialCampaign, DispersedCampaignIsIdenticalOnOneAndTwoThreads) {
  const sc::Scenario s = sp::avum_scenario(short_burn(60.0));
  sc::DispersionSpec spec;
  spec.add("fuel.mass", sc::Distribution::normal(s.parameters[10].nominal, 4.0));
  spec.add("ox.y", sc::Distribution::normal(0.45, 0.005));
  spec.add("fuel.z", sc::Distribution::normal(0.0, 0.005));
  spec.add("body.Ixy", sc::Distribution::normal(0.0, 3.0));
  spec.add("body.Iyz", sc::Distribution::normal(0.0, 3.0));
  spec.add("body.centre_z", sc::Distribution::normal(s.parameters[9].nominal, 0.005));
  spec.add("actuator.delta_p_bias", sc::Distribution::normal(0.0, 0.0017));
  spec.add("actuator.delta_y_bias", sc::Distribution::normal(0.0, 0.0017));
  spec.add("x0.w_x", sc::Distribution::uniform(0.02, 0.08));
  spec.add("x0.w_z", sc::Distribution::normal(0.0, 0.005));
  spec.add("tanks.zeta", sc::Distribution::uniform(0.025, 0.075));
  sc::CampaignOptions o;
  o.runs = 12;
  o.seed = 7;
  o.threads = 1;
  const sc::CampaignResult one = sc::run_campaign(s, spec, o);
  o.threads = 2;
  const sc::CampaignResult two = sc::run_campaign(s, spec, o);
  ASSERT_EQ(one.records.size(), 12u);
  ASSERT_EQ(two.records.size(), 12u);
  std::string a, b;
  for (const sc::RunRecord& r : one.records) sc::serialize(r, a);
  for (const sc::RunRecord& r : two.records) sc::serialize(r, b);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(one.verdicts_checked);
  std::vector<double> ends;
  for (const sc::RunRecord& r : one.records) {
    EXPECT_EQ(r.status, sc::RunStatus::kOk) << "run " << r.index << ": " << r.reason;
    EXPECT_LT(r.metrics.peak_slosh, 1.0);
    EXPECT_LE(r.metrics.peak_delta_deg, 5.0 * (1 + 1e-12));
    EXPECT_LT(r.metrics.energy_residual, 1e-5);
    ends.push_back(r.metrics.theta_end_deg);
  }
  for (std::size_t i = 1; i < ends.size(); ++i) EXPECT_NE(ends[i], ends[0]);
}

TEST(SpatialCampaign, RefusesBadInput) {
  sc::ScenarioOptions so;
  so.slosh_bound = 0.5;
  slosh::test::expect_invalid([&] { (void)sp::avum_scenario(so); },
                              {"ScenarioOptions.slosh_bound", "swing_bound"});
  sp::AvumScenarioOptions ao;
  ao.measures.swing_bound = 0.0;
  slosh::test::expect_invalid([&] { (void)sp::avum_scenario({}, ao); },
                              {"CampaignMeasureOptions.swing_bound", "> 0"});
  ao = {};
  ao.vehicle.fuel_tank = "cube";
  slosh::test::expect_invalid([&] { (void)sp::avum_scenario({}, ao); },
                              {"AvumOptions.fuel_tank", "cube"});
  // A drawn value no model accepts fails that run, naming the parameter; the rest fly.
  const sc::Scenario s = sp::avum_scenario(short_burn(5.0));
  sc::DispersionSpec spec;
  spec.add("tanks.zeta", sc::Distribution::fixed(-0.1));
  const sc::RunRecord r = sc::run_one(s, spec, 1, 0);
  EXPECT_EQ(r.status, sc::RunStatus::kInvalidParameters);
  EXPECT_NE(r.reason.find("tanks.zeta"), std::string::npos) << r.reason;
  sc::DispersionSpec unknown;
  unknown.add("body.I", sc::Distribution::fixed(1.0));
  EXPECT_THROW(sc::check_parameters(s, unknown), std::invalid_argument);
  // A trajectory of another vehicle is refused by the measures, naming the size.
  slosh::Trajectory tr;
  tr.t = {0.0};
  tr.x = {Eigen::VectorXd::Zero(8)};
  slosh::test::expect_invalid([&] { (void)s.measures.metrics(tr); }, {"state size", "8"});
}

}  // namespace
