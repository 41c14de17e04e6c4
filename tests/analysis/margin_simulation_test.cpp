// SPDX-License-Identifier: MIT
// The phase margin checked against nonlinear simulation: a gimbal delay of PM / omega_c (a Pade
// approximant, PadeDelay) makes the closed loop neutrally stable at omega_c; 10 % less delay
// decays, 10 % more grows.
#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/plants/pade_delay.hpp"
#include "slosh/sample_models.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

TEST(PadeDelay, ApproximatesTheDelay) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const std::vector<double> c1 = pade_coefficients(1);
  EXPECT_EQ(c1[1], 0.5);  // (1 - s tau / 2) / (1 + s tau / 2)
  const std::vector<double> c4 = pade_coefficients(4);
  EXPECT_DOUBLE_EQ(c4[4], 1.0 / 1680.0);  // 4! 4! / (8! 4! 0!) = 1/1680
  const PadeDelay d(v, 0.75, 4);
  EXPECT_EQ(d.state_size(), 10);
  EXPECT_EQ(d.state_names().back(), "delay_4");
  for (double w : {0.01, 0.5, 1.0, 1.5, 2.0}) {  // omega tau up to 1.5
    const std::complex<double> exact = std::exp(std::complex<double>(0.0, -w * 0.75));
    EXPECT_LT(std::abs(d.transfer(w) - exact), 2e-6) << w;  // (omega tau)^9 / 1e7 at order 4
  }
  EXPECT_THROW(PadeDelay(v, 0.0), std::invalid_argument);
  EXPECT_THROW(PadeDelay(v, 1.0, 9), std::invalid_argument);
}

/// Growth of the oscillation per period: ratio of the largest |theta - theta_mean| in the last
/// two windows of `periods` periods each.
double growth_per_period(const Trajectory& tr, double period, double periods) {
  const double t_end = tr.t.back(), span = periods * period;
  auto peak = [&](double a, double b) {
    double m = 0.0;
    for (std::size_t k = 0; k < tr.size(); ++k)
      if (tr.t[k] >= a && tr.t[k] < b) m = std::max(m, std::abs(tr.x[k](state_index::kTheta)));
    return m;
  };
  const double late = peak(t_end - span, t_end), early = peak(t_end - 2.0 * span, t_end - span);
  return std::pow(late / early, 1.0 / periods);
}

/// Simulates `policy` on `plant` from `x0` with theta = 1e-4 rad (small amplitude: the linear
/// analysis applies) for 30 periods and returns the growth per period.
template <class Plant, class P>
double small_amplitude_growth(const Plant& plant, const P& policy, Eigen::VectorXd x0,
                              double period) {
  x0(state_index::kTheta) = 1e-4;
  SimulationOptions o;
  o.cvode.stop_time = 30.0 * period;
  o.cvode.rtol = 1e-10;
  o.cvode.atol = 1e-14;
  o.cvode.output = OutputGrid{.dt = period / 40.0, .count = 0};
  return growth_per_period(simulate(plant, policy, x0, o), period, 5.0);
}

TEST(LoopMargins, DelayOfPhaseMarginOverCrossoverIsNeutral) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const LqrPolicy policy(samples::pendulum_lqr_design(v));
  Eigen::VectorXd x = samples::pendulum_lqr_reference();
  const LoopMargins m =
      loop_margins(loop_transfer(loop_at_actuator_state_space(v, policy, x), InputChannel::kDelta));
  ASSERT_TRUE(m.classical_defined);
  const double tau = m.delay_margin, period = 2.0 * 3.141592653589793 / m.phase_margin_omega;
  auto growth = [&](double delay) {
    const PadeDelay plant(v, delay, 6);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(plant.state_size());
    x0.head(6) = x;
    return small_amplitude_growth(plant, policy, x0, period);
  };
  const double at = growth(tau), less = growth(0.9 * tau), more = growth(1.1 * tau);
  std::cout << "delay margin " << tau << " s at " << m.phase_margin_omega
            << " rad/s; amplitude growth per period at 0.9, 1.0, 1.1 x the delay margin: " << less
            << ", " << at << ", " << more << '\n';
  EXPECT_LT(less, 0.99);  // 10 % less delay: decays
  EXPECT_GT(more, 1.01);  // 10 % more: grows
  // At the delay margin the slowest pair sits on the imaginary axis: amplitude kept to within
  // a fifth of the change that 10 % of delay makes.
  EXPECT_LT(std::abs(at - 1.0), 0.2 * std::min(1.0 - less, more - 1.0))
      << "growth per period: " << less << " / " << at << " / " << more;
}

// The gain margin checked the same way: with a gimbal delay of half the delay margin the loop
// has a phase crossover (a finite gain margin, from the linearization of the delayed plant); the
// gimbal channel's gain raised by it makes the closed loop neutrally stable at the
// phase-crossover frequency, 10 % less decays and 10 % more grows.
TEST(LoopMargins, GainRaisedByTheGainMarginIsNeutral) {
  const auto v = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  const LqrPolicy policy(samples::pendulum_lqr_design(v));
  const Eigen::VectorXd x = samples::pendulum_lqr_reference();
  const double tau = 0.5 * loop_margins(loop_transfer(loop_at_actuator_state_space(v, policy, x),
                                                      InputChannel::kDelta))
                               .delay_margin;
  const PadeDelay plant(v, tau, 6);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(plant.state_size());
  x0.head(6) = x;
  const LoopMargins m = loop_margins(
      loop_transfer(loop_at_actuator_state_space(plant, policy, x0), InputChannel::kDelta));
  ASSERT_TRUE(m.classical_defined) << m.undefined_reason;
  ASSERT_TRUE(std::isfinite(m.gain_margin));
  ASSERT_GT(m.gain_margin, 1.0);
  const double period = 2.0 * 3.141592653589793 / m.gain_margin_omega;
  auto growth = [&](double k) {
    // The gimbal channel's gain times k; the moment channel as designed.
    const auto scaled = [&policy, k](double t, const auto& xs) {
      auto u = policy(t, xs);
      u.delta *= k;
      return u;
    };
    return small_amplitude_growth(plant, scaled, x0, period);
  };
  const double at = growth(m.gain_margin), less = growth(0.9 * m.gain_margin),
               more = growth(1.1 * m.gain_margin);
  std::cout << "gain margin " << m.gain_margin << " at " << m.gain_margin_omega
            << " rad/s (gimbal delay " << tau
            << " s); growth per period at 0.9, 1.0, 1.1 x the gain margin: " << less << ", " << at
            << ", " << more << '\n';
  EXPECT_LT(less, 0.99);
  EXPECT_GT(more, 1.01);
  EXPECT_LT(std::abs(at - 1.0), 0.2 * std::min(1.0 - less, more - 1.0));
}

}  // namespace
}  // namespace slosh
