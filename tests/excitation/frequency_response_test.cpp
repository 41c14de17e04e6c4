// SPDX-License-Identifier: MIT
// Chapter-2 frequency responses: the AD-linearized tank against the corrected Lagrange
// equations and closed forms, the zero-damping and low-frequency limits, resonance peaks,
// reciprocity, the mass-spring/pendulum equivalence, and the printed misprints.
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "slosh/excitation/frequency_response.hpp"
#include "slosh/sample_models.hpp"
#include "support/eigen_assertions.hpp"

namespace slosh::excitation {
namespace {

using slosh::test::rel_err;

constexpr Axis kAxes[] = {Axis::kLateral, Axis::kPitch};

// The linear model evaluated at a random point (q, q_dot, u, u_dot, u_ddot): the coordinate
// accelerations and the outputs [F_x, M_y].
struct LinearPoint {
  Eigen::VectorXd q, qd, qdd, u, ud, udd, y;
};

LinearPoint random_point(const LinearTankModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::Index nq = m.coordinates();
  LinearPoint p;
  auto rnd = [&](Eigen::Index n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = U(rng);
    return v;
  };
  p.q = rnd(nq);
  p.qd = rnd(nq);
  p.u = rnd(2);
  p.ud = rnd(2);
  p.udd = rnd(2);
  p.qdd = m.M.lu().solve(m.F0 * p.u + m.F1 * p.ud + m.F2 * p.udd - m.C * p.qd - m.K * p.q);
  p.y = m.Gq * p.q + m.Gv * p.qd + m.G0 * p.u + m.G1 * p.ud + m.G2 * p.udd;
  return p;
}

// ---------------------------------------------------------------------------------------------
// The AD-linearized model is the (corrected) Lagrange equations of chapter 2.
// ---------------------------------------------------------------------------------------------

TEST(ExcitationLinearModel, MassSpringMatchesCorrectedLagrangeEquations) {
  const MassSpringTankParameters p = samples::mass_spring_tank_with_disc();
  const LinearTankModel m = linear_model(MassSpringTank(p));
  ASSERT_EQ(m.coordinates(), 3);
  const double g = p.g;
  // Rows of (2.6) and (2.8): M, C, K and the forcing, coefficient by coefficient.
  for (Eigen::Index n = 0; n < 2; ++n) {
    const auto& md = p.modes[static_cast<std::size_t>(n)];
    EXPECT_NEAR(m.M(n, n), md.m, 1e-12);
    EXPECT_NEAR(m.C(n, n), md.c, 1e-12);
    EXPECT_NEAR(m.K(n, n), md.k, 1e-9);
    EXPECT_NEAR(m.F0(n, 1), md.m * g, 1e-9);       // + m_n g psi
    EXPECT_NEAR(m.F2(n, 0), -md.m, 1e-12);         // - m_n x_ddot
    EXPECT_NEAR(m.F2(n, 1), -md.m * md.L, 1e-12);  // - m_n L_n psi_ddot
  }
  EXPECT_NEAR(m.M(2, 2), p.disc.I_d, 1e-12);
  EXPECT_NEAR(m.C(2, 2), p.disc.c_d, 1e-12);
  EXPECT_NEAR(m.K(2, 2), 0.0, 1e-12);
  EXPECT_NEAR(m.F2(2, 1), -p.disc.I_d, 1e-12);
  const Eigen::MatrixXd offdiag_M = m.M - Eigen::MatrixXd(m.M.diagonal().asDiagonal());
  EXPECT_LT(offdiag_M.norm(), 1e-12);
  EXPECT_LT(m.F1.norm(), 1e-12);

  // (2.5) and the corrected (2.7) hold at random points of the linear model.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const LinearPoint z = random_point(m, rng);
    const double xdd = z.udd(0), psi = z.u(1), pdd = z.udd(1);
    double minus_fx = p.m0 * (xdd - p.L0 * pdd);
    double my = p.I0 * pdd - p.m0 * p.L0 * (xdd - p.L0 * pdd) + g * psi * p.m0 * p.L0 +
                p.disc.I_d * (pdd + z.qdd(2));
    for (Eigen::Index n = 0; n < 2; ++n) {
      const auto& md = p.modes[static_cast<std::size_t>(n)];
      const double lat = z.qdd(n) + xdd + md.L * pdd;
      minus_fx += md.m * lat;
      my += md.m * md.L * lat - g * psi * md.m * md.L - g * md.m * z.q(n);
    }
    EXPECT_NEAR(z.y(0), -minus_fx, 1e-9 * (1.0 + std::abs(minus_fx)));
    EXPECT_NEAR(z.y(1), my, 1e-9 * (1.0 + std::abs(my)));
  }
}

TEST(ExcitationLinearModel, PendulumMatchesCorrectedLagrangeEquations) {
  const PendulumTankParameters p = samples::three_pendulum_tank();
  const LinearTankModel m = linear_model(PendulumTank(p));
  ASSERT_EQ(m.coordinates(), 3);
  const double g = p.g, z0 = 0.5 * p.h - p.L0;
  for (Eigen::Index n = 0; n < 3; ++n) {
    const auto& pd = p.pendulums[static_cast<std::size_t>(n)];
    const double zn = 0.5 * p.h - pd.L - pd.a;  // bob at rest
    EXPECT_NEAR(m.M(n, n), pd.m * pd.a * pd.a, 1e-12);
    EXPECT_NEAR(m.C(n, n), pd.epsilon, 1e-12);
    EXPECT_NEAR(m.K(n, n), pd.m * g * pd.a, 1e-9);
    EXPECT_NEAR(m.F0(n, 1), pd.m * g * pd.a,
                1e-9);  // + m_n g a_n psi: (psi_n - psi), not (psi + psi_n)
    EXPECT_NEAR(m.F2(n, 0), -pd.m * pd.a, 1e-12);
    EXPECT_NEAR(m.F2(n, 1), -pd.m * pd.a * zn, 1e-12);
  }
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const LinearPoint z = random_point(m, rng);
    const double xdd = z.udd(0), psi = z.u(1), pdd = z.udd(1);
    // (2.24) and the corrected (2.25).
    double minus_fx = p.m0 * (xdd + z0 * pdd);
    double my = p.m0 * z0 * (xdd + z0 * pdd) + p.I0 * pdd - g * p.m0 * z0 * psi;
    for (Eigen::Index n = 0; n < 3; ++n) {
      const auto& pd = p.pendulums[static_cast<std::size_t>(n)];
      const double zn = 0.5 * p.h - pd.L - pd.a;
      const double lat = zn * pdd + pd.a * z.qdd(n) + xdd;
      minus_fx += pd.m * lat;
      my += pd.m * zn * lat - g * pd.m * (zn * psi + pd.a * z.q(n));
    }
    EXPECT_NEAR(z.y(0), -minus_fx, 1e-9 * (1.0 + std::abs(minus_fx)));
    EXPECT_NEAR(z.y(1), my, 1e-9 * (1.0 + std::abs(my)));
  }
}

TEST(ExcitationLinearModel, NaturalFrequencies) {
  const MassSpringTankParameters ms = samples::mass_spring_tank_with_disc();
  const Eigen::VectorXd wm = natural_frequencies(linear_model(MassSpringTank(ms)));
  ASSERT_EQ(wm.size(), 2);  // the free disc angle has no natural frequency
  EXPECT_NEAR(wm(0), std::sqrt(1174.0 / 195.0), 1e-12);
  EXPECT_NEAR(wm(1), std::sqrt(120.0 / 6.5), 1e-12);
  const PendulumTankParameters pp = samples::three_pendulum_tank();
  const Eigen::VectorXd wp = natural_frequencies(linear_model(PendulumTank(pp)));
  ASSERT_EQ(wp.size(), 3);
  EXPECT_NEAR(wp(0), std::sqrt(9.81 / 0.9), 1e-12);
  EXPECT_NEAR(wp(1), std::sqrt(9.81 / 0.35), 1e-12);
  EXPECT_NEAR(wp(2), std::sqrt(9.81 / 0.15), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Undamped closed forms (corrected) = the undamped AD frequency response.
// ---------------------------------------------------------------------------------------------

template <class Params>
void expect_closed_forms_match(const Params& p) {
  const LinearTankModel m = linear_model(
      PrescribedMotionTank<std::conditional_t<std::is_same_v<Params, MassSpringTankParameters>,
                                              MassSpringElement, PendulumElement>>(p));
  const Eigen::VectorXd wn = natural_frequencies(m);
  std::vector<double> omegas;
  for (double r : {0.05, 0.3, 0.7, 0.93, 1.08, 1.4, 2.1, 3.3}) omegas.push_back(r * wn(0));
  for (double r : {0.95, 1.04, 1.7}) omegas.push_back(r * wn(wn.size() - 1));
  for (Axis axis : kAxes) {
    for (double w : omegas) {
      const FrequencyResponse fr = frequency_response(m, axis, w);
      const closed_form::UndampedResponse cf = closed_form::undamped(p, axis, w);
      ASSERT_EQ(cf.q.size(), fr.q.size());
      for (Eigen::Index k = 0; k < cf.q.size(); ++k) {
        EXPECT_LT(rel_err(fr.q(k), cf.q(k)), 1e-10)
            << "axis " << int(axis) << " Omega " << w << " q" << k;
      }
      EXPECT_LT(rel_err(fr.F_x, cf.F_x), 1e-10) << "axis " << int(axis) << " Omega " << w;
      EXPECT_LT(rel_err(fr.M_y, cf.M_y), 1e-10) << "axis " << int(axis) << " Omega " << w;
      EXPECT_LT(std::abs(fr.F_x.imag()), 1e-9 * std::abs(fr.F_x));  // undamped: in phase
    }
  }
}

TEST(ExcitationClosedForms, UndampedMassSpringMatchesLinearModel) {
  expect_closed_forms_match(samples::mass_spring_tank_with_disc(0.0));
  expect_closed_forms_match(avum_mass_spring_tank(0.0));
}

TEST(ExcitationClosedForms, UndampedPendulumMatchesLinearModel) {
  expect_closed_forms_match(samples::three_pendulum_tank(0.0));
  expect_closed_forms_match(avum_pendulum_tank(0.0));
}

// The damped response tends to the undamped closed form, with an error proportional to the
// damping (the first-order change is i Omega C).
template <class Params, class Make>
void expect_zero_damping_limit(Make make) {
  using Element = std::conditional_t<std::is_same_v<Params, MassSpringTankParameters>,
                                     MassSpringElement, PendulumElement>;
  const Params undamped = make(0.0);
  const Eigen::VectorXd wn =
      natural_frequencies(linear_model(PrescribedMotionTank<Element>(undamped)));
  const double omegas[] = {0.6 * wn(0), 0.5 * (wn(0) + wn(1)), 1.5 * wn(wn.size() - 1)};
  for (Axis axis : kAxes) {
    for (double w : omegas) {
      const closed_form::UndampedResponse cf = closed_form::undamped(undamped, axis, w);
      std::vector<double> err;
      const std::vector<double> scales = {1e-1, 1e-2, 1e-3, 1e-4};
      for (double s : scales) {
        const FrequencyResponse fr =
            frequency_response(linear_model(PrescribedMotionTank<Element>(make(s))), axis, w);
        double e = std::max(rel_err(fr.F_x, cf.F_x), rel_err(fr.M_y, cf.M_y));
        for (Eigen::Index k = 0; k < cf.q.size(); ++k) e = std::max(e, rel_err(fr.q(k), cf.q(k)));
        err.push_back(e);
      }
      for (std::size_t k = 1; k < err.size(); ++k) {
        // error / damping is constant to first order: successive ratios of 10 (+-10 %)
        EXPECT_NEAR(err[k - 1] / err[k], 10.0, 1.0)
            << "axis " << int(axis) << " Omega " << w << " scales " << scales[k - 1] << ", "
            << scales[k];
      }
      EXPECT_LT(err.back(), 5e-3) << "axis " << int(axis) << " Omega " << w;
      std::printf(
          "[ measured ] axis %d Omega %.4f: error at damping scales 1e-1..1e-4 = %.3e %.3e %.3e "
          "%.3e\n",
          int(axis), w, err[0], err[1], err[2], err[3]);
    }
  }
}

TEST(ExcitationClosedForms, DampedTendsToUndampedLinearlyInDamping) {
  expect_zero_damping_limit<MassSpringTankParameters>(
      [](double s) { return samples::mass_spring_tank_with_disc(s); });
  expect_zero_damping_limit<PendulumTankParameters>(
      [](double s) { return samples::three_pendulum_tank(s); });
}

// ---------------------------------------------------------------------------------------------
// Physical limits.
// ---------------------------------------------------------------------------------------------

TEST(ExcitationLimits, LowFrequencyLateralForceIsRigidFuelMass) {
  const MassSpringTank ms(samples::mass_spring_tank_with_disc());
  const PendulumTank pt(samples::three_pendulum_tank());
  for (const LinearTankModel& m : {linear_model(ms), linear_model(pt)}) {
    const double w1 = natural_frequencies(m)(0);
    double prev = 0.0;
    for (double r : {1e-1, 1e-2, 1e-3}) {
      const double w = r * w1;
      const FrequencyResponse fr = frequency_response(m, Axis::kLateral, w);
      const double dev = std::abs(fr.F_x / (m.fuel_mass * w * w) - 1.0);
      if (r < 1e-1) {
        EXPECT_LT(dev, prev);  // decreasing towards 0
      }
      prev = dev;
    }
    EXPECT_LT(prev, 1e-5);
  }
}

// The peaks of |F_x| (lateral) and |M_y| (pitch) of a lightly damped tank sit at the natural
// frequencies (they move by O(zeta^2)).
TEST(ExcitationLimits, ResonancePeaksAtNaturalFrequencies) {
  const MassSpringTank ms(samples::mass_spring_tank_with_disc(0.002));
  const PendulumTank pt(samples::three_pendulum_tank(0.002));
  for (const LinearTankModel& m : {linear_model(ms), linear_model(pt)}) {
    const Eigen::VectorXd wn = natural_frequencies(m);
    for (Axis axis : kAxes) {
      for (Eigen::Index n = 0; n < wn.size(); ++n) {
        // golden-section search of the peak in [0.97, 1.03] omega_n
        auto mag = [&](double w) {
          const FrequencyResponse fr = frequency_response(m, axis, w);
          return axis == Axis::kLateral ? std::abs(fr.F_x) : std::abs(fr.M_y);
        };
        double a = 0.97 * wn(n), b = 1.03 * wn(n);
        const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
        double c = b - phi * (b - a), d = a + phi * (b - a);
        for (int it = 0; it < 80; ++it) {
          if (mag(c) > mag(d)) {
            b = d;
          } else {
            a = c;
          }
          c = b - phi * (b - a);
          d = a + phi * (b - a);
        }
        const double peak = 0.5 * (a + b);
        EXPECT_NEAR(peak / wn(n), 1.0, 1e-5) << "axis " << int(axis) << " mode " << n + 1;
        // and it is a real peak: well above the response 3 % away
        EXPECT_GT(mag(peak), 5.0 * std::max(mag(0.97 * wn(n)), mag(1.03 * wn(n))));
      }
    }
  }
}

// Maxwell-Betti reciprocity: the generalized forces (Q_x, Q_psi) = (-F_x, M_y) follow from a
// symmetric dynamic stiffness, so M_y per unit x equals -F_x per unit psi.
TEST(ExcitationLimits, Reciprocity) {
  const MassSpringTank ms(samples::mass_spring_tank_with_disc());
  const PendulumTank pt(samples::three_pendulum_tank());
  for (const LinearTankModel& m : {linear_model(ms), linear_model(pt)}) {
    for (double w : {0.4, 2.0, 3.1, 4.4, 9.0}) {
      const auto lat = frequency_response(m, Axis::kLateral, w);
      const auto pit = frequency_response(m, Axis::kPitch, w);
      EXPECT_LT(rel_err(lat.M_y, -pit.F_x), 1e-12) << w;
    }
  }
}

// Mass-spring and pendulum tanks with equivalent parameters (k_n = m_n g / a_n,
// c_n = epsilon_n / a_n^2, the mode where the bob rests, the fixed mass at the same place)
// have identical linear responses, with s_n = a_n psi_n.
TEST(ExcitationEquivalence, MassSpringAndPendulumAgree) {
  // Written out by hand here (not with equivalent_pendulum_tank) for one pendulum tank ...
  const PendulumTankParameters pp = samples::three_pendulum_tank();
  MassSpringTankParameters ms;
  ms.m0 = pp.m0;
  ms.I0 = pp.I0;
  ms.L0 = -(0.5 * pp.h - pp.L0);  // m0 at height h/2 - L0 above O, thesis L0 counts downwards
  ms.g = pp.g;
  for (const auto& pd : pp.pendulums) {
    ms.modes.push_back(
        {pd.m, pd.m * pp.g / pd.a, pd.epsilon / (pd.a * pd.a), 0.5 * pp.h - pd.L - pd.a});
  }
  // ... and with the library conversion for the AVUM set at a nonzero tank height.
  const MassSpringTankParameters avum = avum_mass_spring_tank();
  const std::vector<std::pair<MassSpringTankParameters, PendulumTankParameters>> pairs = {
      {ms, pp}, {avum, equivalent_pendulum_tank(avum, 0.9)}, {avum, avum_pendulum_tank()}};
  for (const auto& [m_params, p_params] : pairs) {
    const LinearTankModel a = linear_model(MassSpringTank(m_params));
    const LinearTankModel b = linear_model(PendulumTank(p_params));
    for (Axis axis : kAxes) {
      for (double w : {0.3, 1.9, 2.6, 3.7, 5.0, 8.0, 12.0}) {
        const auto ra = frequency_response(a, axis, w);
        const auto rb = frequency_response(b, axis, w);
        EXPECT_LT(rel_err(ra.F_x, rb.F_x), 1e-10) << "axis " << int(axis) << " Omega " << w;
        EXPECT_LT(rel_err(ra.M_y, rb.M_y), 1e-10) << "axis " << int(axis) << " Omega " << w;
        for (Eigen::Index n = 0; n < ra.q.size(); ++n) {
          const double an = p_params.pendulums[static_cast<std::size_t>(n)].a;
          EXPECT_LT(rel_err(ra.q(n), an * rb.q(n)), 1e-10)
              << "axis " << int(axis) << " Omega " << w;
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The printed closed forms: which hold and which are misprinted (docs/excitation.md, errata).
// ---------------------------------------------------------------------------------------------

TEST(ExcitationErrata, PrintedFormsThatHold) {
  const MassSpringTankParameters ms = avum_mass_spring_tank(0.0);
  const PendulumTankParameters pp = samples::three_pendulum_tank(0.0);
  const LinearTankModel lm = linear_model(MassSpringTank(ms));
  const LinearTankModel lp = linear_model(PendulumTank(pp));
  for (double w : {0.8, 3.0, 7.0}) {
    const auto ml = frequency_response(lm, Axis::kLateral, w);
    const auto mp = frequency_response(lm, Axis::kPitch, w);
    const auto pl = frequency_response(lp, Axis::kLateral, w);
    double fx212 = ms.m0, fx230 = 0.0, mf = pp.m0;
    for (std::size_t n = 0; n < ms.modes.size(); ++n) {
      const auto& md = ms.modes[n];
      const double w2 = md.k / md.m;
      fx212 += md.m + md.m * w * w / (w2 - w * w);  // (2.12)
      EXPECT_LT(rel_err(mp.q(static_cast<Eigen::Index>(n)), (w * w * md.L + ms.g) / (w2 - w * w)),
                1e-10);  // (2.16)
    }
    EXPECT_LT(rel_err(ml.F_x, w * w * fx212), 1e-10);
    for (const auto& pd : pp.pendulums) mf += pd.m;
    for (std::size_t n = 0; n < pp.pendulums.size(); ++n) {
      const auto& pd = pp.pendulums[n];
      const double w2 = pp.g / pd.a;
      EXPECT_LT(rel_err(pl.q(static_cast<Eigen::Index>(n)), w * w / (w2 - w * w) / pd.a),
                1e-10);  // (2.28)
      fx230 += pd.m / mf * w * w / (w2 - w * w);
    }
    EXPECT_LT(rel_err(pl.F_x, mf * w * w * (1.0 + fx230)), 1e-10);  // (2.30)
  }
}

TEST(ExcitationErrata, PrintedFormsThatAreMisprinted) {
  const MassSpringTankParameters ms = avum_mass_spring_tank(0.0);
  const PendulumTankParameters pp = samples::three_pendulum_tank(0.0);
  const LinearTankModel lm = linear_model(MassSpringTank(ms));
  const LinearTankModel lp = linear_model(PendulumTank(pp));
  const double g = ms.g;
  for (double w : {0.8, 3.0, 7.0}) {
    const double W2 = w * w;
    const auto ml = frequency_response(lm, Axis::kLateral, w);
    const auto mp = frequency_response(lm, Axis::kPitch, w);
    // (2.10) printed s_n = m_n X0 Omega^2/(omega^2 - Omega^2): off by the factor m_n.
    const auto& m1 = ms.modes[0];
    const double w12 = m1.k / m1.m;
    EXPECT_GT(rel_err(ml.q(0), m1.m * W2 / (w12 - W2)), 0.5);
    // (2.14) printed, even with s_n read as L_n: +m0 L0 where -m0 L0 belongs.
    // (2.18), (2.20) printed.
    double my214 = ms.m0 * ms.L0, fx218 = ms.m0 * ms.L0, my220 = ms.I0 + ms.m0 * ms.L0 * ms.L0;
    for (const auto& md : ms.modes) {
      const double w2 = md.k / md.m;
      my214 += md.m * (md.L + g / w2) * (1.0 + W2 / (w2 - W2));
      fx218 += md.m * (md.L * W2 + g) * w2 / (w2 - W2);
      my220 += md.m * std::pow(md.L * W2 + g, 2) * w2 / (w2 - W2);
    }
    EXPECT_GT(rel_err(ml.M_y, -W2 * my214), 1e-2) << w;
    EXPECT_GT(rel_err(mp.F_x, W2 * fx218), 1e-2) << w;
    EXPECT_GT(rel_err(mp.M_y, W2 * my220), 1e-2) << w;

    const auto pl = frequency_response(lp, Axis::kLateral, w);
    const auto pq = frequency_response(lp, Axis::kPitch, w);
    const double z0 = 0.5 * pp.h - pp.L0;
    double my232 = pp.m0 * z0, fx236 = pp.m0 * pp.L0,
           my238 = pp.m0 * z0 * z0 + pp.I0 - pp.m0 * g * pp.L0 / W2;
    for (std::size_t n = 0; n < pp.pendulums.size(); ++n) {
      const auto& pd = pp.pendulums[n];
      const double w2 = pp.g / pd.a, zn = 0.5 * pp.h - pd.L - pd.a;
      my232 += pd.m * pd.a + pd.m * (pd.a - g / W2) * W2 / (w2 - W2);
      const double p234 = (zn / pd.a * W2 - w2) / (w2 - W2);
      if (n == 0) {
        EXPECT_GT(rel_err(pq.q(0), p234), 1e-2) << w;  // (2.34): -omega_n^2 for +omega_n^2
      }
      fx236 += pd.m * zn + pd.m * pd.a * (zn / pd.a - w2 / W2) * W2 / (w2 - W2);
      my238 += pd.m * pd.a * zn + pd.m * pd.a * pd.a * (zn / pd.a - w2 / W2) * W2 / (w2 - W2) -
               pd.m * pd.a * (pd.L + pd.a) * w2 / W2;
    }
    EXPECT_GT(rel_err(pl.M_y, -W2 * my232), 1e-2) << w;  // (2.32)
    EXPECT_GT(rel_err(pq.F_x, W2 * fx236), 1e-2) << w;   // (2.36)
    EXPECT_GT(rel_err(pq.M_y, -W2 * my238), 1e-2) << w;  // (2.38)
  }
}

}  // namespace
}  // namespace slosh::excitation
