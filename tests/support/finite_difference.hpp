// SPDX-License-Identifier: MIT
// Central finite-difference Jacobians for checking automatic differentiation.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace slosh::test {

/// Central-difference Jacobian of f at x, with step h_i = rel * max(|x_i|, scale_i).
template <class F>
Eigen::MatrixXd central_difference(F&& f, const Eigen::VectorXd& x, double rel = 1e-6,
                                   double min_scale = 1.0) {
  const Eigen::VectorXd y0 = f(x);
  Eigen::MatrixXd J(y0.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = rel * std::max(std::abs(x(j)), min_scale);
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    J.col(j) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

}  // namespace slosh::test
