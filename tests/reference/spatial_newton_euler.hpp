// SPDX-License-Identifier: MIT
// Reference equations of motion of the spatial (3-D) slosh vehicle (hand-written file).
// Provenance: independent Newton-Euler derivation with constraint forces, written for slosh's
// tests; see the derivation in this comment. It does not use Kane's method or any
// Lagrange/Kane mass-matrix assembly: every body gets its own Newton (and Euler) equations, the
// joint reaction forces are explicit unknowns, and the whole set is solved as one dense linear
// system for the accelerations and the reactions (Eigen FullPivLU; speed is not a concern).
// Conventions: the spatial model specification (state
//   x = [v(3), w(3), q_w, q_x, q_y, q_z, eta(nq), eta_dot(nq)], nq = 2 * elements,
//   element coordinates (psi, phi) for a pendulum and (s_z, s_y) for a spring mass,
//   e(psi, phi) = (-cos psi cos phi, sin phi, sin psi cos phi),
//   d(delta_p, delta_y) = (cos delta_p cos delta_y, cos delta_p sin delta_y, sin delta_p),
//   q_dot = 0.5 q (x) (0, w), Hamilton, scalar first, body -> inertial).
//
// Derivation (all vectors in body components; for a body-component vector b its inertial
// rate in body components is b_dot + w x b):
//  * Kinematics. A point at body position r moving relative to the body with velocity u and
//    relative acceleration u_dot has the inertial acceleration
//        A = a_O + w_dot x r + w x (w x r) + 2 w x u + u_dot,   a_O = v_dot + w x v.
//  * Unknowns z = [a_O, w_dot, then per element: pendulum (psi_ddot, phi_ddot, f) with f the
//    joint force of the hub on the rod at the hinge; spring mass (s_z_ddot, s_y_ddot, lambda)
//    with lambda the normal (body-x) constraint force of the hub on the mass].
//  * Hub = dry body + fixed masses + the spring masses' rotational inertias diag(0, J, J)
//    (these turn with the hub). With hub particles (m_i, r_i) and the centroidal tensor sum
//    I_H = Ic + sum I0 + sum diag(0, J, J):
//      Newton:  sum m_i A_i = F d - sum_j f_j
//      Euler about O: sum m_i r_i x A_i + I_H w_dot + w x I_H w
//               = M + r_E x F d + sum_j r_j x (-f_j) + sum_pend eps e x de/dt,
//    where f_j is the total force of the hub on element j applied at r_j (the hinge h for a
//    pendulum; the mass point for a spring mass, f_j = lambda e_x + g, with the spring/damper
//    force g = (0, -k_y s_y - c_y s_y_dot, -k_z s_z - c_z s_z_dot)), and the last term is the
//    reaction of the hinge damping torque -eps e x de/dt that acts on the rod.
//  * Spring mass (point mass at r = rest + (0, s_y, s_z), u = (0, s_y_dot, s_z_dot),
//    u_dot = (0, s_y_ddot, s_z_ddot)):  ms A = lambda e_x + g  (3 equations).
//  * Pendulum rod-bob (rigid, mass mb at r = h + a e, inertia J transverse to e, zero along e):
//      Newton:  mb A = f,  u = a de/dt, u_dot = a d2e/dt2,
//        d2e/dt2 = e_psi psi_ddot + e_phi phi_ddot + e_psipsi psi_dot^2
//                  + 2 e_psiphi psi_dot phi_dot + e_phiphi phi_dot^2;
//      Euler about the bob centre: d/dt (J e x e_dot_N) = J e x e_ddot_N
//        = (h - r) x f - eps e x de/dt = -a e x f - eps e x de/dt, with
//        e_dot_N = de/dt + w x e and
//        e_ddot_N = d2e/dt2 + w_dot x e + 2 w x de/dt + w x (w x e);
//      both sides are perpendicular to e (the axial component is identically 0 and is left
//      out), so only its components along t1 = (sin psi, 0, cos psi) = e_psi / cos phi and
//      t2 = e_phi (orthonormal, both perpendicular to e) are used (2 equations).
//  * Count: 6 + 5 per pendulum + 3 per spring mass equations and unknowns. After the solve,
//    v_dot = a_O - w x v; eta_ddot are read from z; q_dot = 0.5 q (x) (0, w).
//  * Energies and momenta follow the specification's definitions directly.
//  * Limits: the solve needs mb > 0 and a > 0 for pendulums, ms > 0 for spring masses (J = 0
//    is fine), and cos phi != 0 (the coordinate singularity of e(psi, phi)).
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <vector>

namespace slosh::reference {

struct NeBody {
  double m = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();
  double F = 0.0;
  Eigen::Vector3d r_E = Eigen::Vector3d::Zero();
};
/// position = p_t + l0_t (absolute body point).
struct NeFixedMass {
  double m0 = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I0 = Eigen::Matrix3d::Zero();
};
/// hinge: absolute body point.
struct NePendulum {
  double mb = 0.0, J = 0.0, a = 0.0, eps = 0.0;
  Eigen::Vector3d hinge = Eigen::Vector3d::Zero();
};
/// rest: absolute body point.
struct NeSpring {
  double ms = 0.0, J = 0.0, k_z = 0.0, k_y = 0.0, c_z = 0.0, c_y = 0.0;
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
};
struct NeElement {
  bool is_pendulum = true;
  NePendulum pendulum;
  NeSpring spring;
};
struct NeModel {
  NeBody body;
  std::vector<NeFixedMass> fixed;
  std::vector<NeElement> elements;
};

namespace ne_detail {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

inline Eigen::Vector3d thrust_direction(double delta_p, double delta_y) {
  return {std::cos(delta_p) * std::cos(delta_y), std::cos(delta_p) * std::sin(delta_y),
          std::sin(delta_p)};
}

/// e(psi, phi) and its first and second partial derivatives.
struct PendulumDirection {
  Eigen::Vector3d e, e_psi, e_phi, e_psipsi, e_psiphi, e_phiphi;
};

inline PendulumDirection pendulum_direction(double psi, double phi) {
  const double cs = std::cos(psi), ss = std::sin(psi), cf = std::cos(phi), sf = std::sin(phi);
  PendulumDirection d;
  d.e = {-cs * cf, sf, ss * cf};
  d.e_psi = {ss * cf, 0.0, cs * cf};
  d.e_phi = {cs * sf, cf, -ss * sf};
  d.e_psipsi = {cs * cf, 0.0, -ss * cf};
  d.e_psiphi = {-ss * sf, 0.0, -cs * sf};
  d.e_phiphi = {cs * cf, -sf, -ss * cf};
  return d;
}

/// A point mass of the system with its body position and inertial velocity (body axes).
struct PointState {
  double m;
  Eigen::Vector3d r, V;
};

/// Every point mass (dry body centre, fixed masses, bobs, spring masses) with r and V.
inline std::vector<PointState> point_states(const NeModel& model, const Eigen::VectorXd& x) {
  const Eigen::Vector3d v = x.segment<3>(0), w = x.segment<3>(3);
  const std::size_t n = model.elements.size();
  const Eigen::Index nq = static_cast<Eigen::Index>(2 * n);
  std::vector<PointState> pts;
  pts.push_back({model.body.m, model.body.c, v + w.cross(model.body.c)});
  for (const auto& f : model.fixed) pts.push_back({f.m0, f.position, v + w.cross(f.position)});
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + static_cast<Eigen::Index>(2 * k);
    const double q1 = x(i), q2 = x(i + 1), q1d = x(i + nq), q2d = x(i + nq + 1);
    const NeElement& el = model.elements[k];
    if (el.is_pendulum) {
      const NePendulum& p = el.pendulum;
      const PendulumDirection d = pendulum_direction(q1, q2);
      const Eigen::Vector3d r = p.hinge + p.a * d.e;
      const Eigen::Vector3d u = p.a * (d.e_psi * q1d + d.e_phi * q2d);
      pts.push_back({p.mb, r, v + w.cross(r) + u});
    } else {
      const NeSpring& s = el.spring;
      const Eigen::Vector3d r = s.rest + Eigen::Vector3d(0.0, q2, q1);
      const Eigen::Vector3d u(0.0, q2d, q1d);
      pts.push_back({s.ms, r, v + w.cross(r) + u});
    }
  }
  return pts;
}

}  // namespace ne_detail

/// xdot for the state x (size 10 + 4 * elements.size()), gimbal angles and body moment M.
inline Eigen::VectorXd newton_euler_derivative(const NeModel& model, const Eigen::VectorXd& x,
                                               double delta_p, double delta_y,
                                               const Eigen::Vector3d& M) {
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  using ne_detail::skew;
  const std::size_t n = model.elements.size();
  const Eigen::Index nq = static_cast<Eigen::Index>(2 * n);
  const Vector3d v = x.segment<3>(0), w = x.segment<3>(3);
  const Vector3d Fd = model.body.F * ne_detail::thrust_direction(delta_p, delta_y);
  const Matrix3d I3 = Matrix3d::Identity();

  // Unknown layout.
  std::vector<Eigen::Index> off(n);
  Eigen::Index nz = 6;
  for (std::size_t k = 0; k < n; ++k) {
    off[k] = nz;
    nz += model.elements[k].is_pendulum ? 5 : 3;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nz, nz);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nz);

  // ---- Hub: rows 0-2 Newton, rows 3-5 Euler about O.
  struct HubPoint {
    double m;
    Vector3d r;
  };
  std::vector<HubPoint> hub;
  hub.push_back({model.body.m, model.body.c});
  Matrix3d I_H = model.body.Ic;
  for (const auto& f : model.fixed) {
    hub.push_back({f.m0, f.position});
    I_H += f.I0;
  }
  for (const auto& el : model.elements)
    if (!el.is_pendulum) I_H += Vector3d(0.0, el.spring.J, el.spring.J).asDiagonal();
  for (const auto& hp : hub) {
    const Matrix3d R = skew(hp.r);
    // m A_i = m (a_O - [r] w_dot + w x (w x r))
    A.block<3, 3>(0, 0) += hp.m * I3;
    A.block<3, 3>(0, 3) += -hp.m * R;
    b.segment<3>(0) -= hp.m * w.cross(w.cross(hp.r));
    // r x m A_i = m [r] a_O - m [r][r] w_dot + m r x (w x (w x r))
    A.block<3, 3>(3, 0) += hp.m * R;
    A.block<3, 3>(3, 3) += -hp.m * R * R;
    b.segment<3>(3) -= hp.m * hp.r.cross(w.cross(w.cross(hp.r)));
  }
  A.block<3, 3>(3, 3) += I_H;
  b.segment<3>(3) -= w.cross(I_H * w);
  b.segment<3>(0) += Fd;
  b.segment<3>(3) += M + model.body.r_E.cross(Fd);

  // ---- Elements.
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + static_cast<Eigen::Index>(2 * k);
    const double q1 = x(i), q2 = x(i + 1), q1d = x(i + nq), q2d = x(i + nq + 1);
    const Eigen::Index o = off[k];
    const NeElement& el = model.elements[k];
    if (el.is_pendulum) {
      const NePendulum& p = el.pendulum;
      const ne_detail::PendulumDirection d = ne_detail::pendulum_direction(q1, q2);
      const Vector3d r = p.hinge + p.a * d.e;
      const Vector3d de = d.e_psi * q1d + d.e_phi * q2d;  // relative de/dt
      const Vector3d dde_vel =
          d.e_psipsi * q1d * q1d + 2.0 * d.e_psiphi * q1d * q2d + d.e_phiphi * q2d * q2d;
      // Unknowns: o: psi_ddot, o+1: phi_ddot, o+2..o+4: f (hub on rod at the hinge).
      // Hub Newton: + f; hub Euler: + h x f; hub Euler gets the damping reaction +eps e x de.
      A.block<3, 3>(0, o + 2) += I3;
      A.block<3, 3>(3, o + 2) += skew(p.hinge);
      b.segment<3>(3) += p.eps * d.e.cross(de);
      // Rod Newton (rows o..o+2): mb A_bob - f = 0.
      const Eigen::Index rn = o;
      A.block<3, 3>(rn, 0) += p.mb * I3;
      A.block<3, 3>(rn, 3) += -p.mb * skew(r);
      A.block<3, 1>(rn, o) += p.mb * p.a * d.e_psi;
      A.block<3, 1>(rn, o + 1) += p.mb * p.a * d.e_phi;
      A.block<3, 3>(rn, o + 2) += -I3;
      b.segment<3>(rn) -= p.mb * (w.cross(w.cross(r)) + 2.0 * w.cross(p.a * de) + p.a * dde_vel);
      // Rod Euler about the bob centre (rows o+3, o+4), projected on t1, t2:
      // J e x (dde + w_dot x e + 2 w x de + w x (w x e)) + a e x f = -eps e x de.
      const Matrix3d Ex = skew(d.e);
      const Vector3d t1(std::sin(q1), 0.0, std::cos(q1));
      const Vector3d& t2 = d.e_phi;
      const Matrix3d Cw = p.J * (I3 - d.e * d.e.transpose());  // J e x (w_dot x e)
      const Vector3d Cpsi = p.J * Ex * d.e_psi, Cphi = p.J * Ex * d.e_phi;
      const Matrix3d Cf = p.a * Ex;
      const Vector3d rhs = -p.eps * d.e.cross(de) -
                           p.J * d.e.cross(dde_vel + 2.0 * w.cross(de) + w.cross(w.cross(d.e)));
      const Vector3d* t[2] = {&t1, &t2};
      for (int j = 0; j < 2; ++j) {
        const Eigen::Index row = o + 3 + j;
        const Eigen::RowVector3d tt = t[j]->transpose();
        A.block<1, 3>(row, 3) += tt * Cw;
        A(row, o) += tt * Cpsi;
        A(row, o + 1) += tt * Cphi;
        A.block<1, 3>(row, o + 2) += tt * Cf;
        b(row) += tt * rhs;
      }
    } else {
      const NeSpring& s = el.spring;
      const Vector3d r = s.rest + Vector3d(0.0, q2, q1);
      const Vector3d u(0.0, q2d, q1d);
      const Vector3d g(0.0, -s.k_y * q2 - s.c_y * q2d, -s.k_z * q1 - s.c_z * q1d);
      const Vector3d ex = Vector3d::UnitX();
      // Unknowns: o: s_z_ddot, o+1: s_y_ddot, o+2: lambda. Force on the mass lambda e_x + g
      // at r; the hub gets minus that at r.
      A.block<3, 1>(0, o + 2) += ex;
      b.segment<3>(0) -= g;
      A.block<3, 1>(3, o + 2) += r.cross(ex);
      b.segment<3>(3) -= r.cross(g);
      // Mass Newton (rows o..o+2): ms A - lambda e_x = g.
      A.block<3, 3>(o, 0) += s.ms * I3;
      A.block<3, 3>(o, 3) += -s.ms * skew(r);
      A.block<3, 1>(o, o) += s.ms * Vector3d::UnitZ();
      A.block<3, 1>(o, o + 1) += s.ms * Vector3d::UnitY();
      A.block<3, 1>(o, o + 2) += -ex;
      b.segment<3>(o) += g - s.ms * (w.cross(w.cross(r)) + 2.0 * w.cross(u));
    }
  }

  const Eigen::VectorXd z = A.fullPivLu().solve(b);

  Eigen::VectorXd xdot(x.size());
  const Vector3d a_O = z.segment<3>(0);
  xdot.segment<3>(0) = a_O - w.cross(v);
  xdot.segment<3>(3) = z.segment<3>(3);
  const double qw = x(6), qx = x(7), qy = x(8), qz = x(9);
  // 0.5 q (x) (0, w): scalar -0.5 qv . w, vector 0.5 (qw w + qv x w).
  const Vector3d qv(qx, qy, qz);
  xdot(6) = -0.5 * qv.dot(w);
  xdot.segment<3>(7) = 0.5 * (qw * w + qv.cross(w));
  xdot.segment(10, nq) = x.segment(10 + nq, nq);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + nq + static_cast<Eigen::Index>(2 * k);
    xdot(i) = z(off[k]);
    xdot(i + 1) = z(off[k] + 1);
  }
  return xdot;
}

/// Total energy T + U (specification's definitions).
inline double ne_energy(const NeModel& model, const Eigen::VectorXd& x) {
  const std::size_t n = model.elements.size();
  const Eigen::Index nq = static_cast<Eigen::Index>(2 * n);
  const Eigen::Vector3d w = x.segment<3>(3);
  double T = 0.0, U = 0.0;
  for (const auto& pt : ne_detail::point_states(model, x)) T += 0.5 * pt.m * pt.V.squaredNorm();
  T += 0.5 * w.dot(model.body.Ic * w);
  for (const auto& f : model.fixed) T += 0.5 * w.dot(f.I0 * w);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + static_cast<Eigen::Index>(2 * k);
    const double q1 = x(i), q2 = x(i + 1), q1d = x(i + nq), q2d = x(i + nq + 1);
    const NeElement& el = model.elements[k];
    if (el.is_pendulum) {
      const ne_detail::PendulumDirection d = ne_detail::pendulum_direction(q1, q2);
      const Eigen::Vector3d eN = d.e_psi * q1d + d.e_phi * q2d + w.cross(d.e);
      T += 0.5 * el.pendulum.J * eN.squaredNorm();
    } else {
      const NeSpring& s = el.spring;
      T += 0.5 * s.J * (w.y() * w.y() + w.z() * w.z());
      U += 0.5 * (s.k_z * q1 * q1 + s.k_y * q2 * q2);
    }
  }
  return T + U;
}

/// Linear momentum p = sum m V (body components).
inline Eigen::Vector3d ne_linear_momentum_body(const NeModel& model, const Eigen::VectorXd& x) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const auto& pt : ne_detail::point_states(model, x)) p += pt.m * pt.V;
  return p;
}

/// Angular momentum about the system mass centre, H_c = H_O - r_c x p (body components).
inline Eigen::Vector3d ne_angular_momentum_about_com_body(const NeModel& model,
                                                          const Eigen::VectorXd& x) {
  const std::size_t n = model.elements.size();
  const Eigen::Index nq = static_cast<Eigen::Index>(2 * n);
  const Eigen::Vector3d w = x.segment<3>(3);
  Eigen::Vector3d H = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero(),
                  S = Eigen::Vector3d::Zero();
  double mt = 0.0;
  for (const auto& pt : ne_detail::point_states(model, x)) {
    H += pt.m * pt.r.cross(pt.V);
    p += pt.m * pt.V;
    S += pt.m * pt.r;
    mt += pt.m;
  }
  H += model.body.Ic * w;
  for (const auto& f : model.fixed) H += f.I0 * w;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + static_cast<Eigen::Index>(2 * k);
    const double q1 = x(i), q2 = x(i + 1), q1d = x(i + nq), q2d = x(i + nq + 1);
    const NeElement& el = model.elements[k];
    if (el.is_pendulum) {
      const ne_detail::PendulumDirection d = ne_detail::pendulum_direction(q1, q2);
      const Eigen::Vector3d eN = d.e_psi * q1d + d.e_phi * q2d + w.cross(d.e);
      H += el.pendulum.J * d.e.cross(eN);
    } else {
      H += el.spring.J * Eigen::Vector3d(0.0, w.y(), w.z());
    }
  }
  const Eigen::Vector3d r_c = S / mt;
  return H - r_c.cross(p);
}

/// Power of the external forces F d . (v + w x r_E) + M . w plus the damper power
/// -sum (eps |de/dt|^2 + c_z s_z_dot^2 + c_y s_y_dot^2).
inline double ne_power(const NeModel& model, const Eigen::VectorXd& x, double delta_p,
                       double delta_y, const Eigen::Vector3d& M) {
  const std::size_t n = model.elements.size();
  const Eigen::Index nq = static_cast<Eigen::Index>(2 * n);
  const Eigen::Vector3d v = x.segment<3>(0), w = x.segment<3>(3);
  const Eigen::Vector3d Fd = model.body.F * ne_detail::thrust_direction(delta_p, delta_y);
  double P = Fd.dot(v + w.cross(model.body.r_E)) + M.dot(w);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index i = 10 + static_cast<Eigen::Index>(2 * k);
    const double q1 = x(i), q2 = x(i + 1), q1d = x(i + nq), q2d = x(i + nq + 1);
    const NeElement& el = model.elements[k];
    if (el.is_pendulum) {
      const ne_detail::PendulumDirection d = ne_detail::pendulum_direction(q1, q2);
      P -= el.pendulum.eps * (d.e_psi * q1d + d.e_phi * q2d).squaredNorm();
    } else {
      P -= el.spring.c_z * q1d * q1d + el.spring.c_y * q2d * q2d;
    }
  }
  return P;
}

}  // namespace slosh::reference
