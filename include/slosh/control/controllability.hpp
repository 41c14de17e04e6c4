// SPDX-License-Identifier: MIT
// Controllability diagnostics: Kalman rank, scaled PBH test per mode, finite-horizon Gramian.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "slosh/control/riccati.hpp"
#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"

namespace slosh {

/// Options of controllability().
struct ControllabilityOptions {
  /// Characteristic magnitude of each state (n entries, finite, > 0, in the state's units);
  /// the diagnostics work on x_scaled = x ./ state_scale. Empty: all ones.
  Eigen::VectorXd state_scale;
  /// Characteristic magnitude of each input (m entries, finite, > 0, in the input's units);
  /// u_scaled = u ./ input_scale. Empty: all ones.
  Eigen::VectorXd input_scale;
  /// A mode is `weak` when its normalized PBH value is < weak_threshold (dimensionless).
  double weak_threshold = 1e-6;
  /// A mode is `uncontrollable` when its normalized PBH value is < uncontrollable_threshold.
  double uncontrollable_threshold = 1e-12;
  /// Horizon T > 0 [time units of A] of the finite-horizon Gramian; nullopt: not computed.
  std::optional<double> gramian_horizon;
};

/// Controllability of one eigenvalue (mode) of the scaled system.
struct ModeControllability {
  /// Eigenvalue lambda of A [1/time] (scaling is a similarity, so it is also one of A_s).
  std::complex<double> eigenvalue;
  /// sigma_min([A_s - lambda I, B_s]) of the scaled system [1/time].
  double pbh_sigma_min = 0.0;
  /// pbh_sigma_min / ||[A_s, B_s]||_2 (dimensionless, in [0, 1]).
  double normalized_sigma_min = 0.0;
  /// normalized_sigma_min < weak_threshold (true also for uncontrollable modes).
  bool weak = false;
  /// normalized_sigma_min < uncontrollable_threshold.
  bool uncontrollable = false;
  /// Unit left eigenvector w (n, scaled coordinates): w^H A_s = lambda w^H, largest entry real
  /// positive. The mode's coordinate is z = w^H x_scaled. Computed as the left singular vector of
  /// A_s - lambda I for its smallest singular value (the left eigenvector for a simple eigenvalue).
  Eigen::VectorXcd left_eigenvector;
  /// Unit left singular vector u of [A_s - lambda I, B_s] for sigma_min (scaled coordinates):
  /// the state combination closest to a left eigenvector that the inputs reach least. Robust
  /// where left_eigenvector is ill-defined (repeated eigenvalues).
  Eigen::VectorXcd pbh_direction;
};

/// Finite-horizon controllability Gramian W(T) = integral_0^T e^{A_s t} B_s B_s^T e^{A_s^T t} dt of
/// the scaled system (n x n, symmetric positive semidefinite, dimension of x_scaled^2).
struct GramianInfo {
  double horizon = 0.0;         ///< T [time].
  Eigen::MatrixXd W;            ///< W(T), symmetrized.
  double min_eigenvalue = 0.0;  ///< Smallest eigenvalue (accurate only to ~1e-16 * max_eigenvalue).
  double max_eigenvalue = 0.0;  ///< Largest eigenvalue.
  double condition_number = 0.0;  ///< max / min eigenvalue; +inf if min <= 0.
};

/// Report of controllability().
struct ControllabilityReport {
  Eigen::Index states = 0;  ///< n.
  Eigen::Index inputs = 0;  ///< m.
  /// Numerical rank of the unscaled Kalman matrix [B, AB, ..., A^{n-1} B] (n x nm) by SVD with
  /// Eigen's default threshold (min(rows, cols) * eps * sigma_max = n * eps * sigma_max). Blind to
  /// weak modes and to scaling.
  Eigen::Index kalman_rank = 0;
  Eigen::VectorXd kalman_singular_values;  ///< Singular values of the Kalman matrix, descending.
  double scaled_norm = 0.0;                ///< ||[A_s, B_s]||_2, the PBH normalization.
  std::vector<ModeControllability> modes;  ///< One entry per eigenvalue of A (n entries).
  std::size_t weakest_mode = 0;  ///< Index in `modes` of the smallest normalized_sigma_min.
  std::complex<double> weakest_eigenvalue;    ///< modes[weakest_mode].eigenvalue.
  double weakest_normalized_sigma_min = 0.0;  ///< modes[weakest_mode].normalized_sigma_min.
  /// Left eigenvector of the weakest mode in scaled coordinates (unit norm).
  Eigen::VectorXcd weakest_left_eigenvector;
  /// The same mode's left eigenvector in the original coordinates, diag(state_scale)^-1 w,
  /// normalized (z = w^H x with x in original units).
  Eigen::VectorXcd weakest_left_eigenvector_unscaled;
  bool any_weak = false;                  ///< Some mode is weak (or uncontrollable).
  bool any_uncontrollable = false;        ///< Some mode is uncontrollable.
  double weak_threshold = 0.0;            ///< Threshold used for `weak`.
  double uncontrollable_threshold = 0.0;  ///< Threshold used for `uncontrollable`.
  std::optional<GramianInfo> gramian;     ///< Present iff options.gramian_horizon was set.
};

/// Finite-horizon controllability Gramian of (A, B) over [0, T] from the matrix exponential of the
/// Van Loan block matrix [[-A, B B^T], [0, A^T]] T = [[*, G], [0, F]]: W(T) = F^T G.
/// @param A n x n, @param B n x m, @param horizon T > 0.
/// @throws std::invalid_argument for shapes, non-finite entries or T not > 0.
SLOSH_DECL GramianInfo controllability_gramian(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                               double horizon);

/// Controllability diagnostics of dx/dt = A x + B u: unscaled Kalman rank, and on the scaled
/// system A_s = D_x^-1 A D_x, B_s = D_x^-1 B D_u (D = diag(scale)) the PBH smallest singular value
/// per eigenvalue normalized by ||[A_s, B_s]||_2, weak/uncontrollable flags, the weakest mode and
/// its left eigenvector, and optionally the finite-horizon Gramian.
/// @param A n x n (n >= 1), @param B n x m (m >= 1), finite.
/// @throws std::invalid_argument for wrong shapes, non-finite entries, scales of the wrong size
///   or not finite and > 0, thresholds not > 0, horizon not > 0.
SLOSH_DECL ControllabilityReport controllability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                 const ControllabilityOptions& opts = {});

/// Human-readable multi-line summary of a report; names the weak/uncontrollable modes and the
/// state combination (left eigenvector entries, scaled coordinates) of the weakest one.
SLOSH_DECL std::string to_string(const ControllabilityReport& report);

}  // namespace slosh

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/control/impl/controllability.ipp"
#endif
