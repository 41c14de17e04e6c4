// SPDX-License-Identifier: MIT
// The mass-spring Lyapunov reproduction (sections 3.2.2-3.2.3), shared by the two- and four-mass
// programs.
//
// Runs (file stem <case>_<controller>[_<tuning>]):
//   <case>_lyapunov_thesis   thesis gains (Table 3.3), corrected law (3.43), ideal
//   transformed-input
//                            plant as the thesis simulated it (simulate_commanded_acceleration):
//                            delta and M are computed and reported, samples with no real gimbal
//                            angle flagged.
//   <case>_lyapunov_limited  our tuning (kLimitedGains) on the physical plant with the gimbal and
//                            moment limits applied (ExactInversion, OnLimit::kSaturate).
//   <case>_lyapunov_printed  the printed law u2 = (p2 theta + M2 theta_dot)/p3 (ideal plant),
//   stopped
//                            when |theta| reaches 90 deg: it diverges.
//   <case>_none              open loop, delta = 0, M = 0 (physical plant).
#pragma once

#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "common.hpp"
#include "slosh/core/files.hpp"
#include "slosh/version.hpp"

namespace slosh::examples {

/// Our limited tuning of the corrected law (3.42)-(3.43), the same for two and four masses.
///   M1 = 1.5e-3 1/s: u1 = -M1 v_z asks 0.17-0.22 m/s^2 in the first seconds and then decays; the
///     gimbal gives at most F sin(5 deg)/(m + m_f) = 0.155 m/s^2, so the command stays inside the
///     limit after the first few seconds.
///   p2/p3 = 0.1 1/s^2, M2/p3 = 0.6 1/s: the attitude loop theta_ddot = -(p2 theta + M2
///   theta_dot)/p3
///     has omega = 0.32 rad/s and damping ratio 0.95, well below the slosh modes (2.7 and 4.3
///     rad/s), so it does not excite them (the thesis loop has a pole at -19.7 1/s); p2 is large
///     enough that the v_z -> theta coupling p1 v_x v_z / p2 tilts the vehicle by less than 0.2
///     deg.
///   p1 = 8e-7 as in the thesis.
inline MassSpringLyapunovGains limited_mass_spring_gains() {
  return {8e-7, 50.0, 500.0, 1.5e-3, 300.0};
}

/// Options of the mass-spring Lyapunov programs.
struct MassSpringLyapunovOptions {
  CommonOptions common;
  std::vector<std::string> tunings{"thesis", "limited", "printed"};
  std::vector<double> limited_gains;  ///< p1 p2 p3 M1 M2 of the limited tuning (empty: ours)
};

template <int N>
int mass_spring_lyapunov_main(int argc, char** argv, const std::string& case_name,
                              const presets::Preset<MassSpringParameters>& preset,
                              const std::string& table) {
  CLI::App app{
      "Vega AVUM, " + std::to_string(N) + " inner masses (thesis " + table +
      "): Lyapunov control of sections 3.1.2/3.2.2 over the 660 s burn.\n"
      "Runs: " +
      case_name + "_lyapunov_thesis (thesis gains, corrected law, ideal plant), " + case_name +
      "_lyapunov_limited (our tuning, physical plant, gimbal/moment limits), " + case_name +
      "_lyapunov_printed (the printed, destabilizing law), " + case_name + "_none (open loop)."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();  // no .tmp file left behind by Ctrl-C or a kill
  MassSpringLyapunovOptions o;
  add_common_options(app, o.common, {"none", "lyapunov", "all"}, "lyapunov", 0.5, "m");
  app.add_option("--tuning", o.tunings,
                 "Lyapunov runs: thesis, limited, printed (comma separated) or all")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"thesis", "limited", "printed", "all"}));
  app.add_option("--limited-gains", o.limited_gains,
                 "p1,p2,p3,M1,M2 of the limited tuning (default: ours, see docs)")
      ->delimiter(',')
      ->expected(5)
      ->check(finite_number(0.0, kInf, true));
  CLI11_PARSE(app, argc, argv);
  if (!check_common(o.common)) return 2;
  auto wants = [&](const std::string& t) {
    return std::find(o.tunings.begin(), o.tunings.end(), t) != o.tunings.end() ||
           std::find(o.tunings.begin(), o.tunings.end(), "all") != o.tunings.end();
  };
  const CommonOptions& c = o.common;

  return guarded([&] {
    const auto vehicle = make_vehicle<N>(preset.parameters);
    const MassSpringLyapunovGains thesis = thesis_mass_spring_gains();
    MassSpringLyapunovGains lim = limited_mass_spring_gains();
    if (!o.limited_gains.empty())
      lim = {o.limited_gains[0], o.limited_gains[1], o.limited_gains[2], o.limited_gains[3],
             o.limited_gains[4]};
    validate(lim);
    const ActuatorLimits limits = limits_of(c);
    validate(limits);
    const SimulationOptions sim = simulation_options(c, 1.0);
    const bool lyap = c.controller == "lyapunov" || c.controller == "all";
    const bool none = c.controller == "none" || c.controller == "all";

    std::cout << "Vega AVUM, " << N << " inner masses (" << preset.source << ")\n"
              << "  fuel mass " << vehicle.fuel_mass() << " kg, a_x at rest "
              << vehicle.nominal_axial_acceleration()
              << " m/s^2, fuel first moment m0 L0 + sum m_n L_n = "
              << vehicle.fuel_first_moment_at_rest() << " kg m (errata E1)\n"
              << "  thesis gains (Table 3.3): p1 = " << thesis.p1 << ", p2 = " << thesis.p2
              << ", p3 = " << thesis.p3 << ", M1 = " << thesis.M1 << ", M2 = " << thesis.M2 << "\n"
              << "  limited tuning (ours):    p1 = " << lim.p1 << ", p2 = " << lim.p2
              << ", p3 = " << lim.p3 << ", M1 = " << lim.M1 << ", M2 = " << lim.M2
              << "; limits |delta| <= " << c.gimbal_limit_deg << " deg, |M| <= " << c.moment_limit
              << " N m\n"
              << "  slosh model-validity bound |s_n| <= " << c.slosh_bound
              << " m; t_end = " << c.t_end << " s\n\n";
    // What the gimbal can do at all: lateral acceleration F sin(delta_max) / (m + m_f).
    const double a_lat = vehicle.body().F * std::sin(limits.delta_max) / vehicle.total_mass();
    std::cout << "  The gimbal limit allows a lateral acceleration of about " << fmt(a_lat, 3)
              << " m/s^2, i.e. " << fmt(a_lat * c.t_end, 3) << " m/s of lateral delta-v over "
              << c.t_end << " s; the thesis gain M1 = " << thesis.M1
              << " asks u1 = " << fmt(-thesis.M1 * preset.x0(1), 3) << " m/s^2 at t = 0.\n\n";

    make_out_dir(c);
    Reporter rep(c, case_name + "_lyapunov", 1.0, "m");
    std::vector<std::string> plotted;
    if (none) {
      const Run r = checked_run(case_name + "_none", "physical", "open loop, delta = 0, M = 0", sim,
                                [&](const SimulationOptions& s) {
                                  return simulate(vehicle, FixedInputs{}, preset.x0, s);
                                });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (lyap && wants("thesis")) {
      const MassSpringLyapunov law(thesis, MassSpringLaw::kCorrected);
      const Run r = checked_run(
          case_name + "_lyapunov_thesis", "ideal",
          "thesis gains, corrected law, ideal transformed-input plant (delta, M computed, not "
          "limited)",
          sim, [&](const SimulationOptions& s) {
            return simulate_commanded_acceleration(vehicle, law, preset.x0, s);
          });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (lyap && wants("limited")) {
      const ExactInversion act(vehicle, MassSpringLyapunov(lim, MassSpringLaw::kCorrected), limits,
                               OnLimit::kSaturate);
      const Run r = checked_run(
          case_name + "_lyapunov_limited", "physical",
          "our tuning, corrected law, physical plant, |delta| <= " + fmt(c.gimbal_limit_deg) +
              " deg, |M| <= " + fmt(c.moment_limit) + " N m (saturate)",
          sim, [&](const SimulationOptions& s) { return simulate(vehicle, act, preset.x0, s); });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (lyap && wants("printed")) {
      const MassSpringLyapunov law(thesis, MassSpringLaw::kPrinted);
      SimulationOptions s = sim;
      s.events.push_back([](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
        return std::numbers::pi / 2 - std::abs(x(state_index::kTheta));
      });
      const Run r = checked_run(
          case_name + "_lyapunov_printed", "ideal",
          "thesis gains, law (3.43) as printed (u2 = 5 theta + 20 theta_dot), ideal plant, "
          "stopped at |theta| = 90 deg",
          s,
          [&](const SimulationOptions& so) {
            return simulate_commanded_acceleration(vehicle, law, preset.x0, so);
          },
          [](const Trajectory& tr) {
            return tr.root_times.empty() ? std::string()
                                         : std::string(
                                               "|theta| reached 90 deg: the printed law "
                                               "diverges");
          });
      rep.add(r);  // not plotted: it lasts a fraction of a second
    }
    rep.finish();
    return maybe_plot(c, case_name + ".gp", plotted) ? 0 : 1;
  });
}

}  // namespace slosh::examples
