// SPDX-License-Identifier: MIT
// The closed loop x_dot = f(x, policy(t, x)) of a plant and a policy, with its Jacobian by
// forward automatic differentiation. Eigen only (no SUNDIALS): usable with any stepper.
#pragma once

#include <concepts>
#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/core/dual.hpp"
#include "slosh/core/plant.hpp"

namespace slosh {

/// A user event g(t, x) (t [s], x the state): its zero crossings are root events of the
/// closed loop (slosh::simulate() records them and by default stops at the first).
using EventFunction = std::function<double(double, const Eigen::Ref<const Eigen::VectorXd>&)>;

/// The closed loop x_dot = f(x, policy(t, x)) of a plant V (a Vehicle, a RateLimitedGimbal, the
/// ideal transformed-input plant, ...) and a policy P, as an initial-value problem: size(),
/// rhs(), the Jacobian df/dx by forward automatic differentiation through the policy and the
/// plant, and optional event functions (num_roots(), roots()). It satisfies
/// slosh::OdeProblemWithJacobian and OdeProblemWithRoots (ode/problem.hpp) but needs no
/// SUNDIALS: any stepper (slosh::Cvode, slosh::Rk4) can call rhs() and jacobian().
///
/// Requirements: `V::kStates` (compile-time state dimension, or Eigen::Dynamic),
/// `v.state_size()`, and `v.derivative(x, u, xdot)` templated on the state's scalar (double and
/// the AD scalar `AD` below); P callable as `policy(t, x)` returning the plant's inputs for double
/// and AD states. For fixed V::kStates the AD scalar is slosh::Dual<kStates> (derivatives on the
/// stack), so neither rhs() nor jacobian() allocates (provided the plant and the policy do not).
///
/// Lifetime: the plant is held by pointer (it must outlive the loop; temporaries are rejected);
/// the policy and the events are copied.
namespace detail {
/// A plant whose per-evaluation terms (`V::Terms<S>`, filled by `v.compute(x, terms)`) a policy
/// accepts as `p(t, x, terms)`: the closed loop then evaluates the plant's elements once per
/// call and shares them (e.g. ExactInversion's exact inversion and the vehicle's derivative).
template <class V, class P, class S>
concept SharesTerms = requires(const V& v, const P& p, double t,
                               const Eigen::Matrix<S, Eigen::Dynamic, 1>& x,
                               typename V::template Terms<S>& terms) {
  v.compute(x, terms);
  v.derivative(terms, x, p(t, x, std::as_const(terms)), x);
};

/// True when the policy may take the plant's terms: a policy that holds a model of the plant
/// (`p.vehicle()`, e.g. ExactInversion) takes them only when that model is this very plant (or the
/// vehicle behind it); with another vehicle of the same type (a dispersed or mismatched plant)
/// it must evaluate its own model, or it would invert the plant's true dynamics.
template <class V, class P>
bool policy_models_plant(const V& v, const P& p) {
  if constexpr (requires { p.vehicle(); }) {
    using PV = std::remove_cvref_t<decltype(p.vehicle())>;
    if constexpr (std::is_same_v<PV, V>) {
      return &p.vehicle() == &v;
    } else if constexpr (requires { v.vehicle(); }) {
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v.vehicle())>, PV>)
        return &p.vehicle() == &v.vehicle();
      else
        return false;
    } else {
      return false;
    }
  } else {
    return true;
  }
}

/// A time-varying plant: its state derivative depends on t as well, `v.derivative(t, x, u,
/// xdot)` (e.g. tanks::DepletingVehicle, whose propellant flow may follow a schedule). The
/// closed loop passes the time to it (and to `power(t, x, u)`) when it has that form.
template <class V, class U, class X, class Xd>
concept TimeVaryingPlant = requires(const V& v, double t, const X& x, const U& u, Xd& xd) {
  v.derivative(t, x, u, xd);
};

/// v.derivative(t, x, u, xdot) for a time-varying plant, else v.derivative(x, u, xdot).
template <class V, class X, class U, class Xd>
void plant_derivative(const V& v, double t, const X& x, const U& u, Xd&& xdot) {
  if constexpr (TimeVaryingPlant<V, U, X, std::remove_reference_t<Xd>>) {
    v.derivative(t, x, u, xdot);
  } else {
    v.derivative(x, u, xdot);
  }
}
/// v.power(t, x, u) for a time-varying plant, else v.power(x, u) [W].
template <class V, class X, class U>
double plant_power(const V& v, double t, const X& x, const U& u) {
  if constexpr (requires { v.power(t, x, u); }) {
    return v.power(t, x, u);
  } else {
    return v.power(x, u);
  }
}
}  // namespace detail

template <Plant V, class P>
class ClosedLoop {
 public:
  /// Compile-time state dimension of the plant (or Eigen::Dynamic).
  static constexpr int kN = V::kStates;
  /// Compile-time state dimension for an integrator's fixed-size linear algebra (or Dynamic).
  static constexpr int kFixedSize = kN;
  /// Forward-mode AD scalar with one derivative per state: slosh::Dual<kN> for a fixed-size
  /// plant, Eigen::AutoDiffScalar with a dynamic derivative vector otherwise.
  using AD = std::conditional_t<kN == Eigen::Dynamic, Eigen::AutoDiffScalar<Eigen::VectorXd>,
                                Dual<(kN > 0 ? kN : 1)>>;
  /// True when the policy returns the plant's inputs in AD scalars for an AD state (its call
  /// operator is a template over the state), so that jacobian() can go through it. A policy
  /// written for double states only (a lambda taking `const Eigen::Ref<const Eigen::VectorXd>&`,
  /// a lookup table, a std::function) is not: then jacobian() must not be called, and CVODE
  /// (CvodeJacobian::Auto) uses its difference quotient instead; no AD code is instantiated.
  static constexpr bool kDifferentiable = requires(
      const V& v, const P& p, const Eigen::Matrix<AD, kN, 1>& xa, Eigen::Matrix<AD, kN, 1>& xd) {
    v.derivative(xa, p(0.0, xa), xd);
  }
  || requires(const V& v, const P& p, const Eigen::Matrix<AD, kN, 1>& xa,
              Eigen::Matrix<AD, kN, 1>& xd) {
    v.derivative(0.0, xa, p(0.0, xa), xd);
  };
  /// Read by slosh::Cvode (OdeProblemWithJacobian): the AD Jacobian exists only for a
  /// differentiable policy.
  static constexpr bool kProvidesJacobian = kDifferentiable;
  /// How jacobian() differentiates (IntegratorStats::jacobian).
  static std::string jacobian_method() {
    if constexpr (kN == Eigen::Dynamic) {
      return "automatic differentiation (Eigen::AutoDiffScalar<VectorXd>)";
    } else {
      return "automatic differentiation (slosh::Dual<" + std::to_string(kN) + ">)";
    }
  }

  /// @param plant   The plant (a vehicle or any other Plant); held by pointer, must outlive
  ///                 the loop.
  /// @param policy  The policy (copied).
  /// @param events  Event functions g_i(t, x) (copied); their zero crossings are roots. A
  ///                 plant with `required_events(events)` (the events every run of it needs,
  ///                 e.g. tanks::DepletingVehicle's burn-out) has those it returns appended
  ///                 after them, so that they cannot be forgotten (issue #26).
  ClosedLoop(const V& plant, const P& policy, std::vector<EventFunction> events = {})
      : plant_(&plant),
        policy_(policy),
        events_(std::move(events)),
        share_terms_(detail::policy_models_plant(plant, policy_)) {
    if constexpr (kRequiredEvents) {
      for (EventFunction& e : plant.required_events(std::as_const(events_)))
        events_.push_back(std::move(e));
    }
  }
  /// True when the plant requires events of every run (`required_events(given)`): a stepper
  /// must stop at them (simulate() refuses `cvode.stop_at_root = false`).
  static constexpr bool kRequiredEvents =
      requires(const V& v, const std::vector<EventFunction>& given) {
    { v.required_events(given) } -> std::convertible_to<std::vector<EventFunction>>;
  };
  /// Temporaries are rejected: the loop would hold a dangling pointer.
  ClosedLoop(const V&&, const P&, std::vector<EventFunction> = {}) = delete;

  /// State dimension n (the plant's state_size()).
  Eigen::Index size() const { return plant_->state_size(); }

  /// xdot = f(x, policy(t, x)) at time t [s] (SI units of the plant's state).
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    if constexpr (detail::SharesTerms<V, P, double>) {
      if (share_terms_) {
        typename V::template Terms<double> local;
        auto& terms = workspace(local);
        plant_->compute(x, terms);
        plant_->derivative(terms, x, policy_(t, x, std::as_const(terms)), xdot);
        return;
      }
    }
    detail::plant_derivative(*plant_, t, x, policy_(t, x), xdot);
  }

  /// J = d rhs / dx at (t [s], x) by forward automatic differentiation (n x n, written whole).
  /// Only for a differentiable policy (kDifferentiable); otherwise a static_assert says what to
  /// write.
  void jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::MatrixXd> J) const {
    static_assert(kDifferentiable,
                  "slosh: this policy cannot be differentiated: its call operator must be a "
                  "template over the state, `template <class D> Inputs<typename D::Scalar> "
                  "operator()(double t, const Eigen::MatrixBase<D>& x) const`, so that the closed "
                  "loop's AD Jacobian can go through it");
    if constexpr (kDifferentiable) {
      const Eigen::Index n = size();
      Eigen::Matrix<AD, kN, 1> xa(n), xd(n);
      xd.setConstant(AD(0.0));
      for (Eigen::Index i = 0; i < n; ++i) {
        if constexpr (kN == Eigen::Dynamic) {
          xa(i).value() = x(i);
          xa(i).derivatives() = Eigen::VectorXd::Unit(n, i);
        } else {
          xa(i) = AD::variable(x(i), static_cast<int>(i));
        }
      }
      bool shared = false;
      if constexpr (detail::SharesTerms<V, P, AD>) {
        if (share_terms_) {
          typename V::template Terms<AD> local;
          auto& terms = workspace(local);
          plant_->compute(xa, terms);
          auto u = policy_(t, xa, std::as_const(terms));
          if constexpr (kN == Eigen::Dynamic) make_coherent(u, n);
          plant_->derivative(terms, xa, u, xd);
          shared = true;
        }
      }
      if (!shared) {
        auto u = policy_(t, xa);
        if constexpr (kN == Eigen::Dynamic) make_coherent(u, n);
        detail::plant_derivative(*plant_, t, xa, u, xd);
      }
      for (Eigen::Index r = 0; r < n; ++r) {
        if (kN != Eigen::Dynamic || xd(r).derivatives().size() == n) {
          J.row(r) = xd(r).derivatives().transpose();
        } else {
          J.row(r).setZero();  // an output that did not depend on any input (e.g. a constant)
        }
      }
    }
  }

  /// Number of event functions.
  int num_roots() const { return static_cast<int>(events_.size()); }
  /// g_i = events[i](t, x) for every event function (g has length num_roots()).
  void roots(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> g) const {
    for (std::size_t i = 0; i < events_.size(); ++i)
      g(static_cast<Eigen::Index>(i)) = events_[i](t, x);
  }

  /// True when the plant has an energy balance under this policy's inputs: `energy(x)` [J] and
  /// `power(x, u)` [W] = dE/dt (Vehicle, RateLimitedGimbal, PadeDelay, WithAttitudeIntegral of
  /// one of them). Then the loop offers one quadrature, the work W = int power dt, which
  /// slosh::Cvode integrates alongside the state (simulate()'s energy balance).
  /// (A time-varying plant gives `power(t, x, u)` instead.)
  static constexpr bool kEnergyBalance =
      requires(const V& v, const P& p, const Eigen::VectorXd& x) {
    { v.energy(x) } -> std::convertible_to<double>;
    { v.power(x, p(0.0, x)) } -> std::convertible_to<double>;
  }
  || requires(const V& v, const P& p, const Eigen::VectorXd& x) {
    { v.energy(x) } -> std::convertible_to<double>;
    { v.power(0.0, x, p(0.0, x)) } -> std::convertible_to<double>;
  };
  /// Switches the work quadrature on or off (on by default when kEnergyBalance).
  void set_energy_balance(bool on) { energy_balance_ = on && kEnergyBalance; }
  /// 1 when the work quadrature is on, else 0 (OdeProblemWithQuadratures).
  int num_quadratures() const { return energy_balance_ ? 1 : 0; }
  /// Absolute tolerance of the work quadrature in CVODE's error test [J].
  static double quadrature_atol() { return 1e3; }
  /// Relative tolerance of the work quadrature in CVODE's error test, as a multiple of rtol.
  /// The work needs only to be as accurate as the energy the state's own error leaves, and the
  /// error estimate of a quadrature of the power is far more pessimistic than its true error
  /// while the state moves: at 10 rtol (slosh 0.x) the work made CVODE take 10-12 % more steps
  /// at rtol 1e-6 and 1e-7 for no smaller residual. At 1e3 rtol the two- and four-mass burns
  /// take the steps they take without the balance at rtol 1e-8 to 1e-10 (bit-identical
  /// trajectories) and -2 % to +3 % of them at 1e-6 and 1e-7, the section 4.2.1 LQR burn one
  /// to three more (of 350-1450), with the residual of the tighter control (docs/
  /// benchmarks.md section 0.7). The control is needed once a run's state settles and CVODE's
  /// steps grow to minutes: uncontrolled, the LQR burn's work drifts by 0.3-0.9 %; at 1e4 rtol
  /// one of the 200 runs of the pendulum campaign drifts by 8e-6 of its energy (at 3e3 none).
  static double quadrature_rtol_factor() { return 1e3; }
  /// q(0) = power(x, policy(t, x)) [W].
  void quadrature(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                  Eigen::Ref<Eigen::VectorXd> q) const {
    if constexpr (kEnergyBalance) q(0) = detail::plant_power(*plant_, t, x, policy_(t, x));
  }
  /// rhs() and quadrature() from one evaluation of the policy (and of the plant's terms when
  /// the policy shares them): xdot = f(x, u), q(0) = power(x, u) with u = policy(t, x). The
  /// form slosh::Cvode calls when it carries the work in its state vector.
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot,
           Eigen::Ref<Eigen::VectorXd> q) const {
    if constexpr (!kEnergyBalance) {
      rhs(t, x, xdot);
    } else {
      if constexpr (detail::SharesTerms<V, P, double>) {
        if (share_terms_) {
          typename V::template Terms<double> local;
          auto& terms = workspace(local);
          plant_->compute(x, terms);
          const auto u = policy_(t, x, std::as_const(terms));
          if constexpr (requires {
                          plant_->derivative_and_power(std::as_const(terms), x, u, xdot);
                        }) {
            q(0) = plant_->derivative_and_power(std::as_const(terms), x, u, xdot);
          } else {
            plant_->derivative(terms, x, u, xdot);
            q(0) = detail::plant_power(*plant_, t, x, u);
          }
          return;
        }
      }
      const auto u = policy_(t, x);
      if constexpr (requires { plant_->derivative_and_power(x, u, xdot); }) {
        q(0) = plant_->derivative_and_power(x, u, xdot);
      } else {
        detail::plant_derivative(*plant_, t, x, u, xdot);
        q(0) = detail::plant_power(*plant_, t, x, u);
      }
    }
  }

  /// The plant.
  const V& plant() const { return *plant_; }
  /// Former name of plant() (deprecated; kept one minor version).
  [[deprecated("use plant()")]] const V& vehicle() const { return *plant_; }
  /// The policy (the loop's copy).
  const P& policy() const { return policy_; }

 private:
  /// The plant's workspace for one evaluation: `local` on the stack for a fixed-size plant; for
  /// a dynamic-size one a per-thread workspace reused across calls (no allocation once sized).
  /// (A template over the workspace type T = V::Terms<S>, so that a plant without Terms, which
  /// shares nothing, can still be instantiated in a ClosedLoop.)
  template <class T>
  static T& workspace(T& local) {
    if constexpr (kN == Eigen::Dynamic) {
      thread_local T reused;
      return reused;
    } else {
      return local;
    }
  }

  /// Dynamic-size AD only: gives an input that does not depend on x (empty derivative vector,
  /// e.g. a constant delta next to a state-feedback moment) explicit zero derivatives of length
  /// n, so that sums with state-dependent inputs inside the plant have matching sizes. (For
  /// fixed kN every derivative vector has length n already.)
  template <class U>
  static void make_coherent(U& u, Eigen::Index n) {
    if constexpr (requires {
                    u.delta.derivatives().setZero(n);
                    u.M.derivatives().setZero(n);
                  }) {
      for (auto* a : {&u.delta, &u.M}) {
        if (a->derivatives().size() == 0) a->derivatives().setZero(n);
      }
    }
  }

  const V* plant_;
  bool energy_balance_ = kEnergyBalance;
  P policy_;
  std::vector<EventFunction> events_;
  /// The policy takes the plant's terms (detail::policy_models_plant()).
  bool share_terms_ = true;
};

}  // namespace slosh
