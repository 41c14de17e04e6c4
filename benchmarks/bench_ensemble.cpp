// SPDX-License-Identifier: MIT
// Ensembles of dispersed simulations over all cores with std::thread (see docs/benchmarks.md).
//
// Each iteration runs kSims simulations of a case from dispersed initial slosh states
// (dispersed_states(): slosh coordinates uniform in +-0.3, rates in +-0.1, fixed seed), handed out
// to `threads` workers (std::thread, the calling thread included) through an atomic counter; thread
// start-up is inside the timed region. Counters: sims_per_s (wall clock) and, for more than one
// thread, sims_per_s_1thread and speedup from a 1-thread pass over the same ensemble run just
// before each timed pass.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "support/cases.hpp"

namespace {

using namespace slosh::bench;

constexpr int kSims = 32;

/// Runs the kSims simulations over `threads` workers; returns the wall time [s].
double run_ensemble(Case c, const std::vector<Eigen::VectorXd>& x0,
                    const slosh::CvodeOptions& options, int threads,
                    std::vector<double>& checksum) {
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next.fetch_add(1); i < kSims; i = next.fetch_add(1)) {
      checksum[static_cast<std::size_t>(i)] =
          run_library(c, options, x0[static_cast<std::size_t>(i)]).x(0);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  benchmark::DoNotOptimize(checksum.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The timed pass uses `threads` workers. With threads > 1 every iteration also runs the same
/// ensemble on one thread first (not part of the reported time), so that the speed-up compares
/// two runs made under the same machine load.
void ensemble(benchmark::State& st, Case c) {
  const int threads = static_cast<int>(st.range(0));
  const std::vector<Eigen::VectorXd> x0 = dispersed_states(c, kSims);
  const slosh::CvodeOptions options = burn_options();
  (void)run_library(c, options, x0.front());  // build the shared models before timing
  std::vector<double> checksum(static_cast<std::size_t>(kSims));
  double elapsed = 0.0, elapsed_one = 0.0;
  for (auto _ : st) {
    if (threads > 1) elapsed_one += run_ensemble(c, x0, options, 1, checksum);
    const double s = run_ensemble(c, x0, options, threads, checksum);
    st.SetIterationTime(s);
    elapsed += s;
  }
  const double n = kSims * static_cast<double>(st.iterations());
  st.counters["sims_per_s"] = n / elapsed;
  st.counters["threads"] = threads;
  if (threads > 1) {
    st.counters["sims_per_s_1thread"] = n / elapsed_one;
    st.counters["speedup"] = elapsed_one / elapsed;
  }
}

void ensemble_two_mass(benchmark::State& st) { ensemble(st, Case::kTwoMass); }
void ensemble_pendulum(benchmark::State& st) { ensemble(st, Case::kPendulumLqr); }

/// 1 thread, then every count up to the number of hardware threads (at least 2).
int register_all() {
  const int hw = std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
  benchmark::RegisterBenchmark("ensemble/two_mass", ensemble_two_mass)
      ->ArgName("threads")
      ->DenseRange(1, hw)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("ensemble/pendulum_lqr", ensemble_pendulum)
      ->ArgName("threads")
      ->DenseRange(1, hw)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  return 0;
}

[[maybe_unused]] const int registered = register_all();

}  // namespace
