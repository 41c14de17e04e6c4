// SPDX-License-Identifier: MIT
// The whole-burn cases run through the library (one translation unit instantiates them, so the
// benchmark programs that share them compile once).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "slosh/integrators/cvode.hpp"

namespace slosh::bench {

enum class Case {
  kTwoMass,   ///< Table 3.1, corrected Lyapunov law, thesis gains, simulate_commanded_acceleration
              ///< (stiff)
  kFourMass,  ///< Table 3.2, same law and mode
  kPendulumLqr,  ///< Table 4.1, section 4.2.1 LQR on the physical plant, simulate
  /// The same LQR through a lambda written for double states: CVODE's difference-quotient
  /// Jacobian, no AD instantiated (a user's lookup table or callback behaves so).
  kPendulumLqrDoubleOnly,
};

const char* case_name(Case c);

/// The thesis initial state of the case (presets).
Eigen::VectorXd initial_state(Case c);

/// The options of the burn benchmarks: CvodeOptions defaults (BDF, Newton, AD Jacobian,
/// rtol 1e-8, atol 1e-10, stop at 660 s) with a coarse output grid of 10 intervals.
CvodeOptions burn_options();

/// Result of one library run.
struct LibraryRun {
  Eigen::VectorXd x;      ///< state at stop_time
  IntegratorStats stats;  ///< integrator statistics (total_rhs_evals includes Jacobian RHS calls)
  double seconds = 0;     ///< wall time of the simulate() / simulate_commanded_acceleration() call
};

/// One simulation of the case with the given options from x0. The vehicle and the policy are
/// built once (the LQR design too) and shared; thread-safe.
/// energy_balance: integrate the work quadrature (SimulationOptions::energy_balance, the
/// library default) or not (the benchmark variant *_no_energy_balance measures its cost).
LibraryRun run_library(Case c, const CvodeOptions& options, const Eigen::VectorXd& x0,
                       bool energy_balance = true);

/// Same from the thesis initial state.
inline LibraryRun run_library(Case c, const CvodeOptions& options) {
  return run_library(c, options, initial_state(c));
}

/// Dispersed initial states of a case: its thesis state with every slosh coordinate drawn
/// uniformly in [-0.3, 0.3] (m or rad) and every slosh rate in [-0.1, 0.1] (m/s or rad/s),
/// std::mt19937 with the given seed.
std::vector<Eigen::VectorXd> dispersed_states(Case c, int count, unsigned seed = 2024);

/// The two-mass closed loop of case (a) as CVODE calls it (ClosedLoop::rhs and
/// ClosedLoop::jacobian through Eigen::Ref, as in the library's CVODE trampolines), for the
/// kernel benchmarks. x has 8 entries; J is 8 x 8.
void two_mass_closed_loop_rhs(const Eigen::VectorXd& x, Eigen::VectorXd& xdot);
void two_mass_closed_loop_jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J);

}  // namespace slosh::bench
