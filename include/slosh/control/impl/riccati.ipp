// SPDX-License-Identifier: MIT
// Definitions of control/riccati.hpp (CARE, Lyapunov equation, PBH): included by the header in
// header-only mode, or compiled once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include "slosh/control/riccati.hpp"

namespace slosh {
namespace detail {

/// Short "%g"-style text of a real number (6 significant digits).
inline std::string format_short(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

/// "re+imi" / "re-imi" text of a complex number (6 significant digits each).
inline std::string format_complex(std::complex<double> z) {
  std::ostringstream os;
  os << z.real() << (z.imag() < 0.0 ? '-' : '+') << std::abs(z.imag()) << 'i';
  return os.str();
}

/// Concatenation by append (avoids `"literal" + std::string&&`, which trips GCC 12's false
/// -Wrestrict positive at -O3 under -Werror).
inline std::string concat(std::initializer_list<std::string_view> parts) {
  std::size_t size = 0;
  for (std::string_view p : parts) size += p.size();
  std::string out;
  out.reserve(size);
  for (std::string_view p : parts) out.append(p.data(), p.size());
  return out;
}

inline std::string shape_text(const Eigen::MatrixXd& M) {
  return concat({std::to_string(M.rows()), "x", std::to_string(M.cols())});
}

/// Throws std::invalid_argument if M has a NaN or infinite entry, naming the entry (0-based).
inline void require_finite_matrix(std::string_view name, const Eigen::MatrixXd& M) {
  for (Eigen::Index j = 0; j < M.cols(); ++j) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      if (!std::isfinite(M(i, j))) {
        throw_invalid(concat({name, "(", std::to_string(i), ",", std::to_string(j), ")"}), M(i, j),
                      "must be finite");
      }
    }
  }
}

/// Throws unless M is symmetric to the relative tolerance; returns (M + M^T) / 2.
inline Eigen::MatrixXd require_symmetric(std::string_view name, const Eigen::MatrixXd& M,
                                         double tol) {
  const double asym = (M - M.transpose()).norm();
  const double scale = M.norm();
  if (asym > tol * scale) {
    throw std::invalid_argument(
        concat({name, " is not symmetric: ||", name, " - ", name, "^T||_F = ", format_short(asym),
                " > ", format_short(tol), " * ||", name, "||_F = ", format_short(tol * scale)}));
  }
  return 0.5 * (M + M.transpose());
}

/// Spectral norm ||M||_2 via the largest eigenvalue of M M^T (only the largest is needed).
inline double spectral_norm(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  const Eigen::MatrixXd G = M * M.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

/// Eigenvalues of a real square matrix from its complex Schur form (shares the ComplexSchur
/// instantiation with the rest of this header instead of adding EigenSolver's).
inline Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M) {
  Eigen::ComplexSchur<Eigen::MatrixXd> schur(M, false);
  if (schur.info() != Eigen::Success)
    throw NumericalError("eigenvalue computation (complex Schur) did not converge");
  return schur.matrixT().diagonal();
}

/// Swaps the adjacent diagonal entries k, k+1 of the upper triangular T by the unitary
/// similarity T <- Z^H T Z (rows/columns k, k+1) and accumulates U <- U Z.
/// Z's first column is the unit eigenvector of [[a, b], [0, c]] for eigenvalue c.
inline void swap_schur_entries(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, Eigen::Index k) {
  using C = std::complex<double>;
  const Eigen::Index N = T.rows();
  const C a = T(k, k);
  const C b = T(k, k + 1);
  const C c = T(k + 1, k + 1);
  C x1 = b;
  C x2 = c - a;
  const double r = std::hypot(std::abs(x1), std::abs(x2));
  if (r == 0.0) return;  // equal eigenvalues, already "in order"
  x1 /= r;
  x2 /= r;
  // Z = [[x1, -conj(x2)], [x2, conj(x1)]], Z^H = [[conj(x1), conj(x2)], [-x2, x1]].
  for (Eigen::Index j = k; j < N; ++j) {
    const C tk = T(k, j);
    const C tk1 = T(k + 1, j);
    T(k, j) = std::conj(x1) * tk + std::conj(x2) * tk1;
    T(k + 1, j) = -x2 * tk + x1 * tk1;
  }
  for (Eigen::Index i = 0; i <= k + 1; ++i) {
    const C ti = T(i, k);
    const C ti1 = T(i, k + 1);
    T(i, k) = ti * x1 + ti1 * x2;
    T(i, k + 1) = -ti * std::conj(x2) + ti1 * std::conj(x1);
  }
  for (Eigen::Index i = 0; i < N; ++i) {
    const C ui = U(i, k);
    const C ui1 = U(i, k + 1);
    U(i, k) = ui * x1 + ui1 * x2;
    U(i, k + 1) = -ui * std::conj(x2) + ui1 * std::conj(x1);
  }
  T(k, k) = c;
  T(k + 1, k + 1) = a;
  T(k + 1, k) = C(0.0, 0.0);
}

/// Complex Bartels-Stewart for A^T X + X A + C = 0. Returns false (X untouched) if the
/// equation is singular, or, when require_hurwitz, if A is not Hurwitz.
inline bool lyapunov_impl(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, bool require_hurwitz,
                          Eigen::MatrixXd& X) {
  using Cx = std::complex<double>;
  const Eigen::Index n = A.rows();
  Eigen::ComplexSchur<Eigen::MatrixXd> schur(A, true);
  if (schur.info() != Eigen::Success) return false;
  const Eigen::MatrixXcd T = schur.matrixT().triangularView<Eigen::Upper>();
  const Eigen::MatrixXcd& U = schur.matrixU();
  if (require_hurwitz && (T.diagonal().real().array() >= 0.0).any()) return false;
  // A = U T U^H and A^T = A^H = U T^H U^H, so with Y = U^H X U: T^H Y + Y T = F := -U^H C U.
  const Eigen::MatrixXcd F = -(U.adjoint() * C * U);
  Eigen::MatrixXcd Y(n, n);
  const double tnorm = std::max(T.norm(), std::numeric_limits<double>::min());
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      Cx s = F(i, j);
      for (Eigen::Index k = 0; k < i; ++k) s -= std::conj(T(k, i)) * Y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= Y(i, k) * T(k, j);
      const Cx denom = std::conj(T(i, i)) + T(j, j);
      if (std::abs(denom) <= 8.0 * std::numeric_limits<double>::epsilon() * tnorm) return false;
      Y(i, j) = s / denom;
    }
  }
  X = (U * Y * U.adjoint()).real();
  return true;
}

/// CARE residual A^T S + S A + Q - (W S)^T (W S) for G = W^T W (W = L^-1 B^T, R = L L^T, m x n).
/// If scale is given, stores ||Q||_F + ||A^T S||_F + ||S A||_F + ||S G S||_F there.
inline Eigen::MatrixXd care_residual_w(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W,
                                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& S,
                                       double* scale) {
  const Eigen::MatrixXd WS = W * S;
  const Eigen::MatrixXd AtS = A.transpose() * S;
  const Eigen::MatrixXd SA = AtS.transpose();  // S symmetric
  const Eigen::MatrixXd SGS = WS.transpose() * WS;
  if (scale != nullptr) *scale = Q.norm() + AtS.norm() + SA.norm() + SGS.norm();
  return AtS + SA + Q - SGS;
}

/// Newton-Kleinman refinement in defect-correction form of S for the CARE with G = W^T W:
/// A_k = A - G S, solve A_k^T X + X A_k + Res(S) = 0, S <- S + X. A step is kept only if it
/// lowers ||Res||_F; iteration stops after a step that does not at least halve it.
/// Returns the number of accepted steps.
inline int newton_refine(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W,
                         const Eigen::MatrixXd& Q, Eigen::MatrixXd& S, int max_steps) {
  double scale = 0.0;
  Eigen::MatrixXd res = care_residual_w(A, W, Q, S, &scale);
  double rnorm = res.norm();
  int accepted = 0;
  for (int step = 0; step < max_steps; ++step) {
    if (!(rnorm > 4.0 * std::numeric_limits<double>::epsilon() * scale)) break;
    const Eigen::MatrixXd Ak = A - W.transpose() * (W * S);
    Eigen::MatrixXd X;
    if (!lyapunov_impl(Ak, res, true, X)) break;
    Eigen::MatrixXd Snew = S + 0.5 * (X + X.transpose());
    if (!Snew.allFinite()) break;
    double scale_new = 0.0;
    Eigen::MatrixXd res_new = care_residual_w(A, W, Q, Snew, &scale_new);
    const double rnorm_new = res_new.norm();
    if (!(rnorm_new < rnorm)) break;
    const bool slow = rnorm_new > 0.5 * rnorm;
    S = std::move(Snew);
    res = std::move(res_new);
    rnorm = rnorm_new;
    scale = scale_new;
    ++accepted;
    if (slow) break;
  }
  return accepted;
}

/// Symplectic diagonal balancing of the Hamiltonian [A, -G; -Q, -A^T] by T = diag(D, D^-1),
/// D = diag(2^e): a Parlett-Reinsch style sweep that, per state i, picks the power of two
/// minimizing the 1-norms of row i plus column i of D^-1 A D, D^-1 G D^-1 and D Q D (which also
/// balances row/column n+i). It equalizes state scaling and the overall Q-versus-G weighting
/// (a uniform D is the scalar scaling S = alpha S~). Returns D's diagonal (exact powers of two).
inline Eigen::VectorXd hamiltonian_balance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                           const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd a = A.cwiseAbs();
  a.diagonal().setZero();
  Eigen::MatrixXd g = G.cwiseAbs();
  Eigen::MatrixXd q = Q.cwiseAbs();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  Eigen::VectorXi e = Eigen::VectorXi::Zero(n);  // d = 2^e, |e| <= 256 keeps everything finite
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double qd = q(i, i);
      const double gd = g(i, i);
      const double c0 = a.col(i).sum() + q.col(i).sum() - qd;  // column i of H without Q_ii
      const double r0 = a.row(i).sum() + g.row(i).sum() - gd;  // row i of H without G_ii
      const auto cost = [&](double f) { return f * c0 + f * f * qd + r0 / f + gd / (f * f); };
      const double c = c0 + qd;
      const double r = r0 + gd;
      if (!(c > 0.0) || !(r > 0.0)) continue;
      const int k0 = static_cast<int>(std::lround(std::clamp(0.5 * std::log2(r / c), -64.0, 64.0)));
      int best_k = 0;
      double best_cost = cost(1.0);
      for (int k = k0 - 1; k <= k0 + 1; ++k) {
        if (k == 0 || std::abs(e(i) + k) > 256) continue;
        const double v = cost(std::ldexp(1.0, k));
        if (v < best_cost) {
          best_cost = v;
          best_k = k;
        }
      }
      if (best_k == 0 || !(best_cost < 0.95 * cost(1.0))) continue;
      const double f = std::ldexp(1.0, best_k);
      e(i) += best_k;
      // d_i <- d_i f: A col i * f, row i / f; G row/col i / f; Q row/col i * f.
      a.col(i) *= f;
      a.row(i) /= f;
      g.row(i) /= f;
      g.col(i) /= f;
      q.row(i) *= f;
      q.col(i) *= f;
      d(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return d;
}

inline PbhTest pbh_impl(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        std::complex<double> lambda, bool want_vector);

/// Throws std::invalid_argument if some mode of A with Re >= -margin is PBH-degenerate for (A, M).
/// kind selects the wording: true = controllability of (A, B), false = observability of (A, C),
/// in which case At = A^T and M = C^T are passed.
inline void require_pbh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& M,
                        const Eigen::VectorXcd& eigs, double margin, double tol,
                        bool controllability_kind) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd AM(n, n + M.cols());
  AM << A, M;
  const double norm = spectral_norm(AM);
  for (Eigen::Index i = 0; i < eigs.size(); ++i) {
    const std::complex<double> lambda = controllability_kind ? eigs(i) : std::conj(eigs(i));
    if (eigs(i).real() < -margin) continue;
    const double smin = pbh_impl(A, M, lambda, false).sigma_min;
    if (smin <= tol * norm) {
      const std::string mode = format_complex(eigs(i));
      const std::string info =
          concat({"(PBH sigma_min = ", format_short(smin), " = ",
                  format_short(norm > 0.0 ? smin / norm : 0.0),
                  controllability_kind ? " * ||[A, B]||_2, on the balanced, R-weighted pair)"
                                       : " * ||[A; Q^{1/2}]||_2, on the balanced pair)"});
      if (controllability_kind) {
        throw std::invalid_argument(concat(
            {"(A, B) is not stabilizable: mode lambda = ", mode, " is uncontrollable ", info}));
      }
      throw std::invalid_argument(concat({"(A, Q^{1/2}) is not detectable: mode lambda = ", mode,
                                          " is unobservable through Q ", info}));
    }
  }
}

}  // namespace detail

namespace detail {

/// PBH core; the singular vector is computed only if want_vector (about half the cost otherwise).
inline PbhTest pbh_impl(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        std::complex<double> lambda, bool want_vector) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n) {
    throw std::invalid_argument(
        concat({"pbh_test: A must be square and B must have as many rows as A; got A ",
                shape_text(A), ", B ", shape_text(B)}));
  }
  PbhTest out;
  if (n == 0) return out;
  // sigma([A - lambda I, B]) = sigma(M^H) = sigma(R) with M^H = Q1 R (Householder QR, R n x n).
  // With R = U S V^H, M = V S (Q1 U)^H, so M's left singular vectors are the columns of V.
  Eigen::MatrixXcd Mh(n + B.cols(), n);
  Mh.topRows(n) = A.transpose().cast<std::complex<double>>();
  Mh.topRows(n).diagonal().array() -= std::conj(lambda);
  Mh.bottomRows(B.cols()) = B.transpose().cast<std::complex<double>>();
  const Eigen::HouseholderQR<Eigen::MatrixXcd> qr(Mh);
  const Eigen::MatrixXcd Rt = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXcd, Eigen::NoQRPreconditioner> svd(
      Rt, want_vector ? static_cast<unsigned>(Eigen::ComputeFullV) : 0u);
  out.sigma_min = svd.singularValues()(n - 1);
  if (want_vector) out.left_vector = svd.matrixV().col(n - 1);
  return out;
}

}  // namespace detail

SLOSH_DECL PbhTest pbh_test(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            std::complex<double> lambda) {
  return detail::pbh_impl(A, B, lambda, true);
}

SLOSH_DECL Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || C.rows() != n || C.cols() != n) {
    throw std::invalid_argument(
        detail::concat({"solve_lyapunov: A and C must be square of equal size; got A ",
                        detail::shape_text(A), ", C ", detail::shape_text(C)}));
  }
  detail::require_finite_matrix("A", A);
  detail::require_finite_matrix("C", C);
  Eigen::MatrixXd X(n, n);
  if (n == 0) return X;
  if (!detail::lyapunov_impl(A, C, false, X)) {
    throw NumericalError(
        "solve_lyapunov: A^T X + X A + C = 0 is singular: A has eigenvalues with "
        "lambda_i + conj(lambda_j) = 0 (numerically)");
  }
  if ((C - C.transpose()).norm() <= 1e-14 * C.norm()) X = 0.5 * (X + X.transpose()).eval();
  return X;
}

SLOSH_DECL Eigen::MatrixXd care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                         const Eigen::MatrixXd& S) {
  const Eigen::MatrixXd RBt = R.ldlt().solve(B.transpose() * S);  // R^-1 B^T S
  return A.transpose() * S + S * A - S * B * RBt + Q;
}

SLOSH_DECL CareResult care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                           const CareOptions& opts) {
  using Eigen::Index;
  using Eigen::MatrixXd;
  const Index n = A.rows();
  const Index m = B.cols();
  // ---- shapes -------------------------------------------------------------------------------
  if (n == 0 || A.cols() != n) {
    throw std::invalid_argument(
        detail::concat({"care: A must be square and non-empty, got ", detail::shape_text(A)}));
  }
  if (B.rows() != n || m == 0) {
    throw std::invalid_argument(
        detail::concat({"care: B must be ", std::to_string(n),
                        "xm with m >= 1 (n = rows of A), got ", detail::shape_text(B)}));
  }
  if (Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument(
        detail::concat({"care: Q must be ", std::to_string(n), "x", std::to_string(n),
                        " (n = rows of A), got ", detail::shape_text(Q)}));
  }
  if (R.rows() != m || R.cols() != m) {
    throw std::invalid_argument(
        detail::concat({"care: R must be ", std::to_string(m), "x", std::to_string(m),
                        " (m = columns of B), got ", detail::shape_text(R)}));
  }
  require_non_negative("CareOptions::symmetry_tolerance", opts.symmetry_tolerance);
  require_non_negative("CareOptions::psd_tolerance", opts.psd_tolerance);
  require_non_negative("CareOptions::stability_margin", opts.stability_margin);
  require_non_negative("CareOptions::pbh_tolerance", opts.pbh_tolerance);
  require_non_negative("CareOptions::max_refinement_steps", opts.max_refinement_steps);
  // ---- values -------------------------------------------------------------------------------
  detail::require_finite_matrix("A", A);
  detail::require_finite_matrix("B", B);
  detail::require_finite_matrix("Q", Q);
  detail::require_finite_matrix("R", R);
  const MatrixXd Qs = detail::require_symmetric("Q", Q, opts.symmetry_tolerance);
  const MatrixXd Rs = detail::require_symmetric("R", R, opts.symmetry_tolerance);

  const Eigen::LLT<MatrixXd> Rllt(Rs);
  if (Rllt.info() != Eigen::Success) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(Rs, Eigen::EigenvaluesOnly);
    throw std::invalid_argument(
        detail::concat({"R is not positive definite: Cholesky factorization failed (smallest "
                        "eigenvalue = ",
                        detail::format_short(es.eigenvalues().minCoeff()), ")"}));
  }

  Eigen::SelfAdjointEigenSolver<MatrixXd> qes(Qs, Eigen::EigenvaluesOnly);
  const double qnorm = qes.eigenvalues().cwiseAbs().maxCoeff();
  const double qmin = qes.eigenvalues().minCoeff();
  if (qmin < -opts.psd_tolerance * qnorm) {
    throw std::invalid_argument(detail::concat(
        {"Q is not positive semidefinite: smallest eigenvalue = ", detail::format_short(qmin),
         " < -", detail::format_short(opts.psd_tolerance),
         " * ||Q||_2 = ", detail::format_short(-opts.psd_tolerance * qnorm)}));
  }

  // ---- symplectic balancing: solve for S~ = D S D with A~ = D^-1 A D, W~ = W D^-1, Q~ = D Q D
  const MatrixXd W = Rllt.matrixL().solve(B.transpose());  // L^-1 B^T (m x n), G = W^T W
  const Eigen::VectorXd d = detail::hamiltonian_balance(A, W.transpose() * W, Qs);
  const Eigen::VectorXd dinv = d.cwiseInverse();
  const MatrixXd Ab = dinv.asDiagonal() * A * d.asDiagonal();
  const MatrixXd Wb = W * dinv.asDiagonal();
  const MatrixXd Qb = d.asDiagonal() * Qs * d.asDiagonal();
  const MatrixXd Gb = Wb.transpose() * Wb;

  // ---- stabilizability and detectability (PBH on the not-clearly-stable modes) --------------
  // Tested on the balanced pairs (A~, B~ = W~^T) and (A~, Q~^{1/2}), which are similar to (A, B
  // R^-1/2) and (A, Q^{1/2}) up to diagonal scaling; that makes the relative PBH tolerance
  // scale-independent.
  Eigen::SelfAdjointEigenSolver<MatrixXd> qbes(0.5 * (Qb + Qb.transpose()));
  const MatrixXd Chalf = qbes.eigenvectors() *
                         qbes.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                         qbes.eigenvectors().transpose();
  const Eigen::VectorXcd eigs = detail::eigenvalues(Ab);
  const double margin = opts.stability_margin * Ab.norm();
  detail::require_pbh(Ab, Wb.transpose(), eigs, margin, opts.pbh_tolerance, true);
  detail::require_pbh(Ab.transpose(), Chalf, eigs, margin, opts.pbh_tolerance, false);

  // ---- Hamiltonian and its ordered complex Schur form ---------------------------------------
  MatrixXd H(2 * n, 2 * n);
  H << Ab, -Gb, -Qb, -Ab.transpose();
  Eigen::ComplexSchur<MatrixXd> schur(H, true);
  if (schur.info() != Eigen::Success) {
    throw NumericalError("care: complex Schur decomposition of the Hamiltonian did not converge");
  }
  Eigen::MatrixXcd T = schur.matrixT().triangularView<Eigen::Upper>();
  Eigen::MatrixXcd U = schur.matrixU();
  Index stable = 0;
  for (Index i = 0; i < 2 * n; ++i) {
    if (T(i, i).real() < 0.0) {
      for (Index k = i; k > stable; --k) detail::swap_schur_entries(T, U, k - 1);
      ++stable;
    }
  }
  if (stable != n) {
    throw NumericalError(
        detail::concat({"care: the Hamiltonian has ", std::to_string(stable),
                        " eigenvalues with Re < 0 instead of n = ", std::to_string(n),
                        "; it has eigenvalues on or near the imaginary axis ((A, B) nearly "
                        "unstabilizable or (A, Q^{1/2}) nearly undetectable)"}));
  }
  // S~ U11 = U21  <=>  U11^T S~^T = U21^T.
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(U.topLeftCorner(n, n).transpose());
  if (!(lu.rcond() > 10.0 * std::numeric_limits<double>::epsilon())) {
    throw NumericalError(
        detail::concat({"care: the stable invariant subspace of the Hamiltonian is not a graph "
                        "(U11 singular, rcond = ",
                        detail::format_short(lu.rcond()), ")"}));
  }
  MatrixXd Sb = lu.solve(U.bottomLeftCorner(n, n).transpose()).transpose().real();
  Sb = 0.5 * (Sb + Sb.transpose()).eval();
  if (!Sb.allFinite()) throw NumericalError("care: non-finite solution S");

  // ---- Newton-Kleinman refinement (defect correction), balanced then original coordinates ---
  CareResult out;
  out.refinement_steps = detail::newton_refine(Ab, Wb, Qb, Sb, opts.max_refinement_steps);
  MatrixXd S = dinv.asDiagonal() * Sb * dinv.asDiagonal();
  if (out.refinement_steps < opts.max_refinement_steps) {
    out.refinement_steps +=
        detail::newton_refine(A, W, Qs, S, opts.max_refinement_steps - out.refinement_steps);
  }
  if (!S.allFinite()) throw NumericalError("care: non-finite solution S");
  double scale = 0.0;
  out.residual = detail::care_residual_w(A, W, Qs, S, &scale).norm();
  out.relative_residual = scale > 0.0 ? out.residual / scale : out.residual;
  out.S = std::move(S);
  return out;
}

}  // namespace slosh
