// SPDX-License-Identifier: MIT
// Steady-state harmonic response of excited tanks: AD-linearized model and corrected closed forms.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/excitation/tank.hpp"

namespace slosh::excitation {

/// Which base motion excites the tank.
enum class Axis {
  kLateral = 0,  ///< lateral displacement x(t) [m] (sections 2.1.1, 2.2.1)
  kPitch = 1,    ///< pitch angle psi(t) [rad] (sections 2.1.2, 2.2.2)
};

/// The tank equations linearized about rest, u = [x, psi] (base motion), q the coordinates:
///
///   M q_ddot + C q_dot + K q = F0 u + F1 u_dot + F2 u_ddot           (cf. (2.6), (2.8), (2.26))
///   [F_x, M_y]^T = Gq q + Gv q_dot + G0 u + G1 u_dot + G2 u_ddot     (cf. (2.5), (2.7), (2.24),
///   (2.25))
///
/// obtained by automatic differentiation of PrescribedMotionTank::respond() (no hand-typed
/// equations): with q_ddot = f(q, q_dot, u, u_dot, u_ddot) from the model and M the coordinate mass
/// matrix, K = -M df/dq, C = -M df/dq_dot, F_k = M df/du^(k). Units: SI, q in m (s_n) or rad
/// (psi_n, gamma); columns of F*, G0..G2 are [x (m), psi (rad)]; rows of G* are [F_x (N), M_y (N
/// m)].
struct LinearTankModel {
  Eigen::MatrixXd M, C, K;     ///< nq x nq mass, damping, stiffness
  Eigen::MatrixXd F0, F1, F2;  ///< nq x 2 forcing by u, u_dot, u_ddot
  Eigen::MatrixXd Gq, Gv;      ///< 2 x nq output by q, q_dot
  Eigen::MatrixXd G0, G1, G2;  ///< 2 x 2 output by u, u_dot, u_ddot
  /// names of q (PrescribedMotionTank::coordinate_names())
  std::vector<std::string> coordinate_names;
  double fuel_mass = 0.0;  ///< m_f [kg]

  /// Number of coordinates nq.
  Eigen::Index coordinates() const { return M.rows(); }
};

/// Linearizes `tank` about rest (q = q_dot = 0, no base motion) by forward-mode AD of
/// PrescribedMotionTank::respond().
template <class Element>
LinearTankModel linear_model(const PrescribedMotionTank<Element>& tank) {
  const Eigen::Index nq = tank.coordinates();
  const Eigen::Index nz = 2 * nq + 6;
  using AVec = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;
  auto f = [&](const AVec& z) {
    BaseState<AutoDiff> b;
    b.x = z(2 * nq + 0);
    b.psi = z(2 * nq + 1);
    b.x_dot = z(2 * nq + 2);
    b.psi_dot = z(2 * nq + 3);
    b.x_ddot = z(2 * nq + 4);
    b.psi_ddot = z(2 * nq + 5);
    const auto r = tank.respond(z.head(nq), z.segment(nq, nq), b);
    AVec out(nq + 2);
    out.head(nq) = r.q_ddot;
    out(nq) = r.F_x;
    out(nq + 1) = r.M_y;
    return out;
  };
  const Eigen::MatrixXd J = ad_jacobian(f, Eigen::VectorXd::Zero(nz));
  LinearTankModel m;
  m.M = tank.mass_matrix();
  m.K = -m.M * J.block(0, 0, nq, nq);
  m.C = -m.M * J.block(0, nq, nq, nq);
  m.F0 = m.M * J.block(0, 2 * nq + 0, nq, 2);
  m.F1 = m.M * J.block(0, 2 * nq + 2, nq, 2);
  m.F2 = m.M * J.block(0, 2 * nq + 4, nq, 2);
  m.Gq = J.block(nq, 0, 2, nq);
  m.Gv = J.block(nq, nq, 2, nq);
  m.G0 = J.block(nq, 2 * nq + 0, 2, 2);
  m.G1 = J.block(nq, 2 * nq + 2, 2, 2);
  m.G2 = J.block(nq, 2 * nq + 4, 2, 2);
  m.coordinate_names = tank.coordinate_names();
  m.fuel_mass = tank.fuel_mass();
  return m;
}

/// Steady-state response to a unit harmonic base motion u(t) = sin(Omega t) on one axis
/// (x = 1 m or psi = 1 rad; the response is linear, scale by X0 or psi0).
///
/// Convention: every entry H is a complex transfer function; the response to
/// u = A sin(Omega t + phi) is A |H| sin(Omega t + phi + arg H), i.e. Im(H A e^{i(Omega t + phi)}).
/// For an undamped tank H is real and equals the bracketed factors of the closed forms.
struct FrequencyResponse {
  double omega = 0.0;          ///< excitation frequency Omega [rad/s]
  Axis axis = Axis::kLateral;  ///< excited axis
  Eigen::VectorXcd q;          ///< coordinates per unit excitation [m/m, rad/m, m/rad or rad/rad]
  Eigen::VectorXcd q_dot;      ///< their rates, i Omega q [per second]
  std::complex<double> F_x;    ///< lateral force [N/m or N/rad], sign of (2.5)
  std::complex<double> M_y;    ///< pitching moment [N m/m or N m/rad], sign of (2.7)
};

/// Solves (K - Omega^2 M + i Omega C) q = (F0 + i Omega F1 - Omega^2 F2) e_axis and evaluates
/// the outputs. Omega [rad/s] must be finite and > 0. Throws slosh::NumericalError if the
/// system is singular to working precision (reciprocal condition number below 1e-14: an
/// undamped tank excited at a natural frequency).
SLOSH_DECL FrequencyResponse frequency_response(const LinearTankModel& m, Axis axis, double omega);

/// frequency_response() at every frequency of `omegas` [rad/s].
SLOSH_DECL std::vector<FrequencyResponse> frequency_sweep(const LinearTankModel& m, Axis axis,
                                                          std::span<const double> omegas);

/// Undamped natural frequencies of the coordinates with the tank held fixed [rad/s],
/// ascending: sqrt of the positive generalized eigenvalues of K phi = omega^2 M phi (for the
/// chapter-2 tanks sqrt(k_n/m_n) and sqrt(g/a_n)). Zero eigenvalues (the free disc angle) are
/// left out.
SLOSH_DECL Eigen::VectorXd natural_frequencies(const LinearTankModel& m);

/// Eigenvalues [1/s] of the free (unexcited) linear tank, x_dot = [[0, I], [-M^-1 K, -M^-1 C]] x:
/// their real parts give the decay rates of the transients.
SLOSH_DECL Eigen::VectorXcd eigenvalues(const LinearTankModel& m);

/// Slowest decay rate of the transients [1/s]: min |Re lambda| over the eigenvalues that are
/// not zero (a free disc angle gives lambda = 0, which decays into a constant offset).
/// 0 for an undamped tank.
SLOSH_DECL double slowest_decay_rate(const LinearTankModel& m);

/// Undamped closed-form steady states of thesis sections 2.1.1-2.2.2, corrected (see
/// docs/excitation.md). For x = X0 sin(Omega t) or psi = psi0 sin(Omega t) every response is
/// (value) * X0 sin(Omega t) or (value) * psi0 sin(Omega t); the values are returned per unit
/// amplitude and equal the (real) transfer functions of FrequencyResponse for zero damping.
/// Damping parameters (c_n, epsilon_n, c_d) are ignored (set to zero). Omega must be finite,
/// > 0 and differ from every natural frequency omega_n (std::invalid_argument otherwise).
namespace closed_form {

/// Undamped steady-state amplitudes per unit excitation amplitude.
struct UndampedResponse {
  Eigen::VectorXd q;  ///< s_n [m] or psi_n [rad], then gamma [rad] when the tank has a disc
  double F_x = 0.0;   ///< [N]
  double M_y = 0.0;   ///< [N m]
};

namespace detail {
inline void check_omega(double omega, double omega_n, long n) {
  require_positive("Omega", omega);
  if (std::abs(omega * omega - omega_n * omega_n) <= 1e-12 * omega_n * omega_n) {
    throw_invalid("Omega", omega,
                  "must differ from the undamped natural frequency omega_" + std::to_string(n) +
                      " = " + slosh::detail::format_value(omega_n) + " rad/s");
  }
}
}  // namespace detail

/// Mass-spring tank, lateral x = X0 sin(Omega t), psi = 0, omega_n^2 = k_n/m_n:
///   s_n = Omega^2/(omega_n^2 - Omega^2)                                    (2.10) corrected
///   F_x = Omega^2 [m_f + sum m_n Omega^2/(omega_n^2 - Omega^2)]            (2.12)
///   M_y = -Omega^2 [-m0 L0 + sum m_n (L_n + g/omega_n^2) omega_n^2/(omega_n^2 - Omega^2)]  (2.14)
///   corrected gamma = 0.
inline UndampedResponse mass_spring_lateral(const MassSpringTankParameters& p, double omega) {
  validate(p);
  const double W2 = omega * omega;
  const auto nm = static_cast<Eigen::Index>(p.modes.size());
  UndampedResponse r;
  r.q = Eigen::VectorXd::Zero(nm + (p.disc.I_d > 0.0 ? 1 : 0));
  double mf = p.m0, fx = 0.0, my = -p.m0 * p.L0;
  for (Eigen::Index n = 0; n < nm; ++n) {
    const auto& md = p.modes[static_cast<std::size_t>(n)];
    const double w2 = md.k / md.m;
    detail::check_omega(omega, std::sqrt(w2), static_cast<long>(n + 1));
    r.q(n) = W2 / (w2 - W2);
    mf += md.m;
    fx += md.m * W2 / (w2 - W2);
    my += md.m * (md.L + p.g / w2) * w2 / (w2 - W2);
  }
  r.F_x = W2 * (mf + fx);
  r.M_y = -W2 * my;
  return r;
}

/// Mass-spring tank, pitch psi = psi0 sin(Omega t), x = 0:
///   s_n = (Omega^2 L_n + g)/(omega_n^2 - Omega^2)                                   (2.16)
///   F_x = Omega^2 [-m0 L0 + sum m_n (L_n omega_n^2 + g)/(omega_n^2 - Omega^2)]       (2.18)
///   corrected M_y = -Omega^2 [I0 + m0 L0^2 - g m0 L0/Omega^2
///                   + sum m_n (L_n Omega^2 + g)(L_n omega_n^2 + g)/(Omega^2 (omega_n^2 -
///                   Omega^2))]  (2.20) corrected
///   gamma = -1 (an undamped disc keeps its inertial attitude and adds nothing to M_y).
inline UndampedResponse mass_spring_pitch(const MassSpringTankParameters& p, double omega) {
  validate(p);
  const double W2 = omega * omega;
  const auto nm = static_cast<Eigen::Index>(p.modes.size());
  UndampedResponse r;
  r.q = Eigen::VectorXd::Zero(nm + (p.disc.I_d > 0.0 ? 1 : 0));
  if (p.disc.I_d > 0.0) r.q(nm) = -1.0;
  double fx = -p.m0 * p.L0;
  double my = p.I0 + p.m0 * p.L0 * p.L0 - p.g * p.m0 * p.L0 / W2;
  for (Eigen::Index n = 0; n < nm; ++n) {
    const auto& md = p.modes[static_cast<std::size_t>(n)];
    const double w2 = md.k / md.m;
    detail::check_omega(omega, std::sqrt(w2), static_cast<long>(n + 1));
    r.q(n) = (W2 * md.L + p.g) / (w2 - W2);
    fx += md.m * (md.L * w2 + p.g) / (w2 - W2);
    my += md.m * (md.L * W2 + p.g) * (md.L * w2 + p.g) / (W2 * (w2 - W2));
  }
  r.F_x = W2 * fx;
  r.M_y = -W2 * my;
  return r;
}

/// Pendulum tank, lateral x = X0 sin(Omega t), omega_n^2 = g/a_n, H_n = h/2 - L_n (hinge
/// height above O), zeta_0 = h/2 - L0:
///   psi_n = Omega^2/(omega_n^2 - Omega^2) / a_n                                      (2.28)
///   F_x = Omega^2 m_f [1 + sum (m_n/m_f) Omega^2/(omega_n^2 - Omega^2)]              (2.30)
///   M_y = -Omega^2 [m0 zeta_0 + sum m_n H_n omega_n^2/(omega_n^2 - Omega^2)]          (2.32)
///   corrected
inline UndampedResponse pendulum_lateral(const PendulumTankParameters& p, double omega) {
  validate(p);
  const double W2 = omega * omega;
  const auto nm = static_cast<Eigen::Index>(p.pendulums.size());
  UndampedResponse r;
  r.q = Eigen::VectorXd::Zero(nm);
  double mf = p.m0, fx = 0.0, my = p.m0 * (0.5 * p.h - p.L0);
  for (Eigen::Index n = 0; n < nm; ++n) {
    const auto& pd = p.pendulums[static_cast<std::size_t>(n)];
    const double w2 = p.g / pd.a;
    detail::check_omega(omega, std::sqrt(w2), static_cast<long>(n + 1));
    r.q(n) = W2 / (w2 - W2) / pd.a;
    mf += pd.m;
    fx += pd.m * W2 / (w2 - W2);
    my += pd.m * (0.5 * p.h - pd.L) * w2 / (w2 - W2);
  }
  r.F_x = W2 * (mf + fx);
  r.M_y = -W2 * my;
  return r;
}

/// Pendulum tank, pitch psi = psi0 sin(Omega t), zeta_n = h/2 - L_n - a_n (bob at rest):
///   psi_n = (zeta_n Omega^2/a_n + omega_n^2)/(omega_n^2 - Omega^2)                    (2.34)
///   corrected F_x = Omega^2 [m0 zeta_0 + sum m_n H_n omega_n^2/(omega_n^2 - Omega^2)] (2.36)
///   corrected M_y = -Omega^2 [I0 + m0 zeta_0^2 + g m0 zeta_0/Omega^2
///                   + sum m_n (zeta_n Omega^2 + g)(zeta_n omega_n^2 + g)/(Omega^2 (omega_n^2 -
///                   Omega^2))]  (2.38) corrected
inline UndampedResponse pendulum_pitch(const PendulumTankParameters& p, double omega) {
  validate(p);
  const double W2 = omega * omega;
  const auto nm = static_cast<Eigen::Index>(p.pendulums.size());
  const double z0 = 0.5 * p.h - p.L0;
  UndampedResponse r;
  r.q = Eigen::VectorXd::Zero(nm);
  double fx = p.m0 * z0;
  double my = p.I0 + p.m0 * z0 * z0 + p.g * p.m0 * z0 / W2;
  for (Eigen::Index n = 0; n < nm; ++n) {
    const auto& pd = p.pendulums[static_cast<std::size_t>(n)];
    const double w2 = p.g / pd.a;
    const double zn = 0.5 * p.h - pd.L - pd.a;
    detail::check_omega(omega, std::sqrt(w2), static_cast<long>(n + 1));
    r.q(n) = (zn * W2 / pd.a + w2) / (w2 - W2);
    fx += pd.m * (zn + pd.a) * w2 / (w2 - W2);
    my += pd.m * (zn * W2 + p.g) * (zn * w2 + p.g) / (W2 * (w2 - W2));
  }
  r.F_x = W2 * fx;
  r.M_y = -W2 * my;
  return r;
}

/// Dispatch on the tank kind and axis.
inline UndampedResponse undamped(const MassSpringTankParameters& p, Axis axis, double omega) {
  return axis == Axis::kLateral ? mass_spring_lateral(p, omega) : mass_spring_pitch(p, omega);
}
/// Dispatch on the tank kind and axis.
inline UndampedResponse undamped(const PendulumTankParameters& p, Axis axis, double omega) {
  return axis == Axis::kLateral ? pendulum_lateral(p, omega) : pendulum_pitch(p, omega);
}

}  // namespace closed_form

}  // namespace slosh::excitation

#if defined(SLOSH_SEPARATE_COMPILATION)
// The two library tanks' linear models are compiled once (slosh/src.hpp); other elements
// are instantiated where used.
namespace slosh::excitation {
extern template LinearTankModel linear_model<MassSpringElement>(
    const PrescribedMotionTank<MassSpringElement>&);
extern template LinearTankModel linear_model<PendulumElement>(
    const PrescribedMotionTank<PendulumElement>&);
}  // namespace slosh::excitation
#endif

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/excitation/impl/frequency_response.ipp"
#endif
