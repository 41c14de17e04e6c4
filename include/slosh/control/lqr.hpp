// SPDX-License-Identifier: MIT
// Continuous-time infinite-horizon linear-quadratic regulator (LQR) design on Eigen only.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <complex>
#include <utility>
#include <vector>

#include "slosh/control/riccati.hpp"
#include "slosh/core/config.hpp"

namespace slosh {

/// Result of lqr().
struct LqrResult {
  /// Optimal state-feedback gain K = R^-1 B^T S (m x n): u = -K x, in input units per state unit.
  Eigen::MatrixXd K;
  /// Stabilizing CARE solution S (n x n, symmetric positive semidefinite); x0^T S x0 is the
  /// optimal cost J = integral(x^T Q x + u^T R u) dt from x(0) = x0.
  Eigen::MatrixXd S;
  /// Eigenvalues of the closed loop A - B K (n) [1/time], all with negative real part, sorted by
  /// ascending real part, then (within a conjugate pair) positive imaginary part first.
  Eigen::VectorXcd closed_loop_poles;
  /// Frobenius norm of the CARE residual A^T S + S A - S B R^-1 B^T S + Q (units of Q).
  double residual = 0.0;
  /// residual / (||Q||_F + ||A^T S||_F + ||S A||_F + ||S B R^-1 B^T S||_F) (dimensionless).
  double relative_residual = 0.0;
};

/// Infinite-horizon continuous-time LQR for dx/dt = A x + B u minimizing
///   J = integral_0^inf (x^T Q x + u^T R u) dt
/// (no cross term x^T N u: a cross-weighted problem reduces to this one with
/// A - B R^-1 N^T and Q - N R^-1 N^T).
/// @param A n x n state matrix (n >= 1).
/// @param B n x m input matrix (m >= 1).
/// @param Q n x n state weight, symmetric positive semidefinite.
/// @param R m x m input weight, symmetric positive definite.
/// @param opts Tolerances of the input checks and the solver, see CareOptions.
/// @throws std::invalid_argument for wrong shapes, non-finite entries, Q/R not symmetric, R not
///   positive definite, Q not positive semidefinite, (A, B) not stabilizable or (A, Q^{1/2}) not
///   detectable (the message names the input, or the offending mode lambda and its PBH sigma_min).
/// @throws slosh::NumericalError when the problem passes the checks but is numerically
///   degenerate (see care()).
SLOSH_DECL LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                         const CareOptions& opts = {});

}  // namespace slosh

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/control/impl/lqr.ipp"
#endif
