// SPDX-License-Identifier: MIT
// Chapter-2 tanks in the time domain (CVODE, full nonlinear model): the steady state fitted
// after the transients have decayed equals the AD frequency response; superposition, static
// tilt and custom/chirp excitations.
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "instances/excitation_loops.hpp"  // simulate_tank<.., CvodeOptions>: slosh_instances
#include "slosh/excitation/frequency_response.hpp"
#include "slosh/integrators/tank_time_response.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"

namespace slosh::excitation {
namespace {

using slosh::test::rel_err;
constexpr double kPi = std::numbers::pi;

// Small amplitudes: the nonlinear model is then linear to about (amplitude)^2.
constexpr double kX0 = 1e-3;    // m
constexpr double kPsi0 = 1e-4;  // rad

struct Case {
  std::string name;
  Axis axis;
  double omega;
};

// Runs the tank from rest under a sinusoid until the slowest transient has decayed by 1e-6,
// then fits the last `periods` periods. Returns the worst relative error over q, F_x, M_y.
template <class Element>
double steady_state_error(const PrescribedMotionTank<Element>& tank, const Case& c,
                          int periods = 8) {
  const LinearTankModel lm = linear_model(tank);
  const double sigma = slowest_decay_rate(lm);
  const double period = 2.0 * kPi / c.omega;
  const double settle = std::log(1e6) / sigma;
  const double t_end = std::ceil((settle + periods * period) / period) * period;
  const double t_fit = t_end - periods * period;
  const double amp = c.axis == Axis::kLateral ? kX0 : kPsi0;
  BaseMotion motion;
  (c.axis == Axis::kLateral ? motion.lateral : motion.pitch) = Excitation::sinusoid(amp, c.omega);
  const Trajectory r = simulate_tank(tank, motion,
                                     CvodeOptions{.rtol = 1e-10,
                                                  .atol = 1e-11 * amp,
                                                  .stop_time = t_end,
                                                  .output = OutputGrid{.dt = period / 48.0}});
  const FrequencyResponse fr = frequency_response(lm, c.axis, c.omega);
  const double tb = t_fit - 1e-9 * period;
  double worst = 0.0;
  std::string what;
  auto check = [&](const std::vector<double>& y, std::complex<double> expected,
                   const std::string& name, double floor) {
    const std::complex<double> got = fit_harmonic(r.t, y, c.omega, tb, t_end) / amp;
    const double e = rel_err(got, expected, floor);
    if (e > worst) {
      worst = e;
      what = name;
    }
    EXPECT_LT(e, 1e-3) << c.name << ": " << name << " fitted " << got << " expected " << expected;
  };
  for (Eigen::Index k = 0; k < tank.coordinates(); ++k) {
    check(r.state_column(k), fr.q(k), lm.coordinate_names[static_cast<std::size_t>(k)], 1e-9);
  }
  check(r.column("F_x"), fr.F_x, "F_x", 1e-9);
  check(r.column("M_y"), fr.M_y, "M_y", 1e-9);
  std::printf(
      "[ measured ] %-34s Omega %.4f rad/s: t_end %.1f s, %ld steps, worst rel. error %.2e (%s)\n",
      c.name.c_str(), c.omega, t_end, r.stats.steps, worst, what.c_str());
  return worst;
}

std::vector<Case> cases(const LinearTankModel& lm, const std::string& model) {
  const Eigen::VectorXd wn = natural_frequencies(lm);
  const double below = 0.5 * wn(0), between = 0.5 * (wn(0) + wn(1)),
               above = 1.5 * wn(wn.size() - 1);
  std::vector<Case> out;
  for (Axis a : {Axis::kLateral, Axis::kPitch}) {
    const std::string ax = a == Axis::kLateral ? " lateral" : " pitch";
    out.push_back({model + ax + " below omega_1", a, below});
    out.push_back({model + ax + " between omega_1, omega_2", a, between});
    out.push_back({model + ax + " above omega_N", a, above});
  }
  return out;
}

TEST(ExcitationTimeDomain, MassSpringSteadyStateMatchesFrequencyResponse) {
  const MassSpringTank tank(samples::mass_spring_tank_with_disc());  // thesis Table 3.1 damping
  double worst = 0.0;
  for (const Case& c : cases(linear_model(tank), "mass-spring (+disc)")) {
    worst = std::max(worst, steady_state_error(tank, c));
  }
  std::printf("[ measured ] mass-spring: worst relative error %.2e\n", worst);
}

TEST(ExcitationTimeDomain, PendulumSteadyStateMatchesFrequencyResponse) {
  // Three pendulums with damping ratios near 0.05, so that the run stays short.
  PendulumTankParameters p = samples::three_pendulum_tank();
  p.pendulums[0].epsilon = 20.0;
  p.pendulums[1].epsilon = 1.3;
  p.pendulums[2].epsilon = 0.11;
  const PendulumTank tank(p);
  double worst = 0.0;
  for (const Case& c : cases(linear_model(tank), "pendulum")) {
    worst = std::max(worst, steady_state_error(tank, c));
  }
  // The AVUM-equivalent pendulum tank as well, one frequency per axis.
  const PendulumTank avum(avum_pendulum_tank());
  const double w1 = natural_frequencies(linear_model(avum))(0);
  worst = std::max(worst,
                   steady_state_error(avum, {"AVUM pendulum lateral", Axis::kLateral, 1.3 * w1}));
  worst =
      std::max(worst, steady_state_error(avum, {"AVUM pendulum pitch", Axis::kPitch, 1.3 * w1}));
  std::printf("[ measured ] pendulum: worst relative error %.2e\n", worst);
}

// A sum of two sinusoids on both axes at once: the steady state is the superposition of the
// four frequency responses.
TEST(ExcitationTimeDomain, SumOfSinusoidsIsSuperposition) {
  const MassSpringTank tank(samples::mass_spring_tank_with_disc());
  const LinearTankModel lm = linear_model(tank);
  const double wa = 1.7, wb = 3.4;  // commensurate: the fit window holds whole periods of both
  BaseMotion motion;
  motion.lateral = Excitation::sum_of_sinusoids({{kX0, wa, 0.3}, {0.5 * kX0, wb, -1.1}});
  motion.pitch = Excitation::sinusoid(kPsi0, wb, 0.7);
  const double period = 2.0 * kPi / wa;
  const double t_end = std::ceil(std::log(1e6) / slowest_decay_rate(lm) / period + 8.0) * period;
  const Trajectory r = simulate_tank(tank, motion,
                                     CvodeOptions{.rtol = 1e-10,
                                                  .atol = 1e-14,
                                                  .stop_time = t_end,
                                                  .output = OutputGrid{.dt = period / 64.0}});
  const auto la = frequency_response(lm, Axis::kLateral, wa);
  const auto lb = frequency_response(lm, Axis::kLateral, wb);
  const auto pb = frequency_response(lm, Axis::kPitch, wb);
  const std::complex<double> ea = kX0 * std::exp(std::complex<double>(0.0, 0.3));
  const std::complex<double> eb = 0.5 * kX0 * std::exp(std::complex<double>(0.0, -1.1));
  const std::complex<double> ep = kPsi0 * std::exp(std::complex<double>(0.0, 0.7));
  const std::vector<double> omegas = {wa, wb, 2 * wa + wb, 2 * wb};
  const double tb = t_end - 8.0 * period - 1e-9;
  auto check = [&](const std::vector<double>& y, std::complex<double> ya, std::complex<double> yb,
                   const char* name) {
    const SinusoidFit f = fit_sinusoids(r.t, y, omegas, tb, t_end);
    EXPECT_LT(rel_err(f.amplitudes[0], ya), 1e-3) << name;
    EXPECT_LT(rel_err(f.amplitudes[1], yb), 1e-3) << name;
  };
  check(r.column("F_x"), la.F_x * ea, lb.F_x * eb + pb.F_x * ep, "F_x");
  check(r.column("M_y"), la.M_y * ea, lb.M_y * eb + pb.M_y * ep, "M_y");
  for (Eigen::Index k = 0; k < 2; ++k) {
    check(r.state_column(k), la.q(k) * ea, lb.q(k) * eb + pb.q(k) * ep, "q");
  }
}

// A constant tilt psi0 (a custom excitation): the mass-spring modes settle at
// s_n = g psi0 / omega_n^2 and each pendulum hangs plumb, psi_n = +psi0 relative to the tank
// (the printed (2.26) would give -psi0); M_y balances the weight's moment.
TEST(ExcitationTimeDomain, StaticTiltSettlesWhereGravityPutsIt) {
  const double psi0 = 1e-3;
  BaseMotion motion;
  motion.pitch = Excitation::custom(
      [psi0](double) {
        return MotionSample{psi0, 0.0, 0.0};
      },
      "tilt");
  const auto opts = CvodeOptions{
      .rtol = 1e-10, .atol = 1e-14, .stop_time = 400.0, .output = OutputGrid{.count = 10}};
  const MassSpringTankParameters mp = avum_mass_spring_tank(2.0);
  const Trajectory ms = simulate_tank(MassSpringTank(mp), motion, opts);
  double my = mp.g * psi0 * mp.m0 * mp.L0;
  for (std::size_t n = 0; n < 2; ++n) {
    const auto& md = mp.modes[n];
    const double s = mp.g * psi0 * md.m / md.k;
    EXPECT_NEAR(ms.x.back()(static_cast<Eigen::Index>(n)), s, 1e-6 * std::abs(s));  // q_n
    my += -mp.g * psi0 * md.m * md.L - mp.g * md.m * s;
  }
  EXPECT_NEAR(ms.column("M_y").back(), my, 1e-5 * std::abs(my));
  EXPECT_NEAR(ms.column("F_x").back(), 0.0, 1e-6);  // the weight is vertical: no lateral force

  const PendulumTankParameters pp = samples::three_pendulum_tank(4.0);
  const Trajectory pr = simulate_tank(PendulumTank(pp), motion, opts);
  double myp = -pp.g * psi0 * pp.m0 * (0.5 * pp.h - pp.L0);
  for (std::size_t n = 0; n < 3; ++n) {
    const auto& pd = pp.pendulums[n];
    EXPECT_NEAR(pr.x.back()(static_cast<Eigen::Index>(n)), psi0, 1e-6 * psi0);  // q_n
    myp += -pp.g * pd.m * (0.5 * pp.h - pd.L) * psi0;  // each bob's weight acts through its hinge
  }
  EXPECT_NEAR(pr.column("M_y").back(), myp, 1e-5 * std::abs(myp));
  EXPECT_NEAR(pr.column("F_x").back(), 0.0, 1e-6);
}

// A user callable giving the same sinusoid reproduces the built-in sinusoid, and a linear
// chirp sweeps the tank through its resonances without trouble.
TEST(ExcitationTimeDomain, CustomAndChirpExcitations) {
  const PendulumTank tank(samples::three_pendulum_tank());
  const double w = 2.3;
  BaseMotion a, b;
  a.lateral = Excitation::sinusoid(kX0, w, 0.2);
  b.lateral = Excitation::custom([w](double t) {
    return MotionSample{kX0 * std::sin(w * t + 0.2), kX0 * w * std::cos(w * t + 0.2),
                        -kX0 * w * w * std::sin(w * t + 0.2)};
  });
  const auto opts = CvodeOptions{
      .rtol = 1e-10, .atol = 1e-14, .stop_time = 20.0, .output = OutputGrid{.count = 200}};
  const Trajectory ra = simulate_tank(tank, a, opts);
  const Trajectory rb = simulate_tank(tank, b, opts);
  ASSERT_EQ(ra.size(), rb.size());
  const std::vector<double> fa = ra.column("F_x"), fb = rb.column("F_x");
  const Eigen::Index nq = tank.coordinates();
  for (std::size_t k = 0; k < ra.size(); ++k) {
    EXPECT_NEAR(fa[k], fb[k], 1e-12 * (1.0 + std::abs(fa[k])));
    EXPECT_LT((ra.x[k].head(nq) - rb.x[k].head(nq)).norm(), 1e-14);  // q
  }

  BaseMotion c;
  c.pitch = Excitation::chirp(kPsi0, 1.0, 12.0, 60.0);
  const Trajectory rc = simulate_tank(
      tank, c,
      CvodeOptions{
          .rtol = 1e-8, .atol = 1e-14, .stop_time = 70.0, .output = OutputGrid{.count = 700}});
  ASSERT_EQ(rc.size(), 701u);
  double peak = 0.0;
  const std::vector<double> my_c = rc.column("M_y");
  for (std::size_t k = 0; k < rc.size(); ++k) {
    ASSERT_TRUE(std::isfinite(my_c[k]));
    peak = std::max(peak, std::abs(rc.x[k](0)));  // q_0
  }
  // The first pendulum resonates during the sweep: it swings well beyond its static tilt.
  EXPECT_GT(peak, 3.0 * kPsi0);
  EXPECT_EQ(rc.column("psi").back(), c.pitch(70.0).value);
}

// The tank response is the common Trajectory: state names [q, q_dot], the outputs x, psi,
// F_x, M_y per sample (equal to the tank's own response at each sample), and on failure an
// IntegrationFailure whose partial trajectory keeps them.
TEST(ExcitationTimeDomain, ResponseIsATrajectoryWithOutputs) {
  const PendulumTank tank(samples::three_pendulum_tank());
  BaseMotion m;
  m.lateral = Excitation::sinusoid(kX0, 2.0);
  m.pitch = Excitation::sinusoid(kPsi0, 3.0);
  const Trajectory r = simulate_tank(
      tank, m, CvodeOptions{.rtol = 1e-9, .stop_time = 2.0, .output = OutputGrid{.count = 8}});
  const std::vector<std::string> q_names = tank.coordinate_names();
  const auto nq = static_cast<std::size_t>(tank.coordinates());
  ASSERT_EQ(r.names.size(), 2 * nq);
  for (std::size_t k = 0; k < nq; ++k) {
    EXPECT_EQ(r.names[k], q_names[k]);
    EXPECT_EQ(r.names[nq + k], q_names[k] + "_dot");
  }
  EXPECT_EQ(r.output_names, (std::vector<std::string>{"x", "psi", "F_x", "M_y"}));
  EXPECT_EQ(r.output_names, tank_output_names());
  ASSERT_EQ(r.size(), 9u);
  ASSERT_EQ(r.outputs.size(), r.size());
  const TankProblem<PendulumElement> problem(tank, m);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const auto expected = problem.outputs(r.t[k], r.x[k]);
    EXPECT_EQ(r.outputs[k](0), m.lateral(r.t[k]).value);
    EXPECT_EQ(r.outputs[k](1), m.pitch(r.t[k]).value);
    EXPECT_EQ(r.outputs[k](2), expected.F_x);
    EXPECT_EQ(r.outputs[k](3), expected.M_y);
  }
  EXPECT_TRUE(r.policy.empty());
  EXPECT_GT(r.stats.steps, 0);

  try {
    (void)simulate_tank(
        tank, m, CvodeOptions{.max_steps = 3, .stop_time = 2.0, .output = OutputGrid{.count = 1}});
    ADD_FAILURE() << "expected IntegrationFailure";
  } catch (const slosh::IntegrationFailure& e) {
    EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
    const Trajectory& p = e.partial();
    ASSERT_GE(p.size(), 2u);  // t0 and the last state reached
    EXPECT_EQ(p.outputs.size(), p.size());
    EXPECT_EQ(p.output_names, tank_output_names());
    EXPECT_EQ(p.t.back(), e.time());
  }

  // A motion that fails after 0.5 s: the error raised inside the RHS is nested in the failure,
  // and the outputs of the partial samples (all before the failure) are still given.
  BaseMotion late;
  late.lateral = Excitation::custom(
      [](double t) {
        return t > 0.5 ? MotionSample{std::nan(""), 0.0, 0.0} : MotionSample{0.0, 0.0, 1e-3};
      },
      "late_failure");
  try {
    (void)simulate_tank(tank, late, CvodeOptions{.stop_time = 2.0});
    ADD_FAILURE() << "expected IntegrationFailure";
  } catch (const slosh::IntegrationFailure& e) {
    EXPECT_THROW(std::rethrow_if_nested(e), NumericalError);
    const Trajectory& p = e.partial();
    ASSERT_GE(p.size(), 2u);
    EXPECT_LE(p.t.back(), 0.5);
    EXPECT_EQ(p.outputs.size(), p.size());
    EXPECT_EQ(p.output_names, tank_output_names());
  }
}

}  // namespace
}  // namespace slosh::excitation
