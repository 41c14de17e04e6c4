// SPDX-License-Identifier: MIT
// The rigid-body-plus-slosh assembler: one vehicle template over slosh element kinds.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/parameters.hpp"

namespace slosh {

/// Momenta of the whole vehicle (rigid body, fixed fuel and slosh elements).
template <class Scalar>
struct Momentum {
  Eigen::Matrix<Scalar, 2, 1> body;      ///< linear momentum in body axes (x, z) [kg m/s]
  Eigen::Matrix<Scalar, 2, 1> inertial;  ///< linear momentum in inertial axes (X, Z) [kg m/s]
  Scalar angular_about_com;  ///< angular momentum about the system mass centre [kg m^2/s]
};

/// A rigid vehicle (RigidBody), an optional fixed fuel mass (FixedMass) and N slosh elements
/// of one kind (MassSpringElement or PendulumElement), moving in the pitch plane.
///
/// Equations of motion: Kane's form of the quasi-velocity Lagrange equations (3.1)-(3.3) with
/// generalized speeds nu = [v_x, v_z, theta_dot, eta_dot_1..N],
///   M(eta) nu_dot = Q(u, eta, eta_dot) - b(nu, eta),
/// where M = sum_i m_i J_i^T J_i + rotational terms is the mass matrix of the kinetic energy
/// T = nu^T M nu / 2, b the velocity-product (centripetal, Coriolis, frame-rotation) terms and
/// Q the thrust F (cos delta, sin delta) applied at x = -(h1 + h2), the pitching moment M and the
/// elements' own spring/damper forces. No assumption m0 L0 + sum m_n L_n = 0 is made (errata
/// E1). See docs/theory.md for the derivation.
///
/// M has arrowhead structure (each slosh coordinate couples only to the rigid-body speeds), so
/// the solve costs O(N): a 3x3 Schur complement. For fixed N nothing is allocated.
///
/// @tparam Element slosh element kind.
/// @tparam N number of slosh coordinates, or Eigen::Dynamic.
/// Member functions are templated on the Scalar of the state (double, or Eigen's
/// AutoDiffScalar for derivatives); parameters are double.
template <class Element, int N = Eigen::Dynamic>
class Vehicle {
 public:
  using ElementKind = Element;
  using Mode = typename Element::Mode;
  static constexpr int kModes = N;
  /// Compile-time number of states, 4 + 2N (Eigen::Dynamic when N is).
  static constexpr int kStates = kStateSize<N>;
  template <class Scalar>
  using State = StateVector<Scalar, N>;

  /// Builds and validates a vehicle. Throws std::invalid_argument naming the offending field,
  /// its value and the rule (every parameter finite, masses > 0, stiffness > 0, damping >= 0,
  /// the number of modes equal to N when N is fixed, at least one mode).
  /// @param fixed_required mass-spring models always carry a fixed mass m0 > 0; pendulum
  ///        models may set m0 = 0 (no fixed mass).
  Vehicle(const RigidBody& body, const FixedMass& fixed, std::span<const Mode> modes,
          bool fixed_required)
      : body_(body), fixed_(fixed) {
    validate(body_);
    validate(fixed_, fixed_required);
    const auto count = static_cast<long>(modes.size());
    if (count < 1) throw_invalid("modes.size()", 0.0, "at least one slosh mode is required");
    if constexpr (N != Eigen::Dynamic) {
      if (count != N) {
        throw_invalid("modes.size()", static_cast<double>(count),
                      "must equal the template parameter N = " + std::to_string(N));
      }
      for (long n = 0; n < N; ++n)
        modes_[static_cast<std::size_t>(n)] = modes[static_cast<std::size_t>(n)];
    } else {
      modes_.assign(modes.begin(), modes.end());
    }
    for (long n = 0; n < count; ++n) Element::validate(mode(n), n);
  }

  /// Number of slosh coordinates.
  Eigen::Index modes() const { return static_cast<Eigen::Index>(modes_.size()); }
  /// Number of states, 4 + 2N.
  Eigen::Index state_size() const { return 4 + 2 * modes(); }
  const RigidBody& body() const { return body_; }
  const FixedMass& fixed() const { return fixed_; }
  const Mode& mode(Eigen::Index n) const { return modes_[static_cast<std::size_t>(n)]; }

  /// Fuel mass m_f = m0 + sum m_n [kg] (Eq. (3.4)).
  double fuel_mass() const {
    double mf = fixed_.m0;
    for (const auto& p : modes_) mf += Element::mass(p);
    return mf;
  }
  /// Total mass m + m_f [kg].
  double total_mass() const { return body_.m + fuel_mass(); }
  /// Axial acceleration at rest with delta = 0: F / (m + m_f) [m/s^2] (Eq. (3.20)).
  double nominal_axial_acceleration() const { return body_.F / total_mass(); }
  /// First moment of the fuel about the tank centre with every slosh coordinate at rest,
  /// m0 L0 + sum m_n x_n(0) [kg m]. The printed equations (3.16)-(3.19) hold only when it is
  /// zero (Eq. (3.5), errata E1); this library does not need it to be.
  double fuel_first_moment_at_rest() const {
    double s = fixed_.m0 * fixed_.L0;
    for (const auto& p : modes_) s += Element::mass(p) * Element::rest_x(p);
    return s;
  }

  /// A zero state of the right size.
  template <class Scalar = double>
  State<Scalar> zero_state() const {
    return State<Scalar>::Zero(state_size());
  }

  /// Throws std::invalid_argument unless x has 4 + 2N entries, all finite.
  template <class Derived>
  void check_state(const Eigen::MatrixBase<Derived>& x, std::string_view what = "state") const {
    if (x.size() != state_size()) {
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal 4 + 2N = " + std::to_string(state_size()));
    }
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double v = scalar_value(x(i));
      if (!std::isfinite(v))
        throw_invalid(indexed(what, static_cast<long>(i)), v, "must be finite");
    }
  }

  /// State derivative x_dot = f(x, u) into `xdot` (which must not alias x).
  /// Allocation-free for fixed N; for double states it throws slosh::NumericalError if the
  /// result is not finite (e.g. a non-finite state was passed).
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    using Scalar = typename DX::Scalar;
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);  // Eigen's documented idiom
    const Eigen::Index nm = modes();
    eigen_assert(x.size() == state_size() && xdot.size() == state_size());
    Eigen::Matrix<Scalar, 3, 1> rhs;
    Eigen::Matrix<Scalar, 3, 3> schur;
    rigid_terms(x, u, schur, rhs);
    // Pass 1: fold every element into the 3x3 Schur complement of the arrowhead mass matrix.
    auto fold = [&](const ElementTerms<Scalar>& e) {
      schur.noalias() -= (e.B * e.B.transpose()) / e.D;
      rhs.noalias() -= e.B * (e.q / e.D);
    };
    if constexpr (N != Eigen::Dynamic) {
      std::array<ElementTerms<Scalar>, static_cast<std::size_t>(N)> cache;
      for (Eigen::Index n = 0; n < nm; ++n) {
        cache[static_cast<std::size_t>(n)] = element_terms(x, n, schur, rhs);
        fold(cache[static_cast<std::size_t>(n)]);
      }
      const Eigen::Matrix<Scalar, 3, 1> r = schur.llt().solve(rhs);
      for (Eigen::Index n = 0; n < nm; ++n) {
        const auto& e = cache[static_cast<std::size_t>(n)];
        xdot(state_index::eta_dot(nm, n)) = (e.q - e.B.dot(r)) / e.D;
      }
      write_rigid(x, r, xdot);
    } else {
      for (Eigen::Index n = 0; n < nm; ++n) fold(element_terms(x, n, schur, rhs));
      const Eigen::Matrix<Scalar, 3, 1> r = schur.llt().solve(rhs);
      Eigen::Matrix<Scalar, 3, 3> unused_s = Eigen::Matrix<Scalar, 3, 3>::Zero();
      Eigen::Matrix<Scalar, 3, 1> unused_r = Eigen::Matrix<Scalar, 3, 1>::Zero();
      for (Eigen::Index n = 0; n < nm; ++n) {
        const auto e = element_terms(x, n, unused_s, unused_r);
        xdot(state_index::eta_dot(nm, n)) = (e.q - e.B.dot(r)) / e.D;
      }
      write_rigid(x, r, xdot);
    }
    for (Eigen::Index n = 0; n < nm; ++n)
      xdot(state_index::eta(n)) = x(state_index::eta_dot(nm, n));
    if constexpr (std::is_same_v<Scalar, double>) {
      if (!xdot.allFinite()) {
        throw NumericalError(
            "Vehicle::derivative produced a non-finite state derivative "
            "(non-finite state or input?)");
      }
    }
  }

  /// State derivative returned by value.
  template <class DX>
  State<typename DX::Scalar> derivative(const Eigen::MatrixBase<DX>& x,
                                        const Inputs<typename DX::Scalar>& u) const {
    State<typename DX::Scalar> xdot(state_size());
    derivative(x, u, xdot);
    return xdot;
  }

  /// Mass matrix M(eta) over nu = [v_x, v_z, theta_dot, eta_dot], symmetric positive definite,
  /// such that the kinetic energy is nu^T M nu / 2.
  template <class DX>
  DofMatrix<typename DX::Scalar, N> mass_matrix(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    const Eigen::Index nm = modes();
    DofMatrix<Scalar, N> Mm = DofMatrix<Scalar, N>::Zero(3 + nm, 3 + nm);
    Eigen::Matrix<Scalar, 3, 3> A;
    Eigen::Matrix<Scalar, 3, 1> unused;
    rigid_terms(x, Inputs<Scalar>{}, A, unused);
    for (Eigen::Index n = 0; n < nm; ++n) {
      const auto e = element_terms(x, n, A, unused);
      Mm.template block<3, 1>(0, 3 + n) = e.B;
      Mm.template block<1, 3>(3 + n, 0) = e.B.transpose();
      Mm(3 + n, 3 + n) = e.D;
    }
    Mm.template topLeftCorner<3, 3>() = A;
    return Mm;
  }

  /// Kinetic energy T [J], summed body by body from the point velocities (Eqs. (3.12), (4.8)).
  template <class DX>
  typename DX::Scalar kinetic_energy(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    Scalar T(0);
    for_each_body(x, [&](double mu, double J, const Scalar& omega, const Scalar&, const Scalar&,
                         const Scalar& Vx, const Scalar& Vz) {
      T += 0.5 * mu * (Vx * Vx + Vz * Vz) + 0.5 * J * omega * omega;
    });
    return T;
  }

  /// Potential energy U of the slosh springs [J] (Eq. (3.13); zero for pendulums).
  template <class DX>
  typename DX::Scalar potential_energy(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar U(0);
    for (Eigen::Index n = 0; n < modes(); ++n)
      U += Element::potential(mode(n), x(state_index::eta(n)));
    return U;
  }

  /// Total mechanical energy T + U [J].
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    return kinetic_energy(x) + potential_energy(x);
  }

  /// Power removed by the slosh dampers [W], >= 0. With F = 0 and M = 0, dE/dt = -this.
  template <class DX>
  typename DX::Scalar dissipation_power(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar P(0);
    const Eigen::Index nm = modes();
    for (Eigen::Index n = 0; n < nm; ++n)
      P += Element::dissipation(mode(n), x(state_index::eta_dot(nm, n)));
    return P;
  }

  /// Linear momentum (body and inertial axes, the latter using theta) and angular momentum
  /// about the system mass centre. Both are conserved when F = 0 and M = 0.
  /// Inertial axes: X = cos(theta) x + sin(theta) z, Z = -sin(theta) x + cos(theta) z.
  template <class DX>
  Momentum<typename DX::Scalar> momentum(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    using std::cos;
    using std::sin;
    Scalar px(0), pz(0), hO(0), sx(0), sz(0);
    double mass = 0.0;
    for_each_body(x, [&](double mu, double J, const Scalar& omega, const Scalar& rx,
                         const Scalar& rz, const Scalar& Vx, const Scalar& Vz) {
      px += mu * Vx;
      pz += mu * Vz;
      hO += mu * (rz * Vx - rx * Vz) + J * omega;
      sx += mu * rx;
      sz += mu * rz;
      mass += mu;
    });
    const Scalar xc = sx / mass, zc = sz / mass;
    const Scalar th = x(state_index::kTheta);
    Momentum<Scalar> out;
    out.body << px, pz;
    out.inertial << cos(th) * px + sin(th) * pz, -sin(th) * px + cos(th) * pz;
    out.angular_about_com = hO - (zc * px - xc * pz);
    return out;
  }

  /// Fuel mass centre (m0 and every slosh mass) in body axes relative to the tank centre [m].
  template <class DX>
  Eigen::Matrix<typename DX::Scalar, 2, 1> fuel_mass_centre(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    Scalar sx(fixed_.m0 * fixed_.L0), sz(0);
    for (Eigen::Index n = 0; n < modes(); ++n) {
      const auto k = Element::kinematics(mode(n), Scalar(x(state_index::eta(n))));
      sx += Element::mass(mode(n)) * k.x;
      sz += Element::mass(mode(n)) * k.z;
    }
    return Eigen::Matrix<Scalar, 2, 1>(sx / fuel_mass(), sz / fuel_mass());
  }

  /// Result of reduced_rigid_dynamics().
  template <class Scalar>
  struct ReducedDynamics {
    Eigen::Matrix<Scalar, 3, 3> S;  ///< Schur complement of the slosh block of M (SPD)
    Eigen::Matrix<Scalar, 3, 1> c;  ///< velocity-product and slosh spring/damper terms
  };

  /// The rigid-body rows after eliminating the slosh accelerations exactly:
  ///   S [v_x_dot, v_z_dot, theta_ddot]^T = (F cos delta, F sin delta, M + F (h1+h2) sin delta) +
  ///   c.
  /// This generalizes the control transformation (3.26)-(3.28) and (4.19)-(4.23) (which assume
  /// a_x = F/(m+m_f) and, for the mass-spring model, m0 L0 + sum m_n L_n = 0) to any state and
  /// parameters; the actuator layer inverts it for (delta, M).
  template <class DX>
  ReducedDynamics<typename DX::Scalar> reduced_rigid_dynamics(
      const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    ReducedDynamics<Scalar> out;
    rigid_terms(x, Inputs<Scalar>{}, out.S, out.c);
    out.c(0) -= body_.F;  // remove the thrust at delta = 0 that rigid_terms added
    for (Eigen::Index n = 0; n < modes(); ++n) {
      const auto e = element_terms(x, n, out.S, out.c);
      out.S.noalias() -= (e.B * e.B.transpose()) / e.D;
      out.c.noalias() -= e.B * (e.q / e.D);
    }
    return out;
  }

  /// reduced_rigid_dynamics() and the slosh response of prescribed_motion() in one pass:
  /// r = choose(reduced) gives the body accelerations (v_x_dot, v_z_dot, theta_ddot) from the
  /// reduced rows, then slosh(n, eta_ddot_n) receives eta_ddot_n = (q_n - B_n . r) / D_n. For
  /// fixed N each element's terms are computed once (cached on the stack); for dynamic N twice,
  /// so that nothing is allocated. Returns r.
  template <class DX, class Choose, class Slosh>
  Eigen::Matrix<typename DX::Scalar, 3, 1> reduced_then_slosh(const Eigen::MatrixBase<DX>& x,
                                                              Choose&& choose,
                                                              Slosh&& slosh) const {
    using Scalar = typename DX::Scalar;
    const Eigen::Index nm = modes();
    ReducedDynamics<Scalar> red;
    rigid_block(x, red.S, red.c);
    auto fold = [&](const ElementTerms<Scalar>& e) {
      red.S.noalias() -= (e.B * e.B.transpose()) / e.D;
      red.c.noalias() -= e.B * (e.q / e.D);
    };
    Eigen::Matrix<Scalar, 3, 1> r;
    if constexpr (N != Eigen::Dynamic) {
      std::array<ElementTerms<Scalar>, static_cast<std::size_t>(N)> cache;
      for (Eigen::Index n = 0; n < nm; ++n) {
        cache[static_cast<std::size_t>(n)] = element_terms(x, n, red.S, red.c);
        fold(cache[static_cast<std::size_t>(n)]);
      }
      r = choose(static_cast<const ReducedDynamics<Scalar>&>(red));
      for (Eigen::Index n = 0; n < nm; ++n) {
        const auto& e = cache[static_cast<std::size_t>(n)];
        slosh(n, Scalar((e.q - e.B.dot(r)) / e.D));
      }
    } else {
      for (Eigen::Index n = 0; n < nm; ++n) fold(element_terms(x, n, red.S, red.c));
      r = choose(static_cast<const ReducedDynamics<Scalar>&>(red));
      Eigen::Matrix<Scalar, 3, 3> unused_s = Eigen::Matrix<Scalar, 3, 3>::Zero();
      Eigen::Matrix<Scalar, 3, 1> unused_r = Eigen::Matrix<Scalar, 3, 1>::Zero();
      for (Eigen::Index n = 0; n < nm; ++n) {
        const auto e = element_terms(x, n, unused_s, unused_r);
        slosh(n, Scalar((e.q - e.B.dot(r)) / e.D));
      }
    }
    return r;
  }

  /// Result of prescribed_motion().
  template <class Scalar>
  struct PrescribedMotion {
    Eigen::Matrix<Scalar, N, 1> eta_ddot;    ///< slosh accelerations [m/s^2 or rad/s^2]
    Eigen::Matrix<Scalar, 3, 1> fuel_force;  ///< force (x, z) [N] and moment about the tank
                                             ///< centre [N m], body axes, that the tank exerts
                                             ///< on the fuel (fixed mass and slosh elements)
  };

  /// Slosh response to a prescribed motion of the vehicle body: given the state x and the
  /// body accelerations r = (v_x_dot, v_z_dot, theta_ddot), the slosh accelerations from the
  /// element rows of M nu_dot = Q - b, and the force the tank must exert on the fuel. A uniform
  /// gravity field g enters by subtracting its body-axis components from (v_x_dot, v_z_dot)
  /// (equivalence principle); thrust, moment and the dry body play no part. This is the
  /// building block of the tank-excitation models (thesis chapter 2).
  template <class DX>
  PrescribedMotion<typename DX::Scalar> prescribed_motion(
      const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<typename DX::Scalar, 3, 1>& r) const {
    using Scalar = typename DX::Scalar;
    const Eigen::Index nm = modes();
    PrescribedMotion<Scalar> out;
    out.eta_ddot.resize(nm);
    Eigen::Matrix<Scalar, 3, 3> A = Eigen::Matrix<Scalar, 3, 3>::Zero();
    Eigen::Matrix<Scalar, 3, 1> rhs = Eigen::Matrix<Scalar, 3, 1>::Zero();
    add_fixed_point(fixed_.m0, fixed_.I0, fixed_.L0, Scalar(x(state_index::kVx)),
                    Scalar(x(state_index::kVz)), Scalar(x(state_index::kThetaDot)), A, rhs);
    Eigen::Matrix<Scalar, 3, 1> coupling = Eigen::Matrix<Scalar, 3, 1>::Zero();
    for (Eigen::Index n = 0; n < nm; ++n) {
      const auto e = element_terms(x, n, A, rhs);
      out.eta_ddot(n) = (e.q - e.B.dot(r)) / e.D;
      coupling += e.B * out.eta_ddot(n);
    }
    // Rigid rows restricted to the fuel: M_fuel r + sum B_n eta_ddot_n + velocity products.
    out.fuel_force = A * r + coupling - rhs;
    return out;
  }

 private:
  template <class Scalar>
  struct ElementTerms {
    Eigen::Matrix<Scalar, 3, 1>
        B;     ///< coupling row of M between eta_dot_n and (v_x, v_z, theta_dot)
    Scalar D;  ///< diagonal entry of M for eta_dot_n
    Scalar q;  ///< generalized force minus velocity-product terms on eta_n
  };

  /// Adds a body fixed at (px, 0) with mass mu and inertia J to the rigid block A and its
  /// velocity products (w x V) to rhs.
  template <class Scalar>
  static void add_fixed_point(double mu, double J, double px, const Scalar& vx, const Scalar& vz,
                              const Scalar& w, Eigen::Matrix<Scalar, 3, 3>& A,
                              Eigen::Matrix<Scalar, 3, 1>& rhs) {
    A(2, 2) += J;
    if (mu == 0.0) return;
    const Scalar Vz = vz - w * px;
    const Scalar bx = w * Vz, bz = -w * vx;
    A(0, 0) += mu;
    A(1, 1) += mu;
    A(1, 2) -= mu * px;
    A(2, 1) -= mu * px;
    A(2, 2) += mu * px * px;
    rhs(0) -= mu * bx;
    rhs(1) -= mu * bz;
    rhs(2) -= mu * (-px * bz);
  }

  /// Rigid-body block of M and right-hand side (thrust, moment, velocity products) for the
  /// vehicle body at (-h1, 0) and the fixed mass at (L0, 0).
  template <class DX, class Scalar>
  void rigid_terms(const Eigen::MatrixBase<DX>& x, const Inputs<Scalar>& u,
                   Eigen::Matrix<Scalar, 3, 3>& A, Eigen::Matrix<Scalar, 3, 1>& rhs) const {
    using std::cos;
    using std::sin;
    const Scalar sd = sin(u.delta);
    rhs << body_.F * cos(u.delta), body_.F * sd, u.M + body_.F * (body_.h1 + body_.h2) * sd;
    add_rigid_bodies(x, A, rhs);
  }

  /// rigid_terms() without the inputs: no thrust, no moment, no sin/cos of delta.
  template <class DX, class Scalar>
  void rigid_block(const Eigen::MatrixBase<DX>& x, Eigen::Matrix<Scalar, 3, 3>& A,
                   Eigen::Matrix<Scalar, 3, 1>& rhs) const {
    rhs.setZero();
    add_rigid_bodies(x, A, rhs);
  }

  /// Sets A to the rigid block of the body and the fixed mass and subtracts their velocity
  /// products from rhs (shared by rigid_terms and rigid_block).
  template <class DX, class Scalar>
  void add_rigid_bodies(const Eigen::MatrixBase<DX>& x, Eigen::Matrix<Scalar, 3, 3>& A,
                        Eigen::Matrix<Scalar, 3, 1>& rhs) const {
    const Scalar vx = x(state_index::kVx), vz = x(state_index::kVz), w = x(state_index::kThetaDot);
    A.setZero();
    add_fixed_point(body_.m, body_.I, -body_.h1, vx, vz, w, A, rhs);
    add_fixed_point(fixed_.m0, fixed_.I0, fixed_.L0, vx, vz, w, A, rhs);
  }

  /// Element n's coupling row, diagonal entry and generalized force; adds its rigid-body block
  /// to A and its velocity-product force to rhs.
  template <class DX, class Scalar>
  ElementTerms<Scalar> element_terms(const Eigen::MatrixBase<DX>& x, Eigen::Index n,
                                     Eigen::Matrix<Scalar, 3, 3>& A,
                                     Eigen::Matrix<Scalar, 3, 1>& rhs) const {
    const Eigen::Index nm = modes();
    const Mode& p = mode(n);
    const double mu = Element::mass(p), J = Element::inertia(p), kappa = Element::kKappa;
    const Scalar vx = x(state_index::kVx), vz = x(state_index::kVz), w = x(state_index::kThetaDot);
    const Scalar eta = x(state_index::eta(n)), ed = x(state_index::eta_dot(nm, n));
    const auto k = Element::kinematics(p, eta);
    const Scalar Vx = vx + w * k.z + k.dx * ed;
    const Scalar Vz = vz - w * k.x + k.dz * ed;
    // Velocity-product part of the inertial acceleration of the point: J_dot nu + w x V.
    const Scalar bx = w * k.dz * ed + k.ddx * ed * ed + w * Vz;
    const Scalar bz = -w * k.dx * ed + k.ddz * ed * ed - w * Vx;
    A(0, 0) += mu;
    A(1, 1) += mu;
    A(0, 2) += mu * k.z;
    A(2, 0) += mu * k.z;
    A(1, 2) -= mu * k.x;
    A(2, 1) -= mu * k.x;
    A(2, 2) += mu * (k.x * k.x + k.z * k.z) + J;
    rhs(0) -= mu * bx;
    rhs(1) -= mu * bz;
    rhs(2) -= mu * (k.z * bx - k.x * bz);
    ElementTerms<Scalar> e;
    e.B << mu * k.dx, mu * k.dz, mu * (k.z * k.dx - k.x * k.dz) + J * kappa;
    e.D = mu * (k.dx * k.dx + k.dz * k.dz) + J * kappa * kappa;
    e.q = Element::generalized_force(p, eta, ed) - mu * (k.dx * bx + k.dz * bz);
    return e;
  }

  template <class DX, class Scalar, class DXd>
  static void write_rigid(const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<Scalar, 3, 1>& r,
                          DXd& xdot) {
    xdot(state_index::kVx) = r(0);
    xdot(state_index::kVz) = r(1);
    xdot(state_index::kTheta) = x(state_index::kThetaDot);
    xdot(state_index::kThetaDot) = r(2);
  }

  /// Calls f(mass, inertia, absolute angular rate, x, z, V_x, V_z) for every body.
  template <class DX, class Fn>
  void for_each_body(const Eigen::MatrixBase<DX>& x, Fn&& f) const {
    using Scalar = typename DX::Scalar;
    const Eigen::Index nm = modes();
    const Scalar vx = x(state_index::kVx), vz = x(state_index::kVz), w = x(state_index::kThetaDot);
    const Scalar zero(0);
    f(body_.m, body_.I, w, Scalar(-body_.h1), zero, vx, Scalar(vz + w * body_.h1));
    if (fixed_.m0 > 0.0 || fixed_.I0 > 0.0) {
      f(fixed_.m0, fixed_.I0, w, Scalar(fixed_.L0), zero, vx, Scalar(vz - w * fixed_.L0));
    }
    for (Eigen::Index n = 0; n < nm; ++n) {
      const Mode& p = mode(n);
      const Scalar ed = x(state_index::eta_dot(nm, n));
      const auto k = Element::kinematics(p, Scalar(x(state_index::eta(n))));
      f(Element::mass(p), Element::inertia(p), Scalar(w + Element::kKappa * ed), k.x, k.z,
        Scalar(vx + w * k.z + k.dx * ed), Scalar(vz - w * k.x + k.dz * ed));
    }
  }

  RigidBody body_;
  FixedMass fixed_;
  std::conditional_t<N == Eigen::Dynamic, std::vector<Mode>,
                     std::array<Mode, static_cast<std::size_t>(N == Eigen::Dynamic ? 1 : N)>>
      modes_{};
};

}  // namespace slosh
