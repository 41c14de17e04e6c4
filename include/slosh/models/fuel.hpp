// SPDX-License-Identifier: MIT
// The fuel: a fixed mass and N slosh elements of one kind, and its response to body motion.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/parameters.hpp"

namespace slosh {

namespace detail {
/// Tag of the library-internal constructors that skip validation (the caller validated).
struct Trusted {
  explicit Trusted() = default;
};
inline constexpr Trusted kTrusted{};
}  // namespace detail

/// Element n's share of the mass matrix and forces at one state (see Fuel::element_terms).
template <class Scalar>
struct ElementTerms {
  Eigen::Matrix<Scalar, 3, 1> B;  ///< coupling row of M between eta_dot_n and (v_x, v_z, theta_dot)
  Scalar D;                       ///< diagonal entry of M for eta_dot_n
  Scalar q;                       ///< generalized force minus velocity-product terms on eta_n
};

/// The fuel's terms at one state (the "Data" of Pinocchio's Model/Data split): computed once
/// per evaluation by Fuel::compute() and shared by every entry point (the vehicle's equations of
/// motion, the reduced rows of the actuator layer, the fuel response of the tank models).
/// Fixed N: everything on the stack. Dynamic N: B, D and q are heap vectors, resized on first
/// use, so a workspace reused across evaluations allocates only once.
template <class Scalar, int N>
struct FuelTerms {
  Eigen::Matrix<Scalar, 3, 3>
      A;  ///< rigid-speed block of M of the fuel alone (fixed mass + elements)
  Eigen::Matrix<Scalar, 3, 1> b;  ///< minus the fuel's velocity-product force on the rigid rows
  Eigen::Matrix<Scalar, 3, N> B;  ///< column n: coupling of eta_dot_n with (v_x, v_z, theta_dot)
  Eigen::Matrix<Scalar, N, 1> D;  ///< entry n: diagonal of M for eta_dot_n
  Eigen::Matrix<Scalar, N, 1> q;  ///< entry n: generalized force minus velocity products on eta_n
};

/// Result of Fuel::response() (and Vehicle::fuel_response()).
template <class Scalar, int N>
struct FuelResponse {
  Eigen::Matrix<Scalar, N, 1> eta_ddot;    ///< slosh accelerations [m/s^2 or rad/s^2]
  Eigen::Matrix<Scalar, 3, 1> fuel_force;  ///< force (x, z) [N] and moment about the tank
                                           ///< centre [N m], body axes, that the tank exerts
                                           ///< on the fuel (fixed mass and slosh elements)
};

/// The fuel of a tank: a fixed (non-sloshing) mass, its own parameter FixedMass, and N slosh
/// elements of one kind, in body axes with the origin at the tank centre. It knows nothing of
/// the dry vehicle: a Vehicle is a RigidBody plus a Fuel, and a tank under prescribed motion
/// (excitation/tank.hpp) is a Fuel alone.
///
/// State layout: the vehicle's, [v_x, v_z, theta, theta_dot, eta_1..N, eta_dot_1..N] (the body
/// speeds are those of the tank centre).
/// @tparam Element a SloshElement. @tparam N number of elements, or Eigen::Dynamic.
template <class Element, int N = Eigen::Dynamic>
class Fuel {
  static_assert(check_slosh_element<Element>());  // readable message per missing piece
  static_assert(N == Eigen::Dynamic || N >= 1,
                "Fuel<Element, N>: N must be >= 1 or Eigen::Dynamic");

 public:
  using ElementKind = Element;
  using Parameters = typename Element::Parameters;
  static constexpr int kModes = N;

  /// Builds and validates the fuel; throws std::invalid_argument naming the offending field,
  /// its value and the rule (at least one element, their number equal to N when N is fixed).
  /// @param fixed_required demand m0 > 0 (mass-spring models always carry a fixed mass).
  Fuel(const FixedMass& fixed, std::span<const Parameters> modes, bool fixed_required)
      : fixed_(fixed) {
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

  /// Library-internal: the fuel from parameters the caller has already validated (no checks,
  /// no allocation for fixed N), e.g. tanks::DepletingVehicle's right-hand side.
  Fuel(detail::Trusted, const FixedMass& fixed, std::span<const Parameters> modes) : fixed_(fixed) {
    if constexpr (N != Eigen::Dynamic) {
      for (long n = 0; n < N; ++n)
        modes_[static_cast<std::size_t>(n)] = modes[static_cast<std::size_t>(n)];
    } else {
      modes_.assign(modes.begin(), modes.end());
    }
  }

  /// Number of slosh elements.
  Eigen::Index mode_count() const { return static_cast<Eigen::Index>(modes_.size()); }
  /// Former name of mode_count().
  [[deprecated("use mode_count()")]] Eigen::Index modes() const { return mode_count(); }
  const FixedMass& fixed() const { return fixed_; }
  /// Parameters of element n (0-based).
  const Parameters& mode(Eigen::Index n) const { return modes_[static_cast<std::size_t>(n)]; }

  /// Fuel mass m0 + sum m_n [kg] (Eq. (3.4)).
  double mass() const {
    double mf = fixed_.m0;
    for (const auto& p : modes_) mf += Element::mass(p);
    return mf;
  }
  /// First moment about the tank centre with every element at rest, m0 L0 + sum m_n x_n(0)
  /// [kg m] (Eq. (3.5), errata E1).
  double first_moment_at_rest() const {
    double s = fixed_.m0 * fixed_.L0;
    for (const auto& p : modes_) s += Element::mass(p) * Element::rest_x(p);
    return s;
  }

  /// Mass centre of the fuel in body axes relative to the tank centre [m].
  template <class DX>
  Eigen::Matrix<typename DX::Scalar, 2, 1> mass_centre(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    Scalar sx(fixed_.m0 * fixed_.L0), sz(0);
    for (Eigen::Index n = 0; n < mode_count(); ++n) {
      const auto k = Element::kinematics(mode(n), Scalar(x(state_index::eta(n))));
      sx += Element::mass(mode(n)) * k.x;
      sz += Element::mass(mode(n)) * k.z;
    }
    return Eigen::Matrix<Scalar, 2, 1>(sx / mass(), sz / mass());
  }

  /// Potential energy of the elements [J] (Eq. (3.13); zero for pendulums).
  template <class DX>
  typename DX::Scalar potential_energy(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar U(0);
    for (Eigen::Index n = 0; n < mode_count(); ++n)
      U += Element::potential(mode(n), x(state_index::eta(n)));
    return U;
  }

  /// Power removed by the elements' dampers [W], >= 0.
  template <class DX>
  typename DX::Scalar dissipation_power(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar P(0);
    const Eigen::Index nm = mode_count();
    for (Eigen::Index n = 0; n < nm; ++n)
      P += Element::dissipation(mode(n), x(state_index::eta_dot(nm, n)));
    return P;
  }

  /// Fills `t` with the fuel's terms at state x (every element evaluated once).
  template <class DX, class Scalar>
  void compute(const Eigen::MatrixBase<DX>& x, FuelTerms<Scalar, N>& t) const {
    const Eigen::Index nm = mode_count();
    if constexpr (N == Eigen::Dynamic) {
      t.B.resize(3, nm);
      t.D.resize(nm);
      t.q.resize(nm);
    }
    t.A.setZero();
    t.b.setZero();
    add_fixed_point(fixed_.m0, fixed_.I0, fixed_.L0, Scalar(x(state_index::kVx)),
                    Scalar(x(state_index::kVz)), Scalar(x(state_index::kThetaDot)), t.A, t.b);
    for (Eigen::Index n = 0; n < nm; ++n) {
      const ElementTerms<Scalar> e = element_terms(x, n, t.A, t.b);
      t.B.col(n) = e.B;
      t.D(n) = e.D;
      t.q(n) = e.q;
    }
    mirror_lower(t.A);
  }

  /// The fuel response (see response(x, r)) from precomputed terms.
  template <class Scalar>
  FuelResponse<Scalar, N> response(const FuelTerms<Scalar, N>& t,
                                   const Eigen::Matrix<Scalar, 3, 1>& r) const {
    FuelResponse<Scalar, N> out;
    out.eta_ddot = (t.q - t.B.transpose() * r).cwiseQuotient(t.D);
    // Rigid rows restricted to the fuel: M_fuel r + sum B_n eta_ddot_n + velocity products.
    out.fuel_force = t.A * r + t.B * out.eta_ddot - t.b;
    return out;
  }

  /// Slosh response to a prescribed motion of the tank: given the state x and the body
  /// accelerations r = (v_x_dot, v_z_dot, theta_ddot) of the tank centre, the slosh
  /// accelerations from the element rows of M nu_dot = Q - b, and the force the tank must exert
  /// on the fuel. A uniform gravity field g enters by subtracting its body-axis components from
  /// (v_x_dot, v_z_dot) (equivalence principle). The building block of the tank-excitation
  /// models (thesis chapter 2).
  template <class DX>
  FuelResponse<typename DX::Scalar, N> response(
      const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<typename DX::Scalar, 3, 1>& r) const {
    FuelTerms<typename DX::Scalar, N> t;
    compute(x, t);
    return response(t, r);
  }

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

  /// Copies the lower triangle of a 3x3 block onto its upper triangle.
  template <class Scalar>
  static void mirror_lower(Eigen::Matrix<Scalar, 3, 3>& A) {
    A(0, 1) = A(1, 0);
    A(0, 2) = A(2, 0);
    A(1, 2) = A(2, 1);
  }

  /// Element n's coupling row, diagonal entry and generalized force; adds its rigid-body block
  /// to the lower triangle of A (the caller mirrors it, see mirror_lower()) and its
  /// velocity-product force to rhs.
  template <class DX, class Scalar>
  ElementTerms<Scalar> element_terms(const Eigen::MatrixBase<DX>& x, Eigen::Index n,
                                     Eigen::Matrix<Scalar, 3, 3>& A,
                                     Eigen::Matrix<Scalar, 3, 1>& rhs) const {
    const Eigen::Index nm = mode_count();
    const Parameters& p = mode(n);
    const double mu = Element::mass(p), J = Element::inertia(p), kappa = Element::kKappa;
    const Scalar vx = x(state_index::kVx), vz = x(state_index::kVz), w = x(state_index::kThetaDot);
    const Scalar eta = x(state_index::eta(n)), ed = x(state_index::eta_dot(nm, n));
    const auto k = Element::kinematics(p, eta);
    const Scalar Vx = vx + w * k.z + k.dx * ed;
    const Scalar Vz = vz - w * k.x + k.dz * ed;
    // Velocity-product part of the inertial acceleration of the point: J_dot nu + w x V.
    const Scalar bx = w * k.dz * ed + k.ddx * ed * ed + w * Vz;
    const Scalar bz = -w * k.dx * ed + k.ddz * ed * ed - w * Vx;
    // Each AD operation is a pass over the derivative array: the products with mu are formed
    // once and reused.
    const Scalar mx = mu * k.x, mz = mu * k.z, mdx = mu * k.dx, mdz = mu * k.dz;
    A(0, 0) += mu;
    A(1, 1) += mu;
    A(2, 0) += mz;
    A(2, 1) -= mx;
    A(2, 2) += mx * k.x + mz * k.z + J;
    rhs(0) -= mu * bx;
    rhs(1) -= mu * bz;
    rhs(2) -= mz * bx - mx * bz;
    ElementTerms<Scalar> e;
    e.B << mdx, mdz, mz * k.dx - mx * k.dz + J * kappa;
    e.D = mdx * k.dx + mdz * k.dz + J * kappa * kappa;
    e.q = Element::generalized_force(p, eta, ed) - (mdx * bx + mdz * bz);
    return e;
  }

 private:
  FixedMass fixed_;
  std::conditional_t<N == Eigen::Dynamic, std::vector<Parameters>,
                     std::array<Parameters, static_cast<std::size_t>(N == Eigen::Dynamic ? 1 : N)>>
      modes_{};
};

}  // namespace slosh
