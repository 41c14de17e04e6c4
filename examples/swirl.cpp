// SPDX-License-Identifier: MIT
// Swirl, BEYOND THE THESIS (its tanks move in a plane): a cylindrical tank's first slosh mode as
// a spherical pendulum (slosh::spatial::ExcitedTank), excited laterally along y near its
// natural frequency under the thrust's axial acceleration. Swept up and then down in frequency,
// each step continuing from the last state: below and far above resonance the bob swings in
// the plane of the excitation (the planar response); in a band just above resonance the planar
// motion is unstable and the bob circles the axis (swirl), with a jump and hysteresis between
// the sweeps (Miles 1962, "Stability of forced oscillations of a spherical pendulum"; Abramson,
// NASA SP-106, chapter 3: rotary sloshing). Writes swirl_sweep.csv (amplitudes, swirl index,
// the small-amplitude response of the excitation room's planar pendulum tank) and plots.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "cli_checks.hpp"
#include "plot_scripts.hpp"
#include "slosh/core/files.hpp"
#include "slosh/core/signals.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/excitation/frequency_response.hpp"
#include "slosh/excitation/tank.hpp"
#include "slosh/spatial/excitation.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/version.hpp"
#include "summary.hpp"

#ifndef SLOSH_EXAMPLES_PLOTS_DIR
#define SLOSH_EXAMPLES_PLOTS_DIR "examples/plots"
#endif

namespace fs = std::filesystem;
namespace sp = slosh::spatial;
using slosh::examples::fmt;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Options {
  std::string out;
  double radius = 0.5, fill = 0.6, accel = 1.5, density = 790.0, zeta = 0.005;
  double amplitude = 0.002;  // lateral excitation amplitude X [m]
  double ratio_lo = 0.9, ratio_hi = 1.1, step = 0.005;
  int periods = 60, measured = 15;
  double bound_deg = 30.0;
  bool no_plots = false, quiet = false;
};

/// The tank as an ODE problem for CVODE.
struct Problem {
  const sp::ExcitedTank* tank;
  Eigen::Index size() const { return tank->state_size(); }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    tank->derivative(t, x, xdot);
  }
};

struct Point {
  double ratio = 0;
  std::string sweep;
  double swing_deg = 0, amp_y = 0, amp_z = 0, swirl = 0, linear_amp = 0;
  bool beyond = false;
};

int run(const Options& o) {
  // The tank's first mode as a spherical pendulum (its damping ratio o.zeta), hinged so that
  // the bob hangs from the tank's axis.
  const slosh::tanks::EquivalentModel model =
      slosh::tanks::cylinder_model(o.radius, o.fill, o.accel, o.density, 1);
  sp::Tank tank = sp::tank_from_model(model, Eigen::Vector3d::Zero(), -0.5 * o.fill,
                                      sp::ElementKind::SphericalPendulum, "tank", {o.zeta});
  const sp::SphericalPendulumParameters pend = tank.elements.front().pendulum;
  const double w1 = model.modes.front().omega;
  // The excitation room's planar pendulum tank of the same pendulum (its small-amplitude
  // response; the spatial pendulum's rod inertia I is the planar one's too).
  slosh::excitation::PendulumTankParameters pp;
  pp.h = o.fill;
  pp.g = o.accel;
  pp.pendulums = {{pend.m, pend.a, 0.0, pend.epsilon}};
  const bool rod_inertia = pend.I != 0.0;
  const slosh::excitation::LinearTankModel lin =
      slosh::excitation::linear_model(slosh::excitation::PendulumTank(pp));

  if (!o.quiet) {
    std::cout << "swirl: a spherical pendulum tank excited laterally, BEYOND THE THESIS (its tanks "
                 "move in a plane)\n"
              << "  cylinder R = " << o.radius << " m, fill " << o.fill << " m, a = " << o.accel
              << " m/s^2: first mode " << fmt(pend.m) << " kg, omega_1 = " << fmt(w1, 5)
              << " rad/s, pendulum length " << fmt(pend.a) << " m, damping ratio " << o.zeta
              << (rod_inertia ? " (rod inertia " + fmt(pend.I) + " kg m^2)" : std::string()) << "\n"
              << "  excitation y = X sin(Omega t), X = " << o.amplitude * 1e3 << " mm, Omega / "
              << "omega_1 from " << o.ratio_lo << " to " << o.ratio_hi << " and back in steps of "
              << o.step << ", " << o.periods << " periods each (the last " << o.measured
              << " measured)\n";
  }

  std::vector<double> up;
  for (double r = o.ratio_lo; r <= o.ratio_hi + 1e-12; r += o.step) up.push_back(r);
  std::vector<Point> points;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  // psi: an out-of-plane imperfection of 1e-4 rad (0.006 deg), so that an instability can grow
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> ratios = up;
    if (pass == 1) std::reverse(ratios.begin(), ratios.end());
    for (const double r : ratios) {
      // The imperfection is kept at every step: where the planar motion is stable it decays to
      // nothing within the step, and an instability could not grow back from that in time.
      if (std::abs(x(0)) < 1e-4 && std::abs(x(2)) < 1e-4 * w1) x(0) = 1e-4;
      const double W = r * w1, T = 2.0 * std::numbers::pi / W;
      const sp::ExcitedTank et(tank, o.accel,
                               slosh::excitation::Excitation::sinusoid(o.amplitude, W));
      Problem prob{&et};
      slosh::CvodeOptions co;
      co.rtol = 1e-9;
      co.atol = 1e-11;
      // The first step starts from rest: three times as long, so that its start-up transient
      // (time constant 1 / (zeta omega_1), some 30 periods at zeta = 0.005) is gone.
      const bool first = pass == 0 && r == ratios.front();
      const int periods = first ? 3 * o.periods : o.periods;
      co.stop_time = periods * T;
      co.max_steps = 200000;
      slosh::Cvode<Problem> cv(prob, 0.0, x, co);
      Point p;
      p.ratio = r;
      p.sweep = pass == 0 ? "up" : "down";
      double num = 0.0, den = 0.0;
      const int per = 64;
      for (int k = 1; k <= periods * per; ++k) {
        const double t = k * T / per;
        cv.step_to(std::min(t, co.stop_time));
        if (k <= (periods - o.measured) * per) continue;
        const Eigen::VectorXd& xs = cv.state();
        const auto [pos, vel] = et.lateral_motion(xs, 0);
        p.amp_y = std::max(p.amp_y, std::abs(pos(0)));
        p.amp_z = std::max(p.amp_z, std::abs(pos(1)));
        p.swing_deg =
            std::max(p.swing_deg,
                     std::acos(std::clamp(std::cos(xs(0)) * std::cos(xs(1)), -1.0, 1.0)) / kDeg);
        num += pos(0) * vel(1) - pos(1) * vel(0);
        den += pos.squaredNorm();
      }
      p.swirl =
          den > 0.0 ? num / den / W : 0.0;  // mean azimuthal rate / Omega: 0 planar, +-1 circling
      p.beyond = p.swing_deg > o.bound_deg;
      // The linear bob displacement relative to the hinge, a |phi|, for X sin(Omega t).
      const slosh::excitation::FrequencyResponse fr =
          slosh::excitation::frequency_response(lin, slosh::excitation::Axis::kLateral, W);
      p.linear_amp = o.amplitude * pend.a * std::abs(fr.q(0));
      points.push_back(p);
      x = cv.state();
    }
  }

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out))
    throw std::runtime_error("cannot create the output directory '" + o.out + "'");
  std::ostringstream csv;
  csv.precision(10);
  csv << "point,omega_ratio,sweep,max_swing_deg,amp_y_m,amp_z_m,swirl_index,linear_amp_y_m,"
         "amp_y_over_linear,beyond_bound\n";
  for (const Point& p : points)
    csv << p.sweep << '@' << p.ratio << ',' << p.ratio << ',' << p.sweep << ',' << p.swing_deg
        << ',' << p.amp_y << ',' << p.amp_z << ',' << p.swirl << ',' << p.linear_amp << ','
        << p.amp_y / p.linear_amp << ',' << (p.beyond ? 1 : 0) << "\n";
  const fs::path path = fs::path(o.out) / "swirl_sweep.csv";
  slosh::write_file_atomically(path, csv.str());

  // Summary: the swirl band of each sweep, the largest jumps, the bound.
  std::vector<std::vector<std::string>> table{{"sweep", "swirl band (|index| > 0.5), Omega/omega_1",
                                               "largest jump at", "max swing [deg]",
                                               "beyond " + fmt(o.bound_deg) + " deg"}};
  for (const char* s : {"up", "down"}) {
    double lo = NAN, hi = NAN, jump = 0.0, jump_at = NAN, swing = 0.0;
    int beyond = 0;
    const Point* prev = nullptr;
    for (const Point& p : points) {
      if (p.sweep != s) continue;
      if (std::abs(p.swirl) > 0.5) {
        lo = std::isnan(lo) ? p.ratio : std::min(lo, p.ratio);
        hi = std::isnan(hi) ? p.ratio : std::max(hi, p.ratio);
      }
      const double a = std::hypot(p.amp_y, p.amp_z);
      if (prev != nullptr) {
        const double d = std::abs(a - std::hypot(prev->amp_y, prev->amp_z));
        if (d > jump) jump = d, jump_at = 0.5 * (p.ratio + prev->ratio);
      }
      swing = std::max(swing, p.swing_deg);
      beyond += p.beyond;
      prev = &p;
    }
    table.push_back({s, std::isnan(lo) ? "none" : fmt(lo, 4) + " .. " + fmt(hi, 4),
                     fmt(jump_at, 4) + " (" + fmt(jump * 1e3, 3) + " mm)", fmt(swing, 3),
                     std::to_string(beyond) + " points"});
  }
  std::cout << "\nSummary (swirl, beyond the thesis): wrote " << path.string() << "\n";
  slosh::examples::print_summary_table(std::cout, table);
  std::cout
      << "  validity: the equivalent pendulum stands for the linear first mode; swings beyond "
      << o.bound_deg
      << " deg (the planar examples' bound) are outside what it represents, and its chart "
         "ends at 85 deg\n";

  if (o.no_plots) return 0;
  if (slosh::run_child_process({"gnuplot", "-e", "exit"}) != 0) {
    std::cout << "gnuplot not found: plots skipped (install gnuplot-nox)\n";
    return 0;
  }
  const fs::path script = slosh::examples::plot_script("swirl.gp", SLOSH_EXAMPLES_PLOTS_DIR);
  if (!fs::exists(script)) {
    std::cerr << "error: gnuplot script " << script << " not found\n";
    return 1;
  }
  std::string q = "'";
  for (char c : o.out) q += c == '\'' ? std::string("''") : std::string(1, c);
  q += "'";
  const int rc = slosh::run_child_process(
      {"gnuplot", "-e", "dir=" + q + "; X_mm=" + fmt(o.amplitude * 1e3, 10), script.string()});
  if (rc != 0) {
    std::cerr << "error: gnuplot " << script.string() << " failed (exit status " << rc << ")\n";
    return 1;
  }
  if (!o.quiet) std::cout << "plots: swirl.gp -> " << o.out << "/swirl_*.png\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swirl: a cylindrical tank's first slosh mode as a spherical pendulum, excited laterally "
      "near "
      "its natural frequency, swept up and down in frequency: the planar response turns into a "
      "rotary one (swirl) in a band above resonance, with a jump and hysteresis. BEYOND THE THESIS "
      "(its tanks move in a plane). Writes swirl_sweep.csv and (with gnuplot) swirl_*.png into "
      "--out."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();
  Options o;
  o.out = slosh::examples::results_subdir("swirl");
  app.add_option("--out", o.out, "output directory (created)")->capture_default_str();
  app.add_option("--amplitude", o.amplitude, "lateral excitation amplitude X [m]")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 0.1, true));
  app.add_option("--zeta", o.zeta, "damping ratio of the mode")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1.0, false));
  app.add_option("--from", o.ratio_lo, "lowest Omega / omega_1")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 10.0, true));
  app.add_option("--to", o.ratio_hi, "highest Omega / omega_1")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 10.0, true));
  app.add_option("--step", o.step, "frequency step of the sweep (in Omega / omega_1)")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1.0, true));
  app.add_option("--periods", o.periods, "excitation periods per frequency")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  app.add_option("--measured", o.measured, "of which the last are measured")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_flag("--no-plots", o.no_plots, "write the CSV file only (no gnuplot)");
  app.add_flag("--quiet", o.quiet, "print only the summary");
  CLI11_PARSE(app, argc, argv);
  if (!(o.ratio_hi > o.ratio_lo)) {
    std::cerr << "--to: value " << o.ratio_hi << " must be > --from " << o.ratio_lo << "\n";
    return 2;
  }
  if (o.measured >= o.periods) {
    std::cerr << "--measured: value " << o.measured << " must be < --periods " << o.periods << "\n";
    return 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
