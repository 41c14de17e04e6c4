// SPDX-License-Identifier: MIT
// Lyapunov control laws (thesis sections 3.3.2, 4.3) as transformed-input policies.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/pendulum.hpp"

namespace slosh {

/// Weights and gains of the mass-spring Lyapunov law (Eqs. (3.39)-(3.43)), all > 0.
struct MassSpringLyapunovGains {
  double p1 = 8e-7;  ///< weight of v_z^2 / 2 in V [1/(m/s)^2 in units of V]
  double p2 = 2500;  ///< weight of theta^2 / 2 [1/rad^2]
  double p3 = 500;   ///< weight of theta_dot^2 / 2 [1/(rad/s)^2]
  double M1 = 1e4;   ///< gain of u1 = -M1 v_z [1/s]
  double M2 = 1e4;   ///< damping gain on theta_dot in u2
};

/// The printed thesis values of Table 3.3.
inline MassSpringLyapunovGains thesis_mass_spring_gains() {
  return {8e-7, 2500.0, 500.0, 1e4, 1e4};
}

inline void validate(const MassSpringLyapunovGains& g) {
  require_positive("MassSpringLyapunovGains.p1", g.p1);
  require_positive("MassSpringLyapunovGains.p2", g.p2);
  require_positive("MassSpringLyapunovGains.p3", g.p3);
  require_positive("MassSpringLyapunovGains.M1", g.M1);
  require_positive("MassSpringLyapunovGains.M2", g.M2);
}

/// Which u2 to use in the mass-spring law.
enum class MassSpringLaw {
  kCorrected,  ///< u2 = -(p1 v_x v_z + p2 theta + M2 theta_dot) / p3 (errata C1)
  kPrinted,    ///< u2 = (p2 theta + M2 theta_dot) / p3 as printed in (3.43): destabilizing
};

/// Mass-spring Lyapunov law, a transformed-input policy (u1 = a_z, u2 = theta_ddot).
///
/// V = p1/2 v_z^2 + p2/2 theta^2 + p3/2 theta_dot^2 (3.39). Along the transformed-input
/// dynamics v_z_dot = u1 + theta_dot v_x, theta_ddot = u2 (3.41),
/// V_dot = p1 v_z u1 + theta_dot (p1 v_z v_x + p2 theta + p3 u2), so u1 = -M1 v_z and the
/// corrected u2 give V_dot = -p1 M1 v_z^2 - M2 theta_dot^2 <= 0.
class MassSpringLyapunov {
 public:
  explicit MassSpringLyapunov(MassSpringLyapunovGains gains = thesis_mass_spring_gains(),
                              MassSpringLaw law = MassSpringLaw::kCorrected)
      : g_(gains), law_(law) {
    validate(g_);
  }

  template <class D>
  TransformedInputs<typename D::Scalar> operator()(double /*t*/,
                                                   const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    const S vx = x(Planar::kVx), vz = x(Planar::kVz), th = x(Planar::kTheta),
            w = x(Planar::kThetaDot);
    TransformedInputs<S> u;
    u.u1 = -g_.M1 * vz;
    if (law_ == MassSpringLaw::kCorrected) {
      u.u2 = -(g_.p1 * vx * vz + g_.p2 * th + g_.M2 * w) / g_.p3;
    } else {
      u.u2 = (g_.p2 * th + g_.M2 * w) / g_.p3;
    }
    return u;
  }

  /// V(x) (3.39).
  double V(const Eigen::VectorXd& x) const {
    return 0.5 * (g_.p1 * x(Planar::kVz) * x(Planar::kVz) +
                  g_.p2 * x(Planar::kTheta) * x(Planar::kTheta) +
                  g_.p3 * x(Planar::kThetaDot) * x(Planar::kThetaDot));
  }
  /// dV/dt = grad V . x_dot along any motion (3.40).
  double V_dot(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const {
    return g_.p1 * x(Planar::kVz) * xdot(Planar::kVz) +
           g_.p2 * x(Planar::kTheta) * x(Planar::kThetaDot) +
           g_.p3 * x(Planar::kThetaDot) * xdot(Planar::kThetaDot);
  }
  /// The value the corrected law guarantees in the transformed-input loop:
  /// -p1 M1 v_z^2 - M2 theta_dot^2.
  double V_dot_guaranteed(const Eigen::VectorXd& x) const {
    return -g_.p1 * g_.M1 * x(Planar::kVz) * x(Planar::kVz) -
           g_.M2 * x(Planar::kThetaDot) * x(Planar::kThetaDot);
  }

  std::vector<std::string> extra_names() const { return {"V", "V_dot"}; }
  Eigen::VectorXd extra_values(double, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& xdot) const {
    return Eigen::Vector2d(V(x), V_dot(x, xdot));
  }
  const MassSpringLyapunovGains& gains() const { return g_; }

 private:
  MassSpringLyapunovGains g_;
  MassSpringLaw law_;
};

/// Weights and gains of the pendulum Lyapunov law (Eqs. (4.34)-(4.38)), all > 0.
struct PendulumLyapunovGains {
  double q1 = 1e-7;  ///< weight of v_z^2 / 2
  double q2 = 10;    ///< weight of theta^2 / 2
  double q3 = 1e-2;  ///< weight of the pendulum energy term
  double T1 = 1e3;   ///< gain of u1
  double T2 = 1;     ///< damping gain on theta_dot in u2
};

/// The printed thesis values of Table 4.2.
inline PendulumLyapunovGains thesis_pendulum_gains() { return {1e-7, 10.0, 1e-2, 1e3, 1.0}; }

inline void validate(const PendulumLyapunovGains& g) {
  require_positive("PendulumLyapunovGains.q1", g.q1);
  require_positive("PendulumLyapunovGains.q2", g.q2);
  require_positive("PendulumLyapunovGains.q3", g.q3);
  require_positive("PendulumLyapunovGains.T1", g.T1);
  require_positive("PendulumLyapunovGains.T2", g.T2);
}

/// Pendulum Lyapunov law (4.37)-(4.38) for one pendulum hinged at the tank centre, with the
/// Lyapunov function corrected by the term theta_dot^2 / 2 (errata C2):
///   V = q1/2 v_z^2 + q2/2 theta^2 + q3 [k a_x (1 - cos psi) + (theta_dot + psi_dot)^2 / 2]
///       + theta_dot^2 / 2,   k = m_f a / (I_f + m_f a^2),  a_x = F / (m + m_f)  (3.20).
/// Along the transformed-input dynamics (and with the pendulum equation (4.14) at a_x),
///   V_dot = -T1 [q1 v_z - q3 k (theta_dot + psi_dot) cos psi]^2 - T2 theta_dot^2
///           - q3 eps/(I_f + m_f a^2) psi_dot^2  <= 0   ((4.39) with its first bracket squared).
class PendulumLyapunov {
 public:
  /// Offsets of the pendulum angle and rate in the one-pendulum state (after the rigid states).
  static constexpr Eigen::Index kPsi = Planar::kRigidStates;
  static constexpr Eigen::Index kPsiDot = Planar::kRigidStates + 1;

  template <int N>
  PendulumLyapunov(const PendulumVehicle<N>& vehicle,
                   PendulumLyapunovGains gains = thesis_pendulum_gains())
      : g_(gains) {
    validate(g_);
    if (vehicle.mode_count() != 1) {
      throw_invalid("PendulumVehicle.mode_count()", static_cast<double>(vehicle.mode_count()),
                    "the pendulum Lyapunov law needs exactly one pendulum");
    }
    const auto& p = vehicle.mode(0);
    if (p.b != 0.0)
      throw_invalid("pendulums[1].b", p.b, "the law assumes the hinge at the tank centre (b = 0)");
    const double J = p.I + p.m * p.a * p.a;
    k_ = p.m * p.a / J;
    eps_ = p.epsilon / J;
    ax_ = vehicle.nominal_axial_acceleration();
  }

  template <class D>
  TransformedInputs<typename D::Scalar> operator()(double /*t*/,
                                                   const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    using std::cos;
    using std::sin;
    const S vx = x(Planar::kVx), vz = x(Planar::kVz), th = x(Planar::kTheta),
            w = x(Planar::kThetaDot), psi = x(kPsi), psid = x(kPsiDot);
    TransformedInputs<S> u;
    u.u1 = -g_.T1 * (g_.q1 * vz - g_.q3 * k_ * (w + psid) * cos(psi));
    u.u2 = -g_.T2 * w -
           (g_.q1 * vz * vx + g_.q2 * th - g_.q3 * k_ * ax_ * sin(psi) - g_.q3 * eps_ * psid);
    return u;
  }

  double V(const Eigen::VectorXd& x) const {
    const double w = x(Planar::kThetaDot), s = x(Planar::kThetaDot) + x(kPsiDot);
    return 0.5 * g_.q1 * x(Planar::kVz) * x(Planar::kVz) +
           0.5 * g_.q2 * x(Planar::kTheta) * x(Planar::kTheta) +
           g_.q3 * (k_ * ax_ * (1.0 - std::cos(x(kPsi))) + 0.5 * s * s) + 0.5 * w * w;
  }
  double V_dot(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const {
    const double s = x(Planar::kThetaDot) + x(kPsiDot),
                 sd = xdot(Planar::kThetaDot) + xdot(kPsiDot);
    return g_.q1 * x(Planar::kVz) * xdot(Planar::kVz) +
           g_.q2 * x(Planar::kTheta) * x(Planar::kThetaDot) +
           g_.q3 * (k_ * ax_ * std::sin(x(kPsi)) * x(kPsiDot) + s * sd) +
           x(Planar::kThetaDot) * xdot(Planar::kThetaDot);
  }
  /// The value the law guarantees (see the class comment).
  double V_dot_guaranteed(const Eigen::VectorXd& x) const {
    const double b = g_.q1 * x(Planar::kVz) -
                     g_.q3 * k_ * (x(Planar::kThetaDot) + x(kPsiDot)) * std::cos(x(kPsi));
    return -g_.T1 * b * b - g_.T2 * x(Planar::kThetaDot) * x(Planar::kThetaDot) -
           g_.q3 * eps_ * x(kPsiDot) * x(kPsiDot);
  }
  std::vector<std::string> extra_names() const { return {"V", "V_dot"}; }
  Eigen::VectorXd extra_values(double, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& xdot) const {
    return Eigen::Vector2d(V(x), V_dot(x, xdot));
  }
  /// k a_x and eps/(I_f + m_f a^2): the printed numbers 6.991e-3 and 2.0213e-5 for Table 4.1
  /// come from q3 times these.
  double k_ax() const { return k_ * ax_; }
  double k() const { return k_; }
  double eps_over_J() const { return eps_; }

 private:
  PendulumLyapunovGains g_;
  double k_ = 0, eps_ = 0, ax_ = 0;
};

}  // namespace slosh
