// SPDX-License-Identifier: MIT
// Frequency response (against NumPy's dense solve and scipy.signal.freqresp, offline), loop
// margins (against closed forms and brute force), the undefined cases, and pole labels.
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "reference/freqresp_reference.hpp"
#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/plants/frozen_fuel.hpp"
#include "slosh/sample_models.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

Eigen::MatrixXd row_major(const std::vector<double>& v, int r, int c) {
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = v[static_cast<std::size_t>(i * c + j)];
  return M;
}

StateSpace named(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C, Eigen::MatrixXd D) {
  StateSpace ss;
  ss.A = std::move(A);
  ss.B = std::move(B);
  ss.C = std::move(C);
  ss.D = std::move(D);
  for (Eigen::Index i = 0; i < ss.A.rows(); ++i)
    ss.states.push_back({std::string("x").append(std::to_string(i)), ""});
  for (Eigen::Index i = 0; i < ss.B.cols(); ++i)
    ss.inputs.push_back({std::string("u").append(std::to_string(i)), ""});
  for (Eigen::Index i = 0; i < ss.C.rows(); ++i)
    ss.outputs.push_back({std::string("y").append(std::to_string(i)), ""});
  return ss;
}

/// SISO L(s) = k / ((s - p1)(s - p2)...) in companion form.
StateSpace poles_siso(double k, const std::vector<double>& poles) {
  // Coefficients of prod (s - p_i) = s^n + a_{n-1} s^{n-1} + ... + a_0.
  std::vector<double> a{1.0};
  for (double p : poles) {
    std::vector<double> next(a.size() + 1, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
      next[i] += a[i];
      next[i + 1] -= p * a[i];
    }
    a = next;
  }
  const auto n = static_cast<Eigen::Index>(poles.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1),
                  C = Eigen::MatrixXd::Zero(1, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  for (Eigen::Index j = 0; j < n; ++j) A(n - 1, j) = -a[static_cast<std::size_t>(n - j)];
  B(n - 1, 0) = 1.0;
  C(0, 0) = k;
  return named(A, B, C, Eigen::MatrixXd::Zero(1, 1));
}

// Against the offline references: NumPy's dense complex solve to 1e-10 of |G| and
// scipy.signal.freqresp (which goes through a transfer function and warns of badly conditioned
// coefficients for these models; it agrees with the dense solve to 3e-9) to 1e-8.
TEST(FrequencyResponse, MatchesNumpyAndScipyReferences) {
  for (const auto& c : test::freqresp_reference::cases()) {
    SCOPED_TRACE(c.name);
    const StateSpace ss = named(row_major(c.A, c.n, c.n), row_major(c.B, c.n, c.m),
                                row_major(c.C, c.p, c.n), row_major(c.D, c.p, c.m));
    const std::vector<Eigen::MatrixXcd> G = frequency_response(ss, c.omega);
    ASSERT_EQ(G.size(), c.omega.size());
    const int pm = c.p * c.m;
    for (std::size_t k = 0; k < G.size(); ++k) {
      Eigen::MatrixXcd dense(c.p, c.m), sp(c.p, c.m);
      for (int i = 0; i < c.p; ++i) {
        for (int j = 0; j < c.m; ++j) {
          const std::size_t at =
              k * static_cast<std::size_t>(pm) + static_cast<std::size_t>(i * c.m + j);
          dense(i, j) = cd(c.dense_re[at], c.dense_im[at]);
          sp(i, j) = cd(c.scipy_re[at], c.scipy_im[at]);
        }
      }
      // No method can beat the conditioning of j omega I - A: near the rigid double pole at 0
      // (kappa ~ 1e8 at 1e-3 rad/s here) the tolerance grows as 100 eps kappa.
      Eigen::MatrixXcd M = -ss.A.cast<cd>();
      M.diagonal().array() += cd(0.0, c.omega[k]);
      const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
      const double kappa = svd.singularValues()(0) / svd.singularValues().tail(1)(0);
      const double eps = std::numeric_limits<double>::epsilon();
      const double scale = dense.cwiseAbs().maxCoeff();
      EXPECT_LE((G[k] - dense).cwiseAbs().maxCoeff(), (1e-10 + 100.0 * eps * kappa) * scale)
          << "omega = " << c.omega[k] << ", kappa = " << kappa;
      EXPECT_LE((G[k] - sp).cwiseAbs().maxCoeff(), (1e-8 + 100.0 * eps * kappa) * scale)
          << "omega = " << c.omega[k];
    }
  }
}

TEST(FrequencyResponse, ClosedFormAndErrors) {
  const StateSpace L = poles_siso(2.0, {0.0, -1.0, -2.0});  // 2 / (s (s + 1) (s + 2))
  const std::vector<double> w{0.1, 1.0, std::sqrt(2.0), 10.0};
  const auto G = frequency_response(L, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const cd s(0.0, w[k]);
    const cd exact = 2.0 / (s * (s + 1.0) * (s + 2.0));
    EXPECT_LE(std::abs(G[k](0, 0) - exact), 1e-13 * std::abs(exact)) << w[k];
  }
  auto message = [&](std::vector<double> grid) {
    try {
      (void)frequency_response(L, grid);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message({}).find("empty"), std::string::npos);
  EXPECT_NE(message({1.0, 1.0}).find("omega[1]"), std::string::npos);
  EXPECT_NE(message({-1.0}).find("omega[0]"), std::string::npos);
  EXPECT_NE(message({0.0}).find("singular at omega = 0"), std::string::npos);  // the pole at 0
}

// L = 2 / (s (s + 1) (s + 2)): phase crossover at sqrt(2) with |L| = 1/3 (GM = 3, 9.54 dB); the
// gain crossover solves w^2 (w^2 + 1)(w^2 + 4) = 4; PM = 90 - atan(w) - atan(w / 2) deg; the disk
// margin against a brute-force peak of |S - 1/2| on 2e5 frequencies.
TEST(LoopMargins, ClosedFormThirdOrderLoop) {
  const StateSpace L = poles_siso(2.0, {0.0, -1.0, -2.0});
  const LoopMargins m = loop_margins(L);
  ASSERT_TRUE(m.classical_defined) << m.undefined_reason;
  EXPECT_NEAR(m.gain_margin, 3.0, 1e-9);
  EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(3.0), 1e-8);
  EXPECT_NEAR(m.gain_margin_omega, std::sqrt(2.0), 1e-9);
  double lo = 0.1, hi = 2.0;  // bisection on w^2 (w^2 + 1)(w^2 + 4) - 4
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi), q = mid * mid;
    (q * (q + 1.0) * (q + 4.0) > 4.0 ? hi : lo) = mid;
  }
  const double wc = 0.5 * (lo + hi);
  const double pm = 90.0 - (std::atan(wc) + std::atan(wc / 2.0)) * 180.0 / kPi;
  EXPECT_NEAR(m.phase_margin_omega, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, pm, 1e-7);
  EXPECT_NEAR(m.delay_margin, pm * kPi / 180.0 / wc, 1e-8);
  double peak = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    const cd s(0.0, std::pow(10.0, -3.0 + 6.0 * k / 200000.0));
    const cd l = 2.0 / (s * (s + 1.0) * (s + 2.0));
    peak = std::max(peak, std::abs((1.0 - l) / (2.0 * (1.0 + l))));
  }
  EXPECT_NEAR(m.disk_alpha, 1.0 / peak, 1e-6);
  EXPECT_NEAR(m.disk_phase_deg, 2.0 * std::atan(m.disk_alpha / 2.0) * 180.0 / kPi, 1e-12);
  EXPECT_LT(m.disk_gain_low, 1.0);
  EXPECT_GT(m.disk_gain_high, 1.0);
  EXPECT_LT(m.disk_gain_high, m.gain_margin);  // the disk margin is the more conservative
  // The gain margin's meaning: the loop gain raised by it puts closed-loop poles at +-j w_pc.
  const Eigen::VectorXcd ev = (L.A - m.gain_margin * L.B * L.C).eigenvalues();
  double closest = 1e300;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    closest = std::min(closest, std::abs(ev(i) - cd(0.0, m.gain_margin_omega)));
  EXPECT_LT(closest, 1e-7);
}

// L = 1/s: |S - 1/2| = 1/2 at every frequency, so alpha = 2: any gain in (0, inf) and 90 deg;
// PM = 90 deg at 1 rad/s; arg L never reaches -180 deg: no gain margin.
TEST(LoopMargins, IntegratorAndUndefinedCases) {
  const LoopMargins m = loop_margins(poles_siso(1.0, {0.0}));
  ASSERT_TRUE(m.classical_defined);
  EXPECT_NEAR(m.disk_alpha, 2.0, 1e-9);
  EXPECT_NEAR(m.disk_phase_deg, 90.0, 1e-7);
  EXPECT_TRUE(std::isinf(m.gain_margin));
  EXPECT_TRUE(m.phase_crossovers.empty());
  EXPECT_NEAR(m.phase_margin_deg, 90.0, 1e-9);
  EXPECT_NEAR(m.phase_margin_omega, 1.0, 1e-9);

  // 2 / (s - 1): the closed loop (pole -1) is stable, the open loop is not.
  const LoopMargins u = loop_margins(poles_siso(2.0, {1.0}));
  EXPECT_TRUE(u.closed_loop_stable);
  EXPECT_EQ(u.open_loop_unstable_poles, 1);
  EXPECT_FALSE(u.classical_defined);
  EXPECT_TRUE(u.disk_defined);
  EXPECT_NE(u.undefined_reason.find("open loop has 1 poles with Re > 0"), std::string::npos);
  EXPECT_TRUE(u.gain_crossovers.empty());
  EXPECT_TRUE(std::isnan(u.gain_margin));  // undefined: no number that reads as a margin
  EXPECT_TRUE(std::isnan(u.phase_margin_deg));
  EXPECT_GT(u.disk_alpha, 0.0);
  // -2 / (s + 1): closing the loop puts a pole at +1.
  const LoopMargins c = loop_margins(poles_siso(-2.0, {-1.0}));
  EXPECT_FALSE(c.closed_loop_stable);
  EXPECT_FALSE(c.disk_defined);
  EXPECT_NE(c.undefined_reason.find("closed loop unstable"), std::string::npos);
  EXPECT_TRUE(std::isnan(c.disk_alpha));

  MarginOptions bad;
  bad.omega_min = 0.0;
  EXPECT_THROW((void)loop_margins(poles_siso(1.0, {0.0}), bad), std::invalid_argument);
  const StateSpace mimo = named(Eigen::MatrixXd::Identity(1, 1) * -1.0, Eigen::MatrixXd::Ones(1, 2),
                                Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 2));
  EXPECT_THROW((void)loop_margins(mimo), std::invalid_argument);
}

// Crossovers outside the frequency grid (1e-3 .. 1e3 rad/s), found by the whole-axis search:
// - k / (s (s + 1)) with k = 1e-5: |L| = 1 at w^2 = (sqrt(1 + 4 k^2) - 1) / 2 (about 1e-5;
//   computed as 2 k^2 / (sqrt(1 + 4 k^2) + 1)),
//   PM = 90 deg - atan(w);
// - K / (s + 1) with K = 1e4: |L| = 1 at w = sqrt(K^2 - 1), PM = 180 deg - atan(w);
// - 2 a^3 / (s + a)^3 with a = 1e3: arg L = -180 deg at w = sqrt(3) a, where |L| = 2 a^3 / (2 a)^3
//   = 1/4 (GM = 4).
// With a time scale of 660 s the first is labelled slower than the burn, and the margins within
// the time scale have no phase margin.
TEST(LoopMargins, CrossoversBelowAndAboveTheGridAreFound) {
  const double k = 1e-5;
  const LoopMargins slow = loop_margins(poles_siso(k, {0.0, -1.0}));
  ASSERT_TRUE(slow.classical_defined) << slow.undefined_reason;
  ASSERT_EQ(slow.gain_crossovers.size(), 1u);
  const double w1 =
      std::sqrt(2.0 * k * k / (std::sqrt(1.0 + 4.0 * k * k) + 1.0));  // no cancellation
  const double pm1 = 90.0 - std::atan(w1) * 180.0 / kPi;
  EXPECT_NEAR(slow.phase_margin_omega / w1, 1.0, 1e-9);
  EXPECT_NEAR(slow.phase_margin_deg, pm1, 1e-7);
  EXPECT_NEAR(slow.delay_margin, pm1 * kPi / 180.0 / w1, 1e-6 * slow.delay_margin);
  EXPECT_FALSE(slow.gain_crossovers[0].slower_than_time_scale);  // no time scale given
  EXPECT_EQ(slow.within_time_scale.phase_margin_deg, slow.phase_margin_deg);
  MarginOptions burn;
  burn.time_scale = 660.0;
  const LoopMargins labelled = loop_margins(poles_siso(k, {0.0, -1.0}), burn);
  ASSERT_EQ(labelled.gain_crossovers.size(), 1u);
  EXPECT_TRUE(labelled.gain_crossovers[0].slower_than_time_scale);
  EXPECT_NEAR(labelled.phase_margin_deg, pm1, 1e-7);  // the LTI margin stays
  EXPECT_TRUE(std::isinf(labelled.within_time_scale.phase_margin_deg));
  EXPECT_TRUE(std::isinf(labelled.within_time_scale.delay_margin));
  burn.time_scale = -1.0;
  EXPECT_THROW((void)loop_margins(poles_siso(k, {0.0, -1.0}), burn), std::invalid_argument);

  const double K = 1e4;
  const LoopMargins fast = loop_margins(poles_siso(K, {-1.0}));
  ASSERT_EQ(fast.gain_crossovers.size(), 1u);
  const double w2 = std::sqrt(K * K - 1.0);
  EXPECT_NEAR(fast.phase_margin_omega / w2, 1.0, 1e-9);
  EXPECT_NEAR(fast.phase_margin_deg, 180.0 - std::atan(w2) * 180.0 / kPi, 1e-7);

  const double a = 1e3;
  const LoopMargins third = loop_margins(poles_siso(2.0 * a * a * a, {-a, -a, -a}));
  ASSERT_EQ(third.phase_crossovers.size(), 1u);
  EXPECT_NEAR(third.gain_margin_omega / (std::sqrt(3.0) * a), 1.0, 1e-9);
  EXPECT_NEAR(third.gain_margin, 4.0, 1e-8);
}

// The thesis's pendulum Lyapunov law through the exact inversion, at the section 4.2.1 point:
// its loop has poles at 0 and a gain crossover near 5.4e-5 rad/s, below any usual grid. The
// crossovers do not depend on the grid, a grid from 2e-5 rad/s is evaluated (the pivot test is
// relative), and with the burn's time scale the slow crossover is labelled and left out of the
// margins within it.
TEST(LoopMargins, PendulumLyapunovLoopHasTheSameCrossoversOnAnyGrid) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const ExactInversion policy(v, PendulumLyapunov(v, thesis_pendulum_gains()));
  const StateSpace L =
      loop_transfer(loop_at_actuator_state_space(v, policy, samples::pendulum_lqr_reference()),
                    InputChannel::kDelta);
  const LoopMargins m = loop_margins(L);
  MarginOptions low;
  low.omega_min = 2e-5;
  low.time_scale = 660.0;
  const LoopMargins g = loop_margins(L, low);
  ASSERT_TRUE(m.classical_defined) << m.undefined_reason;
  ASSERT_EQ(m.gain_crossovers.size(), g.gain_crossovers.size());
  ASSERT_EQ(m.phase_crossovers.size(), g.phase_crossovers.size());
  ASSERT_GE(m.gain_crossovers.size(), 3u);
  for (std::size_t i = 0; i < m.gain_crossovers.size(); ++i) {
    const Crossover& c = m.gain_crossovers[i];
    EXPECT_NEAR(g.gain_crossovers[i].omega / c.omega, 1.0, 1e-9);
    const cd l = frequency_response(L, std::vector<double>{c.omega})[0](0, 0);
    EXPECT_NEAR(std::abs(l), 1.0, 1e-9) << c.omega;  // a crossover of L itself
    double pm = std::arg(l) * 180.0 / kPi + 180.0;
    pm -= 360.0 * std::ceil((pm - 180.0) / 360.0);
    EXPECT_NEAR(c.margin, pm, 1e-9);
    EXPECT_EQ(g.gain_crossovers[i].slower_than_time_scale, c.omega < 1.0 / 660.0);
    if (i > 0) {
      EXPECT_GT(c.omega, m.gain_crossovers[i - 1].omega);
    }
  }
  const Crossover& first = m.gain_crossovers.front();
  EXPECT_LT(first.omega, 1e-4);  // the slow crossover, below the default grid's 1e-3 rad/s
  EXPECT_GT(first.omega, 1e-5);
  EXPECT_TRUE(g.gain_crossovers.front().slower_than_time_scale);
  // Within the burn's time scale the smallest |PM| is that of the fast crossovers only.
  double fast = std::numeric_limits<double>::infinity();
  for (const Crossover& c : g.gain_crossovers)
    if (c.omega >= 1.0 / 660.0 && std::abs(c.margin) < std::abs(fast)) fast = c.margin;
  EXPECT_EQ(g.within_time_scale.phase_margin_deg, fast);
  EXPECT_NO_THROW((void)frequency_response(L, std::vector<double>{2e-5}));
}

// The section 4.2.1 LQR with its slosh pendulum, broken at the gimbal command (the moment
// channel closed): margins defined; raising the loop gain by the gain margin puts a closed-loop
// pole on the imaginary axis at the phase-crossover frequency (the linear check of the margin);
// the poles are labelled rigid and slosh 1.
TEST(LoopMargins, PendulumLqrWithSlosh) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const LqrPolicy policy(samples::pendulum_lqr_design(v));
  const Eigen::VectorXd x0 = presets::pendulum_table_4_1().x0;
  const StateSpace br = loop_at_actuator_state_space(v, policy, x0);
  const StateSpace L = loop_transfer(br, InputChannel::kDelta);
  const LoopMargins m = loop_margins(L);
  ASSERT_TRUE(m.closed_loop_stable) << m.undefined_reason;
  ASSERT_TRUE(m.classical_defined) << m.undefined_reason;
  EXPECT_TRUE(m.disk_defined);
  // The LQR's lead keeps arg L above -180 deg (no gain margin); one gain crossover, where the
  // delay margin tau = PM / w_c turns L into -1: |1 + L(j w_c) exp(-j w_c tau)| = 0.
  EXPECT_TRUE(std::isinf(m.gain_margin));
  ASSERT_EQ(m.gain_crossovers.size(), 1u);
  EXPECT_GT(m.phase_margin_deg, 60.0);  // an LQR with full-state feedback: >= 60 deg
  const double wc = m.phase_margin_omega, tau = m.delay_margin;
  const cd Lc = frequency_response(L, std::vector<double>{wc})[0](0, 0);
  EXPECT_NEAR(std::abs(Lc), 1.0, 1e-9);
  EXPECT_LT(std::abs(1.0 + Lc * std::exp(cd(0.0, -wc * tau))), 1e-8);
  // The disk margin's gain range lies inside the classical one and its phase below the PM.
  EXPECT_LT(m.disk_phase_deg, m.phase_margin_deg);
  const StateSpace cl = closed_loop_state_space(v, policy, x0);
  const std::vector<LabelledPole> poles = label_poles(cl, &L);
  ASSERT_EQ(poles.size(), 6u);
  int slosh = 0, rigid = 0;
  for (const LabelledPole& p : poles) {
    slosh += p.mode == "slosh 1";
    rigid += p.mode == "rigid";
    EXPECT_GT(p.participation, 0.3);
    if (p.mode == "slosh 1") {
      EXPECT_TRUE(std::isfinite(p.loop_gain));
    }
  }
  EXPECT_EQ(slosh, 2);  // one complex pair
  EXPECT_EQ(rigid, 4);
}

// FrozenFuel against Newton-Euler for one rigid body (independent of the mass matrix code): at
// rest, thrust along the axis gives v_x_dot = F / m_total; a pure moment M leaves the mass
// centre of the whole vehicle (dry body, fixed fuel, slosh masses at rest) unaccelerated and
// turns it at theta_ddot = M / I_cm.
TEST(FrozenFuel, IsOneRigidBody) {
  const auto p = presets::avum_two_mass().parameters;
  const auto v = make_vehicle<2>(p);
  const FrozenFuel rigid(v);
  double m = p.body.m + p.fixed.m0, first = -p.body.m * p.body.h1 + p.fixed.m0 * p.fixed.L0;
  double second = p.body.I + p.body.m * p.body.h1 * p.body.h1 + p.fixed.I0 +
                  p.fixed.m0 * p.fixed.L0 * p.fixed.L0;
  for (const MassSpringMode& mode : p.modes) {
    m += mode.m;
    first += mode.m * mode.L;
    second += mode.I + mode.m * mode.L * mode.L;
  }
  const double x_cm = first / m, I_cm = second - m * x_cm * x_cm;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  const Eigen::VectorXd thrust = rigid.derivative(x0, Inputs<double>{0.0, 0.0});
  EXPECT_NEAR(thrust(state_index::kVx), p.body.F / m, 1e-14 * p.body.F / m);
  const double M = 1000.0;
  const Eigen::VectorXd turn = rigid.derivative(x0, Inputs<double>{0.0, M});
  const double theta_ddot = turn(state_index::kThetaDot);
  EXPECT_NEAR(theta_ddot, M / I_cm, 1e-12 * M / I_cm);
  // The mass centre at x_cm: its transverse acceleration v_z_dot - x_cm theta_ddot (body axes,
  // at rest) is zero.
  EXPECT_NEAR(turn(state_index::kVz) - x_cm * theta_ddot, 0.0, 1e-12 * std::abs(x_cm * theta_ddot));
  EXPECT_EQ(rigid.state_names().size(), 4u);
  EXPECT_THROW(rigid.check_state(Eigen::VectorXd::Zero(8)), std::invalid_argument);
  // Flown like any plant (a plant with no slosh coordinates and no shared workspace): a PD law
  // written for the sloshing vehicle's state settles the frozen vehicle's attitude.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  x(state_index::kVx) = 3000.0;
  x(state_index::kTheta) = 0.05;
  const PdAttitude pd = PdAttitude::tuned(v, rigid.vehicle_state(x), 1.0, 0.7);
  SimulationOptions o;
  o.cvode.stop_time = 30.0;
  const Trajectory tr = simulate(rigid, OnFrozenFuel(rigid, pd), x, o);
  EXPECT_EQ(tr.names.size(), 4u);
  EXPECT_EQ(tr.max_abs_slosh, 0.0);
  EXPECT_LT(std::abs(tr.x.back()(state_index::kTheta)), 1e-3 * 0.05);
}

}  // namespace
}  // namespace slosh
