// SPDX-License-Identifier: MIT
// Controlling the spatial vehicle: the exact actuator inversion and its limits, the linear
// models in attitude-error coordinates, per-channel margins, the multi-loop disk margin and the
// labelled poles. References: the planar library (invert_transformed, open_loop_state_space,
// loop_margins) for motion in the pitch plane; finite differences of the nonlinear model;
// closed-loop eigenvalues under the perturbations the disk margin bounds.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "slosh/analysis/state_space_io.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/slosh.hpp"
#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/excitation.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/lqr.hpp"
#include "slosh/spatial/planar.hpp"
#include "support/expect_invalid.hpp"

namespace sp = slosh::spatial;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Per-axis PD through the gimbal (the spatial_avum example's law) with roll-rate damping:
/// delta_p = -(kp e_y + kd w_y), delta_y = +(kp e_z + kd w_z) (a positive delta_y at the aft
/// engine turns the vehicle about -z), M_x = -kr w_x; e the attitude's rotation vector.
struct PerAxisPd {
  double kp = 0.0, kd = 0.0, kr = 0.0;
  sp::Inputs<double> operator()(double, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d e = sp::rotation_vector(x.segment<4>(sp::Spatial::kQ));
    sp::Inputs<double> u;
    u.delta_p = -(kp * e(1) + kd * x(sp::Spatial::kW + 1));
    u.delta_y = kp * e(2) + kd * x(sp::Spatial::kW + 2);
    u.M(0) = -kr * x(sp::Spatial::kW);
    return u;
  }
};

/// A vehicle with nothing symmetric: products of inertia, an off-axis pendulum tank and an
/// off-axis spring-mass tank.
sp::Vehicle mixed_vehicle() {
  sp::RigidBody b;
  b.m = 900.0;
  b.inertia << 300.0, 12.0, -8.0, 12.0, 2400.0, 20.0, -8.0, 20.0, 2300.0;
  b.centre = Eigen::Vector3d(-0.6, 0.02, -0.03);
  b.F = 2450.0;
  b.engine = Eigen::Vector3d(-1.8, 0.0, 0.0);
  sp::Tank t1;
  t1.name = "fuel";
  t1.centre = Eigen::Vector3d(0.2, 0.1, -0.05);
  t1.fixed.m0 = 150.0;
  t1.fixed.inertia = Eigen::Vector3d(0.0, 20.0, 20.0).asDiagonal();
  sp::SphericalPendulumParameters p;
  p.m = 120.0;
  p.a = 0.25;
  p.hinge = Eigen::Vector3d(0.05, 0.0, 0.0);
  p.I = 0.3;
  p.epsilon = 2.0;
  t1.elements.push_back(sp::Element::make_pendulum(p));
  sp::Tank t2;
  t2.name = "ox";
  t2.centre = Eigen::Vector3d(0.9, -0.3, 0.1);
  sp::SpringMass2DParameters s;
  s.m = 60.0;
  s.k_z = 300.0;
  s.k_y = 280.0;
  s.c_z = 8.0;
  s.c_y = 7.0;
  s.I = 0.2;
  t2.elements.push_back(sp::Element::make_spring_mass(s));
  return sp::Vehicle(b, {t1, t2});
}

Eigen::VectorXd generic_state(const sp::Vehicle& v, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x = v.rest_state(sp::quaternion_from_euler(0.3 * u(rng), 0.2 * u(rng), u(rng)));
  x.head<3>() = Eigen::Vector3d(3000.0 + 100.0 * u(rng), 20.0 * u(rng), 30.0 * u(rng));
  x.segment<3>(3) = Eigen::Vector3d(0.1 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
  for (Eigen::Index i = sp::Spatial::kRigidStates; i < x.size(); ++i) x(i) = 0.1 * u(rng);
  return x;
}

/// The body components of the reference point's inertial acceleration, v_dot + w x v.
Eigen::Vector3d acceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
  return xd.head<3>() + Eigen::Vector3d(x.segment<3>(3)).cross(Eigen::Vector3d(x.head<3>()));
}

// --- Actuation -------------------------------------------------------------------------------

TEST(SpatialActuation, InversionRealizesTheCommandExactly) {
  const sp::Vehicle v = mixed_vehicle();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = generic_state(v, rng);
    sp::AccelerationCommand<double> cmd;
    cmd.a_y = 0.2 * u(rng);
    cmd.a_z = 0.2 * u(rng);
    cmd.alpha = Eigen::Vector3d(0.05 * u(rng), 0.02 * u(rng), 0.02 * u(rng));
    const sp::Inversion<double> inv = sp::invert_acceleration(v.rigid_rows(x), x, cmd);
    ASSERT_TRUE(inv.feasible) << "trial " << trial;
    Eigen::VectorXd xd(x.size());
    v.derivative(x, inv.inputs, xd);
    const Eigen::Vector3d a = acceleration(x, xd);
    EXPECT_NEAR(a(1), cmd.a_y, 1e-11) << "trial " << trial;
    EXPECT_NEAR(a(2), cmd.a_z, 1e-11) << "trial " << trial;
    EXPECT_NEAR(xd(0), inv.vx_dot, 1e-11);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(xd(3 + i), cmd.alpha(i), 1e-12) << "alpha " << i;
    EXPECT_LT(sp::gimbal_deflection(inv.inputs.delta_p, inv.inputs.delta_y), 0.5);
  }
}

TEST(SpatialActuation, PlanarSpecialCase) {
  const auto preset = slosh::presets::avum_two_mass();
  const auto planar = slosh::make_vehicle<2>(preset.parameters);
  const sp::Vehicle v = sp::from_planar(preset.parameters, 150.0);
  for (const slosh::TransformedInputs<double> cmd :
       {slosh::TransformedInputs<double>{0.2, 0.03},
        slosh::TransformedInputs<double>{-0.4, -0.01}}) {
    const auto ref = slosh::invert_transformed(planar, preset.x0, cmd);
    const Eigen::VectorXd x = sp::spatial_state(preset.x0);
    sp::AccelerationCommand<double> c;
    c.a_z = cmd.u1;
    c.alpha(1) = cmd.u2;
    const sp::Inversion<double> inv = sp::invert_acceleration(v.rigid_rows(x), x, c);
    ASSERT_TRUE(inv.feasible && ref.feasible);
    EXPECT_NEAR(inv.inputs.delta_p, ref.inputs.delta, 1e-13);
    EXPECT_NEAR(inv.inputs.delta_y, 0.0, 1e-15);
    EXPECT_NEAR(inv.inputs.M(1), ref.inputs.M, 1e-10 * (1.0 + std::abs(ref.inputs.M)));
    EXPECT_NEAR(inv.inputs.M(0), 0.0, 1e-10);
    EXPECT_NEAR(inv.inputs.M(2), 0.0, 1e-10);
    EXPECT_NEAR(inv.vx_dot, ref.vx_dot, 1e-12);
  }
}

TEST(SpatialActuation, LimitsKeepAttitudePriorityAndAreFlagged) {
  const sp::Vehicle v = mixed_vehicle();
  std::mt19937 rng(11);
  const Eigen::VectorXd x = generic_state(v, rng);
  const sp::RigidRows<double> rows = v.rigid_rows(x);
  sp::AccelerationCommand<double> cmd;
  cmd.a_y = 0.6;
  cmd.a_z = -0.5;
  cmd.alpha = Eigen::Vector3d(0.01, 0.02, -0.01);
  sp::ActuatorLimits lim;
  lim.cone_max = 2.0 * kDeg;
  const sp::Actuation<double> a = sp::actuate(rows, x, cmd, lim);
  ASSERT_TRUE(a.exact.feasible);
  ASSERT_GT(sp::gimbal_deflection(a.exact.inputs.delta_p, a.exact.inputs.delta_y), 2.0 * kDeg);
  EXPECT_TRUE(a.gimbal_limited && a.limited());
  EXPECT_NEAR(sp::gimbal_deflection(a.inputs.delta_p, a.inputs.delta_y), 2.0 * kDeg, 1e-12);
  // The azimuth of the thrust's lateral part is kept.
  const Eigen::Vector3d d0 = sp::thrust_direction(a.exact.inputs.delta_p, a.exact.inputs.delta_y);
  const Eigen::Vector3d d1 = sp::thrust_direction(a.inputs.delta_p, a.inputs.delta_y);
  EXPECT_NEAR(std::atan2(d1(2), d1(1)), std::atan2(d0(2), d0(1)), 1e-12);
  // Attitude priority: the angular acceleration is still the commanded one.
  Eigen::VectorXd xd(x.size());
  v.derivative(x, a.inputs, xd);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(xd(3 + i), cmd.alpha(i), 1e-12) << "alpha " << i;
  // Moment limits per axis.
  lim.moment_max = Eigen::Vector3d(1e9, 1.0, 1e9);
  const sp::Actuation<double> b = sp::actuate(rows, x, cmd, lim);
  ASSERT_GT(std::abs(a.inputs.M(1)), 1.0);
  EXPECT_TRUE(b.moment_limited[1]);
  EXPECT_FALSE(b.moment_limited[0] || b.moment_limited[2]);
  EXPECT_EQ(std::abs(b.inputs.M(1)), 1.0);
  // No thrust direction gives 100 m/s^2 sideways at about 2 m/s^2 of thrust.
  cmd.a_y = 100.0;
  const sp::Actuation<double> c = sp::actuate(rows, x, cmd, sp::ActuatorLimits{});
  EXPECT_FALSE(c.exact.feasible);
  EXPECT_TRUE(c.limited());
  EXPECT_LT(c.exact.discriminant, 0.0);
  // The nearest direction is the sideways one: the thrust points (almost) along +y.
  EXPECT_GT(sp::thrust_direction(c.inputs.delta_p, c.inputs.delta_y)(1), 0.9);
  // The policy adapter is the same actuation.
  const auto law = [&](double, const auto&) { return cmd; };
  const sp::Actuated<sp::Vehicle, decltype(law)> act(v, law, lim);
  const sp::Inputs<double> via = act(0.0, x);
  const sp::Actuation<double> direct = sp::actuate(rows, x, cmd, lim);
  EXPECT_EQ(via.delta_p, direct.inputs.delta_p);
  EXPECT_EQ(via.M(1), direct.inputs.M(1));
  using slosh::test::expect_invalid;
  sp::ActuatorLimits bad;
  bad.cone_max = 2.0;
  expect_invalid([&] { sp::validate(bad); }, {"spatial::ActuatorLimits.cone_max", "2", "pi/2"});
  bad = {};
  bad.moment_max(2) = 0.0;
  expect_invalid([&] { sp::validate(bad); }, {"moment_max[2]", "> 0"});
}

// --- Linear models ---------------------------------------------------------------------------

TEST(SpatialLinear, PlanarSpecialCase) {
  const auto preset = slosh::presets::avum_two_mass();
  const auto planar = slosh::make_vehicle<2>(preset.parameters);
  const sp::Vehicle v = sp::from_planar(preset.parameters, 150.0);
  Eigen::VectorXd xp = preset.x0;
  xp(3) = 0.01;  // a pitch rate too
  const slosh::Inputs<double> u0{0.01, 50.0};
  const slosh::StateSpace ref = slosh::open_loop_state_space(planar, xp, u0);
  const slosh::StateSpace ss =
      sp::open_loop_state_space(v, sp::spatial_state(xp), sp::spatial_inputs(u0));
  ASSERT_EQ(ss.A.rows(), 9 + 8);
  // planar [v_x, v_z, theta, theta_dot, s_1, s_2, s_1_dot, s_2_dot] -> spatial z indices
  const std::vector<Eigen::Index> map = {0, 2, 7, 4, 9, 11, 13, 15};
  const double scale = ref.A.cwiseAbs().maxCoeff();
  for (std::size_t i = 0; i < map.size(); ++i) {
    for (std::size_t j = 0; j < map.size(); ++j)
      EXPECT_NEAR(ss.A(map[i], map[j]),
                  ref.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), 1e-11 * scale)
          << ss.states[static_cast<std::size_t>(map[i])].name << " / "
          << ss.states[static_cast<std::size_t>(map[j])].name;
    EXPECT_NEAR(ss.B(map[i], 0), ref.B(static_cast<Eigen::Index>(i), 0),
                1e-11 * ref.B.col(0).cwiseAbs().maxCoeff());
    EXPECT_NEAR(ss.B(map[i], 3), ref.B(static_cast<Eigen::Index>(i), 1),
                1e-11 * ref.B.col(1).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(ss.states[7].name, "theta_y");
  EXPECT_EQ(ss.states[9].name, "s_z_1");
  EXPECT_EQ(ss.states[9].unit, "m");
  EXPECT_EQ(ss.inputs[3].name, "M_y");
  const std::string json = slosh::to_json(ss);
  EXPECT_NE(json.find("\"u0\": {\"delta_p\": 0.01, \"delta_y\": 0, \"M_x\": 0, \"M_y\": 50"),
            std::string::npos)
      << json.substr(0, 300);
}

// d theta / dt of the rotating reference (docs/theory-spatial.md section 10), evaluated from
// its definition: q = q_r(t) (x) dq, q_r rotating at w0, theta = 2 log dq, by a central
// difference in time of the rotation vector.
Eigen::Vector3d theta_rate(const sp::Vehicle& v, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& z, const sp::Inputs<double>& u) {
  const Eigen::VectorXd x = sp::state_of_attitude_error(x0, z);
  Eigen::VectorXd xd(x.size());
  v.derivative(x, u, xd);
  const Eigen::Vector4d q0 = x0.segment<4>(6).normalized();
  const Eigen::Vector4d q0inv(q0(0), -q0(1), -q0(2), -q0(3));
  const Eigen::Vector3d w0 = x0.segment<3>(3);
  const double tau = 1e-5;
  auto theta_at = [&](double t) {
    const Eigen::Vector4d q =
        (Eigen::Vector4d(x.segment<4>(6)) + t * Eigen::Vector4d(xd.segment<4>(6)));
    const Eigen::Vector4d back = sp::axis_angle_quaternion(w0, -w0.norm() * t);
    return sp::rotation_vector(sp::quaternion_product(back, sp::quaternion_product(q0inv, q)));
  };
  return (theta_at(tau) - theta_at(-tau)) / (2.0 * tau);
}

TEST(SpatialLinear, JacobianEqualsFiniteDifferences) {
  const sp::Vehicle v = mixed_vehicle();
  std::mt19937 rng(3);
  const Eigen::VectorXd x0 = generic_state(v, rng);
  sp::Inputs<double> u0;
  u0.delta_p = 0.01;
  u0.delta_y = -0.02;
  u0.M = Eigen::Vector3d(1.0, -2.0, 3.0);
  const slosh::StateSpace ss = sp::open_loop_state_space(v, x0, u0);
  const Eigen::VectorXd z0 = sp::attitude_error_of_state(x0);
  const Eigen::Index nz = z0.size();
  ASSERT_EQ(ss.A.rows(), nz);
  auto rates = [&](const Eigen::VectorXd& z, const sp::Inputs<double>& u) {
    const Eigen::VectorXd x = sp::state_of_attitude_error(x0, z);
    Eigen::VectorXd xd(x.size()), out(nz);
    v.derivative(x, u, xd);
    out.head<6>() = xd.head<6>();
    out.segment<3>(6) = theta_rate(v, x0, z, u);
    out.tail(nz - 9) = xd.tail(x.size() - 10);
    return out;
  };
  for (Eigen::Index j = 0; j < nz; ++j) {
    const double h = j >= 6 && j < 9 ? 1e-4 : 1e-5 * std::max(1.0, std::abs(z0(j)));
    Eigen::VectorXd zp = z0, zm = z0;
    zp(j) += h;
    zm(j) -= h;
    const Eigen::VectorXd col = (rates(zp, u0) - rates(zm, u0)) / (2.0 * h);
    for (Eigen::Index i = 0; i < nz; ++i)
      EXPECT_NEAR(ss.A(i, j), col(i), 2e-5 * (1.0 + std::abs(col(i))))
          << ss.states[static_cast<std::size_t>(i)].name << " / "
          << ss.states[static_cast<std::size_t>(j)].name;
  }
  for (int c = 0; c < sp::kChannels; ++c) {
    const double h = c < 2 ? 1e-6 : 1e-3;
    sp::Inputs<double> up = u0, um = u0;
    double* pp = c == 0 ? &up.delta_p : c == 1 ? &up.delta_y : &up.M(c - 2);
    double* pm = c == 0 ? &um.delta_p : c == 1 ? &um.delta_y : &um.M(c - 2);
    *pp += h;
    *pm -= h;
    const Eigen::VectorXd col = (rates(z0, up) - rates(z0, um)) / (2.0 * h);
    for (Eigen::Index i = 0; i < nz; ++i)
      EXPECT_NEAR(ss.B(i, c), col(i), 1e-6 * (1.0 + std::abs(col(i))))
          << ss.states[static_cast<std::size_t>(i)].name << " / "
          << ss.inputs[static_cast<std::size_t>(c)].name;
  }
}

// --- Margins ---------------------------------------------------------------------------------

struct AxisymmetricCase {
  slosh::presets::Preset<slosh::MassSpringParameters> preset = slosh::presets::avum_two_mass();
  decltype(slosh::make_vehicle<2>(preset.parameters)) planar =
      slosh::make_vehicle<2>(preset.parameters);
  sp::Vehicle spatial = sp::from_planar(preset.parameters, 150.0);
  Eigen::VectorXd xp = [] {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
    x(0) = 3000.0;
    return x;
  }();
  slosh::PdAttitude pd = slosh::PdAttitude::tuned(planar, xp, 0.3, 0.7);
  PerAxisPd policy{pd.kp(), pd.kd(), 200.0};
};

void expect_same_margins(const slosh::LoopMargins& a, const slosh::LoopMargins& b,
                         const std::string& what) {
  ASSERT_EQ(a.closed_loop_stable, b.closed_loop_stable) << what;
  ASSERT_EQ(a.gain_crossovers.size(), b.gain_crossovers.size()) << what;
  ASSERT_EQ(a.phase_crossovers.size(), b.phase_crossovers.size()) << what;
  const auto rel = [](double x, double y) {
    return x == y || std::abs(x - y) <= 1e-6 * std::abs(y);
  };
  EXPECT_TRUE(rel(a.gain_margin, b.gain_margin))
      << what << ": " << a.gain_margin << " vs " << b.gain_margin;
  EXPECT_TRUE(rel(a.phase_margin_deg, b.phase_margin_deg))
      << what << ": " << a.phase_margin_deg << " vs " << b.phase_margin_deg;
  EXPECT_TRUE(rel(a.delay_margin, b.delay_margin)) << what;
  EXPECT_TRUE(rel(a.disk_alpha, b.disk_alpha))
      << what << ": " << a.disk_alpha << " vs " << b.disk_alpha;
}

TEST(SpatialMargins, PitchAndYawChannelsEqualThePlanarLoopWithoutRollRate) {
  const AxisymmetricCase c;
  const slosh::LoopMargins ref = slosh::loop_margins(slosh::loop_transfer(
      slosh::loop_at_actuator_state_space(c.planar, c.pd, c.xp), slosh::InputChannel::kDelta));
  ASSERT_TRUE(ref.closed_loop_stable);
  ASSERT_GE(ref.gain_crossovers.size(), 1u);
  const slosh::StateSpace br =
      sp::loop_at_actuator_state_space(c.spatial, c.policy, sp::spatial_state(c.xp));
  const std::vector<sp::ChannelMargins> ch = sp::channel_margins(br);
  ASSERT_EQ(ch.size(), 3u);
  EXPECT_EQ(ch[0].channel, sp::Channel::kPitchGimbal);
  EXPECT_EQ(ch[1].channel, sp::Channel::kYawGimbal);
  EXPECT_EQ(ch[2].channel, sp::Channel::kRollMoment);
  expect_same_margins(ch[0].margins, ref, "pitch gimbal");
  expect_same_margins(ch[1].margins, ref, "yaw gimbal");
  // Roll: L = kr / (I_xx s), a gain crossover at kr / I_xx with 90 deg of phase margin.
  ASSERT_EQ(ch[2].margins.gain_crossovers.size(), 1u);
  EXPECT_NEAR(ch[2].margins.phase_margin_deg, 90.0, 1e-6);
  EXPECT_NEAR(ch[2].margins.phase_margin_omega, 200.0 / 150.0, 1e-6);
  // Decoupled loops: the multi-loop disk margin is the smallest single-loop one.
  const sp::DiskMarginMimo mimo = sp::disk_margin_mimo(br);
  ASSERT_TRUE(mimo.defined) << mimo.undefined_reason;
  EXPECT_EQ(mimo.channels.size(), 3u);
  const double smallest =
      std::min({ch[0].margins.disk_alpha, ch[1].margins.disk_alpha, ch[2].margins.disk_alpha});
  EXPECT_NEAR(mimo.alpha_lower, smallest, 1e-6 * smallest);
  EXPECT_NEAR(mimo.alpha_upper, smallest, 1e-6 * smallest);
}

TEST(SpatialMargins, RollRateCouplesPitchAndYaw) {
  const AxisymmetricCase c;
  Eigen::VectorXd x0 = sp::spatial_state(c.xp);
  const slosh::StateSpace br0 = sp::loop_at_actuator_state_space(c.spatial, c.policy, x0);
  x0(sp::Spatial::kW) = 0.5;  // [rad/s]
  const slosh::StateSpace br = sp::loop_at_actuator_state_space(c.spatial, c.policy, x0);
  const std::vector<sp::ChannelMargins> ch0 = sp::channel_margins(br0),
                                        ch = sp::channel_margins(br);
  // The vehicle is axisymmetric: pitch and yaw still see the same loop (a quarter turn about x
  // maps one onto the other), but a different one than without the roll rate.
  expect_same_margins(ch[1].margins, ch[0].margins, "yaw against pitch with roll rate");
  EXPECT_GT(std::abs(ch[0].margins.disk_alpha - ch0[0].margins.disk_alpha),
            1e-3 * ch0[0].margins.disk_alpha)
      << ch[0].margins.disk_alpha << " vs " << ch0[0].margins.disk_alpha;
  // The multi-loop disk margin falls below every single-loop one: perturbing pitch and yaw
  // together is worse than either alone.
  const sp::DiskMarginMimo mimo =
      sp::disk_margin_mimo(br, {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal});
  ASSERT_TRUE(mimo.defined) << mimo.undefined_reason;
  EXPECT_LT(mimo.alpha_upper, (1.0 - 1e-3) * ch[0].margins.disk_alpha)
      << mimo.alpha_upper << " vs " << ch[0].margins.disk_alpha;
  EXPECT_LE(mimo.alpha_lower, mimo.alpha_upper * (1.0 + 1e-9));
  // The slosh pairs split: equal frequencies without the roll rate, distinct with it.
  auto slosh_frequencies = [](const slosh::StateSpace& cl, const std::string& mode) {
    std::vector<double> f;
    for (const sp::SpatialPole& p : sp::label_poles(cl))
      if (p.mode.starts_with(mode) && p.value.imag() > 0.0) f.push_back(p.frequency);
    return f;
  };
  const std::vector<double> f0 = slosh_frequencies(sp::closed_loop_state_space(br0), "slosh 1");
  const std::vector<double> f1 = slosh_frequencies(sp::closed_loop_state_space(br), "slosh 1");
  ASSERT_EQ(f0.size(), 2u);
  ASSERT_EQ(f1.size(), 2u);
  EXPECT_NEAR(f0[0], f0[1], 1e-8 * f0[0]);
  EXPECT_GT(std::abs(f1[1] - f1[0]), 0.05) << f1[0] << " " << f1[1];
}

/// The closed loop with the complex perturbations f_i = (1 + d_i / 2) / (1 - d_i / 2) at the
/// broken inputs, A + B_b F K_b (the other channels closed as they are), as the real matrix
/// [Re, -Im; Im, Re]: its eigenvalues are the complex loop's and their conjugates (the same real
/// parts), from the real eigensolver this file already compiles.
Eigen::VectorXcd perturbed_poles(const slosh::StateSpace& br, const std::vector<sp::Channel>& ch,
                                 const std::vector<std::complex<double>>& delta) {
  Eigen::MatrixXcd A = br.A.cast<std::complex<double>>();
  for (int c = 0; c < sp::kChannels; ++c) {
    std::complex<double> f = 1.0;
    for (std::size_t i = 0; i < ch.size(); ++i)
      if (static_cast<int>(ch[i]) == c) f = (1.0 + delta[i] / 2.0) / (1.0 - delta[i] / 2.0);
    A += f * (br.B.col(c) * br.C.row(c)).cast<std::complex<double>>();
  }
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd E(2 * n, 2 * n);
  E << A.real(), -A.imag(), A.imag(), A.real();
  return E.eigenvalues();
}

TEST(SpatialMargins, MultiLoopDiskMarginBoundsTheDestabilizingPerturbations) {
  const AxisymmetricCase c;
  Eigen::VectorXd x0 = sp::spatial_state(c.xp);
  x0(sp::Spatial::kW) = 0.5;
  const slosh::StateSpace br = sp::loop_at_actuator_state_space(c.spatial, c.policy, x0);
  const std::vector<sp::Channel> ch = {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal,
                                       sp::Channel::kRollMoment};
  const sp::DiskMarginMimo m = sp::disk_margin_mimo(br, ch);
  ASSERT_TRUE(m.defined);
  ASSERT_EQ(m.worst_delta.size(), 3u);
  EXPECT_LE(m.alpha_lower, m.alpha_upper * (1.0 + 1e-9));
  EXPECT_GT(m.alpha_lower, 0.9 * m.alpha_upper) << "bounds far apart";
  EXPECT_GT(m.gain_high, 1.0);
  EXPECT_LT(m.gain_low, 1.0);
  // Inside the guaranteed disk every perturbation keeps the loop stable.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<std::complex<double>> d;
    for (int i = 0; i < 3; ++i)
      d.push_back(std::polar(0.98 * m.alpha_lower * (trial % 2 ? 1.0 : std::sqrt(u(rng))),
                             2.0 * std::numbers::pi * u(rng)));
    const Eigen::VectorXcd poles = perturbed_poles(br, ch, d);
    double worst = -1e300;
    for (Eigen::Index k = 0; k < poles.size(); ++k) worst = std::max(worst, poles(k).real());
    EXPECT_LT(worst, 1e-7) << "trial " << trial;
  }
  // The lower bound's perturbation puts a closed-loop pole on the imaginary axis at omega.
  const Eigen::VectorXcd poles = perturbed_poles(br, ch, m.worst_delta);
  double nearest = 1e300;
  for (Eigen::Index k = 0; k < poles.size(); ++k)
    nearest = std::min(nearest, std::abs(poles(k) - std::complex<double>(0.0, m.worst_omega)));
  EXPECT_LT(nearest, 1e-6 * (1.0 + m.worst_omega));
  for (const auto& d : m.worst_delta) EXPECT_NEAR(std::abs(d), m.alpha_upper, 1e-9 * m.alpha_upper);
}

TEST(SpatialPoles, AreLabelledRigidAxisOrSloshModeAndPlane) {
  const AxisymmetricCase c;
  const slosh::StateSpace cl =
      sp::closed_loop_state_space(c.spatial, c.policy, sp::spatial_state(c.xp));
  const std::vector<sp::SpatialPole> poles = sp::label_poles(cl);
  ASSERT_EQ(poles.size(), static_cast<std::size_t>(cl.A.rows()));
  std::vector<std::string> modes;
  for (const auto& p : poles) modes.push_back(p.mode);
  for (const char* m : {"rigid pitch", "rigid yaw", "rigid roll", "slosh 1 (pitch)",
                        "slosh 1 (yaw)", "slosh 2 (pitch)", "slosh 2 (yaw)"})
    EXPECT_NE(std::find(modes.begin(), modes.end(), m), modes.end()) << m;
  // The planar closed loop's slosh poles are the pitch-plane ones.
  const std::vector<slosh::LabelledPole> ref =
      slosh::label_poles(slosh::closed_loop_state_space(c.planar, c.pd, c.xp));
  for (const auto& r : ref) {
    if (!r.mode.starts_with("slosh") || r.value.imag() <= 0.0) continue;
    const std::string want = r.mode + " (pitch)";
    bool found = false;
    for (const auto& p : poles)
      found = found || (p.mode == want && std::abs(p.value - r.value) < 1e-8 * std::abs(r.value));
    EXPECT_TRUE(found) << want << " at " << r.value;
  }
}

TEST(SpatialAttitude, TunedPdIsThePlanarOneInPitchAndMirroredInYaw) {
  const AxisymmetricCase c;
  const Eigen::VectorXd x = sp::spatial_state(c.xp);
  sp::PdAttitude::Tuning g;
  g.omega = 0.3;
  g.zeta = 0.7;
  g.roll_time = 10.0;
  g.gimbal_max = 5.0 * kDeg;
  const sp::PdAttitude pd = sp::PdAttitude::tuned(c.spatial, x, g);
  // planar PdAttitude::tuned reads its authority by a central difference (h = 1e-6 rad)
  EXPECT_NEAR(pd.pitch().kp, c.pd.kp(), 1e-8 * c.pd.kp());
  EXPECT_NEAR(pd.pitch().kd, c.pd.kd(), 1e-8 * c.pd.kd());
  EXPECT_NEAR(pd.yaw().kp, -pd.pitch().kp, 1e-12 * pd.pitch().kp);
  EXPECT_NEAR(pd.yaw().kd, -pd.pitch().kd, 1e-12 * pd.pitch().kd);
  // Roll: the spring-masses do not turn with the vehicle about x, so I_xx is the dry 150 kg m^2
  // and rate damping of time constant 10 s needs kd = 150 / 10.
  EXPECT_EQ(pd.roll().kp, 0.0);
  EXPECT_NEAR(pd.roll().kd, 15.0, 1e-9);
  // The law: the test's PerAxisPd with these gains inside the limits, the cone beyond them.
  const PerAxisPd ref{pd.pitch().kp, pd.pitch().kd, pd.roll().kd};
  Eigen::VectorXd xs = x;
  // a pure pointing error (no twist): attitude_error is the rotation vector there
  xs.segment<4>(sp::Spatial::kQ) = sp::axis_angle_quaternion({0.0, 0.3, -0.2}, 0.4 * kDeg);
  xs.segment<3>(sp::Spatial::kW) = Eigen::Vector3d(0.05, 0.001, -0.002);
  const sp::Inputs<double> a = pd(0.0, xs), b = ref(0.0, xs);
  EXPECT_NEAR(a.delta_p, b.delta_p, 1e-14);
  EXPECT_NEAR(a.delta_y, b.delta_y, 1e-14);
  EXPECT_NEAR(a.M(0), b.M(0), 1e-12);
  xs.segment<3>(sp::Spatial::kW) = Eigen::Vector3d(0.0, 1.5, 1.0);  // kd w: 0.11 and 0.075 rad
  const sp::Inputs<double> big = pd(0.0, xs);
  EXPECT_NEAR(sp::gimbal_deflection(big.delta_p, big.delta_y), 5.0 * kDeg, 1e-12);
  // The attitude error is relative to the reference.
  const Eigen::Vector4d qr = sp::quaternion_from_euler(0.1, 0.2, 0.3);
  EXPECT_LT(sp::attitude_error(qr, qr).norm(), 1e-15);
  // Swing then twist: a pointing error s = 0.1 rad about (0, 0.6, 0.8) followed by a roll of
  // 1 rad about the body axis. e_x is the roll; (e_y, e_z) keeps the pointing error's size and
  // is its axis in body axes (turned back by the roll).
  const Eigen::Vector3d axis(0.0, 0.6, 0.8);
  const Eigen::Vector4d q = sp::quaternion_product(sp::axis_angle_quaternion(axis, 0.1),
                                                   sp::axis_angle_quaternion({1, 0, 0}, 1.0));
  const Eigen::Vector3d e = sp::attitude_error(q);
  EXPECT_NEAR(e(0), 1.0, 1e-14);
  EXPECT_NEAR(e.tail<2>().norm(), 0.1, 1e-14);
  const Eigen::Vector3d body = Eigen::AngleAxisd(-1.0, Eigen::Vector3d::UnitX()) * (0.1 * axis);
  EXPECT_NEAR(e(1), body(1), 1e-14);
  EXPECT_NEAR(e(2), body(2), 1e-14);
  // A pitch-up by theta about +y is e_y = theta.
  EXPECT_NEAR(sp::attitude_error(sp::axis_angle_quaternion({0, 1, 0}, 0.2))(1), 0.2, 1e-15);
  using slosh::test::expect_invalid;
  g.omega = -1.0;
  expect_invalid([&] { sp::PdAttitude::tuned(c.spatial, x, g); }, {"Tuning.omega", "-1"});
  expect_invalid([&] { sp::PdAttitude({}, {}, {}, 2.0); }, {"spatial::PdAttitude.gimbal_max", "2"});
}

// --- LQR ---------------------------------------------------------------------------------------

TEST(SpatialLqr, PitchBlockIsThePlanarDesignAndThePolicyFliesIt) {
  const AxisymmetricCase c;
  const Eigen::VectorXd x = sp::spatial_state(c.xp);
  // z: v (0-2), w (3-5), theta (6-8), s_z_1, s_y_1, s_z_2, s_y_2 (9-12), their rates (13-16).
  const std::vector<Eigen::Index> states = {3, 4, 5, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  const std::vector<sp::Channel> inputs = {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal,
                                           sp::Channel::kRollMoment};
  Eigen::VectorXd qd(13);
  qd << 1.0, 10.0, 10.0, 100.0, 100.0, 1.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1, 0.1;
  const Eigen::MatrixXd Q = qd.asDiagonal();
  const Eigen::MatrixXd R = Eigen::Vector3d(1e3, 1e3, 1e-4).asDiagonal();
  const sp::LqrDesign d = sp::design_lqr(c.spatial, x, {}, states, inputs, Q, R);
  // The planar design over the pitch-plane states with the same weights.
  const std::vector<Eigen::Index> ps = {2, 3, 4, 5, 6, 7};  // theta, theta_dot, s_1, s_2, rates
  Eigen::VectorXd pq(6);
  pq << 100.0, 10.0, 1.0, 1.0, 0.1, 0.1;
  const slosh::InputChannel pin[] = {slosh::InputChannel::kDelta};
  const slosh::LqrDesign ref =
      slosh::design_lqr(c.planar, c.xp, slosh::Inputs<double>{}, ps, pin,
                        Eigen::MatrixXd(pq.asDiagonal()), Eigen::MatrixXd::Constant(1, 1, 1e3));
  // spatial design columns of the planar states: theta_y 3, w_y 1, s_z_1 5, s_z_2 7, rates 9, 11
  const std::vector<Eigen::Index> cols = {3, 1, 5, 7, 9, 11};
  for (std::size_t j = 0; j < cols.size(); ++j)
    EXPECT_NEAR(d.lqr.K(0, cols[j]), ref.lqr.K(0, static_cast<Eigen::Index>(j)),
                1e-8 * ref.lqr.K.cwiseAbs().maxCoeff())
        << "column " << j;
  // The policy's closed loop has the design's poles (the states left out add poles at 0 and do
  // not feed back into the designed ones without roll rate).
  const sp::LqrPolicy policy(d);
  const slosh::StateSpace cl = sp::closed_loop_state_space(c.spatial, policy, x);
  const Eigen::VectorXcd all = cl.A.eigenvalues();
  for (Eigen::Index k = 0; k < d.lqr.closed_loop_poles.size(); ++k) {
    double nearest = 1e300;
    for (Eigen::Index i = 0; i < all.size(); ++i)
      nearest = std::min(nearest, std::abs(all(i) - d.lqr.closed_loop_poles(k)));
    EXPECT_LT(nearest, 1e-6 * (1.0 + std::abs(d.lqr.closed_loop_poles(k))))
        << "pole " << d.lqr.closed_loop_poles(k);
  }
  // Scheduled: halfway between two designs the gain is the mean (inside the limits).
  const sp::LqrDesign d2 = sp::design_lqr(c.spatial, x, {}, states, inputs, 4.0 * Q, R);
  const sp::LqrPolicy sched({d, d2}, {0.0, 100.0});
  Eigen::VectorXd xs = x;
  xs.segment<4>(sp::Spatial::kQ) = sp::axis_angle_quaternion({0.0, 1.0, 0.3}, 0.2 * kDeg);
  xs(sp::Spatial::kW + 1) = 0.001;
  const sp::Inputs<double> a = sp::LqrPolicy(d)(0.0, xs), b = sp::LqrPolicy(d2)(0.0, xs);
  const sp::Inputs<double> m = sched(50.0, xs);
  EXPECT_NEAR(m.delta_p, 0.5 * (a.delta_p + b.delta_p), 1e-15);
  EXPECT_NEAR(m.delta_y, 0.5 * (a.delta_y + b.delta_y), 1e-15);
  EXPECT_EQ(sched(-5.0, xs).delta_p, a.delta_p);
  EXPECT_EQ(sched(500.0, xs).delta_p, b.delta_p);
  using slosh::test::expect_invalid;
  expect_invalid(
      [&] {
        sp::design_lqr(c.spatial, x, {}, {3, 3}, inputs, Q, R);
      },
      {"states[1]", "repeat"});
  expect_invalid([&] { sp::LqrPolicy({d, d2}, {1.0, 1.0}); }, {"times[1]", "increasing"});
}

// The loops of a spatial LQR with Bryson weights (spatial_avum's) hold weakly coupled states:
// balancing A alone scaled one by 2^40, left B tiny and C huge there, and the Hessenberg
// frequency response lost 0.5 % of |L| near the gain crossover (Octave and a dense solve
// agreed with each other). Balancing [A B; C 0] keeps it at rounding level.
TEST(SpatialLinear, FrequencyResponseOfABadlyScaledLoop) {
  const AxisymmetricCase c;
  const Eigen::VectorXd x = sp::spatial_state(c.xp);
  std::vector<Eigen::Index> states = {3, 4, 5, 7, 8};
  std::vector<double> scale = {2.0 * kDeg, 2.0 * kDeg, 2.0 * kDeg, 1.0 * kDeg, 1.0 * kDeg};
  for (Eigen::Index k = 0; k < 4; ++k) states.push_back(9 + k), scale.push_back(0.05);
  for (Eigen::Index k = 0; k < 4; ++k) states.push_back(13 + k), scale.push_back(1e3);
  Eigen::VectorXd qd(static_cast<Eigen::Index>(states.size()));
  for (std::size_t i = 0; i < states.size(); ++i)
    qd(static_cast<Eigen::Index>(i)) = 1.0 / (scale[i] * scale[i]);
  const Eigen::MatrixXd R =
      Eigen::Vector3d(1.0 / (kDeg * kDeg), 1.0 / (kDeg * kDeg), 1.0 / 400.0).asDiagonal();
  const sp::LqrDesign d =
      sp::design_lqr(c.spatial, x, {}, states,
                     {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal, sp::Channel::kRollMoment},
                     Eigen::MatrixXd(qd.asDiagonal()), R);
  const slosh::StateSpace br = sp::loop_at_actuator_state_space(c.spatial, sp::LqrPolicy(d), x);
  const std::vector<double> grid = slosh::log_frequency_grid(1e-2, 1e2, 161);
  double worst = 0.0;
  for (const sp::Channel ch :
       {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal, sp::Channel::kRollMoment}) {
    const slosh::StateSpace L = sp::loop_transfer(br, ch);
    const std::vector<Eigen::MatrixXcd> g = slosh::frequency_response(L, grid);
    for (std::size_t k = 0; k < grid.size(); ++k) {
      Eigen::MatrixXcd M = -L.A.cast<std::complex<double>>();
      M.diagonal().array() += std::complex<double>(0.0, grid[k]);
      const std::complex<double> ref =
          (L.C.cast<std::complex<double>>() *
           M.partialPivLu().solve(L.B.cast<std::complex<double>>()))(0, 0);
      worst = std::max(worst, std::abs(g[k](0, 0) - ref) / std::abs(ref));
    }
  }
  EXPECT_LT(worst, 1e-9);
}

// --- A tank under prescribed motion -----------------------------------------------------------

// The spherical pendulum with a point bob (I = 0) in the tank's frame, which accelerates by
// (g, y'', z''): Lagrange's equations of L = m a^2 (cos^2 phi psi'^2 + phi'^2) / 2 - V,
// V = m (g r_x + y'' r_y + z'' r_z), r = a (-cos psi cos phi, sin phi, sin psi cos phi), with
// the dissipation eps (cos^2 phi psi'^2 + phi'^2) / 2, derived by hand (independent of the
// element code):
//   m a^2 (cos^2 phi psi'' - 2 sin phi cos phi phi' psi') = -m a cos phi (g sin psi + z'' cos psi)
//                                                          - eps cos^2 phi psi'
//   m a^2 (phi'' + sin phi cos phi psi'^2) = -m a (g cos psi sin phi + y'' cos phi
//                                                  - z'' sin psi sin phi) - eps phi'
TEST(ExcitedTank, PendulumEqualsLagrangesEquationsInTheAcceleratingFrame) {
  sp::SphericalPendulumParameters p;
  p.m = 80.0;
  p.a = 0.3;
  p.epsilon = 4.0;
  p.hinge = Eigen::Vector3d(0.1, 0.0, 0.0);
  sp::Tank t;
  t.elements.push_back(sp::Element::make_pendulum(p));
  const double g = 1.7, Y = 0.01, Z = 0.004, W = 2.0;
  const sp::ExcitedTank tank(t, g, slosh::excitation::Excitation::sinusoid(Y, W),
                             slosh::excitation::Excitation::sinusoid(Z, 1.3 * W, 0.4));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::Vector4d x(0.8 * u(rng), 0.8 * u(rng), u(rng), u(rng));
    const double t0 = 3.0 * (1.0 + u(rng));
    Eigen::VectorXd xd(4);
    tank.derivative(t0, x, xd);
    const double yy = -Y * W * W * std::sin(W * t0),
                 zz = -Z * 1.69 * W * W * std::sin(1.3 * W * t0 + 0.4);
    const double ps = x(0), ph = x(1), psd = x(2), phd = x(3), a = p.a, m = p.m;
    const double cph = std::cos(ph), sph = std::sin(ph);
    const double psdd = (-m * a * cph * (g * std::sin(ps) + zz * std::cos(ps)) -
                         p.epsilon * cph * cph * psd + m * a * a * 2.0 * sph * cph * phd * psd) /
                        (m * a * a * cph * cph);
    const double phdd =
        (-m * a * (g * std::cos(ps) * sph + yy * cph - zz * std::sin(ps) * sph) - p.epsilon * phd) /
            (m * a * a) -
        sph * cph * psd * psd;
    EXPECT_NEAR(xd(0), psd, 1e-15);
    EXPECT_NEAR(xd(2), psdd, 1e-12 * (1.0 + std::abs(psdd))) << "trial " << trial;
    EXPECT_NEAR(xd(3), phdd, 1e-12 * (1.0 + std::abs(phdd))) << "trial " << trial;
  }
}

TEST(ExcitedTank, PowerIsTheRateOfEnergy) {
  sp::SphericalPendulumParameters p;
  p.m = 50.0;
  p.a = 0.25;
  p.I = 0.4;
  p.epsilon = 2.0;
  sp::SpringMass2DParameters s;
  s.m = 20.0;
  s.k_z = 90.0;
  s.k_y = 70.0;
  s.c_z = 3.0;
  s.c_y = 2.0;
  s.rest = Eigen::Vector3d(0.2, 0.0, 0.0);
  sp::Tank t;
  t.elements = {sp::Element::make_pendulum(p), sp::Element::make_spring_mass(s)};
  const sp::ExcitedTank tank(t, 2.0, slosh::excitation::Excitation::sinusoid(0.02, 1.7),
                             slosh::excitation::Excitation::sinusoid(0.01, 2.3));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd x(8);
    for (int i = 0; i < 8; ++i) x(i) = 0.5 * u(rng);
    const double t0 = 2.0 + u(rng);
    Eigen::VectorXd f(8);
    tank.derivative(t0, x, f);
    const double h = 1e-6;
    const double dE = (tank.energy(x + h * f) - tank.energy(x - h * f)) / (2.0 * h);
    const double P = tank.power(t0, x);
    EXPECT_NEAR(dE, P, 1e-7 * (1.0 + std::abs(P))) << "trial " << trial;
  }
  using slosh::test::expect_invalid;
  expect_invalid([&] { sp::ExcitedTank(t, 0.0, {}); }, {"axial_acceleration", "> 0"});
  expect_invalid([&] { sp::ExcitedTank(sp::Tank{}, 1.0, {}); }, {"elements.size()", ">= 1"});
}

TEST(SpatialLinear, BadInputIsRefusedByName) {
  using slosh::test::expect_invalid;
  const AxisymmetricCase c;
  const slosh::StateSpace planar = slosh::loop_at_actuator_state_space(c.planar, c.pd, c.xp);
  expect_invalid([&] { sp::loop_transfer(planar, sp::Channel::kPitchGimbal); },
                 {"spatial::loop_transfer", "2 inputs"});
  const slosh::StateSpace br =
      sp::loop_at_actuator_state_space(c.spatial, c.policy, sp::spatial_state(c.xp));
  expect_invalid(
      [&] {
        sp::disk_margin_mimo(br, {sp::Channel::kPitchGimbal, sp::Channel::kPitchGimbal});
      },
      {"channels[1]", "repeat"});
  expect_invalid([&] { sp::loop_transfer(br, static_cast<sp::Channel>(7)); }, {"channel", "7"});
  expect_invalid([&] { sp::state_of_attitude_error(sp::spatial_state(c.xp), Eigen::VectorXd(3)); },
                 {"z.size()", "3"});
  Eigen::VectorXd x = sp::spatial_state(c.xp);
  x(0) = std::nan("");
  expect_invalid([&] { sp::open_loop_state_space(c.spatial, x); }, {"x0[0]", "finite"});
}

}  // namespace
