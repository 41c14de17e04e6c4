// SPDX-License-Identifier: MIT
// Independent second derivation: the quasi-velocity Lagrange equations (3.1)-(3.3), formed by
// nested automatic differentiation of the kinetic energy alone (written here from the thesis
// formulas (3.14) and (4.9), not from the library's assembler), vanish for the accelerations
// the model returns.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/sample_models.hpp"

namespace slosh {
namespace {

// Inner dual number: value and time derivative. Outer: gradient over the variables
// [v_x, v_z, theta_dot, eta_1..N, eta_dot_1..N], each entry itself a time dual.
using Dt = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
using Grad = Eigen::AutoDiffScalar<Eigen::Matrix<Dt, Eigen::Dynamic, 1>>;

// Kinetic energy (3.14), with b = h1, h0 = L0, h_n = L_n, without assuming (3.5).
template <class S>
S kinetic_mass_spring(const MassSpringParameters& p, const S& vx, const S& vz, const S& w,
                      const std::vector<S>& s, const std::vector<S>& sd) {
  const double m = p.body.m, h1 = p.body.h1, m0 = p.fixed.m0, L0 = p.fixed.L0;
  S T = 0.5 * m * (vx * vx + (vz + h1 * w) * (vz + h1 * w)) +
        0.5 * m0 * (vx * vx + (vz - L0 * w) * (vz - L0 * w)) +
        0.5 * (p.body.I + p.fixed.I0) * w * w;
  for (std::size_t n = 0; n < s.size(); ++n) {
    const auto& q = p.modes[n];
    const S ux = vx + s[n] * w, uz = vz - q.L * w + sd[n];
    T += 0.5 * q.m * (ux * ux + uz * uz) + 0.5 * q.I * w * w;
  }
  return T;
}

// Kinetic energy (4.9), generalized to N pendulums hinged at x = b_n and a fixed mass.
template <class S>
S kinetic_pendulum(const PendulumParameters& p, const S& vx, const S& vz, const S& w,
                   const std::vector<S>& psi, const std::vector<S>& psid) {
  using std::cos;
  using std::sin;
  const double m = p.body.m, h1 = p.body.h1, m0 = p.fixed.m0, L0 = p.fixed.L0;
  S T = 0.5 * m * (vx * vx + (vz + h1 * w) * (vz + h1 * w)) +
        0.5 * m0 * (vx * vx + (vz - L0 * w) * (vz - L0 * w)) +
        0.5 * (p.body.I + p.fixed.I0) * w * w;
  for (std::size_t n = 0; n < psi.size(); ++n) {
    const auto& q = p.pendulums[n];
    const S ux = vx + q.a * (w + psid[n]) * sin(psi[n]);
    const S uz = vz - w * q.b + q.a * (w + psid[n]) * cos(psi[n]);
    T += 0.5 * q.m * (ux * ux + uz * uz) + 0.5 * q.I * (w + psid[n]) * (w + psid[n]);
  }
  return T;
}

// Residual of (3.1)-(3.3): given the state x, its derivative xd, the generalized forces of
// the element coordinates Qeta (spring, damper) and the thrust inputs.
template <class KineticFn>
Eigen::VectorXd residual(KineticFn&& T_of, const RigidBody& body, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& xd, const Eigen::VectorXd& Qeta,
                         const Inputs<double>& u) {
  const Eigen::Index N = (x.size() - 4) / 2, nv = 3 + 2 * N;
  // Variable i with value and time derivative, seeded as the i-th gradient direction.
  auto var = [&](Eigen::Index i, double value, double rate) {
    Eigen::Matrix<Dt, Eigen::Dynamic, 1> d(nv);
    for (Eigen::Index j = 0; j < nv; ++j)
      d(j) = Dt(j == i ? 1.0 : 0.0, Eigen::Matrix<double, 1, 1>::Zero());
    Eigen::Matrix<double, 1, 1> r;
    r << rate;
    return Grad(Dt(value, r), d);
  };
  const Grad vx = var(0, x(0), xd(0)), vz = var(1, x(1), xd(1)), w = var(2, x(3), xd(3));
  std::vector<Grad> eta, etad;
  for (Eigen::Index n = 0; n < N; ++n) {
    eta.push_back(var(3 + n, x(4 + n), xd(4 + n)));
    etad.push_back(var(3 + N + n, x(4 + N + n), xd(4 + N + n)));
  }
  const Grad T = T_of(vx, vz, w, eta, etad);
  auto dT = [&](Eigen::Index i) { return T.derivatives()(i).value(); };            // dT/dq_i
  auto ddt = [&](Eigen::Index i) { return T.derivatives()(i).derivatives()(0); };  // d/dt dT/dq_i
  Eigen::VectorXd r(3 + N);
  const double F = body.F, thd = x(3);
  r(0) = ddt(0) + thd * dT(1) - F * std::cos(u.delta);
  r(1) = ddt(1) - thd * dT(0) - F * std::sin(u.delta);
  r(2) = ddt(2) + x(1) * dT(0) - x(0) * dT(1) - (u.M + F * (body.h1 + body.h2) * std::sin(u.delta));
  for (Eigen::Index n = 0; n < N; ++n) r(3 + n) = ddt(3 + N + n) - dT(3 + n) - Qeta(n);
  return r;
}

TEST(LagrangianResidual, MassSpringFourModes) {
  const auto p = samples::four_mass(true, 2450.0);
  const auto v = make_vehicle(p);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 0.4);
    const Inputs<double> u{0.3 * uni(rng), 100.0 * uni(rng)};
    const Eigen::VectorXd xd = v.derivative(x, u);
    Eigen::VectorXd Q(4);
    for (int n = 0; n < 4; ++n) Q(n) = -p.modes[n].k * x(4 + n) - p.modes[n].c * x(8 + n);
    auto T = [&](const auto&... a) { return kinetic_mass_spring(p, a...); };
    const Eigen::VectorXd r = residual(T, p.body, x, xd, Q, u);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * p.body.F) << r.transpose();
  }
}

TEST(LagrangianResidual, PendulumsOffCentreWithFixedMass) {
  const auto p = samples::three_pendulums(true, 2300.0);
  const auto v = make_vehicle(p);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 1.5);
    const Inputs<double> u{0.3 * uni(rng), 100.0 * uni(rng)};
    const Eigen::VectorXd xd = v.derivative(x, u);
    Eigen::VectorXd Q(3);
    for (int n = 0; n < 3; ++n) Q(n) = -p.pendulums[n].epsilon * x(7 + n);
    auto T = [&](const auto&... a) { return kinetic_pendulum(p, a...); };
    const Eigen::VectorXd r = residual(T, p.body, x, xd, Q, u);
    EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * p.body.F) << r.transpose();
  }
}

// The residual is sensitive: a wrong acceleration is caught.
TEST(LagrangianResidual, DetectsAWrongAcceleration) {
  const auto p = samples::four_mass(true, 2450.0);
  const auto v = make_vehicle(p);
  std::mt19937 rng(31);
  const Eigen::VectorXd x = samples::random_state(v.mode_count(), rng, 0.4);
  Eigen::VectorXd xd = v.derivative(x, Inputs<double>{});
  xd(3) += 1e-3;  // perturb theta_ddot
  Eigen::VectorXd Q(4);
  for (int n = 0; n < 4; ++n) Q(n) = -p.modes[n].k * x(4 + n) - p.modes[n].c * x(8 + n);
  auto T = [&](const auto&... a) { return kinetic_mass_spring(p, a...); };
  const Eigen::VectorXd r = residual(T, p.body, x, xd, Q, Inputs<double>{});
  EXPECT_GT(r.cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace slosh
