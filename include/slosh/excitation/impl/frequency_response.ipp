// SPDX-License-Identifier: MIT
// Definitions of excitation/frequency_response.hpp (frequency responses, natural frequencies
// and eigenvalues of the linear tank): included by the header in header-only mode, or compiled
// once by slosh/src.hpp with SLOSH_SEPARATE_COMPILATION.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "slosh/excitation/frequency_response.hpp"

namespace slosh::excitation {

SLOSH_DECL FrequencyResponse frequency_response(const LinearTankModel& m, Axis axis, double omega) {
  require_positive("Omega", omega);
  using cd = std::complex<double>;
  const cd iw(0.0, omega);
  const double w2 = omega * omega;
  const Eigen::Index j = static_cast<Eigen::Index>(axis);
  const Eigen::MatrixXcd A = m.K.cast<cd>() - w2 * m.M.cast<cd>() + iw * m.C.cast<cd>();
  const Eigen::VectorXcd rhs =
      m.F0.col(j).cast<cd>() + iw * m.F1.col(j).cast<cd>() - w2 * m.F2.col(j).cast<cd>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(A);
  FrequencyResponse r;
  r.omega = omega;
  r.axis = axis;
  if (!(lu.rcond() > 1e-14)) {
    throw NumericalError("frequency_response: K - Omega^2 M + i Omega C is singular at Omega = " +
                         slosh::detail::format_value(omega) + " rad/s (undamped resonance?)");
  }
  r.q = lu.solve(rhs);
  r.q_dot = iw * r.q;
  const Eigen::Vector2cd y = (m.Gq.cast<cd>() + iw * m.Gv.cast<cd>()) * r.q +
                             m.G0.col(j).cast<cd>() + iw * m.G1.col(j).cast<cd>() -
                             w2 * m.G2.col(j).cast<cd>();
  r.F_x = y(0);
  r.M_y = y(1);
  if (!r.q.allFinite() || !std::isfinite(std::abs(r.F_x)) || !std::isfinite(std::abs(r.M_y))) {
    throw NumericalError("frequency_response: non-finite response at Omega = " +
                         slosh::detail::format_value(omega) + " rad/s");
  }
  return r;
}

SLOSH_DECL std::vector<FrequencyResponse> frequency_sweep(const LinearTankModel& m, Axis axis,
                                                          std::span<const double> omegas) {
  std::vector<FrequencyResponse> out;
  out.reserve(omegas.size());
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    try {
      out.push_back(frequency_response(m, axis, omegas[k]));
    } catch (const std::invalid_argument&) {
      throw_invalid(indexed("omegas", static_cast<long>(k)), omegas[k], "must be > 0 (finite)");
    }
  }
  return out;
}

SLOSH_DECL Eigen::VectorXd natural_frequencies(const LinearTankModel& m) {
  const Eigen::MatrixXd Ks = 0.5 * (m.K + m.K.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Ks, m.M);
  std::vector<double> w;
  const double scale = std::max(1.0, es.eigenvalues().cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    if (es.eigenvalues()(i) > 1e-12 * scale) w.push_back(std::sqrt(es.eigenvalues()(i)));
  }
  std::sort(w.begin(), w.end());
  return Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
}

SLOSH_DECL Eigen::VectorXcd eigenvalues(const LinearTankModel& m) {
  const Eigen::Index nq = m.coordinates();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * nq, 2 * nq);
  A.topRightCorner(nq, nq).setIdentity();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m.M);
  A.bottomLeftCorner(nq, nq) = -lu.solve(m.K);
  A.bottomRightCorner(nq, nq) = -lu.solve(m.C);
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
}

SLOSH_DECL double slowest_decay_rate(const LinearTankModel& m) {
  const Eigen::VectorXcd ev = eigenvalues(m);
  const double scale = std::max(1.0, ev.cwiseAbs().maxCoeff());
  double rate = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (std::abs(ev(i)) <= 1e-12 * scale) continue;
    rate = std::min(rate, std::abs(ev(i).real()));
  }
  return std::isfinite(rate) ? rate : 0.0;
}

#if defined(SLOSH_SEPARATE_COMPILATION)
template LinearTankModel linear_model<MassSpringElement>(const PrescribedMotionTank<MassSpringElement>&);
template LinearTankModel linear_model<PendulumElement>(const PrescribedMotionTank<PendulumElement>&);
#endif

}  // namespace slosh::excitation
