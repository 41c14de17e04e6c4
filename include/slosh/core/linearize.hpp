// SPDX-License-Identifier: MIT
// Jacobians by forward-mode automatic differentiation (Eigen's AutoDiff module).
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/core/errors.hpp"
#include "slosh/core/plant.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// Forward-mode AD scalar with a dynamic number of derivatives.
using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// Jacobian df/dx at x by automatic differentiation. `f` must accept an
/// Eigen::Matrix<AutoDiff, Dynamic, 1> and return a vector of AutoDiff of any length.
template <class F>
Eigen::MatrixXd ad_jacobian(F&& f, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xa(n);
  for (Eigen::Index i = 0; i < n; ++i) xa(i) = AutoDiff(x(i), n, i);
  const auto y = f(xa);
  Eigen::MatrixXd J(y.size(), n);
  for (Eigen::Index r = 0; r < y.size(); ++r) {
    if (y(r).derivatives().size() == 0) {
      J.row(r).setZero();  // constant output
    } else {
      J.row(r) = y(r).derivatives().transpose();
    }
  }
  return J;
}

/// Which input enters the linearization: the gimbal angle delta [rad] or the moment M [N m].
enum class InputChannel { kDelta = 0, kMoment = 1 };
/// Former name of InputChannel (too close to the input values, Inputs).
using Input [[deprecated("use InputChannel")]] = InputChannel;

/// A linearization x_dot ~= A (x - x0) + B (u - u0) + f(x0, u0) over chosen states and inputs.
struct LinearModel {
  Eigen::MatrixXd A;                 ///< d f_i / d x_j over the chosen states
  Eigen::MatrixXd B;                 ///< d f_i / d u_k over the chosen inputs
  Eigen::VectorXd f0;                ///< f(x0, u0) over the chosen states
  std::vector<Eigen::Index> states;  ///< chosen state indices (state_index layout)
  std::vector<InputChannel> inputs;  ///< chosen inputs
};

/// Linearizes a model with `derivative(x, Inputs, xdot)` (e.g. slosh::Vehicle) at (x0, u0) by
/// automatic differentiation, restricted to the given states (rows and columns) and inputs.
/// States not chosen are held at their x0 values. Throws std::invalid_argument on a
/// non-finite or wrongly sized x0, a non-finite u0 or an out-of-range index.
template <Plant Model>
LinearModel linearize(const Model& model, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                      std::span<const Eigen::Index> states, std::span<const InputChannel> inputs) {
  model.check_state(x0, "x0");
  require_finite("u0.delta", u0.delta);
  require_finite("u0.M", u0.M);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i] < 0 || states[i] >= x0.size()) {
      throw_invalid(indexed("states", static_cast<long>(i)), static_cast<double>(states[i]),
                    "must be a state index in [0, " + std::to_string(x0.size()) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (states[j] == states[i]) {
        throw_invalid(indexed("states", static_cast<long>(i)), static_cast<double>(states[i]),
                      "must not repeat states[" + std::to_string(j) + "]");
      }
    }
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i] != InputChannel::kDelta && inputs[i] != InputChannel::kMoment) {
      throw_invalid(indexed("inputs", static_cast<long>(i)), static_cast<int>(inputs[i]),
                    "must be InputChannel::kDelta (0) or InputChannel::kMoment (1)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (inputs[j] == inputs[i]) {
        throw_invalid(indexed("inputs", static_cast<long>(i)), static_cast<int>(inputs[i]),
                      "must not repeat inputs[" + std::to_string(j) + "] (0 = delta, 1 = M)");
      }
    }
  }
  const auto ns = static_cast<Eigen::Index>(states.size());
  const auto ni = static_cast<Eigen::Index>(inputs.size());
  Eigen::VectorXd z(ns + ni);
  for (Eigen::Index i = 0; i < ns; ++i) z(i) = x0(states[static_cast<std::size_t>(i)]);
  for (Eigen::Index k = 0; k < ni; ++k)
    z(ns + k) = inputs[static_cast<std::size_t>(k)] == InputChannel::kDelta ? u0.delta : u0.M;
  auto f = [&](const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>& za) {
    Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xa(x0.size());
    for (Eigen::Index i = 0; i < x0.size(); ++i)
      xa(i) = AutoDiff(x0(i), Eigen::VectorXd::Zero(ns + ni));
    for (Eigen::Index i = 0; i < ns; ++i) xa(states[static_cast<std::size_t>(i)]) = za(i);
    Inputs<AutoDiff> ua{AutoDiff(u0.delta, Eigen::VectorXd::Zero(ns + ni)),
                        AutoDiff(u0.M, Eigen::VectorXd::Zero(ns + ni))};
    for (Eigen::Index k = 0; k < ni; ++k) {
      if (inputs[static_cast<std::size_t>(k)] == InputChannel::kDelta) {
        ua.delta = za(ns + k);
      } else {
        ua.M = za(ns + k);
      }
    }
    Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xd(x0.size());
    model.derivative(xa, ua, xd);
    Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> out(ns);
    for (Eigen::Index i = 0; i < ns; ++i) out(i) = xd(states[static_cast<std::size_t>(i)]);
    return out;
  };
  const Eigen::MatrixXd J = ad_jacobian(f, z);
  LinearModel lm;
  lm.A = J.leftCols(ns);
  lm.B = J.rightCols(ni);
  lm.f0.resize(ns);
  const Eigen::VectorXd xd0 = model.derivative(x0, u0);
  for (Eigen::Index i = 0; i < ns; ++i) lm.f0(i) = xd0(states[static_cast<std::size_t>(i)]);
  lm.states.assign(states.begin(), states.end());
  lm.inputs.assign(inputs.begin(), inputs.end());
  return lm;
}

/// linearize() with braced lists, e.g. `linearize(v, x0, u0, {2, 3}, {InputChannel::kDelta})`
/// (std::span takes no braced list): the same linearization, the lists as given.
template <Plant Model>
LinearModel linearize(const Model& model, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                      std::initializer_list<Eigen::Index> states,
                      std::initializer_list<InputChannel> inputs) {
  return linearize(model, x0, u0, std::span<const Eigen::Index>(states.begin(), states.size()),
                   std::span<const InputChannel>(inputs.begin(), inputs.size()));
}
/// linearize() with the states as a container or span and the inputs as a braced list.
template <Plant Model>
LinearModel linearize(const Model& model, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                      std::span<const Eigen::Index> states,
                      std::initializer_list<InputChannel> inputs) {
  return linearize(model, x0, u0, states,
                   std::span<const InputChannel>(inputs.begin(), inputs.size()));
}
/// linearize() with the states as a braced list and the inputs as a container or span.
template <Plant Model>
LinearModel linearize(const Model& model, const Eigen::VectorXd& x0, const Inputs<double>& u0,
                      std::initializer_list<Eigen::Index> states,
                      std::span<const InputChannel> inputs) {
  return linearize(model, x0, u0, std::span<const Eigen::Index>(states.begin(), states.size()),
                   inputs);
}

}  // namespace slosh
