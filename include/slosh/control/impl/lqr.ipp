// SPDX-License-Identifier: MIT
// Definitions of control/lqr.hpp: included by the header in header-only mode, or compiled
// once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <algorithm>
#include <complex>
#include <utility>
#include <vector>

#include "slosh/control/lqr.hpp"

namespace slosh {

SLOSH_DECL LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                         const CareOptions& opts) {
  CareResult sol = care(A, B, Q, R, opts);
  LqrResult out;
  const Eigen::MatrixXd Rs = 0.5 * (R + R.transpose());
  out.K = Rs.llt().solve(B.transpose() * sol.S);
  out.S = std::move(sol.S);
  out.residual = sol.residual;
  out.relative_residual = sol.relative_residual;

  const Eigen::MatrixXd Acl = A - B * out.K;
  // EigenSolver (real Schur) returns exact conjugate pairs, which keeps the ordering deterministic.
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(Acl, false).eigenvalues();
  std::vector<std::complex<double>> sorted(poles.data(), poles.data() + poles.size());
  std::sort(sorted.begin(), sorted.end(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              if (a.real() != b.real()) return a.real() < b.real();
              return a.imag() > b.imag();
            });
  out.closed_loop_poles =
      Eigen::Map<const Eigen::VectorXcd>(sorted.data(), static_cast<Eigen::Index>(sorted.size()));
  return out;
}

}  // namespace slosh
