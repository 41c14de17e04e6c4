// SPDX-License-Identifier: MIT
// Plain-SUNDIALS baseline: the two-mass Lyapunov burn in the ideal transformed-input mode,
// written directly against the CVODE C API without slosh or Eigen.
#pragma once

namespace slosh::bench {

/// Settings of one baseline run (the same meaning as the matching CvodeOptions fields).
struct BaselineConfig {
  double rtol = 1e-8;
  double atol = 1e-10;
  bool adams = false;         ///< CV_ADAMS instead of CV_BDF
  int max_order = 0;          ///< 0: CVODE default
  double initial_step = 0.0;  ///< 0: CVODE's estimate
  double stop_time = 660.0;
  long output_count = 10;   ///< equal output intervals (CV_NORMAL), like OutputGrid{.count}
  long max_steps = 100000;  ///< per output interval, like CvodeOptions::max_steps
  bool fused_ops =
      false;  ///< N_VEnableFusedOps_Serial on the state vector (CVODE's clones inherit it)
};

/// Result of one baseline run.
struct BaselineResult {
  double x[8] = {};  ///< state at stop_time, slosh layout [v_x, v_z, theta, theta_dot, s1, s2,
                     ///< s1_dot, s2_dot]
  long steps = 0, rhs_evals = 0, lin_rhs_evals = 0, jac_evals = 0;
  long error_test_failures = 0, nonlinear_iterations = 0, convergence_failures = 0;
  int flag = 0;  ///< last CVODE return flag (>= 0 on success)
};

/// Table 3.1 initial state of section 3.2 (v_x0 = 3000 m/s, v_z0 = 150 m/s, theta_0 = 5 deg,
/// theta_dot_0 = 0, s_1 = 0.15 m, s_2 = -0.15 m, rates 0).
void baseline_initial_state(double x0[8]);

/// Integrates the two-mass burn from x0 (8 entries) with the thesis gains and the corrected
/// law. Thread-safe (each call owns its SUNDIALS context).
BaselineResult run_two_mass_baseline(const BaselineConfig& config, const double x0[8]);

/// The baseline's right-hand side alone, for the kernel benchmarks: an opaque handle holding
/// the parameters and two N_Vectors that are pointed at the caller's arrays.
struct BaselineKernel;
BaselineKernel* baseline_kernel_create();
/// Evaluates the baseline RHS (the function handed to CVodeInit) at x into xdot (8 entries each).
void baseline_kernel_rhs(BaselineKernel* kernel, const double* x, double* xdot);
void baseline_kernel_destroy(BaselineKernel* kernel);

}  // namespace slosh::bench
