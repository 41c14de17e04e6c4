// SPDX-License-Identifier: MIT
// Frequency response of a StateSpace (Hessenberg method), the attitude loop broken at one
// actuator channel, its stability margins (gain, phase, disk) and labelled closed-loop poles.
#pragma once

#include <complex>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/analysis/state_space.hpp"
#include "slosh/core/config.hpp"
#include "slosh/core/linearize.hpp"

namespace slosh {

/// G(j omega) = C (j omega I - A)^-1 B + D (p x m) at every omega [rad/s] of the grid. A is
/// reduced once to upper Hessenberg form H = Q^T A Q (orthogonal Q); each frequency then costs
/// one O(n^2 m) Hessenberg solve with partial pivoting instead of a dense O(n^3) inverse (Laub,
/// "Efficient multivariable frequency response computations", IEEE TAC 26(2), 1981).
/// @throws std::invalid_argument for an invalid model (StateSpace::validate()), an empty grid,
/// a negative, non-finite or non-increasing frequency, or a frequency at which j omega I - A is
/// singular (a pole on the imaginary axis), naming it.
SLOSH_DECL std::vector<Eigen::MatrixXcd> frequency_response(const StateSpace& ss,
                                                            std::span<const double> omega);

/// `count` frequencies spaced logarithmically from `lo` to `hi` [rad/s] (0 < lo < hi, count
/// >= 2), both included.
SLOSH_DECL std::vector<double> log_frequency_grid(double lo, double hi, int count);

/// The loop transfer (return ratio, negative-feedback convention) L(s) of a policy and a plant
/// broken at one actuator channel, at (t0, x0): the plant driven by that channel u_in, the
/// other channel's feedback closed, output y = -(what the policy commands on the channel), so
/// that closing u_in = -y restores the closed loop. SISO: A = A_p + B_o K_o, B = B_c, C = -K_c,
/// D = 0 (c: the broken channel, o: the other). From loop_at_actuator_state_space().
SLOSH_DECL StateSpace loop_transfer(const StateSpace& loop_at_actuator, InputChannel channel);

/// A crossover of the loop transfer: its frequency and the margin read there.
struct Crossover {
  double omega = 0.0;   ///< [rad/s]
  double margin = 0.0;  ///< gain margin [factor] at a phase crossover; phase margin [deg] at a
                        ///< gain crossover: 180 + arg L wrapped to (-180, 180], the smallest
                        ///< rotation that takes L(j omega) to -1 (> 0: a phase lag of that
                        ///< size destabilizes; < 0: a phase lead does)
  /// omega < 1 / MarginOptions::time_scale: slower than the burn (a margin of the LTI model
  /// that the burn has no time to show). Always false without a time scale.
  bool slower_than_time_scale = false;
};

/// The smallest gain, phase and delay margins over a set of crossovers (LoopMargins).
struct MarginSummary {
  double gain_margin = std::numeric_limits<double>::infinity();  ///< [factor]
  double gain_margin_db = std::numeric_limits<double>::infinity();
  double gain_margin_omega = std::numeric_limits<double>::quiet_NaN();   ///< [rad/s]
  double phase_margin_deg = std::numeric_limits<double>::infinity();     ///< signed [deg]
  double phase_margin_omega = std::numeric_limits<double>::quiet_NaN();  ///< [rad/s]
  double delay_margin = std::numeric_limits<double>::infinity();         ///< [s]
};

/// Stability margins of a SISO loop transfer L(s) (negative feedback). The crossovers are found
/// on the whole axis 0 < omega < inf, not only on the frequency grid: as the imaginary-axis
/// roots of |L(j omega)|^2 = 1 and Im L(j omega) = 0 (eigenvalue problems of the realization,
/// as MATLAB's allmargin does), each refined by bisection on L itself, together with the sign
/// changes between grid points. With slosh modes a loop has several crossovers: all are listed
/// (in increasing frequency) and the smallest margins are reported. Where a margin does not
/// exist, `*_defined` is false, `undefined_reason` says why and its numbers are NaN (never a
/// number that reads as a margin). An infinite margin is a defined one: no crossover of that
/// kind at any frequency. The disk margin is read on the grid (MarginOptions).
struct LoopMargins {
  /// Every eigenvalue of A - B C has Re <= 0 beyond rounding (poles at the origin, as of an
  /// axis without attitude feedback, are marginal; a double one that rounding splits into a
  /// real pair +-a, a < 100 sqrt(eps ||A||_1), too).
  bool closed_loop_stable = false;
  int open_loop_unstable_poles = 0;  ///< eigenvalues of A with Re > 0 (beyond rounding, as above)
  /// Gain and phase margins (classical). Undefined when the closed loop is unstable or the open
  /// loop has unstable poles (the Bode margins then do not bound the distance to
  /// instability: use the disk margin).
  bool classical_defined = false;
  std::vector<Crossover> phase_crossovers;  ///< arg L = -180 deg (mod 360): gain margins
  std::vector<Crossover> gain_crossovers;   ///< |L| = 1: phase margins
  /// The smallest gain margin, as a factor (< 1: a gain reduction destabilizes) and in dB, and
  /// its frequency; +infinity (and omega NaN) when arg L never reaches -180 deg.
  double gain_margin = std::numeric_limits<double>::infinity();
  double gain_margin_db = std::numeric_limits<double>::infinity();
  double gain_margin_omega = std::numeric_limits<double>::quiet_NaN();
  /// The phase margin of smallest magnitude [deg] (signed as Crossover::margin) and its
  /// crossover frequency; +infinity (omega NaN) when |L| never crosses 1.
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  double phase_margin_omega = std::numeric_limits<double>::quiet_NaN();
  /// The smallest time delay that destabilizes: min PM_i / omega_i over the crossovers with a
  /// positive (lag) margin [s]; +infinity when there is none.
  double delay_margin = std::numeric_limits<double>::infinity();
  /// The same smallest margins over the crossovers within MarginOptions::time_scale (omega >=
  /// 1 / time_scale): what the burn can show. Equal to the margins above without a time scale;
  /// NaN where those are undefined.
  MarginSummary within_time_scale;
  /// Symmetric disk margin (Seiler, Packard and Gahinet, "An introduction to disk margins",
  /// IEEE Control Systems 40(5), 2020; skew 0): alpha = 1 / max |S - 1/2| = 2 / max |(1 - L) /
  /// (1 + L)|; simultaneous gain factors in [(2 - alpha) / (2 + alpha), (2 + alpha) / (2 - alpha)]
  /// and phase changes within +-2 atan(alpha / 2) keep the loop stable. Defined when the
  /// closed loop is stable.
  bool disk_defined = false;
  double disk_alpha = 0.0;
  double disk_omega = std::numeric_limits<double>::quiet_NaN();  ///< where |S - 1/2| peaks
  double disk_gain_low = 1.0, disk_gain_high = 1.0;              ///< [factor]
  double disk_phase_deg = 0.0;                                   ///< [deg]
  std::string undefined_reason;  ///< empty when everything is defined
};

/// Options of loop_margins(): the frequency grid (logarithmic, [rad/s]) on which the disk
/// margin's peak is sought (and the crossovers too, besides the whole-axis search), and the
/// time scale that labels the slow crossovers.
struct MarginOptions {
  double omega_min = 1e-3;
  double omega_max = 1e3;
  int points = 1201;  ///< 200 per decade over the default six decades
  /// [s], e.g. the burn time: crossovers below 1 / time_scale are labelled
  /// Crossover::slower_than_time_scale. 0 (default): none is; else finite and > 0.
  double time_scale = 0.0;
};

/// Margins of the SISO loop transfer `L` (loop_transfer()).
/// @throws std::invalid_argument for a model that is not SISO or a bad grid (named).
SLOSH_DECL LoopMargins loop_margins(const StateSpace& L, const MarginOptions& options = {});

/// A closed-loop pole with what it belongs to.
struct LabelledPole {
  std::complex<double> value;  ///< [1/s]
  double frequency = 0.0;      ///< |lambda| [rad/s]
  double damping = 0.0;        ///< -Re lambda / |lambda|; 0 for lambda = 0
  /// "rigid" (v_x, v_z, theta, theta_dot), "slosh n" (eta_n, eta_n_dot, 1-based), "actuator"
  /// (gimbal_angle, PadeDelay's delay_k), "controller" (a PID's theta_integral) or "other": the
  /// group of states with the largest participation factor
  /// |v_ik w_ki| (right and left eigenvectors; independent of the states' units).
  std::string mode;
  double participation = 0.0;  ///< that group's share of the participation, in (0, 1]
  /// For slosh poles, |L(j |lambda|)| of the loop transfer given to label_poles(): < 1 the mode
  /// is gain-stabilized (the loop barely reaches it), >= 1 phase-stabilized. NaN otherwise.
  double loop_gain = std::numeric_limits<double>::quiet_NaN();
  bool gain_stabilized = false;
};

/// The poles of a closed loop (closed_loop_state_space(): its A), labelled from the state
/// names, with `L` (a SISO loop_transfer(), may be null) to say how each slosh mode is
/// stabilized. Sorted by frequency.
SLOSH_DECL std::vector<LabelledPole> label_poles(const StateSpace& closed_loop,
                                                 const StateSpace* L = nullptr);

}  // namespace slosh

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/analysis/impl/loop_analysis.ipp"
#endif
