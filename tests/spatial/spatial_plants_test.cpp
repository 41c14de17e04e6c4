// SPDX-License-Identifier: MIT
// The plants around the spatial vehicle and the laws that fly them:
// - the linear analysis of any plant (spatial/linear.hpp): its central differences against the
//   vehicle's automatic Jacobian; a depleting vehicle's frozen-time model at zero flow against
//   the constant-mass one; the PID loop through its integrals against the tuning's polynomial;
// - the PID on a depleting vehicle (spatial/pid.hpp): it removes a misalignment during the burn;
// - the rate-limited gimbal servo (spatial/gimbal.hpp): the rate bound, the felt angles as the
//   outputs, the limit of a fast servo, the servo's poles and its phase lag in the margins;
// - the spatial Lyapunov law (spatial/lyapunov.hpp): the planar law in the pitch plane, V
//   decreasing along closed-loop trajectories of the vehicle with its slosh at the rate it
//   guarantees.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "instances/spatial_loops.hpp"  // the spatial closed loops, compiled once
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/sample_models.hpp"
#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/gimbal.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/lyapunov.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/planar.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/tanks/propellant.hpp"
#include "support/expect_invalid.hpp"

namespace {

namespace sp = slosh::spatial;
constexpr double kDeg = std::numbers::pi / 180.0;

sp::SimulationOptions burn(double t_end, int samples = 400) {
  sp::SimulationOptions o;
  o.cvode.rtol = 1e-9;
  o.cvode.atol = 1e-11;
  o.cvode.stop_time = t_end;
  o.cvode.output = slosh::OutputGrid{.dt = 0.0, .count = samples};
  return o;
}

// A state of the AVUM case away from rest: lateral speed, rates in all axes, both slosh
// coordinates of every element displaced.
Eigen::VectorXd moving_state(const sp::Vehicle& v) {
  Eigen::VectorXd x = v.rest_state(sp::quaternion_from_euler(0.05, 2.0 * kDeg, -1.5 * kDeg));
  x.segment<3>(sp::Spatial::kV) << 3000.0, 20.0, -15.0;
  x.segment<3>(sp::Spatial::kW) << 0.03, 0.01, -0.02;
  for (Eigen::Index i = sp::Spatial::kRigidStates; i < x.size(); ++i)
    x(i) = 0.02 * static_cast<double>(1 + (i % 5)) * (i % 2 ? 1.0 : -1.0);
  return x;
}

// |a - b| per row, relative to the row's largest entry of b (A and B together).
double max_row_difference(const slosh::StateSpace& a, const slosh::StateSpace& b) {
  double worst = 0.0;
  for (Eigen::Index r = 0; r < b.A.rows(); ++r) {
    const double scale =
        std::max({b.A.row(r).cwiseAbs().maxCoeff(), b.B.row(r).cwiseAbs().maxCoeff(), 1e-12});
    worst = std::max({worst, (a.A.row(r) - b.A.row(r)).cwiseAbs().maxCoeff() / scale,
                      (a.B.row(r) - b.B.row(r)).cwiseAbs().maxCoeff() / scale});
  }
  return worst;
}

// The AVUM dry body with one draining fuel cylinder (R = 0.5 m, L = 0.8 m, 403 kg full, two
// spherical pendulums) at body x = -0.3 m, flow q [kg/s].
sp::DepletingVehicle depleting_vehicle(double q) {
  constexpr double kR = 0.5, kL = 0.8, kRho = 1166.0;
  const double m_full = kRho * std::numbers::pi * kR * kR * 0.44;
  sp::DepletingTank fuel(
      "fuel", Eigen::Vector3d(-0.3, 0.0, 0.0),
      slosh::tanks::PropellantTable::cylinder(kR, kL, kRho, 2, 0.02 * m_full, m_full),
      slosh::tanks::PropellantFlow::constant(q));
  fuel.zeta = {0.02};
  return sp::DepletingVehicle(
      sp::from_planar(slosh::presets::avum_two_mass().parameters.body, 150.0), {fuel});
}

// The 3-D AVUM case with the fuel in the closed-form cylinder (spatial::avum_case, fuel_tank
// "cylinder": the same modes' kinds as the sphere's, without its finite-element solve, which
// under the sanitizers costs about a second per test).
sp::AvumCase avum(sp::AvumOptions o = {}) {
  o.fuel_tank = "cylinder";
  return sp::avum_case(o);
}

// The AVUM vehicle with its liquids frozen (each tank's elements folded into its fixed mass)
// and both tanks on the axis: a rigid body whose axes decouple.
sp::Vehicle frozen_avum() {
  sp::AvumOptions on_axis;
  on_axis.ox_centre = Eigen::Vector3d(0.95, 0.0, 0.0);
  const sp::AvumCase c = avum(on_axis);
  std::vector<sp::Tank> frozen = c.vehicle.tanks();
  for (sp::Tank& t : frozen) {
    for (const sp::Element& e : t.elements) t.fixed.m0 += e.mass();
    t.elements.clear();
  }
  return sp::Vehicle(c.vehicle.body(), frozen);
}

// Every root of `expected` has a distinct eigenvalue of A within tol.
void expect_roots(const Eigen::MatrixXd& A, const std::vector<std::complex<double>>& expected,
                  double tol) {
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  std::vector<bool> used(static_cast<std::size_t>(lambda.size()), false);
  for (const std::complex<double>& r : expected) {
    Eigen::Index best = -1;
    for (Eigen::Index i = 0; i < lambda.size(); ++i)
      if (!used[static_cast<std::size_t>(i)] &&
          (best < 0 || std::abs(lambda(i) - r) < std::abs(lambda(best) - r)))
        best = i;
    ASSERT_GE(best, 0);
    used[static_cast<std::size_t>(best)] = true;
    EXPECT_LT(std::abs(lambda(best) - r), tol) << "root " << r << ", nearest " << lambda(best);
  }
}

// --- linear analysis of any plant ----------------------------------------------------------------

// The central differences of the generic linearization equal the vehicle's automatic Jacobian
// (open_loop_state_space(const Vehicle&)) at a moving state with inputs applied.
TEST(SpatialPlants, DifferencesEqualTheAutomaticJacobian) {
  const sp::AvumCase c = avum();
  const Eigen::VectorXd x0 = moving_state(c.vehicle);
  sp::Inputs<double> u0;
  u0.delta_p = 0.4 * kDeg;
  u0.delta_y = -0.3 * kDeg;
  u0.M << 5.0, -3.0, 2.0;
  const slosh::StateSpace ad = sp::open_loop_state_space(c.vehicle, x0, u0);
  const std::vector<bool> keep = sp::detail::kept_coordinates(c.vehicle, x0.size() - 1);
  const slosh::StateSpace fd =
      sp::detail::plant_open_loop(c.vehicle.state_names(), keep, x0, u0,
                                  sp::detail::plant_jacobian(c.vehicle, x0, u0, 0.0, keep), 0.0);
  ASSERT_EQ(fd.A.rows(), ad.A.rows());
  EXPECT_LT(max_row_difference(fd, ad), 1e-6);
  ASSERT_EQ(fd.states.size(), ad.states.size());
  for (std::size_t i = 0; i < ad.states.size(); ++i) {
    EXPECT_EQ(fd.states[i].name, ad.states[i].name);
    EXPECT_EQ(fd.states[i].unit, ad.states[i].unit);
  }
}

// A depleting vehicle's frozen-time model: its liquid masses are not states, and with no flow
// (and so no jet damping) it is the constant-mass vehicle's model at those masses.
TEST(SpatialPlants, DepletingModelAtZeroFlowIsTheConstantMassOne) {
  const sp::DepletingVehicle dv = depleting_vehicle(0.0);
  const Eigen::VectorXd m = 0.7 * dv.full_masses();
  const sp::Vehicle v = dv.vehicle_at(m);
  const Eigen::VectorXd xv = moving_state(v);
  const Eigen::VectorXd x0 = dv.initial_state(xv, m);
  sp::Inputs<double> u0;
  u0.delta_p = 0.2 * kDeg;
  u0.M << 1.0, 0.0, -2.0;
  const slosh::StateSpace frozen = sp::open_loop_state_space(dv, x0, u0, 12.0);
  const slosh::StateSpace constant = sp::open_loop_state_space(v, xv, u0);
  ASSERT_EQ(frozen.A.rows(), constant.A.rows());
  EXPECT_LT(max_row_difference(frozen, constant), 1e-6);
  for (const slosh::Signal& s : frozen.states) EXPECT_NE(s.name, "m_F_fuel");
  EXPECT_EQ(frozen.t0, 12.0);

  // With flow the jet damping enters the rate rows only (it is a force on [v, w] linear in w).
  const sp::DepletingVehicle draining = depleting_vehicle(3.0);
  const slosh::StateSpace jet = sp::open_loop_state_space(draining, x0, u0, 12.0);
  const Eigen::MatrixXd dA = jet.A - frozen.A;
  EXPECT_GT(dA.block(0, 3, 6, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(dA.block(0, 0, dA.rows(), 3).cwiseAbs().maxCoeff(),
            1e-6 * frozen.A.cwiseAbs().maxCoeff());
}

// The closed loop of the PID on the rigid vehicle (liquids frozen, tanks on the axis), by the
// library's linear analysis through WithAttitudeIntegral: its poles are the roots of the
// tuning's (s^2 + 2 zeta omega s + omega^2)(s + p) per axis and the roll rate's -1/T_roll; the
// others (v, the roll angle) are 0. Pitch and yaw give equal margins.
TEST(SpatialPlants, PidLoopThroughItsIntegralsHasTheTuningPoles) {
  const sp::AvumCase c = avum();
  const sp::Vehicle v = frozen_avum();
  sp::PidAttitude::Tuning g;
  g.omega = 0.4;
  g.zeta = 0.6;
  g.integral_pole = 0.15;
  g.roll_time = 8.0;
  const sp::PidAttitude pid = sp::PidAttitude::tuned(v, v.rest_state(), g);
  const auto plant = pid.plant(v);
  Eigen::VectorXd x0 = plant.initial_state(v.rest_state());
  x0(sp::Spatial::kV) = 3000.0;
  const slosh::StateSpace br = sp::loop_at_actuator_state_space(plant, pid, x0);
  const slosh::StateSpace cl = sp::closed_loop_state_space(br);
  ASSERT_EQ(cl.A.rows(), 11);  // v, w, theta, z_y, z_z
  EXPECT_EQ(cl.states.back().name, "z_z");
  EXPECT_EQ(cl.states.back().unit, "rad s");
  const double w = g.omega, z = g.zeta;
  const std::complex<double> pair(-z * w, w * std::sqrt(1.0 - z * z));
  expect_roots(cl.A,
               {pair, std::conj(pair), pair, std::conj(pair), -g.integral_pole, -g.integral_pole,
                -1.0 / g.roll_time, 0.0, 0.0, 0.0, 0.0},
               1e-5);
  // The integral poles are labelled "integral" (their states' participation is 0.63).
  int integral = 0;
  for (const sp::SpatialPole& p : sp::label_poles(cl))
    if (std::abs(p.value + g.integral_pole) < 1e-5) integral += p.mode == "integral";
  EXPECT_EQ(integral, 2);

  const std::vector<sp::ChannelMargins> m = sp::channel_margins(br);
  ASSERT_EQ(m.size(), 3u);  // delta_p, delta_y, M_x
  EXPECT_TRUE(m[0].margins.classical_defined);
  EXPECT_NEAR(m[0].margins.phase_margin_deg, m[1].margins.phase_margin_deg,
              1e-6 * std::abs(m[1].margins.phase_margin_deg));
  EXPECT_NEAR(m[0].margins.disk_alpha, m[1].margins.disk_alpha, 1e-6 * m[1].margins.disk_alpha);
  // The integral costs phase: the PID's phase margin is below the PD's of the same bandwidth.
  sp::PdAttitude::Tuning pg;
  pg.omega = g.omega;
  pg.zeta = g.zeta;
  pg.roll_time = g.roll_time;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(v, v.rest_state(), pg);
  const std::vector<sp::ChannelMargins> mpd = sp::channel_margins(
      sp::loop_at_actuator_state_space(v, pd, Eigen::VectorXd(x0.head(v.state_size()))));
  EXPECT_LT(m[0].margins.phase_margin_deg, mpd[0].margins.phase_margin_deg);

  // With the slosh (the AVUM case itself): the loop broken at the pitch gimbal leaves a triple
  // pole at the origin (theta_y, w_y and z_y with that channel open), which rounding in the
  // eigenvalue solver would split into a pole with Re ~ 1e-5 (a wrong "unstable open loop");
  // taken exactly (isolated by the matrix's sparsity) the classical margins are defined, and
  // the loop is conditionally stable: a gain margin below 1 (the integral's phase lag at low
  // frequency), a positive phase margin.
  const sp::PidAttitude pid_s = sp::PidAttitude::tuned(c.vehicle, c.vehicle.rest_state(), g);
  const auto plant_s = pid_s.plant(c.vehicle);
  Eigen::VectorXd xs = plant_s.initial_state(c.vehicle.rest_state());
  xs(sp::Spatial::kV) = 3000.0;
  const std::vector<sp::ChannelMargins> ms =
      sp::channel_margins(sp::loop_at_actuator_state_space(plant_s, pid_s, xs));
  for (int ch = 0; ch < 2; ++ch) {
    const slosh::LoopMargins& lm = ms[static_cast<std::size_t>(ch)].margins;
    EXPECT_EQ(lm.open_loop_unstable_poles, 0) << ch;
    EXPECT_TRUE(lm.closed_loop_stable) << ch;
    EXPECT_TRUE(lm.classical_defined) << ch << ": " << lm.undefined_reason;
    EXPECT_LT(lm.gain_margin, 1.0) << ch;
    EXPECT_GT(lm.phase_margin_deg, 30.0) << ch;
  }
}

// --- the PID on a depleting vehicle --------------------------------------------------------------

// A misalignment of the gimbal during a draining burn: the PID tuned at the start takes the
// pointing error to zero while the fuel drains, the energy balance (with the energy the
// propellant carries away) closes, and its integrals end at the misalignment over k_i.
TEST(SpatialPlants, PidRemovesAMisalignmentWhileTheFuelDrains) {
  const sp::DepletingVehicle dv = depleting_vehicle(1.5);
  const Eigen::VectorXd m = dv.full_masses();
  const sp::Vehicle at_start = dv.vehicle_at(m);
  Eigen::VectorXd xv = at_start.rest_state(sp::quaternion_from_euler(0.0, 1.0 * kDeg, 0.5 * kDeg));
  xv(sp::Spatial::kV) = 3000.0;
  const Eigen::VectorXd x0v = dv.initial_state(xv, m);
  const sp::PidAttitude pid = sp::PidAttitude::tuned(dv, x0v, {}, 0.0);
  const auto plant = pid.plant(dv);
  EXPECT_EQ(plant.tank_count(), 1);
  const double bp = 0.1 * kDeg, by = -0.08 * kDeg;
  const auto misaligned = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    sp::Inputs<double> u = pid(t, x);
    u.delta_p += bp;
    u.delta_y += by;
    return u;
  };
  sp::SimulationOptions o = burn(120.0, 60);
  o.cvode.rtol = 1e-8;  // the library's default tolerances
  o.cvode.atol = 1e-10;
  const sp::Run r = sp::simulate(plant, misaligned, plant.initial_state(x0v), o);
  EXPECT_EQ(r.trajectory.t.back(), 120.0);
  EXPECT_EQ(r.burned_out_tank, -1);
  const Eigen::VectorXd& xf = r.trajectory.x.back();
  const Eigen::Vector3d e = sp::attitude_error(Eigen::Vector4d(xf.segment<4>(sp::Spatial::kQ)));
  EXPECT_LT(e.tail<2>().norm(), 1e-3 * kDeg);
  EXPECT_NEAR(xf(dv.mass_index(0)), m(0) - 1.5 * 120.0, 1e-6 * m(0));
  const Eigen::Index k = plant.integral_index();
  EXPECT_NEAR(xf(k), bp / pid.law().pitch.ki, 2e-2 * std::abs(bp / pid.law().pitch.ki));
  EXPECT_NEAR(xf(k + 1), by / pid.law().yaw.ki, 2e-2 * std::abs(by / pid.law().yaw.ki));
  EXPECT_LT(r.trajectory.energy_balance.max_relative_residual, 1e-5);

  // A run must end at burn-out: the depleting plant refuses stop_at_root = false, by name.
  sp::SimulationOptions no_root = burn(10.0);
  no_root.cvode.stop_at_root = false;
  slosh::test::expect_invalid([&] { sp::simulate(plant, pid, plant.initial_state(x0v), no_root); },
                              "stop_at_root");
}

// The PID on roll too (Tuning::roll_omega, roll_integral_pole > 0): the twist's integral z_x is a
// third state; the rigid roll axis has the tuning's (s^2 + 2 zeta omega s + omega^2)(s + p) in
// the linear analysis; under a constant roll torque T the PID takes the twist to 0 with
// z_x -> T / ki, where the PD on the twist (no roll integral) stays at T / kp.
TEST(SpatialPid, RollIntegralRemovesARollTorque) {
  const sp::Vehicle v = frozen_avum();
  sp::PidAttitude::Tuning g;
  g.roll_omega = 0.3;
  g.roll_zeta = 0.7;
  g.roll_integral_pole = 0.1;
  const sp::PidAttitude pid = sp::PidAttitude::tuned(v, v.rest_state(), g);
  const auto plant = pid.plant(v);
  ASSERT_EQ(plant.integral_count(), 3);
  EXPECT_EQ(plant.state_names().back(), "z_x");
  Eigen::VectorXd xv = v.rest_state();
  xv(sp::Spatial::kV) = 3000.0;
  const Eigen::VectorXd x0 = plant.initial_state(xv);
  const slosh::StateSpace cl =
      sp::closed_loop_state_space(sp::loop_at_actuator_state_space(plant, pid, x0));
  ASSERT_EQ(cl.A.rows(), 12);
  const std::complex<double> pair(-0.7 * 0.3, 0.3 * std::sqrt(1.0 - 0.49));
  expect_roots(cl.A, {pair, std::conj(pair), -0.1}, 1e-5);  // roll (pitch and yaw have them too)

  const double T = 2.0;  // [N m]
  const auto disturbed = [&](const auto& law) {
    return [&law, T](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
      sp::Inputs<double> u = law(t, x);
      u.M(0) += T;
      return u;
    };
  };
  const sp::Run r = sp::simulate(plant, disturbed(pid), x0, burn(150.0, 50));
  const Eigen::VectorXd& xf = r.trajectory.x.back();
  const double kp = pid.law().roll.kp, ki = pid.law().roll.ki;
  const double twist = sp::attitude_error(Eigen::Vector4d(xf.segment<4>(sp::Spatial::kQ)))(0);
  EXPECT_LT(std::abs(twist), 1e-4 * T / kp);
  EXPECT_NEAR(xf(plant.integral_index() + 2), T / ki, 1e-3 * T / ki);

  g.roll_integral_pole = 0.0;  // the PD on the twist
  const sp::PidAttitude pd = sp::PidAttitude::tuned(v, v.rest_state(), g);
  const auto plant_pd = pd.plant(v);
  ASSERT_EQ(plant_pd.integral_count(), 2);
  const sp::Run rp =
      sp::simulate(plant_pd, disturbed(pd), plant_pd.initial_state(xv), burn(150.0, 50));
  const double twist_pd =
      sp::attitude_error(Eigen::Vector4d(rp.trajectory.x.back().segment<4>(sp::Spatial::kQ)))(0);
  EXPECT_NEAR(twist_pd, T / pd.law().roll.kp, 1e-3 * T / pd.law().roll.kp);

  g.roll_omega = 0.0;
  g.roll_integral_pole = 0.1;
  slosh::test::expect_invalid([&] { sp::PidAttitude::tuned(v, v.rest_state(), g); },
                              "roll_integral_pole");
}

// --- the rate-limited gimbal servo ---------------------------------------------------------------

// The PD through a servo of 0.5 deg/s from a 3 deg pitch and 2 deg yaw error: the felt angles
// (the run's outputs delta_p, delta_y, and the servo's states) never move faster than the
// limit, which acts; the outputs delta_p_cmd, delta_y_cmd are the law's commands; the energy
// balance closes at the felt angles.
TEST(SpatialGimbal, RateLimitHoldsAndTheOutputsAreTheFeltAngles) {
  const sp::AvumCase c = avum();
  const sp::Vehicle& v = c.vehicle;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(v, v.rest_state(), {});
  const double rate_max = 0.5 * kDeg;
  const sp::RateLimitedGimbal<sp::Vehicle> servo(v, rate_max, 0.05);
  Eigen::VectorXd xv = v.rest_state(sp::quaternion_from_euler(0.0, 3.0 * kDeg, -2.0 * kDeg));
  xv(sp::Spatial::kV) = 3000.0;
  const sp::Run r = sp::simulate(servo, pd, servo.initial_state(xv), burn(20.0));
  const slosh::Trajectory& tr = r.trajectory;
  ASSERT_EQ(tr.output_names.size(), 7u);
  EXPECT_EQ(tr.output_names[5], "delta_p_cmd");
  EXPECT_EQ(tr.names[static_cast<std::size_t>(servo.gimbal_index())], "delta_p_gimbal");
  const Eigen::Index g = servo.gimbal_index();
  double fastest = 0.0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    EXPECT_EQ(tr.outputs[k](0), tr.x[k](g));
    EXPECT_EQ(tr.outputs[k](1), tr.x[k](g + 1));
    const sp::Inputs<double> u = pd(tr.t[k], tr.x[k]);
    EXPECT_EQ(tr.outputs[k](5), u.delta_p);
    EXPECT_EQ(tr.outputs[k](6), u.delta_y);
    if (k == 0) continue;
    for (int a = 0; a < 2; ++a) {
      const double rate = std::abs(tr.x[k](g + a) - tr.x[k - 1](g + a)) / (tr.t[k] - tr.t[k - 1]);
      EXPECT_LE(rate, rate_max * (1.0 + 1e-6)) << "t = " << tr.t[k];
      fastest = std::max(fastest, rate);
    }
  }
  EXPECT_GT(fastest, 0.99 * rate_max);  // the limit acts
  EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-6);
}

// A fast servo without limit (tau = 0.1 ms) flies the loop the direct vehicle flies: the two
// runs' attitude and rates agree to the servo's lag (omega tau ~ 1e-4 of the PD's bandwidth).
TEST(SpatialGimbal, FastServoIsTheDirectLoop) {
  const sp::AvumCase c = avum();
  const sp::Vehicle& v = c.vehicle;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(v, v.rest_state(), {});
  const sp::RateLimitedGimbal<sp::Vehicle> servo(v, std::numeric_limits<double>::infinity(), 1e-4);
  const Eigen::VectorXd xv = sp::avum_initial_state(v);
  const Eigen::VectorXd x0 = servo.initial_state(xv, pd(0.0, xv).delta_p, pd(0.0, xv).delta_y);
  const sp::Run with = sp::simulate(servo, pd, x0, burn(10.0, 20));
  const sp::Run direct = sp::simulate(v, pd, xv, burn(10.0, 20));
  const Eigen::VectorXd a = with.trajectory.x.back().head(v.state_size());
  const Eigen::VectorXd& b = direct.trajectory.x.back();
  for (Eigen::Index i = sp::Spatial::kW; i < sp::Spatial::kRigidStates; ++i)
    EXPECT_NEAR(a(i), b(i), 1e-3 * std::max(1e-3, std::abs(b(i)))) << i;
}

// The servo in the linear model: its angles are states with the poles -1/tau, its commands
// enter only there (1/tau), and the lag costs the PD phase margin in each gimbal channel. The
// closed-loop poles near -1/tau are labelled "actuator".
TEST(SpatialGimbal, ServoPolesAndItsPhaseLagInTheMargins) {
  const sp::AvumCase c = avum();
  const sp::Vehicle& v = c.vehicle;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(v, v.rest_state(), {});
  const double tau = 0.2;
  const sp::RateLimitedGimbal<sp::Vehicle> servo(v, 1.0, tau);
  Eigen::VectorXd xv = v.rest_state();
  xv(sp::Spatial::kV) = 3000.0;
  const Eigen::VectorXd x0 = servo.initial_state(xv);
  const slosh::StateSpace open = sp::open_loop_state_space(servo, x0);
  const Eigen::Index n = open.A.rows(), gi = n - 2;
  EXPECT_EQ(open.states[static_cast<std::size_t>(gi)].name, "delta_p_gimbal");
  EXPECT_NEAR(open.A(gi, gi), -1.0 / tau, 1e-6 / tau);
  EXPECT_NEAR(open.A(gi + 1, gi + 1), -1.0 / tau, 1e-6 / tau);
  EXPECT_NEAR(open.B(gi, 0), 1.0 / tau, 1e-6 / tau);
  EXPECT_NEAR(open.B(gi + 1, 1), 1.0 / tau, 1e-6 / tau);
  EXPECT_LT(open.B.topRows(gi).leftCols(2).cwiseAbs().maxCoeff(), 1e-9);  // only through the servo

  const slosh::StateSpace br = sp::loop_at_actuator_state_space(servo, pd, x0);
  int actuator = 0;
  for (const sp::SpatialPole& p : sp::label_poles(sp::closed_loop_state_space(br)))
    actuator += p.mode == "actuator";
  EXPECT_EQ(actuator, 2);
  const std::vector<sp::ChannelMargins> lag = sp::channel_margins(br);
  const std::vector<sp::ChannelMargins> none =
      sp::channel_margins(sp::loop_at_actuator_state_space(v, pd, xv));
  for (int ch = 0; ch < 2; ++ch) {
    ASSERT_EQ(lag[static_cast<std::size_t>(ch)].channel,
              none[static_cast<std::size_t>(ch)].channel);
    EXPECT_LT(lag[static_cast<std::size_t>(ch)].margins.phase_margin_deg,
              none[static_cast<std::size_t>(ch)].margins.phase_margin_deg - 1.0);
  }
}

// The wrappers compose: the PID through the servo (WithAttitudeIntegral<RateLimitedGimbal<>>)
// has the servo's angles then the integrals as states, feels the servo's angles, forwards its
// command columns, and its loop has the servo's "actuator" poles.
TEST(SpatialGimbal, PidThroughTheServoComposes) {
  const sp::AvumCase c = avum();
  const sp::Vehicle& v = c.vehicle;
  const sp::RateLimitedGimbal<sp::Vehicle> servo(v, 1.0, 0.2);
  Eigen::VectorXd xv = v.rest_state();
  xv(sp::Spatial::kV) = 3000.0;
  const Eigen::VectorXd xs = servo.initial_state(xv, 0.01, -0.02);
  const sp::PidAttitude pid = sp::PidAttitude::tuned(servo, xs, {});
  const auto plant = pid.plant(servo);
  const std::vector<std::string> names = plant.state_names();
  const std::size_t n = names.size();
  EXPECT_EQ(names[n - 4], "delta_p_gimbal");
  EXPECT_EQ(names[n - 1], "z_z");
  EXPECT_EQ(plant.command_names(), servo.command_names());
  const Eigen::VectorXd x = plant.initial_state(xs);
  const sp::Inputs<double> felt = sp::detail::plant_applied_inputs(plant, x, pid(0.0, x));
  EXPECT_EQ(felt.delta_p, 0.01);
  EXPECT_EQ(felt.delta_y, -0.02);
  int actuator = 0, integral = 0;
  for (const sp::SpatialPole& p : sp::label_poles(
           sp::closed_loop_state_space(sp::loop_at_actuator_state_space(plant, pid, x)))) {
    actuator += p.mode == "actuator";
    integral += p.mode == "integral";
  }
  EXPECT_EQ(actuator, 2);
  EXPECT_EQ(integral, 2);
}

TEST(SpatialGimbal, RefusesBadInput) {
  const sp::AvumCase c = avum();
  using G = sp::RateLimitedGimbal<sp::Vehicle>;
  slosh::test::expect_invalid([&] { G(c.vehicle, 0.0); }, "RateLimitedGimbal.rate_max");
  slosh::test::expect_invalid([&] { G(c.vehicle, 1.0, -1.0); }, "RateLimitedGimbal.tau");
  const G servo(c.vehicle, 1.0);
  slosh::test::expect_invalid([&] { servo.initial_state(c.vehicle.rest_state(), 2.0); },
                              "delta_p_gimbal");
}

// --- the spatial Lyapunov law --------------------------------------------------------------------

// In the pitch plane the spatial law is the planar corrected mass-spring law (errata C1):
// a_z = u1, alpha_y = u2, and nothing out of the plane.
TEST(SpatialLyapunov, PitchPlaneIsThePlanarLaw) {
  const slosh::MassSpringLyapunovGains g = slosh::thesis_mass_spring_gains();
  const slosh::MassSpringLyapunov planar(g, slosh::MassSpringLaw::kCorrected);
  const sp::SpatialLyapunov law(g);
  for (const double theta : {-0.3, 0.02, 0.4}) {
    Eigen::VectorXd xp(6);
    xp << 3000.0, -12.0 * theta, theta, 0.05 - theta, 0.1, -0.2;
    const slosh::TransformedInputs<double> u = planar(0.0, xp);
    const sp::AccelerationCommand<double> cmd = law(0.0, sp::spatial_state(xp));
    EXPECT_NEAR(cmd.a_z, u.u1, 1e-12 * std::abs(u.u1));
    EXPECT_NEAR(cmd.alpha(1), u.u2, 1e-12 * std::abs(u.u2));
    EXPECT_EQ(cmd.a_y, 0.0);
    EXPECT_EQ(cmd.alpha(0), 0.0);
    EXPECT_EQ(cmd.alpha(2), 0.0);
    EXPECT_NEAR(law.V(sp::spatial_state(xp)), planar.V(xp), 1e-12 * planar.V(xp));
  }
}

// Through the exact inversion on the AVUM vehicle with its slosh, from an attitude error on all
// three axes (roll 0.1 rad, pitch 3 deg, yaw -2 deg), rates on all three and a lateral speed: V
// never increases, its rate at the samples (from the vehicle's own derivative) is the guaranteed
// -p1 M1 |v_perp|^2 - M2 |w|^2, and V's loss over the run is the integral of that rate.
TEST(SpatialLyapunov, VDecreasesAlongTheClosedLoopAtTheGuaranteedRate) {
  const sp::AvumCase c = avum();
  const sp::Vehicle& v = c.vehicle;
  slosh::MassSpringLyapunovGains g;
  g.p1 = 1e-6;  // small: p1 v_x v_perp enters alpha (v_x = 3000 m/s)
  g.p2 = 0.09;
  g.p3 = 1.0;
  g.M1 = 0.05;
  g.M2 = 0.5;
  const sp::Actuated<sp::Vehicle, sp::SpatialLyapunov> policy(v, sp::SpatialLyapunov(g));
  Eigen::VectorXd x0 = sp::avum_initial_state(v);
  x0.segment<4>(sp::Spatial::kQ) = sp::quaternion_from_euler(0.1, 3.0 * kDeg, -2.0 * kDeg);
  x0.segment<3>(sp::Spatial::kV) << 3000.0, 2.0, -1.0;
  x0.segment<3>(sp::Spatial::kW) << 0.02, 0.01, -0.01;
  const sp::Run r = sp::simulate(v, policy, x0, burn(20.0, 1000));
  const slosh::Trajectory& tr = r.trajectory;
  const sp::SpatialLyapunov& law = policy.law();
  const double V0 = law.V(tr.x.front());
  double integral = 0.0;
  Eigen::VectorXd xd(v.state_size());
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const Eigen::VectorXd& x = tr.x[k];
    ASSERT_TRUE(policy.actuation(tr.t[k], x).exact.feasible);
    if (k % 100 == 0) {
      v.derivative(x, policy(tr.t[k], x), xd);
      const double expected = law.V_dot_guaranteed(x);
      EXPECT_NEAR(law.V_dot(x, xd), expected, 1e-8 * V0) << "t = " << tr.t[k];
    }
    if (k == 0) continue;
    EXPECT_LE(law.V(x), law.V(tr.x[k - 1]) + 1e-12 * V0) << "t = " << tr.t[k];
    integral += 0.5 * (tr.t[k] - tr.t[k - 1]) *
                (law.V_dot_guaranteed(x) + law.V_dot_guaranteed(tr.x[k - 1]));
  }
  const double loss = V0 - law.V(tr.x.back());
  EXPECT_GT(loss, 0.5 * V0);
  EXPECT_NEAR(-integral, loss, 1e-4 * loss);
}

}  // namespace
