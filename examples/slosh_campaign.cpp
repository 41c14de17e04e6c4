// SPDX-License-Identifier: MIT
// slosh_campaign: a Monte Carlo dispersion campaign of a Vega AVUM case from a JSON
// specification (docs/campaigns.md), on threads, or across processes under mpirun.
//
//   slosh_campaign --spec examples/campaigns/two_mass.json --runs 200 --seed 1 --threads 2
//                  --out results/campaign_two_mass [--save-trajectories 3]
//   mpirun -np 4 slosh_campaign --spec ... --threads 2 --out ...   (same results)
//
// Writes runs.csv, summary.json, envelopes.csv, sensitivity.csv, trajectories/run_<k>.csv of
// the --save-trajectories worst runs (re-flown from their draws), and PNGs (gnuplot,
// examples/plots/campaign.gp). Every input is checked before the first run; a bad one is one
// line on stderr, exit status 2, nothing written. The outputs are one set (slosh::OutputSet):
// written into a staging folder in --out and moved into place together, replacing every file
// of the previous campaign the program owns. The first SIGINT/SIGTERM stops handing out runs:
// the finished ones are written and the summary is marked partial (exit status 130); a second
// one, SIGHUP, SIGXFSZ, or any signal after the runs, ends gnuplot, removes the staging folder
// and exits with 128 + signal, leaving the previous set.
#include "instances/campaign_loops.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once
#include "integer_option.hpp"
#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/output.hpp"
#include "slosh/campaign/scenarios.hpp"
#include "slosh/campaign/spec_json.hpp"
#include "slosh/integrators/csv_writer.hpp"
#include "slosh/spatial/campaign.hpp"
#include "slosh/version.hpp"
#if defined(SLOSH_CAMPAIGN_MPI)
#include "slosh/campaign/mpi.hpp"
#endif

namespace {

namespace sc = slosh::campaign;
namespace fs = std::filesystem;

struct Options {
  std::string spec;
  long runs = 0;           ///< 0: the file's
  std::uint64_t seed = 0;  ///< used when given (else the file's, or 0)
  bool seed_given = false;
  int threads = 0;
  std::string out = "results/campaign";
  long save = 0;
  std::string worst_by = "peak_slosh_ratio";
  std::vector<std::uint64_t> indices;
  double t_end = 0.0;  ///< 0: the file's (or 660 s)
  bool quiet = false;
  bool no_plots = false;
  bool no_envelopes = false;
};

/// The scenarios the program knows, by the name a specification gives.
sc::Scenario make_scenario(const std::string& name, const sc::ScenarioOptions& so,
                           const std::string& source) {
  if (name == "two_mass_lyapunov") return sc::two_mass_lyapunov_scenario(so);
  if (name == "pendulum_lqr") return sc::pendulum_lqr_scenario(so);
  if (name == "spatial_avum" || name == "spatial_avum_pid") {
    if (!std::isnan(so.slosh_bound))
      throw std::invalid_argument(
          source + ": slosh_bound = " + slosh::detail::format_value(so.slosh_bound) +
          ": not used by scenario " + name +
          " (its bounds are 30 deg of swing and 0.5 m of "
          "displacement, and its slosh metric is the excursion over its bound); remove the key");
    slosh::spatial::AvumScenarioOptions ao;
    if (name == "spatial_avum_pid") ao.law = slosh::spatial::AvumScenarioOptions::Law::kPid;
    return slosh::spatial::avum_scenario(so, ao);
  }
  throw std::invalid_argument(source + ": scenario = '" + name +
                              "': unknown (known: two_mass_lyapunov, pendulum_lqr, spatial_avum, "
                              "spatial_avum_pid)");
}

/// The scenarios make_scenario() knows (their names lead the PNG names).
const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names = {"two_mass_lyapunov", "pendulum_lqr",
                                                 "spatial_avum", "spatial_avum_pid"};
  return names;
}

/// The files slosh_campaign owns in --out (slosh::OutputSet): every run replaces all of them,
/// so nothing of an earlier campaign (its envelopes, trajectories or plots) stays beside the
/// new results. Files matching none of these are left alone.
std::vector<std::string> owned_files() {
  std::vector<std::string> owned = sc::result_files();
  owned.insert(owned.end(), {"trajectories/run_*.csv", "trajectories/run_*.csv.meta.json"});
  for (const std::string& s : scenario_names())
    for (const char* kind : {"_hist_*.png", "_envelope_*.png", "_scatter_*.png"})
      owned.push_back(s + kind);
  return owned;
}

/// Most runs of one campaign (docs/campaigns.md, sections 6.3 and 9). Rank 0 holds every run's
/// record until the end: with --no-envelopes 10^6 runs peak at about 2.4 GB there and write a
/// 0.6 GB runs.csv, so 10^7 runs are about 24 GB and 6 GB, and 30 h on a 2-core machine;
/// beyond, split the campaign into index ranges (--indices). With envelopes (the default) each
/// record also holds 3.9 kB of samples: 10^6 runs peak at about 6 GB. More is refused before
/// the first run (issue #26: --runs 1e9 ran until killed).
constexpr long kMaxRuns = 10'000'000;
constexpr long kMaxRunsWithEnvelopes = 1'000'000;

/// Refuses a run count beyond the bounds, naming where it comes from.
void check_run_count(long runs, const std::string& field, bool envelopes) {
  if (runs > kMaxRuns)
    throw std::invalid_argument(
        field + " = " + std::to_string(runs) + ": must be <= " + std::to_string(kMaxRuns) +
        " (rank 0 keeps every run's record: about 2.4 GB per 10^6 runs; split larger campaigns "
        "with --indices)");
  if (envelopes && runs > kMaxRunsWithEnvelopes)
    throw std::invalid_argument(
        field + " = " + std::to_string(runs) +
        ": must be <= " + std::to_string(kMaxRunsWithEnvelopes) +
        " with envelopes (3.9 kB of samples a run kept in memory, about 6 GB per 10^6 runs); "
        "give --no-envelopes for up to " +
        std::to_string(kMaxRuns));
}

/// Everything a run of the program needs, checked.
struct Campaign {
  sc::Scenario scenario;
  sc::DispersionSpec spec;
  sc::CampaignOptions options;
};

Campaign prepare(const Options& o) {
  const sc::CampaignFile file = sc::read_campaign_file(o.spec);
  sc::ScenarioOptions so;
  if (file.t_end) so.t_end = *file.t_end;
  if (o.t_end > 0) so.t_end = o.t_end;
  if (file.slosh_bound) so.slosh_bound = *file.slosh_bound;
  Campaign c;
  c.scenario = make_scenario(file.scenario, so, o.spec);
  c.spec = sc::make_spec(file, c.scenario);
  c.options.runs = o.runs > 0 ? o.runs : file.runs.value_or(0);
  check_run_count(static_cast<long>(c.options.runs), o.runs > 0 ? "--runs" : o.spec + ": runs",
                  !o.no_envelopes);
  if (c.options.runs <= 0 && o.indices.empty())
    throw std::invalid_argument(
        "--runs: not given (neither on the command line nor as \"runs\" in " + o.spec + ")");
  c.options.seed = o.seed_given ? o.seed : file.seed.value_or(0);
  c.options.threads = o.threads;
  c.options.indices = o.indices;
  c.options.envelopes = !o.no_envelopes;
  const auto& names = sc::metric_names();
  if (std::find(names.begin(), names.end(), o.worst_by) == names.end())
    throw std::invalid_argument("--worst-by = " + o.worst_by + ": not a metric (see runs.csv)");
  // The checks run_campaign() makes, here so that a bad specification (e.g. a `fixed` value no
  // model accepts) is exit status 2 like every other bad input, naming the file.
  try {
    sc::validate_campaign(c.scenario, c.spec, c.options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(o.spec + ": " + e.what());
  }
  sc::check_output_directory(o.out, "--out");
  return c;
}

/// CLI11 check of an unsigned 64-bit integer written in decimal: refuses what does not fit
/// (CLI11's own conversion clamps 2^64 to 2^64 - 1) and anything that is not digits.
CLI::Validator uint64_decimal() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const char* end = s.data() + s.size();
        const auto r = std::from_chars(s.data(), end, v);
        if (r.ec == std::errc::result_out_of_range)
          return "value " + s + " must be <= 2^64 - 1 = 18446744073709551615";
        if (r.ec != std::errc{} || r.ptr != end || s.empty())
          return "'" + s + "' is not an integer in 0 .. 2^64 - 1";
        return {};
      },
      "INTEGER in [0, 2^64 - 1]");
}

/// CLI11 check of --runs: an integer in [1, kMaxRuns], in decimal or as 1e5 (rewritten as a
/// plain integer for the conversion); 0 passes, for main()'s "--runs = 0: must be > 0". The
/// bound with envelopes is checked in prepare().
CLI::Validator runs_check() {
  return slosh::examples::integer_in_range(
      0, kMaxRuns,
      "(rank 0 keeps every run's record: about 2.4 GB per 10^6 runs; split larger campaigns "
      "with --indices)",
      1);
}

/// The `count` runs with the largest |worst_by|, failed runs first (their trajectory up to the
/// failure is what one wants to see), by index among equals.
std::vector<std::uint64_t> worst_runs(const sc::CampaignResult& r, const std::string& worst_by,
                                      long count) {
  const auto& names = sc::metric_names();
  const auto j =
      static_cast<std::size_t>(std::find(names.begin(), names.end(), worst_by) - names.begin());
  std::vector<std::pair<double, std::uint64_t>> keyed;
  for (const sc::RunRecord& rec : r.records) {
    const double v = rec.completed() ? std::abs(sc::metric_values(rec.metrics)[j]) : INFINITY;
    keyed.emplace_back(std::isnan(v) ? -1.0 : v, rec.index);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < keyed.size() && static_cast<long>(out.size()) < count; ++i)
    out.push_back(keyed[i].second);
  return out;
}

void print_summary(const sc::CampaignResult& r, const sc::CampaignSummary& s,
                   const std::string& unit) {
  using slosh::examples::fmt;
  std::cout << "\n"
            << r.scenario << ": " << s.finished << " of " << s.requested << " runs finished"
            << (s.partial ? " (PARTIAL: interrupted)" : "") << ", " << s.completed << " completed; "
            << r.processes << " process(es) x " << r.threads << " thread(s), " << fmt(r.wall_s, 3)
            << " s, " << fmt(r.wall_s > 0 ? s.finished / r.wall_s : 0.0, 4) << " runs/s\n  status:";
  for (int k = 0; k < sc::kRunStatusCount; ++k)
    if (s.status_counts[k] > 0)
      std::cout << " " << sc::status_name(static_cast<sc::RunStatus>(k)) << " "
                << s.status_counts[k];
  std::cout << "\n\n";
  std::vector<std::vector<std::string>> rows = {{"metric", "mean", "sd", "p01", "p50", "p99", "max",
                                                 "worst run", "most influential (rho_s)"}};
  for (const char* name :
       {"peak_delta_deg", "saturated_s", "peak_slosh", "peak_slosh_ratio", "theta_end_deg",
        "v_z_end_mps", "settle_theta_s", "settle_vz_s", "steps", "energy_residual_rel"}) {
    const auto it = std::find_if(s.metrics.begin(), s.metrics.end(),
                                 [&](const sc::MetricSummary& m) { return m.name == name; });
    if (it == s.metrics.end()) continue;
    const auto& st = it->stats;
    rows.push_back({it->name + (it->name == "peak_slosh" ? " [" + unit + "]" : ""), fmt(st.mean),
                    fmt(st.sd, 3), fmt(st.percentiles[0]), fmt(st.percentiles[2]),
                    fmt(st.percentiles[4]), fmt(st.max),
                    it->worst.empty() ? "-" : std::to_string(it->worst.front()),
                    it->most_influential.empty()
                        ? "-"
                        : it->most_influential + " (" + fmt(it->rank_correlation, 2) + ")"});
  }
  slosh::examples::print_summary_table(std::cout, rows);
  for (const sc::FailedRun& f : s.failures)
    std::cout << "  run " << f.index << ": " << sc::status_name(f.status) << ": " << f.reason
              << "\n";
}

/// Re-flies the selected runs from their draws and writes their trajectories.
void save_trajectories(const Campaign& c, const std::vector<std::uint64_t>& runs,
                       const slosh::OutputSet& set) {
  if (runs.empty()) return;
  fs::create_directories(set.path("trajectories"));
  for (const std::uint64_t k : runs) {
    slosh::Trajectory tr;
    const sc::RunRecord rec = sc::run_one(c.scenario, c.spec, c.options.seed, k, false, &tr);
    if (tr.size() == 0) {
      std::cout << "  run " << k << ": no trajectory (" << rec.reason << ")\n";
      continue;
    }
    slosh::CsvMetadata meta;
    meta.model = c.scenario.description + ", campaign run " + std::to_string(k) + " (seed " +
                 std::to_string(c.options.seed) + ")";
    meta.status = rec.status == sc::RunStatus::kOk
                      ? "complete"
                      : std::string(sc::status_name(rec.status)) + ": " + rec.reason;
    const fs::path file = fs::path("trajectories") / ("run_" + std::to_string(k) + ".csv");
    slosh::write_csv(set.path(file).string(), tr, meta);
    std::cout << "  trajectory of run " << k << " (" << sc::status_name(rec.status)
              << "): " << (set.dir() / file).string() << "\n";
  }
}

/// `all_ok(ok)`: true when every process prepared its campaign (under MPI an all-reduce, so that
/// no rank enters the campaign's collectives while another has given up; one process: ok).
int run(const Options& o, int rank, int size,
        const std::function<sc::CampaignResult(const Campaign&)>& fly,
        const std::function<bool(bool)>& all_ok) {
  Campaign c;
  std::string error;
  try {
    c = prepare(o);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ok(error.empty())) {
    if (!error.empty() && (rank == 0 || size > 1))
      std::cerr << (size > 1 ? "error (rank " + std::to_string(rank) + "): "
                             : std::string("error: "))
                << error << "\n";
    return 2;
  }
  if (rank == 0 && !o.quiet)
    std::cout << "slosh_campaign " << SLOSH_VERSION_STRING << ": " << c.scenario.name << " ("
              << c.scenario.description << "), "
              << (c.options.indices.empty()
                      ? std::to_string(c.options.runs) + " runs"
                      : std::to_string(c.options.indices.size()) + " selected runs")
              << ", seed " << c.options.seed << ", " << c.spec.size() << " dispersed parameters, "
              << size << " process(es)\n";
  sc::stop_on_interrupt();
  c.options.stop = &sc::interrupt_flag();
  if (rank == 0 && !o.quiet) c.options.progress = sc::TerminalProgress();
  const sc::CampaignResult r = fly(c);
  // From here on every signal ends the program (children ended, staging removed): the
  // results are written as one set, or not at all.
  slosh::set_interrupt_flag(nullptr);
  if (rank != 0) return 0;
  const sc::CampaignSummary s = sc::summarize(r);
  slosh::OutputSet set(o.out, "slosh_campaign", owned_files());
  sc::write_results(set, r, s, c.scenario.description);
  if (!o.quiet) print_summary(r, s, c.scenario.slosh_unit);
  if (o.save > 0 && !s.partial) save_trajectories(c, worst_runs(r, o.worst_by, o.save), set);
  bool plots_ok = true, plotted = false;
  if (!o.no_plots && !s.partial) {
    if (!slosh::examples::gnuplot_available()) {
      std::cout << "gnuplot not found: plots skipped (install gnuplot-nox)\n";
    } else {
      plots_ok = slosh::examples::plot(
          "campaign.gp", set.staging(), {},
          {{"campaign", slosh::examples::gnuplot_quote(r.scenario)},
           {"slosh_unit", slosh::examples::gnuplot_quote(c.scenario.slosh_unit)}});
      plotted = plots_ok;
      if (!plots_ok) {  // no half set of plots: the CSV files go in without them
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(set.staging(), ec))
          if (e.path().extension() == ".png") fs::remove(e.path(), ec);
      }
    }
  }
  set.commit();
  std::cout << "results: " << o.out
            << "/{runs.csv, summary.json, envelopes.csv, sensitivity.csv}\n";
  if (plotted) std::cout << "plots: " << o.out << "/" << r.scenario << "_*.png\n";
  if (s.partial) {
    std::cout << "interrupted: " << s.finished << " of " << s.requested
              << " runs written; summary.json says \"partial\": true\n";
    return 130;
  }
  return plots_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(SLOSH_CAMPAIGN_MPI)
  std::unique_ptr<sc::mpi::Session> session;
  if (sc::mpi::launched_by_mpi()) session = std::make_unique<sc::mpi::Session>(argc, argv);
  const int rank = session ? session->rank() : 0, size = session ? session->size() : 1;
#else
  const int rank = 0, size = 1;
#endif
  CLI::App app{
      "Monte Carlo dispersion campaign of a Vega AVUM case (docs/campaigns.md): runs "
      "the scenario of a JSON specification with its parameters drawn per run from "
      "(seed, run index), on threads, or across processes under mpirun."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  Options o;
  app.add_option("--spec", o.spec, "campaign specification (JSON, docs/campaigns.md)")->required();
  app.add_option("--runs", o.runs,
                 "number of runs, at most 1e7, 1e6 with envelopes (default: the file's "
                 "\"runs\")")
      ->check(runs_check());
  app.add_option("--seed", o.seed,
                 "the campaign's seed, 0 .. 2^64 - 1 (default: the file's \"seed\", else 0)")
      ->check(uint64_decimal());
  app.add_option("--threads", o.threads, "worker threads per process (0: one per core)")
      ->check(slosh::examples::finite_number(0.0, slosh::examples::kInf, false))
      ->capture_default_str();
  app.add_option("--out", o.out,
                 "output directory. Each campaign replaces the files slosh_campaign owns there "
                 "(runs.csv, summary.json, envelopes.csv, sensitivity.csv, "
                 "trajectories/run_*.csv, the <scenario>_*.png plots) as a whole: a failed or "
                 "killed campaign leaves the previous set complete, a finished one leaves "
                 "nothing of it; other files are left alone")
      ->capture_default_str();
  app.add_option("--save-trajectories", o.save,
                 "write the trajectories of the K worst runs (by --worst-by; failed runs first)")
      ->check(slosh::examples::finite_number(0.0, slosh::examples::kInf, false));
  app.add_option("--worst-by", o.worst_by, "metric ranking the runs for --save-trajectories")
      ->capture_default_str();
  app.add_option("--indices", o.indices,
                 "run only these run indices (comma separated, >= 0), e.g. to repeat a few")
      ->delimiter(',')
      ->check(slosh::examples::finite_number(0.0, slosh::examples::kInf, false));
  app.add_option("--t-end", o.t_end, "burn length [s] (default: the file's \"t_end\", else 660)")
      ->check(slosh::examples::finite_number(0.0, slosh::examples::kInf, true));
  app.add_flag("--quiet", o.quiet, "no progress line and no table");
  app.add_flag("--no-plots", o.no_plots, "do not run gnuplot");
  app.add_flag("--no-envelopes", o.no_envelopes,
               "record no envelope samples (3.9 kB per run; for very large campaigns)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error exits 2, as a bad specification.
    const int rc = rank == 0 ? app.exit(e) : e.get_exit_code();
    return rc == 0 ? 0 : 2;
  }
  o.seed_given = app.count("--seed") > 0;
  if (app.count("--runs") > 0 && o.runs <= 0) {
    if (rank == 0) std::cerr << "error: --runs = " << o.runs << ": must be > 0\n";
    return 2;
  }
  try {
    return run(
        o, rank, size,
        [&](const Campaign& c) {
#if defined(SLOSH_CAMPAIGN_MPI)
          if (session) return sc::mpi::run_campaign(session->comm(), c.scenario, c.spec, c.options);
#endif
          return sc::run_campaign(c.scenario, c.spec, c.options);
        },
        [&](bool ok) {
#if defined(SLOSH_CAMPAIGN_MPI)
          if (session) {
            int mine = ok ? 1 : 0, all = 0;
            MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, session->comm());
            return all == 1;
          }
#endif
          return ok;
        });
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
#if defined(SLOSH_CAMPAIGN_MPI)
    if (session && size > 1) session->abort(1);
#endif
    return 1;
  }
}
