// SPDX-License-Identifier: MIT
// The element contract: a new planar element defined in this file alone plugs into Vehicle,
// linearize() and simulate(), and agrees with the library's own mass-spring element.
//
// ScaledMassSpring is the mass-spring mode of thesis Eq. (3.8) written in another coordinate:
// the dimensionless eta = s / sigma (sigma > 0 a length). The point mass sits at
// (L, sigma eta); the spring force on eta is the virtual work of -k s - c s_dot along
// ds = sigma d(eta): Q_eta = -sigma^2 (k eta + c eta_dot); the energy is k sigma^2 eta^2 / 2 and
// the damper power c sigma^2 eta_dot^2. Nothing else is written: Vehicle derives the mass
// matrix, the coupling and the velocity products from the kinematics. A state of the new
// vehicle maps to the library's by s = sigma eta, s_dot = sigma eta_dot, so energies, the
// state derivative (after the same scaling), the linear modes and whole trajectories must agree.
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <array>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "slosh/core/linearize.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/presets.hpp"

namespace {

/// Parameters of the scaled mass-spring mode: those of MassSpringMode plus the scale sigma.
struct ScaledMassSpringParameters {
  double m = 0.0;      ///< modal mass [kg]
  double k = 0.0;      ///< stiffness [N/m]
  double c = 0.0;      ///< damping [N s/m]
  double L = 0.0;      ///< axial position [m]
  double I = 0.0;      ///< inertia [kg m^2]
  double sigma = 1.0;  ///< coordinate scale: s = sigma eta [m]
};

struct ScaledMassSpring {
  using Parameters = ScaledMassSpringParameters;
  static constexpr int kDof = 1;
  static constexpr std::string_view kName = "eta";
  static constexpr std::array<std::string_view, 1> kNames{kName};
  static std::array<double, 1> inertia_coupling(const Parameters&) { return {0.0}; }

  template <class S>
  static slosh::PointKinematics<S> kinematics(const Parameters& p, const S& eta) {
    return {S(p.L), S(p.sigma * eta), S(0), S(p.sigma), S(0), S(0)};
  }
  template <class S>
  static S generalized_force(const Parameters& p, const S& eta, const S& eta_dot) {
    return -p.sigma * p.sigma * (p.k * eta + p.c * eta_dot);
  }
  template <class S>
  static S potential(const Parameters& p, const S& eta) {
    return 0.5 * p.k * p.sigma * p.sigma * eta * eta;
  }
  template <class S>
  static S dissipation(const Parameters& p, const S& eta_dot) {
    return p.c * p.sigma * p.sigma * eta_dot * eta_dot;
  }
  static double mass(const Parameters& p) { return p.m; }
  static double inertia(const Parameters& p) { return p.I; }
  static double rest_x(const Parameters& p) { return p.L; }
  static void validate(const Parameters& p, long n) {
    slosh::validate(slosh::MassSpringMode{p.m, p.k, p.c, p.L, p.I}, n);
    slosh::require_positive(slosh::indexed("modes", n) + ".sigma", p.sigma);
  }
};

static_assert(slosh::SloshElement<ScaledMassSpring>);
static_assert(!slosh::SloshElement<slosh::MassSpringMode>);  // a parameter set is no element

constexpr int kN = 2;
using Reference = slosh::MassSpringVehicle<kN>;
using Scaled = slosh::Vehicle<ScaledMassSpring, kN>;
const double kSigma[kN] = {0.25, 4.0};  // one scale below 1 m, one above

Scaled make_scaled(const slosh::MassSpringParameters& p) {
  std::vector<ScaledMassSpringParameters> modes;
  for (std::size_t n = 0; n < p.modes.size(); ++n) {
    const auto& q = p.modes[n];
    modes.push_back({q.m, q.k, q.c, q.L, q.I, kSigma[n]});
  }
  return Scaled(p.body, p.fixed, modes, /*fixed_required=*/true);
}

// s = sigma eta: the diagonal map from the scaled state to the library's.
Eigen::VectorXd to_reference(const Eigen::VectorXd& x) {
  Eigen::VectorXd y = x;
  for (int n = 0; n < kN; ++n) {
    y(slosh::state_index::eta(n)) *= kSigma[n];
    y(slosh::state_index::eta_dot(kN, n)) *= kSigma[n];
  }
  return y;
}
Eigen::VectorXd from_reference(const Eigen::VectorXd& y) {
  Eigen::VectorXd x = y;
  for (int n = 0; n < kN; ++n) {
    x(slosh::state_index::eta(n)) /= kSigma[n];
    x(slosh::state_index::eta_dot(kN, n)) /= kSigma[n];
  }
  return x;
}

slosh::MassSpringParameters table_3_1() { return slosh::presets::avum_two_mass().parameters; }

Eigen::VectorXd random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(4 + 2 * kN);
  x << 3000.0 + 50.0 * u(rng), 20.0 * u(rng), 0.3 * u(rng), 0.2 * u(rng), 0.4 * u(rng),
      0.05 * u(rng), 0.3 * u(rng), 0.02 * u(rng);
  return x;
}

TEST(CustomElement, EnergyAndEquationsOfMotionMatchTheLibraryElement) {
  const auto p = table_3_1();
  const Reference ref = slosh::make_vehicle<kN>(p);
  const Scaled scaled = make_scaled(p);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = random_state(rng);
    const Eigen::VectorXd y = to_reference(x);
    const slosh::Inputs<double> u{0.02 * (trial % 5 - 2), 50.0 * (trial % 3 - 1)};
    EXPECT_NEAR(scaled.energy(x), ref.energy(y), 1e-12 * ref.energy(y)) << "trial " << trial;
    EXPECT_NEAR(scaled.dissipation_power(x), ref.dissipation_power(y),
                1e-12 * (1.0 + ref.dissipation_power(y)));
    // d/dt (sigma eta) = s_dot: the scaled derivative maps onto the library's.
    const Eigen::VectorXd dx = to_reference(scaled.derivative(x, u));
    const Eigen::VectorXd dy = ref.derivative(y, u);
    for (Eigen::Index i = 0; i < dy.size(); ++i)
      EXPECT_NEAR(dx(i), dy(i), 1e-9 * (1.0 + std::abs(dy(i)))) << "trial " << trial << " i " << i;
    // Mass matrices are congruent: M_scaled = T^T M_ref T with T = diag(1, 1, 1, sigma_n).
    const Eigen::MatrixXd Ms = scaled.mass_matrix(x);
    Eigen::VectorXd t = Eigen::VectorXd::Ones(3 + kN);
    for (int n = 0; n < kN; ++n) t(3 + n) = kSigma[n];
    const Eigen::MatrixXd Mr = t.asDiagonal() * ref.mass_matrix(y) * t.asDiagonal();
    EXPECT_LE((Ms - Mr).norm(), 1e-12 * Mr.norm());
  }
}

// Poles of the linearization at the thesis operating point (v_x = 3000 m/s, at rest) are
// invariant under the change of coordinates.
TEST(CustomElement, LinearModesMatchTheLibraryElement) {
  const auto p = table_3_1();
  const Reference ref = slosh::make_vehicle<kN>(p);
  const Scaled scaled = make_scaled(p);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4 + 2 * kN);
  x0(0) = 3000.0;
  std::vector<Eigen::Index> states;
  for (Eigen::Index i = 1; i < x0.size(); ++i) states.push_back(i);
  const slosh::InputChannel inputs[] = {slosh::InputChannel::kDelta};
  auto poles = [&](const auto& v) {
    const auto lm = slosh::linearize(v, x0, slosh::Inputs<double>{}, states, inputs);
    const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(lm.A).eigenvalues();
    std::vector<std::complex<double>> out(e.data(), e.data() + e.size());
    std::sort(out.begin(), out.end(), [](auto a, auto b) {
      return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() < b.real();
    });
    return out;
  };
  const auto ps = poles(scaled), pr = poles(ref);
  ASSERT_EQ(ps.size(), pr.size());
  int oscillatory = 0;
  for (std::size_t i = 0; i < pr.size(); ++i) {
    EXPECT_NEAR(std::abs(ps[i] - pr[i]), 0.0, 1e-8 * (1.0 + std::abs(pr[i]))) << "pole " << i;
    if (pr[i].imag() > 1e-6) ++oscillatory;
  }
  EXPECT_EQ(oscillatory, kN);  // the two slosh modes
}

// Through simulate(): 100 s of the thesis state with a constant gimbal angle, BDF with the AD
// Jacobian; both runs agree to the integrator tolerance after the change of coordinates.
TEST(CustomElement, SimulatesLikeTheLibraryElement) {
  const auto preset = slosh::presets::avum_two_mass();
  const Reference ref = slosh::make_vehicle<kN>(preset.parameters);
  const Scaled scaled = make_scaled(preset.parameters);
  slosh::SimulationOptions opt;
  opt.cvode.stop_time = 100.0;
  opt.cvode.rtol = 1e-10;
  opt.cvode.atol = 1e-12;
  const slosh::FixedInputs policy{0.002, 5.0};
  const auto tr = slosh::simulate(ref, policy, preset.x0, opt);
  const auto ts = slosh::simulate(scaled, policy, from_reference(preset.x0), opt);
  ASSERT_EQ(ts.names[4], "eta_1");  // the element's kName names its columns
  const Eigen::VectorXd yr = tr.x.back();
  const Eigen::VectorXd ys = to_reference(ts.x.back());
  ASSERT_DOUBLE_EQ(tr.t.back(), ts.t.back());
  for (Eigen::Index i = 0; i < yr.size(); ++i)
    EXPECT_NEAR(ys(i), yr(i), 1e-6 * (1.0 + std::abs(yr(i)))) << "state " << i;
}

TEST(CustomElement, ValidationNamesTheNewField) {
  auto p = table_3_1();
  std::vector<ScaledMassSpringParameters> modes;
  for (const auto& q : p.modes) modes.push_back({q.m, q.k, q.c, q.L, q.I, 1.0});
  modes[1].sigma = -2.0;
  try {
    const Scaled bad(p.body, p.fixed, modes, true);
    FAIL() << "a negative sigma was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("modes[1].sigma = -2"), std::string::npos) << e.what();
  }
}

}  // namespace
