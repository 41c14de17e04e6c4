// SPDX-License-Identifier: MIT
// Exact actuator inversion (u1, u2) -> (delta, M): round trip through the plant, agreement with
// the printed (3.30)-(3.31) and (4.24)-(4.25) where those hold, limits and their errors.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "slosh/excitation/tank.hpp"
#include "slosh/sample_models.hpp"
#include "slosh/slosh.hpp"
#include "support/eigen_assertions.hpp"

namespace slosh {
namespace {

template <class V>
void expect_round_trip(const V& v, double eta_scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int feasible = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, eta_scale);
    x(0) = 3000.0 * (1.0 + u(rng));
    const TransformedInputs<double> cmd{0.3 * u(rng), 0.05 * u(rng)};
    const auto inv = invert_transformed(v, x, cmd);
    if (!inv.feasible) continue;
    ++feasible;
    const Eigen::VectorXd xd = v.derivative(x, inv.inputs);
    EXPECT_NEAR(xd(1) - x(3) * x(0), cmd.u1, 1e-9) << "a_z, trial " << trial;
    EXPECT_NEAR(xd(3), cmd.u2, 1e-11) << "theta_ddot, trial " << trial;
    EXPECT_NEAR(xd(0), inv.vx_dot, 1e-9);
    EXPECT_LT(std::abs(inv.inputs.delta), std::numbers::pi / 2);
  }
  EXPECT_GT(feasible, 10);
}

TEST(Actuation, ExactInversionRoundTripMassSpring) {
  expect_round_trip(make_vehicle<4>(samples::four_mass(true, 2450.0)), 0.3, 1);
}

TEST(Actuation, ExactInversionRoundTripPendulums) {
  expect_round_trip(make_vehicle<3>(samples::three_pendulums(true, 2300.0)), 0.8, 2);
}

// The printed transformation (3.26)-(3.31) is exact for any parameters and state once a_x is
// the true axial acceleration: eliminating s_ddot cancels the fuel first moment S_f (errata E4).
// So (3.30) gives the library's delta at random states of the printed Table 3.1 (S_f != 0), and
// (3.31) its M when N(s, s_dot, theta_dot) uses the actual a_x = v_x_dot + theta_dot v_z.
TEST(Actuation, AgreesWithPrinted330And331) {
  const auto p = presets::avum_two_mass().parameters;
  const auto v = make_vehicle<2>(p);
  ASSERT_GT(std::abs(v.fuel_first_moment_at_rest()), 0.3);
  const double m = p.body.m, m0 = p.fixed.m0, L0 = p.fixed.L0, h1 = p.body.h1, F = p.body.F;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x = samples::random_state(2, rng, 0.3);
    x(0) = 3000.0;
    const TransformedInputs<double> cmd{0.5 * uni(rng), 0.02 * uni(rng)};
    const auto inv = invert_transformed(v, x, cmd);
    if (!inv.feasible) continue;
    ++checked;
    double IT = p.body.I + p.fixed.I0 + m * h1 * h1 + m0 * L0 * L0, sumL2 = 0, springs = 0,
           Nterm = 0;
    const double ax = inv.vx_dot + x(3) * x(1), thd = x(3);
    for (int n = 0; n < 2; ++n) {
      const auto& q = p.modes[static_cast<std::size_t>(n)];
      const double s = x(4 + n), sd = x(6 + n);
      IT += q.m * (q.L * q.L + s * s) + q.I;
      sumL2 += q.m * q.L * q.L;
      springs += q.k * s + q.c * sd;
      Nterm += (q.m * ax + q.k * q.L) * s + q.L * q.c * sd + 2.0 * q.m * s * sd * thd -
               q.m * q.L * s * thd * thd;
    }
    const double sin_delta =
        ((m + m0) * cmd.u1 + (m * h1 - m0 * L0) * cmd.u2 - springs) / F;  // (3.30)
    const double M = (m * h1 - m0 * L0) * cmd.u1 + (IT - sumL2) * cmd.u2 + Nterm -
                     F * (h1 + p.body.h2) * sin_delta;  // (3.31)
    EXPECT_NEAR(std::sin(inv.inputs.delta), sin_delta, 1e-12) << "trial " << trial;
    EXPECT_NEAR(inv.inputs.M, M, 1e-9) << "trial " << trial;
  }
  EXPECT_GT(checked, 10);
}

// The same for the pendulum: (4.24)-(4.25) with psi = psi_dot = 0, psi_ddot from (4.26).
TEST(Actuation, AgreesWithPrinted424And425WhereTheyHold) {
  const auto p = presets::pendulum_table_4_1().parameters;
  const auto v = make_vehicle<1>(p);
  const double m = p.body.m, I = p.body.I, F = p.body.F, h1 = p.body.h1, h2 = p.body.h2;
  const double mf = p.pendulums[0].m, If = p.pendulums[0].I, a = p.pendulums[0].a;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(0) = 10000.0;
  x(1) = 350.0;
  for (const auto& cmd :
       {TransformedInputs<double>{-0.035, -0.7}, TransformedInputs<double>{0.4, 0.05}}) {
    const double psidd = -cmd.u2 - mf * a / (If + mf * a * a) * cmd.u1;  // (4.26), psi = 0
    const double delta =
        std::asin(((m + mf) * cmd.u1 + (mf * a + m * h1) * cmd.u2 + mf * a * psidd) / F);
    const double M = m * h1 * cmd.u1 + (I + m * h1 * h1) * cmd.u2 - F * (h1 + h2) * std::sin(delta);
    const auto inv = invert_transformed(v, x, cmd);
    ASSERT_TRUE(inv.feasible);
    EXPECT_NEAR(inv.inputs.delta, delta, 1e-12);
    EXPECT_NEAR(inv.inputs.M, M, 1e-9);
  }
}

TEST(Actuation, InfeasibleCommandIsFlaggedAndSaturated) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  // The thesis gains at t = 0: u1 = -1e4 * 150 m/s^2, far beyond F/(m + m0) ~ 2 m/s^2.
  const TransformedInputs<double> cmd{-1.5e6, 0.0};
  const auto inv = invert_transformed(v, preset.x0, cmd);
  EXPECT_FALSE(inv.feasible);
  EXPECT_LT(inv.required_sine, -1e5);
  const ActuatorLimits lim{5.0 * presets::kDeg, 200.0};
  const auto r = realize(v, preset.x0, cmd, lim);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.command.delta, -5.0 * presets::kDeg, 1e-15);
  EXPECT_LE(std::abs(r.command.M), 200.0);
  // With the angle saturated, the recomputed moment still gives the commanded pitch
  // acceleration when the moment limit allows it.
  const ActuatorLimits lim2{5.0 * presets::kDeg};
  const auto r2 = realize(v, preset.x0, TransformedInputs<double>{-1.5e6, 0.01}, lim2);
  EXPECT_NEAR(v.derivative(preset.x0, r2.command)(3), 0.01, 1e-12);
}

struct Constant {
  TransformedInputs<double> u;
  template <class D>
  TransformedInputs<typename D::Scalar> operator()(double, const Eigen::MatrixBase<D>&) const {
    return {typename D::Scalar(u.u1), typename D::Scalar(u.u2)};
  }
};

TEST(Actuation, ThrowModeNamesTimeCommandAndLimit) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const ExactInversion<decltype(v), Constant> act(v, Constant{{-1.5e6, 0.0}}, ActuatorLimits{0.1},
                                                  OnLimit::kThrow);
  try {
    (void)act(12.5, preset.x0);
    FAIL() << "expected ActuatorLimitError";
  } catch (const ActuatorLimitError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t = 12.5 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("required sine"), std::string::npos) << msg;
    EXPECT_NE(msg.find("delta_max = 0.1"), std::string::npos) << msg;
  }
  EXPECT_THROW((ExactInversion<decltype(v), Constant>(v, Constant{}, ActuatorLimits{-1.0})),
               std::invalid_argument);
  EXPECT_THROW((ExactInversion<decltype(v), Constant>(v, Constant{}, ActuatorLimits{2.0})),
               std::invalid_argument);
  EXPECT_THROW((ExactInversion<decltype(v), Constant>(v, Constant{}, ActuatorLimits{0.1, 0.0})),
               std::invalid_argument);
}

// Behind a plant whose vehicle does not feel the command itself, ExactInversion computes the moment
// for the angle the vehicle actually has: behind a Pade delay (the vehicle feels C z + D delta_cmd)
// and behind a rate-limited servo (it feels the servo's state), the plant's own derivative at
// the command has theta_ddot = u2 exactly, and the command's angle is the inversion's.
TEST(Actuation, MomentForTheAngleTheVehicleHasBehindADelayOrAServo) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const PadeDelay<decltype(v)> delay(v, 0.08, 3);
  const RateLimitedGimbal<decltype(v)> servo(v, 0.2, 0.05);
  const Constant law{{0.05, -0.002}};
  const ExactInversion behind_delay(delay, law, ActuatorLimits{0.2, 1e6});
  const ExactInversion behind_servo(servo, law, ActuatorLimits{0.2, 1e6});
  static_assert(std::is_same_v<decltype(behind_delay),
                               const ExactInversion<std::remove_cvref_t<decltype(v)>, Constant>>);
  EXPECT_TRUE(behind_delay.behind_gimbal());
  EXPECT_EQ(behind_delay.state_size(), delay.state_size());
  Eigen::VectorXd xd = Eigen::VectorXd::Zero(delay.state_size());
  xd.head(v.state_size()) = preset.x0;
  xd.tail(3) << 0.01, -0.003, 0.0004;
  const Inputs<double> cmd = behind_delay(0.0, xd);
  const Eigen::VectorXd fd = delay.derivative(xd, cmd);
  EXPECT_NEAR(fd(Planar::kThetaDot), law.u.u2, 1e-12);
  EXPECT_NE(delay.actual_inputs(xd, cmd).delta, cmd.delta);  // the delay changes the angle
  // The angle command is the exact inversion's, as for the bare vehicle.
  const ExactInversion direct(v, law, ActuatorLimits{0.2, 1e6});
  EXPECT_EQ(cmd.delta, direct(0.0, preset.x0).delta);
  Eigen::VectorXd xs(servo.state_size());
  xs << preset.x0, 0.004;
  const Inputs<double> cs = behind_servo(0.0, xs);
  Eigen::VectorXd fs(servo.state_size());
  servo.derivative(xs, cs, fs);
  EXPECT_NEAR(fs(Planar::kThetaDot), law.u.u2, 1e-12);
  EXPECT_EQ(servo.actual_inputs(xs, cs).delta, 0.004);
  // A state of the bare vehicle is refused by the policy built for the delay.
  EXPECT_THROW((void)behind_delay(0.0, preset.x0), std::invalid_argument);
}

// The ideal plant evaluates each element once (Vehicle::reduced_then_slosh) and the axial
// acceleration without trigonometric functions. Independent checks: where a real gimbal angle
// exists its derivative is the physical plant's at the inverted (delta, M); where none exists
// it is the thesis's a_x with the slosh response of fuel_response().
template <class V>
void expect_ideal_plant_matches(const V& v, double eta_scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const CommandedAccelerationPlant<V> plant(v);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, eta_scale);
    x(0) = 3000.0 * (1.0 + u(rng));
    // Half the commands are far beyond what the thrust can give (infeasible).
    const double scale = trial % 2 == 0 ? 0.3 : 30.0;
    const TransformedInputs<double> cmd{scale * u(rng), 0.05 * u(rng)};
    Eigen::VectorXd xd(x.size());
    plant.derivative(x, cmd, xd);
    const auto inv = invert_transformed(v, x, cmd);
    Eigen::VectorXd expected(x.size());
    if (inv.feasible) {
      ++feasible;
      expected = v.derivative(x, inv.inputs);
    } else {
      ++infeasible;
      const double w = x(state_index::kThetaDot);
      Eigen::Vector3d r(v.nominal_axial_acceleration() - w * x(state_index::kVz),
                        cmd.u1 + w * x(state_index::kVx), cmd.u2);
      const auto pm = v.fuel_response(x, r);
      const Eigen::Index nm = v.mode_count();
      expected.setZero();
      expected(state_index::kVx) = r(0);
      expected(state_index::kVz) = r(1);
      expected(state_index::kTheta) = w;
      expected(state_index::kThetaDot) = r(2);
      for (Eigen::Index n = 0; n < nm; ++n) {
        expected(state_index::eta(n)) = x(state_index::eta_dot(nm, n));
        expected(state_index::eta_dot(nm, n)) = pm.eta_ddot(n);
      }
    }
    const Eigen::VectorXd tol = 1e-9 * (1.0 + expected.array().abs()).matrix();
    EXPECT_EIGEN_NEAR(xd, expected, tol)
        << "trial " << trial << (inv.feasible ? "" : " (infeasible)");
  }
  EXPECT_GT(feasible, 10);
  EXPECT_GT(infeasible, 5);
}

// The AD Jacobian of the fused ideal plant (what CVODE's Newton iteration uses) equals central
// finite differences, with the commands fixed, at feasible and infeasible states.
template <class V>
void expect_ideal_plant_jacobian(const V& v, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const CommandedAccelerationPlant<V> plant(v);
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 0.3);
    x(0) = 3000.0 * (1.0 + u(rng));
    const double scale = trial % 2 == 0 ? 0.3 : 30.0;
    const TransformedInputs<double> cmd{scale * u(rng), 0.05 * u(rng)};
    const auto f = [&](const auto& xs) {
      using S = typename std::decay_t<decltype(xs)>::Scalar;
      Eigen::Matrix<S, Eigen::Dynamic, 1> out(xs.size());
      plant.derivative(xs, TransformedInputs<S>{S(cmd.u1), S(cmd.u2)}, out);
      return out;
    };
    const Eigen::MatrixXd J = ad_jacobian(f, x);
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const double h = 1e-6 * (1.0 + std::abs(x(j)));
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const Eigen::VectorXd fd = (f(xp) - f(xm)) / (2.0 * h);
      const bool feasible_here = invert_transformed(v, x, cmd).feasible;
      if (invert_transformed(v, xp, cmd).feasible != feasible_here ||
          invert_transformed(v, xm, cmd).feasible != feasible_here)
        continue;  // the difference straddles the feasibility boundary
      const Eigen::VectorXd tol = 1e-5 * (1.0 + fd.array().abs()).matrix();
      EXPECT_EIGEN_NEAR(J.col(j), fd, tol) << "column d f / d x_" << j << ", trial " << trial;
    }
  }
}

TEST(Actuation, IdealPlantAdJacobianMatchesFiniteDifferences) {
  expect_ideal_plant_jacobian(make_vehicle<4>(samples::four_mass(true, 2450.0)), 21);
  expect_ideal_plant_jacobian(make_vehicle<3>(samples::three_pendulums(true, 2450.0)), 22);
}

TEST(Actuation, IdealPlantMatchesPhysicalPlantAndPrescribedMotion) {
  expect_ideal_plant_matches(make_vehicle<4>(samples::four_mass(true, 2450.0)), 0.3, 11);
  expect_ideal_plant_matches(make_vehicle<Eigen::Dynamic>(samples::four_mass(true, 2450.0)), 0.3,
                             12);
  expect_ideal_plant_matches(make_vehicle<3>(samples::three_pendulums(true, 2450.0)), 0.3, 13);
  expect_ideal_plant_matches(make_vehicle<Eigen::Dynamic>(samples::three_pendulums(true, 2450.0)),
                             0.3, 14);
}

// Each deprecated former name (CHANGELOG, "Deprecated") still names the same entity.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
using DeprecatedTwoMass = MassSpringVehicle<2>;
static_assert(std::is_same_v<Actuated<DeprecatedTwoMass, MassSpringLyapunov>,
                             ExactInversion<DeprecatedTwoMass, MassSpringLyapunov>>);
static_assert(std::is_same_v<CommandedAcceleration<DeprecatedTwoMass, MassSpringLyapunov>,
                             CommandedAccelerationPolicy<DeprecatedTwoMass, MassSpringLyapunov>>);
static_assert(std::is_same_v<IdealMode<DeprecatedTwoMass, MassSpringLyapunov>,
                             CommandedAccelerationPolicy<DeprecatedTwoMass, MassSpringLyapunov>>);
static_assert(std::is_same_v<excitation::Tank<MassSpringElement>, excitation::MassSpringTank>);
static_assert(std::is_same_v<excitation::Tank<PendulumElement>,
                             excitation::PrescribedMotionTank<PendulumElement>>);
static_assert(std::is_same_v<CvodeGrid, OutputGrid>);
static_assert(std::is_same_v<CvodeTimes, OutputTimes>);
static_assert(std::is_same_v<CvodeEveryStep, OutputEveryStep>);
static_assert(std::is_same_v<CvodeOutput, OutputSpec>);
static_assert(std::is_same_v<CvodeStats, IntegratorStats>);
static_assert(std::is_same_v<CvodeRootEvent, RootEvent>);
static_assert(std::is_same_v<DeprecatedTwoMass::Mode, DeprecatedTwoMass::Parameters>);
static_assert(std::is_same_v<MassSpringElement::Mode, MassSpringElement::Parameters>);
static_assert(std::is_same_v<PendulumElement::Mode, PendulumElement::Parameters>);
#pragma GCC diagnostic pop

}  // namespace
}  // namespace slosh
