// SPDX-License-Identifier: MIT
// A plain driver for profilers (valgrind --tool=callgrind, perf): runs `count` two-mass burns
// (case (a), rtol 1e-8, atol 1e-10, 10 output intervals) with one implementation and prints the
// mean wall time, then the integrator counts and the final state at 17 significant digits (to
// compare two builds bit for bit, e.g. against Debian's and an optimized SUNDIALS,
// docs/benchmarks.md 0.5). No reference run, no Google Benchmark machinery in the profile.
//
// Usage: profile_burn library|library_dq|library_sundials_dense|baseline|baseline_fused [count]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "support/baseline_two_mass.hpp"
#include "support/cases.hpp"

int main(int argc, char** argv) {
  using namespace slosh::bench;
  const char* impl = argc > 1 ? argv[1] : "library";
  const int count = argc > 2 ? std::max(1, std::atoi(argv[2])) : 10;
  double total = 0.0;
  double x[8] = {};
  long steps = 0, rhs = 0, newton = 0, error_test_failures = 0;
  for (int k = 0; k < count; ++k) {
    if (std::strncmp(impl, "baseline", 8) == 0) {
      double x0[8];
      baseline_initial_state(x0);
      BaselineConfig config;
      config.fused_ops = std::strcmp(impl, "baseline_fused") == 0;
      const auto start = std::chrono::steady_clock::now();
      const BaselineResult r = run_two_mass_baseline(config, x0);
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::copy(r.x, r.x + 8, x);
      steps = r.steps;
      rhs = r.rhs_evals + r.lin_rhs_evals;
      newton = r.nonlinear_iterations;
      error_test_failures = r.error_test_failures;
    } else {
      slosh::CvodeOptions o = burn_options();
      if (std::strcmp(impl, "library_dq") == 0)
        o.jacobian = slosh::CvodeJacobian::DifferenceQuotient;
      if (std::strcmp(impl, "library_sundials_dense") == 0)
        o.linear_solver = slosh::CvodeLinearSolver::SundialsDense;
      const LibraryRun r = run_library(Case::kTwoMass, o);
      total += r.seconds;
      std::copy_n(r.x.data(), std::min<Eigen::Index>(r.x.size(), 8), x);
      steps = r.stats.steps;
      rhs = r.stats.total_rhs_evals;
      newton = r.stats.nonlinear_iterations;
      error_test_failures = r.stats.error_test_failures;
    }
  }
  std::printf("%s: %d burns, %.3f ms each, %ld steps, v_x(660 s) = %.10f m/s\n", impl, count,
              1e3 * total / count, steps, x[0]);
  std::printf("%s: %ld steps, %ld RHS calls, %ld Newton iterations, %ld error test failures\n",
              impl, steps, rhs, newton, error_test_failures);
  std::printf("%s: x(660 s) =", impl);
  for (double xi : x) std::printf(" %.17g", xi);
  std::printf("\n");
  return 0;
}
