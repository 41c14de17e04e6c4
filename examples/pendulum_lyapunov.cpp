// SPDX-License-Identifier: MIT
// Pendulum Lyapunov control of section 4.2.2 (Tables 4.1, 4.2), corrected law, on the ideal and the
// physical plant.
//
// Runs: pendulum_lyapunov_thesis_ideal   thesis gains (Table 4.2), V corrected by theta_dot^2/2
//                                        (errata C2 in lyapunov.hpp), ideal transformed-input
//                                        plant;
//       pendulum_lyapunov_thesis_limited the same law on the physical plant with the gimbal and
//                                        moment limits applied (ExactInversion, saturate);
//       pendulum_none                    open loop.
#include <iostream>
#include <string>
#include <vector>

#include "common.hpp"
#include "slosh/core/files.hpp"
#include "slosh/version.hpp"

namespace se = slosh::examples;
using namespace slosh;

int main(int argc, char** argv) {
  CLI::App app{
      "Pendulum (Table 4.1), Lyapunov control of section 4.2.2 with the thesis gains (Table 4.2), "
      "corrected law: "
      "runs pendulum_lyapunov_thesis_ideal (ideal transformed-input plant) and "
      "pendulum_lyapunov_thesis_limited "
      "(physical plant, gimbal/moment limits)."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();  // no .tmp file left behind by Ctrl-C or a kill
  se::CommonOptions o;
  se::add_common_options(app, o, {"none", "lyapunov", "all"}, "lyapunov", 30.0, "deg");
  std::vector<std::string> plants{"ideal", "limited"};
  app.add_option("--plant", plants, "Lyapunov runs: ideal, limited (comma separated) or all")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "limited", "all"}));
  CLI11_PARSE(app, argc, argv);
  if (!se::check_common(o)) return 2;
  auto wants = [&](const std::string& p) {
    return std::find(plants.begin(), plants.end(), p) != plants.end() ||
           std::find(plants.begin(), plants.end(), "all") != plants.end();
  };

  return se::guarded([&] {
    const auto preset = presets::pendulum_table_4_1();
    const auto vehicle = make_vehicle<1>(preset.parameters);
    const ActuatorLimits limits = se::limits_of(o);
    validate(limits);
    const SimulationOptions sim = se::simulation_options(o, se::kDeg);
    const PendulumLyapunov law(vehicle, thesis_pendulum_gains());
    const auto g = thesis_pendulum_gains();

    std::cout << "=== Section 4.2.2: pendulum Lyapunov law, Table 4.2 gains q1 = " << g.q1
              << ", q2 = " << g.q2 << ", q3 = " << g.q3 << ", T1 = " << g.T1 << ", T2 = " << g.T2
              << " ===\n"
              << "Coefficients of the printed numeric law, ours vs printed:\n"
              << "  u1: T1 q3 m_f a/(I_f + m_f a^2) = " << se::fmt(g.T1 * g.q3 * law.k(), 5)
              << "   printed 2.128\n"
              << "  u2: q3 m_f a a_x/(I_f + m_f a^2) = " << se::fmt(g.q3 * law.k_ax(), 5)
              << "   printed 6.991e-3\n"
              << "  u2: q3 eps/(I_f + m_f a^2)       = " << se::fmt(g.q3 * law.eps_over_J(), 5)
              << "   printed 2.0213e-5\n"
              << "  u2: v_z v_x coefficient q1        = " << se::fmt(g.q1, 3)
              << "   printed 2.128e-3 (misprint: q1 = 1e-7)\n"
              << "  u1: v_z coefficient T1 q1          = " << se::fmt(g.T1 * g.q1, 3)
              << "   printed 1e-4\n"
              << "V is corrected by theta_dot^2/2: with V as printed (4.34), u2 does not appear in "
                 "V_dot.\n\n";

    se::make_out_dir(o);
    se::Reporter rep(o, "pendulum_lyapunov", 1.0 / se::kDeg, "deg");
    std::vector<std::string> plotted;
    const bool lyap = o.controller == "lyapunov" || o.controller == "all";
    if (o.controller == "none" || o.controller == "all") {
      const se::Run r = se::checked_run("pendulum_none", "physical", "open loop, delta = 0, M = 0",
                                        sim, [&](const SimulationOptions& s) {
                                          return simulate(vehicle, FixedInputs{}, preset.x0, s);
                                        });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (lyap && wants("ideal")) {
      const se::Run r = se::checked_run(
          "pendulum_lyapunov_thesis_ideal", "ideal",
          "thesis gains, corrected V, ideal transformed-input plant (delta, M computed, not "
          "limited)",
          sim, [&](const SimulationOptions& s) {
            return simulate_commanded_acceleration(vehicle, law, preset.x0, s);
          });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (lyap && wants("limited")) {
      const ExactInversion act(vehicle, law, limits, OnLimit::kSaturate);
      const se::Run r = se::checked_run(
          "pendulum_lyapunov_thesis_limited", "physical",
          "thesis gains, corrected V, physical plant, |delta| <= " + se::fmt(o.gimbal_limit_deg) +
              " deg, |M| <= " + se::fmt(o.moment_limit) + " N m (saturate)",
          sim, [&](const SimulationOptions& s) { return simulate(vehicle, act, preset.x0, s); });
      rep.add(r);
      plotted.push_back(r.name);
    }
    rep.finish();
    return se::maybe_plot(o, "pendulum_lyapunov.gp", plotted) ? 0 : 1;
  });
}
