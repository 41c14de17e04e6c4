// SPDX-License-Identifier: MIT
// Linearized slosh frequencies against their closed forms (docs/theory.md, "Linear modes").
#include <algorithm>
#include <cmath>
#include <complex>
#include <span>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "slosh/core/linearize.hpp"
#include "slosh/sample_models.hpp"

namespace slosh {
namespace {

// Eigenvalues of the linearization at rest (v_x given) over [v_z, theta, theta_dot, eta, eta_dot]
// with positive imaginary part, sorted by it.
template <class V>
std::vector<std::complex<double>> oscillatory_poles(const V& v, double vx) {
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(v.state_size());
  x0(0) = vx;
  std::vector<Eigen::Index> states;
  for (Eigen::Index i = 1; i < v.state_size(); ++i) states.push_back(i);
  const auto lm = linearize(v, x0, Inputs<double>{}, states, std::span<const InputChannel>{});
  Eigen::EigenSolver<Eigen::MatrixXd> es(lm.A);
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    if (es.eigenvalues()(i).imag() > 1e-9) out.push_back(es.eigenvalues()(i));
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  return out;
}

// Damped root with positive imaginary part of J q'' + c q' + k q = 0.
std::complex<double> damped_root(double J, double c, double k) {
  return (-c + std::sqrt(std::complex<double>(c * c - 4.0 * J * k))) / (2.0 * J);
}

// A vehicle far heavier than its fuel (m, I and F scaled by 4e5, so a_x is kept; F = 9.8e8 N
// stays within RigidBody's plausible thrust, 1e9 N) holds its
// slosh elements as if fixed: mass-spring roots of m s'' + c s' + k s = 0, i.e.
// omega_n^2 = k_n / m_n.
constexpr double kHeavy = 4e5;

TEST(LinearModes, MassSpringOnHeavyVehicleGivesSpringFrequencies) {
  auto p = samples::four_mass(true, 2450.0);
  p.body.m *= kHeavy;
  p.body.I *= kHeavy;
  p.body.F *= kHeavy;
  const auto v = make_vehicle<4>(p);
  const auto poles = oscillatory_poles(v, 3000.0);
  ASSERT_EQ(poles.size(), 4u);
  std::vector<std::complex<double>> expected;
  for (const auto& q : p.modes) expected.push_back(damped_root(q.m, q.c, q.k));
  std::sort(expected.begin(), expected.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(poles[i].real(), expected[i].real(), 1e-5 * std::abs(expected[i]));
    EXPECT_NEAR(poles[i].imag(), expected[i].imag(), 1e-5 * std::abs(expected[i]));
  }
}

// The same limit for pendulums: (I_n + m_n a_n^2) psi'' + eps psi' + m_n a_n a_x psi = 0,
// omega_n^2 = m_n a_n a_x / (I_n + m_n a_n^2), a_x = F / (m + m_f), whatever the hinge b_n.
TEST(LinearModes, PendulumOnHeavyVehicleGivesPendulumFrequencies) {
  auto p = samples::three_pendulums(true, 2300.0);
  p.body.m *= kHeavy;
  p.body.I *= kHeavy;
  p.body.F *= kHeavy;
  const auto v = make_vehicle<3>(p);
  const double ax = v.nominal_axial_acceleration();
  const auto poles = oscillatory_poles(v, 3000.0);
  ASSERT_EQ(poles.size(), 3u);
  std::vector<std::complex<double>> expected;
  for (const auto& q : p.pendulums)
    expected.push_back(damped_root(q.I + q.m * q.a * q.a, q.epsilon, q.m * q.a * ax));
  std::sort(expected.begin(), expected.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(poles[i].real(), expected[i].real(), 1e-5 * std::abs(expected[i]));
    EXPECT_NEAR(poles[i].imag(), expected[i].imag(), 1e-5 * std::abs(expected[i]));
  }
}

// Free vehicle, no thrust, one undamped mode: omega^2 = k (M^-1)_ss = k (m_T J - S^2) / det M,
// with the 3x3 mass matrix over (v_z, theta_dot, s_dot) written out by hand:
// m_T = m + m0 + m1, S = m h1 - m0 L0 - m1 L1, J = I + I0 + I1 + m h1^2 + m0 L0^2 + m1 L1^2.
TEST(LinearModes, FreeFreeSingleModeClosedForm) {
  auto p = presets::avum_two_mass().parameters;
  p.body.F = 0.0;
  p.modes.resize(1);
  p.modes[0].c = 0.0;
  const auto v = make_vehicle<1>(p);
  const double m = p.body.m, h1 = p.body.h1, m0 = p.fixed.m0, L0 = p.fixed.L0;
  const double m1 = p.modes[0].m, L1 = p.modes[0].L, k = p.modes[0].k;
  const double mT = m + m0 + m1, S = m * h1 - m0 * L0 - m1 * L1;
  const double J = p.body.I + p.fixed.I0 + p.modes[0].I + m * h1 * h1 + m0 * L0 * L0 + m1 * L1 * L1;
  Eigen::Matrix3d M;
  M << mT, S, m1, S, J, -m1 * L1, m1, -m1 * L1, m1;
  const double omega2 = k * (mT * J - S * S) / M.determinant();
  const auto poles = oscillatory_poles(v, 0.0);
  ASSERT_EQ(poles.size(), 1u);
  EXPECT_NEAR(poles[0].real(), 0.0, 1e-10);
  EXPECT_NEAR(poles[0].imag(), std::sqrt(omega2), 1e-10 * std::sqrt(omega2));
  // And it is stiffer than the mode held fixed, sqrt(k/m1), as a free base must make it.
  EXPECT_GT(poles[0].imag(), std::sqrt(k / m1));
}

// A mass-spring mode with k = m a_x / a at L = b - a (c = eps / a^2, point masses) and a
// pendulum of length a hinged at b are the same linear system: equal vehicle poles with thrust.
// linearize() takes braced lists of states and inputs (issue #26), alone or next to a span,
// and gives what the span form gives; a bad index in a braced list is refused like in a span.
TEST(LinearModes, LinearizeTakesBracedLists) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const Inputs<double> u0{0.01, 5.0};
  const std::vector<Eigen::Index> states{2, 3, 4};
  const std::vector<InputChannel> inputs{InputChannel::kDelta, InputChannel::kMoment};
  const LinearModel ref =
      linearize(v, preset.x0, u0, states, std::span<const InputChannel>(inputs));
  for (const LinearModel& lm :
       {linearize(v, preset.x0, u0, {2, 3, 4}, {InputChannel::kDelta, InputChannel::kMoment}),
        linearize(v, preset.x0, u0, states, {InputChannel::kDelta, InputChannel::kMoment}),
        linearize(v, preset.x0, u0, {2, 3, 4}, std::span<const InputChannel>(inputs))}) {
    EXPECT_EQ(lm.A, ref.A);
    EXPECT_EQ(lm.B, ref.B);
    EXPECT_EQ(lm.states, ref.states);
    EXPECT_EQ(lm.inputs, ref.inputs);
  }
  EXPECT_EQ(ref.B.cols(), 2);
  EXPECT_EQ(linearize(v, preset.x0, u0, {2, 3}, {}).B.cols(), 0);
  EXPECT_THROW((void)linearize(v, preset.x0, u0, {2, 99}, {InputChannel::kDelta}),
               std::invalid_argument);
}

TEST(LinearModes, MassSpringAndPendulumEquivalent) {
  const RigidBody body{600.0, 720.0, 2300.0, 0.3, 0.2};
  const FixedMass fixed{50.0, 4.0, 0.05};
  const double mass = 100.0, a = 0.4, b = 0.1, eps = 0.9;
  const PendulumParameters pp{body, fixed, {{mass, 0.0, a, b, eps}}};
  const auto vp = make_vehicle<1>(pp);
  const double ax = vp.nominal_axial_acceleration();
  const MassSpringParameters mp{body, fixed, {{mass, mass * ax / a, eps / (a * a), b - a, 0.0}}};
  const auto vm = make_vehicle<1>(mp);
  const auto pp_poles = oscillatory_poles(vp, 5000.0);
  const auto mp_poles = oscillatory_poles(vm, 5000.0);
  ASSERT_EQ(pp_poles.size(), 1u);
  ASSERT_EQ(mp_poles.size(), 1u);
  EXPECT_NEAR(pp_poles[0].real(), mp_poles[0].real(), 1e-10);
  EXPECT_NEAR(pp_poles[0].imag(), mp_poles[0].imag(), 1e-10);
  // Coupling with the free vehicle shifts the frequency above the held-fixed sqrt(a_x / a).
  EXPECT_GT(pp_poles[0].imag(), std::sqrt(ax / a) * 0.999);
}

}  // namespace
}  // namespace slosh
