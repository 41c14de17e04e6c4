// SPDX-License-Identifier: MIT
// Time-domain responses of excited tanks over any stepper of the ODE room (CVODE, RK4), and
// least-squares harmonic fits of them. No SUNDIALS header: with CvodeOptions, include
// slosh/integrators/tank_time_response.hpp (this header plus the CVODE stepper; link slosh::cvode).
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
#include "slosh/cvode/options.hpp"
#include "slosh/excitation/base_motion.hpp"
#include "slosh/excitation/tank.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/output_schedule.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/ode/stepper.hpp"

namespace slosh::excitation {

/// The prescribed motion of the tank: lateral displacement x(t) [m] and pitch psi(t) [rad]
/// (thesis sign, see PrescribedMotionTank). Either may be Excitation::none().
struct BaseMotion {
  Excitation lateral{};  ///< x(t) [m]
  Excitation pitch{};    ///< psi(t) [rad]

  /// The base state at time t [s].
  BaseState<double> at(double t) const {
    const MotionSample x = lateral(t), p = pitch(t);
    return {x.value, x.rate, x.acceleration, p.value, p.rate, p.acceleration};
  }
};

/// A tank under a prescribed base motion as an initial-value problem (slosh::OdeProblem). State
/// [q, q_dot] (PrescribedMotionTank::coordinate_names(), then their rates); the right-hand side is
/// PrescribedMotionTank::respond(), i.e. the full nonlinear model.
template <class Element>
class TankProblem {
 public:
  /// Holds `tank` by pointer (it must outlive the problem) and copies `motion`.
  TankProblem(const PrescribedMotionTank<Element>& tank, BaseMotion motion)
      : tank_(&tank), motion_(std::move(motion)) {}
  /// Temporaries are rejected: the problem would hold a dangling pointer.
  TankProblem(PrescribedMotionTank<Element>&& tank, BaseMotion motion) = delete;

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
  const PrescribedMotionTank<Element>& tank() const { return *tank_; }
  /// The prescribed base motion.
  const BaseMotion& motion() const { return motion_; }

 private:
  const PrescribedMotionTank<Element>* tank_;
  BaseMotion motion_;
};

/// Names of the per-sample outputs of simulate_tank(), in Trajectory::output_names order:
/// the prescribed lateral displacement x [m] and pitch psi [rad], the lateral force on the tank
/// F_x [N] (sign of (2.5)) and the pitching moment M_y [N m] (sign of (2.7)).
inline std::vector<std::string> tank_output_names() { return {"x", "psi", "F_x", "M_y"}; }

/// Former result type of simulate_tank(), which now returns the common slosh::Trajectory.
using TankTimeResponse
    [[deprecated("simulate_tank() returns slosh::Trajectory: q and q_dot are state_column(k) and "
                 "state_column(nq + k), x, psi, F_x, M_y are column(\"F_x\") etc.")]] = Trajectory;

/// Simulates `tank` under `motion` from t0 [s] to options.stop_time [s] (which must be set),
/// starting from `x0` = [q, q_dot] (default: at rest relative to the tank), with the stepper
/// that `options` name (StepperOptionsFor): CVODE for CvodeOptions (the default; needs
/// slosh/cvode/stepper.hpp, which slosh/integrators/tank_time_response.hpp includes), fixed-step
/// RK4 for Rk4Options. Output samples follow options.output.
/// @returns the Trajectory: `names` are PrescribedMotionTank::coordinate_names() and then
///          "<name>_dot", `x` the states [q, q_dot] [m or rad, m/s or rad/s]; the `outputs`
///          at each sample are tank_output_names(): x [m], psi [rad], F_x [N], M_y [N m] (e.g.
///          column("F_x")), evaluated once the integration is done.
/// @throws std::invalid_argument for invalid options or x0; slosh::IntegrationFailure
///         carrying the partial Trajectory when the integration fails (including when the
///         motion or the tank fails inside the right-hand side; that exception is nested). Its
///         outputs are those of the partial samples, or empty when they cannot be evaluated
///         there.
template <class Element, class Options = CvodeOptions>
Trajectory simulate_tank(const PrescribedMotionTank<Element>& tank, const BaseMotion& motion,
                         const Options& options, double t0 = 0.0,
                         const std::optional<Eigen::VectorXd>& x0 = std::nullopt) {
  static_assert(StepperOptionsFor<Options, TankProblem<Element>>,
                "slosh::excitation::simulate_tank: these options name no stepper here; for "
                "CvodeOptions include <slosh/integrators/tank_time_response.hpp> or "
                "<slosh/cvode/stepper.hpp> (link slosh::cvode), or pass slosh::Rk4Options");
  TankProblem<Element> problem(tank, motion);
  const Eigen::VectorXd start = x0 ? *x0 : Eigen::VectorXd::Zero(tank.state_size());
  auto stepper = make_stepper(problem, t0, start, options);
  Trajectory traj;
  traj.names = tank.coordinate_names();
  for (const std::string& name : tank.coordinate_names()) traj.names.push_back(name + "_dot");
  traj.output_names = tank_output_names();
  const auto add_outputs = [&problem, &motion](Trajectory& tr) {
    tr.outputs.clear();
    tr.outputs.reserve(tr.size());
    for (std::size_t k = 0; k < tr.size(); ++k) {
      const auto r = problem.outputs(tr.t[k], tr.x[k]);
      const BaseState<double> b = motion.at(tr.t[k]);
      Eigen::VectorXd out(4);
      out << b.x, b.psi, r.F_x, r.M_y;
      tr.outputs.push_back(std::move(out));
    }
  };
  try {
    slosh::detail::integrate_into(stepper, traj, [&traj](double t, const Eigen::VectorXd& x) {
      traj.t.push_back(t);
      traj.x.push_back(x);
    });
  } catch (const IntegrationFailure& e) {
    Trajectory partial = e.partial();
    try {
      add_outputs(partial);
    } catch (...) {
      partial.outputs.clear();  // e.g. the motion that failed inside the RHS fails here too
    }
    slosh::detail::throw_integration_error(IntegrationFailure(e, std::move(partial)));
  }
  add_outputs(traj);
  return traj;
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
