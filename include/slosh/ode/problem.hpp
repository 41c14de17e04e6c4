// SPDX-License-Identifier: MIT
// What an initial-value problem x' = f(t, x) offers an integrator: the OdeProblem concepts
// (right-hand side, and optionally its Jacobian, root functions and quadratures) and the
// compile-time state size a stepper may use for fixed-size storage. Eigen only.
#pragma once

#include <concepts>

#include <Eigen/Core>

namespace slosh {

/// An initial-value problem x' = f(t, x) that a stepper (slosh::Cvode, slosh::Rk4) can
/// integrate.
///
/// Required members:
/// - `p.size()`: state dimension n (> 0), convertible to Eigen::Index; read once at construction.
/// - `p.rhs(t, x, xdot)`: writes f(t, x) into `xdot` (length n). `t` is the independent variable
///   (seconds for every slosh model), `x` is a `const Eigen::Ref<const Eigen::VectorXd>&`,
///   `xdot` an `Eigen::Ref<Eigen::VectorXd>`. Both wrap the integrator's memory directly;
///   nothing is copied. Declare the parameters with exactly these types: a
///   `const Eigen::VectorXd&` parameter would still compile but would copy (allocate) on every
///   call.
///
/// The member functions may be const or not; the integrator calls them through the reference
/// it was given.
template <class P>
concept OdeProblem = requires(P& p, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::VectorXd> xdot) {
  { p.size() } -> std::convertible_to<Eigen::Index>;
  p.rhs(t, x, xdot);
};

namespace detail {
/// False when the problem declares `static constexpr bool kProvidesJacobian = false` (a
/// slosh::ClosedLoop whose policy cannot be differentiated), true otherwise.
template <class P>
constexpr bool jacobian_enabled() {
  if constexpr (requires { P::kProvidesJacobian; }) {
    return static_cast<bool>(P::kProvidesJacobian);
  } else {
    return true;
  }
}

/// The problem's compile-time state dimension for fixed-size storage (the CVODE Eigen LU, the
/// RK4 stages): P::kFixedSize when it declares one in 1..32 (beyond that fixed-size matrices
/// gain nothing and strain the stack), else Eigen::Dynamic.
template <class P>
constexpr int fixed_problem_size() {
  if constexpr (requires { P::kFixedSize; }) {
    return P::kFixedSize > 0 && P::kFixedSize <= 32 ? static_cast<int>(P::kFixedSize)
                                                    : Eigen::Dynamic;
  } else {
    return Eigen::Dynamic;
  }
}
}  // namespace detail

/// An OdeProblem that also provides its dense Jacobian J = df/dx.
///
/// `p.jacobian(t, x, J)` writes the n x n Jacobian into the column-major `J`
/// (an `Eigen::Ref<Eigen::MatrixXd>`; slosh::Cvode maps the SUNDIALS dense matrix and zeroes it
/// before the call, so only non-zero entries need to be written). A problem whose `jacobian()`
/// member exists but cannot be used declares `static constexpr bool kProvidesJacobian = false`;
/// it may also name how its Jacobian is computed with `jacobian_method()` (shown in
/// IntegratorStats::jacobian).
template <class P>
concept OdeProblemWithJacobian = OdeProblem<P> && detail::jacobian_enabled<P>() &&
    requires(P& p, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::MatrixXd> J) {
  p.jacobian(t, x, J);
};

/// An OdeProblem that also provides root (event) functions g(t, x).
///
/// `p.num_roots()` gives the number m >= 0 of root functions (read once at construction) and
/// `p.roots(t, x, g)` writes g(t, x) into the `Eigen::Ref<Eigen::VectorXd>` g of length m.
/// A stepper that locates roots (slosh::Cvode) reports a root event when some g_i changes sign
/// (or becomes exactly zero).
template <class P>
concept OdeProblemWithRoots = OdeProblem<P> &&
    requires(P& p, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> g) {
  { p.num_roots() } -> std::convertible_to<int>;
  p.roots(t, x, g);
};

/// An OdeProblem that also provides quadratures: integrals Q(t) = int_t0^t q(s, x(s)) ds that
/// the integrator carries along the solution. `p.num_quadratures()` (read once, >= 0) and
/// `p.quadrature(t, x, q)` writing q(t, x) into the Eigen::Ref<Eigen::VectorXd> q; optionally
/// `p.quadrature_atol()` (default 1) and `p.quadrature_rtol_factor()` (their relative tolerance
/// in CVODE's error test as a multiple of rtol, default 10). slosh::Cvode carries them in its
/// state vector behind the state (CvodeVector::Slosh; a problem with the fused form
/// `p.rhs(t, x, xdot, q)` computes them in the same evaluation) or integrates them with
/// CVodeQuadInit (CvodeVector::Serial); Cvode::quadratures() holds Q at time(). A closed loop
/// integrates the power of its inputs and dampers this way (the energy balance of simulate()).
template <class P>
concept OdeProblemWithQuadratures = OdeProblem<P> &&
    requires(P& p, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> q) {
  { p.num_quadratures() } -> std::convertible_to<int>;
  p.quadrature(t, x, q);
};

}  // namespace slosh
