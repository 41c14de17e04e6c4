// SPDX-License-Identifier: MIT
// The rigid-body-plus-slosh assembler: one vehicle template over slosh element kinds.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/space.hpp"
#include "slosh/core/state.hpp"
#include "slosh/core/state_layout.hpp"
#include "slosh/models/elements.hpp"
#include "slosh/models/fuel.hpp"
#include "slosh/models/parameters.hpp"
#include "slosh/models/plants/plant.hpp"

namespace slosh {

/// The largest fixed number of slosh modes, Vehicle<Element, N> with N <= 32 (benchmarked up to
/// it: docs/benchmarks.md); above it use N = Eigen::Dynamic (same results, heap workspaces).
inline constexpr int kMaxFixedModes = 32;

namespace detail {
/// x = S^-1 b for a symmetric positive definite 3x3 S, by an unrolled square-root-free
/// Cholesky (LDL^T) factorization: stable without pivoting for SPD matrices, and written out
/// so that a Scalar of automatic differentiation compiles to straight-line code (Eigen's
/// LLT instantiates its blocked kernels for every scalar type). Only the lower triangle of S
/// is read.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 1> solve_spd3(const Eigen::Matrix<Scalar, 3, 3>& S,
                                       const Eigen::Matrix<Scalar, 3, 1>& b) {
  const Scalar d0 = S(0, 0);
  const Scalar l10 = S(1, 0) / d0, l20 = S(2, 0) / d0;
  const Scalar d1 = S(1, 1) - l10 * S(1, 0);
  const Scalar l21 = (S(2, 1) - l20 * S(1, 0)) / d1;
  const Scalar d2 = S(2, 2) - l20 * S(2, 0) - l21 * (l21 * d1);
  const Scalar y1 = b(1) - l10 * b(0);
  const Scalar y2 = b(2) - l20 * b(0) - l21 * y1;
  Eigen::Matrix<Scalar, 3, 1> x;
  x(2) = y2 / d2;
  x(1) = y1 / d1 - l21 * x(2);
  x(0) = b(0) / d0 - l10 * x(1) - l20 * x(2);
  return x;
}
}  // namespace detail

/// Momenta of the whole vehicle (rigid body, fixed fuel and slosh elements).
template <class Scalar>
struct Momentum {
  Eigen::Matrix<Scalar, 2, 1> body;      ///< linear momentum in body axes (x, z) [kg m/s]
  Eigen::Matrix<Scalar, 2, 1> inertial;  ///< linear momentum in inertial axes (X, Z) [kg m/s]
  Scalar angular_about_com;  ///< angular momentum about the system mass centre [kg m^2/s]
};

/// A vehicle's terms at one state (the "Data" of Pinocchio's Model/Data split, the Vehicle
/// being the Model): the fuel's terms plus the reduced rigid rows
///   S r = c + tau(delta, M),  r = (v_x_dot, v_z_dot, theta_ddot),
/// tau = (F cos delta, F sin delta, M + F (h1 + h2) sin delta), obtained by eliminating the slosh
/// accelerations from the arrowhead mass matrix. Computed once per evaluation by
/// Vehicle::compute() and shared by derivative(), the actuator layer (exact inversion, limits)
/// and the ideal plant; the inputs enter only afterwards. For slosh::Dual states of many
/// directions (detail::LocalAD, fuel.hpp) Vehicle::compute() keeps the element terms B, D, q,
/// Doff in their element-local form only (FuelTerms::local); Fuel::compute() fills both.
template <class Scalar, int N>
struct VehicleTerms : FuelTerms<Scalar, N> {
  Eigen::Matrix<Scalar, 3, 3>
      S;  ///< Schur complement of the slosh block of M (SPD) [kg, kg m, kg m^2]
  Eigen::Matrix<Scalar, 3, 1> c;  ///< reduced velocity-product and element forces (no inputs)
};

namespace detail {
template <class E>
struct ParametersOf {
  using type = typename E::Parameters;
};
template <>
struct ParametersOf<void> {
  using type = void;
};
}  // namespace detail

/// A rigid vehicle (RigidBody), an optional fixed fuel mass (FixedMass) and slosh elements in
/// one or more groups (Elements<E, N>, possibly of different kinds, e.g. one tank modelled by a
/// mass-spring mode and another by a pendulum), written against a space Sp (Planar: the pitch
/// plane). Vehicle<Element, N> is the vehicle of one element kind.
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
/// @tparam Sp the space (Planar). @tparam Groups one or more Elements<E, N>.
/// (The largest fixed number of slosh coordinates is kMaxFixedModes = 32; above it use
/// Eigen::Dynamic.)
/// Member functions are templated on the Scalar of the state (double, or an AD scalar for
/// derivatives: slosh::Dual or Eigen's AutoDiffScalar); parameters are double.
template <class Sp, class... Groups>
class VehicleOf {
 public:
  /// The fuel type (fixed mass and element groups).
  using FuelType = FuelOf<Sp, Groups...>;

 private:
  static constexpr int N = FuelType::kCoordinates;
  static_assert(N == Eigen::Dynamic || N <= kMaxFixedModes,
                "slosh: a fixed number of slosh modes N must be <= slosh::kMaxFixedModes = 32 "
                "(above it the fixed-size AD Jacobian, (4 + 2N)^2 derivatives on the stack, "
                "costs more than it saves): use Eigen::Dynamic, e.g. make_vehicle(parameters)");

 public:
  using SpaceType = Sp;
  /// The inputs this plant takes (Inputs{delta, M} in the plane).
  template <class Scalar>
  using Input = typename Sp::template Input<Scalar>;
  /// The element kind of a single-group vehicle (void when it has several groups).
  using ElementKind = typename FuelType::ElementKind;
  /// The element's parameter type of a single-group vehicle (e.g. MassSpringMode,
  /// PendulumMode; void when it has several groups).
  using Parameters = typename detail::ParametersOf<ElementKind>::type;
  /// Former name of Parameters (deprecated; kept one minor version).
  using Mode [[deprecated("use Parameters")]] = Parameters;
  /// Compile-time number of slosh elements, or Eigen::Dynamic.
  static constexpr int kModes = FuelType::kElements;
  /// Compile-time number of slosh coordinates nq, or Eigen::Dynamic (kModes for elements of
  /// one coordinate each).
  static constexpr int kCoordinates = N;
  /// Compile-time number of states, 4 + 2 nq (Eigen::Dynamic when nq is).
  static constexpr int kStates = kStateSize<N>;
  template <class Scalar>
  using State = StateVector<Scalar, N>;
  /// The per-evaluation workspace of this vehicle (compute()).
  template <class Scalar>
  using Terms = VehicleTerms<Scalar, N>;

  /// Builds and validates a vehicle. Throws std::invalid_argument naming the offending field,
  /// its value and the rule (every parameter finite, masses > 0, stiffness > 0, damping >= 0,
  /// the number of modes equal to N when N is fixed, at least one mode).
  /// @param fixed_required mass-spring models always carry a fixed mass m0 > 0; pendulum
  ///        models may set m0 = 0 (no fixed mass).
  VehicleOf(const RigidBody& body, const FixedMass& fixed,
            std::span<const typename FuelType::template Group<0>::Parameters> modes,
            bool fixed_required) requires(sizeof...(Groups) == 1)
      : body_(checked(body)), fuel_(fixed, modes, fixed_required) {}
  /// A vehicle of several element groups, one parameter span per group (e.g. one mass-spring
  /// mode and one pendulum); errors name "groups[g].size()" and element n over the vehicle.
  VehicleOf(const RigidBody& body, const FixedMass& fixed, bool fixed_required,
            std::span<const typename Groups::Parameters>... groups)
      : body_(checked(body)), fuel_(fixed, fixed_required, groups...) {}
  /// A vehicle from its dry body and its fuel (validated when the Fuel was built).
  VehicleOf(const RigidBody& body, const FuelType& fuel) : body_(checked(body)), fuel_(fuel) {}

  /// Library-internal: a vehicle from a body the caller has already validated (no checks).
  VehicleOf(detail::Trusted, const RigidBody& body, const FuelType& fuel)
      : body_(body), fuel_(fuel) {}

  /// Number of slosh elements (equal to the number of coordinates when every element has one).
  Eigen::Index mode_count() const { return fuel_.mode_count(); }
  /// Number of slosh coordinates nq (the sum of every element's kDof).
  Eigen::Index coordinate_count() const { return fuel_.coordinate_count(); }
  /// Former name of mode_count().
  [[deprecated("use mode_count()")]] Eigen::Index modes() const { return mode_count(); }
  /// Number of states, 4 + 2 nq.
  Eigen::Index state_size() const { return Sp::kRigidStates + 2 * coordinate_count(); }
  /// The named layout of the state (rigid states, slosh coordinates, their rates).
  StateLayout<Sp> layout() const { return fuel_.layout(); }
  const RigidBody& body() const { return body_; }
  const FixedMass& fixed() const { return fuel_.fixed(); }
  /// Parameters of element n (0-based) of a single-group vehicle.
  decltype(auto) mode(Eigen::Index n) const requires(sizeof...(Groups) == 1) {
    return fuel_.mode(n);
  }
  /// The fuel: fixed mass and slosh elements.
  const FuelType& fuel() const { return fuel_; }

  /// Fuel mass m_f = m0 + sum m_n [kg] (Eq. (3.4)).
  double fuel_mass() const { return fuel_.mass(); }
  /// Total mass m + m_f [kg].
  double total_mass() const { return body_.m + fuel_mass(); }
  /// Axial acceleration at rest with delta = 0: F / (m + m_f) [m/s^2] (Eq. (3.20)).
  double nominal_axial_acceleration() const { return body_.F / total_mass(); }
  /// First moment of the fuel about the tank centre with every slosh coordinate at rest,
  /// m0 L0 + sum m_n x_n(0) [kg m]. The printed equations (3.16)-(3.19) hold only when it is
  /// zero (Eq. (3.5), errata E1); this library does not need it to be.
  double fuel_first_moment_at_rest() const { return fuel_.first_moment_at_rest(); }

  /// Column names of the state: v_x, v_z, theta, theta_dot, then every element's coordinates
  /// named by its kind and 1-based index n (e.g. s_n or psi_n), then their rates (s_n_dot or
  /// psi_n_dot): layout().names().
  std::vector<std::string> state_names() const { return layout().names(); }

  /// The inputs the vehicle feels under the command u: u itself (a wrapping plant, e.g. a
  /// rate-limited gimbal or a delay, answers with the gimbal angle the vehicle actually has).
  template <class DX, class S>
  Input<S> actual_inputs(const Eigen::MatrixBase<DX>& /*x*/, const Input<S>& u) const {
    return u;
  }

  /// The vehicle feels the command itself.
  GimbalPath gimbal_path() const { return {}; }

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

  /// The per-evaluation terms at state x into `t` (every element evaluated once). Reuse one
  /// VehicleTerms across calls for dynamic N to avoid allocating.
  template <class DX, class Scalar>
  void compute(const Eigen::MatrixBase<DX>& x, VehicleTerms<Scalar, N>& t) const {
    check_size(x.size(), "Vehicle::compute: x.size()");
    fuel_.compute(x, t, /*element_terms=*/false);  // the rows below read their local form
    const Scalar vx = x(Sp::kVx), vz = x(Sp::kVz), w = x(Sp::kThetaDot);
    t.S = t.A;
    t.c = t.b;
    FuelType::add_fixed_point(body_.m, body_.I, -body_.h1, vx, vz, w, t.S, t.c);
    // Fold every element into the 3x3 Schur complement of the arrowhead mass matrix,
    // S -= B_n D_n^-1 B_n^T and c -= B_n D_n^-1 q_n (lower triangle), then mirror.
    fuel_.fold_schur(t, x, t.S, t.c);
    t.S(0, 1) = t.S(1, 0);
    t.S(0, 2) = t.S(2, 0);
    t.S(1, 2) = t.S(2, 1);
  }

  /// Generalized input forces tau(delta, M) on the rigid rows [N, N, N m].
  template <class Scalar>
  Eigen::Matrix<Scalar, 3, 1> input_forces(const Inputs<Scalar>& u) const {
    using std::cos;
    using std::sin;
    const Scalar sd = sin(u.delta);
    Eigen::Matrix<Scalar, 3, 1> tau;
    tau << body_.F * cos(u.delta), body_.F * sd, u.M + body_.F * (body_.h1 + body_.h2) * sd;
    return tau;
  }

  /// State derivative from precomputed terms (compute(x, t) at the same x) for body
  /// accelerations r = (v_x_dot, v_z_dot, theta_ddot): the slosh accelerations follow from the
  /// element rows, eta_ddot_n = (q_n - B_n . r) / D_n. Used by every plant.
  template <class DX, class Scalar, class DXd>
  void derivative_for_accelerations(const VehicleTerms<Scalar, N>& t,
                                    const Eigen::MatrixBase<DX>& x,
                                    const Eigen::Matrix<Scalar, 3, 1>& r,
                                    const Eigen::MatrixBase<DXd>& xdot_out) const {
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);  // Eigen's documented idiom
    const Eigen::Index nq = coordinate_count();
    check_size(xdot.size(), "Vehicle::derivative: xdot.size()");
    for (Eigen::Index k = 0; k < nq; ++k) xdot(Sp::kRigidStates + k) = x(Sp::kRigidStates + nq + k);
    fuel_.slosh_accelerations(t, x, r, xdot.segment(Sp::kRigidStates + nq, nq));
    write_rigid(x, r, xdot);
  }

  /// State derivative x_dot = f(x, u) from precomputed terms (compute(x, t) at the same x).
  template <class DX, class Scalar, class DXd>
  void derivative(const VehicleTerms<Scalar, N>& t, const Eigen::MatrixBase<DX>& x,
                  const Inputs<Scalar>& u, const Eigen::MatrixBase<DXd>& xdot_out) const {
    const Eigen::Matrix<Scalar, 3, 1> r = detail::solve_spd3(t.S, (t.c + input_forces(u)).eval());
    derivative_for_accelerations(t, x, r, xdot_out);
    check_finite(x, u, xdot_out);
  }

  /// State derivative x_dot = f(x, u) into `xdot` (which must not alias x).
  /// Allocation-free for fixed N; for double states it throws slosh::NumericalError if the
  /// result is not finite (e.g. a non-finite state was passed).
  template <class DX, class DXd>
  void derivative(const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    with_terms<typename DX::Scalar>([&](auto& t) {
      compute(x, t);
      derivative(t, x, u, xdot_out);
    });
  }

  /// derivative(x, u, xdot) and power(x, u) with one evaluation of the input forces (the
  /// closed loop's fused right-hand side with the work integral); returns the power [W].
  template <class DX, class DXd>
  typename DX::Scalar derivative_and_power(const Eigen::MatrixBase<DX>& x,
                                           const Inputs<typename DX::Scalar>& u,
                                           const Eigen::MatrixBase<DXd>& xdot_out) const {
    using S = typename DX::Scalar;
    return with_terms<S>([&](VehicleTerms<S, N>& t) {
      compute(x, t);
      const auto tau = input_forces(u);
      const Eigen::Matrix<S, 3, 1> r = detail::solve_spd3(t.S, (t.c + tau).eval());
      derivative_for_accelerations(t, x, r, xdot_out);
      check_finite(x, u, xdot_out);
      return power_of_forces(tau, x);
    });
  }

  /// Dynamic N: a per-thread workspace reused by the convenience entry points, so that they
  /// allocate only when N grows (fixed N keeps its workspace on the stack). The functions
  /// that use it do not call each other while it is in use.
  template <class Scalar>
  static VehicleTerms<Scalar, N>& scratch_terms() {
    static_assert(N == Eigen::Dynamic);
    thread_local VehicleTerms<Scalar, N> t;
    return t;
  }

  /// f(terms workspace) for states of scalar S: on the stack for fixed N, scratch_terms() for
  /// dynamic N. Returns what f returns.
  template <class S, class F>
  static decltype(auto) with_terms(F&& f) {
    if constexpr (N == Eigen::Dynamic) {
      return f(scratch_terms<S>());
    } else {
      VehicleTerms<S, N> t;
      return f(t);
    }
  }

  /// Throws std::invalid_argument unless `size` is the state size: every public function
  /// taking a state checks it, in release builds too (an integer comparison per call).
  void check_size(Eigen::Index size, std::string_view what) const {
    if (size != state_size()) {
      throw_invalid(what, static_cast<double>(size),
                    "must equal the state size 4 + 2N = " + std::to_string(state_size()));
    }
  }

  /// Throws slosh::NumericalError if a double state derivative is not finite (no-op for AD),
  /// naming the first non-finite component, the state and the inputs.
  template <class DX, class Scalar, class DXd>
  void check_finite(const Eigen::MatrixBase<DX>& x, const Inputs<Scalar>& u,
                    const Eigen::MatrixBase<DXd>& xdot) const {
    if constexpr (std::is_same_v<typename DXd::Scalar, double>) {
      if (!xdot.allFinite()) {
        const std::vector<std::string> names = state_names();
        std::string msg = "Vehicle::derivative produced a non-finite state derivative: ";
        for (Eigen::Index i = 0; i < xdot.size(); ++i) {
          if (!std::isfinite(xdot(i))) {
            msg.append("d(").append(names[static_cast<std::size_t>(i)]).append(")/dt = ");
            msg.append(detail::format_value(xdot(i)));
            break;
          }
        }
        msg.append(" at state (");
        for (Eigen::Index i = 0; i < x.size(); ++i) {
          msg.append(i == 0 ? "" : ", ").append(names[static_cast<std::size_t>(i)]).append(" = ");
          msg.append(detail::format_value(scalar_value(x(i))));
        }
        msg.append(") under delta = ").append(detail::format_value(scalar_value(u.delta)));
        msg.append(" rad, M = ").append(detail::format_value(scalar_value(u.M))).append(" N m");
        throw NumericalError(msg);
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
    check_size(x.size(), "Vehicle::mass_matrix: x.size()");
    using Scalar = typename DX::Scalar;
    const Eigen::Index nq = coordinate_count();
    DofMatrix<Scalar, N> Mm = DofMatrix<Scalar, N>::Zero(3 + nq, 3 + nq);
    VehicleTerms<Scalar, N> t;
    fuel_.compute(x, t);
    Eigen::Matrix<Scalar, 3, 1> unused = t.b;
    Eigen::Matrix<Scalar, 3, 3> A = t.A;
    FuelType::add_fixed_point(body_.m, body_.I, -body_.h1, Scalar(x(Sp::kVx)), Scalar(x(Sp::kVz)),
                              Scalar(x(Sp::kThetaDot)), A, unused);
    for (Eigen::Index n = 0; n < nq; ++n) {
      Mm.template block<3, 1>(0, 3 + n) = t.B.col(n);
      Mm.template block<1, 3>(3 + n, 0) = t.B.col(n).transpose();
      Mm(3 + n, 3 + n) = t.D(n);
    }
    fuel_.for_each_element(
        [&]<class E>(std::type_identity<E>, const auto&, Eigen::Index, Eigen::Index k) {
          if constexpr (E::kDof == 2) {
            Mm(Sp::kVelocities + k, Sp::kVelocities + k + 1) = t.Doff(k);
            Mm(Sp::kVelocities + k + 1, Sp::kVelocities + k) = t.Doff(k);
          }
        });
    Mm.template topLeftCorner<3, 3>() = A;
    return Mm;
  }

  /// Kinetic energy T [J], summed body by body from the point velocities (Eqs. (3.12), (4.8)).
  template <class DX>
  typename DX::Scalar kinetic_energy(const Eigen::MatrixBase<DX>& x) const {
    check_size(x.size(), "Vehicle::kinetic_energy: x.size()");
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
    check_size(x.size(), "Vehicle::potential_energy: x.size()");
    return fuel_.potential_energy(x);
  }

  /// Total mechanical energy T + U [J].
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    return kinetic_energy(x) + potential_energy(x);
  }

  /// dE/dt along the motion under inputs u [W]: the power of the thrust and the moment,
  /// tau(u) . (v_x, v_z, theta_dot) (tau = input_forces(u), the generalized forces conjugate to
  /// those quasi-velocities), minus dissipation_power(x). simulate() integrates it alongside the
  /// state for the energy balance E(t) - E(0) - int power dt (Trajectory::energy_residual).
  template <class DX>
  typename DX::Scalar power(const Eigen::MatrixBase<DX>& x,
                            const Inputs<typename DX::Scalar>& u) const {
    check_size(x.size(), "Vehicle::power: x.size()");
    return power_of_forces(input_forces(u), x);
  }

  /// dE/dt [W] under generalized forces tau conjugate to (v_x, v_z, theta_dot) [N, N, N m]:
  /// tau . (v_x, v_z, theta_dot) minus dissipation_power(x). The one formula of the energy
  /// balance's integrand: power() with tau = input_forces(u), and the commanded-acceleration
  /// plant with the forces that make the body follow its command.
  template <class T, class DX>
  typename DX::Scalar power_of_forces(const T& tau, const Eigen::MatrixBase<DX>& x) const {
    return tau(0) * x(Sp::kVx) + tau(1) * x(Sp::kVz) + tau(2) * x(Sp::kThetaDot) -
           dissipation_power(x);
  }

  /// Power removed by the slosh dampers [W], >= 0. With F = 0 and M = 0, dE/dt = -this.
  template <class DX>
  typename DX::Scalar dissipation_power(const Eigen::MatrixBase<DX>& x) const {
    check_size(x.size(), "Vehicle::dissipation_power: x.size()");
    return fuel_.dissipation_power(x);
  }

  /// Linear momentum (body and inertial axes, the latter using theta) and angular momentum
  /// about the system mass centre. Both are conserved when F = 0 and M = 0.
  /// Inertial axes: X = cos(theta) x + sin(theta) z, Z = -sin(theta) x + cos(theta) z.
  template <class DX>
  Momentum<typename DX::Scalar> momentum(const Eigen::MatrixBase<DX>& x) const {
    check_size(x.size(), "Vehicle::momentum: x.size()");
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
    const Scalar th = x(Sp::kTheta);
    Momentum<Scalar> out;
    out.body << px, pz;
    out.inertial << cos(th) * px + sin(th) * pz, -sin(th) * px + cos(th) * pz;
    out.angular_about_com = hO - (zc * px - xc * pz);
    return out;
  }

  /// Fuel mass centre (m0 and every slosh mass) in body axes relative to the tank centre [m].
  template <class DX>
  Eigen::Matrix<typename DX::Scalar, 2, 1> fuel_mass_centre(const Eigen::MatrixBase<DX>& x) const {
    check_size(x.size(), "Vehicle::fuel_mass_centre: x.size()");
    return fuel_.mass_centre(x);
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
    using S = typename DX::Scalar;
    return with_terms<S>([&](VehicleTerms<S, N>& t) {
      compute(x, t);
      return ReducedDynamics<S>{t.S, t.c};
    });
  }

  /// Result of fuel_response(): FuelResponse<Scalar, N> (models/fuel.hpp).
  template <class Scalar>
  using PrescribedMotion = slosh::FuelResponse<Scalar, N>;

  /// Slosh response to a prescribed motion of the vehicle body: Fuel::response() of fuel();
  /// thrust, moment and the dry body play no part.
  template <class DX>
  slosh::FuelResponse<typename DX::Scalar, N> fuel_response(
      const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<typename DX::Scalar, 3, 1>& r) const {
    check_size(x.size(), "Vehicle::fuel_response: x.size()");
    return fuel_.response(x, r);
  }

  /// Former name of fuel_response().
  template <class DX>
  [[deprecated("use fuel_response()")]] slosh::FuelResponse<typename DX::Scalar, N>
  prescribed_motion(const Eigen::MatrixBase<DX>& x,
                    const Eigen::Matrix<typename DX::Scalar, 3, 1>& r) const {
    return fuel_.response(x, r);
  }

 private:
  static const RigidBody& checked(const RigidBody& body) {
    validate(body);
    return body;
  }

  template <class DX, class Scalar, class DXd>
  static void write_rigid(const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<Scalar, 3, 1>& r,
                          DXd& xdot) {
    xdot(Sp::kVx) = r(0);
    xdot(Sp::kVz) = r(1);
    xdot(Sp::kTheta) = x(Sp::kThetaDot);
    xdot(Sp::kThetaDot) = r(2);
  }

  /// Calls f(mass, inertia, absolute angular rate, x, z, V_x, V_z) for every body.
  template <class DX, class Fn>
  void for_each_body(const Eigen::MatrixBase<DX>& x, Fn&& f) const {
    using Scalar = typename DX::Scalar;
    const Scalar vx = x(Sp::kVx), vz = x(Sp::kVz), w = x(Sp::kThetaDot);
    const Scalar zero(0);
    f(body_.m, body_.I, w, Scalar(-body_.h1), zero, vx, Scalar(vz + w * body_.h1));
    const FixedMass& fm = fuel_.fixed();
    if (fm.m0 > 0.0 || fm.I0 > 0.0) {
      f(fm.m0, fm.I0, w, Scalar(fm.L0), zero, vx, Scalar(vz - w * fm.L0));
    }
    fuel_.for_each_element_body(x, f);
  }

  RigidBody body_;
  FuelType fuel_;
};

/// The planar vehicle of one element kind: a rigid body, a fixed mass and N elements of kind
/// Element (MassSpringElement, PendulumElement or a user's SloshElement).
/// @tparam N number of elements, or Eigen::Dynamic.
template <class Element, int N = Eigen::Dynamic>
using Vehicle = VehicleOf<Planar, Elements<Element, N>>;

static_assert(Plant<Vehicle<MassSpringElement, 2>>);
static_assert(Plant<Vehicle<PendulumElement>>);

static_assert(Plant<VehicleOf<Planar, Elements<MassSpringElement, 1>, Elements<PendulumElement>>>);

}  // namespace slosh
