// SPDX-License-Identifier: MIT
// slosh::campaign::mpi::run_campaign() against campaign::run_campaign() in one process: the
// gathered records must be byte-for-byte those of a single-threaded run. Run under mpirun with
// 2 ranks (ctest campaign.mpi.np2); exits non-zero on any mismatch. The scenario builds its
// trajectories from the drawn values by hand (no integration), some runs failing on purpose.
#include "slosh/campaign/mpi.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace campaign = slosh::campaign;
using campaign::CampaignOptions;
using campaign::CampaignResult;
using campaign::DispersionSpec;
using campaign::Distribution;
using campaign::RunStatus;
using campaign::Scenario;

int g_rank = 0;
int g_failures = 0;

void fail(const std::string& what) {
  std::fprintf(stderr, "rank %d: FAIL: %s\n", g_rank, what.c_str());
  ++g_failures;
}

void expect(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// A two-mode vehicle's closed loop, faked: a few samples of 8 states computed from the values.
Scenario fake_scenario() {
  Scenario s;
  s.name = "fake_two_mode";
  s.description = "trajectories built from the parameters, no integration";
  s.parameters = {{"a", 1.0, "1", "rate"},
                  {"b", 0.2, "m/s", "transverse speed"},
                  {"c", 2.0, "s", "time scale"},
                  {"x0.theta", 0.01, "rad", "initial attitude"}};
  s.modes = 2;
  s.metrics.slosh_bound = 0.03;
  s.envelope_times = {0.0, 0.5, 1.0, 2.0, 3.5};
  s.run = [](std::span<const double> v) {
    const double a = v[0], b = v[1], c = v[2], th0 = v[3];
    if (b < 0.05)
      slosh::throw_invalid("b", b, "must be >= 0.05 (a test failure: invalid parameters)");
    if (a < 0.55) throw std::runtime_error("a test failure of another kind");
    slosh::Trajectory tr;
    const int n = 4 + static_cast<int>(8.0 * a);
    for (int k = 0; k < n; ++k) {
      const double t = 0.25 * c * k;
      Eigen::VectorXd x(8);
      const double theta = th0 * std::exp(-a * t);
      x << 50.0 + a * t, b * std::exp(-t), theta, -a * theta, 0.1 * b * std::cos(2.0 * t),
          0.02 * a * std::sin(3.0 * t), -0.2 * b * std::sin(2.0 * t), 0.06 * a * std::cos(3.0 * t);
      tr.t.push_back(t);
      tr.x.push_back(x);
      slosh::PolicySample p;
      p.command.delta = 0.01 * a * std::sin(t);
      p.command.M = 100.0 * b * std::cos(t);
      p.requested = p.command;
      p.saturated = a > 1.2 && k % 3 == 0;
      p.infeasible = a > 1.45 && k == 1;
      tr.policy.push_back(p);
    }
    tr.stats.steps = 10 * n;
    tr.stats.total_rhs_evals = 23 * n;
    tr.stats.jac_evals = n / 2;
    tr.stats.error_test_failures = static_cast<long>(3.0 * b * 10.0);
    tr.energy_balance.max_relative_residual = 1e-9 * a;
    if (a > 1.3 && b > 0.25) {  // an integration failure with its partial trajectory
      const double t_fail = tr.t[2] + 0.1;
      tr.t.resize(3);
      tr.x.resize(3);
      tr.policy.resize(3);
      throw slosh::IntegrationFailure(
          slosh::IntegrationError(-1, "CV_TOO_MUCH_WORK", t_fail, 500, "a test failure"), tr);
    }
    return campaign::RunOutcome{tr, false};
  };
  return s;
}

DispersionSpec fake_spec() {
  DispersionSpec spec;
  spec.add("a", Distribution::uniform(0.5, 1.5))
      .add("b", Distribution::normal(0.2, 0.1, 0.0, 0.5))
      .add("x0.theta", Distribution::uniform(0.0, 0.02));
  return spec;
}

std::string bytes_of(const CampaignResult& r) {
  std::string out;
  for (const campaign::RunRecord& rec : r.records) campaign::serialize(rec, out);
  return out;
}

/// The root's result against the single-process one.
void compare(const std::string& name, const CampaignResult& got, const CampaignResult& want,
             int size, int threads) {
  expect(got.scenario == want.scenario, name + ": scenario");
  expect(got.seed == want.seed, name + ": seed");
  expect(got.dispersed == want.dispersed, name + ": dispersed");
  expect(got.dispersions == want.dispersions, name + ": dispersions");
  expect(got.requested == want.requested, name + ": requested " + std::to_string(got.requested) +
                                              " != " + std::to_string(want.requested));
  expect(got.partial == want.partial, name + ": partial");
  expect(got.envelope_times == want.envelope_times, name + ": envelope_times");
  expect(got.processes == size, name + ": processes " + std::to_string(got.processes));
  expect(got.threads == threads, name + ": threads " + std::to_string(got.threads));
  expect(got.records.size() == want.records.size(),
         name + ": " + std::to_string(got.records.size()) + " records, want " +
             std::to_string(want.records.size()));
  expect(bytes_of(got) == bytes_of(want), name + ": the records' bytes differ");
}

/// Runs the campaign both ways and compares on the root; checks the other ranks' results.
void check_campaign(const std::string& name, MPI_Comm comm, const Scenario& s,
                    const DispersionSpec& spec, CampaignOptions o, int root,
                    std::size_t chunk = std::size_t{1} << 30) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  o.threads = 2;
  const CampaignResult got =
      slosh::campaign::mpi::detail::run_campaign(comm, s, spec, o, root, chunk);
  if (g_rank == root) {
    CampaignOptions single = o;
    single.threads = 1;
    const CampaignResult want = campaign::run_campaign(s, spec, single);
    // Threads per rank: 2, or 1 when no rank has more than one run.
    const std::size_t share =
        (want.requested + static_cast<std::size_t>(size) - 1) / static_cast<std::size_t>(size);
    compare(name, got, want, size, share > 1 ? 2 : 1);
  } else {
    expect(got.records.empty(), name + ": a non-root rank kept its records");
    expect(got.processes == size, name + ": non-root processes");
  }
}

/// The std::invalid_argument of the MPI run must be that of the single-process run.
void check_invalid(const std::string& name, MPI_Comm comm, const Scenario& s,
                   const DispersionSpec& spec, const CampaignOptions& o,
                   const std::string& fragment = {}) {
  std::string want = "(no exception)";
  try {
    (void)campaign::run_campaign(s, spec, o);
  } catch (const std::invalid_argument& e) {
    want = e.what();
  }
  std::string got = "(no exception)";
  try {
    (void)slosh::campaign::mpi::run_campaign(comm, s, spec, o);
  } catch (const std::invalid_argument& e) {
    got = e.what();
  }
  if (fragment.empty())
    expect(got == want, name + ": message '" + got + "', want '" + want + "'");
  else
    expect(got.find(fragment) != std::string::npos,
           name + ": message '" + got + "' without '" + fragment + "'");
}

void run_tests(MPI_Comm comm, int size) {
  const Scenario s = fake_scenario();
  const DispersionSpec spec = fake_spec();

  // The reference campaign exercises every kind of record.
  {
    CampaignOptions o;
    o.runs = 101;
    o.seed = 42;
    o.threads = 1;
    const CampaignResult ref = campaign::run_campaign(s, spec, o);
    std::size_t counts[campaign::kRunStatusCount] = {};
    for (const campaign::RunRecord& r : ref.records) ++counts[static_cast<int>(r.status)];
    for (RunStatus st :
         {RunStatus::kOk, RunStatus::kModelValidityExceeded, RunStatus::kIntegrationFailure,
          RunStatus::kInvalidParameters, RunStatus::kError})
      expect(counts[static_cast<int>(st)] > 0,
             std::string("the test campaign has no run of status ") + campaign::status_name(st));
  }

  CampaignOptions o;
  o.runs = 101;
  o.seed = 42;
  check_campaign("101 runs, root 0", comm, s, spec, o, 0);
  check_campaign("101 runs, root " + std::to_string(size - 1) + ", 257-byte rounds", comm, s, spec,
                 o, size - 1, 257);
  o.envelopes = false;
  check_campaign("no envelopes", comm, s, spec, o, 0, 1000);
  o.envelopes = true;
  o.seed = 7;
  o.indices = {90, 3, 3, 77, 5, 1000000, 12};
  check_campaign("given indices", comm, s, spec, o, 0);
  o.indices.clear();
  o.runs = 1;
  check_campaign("one run (a rank without runs)", comm, s, spec, o, 0, 3);
  check_campaign("nothing dispersed", comm, s, DispersionSpec{}, o, 0);

  // Non-root ranks: their own share, records cleared.
  {
    CampaignOptions p;
    p.runs = 10;
    p.threads = 2;
    const CampaignResult r = slosh::campaign::mpi::run_campaign(comm, s, spec, p);
    const std::size_t share = (10 - static_cast<std::size_t>(g_rank) + size - 1) / size;
    if (g_rank != 0)
      expect(r.requested == share && r.records.empty() && !r.partial,
             "non-root result: requested " + std::to_string(r.requested));
  }

  // A rank that is stopped makes the root's result partial.
  if (size > 1) {
    std::atomic<bool> stop{g_rank == 1};
    CampaignOptions p;
    p.runs = 20;
    p.threads = 2;
    p.stop = &stop;
    const CampaignResult r = slosh::campaign::mpi::run_campaign(comm, s, spec, p);
    if (g_rank == 0) {
      expect(r.partial, "stopped rank: the root's result is not partial");
      expect(r.requested == 20, "stopped rank: requested");
      expect(r.records.size() == 10,
             "stopped rank: " + std::to_string(r.records.size()) + " records, want rank 0's 10");
      for (const campaign::RunRecord& rec : r.records)
        expect(rec.index % 2 == 0, "stopped rank: a record of rank 1");
    }
  }

  // Progress on the root only, for the root's share.
  {
    std::size_t last_total = 0;
    int calls = 0;
    CampaignOptions p;
    p.runs = 9;
    p.threads = 2;
    p.progress = [&](const campaign::Progress& pr) {
      ++calls;
      last_total = pr.total;
    };
    (void)slosh::campaign::mpi::run_campaign(comm, s, spec, p);
    const std::size_t share = (9 + static_cast<std::size_t>(size) - 1) / size;
    if (g_rank == 0)
      expect(calls > 0 && last_total == share, "progress: total " + std::to_string(last_total));
    else
      expect(calls == 0, "progress called on a non-root rank");
  }

  // Validation errors: on every rank, the single-process message, nothing run.
  CampaignOptions bad;
  bad.runs = 0;
  check_invalid("runs = 0", comm, s, spec, bad);
  bad.runs = 5;
  bad.threads = -1;
  check_invalid("threads = -1", comm, s, spec, bad);
  bad.threads = 1;
  DispersionSpec unknown;
  unknown.add("no_such", Distribution::fixed(1.0));
  check_invalid("unknown parameter", comm, s, unknown, bad);
  Scenario no_run = s;
  no_run.run = nullptr;
  check_invalid("no run function", comm, no_run, spec, bad);
  {
    std::string got;
    try {
      (void)slosh::campaign::mpi::run_campaign(comm, s, spec, bad, size);
    } catch (const std::invalid_argument& e) {
      got = e.what();
    }
    expect(got.find("root = " + std::to_string(size) + ": must be a rank") == 0, "root: " + got);
  }
  if (size > 1) {
    CampaignOptions diff;
    diff.runs = 5;
    diff.seed = static_cast<std::uint64_t>(g_rank);
    check_invalid("different seeds", comm, s, spec, diff,
                  "the ranks were given different campaigns");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool launched = slosh::campaign::mpi::launched_by_mpi();
  try {
    slosh::campaign::mpi::Session mpi(argc, argv);
    g_rank = mpi.rank();
    expect(launched, "launched_by_mpi() is false under the MPI launcher");
    expect(mpi.owner(), "the Session did not initialize MPI");
    expect(mpi.thread_level() >= MPI_THREAD_FUNNELED, "thread level");
    if (mpi.size() < 2) fail("run this test on at least 2 ranks (mpirun -n 2)");
    try {
      run_tests(mpi.comm(), mpi.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rank %d: unexpected exception: %s\n", g_rank, e.what());
      mpi.abort(2);
    }
    int failures = 0;
    MPI_Allreduce(&g_failures, &failures, 1, MPI_INT, MPI_SUM, mpi.comm());
    if (g_rank == 0)
      std::printf("mpi_campaign_test: %d ranks, %s (%d failures)\n", mpi.size(),
                  failures == 0 ? "PASS" : "FAIL", failures);
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", g_rank, e.what());
    return 1;
  }
}
