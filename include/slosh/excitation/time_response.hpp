// SPDX-License-Identifier: MIT
// Time-domain (CVODE) responses of excited tanks and least-squares harmonic fits of them.
#pragma once

#include <cmath>
#include <complex>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "slosh/core/errors.hpp"
#include "slosh/excitation/base_motion.hpp"
#include "slosh/excitation/tank.hpp"
#include "slosh/integrators/cvode.hpp"

namespace slosh::excitation {

/// The prescribed motion of the tank: lateral displacement x(t) [m] and pitch psi(t) [rad]
/// (thesis sign, see Tank). Either may be Excitation::none().
struct BaseMotion {
  Excitation lateral{};  ///< x(t) [m]
  Excitation pitch{};    ///< psi(t) [rad]

  /// The base state at time t [s].
  BaseState<double> at(double t) const {
    const MotionSample x = lateral(t), p = pitch(t);
    return {x.value, x.rate, x.acceleration, p.value, p.rate, p.acceleration};
  }
};

/// A tank under a prescribed base motion as a CVODE problem (slosh::OdeProblem). State
/// [q, q_dot] (Tank::coordinate_names(), then their rates); the right-hand side is
/// Tank::respond(), i.e. the full nonlinear model.
template <class Element>
class TankProblem {
 public:
  /// Holds `tank` by pointer (it must outlive the problem) and copies `motion`.
  TankProblem(const Tank<Element>& tank, BaseMotion motion)
      : tank_(&tank), motion_(std::move(motion)) {}
  /// Temporaries are rejected: the problem would hold a dangling pointer.
  TankProblem(Tank<Element>&& tank, BaseMotion motion) = delete;

  /// State dimension 2 nq.
  Eigen::Index size() const { return tank_->state_size(); }

  /// x_dot = [q_dot, q_ddot(t, q, q_dot)].
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    const Eigen::Index nq = tank_->coordinates();
    const auto r = tank_->respond(x.head(nq), x.tail(nq), motion_.at(t));
    xdot.head(nq) = x.tail(nq);
    xdot.tail(nq) = r.q_ddot;
  }

  /// Coordinate accelerations and F_x [N], M_y [N m] at (t, x).
  TankResponse<double> outputs(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Index nq = tank_->coordinates();
    return tank_->respond(x.head(nq), x.tail(nq), motion_.at(t));
  }

  /// The tank.
  const Tank<Element>& tank() const { return *tank_; }
  /// The prescribed base motion.
  const BaseMotion& motion() const { return motion_; }

 private:
  const Tank<Element>* tank_;
  BaseMotion motion_;
};

/// A simulated tank response, one entry per output sample.
struct TankTimeResponse {
  std::vector<std::string> coordinate_names;  ///< names of q
  std::vector<double> t;                      ///< sample times [s]
  std::vector<Eigen::VectorXd> q;             ///< coordinates [m or rad]
  std::vector<Eigen::VectorXd> q_dot;         ///< their rates [m/s or rad/s]
  std::vector<double> x;                      ///< prescribed lateral displacement [m]
  std::vector<double> psi;                    ///< prescribed pitch [rad]
  std::vector<double> F_x;                    ///< lateral force on the tank [N], sign of (2.5)
  std::vector<double> M_y;                    ///< pitching moment [N m], sign of (2.7)
  CvodeStats stats;                           ///< integrator statistics

  /// Number of samples.
  std::size_t size() const { return t.size(); }
  /// Coordinate k at every sample [m or rad].
  std::vector<double> coordinate(Eigen::Index k) const {
    std::vector<double> v;
    v.reserve(q.size());
    for (const auto& s : q) v.push_back(s(k));
    return v;
  }
};

/// Simulates `tank` under `motion` with CVODE from t0 [s] to options.stop_time [s], starting
/// from `x0` = [q, q_dot] (default: at rest relative to the tank). Output samples follow
/// options.output. Throws std::invalid_argument for invalid options or x0 and
/// slosh::IntegrationFailure when CVODE fails.
template <class Element>
TankTimeResponse simulate_tank(const Tank<Element>& tank, const BaseMotion& motion,
                               const CvodeOptions& options, double t0 = 0.0,
                               const std::optional<Eigen::VectorXd>& x0 = std::nullopt) {
  TankProblem<Element> problem(tank, motion);
  const Eigen::VectorXd start = x0 ? *x0 : Eigen::VectorXd::Zero(tank.state_size());
  const Solution sol = simulate_collect(problem, t0, start, options);
  const Eigen::Index nq = tank.coordinates();
  TankTimeResponse out;
  out.coordinate_names = tank.coordinate_names();
  out.stats = sol.stats;
  out.t = sol.t;
  for (std::size_t k = 0; k < sol.t.size(); ++k) {
    const auto r = problem.outputs(sol.t[k], sol.x[k]);
    const BaseState<double> b = motion.at(sol.t[k]);
    out.q.push_back(sol.x[k].head(nq));
    out.q_dot.push_back(sol.x[k].tail(nq));
    out.x.push_back(b.x);
    out.psi.push_back(b.psi);
    out.F_x.push_back(r.F_x);
    out.M_y.push_back(r.M_y);
  }
  return out;
}

/// Result of fit_sinusoids().
struct SinusoidFit {
  std::vector<std::complex<double>> amplitudes;  ///< per frequency: a + i b for a sin + b cos,
                                                 ///< i.e. y = Im(Y e^{i omega t}) (the convention
                                                 ///< of FrequencyResponse)
  double offset = 0.0;                           ///< constant term
  double rms_residual = 0.0;                     ///< RMS of y minus the fit
};

/// Least-squares fit y(t) ~ c + sum_k (a_k sin(omega_k t) + b_k cos(omega_k t)) over the samples
/// (t_i, y_i) with t_begin <= t_i <= t_end. Throws std::invalid_argument when the sizes differ,
/// a frequency is not > 0, or there are fewer samples than 2 * (number of frequencies) + 1.
inline SinusoidFit fit_sinusoids(std::span<const double> t, std::span<const double> y,
                                 std::span<const double> omegas, double t_begin, double t_end) {
  if (t.size() != y.size()) {
    throw_invalid("y.size()", static_cast<double>(y.size()),
                  "must equal t.size() = " + std::to_string(t.size()));
  }
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    require_positive(indexed("omegas", static_cast<long>(k)), omegas[k]);
  }
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t_begin && t[i] <= t_end) rows.push_back(i);
  }
  const auto nf = static_cast<Eigen::Index>(omegas.size());
  const auto nr = static_cast<Eigen::Index>(rows.size());
  if (nr < 2 * nf + 1) {
    throw_invalid("samples in [t_begin, t_end]", static_cast<double>(nr),
                  "must be at least 2 * omegas.size() + 1");
  }
  Eigen::MatrixXd A(nr, 1 + 2 * nf);
  Eigen::VectorXd b(nr);
  for (Eigen::Index r = 0; r < nr; ++r) {
    const double ti = t[rows[static_cast<std::size_t>(r)]];
    A(r, 0) = 1.0;
    for (Eigen::Index k = 0; k < nf; ++k) {
      const double w = omegas[static_cast<std::size_t>(k)];
      A(r, 1 + 2 * k) = std::sin(w * ti);
      A(r, 2 + 2 * k) = std::cos(w * ti);
    }
    b(r) = y[rows[static_cast<std::size_t>(r)]];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  SinusoidFit fit;
  fit.offset = c(0);
  for (Eigen::Index k = 0; k < nf; ++k) fit.amplitudes.emplace_back(c(1 + 2 * k), c(2 + 2 * k));
  fit.rms_residual = std::sqrt((A * c - b).squaredNorm() / static_cast<double>(nr));
  return fit;
}

/// Steady-state amplitude at omega [rad/s] from the samples in [t_begin, t_end], fitting also a
/// constant and the harmonics 2 omega .. `harmonics` omega (which nonlinearity produces).
inline std::complex<double> fit_harmonic(std::span<const double> t, std::span<const double> y,
                                         double omega, double t_begin, double t_end,
                                         int harmonics = 3) {
  require_positive("omega", omega);
  if (harmonics < 1) throw_invalid("harmonics", harmonics, "must be >= 1");
  std::vector<double> w;
  for (int k = 1; k <= harmonics; ++k) w.push_back(k * omega);
  return fit_sinusoids(t, y, w, t_begin, t_end).amplitudes.front();
}

}  // namespace slosh::excitation
