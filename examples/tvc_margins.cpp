// SPDX-License-Identifier: MIT
// Stability margins of the attitude loop broken at the gimbal command, with the slosh modes in
// it and with the fuel frozen (FrozenFuel), for the library's controllers on the AVUM vehicles
// (docs/control.md, section 8). Case names of the frozen-fuel loops end in "_rigid".
//
// Writes into --out: margins.csv (one row per case: gain, phase, delay and disk margins,
// crossover frequencies, and why a margin is undefined), bode_<case>.csv (omega, Re L, Im L,
// |L| in dB, unwrapped phase in deg: Bode and Nichols data of the return ratio L) and
// poles_<case>.csv (closed-loop poles labelled rigid / slosh n with damping and |L| at the
// mode). Prints the margins table. The files (and the PNGs, with gnuplot) are one set
// (slosh::OutputSet): written into a staging folder in --out and moved into place together,
// replacing every file of the previous run tvc_margins owns (owned_files()); a failed write or a
// signal leaves the previous set and no temporary, and gnuplot is ended with the program.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <cstdlib>
#include "integer_option.hpp"
#include "plot_scripts.hpp"

#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/analysis/state_space_io.hpp"
#include "slosh/core/files.hpp"
#include "slosh/models/plants/frozen_fuel.hpp"
#include "slosh/sample_models.hpp"
#include "slosh/slosh.hpp"
#include "slosh/version.hpp"

namespace {

using namespace slosh;

struct Row {
  std::string name, description;
  LoopMargins m;
};

/// Margins of the same loop at other axial speeds along the burn (the policy unchanged: gains
/// and schedule as designed), one CSV row per speed.
template <class V, class P>
void along_burn(std::ostringstream& csv, const std::string& name, const V& vehicle, const P& policy,
                const Eigen::VectorXd& trim, double v_end, const MarginOptions& opt);

/// A value in the CSV files: the shortest decimal form that reads back to the same double
/// (17 significant digits at most, as everywhere else in the library's output); "" for NaN.
std::string num(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return detail::format_value(v);
}

/// A value on the console and in descriptions: 6 significant digits.
std::string brief(double v) {
  if (std::isnan(v)) return "undefined";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// A value in a case name, which names files (loop_<case>.m must run by name in MATLAB/Octave,
/// loop_<case>.py import in Python): the decimal point written as 'p', e.g. 0.5 -> "0p5".
std::string name_num(double v) {
  std::string s = brief(v);
  std::replace(s.begin(), s.end(), '.', 'p');
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

template <class V, class P>
Row analyse(const std::string& name, const std::string& description, const V& vehicle,
            const P& policy, const Eigen::VectorXd& x, const MarginOptions& opt,
            const std::filesystem::path& out) {
  const StateSpace broken = loop_at_actuator_state_space(vehicle, policy, x);
  const StateSpace L = loop_transfer(broken, InputChannel::kDelta);
  Row r{name, description, loop_margins(L, opt)};

  // Bode / Nichols data.
  const std::vector<double> w = log_frequency_grid(opt.omega_min, opt.omega_max, opt.points);
  const std::vector<Eigen::MatrixXcd> G = frequency_response(L, w);
  std::ostringstream bode;
  bode << "omega_rad_s,re_L,im_L,mag_dB,phase_deg\n";
  double phase = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::complex<double> l = G[k](0, 0);
    double p = std::arg(l);
    if (k > 0) p += 2.0 * std::numbers::pi * std::round((phase - p) / (2.0 * std::numbers::pi));
    phase = p;
    bode << num(w[k]) << ',' << num(l.real()) << ',' << num(l.imag()) << ','
         << num(20.0 * std::log10(std::abs(l))) << ',' << num(p * 180.0 / std::numbers::pi) << '\n';
  }
  detail::write_atomically(out / ("bode_" + name + ".csv"), bode.str());

  // Labelled closed-loop poles.
  std::ostringstream poles;
  poles << "re,im,frequency_rad_s,damping,mode,participation,loop_gain,stabilized\n";
  for (const LabelledPole& p : label_poles(closed_loop_state_space(vehicle, policy, x), &L)) {
    poles << num(p.value.real()) << ',' << num(p.value.imag()) << ',' << num(p.frequency) << ','
          << num(p.damping) << ',' << p.mode << ',' << num(p.participation) << ','
          << num(p.loop_gain) << ','
          << (std::isnan(p.loop_gain) ? "" : (p.gain_stabilized ? "gain" : "phase")) << '\n';
  }
  detail::write_atomically(out / ("poles_" + name + ".csv"), poles.str());
  write_state_space(L, out / ("loop_" + name));
  return r;
}

template <class V, class P>
void along_burn(std::ostringstream& csv, const std::string& name, const V& vehicle, const P& policy,
                const Eigen::VectorXd& trim, double v_end, const MarginOptions& opt) {
  const double v0 = trim(state_index::kVx);
  for (int k = 0; k <= 4; ++k) {
    Eigen::VectorXd x = trim;
    x(state_index::kVx) = v0 + (v_end - v0) * k / 4.0;
    const LoopMargins m = loop_margins(
        loop_transfer(loop_at_actuator_state_space(vehicle, policy, x), InputChannel::kDelta), opt);
    csv << name << ',' << num(x(state_index::kVx)) << ','
        << (m.classical_defined ? num(m.gain_margin) : "undefined") << ','
        << (m.classical_defined ? num(m.phase_margin_deg) : "undefined") << ','
        << num(m.phase_margin_omega) << ',' << (m.disk_defined ? num(m.disk_alpha) : "undefined")
        << '\n';
  }
}

/// Runs examples/plots/margins.gp on the Bode data in `staging` (the output set's staging
/// folder), the PNGs joining the set only when gnuplot made them all; false (and why) on
/// failure. gnuplot runs as a child the signal handler ends (slosh::run_child_process).
bool plot(const std::filesystem::path& staging, const std::vector<Row>& rows) {
  if (slosh::run_child_process({"gnuplot", "-e", "exit"}) != 0) {
    std::cout << "gnuplot not found: plots skipped\n";
    return true;
  }
  std::string runs;
  for (const Row& r : rows) runs += (runs.empty() ? "" : " ") + r.name;
  const std::filesystem::path tmp = staging / ".plots";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const int rc = slosh::run_child_process(
      {"gnuplot", "-e",
       "datadir='" + staging.string() + "'; outdir='" + tmp.string() + "'; runs='" + runs + "'",
       slosh::examples::plot_script("margins.gp", SLOSH_MARGINS_GP_DIR).string()});
  bool ok = rc == 0;
  for (const Row& r : rows) {
    for (const char* kind : {"bode_", "nichols_"}) {
      const auto png = tmp / (std::string(kind) + r.name + ".png");
      ok = ok && std::filesystem::exists(png) && std::filesystem::file_size(png) > 0;
    }
  }
  if (ok) {
    for (const auto& e : std::filesystem::directory_iterator(tmp))
      std::filesystem::rename(e.path(), staging / e.path().filename());
  }
  std::filesystem::remove_all(tmp);
  if (!ok)
    std::cerr << "error: gnuplot failed (exit status " << rc << "); the CSV files are complete\n";
  return ok;
}

/// The files tvc_margins owns in --out (slosh::OutputSet): every run replaces all of them, so
/// no case, plot or state-space export of an earlier run stays beside the new results.
const std::vector<std::string>& owned_files() {
  static const std::vector<std::string> owned = {"margins.csv",  "margins_along_burn.csv",
                                                 "bode_*.csv",   "poles_*.csv",
                                                 "loop_*.json",  "loop_*_[ABCD].csv",
                                                 "loop_*.m",     "loop_*.py",
                                                 "lqr_*.m",      "bode_*.png",
                                                 "nichols_*.png"};
  return owned;
}

/// Largest --points. The default grid is 1201 points, 200 per decade over 1e-3 to 1e3 rad/s.
/// 10^6 points are 1.7e5 per decade there, a relative step of 1.4e-5: a resonance of damping
/// ratio zeta is 2 zeta omega wide at half power, so this still puts points inside resonances
/// of zeta down to about 1e-5. Each point is a row in each of the 12 Bode CSV files (about 110
/// bytes: 1.3 GB at 10^6). More only fills the disk (10^8 points wrote 10.9 GB
/// in 10 minutes, issue #26).
constexpr long kMaxPoints = 1'000'000;

/// CLI11 check of --points: an integer in [2, kMaxPoints], in decimal or as 1e5; rewritten as a
/// plain integer for the conversion.
CLI::Validator points_check() {
  return slosh::examples::integer_in_range(2, kMaxPoints,
                                           "(the Bode grid; more only fills the disk)", 2);
}

/// The case with slosh, then the same controller on the same vehicle with its fuel frozen
/// (FrozenFuel: the slosh masses at rest, moving with the tank).
template <class V, class P>
void analyse_both(std::vector<Row>& rows, const std::string& name, const std::string& description,
                  const V& vehicle, const P& policy, const Eigen::VectorXd& x,
                  const MarginOptions& opt, const std::filesystem::path& out) {
  rows.push_back(analyse(name, description, vehicle, policy, x, opt, out));
  const FrozenFuel<V> rigid(vehicle);
  rows.push_back(analyse(name + "_rigid", description + ", fuel frozen (no slosh)", rigid,
                         OnFrozenFuel<V, P>(rigid, policy), Eigen::VectorXd(x.head(4)), opt, out));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stability margins of the TVC loop with slosh (docs/control.md, section 8)"};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  // SIGINT/SIGTERM/SIGHUP/SIGXFSZ: gnuplot ended, the staging folder removed, exit 128 + signal.
  slosh::remove_temporaries_on_signals();
  std::filesystem::path out = "results/margins";
  MarginOptions opt;
  app.add_option(
         "--out", out,
         "output directory (created). Each run replaces the set of files tvc_margins "
         "owns there (margins*.csv, bode_*, poles_*, nichols_*.png, loop_*, lqr_*) as a whole: "
         "a failed or interrupted run leaves the previous set complete, a finished one "
         "leaves nothing of it; other files are left alone")
      ->capture_default_str();
  app.add_option("--omega-min", opt.omega_min, "lowest frequency [rad/s]")->capture_default_str();
  app.add_option("--omega-max", opt.omega_max, "highest frequency [rad/s]")->capture_default_str();
  app.add_option("--points", opt.points,
                 "grid points (logarithmic), at most 1e6 (1.7e5 per decade over the default "
                 "range)")
      ->capture_default_str()
      ->check(points_check());
  bool no_plots = false;
  app.add_flag("--no-plots", no_plots, "write the CSV files only (no gnuplot)");
  CLI11_PARSE(app, argc, argv);
  // The burn's time scale: crossovers slower than 1 / 660 s are labelled, and the margins
  // within the burn are reported next to the LTI ones (the two presets burn 660 s).
  opt.time_scale = presets::avum_two_mass().burn_time;

  try {
    // Every file goes into the set's staging folder; commit() swaps it for the previous set.
    slosh::OutputSet set(out, "tvc_margins", owned_files());
    const std::filesystem::path final_out = out;
    out = set.staging();
    std::vector<Row> rows;

    // Section 4.2.1: the pendulum LQR at its design point (v_x = 10 000 m/s, all else 0).
    const auto pendulum = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
    const LqrDesign lqr_design = samples::pendulum_lqr_design(pendulum);
    const LqrPolicy lqr(lqr_design);
    {  // The design itself, for a cross-check of the gain (Octave's lqr(A, B, Q, R)).
      std::string m =
          "% slosh: the section 4.2.1 LQR design (samples::pendulum_lqr_design), SI units.\n"
          "% Model over theta, theta_dot, psi_1, psi_1_dot; inputs delta, M; u = -K x.\n";
      m += "A = " + detail::matrix_literal(lqr_design.model.A, true) + ";\n";
      m += "B = " + detail::matrix_literal(lqr_design.model.B, true) + ";\n";
      m += "Q = " + detail::matrix_literal(samples::pendulum_lqr_Q(), true) + ";\n";
      m += "R = " + detail::matrix_literal(samples::pendulum_lqr_R(), true) + ";\n";
      m += "K = " + detail::matrix_literal(lqr_design.lqr.K, true) + ";\n";
      detail::write_atomically(out / "lqr_pendulum_design.m", m);
    }
    analyse_both(rows, "pendulum_lqr", "pendulum LQR (4.2.1), Table 4.1, 1 pendulum", pendulum, lqr,
                 samples::pendulum_lqr_reference(), opt, out);

    const ExactInversion pendulum_lyapunov(pendulum,
                                           PendulumLyapunov(pendulum, thesis_pendulum_gains()));
    analyse_both(rows, "pendulum_lyapunov",
                 "pendulum Lyapunov law (thesis gains) through Actuated, Table 4.1, 1 pendulum",
                 pendulum, pendulum_lyapunov, samples::pendulum_lqr_reference(), opt, out);

    // Table 3.1 two-mass vehicle at its trim state (v_x of the preset, all else 0).
    const auto preset = presets::avum_two_mass();
    const auto two = make_vehicle<2>(preset.parameters);
    Eigen::VectorXd trim = Eigen::VectorXd::Zero(two.state_size());
    trim(state_index::kVx) = preset.x0(state_index::kVx);
    for (const double w : {0.5, 2.0}) {
      const PdAttitude pd = PdAttitude::tuned(two, trim, w, 0.7);
      analyse_both(
          rows, "two_mass_pd_w" + name_num(w),
          "PdAttitude::tuned(omega = " + brief(w) + " rad/s, zeta = 0.7), Table 3.1, 2 masses", two,
          pd, trim, opt, out);
    }
    {  // PID (integral pole at 0.3 omega): its integral is a state of pid.plant().
      const auto pid = tuned_pid_attitude(two, trim, 0.5, 0.7, 0.3);
      const std::string d =
          "tuned_pid_attitude(omega = 0.5 rad/s, zeta = 0.7, r = 0.3), Table 3.1, 2 masses";
      rows.push_back(
          analyse("two_mass_pid_w0p5", d, pid.plant(), pid, pid.initial_state(trim), opt, out));
      const FrozenFuel<decltype(two)> rigid(two);
      const PidAttitude rigid_pid(rigid, pid.gains());
      rows.push_back(analyse("two_mass_pid_w0p5_rigid", d + ", fuel frozen (no slosh)",
                             rigid_pid.plant(), rigid_pid,
                             rigid_pid.initial_state(Eigen::VectorXd(trim.head(4))), opt, out));
    }
    const ExactInversion lyapunov(two, MassSpringLyapunov(thesis_mass_spring_gains()));
    analyse_both(rows, "two_mass_lyapunov",
                 "corrected mass-spring Lyapunov law (thesis gains) through Actuated, Table 3.1, "
                 "2 masses",
                 two, lyapunov, trim, opt, out);

    std::ostringstream csv;
    csv << "case,description,closed_loop_stable,open_loop_unstable_poles,gain_margin,"
           "gain_margin_dB,gain_margin_omega,phase_margin_deg,phase_margin_omega,"
           "gain_crossovers,delay_margin_s,disk_alpha,disk_gain_low,disk_gain_high,"
           "disk_phase_deg,undefined_reason,slow_crossovers,gain_margin_within_burn,"
           "phase_margin_within_burn_deg,phase_margin_within_burn_omega,"
           "delay_margin_within_burn_s\n";
    std::cout << "Loop broken at the gimbal command (moment channel closed), with slosh and with "
                 "the fuel frozen:\n";
    for (const Row& r : rows) {
      const LoopMargins& m = r.m;
      auto classical = [&](double v) { return m.classical_defined ? num(v) : "undefined"; };
      auto disk = [&](double v) { return m.disk_defined ? num(v) : "undefined"; };
      csv << r.name << ',' << quoted(r.description) << ',' << m.closed_loop_stable << ','
          << m.open_loop_unstable_poles << ',' << classical(m.gain_margin) << ','
          << classical(m.gain_margin_db) << ',' << num(m.gain_margin_omega) << ','
          << classical(m.phase_margin_deg) << ',' << num(m.phase_margin_omega) << ','
          << m.gain_crossovers.size() << ',' << classical(m.delay_margin) << ','
          << disk(m.disk_alpha) << ',' << disk(m.disk_gain_low) << ',' << disk(m.disk_gain_high)
          << ',' << disk(m.disk_phase_deg) << ',' << quoted(m.undefined_reason);
      std::vector<const Crossover*> slow;
      for (const auto* list : {&m.gain_crossovers, &m.phase_crossovers})
        for (const Crossover& c : *list)
          if (c.slower_than_time_scale) slow.push_back(&c);
      const MarginSummary& wb = m.within_time_scale;
      csv << ',' << slow.size() << ',' << classical(wb.gain_margin) << ','
          << classical(wb.phase_margin_deg) << ',' << num(wb.phase_margin_omega) << ','
          << classical(wb.delay_margin) << '\n';
      auto pm_text = [&](double pm, double w) {
        return !m.classical_defined ? std::string("undefined")
               : std::isinf(pm)     ? std::string("inf (no gain crossover)")
                                    : brief(pm) + " deg at " + brief(w) + " rad/s";
      };
      std::cout << "  " << r.description << "\n    GM "
                << (m.classical_defined ? brief(m.gain_margin) : "undefined") << ", PM "
                << pm_text(m.phase_margin_deg, m.phase_margin_omega) << ", disk alpha "
                << (m.disk_defined ? brief(m.disk_alpha) : "undefined")
                << (m.undefined_reason.empty() ? "" : "\n    (" + m.undefined_reason + ")") << '\n';
      if (!slow.empty()) {
        std::cout << "    " << slow.size() << " crossover(s) slower than the "
                  << brief(opt.time_scale) << " s burn (below " << brief(1.0 / opt.time_scale)
                  << " rad/s):";
        for (const Crossover* c : slow) std::cout << ' ' << brief(c->omega) << " rad/s";
        std::cout << "; within the burn: GM " << brief(wb.gain_margin) << ", PM "
                  << pm_text(wb.phase_margin_deg, wb.phase_margin_omega) << '\n';
      }
    }
    detail::write_atomically(out / "margins.csv", csv.str());

    // Along the burn: from the preset's v_x to v_x + a_x T (nominal axial acceleration, burn
    // time of the preset), the policies as designed at the start.
    std::ostringstream burn;
    burn << "case,v_x_mps,gain_margin,phase_margin_deg,phase_margin_omega,disk_alpha\n";
    const auto pp = presets::pendulum_table_4_1();
    const Eigen::VectorXd pref = samples::pendulum_lqr_reference();
    along_burn(burn, "pendulum_lqr", pendulum, lqr, pref,
               pref(state_index::kVx) + pendulum.nominal_axial_acceleration() * pp.burn_time, opt);
    along_burn(burn, "two_mass_pd_w0p5", two, PdAttitude::tuned(two, trim, 0.5, 0.7), trim,
               trim(state_index::kVx) + two.nominal_axial_acceleration() * preset.burn_time, opt);
    detail::write_atomically(out / "margins_along_burn.csv", burn.str());
    const bool plots_ok = no_plots || plot(out, rows);
    set.commit();
    std::cout << "wrote " << (final_out / "margins.csv").string()
              << ", margins_along_burn.csv, bode_*.csv, poles_*.csv, loop_*\n";
    if (!plots_ok) return 1;
  } catch (const std::exception& e) {
    std::cerr << "tvc_margins: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
