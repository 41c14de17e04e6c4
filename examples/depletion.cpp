// SPDX-License-Identifier: MIT
// Propellant depletion over the burn (issue #14, docs/reproduction.md "Propellant depletion"):
// the Vega AVUM two-mass case (thesis Table 3.1) and the pendulum case (Table 4.1), each with an
// upright flat-bottomed cylindrical tank chosen so that its derived first mode matches the table
// at t = 0, flown twice with the same controller: with the thesis's constant-mass assumption
// (the same tank, no flow) and with the propellant draining at q = F / (I_sp g0) until burn-out.
//
// The thesis gives no tank and no specific impulse; every assumed number is printed, written to
// depletion_results.csv and documented:
//   * two-mass: h/R from the slosh-mass fraction m_1/m_F = 2 tanh(xi h/R) / (xi (xi^2-1) h/R),
//     R from omega_1^2 = (a/R) xi tanh(xi h/R) at a = F/(m + m_F), rho from m_F = rho pi R^2 h
//     (m_F = m_0 + m_1 + m_2 of the table), the bottom placed so that mode 1 sits at L_1;
//   * pendulum: the table has no fixed mass (no real tank gives that): l_1 = 1/lambda_1 = 0.2 m
//     and m_1 = 100 kg at a chosen h/R (--pendulum-h-over-r, 1), the hinge at b = 0; the fixed
//     part the tank then has is carved out of the table's 600 kg rigid body, so that the
//     vehicle's mass, mass centre and pitch inertia at t = 0 are the table's;
//   * both tanks: length L = 2 |x_bottom| (the body origin, "the tank centre" of the thesis, is
//     the tank's geometric centre), damping ratios from the table at t = 0, I_sp 315 s (--isp),
//     unusable residual 2 % of the load (--residual-fraction), jet damping on.
//
// Runs (file stem depletion_<case>_<controller>_<constant|depleting|scheduled>):
//   depletion_two_mass_lyapunov_{constant,depleting}  our limited tuning of the corrected
//       Lyapunov law (the two_mass_lyapunov "limited" run: physical plant, 5 deg / 300 N m),
//       its input map (ExactInversion) on the tank's vehicle at t = 0 (the constant-mass
//       assumption);
//   depletion_two_mass_lyapunov_scheduled  the same law with the input map on the vehicle at
//       the current liquid mass (depletion-aware; --no-scheduled leaves it out);
//   depletion_pendulum_lqr_{constant,depleting}  the section 4.2.1 thesis LQR (Q = I,
//       R = diag(10, 0.01), designed on the Table 4.1 vehicle: the thesis's K; --pendulum-design
//       tank designs it on the tank's vehicle at t = 0) with the same limits;
//   (--controller none|all adds the open-loop runs depletion_<case>_none_*).
// The depleting runs stop at burn-out (DepletingVehicle::burnout_event()); every run stops when
// |theta| reaches 90 deg (attitude lost), as the printed-law runs of two_mass_lyapunov do.
// Each writes <run>.csv (+ .meta.json): t, the state (the liquid mass propellant_mass last),
// delta, M, delta_cmd, M_cmd, saturated, infeasible, the controller's columns, then omega_n,
// m_n, fill_height, total_mass, mass_centre, pitch_inertia, a_x, slosh_out_of_bounds; plus
// summary_depletion.csv and depletion_results.csv (key,value: geometry, burn-out, checks).
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common.hpp"
#include "mass_spring_lyapunov.hpp"  // limited_mass_spring_gains()
#include "slosh/control/lqr_policy.hpp"
#include "slosh/core/files.hpp"
#include "slosh/sample_models.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/depletion.hpp"
#include "slosh/version.hpp"

namespace se = slosh::examples;
namespace tk = slosh::tanks;
using namespace slosh;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTableSamples = 257;  ///< PropellantTable samples over [min_mass, m_F0] (its default)
/// Highest vacuum I_sp of storable bipropellants (NTO/MMH, NTO/UDMH engines) [s], for reports.
constexpr double kStorableIspMax = 340.0;

/// The program's options beyond the common ones.
struct Options {
  se::CommonOptions common;
  std::vector<std::string> cases{"all"};
  double isp = 315.0;                     ///< --isp [s]
  double residual_fraction = 0.02;        ///< --residual-fraction: unusable residual / m_F0
  double pendulum_h_over_r = 1.0;         ///< --pendulum-h-over-r
  bool no_jet_damping = false;            ///< --no-jet-damping
  std::string pendulum_design = "table";  ///< --pendulum-design: table or tank
  bool scheduled = true;  ///< the depletion-aware two-mass run (--no-scheduled: off)
};

/// Root of a monotonic f on [lo, hi] by bisection (to rounding).
template <class F>
double bisect(F&& f, double lo, double hi) {
  const double flo = f(lo);
  if (!(flo * f(hi) < 0.0)) throw std::runtime_error("bisect: no sign change");
  for (int i = 0; i < 200 && hi - lo > 4e-16 * std::abs(hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0.0) == (flo < 0.0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The chosen cylinder and where it sits.
struct Tank {
  double R = 0, h = 0, L = 0, rho = 0, x_bottom = 0, m_F0 = 0;
};

/// What a case needs for its report.
struct CaseSetup {
  Tank tank;
  double residual = 0, h_over_r = 0;
  std::vector<double> zeta;
};

/// One finished run with its plant's derived columns.
struct DepletionRun {
  se::Run run;
  std::vector<std::string> derived_names;
  std::vector<Eigen::VectorXd> derived;  ///< per sample
  long nonfinite = 0;                    ///< non-finite values in the state and derived columns
};

/// The derived columns of a trajectory of `plant`: omega_n, m_n, fill height, total mass, mass
/// centre, pitch inertia, axial acceleration.
template <class Element, int N>
void derive(const tk::DepletingVehicle<Element, N>& plant, DepletionRun& d) {
  const Eigen::Index nm = plant.mode_count();
  d.derived_names.clear();
  for (Eigen::Index n = 0; n < nm; ++n) d.derived_names.push_back("omega_" + std::to_string(n + 1));
  for (Eigen::Index n = 0; n < nm; ++n) d.derived_names.push_back("m_" + std::to_string(n + 1));
  for (const char* c : {"fill_height", "total_mass", "mass_centre", "pitch_inertia", "a_x"})
    d.derived_names.emplace_back(c);
  const Trajectory& tr = d.run.traj;
  const tk::PropellantTable& table = plant.table();
  d.derived.clear();
  d.nonfinite = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const double m = tr.x[k](plant.mass_index());
    const auto mp = plant.mass_properties(m);
    Eigen::VectorXd v(static_cast<Eigen::Index>(d.derived_names.size()));
    Eigen::Index i = 0;
    for (Eigen::Index n = 0; n < nm; ++n)
      v(i++) = std::sqrt(mp.acceleration * table.mode(static_cast<int>(n), m).lambda);
    for (Eigen::Index n = 0; n < nm; ++n) v(i++) = table.mode(static_cast<int>(n), m).mass;
    v(i++) = table.height(m);
    v(i++) = mp.total_mass;
    v(i++) = mp.mass_centre;
    v(i++) = mp.pitch_inertia;
    v(i++) = mp.acceleration;
    d.nonfinite += (!v.array().isFinite()).count() + (!tr.x[k].array().isFinite()).count();
    d.derived.push_back(std::move(v));
  }
}

/// Writes <run>.csv (+ .meta.json): the trajectory with the controller's columns, the derived
/// columns and slosh_out_of_bounds.
void write_depletion_csv(const se::fs::path& dir, const DepletionRun& d, double rtol, double atol) {
  Trajectory t = d.run.traj;
  t.extra_names.insert(t.extra_names.end(), d.derived_names.begin(), d.derived_names.end());
  t.extra_names.push_back("slosh_out_of_bounds");
  for (std::size_t k = 0; k < t.size(); ++k) {
    PolicySample& p = t.policy[k];
    Eigen::VectorXd e(p.extra.size() + d.derived[k].size() + 1);
    e << p.extra, d.derived[k], t.slosh_out_of_bounds[k] ? 1.0 : 0.0;
    p.extra = std::move(e);
  }
  write_csv(
      (dir / (d.run.name + ".csv")).string(), t,
      CsvMetadata{
          .model = d.run.description, .status = se::run_status(d.run), .rtol = rtol, .atol = atol});
}

/// Peak |delta| [deg] over a run.
double peak_delta_deg(const Trajectory& tr) {
  double p = 0.0;
  for (const auto& s : tr.policy) p = std::max(p, std::abs(s.command.delta) / se::kDeg);
  return p;
}

/// Collects the runs of the program: CSV files, summary rows, verdicts, key values.
class Collector {
 public:
  explicit Collector(const se::CommonOptions& o) : o_(o) {}

  void add(const DepletionRun& d, double slosh_scale, double slosh_bound, const std::string& unit) {
    write_depletion_csv(o_.out_dir, d, o_.rtol, o_.atol);
    rows_.push_back(se::summarize(d.run, slosh_scale, slosh_bound, unit));
    verdicts_.push_back(se::verdict(d.run, rows_.back()));
    std::cout << "wrote " << (se::fs::path(o_.out_dir) / (d.run.name + ".csv")).string() << " ("
              << d.run.traj.size() << " samples)\n";
  }
  void finish() {
    if (rows_.empty()) return;
    se::write_summary_csv(o_.out_dir, "depletion", rows_);
    std::cout << "\nWhat each run achieves:\n";
    for (const auto& v : verdicts_) std::cout << v;
    std::vector<std::vector<std::string>> table{se::table_header()};
    for (const auto& r : rows_) table.push_back(se::table_row(r));
    std::cout << "\nSummary (depletion): values at the end of each run (the depleting runs end at "
                 "burn-out, a run also stops when |theta| reaches 90 deg); |eta| = largest slosh "
                 "coordinate\n";
    se::print_summary_table(std::cout, table);
  }
  std::vector<std::pair<std::string, double>> kv;

 private:
  const se::CommonOptions& o_;
  std::vector<se::SummaryRow> rows_;
  std::vector<std::string> verdicts_;
};

/// Prints a "thesis vs derived" table.
void print_comparison(const std::string& title,
                      const std::vector<std::array<std::string, 4>>& rows) {
  std::cout << title << "\n";
  std::vector<std::vector<std::string>> t{{"quantity", "thesis", "derived tank", "note"}};
  for (const auto& r : rows) t.push_back({r[0], r[1], r[2], r[3]});
  se::print_summary_table(std::cout, t);
}

std::string num(double v, int digits = 6) { return se::fmt(v, digits); }

/// The analytic burn-out time and whether the load lasts a burn.
struct BurnBudget {
  double q = 0, usable = 0, burnout = 0, total_time = 0, need_mass = 0, need_isp = 0;
  bool lasts = false;
};
BurnBudget budget(double F, double isp, double m_F0, double residual, double burn) {
  BurnBudget b;
  b.q = F / (isp * tk::kStandardGravity);
  b.usable = m_F0 - residual;
  b.burnout = b.usable / b.q;
  b.total_time = m_F0 / b.q;
  b.need_mass = b.q * burn + residual;
  b.need_isp = F * burn / (b.usable * tk::kStandardGravity);
  b.lasts = b.burnout >= burn;
  return b;
}

void print_budget(const std::string& what, double F, double isp, const CaseSetup& c, double burn,
                  const BurnBudget& b) {
  const double m_F0 = c.tank.m_F0;
  std::cout << "Does the fuel of " << what << " last the thesis's " << burn
            << " s burn at F = " << F << " N and I_sp = " << isp << " s?\n"
            << "  q = F / (I_sp g0) = " << num(b.q) << " kg/s; m_F0 = " << num(m_F0)
            << " kg lasts m_F0 / q = " << num(b.total_time, 5) << " s, the usable " << num(b.usable)
            << " kg (residual " << num(c.residual, 4) << " kg) " << num(b.burnout, 5) << " s -> "
            << (b.lasts ? "YES" : "NO") << ".\n";
  if (!b.lasts)
    std::cout << "  " << burn << " s at this thrust would need " << num(b.need_mass, 5)
              << " kg loaded (" << num(b.need_mass / m_F0, 3)
              << " x), or I_sp >= " << num(b.need_isp, 4) << " s with this load"
              << (b.need_isp > kStorableIspMax ? " (more than storable bipropellants give, about " +
                                                     num(kStorableIspMax) + " s at most)"
                                               : std::string())
              << ".\n";
  const Tank& t = c.tank;
  const double m_low = t.rho * kPi * t.R * t.R * tk::EquivalentModel::kLowFillRatio * t.R;
  std::cout << "  the fill falls below h/R = " << tk::EquivalentModel::kLowFillRatio
            << " (m_F = " << num(m_low, 4) << " kg) at t = " << num((m_F0 - m_low) / b.q, 4)
            << " s: beyond it the linear slosh model is outside its fill range (low fill)\n";
}

/// Flies the constant-mass and depleting runs of one case with `policy` (written for the
/// vehicle's state), and, when `scheduled` is given, a third run on the depleting plant with
/// that policy (written for the plant's whole state, liquid mass included); adds them to `out`
/// and the key values; returns the runs' names.
template <class Element, int N, class P, class Q = std::nullptr_t>
std::vector<std::string> fly(const std::string& stem, const std::string& description,
                             const tk::DepletingVehicle<Element, N>& constant,
                             const tk::DepletingVehicle<Element, N>& depleting, const P& policy,
                             const Eigen::VectorXd& x0v, double m_F0, const se::CommonOptions& o,
                             double slosh_scale, const std::string& unit, double slosh_bound,
                             const BurnBudget& b, const std::string& key, Collector& out,
                             const Q* scheduled = nullptr,
                             const std::string& scheduled_description = "") {
  // slosh_scale: state units to reported ones (1/kDeg for pendulum angles); slosh_bound in the
  // reported units.
  // Events: the burn-out (depleting runs, first) and the loss of attitude, |theta| = 90 deg,
  // where a run stops as the printed-law runs of two_mass_lyapunov do.
  const EventFunction attitude = [](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return std::numbers::pi / 2 - std::abs(x(state_index::kTheta));
  };
  SimulationOptions sim = se::simulation_options(o, 1.0);
  sim.slosh_bound = slosh_bound / slosh_scale;
  SimulationOptions sim_burn = sim;
  sim.events = {attitude};
  sim_burn.events = {depleting.burnout_event(), attitude};
  std::vector<DepletionRun> runs(2);
  std::vector<std::string> headings{"constant mass", "depleting"};
  const auto lost = [](DepletionRun& d, std::size_t event) {
    for (const auto& e : d.run.traj.root_events)
      if (event < e.directions.size() && e.directions[event] != 0)
        d.run.stop_note = "|theta| reached 90 deg: attitude lost";
  };
  const auto burned = [&](DepletionRun& d) {
    const tk::DepletionStatus st = tk::depletion_status(depleting, d.run.traj);
    if (st.burned_out)
      d.run.stop_note =
          "burn-out: the usable propellant is gone (m_F = " + se::fmt(st.final_mass, 6) + " kg)";
    lost(d, 1);
    derive(depleting, d);
  };
  // Each run is flown again at a 10x tighter tolerance: its verdict (burn-out or loss of
  // attitude and when, slosh, actuators) stands only if the check run agrees (se::check_verdict).
  const auto check = [&](DepletionRun& d, const Trajectory& tighter) {
    se::check_verdict(d.run, tighter, sim.slosh_bound);
  };
  {
    const tk::OnDepletingVehicle<Element, N, P> pol(constant, policy);
    const auto fly_c = [&](const SimulationOptions& s) {
      return simulate(constant, pol, constant.initial_state(x0v, m_F0), s);
    };
    runs[0].run = se::Run{stem + "_constant",
                          "physical",
                          description + "; constant mass (the tank at t = 0, no flow)",
                          fly_c(sim),
                          "",
                          ""};
    lost(runs[0], 0);
    derive(constant, runs[0]);
    check(runs[0], fly_c(tighter_tolerances(sim)));
  }
  {
    const tk::OnDepletingVehicle<Element, N, P> pol(depleting, policy);
    const auto fly_d = [&](const SimulationOptions& s) {
      return simulate(depleting, pol, depleting.initial_state(x0v, m_F0), s);
    };
    runs[1].run = se::Run{stem + "_depleting",
                          "physical",
                          description + "; depleting, " + depleting.flow().description(),
                          fly_d(sim_burn),
                          "",
                          ""};
    burned(runs[1]);
    check(runs[1], fly_d(tighter_tolerances(sim_burn)));
  }
  if constexpr (!std::is_same_v<Q, std::nullptr_t>) {
    if (scheduled != nullptr) {
      runs.emplace_back();
      headings.emplace_back("depleting, scheduled");
      const auto fly_s = [&](const SimulationOptions& s) {
        return simulate(depleting, *scheduled, depleting.initial_state(x0v, m_F0), s);
      };
      runs[2].run =
          se::Run{stem + "_scheduled",
                  "physical",
                  scheduled_description + "; depleting, " + depleting.flow().description(),
                  fly_s(sim_burn),
                  "",
                  ""};
      burned(runs[2]);
      check(runs[2], fly_s(tighter_tolerances(sim_burn)));
    }
  }
  const double t_c = runs[0].run.traj.t.back();
  std::cout << "\n--- " << stem << ": constant mass vs depletion ---\n";
  std::vector<std::vector<std::string>> t{{""}};
  t[0].insert(t[0].end(), headings.begin(), headings.end());
  auto row = [&](const std::string& name, auto&& f) {
    std::vector<std::string> r{name};
    for (const DepletionRun& d : runs) r.push_back(f(d));
    t.push_back(std::move(r));
  };
  const Eigen::Index nm = constant.mode_count();
  const Eigen::Index mi = constant.mass_index();
  row("t reached [s]", [](const DepletionRun& d) { return num(d.run.traj.t.back(), 7); });
  row("liquid mass at the end [kg]",
      [&](const DepletionRun& d) { return num(d.run.traj.x.back()(mi), 6); });
  row("v_x [m/s]", [](const DepletionRun& d) { return num(d.run.traj.x.back()(0), 7); });
  row("v_z [m/s]", [](const DepletionRun& d) { return num(d.run.traj.x.back()(1), 4); });
  row("theta [deg]",
      [](const DepletionRun& d) { return num(d.run.traj.x.back()(2) / se::kDeg, 4); });
  row("theta_dot [deg/s]",
      [](const DepletionRun& d) { return num(d.run.traj.x.back()(3) / se::kDeg, 4); });
  for (Eigen::Index n = 0; n < nm; ++n) {
    const std::string c = unit == "deg" ? "psi_" : "s_";
    row(c + std::to_string(n + 1) + " at the end [" + unit + "]",
        [&](const DepletionRun& d) { return num(d.run.traj.x.back()(4 + n) * slosh_scale, 4); });
  }
  row("max |slosh| [" + unit + "]",
      [&](const DepletionRun& d) { return num(d.run.traj.max_abs_slosh * slosh_scale, 4); });
  row("beyond the slosh bound from [s]", [](const DepletionRun& d) {
    return std::isnan(d.run.traj.first_out_of_bounds_time)
               ? std::string("never")
               : num(d.run.traj.first_out_of_bounds_time, 4);
  });
  row("max |delta| [deg]",
      [](const DepletionRun& d) { return num(peak_delta_deg(d.run.traj), 4); });
  row("omega_1 at start / end [rad/s]", [](const DepletionRun& d) {
    return num(d.derived.front()(0), 4) + " / " + num(d.derived.back()(0), 4);
  });
  row("m_1 at start / end [kg]", [&](const DepletionRun& d) {
    return num(d.derived.front()(nm), 4) + " / " + num(d.derived.back()(nm), 4);
  });
  row("a_x at start / end [m/s^2]", [](const DepletionRun& d) {
    const auto& f = d.derived.front();
    const auto& l = d.derived.back();
    return num(f(f.size() - 1), 4) + " / " + num(l(l.size() - 1), 4);
  });
  row("energy residual (rel.)", [](const DepletionRun& d) {
    return num(d.run.traj.energy_balance.max_relative_residual, 2);
  });
  se::print_summary_table(std::cout, t);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const tk::DepletionStatus sd = tk::depletion_status(depleting, runs[k].run.traj);
    if (se::unresolved(runs[k].run)) {
      std::cout << runs[k].run.name << ": burn-out UNRESOLVED at this tolerance ("
                << se::run_status(runs[k].run).substr(12)
                << "); no verdict: rerun with a smaller --rtol/--atol\n";
      continue;
    }
    std::cout << runs[k].run.name << ": burn-out "
              << (sd.burned_out ? "at t = " + num(sd.burnout_time, 10) + " s"
                                : "NOT reached (" +
                                      (runs[k].run.stop_note.empty() ? std::string("--t-end")
                                                                     : runs[k].run.stop_note) +
                                      ", t = " + num(sd.final_time, 5) + " s)")
              << "; analytic (m_F0 - residual) / q = " << num(b.burnout, 10) << " s";
    if (sd.burned_out)
      std::cout << "; relative difference "
                << num(std::abs(sd.burnout_time - b.burnout) / b.burnout, 3);
    std::cout << "\n";
  }
  if (t_c < o.t_end * (1.0 - 1e-12) && !se::unresolved(runs[0].run))
    std::cout << "warning: the constant-mass run stopped at t = " << t_c << " s\n";

  out.kv.emplace_back(key + "_burnout_analytic_s", b.burnout);
  long nonfinite = 0;
  for (const DepletionRun& d : runs) nonfinite += d.nonfinite;
  out.kv.emplace_back(key + "_nonfinite", static_cast<double>(nonfinite));
  for (const DepletionRun& d : runs) {
    const std::string sfx = d.run.name.substr(stem.size());
    // An unresolved run has no verdict: its burn-out and attitude flags are NaN.
    const bool judged = !se::unresolved(d.run);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (&d != &runs[0]) {
      const tk::DepletionStatus sd = tk::depletion_status(depleting, d.run.traj);
      out.kv.emplace_back(key + sfx + "_burned_out", !judged ? nan : sd.burned_out ? 1.0 : 0.0);
      out.kv.emplace_back(
          key + sfx + "_burnout_time_s",
          sd.burned_out ? sd.burnout_time : std::numeric_limits<double>::quiet_NaN());
      out.kv.emplace_back(key + sfx + "_burnout_rel_error",
                          sd.burned_out ? std::abs(sd.burnout_time - b.burnout) / b.burnout
                                        : std::numeric_limits<double>::infinity());
      out.kv.emplace_back(key + sfx + "_final_mass_kg", sd.final_mass);
    }
    out.kv.emplace_back(key + sfx + "_attitude_lost",
                        !judged                                                      ? nan
                        : d.run.stop_note.find("attitude lost") != std::string::npos ? 1.0
                                                                                     : 0.0);
    out.kv.emplace_back(key + sfx + "_t_reached_s", d.run.traj.t.back());
    out.kv.emplace_back(key + sfx + "_peak_delta_deg", peak_delta_deg(d.run.traj));
    out.kv.emplace_back(key + sfx + "_peak_slosh", d.run.traj.max_abs_slosh * slosh_scale);
    out.kv.emplace_back(key + sfx + "_energy_residual",
                        d.run.traj.energy_balance.max_relative_residual);
    out.kv.emplace_back(key + sfx + "_final_theta_deg", d.run.traj.x.back()(2) / se::kDeg);
    out.kv.emplace_back(key + sfx + "_final_v_z", d.run.traj.x.back()(1));
    out.kv.emplace_back(key + sfx + "_final_omega_1", d.derived.back()(0));
  }
  std::vector<std::string> names;
  for (const DepletionRun& d : runs) {
    out.add(d, slosh_scale, slosh_bound, unit);
    names.push_back(d.run.name);
  }
  return names;
}

/// The limited Lyapunov law with its input map (ExactInversion) on the vehicle at the current
/// liquid mass (DepletingVehicle::vehicle_at): a depletion-aware controller, for comparison.
/// Written for the plant's whole state; the AD Jacobian treats the map's parameters as constants,
/// as the plant does.
class ScheduledActuated {
 public:
  ScheduledActuated(const tk::DepletingVehicle<MassSpringElement, 2>& plant,
                    MassSpringLyapunovGains gains, ActuatorLimits limits)
      : plant_(&plant), law_(gains, MassSpringLaw::kCorrected), limits_(limits) {}

  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    const auto v = vehicle(scalar_value(x(plant_->mass_index())));
    const ExactInversion act(v, law_, limits_, OnLimit::kSaturate);
    return act(t, plant_->vehicle_state(x));
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    const auto v = vehicle(x(plant_->mass_index()));
    const ExactInversion act(v, law_, limits_, OnLimit::kSaturate);
    return act.report(t, plant_->vehicle_state(x).eval());
  }
  std::vector<std::string> extra_names() const {
    const auto v = plant_->vehicle_at(plant_->table().max_mass());
    return ExactInversion(v, law_, limits_, OnLimit::kSaturate).extra_names();
  }

 private:
  // The integrator's iterates may stray a little beyond the table: its ends are used there.
  MassSpringVehicle<2> vehicle(double m) const {
    const tk::PropellantTable& tb = plant_->table();
    return plant_->vehicle_at(std::clamp(m, tb.min_mass(), tb.max_mass()));
  }
  const tk::DepletingVehicle<MassSpringElement, 2>* plant_;
  MassSpringLyapunov law_;
  ActuatorLimits limits_;
};

/// The first root of J1'(xi) = 0 (1.8411838).
double xi1() { return tk::bessel_j1_prime_zeros(1)[0]; }

/// Height z_1 of the first slosh mass above the bottom of a cylinder R, filled to h.
double z1_of(double R, double h) {
  const double xi = xi1();
  return h - 2.0 * R / xi * std::tanh(0.5 * xi * h / R);
}

void print_tank(const std::string& name, const CaseSetup& c, const std::string& how) {
  const Tank& t = c.tank;
  std::cout << "Tank of the " << name << " case (" << how << "):\n"
            << "  upright circular cylinder, flat bottom: radius R = " << num(t.R, 7)
            << " m, length L = " << num(t.L, 7)
            << " m (tank centre at the body origin: L = 2 |x_bottom|)\n"
            << "  bottom at body x_bottom = " << num(t.x_bottom, 7)
            << " m; fill at t = 0: h = " << num(t.h, 7) << " m, h/R = " << num(c.h_over_r, 7)
            << ", fill fraction h/L = " << num(t.h / t.L, 4) << "\n"
            << "  liquid density rho = " << num(t.rho, 6)
            << " kg/m^3; load m_F0 = rho pi R^2 h = " << num(t.m_F0, 7) << " kg; unusable residual "
            << num(c.residual, 5) << " kg (" << num(100.0 * c.residual / t.m_F0, 3)
            << " %, the burn-out mass)\n"
            << "  slosh damping ratios (from the table at t = 0):";
  for (double z : c.zeta) std::cout << " " << num(z, 4);
  std::cout << "\n  low fill (h/R < " << tk::EquivalentModel::kLowFillRatio
            << ", linear slosh theory degrades) below m_F = "
            << num(t.rho * kPi * t.R * t.R * tk::EquivalentModel::kLowFillRatio * t.R, 5)
            << " kg\n";
}

void tank_keys(Collector& out, const std::string& key, const CaseSetup& c) {
  const Tank& t = c.tank;
  for (const auto& [k, v] :
       std::vector<std::pair<std::string, double>>{{"_radius_m", t.R},
                                                   {"_length_m", t.L},
                                                   {"_fill_height_m", t.h},
                                                   {"_h_over_R", c.h_over_r},
                                                   {"_density_kg_m3", t.rho},
                                                   {"_x_bottom_m", t.x_bottom},
                                                   {"_m_F0_kg", t.m_F0},
                                                   {"_residual_kg", c.residual}})
    out.kv.emplace_back(key + k, v);
}

using TwoMassPlant = tk::DepletingVehicle<MassSpringElement, 2>;
using PendulumPlant = tk::DepletingVehicle<PendulumElement, 1>;

/// The two-mass case, set up (tank, plants) before anything is written.
struct TwoMassCase {
  presets::Preset<MassSpringParameters> preset = presets::avum_two_mass();
  CaseSetup c;
  std::optional<TwoMassPlant> constant, depleting;
};

/// Tank from Table 3.1: h/R from the slosh-mass fraction, R from omega_1, rho from the load,
/// the bottom placed so that mode 1 sits at L_1. Throws when the tank does not fit.
TwoMassCase setup_two_mass(const Options& opt) {
  TwoMassCase tc;
  const MassSpringParameters& P = tc.preset.parameters;
  const RigidBody& body = P.body;
  const MassSpringMode& t1 = P.modes[0];
  const double m_F0 = P.fixed.m0 + P.modes[0].m + P.modes[1].m;
  const double a0 = body.F / (body.m + m_F0);
  const double xi = xi1();
  const double fraction = t1.m / m_F0;
  const auto frac_of = [&](double r) {
    return 2.0 * std::tanh(xi * r) / (xi * (xi * xi - 1.0) * r);
  };
  CaseSetup& c = tc.c;
  c.h_over_r = bisect([&](double r) { return frac_of(r) - fraction; }, 1e-3, 50.0);
  const double lambda1 = t1.k / t1.m / a0;
  Tank& tank = c.tank;
  tank.R = xi * std::tanh(xi * c.h_over_r) / lambda1;
  tank.h = c.h_over_r * tank.R;
  tank.m_F0 = m_F0;
  tank.rho = m_F0 / (kPi * tank.R * tank.R * tank.h);
  tank.x_bottom = t1.L - z1_of(tank.R, tank.h);
  tank.L = -2.0 * tank.x_bottom;
  if (!(tank.L > tank.h))
    throw std::runtime_error("two-mass tank: L = 2 |x_bottom| = " + num(tank.L) +
                             " m does not hold the fill h = " + num(tank.h) + " m");
  c.residual = opt.residual_fraction * m_F0;
  for (const auto& md : P.modes) c.zeta.push_back(md.c / (2.0 * std::sqrt(md.k * md.m)));
  const tk::PropellantTable table = tk::PropellantTable::cylinder(
      tank.R, tank.L, tank.rho, 2, 0.5 * c.residual, m_F0, kTableSamples);
  const tk::DepletionOptions dopt{
      .residual_mass = c.residual, .jet_damping = !opt.no_jet_damping, .zeta = c.zeta};
  tc.constant.emplace(body, table, tk::PropellantFlow::constant(0.0), tank.x_bottom, dopt);
  tc.depleting.emplace(body, table, tk::PropellantFlow::engine(body.F, opt.isp), tank.x_bottom,
                       dopt);
  return tc;
}

/// Prints the two-mass tank against Table 3.1 and flies the runs.
std::vector<std::string> run_two_mass(const Options& opt, const TwoMassCase& tc, Collector& out) {
  const se::CommonOptions& o = opt.common;
  const MassSpringParameters& P = tc.preset.parameters;
  const RigidBody& body = P.body;
  const CaseSetup& c = tc.c;
  const double m_F0 = c.tank.m_F0;
  const TwoMassPlant& constant = *tc.constant;
  const TwoMassPlant& depleting = *tc.depleting;
  const MassSpringMode& t1 = P.modes[0];

  std::cout << "\n================ Case 1: Vega AVUM, two inner masses (thesis Table 3.1) "
               "================\n";
  print_tank("two-mass", c,
             "m_1/m_F = 2 tanh(xi h/R)/(xi (xi^2-1) h/R) fixes h/R, omega_1^2 = (a/R) xi "
             "tanh(xi h/R) at a = F/(m + m_F) fixes R, m_F = rho pi R^2 h fixes rho, mode 1 at "
             "L_1; dry body = the table's");
  const auto v0 = constant.vehicle_at(m_F0);
  const auto vt = make_vehicle<2>(P);
  const tk::MassProperties pt = tk::rest_mass_properties(vt), pd = tk::rest_mass_properties(v0);
  std::vector<std::array<std::string, 4>> rows;
  for (int n = 0; n < 2; ++n) {
    const MassSpringMode& a = P.modes[static_cast<std::size_t>(n)];
    const MassSpringMode& d = v0.mode(n);
    const std::string s = std::to_string(n + 1);
    const std::string note = n == 0 ? "matched" : "follows from the tank";
    rows.push_back({"m_" + s + " [kg]", num(a.m), num(d.m), note});
    rows.push_back(
        {"omega_" + s + " [rad/s]", num(std::sqrt(a.k / a.m)), num(std::sqrt(d.k / d.m)), note});
    rows.push_back({"k_" + s + " [N/m]", num(a.k), num(d.k), note});
    rows.push_back(
        {"L_" + s + " [m]", num(a.L), num(d.L), n == 0 ? "matched (tank placed)" : note});
    rows.push_back({"c_" + s + " [N s/m]", num(a.c), num(d.c), "same damping ratio"});
    rows.push_back({"I_" + s + " [kg m^2]", num(a.I), num(d.I), "point mass in potential flow"});
  }
  rows.push_back({"m_0 [kg]", num(P.fixed.m0), num(v0.fixed().m0), "m_F - m_1 - m_2"});
  rows.push_back({"L_0 [m]", num(P.fixed.L0), num(v0.fixed().L0), "liquid mass centre kept"});
  rows.push_back({"I_0 [kg m^2]", num(P.fixed.I0), num(v0.body().I - body.I),
                  "potential-flow I_0, added to the body's I"});
  rows.push_back(
      {"m_F [kg]", num(m_F0), num(constant.table().liquid(m_F0).liquid_mass), "matched"});
  rows.push_back({"total mass [kg]", num(pt.total_mass), num(pd.total_mass), ""});
  rows.push_back({"mass centre x [m]", num(pt.mass_centre, 4), num(pd.mass_centre, 4), ""});
  rows.push_back({"pitch inertia [kg m^2]", num(pt.pitch_inertia), num(pd.pitch_inertia),
                  "about the mass centre, slosh at rest"});
  rows.push_back({"a_x [m/s^2]", num(pt.acceleration), num(pd.acceleration), ""});
  print_comparison("Thesis (Table 3.1) vs derived tank at t = 0:", rows);

  const double burn = tc.preset.burn_time;
  const BurnBudget b = budget(body.F, opt.isp, m_F0, c.residual, burn);
  print_budget("Table 3.1 (m_0 + m_1 + m_2)", body.F, opt.isp, c, burn, b);
  tank_keys(out, "two_mass", c);
  out.kv.emplace_back("two_mass_q_kg_s", b.q);
  out.kv.emplace_back("two_mass_lasts_660", b.lasts ? 1.0 : 0.0);
  out.kv.emplace_back("two_mass_load_time_s", b.total_time);
  out.kv.emplace_back("two_mass_isp_needed_for_660_s", b.need_isp);
  out.kv.emplace_back("two_mass_omega_1_thesis", std::sqrt(t1.k / t1.m));
  out.kv.emplace_back("two_mass_omega_1_derived", std::sqrt(v0.mode(0).k / v0.mode(0).m));
  out.kv.emplace_back("two_mass_m_1_derived", v0.mode(0).m);
  out.kv.emplace_back("two_mass_L_1_derived", v0.mode(0).L);

  const ActuatorLimits limits = se::limits_of(o);
  validate(limits);
  const Eigen::VectorXd& x0 = tc.preset.x0;
  std::vector<std::string> names;
  if (o.controller == "none" || o.controller == "all") {
    const auto r =
        fly("depletion_two_mass_none", "open loop, delta = 0, M = 0", constant, depleting,
            FixedInputs{}, x0, m_F0, o, 1.0, "m", o.slosh_bound, b, "two_mass_none", out);
    names.insert(names.end(), r.begin(), r.end());
  }
  if (o.controller == "case" || o.controller == "all") {
    // The two_mass_lyapunov "limited" controller (chosen over mass_spring_lqr's LQR: it is the
    // library's controller, and its input map is a vehicle model evaluated in flight, which a
    // draining tank puts to the test); the map uses the tank's vehicle at t = 0.
    const MassSpringLyapunovGains g = se::limited_mass_spring_gains();
    const ExactInversion act(v0, MassSpringLyapunov(g, MassSpringLaw::kCorrected), limits,
                             OnLimit::kSaturate);
    const std::string law =
        "corrected Lyapunov law, our limited tuning (p1 = 8e-7, p2 = 50, p3 = 500, M1 = 1.5e-3, "
        "M2 = 300), |delta| <= " +
        se::fmt(o.gimbal_limit_deg) + " deg, |M| <= " + se::fmt(o.moment_limit) +
        " N m (saturate), input map of ";
    // For comparison: the same law with its input map on the vehicle at the current liquid mass.
    const ScheduledActuated scheduled(depleting, g, limits);
    const auto r = fly("depletion_two_mass_lyapunov", law + "the tank's vehicle at t = 0", constant,
                       depleting, act, x0, m_F0, o, 1.0, "m", o.slosh_bound, b, "two_mass", out,
                       opt.scheduled ? &scheduled : nullptr,
                       law + "the vehicle at the current liquid mass (depletion-aware)");
    names.insert(names.end(), r.begin(), r.end());
  }
  return names;
}

/// The pendulum case, set up before anything is written.
struct PendulumCase {
  presets::Preset<PendulumParameters> preset = presets::pendulum_table_4_1();
  CaseSetup c;
  RigidBody dry;
  double fixed_mass = 0, fixed_x = 0, fixed_inertia = 0;
  std::optional<PendulumPlant> constant, depleting;
};

/// Tank from Table 4.1 at the chosen h/R: l_1 = 1/lambda_1 and m_1 matched, the hinge at b; the
/// tank's fixed part carved out of the table's rigid body (600 kg, mass centre at x = -h1, I
/// about it), so that the vehicle at t = 0 has the table's mass, mass centre and pitch inertia;
/// the thruster stays at x = -(h1 + h2). Throws when the tank does not fit.
PendulumCase setup_pendulum(const Options& opt) {
  PendulumCase pc;
  const PendulumParameters& P = pc.preset.parameters;
  const RigidBody& tb = P.body;
  const PendulumMode& p1 = P.pendulums[0];
  const double xi = xi1();
  CaseSetup& c = pc.c;
  c.h_over_r = opt.pendulum_h_over_r;
  Tank& tank = c.tank;
  const double lambda1 = 1.0 / p1.a, th = std::tanh(xi * c.h_over_r);
  tank.R = xi * th / lambda1;
  tank.h = c.h_over_r * tank.R;
  tank.rho = p1.m * xi * (xi * xi - 1.0) / (2.0 * kPi * std::pow(tank.R, 3) * th);
  tank.m_F0 = tank.rho * kPi * tank.R * tank.R * tank.h;
  tank.x_bottom = p1.b - p1.a - z1_of(tank.R, tank.h);  // hinge z_1 + l_1 above the bottom
  tank.L = -2.0 * tank.x_bottom;
  if (!(tank.L > tank.h))
    throw std::runtime_error("--pendulum-h-over-r = " + num(c.h_over_r) +
                             ": the tank L = 2 |x_bottom| = " + num(tank.L) +
                             " m does not hold the fill h = " + num(tank.h) + " m");
  c.residual = opt.residual_fraction * tank.m_F0;
  const tk::EquivalentModel e0 = tk::cylinder_model(tank.R, tank.h, 1.0, tank.rho, 1);
  pc.fixed_mass = e0.fixed.mass;
  pc.fixed_x = tank.x_bottom + e0.fixed.position;
  pc.fixed_inertia = e0.fixed.inertia;
  const double m0 = pc.fixed_mass, x0 = pc.fixed_x;
  RigidBody& dry = pc.dry;
  dry = tb;
  dry.m = tb.m - m0;
  const double xd = (tb.m * (-tb.h1) - m0 * x0) / dry.m;
  dry.I = tb.I - pc.fixed_inertia - m0 * (x0 + tb.h1) * (x0 + tb.h1) -
          dry.m * (xd + tb.h1) * (xd + tb.h1);
  dry.h1 = -xd;
  dry.h2 = tb.h1 + tb.h2 - dry.h1;
  if (!(dry.m > 0.0) || !(dry.I > 0.0))
    throw std::runtime_error("--pendulum-h-over-r = " + num(c.h_over_r) +
                             ": the tank's fixed part (" + num(m0) +
                             " kg) does not fit in the table's rigid body");
  // epsilon = 2 zeta m omega l^2 equals the table's at t = 0 (omega = sqrt(a_x / l)).
  const double omega1 = std::sqrt(tb.F / (tb.m + p1.m) * lambda1);
  c.zeta = {p1.epsilon / (2.0 * p1.m * omega1 * p1.a * p1.a)};
  const tk::PropellantTable table = tk::PropellantTable::cylinder(
      tank.R, tank.L, tank.rho, 1, 0.5 * c.residual, tank.m_F0, kTableSamples);
  const tk::DepletionOptions dopt{
      .residual_mass = c.residual, .jet_damping = !opt.no_jet_damping, .zeta = c.zeta};
  pc.constant.emplace(dry, table, tk::PropellantFlow::constant(0.0), tank.x_bottom, dopt);
  pc.depleting.emplace(dry, table, tk::PropellantFlow::engine(dry.F, opt.isp), tank.x_bottom, dopt);
  return pc;
}

/// Prints the pendulum tank against Table 4.1 and flies the runs.
std::vector<std::string> run_pendulum(const Options& opt, const PendulumCase& pc,
                                      double pendulum_bound_deg, Collector& out) {
  const se::CommonOptions& o = opt.common;
  const PendulumParameters& P = pc.preset.parameters;
  const RigidBody& tb = P.body;
  const PendulumMode& p1 = P.pendulums[0];
  const CaseSetup& c = pc.c;
  const RigidBody& dry = pc.dry;
  const double m_F0 = c.tank.m_F0;
  const PendulumPlant& constant = *pc.constant;
  const PendulumPlant& depleting = *pc.depleting;

  std::cout << "\n================ Case 2: pendulum (thesis Table 4.1) ================\n";
  print_tank("pendulum", c,
             "l_1 = 1/lambda_1 = " + num(p1.a) + " m and m_1 = " + num(p1.m) +
                 " kg matched at the chosen h/R (--pendulum-h-over-r), hinge at b = " + num(p1.b) +
                 " m");
  std::cout << "  dry body: the table's rigid body (" << num(tb.m) << " kg, I = " << num(tb.I)
            << " kg m^2, h1 = " << num(tb.h1) << " m, h2 = " << num(tb.h2)
            << " m) less the tank's fixed part m_0 = " << num(pc.fixed_mass, 5)
            << " kg at x = " << num(pc.fixed_x, 4) << " m (I_0 = " << num(pc.fixed_inertia, 4)
            << " kg m^2):\n    m = " << num(dry.m, 6) << " kg, I = " << num(dry.I, 6)
            << " kg m^2, h1 = " << num(dry.h1, 5) << " m, h2 = " << num(dry.h2, 5)
            << " m (the thruster stays at x = " << num(-(dry.h1 + dry.h2), 4) << " m)\n";
  const auto v0 = constant.vehicle_at(m_F0);
  const auto vt = make_vehicle<1>(P);
  const tk::MassProperties pt = tk::rest_mass_properties(vt), pd = tk::rest_mass_properties(v0);
  const PendulumMode& d1 = v0.mode(0);
  const double a0 = pt.acceleration, ad = pd.acceleration;
  const auto alone = [](const PendulumMode& p, double a) {
    return std::sqrt(p.m * a * p.a / (p.m * p.a * p.a + p.I));
  };
  const std::vector<std::array<std::string, 4>> rows{
      {"m_1 [kg]", num(p1.m), num(d1.m), "matched"},
      {"l_1 = 1/lambda_1 [m]", num(p1.a), num(d1.a), "matched"},
      {"hinge b [m]", num(p1.b), num(d1.b + 0.0, 4), "matched (tank placed)"},
      {"sqrt(a_x / l_1) [rad/s]", num(std::sqrt(a0 / p1.a)), num(std::sqrt(ad / d1.a)),
       "point-pendulum frequency"},
      {"I_1 [kg m^2]", num(p1.I), num(d1.I), "point mass in potential flow"},
      {"pendulum alone, omega [rad/s]", num(alone(p1, a0)), num(alone(d1, ad)),
       "sqrt(m a_x l / (m l^2 + I_1))"},
      {"epsilon_1 [N m s/rad]", num(p1.epsilon), num(d1.epsilon), "same at t = 0"},
      {"m_0 [kg]", num(P.fixed.m0), num(v0.fixed().m0), "none in the table"},
      {"L_0 [m]", "-", num(v0.fixed().L0, 4), ""},
      {"m_F [kg]", num(p1.m), num(m_F0), "the table's liquid is m_1 alone"},
      {"rigid body m [kg]", num(tb.m), num(dry.m), "fixed part carved out"},
      {"total mass [kg]", num(pt.total_mass), num(pd.total_mass), ""},
      {"mass centre x [m]", num(pt.mass_centre, 4), num(pd.mass_centre, 4), ""},
      {"pitch inertia [kg m^2]", num(pt.pitch_inertia), num(pd.pitch_inertia),
       "about the mass centre, slosh at rest"},
      {"a_x [m/s^2]", num(a0), num(ad), ""}};
  print_comparison("Thesis (Table 4.1) vs derived tank at t = 0:", rows);

  const double burn = pc.preset.burn_time;
  const BurnBudget b = budget(dry.F, opt.isp, m_F0, c.residual, burn);
  print_budget("the pendulum tank (m_0 + m_1)", dry.F, opt.isp, c, burn, b);
  std::cout << "  (the table's liquid alone, m_1 = " << num(p1.m) << " kg, would last "
            << num(p1.m / b.q, 4) << " s)\n";
  tank_keys(out, "pendulum", c);
  out.kv.emplace_back("pendulum_q_kg_s", b.q);
  out.kv.emplace_back("pendulum_lasts_660", b.lasts ? 1.0 : 0.0);
  out.kv.emplace_back("pendulum_load_time_s", b.total_time);
  out.kv.emplace_back("pendulum_isp_needed_for_660_s", b.need_isp);
  out.kv.emplace_back("pendulum_dry_mass_kg", dry.m);
  out.kv.emplace_back("pendulum_dry_inertia_kg_m2", dry.I);
  out.kv.emplace_back("pendulum_dry_h1_m", dry.h1);
  out.kv.emplace_back("pendulum_fixed_mass_kg", pc.fixed_mass);
  out.kv.emplace_back("pendulum_hinge_derived_m", d1.b);
  out.kv.emplace_back("pendulum_length_derived_m", d1.a);
  out.kv.emplace_back("pendulum_m_1_derived", d1.m);
  out.kv.emplace_back("pendulum_total_mass_rel_diff",
                      std::abs(pd.total_mass - pt.total_mass) / pt.total_mass);
  out.kv.emplace_back("pendulum_mass_centre_diff_m", std::abs(pd.mass_centre - pt.mass_centre));
  out.kv.emplace_back("pendulum_pitch_inertia_rel_diff",
                      std::abs(pd.pitch_inertia - pt.pitch_inertia) / pt.pitch_inertia);

  const ActuatorLimits limits = se::limits_of(o);
  validate(limits);
  const double scale = 1.0 / se::kDeg;
  const Eigen::VectorXd& x0 = pc.preset.x0;
  std::vector<std::string> names;
  if (o.controller == "none" || o.controller == "all") {
    const auto r =
        fly("depletion_pendulum_none", "open loop, delta = 0, M = 0", constant, depleting,
            FixedInputs{}, x0, m_F0, o, scale, "deg", pendulum_bound_deg, b, "pendulum_none", out);
    names.insert(names.end(), r.begin(), r.end());
  }
  if (o.controller == "case" || o.controller == "all") {
    // The section 4.2.1 design (Q = I, R = diag(10, 0.01), at rest with v_x = 10000 m/s).
    const bool on_table = opt.pendulum_design == "table";
    const std::string on = on_table ? "the Table 4.1 vehicle" : "the tank's vehicle at t = 0";
    const LqrDesign d =
        on_table ? samples::pendulum_lqr_design(vt) : samples::pendulum_lqr_design(v0);
    se::print_matrix(
        std::cout,
        "Section 4.2.1 LQR (Q = I, R = diag(10, 0.01)) designed on " + on + ", K:", d.lqr.K, 6);
    std::cout << "  closed-loop poles at the design point:";
    for (Eigen::Index i = 0; i < d.lqr.closed_loop_poles.size(); ++i)
      std::cout << (i ? ", " : " ") << se::complex_str(d.lqr.closed_loop_poles(i), 4);
    std::cout << "\n";
    for (Eigen::Index r = 0; r < 2; ++r)
      for (Eigen::Index cc = 0; cc < 4; ++cc)
        out.kv.emplace_back("pendulum_K_" + std::to_string(r + 1) + "_" + std::to_string(cc + 1),
                            d.lqr.K(r, cc));
    const Limited<LqrPolicy> policy(LqrPolicy(d), limits);
    const auto r = fly("depletion_pendulum_lqr",
                       "section 4.2.1 LQR (Q = I, R = diag(10, 0.01)) designed on " + on +
                           ", |delta| <= " + se::fmt(o.gimbal_limit_deg) +
                           " deg, |M| <= " + se::fmt(o.moment_limit) + " N m",
                       constant, depleting, policy, x0, m_F0, o, scale, "deg", pendulum_bound_deg,
                       b, "pendulum", out);
    names.insert(names.end(), r.begin(), r.end());
  }
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Propellant depletion over the burn (issue #14): the AVUM two-mass case (Table 3.1) and the "
      "pendulum case (Table 4.1), each with a cylindrical tank whose first mode matches the table "
      "at t = 0, flown with the thesis's constant-mass assumption and with the propellant "
      "draining at q = F / (I_sp g0) until burn-out, side by side. Runs: "
      "depletion_two_mass_lyapunov_{constant,depleting}, "
      "depletion_pendulum_lqr_{constant,depleting}."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();  // no .tmp file left behind by Ctrl-C or a kill
  Options opt;
  double pendulum_bound = 30.0;
  se::add_common_options(app, opt.common, {"none", "case", "all"}, "case", 0.5, "m");
  app.add_option("--case", opt.cases, "cases to run: two_mass, pendulum (comma separated) or all")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"two_mass", "pendulum", "all"}));
  app.add_option("--isp", opt.isp,
                 "specific impulse I_sp [s] of the engine (315: a pressure-fed storable "
                 "bipropellant upper-stage engine, NTO/UDMH, the AVUM's own engine class)")
      ->capture_default_str()
      ->check(se::finite_number(0.0, 1e4, true));
  app.add_option("--residual-fraction", opt.residual_fraction,
                 "unusable residual (the burn-out mass) as a fraction of the initial load")
      ->capture_default_str()
      ->check(se::finite_number(1e-3, 0.5, false));
  app.add_option("--pendulum-h-over-r", opt.pendulum_h_over_r,
                 "fill depth over radius h/R of the pendulum case's tank at t = 0 (the density "
                 "that matches m_1 follows: 1715 kg/m^3 at 1, 1410 at 2)")
      ->capture_default_str()
      ->check(se::finite_number(0.8, 2.5, false));
  app.add_option("--pendulum-design", opt.pendulum_design,
                 "vehicle the pendulum LQR is designed on: table (the Table 4.1 vehicle: the "
                 "thesis's K, as pendulum_lqr) or tank (the tank's vehicle at t = 0)")
      ->capture_default_str()
      ->check(CLI::IsMember({"table", "tank"}));
  app.add_option("--pendulum-slosh-bound", pendulum_bound,
                 "model-validity bound on the pendulum angle [deg] (--slosh-bound is the "
                 "two-mass case's, in m)")
      ->capture_default_str()
      ->check(se::finite_number(0.0, se::kInf, true, true));
  app.add_flag("--no-jet-damping", opt.no_jet_damping,
               "leave out the jet-damping forces of the draining propellant");
  app.add_flag("!--no-scheduled", opt.scheduled,
               "leave out the two-mass run whose input map follows the liquid mass "
               "(depletion_two_mass_lyapunov_scheduled)");
  CLI11_PARSE(app, argc, argv);
  if (!se::check_common(opt.common)) return 2;
  const auto wants = [&](const std::string& c) {
    return std::find(opt.cases.begin(), opt.cases.end(), c) != opt.cases.end() ||
           std::find(opt.cases.begin(), opt.cases.end(), "all") != opt.cases.end();
  };

  return se::guarded([&] {
    std::cout.precision(6);
    const se::CommonOptions& o = opt.common;
    std::cout << "Propellant depletion (issue #14). Assumed numbers (the thesis gives none):\n"
              << "  I_sp = " << opt.isp << " s, g0 = " << tk::kStandardGravity
              << " m/s^2: q = F / (I_sp g0) (" << opt.isp
              << " s: a pressure-fed storable bipropellant engine, NTO/UDMH or NTO/MMH, the class "
                 "of the AVUM's own engine)\n"
              << "  unusable residual " << 100.0 * opt.residual_fraction
              << " % of the load: the burn-out event; jet damping "
              << (opt.no_jet_damping ? "off" : "on") << "; t_end = " << o.t_end
              << " s; slosh bounds " << o.slosh_bound << " m (two-mass), " << pendulum_bound
              << " deg (pendulum)\n";
    // The tanks and plants are set up (and refused, naming the problem) before the output
    // directory is made.
    std::optional<TwoMassCase> two_mass;
    std::optional<PendulumCase> pendulum;
    if (wants("two_mass")) two_mass = setup_two_mass(opt);
    if (wants("pendulum")) pendulum = setup_pendulum(opt);
    se::make_out_dir(o);
    Collector out(o);
    std::vector<std::string> plotted;
    if (two_mass) {
      const auto r = run_two_mass(opt, *two_mass, out);
      plotted.insert(plotted.end(), r.begin(), r.end());
    }
    if (pendulum) {
      const auto r = run_pendulum(opt, *pendulum, pendulum_bound, out);
      plotted.insert(plotted.end(), r.begin(), r.end());
    }
    se::write_key_values(se::fs::path(o.out_dir) / "depletion_results.csv", out.kv);
    out.finish();
    if (o.no_plots || plotted.empty()) return 0;
    if (!se::gnuplot_available()) {
      std::cout << "gnuplot not found: plots skipped (install gnuplot-nox)\n";
      return 0;
    }
    const bool ok =
        se::plot("depletion.gp", o.out_dir, plotted, {{"gimbal", se::fmt(o.gimbal_limit_deg, 10)}});
    if (ok) std::cout << "plots: depletion.gp -> " << o.out_dir << "/depletion_*.png\n";
    return ok ? 0 : 1;
  });
}
