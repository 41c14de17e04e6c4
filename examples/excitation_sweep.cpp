// SPDX-License-Identifier: MIT
// Frequency sweep of the chapter-2 tanks (mass-spring and pendulum) under lateral and pitch
// excitation.
//
// Writes four CSV files into --out (columns: see kColumns below and docs/excitation.md):
//   mass_spring_lateral.csv, mass_spring_pitch.csv, pendulum_lateral.csv, pendulum_pitch.csv
// and, unless --no-plots or when gnuplot is missing, excitation_lateral.png and
// excitation_pitch.png made by examples/plots/excitation.gp.
//
// Parameter set: thesis Table 3.1 (Vega AVUM, two modes) mapped onto chapter 2 with
// g = 9.81 m/s^2 (slosh::excitation::avum_mass_spring_tank) and its pendulum equivalent
// (avum_pendulum_tank). Responses are per unit amplitude: X0 = 1 m, psi0 = 1 rad.
//
// Nothing is half-written: everything is computed first; the six files are one set
// (slosh::OutputSet), written into a staging folder in --out and moved into place together,
// replacing the previous run's six; a failed write or a signal leaves the previous ones.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "slosh/core/files.hpp"
#include "slosh/excitation/frequency_response.hpp"
#include "slosh/excitation/tank.hpp"
#include "slosh/version.hpp"

#ifndef SLOSH_EXCITATION_GP
#define SLOSH_EXCITATION_GP "examples/plots/excitation.gp"
#endif
#ifndef SLOSH_EXCITATION_DEFAULT_OUT
#define SLOSH_EXCITATION_DEFAULT_OUT "results/excitation"
#endif

namespace fs = std::filesystem;
using namespace slosh::excitation;

namespace {

// CSV columns. Units per unit excitation amplitude (X0 = 1 m lateral, psi0 = 1 rad pitch):
//   omega            excitation frequency Omega [rad/s]
//   omega_ratio      Omega / omega_1 (omega_1 = first natural frequency, 2.4537 rad/s)
//   Fx_abs           |F_x| [N/m or N/rad]              Fx_phase_deg  arg F_x [deg]
//   Fx_norm          |F_x| / (m_f X0 Omega^2) (lateral; for pitch |F_x| / (m_f psi0 Omega^2 * 1 m))
//   My_abs           |M_y| [N m/m or N m/rad]          My_phase_deg  arg M_y [deg]
//   Fx_undamped      undamped closed form of F_x (signed) [N/m or N/rad]
//   My_undamped      undamped closed form of M_y (signed) [N m/m or N m/rad]
//   q1_abs, q1_phase_deg, q2_abs, q2_phase_deg   slosh coordinates s_n [m/m, m/rad] or
//                                                psi_n [rad/m, rad/rad] and their phases
// Phases are relative to the excitation sin(Omega t), in (-180, 180].
const char* const kColumns =
    "omega,omega_ratio,Fx_abs,Fx_phase_deg,Fx_norm,My_abs,My_phase_deg,Fx_undamped,My_undamped,"
    "q1_abs,q1_phase_deg,q2_abs,q2_phase_deg";

double deg(std::complex<double> z) { return std::arg(z) * 180.0 / std::numbers::pi; }

template <class Params>
std::string sweep_csv(const Params& params, Axis axis, const std::vector<double>& omegas,
                      double w1) {
  const LinearTankModel m = linear_model(
      PrescribedMotionTank<std::conditional_t<std::is_same_v<Params, MassSpringTankParameters>,
                                              slosh::MassSpringElement, slosh::PendulumElement>>(
          params));
  std::ostringstream os;
  os.precision(10);
  os << kColumns << '\n';
  for (const double w : omegas) {
    const FrequencyResponse fr = frequency_response(m, axis, w);
    double fx0 = std::nan(""), my0 = std::nan("");
    try {
      const auto cf = closed_form::undamped(params, axis, w);
      fx0 = cf.F_x;
      my0 = cf.M_y;
    } catch (const std::invalid_argument&) {
      // exactly at an undamped natural frequency: no closed form, leave NaN
    }
    os << w << ',' << w / w1 << ',' << std::abs(fr.F_x) << ',' << deg(fr.F_x) << ','
       << std::abs(fr.F_x) / (m.fuel_mass * w * w) << ',' << std::abs(fr.M_y) << ',' << deg(fr.M_y)
       << ',' << fx0 << ',' << my0;
    for (Eigen::Index k = 0; k < 2; ++k) os << ',' << std::abs(fr.q(k)) << ',' << deg(fr.q(k));
    os << '\n';
  }
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Frequency sweep of the thesis chapter-2 tanks (multi-mass-spring and multi-pendulum, AVUM "
      "parameters of Table 3.1 with g = 9.81 m/s^2) under lateral and pitching excitation.\n"
      "Writes mass_spring_{lateral,pitch}.csv, pendulum_{lateral,pitch}.csv and, with gnuplot, "
      "excitation_{lateral,pitch}.png."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  // SIGINT/SIGTERM/SIGHUP/SIGXFSZ: gnuplot ended, the staging folder removed, exit 128 + signal.
  slosh::remove_temporaries_on_signals();
  // Like the other reproduction programs: under $SLOSH_RESULTS_DIR, else under ./results (not a
  // path fixed when the program was built).
  const char* results = std::getenv("SLOSH_RESULTS_DIR");
  std::string out =
      std::string(results != nullptr && *results != '\0' ? results : "results") + "/excitation";
  int points = 400;
  double damping_scale = 1.0;
  bool no_plots = false;
  app.add_option("--out", out,
                 "output directory (created if missing; default $SLOSH_RESULTS_DIR/excitation or "
                 "results/excitation). A run replaces the four CSV files and two PNGs there as a "
                 "whole: a failed or interrupted run leaves the previous ones complete; other "
                 "files are left alone")
      ->capture_default_str();
  app.add_option("--points", points, "number of frequencies, geometric from 0.02 to 3 omega_1")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  app.add_option("--damping-scale", damping_scale,
                 "factor on every damping coefficient (1 = Table 3.1 values, 0 = undamped is "
                 "rejected: the sweep would cross the resonances)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double v = 0.0;
            std::istringstream is(text);
            if (!(is >> v) || !(is >> std::ws).eof() || !std::isfinite(v) || !(v > 0.0)) {
              return "must be a finite number > 0, got '" + text + "'";
            }
            return {};
          },
          "FLOAT > 0"))
      ->capture_default_str();
  app.add_flag("--no-plots", no_plots, "write the CSV files only");
  CLI11_PARSE(app, argc, argv);

  try {
    const MassSpringTankParameters ms = avum_mass_spring_tank(damping_scale);
    const PendulumTankParameters pp = avum_pendulum_tank(damping_scale);
    const Eigen::VectorXd wn = natural_frequencies(linear_model(MassSpringTank(ms)));
    const double w1 = wn(0);
    std::vector<double> omegas;
    const double lo = 0.02, hi = 3.0;
    for (int k = 0; k < points; ++k) {
      omegas.push_back(w1 * lo * std::pow(hi / lo, static_cast<double>(k) / (points - 1)));
    }
    struct File {
      std::string name, content;
    };
    const std::vector<File> files = {
        {"mass_spring_lateral.csv", sweep_csv(ms, Axis::kLateral, omegas, w1)},
        {"mass_spring_pitch.csv", sweep_csv(ms, Axis::kPitch, omegas, w1)},
        {"pendulum_lateral.csv", sweep_csv(pp, Axis::kLateral, omegas, w1)},
        {"pendulum_pitch.csv", sweep_csv(pp, Axis::kPitch, omegas, w1)},
    };

    // One output set (slosh::OutputSet): the four CSV files and the two PNGs are written into a
    // staging folder in --out and moved into place together, replacing the previous run's.
    const fs::path dir(out);
    const std::vector<std::string> pngs = {"excitation_lateral.png", "excitation_pitch.png"};
    std::vector<std::string> owned = pngs;
    for (const File& f : files) owned.push_back(f.name);
    slosh::OutputSet set(dir, "excitation_sweep", owned);
    for (const File& f : files) set.write(f.name, f.content);
    std::cout << "natural frequencies: omega_1 = " << wn(0) << " rad/s, omega_2 = " << wn(1)
              << " rad/s; fuel mass m_f = " << ms.m0 + ms.modes[0].m + ms.modes[1].m << " kg\n";
    const auto finish = [&](bool with_plots) {
      set.commit();
      for (const File& f : files) std::cout << "wrote " << (dir / f.name).string() << '\n';
      if (with_plots)
        for (const auto& p : pngs) std::cout << "wrote " << (dir / p).string() << '\n';
    };

    if (no_plots) {
      finish(false);
      return 0;
    }
    if (slosh::run_child_process({"gnuplot", "-e", "exit"}) != 0) {
      std::cout << "gnuplot not found: plots skipped\n";
      finish(false);
      return 0;
    }
    const fs::path script(SLOSH_EXCITATION_GP);
    if (!fs::exists(script)) {
      finish(false);
      std::cerr << "error: gnuplot script " << script << " not found\n";
      return 1;
    }
    const fs::path tmpdir = set.path(".plots");
    fs::create_directories(tmpdir);
    const int rc =
        slosh::run_child_process({"gnuplot", "-e",
                                  "datadir='" + set.staging().string() + "'; outdir='" +
                                      tmpdir.string() + "'; ratio2=" + std::to_string(wn(1) / w1),
                                  script.string()});
    bool ok = rc == 0;
    for (const auto& p : pngs) ok = ok && fs::exists(tmpdir / p) && fs::file_size(tmpdir / p) > 0;
    if (ok)
      for (const auto& p : pngs) fs::rename(tmpdir / p, set.path(p));
    fs::remove_all(tmpdir);
    finish(ok);
    if (!ok) {
      std::cerr << "error: gnuplot failed (exit status " << rc << "); the CSV files are complete\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
