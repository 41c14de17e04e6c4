// SPDX-License-Identifier: MIT
// Definitions of control/controllability.hpp (controllability diagnostics): included by the header
// in header-only mode, or compiled once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <unsupported/Eigen/MatrixFunctions>

#include "slosh/control/controllability.hpp"
#include "slosh/control/impl/riccati.ipp"  // detail:: helpers (concat, shape_text, ...)

namespace slosh {
namespace detail {

/// Unit-norm copy of v rotated so that its largest-magnitude entry is real and positive.
inline Eigen::VectorXcd normalize_phase(const Eigen::VectorXcd& v) {
  const double nrm = v.norm();
  if (!(nrm > 0.0)) return v;
  Eigen::Index imax = 0;
  v.cwiseAbs().maxCoeff(&imax);
  const std::complex<double> phase = v(imax) / std::abs(v(imax));
  Eigen::VectorXcd out = v / (phase * nrm);
  out(imax) = std::abs(v(imax)) / nrm;  // exactly real
  return out;
}

inline Eigen::VectorXd checked_scale(const char* name, const Eigen::VectorXd& scale,
                                     Eigen::Index size) {
  if (scale.size() == 0) return Eigen::VectorXd::Ones(size);
  if (scale.size() != size) {
    throw std::invalid_argument(
        concat({"controllability: ", name, " must have ", std::to_string(size), " entries, got ",
                std::to_string(scale.size())}));
  }
  for (Eigen::Index i = 0; i < size; ++i)
    require_positive(indexed(name, static_cast<long>(i)), scale(i));
  return scale;
}

}  // namespace detail

SLOSH_DECL GramianInfo controllability_gramian(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               double horizon) {
  const Eigen::Index n = A.rows();
  if (n == 0 || A.cols() != n || B.rows() != n) {
    throw std::invalid_argument(
        detail::concat({"controllability_gramian: A must be square and non-empty and B must "
                        "have as many rows as A; got A ",
                        detail::shape_text(A), ", B ", detail::shape_text(B)}));
  }
  detail::require_finite_matrix("A", A);
  detail::require_finite_matrix("B", B);
  require_positive("horizon", horizon);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -A * horizon;
  M.topRightCorner(n, n) = (B * B.transpose()) * horizon;
  M.bottomRightCorner(n, n) = A.transpose() * horizon;
  const Eigen::MatrixXd E = M.exp();
  GramianInfo g;
  g.horizon = horizon;
  const Eigen::MatrixXd W = E.bottomRightCorner(n, n).transpose() * E.topRightCorner(n, n);
  g.W = 0.5 * (W + W.transpose());
  if (!g.W.allFinite())
    throw NumericalError("controllability_gramian: W(T) overflowed (A unstable, T too long)");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(g.W, Eigen::EigenvaluesOnly);
  g.min_eigenvalue = es.eigenvalues().minCoeff();
  g.max_eigenvalue = es.eigenvalues().maxCoeff();
  g.condition_number = g.min_eigenvalue > 0.0 ? g.max_eigenvalue / g.min_eigenvalue
                                              : std::numeric_limits<double>::infinity();
  return g;
}

SLOSH_DECL ControllabilityReport controllability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                 const ControllabilityOptions& opts) {
  using Eigen::Index;
  const Index n = A.rows();
  const Index m = B.cols();
  if (n == 0 || A.cols() != n) {
    throw std::invalid_argument(detail::concat(
        {"controllability: A must be square and non-empty, got ", detail::shape_text(A)}));
  }
  if (B.rows() != n || m == 0) {
    throw std::invalid_argument(
        detail::concat({"controllability: B must be ", std::to_string(n),
                        "xm with m >= 1 (n = rows of A), got ", detail::shape_text(B)}));
  }
  detail::require_finite_matrix("A", A);
  detail::require_finite_matrix("B", B);
  require_positive("weak_threshold", opts.weak_threshold);
  require_positive("uncontrollable_threshold", opts.uncontrollable_threshold);
  const Eigen::VectorXd dx = detail::checked_scale("state_scale", opts.state_scale, n);
  const Eigen::VectorXd du = detail::checked_scale("input_scale", opts.input_scale, m);

  ControllabilityReport rep;
  rep.states = n;
  rep.inputs = m;
  rep.weak_threshold = opts.weak_threshold;
  rep.uncontrollable_threshold = opts.uncontrollable_threshold;

  // ---- unscaled Kalman matrix ---------------------------------------------------------------
  Eigen::MatrixXd kalman(n, n * m);
  kalman.leftCols(m) = B;
  for (Index k = 1; k < n; ++k) kalman.middleCols(k * m, m) = A * kalman.middleCols((k - 1) * m, m);
  // SVD via Householder QR of the transpose + square Jacobi SVD (complex, to share the
  // instantiations of pbh_test); same singular values and the same default rank threshold.
  {
    Eigen::MatrixXcd Kt = kalman.transpose().cast<std::complex<double>>();
    const Eigen::HouseholderQR<Eigen::MatrixXcd> qr(Kt);
    const Eigen::MatrixXcd Rk = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd, Eigen::NoQRPreconditioner> ksvd(Rk);
    rep.kalman_rank = ksvd.rank();
    rep.kalman_singular_values = ksvd.singularValues();
  }

  // ---- scaled system and PBH per mode --------------------------------------------------------
  const Eigen::MatrixXd As = dx.cwiseInverse().asDiagonal() * A * dx.asDiagonal();
  const Eigen::MatrixXd Bs = dx.cwiseInverse().asDiagonal() * B * du.asDiagonal();
  Eigen::MatrixXd AB(n, n + m);
  AB << As, Bs;
  rep.scaled_norm = detail::spectral_norm(AB);
  const double norm = rep.scaled_norm > 0.0 ? rep.scaled_norm : 1.0;

  // EigenSolver (real Schur) returns exact conjugate pairs.
  const Eigen::EigenSolver<Eigen::MatrixXd> es(As, false);
  if (es.info() != Eigen::Success)
    throw NumericalError("controllability: eigenvalue computation failed");
  const Eigen::MatrixXd no_input(n, 0);
  rep.modes.reserve(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    ModeControllability mode;
    mode.eigenvalue = es.eigenvalues()(i);
    const PbhTest pbh = pbh_test(As, Bs, mode.eigenvalue);
    mode.pbh_sigma_min = pbh.sigma_min;
    mode.normalized_sigma_min = pbh.sigma_min / norm;
    mode.weak = mode.normalized_sigma_min < opts.weak_threshold;
    mode.uncontrollable = mode.normalized_sigma_min < opts.uncontrollable_threshold;
    mode.left_eigenvector =
        detail::normalize_phase(pbh_test(As, no_input, mode.eigenvalue).left_vector);
    mode.pbh_direction = detail::normalize_phase(pbh.left_vector);
    rep.any_weak = rep.any_weak || mode.weak;
    rep.any_uncontrollable = rep.any_uncontrollable || mode.uncontrollable;
    rep.modes.push_back(std::move(mode));
  }
  // Weakest mode; within a (numerically) tied conjugate pair prefer Im >= 0.
  std::size_t best = 0;
  for (std::size_t i = 1; i < rep.modes.size(); ++i) {
    const ModeControllability& c = rep.modes[i];
    const ModeControllability& b = rep.modes[best];
    const bool tied =
        std::abs(c.normalized_sigma_min - b.normalized_sigma_min) <=
            1e-8 * std::max(c.normalized_sigma_min, b.normalized_sigma_min) &&
        std::abs(c.eigenvalue - std::conj(b.eigenvalue)) <= 1e-8 * (1.0 + std::abs(b.eigenvalue));
    if (tied ? (c.eigenvalue.imag() > b.eigenvalue.imag())
             : (c.normalized_sigma_min < b.normalized_sigma_min)) {
      best = i;
    }
  }
  rep.weakest_mode = best;
  const ModeControllability& weakest = rep.modes[best];
  rep.weakest_eigenvalue = weakest.eigenvalue;
  rep.weakest_normalized_sigma_min = weakest.normalized_sigma_min;
  rep.weakest_left_eigenvector = weakest.left_eigenvector;
  // z = w_s^H x_s = w_s^H D_x^-1 x  =>  w = D_x^-1 w_s in original coordinates.
  rep.weakest_left_eigenvector_unscaled = detail::normalize_phase(
      dx.cwiseInverse().cast<std::complex<double>>().asDiagonal() * weakest.left_eigenvector);

  if (opts.gramian_horizon.has_value())
    rep.gramian = controllability_gramian(As, Bs, *opts.gramian_horizon);
  return rep;
}

SLOSH_DECL std::string to_string(const ControllabilityReport& report) {
  std::ostringstream os;
  os << "Controllability report (n = " << report.states << " states, m = " << report.inputs
     << " inputs)\n";
  os << "  Kalman rank (unscaled, SVD default tolerance): " << report.kalman_rank << " of "
     << report.states << (report.kalman_rank == report.states ? " (full)" : " (deficient)") << "\n";
  os << "  PBH per mode, sigma_min([A - lambda I, B]) / ||[A, B]||_2 on the scaled system (weak < "
     << report.weak_threshold << ", uncontrollable < " << report.uncontrollable_threshold << "):\n";
  for (std::size_t i = 0; i < report.modes.size(); ++i) {
    const ModeControllability& mode = report.modes[i];
    os << "    mode " << i << ": lambda = " << detail::format_complex(mode.eigenvalue)
       << "  normalized sigma_min = " << mode.normalized_sigma_min
       << (mode.uncontrollable ? "  UNCONTROLLABLE" : (mode.weak ? "  WEAK" : "")) << "\n";
  }
  const ModeControllability& weakest = report.modes[report.weakest_mode];
  os << "  Weakest mode: lambda = " << detail::format_complex(report.weakest_eigenvalue)
     << " (normalized sigma_min = " << report.weakest_normalized_sigma_min << ", "
     << (weakest.uncontrollable ? "uncontrollable"
                                : (weakest.weak ? "weak" : "adequately controllable"))
     << ")\n";
  os << "    left eigenvector (scaled states, entries >= 1e-3):";
  for (Eigen::Index k = 0; k < report.weakest_left_eigenvector.size(); ++k) {
    const std::complex<double> w = report.weakest_left_eigenvector(k);
    if (std::abs(w) >= 1e-3) os << "  x[" << k << "]: " << detail::format_complex(w);
  }
  os << "\n";
  if (report.any_uncontrollable) {
    os << "  Verdict: NOT controllable (some mode is uncontrollable)\n";
  } else if (report.any_weak) {
    os << "  Verdict: controllable, but weakly: some mode is close to uncontrollable\n";
  } else {
    os << "  Verdict: controllable\n";
  }
  if (report.gramian.has_value()) {
    const GramianInfo& g = *report.gramian;
    os << "  Gramian W(T), T = " << g.horizon << ": min eigenvalue = " << g.min_eigenvalue
       << ", max eigenvalue = " << g.max_eigenvalue << ", condition number = " << g.condition_number
       << "\n";
  }
  return os.str();
}

}  // namespace slosh
