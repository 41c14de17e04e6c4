// SPDX-License-Identifier: MIT
// Campaign throughput (slosh::campaign::run_campaign, docs/benchmarks.md): runs/s of a dispersed
// campaign of the AVUM two-mass Lyapunov and pendulum LQR scenarios (slosh/campaign/scenarios.hpp,
// 660 s burns) and of the 3-D AVUM scenario (slosh/spatial/campaign.hpp, 660 s burns), on 1
// thread and on every hardware thread.
//
// Each iteration runs the whole campaign (128 planar runs or 200 spatial runs, seed 1, thread
// start-up included). With more
// than one thread every iteration also runs the same campaign on one thread just before and just
// after the timed pass (not part of the reported time; the two are averaged), so that `speedup`
// compares passes made under the same machine load, in the same run. Counters: runs_per_s (wall
// clock), steps and rhs_calls (per run, CVODE's), and for threads > 1 runs_per_s_1thread and
// speedup.
#include "instances/campaign_loops.hpp"
#include "instances/spatial_loops.hpp"

#include <algorithm>
#include <chrono>
#include <numbers>
#include <thread>

#include <benchmark/benchmark.h>

#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/scenarios.hpp"
#include "slosh/spatial/campaign.hpp"

namespace {

namespace sc = slosh::campaign;

/// The dispersions of the benchmark: thrust, the first slosh frequency, the initial attitude and
/// the thrust misalignment.
sc::DispersionSpec spec_for(const sc::Scenario& s) {
  const auto nominal = [&](const char* p) {
    return s.parameters[static_cast<std::size_t>(s.find(p))].nominal;
  };
  sc::DispersionSpec spec;
  spec.add("body.F", sc::Distribution::normal(nominal("body.F"), 0.02 * nominal("body.F")))
      .add("x0.theta",
           sc::Distribution::uniform(nominal("x0.theta") - 0.0175, nominal("x0.theta") + 0.0175))
      .add("actuator.delta_bias", sc::Distribution::normal(0.0, 0.1 * std::numbers::pi / 180.0));
  if (s.find("modes[0].omega") >= 0)
    spec.add("modes[0].omega",
             sc::Distribution::normal(nominal("modes[0].omega"), 0.05 * nominal("modes[0].omega")));
  else
    spec.add("pendulums[0].a",
             sc::Distribution::normal(nominal("pendulums[0].a"), 0.05 * nominal("pendulums[0].a")));
  return spec;
}

/// The 3-D scenario's dispersions (those of examples/campaigns/spatial_avum.json, in part): the
/// tank fills and positions, the dry inertia products, the thrust misalignment in both planes and
/// the initial rates.
sc::DispersionSpec spatial_spec_for(const sc::Scenario& s) {
  const auto nominal = [&](const char* p) {
    return s.parameters[static_cast<std::size_t>(s.find(p))].nominal;
  };
  const auto around = [&](sc::DispersionSpec& spec, const char* p, double sd) {
    spec.add(p, sc::Distribution::normal(nominal(p), sd));
  };
  sc::DispersionSpec spec;
  around(spec, "fuel.mass", 4.0);
  around(spec, "ox.mass", 2.5);
  for (const char* p : {"fuel.x", "fuel.y", "fuel.z", "ox.x", "ox.y", "ox.z"})
    around(spec, p, 0.005);
  for (const char* p : {"body.Ixy", "body.Ixz", "body.Iyz"}) around(spec, p, 3.0);
  for (const char* p : {"actuator.delta_p_bias", "actuator.delta_y_bias"})
    around(spec, p, 0.1 * std::numbers::pi / 180.0);
  for (const char* p : {"x0.w_x", "x0.w_y", "x0.w_z"}) around(spec, p, 0.005);
  return spec;
}

void campaign(benchmark::State& st, const sc::Scenario& s, long runs) {
  const int threads = static_cast<int>(st.range(0));
  const sc::DispersionSpec spec = s.name == "spatial_avum" ? spatial_spec_for(s) : spec_for(s);
  sc::CampaignOptions o;
  o.runs = runs;
  o.seed = 1;
  double elapsed = 0.0, elapsed_one = 0.0, steps = 0.0, rhs = 0.0;
  const auto one_thread_pass = [&] {
    o.threads = 1;
    return sc::run_campaign(s, spec, o).wall_s;
  };
  for (auto _ : st) {
    // The 1-thread reference brackets the timed pass (before and after, averaged), so that a
    // drift of the machine's speed during the iteration does not bias the speed-up.
    if (threads > 1) elapsed_one += 0.5 * one_thread_pass();
    o.threads = threads;
    const sc::CampaignResult r = sc::run_campaign(s, spec, o);
    if (threads > 1) elapsed_one += 0.5 * one_thread_pass();
    st.SetIterationTime(r.wall_s);
    elapsed += r.wall_s;
    for (const sc::RunRecord& rec : r.records) {
      steps += static_cast<double>(rec.metrics.steps);
      rhs += static_cast<double>(rec.metrics.rhs_calls);
    }
    benchmark::DoNotOptimize(r.records.data());
  }
  const double n = static_cast<double>(runs) * static_cast<double>(st.iterations());
  st.counters["runs_per_s"] = n / elapsed;
  st.counters["steps"] = steps / n;
  st.counters["rhs_calls"] = rhs / n;
  st.counters["threads"] = threads;
  if (threads > 1) {
    st.counters["runs_per_s_1thread"] = n / elapsed_one;
    st.counters["speedup"] = elapsed_one / elapsed;
  }
}

int register_all() {
  static const sc::Scenario two_mass = sc::two_mass_lyapunov_scenario();
  static const sc::Scenario pendulum = sc::pendulum_lqr_scenario();
  const int hw = std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
  benchmark::RegisterBenchmark("campaign/two_mass_lyapunov",
                               [](benchmark::State& st) { campaign(st, two_mass, 128); })
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(hw)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("campaign/pendulum_lqr",
                               [](benchmark::State& st) { campaign(st, pendulum, 128); })
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(hw)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  static const sc::Scenario spatial = slosh::spatial::avum_scenario();
  benchmark::RegisterBenchmark("campaign/spatial_avum",
                               [](benchmark::State& st) { campaign(st, spatial, 200); })
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(hw)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  return 0;
}

[[maybe_unused]] const int registered = register_all();

}  // namespace
