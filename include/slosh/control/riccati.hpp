// SPDX-License-Identifier: MIT
// Continuous-time algebraic Riccati equation (CARE), Lyapunov equation and PBH tests on Eigen only.
#pragma once

// Method (see docs/control-riccati.md for the long form)
// -------------------------------------------------------
// The stabilizing CARE solution is computed by the Schur method (Laub 1979) on the
// Hamiltonian H = [A, -G; -Q, -A^T], G = B R^-1 B^T, followed by Newton-Kleinman
// refinement in defect-correction form.
//
// * Schur method rather than the matrix sign function: the stable invariant subspace of H
//   is obtained with unitary transformations only (backward stable), with a fixed amount
//   of work, and without the iteration/scaling heuristics and the explicit inversions of
//   2n x 2n matrices that the sign iteration needs (those lose accuracy when H has
//   eigenvalues close to the imaginary axis, i.e. for lightly damped closed loops).
// * Eigen's RealSchur cannot be reordered, and swapping its 2x2 blocks (Bai-Demmel) is
//   delicate. We use Eigen's *complex* Schur form instead: T is upper triangular, so the
//   reordering that moves the n stable eigenvalues to the top consists only of swaps of
//   adjacent 1x1 diagonal entries, each done by one exact 2x2 unitary rotation built from
//   the eigenvector of the 2x2 block. The price, complex arithmetic, is irrelevant for the
//   small n (<= ~20) this library targets. S = Re(U21 U11^-1) is then symmetrized.
// * Newton-Kleinman refinement: with K = R^-1 B^T S and A_k = A - B K, the Newton step for
//   the CARE is the Lyapunov equation A_k^T X + X A_k + Res(S) = 0, S <- S + X. It is solved
//   by a complex Bartels-Stewart method (Schur form of A_k, triangular back-substitution).
//   Steps are accepted only while they reduce the residual. This recovers full accuracy
//   for badly scaled data, where the subspace computation alone can lose digits.
// * Before the Schur step H is balanced by a symplectic diagonal similarity diag(D, D^-1)
//   (powers of two, Parlett-Reinsch style sweeps), i.e. the CARE is solved for D S D with
//   D^-1 A D, D^-1 B, D Q D. This equalizes state units and, through a uniform part of D,
//   the Q-versus-B R^-1 B^T weighting (the classical scalar scaling S = alpha S~). Refinement
//   runs in the balanced coordinates first and then in the caller's.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"

namespace slosh {

/// Tolerances and limits of care() and lqr(). All tolerances are relative (dimensionless).
struct CareOptions {
  /// Q and R must satisfy ||M - M^T||_F <= symmetry_tolerance * ||M||_F; they are then
  /// symmetrized as (M + M^T) / 2 before use.
  double symmetry_tolerance = 1e-12;
  /// Q is accepted as positive semidefinite when its smallest eigenvalue is
  /// >= -psd_tolerance * ||Q||_2.
  double psd_tolerance = 1e-12;
  /// An eigenvalue lambda of A is PBH-tested (stabilizability and detectability) when
  /// Re(lambda) >= -stability_margin * ||A~||_F, i.e. it is not clearly stable
  /// (A~ = D^-1 A D is the balanced A, see the method notes above).
  double stability_margin = 1e-9;
  /// A tested mode is uncontrollable (unobservable) when the PBH smallest singular value
  /// sigma_min([A~ - lambda I, B~]) (resp. sigma_min([A~ - lambda I; Q~^{1/2}])) is
  /// <= pbh_tolerance * ||[A~, B~]||_2 (resp. ||[A~; Q~^{1/2}]||_2), on the balanced data
  /// A~ = D^-1 A D, B~ = D^-1 B R^-1/2 (R^-1/2: inverse Cholesky factor), Q~ = D Q D. The
  /// balancing makes the test independent of state units and of the overall size of Q and R.
  double pbh_tolerance = 1e-12;
  /// Maximum number of Newton-Kleinman refinement steps after the Schur solution (0: none).
  int max_refinement_steps = 10;
};

/// Result of care().
struct CareResult {
  /// Stabilizing solution S (n x n, symmetric positive semidefinite). With x in state units
  /// and the cost J = integral(x^T Q x + u^T R u) dt, x0^T S x0 is the optimal cost-to-go.
  Eigen::MatrixXd S;
  /// ||A^T S + S A - S B R^-1 B^T S + Q||_F, in the units of Q.
  double residual = 0.0;
  /// residual / (||Q||_F + ||A^T S||_F + ||S A||_F + ||S B R^-1 B^T S||_F): the residual
  /// relative to the size of the terms of the equation (dimensionless, ~1e-16 is exact).
  double relative_residual = 0.0;
  /// Number of accepted Newton-Kleinman refinement steps.
  int refinement_steps = 0;
};

/// Result of pbh_test().
struct PbhTest {
  /// Smallest singular value of [A - lambda I, B] (n x (n+m)); zero iff lambda is an
  /// uncontrollable eigenvalue of (A, B). Units of A (1/time) for a consistent system.
  double sigma_min = 0.0;
  /// Unit left singular vector u (n) belonging to sigma_min:
  /// u^H [A - lambda I, B] = sigma_min v^H. For a (nearly) uncontrollable mode it is the
  /// (nearly) left eigenvector of A that B cannot reach: the weakly controlled state combination.
  Eigen::VectorXcd left_vector;
};

/// Popov-Belevitch-Hautus test of one eigenvalue: SVD of [A - lambda I, B].
/// @param A n x n state matrix.
/// @param B n x m input matrix (m >= 0).
/// @param lambda Point to test, normally an eigenvalue of A.
/// @throws std::invalid_argument if A is not square or B has a different number of rows.
/// For observability of (A, C) call pbh_test(A^T, C^T, conj(lambda)).
SLOSH_DECL PbhTest pbh_test(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            std::complex<double> lambda);

/// Solves the Lyapunov equation A^T X + X A + C = 0 for X (n x n) by a complex
/// Bartels-Stewart method (O(n^3)).
/// @param A n x n; the equation is uniquely solvable iff lambda_i + conj(lambda_j) != 0 for
///          all eigenvalues of A (e.g. A Hurwitz).
/// @param C n x n right-hand side; if C is symmetric the returned X is symmetrized.
/// @throws std::invalid_argument on shape mismatch or non-finite entries.
/// @throws slosh::NumericalError if the equation is (numerically) singular.
SLOSH_DECL Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C);

/// Solves the continuous-time algebraic Riccati equation
///   A^T S + S A - S B R^-1 B^T S + Q = 0
/// for its unique stabilizing solution S (A - B R^-1 B^T S Hurwitz), by the ordered complex
/// Schur method on the Hamiltonian followed by Newton-Kleinman refinement.
/// @param A n x n state matrix (n >= 1), finite.
/// @param B n x m input matrix (m >= 1), finite.
/// @param Q n x n state weight, symmetric positive semidefinite, finite.
/// @param R m x m input weight, symmetric positive definite, finite.
/// @param opts Tolerances, see CareOptions.
/// @throws std::invalid_argument naming the input when a shape is wrong, an entry is not finite,
///   Q or R is not symmetric, R is not positive definite, Q is not positive semidefinite,
///   (A, B) is not stabilizable or (A, Q^{1/2}) is not detectable (the message names the
///   offending eigenvalue and its PBH sigma_min), or an option in opts is negative.
/// @throws slosh::NumericalError if the checks pass but the problem is numerically too close to
///   the boundary (Hamiltonian eigenvalues on the imaginary axis, singular U11, non-finite S).
SLOSH_DECL CareResult care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                           const CareOptions& opts = {});

/// CARE residual matrix A^T S + S A - S B R^-1 B^T S + Q (n x n) for a given S (not validated).
SLOSH_DECL Eigen::MatrixXd care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                         const Eigen::MatrixXd& S);

}  // namespace slosh

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/control/impl/riccati.ipp"
#endif
