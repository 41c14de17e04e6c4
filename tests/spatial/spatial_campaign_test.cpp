// SPDX-License-Identifier: MIT
// Campaigns of the spatial vehicle (include/slosh/spatial/campaign.hpp): the measures of a 3-D
// run against the run's own diagnostics and independent formulas, the nominal run against the
// example's closed loop flown directly, the steady pointing error of a thrust misalignment
// against the PD law's closed form, identical records on 1 and 2 threads, and the refusals.
// The spatial PID (include/slosh/spatial/pid.hpp), which removes that error: its closed-loop
// poles from a finite-difference Jacobian against the tuning's polynomial, its integrals at the
// end against their closed form, the anti-windup, the refusals.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once
#include "slosh/campaign/campaign.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/campaign.hpp"
#include "slosh/spatial/pid.hpp"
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
// error from Eigen's quaternion (an independent rotation), the slosh
// ratio from the Run's own max_excursion (Vehicle::excursion), the gimbal cone from the outputs.
TEST(SpatialCampaign, NominalRunIsTheExamplesClosedLoopAndItsMeasures) {
  const sc::ScenarioOptions so = short_burn(20.0);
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
  slosh::Trajectory tr;
  const sc::RunRecord r = sc::run_one(s, spec, 1, 0, false, &tr);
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
  const auto nominal = [&](const char* name) {
    return s.parameters[static_cast<std::size_t>(s.find(name))].nominal;
  };
  spec.add("fuel.mass", sc::Distribution::normal(nominal("fuel.mass"), 4.0));
  spec.add("ox.y", sc::Distribution::normal(0.45, 0.005));
  spec.add("fuel.z", sc::Distribution::normal(0.0, 0.005));
  spec.add("body.Ixy", sc::Distribution::normal(0.0, 3.0));
  spec.add("body.Iyz", sc::Distribution::normal(0.0, 3.0));
  spec.add("body.centre_z", sc::Distribution::normal(nominal("body.centre_z"), 0.005));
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

// A thrust misalignment flown by a wrapper: the plant sees (delta_p + b_p, delta_y + b_y).
template <class Law>
struct Misaligned {
  Law law;
  double bp, by;
  sp::Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    sp::Inputs<double> u = law(t, x);
    u.delta_p += bp;
    u.delta_y += by;
    return u;
  }
};

sp::SimulationOptions burn(double t_end) {
  sp::SimulationOptions o;
  o.cvode.rtol = 1e-8;
  o.cvode.atol = 1e-10;
  o.cvode.stop_time = t_end;
  o.cvode.output = slosh::OutputTimes{sc::scenario_output_times(t_end)};
  return o;
}

// The closed loop of the rigid vehicle (the AVUM dry body with its liquids frozen: tanks of
// fixed mass only, both on the axis) linearized by central differences at rest: among its
// eigenvalues are the roots of (s^2 + 2 zeta omega s + omega^2)(s + p), twice (pitch and yaw),
// whatever the signs of the two authorities, and the roll rate's -1 / roll_time.
TEST(SpatialPid, ClosedLoopPolesAreTheTuningsPolynomial) {
  sp::AvumOptions on_axis;  // both tanks on the axis: no product of inertia couples the axes
  on_axis.ox_centre = Eigen::Vector3d(0.95, 0.0, 0.0);
  const sp::AvumCase c = sp::avum_case(on_axis);
  std::vector<sp::Tank> frozen = c.vehicle.tanks();
  for (sp::Tank& t : frozen) {
    double m = t.fixed.m0;
    for (const sp::Element& e : t.elements) m += e.mass();
    t.fixed.m0 = m;  // the liquid as a rigid mass at the fixed mass's point
    t.elements.clear();
  }
  const sp::Vehicle v(c.vehicle.body(), frozen);
  sp::PidAttitude::Tuning g;
  g.omega = 0.4;
  g.zeta = 0.6;
  g.integral_pole = 0.15;
  g.roll_time = 8.0;
  const sp::PidAttitude pid = sp::PidAttitude::tuned(v, v.rest_state(), g);
  const auto plant = pid.plant(v);
  Eigen::VectorXd x0 = plant.initial_state(v.rest_state());
  x0(sp::Spatial::kV) = 3000.0;
  const Eigen::Index n = plant.state_size();
  const auto f = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd xd(n);
    plant.derivative(x, pid(0.0, x), xd);
    return xd;
  };
  Eigen::MatrixXd J(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(j)));
    Eigen::VectorXd xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    J.col(j) = (f(xp) - f(xm)) / (2.0 * h);
  }
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
  const double w = g.omega, z = g.zeta;
  const std::complex<double> pair(-z * w, w * std::sqrt(1.0 - z * z));
  const std::vector<std::complex<double>> expected = {pair,
                                                      std::conj(pair),
                                                      pair,
                                                      std::conj(pair),
                                                      -g.integral_pole,
                                                      -g.integral_pole,
                                                      -1.0 / g.roll_time};
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  for (const std::complex<double>& r : expected) {
    Eigen::Index best = -1;
    for (Eigen::Index i = 0; i < n; ++i)
      if (!used[static_cast<std::size_t>(i)] &&
          (best < 0 || std::abs(lambda(i) - r) < std::abs(lambda(best) - r)))
        best = i;
    ASSERT_GE(best, 0);
    used[static_cast<std::size_t>(best)] = true;
    EXPECT_LT(std::abs(lambda(best) - r), 1e-5) << "root " << r << ", nearest " << lambda(best);
  }
  // Every other eigenvalue is 0 (velocities, the quaternion's norm and the roll angle).
  for (Eigen::Index i = 0; i < n; ++i)
    if (!used[static_cast<std::size_t>(i)]) {
      EXPECT_LT(std::abs(lambda(i)), 1e-5) << lambda(i);
    }
}

// The misalignment that leaves the PD law 9 deg off the axis (MisalignmentLeaves...): the PID
// takes the pointing error to zero, and its integrals end at the closed form of the
// equilibrium, ki z = b per axis (the gimbal command cancels the misalignment: u_p = -b_p,
// u_y = -b_y), with the energy balance closed.
TEST(SpatialPid, RemovesTheMisalignmentsPointingError) {
  const sp::AvumCase c = sp::avum_case({});
  const sp::Vehicle& v = c.vehicle;
  sp::PidAttitude::Tuning g;
  g.gimbal_max = 5.0 * kDeg;
  const sp::PidAttitude pid = sp::PidAttitude::tuned(v, v.rest_state(), g);
  const auto plant = pid.plant(v);
  const double bp = 0.2 * kDeg, by = -0.15 * kDeg;
  const sp::Run r = sp::simulate(plant, Misaligned<sp::PidAttitude>{pid, bp, by},
                                 plant.initial_state(sp::avum_initial_state(v)), burn(660.0));
  const Eigen::VectorXd& xf = r.trajectory.x.back();
  EXPECT_EQ(r.trajectory.t.back(), 660.0);
  EXPECT_LT(sp::pointing_error(xf.head(v.state_size())), 1e-3 * kDeg);
  const Eigen::Index k = plant.integral_index();
  EXPECT_NEAR(xf(k), bp / pid.law().pitch.ki, 1e-3 * std::abs(bp / pid.law().pitch.ki));
  EXPECT_NEAR(xf(k + 1), by / pid.law().yaw.ki, 1e-3 * std::abs(by / pid.law().yaw.ki));
  EXPECT_LT(r.trajectory.energy_balance.max_relative_residual, 1e-6);
  EXPECT_EQ(r.trajectory.names.back(), "z_z");
}

// In saturation the back-calculation holds the integral near what keeps the command at the
// limit; without it the integral winds up. A 20 deg pitch error asks for about 0.5 deg of
// gimbal; the limit is 0.1 deg.
TEST(SpatialPid, BackCalculationLimitsTheWindUp) {
  const sp::AvumCase c = sp::avum_case({});
  const sp::Vehicle& v = c.vehicle;
  sp::PidAttitude::Tuning g;
  g.gimbal_max = 0.1 * kDeg;
  const auto peak_integral = [&](double tracking) {
    g.tracking_time = tracking;
    const sp::PidAttitude pid = sp::PidAttitude::tuned(v, v.rest_state(), g);
    const auto plant = pid.plant(v);
    const sp::Run r = sp::simulate(
        plant, pid, plant.initial_state(v.rest_state(sp::quaternion_from_euler(0, 20 * kDeg, 0))),
        burn(60.0));
    double peak = 0.0;
    for (const Eigen::VectorXd& x : r.trajectory.x)
      peak = std::max(peak, std::abs(x(plant.integral_index())));
    return peak;
  };
  const double wound = peak_integral(std::numeric_limits<double>::infinity());
  const double tracked = peak_integral(5.0);
  EXPECT_LT(tracked, 0.5 * wound) << tracked << " vs " << wound;
}

// The PID scenario (spatial_avum_pid): the states carry z_y, z_z after the vehicle's, the
// measures read the vehicle's part, and the misalignment that leaves the PD about 9 deg off ends
// on the axis; a run and its check run agree (ok, not unresolved).
TEST(SpatialPid, CampaignScenarioFliesThePidAndRemovesTheMisalignment) {
  sp::AvumScenarioOptions ao;
  ao.law = sp::AvumScenarioOptions::Law::kPid;
  const sc::Scenario s = sp::avum_scenario(short_burn(200.0), ao);
  EXPECT_EQ(s.name, "spatial_avum_pid");
  sc::DispersionSpec spec;
  spec.add("actuator.delta_p_bias", sc::Distribution::fixed(0.2 * kDeg));
  spec.add("actuator.delta_y_bias", sc::Distribution::fixed(-0.15 * kDeg));
  slosh::Trajectory tr;
  const sc::RunRecord r = sc::run_one(s, spec, 1, 0, false, &tr);
  ASSERT_EQ(r.status, sc::RunStatus::kOk) << r.reason;
  const sp::AvumCase c = sp::avum_case({});
  EXPECT_EQ(tr.x.back().size(), c.vehicle.state_size() + 2);
  EXPECT_EQ(tr.names.back(), "z_z");
  EXPECT_LT(r.metrics.theta_end_deg, 1e-3);
  EXPECT_LT(r.metrics.slosh_end, 0.01);
}

// The bare vehicle's state given to the PID's policy is refused (it reads z after it).
TEST(SpatialPid, RefusesBadInput) {
  const sp::AvumCase c = sp::avum_case({});
  sp::PidAttitude::Tuning g;
  g.integral_pole = 0.0;
  slosh::test::expect_invalid(
      [&] { (void)sp::PidAttitude::tuned(c.vehicle, c.vehicle.rest_state(), g); },
      {"Tuning.integral_pole", "> 0"});
  g = {};
  g.tracking_time = -1.0;
  slosh::test::expect_invalid(
      [&] { (void)sp::PidAttitude::tuned(c.vehicle, c.vehicle.rest_state(), g); },
      {"tracking_time", "> 0"});
  const sp::PidAttitude pid = sp::PidAttitude::tuned(c.vehicle, c.vehicle.rest_state(), {});
  const sp::Vehicle other(c.vehicle.body(), {c.vehicle.tanks()[0]});
  slosh::test::expect_invalid([&] { (void)pid.plant(other); }, {"state_size", "must equal"});
  const auto plant = pid.plant(c.vehicle);
  slosh::test::expect_invalid([&] { plant.check_state(c.vehicle.rest_state(), "x0"); },
                              {"x0.size()", "z_y"});
  slosh::test::expect_invalid([&] { (void)pid(0.0, c.vehicle.rest_state()); },
                              {"spatial::PidAttitude: x.size()", "plant(vehicle)"});
}

}  // namespace
