// SPDX-License-Identifier: MIT
// Sample models: the vehicles, tanks, states and the section 4.2.1 LQR design that the tests, the
// examples and the benchmarks share (in the spirit of Pinocchio's sample-models.hpp). Users may
// take them as starting points; each says where its numbers come from.
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <random>

#include <Eigen/Core>

#include "slosh/control/lqr_policy.hpp"
#include "slosh/core/state.hpp"
#include "slosh/excitation/tank.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"

namespace slosh::samples {

// ---------------------------------------------------------------------------------------------
// Vehicles (pitch-plane rigid body with slosh modes)
// ---------------------------------------------------------------------------------------------

/// Thesis Table 3.2 (four mass-spring modes, presets::avum_four_mass()) with the thrust set to
/// `thrust` [N] and the mode damping c_n of Table 3.2 kept (`damped`) or set to 0 (for energy
/// conservation checks).
inline MassSpringParameters four_mass(bool damped, double thrust) {
  auto p = presets::avum_four_mass().parameters;
  p.body.F = thrust;
  if (!damped) {
    for (auto& m : p.modes) m.c = 0.0;
  }
  return p;
}

/// Test vehicle exercising every term of the general pendulum element: three pendulums with
/// hinges off the tank centre (b_n != 0), a fixed mass with its inertia, and bob inertias I_n
/// (one of them 0, a point mass). Body m = 600 kg, I = 720 kg m^2, h1 = 0.3 m, h2 = 0.2 m, thrust
/// `thrust` [N]; fixed mass 40 kg, 5 kg m^2 at L0 = 0.1 m; pendulums {m, I, a, b, epsilon} =
/// {60 kg, 20 kg m^2, 0.3 m, 0.15 m, 0.8}, {25, 4, 0.2, -0.1, 0.5}, {10, 0, 0.15, 0.05, 0.3}
/// with epsilon [N m s/rad] kept (`damped`) or set to 0.
inline PendulumParameters three_pendulums(bool damped, double thrust) {
  PendulumParameters p;
  p.body = {600.0, 720.0, thrust, 0.3, 0.2};
  p.fixed = {40.0, 5.0, 0.1};
  p.pendulums = {{60.0, 20.0, 0.3, 0.15, damped ? 0.8 : 0.0},
                 {25.0, 4.0, 0.2, -0.1, damped ? 0.5 : 0.0},
                 {10.0, 0.0, 0.15, 0.05, damped ? 0.3 : 0.0}};
  return p;
}

/// N mass-spring modes built from the four of thesis Table 3.2 (avum_four_mass()), for scaling
/// studies (the benchmarks):
/// - N = 1, 2: the first N modes of Table 3.2 unchanged.
/// - N = 4 b (b blocks): block j (0-based) is a copy of the four Table 3.2 modes with m, k, c
///   and I divided by b (the total slosh mass stays 201.5 kg and each copy keeps its Table 3.2
///   frequency sqrt(k/m) and damping ratio), then perturbed so that no two modes coincide:
///   k multiplied by (1 + 0.03 j) and L shifted by +0.005 j m.
/// Body and fixed mass are those of Table 3.2. Other N are not defined.
inline MassSpringParameters mass_spring_n_modes(int n_modes) {
  const auto table = presets::avum_four_mass().parameters;
  MassSpringParameters p;
  p.body = table.body;
  p.fixed = table.fixed;
  if (n_modes <= 2) {
    p.modes.assign(table.modes.begin(), table.modes.begin() + n_modes);
    return p;
  }
  const int blocks = n_modes / 4;
  for (int n = 0; n < n_modes; ++n) {
    const int j = n / 4;
    MassSpringMode m = table.modes[static_cast<std::size_t>(n % 4)];
    m.m /= blocks;
    m.k = m.k / blocks * (1.0 + 0.03 * j);
    m.c /= blocks;
    m.L += 0.005 * j;
    m.I /= blocks;
    p.modes.push_back(m);
  }
  return p;
}

/// N pendulums equivalent to mass_spring_n_modes(N) (docs/theory.md section 7, item 3, at the
/// nominal axial acceleration a_x = F / (m + m_f) of the mass-spring vehicle [m/s^2]):
/// a_n = m_n a_x / k_n [m], hinge b_n = L_n + a_n [m], epsilon_n = c_n a_n^2 [N m s/rad], the
/// same m_n and I_n. Body and fixed mass as in Table 3.2.
inline PendulumParameters pendulum_n_modes(int n_modes) {
  const MassSpringParameters ms = mass_spring_n_modes(n_modes);
  double mf = ms.fixed.m0;
  for (const auto& m : ms.modes) mf += m.m;
  const double ax = ms.body.F / (ms.body.m + mf);
  PendulumParameters p;
  p.body = ms.body;
  p.fixed = ms.fixed;
  for (const auto& m : ms.modes) {
    const double a = m.m * ax / m.k;
    p.pendulums.push_back(PendulumMode{m.m, m.I, a, m.L + a, m.c * a * a});
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// States ([v_x, v_z, theta, theta_dot, eta_1..eta_N, eta_dot_1..eta_dot_N], SI)
// ---------------------------------------------------------------------------------------------

/// A representative in-flight state for N slosh coordinates (not from the thesis; close to the
/// section 3.2 initial state): v_x = 3000 m/s, v_z = 150 m/s, theta = 5 deg,
/// theta_dot = 0.01 rad/s, eta_n = +-0.1 (m or rad, alternating from +), eta_dot_n = 0.05
/// (m/s or rad/s).
inline Eigen::VectorXd representative_state(int n_modes) {
  Eigen::VectorXd x(Planar::kRigidStates + 2 * n_modes);
  x.head<4>() << 3000.0, 150.0, 5.0 * presets::kDeg, 0.01;
  for (int n = 0; n < n_modes; ++n) {
    x(Planar::kRigidStates + n) = (n % 2 == 0 ? 0.1 : -0.1);
    x(Planar::kRigidStates + n_modes + n) = 0.05;
  }
  return x;
}

/// A random state for property checks (not from the thesis), every entry uniform in a symmetric
/// interval: v_x in [-3, 3] m/s, v_z in [-2, 2] m/s, theta in [-0.5, 0.5] rad, theta_dot in
/// [-0.3, 0.3] rad/s, each eta_n in [-eta_scale, eta_scale] (m or rad) and each eta_dot_n in
/// [-eta_scale, eta_scale] per second, drawn in that order (eta_1, eta_dot_1, eta_2, ...).
/// The sequence for a given seed is that of the standard library's
/// std::uniform_real_distribution<double>, so it is reproducible for one standard library.
/// @tparam Rng a uniform random bit generator, e.g. std::mt19937.
template <class Rng>
Eigen::VectorXd random_state(Eigen::Index modes, Rng& rng, double eta_scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(Planar::kRigidStates + 2 * modes);
  x(Planar::kVx) = 3.0 * u(rng);
  x(Planar::kVz) = 2.0 * u(rng);
  x(Planar::kTheta) = 0.5 * u(rng);
  x(Planar::kThetaDot) = 0.3 * u(rng);
  for (Eigen::Index n = 0; n < modes; ++n) {
    x(Planar::kRigidStates + n) = eta_scale * u(rng);
    x(Planar::kRigidStates + modes + n) = eta_scale * u(rng);
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// Tanks under prescribed motion (thesis chapter 2)
// ---------------------------------------------------------------------------------------------

/// The AVUM mass-spring tank of thesis Table 3.1 (excitation::avum_mass_spring_tank(), mode
/// damping scaled by `damping_scale`) with a damped disc added, I_d = 5 kg m^2 and
/// c_d = 20 damping_scale N m s/rad, so that every term of (2.1)-(2.8) is exercised.
inline excitation::MassSpringTankParameters mass_spring_tank_with_disc(double damping_scale = 1.0) {
  excitation::MassSpringTankParameters p = excitation::avum_mass_spring_tank(damping_scale);
  p.disc = {5.0, 20.0 * damping_scale};
  return p;
}

/// Test tank exercising every term of (2.21)-(2.38): three pendulums of different lengths with a
/// tank height h = 1.2 m and a fixed mass m0 = 60 kg, I0 = 8 kg m^2 at L0 = 0.25 m, all
/// different from the AVUM set, so that h, L0 and L_n enter separately; g = 9.81 m/s^2.
/// Pendulums {m, a, L, epsilon}: {80 kg, 0.9 m, -0.3 m, 6}, {20, 0.35, 0.05, 0.4},
/// {6, 0.15, 0.2, 0.03}, epsilon [N m s/rad] multiplied by `damping_scale`.
inline excitation::PendulumTankParameters three_pendulum_tank(double damping_scale = 1.0) {
  excitation::PendulumTankParameters p;
  p.m0 = 60.0;
  p.I0 = 8.0;
  p.L0 = 0.25;
  p.h = 1.2;
  p.g = 9.81;
  p.pendulums = {{80.0, 0.9, -0.3, 6.0 * damping_scale},
                 {20.0, 0.35, 0.05, 0.4 * damping_scale},
                 {6.0, 0.15, 0.2, 0.03 * damping_scale}};
  return p;
}

// ---------------------------------------------------------------------------------------------
// The pendulum LQR of thesis section 4.2.1 (Table 4.1 vehicle)
// ---------------------------------------------------------------------------------------------

/// Section 4.2.1 design states [theta, theta_dot, psi, psi_dot] (state indices).
inline constexpr std::array<Eigen::Index, 4> kPendulumLqrStates{
    Planar::kTheta, Planar::kThetaDot, Planar::kRigidStates + 0, Planar::kRigidStates + 1};

/// Section 4.2.1 design inputs [delta, M].
inline constexpr std::array<InputChannel, 2> kPendulumLqrInputs{InputChannel::kDelta,
                                                                InputChannel::kMoment};

/// Section 4.2.1 state weight Q = I (4 x 4, units of the states).
inline Eigen::Matrix4d pendulum_lqr_Q() { return Eigen::Matrix4d::Identity(); }

/// Section 4.2.1 input weight R = diag(10, 0.01) (delta [rad], M [N m]).
inline Eigen::Matrix2d pendulum_lqr_R() {
  Eigen::Matrix2d R;
  R << 10.0, 0.0, 0.0, 0.01;
  return R;
}

/// Section 4.2.1 operating point: at rest with v_x = 10000 m/s (the section 4.2 initial v_x,
/// presets::pendulum_table_4_1().x0(0)), every other state and both inputs 0. v_x does not enter
/// the pitch/slosh block of the linearization.
inline Eigen::VectorXd pendulum_lqr_reference() {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x(Planar::kVx) = 10000.0;
  return x;
}

/// The section 4.2.1 LQR design on `vehicle` (a one-pendulum vehicle, normally
/// make_vehicle<1>(presets::pendulum_table_4_1().parameters)): linearization at
/// pendulum_lqr_reference() with zero inputs over kPendulumLqrStates and kPendulumLqrInputs,
/// Q = pendulum_lqr_Q(), R = pendulum_lqr_R().
template <class V>
LqrDesign pendulum_lqr_design(const V& vehicle) {
  return design_lqr(vehicle, pendulum_lqr_reference(), Inputs<double>{}, kPendulumLqrStates,
                    kPendulumLqrInputs, pendulum_lqr_Q(), pendulum_lqr_R());
}

/// The section 4.2.1 LQR design on the thesis Table 4.1 vehicle. (A template, so that only the
/// translation units that call it instantiate linearize() and design_lqr().)
template <int N = 1>
LqrDesign pendulum_lqr_design() {
  return pendulum_lqr_design(make_vehicle<N>(presets::pendulum_table_4_1().parameters));
}

/// A of section 4.2.1 as printed (4 decimals, A(2,4) to 5), including the printed sign of
/// A(2,4) = -0.00025, which the derivation gives as +0.00025 (errata E5) [1/s, 1/s^2].
inline Eigen::Matrix4d printed_pendulum_lqr_A() {
  Eigen::Matrix4d A;
  A << 0.0, 1.0, 0.0, 0.0,          //
      0.0, 0.0, -0.0050, -0.00025,  //
      0.0, 0.0, 0.0, 1.0,           //
      0.0, 0.0, -0.6987, -0.0023;
  return A;
}

/// B of section 4.2.1 as printed (4 decimals; columns delta [rad], M [N m]).
inline Eigen::Matrix<double, 4, 2> printed_pendulum_lqr_B() {
  Eigen::Matrix<double, 4, 2> B;
  B << 0.0, 0.0, 0.7629, 0.0014, 0.0, 0.0, -1.4243, -0.0013;
  return B;
}

/// The LQR gain K of section 4.2.1 as printed (4 decimals; rows delta, M).
inline Eigen::Matrix<double, 2, 4> printed_pendulum_lqr_K() {
  Eigen::Matrix<double, 2, 4> K;
  K << 0.3153, 1.2211, -0.3495, -0.2697,  //
      0.7801, 2.8642, -0.6581, 0.0878;
  return K;
}

/// The closed-loop poles of section 4.2.1 as printed (4 decimals) [1/s]: -0.3312 +- 0.8233i,
/// -0.3298 +- 0.3295i, in the order of LqrResult::closed_loop_poles (ascending real part,
/// positive imaginary part first).
inline std::array<std::complex<double>, 4> printed_pendulum_lqr_poles() {
  return {std::complex<double>(-0.3312, 0.8233), std::complex<double>(-0.3312, -0.8233),
          std::complex<double>(-0.3298, 0.3295), std::complex<double>(-0.3298, -0.3295)};
}

// ---------------------------------------------------------------------------------------------
// The mass-spring LQR of thesis section 3.2.1 (Table 3.1, one inner mass)
// ---------------------------------------------------------------------------------------------

/// A of section 3.2.1 as printed for the thesis's state (3.33) [v_z, v_z_dot, theta, theta_dot,
/// s_1, s_1_dot] at the axial speed `v_x` [m/s] (printed for v_x = 3000 m/s). Its second row
/// (the derivative of v_z_dot) is zero: v_z_dot is a state without dynamics and (A, B) is
/// uncontrollable by construction (errata C4).
inline Eigen::MatrixXd printed_mass_spring_lqr_A(double v_x = 3000.0) {
  Eigen::MatrixXd A(6, 6);
  A << 0, 1, 0, 0, 0, 0,                        //
      0, 0, 0, 0, 0, 0,                         //
      0, 0, 0, 1, 0, 0,                         //
      0, 0.8704, 0, -0.8704 * v_x, -0.3826, 0,  //
      0, 0, 0, 0, 0, 1,                         //
      0, -4.4731, 0, 4.4731 * v_x, -0.2296, 0;
  return A;
}

/// B of section 3.2.1 as printed (state (3.33); columns delta [rad], M [N m]).
inline Eigen::MatrixXd printed_mass_spring_lqr_B() {
  Eigen::MatrixXd B(6, 2);
  B << 0, 0, 0, 0, 0, 0, -3.6527, -0.0011, 0, 0, -7.1777, 0.0032;
  return B;
}

/// Section 3.2.1 input weight R = diag(10, 0.1) (delta [rad], M [N m]); the state weight is
/// Q = I.
inline Eigen::Matrix2d mass_spring_lqr_R() {
  Eigen::Matrix2d R;
  R << 10.0, 0.0, 0.0, 0.1;
  return R;
}

}  // namespace slosh::samples
