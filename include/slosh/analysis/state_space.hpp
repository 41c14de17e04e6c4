// SPDX-License-Identifier: MIT
// Linear state-space models (A, B, C, D with named, unit-carrying signals) of any plant and
// policy at an operating point: open loop, closed loop, and the loop broken at the actuator.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// One signal of a state-space model: its name (a trajectory column name) and SI unit.
struct Signal {
  std::string name;
  std::string unit;
};

/// A linear time-invariant model  dx/dt = A dx + B du,  dy = C dx + D du  in deviations from an
/// operating point (x0, u0) at time t0, with named signals (SI units). `kind` says which
/// linearization it is ("open loop", "closed loop", "loop broken at the actuator input").
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  std::vector<Signal> states, inputs, outputs;
  std::string kind;
  Eigen::VectorXd x0;  ///< operating state (plant layout)
  Inputs<double> u0;   ///< inputs at the operating point [rad, N m] (planar models)
  /// The operating inputs by name when they are not the planar (delta, M) (a spatial model:
  /// delta_p, delta_y, M_x, M_y, M_z); empty for planar models, which use u0.
  std::vector<std::pair<std::string, double>> u0_named;
  double t0 = 0.0;  ///< time of the operating point [s] (for a time-varying policy)

  Eigen::Index state_count() const { return A.rows(); }
  Eigen::Index input_count() const { return B.cols(); }
  Eigen::Index output_count() const { return C.rows(); }

  /// Throws std::invalid_argument unless the matrix sizes match the signal lists (n states,
  /// m inputs, p outputs: A n x n, B n x m, C p x n, D p x m) and every entry is finite (naming
  /// the matrix and the entry).
  void validate() const {
    const auto n = static_cast<Eigen::Index>(states.size());
    const auto m = static_cast<Eigen::Index>(inputs.size());
    const auto p = static_cast<Eigen::Index>(outputs.size());
    const std::string dims = " (" + std::to_string(n) + " states, " + std::to_string(m) +
                             " inputs, " + std::to_string(p) + " outputs named)";
    auto check = [&dims](const char* what, const Eigen::MatrixXd& M, Eigen::Index r,
                         Eigen::Index c) {
      if (M.rows() != r || M.cols() != c) {
        throw std::invalid_argument(std::string("StateSpace.") + what + " is " +
                                    std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                    ", must be " + std::to_string(r) + " x " + std::to_string(c) +
                                    dims);
      }
      for (Eigen::Index i = 0; i < r; ++i)
        for (Eigen::Index j = 0; j < c; ++j)
          require_finite(std::string("StateSpace.") + what + "(" + std::to_string(i) + ", " +
                             std::to_string(j) + ")",
                         M(i, j));
    };
    check("A", A, n, n);
    check("B", B, n, m);
    check("C", C, p, n);
    check("D", D, p, m);
  }
};

/// The SI unit of a library state column: v_x, v_z, s_n [m/s or m], theta, psi_n,
/// gimbal_angle [rad], their rates; "" for a name it does not know.
inline std::string state_unit(std::string_view name) {
  const bool rate = name.size() > 4 && name.substr(name.size() - 4) == "_dot";
  const std::string_view base = rate ? name.substr(0, name.size() - 4) : name;
  std::string u;
  if (base == "v_x" || base == "v_z") return rate ? "m/s^2" : "m/s";
  if (base == "theta_integral") return rate ? "rad" : "rad s";
  if (base == "theta" || base == "gimbal_angle" || base.starts_with("psi_")) u = "rad";
  if (base.starts_with("s_")) u = "m";
  if (u.empty()) return "";
  return rate ? u + "/s" : u;
}

namespace detail {
template <class V>
std::vector<Signal> state_signals(const V& plant) {
  std::vector<Signal> s;
  for (const std::string& n : plant.state_names()) s.push_back({n, state_unit(n)});
  return s;
}
inline std::vector<Signal> input_signals(std::string_view suffix = "") {
  return {{std::string("delta").append(suffix), "rad"}, {std::string("M").append(suffix), "N m"}};
}

/// K = d policy(t, x) / dx at x0 (2 x n: rows delta, M): by automatic differentiation when the
/// policy accepts Eigen::AutoDiffScalar states, else by central differences with steps
/// h_j = 1e-6 max(1, |x0_j|) (SI units: truncation error O(h^2) for a smooth policy).
template <class P>
Eigen::MatrixXd policy_gain(const P& policy, double t, const Eigen::VectorXd& x0) {
  using XA = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;
  if constexpr (requires(const P& p, const XA& xa) {
                  { p(t, xa) } -> std::convertible_to<Inputs<AutoDiff>>;
                }) {
    return ad_jacobian(
        [&](const XA& xa) {
          const Inputs<AutoDiff> u = policy(t, xa);
          Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> out(2);
          out << u.delta, u.M;
          return out;
        },
        x0);
  } else {
    const Eigen::Index n = x0.size();
    Eigen::MatrixXd K(2, n);
    Eigen::VectorXd x = x0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x0(j)));
      x(j) = x0(j) + h;
      const Inputs<double> up = policy(t, x);
      x(j) = x0(j) - h;
      const Inputs<double> down = policy(t, x);
      x(j) = x0(j);
      K(0, j) = (up.delta - down.delta) / (2.0 * h);
      K(1, j) = (up.M - down.M) / (2.0 * h);
    }
    return K;
  }
}

template <class V>
LinearModel full_linear_model(const V& plant, const Eigen::VectorXd& x0, const Inputs<double>& u0) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(plant.state_size()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<Eigen::Index>(i);
  const InputChannel both[] = {InputChannel::kDelta, InputChannel::kMoment};
  return linearize(plant, x0, u0, std::span<const Eigen::Index>(all), both);
}
}  // namespace detail

/// The plant alone at (x0, u0): states = the plant's, inputs = (delta [rad], M [N m]),
/// outputs = the states (C = I, D = 0). The plant is a Vehicle (any plant that linearize()
/// accepts); A and B by automatic differentiation.
template <class V>
StateSpace open_loop_state_space(const V& plant, const Eigen::VectorXd& x0,
                                 const Inputs<double>& u0 = {}) {
  const LinearModel lm = detail::full_linear_model(plant, x0, u0);
  StateSpace ss;
  ss.kind = "open loop";
  ss.A = lm.A;
  ss.B = lm.B;
  ss.C = Eigen::MatrixXd::Identity(lm.A.rows(), lm.A.rows());
  ss.D = Eigen::MatrixXd::Zero(lm.A.rows(), 2);
  ss.states = detail::state_signals(plant);
  ss.inputs = detail::input_signals();
  ss.outputs = ss.states;
  ss.x0 = x0;
  ss.u0 = u0;
  return ss;
}

/// The loop broken at the actuator input, at (t0, x0): the plant driven by the inputs
/// (delta_in, M_in) at the break, the output is what the policy then commands, (delta, M):
/// A = A_p, B = B_p, C = K = d policy / dx, D = 0. Closing it with delta_in = delta,
/// M_in = M gives closed_loop_state_space(); with the negative-feedback convention of the
/// stability margins the loop transfer (return ratio) is L(s) = -(C (sI - A)^-1 B + D).
template <class V, class P>
StateSpace loop_at_actuator_state_space(const V& plant, const P& policy, const Eigen::VectorXd& x0,
                                        double t0 = 0.0) {
  plant.check_state(x0, "x0");
  const Inputs<double> u0 = policy(t0, x0);
  const LinearModel lm = detail::full_linear_model(plant, x0, u0);
  StateSpace ss;
  ss.kind = "loop broken at the actuator input";
  ss.A = lm.A;
  ss.B = lm.B;
  ss.C = detail::policy_gain(policy, t0, x0);
  ss.D = Eigen::MatrixXd::Zero(2, 2);
  ss.states = detail::state_signals(plant);
  ss.inputs = detail::input_signals("_in");
  ss.outputs = detail::input_signals();
  ss.x0 = x0;
  ss.u0 = u0;
  ss.t0 = t0;
  return ss;
}

/// The closed loop of `plant` and `policy` at (t0, x0), u0 = policy(t0, x0): an additive input
/// (delta_ext, M_ext) at the actuator, u = policy(t, x) + u_ext; outputs = the states, then the
/// applied (delta, M). With K = d policy / dx:  A = A_p + B_p K,  B = B_p,  C = [I; K],
/// D = [0; I]: loop_at_actuator_state_space() closed. K by automatic differentiation through
/// the policy when it is a template over the state, else by central differences (step rule in
/// docs/api.md).
template <class V, class P>
StateSpace closed_loop_state_space(const V& plant, const P& policy, const Eigen::VectorXd& x0,
                                   double t0 = 0.0) {
  StateSpace ss = loop_at_actuator_state_space(plant, policy, x0, t0);
  const Eigen::MatrixXd K = ss.C;
  const Eigen::Index n = ss.A.rows();
  ss.kind = "closed loop";
  ss.A += ss.B * K;
  ss.C.resize(n + 2, n);
  ss.C << Eigen::MatrixXd::Identity(n, n), K;
  ss.D.resize(n + 2, 2);
  ss.D << Eigen::MatrixXd::Zero(n, 2), Eigen::MatrixXd::Identity(2, 2);
  ss.inputs = detail::input_signals("_ext");
  ss.outputs = ss.states;
  for (const Signal& s : detail::input_signals()) ss.outputs.push_back(s);
  return ss;
}

}  // namespace slosh
