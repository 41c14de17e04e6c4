// SPDX-License-Identifier: MIT
// The fuel: a fixed mass and slosh elements (of one or several kinds), and its response to body
// motion.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/dual.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/space.hpp"
#include "slosh/core/state.hpp"
#include "slosh/core/state_layout.hpp"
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

namespace detail {
/// Element-local differentiation. An element's terms depend on the three rigid speeds (v_x, v_z,
/// theta_dot) and on its own K coordinates and rates alone, so for a slosh::Dual state of many
/// directions the fuel differentiates them in a Dual of kLocalDirections directions with respect
/// to those 3 + 2K inputs (v_x, v_z, theta_dot, then q_1..q_K, then q_dot_1..q_dot_K) and carries
/// each result to the state's directions once, by the chain rule (ElementChain). The values are
/// computed by the same operations as with double states.
inline constexpr int kLocalDirections = 3 + 2 * kMaxElementDof;
/// Local directions of the element accelerations: the element's, then the three body
/// accelerations r.
inline constexpr int kAccelerationDirections = kLocalDirections + 3;
/// Below this many directions an element's terms cost less in the state's Dual than in the
/// local one plus the chain rule (bench_rhs: in place wins at 20 directions, N = 8, by 10 %;
/// the local form wins at 36, N = 16, by 2.4x): differentiate them in place.
inline constexpr int kLocalMinDirections = 24;

/// Whether element-local differentiation applies to states of scalar Scalar (slosh::Dual of at
/// least kLocalMinDirections directions; double and Eigen's AutoDiffScalar evaluate in place).
template <class Scalar>
struct LocalAD {
  static constexpr bool kEnabled = false;
};
template <int M>
struct LocalAD<Dual<M>> {
  static constexpr bool kEnabled = M >= kLocalMinDirections;
  using Type = Dual<kLocalDirections>;
};

/// The element terms (FuelTerms B, D, q, Doff) differentiated in the local directions, and the
/// local accumulators of the fuel's A and b (their rigid-speed partials; each element's own
/// partials are handed over to FuelTerms as it is done). Empty unless LocalAD is enabled.
template <class Scalar, int N, bool = LocalAD<Scalar>::kEnabled>
struct LocalFuelTerms {};
template <class Scalar, int N>
struct LocalFuelTerms<Scalar, N, true> {
  using Local = typename LocalAD<Scalar>::Type;
  Eigen::Matrix<Local, 3, 3> A;
  Eigen::Matrix<Local, 3, 1> b;
  Eigen::Matrix<Local, 3, N> B;
  Eigen::Matrix<Local, N, 1> D;
  Eigen::Matrix<Local, N, 1> q;
  Eigen::Matrix<Local, N, 1> Doff;
};

/// The chain rule from one element's local directions to the state's (see kLocalDirections):
/// Scalar is the state's Dual, K the element's number of coordinates, and the element's inputs
/// are the state entries v_x, v_z, theta_dot, q at `first` and q_dot at `rate`.
template <class Scalar, int K>
class ElementChain {
 public:
  using Local = typename LocalAD<Scalar>::Type;
  static constexpr std::size_t kInputs = 3 + 2 * K;

  template <class DX>
  ElementChain(const Eigen::MatrixBase<DX>& x, Eigen::Index first, Eigen::Index rate) {
    u_[0] = &x(Planar::kVx);
    u_[1] = &x(Planar::kVz);
    u_[2] = &x(Planar::kThetaDot);
    for (int i = 0; i < K; ++i) {
      u_[3 + static_cast<std::size_t>(i)] = &x(first + i);
      u_[3 + K + static_cast<std::size_t>(i)] = &x(rate + i);
    }
  }

  /// Local input j (0-based, in the order above) as an independent variable.
  Local input(std::size_t j) const { return Local::variable(u_[j]->value(), static_cast<int>(j)); }
  /// The element's coordinates (own = 0) or rates (own = 1) as local variables.
  ElementVector<Local, K> own(int own) const {
    if constexpr (K == 1) {
      return input(3 + static_cast<std::size_t>(own));
    } else {
      Eigen::Matrix<Local, K, 1> v;
      for (int i = 0; i < K; ++i) v(i) = input(3 + static_cast<std::size_t>(own * K + i));
      return v;
    }
  }

  /// out = y carried to the state's directions.
  void lift(Scalar& out, const Local& y) const {
    Sources<kInputs> src;
    for (std::size_t j = 0; j < kInputs; ++j) src.add(y.derivative(static_cast<int>(j)), u_[j]);
    src.template apply<false>(out, y.value());
  }

  /// out = y for an element acceleration y in Dual<kAccelerationDirections> (the element's
  /// local directions, then the body accelerations r).
  template <class R>
  void lift(Scalar& out, const Dual<kAccelerationDirections>& y, const R& r) const {
    Sources<kInputs + 3> src;
    for (std::size_t j = 0; j < kInputs; ++j) src.add(y.derivative(static_cast<int>(j)), u_[j]);
    for (int i = 0; i < 3; ++i) src.add(y.derivative(kLocalDirections + i), &r(i));
    src.template apply<false>(out, y.value());
  }

  /// Hands the element's own partials of the local accumulator acc over to the state's
  /// accumulator out (derivatives only) and clears them in acc, which keeps its value and its
  /// rigid-speed partials for the next element.
  void hand_over(Scalar& out, Local& acc) const {
    Sources<2 * K> src;
    for (std::size_t j = 3; j < kInputs; ++j) {
      src.add(acc.derivative(static_cast<int>(j)), u_[j]);
      acc.derivatives()(static_cast<Eigen::Index>(j)) = 0.0;
    }
    src.template apply<true>(out, 0.0);
  }

  /// out = acc once every element is done: the value and the rigid-speed partials (the own
  /// partials having been handed over).
  template <class DX>
  static void finish(Scalar& out, const Local& acc, const Eigen::MatrixBase<DX>& x) {
    Sources<3> src;
    src.add(acc.derivative(0), &x(Planar::kVx));
    src.add(acc.derivative(1), &x(Planar::kVz));
    src.add(acc.derivative(2), &x(Planar::kThetaDot));
    out.value() = acc.value();
    src.template apply<true>(out, 0.0);
  }

 private:
  /// The inputs with a nonzero partial and their partials (structural zeros are common: a
  /// mass-spring element's B and D are constant), applied in one pass of as many sources.
  template <std::size_t C>
  struct Sources {
    std::array<double, C> c{};
    std::array<const Scalar*, C> u{};
    std::size_t n = 0;
    void add(double cj, const Scalar* uj) {
      if (cj == 0.0) return;
      c[n] = cj;
      u[n] = uj;
      ++n;
    }
    /// kAdd: out's derivatives += sum c_j u_j'; else out = (v, sum c_j u_j').
    template <bool kAdd>
    void apply(Scalar& out, double v) const {
      if (n == 0) {
        if (!kAdd) {
          out.value() = v;
          out.derivatives().setZero();
        }
        return;
      }
      dispatch<kAdd, 1>(out, v);
    }
    template <bool kAdd, std::size_t P>
    void dispatch(Scalar& out, double v) const {
      if constexpr (P < C) {
        if (n != P) return dispatch<kAdd, P + 1>(out, v);
      }
      std::array<double, P> cp;
      std::array<const Scalar*, P> up;
      for (std::size_t j = 0; j < P; ++j) {
        cp[j] = c[j];
        up[j] = u[j];
      }
      if constexpr (kAdd) {
        out.add_chain(cp, up);
      } else {
        out.set_chain(v, cp, up);
      }
    }
  };

  std::array<const Scalar*, kInputs> u_;
};

/// ElementChain::finish for an accumulator over every element.
template <class Scalar, class DX>
void finish_chain(Scalar& out, const typename LocalAD<Scalar>::Type& acc,
                  const Eigen::MatrixBase<DX>& x) {
  ElementChain<Scalar, 1>::finish(out, acc, x);
}

/// A Dual<kAccelerationDirections> copy of a local value (the extra directions zero).
template <class Local>
Dual<kAccelerationDirections> widen(const Local& y) {
  Dual<kAccelerationDirections> w(y.value());
  w.derivatives().template head<kLocalDirections>() = y.derivatives();
  return w;
}
}  // namespace detail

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
  /// entry k: M(q_dot_k, q_dot_k+1) for the first coordinate k of an element with two
  /// coordinates (its 2x2 block is [D(k) Doff(k); Doff(k) D(k+1)]); unused otherwise.
  Eigen::Matrix<Scalar, N, 1> Doff;
  /// The same terms in element-local directions, for slosh::Dual states of many directions
  /// (detail::kLocalDirections; empty otherwise).
  [[no_unique_address]] detail::LocalFuelTerms<Scalar, N> local;
};

/// N elements of kind E in a vehicle or tank: a group of one element kind (N = Eigen::Dynamic
/// for a count fixed at run time). A fuel holds one or more groups: FuelOf<Planar,
/// Elements<MassSpringElement, 1>, Elements<PendulumElement, 1>> models two tanks, one by a
/// mass-spring mode, one by a pendulum.
template <class E, int N = Eigen::Dynamic>
struct Elements {
  static_assert(check_slosh_element<E>());  // readable message per missing piece
  static_assert(N == Eigen::Dynamic || N >= 1, "Elements<E, N>: N must be >= 1 or Eigen::Dynamic");
  using Element = E;
  using Parameters = typename E::Parameters;
  static constexpr int kCount = N;
  static constexpr int kCoordinates = N == Eigen::Dynamic ? Eigen::Dynamic : N * E::kDof;
  /// The group's parameter storage: an array for fixed N, a vector otherwise.
  using Storage = std::conditional_t<
      N == Eigen::Dynamic, std::vector<Parameters>,
      std::array<Parameters, static_cast<std::size_t>(N == Eigen::Dynamic ? 1 : N)>>;
};

namespace detail {
/// Sum of compile-time sizes, Eigen::Dynamic if any is.
template <int... Ns>
inline constexpr int kSumOrDynamic = ((Ns == Eigen::Dynamic) || ...) ? Eigen::Dynamic
                                                                     : (0 + ... + Ns);
}  // namespace detail

/// Result of Fuel::response() (and Vehicle::fuel_response()).
template <class Scalar, int N>
struct FuelResponse {
  Eigen::Matrix<Scalar, N, 1> eta_ddot;    ///< slosh accelerations [m/s^2 or rad/s^2]
  Eigen::Matrix<Scalar, 3, 1> fuel_force;  ///< force (x, z) [N] and moment about the tank
                                           ///< centre [N m], body axes, that the tank exerts
                                           ///< on the fuel (fixed mass and slosh elements)
};

/// The fuel of a tank or a vehicle: a fixed (non-sloshing) mass, its own parameter FixedMass,
/// and slosh elements in one or more groups (Elements<E, N>), in body axes with the origin at
/// the tank centre. It knows nothing of the dry vehicle: a vehicle is a RigidBody plus a Fuel,
/// and a tank under prescribed motion (excitation/tank.hpp) is a Fuel alone.
///
/// State layout: the vehicle's, [v_x, v_z, theta, theta_dot, q_1..q_nq, q_dot_1..q_dot_nq]
/// (the body speeds are those of the tank centre); q are the elements' coordinates in element
/// order (group by group), each element's own coordinates contiguous.
/// @tparam Sp the space (Planar). @tparam Groups one or more Elements<E, N>.
template <class Sp, class... Groups>
class FuelOf {
  static_assert(std::is_same_v<Sp, Planar>, "FuelOf: only the Planar space is implemented");
  static_assert(sizeof...(Groups) >= 1, "FuelOf: at least one group of elements");

 public:
  using SpaceType = Sp;
  /// Number of groups (element kinds, possibly repeated).
  static constexpr std::size_t kGroups = sizeof...(Groups);
  /// True when every element has a single coordinate (the built-in elements).
  static constexpr bool kScalarElements = ((Groups::Element::kDof == 1) && ...);
  /// Compile-time number of elements, or Eigen::Dynamic.
  static constexpr int kElements = detail::kSumOrDynamic<Groups::kCount...>;
  /// Compile-time number of slosh coordinates nq, or Eigen::Dynamic.
  static constexpr int kCoordinates = detail::kSumOrDynamic<Groups::kCoordinates...>;
  /// The element kind of a single-group fuel (void for several groups).
  using ElementKind =
      std::conditional_t<kGroups == 1,
                         typename std::tuple_element_t<0, std::tuple<Groups...>>::Element, void>;
  /// The group type of group g.
  template <std::size_t g>
  using Group = std::tuple_element_t<g, std::tuple<Groups...>>;
  /// Former meaning of kModes (one coordinate per element): the number of elements.
  static constexpr int kModes = kElements;

  /// Builds and validates a single-group fuel; throws std::invalid_argument naming the
  /// offending field, its value and the rule (at least one element, their number equal to N
  /// when N is fixed).
  /// @param fixed_required demand m0 > 0 (mass-spring models always carry a fixed mass).
  FuelOf(const FixedMass& fixed, std::span<const typename Group<0>::Parameters> modes,
         bool fixed_required) requires(kGroups == 1)
      : fixed_(fixed) {
    validate(fixed_, fixed_required);
    store<0>(modes, /*check=*/true, "modes.size()");
    validate_elements();
  }

  /// Builds and validates a fuel of several groups, one parameter span per group (each naming
  /// its own count in errors as "groups[g].size()"; element n is numbered over the whole fuel).
  FuelOf(const FixedMass& fixed, bool fixed_required,
         std::span<const typename Groups::Parameters>... groups)
      : fixed_(fixed) {
    validate(fixed_, fixed_required);
    store_all(std::index_sequence_for<Groups...>{}, groups...);
    validate_elements();
  }

  /// Library-internal: the fuel from parameters the caller has already validated (no checks,
  /// no allocation for fixed sizes), e.g. tanks::DepletingVehicle's right-hand side.
  FuelOf(detail::Trusted, const FixedMass& fixed,
         std::span<const typename Group<0>::Parameters> modes) requires(kGroups == 1)
      : fixed_(fixed) {
    store<0>(modes, /*check=*/false, "");
  }

  /// Number of slosh elements.
  Eigen::Index mode_count() const { return element_count(); }
  /// Number of slosh elements (every group).
  Eigen::Index element_count() const {
    return std::apply(
        [](const auto&... st) {
          return (Eigen::Index(0) + ... + static_cast<Eigen::Index>(st.size()));
        },
        params_);
  }
  /// Number of slosh coordinates nq (sum of every element's kDof).
  Eigen::Index coordinate_count() const {
    if constexpr (kCoordinates != Eigen::Dynamic) {
      return kCoordinates;
    } else {
      return coordinate_count_dynamic(std::index_sequence_for<Groups...>{});
    }
  }
  /// Former name of mode_count().
  [[deprecated("use mode_count()")]] Eigen::Index modes() const { return mode_count(); }
  const FixedMass& fixed() const { return fixed_; }
  /// Parameters of element n (0-based) of a single-group fuel.
  template <std::size_t G = 0>
  requires(kGroups == 1) const typename Group<G>::Parameters& mode(Eigen::Index n) const {
    return std::get<0>(params_)[static_cast<std::size_t>(n)];
  }
  /// The parameters of group g.
  template <std::size_t g>
  std::span<const typename Group<g>::Parameters> group() const {
    const auto& st = std::get<g>(params_);
    return {st.data(), st.size()};
  }

  /// Calls f(std::type_identity<E>{}, parameters, n, k) for every element in order: n its
  /// 0-based index over the fuel, k the offset of its first coordinate in q.
  template <class F>
  void for_each_element(F&& f) const {
    Eigen::Index n = 0, k = 0;
    for_each_group(std::index_sequence_for<Groups...>{}, f, n, k);
  }

  /// The state layout of a vehicle with this fuel: rigid states, then q_k named
  /// `<name>_<n>` (n the element's 1-based index), then their rates `<name>_<n>_dot`.
  StateLayout<Sp> layout() const {
    std::vector<std::string> names(Sp::kRigidNames.begin(), Sp::kRigidNames.end());
    std::vector<std::string> rates;
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto&, Eigen::Index n, Eigen::Index) {
          for (int i = 0; i < E::kDof; ++i) {
            std::string c =
                std::string(E::kNames[static_cast<std::size_t>(i)]) + "_" + std::to_string(n + 1);
            names.push_back(c);
            rates.push_back(c + "_dot");
          }
        });
    names.insert(names.end(), rates.begin(), rates.end());
    return StateLayout<Sp>(coordinate_count(), std::move(names));
  }

  /// Fuel mass m0 + sum m_n [kg] (Eq. (3.4)).
  double mass() const {
    double mf = fixed_.m0;
    for_each_element([&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index,
                                  Eigen::Index) { mf += E::mass(p); });
    return mf;
  }
  /// First moment about the tank centre with every element at rest, m0 L0 + sum m_n x_n(0)
  /// [kg m] (Eq. (3.5), errata E1).
  double first_moment_at_rest() const {
    double s = fixed_.m0 * fixed_.L0;
    for_each_element([&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index,
                                  Eigen::Index) { s += E::mass(p) * E::rest_x(p); });
    return s;
  }

  /// Mass centre of the fuel in body axes relative to the tank centre [m].
  template <class DX>
  Eigen::Matrix<typename DX::Scalar, 2, 1> mass_centre(const Eigen::MatrixBase<DX>& x) const {
    using Scalar = typename DX::Scalar;
    Scalar sx(fixed_.m0 * fixed_.L0), sz(0);
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
          const auto kin = E::kinematics(p, coordinates<E>(x, Sp::kRigidStates + k));
          sx += E::mass(p) * kin.x;
          sz += E::mass(p) * kin.z;
        });
    return Eigen::Matrix<Scalar, 2, 1>(sx / mass(), sz / mass());
  }

  /// Potential energy of the elements [J] (Eq. (3.13); zero for pendulums).
  template <class DX>
  typename DX::Scalar potential_energy(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar U(0);
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
          U += E::potential(p, coordinates<E>(x, Sp::kRigidStates + k));
        });
    return U;
  }

  /// Power removed by the elements' dampers [W], >= 0.
  template <class DX>
  typename DX::Scalar dissipation_power(const Eigen::MatrixBase<DX>& x) const {
    typename DX::Scalar P(0);
    const Eigen::Index nq = coordinate_count();
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
          const auto& rate = coordinates<E>(x, Sp::kRigidStates + nq + k);
          if constexpr (requires { E::dissipation(p, rate, rate); }) {
            // An amplitude-dependent damper needs the coordinates too.
            P += E::dissipation(p, coordinates<E>(x, Sp::kRigidStates + k), rate);
          } else {
            P += E::dissipation(p, rate);
          }
        });
    return P;
  }

  /// Element E's coordinates (or rates) starting at state offset i: x(i) itself for one
  /// coordinate (no copy), a K-vector otherwise.
  template <class E, class DX>
  static decltype(auto) coordinates(const Eigen::MatrixBase<DX>& x, Eigen::Index i) {
    if constexpr (E::kDof == 1) {
      return x(i);
    } else {
      return Eigen::Matrix<typename DX::Scalar, E::kDof, 1>(x.template segment<E::kDof>(i));
    }
  }

  /// Fills `t` with the fuel's terms at state x (every element evaluated once).
  /// `element_terms = false` (Vehicle::compute) leaves B, D, q and Doff in their element-local
  /// form t.local alone when the state's scalar uses it (detail::LocalAD; otherwise they are
  /// filled anyway): enough for fold_schur() and slosh_accelerations(t, x, r, out), not for
  /// response(t, r).
  template <class DX, class Scalar>
  void compute(const Eigen::MatrixBase<DX>& x, FuelTerms<Scalar, kCoordinates>& t,
               bool element_terms = true) const {
    const Eigen::Index nq = coordinate_count();
    if constexpr (kCoordinates == Eigen::Dynamic) {
      t.B.resize(3, nq);
      t.D.resize(nq);
      t.q.resize(nq);
      if constexpr (!kScalarElements) t.Doff.resize(nq);
      if constexpr (kLocal<Scalar>) {
        t.local.B.resize(3, nq);
        t.local.D.resize(nq);
        t.local.q.resize(nq);
        if constexpr (!kScalarElements) t.local.Doff.resize(nq);
      }
    }
    t.A.setZero();
    t.b.setZero();
    add_fixed_point(fixed_.m0, fixed_.I0, fixed_.L0, Scalar(x(Sp::kVx)), Scalar(x(Sp::kVz)),
                    Scalar(x(Sp::kThetaDot)), t.A, t.b);
    if constexpr (kLocal<Scalar>) {
      with_stored_state<Scalar>(x, [&](const auto& xs) {
        // The elements' terms in their local directions; A and b accumulate in local form from
        // the fixed mass's values (the same sums as for double states), each element handing its
        // own partials over to t.A and t.b, their rigid-speed partials carried to the end.
        auto& l = t.local;
        using Local = typename detail::LocalAD<Scalar>::Type;
        for (int i = 0; i < 3; ++i) {
          l.b(i) = Local(t.b(i).value());
          for (int j = 0; j < 3; ++j) l.A(i, j) = Local(t.A(i, j).value());
        }
        for_each_element(
            [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
              constexpr int K = E::kDof;
              const detail::ElementChain<Scalar, K> ch(xs, Sp::kRigidStates + k,
                                                       Sp::kRigidStates + nq + k);
              element_terms_into<E, Local>(p, ch.input(0), ch.input(1), ch.input(2), ch.own(0),
                                           ch.own(1), k, l);
              if (element_terms) {
                for (int i = 0; i < K; ++i) {
                  for (int row = 0; row < 3; ++row) ch.lift(t.B(row, k + i), l.B(row, k + i));
                  ch.lift(t.D(k + i), l.D(k + i));
                  ch.lift(t.q(k + i), l.q(k + i));
                }
                if constexpr (K == 2) ch.lift(t.Doff(k), l.Doff(k));
              }
              for_each_lower([&](int i, int j) { ch.hand_over(t.A(i, j), l.A(i, j)); });
              for (int i = 0; i < 3; ++i) ch.hand_over(t.b(i), l.b(i));
            });
        for_each_lower([&](int i, int j) { detail::finish_chain(t.A(i, j), l.A(i, j), xs); });
        for (int i = 0; i < 3; ++i) detail::finish_chain(t.b(i), l.b(i), xs);
      });
    } else {
      for_each_element(
          [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
            element_terms_into<E, Scalar>(p, x(Sp::kVx), x(Sp::kVz), x(Sp::kThetaDot),
                                          coordinates<E>(x, Sp::kRigidStates + k),
                                          coordinates<E>(x, Sp::kRigidStates + nq + k), k, t);
          });
    }
    mirror_lower(t.A);
  }

  /// Slosh accelerations q_ddot from the element rows, D_e q_ddot_e = q_e - B_e^T r, element by
  /// element (r: the body accelerations).
  template <class Scalar, class Out>
  void slosh_accelerations(const FuelTerms<Scalar, kCoordinates>& t,
                           const Eigen::Matrix<Scalar, 3, 1>& r, Out&& out) const {
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto&, Eigen::Index, Eigen::Index k) {
          element_accelerations<E::kDof>(t, k, r, [&](int i, auto&& a) { out(k + i) = a; });
        });
  }

  /// slosh_accelerations(t, r, out) for terms computed at state x (compute(x, t)): for
  /// slosh::Dual states of many directions in the elements' local directions (see
  /// detail::kLocalDirections), the body accelerations r entering as three more.
  template <class DX, class Scalar, class Out>
  void slosh_accelerations(const FuelTerms<Scalar, kCoordinates>& t, const Eigen::MatrixBase<DX>& x,
                           const Eigen::Matrix<Scalar, 3, 1>& r, Out&& out) const {
    if constexpr (kLocal<Scalar>) {
      with_stored_state<Scalar>(x, [&](const auto& xs) {
        using W = Dual<detail::kAccelerationDirections>;
        Eigen::Matrix<W, 3, 1> rw;
        for (int i = 0; i < 3; ++i) rw(i) = W::variable(r(i).value(), detail::kLocalDirections + i);
        const Eigen::Index nq = coordinate_count();
        for_each_element([&]<class E>(std::type_identity<E>, const auto&, Eigen::Index,
                                      Eigen::Index k) {
          constexpr int K = E::kDof;
          const detail::ElementChain<Scalar, K> ch(xs, Sp::kRigidStates + k,
                                                   Sp::kRigidStates + nq + k);
          // The element's terms with the directions of r appended.
          struct {
            Eigen::Matrix<W, 3, K> B;
            Eigen::Matrix<W, K, 1> D, q, Doff;
          } e;
          for (int i = 0; i < K; ++i) {
            for (int row = 0; row < 3; ++row) e.B(row, i) = detail::widen(t.local.B(row, k + i));
            e.D(i) = detail::widen(t.local.D(k + i));
            e.q(i) = detail::widen(t.local.q(k + i));
          }
          if constexpr (K == 2) e.Doff(0) = detail::widen(t.local.Doff(k));
          element_accelerations<K>(e, 0, rw, [&](int i, const W& a) { ch.lift(out(k + i), a, r); });
        });
      });
    } else {
      slosh_accelerations(t, r, std::forward<Out>(out));
    }
  }

  /// Folds every element into the 3x3 Schur complement of the arrowhead mass matrix:
  /// S -= B_e D_e^-1 B_e^T and c -= B_e D_e^-1 q_e (lower triangle of S only; the caller
  /// mirrors it), from the terms t computed at state x. An element with two coordinates is
  /// folded as two one-coordinate rows after the LDL^T factorization of its 2x2 block.
  template <class DX, class Scalar>
  void fold_schur(const FuelTerms<Scalar, kCoordinates>& t, const Eigen::MatrixBase<DX>& x,
                  Eigen::Matrix<Scalar, 3, 3>& S, Eigen::Matrix<Scalar, 3, 1>& c) const {
    if constexpr (kLocal<Scalar>) {
      with_stored_state<Scalar>(x, [&](const auto& xs) {
        // In the elements' local directions, S and c accumulating as t.A and t.b do in compute().
        using Local = typename detail::LocalAD<Scalar>::Type;
        Eigen::Matrix<Local, 3, 3> Sl;
        Eigen::Matrix<Local, 3, 1> cl;
        for (int i = 0; i < 3; ++i) {
          cl(i) = Local(c(i).value());
          for (int j = 0; j < 3; ++j) Sl(i, j) = Local(S(i, j).value());
        }
        const Eigen::Index nq = coordinate_count();
        for_each_element(
            [&]<class E>(std::type_identity<E>, const auto&, Eigen::Index, Eigen::Index k) {
              const detail::ElementChain<Scalar, E::kDof> ch(xs, Sp::kRigidStates + k,
                                                             Sp::kRigidStates + nq + k);
              fold_element<E::kDof>(t.local, k, Sl, cl);
              for_each_lower([&](int i, int j) { ch.hand_over(S(i, j), Sl(i, j)); });
              for (int i = 0; i < 3; ++i) ch.hand_over(c(i), cl(i));
            });
        for_each_lower([&](int i, int j) { detail::finish_chain(S(i, j), Sl(i, j), xs); });
        for (int i = 0; i < 3; ++i) detail::finish_chain(c(i), cl(i), xs);
      });
    } else {
      for_each_element([&]<class E>(std::type_identity<E>, const auto&, Eigen::Index,
                                    Eigen::Index k) { fold_element<E::kDof>(t, k, S, c); });
    }
  }

  /// The fuel response (see response(x, r)) from precomputed terms.
  template <class Scalar>
  FuelResponse<Scalar, kCoordinates> response(const FuelTerms<Scalar, kCoordinates>& t,
                                              const Eigen::Matrix<Scalar, 3, 1>& r) const {
    FuelResponse<Scalar, kCoordinates> out;
    if constexpr (kScalarElements) {
      out.eta_ddot = (t.q - t.B.transpose() * r).cwiseQuotient(t.D);
    } else {
      out.eta_ddot.resize(coordinate_count());
      slosh_accelerations(t, r, out.eta_ddot);
    }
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
  FuelResponse<typename DX::Scalar, kCoordinates> response(
      const Eigen::MatrixBase<DX>& x, const Eigen::Matrix<typename DX::Scalar, 3, 1>& r) const {
    FuelTerms<typename DX::Scalar, kCoordinates> t;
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

  /// Element n's coupling row, diagonal entry and generalized force for a single-group fuel of
  /// one-coordinate elements; adds its rigid-body block to the lower triangle of A (the caller
  /// mirrors it, see mirror_lower()) and its velocity-product force to rhs.
  template <class DX, class Scalar>
  requires(kGroups == 1 &&
           kScalarElements) ElementTerms<Scalar> element_terms(const Eigen::MatrixBase<DX>& x,
                                                               Eigen::Index n,
                                                               Eigen::Matrix<Scalar, 3, 3>& A,
                                                               Eigen::Matrix<Scalar, 3, 1>& rhs)
  const {
    const Eigen::Index nq = coordinate_count();
    return element_terms_1<typename Group<0>::Element, Scalar>(
        mode(n), x(Sp::kVx), x(Sp::kVz), x(Sp::kThetaDot), x(Sp::kRigidStates + n),
        x(Sp::kRigidStates + nq + n), A, rhs);
  }

  /// Calls f(mass, inertia, absolute angular rate, x, z, V_x, V_z) for every element's point
  /// (body-axis position and velocity).
  template <class DX, class Fn>
  void for_each_element_body(const Eigen::MatrixBase<DX>& x, Fn&& f) const {
    using Scalar = typename DX::Scalar;
    const Eigen::Index nq = coordinate_count();
    const Scalar vx = x(Sp::kVx), vz = x(Sp::kVz), w = x(Sp::kThetaDot);
    for_each_element(
        [&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index, Eigen::Index k) {
          const std::array<double, E::kDof> G = E::inertia_coupling(p);
          if constexpr (E::kDof == 1) {
            const Scalar ed = x(Sp::kRigidStates + nq + k);
            const auto kin = E::kinematics(p, Scalar(x(Sp::kRigidStates + k)));
            f(E::mass(p), E::inertia(p), Scalar(w + G[0] * ed), kin.x, kin.z,
              Scalar(vx + w * kin.z + kin.dx * ed), Scalar(vz - w * kin.x + kin.dz * ed));
          } else {
            const Eigen::Matrix<Scalar, E::kDof, 1> qd =
                x.template segment<E::kDof>(Sp::kRigidStates + nq + k);
            const auto kin = E::kinematics(p, coordinates<E>(x, Sp::kRigidStates + k));
            Scalar om = w;
            for (int i = 0; i < E::kDof; ++i) om += G[static_cast<std::size_t>(i)] * qd(i);
            const Scalar rx = kin.J.row(0).dot(qd), rz = kin.J.row(1).dot(qd);
            f(E::mass(p), E::inertia(p), om, kin.x, kin.z, Scalar(vx + w * kin.z + rx),
              Scalar(vz - w * kin.x + rz));
          }
        });
  }

 private:
  /// Whether compute(x, t) and its companions differentiate in the elements' local directions
  /// (detail::LocalAD): a property of the terms' scalar alone, so that every function reading
  /// the terms agrees on the form they are in.
  template <class Scalar>
  static constexpr bool kLocal = detail::LocalAD<Scalar>::kEnabled;

  /// f(x) with x stored as states of Scalar (the chain rule points at its entries): x itself,
  /// or a copy of it when it is an expression or of another scalar.
  template <class Scalar, class DX, class F>
  static void with_stored_state(const Eigen::MatrixBase<DX>& x, F&& f) {
    if constexpr (std::is_same_v<typename DX::Scalar, Scalar> &&
                  std::is_lvalue_reference_v<decltype(std::declval<const DX&>().coeff(
                      Eigen::Index(0)))>) {
      f(x);
    } else {
      const Eigen::Matrix<Scalar, DX::SizeAtCompileTime, 1> stored = x.template cast<Scalar>();
      f(stored);
    }
  }

  /// Calls f(i, j) for the lower triangle of a 3x3 matrix, column by column.
  template <class F>
  static void for_each_lower(F&& f) {
    for (int j = 0; j < 3; ++j)
      for (int i = j; i < 3; ++i) f(i, j);
  }

  /// Element E's terms at offset k in q from its inputs (the rigid speeds, its coordinates q
  /// and rates qd) into t (FuelTerms, or its local form): B, D, q (and Doff) of its
  /// coordinates; its rigid-body block is added to the lower triangle of t.A and its
  /// velocity-product force to t.b.
  template <class E, class T, class P, class TT>
  static void element_terms_into(const P& p, const T& vx, const T& vz, const T& w,
                                 const ElementVector<T, E::kDof>& q,
                                 const ElementVector<T, E::kDof>& qd, Eigen::Index k, TT& t) {
    if constexpr (E::kDof == 1) {
      const ElementTerms<T> e = element_terms_1<E, T>(p, vx, vz, w, q, qd, t.A, t.b);
      t.B.col(k) = e.B;
      t.D(k) = e.D;
      t.q(k) = e.q;
    } else {
      element_terms_n<E, T>(p, vx, vz, w, q, qd, k, t);
    }
  }

  /// Folds element e (K coordinates at offset k of the terms t) into S (lower triangle) and c.
  template <int K, class TT, class MS, class MC>
  static void fold_element(const TT& t, Eigen::Index k, MS& S, MC& c) {
    using T = typename MS::Scalar;
    // One division per coordinate and the lower triangle only. For the AD scalars every
    // operation costs a pass over the derivative array, so the operation count matters as much
    // as in double.
    const auto fold = [&S, &c](const T& inv_d, const T& b0, const T& b1, const T& b2, const T& qn) {
      const T g0 = b0 * inv_d, g1 = b1 * inv_d, g2 = b2 * inv_d;
      S(0, 0) -= g0 * b0;
      S(1, 0) -= g1 * b0;
      S(2, 0) -= g2 * b0;
      S(1, 1) -= g1 * b1;
      S(2, 1) -= g2 * b1;
      S(2, 2) -= g2 * b2;
      c(0) -= g0 * qn;
      c(1) -= g1 * qn;
      c(2) -= g2 * qn;
    };
    if constexpr (K == 1) {
      const T inv_d = 1.0 / t.D(k);
      fold(inv_d, t.B(0, k), t.B(1, k), t.B(2, k), t.q(k));
    } else {
      static_assert(K == 2);
      // D = L diag(d0, d1) L^T with L = [1 0; l 1]: B D^-1 B^T = C diag(1/d) C^T with
      // C = B L^-T = [b0, b1 - l b0], and D^-1 q = L^-T diag(1/d) (q0, q1 - l q0).
      const T d0 = t.D(k), l = t.Doff(k) / d0, d1 = t.D(k + 1) - l * t.Doff(k);
      fold(1.0 / d0, t.B(0, k), t.B(1, k), t.B(2, k), t.q(k));
      fold(1.0 / d1, t.B(0, k + 1) - l * t.B(0, k), t.B(1, k + 1) - l * t.B(1, k),
           t.B(2, k + 1) - l * t.B(2, k), t.q(k + 1) - l * t.q(k));
    }
  }

  /// The accelerations of element e (K coordinates at offset k of the terms t) under the body
  /// accelerations r, D_e q_ddot_e = q_e - B_e^T r: emit(i, q_ddot_i) for i < K.
  template <int K, class TT, class R, class Emit>
  static void element_accelerations(const TT& t, Eigen::Index k, const R& r, Emit&& emit) {
    // q_i - B_i . r written out: Eigen's dot() sums in another order for double (vectorized)
    // than for the AD scalars, and the values must not depend on the scalar.
    using T = typename R::Scalar;
    const auto residual = [&](Eigen::Index i) -> T {
      return t.q(i) - (t.B(0, i) * r(0) + t.B(1, i) * r(1) + t.B(2, i) * r(2));
    };
    if constexpr (K == 1) {
      emit(0, residual(k) / t.D(k));
    } else {
      static_assert(K == 2);
      const T r0 = residual(k), r1 = residual(k + 1);
      const T& d00 = t.D(k);
      const T& d01 = t.Doff(k);
      const T& d11 = t.D(k + 1);
      const T det = d00 * d11 - d01 * d01;
      emit(0, (d11 * r0 - d01 * r1) / det);
      emit(1, (d00 * r1 - d01 * r0) / det);
    }
  }

  /// Element E's terms (one coordinate) from its inputs: its coupling row, diagonal entry and
  /// generalized force; adds its rigid-body block to the lower triangle of A and its
  /// velocity-product force to rhs.
  template <class E, class Scalar, class P>
  static ElementTerms<Scalar> element_terms_1(const P& p, const Scalar& vx, const Scalar& vz,
                                              const Scalar& w, const Scalar& eta, const Scalar& ed,
                                              Eigen::Matrix<Scalar, 3, 3>& A,
                                              Eigen::Matrix<Scalar, 3, 1>& rhs) {
    const double mu = E::mass(p), J = E::inertia(p), kappa = E::inertia_coupling(p)[0];
    const auto kin = E::kinematics(p, eta);
    const Scalar Vx = vx + w * kin.z + kin.dx * ed;
    const Scalar Vz = vz - w * kin.x + kin.dz * ed;
    // Velocity-product part of the inertial acceleration of the point: J_dot nu + w x V.
    const Scalar bx = w * kin.dz * ed + kin.ddx * ed * ed + w * Vz;
    const Scalar bz = -w * kin.dx * ed + kin.ddz * ed * ed - w * Vx;
    // Each AD operation is a pass over the derivative array: the products with mu are formed
    // once and reused.
    const Scalar mx = mu * kin.x, mz = mu * kin.z, mdx = mu * kin.dx, mdz = mu * kin.dz;
    A(0, 0) += mu;
    A(1, 1) += mu;
    A(2, 0) += mz;
    A(2, 1) -= mx;
    A(2, 2) += mx * kin.x + mz * kin.z + J;
    rhs(0) -= mu * bx;
    rhs(1) -= mu * bz;
    rhs(2) -= mz * bx - mx * bz;
    ElementTerms<Scalar> e;
    e.B << mdx, mdz, mz * kin.dx - mx * kin.dz + J * kappa;
    e.D = mdx * kin.dx + mdz * kin.dz + J * kappa * kappa;
    e.q = E::generalized_force(p, eta, ed) - (mdx * bx + mdz * bz);
    return e;
  }

  /// The terms of an element with K >= 2 coordinates q (offset k in q): the same Kane's form as
  /// element_terms_1 with the Jacobian J (2 x K) and the Hessians of its point.
  template <class E, class Scalar, class P, class TT>
  static void element_terms_n(const P& p, const Scalar& vx, const Scalar& vz, const Scalar& w,
                              const Eigen::Matrix<Scalar, E::kDof, 1>& q,
                              const Eigen::Matrix<Scalar, E::kDof, 1>& qd, Eigen::Index k, TT& t) {
    constexpr int K = E::kDof;
    static_assert(K == 2, "elements with more than two coordinates are not supported");
    const double mu = E::mass(p), J = E::inertia(p);
    const std::array<double, K> G = E::inertia_coupling(p);
    const auto kin = E::kinematics(p, q);
    const Scalar rx = kin.J.row(0).dot(qd), rz = kin.J.row(1).dot(qd);  // relative velocity
    const Scalar Vx = vx + w * kin.z + rx;
    const Scalar Vz = vz - w * kin.x + rz;
    const Scalar hx = qd.dot(kin.Hx * qd), hz = qd.dot(kin.Hz * qd);
    const Scalar bx = w * rz + hx + w * Vz;
    const Scalar bz = -w * rx + hz - w * Vx;
    const Scalar mx = mu * kin.x, mz = mu * kin.z;
    t.A(0, 0) += mu;
    t.A(1, 1) += mu;
    t.A(2, 0) += mz;
    t.A(2, 1) -= mx;
    t.A(2, 2) += mx * kin.x + mz * kin.z + J;
    t.b(0) -= mu * bx;
    t.b(1) -= mu * bz;
    t.b(2) -= mz * bx - mx * bz;
    const Eigen::Matrix<Scalar, K, 1> Q = E::generalized_force(p, q, qd);
    for (int i = 0; i < K; ++i) {
      const Scalar jx = kin.J(0, i), jz = kin.J(1, i);
      const double gi = G[static_cast<std::size_t>(i)];
      t.B(0, k + i) = mu * jx;
      t.B(1, k + i) = mu * jz;
      t.B(2, k + i) = mz * jx - mx * jz + J * gi;
      t.D(k + i) = mu * (jx * jx + jz * jz) + J * gi * gi;
      t.q(k + i) = Q(i) - mu * (jx * bx + jz * bz);
    }
    t.Doff(k) = mu * (kin.J(0, 0) * kin.J(0, 1) + kin.J(1, 0) * kin.J(1, 1)) + J * G[0] * G[1];
  }

  template <std::size_t g, class P>
  void store(std::span<const P> modes, bool check, const std::string& what) {
    using Gr = Group<g>;
    auto& st = std::get<g>(params_);
    const auto count = static_cast<long>(modes.size());
    if (check) {
      if (count < 1) throw_invalid(what, 0.0, "at least one slosh mode is required");
      if constexpr (Gr::kCount != Eigen::Dynamic) {
        if (count != Gr::kCount)
          throw_invalid(what, static_cast<double>(count),
                        "must equal the template parameter N = " + std::to_string(Gr::kCount));
      }
    }
    if constexpr (Gr::kCount != Eigen::Dynamic) {
      for (long n = 0; n < Gr::kCount; ++n)
        st[static_cast<std::size_t>(n)] = modes[static_cast<std::size_t>(n)];
    } else {
      st.assign(modes.begin(), modes.end());
    }
  }

  template <std::size_t... g>
  void store_all(std::index_sequence<g...>,
                 std::span<const typename Groups::Parameters>... groups) {
    (store<g>(groups, /*check=*/true, indexed("groups", static_cast<long>(g)) + ".size()"), ...);
  }

  void validate_elements() const {
    for_each_element([&]<class E>(std::type_identity<E>, const auto& p, Eigen::Index n,
                                  Eigen::Index) { E::validate(p, static_cast<long>(n)); });
  }

  template <std::size_t... g>
  Eigen::Index coordinate_count_dynamic(std::index_sequence<g...>) const {
    return (Eigen::Index(0) + ... +
            (static_cast<Eigen::Index>(std::get<g>(params_).size()) * Group<g>::Element::kDof));
  }

  template <std::size_t... g, class F>
  void for_each_group(std::index_sequence<g...>, F& f, Eigen::Index& n, Eigen::Index& k) const {
    (visit_group<g>(f, n, k), ...);
  }
  template <std::size_t g, class F>
  void visit_group(F& f, Eigen::Index& n, Eigen::Index& k) const {
    using E = typename Group<g>::Element;
    const auto& st = std::get<g>(params_);
    if constexpr (Group<g>::kCount != Eigen::Dynamic) {
      for (std::size_t i = 0; i < static_cast<std::size_t>(Group<g>::kCount); ++i) {
        f(std::type_identity<E>{}, st[i], n, k);
        ++n;
        k += E::kDof;
      }
    } else {
      for (const auto& p : st) {
        f(std::type_identity<E>{}, p, n, k);
        ++n;
        k += E::kDof;
      }
    }
  }

  FixedMass fixed_;
  std::tuple<typename Groups::Storage...> params_{};
};

/// The fuel of one element kind: a fixed mass and N elements of kind Element in the plane.
/// @tparam Element a SloshElement. @tparam N number of elements, or Eigen::Dynamic.
template <class Element, int N = Eigen::Dynamic>
using Fuel = FuelOf<Planar, Elements<Element, N>>;

}  // namespace slosh
