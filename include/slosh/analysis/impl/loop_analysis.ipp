// SPDX-License-Identifier: MIT
// Definitions of analysis/loop_analysis.hpp: included by the header in header-only mode, or
// compiled once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "slosh/analysis/loop_analysis.hpp"

namespace slosh {

namespace detail {

/// Balances the realization (A, B, C) in place (Parlett and Reinsch, Numer. Math. 13, 1969;
/// EISPACK balanc without permutations, with B's rows and C's columns counted as MATLAB's
/// ssbal does): a diagonal similarity D^-1 A D, D^-1 B, C D with powers of 2 (exact in floating
/// point) that makes each state's row of [A B] and column of [A; C] of comparable norm.
/// Balancing A alone can scale a weakly coupled state by 2^40 and leave B tiny and C huge
/// there, so that the orthogonal Hessenberg transformation of C D loses the digits of the
/// transfer function (0.5 % of |L| on a spatial LQR loop, test
/// SpatialLinear.FrequencyResponseOfABadlyScaledLoop). Returns the diagonal of D.
inline Eigen::VectorXd balance(Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (bool done = false; !done;) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i)) + C.col(i).cwiseAbs().sum();
      double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i)) + B.row(i).cwiseAbs().sum();
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      for (double g = r / 2.0; c < g;) f *= 2.0, c *= 4.0;
      for (double g = r * 2.0; c >= g;) f /= 2.0, c /= 4.0;
      if ((c + r) / f < 0.95 * s) {
        done = false;
        d(i) *= f;
        A.row(i) /= f;
        B.row(i) /= f;
        A.col(i) *= f;
        C.col(i) *= f;
      }
    }
  }
  return d;
}

/// C (j omega I - A)^-1 B + D for any omega, from one balancing and one Hessenberg reduction
/// of A (as MATLAB's and SLICOT's frequency responses do: without the balancing, a badly
/// scaled A loses digits in the reduction).
class HessenbergResponse {
 public:
  explicit HessenbergResponse(const StateSpace& ss) : D_(ss.D.cast<std::complex<double>>()) {
    const Eigen::Index n = ss.A.rows();
    if (n > 0) {
      Eigen::MatrixXd A = ss.A, Bb = ss.B, Cb = ss.C;
      balance(A, Bb, Cb);  // A <- D^-1 A D, B <- D^-1 B, C <- C D
      const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(A);
      H_ = hd.matrixH();
      const Eigen::MatrixXd Q = hd.matrixQ();
      Bq_ = (Q.transpose() * Bb).cast<std::complex<double>>();
      Cq_ = (Cb * Q).cast<std::complex<double>>();
      scale_ = std::max(1.0, H_.cwiseAbs().colwise().sum().maxCoeff());
      Ab_ = A;
      Bb_ = Bb;
      Cb_ = Cb;
    }
  }

  /// The balanced realization (D^-1 A D, D^-1 B, C D): the same transfer function, better
  /// scaled for the eigenvalue problems of the crossover search.
  const Eigen::MatrixXd& balanced_A() const { return Ab_; }
  const Eigen::MatrixXd& balanced_B() const { return Bb_; }
  const Eigen::MatrixXd& balanced_C() const { return Cb_; }

  /// G(j omega); throws std::invalid_argument at a pole on the imaginary axis.
  Eigen::MatrixXcd at(double omega) const {
    const Eigen::Index n = H_.rows();
    if (n == 0) return D_;
    using C = std::complex<double>;
    Eigen::MatrixXcd M = -H_.cast<C>();
    M.diagonal().array() += C(0.0, omega);
    Eigen::MatrixXcd Y = Bq_;
    // A pivot is zero when it is at rounding level of its own row (a relative test: at
    // omega = 2e-5 rad/s a pole at 0 leaves a pivot of about omega, small against ||A|| but
    // exact to its digits, and the solution is large and accurate).
    const double eps = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
    auto negligible = [&](Eigen::Index k) {
      return std::abs(M(k, k)) <= eps * M.row(k).tail(n - k).cwiseAbs().maxCoeff();
    };
    auto singular = [&] {
      std::ostringstream os;
      os.precision(17);
      os << "frequency_response: j omega I - A is singular at omega = " << omega
         << " rad/s (a pole on the imaginary axis)";
      throw std::invalid_argument(os.str());
    };
    for (Eigen::Index k = 0; k + 1 < n; ++k) {  // Gaussian elimination, Hessenberg pattern
      if (std::abs(M(k + 1, k)) > std::abs(M(k, k))) {
        M.row(k).tail(n - k).swap(M.row(k + 1).tail(n - k));
        Y.row(k).swap(Y.row(k + 1));
      }
      if (negligible(k)) singular();
      const C l = M(k + 1, k) / M(k, k);
      if (l != C(0.0)) {
        M.row(k + 1).tail(n - k) -= l * M.row(k).tail(n - k);
        Y.row(k + 1) -= l * Y.row(k);
      }
    }
    // The last pivot has no row left to compare with: it is tested against the matrix's scale.
    if (std::abs(M(n - 1, n - 1)) <= eps * scale_) singular();
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      if (i + 1 < n) Y.row(i) -= M.row(i).tail(n - i - 1) * Y.bottomRows(n - i - 1);
      Y.row(i) /= M(i, i);
    }
    return Cq_ * Y + D_;
  }

 private:
  Eigen::MatrixXd H_, Ab_, Bb_, Cb_;
  Eigen::MatrixXcd Bq_, Cq_, D_;
  double scale_ = 1.0;
};

inline void check_grid(std::span<const double> omega) {
  if (omega.empty())
    throw std::invalid_argument("frequency grid: empty (give at least one frequency)");
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const std::string f = "omega[" + std::to_string(k) + "]";
    require_finite(f, omega[k]);
    if (omega[k] < 0.0) throw_invalid(f, omega[k], "must be >= 0 rad/s");
    if (k > 0 && !(omega[k] > omega[k - 1]))
      throw_invalid(f, omega[k], "must be > omega[" + std::to_string(k - 1) + "] (increasing)");
  }
}

inline bool unstable(std::complex<double> l) { return l.real() > 1e-9 * (1.0 + std::abs(l)); }

/// The eigenvalues of A with the ones its sparsity isolates taken exactly, as LAPACK's
/// balancing permutation does (dgebal, job 'P'): while some remaining column (or row) has no
/// nonzero off the diagonal among the remaining indices, its diagonal entry is an eigenvalue
/// and the index leaves; the rest goes to the QR algorithm. A state that feeds nothing (a PID's
/// integral with its channel open, an axial speed) then gives its exact eigenvalue instead of a
/// member of a Jordan block that rounding splits by eps^(1/k) (a triple pole at the origin
/// would come out with a real part of 1e-5 and count as unstable).
inline Eigen::VectorXcd isolated_eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  std::vector<bool> active(static_cast<std::size_t>(n), true);
  std::vector<std::complex<double>> out;
  bool changed = true;
  while (changed) {
    changed = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!active[static_cast<std::size_t>(j)]) continue;
      bool col_free = true, row_free = true;
      for (Eigen::Index i = 0; i < n && (col_free || row_free); ++i) {
        if (i == j || !active[static_cast<std::size_t>(i)]) continue;
        if (A(i, j) != 0.0) col_free = false;
        if (A(j, i) != 0.0) row_free = false;
      }
      if (col_free || row_free) {
        out.emplace_back(A(j, j), 0.0);
        active[static_cast<std::size_t>(j)] = false;
        changed = true;
      }
    }
  }
  std::vector<Eigen::Index> rest;
  for (Eigen::Index i = 0; i < n; ++i)
    if (active[static_cast<std::size_t>(i)]) rest.push_back(i);
  const Eigen::Index m = static_cast<Eigen::Index>(rest.size());
  Eigen::VectorXcd e(n);
  for (std::size_t k = 0; k < out.size(); ++k) e(static_cast<Eigen::Index>(k)) = out[k];
  if (m > 0) {
    Eigen::MatrixXd B(m, m);
    for (Eigen::Index r = 0; r < m; ++r)
      for (Eigen::Index c = 0; c < m; ++c)
        B(r, c) = A(rest[static_cast<std::size_t>(r)], rest[static_cast<std::size_t>(c)]);
    e.tail(m) = B.eigenvalues();
  }
  return e;
}

/// Whether eigenvalue i of a matrix of 1-norm `norm` (all its eigenvalues in `e`) lies in the
/// open right half-plane beyond rounding: Re > 1e-9 (1 + |l|), except one of a real pair +-a
/// with a < 100 sqrt(eps (1 + norm)) and a sum at rounding level, which is how rounding splits
/// a double pole at the origin (a rigid axis left open: theta'' = 0): the pair is marginal.
inline bool unstable_beyond_rounding(const Eigen::VectorXcd& e, Eigen::Index i, double norm) {
  if (!unstable(e(i))) return false;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double r0 = 100.0 * std::sqrt(eps * (1.0 + norm));
  if (std::abs(e(i)) >= r0) return true;
  for (Eigen::Index j = 0; j < e.size(); ++j)
    if (j != i && std::abs(e(j)) < r0 && std::abs(e(i) + e(j)) < 1e3 * eps * (1.0 + norm))
      return false;
  return true;
}

inline std::string complex_text(std::complex<double> l) {
  std::ostringstream os;
  os.precision(6);
  os << l.real() << (l.imag() < 0 ? " - " : " + ") << std::abs(l.imag()) << "i";
  return os.str();
}

/// Phase of z as the branch closest to `near` [rad].
inline double phase_near(std::complex<double> z, double near) {
  const double two_pi = 2.0 * std::numbers::pi;
  double p = std::arg(z);
  p += two_pi * std::round((near - p) / two_pi);
  return p;
}

/// Bisection on [a, b] (log-spaced midpoints) for a sign change of f, 60 halvings.
template <class F>
double bisect_log(F&& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 60 && b / a > 1.0 + 1e-15; ++it) {
    const double m = std::sqrt(a * b);
    const double fm = f(m);
    if ((fa <= 0.0) == (fm <= 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

/// The frequencies w > 0 where a SISO transfer function (A, b, c, d) has zeros on the
/// imaginary axis, i.e. the finite generalized eigenvalues z = j w of the pencil
/// ([A b; c d], [I 0; 0 0]) with |Re z| <= 1e-6 |z| (rounding moves them off the axis).
/// Candidates only: a decoupling zero (a mode of A that is uncontrollable or unobservable) is
/// listed too, so every candidate is checked on L itself.
inline std::vector<double> imaginary_axis_zeros(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::RowVectorXd& c, double d) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n + 1, n + 1), E = Eigen::MatrixXd::Zero(n + 1, n + 1);
  P.topLeftCorner(n, n) = A;
  P.topRightCorner(n, 1) = b;
  P.bottomLeftCorner(1, n) = c;
  P(n, n) = d;
  E.topLeftCorner(n, n).setIdentity();
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges;
  ges.compute(P, E, false);
  std::vector<double> out;
  if (ges.info() != Eigen::Success) return out;  // the grid search still runs
  const double big = 1e10 * (1.0 + P.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < ges.alphas().size(); ++i) {
    const double beta = ges.betas()(i);
    if (beta == 0.0) continue;  // infinite
    const std::complex<double> z = ges.alphas()(i) / beta;
    const double w = std::abs(z.imag());
    if (!(w > 0.0) || std::abs(z) > big) continue;
    if (std::abs(z.real()) <= 1e-6 * std::abs(z)) out.push_back(w);
  }
  return out;
}

/// Candidate gain crossovers (|L(j w)| = 1) on the whole axis w > 0: the imaginary-axis zeros of
/// L(s) L(-s) - 1, which equals |L(j w)|^2 - 1 at s = j w (L real-rational). L(-s) is realized
/// by (-A, B, -C, D); the product by the series connection of the two.
inline std::vector<double> gain_crossover_candidates(const HessenbergResponse& g, double d) {
  const Eigen::MatrixXd& A = g.balanced_A();
  const Eigen::Index n = A.rows();
  if (n == 0) return {};
  const Eigen::VectorXd B = g.balanced_B().col(0);
  const Eigen::RowVectorXd C = g.balanced_C().row(0);
  Eigen::MatrixXd Ap = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Ap.topLeftCorner(n, n) = A;        // x1' = A x1 + B y2
  Ap.topRightCorner(n, n) = -B * C;  // y2 = -C x2 + D u
  Ap.bottomRightCorner(n, n) = -A;   // x2' = -A x2 + B u
  Eigen::VectorXd bp(2 * n);
  bp << B * d, B;
  Eigen::RowVectorXd cp(2 * n);
  cp << C, -d * C;  // y = C x1 + D y2
  return imaginary_axis_zeros(Ap, bp, cp, d * d - 1.0);
}

/// Candidate phase crossovers (Im L(j w) = 0) on the whole axis w > 0: the imaginary-axis zeros
/// of L(s) - L(-s), which equals 2 j Im L(j w) at s = j w; the parallel connection of L and
/// (-A, B, -C, D).
inline std::vector<double> phase_crossover_candidates(const HessenbergResponse& g) {
  const Eigen::MatrixXd& A = g.balanced_A();
  const Eigen::Index n = A.rows();
  if (n == 0) return {};
  const Eigen::VectorXd B = g.balanced_B().col(0);
  const Eigen::RowVectorXd C = g.balanced_C().row(0);
  Eigen::MatrixXd Ap = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Ap.topLeftCorner(n, n) = A;
  Ap.bottomRightCorner(n, n) = -A;
  Eigen::VectorXd bp(2 * n);
  bp << B, B;
  Eigen::RowVectorXd cp(2 * n);
  cp << C, C;  // L(s) - L(-s) = C (sI - A)^-1 B + C (sI + A)^-1 B
  return imaginary_axis_zeros(Ap, bp, cp, 0.0);
}

/// A root of f near w (a candidate of the eigenvalue search): bisection in the first bracket
/// [w / (1 + h), w (1 + h)], h = 1e-6 .. 1e-2, where f changes sign; NaN when there is none
/// (a decoupling zero, or a tangency that does not cross) or when L cannot be evaluated there
/// (a candidate on an undamped pole of L).
template <class F>
double refine_root(F&& f, double w) {
  try {
    for (double h = 1e-6; h <= 1.01e-2; h *= 10.0) {
      const double a = w / (1.0 + h), b = w * (1.0 + h);
      const double fa = f(a), fb = f(b);
      if (std::isfinite(fa) && std::isfinite(fb) && (fa <= 0.0) != (fb <= 0.0))
        return bisect_log(f, a, b);
    }
  } catch (const std::invalid_argument&) {  // j omega I - A singular near the candidate
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Adds w to the sorted list of roots unless one within 1e-9 relative is already there.
inline void add_root(std::vector<double>& roots, double w) {
  for (const double r : roots)
    if (std::abs(r - w) <= 1e-9 * w) return;
  roots.insert(std::upper_bound(roots.begin(), roots.end(), w), w);
}

}  // namespace detail

SLOSH_DECL std::vector<Eigen::MatrixXcd> frequency_response(const StateSpace& ss,
                                                            std::span<const double> omega) {
  ss.validate();
  detail::check_grid(omega);
  const detail::HessenbergResponse g(ss);
  std::vector<Eigen::MatrixXcd> out;
  out.reserve(omega.size());
  for (const double w : omega) out.push_back(g.at(w));
  return out;
}

SLOSH_DECL std::vector<double> log_frequency_grid(double lo, double hi, int count) {
  require_positive("log_frequency_grid.lo", lo);
  require_finite("log_frequency_grid.hi", hi);
  if (!(hi > lo)) throw_invalid("log_frequency_grid.hi", hi, "must be > lo");
  if (count < 2) throw_invalid("log_frequency_grid.count", count, "must be >= 2");
  std::vector<double> w(static_cast<std::size_t>(count));
  const double a = std::log(lo), b = std::log(hi);
  for (int k = 0; k < count; ++k)
    w[static_cast<std::size_t>(k)] = std::exp(a + (b - a) * k / (count - 1));
  w.front() = lo;
  w.back() = hi;
  return w;
}

SLOSH_DECL StateSpace loop_transfer(const StateSpace& br, InputChannel channel) {
  br.validate();
  if (br.inputs.size() != 2 || br.outputs.size() != 2) {
    throw std::invalid_argument(
        "loop_transfer: the model has " + std::to_string(br.inputs.size()) + " inputs and " +
        std::to_string(br.outputs.size()) +
        " outputs; it must be a loop_at_actuator_state_space() (inputs delta_in, M_in; "
        "outputs delta, M)");
  }
  if (channel != InputChannel::kDelta && channel != InputChannel::kMoment)
    throw_invalid("loop_transfer.channel", static_cast<int>(channel), "must be kDelta or kMoment");
  const Eigen::Index c = channel == InputChannel::kDelta ? 0 : 1, o = 1 - c;
  StateSpace L;
  L.kind = std::string("loop transfer at ") + (c == 0 ? "delta" : "M") +
           " (negative feedback), other channel closed";
  L.A = br.A + br.B.col(o) * br.C.row(o);
  L.B = br.B.col(c);
  L.C = -br.C.row(c);
  L.D = Eigen::MatrixXd::Zero(1, 1);
  L.states = br.states;
  L.inputs = {br.inputs[static_cast<std::size_t>(c)]};
  L.outputs = {{std::string("minus_").append(br.outputs[static_cast<std::size_t>(c)].name),
                br.outputs[static_cast<std::size_t>(c)].unit}};
  L.x0 = br.x0;
  L.u0 = br.u0;
  L.t0 = br.t0;
  return L;
}

SLOSH_DECL LoopMargins loop_margins(const StateSpace& L, const MarginOptions& options) {
  L.validate();
  if (L.inputs.size() != 1 || L.outputs.size() != 1) {
    throw std::invalid_argument(
        "loop_margins: the loop transfer must be SISO (it has " + std::to_string(L.inputs.size()) +
        " inputs and " + std::to_string(L.outputs.size()) + " outputs): see loop_transfer()");
  }
  require_positive("MarginOptions.omega_min", options.omega_min);
  require_finite("MarginOptions.omega_max", options.omega_max);
  if (!(options.omega_max > options.omega_min))
    throw_invalid("MarginOptions.omega_max", options.omega_max, "must be > omega_min");
  if (options.points < 2) throw_invalid("MarginOptions.points", options.points, "must be >= 2");
  require_non_negative("MarginOptions.time_scale", options.time_scale);

  LoopMargins r;
  const Eigen::Index n = L.A.rows();
  std::string reason;
  if (n > 0) {
    const Eigen::VectorXcd open = detail::isolated_eigenvalues(L.A);
    const double open_norm = L.A.cwiseAbs().colwise().sum().maxCoeff();
    for (Eigen::Index i = 0; i < n; ++i)
      r.open_loop_unstable_poles += detail::unstable_beyond_rounding(open, i, open_norm);
    const Eigen::MatrixXd Acl = L.A - L.B * L.C;
    const Eigen::VectorXcd closed = detail::isolated_eigenvalues(Acl);
    const double closed_norm = Acl.cwiseAbs().colwise().sum().maxCoeff();
    r.closed_loop_stable = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (detail::unstable_beyond_rounding(closed, i, closed_norm)) {
        r.closed_loop_stable = false;
        reason = "closed loop unstable (eigenvalue " + detail::complex_text(closed(i)) +
                 " of A - B C): no margin";
        break;
      }
    }
  } else {
    r.closed_loop_stable = true;
  }
  if (r.closed_loop_stable && r.open_loop_unstable_poles > 0) {
    reason = "open loop has " + std::to_string(r.open_loop_unstable_poles) +
             " poles with Re > 0: gain and phase margins read off the frequency response do "
             "not bound the distance to instability (the disk margin does)";
  }
  r.classical_defined = r.closed_loop_stable && r.open_loop_unstable_poles == 0;
  r.disk_defined = r.closed_loop_stable;
  r.undefined_reason = reason;
  constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
  if (!r.classical_defined) {
    r.gain_margin = r.gain_margin_db = r.phase_margin_deg = r.delay_margin = kUndefined;
    MarginSummary& w = r.within_time_scale;
    w.gain_margin = w.gain_margin_db = w.phase_margin_deg = w.delay_margin = kUndefined;
  }
  if (!r.disk_defined) {
    r.disk_alpha = r.disk_gain_low = r.disk_gain_high = r.disk_phase_deg = kUndefined;
    return r;
  }

  const detail::HessenbergResponse g(L);
  auto Lw = [&](double w) { return g.at(w)(0, 0); };
  const std::vector<double> w =
      log_frequency_grid(options.omega_min, options.omega_max, options.points);
  std::vector<std::complex<double>> v(w.size());
  std::vector<double> phase(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    v[k] = Lw(w[k]);
    phase[k] = k == 0 ? std::arg(v[k]) : detail::phase_near(v[k], phase[k - 1]);
  }
  const double pi = std::numbers::pi, deg = 180.0 / pi;

  // Disk margin: the peak of |S - 1/2| = |(1 - L) / (2 (1 + L))|, refined by golden section.
  auto sm = [&](double x) {
    const std::complex<double> l = Lw(x);
    return std::abs((1.0 - l) / (2.0 * (1.0 + l)));
  };
  std::size_t kmax = 0;
  double peak = -1.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double s = std::abs((1.0 - v[k]) / (2.0 * (1.0 + v[k])));
    if (s > peak) {
      peak = s;
      kmax = k;
    }
  }
  {
    double a = std::log(w[kmax > 0 ? kmax - 1 : 0]),
           b = std::log(w[std::min(kmax + 1, w.size() - 1)]);
    const double gr = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 60 && b - a > 1e-13; ++it) {
      const double c1 = b - gr * (b - a), c2 = a + gr * (b - a);
      if (sm(std::exp(c1)) > sm(std::exp(c2))) {
        b = c2;
      } else {
        a = c1;
      }
    }
    const double wm = std::exp(0.5 * (a + b));
    const double s = sm(wm);
    r.disk_omega = s > peak ? wm : w[kmax];
    peak = std::max(peak, s);
  }
  r.disk_alpha = 1.0 / peak;
  r.disk_gain_low = std::max(0.0, (2.0 - r.disk_alpha) / (2.0 + r.disk_alpha));
  r.disk_gain_high = r.disk_alpha >= 2.0 ? std::numeric_limits<double>::infinity()
                                         : (2.0 + r.disk_alpha) / (2.0 - r.disk_alpha);
  r.disk_phase_deg = 2.0 * std::atan(r.disk_alpha / 2.0) * deg;
  if (!r.classical_defined) return r;

  // Crossovers on the whole axis 0 < omega < inf: the imaginary-axis zeros of L(s) L(-s) - 1
  // (|L| = 1) and of L(s) - L(-s) (Im L = 0), each refined by bisection on L itself (which
  // drops the decoupling zeros), together with every sign change between grid points (the
  // search before the eigenvalue one, kept as a net).
  auto log_gain = [&](double x) { return std::log(std::abs(Lw(x))); };
  auto sin_phase = [&](double x) {
    const std::complex<double> l = Lw(x);
    return l.imag() / std::abs(l);
  };
  std::vector<double> gain_w, phase_w;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const double m0 = std::log(std::abs(v[k])), m1 = std::log(std::abs(v[k + 1]));
    if ((m0 <= 0.0) != (m1 <= 0.0))
      detail::add_root(gain_w, detail::bisect_log(log_gain, w[k], w[k + 1]));
    // arg L = -180 deg (mod 360) between the two points of the unwrapped phase
    const double lo = std::min(phase[k], phase[k + 1]), hi = std::max(phase[k], phase[k + 1]);
    for (double target = -pi + 2.0 * pi * std::ceil((lo + pi) / (2.0 * pi)); target <= hi;
         target += 2.0 * pi) {
      detail::add_root(
          phase_w,
          detail::bisect_log([&](double x) { return detail::phase_near(Lw(x), phase[k]) - target; },
                             w[k], w[k + 1]));
    }
  }
  const double d = L.D(0, 0);
  for (const double c : detail::gain_crossover_candidates(g, d)) {
    const double x = detail::refine_root(log_gain, c);
    if (std::isfinite(x)) detail::add_root(gain_w, x);
  }
  for (const double c : detail::phase_crossover_candidates(g)) {
    const double x = detail::refine_root(sin_phase, c);
    if (std::isfinite(x) && Lw(x).real() < 0.0) detail::add_root(phase_w, x);
  }
  const double slow = options.time_scale > 0.0 ? 1.0 / options.time_scale : 0.0;
  for (const double x : gain_w) {
    double pm = (std::arg(Lw(x)) + pi) * deg;
    pm -= 360.0 * std::ceil((pm - 180.0) / 360.0);  // wrap to (-180, 180]
    r.gain_crossovers.push_back({x, pm, x < slow});
  }
  for (const double x : phase_w) r.phase_crossovers.push_back({x, 1.0 / std::abs(Lw(x)), x < slow});
  // The smallest margins, over every crossover (the LTI margins) and over those within the
  // time scale.
  auto smallest = [&](bool within_only) {
    MarginSummary m;
    for (const Crossover& c : r.phase_crossovers) {
      if (within_only && c.slower_than_time_scale) continue;
      if (std::abs(std::log(c.margin)) < std::abs(std::log(m.gain_margin))) {
        m.gain_margin = c.margin;
        m.gain_margin_omega = c.omega;
      }
    }
    m.gain_margin_db = 20.0 * std::log10(m.gain_margin);
    for (const Crossover& c : r.gain_crossovers) {
      if (within_only && c.slower_than_time_scale) continue;
      if (std::abs(c.margin) < std::abs(m.phase_margin_deg)) {
        m.phase_margin_deg = c.margin;
        m.phase_margin_omega = c.omega;
      }
      if (c.margin > 0.0) m.delay_margin = std::min(m.delay_margin, c.margin / deg / c.omega);
    }
    return m;
  };
  const MarginSummary all = smallest(false);
  r.gain_margin = all.gain_margin;
  r.gain_margin_db = all.gain_margin_db;
  r.gain_margin_omega = all.gain_margin_omega;
  r.phase_margin_deg = all.phase_margin_deg;
  r.phase_margin_omega = all.phase_margin_omega;
  r.delay_margin = all.delay_margin;
  r.within_time_scale = smallest(true);
  return r;
}

SLOSH_DECL std::vector<LabelledPole> label_poles(const StateSpace& cl, const StateSpace* L) {
  cl.validate();
  const Eigen::Index n = cl.A.rows();
  std::vector<LabelledPole> out;
  if (n == 0) return out;
  // Groups of states from their names.
  std::vector<std::string> group(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::string name = cl.states[static_cast<std::size_t>(i)].name;
    if (name.size() > 4 && name.ends_with("_dot")) name.resize(name.size() - 4);
    std::string g = "other";
    if (name == "v_x" || name == "v_z" || name == "theta") g = "rigid";
    if (name == "gimbal_angle" || name.starts_with("delay_")) g = "actuator";
    if (name == "theta_integral") g = "controller";
    for (const char* prefix : {"s_", "psi_"}) {
      if (name.starts_with(prefix)) g = "slosh " + name.substr(std::string(prefix).size());
    }
    group[static_cast<std::size_t>(i)] = g;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(cl.A);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("label_poles: the eigenvalue iteration did not converge");
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(V);
  const bool invertible = lu.isInvertible() && lu.rcond() > 1e-12;
  const Eigen::MatrixXcd W = invertible ? Eigen::MatrixXcd(lu.inverse()) : Eigen::MatrixXcd();
  std::unique_ptr<detail::HessenbergResponse> g;
  if (L != nullptr) {
    L->validate();
    if (L->inputs.size() != 1 || L->outputs.size() != 1)
      throw std::invalid_argument("label_poles: the loop transfer must be SISO");
    g = std::make_unique<detail::HessenbergResponse>(*L);
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    LabelledPole p;
    p.value = es.eigenvalues()(k);
    p.frequency = std::abs(p.value);
    p.damping = p.frequency > 0.0 ? -p.value.real() / p.frequency : 0.0;
    // Participation of each state (|v_ik w_ki|; without left eigenvectors, |v_ik|^2 of the
    // normalized right eigenvector), summed by group.
    std::vector<std::pair<std::string, double>> share;
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double part = invertible ? std::abs(V(i, k) * W(k, i)) : std::norm(V(i, k));
      total += part;
      const std::string& gi = group[static_cast<std::size_t>(i)];
      auto it = std::find_if(share.begin(), share.end(), [&](auto& s) { return s.first == gi; });
      if (it == share.end()) {
        share.emplace_back(gi, part);
      } else {
        it->second += part;
      }
    }
    const auto best = std::max_element(share.begin(), share.end(),
                                       [](auto& a, auto& b) { return a.second < b.second; });
    p.mode = best->first;
    p.participation = total > 0.0 ? best->second / total : 0.0;
    if (g && p.mode.starts_with("slosh") && p.frequency > 0.0) {
      try {
        p.loop_gain = std::abs(g->at(p.frequency)(0, 0));
        p.gain_stabilized = p.loop_gain < 1.0;
      } catch (const std::invalid_argument&) {
        p.loop_gain = std::numeric_limits<double>::infinity();  // an open-loop pole there
      }
    }
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const LabelledPole& a, const LabelledPole& b) {
    return a.frequency != b.frequency ? a.frequency < b.frequency : a.value.imag() > b.value.imag();
  });
  return out;
}

}  // namespace slosh
