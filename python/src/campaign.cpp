// SPDX-License-Identifier: MIT
// slosh.campaign: Monte Carlo campaigns (slosh/campaign/*.hpp) from Python. The built-in
// scenarios (the ones slosh_campaign knows) fly the closed loops precompiled in slosh_instances
// (their extern-template declarations below), so this unit is binding code only; a campaign runs
// on the library's thread pool with the GIL released. A scenario may also be a Python callable
// run(values) -> Trajectory (each call takes the GIL; slosh.simulate() inside it releases it for
// its integration).
#include <pybind11/functional.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "common.hpp"
// The scenarios' closed loops are compiled once in slosh_instances: these declarations must come
// before the scenario headers (tests/support/instances).
#include "instances/campaign_loops.hpp"
#include "instances/spatial_loops.hpp"
#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/output.hpp"
#include "slosh/campaign/scenarios.hpp"
#include "slosh/campaign/spec_json.hpp"
#include "slosh/spatial/campaign.hpp"
#include "slosh/spatial/vehicle_json.hpp"

namespace slosh::python {

namespace {

namespace sc = slosh::campaign;

const std::vector<std::string>& builtin_names() {
  static const std::vector<std::string> names = {"two_mass_lyapunov", "pendulum_lqr",
                                                 "spatial_avum", "spatial_avum_pid"};
  return names;
}

/// A built-in scenario by the name a specification gives (as slosh_campaign maps it).
sc::Scenario builtin(const std::string& name, const sc::ScenarioOptions& so) {
  if (name == "two_mass_lyapunov") return sc::two_mass_lyapunov_scenario(so);
  if (name == "pendulum_lqr") return sc::pendulum_lqr_scenario(so);
  if (name == "spatial_avum" || name == "spatial_avum_pid") {
    spatial::AvumScenarioOptions ao;
    if (name == "spatial_avum_pid") ao.law = spatial::AvumScenarioOptions::Law::kPid;
    return spatial::avum_scenario(so, ao);
  }
  throw std::invalid_argument("scenario = '" + name +
                              "': unknown (known: two_mass_lyapunov, pendulum_lqr, spatial_avum, "
                              "spatial_avum_pid)");
}

/// A Python scenario: run(values) -> Trajectory, called from the campaign's worker threads.
sc::Scenario python_scenario(std::string name, std::vector<sc::Parameter> parameters,
                             const py::object& run, Eigen::Index modes, std::string slosh_unit,
                             double slosh_bound, std::vector<double> envelope_times,
                             std::string description) {
  if (PyCallable_Check(run.ptr()) == 0)
    throw py::type_error("Scenario: run must be a callable run(values) -> slosh.Trajectory");
  if (modes < 1)
    throw_invalid("Scenario.modes", static_cast<double>(modes),
                  "must be >= 1 (the number of slosh coordinates of the plant's state)");
  if (slosh_unit != "m" && slosh_unit != "rad")
    throw std::invalid_argument("Scenario.slosh_unit = '" + slosh_unit + "': must be m or rad");
  if (!(slosh_bound > 0.0)) throw_invalid("Scenario.slosh_bound", slosh_bound, "must be > 0");
  sc::Scenario s;
  s.name = std::move(name);
  s.description = std::move(description);
  s.parameters = std::move(parameters);
  s.modes = modes;
  s.slosh_unit = std::move(slosh_unit);
  s.metrics.slosh_bound = slosh_bound;
  s.envelope_times = std::move(envelope_times);
  const PyHandle fn(run.ptr());
  s.run = [fn](std::span<const double> values) -> sc::RunOutcome {
    py::gil_scoped_acquire gil;
    py::array_t<double> v(static_cast<py::ssize_t>(values.size()));
    std::copy(values.begin(), values.end(), v.mutable_data());
    const py::object r = py::handle(fn.get())(v);
    if (!py::isinstance<PyTrajectory>(r))
      throw std::invalid_argument(
          "Scenario.run must return a slosh.Trajectory (slosh.simulate()), "
          "got " +
          std::string(py::str(py::type::handle_of(r).attr("__name__"))));
    return sc::RunOutcome{r.cast<const PyTrajectory&>().get(), false};
  };
  return s;
}

py::dict status_counts(const sc::CampaignSummary& s) {
  py::dict d;
  for (int k = 0; k < sc::kRunStatusCount; ++k)
    d[py::str(sc::status_name(static_cast<sc::RunStatus>(k)))] = s.status_counts[k];
  return d;
}

py::dict metrics_dict(const sc::RunMetrics& m) {
  py::dict d;
  const std::vector<double> v = sc::metric_values(m);
  const std::vector<std::string>& names = sc::metric_names();
  for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = v[i];
  return d;
}

}  // namespace

void bind_campaign(py::module_& top) {
  py::module_ m = top.def_submodule(
      "campaign",
      "Monte Carlo campaigns (C++ slosh::campaign, docs/campaigns.md): a scenario, the "
      "dispersions of its parameters, runs on every core with the GIL released, statistics, "
      "envelopes and sensitivities, and the files slosh_campaign writes.");

  py::enum_<sc::RunStatus>(m, "RunStatus", "How a run ended.")
      .value("OK", sc::RunStatus::kOk)
      .value("INFEASIBLE_COMMAND", sc::RunStatus::kInfeasibleCommand)
      .value("MODEL_VALIDITY_EXCEEDED", sc::RunStatus::kModelValidityExceeded)
      .value("BURN_OUT", sc::RunStatus::kBurnOut)
      .value("UNRESOLVED", sc::RunStatus::kUnresolved)
      .value("INTEGRATION_FAILURE", sc::RunStatus::kIntegrationFailure)
      .value("INVALID_PARAMETERS", sc::RunStatus::kInvalidParameters)
      .value("ERROR", sc::RunStatus::kError);
  m.def(
      "status_name", [](sc::RunStatus s) { return std::string(sc::status_name(s)); },
      py::arg("status"), "The status as runs.csv writes it ('ok', 'burn_out', ...).");
  m.def("metric_names", &sc::metric_names, "The metrics of a run, in runs.csv's order.");

  py::class_<sc::ScenarioOptions>(m, "ScenarioOptions", "Options of the built-in scenarios.")
      .def(py::init([](double t_end, double slosh_bound, double delta_max, double moment_max,
                       double rtol, double atol, bool energy_balance, long max_steps,
                       bool check_verdicts) {
             sc::ScenarioOptions o{t_end, slosh_bound,    delta_max, moment_max,    rtol,
                                   atol,  energy_balance, max_steps, check_verdicts};
             sc::validate(o);
             return o;
           }),
           py::kw_only(), py::arg("t_end") = sc::ScenarioOptions{}.t_end,
           py::arg("slosh_bound") = sc::ScenarioOptions{}.slosh_bound,
           py::arg("delta_max") = sc::ScenarioOptions{}.delta_max,
           py::arg("moment_max") = sc::ScenarioOptions{}.moment_max,
           py::arg("rtol") = sc::ScenarioOptions{}.rtol,
           py::arg("atol") = sc::ScenarioOptions{}.atol,
           py::arg("energy_balance") = sc::ScenarioOptions{}.energy_balance,
           py::arg("max_steps") = sc::ScenarioOptions{}.max_steps,
           py::arg("check_verdicts") = sc::ScenarioOptions{}.check_verdicts)
      .def_readwrite("t_end", &sc::ScenarioOptions::t_end, "burn length [s]")
      .def_readwrite("slosh_bound", &sc::ScenarioOptions::slosh_bound,
                     "model-validity bound on |eta_n| [m or rad]; NaN: the scenario's default")
      .def_readwrite("delta_max", &sc::ScenarioOptions::delta_max, "gimbal limit [rad]")
      .def_readwrite("moment_max", &sc::ScenarioOptions::moment_max, "moment limit [N m]")
      .def_readwrite("rtol", &sc::ScenarioOptions::rtol)
      .def_readwrite("atol", &sc::ScenarioOptions::atol)
      .def_readwrite("energy_balance", &sc::ScenarioOptions::energy_balance)
      .def_readwrite("max_steps", &sc::ScenarioOptions::max_steps)
      .def_readwrite("check_verdicts", &sc::ScenarioOptions::check_verdicts,
                     "fly each run again at 10x tighter tolerances; a changed verdict is "
                     "'unresolved' (about 2.5x the cost)");

  py::class_<sc::Parameter>(m, "Parameter", "A parameter a scenario can disperse.")
      .def(py::init([](std::string name, double nominal, std::string unit, std::string d) {
             return sc::Parameter{std::move(name), nominal, std::move(unit), std::move(d)};
           }),
           py::arg("name"), py::arg("nominal"), py::arg("unit") = "", py::arg("description") = "")
      .def_readonly("name", &sc::Parameter::name, "e.g. 'body.F', 'modes[0].omega'")
      .def_readonly("nominal", &sc::Parameter::nominal, "the undispersed value")
      .def_readonly("unit", &sc::Parameter::unit, "SI unit")
      .def_readonly("description", &sc::Parameter::description)
      .def("__repr__", [](const sc::Parameter& p) {
        return "Parameter('" + p.name + "', " + slosh::detail::format_value(p.nominal) + ", '" +
               p.unit + "')";
      });

  py::class_<sc::Scenario>(
      m, "Scenario",
      "How one run is flown from the values of its parameters: a built-in one (scenario(name)) "
      "or a Python callable run(values) -> Trajectory (values: one per parameter, a float64 "
      "array). A Python scenario is called from the campaign's threads, each call holding the "
      "GIL except inside slosh.simulate(): its own Python code runs one thread at a time "
      "(docs/python.md, 'Campaigns').")
      .def(py::init(&python_scenario), py::arg("name"), py::arg("parameters"), py::arg("run"),
           py::kw_only(), py::arg("modes"), py::arg("slosh_unit") = "m",
           py::arg("slosh_bound") = std::numeric_limits<double>::infinity(),
           py::arg("envelope_times") = std::vector<double>{}, py::arg("description") = "")
      .def_readonly("name", &sc::Scenario::name)
      .def_readonly("description", &sc::Scenario::description)
      .def_readonly("parameters", &sc::Scenario::parameters)
      .def_readonly("modes", &sc::Scenario::modes, "slosh coordinates of the plant")
      .def_readonly("slosh_unit", &sc::Scenario::slosh_unit, "'m' or 'rad'")
      .def_readonly("envelope_times", &sc::Scenario::envelope_times, "[s]")
      .def_property_readonly(
          "builtin_check", [](const sc::Scenario& s) { return bool(s.check); },
          "flies a verdict check run (ScenarioOptions.check_verdicts)")
      .def("find", &sc::Scenario::find, py::arg("parameter"), "position of a parameter, or -1");
  m.def("scenario", &builtin, py::arg("name"), py::arg("options") = sc::ScenarioOptions{},
        "A built-in scenario: 'two_mass_lyapunov', 'pendulum_lqr', 'spatial_avum', "
        "'spatial_avum_pid' (slosh_campaign's).");
  m.def("scenario_names", &builtin_names, "The built-in scenarios.");

  py::class_<sc::Distribution>(m, "Distribution", "The distribution of one dispersed parameter.")
      .def_static("fixed", &sc::Distribution::fixed, py::arg("value"))
      .def_static("uniform", &sc::Distribution::uniform, py::arg("min"), py::arg("max"))
      .def_static("normal", &sc::Distribution::normal, py::arg("mean"), py::arg("sd"),
                  py::arg("min") = -std::numeric_limits<double>::infinity(),
                  py::arg("max") = std::numeric_limits<double>::infinity(),
                  "truncated to [min, max]")
      .def_static("lognormal", &sc::Distribution::lognormal, py::arg("median"),
                  py::arg("sigma_log"), py::arg("min") = 0.0,
                  py::arg("max") = std::numeric_limits<double>::infinity())
      .def_static(
          "choice",
          [](std::vector<double> values) {
            if (values.empty()) throw std::invalid_argument("choice: at least one value");
            std::string d = "choice of " + std::to_string(values.size()) + " values";
            return sc::Distribution::function(
                [values](double u) {
                  const auto n = static_cast<double>(values.size());
                  const auto k = static_cast<std::size_t>(std::min(n - 1.0, std::floor(u * n)));
                  return values[k];
                },
                d);
          },
          py::arg("values"), "each value equally likely")
      .def("sample", &sc::Distribution::sample, py::arg("u"),
           "the value at the uniform number u in (0, 1) (inverse distribution function)")
      .def("describe", &sc::Distribution::describe)
      .def("__repr__", &sc::Distribution::describe);

  py::class_<sc::DispersionSpec>(m, "DispersionSpec",
                                 "The dispersions of a campaign, in the order added.")
      .def(py::init<>())
      .def(
          "add",
          [](sc::DispersionSpec& s, std::string parameter, sc::Distribution d)
              -> sc::DispersionSpec& { return s.add(std::move(parameter), std::move(d)); },
          py::arg("parameter"), py::arg("distribution"),
          py::return_value_policy::reference_internal,
          "ValidationError for an invalid distribution or a parameter dispersed twice")
      .def_property_readonly(
          "items", [](const sc::DispersionSpec& s) { return s.items(); },
          "the Dispersion of each parameter, in the order added (copies)")
      .def_property_readonly("parameters",
                             [](const sc::DispersionSpec& s) {
                               std::vector<std::string> v;
                               for (const auto& d : s.items()) v.push_back(d.parameter);
                               return v;
                             })
      .def_property_readonly("descriptions",
                             [](const sc::DispersionSpec& s) {
                               std::vector<std::string> v;
                               for (const auto& d : s.items())
                                 v.push_back(d.distribution.describe());
                               return v;
                             })
      .def("__len__", &sc::DispersionSpec::size)
      .def("draw_all", &sc::DispersionSpec::draw_all, py::arg("seed"), py::arg("run"),
           "run `run`'s value of every dispersion (depends on seed, run and the name only)");

  py::class_<sc::CampaignFile>(m, "CampaignFile", "A campaign specification (JSON).")
      .def_readonly("scenario", &sc::CampaignFile::scenario)
      .def_readonly("runs", &sc::CampaignFile::runs)
      .def_readonly("seed", &sc::CampaignFile::seed)
      .def_readonly("t_end", &sc::CampaignFile::t_end, "[s]")
      .def_readonly("slosh_bound", &sc::CampaignFile::slosh_bound, "[m or rad]")
      .def_readonly("source", &sc::CampaignFile::source)
      .def_property_readonly("dispersions_json",
                             [](const sc::CampaignFile& f) { return f.dispersions.dump(); });
  m.def("parse_campaign_json", &sc::parse_campaign_json, py::arg("text"),
        py::arg("source") = "<string>",
        "Parses a campaign specification; ValidationError '<source>: <field>: <problem>'.");
  m.def("read_campaign_file", &sc::read_campaign_file, py::arg("path"));
  m.def("make_spec", &sc::make_spec, py::arg("file"), py::arg("scenario"),
        "The file's dispersions resolved against the scenario's parameters.");

  py::class_<sc::RunMetrics>(m, "RunMetrics", "The measures of one run (runs.csv's columns).")
      .def_readonly("t_end", &sc::RunMetrics::t_end, "time reached [s]")
      .def_readonly("theta_dot_end", &sc::RunMetrics::theta_dot_end, "[rad/s]")
      .def_readonly("v_z_end", &sc::RunMetrics::v_z_end, "[m/s]")
      .def_readonly("v_x_end", &sc::RunMetrics::v_x_end, "[m/s]")
      .def_readonly("slosh_end", &sc::RunMetrics::slosh_end, "max |eta_n| at the end")
      .def_readonly("out_of_bounds_s", &sc::RunMetrics::out_of_bounds_s, "[s]")
      .def_readonly("saturated_s", &sc::RunMetrics::saturated_s, "[s]")
      .def_readonly("infeasible_s", &sc::RunMetrics::infeasible_s, "[s]")
      .def_readonly("settle_vz_s", &sc::RunMetrics::settle_vz_s, "[s]")
      .def_readonly("rhs_calls", &sc::RunMetrics::rhs_calls)
      .def_readonly("jacobian_evals", &sc::RunMetrics::jacobian_evals)
      .def_readonly("error_test_failures", &sc::RunMetrics::error_test_failures)
      .def_readonly("theta_end_deg", &sc::RunMetrics::theta_end_deg, "[deg]")
      .def_readonly("peak_slosh", &sc::RunMetrics::peak_slosh, "max |eta_n| [m or rad]")
      .def_readonly("peak_slosh_ratio", &sc::RunMetrics::peak_slosh_ratio)
      .def_readonly("peak_delta_deg", &sc::RunMetrics::peak_delta_deg, "[deg]")
      .def_readonly("peak_moment", &sc::RunMetrics::peak_moment, "[N m]")
      .def_readonly("settle_theta_s", &sc::RunMetrics::settle_theta_s, "[s]")
      .def_readonly("steps", &sc::RunMetrics::steps)
      .def_readonly("energy_residual", &sc::RunMetrics::energy_residual)
      .def("as_dict", &metrics_dict, "{metric name: value} in metric_names() order");

  py::class_<sc::MetricOptions>(m, "MetricOptions", "The bands and the bound of the metrics.")
      .def(py::init([](double theta_tolerance, double vz_tolerance, double slosh_bound) {
             return sc::MetricOptions{theta_tolerance, vz_tolerance, slosh_bound};
           }),
           py::arg("theta_tolerance") = sc::MetricOptions{}.theta_tolerance,
           py::arg("vz_tolerance") = sc::MetricOptions{}.vz_tolerance,
           py::arg("slosh_bound") = sc::MetricOptions{}.slosh_bound)
      .def_readwrite("theta_tolerance", &sc::MetricOptions::theta_tolerance,
                     "|theta| band [rad] (0.1 deg)")
      .def_readwrite("vz_tolerance", &sc::MetricOptions::vz_tolerance, "|v_z| band [m/s]")
      .def_readwrite("slosh_bound", &sc::MetricOptions::slosh_bound, "[m or rad], > 0");
  m.def(
      "compute_metrics",
      [](const PyTrajectory& tr, Eigen::Index modes, const sc::MetricOptions& o) {
        return sc::compute_metrics(tr.get(), o, modes);
      },
      py::arg("trajectory"), py::arg("modes"), py::arg("options") = sc::MetricOptions{},
      "The campaign metrics of any planar trajectory with `modes` slosh coordinates.");
  m.def("metric_values", &sc::metric_values, py::arg("metrics"),
        "The metrics as numbers, in metric_names() order.");

  py::class_<sc::RunRecord>(m, "RunRecord", "The record of one run.")
      .def_readonly("index", &sc::RunRecord::index, "run index k (its draws depend on seed, k)")
      .def_readonly("status", &sc::RunRecord::status)
      .def_readonly("reason", &sc::RunRecord::reason)
      .def_readonly("cvode_flag", &sc::RunRecord::cvode_flag)
      .def_readonly("failure_time", &sc::RunRecord::failure_time, "[s]")
      .def_readonly("drawn", &sc::RunRecord::drawn, "the run's value of each dispersion")
      .def_readonly("has_metrics", &sc::RunRecord::has_metrics)
      .def_readonly("metrics", &sc::RunRecord::metrics)
      .def_property_readonly(
          "envelope",
          [](const sc::RunRecord& r) {
            const auto n = static_cast<py::ssize_t>(r.envelope.size());
            const py::ssize_t q = sc::kEnvelopeCount;
            if (n % q != 0)
              throw std::invalid_argument("RunRecord.envelope: " + std::to_string(n) +
                                          " values, not a multiple of " + std::to_string(q));
            py::array_t<float> a({q, q > 0 ? n / q : 0});
            std::copy(r.envelope.begin(), r.envelope.end(), a.mutable_data());
            return a;
          },
          "theta [deg], felt delta [deg], max |eta_n| at each envelope time (3 x times)")
      .def("completed", &sc::RunRecord::completed);

  py::class_<sc::CampaignResult>(m, "CampaignResult", "The finished runs of a campaign.")
      .def_readonly("scenario", &sc::CampaignResult::scenario)
      .def_readonly("seed", &sc::CampaignResult::seed)
      .def_readonly("dispersed", &sc::CampaignResult::dispersed)
      .def_readonly("dispersions", &sc::CampaignResult::dispersions)
      .def_readonly("requested", &sc::CampaignResult::requested)
      .def_readonly("partial", &sc::CampaignResult::partial,
                    "stopped (Ctrl-C) before every requested run finished")
      .def_readonly("records", &sc::CampaignResult::records, "by increasing index")
      .def_readonly("envelope_times", &sc::CampaignResult::envelope_times, "[s]")
      .def_readonly("wall_s", &sc::CampaignResult::wall_s, "[s]");

  py::class_<sc::SampleStatistics>(m, "SampleStatistics", "Statistics of one metric.")
      .def_readonly("count", &sc::SampleStatistics::count)
      .def_readonly("missing", &sc::SampleStatistics::missing)
      .def_readonly("mean", &sc::SampleStatistics::mean)
      .def_readonly("sd", &sc::SampleStatistics::sd)
      .def_readonly("min", &sc::SampleStatistics::min)
      .def_readonly("max", &sc::SampleStatistics::max)
      .def_property_readonly("percentiles", [](const sc::SampleStatistics& s) {
        py::dict d;
        for (std::size_t p = 0; p < std::size(sc::kPercentiles); ++p)
          d[py::float_(sc::kPercentiles[p])] = s.percentiles[p];
        return d;
      });
  py::class_<sc::MetricSummary>(m, "MetricSummary", "One metric over the completed runs.")
      .def_readonly("name", &sc::MetricSummary::name)
      .def_readonly("stats", &sc::MetricSummary::stats)
      .def_readonly("worst", &sc::MetricSummary::worst, "indices of the largest |value|")
      .def_readonly("most_influential", &sc::MetricSummary::most_influential)
      .def_readonly("rank_correlation", &sc::MetricSummary::rank_correlation);
  py::class_<sc::EnvelopeBands>(m, "EnvelopeBands", "Percentile bands of one envelope quantity.")
      .def_readonly("quantity", &sc::EnvelopeBands::quantity)
      .def_readonly("band", &sc::EnvelopeBands::band,
                    "band[p][i]: percentile p (of the summary's percentiles) at time i")
      .def_readonly("count", &sc::EnvelopeBands::count, "runs with a value at each time");
  py::class_<sc::CampaignSummary>(m, "CampaignSummary", "summarize(result).")
      .def_readonly("requested", &sc::CampaignSummary::requested)
      .def_readonly("finished", &sc::CampaignSummary::finished)
      .def_readonly("completed", &sc::CampaignSummary::completed)
      .def_readonly("partial", &sc::CampaignSummary::partial)
      .def_property_readonly("status_counts", &status_counts, "{status name: runs}")
      .def_readonly("metrics", &sc::CampaignSummary::metrics)
      .def_readonly("sensitivity", &sc::CampaignSummary::sensitivity,
                    "Spearman rank correlations: dispersed parameters x metrics")
      .def_readonly("envelope_times", &sc::CampaignSummary::envelope_times)
      .def_readonly("envelopes", &sc::CampaignSummary::envelopes,
                    "EnvelopeBands of each envelope quantity")
      .def_property_readonly("failures", [](const sc::CampaignSummary& s) {
        py::list l;
        for (const auto& f : s.failures) l.append(py::make_tuple(f.index, f.status, f.reason));
        return l;
      });

  m.def(
      "run_campaign",
      [](const sc::Scenario& s, const sc::DispersionSpec& spec, long runs, std::uint64_t seed,
         std::vector<std::uint64_t> indices, int threads, bool envelopes,
         const py::object& progress) {
        sc::CampaignOptions o;
        o.runs = runs;
        o.seed = seed;
        o.indices = std::move(indices);
        o.threads = threads;
        o.envelopes = envelopes;
        if (!progress.is_none()) {
          const PyHandle fn(progress.ptr());
          o.progress = [fn](const sc::Progress& p) {
            py::gil_scoped_acquire gil;
            py::handle(fn.get())(p.done, p.total, p.elapsed_s, p.final);
          };
        }
        sc::validate_campaign(s, spec, o);
        SigintScope sigint;  // Ctrl-C: no new run starts, the result is partial
        o.stop = sigint.stop();
        sc::CampaignResult r;
        {
          const GilRelease release;
          r = sc::run_campaign(s, spec, o);
        }
        if (sigint.interrupted()) {
          sigint.reported();
          py::object k = py::reinterpret_steal<py::object>(PyObject_CallFunction(
              PyExc_KeyboardInterrupt, "s",
              "slosh: run_campaign() interrupted by Ctrl-C (SIGINT); the finished runs are "
              ".partial"));
          if (!k) throw py::error_already_set();
          k.attr("partial") = py::cast(std::move(r));
          PyErr_SetObject(PyExc_KeyboardInterrupt, k.ptr());
          throw py::error_already_set();
        }
        return r;
      },
      py::arg("scenario"), py::arg("spec"), py::kw_only(), py::arg("runs") = 0, py::arg("seed") = 0,
      py::arg("indices") = std::vector<std::uint64_t>{}, py::arg("threads") = 0,
      py::arg("envelopes") = true, py::arg("progress") = py::none(),
      "Flies runs 0 .. runs - 1 (or `indices`) on `threads` threads (0: every core) with the "
      "GIL released; progress(done, total, elapsed_s, final) is called about every 0.5 s. "
      "Ctrl-C starts no new run and raises KeyboardInterrupt with the finished runs as "
      ".partial.");
  m.def(
      "run_one",
      [](const sc::Scenario& s, const sc::DispersionSpec& spec, std::uint64_t seed,
         std::uint64_t index) {
        Trajectory tr;
        sc::RunRecord rec;
        {
          const GilRelease release;
          rec = sc::run_one(s, spec, seed, index, true, &tr);
        }
        return py::make_tuple(rec, PyTrajectory(std::move(tr)));
      },
      py::arg("scenario"), py::arg("spec"), py::arg("seed"), py::arg("index"),
      "Run `index` of a campaign: (RunRecord, its Trajectory).");
  m.def("summarize", &sc::summarize, py::arg("result"),
        "Statistics, status counts, worst runs, sensitivities and envelope bands.");
  m.def(
      "write_results",
      [](const std::filesystem::path& dir, const sc::CampaignResult& r,
         const sc::CampaignSummary& s,
         const std::string& description) { sc::write_results(dir, r, s, description); },
      py::arg("dir"), py::arg("result"), py::arg("summary"), py::arg("description") = "",
      "Writes runs.csv, summary.json, sensitivity.csv and envelopes.csv (slosh_campaign's files) "
      "into dir, as one set.");

  // The campaign's building blocks (statistics, random numbers, verdicts), as C++ has them.
  m.attr("ENVELOPE_COUNT") = sc::kEnvelopeCount;
  m.attr("WORST_RUNS") = sc::kWorstRuns;
  m.attr("RUN_STATUS_COUNT") = sc::kRunStatusCount;
  m.attr("MAX_RESOLVED_ENERGY_RESIDUAL") = sc::kMaxResolvedEnergyResidual;
  m.attr("DAMPING_SCALE") = std::string(sc::kDampingScale);
  m.def("normal_cdf", &sc::normal_cdf, py::arg("x"), "the standard normal CDF");
  m.def("normal_quantile", &sc::normal_quantile, py::arg("p"),
        "the standard normal quantile, p in (0, 1) (Acklam's rational approximation, refined)");
  m.def(
      "percentile_sorted",
      [](const Vec<"sorted">& v, double p) {
        return sc::percentile_sorted(std::span<const double>(v.value.data(), v.value.size()), p);
      },
      py::arg("sorted"), py::arg("p"), "percentile p [%] of sorted values (linear interpolation)");
  m.def(
      "sample_statistics",
      [](const Vec<"values">& v) {
        return sc::sample_statistics(std::span<const double>(v.value.data(), v.value.size()));
      },
      py::arg("values"), "SampleStatistics of values (NaN and infinities counted as missing)");
  m.def(
      "ranks",
      [](const Vec<"values">& v) {
        return sc::ranks(std::span<const double>(v.value.data(), v.value.size()));
      },
      py::arg("values"), "1-based ranks, ties averaged");
  m.def(
      "rank_correlation",
      [](const Vec<"x">& x, const Vec<"y">& y) {
        return sc::rank_correlation(std::span<const double>(x.value.data(), x.value.size()),
                                    std::span<const double>(y.value.data(), y.value.size()));
      },
      py::arg("x"), py::arg("y"), "Spearman's rank correlation (NaN when undefined)");
  m.def("philox4x32", &sc::philox4x32, py::arg("counter"), py::arg("key"),
        "Philox-4x32-10 (Salmon et al. 2011): four 32-bit words of a counter and a key");
  m.def(
      "name_hash", [](const std::string& name) { return sc::name_hash(name); }, py::arg("name"),
      "FNV-1a 64-bit hash of a parameter name (its random stream)");
  m.def("unit_interval", &sc::unit_interval, py::arg("bits"),
        "a double in (0, 1) from 64 random bits");
  m.def("uniform01", &sc::uniform01, py::arg("seed"), py::arg("run"), py::arg("stream"),
        "the campaign's uniform draw of (seed, run, stream), in (0, 1)");
  m.def("scenario_output_times", &sc::scenario_output_times, py::arg("t_end"),
        "the built-in scenarios' output times up to t_end [s]");
  m.def("completed_status", &sc::completed_status, py::arg("metrics"), py::arg("burned_out"),
        "the RunStatus of a completed run from its metrics");
  m.def(
      "switch_interval", [](const PyTrajectory& t) { return sc::switch_interval(t.get()); },
      py::arg("trajectory"), "largest sample interval next to a switch of a flag [s]");
  py::class_<sc::VerdictTolerances>(m, "VerdictTolerances",
                                    "How closely a run and its check run must agree for its "
                                    "verdict to stand.")
      .def(py::init<>())
      .def_readwrite("relative", &sc::VerdictTolerances::relative)
      .def_readwrite("end_time", &sc::VerdictTolerances::end_time)
      .def_readwrite("duration", &sc::VerdictTolerances::duration, "[s]")
      .def_readwrite("angle_deg", &sc::VerdictTolerances::angle_deg, "[deg]")
      .def_readwrite("velocity", &sc::VerdictTolerances::velocity, "[m/s]")
      .def_readwrite("slosh", &sc::VerdictTolerances::slosh, "[m or rad]")
      .def_readwrite("moment", &sc::VerdictTolerances::moment, "[N m]")
      .def_readwrite("end_slosh", &sc::VerdictTolerances::end_slosh);
  m.def(
      "verdict_tolerances_for",
      [](const PyTrajectory& t, double slosh_bound) {
        return sc::verdict_tolerances_for(t.get(), slosh_bound);
      },
      py::arg("trajectory"), py::arg("slosh_bound") = std::numeric_limits<double>::infinity());
  m.def("verdict_difference", &sc::verdict_difference, py::arg("run"), py::arg("check"),
        py::arg("tolerances") = sc::VerdictTolerances{},
        "what differs between a run's and its check run's judged metrics ('' when they agree)");
  m.def("metrics_from_values", &sc::metrics_from_values, py::arg("values"),
        "RunMetrics from metric_values() order");
  m.def("check_parameters", &sc::check_parameters, py::arg("scenario"), py::arg("spec"),
        "ValidationError unless every dispersed parameter is one of the scenario's");
  m.def(
      "parameter_values",
      [](const sc::Scenario& s, const sc::DispersionSpec& spec, std::uint64_t seed,
         std::uint64_t index) {
        std::vector<double> drawn;
        std::vector<double> v = sc::parameter_values(s, spec, seed, index, drawn);
        return py::make_tuple(v, drawn);
      },
      py::arg("scenario"), py::arg("spec"), py::arg("seed"), py::arg("index"),
      "(the parameter values of run `index`, the draws in the spec's order)");
  py::class_<sc::Dispersion>(m, "Dispersion", "One dispersed parameter (DispersionSpec.items).")
      .def_readonly("parameter", &sc::Dispersion::parameter)
      .def_readonly("distribution", &sc::Dispersion::distribution);

  // slosh.spatial's campaign measures, AVUM scenario and vehicle files (here: they need the
  // campaign types and nlohmann-json, which this unit has).
  py::module_ spm = top.attr("spatial").cast<py::module_>();
  py::class_<spatial::CampaignMeasureOptions>(spm, "CampaignMeasureOptions",
                                              "The bounds and bands of the spatial measures.")
      .def(py::init([](double swing, double displacement, double pointing, double lateral) {
             spatial::CampaignMeasureOptions o{swing, displacement, pointing, lateral};
             spatial::validate(o);
             return o;
           }),
           py::arg("swing_bound") = 30.0 * std::numbers::pi / 180.0,
           py::arg("displacement_bound") = 0.5,
           py::arg("pointing_tolerance") = 0.1 * std::numbers::pi / 180.0,
           py::arg("lateral_velocity_tolerance") = 0.1)
      .def_readwrite("swing_bound", &spatial::CampaignMeasureOptions::swing_bound,
                     "spherical pendulums' swing [rad], > 0")
      .def_readwrite("displacement_bound", &spatial::CampaignMeasureOptions::displacement_bound,
                     "2-D spring-masses' |s| [m], > 0")
      .def_readwrite("pointing_tolerance", &spatial::CampaignMeasureOptions::pointing_tolerance,
                     "band of the pointing error for settle_theta_s [rad]")
      .def_readwrite("lateral_velocity_tolerance",
                     &spatial::CampaignMeasureOptions::lateral_velocity_tolerance,
                     "band of |(v_y, v_z)| for settle_vz_s [m/s]")
      .def("validate", [](const spatial::CampaignMeasureOptions& o) { spatial::validate(o); });
  spm.def(
      "pointing_error", [](const Vec<"x">& x) { return spatial::pointing_error(x.value); },
      py::arg("x"), "angle of the body x axis from the reference x axis, roll aside [rad]");
  py::class_<spatial::CampaignMeasures>(spm, "CampaignMeasures",
                                        "The campaign metrics of a spatial trajectory (the "
                                        "pointing error as theta, |(v_y, v_z)| as v_z, the "
                                        "elements' excursion / bound as the slosh ratio).")
      .def(py::init<const spatial::Vehicle&, const spatial::CampaignMeasureOptions&,
                    std::vector<double>>(),
           py::arg("vehicle"), py::arg("options") = spatial::CampaignMeasureOptions{},
           py::arg("envelope_times") = std::vector<double>{})
      .def(
          "slosh_ratio",
          [](const spatial::CampaignMeasures& c, const Vec<"x">& x) {
            return c.slosh_ratio(x.value);
          },
          py::arg("x"), "max over the elements of excursion / bound [1]")
      .def(
          "metrics",
          [](const spatial::CampaignMeasures& c, const PyTrajectory& tr) {
            return c.metrics(tr.get());
          },
          py::arg("trajectory"), "the RunMetrics of a spatial run's trajectory");
  auto avum = py::class_<spatial::AvumScenarioOptions>(spm, "AvumScenarioOptions",
                                                       "Options of avum_scenario().");
  py::enum_<spatial::AvumScenarioOptions::Law>(avum, "Law")
      .value("PD", spatial::AvumScenarioOptions::Law::kPd, "the per-axis PD ('spatial_avum')")
      .value("PID", spatial::AvumScenarioOptions::Law::kPid,
             "the per-axis PID with the integrals in the plant ('spatial_avum_pid')");
  avum.def(py::init<>())
      .def_readwrite("vehicle", &spatial::AvumScenarioOptions::vehicle, "the nominal AvumOptions")
      .def_readwrite("measures", &spatial::AvumScenarioOptions::measures)
      .def_readwrite("law", &spatial::AvumScenarioOptions::law)
      .def_readwrite("tuning", &spatial::AvumScenarioOptions::tuning,
                     "PdAttitude.Tuning of the PD law")
      .def_readwrite("pid_tuning", &spatial::AvumScenarioOptions::pid_tuning,
                     "PidAttitude.Tuning of the PID law");
  spm.def("avum_scenario", &spatial::avum_scenario, py::arg("options") = sc::ScenarioOptions{},
          py::arg("avum") = spatial::AvumScenarioOptions{},
          "The dispersed 3-D AVUM campaign scenario (slosh.campaign.Scenario; "
          "slosh.campaign.scenario('spatial_avum') is its default).");
  spm.def("parse_vehicle_json", &spatial::parse_vehicle_json, py::arg("text"),
          py::arg("source") = "<string>",
          "A Vehicle from a JSON document (format: include/slosh/spatial/vehicle_json.hpp); "
          "ValidationError naming the field");
  spm.def("read_vehicle_file", &spatial::read_vehicle_file, py::arg("path"),
          "A Vehicle from a JSON file (e.g. examples/spatial/avum_3d.json)");
}

}  // namespace slosh::python
