// SPDX-License-Identifier: MIT
// The spatial vehicle: a 6-DOF rigid body with a gimbaled engine and a body moment, carrying
// several tanks, each with a fixed mass and spherical-pendulum and 2-D spring-mass elements.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slosh/core/errors.hpp"
#include "slosh/core/state_layout.hpp"
#include "slosh/spatial/elements.hpp"
#include "slosh/spatial/space.hpp"

namespace slosh::spatial {

/// The dry vehicle (docs/theory-spatial.md section 2). Positions are body points relative to
/// the reference point O, the origin of the body axes (x along the vehicle axis, the thrust's
/// direction at zero gimbal).
struct RigidBody {
  double m = 0.0;  ///< dry mass [kg], > 0
  /// Inertia tensor about the dry mass centre, body axes [kg m^2]: symmetric positive definite
  /// (products of inertia allowed).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< dry mass centre [m]
  double F = 0.0;                                    ///< thrust magnitude [N], in [0, 1e9]
  Eigen::Vector3d engine = Eigen::Vector3d::Zero();  ///< gimbal point (where thrust acts) [m]
};

/// Fuel of a tank that does not slosh: a rigid mass at `position` relative to the tank's centre.
struct FixedMass {
  double m0 = 0.0;                                     ///< mass [kg], >= 0
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< relative to the tank's centre [m]
  /// Inertia tensor about its own centre, body axes [kg m^2]: symmetric, positive
  /// semi-definite.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// A tank: its centre on the body, its fixed mass and its slosh elements (any mix of kinds).
struct Tank {
  std::string name;                                  ///< label for messages and columns
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< tank centre, body point [m]
  FixedMass fixed{};                                 ///< non-sloshing fuel
  std::vector<Element> elements{};                   ///< slosh elements, in state order
};

/// Momenta of the whole spatial vehicle.
struct Momentum {
  Eigen::Vector3d body;      ///< linear momentum, body axes [kg m/s]
  Eigen::Vector3d inertial;  ///< linear momentum, inertial axes [kg m/s]
  /// Angular momentum about the system mass centre, body axes [kg m^2/s].
  Eigen::Vector3d angular_body;
  /// Angular momentum about the system mass centre, inertial axes [kg m^2/s] (conserved
  /// without thrust and moment).
  Eigen::Vector3d angular_inertial;
};

/// Largest number of slosh elements of a spatial vehicle (each element's terms live on the stack
/// during an evaluation).
inline constexpr int kMaxElements = 16;

/// The rigid rows of the equations of motion with the slosh accelerations eliminated, at one
/// state: S nu_dot = [f; r_E x f + M] + c for the rigid speeds nu = [v, w], a thrust vector f =
/// F d(delta_p, delta_y) acting at the engine point r_E and a body moment M (Vehicle::
/// rigid_rows). S (6 x 6) is symmetric positive definite; c holds the velocity products, the
/// springs' and dampers' forces seen through the elements, and (DepletingVehicle) the jet
/// damping. What the actuator inversion (spatial/actuation.hpp) solves.
template <class Scalar>
struct RigidRows {
  Eigen::Matrix<Scalar, 6, 6> S;
  Eigen::Matrix<Scalar, 6, 1> c;
  double F = 0.0;                                    ///< thrust magnitude [N]
  Eigen::Vector3d engine = Eigen::Vector3d::Zero();  ///< gimbal point, body axes [m]
};

namespace detail {
template <class T>
double value_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return value_of(x.value());
  }
}

template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;

/// x = S^-1 b for a symmetric positive definite n x n S by an LDL^T factorization without
/// pivoting (stable for SPD), written as plain loops so that any scalar (double, Dual,
/// AutoDiffScalar) compiles to straight-line code; reads the lower triangle of S.
template <class T, int n>
Eigen::Matrix<T, n, 1> solve_spd(Eigen::Matrix<T, n, n> S, Eigen::Matrix<T, n, 1> b) {
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < j; ++k) S(j, j) -= S(j, k) * S(j, k) * S(k, k);
    for (int i = j + 1; i < n; ++i) {
      for (int k = 0; k < j; ++k) S(i, j) -= S(i, k) * S(j, k) * S(k, k);
      S(i, j) /= S(j, j);
    }
  }
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < i; ++k) b(i) -= S(i, k) * b(k);
  for (int i = 0; i < n; ++i) b(i) /= S(i, i);
  for (int i = n - 1; i >= 0; --i)
    for (int k = i + 1; k < n; ++k) b(i) -= S(k, i) * b(k);
  return b;
}

/// The eigenvalues of a symmetric 3 x 3 matrix (closed form, trigonometric), ascending.
inline Eigen::Vector3d symmetric_eigenvalues(const Eigen::Matrix3d& A) {
  const double p1 = A(0, 1) * A(0, 1) + A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2);
  if (p1 == 0.0) {
    Eigen::Vector3d d = A.diagonal();
    std::sort(d.data(), d.data() + 3);
    return d;
  }
  const double q = A.trace() / 3.0;
  const double p2 = (A(0, 0) - q) * (A(0, 0) - q) + (A(1, 1) - q) * (A(1, 1) - q) +
                    (A(2, 2) - q) * (A(2, 2) - q) + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  const Eigen::Matrix3d B = (A - q * Eigen::Matrix3d::Identity()) / p;
  const double r = std::clamp(B.determinant() / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double e1 = q + 2.0 * p * std::cos(phi);
  const double e3 = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  return {e3, 3.0 * q - e1 - e3, e1};
}

/// r^T r I - r r^T: the inertia of a unit point mass at r about the origin.
template <class T>
Eigen::Matrix<T, 3, 3> point_inertia(const V3<T>& r) {
  Eigen::Matrix<T, 3, 3> J = -r * r.transpose();
  const T rr = r.squaredNorm();
  J(0, 0) += rr;
  J(1, 1) += rr;
  J(2, 2) += rr;
  return J;
}

inline Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& s) {
  Eigen::Matrix3d m;
  m << 0, -s(2), s(1), s(2), 0, -s(0), -s(1), s(0), 0;
  return m;
}

/// One slosh element of an assembled vehicle: its parameters with the positions made absolute
/// (relative to the reference point O) and its tank's index.
struct FlatElement {
  Element element;
  Eigen::Index tank = 0;
};

/// The assembled vehicle that the equations of motion read (no heap: fixed capacity): the hub
/// (the dry body, the fixed masses and the spring-masses' turning inertia, one rigid body) and
/// the elements. Vehicle holds one; a DepletingVehicle assembles one on the stack at every
/// evaluation. Filled by begin(), add_fixed(), add_element() and finish(), in that order.
struct Assembly {
  double hub_m = 0.0;                               ///< hub mass [kg]
  double mass = 0.0;                                ///< total mass [kg]
  Eigen::Vector3d hub_s = Eigen::Vector3d::Zero();  ///< hub first moment about O [kg m]
  Eigen::Matrix3d hub_I = Eigen::Matrix3d::Zero();  ///< hub inertia about O [kg m^2]
  Eigen::Matrix<double, 6, 6> hub_A = Eigen::Matrix<double, 6, 6>::Zero();  ///< hub mass matrix
  double F = 0.0;                                                           ///< thrust [N]
  Eigen::Vector3d engine = Eigen::Vector3d::Zero();                         ///< gimbal point [m]
  std::array<FlatElement, kMaxElements> flat{};  ///< elements, in state order
  Eigen::Index count = 0;                        ///< number of elements

  void begin(const RigidBody& b) {
    hub_m = b.m;
    hub_s = b.m * b.centre;
    hub_I = b.inertia + b.m * point_inertia<double>(b.centre);
    mass = b.m;
    F = b.F;
    engine = b.engine;
    count = 0;
  }
  /// A tank's fixed mass (position relative to the tank's centre `centre`).
  void add_fixed(const Eigen::Vector3d& centre, const FixedMass& f) {
    const Eigen::Vector3d p0 = centre + f.position;
    hub_m += f.m0;
    hub_s += f.m0 * p0;
    hub_I += f.inertia + f.m0 * point_inertia<double>(p0);
    mass += f.m0;
  }
  /// An element of tank `tank` (positions relative to the tank's centre `centre`).
  void add_element(const Eigen::Vector3d& centre, const Element& e, Eigen::Index tank) {
    if (count >= kMaxElements)
      throw_invalid("tanks: number of slosh elements", static_cast<double>(count + 1),
                    "must be <= " + std::to_string(kMaxElements));
    FlatElement f{e, tank};
    if (e.kind == ElementKind::SphericalPendulum) {
      f.element.pendulum.hinge += centre;
    } else {
      f.element.spring.rest += centre;
      hub_I(1, 1) += e.spring.I;  // the modal mass's inertia turns with the vehicle
      hub_I(2, 2) += e.spring.I;
    }
    mass += e.mass();
    flat[static_cast<std::size_t>(count++)] = f;
  }
  /// Forms the hub's 6 x 6 mass matrix.
  void finish() {
    hub_A.setZero();
    hub_A.topLeftCorner<3, 3>() = hub_m * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d sx = cross_matrix(hub_s);
    hub_A.topRightCorner<3, 3>() = -sx;
    hub_A.bottomLeftCorner<3, 3>() = sx;
    hub_A.bottomRightCorner<3, 3>() = hub_I;
  }
  const FlatElement& element(Eigen::Index k) const { return flat[static_cast<std::size_t>(k)]; }

  // The energies, powers and momenta at state x (its size checked by the caller).
  /// Kinetic energy T [J].
  double kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const V3<double> v = x.segment<3>(0), w = x.segment<3>(3);
    double T = 0.5 * hub_m * v.squaredNorm() + v.dot(w.cross(hub_s)) + 0.5 * w.dot(hub_I * w);
    for_each_point(
        x, [&](double mu, bool translates, const Eigen::Vector3d& /*r*/, const Eigen::Vector3d& V) {
          (void)translates;
          T += 0.5 * mu * V.squaredNorm();
        });
    return T;
  }
  /// Spring energy U [J].
  double potential_energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    double U = 0.0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
      if (element(static_cast<Eigen::Index>(k)).element.kind != ElementKind::SpringMass2D) continue;
      const SpringMass2DParameters& p = element(static_cast<Eigen::Index>(k)).element.spring;
      const double sz = x(10 + 2 * static_cast<Eigen::Index>(k)),
                   sy = x(11 + 2 * static_cast<Eigen::Index>(k));
      U += 0.5 * (p.k_z * sz * sz + p.k_y * sy * sy);
    }
    return U;
  }
  /// Mechanical energy E = T + U [J].
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return kinetic_energy(x) + potential_energy(x);
  }

  /// Power dissipated by the dampers [W], >= 0.
  double dissipation(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Index nq = 2 * count;
    double P = 0.0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
      const Eigen::Index i = 10 + 2 * static_cast<Eigen::Index>(k);
      const double d0 = x(i + nq), d1 = x(i + 1 + nq);
      if (element(static_cast<Eigen::Index>(k)).element.kind == ElementKind::SphericalPendulum) {
        const double c = std::cos(x(i + 1));
        P += element(static_cast<Eigen::Index>(k)).element.pendulum.epsilon *
             (c * c * d0 * d0 + d1 * d1);
      } else {
        P += element(static_cast<Eigen::Index>(k)).element.spring.c_z * d0 * d0 +
             element(static_cast<Eigen::Index>(k)).element.spring.c_y * d1 * d1;
      }
    }
    return P;
  }
  /// Power of the thrust (at the engine point) and of the moment [W].
  double input_power(const Eigen::Ref<const Eigen::VectorXd>& x, const Inputs<double>& u) const {
    const V3<double> v = x.segment<3>(0), w = x.segment<3>(3);
    const Eigen::Vector3d f = F * thrust_direction(u.delta_p, u.delta_y);
    return f.dot(v + w.cross(engine)) + u.M.dot(w);
  }
  /// dE/dt = input_power - dissipation [W] (the integrand of the energy balance).
  double power(const Eigen::Ref<const Eigen::VectorXd>& x, const Inputs<double>& u) const {
    return input_power(x, u) - dissipation(x);
  }

  /// The system mass centre at state x, body axes [m].
  Eigen::Vector3d mass_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    Eigen::Vector3d s = hub_s;
    for_each_point(
        x, [&](double mu, bool translates, const Eigen::Vector3d& r, const Eigen::Vector3d&) {
          if (translates) s += mu * r;
        });
    return s / mass;
  }

  /// Linear and angular momenta at state x.
  Momentum momentum(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const V3<double> v = x.segment<3>(0), w = x.segment<3>(3);
    Eigen::Vector3d p = hub_m * v + w.cross(hub_s);
    Eigen::Vector3d H = hub_s.cross(v) + hub_I * w;
    Eigen::Vector3d s = hub_s;
    for_each_point(
        x, [&](double mu, bool translates, const Eigen::Vector3d& r, const Eigen::Vector3d& V) {
          H += mu * r.cross(V);
          if (translates) {
            p += mu * V;
            s += mu * r;
          }
        });
    const Eigen::Vector3d rc = s / mass;
    const Eigen::Matrix3d R = rotation<double>(Eigen::Vector4d(x.segment<4>(Spatial::kQ)));
    Momentum out;
    out.body = p;
    out.inertial = R * p;
    out.angular_body = H - rc.cross(p);
    out.angular_inertial = R * out.angular_body;
    return out;
  }

  /// Calls fn(mu, translates, r, V) for every moving point of the elements at state x (the bob,
  /// the rod's inertia as a point of "mass" I at e with velocity de/dt|_N, the spring mass).
  template <class Fn>
  void for_each_point(const Eigen::Ref<const Eigen::VectorXd>& x, Fn&& fn) const {
    const Eigen::Index nq = 2 * count;
    const Eigen::Vector3d v = x.segment<3>(0), w = x.segment<3>(3);
    for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
      const Eigen::Index i = 10 + 2 * static_cast<Eigen::Index>(k);
      const double a0 = x(i), a1 = x(i + 1), d0 = x(i + nq), d1 = x(i + 1 + nq);
      if (element(static_cast<Eigen::Index>(k)).element.kind == ElementKind::SphericalPendulum) {
        const SphericalPendulumParameters& p =
            element(static_cast<Eigen::Index>(k)).element.pendulum;
        const double cp = std::cos(a0), sp = std::sin(a0), cf = std::cos(a1), sf = std::sin(a1);
        const Eigen::Vector3d e(-cp * cf, sf, sp * cf);
        const Eigen::Vector3d ed = Eigen::Vector3d(sp * cf, 0.0, cp * cf) * d0 +
                                   Eigen::Vector3d(cp * sf, cf, -sp * sf) * d1;
        const Eigen::Vector3d r = p.hinge + p.a * e;
        fn(p.m, true, r, Eigen::Vector3d(v + w.cross(r) + p.a * ed));
        if (p.I != 0.0) fn(p.I, false, e, Eigen::Vector3d(w.cross(e) + ed));
      } else {
        const SpringMass2DParameters& p = element(static_cast<Eigen::Index>(k)).element.spring;
        const Eigen::Vector3d r(p.rest(0), p.rest(1) + a1, p.rest(2) + a0);
        fn(p.m, true, r, Eigen::Vector3d(v + w.cross(r) + Eigen::Vector3d(0.0, d1, d0)));
      }
    }
  }
};

/// Adds one element's point(s) to the rigid block A (6 x 6) and velocity-product rows r6 (as
/// -Pr^T beta), and gives its coupling B (6 x 2), own block D (2 x 2) and generalized force
/// q = Q - J^T beta (2).
template <class T>
void element_terms(const FlatElement& f, Eigen::Index k, const V3<T>& v, const V3<T>& w,
                   const Eigen::Matrix<T, 2, 1>& eta, const Eigen::Matrix<T, 2, 1>& etad,
                   Eigen::Matrix<T, 6, 6>& A, Eigen::Matrix<T, 6, 1>& r6, Eigen::Matrix<T, 6, 2>& B,
                   Eigen::Matrix<T, 2, 2>& D, Eigen::Matrix<T, 2, 1>& q) {
  using detail::V3;
  // A point of mass mu at r with relative-velocity Jacobian J (3 x 2) and velocity-product
  // acceleration wvp; `translates` false for the pendulum rod's inertia (no v column).
  const auto add_point = [&](double mu, bool translates, const V3<T>& r,
                             const Eigen::Matrix<T, 3, 2>& J, const V3<T>& wvp) {
    const V3<T> u = J * etad;
    const V3<T> V = (translates ? V3<T>(v + w.cross(r)) : V3<T>(w.cross(r))) + u;
    const V3<T> beta = w.cross(u) + wvp + w.cross(V);
    const Eigen::Matrix<T, 3, 3> rx = [&] {
      Eigen::Matrix<T, 3, 3> m;
      m << T(0), -r(2), r(1), r(2), T(0), -r(0), -r(1), r(0), T(0);
      return m;
    }();
    if (translates) {
      A.template topLeftCorner<3, 3>().diagonal().array() += mu;
      A.template topRightCorner<3, 3>() -= mu * rx;
      A.template bottomLeftCorner<3, 3>() += mu * rx;
      B.template topRows<3>() += mu * J;
      r6.template head<3>() -= mu * beta;
    }
    A.template bottomRightCorner<3, 3>() += mu * detail::point_inertia<T>(r);
    B.template bottomRows<3>() += mu * (rx * J);
    r6.template tail<3>() -= mu * r.cross(beta);
    D += mu * (J.transpose() * J);
    q -= mu * (J.transpose() * beta);
  };
  B.setZero();
  D.setZero();
  if (f.element.kind == ElementKind::SphericalPendulum) {
    const SphericalPendulumParameters& p = f.element.pendulum;
    if (!(std::abs(detail::value_of(eta(1))) < kMaxPhi))
      throw RecoverableError("spherical pendulum " + std::to_string(k + 1) + ": |phi| = " +
                             slosh::detail::format_value(std::abs(detail::value_of(eta(1)))) +
                             " rad reached 85 deg, where the chart (psi, phi) nears its "
                             "singularity at 90 deg (docs/theory-spatial.md section 3)");
    const SphericalPendulumKinematics<T> kin = kinematics(p, eta, etad);
    q = generalized_force(p, kin, etad);
    const V3<T> r = p.hinge.template cast<T>() + p.a * kin.e;
    add_point(p.m, true, r, Eigen::Matrix<T, 3, 2>(p.a * kin.E), V3<T>(p.a * kin.evp));
    if (p.I != 0.0) add_point(p.I, false, kin.e, kin.E, kin.evp);
  } else {
    const SpringMass2DParameters& p = f.element.spring;
    q = generalized_force(p, eta, etad);
    add_point(p.m, true, position(p, eta), position_jacobian<T>(p), V3<T>::Zero());
  }
}

/// No extra generalized force on the rigid speeds (the constant-mass vehicle).
struct NoRigidForce {};

/// The per-element terms an evaluation keeps for the back-substitution of the slosh rates.
template <class T>
struct ElementCache {
  Eigen::Matrix<T, 6, 2> B;
  Eigen::Matrix<T, 2, 2> Dinv;
  Eigen::Matrix<T, 2, 1> q;
};

/// The rigid rows of an assembled vehicle with the slosh accelerations eliminated:
///   S nu_dot_rigid = r,  r = [f - w x p; r_E x f + M - s x (w x v) - w x I w] + extra - sum_k
///   B_k D_k^-1 q_k,
/// S = A - sum_k B_k D_k^-1 B_k^T (6 x 6, symmetric positive definite) for a thrust vector f
/// [N] (body axes, at the engine point) and body moment M [N m]; the elements' terms go to
/// `cache` (size >= a.count). With f = M = 0, r is the part c that does not depend on the
/// inputs: S nu_dot = [f; r_E x f + M] + c (the actuator inversion's rows).
template <class DX, class T, class Extra = NoRigidForce>
void rigid_system(const Assembly& a, const Eigen::MatrixBase<DX>& x, const V3<T>& f, const V3<T>& M,
                  Eigen::Matrix<T, 6, 6>& S6, Eigen::Matrix<T, 6, 1>& r6,
                  std::array<ElementCache<T>, kMaxElements>& cache, const Extra& extra = {}) {
  const Eigen::Index ne = a.count, nq = 2 * ne;
  const V3<T> v = x.template segment<3>(Spatial::kV);
  const V3<T> w = x.template segment<3>(Spatial::kW);
  // Rigid rows: the hub's constant mass matrix block and velocity products.
  S6 = a.hub_A.template cast<T>();
  const V3<T> s_h = a.hub_s.template cast<T>();
  {
    const V3<T> p = a.hub_m * v + w.cross(s_h);
    const V3<T> Iw = a.hub_I.template cast<T>() * w;
    const V3<T> rE = a.engine.template cast<T>();
    r6.template head<3>() = f - w.cross(p);
    r6.template tail<3>() = rE.cross(f) + M - s_h.cross(w.cross(v)) - w.cross(Iw);
  }
  if constexpr (!std::is_same_v<Extra, NoRigidForce>) r6 += extra(v, w);
  // Element terms, folded into the Schur complement; kept for the back-substitution.
  for (Eigen::Index k = 0; k < ne; ++k) {
    const Eigen::Matrix<T, 2, 1> eta = x.template segment<2>(Spatial::kRigidStates + 2 * k);
    const Eigen::Matrix<T, 2, 1> etad = x.template segment<2>(Spatial::kRigidStates + nq + 2 * k);
    ElementCache<T>& c = cache[static_cast<std::size_t>(k)];
    Eigen::Matrix<T, 2, 2> D;
    element_terms(a.element(k), k, v, w, eta, etad, S6, r6, c.B, D, c.q);
    const T det = D(0, 0) * D(1, 1) - D(0, 1) * D(1, 0);
    c.Dinv << D(1, 1) / det, -D(0, 1) / det, -D(1, 0) / det, D(0, 0) / det;
    const Eigen::Matrix<T, 6, 2> BD = c.B * c.Dinv;
    S6.noalias() -= BD * c.B.transpose();
    r6.noalias() -= BD * c.q;
  }
}

/// xdot = f(x, u) of an assembled vehicle (Vehicle::derivative); `extra(v, w)`, when given,
/// returns a generalized force on the six rigid speeds [v, w] added to the inputs' (a
/// DepletingVehicle's jet damping).
template <class DX, class S, class DXD, class Extra = NoRigidForce>
void derivative(const Assembly& a, const Eigen::MatrixBase<DX>& x, const Inputs<S>& u,
                const Eigen::MatrixBase<DXD>& xdot_out, const Extra& extra = {}) {
  using T = typename DX::Scalar;
  auto& xdot = const_cast<Eigen::MatrixBase<DXD>&>(xdot_out);
  const Eigen::Index ne = a.count, nq = 2 * ne;
  const Eigen::Index n = Spatial::kRigidStates + 2 * nq;
  if (x.size() != n || xdot.size() != n)
    throw_invalid("spatial::Vehicle::derivative: x.size() or xdot.size()",
                  static_cast<double>(x.size() != n ? x.size() : xdot.size()),
                  "must equal the state size " + std::to_string(n));
  const V3<T> w = x.template segment<3>(Spatial::kW);
  Eigen::Matrix<T, 6, 6> S6;
  Eigen::Matrix<T, 6, 1> r6;
  std::array<ElementCache<T>, kMaxElements> cache;
  rigid_system(a, x, V3<T>(a.F * thrust_direction(T(u.delta_p), T(u.delta_y))),
               V3<T>(u.M.template cast<T>()), S6, r6, cache, extra);
  const Eigen::Matrix<T, 6, 1> nud = solve_spd<T, 6>(S6, r6);
  xdot.template segment<6>(0) = nud;
  // Quaternion kinematics q_dot = q (x) (0, w) / 2.
  const T qw = x(Spatial::kQ), qx = x(Spatial::kQ + 1), qy = x(Spatial::kQ + 2),
          qz = x(Spatial::kQ + 3);
  xdot(Spatial::kQ) = -0.5 * (qx * w(0) + qy * w(1) + qz * w(2));
  xdot(Spatial::kQ + 1) = 0.5 * (qw * w(0) + qy * w(2) - qz * w(1));
  xdot(Spatial::kQ + 2) = 0.5 * (qw * w(1) + qz * w(0) - qx * w(2));
  xdot(Spatial::kQ + 3) = 0.5 * (qw * w(2) + qx * w(1) - qy * w(0));
  for (Eigen::Index k = 0; k < ne; ++k) {
    const ElementCache<T>& c = cache[static_cast<std::size_t>(k)];
    xdot.template segment<2>(Spatial::kRigidStates + 2 * k) =
        x.template segment<2>(Spatial::kRigidStates + nq + 2 * k);
    xdot.template segment<2>(Spatial::kRigidStates + nq + 2 * k) =
        c.Dinv * (c.q - c.B.transpose() * nud);
  }
}

/// RigidRows of an assembled vehicle at x (rigid_system() without the inputs).
template <class DX, class Extra = NoRigidForce>
RigidRows<typename DX::Scalar> rigid_rows(const Assembly& a, const Eigen::MatrixBase<DX>& x,
                                          const Extra& extra = {}) {
  using T = typename DX::Scalar;
  RigidRows<T> out;
  std::array<ElementCache<T>, kMaxElements> cache;
  rigid_system(a, x, V3<T>(V3<T>::Zero()), V3<T>(V3<T>::Zero()), out.S, out.c, cache, extra);
  out.F = a.F;
  out.engine = a.engine;
  return out;
}
}  // namespace detail

/// A spatial vehicle: a rigid body (RigidBody: mass, full inertia tensor, mass centre anywhere,
/// gimbaled engine at a body point) carrying several tanks, each with a fixed mass and slosh
/// elements (spherical pendulums, two-dimensional spring-masses), with two gimbal angles and a
/// body moment vector as inputs (Inputs). No gravity acts (as in the thesis): the slosh's
/// restoring effect is the thrust's axial acceleration.
///
/// State (size 10 + 4 n_elements, docs/theory-spatial.md section 1):
///   [v (3) | w (3) | q (4) | eta_1..eta_nq | eta_dot_1..eta_dot_nq],
/// v and w the body components of the reference point's velocity and of the angular velocity,
/// q the unit quaternion (body to inertial), eta two coordinates per element (tank by tank,
/// element by element). Its derivative holds the rates of the components (v_dot is not the
/// inertial acceleration, which is v_dot + w x v) and q_dot = q (x) (0, w) / 2. The quaternion
/// is integrated as four states; every use normalizes it, and simulate() reports its norm error.
///
/// Equations of motion: Kane's form with generalized speeds nu = [v, w, eta_dot],
///   M(eta) nu_dot = Q(u, eta, eta_dot) - b(nu, eta),
/// assembled body by body; M is block-arrowhead (each element's 2 x 2 block couples only to the
/// six rigid speeds), so derivative() solves a 6 x 6 Schur complement in O(n_elements) and
/// allocates nothing. The planar slosh::Vehicle is the special case of motion in the pitch
/// plane (test SpatialPlanar.*).
class Vehicle {
 public:
  using SpaceType = Spatial;
  /// The inputs this plant takes.
  template <class Scalar>
  using Input = Inputs<Scalar>;
  /// Largest number of slosh elements (each element's terms live on the stack during an
  /// evaluation).
  static constexpr int kMaxElements = spatial::kMaxElements;

  /// Validates and assembles the vehicle; throws std::invalid_argument naming the field
  /// ("body.inertia", "tanks[1].elements[0].pendulum.a", ...), its value and the rule.
  Vehicle(RigidBody body, std::vector<Tank> tanks)
      : body_(std::move(body)), tanks_(std::move(tanks)) {
    validate_inputs();
    assemble();
  }

  /// The dry body.
  const RigidBody& body() const { return body_; }
  /// The tanks, as given.
  const std::vector<Tank>& tanks() const { return tanks_; }
  /// Number of slosh elements (all tanks).
  Eigen::Index element_count() const { return asm_.count; }
  /// Number of slosh coordinates (2 per element).
  Eigen::Index coordinate_count() const { return 2 * element_count(); }
  /// Number of states, 10 + 2 coordinate_count().
  Eigen::Index state_size() const { return Spatial::kRigidStates + 2 * coordinate_count(); }
  /// Total mass [kg].
  double mass() const { return asm_.mass; }
  /// The element k (0-based, in state order) and its tank's index.
  const Element& element(Eigen::Index k) const { return flat(k).element; }
  /// The tank of element k.
  Eigen::Index tank_of(Eigen::Index k) const { return flat(k).tank; }

  /// The named state layout: v_x .. q_z, then per element its coordinates (psi_n, phi_n for a
  /// pendulum, s_z_n, s_y_n for a spring-mass; n the element's 1-based index), then the rates
  /// (suffix _dot).
  StateLayout<Spatial> layout() const {
    std::vector<std::string> names(Spatial::kRigidNames.begin(), Spatial::kRigidNames.end());
    std::vector<std::string> rates;
    for (std::size_t k = 0; k < static_cast<std::size_t>(asm_.count); ++k) {
      for (std::string_view p : asm_.element(static_cast<Eigen::Index>(k)).element.names()) {
        names.push_back(std::string(p) + "_" + std::to_string(k + 1));
        rates.push_back(names.back() + "_dot");
      }
    }
    names.insert(names.end(), rates.begin(), rates.end());
    return StateLayout<Spatial>(coordinate_count(), std::move(names));
  }
  /// One column name per state (layout().names()).
  std::vector<std::string> state_names() const { return layout().names(); }

  /// The state at rest: zero velocities, the attitude q, every element at its rest position.
  Eigen::VectorXd rest_state(const Eigen::Vector4d& q = Eigen::Vector4d(1, 0, 0, 0)) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(state_size());
    x.segment<4>(Spatial::kQ) = q;
    return x;
  }

  /// Throws std::invalid_argument naming `what` unless x has state_size() finite entries, a
  /// quaternion of norm in (0.5, 2) and every pendulum's |phi| < kMaxPhi.
  template <class DX>
  void check_state(const Eigen::MatrixBase<DX>& x, std::string_view what) const {
    const std::string w(what);
    if (x.size() != state_size())
      throw_invalid(w + ".size()", static_cast<double>(x.size()),
                    "must equal the spatial vehicle's state size " + std::to_string(state_size()));
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!std::isfinite(detail::value_of(x(i))))
        throw_invalid(w + "[" + std::to_string(i) + "] (" + layout().name(i) + ")",
                      detail::value_of(x(i)), "must be finite");
    double qn = 0.0;
    for (int i = 0; i < 4; ++i)
      qn += detail::value_of(x(Spatial::kQ + i)) * detail::value_of(x(Spatial::kQ + i));
    qn = std::sqrt(qn);
    if (!(qn > 0.5 && qn < 2.0))
      throw_invalid(w + ": quaternion norm |q|", qn, "must be near 1 (in (0.5, 2))");
    for (std::size_t k = 0; k < static_cast<std::size_t>(asm_.count); ++k) {
      if (asm_.element(static_cast<Eigen::Index>(k)).element.kind != ElementKind::SphericalPendulum)
        continue;
      const Eigen::Index i = Spatial::kRigidStates + 2 * static_cast<Eigen::Index>(k) + 1;
      const double phi = detail::value_of(x(i));
      if (!(std::abs(phi) < kMaxPhi))
        throw_invalid(w + "[" + std::to_string(i) + "] (" + layout().name(i) + ")", phi,
                      "|phi| must be < 85 deg: the spherical pendulum's chart is singular at "
                      "90 deg");
    }
  }

  /// xdot = f(x, u) (see the class comment). Templated on the state's scalar (double or an AD
  /// scalar); u of the same scalar or double. Throws RecoverableError (a NumericalError) when a
  /// pendulum's |phi| reaches kMaxPhi (the chart's singularity ahead).
  template <class DX, class S, class DXD>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<S>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const {
    detail::derivative(asm_, x, u, xdot_out);
  }

  /// The rigid rows at state x with the slosh accelerations eliminated (RigidRows): what the
  /// actuator inversion solves (spatial/actuation.hpp). Templated on the state's scalar.
  template <class DX>
  RigidRows<typename DX::Scalar> rigid_rows(const Eigen::MatrixBase<DX>& x) const {
    if (x.size() != state_size())
      throw_invalid("spatial::Vehicle::rigid_rows: x.size()", static_cast<double>(x.size()),
                    "must equal the state size " + std::to_string(state_size()));
    return detail::rigid_rows(asm_, x);
  }

  /// The mass matrix M(eta) of the generalized speeds [v, w, eta_dot] ((6 + nq) x (6 + nq),
  /// symmetric positive definite), assembled in full (for tests and analysis; derivative()
  /// never forms it).
  Eigen::MatrixXd mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Index ne = element_count(), nq = 2 * ne;
    Eigen::MatrixXd Mm = Eigen::MatrixXd::Zero(6 + nq, 6 + nq);
    Eigen::Matrix<double, 6, 6> A = asm_.hub_A;
    const detail::V3<double> v = x.segment<3>(0), w = x.segment<3>(3);
    for (Eigen::Index k = 0; k < ne; ++k) {
      Eigen::Matrix<double, 6, 1> r6 = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 6, 2> B;
      Eigen::Matrix<double, 2, 2> D;
      Eigen::Matrix<double, 2, 1> q;
      detail::element_terms(asm_.element(k), k, v, w, Eigen::Vector2d(x.segment<2>(10 + 2 * k)),
                            Eigen::Vector2d(x.segment<2>(10 + nq + 2 * k)), A, r6, B, D, q);
      Mm.block(0, 6 + 2 * k, 6, 2) = B;
      Mm.block(6 + 2 * k, 0, 2, 6) = B.transpose();
      Mm.block(6 + 2 * k, 6 + 2 * k, 2, 2) = D;
    }
    Mm.topLeftCorner<6, 6>() = A;
    return Mm;
  }

  /// Kinetic energy T [J].
  double kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "kinetic_energy");
    return asm_.kinetic_energy(x);
  }
  /// Spring energy U [J].
  double potential_energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "potential_energy");
    return asm_.potential_energy(x);
  }
  /// Mechanical energy E = T + U [J].
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "energy");
    return asm_.energy(x);
  }
  /// Power dissipated by the dampers [W], >= 0.
  double dissipation(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "dissipation");
    return asm_.dissipation(x);
  }
  /// Power of the thrust (at the engine point) and of the moment [W].
  double input_power(const Eigen::Ref<const Eigen::VectorXd>& x, const Inputs<double>& u) const {
    check_size(x, "input_power");
    return asm_.input_power(x, u);
  }
  /// dE/dt = input_power - dissipation [W] (the integrand of the energy balance).
  double power(const Eigen::Ref<const Eigen::VectorXd>& x, const Inputs<double>& u) const {
    check_size(x, "power");
    return asm_.power(x, u);
  }
  /// The system mass centre at state x, body axes [m].
  Eigen::Vector3d mass_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "mass_centre");
    return asm_.mass_centre(x);
  }
  /// Linear and angular momenta at state x.
  Momentum momentum(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x, "momentum");
    return asm_.momentum(x);
  }

  /// The excursion of element k at state x: a pendulum's swing angle from hanging,
  /// arccos(cos psi cos phi) [rad]; a spring-mass's lateral displacement |(s_z, s_y)| [m].
  double excursion(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k) const {
    const ElementKind kind = element(k).kind;  // checks k
    if (x.size() != state_size())
      throw_invalid("spatial::Vehicle::excursion: x.size()", static_cast<double>(x.size()),
                    "must equal the state size " + std::to_string(state_size()));
    const double a = x(10 + 2 * k), b = x(11 + 2 * k);
    if (kind == ElementKind::SphericalPendulum)
      return std::acos(std::clamp(std::cos(a) * std::cos(b), -1.0, 1.0));
    return std::hypot(a, b);
  }

 private:
  void validate_inputs() const {
    require_positive("body.m", body_.m);
    require_plausible_thrust("body.F", body_.F);
    for (int i = 0; i < 3; ++i) {
      require_plausible_length("body.centre[" + std::to_string(i) + "]", body_.centre(i));
      require_plausible_length("body.engine[" + std::to_string(i) + "]", body_.engine(i));
    }
    check_inertia("body.inertia", body_.inertia, true);
    std::size_t count = 0;
    for (std::size_t t = 0; t < tanks_.size(); ++t) {
      const std::string f = "tanks[" + std::to_string(t) + "]";
      const Tank& tk = tanks_[t];
      for (int i = 0; i < 3; ++i) {
        require_plausible_length(f + ".centre[" + std::to_string(i) + "]", tk.centre(i));
        require_plausible_length(f + ".fixed.position[" + std::to_string(i) + "]",
                                 tk.fixed.position(i));
      }
      require_non_negative(f + ".fixed.m0", tk.fixed.m0);
      check_inertia(f + ".fixed.inertia", tk.fixed.inertia, false);
      for (std::size_t e = 0; e < tk.elements.size(); ++e)
        validate(tk.elements[e], f + ".elements[" + std::to_string(e) + "]");
      count += tk.elements.size();
    }
    if (count > static_cast<std::size_t>(kMaxElements))
      throw_invalid("tanks: number of slosh elements", static_cast<double>(count),
                    "must be <= " + std::to_string(kMaxElements));
  }

  static void check_inertia(const std::string& f, const Eigen::Matrix3d& I, bool definite) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        require_finite(f + "(" + std::to_string(i) + "," + std::to_string(j) + ")", I(i, j));
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (std::abs(I(i, j) - I(j, i)) > 1e-12 * I.cwiseAbs().maxCoeff())
          throw_invalid(f + "(" + std::to_string(i) + "," + std::to_string(j) + ") - (" +
                            std::to_string(j) + "," + std::to_string(i) + ")",
                        I(i, j) - I(j, i), "must be 0 (an inertia tensor is symmetric)");
    // Principal moments: positive (definite) or non-negative, and each at most the sum of the
    // other two (a physical mass distribution).
    const Eigen::Vector3d l = detail::symmetric_eigenvalues(I);
    const double tol = 1e-9 * std::max(1.0, l.cwiseAbs().maxCoeff());
    if (definite ? !(l.minCoeff() > 0.0) : !(l.minCoeff() >= -tol))
      throw_invalid(f + ": smallest principal moment", l.minCoeff(),
                    definite ? "must be > 0 (symmetric positive definite)" : "must be >= 0");
    for (int i = 0; i < 3; ++i)
      if (l(i) > l((i + 1) % 3) + l((i + 2) % 3) + tol)
        throw_invalid(f + ": principal moment", l(i),
                      "must be <= the sum of the other two (triangle inequality of a mass "
                      "distribution)");
  }

  void assemble() {
    asm_.begin(body_);
    for (std::size_t t = 0; t < tanks_.size(); ++t) {
      const Tank& tk = tanks_[t];
      asm_.add_fixed(tk.centre, tk.fixed);
      for (const Element& e : tk.elements)
        asm_.add_element(tk.centre, e, static_cast<Eigen::Index>(t));
    }
    asm_.finish();
  }

  const detail::FlatElement& flat(Eigen::Index k) const {
    if (k < 0 || k >= asm_.count)
      throw std::out_of_range("spatial::Vehicle: element index " + std::to_string(k) +
                              " is not in [0, " + std::to_string(asm_.count) + ")");
    return asm_.element(k);
  }

  void check_size(const Eigen::Ref<const Eigen::VectorXd>& x, const char* what) const {
    if (x.size() != state_size())
      throw_invalid(std::string("spatial::Vehicle::") + what + ": x.size()",
                    static_cast<double>(x.size()),
                    "must equal the state size " + std::to_string(state_size()));
  }

  RigidBody body_;
  std::vector<Tank> tanks_;
  detail::Assembly asm_;
};

}  // namespace slosh::spatial
