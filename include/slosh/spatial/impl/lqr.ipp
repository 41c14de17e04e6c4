// SPDX-License-Identifier: MIT
// Definitions of spatial/lqr.hpp: included by the header in header-only mode, or compiled once
// by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/spatial/lqr.hpp"

namespace slosh::spatial {

SLOSH_DECL LqrDesign design_lqr(const Vehicle& vehicle, const Eigen::VectorXd& x_ref,
                                const Inputs<double>& u_ref, std::vector<Eigen::Index> states,
                                std::vector<Channel> inputs, const Eigen::MatrixXd& Q,
                                const Eigen::MatrixXd& R, const ControllabilityOptions& copts) {
  LqrDesign d;
  d.model = open_loop_state_space(vehicle, x_ref, u_ref);
  const Eigen::Index nz = d.model.A.rows();
  if (states.empty()) throw_invalid("spatial::design_lqr: states.size()", 0.0, "must be >= 1");
  if (inputs.empty()) throw_invalid("spatial::design_lqr: inputs.size()", 0.0, "must be >= 1");
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (states[i] < 0 || states[i] >= nz)
      throw_invalid("spatial::design_lqr: states[" + std::to_string(i) + "]",
                    static_cast<double>(states[i]),
                    "must be an attitude-error state index in [0, " + std::to_string(nz) + ")");
    for (std::size_t j = 0; j < i; ++j)
      if (states[j] == states[i])
        throw_invalid("spatial::design_lqr: states[" + std::to_string(i) + "]",
                      static_cast<double>(states[i]),
                      "must not repeat states[" + std::to_string(j) + "]");
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const int c = static_cast<int>(inputs[i]);
    if (c < 0 || c >= kChannels)
      throw_invalid("spatial::design_lqr: inputs[" + std::to_string(i) + "]", c,
                    "must be a spatial::Channel (0 .. 4)");
    for (std::size_t j = 0; j < i; ++j)
      if (inputs[j] == inputs[i])
        throw_invalid("spatial::design_lqr: inputs[" + std::to_string(i) + "]", c,
                      "must not repeat inputs[" + std::to_string(j) + "]");
  }
  const auto ns = static_cast<Eigen::Index>(states.size());
  const auto ni = static_cast<Eigen::Index>(inputs.size());
  Eigen::MatrixXd A(ns, ns), B(ns, ni);
  for (Eigen::Index i = 0; i < ns; ++i) {
    for (Eigen::Index j = 0; j < ns; ++j)
      A(i, j) = d.model.A(states[static_cast<std::size_t>(i)], states[static_cast<std::size_t>(j)]);
    for (Eigen::Index k = 0; k < ni; ++k)
      B(i, k) = d.model.B(states[static_cast<std::size_t>(i)],
                          static_cast<Eigen::Index>(inputs[static_cast<std::size_t>(k)]));
  }
  d.controllability = controllability(A, B, copts);
  d.lqr = lqr(A, B, Q, R);
  d.states = std::move(states);
  d.inputs = std::move(inputs);
  d.x_ref = x_ref;
  d.u_ref = u_ref;
  return d;
}

}  // namespace slosh::spatial
