// SPDX-License-Identifier: MIT
// Whole 660 s burns through the library, the plain-SUNDIALS baseline of the two-mass burn in
// the same binary, and integrator variants (see docs/benchmarks.md).
//
// Every benchmark times whole simulations (manual time = wall time of the simulate() or
// baseline call, including the CVODE set-up) and reports per simulation: steps, rhs (CVODE RHS
// calls including the difference-quotient Jacobian ones), jac (Jacobian evaluations),
// us_per_step, sims_per_s, rt_factor (660 s of flight per wall second) and err (normwise
// relative error at 660 s against the rtol 1e-12 reference of the case).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "slosh/models/mass_spring.hpp"
#include "slosh/models/presets.hpp"
#include "support/accuracy.hpp"
#include "support/baseline_two_mass.hpp"
#include "support/cases.hpp"

namespace {

using slosh::CvodeIteration;
using slosh::CvodeJacobian;
using slosh::CvodeLinearSolver;
using slosh::CvodeMethod;
using slosh::CvodeOptions;
using namespace slosh::bench;

struct Totals {
  double seconds = 0.0;
  double steps = 0.0, rhs = 0.0, jac = 0.0;
  double sims = 0.0;

  void add(double s, long st, long r, long j) {
    seconds += s;
    steps += static_cast<double>(st);
    rhs += static_cast<double>(r);
    jac += static_cast<double>(j);
    sims += 1.0;
  }
};

void set_counters(benchmark::State& st, const Totals& t, double stop_time,
                  const std::string& prefix = "") {
  st.counters[prefix + "steps"] = t.steps / t.sims;
  st.counters[prefix + "rhs"] = t.rhs / t.sims;
  st.counters[prefix + "jac"] = t.jac / t.sims;
  st.counters[prefix + "us_per_step"] = 1e6 * t.seconds / t.steps;
  st.counters[prefix + "sims_per_s"] = t.sims / t.seconds;
  st.counters[prefix + "rt_factor"] = stop_time * t.sims / t.seconds;
}

Eigen::VectorXd baseline_state(const BaselineResult& r) {
  return Eigen::Map<const Eigen::VectorXd>(r.x, 8);
}

BaselineConfig baseline_config(const CvodeOptions& o) {
  BaselineConfig b;
  b.rtol = o.rtol;
  b.atol = o.atol;
  b.adams = o.method == CvodeMethod::Adams;
  b.max_order = o.max_order;
  b.initial_step = o.initial_step;
  b.stop_time = o.stop_time;
  b.max_steps = o.max_steps;
  if (const auto* g = std::get_if<slosh::OutputGrid>(&o.output)) b.output_count = g->count;
  return b;
}

void library_burn_with(benchmark::State& st, Case c, const CvodeOptions& o, bool energy_balance) {
  const Eigen::VectorXd x0 = initial_state(c);
  const Eigen::VectorXd& ref = reference_state(c);
  Totals t;
  LibraryRun last;
  try {
    for (auto _ : st) {
      last = run_library(c, o, x0, energy_balance);
      st.SetIterationTime(last.seconds);
      t.add(last.seconds, last.stats.steps, last.stats.total_rhs_evals, last.stats.jac_evals);
    }
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
    return;
  }
  set_counters(st, t, o.stop_time);
  st.counters["err"] = relative_error(last.x, ref);
}

void library_burn(benchmark::State& st, Case c, const CvodeOptions& o) {
  library_burn_with(st, c, o, true);
}

BaselineResult timed_baseline(const BaselineConfig& b, const double* x0, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  BaselineResult r = run_two_mass_baseline(b, x0);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.flag < 0)
    throw std::runtime_error("baseline failed with CVODE flag " + std::to_string(r.flag));
  return r;
}

void baseline_burn(benchmark::State& st, const CvodeOptions& o, bool fused_ops) {
  BaselineConfig b = baseline_config(o);
  b.fused_ops = fused_ops;
  double x0[8];
  baseline_initial_state(x0);
  const Eigen::VectorXd& ref = reference_state(Case::kTwoMass);
  Totals t;
  BaselineResult last;
  for (auto _ : st) {
    double s = 0.0;
    last = timed_baseline(b, x0, s);
    st.SetIterationTime(s);
    t.add(s, last.steps, last.rhs_evals + last.lin_rhs_evals, last.jac_evals);
  }
  set_counters(st, t, o.stop_time);
  st.counters["err"] = relative_error(baseline_state(last), ref);
}

/// Library and baseline alternately, same tolerances, in one benchmark so that both see the same
/// machine load. ratio = library wall time / baseline wall time (summed over the iterations);
/// err_lib, err_base: accuracy at 660 s; lib_vs_base: their normwise relative difference.
/// The library runs twice per iteration: as simulate() does by default, with the energy-balance
/// quadrature (which the baseline does not compute), and without it (the same work as the
/// baseline): ratio_no_energy_balance, and energy_balance_cost = with / without.
void library_vs_baseline(benchmark::State& st, const CvodeOptions& o) {
  const BaselineConfig b = baseline_config(o);
  double x0b[8];
  baseline_initial_state(x0b);
  const Eigen::VectorXd x0 = initial_state(Case::kTwoMass);
  if (x0 != Eigen::Map<const Eigen::VectorXd>(x0b, 8))
    throw std::logic_error("baseline x0 differs from the preset");
  const Eigen::VectorXd& ref = reference_state(Case::kTwoMass);
  Totals lib, lib_no_eb, base;
  LibraryRun last_lib;
  BaselineResult last_base;
  for (auto _ : st) {
    last_lib = run_library(Case::kTwoMass, o, x0);
    const LibraryRun no_eb = run_library(Case::kTwoMass, o, x0, /*energy_balance=*/false);
    double s = 0.0;
    last_base = timed_baseline(b, x0b, s);
    st.SetIterationTime(last_lib.seconds + no_eb.seconds + s);
    lib.add(last_lib.seconds, last_lib.stats.steps, last_lib.stats.total_rhs_evals,
            last_lib.stats.jac_evals);
    lib_no_eb.add(no_eb.seconds, no_eb.stats.steps, no_eb.stats.total_rhs_evals,
                  no_eb.stats.jac_evals);
    base.add(s, last_base.steps, last_base.rhs_evals + last_base.lin_rhs_evals,
             last_base.jac_evals);
  }
  st.counters["ratio"] = lib.seconds / base.seconds;
  st.counters["ratio_no_energy_balance"] = lib_no_eb.seconds / base.seconds;
  st.counters["energy_balance_cost"] = lib.seconds / lib_no_eb.seconds;
  st.counters["lib_ms"] = 1e3 * lib.seconds / lib.sims;
  st.counters["lib_no_eb_ms"] = 1e3 * lib_no_eb.seconds / lib_no_eb.sims;
  st.counters["base_ms"] = 1e3 * base.seconds / base.sims;
  st.counters["lib_steps"] = lib.steps / lib.sims;
  st.counters["base_steps"] = base.steps / base.sims;
  st.counters["lib_rhs"] = lib.rhs / lib.sims;
  st.counters["base_rhs"] = base.rhs / base.sims;
  st.counters["err_lib"] = relative_error(last_lib.x, ref);
  st.counters["err_base"] = relative_error(baseline_state(last_base), ref);
  st.counters["lib_vs_base"] = relative_error(last_lib.x, baseline_state(last_base));
}

/// The cost of the energy balance and of the N_Vector, per case and rtol (atol = rtol / 100),
/// in one interleaved run: each iteration flies the burn with slosh's N_Vector (the default;
/// the work carried in the state vector) with and without the energy balance, and with
/// SUNDIALS' NVECTOR_SERIAL (the work a CVODES quadrature) with and without it.
/// energy_balance_cost = slosh with / slosh without; vector_speedup = serial without / slosh
/// without (the N_Vector work alone); speedup_vs_serial = serial with / slosh with (the default
/// before and after); extra_steps = steps with - steps without (slosh's vector).
void energy_balance_cost(benchmark::State& st, Case c, double rtol) {
  CvodeOptions o = burn_options();
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  CvodeOptions serial = o;
  serial.vector = slosh::CvodeVector::Serial;
  const Eigen::VectorXd x0 = initial_state(c);
  Totals on, off, son, soff;
  long steps_on = 0, steps_off = 0;
  for (auto _ : st) {
    const LibraryRun a = run_library(c, o, x0, true);
    const LibraryRun b = run_library(c, o, x0, false);
    const LibraryRun sa = run_library(c, serial, x0, true);
    const LibraryRun sb = run_library(c, serial, x0, false);
    st.SetIterationTime(a.seconds + b.seconds + sa.seconds + sb.seconds);
    on.add(a.seconds, a.stats.steps, a.stats.total_rhs_evals, a.stats.jac_evals);
    off.add(b.seconds, b.stats.steps, b.stats.total_rhs_evals, b.stats.jac_evals);
    son.add(sa.seconds, sa.stats.steps, sa.stats.total_rhs_evals, sa.stats.jac_evals);
    soff.add(sb.seconds, sb.stats.steps, sb.stats.total_rhs_evals, sb.stats.jac_evals);
    steps_on = a.stats.steps;
    steps_off = b.stats.steps;
  }
  st.counters["energy_balance_cost"] = on.seconds / off.seconds;
  st.counters["vector_speedup"] = soff.seconds / off.seconds;
  st.counters["speedup_vs_serial"] = son.seconds / on.seconds;
  st.counters["ms"] = 1e3 * on.seconds / on.sims;
  st.counters["ms_no_eb"] = 1e3 * off.seconds / off.sims;
  st.counters["serial_ms"] = 1e3 * son.seconds / son.sims;
  st.counters["serial_ms_no_eb"] = 1e3 * soff.seconds / soff.sims;
  st.counters["steps"] = static_cast<double>(steps_on);
  st.counters["extra_steps"] = static_cast<double>(steps_on - steps_off);
  st.counters["serial_steps"] = son.steps / son.sims;
}

/// Kernels of case (a) at the thesis initial state and at a settled state (t ~ 20 s of the
/// burn, where the gimbal angle is feasible): the library's closed-loop RHS and AD Jacobian as
/// CVODE calls them, and the baseline's C RHS.
Eigen::VectorXd kernel_state(bool settled) {
  Eigen::VectorXd x = initial_state(Case::kTwoMass);
  if (settled)
    x << 3033.38, -5.2161e-05, 0.000679102, -0.000171953, -1.11662, 0.463816, -14.1098, 1.47386;
  return x;
}

void kernel_library_rhs(benchmark::State& st, bool settled) {
  const Eigen::VectorXd x = kernel_state(settled);
  Eigen::VectorXd xd(8);
  for (auto _ : st) {
    two_mass_closed_loop_rhs(x, xd);
    benchmark::DoNotOptimize(xd.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}

void kernel_library_jacobian(benchmark::State& st, bool settled) {
  const Eigen::VectorXd x = kernel_state(settled);
  Eigen::MatrixXd J(8, 8);
  for (auto _ : st) {
    two_mass_closed_loop_jacobian(x, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}

void kernel_baseline_rhs(benchmark::State& st, bool settled) {
  const Eigen::VectorXd x = kernel_state(settled);
  Eigen::VectorXd xd(8);
  BaselineKernel* k = baseline_kernel_create();
  for (auto _ : st) {
    baseline_kernel_rhs(k, x.data(), xd.data());
    benchmark::DoNotOptimize(xd.data());
    benchmark::ClobberMemory();
  }
  baseline_kernel_destroy(k);
  st.SetItemsProcessed(st.iterations());
  // The two right-hand sides are the same function.
  Eigen::VectorXd xl(8);
  two_mass_closed_loop_rhs(x, xl);
  st.counters["rel_diff_vs_library"] =
      (xl - xd).lpNorm<Eigen::Infinity>() / xl.lpNorm<Eigen::Infinity>();
}

/// The state-size check every public Vehicle function makes in release builds (issue #12): one
/// integer comparison. Compared with kernel/two_mass/library_rhs in the same run
/// (docs/benchmarks.md, section 0.1).
void kernel_state_size_check(benchmark::State& st) {
  const auto v = slosh::make_vehicle<2>(slosh::presets::avum_two_mass().parameters);
  Eigen::VectorXd x = kernel_state(false);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x.data());
    v.check_size(x.size(), "Vehicle::derivative: x.size()");
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations());
}

/// The same comparison over 32 dispersed initial slosh states (dispersed_states(), seed 2024):
/// one simulation of the two-mass burn is a coin flip of about +-3 % in step count (the ~100
/// discontinuities of the ideal mode's a_x, where the gimbal angle becomes (in)feasible, make
/// the step sequence sensitive to rounding), so the ensemble average is the fairer ratio. So
/// is the ensemble's error: each run's error at 660 s against its own rtol-1e-12 reference
/// (computed before the timing), as the geometric mean and the largest over the 32 runs.
/// `o` are the library's options, `base_options` the baseline's (the defaults: rtol 1e-8).
void library_vs_baseline_dispersed(benchmark::State& st, const CvodeOptions& o,
                                   const CvodeOptions& base_options) {
  const BaselineConfig b = baseline_config(base_options);
  const std::vector<Eigen::VectorXd> x0 = dispersed_states(Case::kTwoMass, 32);
  std::vector<Eigen::VectorXd> refs;
  for (const Eigen::VectorXd& x : x0) refs.push_back(reference_state(Case::kTwoMass, x));
  Totals lib, base;
  double worst_diff = 0.0;
  double log_err_lib = 0.0, log_err_base = 0.0, max_err_lib = 0.0, max_err_base = 0.0;
  for (auto _ : st) {
    log_err_lib = log_err_base = max_err_lib = max_err_base = 0.0;
    std::size_t k = 0;
    double total = 0.0;
    for (const Eigen::VectorXd& x : x0) {
      const LibraryRun l = run_library(Case::kTwoMass, o, x);
      double s = 0.0;
      const BaselineResult r = timed_baseline(b, x.data(), s);
      total += l.seconds + s;
      lib.add(l.seconds, l.stats.steps, l.stats.total_rhs_evals, l.stats.jac_evals);
      base.add(s, r.steps, r.rhs_evals + r.lin_rhs_evals, r.jac_evals);
      worst_diff = std::max(worst_diff, relative_error(l.x, baseline_state(r)));
      const double el = relative_error(l.x, refs[k]),
                   eb = relative_error(baseline_state(r), refs[k]);
      ++k;
      log_err_lib += std::log(el);
      log_err_base += std::log(eb);
      max_err_lib = std::max(max_err_lib, el);
      max_err_base = std::max(max_err_base, eb);
    }
    st.SetIterationTime(total);
  }
  const double runs = static_cast<double>(x0.size());
  st.counters["err_lib_geomean"] = std::exp(log_err_lib / runs);
  st.counters["err_base_geomean"] = std::exp(log_err_base / runs);
  st.counters["err_lib_max"] = max_err_lib;
  st.counters["err_base_max"] = max_err_base;
  st.counters["ratio"] = lib.seconds / base.seconds;
  st.counters["lib_ms"] = 1e3 * lib.seconds / lib.sims;
  st.counters["base_ms"] = 1e3 * base.seconds / base.sims;
  st.counters["lib_steps"] = lib.steps / lib.sims;
  st.counters["base_steps"] = base.steps / base.sims;
  st.counters["lib_us_per_step"] = 1e6 * lib.seconds / lib.steps;
  st.counters["base_us_per_step"] = 1e6 * base.seconds / base.steps;
  st.counters["worst_lib_vs_base"] = worst_diff;
}

CvodeOptions with(CvodeOptions o, CvodeMethod m, CvodeJacobian j) {
  o.method = m;
  o.jacobian = j;
  return o;
}

void add(const std::string& name, void (*fn)(benchmark::State&, Case, const CvodeOptions&), Case c,
         const CvodeOptions& o) {
  benchmark::RegisterBenchmark(name.c_str(), fn, c, o)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
}

int register_all() {
  const CvodeOptions base = burn_options();  // BDF, Newton, AD Jacobian, rtol 1e-8, atol 1e-10
  // The headline cases (a), (b), (c) with the default options.
  add("burn/two_mass/library", library_burn, Case::kTwoMass, base);
  benchmark::RegisterBenchmark("burn/two_mass/baseline", baseline_burn, base, false)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("burn/two_mass/library_vs_baseline", library_vs_baseline, base)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("burn/two_mass/library_vs_baseline/dispersed",
                               library_vs_baseline_dispersed, base, base)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  // At equal or smaller error: the library at tighter tolerances against the baseline at its
  // rtol 1e-8 (atol 1e-2 rtol for the library, as everywhere).
  for (const double rtol : {8e-9, 6e-9, 4e-9}) {
    CvodeOptions tight = base;
    tight.rtol = rtol;
    tight.atol = 1e-2 * rtol;
    char name[96];
    std::snprintf(name, sizeof name,
                  "burn/two_mass/library_vs_baseline/dispersed/library_rtol:%.0e", rtol);
    benchmark::RegisterBenchmark(name, library_vs_baseline_dispersed, tight, base)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  add("burn/four_mass/library", library_burn, Case::kFourMass, base);
  add("burn/pendulum_lqr/library", library_burn, Case::kPendulumLqr, base);

  // Kernels of case (a).
  for (bool settled : {false, true}) {
    const std::string at = settled ? "/settled" : "/initial";
    benchmark::RegisterBenchmark(("kernel/two_mass/library_rhs" + at).c_str(), kernel_library_rhs,
                                 settled);
    benchmark::RegisterBenchmark(("kernel/two_mass/baseline_rhs" + at).c_str(), kernel_baseline_rhs,
                                 settled);
    benchmark::RegisterBenchmark(("kernel/two_mass/library_ad_jacobian" + at).c_str(),
                                 kernel_library_jacobian, settled);
  }
  benchmark::RegisterBenchmark("kernel/two_mass/state_size_check", kernel_state_size_check);

  // Method and Jacobian variants.
  for (Case c : {Case::kTwoMass, Case::kFourMass, Case::kPendulumLqr}) {
    const std::string p = std::string("variant/") + case_name(c) + "/";
    add(p + "bdf_ad", library_burn, c, with(base, CvodeMethod::Bdf, CvodeJacobian::Auto));
    add(p + "bdf_dq", library_burn, c,
        with(base, CvodeMethod::Bdf, CvodeJacobian::DifferenceQuotient));
    // The linear algebra: SUNDIALS' own dense LU instead of the default Eigen LU.
    CvodeOptions sundials_dense = base;
    sundials_dense.linear_solver = CvodeLinearSolver::SundialsDense;
    add(p + "bdf_ad_sundials_dense", library_burn, c, sundials_dense);
    if (c == Case::kFourMass) continue;
    add(p + "adams_ad", library_burn, c, with(base, CvodeMethod::Adams, CvodeJacobian::Auto));
    add(p + "adams_dq", library_burn, c,
        with(base, CvodeMethod::Adams, CvodeJacobian::DifferenceQuotient));
  }
  // The energy-balance quadrature switched off: its cost is the ratio to bdf_ad above, in the
  // same run (one policy and power evaluation per step).
  for (Case c : {Case::kTwoMass, Case::kPendulumLqr}) {
    benchmark::RegisterBenchmark(
        (std::string("variant/") + case_name(c) + "/bdf_ad_no_energy_balance").c_str(),
        [c, o = with(base, CvodeMethod::Bdf, CvodeJacobian::Auto)](benchmark::State& st) {
          library_burn_with(st, c, o, false);
        })
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  // The energy balance and the N_Vector across the work-precision range.
  for (Case c : {Case::kTwoMass, Case::kFourMass, Case::kPendulumLqr}) {
    for (double rtol : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      char name[96];
      std::snprintf(name, sizeof name, "energy_balance/%s/rtol:%.0e", case_name(c), rtol);
      benchmark::RegisterBenchmark(name, energy_balance_cost, c, rtol)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  // A policy written for double states only (the differentiable one's bdf_ad and bdf_dq above
  // are its comparison, in the same run).
  add("variant/pendulum_lqr/bdf_double_only_policy", library_burn, Case::kPendulumLqrDoubleOnly,
      with(base, CvodeMethod::Bdf, CvodeJacobian::Auto));
  benchmark::RegisterBenchmark("variant/two_mass/baseline_adams_dq", baseline_burn,
                               with(base, CvodeMethod::Adams, CvodeJacobian::DifferenceQuotient),
                               false)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("variant/two_mass/baseline_fused_ops", baseline_burn, base, true)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  for (CvodeMethod m : {CvodeMethod::Bdf, CvodeMethod::Adams}) {
    CvodeOptions o = base;
    o.method = m;
    o.iteration = CvodeIteration::FixedPoint;  // no Jacobian: viable on the non-stiff case only
    add(std::string("variant/pendulum_lqr/") + (m == CvodeMethod::Bdf ? "bdf" : "adams") +
            "_fixed_point",
        library_burn, Case::kPendulumLqr, o);
  }

  // CVODE options that change the cost.
  for (Case c : {Case::kTwoMass, Case::kPendulumLqr}) {
    const std::string p = std::string("option/") + case_name(c) + "/";
    for (int q : {2, 3, 4}) {
      CvodeOptions o = base;
      o.max_order = q;
      o.max_steps = 10'000'000;  // low orders need many more steps
      add(p + "max_order:" + std::to_string(q), library_burn, c, o);
    }
    for (double h0 : {1e-8, 1e-4}) {
      CvodeOptions o = base;
      o.initial_step = h0;
      add(p + "initial_step:" + (h0 == 1e-8 ? "1e-8" : "1e-4"), library_burn, c, o);
    }
    CvodeOptions dense = base;
    dense.output = slosh::OutputGrid{.dt = 0.0, .count = 660};
    add(p + "output:660", library_burn, c, dense);
    CvodeOptions every = base;
    every.output = slosh::OutputEveryStep{};
    add(p + "output:every_step", library_burn, c, every);
  }
  return 0;
}

[[maybe_unused]] const int registered = register_all();

}  // namespace
