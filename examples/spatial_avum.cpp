// SPDX-License-Identifier: MIT
// A three-dimensional AVUM-like burn (beyond the thesis, which is planar): slosh::spatial flies
// the Table 3.1 dry body (roll inertia 150 kg m^2 assumed; the thesis gives none) with a spherical
// UDMH tank on the axis (about 400 kg, finite-element model, 2 modes as spherical pendulums) and
// a cylindrical N2O4 tank off the axis (about 250 kg, closed form, 2 modes as 2-D spring-masses)
// through 660 s, from a 3 deg pitch / -2 deg yaw error, a 0.05 rad/s roll rate and the first fuel
// mode swung 5 deg: open loop (no gimbal, no moment), then per-axis PD gimbal laws on the
// body-axis attitude errors with roll-rate damping by an RCS moment, gimbal clamped per axis and
// in a cone. Assumptions: slosh damping ratio 0.05 in every mode (Table 3.1's own: its two modes
// have c_n / (2 sqrt(k_n m_n)) = 0.0502 and 0.0492); the dry mass centre moved to
// -y so that the loaded vehicle's mass centre is on the thrust axis (else the oxidizer's offset
// needs a constant trim deflection of about 4 deg and the open loop tumbles); no gravity, no
// aerodynamics, constant mass (as in the thesis).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "cli_checks.hpp"
#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once
#include "plot_scripts.hpp"
#include "slosh/analysis/state_space_io.hpp"
#include "slosh/core/files.hpp"
#include "slosh/core/signals.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/lqr.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/planar.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/tanks.hpp"
#include "slosh/spatial/vehicle_json.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/damping.hpp"
#include "slosh/tanks/geometry.hpp"
#include "slosh/version.hpp"
#include "summary.hpp"

#ifndef SLOSH_EXAMPLES_PLOTS_DIR
#define SLOSH_EXAMPLES_PLOTS_DIR "examples/plots"
#endif

namespace fs = std::filesystem;
namespace sp = slosh::spatial;
using slosh::examples::fmt;

namespace {

constexpr double kDeg = slosh::presets::kDeg;

// --- the case -------------------------------------------------------------------------------
constexpr double kRollInertia = 150.0;       // dry roll inertia [kg m^2] (assumption)
constexpr double kFuelDensity = 790.0;       // UDMH [kg/m^3]
constexpr double kOxDensity = 1440.0;        // N2O4 [kg/m^3]
constexpr double kFuelMass = 400.0;          // [kg] (Table 3.1: 406.5 kg of fuel)
constexpr double kOxMass = 250.0;            // [kg]
constexpr double kFuelSphereRadius = 0.55;   // [m], about 66 % of its diameter filled
constexpr double kFuelCylinderRadius = 0.5;  // [m] (--fuel-tank cylinder)
constexpr double kOxRadius = 0.3;            // [m]
// Oxidizer tank centre (mid-height of its liquid), body axes [m]: 0.45 m off the axis and
// forward of the fuel sphere (its bottom 0.09 m ahead of the sphere's top: the tanks are apart).
const Eigen::Vector3d kOxCentre(0.95, 0.45, 0.0);
constexpr int kModes = 2;  // modes per tank

struct Options {
  std::string out;
  double t_end = 660.0, dt = 0.5, rtol = 1e-8, atol = 1e-10;
  double omega = 0.3, zeta = 0.7, roll_time = 10.0, gimbal_deg = 5.0, slosh_zeta = 0.05;
  std::string fuel_tank = "sphere";
  std::string vehicle_file;  // --vehicle: a JSON vehicle instead of the built-in case
  bool no_plots = false, quiet = false, export_models = false;
};

/// Open loop: no gimbal deflection, no moment.
struct OpenLoop {
  sp::Inputs<double> operator()(double, const Eigen::Ref<const Eigen::VectorXd>&) const {
    return {};
  }
};

using Liquid = sp::AvumLiquid;

struct Case {
  sp::Vehicle vehicle;
  Liquid fuel, ox;
  double accel = 0, dry_centre_y = 0;
  bool from_file = false;  // --vehicle: no liquid models to report, no balancing
};

/// The vehicle of a JSON file (slosh/spatial/vehicle_json.hpp), flown as it is.
Case file_case(const Options& o) {
  sp::Vehicle v = sp::read_vehicle_file(o.vehicle_file);
  const double accel = v.body().F / v.mass();
  const double y = v.body().centre(1);
  return Case{std::move(v), {}, {}, accel, y, true};
}

/// The built-in case (slosh/spatial/presets.hpp) with the example's assumptions.
sp::AvumOptions case_options(const Options& o) {
  sp::AvumOptions a;
  a.fuel_tank = o.fuel_tank;
  a.fuel_mass = kFuelMass;
  a.ox_mass = kOxMass;
  a.fuel_density = kFuelDensity;
  a.ox_density = kOxDensity;
  a.fuel_sphere_radius = kFuelSphereRadius;
  a.fuel_cylinder_radius = kFuelCylinderRadius;
  a.ox_radius = kOxRadius;
  a.ox_centre = kOxCentre;
  a.roll_inertia = kRollInertia;
  a.slosh_zeta = o.slosh_zeta;
  a.modes = kModes;
  return a;
}

Case build_case(const Options& o) {
  sp::AvumCase c = sp::avum_case(case_options(o));
  const double y = c.vehicle.body().centre(1);
  return Case{std::move(c.vehicle), std::move(c.fuel), std::move(c.ox), c.accel, y};
}

// --- output -----------------------------------------------------------------------------------

/// Lateral position of element k's moving mass, body (y, z), seen from aft: a pendulum's bob
/// relative to its hinge (a e_y, a e_z), a spring-mass's (s_y, s_z) from its rest point [m].
Eigen::Vector2d lateral(const sp::Vehicle& v, const Eigen::VectorXd& x, Eigen::Index k) {
  const double c0 = x(sp::Spatial::kRigidStates + 2 * k),
               c1 = x(sp::Spatial::kRigidStates + 2 * k + 1);
  if (v.element(k).kind == sp::ElementKind::SphericalPendulum) {
    const double a = v.element(k).pendulum.a;
    return {a * std::sin(c1), a * std::sin(c0) * std::cos(c1)};
  }
  return {c1, c0};
}

void write_run_csv(const fs::path& path, const sp::Vehicle& v, const sp::Run& run) {
  const slosh::Trajectory& tr = run.trajectory;
  std::ostringstream os;
  os.precision(12);
  os << "t";
  for (const auto& n : v.state_names()) os << ',' << n;
  os << ",roll,pitch,yaw";
  for (const auto& n : tr.output_names) os << ',' << n;
  for (Eigen::Index k = 0; k < v.element_count(); ++k)
    os << ",lat_y_" << k + 1 << ",lat_z_" << k + 1;
  os << ",energy_residual\n";
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const Eigen::VectorXd& x = tr.x[i];
    os << tr.t[i];
    for (Eigen::Index j = 0; j < x.size(); ++j) os << ',' << x(j);
    const Eigen::Vector3d e = sp::euler_angles(Eigen::Vector4d(x.segment<4>(sp::Spatial::kQ)));
    os << ',' << e(0) << ',' << e(1) << ',' << e(2);
    for (Eigen::Index j = 0; j < tr.outputs[i].size(); ++j) os << ',' << tr.outputs[i](j);
    for (Eigen::Index k = 0; k < v.element_count(); ++k) {
      const Eigen::Vector2d l = lateral(v, x, k);
      os << ',' << l(0) << ',' << l(1);
    }
    os << ',' << (i < tr.energy_residual.size() ? tr.energy_residual[i] : std::nan("")) << "\n";
  }
  slosh::write_file_atomically(path, os.str());
}

struct Row {
  std::string run;
  std::vector<std::pair<std::string, std::string>> cells;  // column, value (CSV precision)
  std::vector<std::string> printed;                        // table cells
};

Row summarize(const std::string& name, const sp::Vehicle& v, const sp::Run& run, double wall) {
  const slosh::Trajectory& tr = run.trajectory;
  const Eigen::VectorXd& xf = tr.x.back();
  const Eigen::Vector3d e = sp::euler_angles(Eigen::Vector4d(xf.segment<4>(sp::Spatial::kQ)));
  double max_defl = 0.0, max_mx = 0.0;
  for (const auto& u : tr.outputs) {
    max_defl = std::max(max_defl, sp::gimbal_deflection(u(0), u(1)));
    max_mx = std::max(max_mx, std::abs(u(2)));
  }
  Row r;
  r.run = name;
  const auto num = [](double x) {
    std::ostringstream s;
    s.precision(10);
    s << x;
    return s.str();
  };
  const auto add = [&](const std::string& col, double value, const std::string& shown) {
    r.cells.emplace_back(col, num(value));
    r.printed.push_back(shown);
  };
  r.printed.push_back(name);
  add("t_reached_s", tr.t.back(), fmt(tr.t.back(), 6));
  add("final_roll_deg", e(0) / kDeg, fmt(e(0) / kDeg));
  add("final_pitch_abs_deg", std::abs(e(1)) / kDeg, fmt(std::abs(e(1)) / kDeg, 3));
  add("final_yaw_abs_deg", std::abs(e(2)) / kDeg, fmt(std::abs(e(2)) / kDeg, 3));
  // The axis's pointing error: the angle of the body x axis from the reference direction,
  // arccos(cos pitch cos yaw) (roll aside; pitch and yaw alone can pass through 0 while the axis
  // cones), from the rotation's first column by atan2 (accurate at small angles too).
  const Eigen::Matrix3d R = sp::rotation<double>(Eigen::Vector4d(xf.segment<4>(sp::Spatial::kQ)));
  const double axis = std::atan2(std::hypot(R(1, 0), R(2, 0)), R(0, 0));
  add("final_axis_error_deg", axis / kDeg, fmt(axis / kDeg, 3));
  add("final_w_x_abs_rad_s", std::abs(xf(sp::Spatial::kW)), fmt(std::abs(xf(sp::Spatial::kW)), 3));
  add("max_gimbal_deflection_deg", max_defl / kDeg, fmt(max_defl / kDeg, 3));
  add("max_M_x_abs_Nm", max_mx, fmt(max_mx, 3));
  for (Eigen::Index k = 0; k < v.element_count(); ++k) {
    const double m = run.max_excursion[static_cast<std::size_t>(k)];
    if (v.element(k).kind == sp::ElementKind::SphericalPendulum)
      add("max_swing_" + std::to_string(k + 1) + "_deg", m / kDeg, fmt(m / kDeg, 3));
    else
      add("max_displacement_" + std::to_string(k + 1) + "_m", m, fmt(m, 3));
  }
  add("max_quaternion_norm_error", run.max_quaternion_norm_error,
      fmt(run.max_quaternion_norm_error, 2));
  add("energy_residual_rel", tr.energy_balance.max_relative_residual,
      fmt(tr.energy_balance.max_relative_residual, 2));
  add("cvode_steps", static_cast<double>(tr.stats.steps), std::to_string(tr.stats.steps));
  add("rhs_calls", static_cast<double>(tr.stats.total_rhs_evals),
      std::to_string(tr.stats.total_rhs_evals));
  add("wall_s", wall, fmt(wall, 2));
  return r;
}

std::vector<std::string> printed_header(const sp::Vehicle& v) {
  std::vector<std::string> h{"run",           "t [s]",           "roll [deg]",
                             "|pitch| [deg]", "|yaw| [deg]",     "axis [deg]",
                             "|w_x| [rad/s]", "max defl. [deg]", "max|M_x| [N m]"};
  for (Eigen::Index k = 0; k < v.element_count(); ++k)
    h.push_back(v.element(k).kind == sp::ElementKind::SphericalPendulum
                    ? "swing " + std::to_string(k + 1) + " [deg]"
                    : "disp. " + std::to_string(k + 1) + " [m]");
  for (const char* s : {"|q|-1", "energy res.", "steps", "RHS", "wall [s]"}) h.emplace_back(s);
  return h;
}

bool run_plots(const Options& o, const sp::Vehicle& v, const std::vector<std::string>& runs) {
  if (o.no_plots) return true;
  if (slosh::run_child_process({"gnuplot", "-e", "exit"}) != 0) {
    std::cout << "gnuplot not found: plots skipped (install gnuplot-nox)\n";
    return true;
  }
  const fs::path script = slosh::examples::plot_script("spatial_avum.gp", SLOSH_EXAMPLES_PLOTS_DIR);
  if (!fs::exists(script)) {
    std::cerr << "error: gnuplot script " << script << " not found\n";
    return false;
  }
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  std::string joined;
  for (const auto& r : runs) joined += (joined.empty() ? "" : " ") + r;
  std::string kinds;
  for (Eigen::Index k = 0; k < v.element_count(); ++k)
    kinds += std::string(k == 0 ? "" : " ") +
             (v.element(k).kind == sp::ElementKind::SphericalPendulum ? "pendulum" : "spring");
  const std::string e = "dir=" + quote(o.out) + "; runs=" + quote(joined) +
                        "; gimbal=" + fmt(o.gimbal_deg, 10) + "; kinds=" + quote(kinds);
  const int rc = slosh::run_child_process({"gnuplot", "-e", e, script.string()});
  if (rc != 0) {
    std::cerr << "error: gnuplot " << script.string() << " failed (exit status " << rc
              << "); the CSV files are complete\n";
    return false;
  }
  if (!o.quiet) std::cout << "plots: spatial_avum.gp -> " << o.out << "/spatial_avum_*.png\n";
  return true;
}

/// A law and its name, for the linear analysis: `loop(x)` is the loop broken at the actuators
/// at vehicle state x (the law's plant: the vehicle, or the PID's WithAttitudeIntegral).
struct NamedLaw {
  std::string name;
  std::function<slosh::StateSpace(const Eigen::VectorXd&)> loop;
};

/// The linear analysis of the closed loops at the start of the burn (attitude-error
/// coordinates, docs/theory-spatial.md section 9): margins of each channel with the others
/// closed and the multi-loop disk margin of all of them at once, at rest and with the initial
/// roll rate. Writes margins_spatial_avum.csv (and, with --export-models, each broken loop as
/// loop_<law>_<point>_<channel>.m for Octave) and prints a table.
void write_margins(const Options& o, const sp::Vehicle& v, const std::vector<NamedLaw>& laws,
                   double roll_rate) {
  slosh::MarginOptions mo;
  mo.time_scale = 660.0;  // crossovers slower than the burn are labelled
  std::ostringstream csv;
  csv << "law,operating_point,loop,gain_margin,gain_margin_omega_rad_s,phase_margin_deg,"
         "phase_margin_omega_rad_s,delay_margin_s,disk_alpha,disk_omega_rad_s,"
         "disk_alpha_upper,slow_crossovers,note\n";
  std::vector<std::vector<std::string>> table{{"law", "operating point", "loop", "GM", "PM [deg]",
                                               "delay [s]", "disk alpha", "at [rad/s]",
                                               "slower than the burn"}};
  const auto num = [](double x) {
    std::ostringstream os;
    os.precision(10);
    os << x;
    return os.str();
  };
  bool undefined = false;
  for (const NamedLaw& law : laws) {
    for (const double p : {0.0, roll_rate}) {
      Eigen::VectorXd x = v.rest_state();
      x(sp::Spatial::kV) = 3000.0;
      x(sp::Spatial::kW) = p;
      const std::string point = "w_x = " + fmt(p) + " rad/s";
      const std::string tag = p == 0.0 ? "rest" : "roll";
      const slosh::StateSpace br = law.loop(x);
      for (const sp::ChannelMargins& c : sp::channel_margins(br, mo)) {
        const slosh::LoopMargins& m = c.margins;
        int slow = 0;
        std::string slow_label;  // e.g. "gain 2.1e-05 rad/s" per crossover below 1 / t_burn
        const auto label = [&](const char* kind, const auto& crossings) {
          for (const auto& k : crossings) {
            if (!k.slower_than_time_scale) continue;
            ++slow;
            slow_label += (slow_label.empty() ? "" : "; ") + std::string(kind) + " " +
                          fmt(k.omega, 2) + " rad/s";
          }
        };
        label("gain", m.gain_crossovers);
        label("phase", m.phase_crossovers);
        std::string note = m.undefined_reason;
        std::replace(note.begin(), note.end(), ',', ';');
        csv << law.name << ',' << point << ',' << sp::channel_name(c.channel) << ','
            << num(m.gain_margin) << ',' << num(m.gain_margin_omega) << ','
            << num(m.phase_margin_deg) << ',' << num(m.phase_margin_omega) << ','
            << num(m.delay_margin) << ',' << num(m.disk_alpha) << ',' << num(m.disk_omega) << ','
            << num(m.disk_alpha) << ',' << slow << ',' << note << "\n";
        undefined = undefined || !m.classical_defined;
        table.push_back({law.name, point, sp::channel_name(c.channel) + " (others closed)",
                         m.classical_defined ? fmt(m.gain_margin) : "-",
                         m.classical_defined ? fmt(m.phase_margin_deg) : "-",
                         m.classical_defined ? fmt(m.delay_margin) : "-", fmt(m.disk_alpha),
                         fmt(m.disk_omega), slow_label.empty() ? "none" : slow_label});
        if (o.export_models) {
          const fs::path mfile = fs::path(o.out) / ("loop_" + law.name + "_" + tag + "_" +
                                                    sp::channel_name(c.channel) + ".m");
          slosh::write_file_atomically(mfile, slosh::to_matlab(sp::loop_transfer(br, c.channel)));
        }
      }
      const sp::DiskMarginMimo all = sp::disk_margin_mimo(br, {}, mo);
      if (!all.defined) throw std::runtime_error("spatial_avum: " + all.undefined_reason);
      csv << law.name << ',' << point << ",all (multi-loop),,,,,," << num(all.alpha_lower) << ','
          << num(all.omega) << ',' << num(all.alpha_upper) << ",,\n";
      table.push_back({law.name, point, "all at once (multi-loop disk)", "", "", "",
                       fmt(all.alpha_lower) + " .. " + fmt(all.alpha_upper), fmt(all.omega), ""});
    }
  }
  const fs::path path = fs::path(o.out) / "margins_spatial_avum.csv";
  slosh::write_file_atomically(path, csv.str());
  if (!o.quiet) {
    std::cout << "\nMargins of the closed loops at the start of the burn (v_x = 3000 m/s, at "
                 "rest; linear model in attitude-error coordinates, the slosh modes in it), "
                 "wrote "
              << path.string() << "\n";
    slosh::examples::print_summary_table(std::cout, table);
    if (undefined)
      std::cout << "  -: gain and phase margins undefined: the loop broken at that channel (the "
                   "others closed) has an unstable open loop (with the roll rate, pitch and yaw "
                   "couple); the disk margin still bounds the distance to instability\n";
  }
}

/// The LQR of the 3-D case at rest (v_x = 3000 m/s): states w (3), the pitch and yaw errors and
/// every slosh coordinate and rate; inputs delta_p, delta_y, M_x. Bryson weights: 1 deg of
/// pointing error, 2 deg/s of rate, 5 deg of swing or 0.05 m of displacement, 1 deg of gimbal,
/// 20 N m of roll moment. With --export-models writes lqr_spatial_design.m (A, B, Q, R, K).
sp::LqrDesign design_lqr(const Options& o, const sp::Vehicle& v) {
  Eigen::VectorXd x = v.rest_state();
  x(sp::Spatial::kV) = 3000.0;
  const Eigen::Index nz = x.size() - 1, nq = v.coordinate_count();
  std::vector<Eigen::Index> states = {3, 4, 5, 7, 8};
  std::vector<double> scale = {2.0 * kDeg, 2.0 * kDeg, 2.0 * kDeg, 1.0 * kDeg, 1.0 * kDeg};
  for (Eigen::Index k = 0; k < nq; ++k) {
    const bool pendulum = v.element(k / 2).kind == sp::ElementKind::SphericalPendulum;
    states.push_back(9 + k);
    scale.push_back(pendulum ? 5.0 * kDeg : 0.05);
  }
  for (Eigen::Index k = 0; k < nq; ++k) {
    states.push_back(9 + nq + k);
    scale.push_back(1e3);  // rates: (almost) unweighted
  }
  (void)nz;
  Eigen::VectorXd qd(static_cast<Eigen::Index>(states.size()));
  for (std::size_t i = 0; i < states.size(); ++i)
    qd(static_cast<Eigen::Index>(i)) = 1.0 / (scale[i] * scale[i]);
  const Eigen::MatrixXd Q = qd.asDiagonal();
  const Eigen::MatrixXd R =
      Eigen::Vector3d(1.0 / (kDeg * kDeg), 1.0 / (kDeg * kDeg), 1.0 / 400.0).asDiagonal();
  const std::vector<sp::Channel> inputs = {sp::Channel::kPitchGimbal, sp::Channel::kYawGimbal,
                                           sp::Channel::kRollMoment};
  sp::LqrDesign d = sp::design_lqr(v, x, {}, states, inputs, Q, R);
  if (o.export_models) {
    Eigen::MatrixXd A(states.size(), states.size()), B(states.size(), inputs.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
      for (std::size_t j = 0; j < states.size(); ++j)
        A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            d.model.A(states[i], states[j]);
      for (std::size_t k = 0; k < inputs.size(); ++k)
        B(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
            d.model.B(states[i], static_cast<Eigen::Index>(inputs[k]));
    }
    std::ostringstream m;
    m.precision(17);
    const auto mat = [&](const char* name, const Eigen::MatrixXd& M) {
      m << name << " = [";
      for (Eigen::Index i = 0; i < M.rows(); ++i) {
        for (Eigen::Index j = 0; j < M.cols(); ++j) m << (j ? " " : "") << M(i, j);
        m << (i + 1 < M.rows() ? "; " : "");
      }
      m << "];\n";
    };
    m << "% spatial_avum: the LQR design (spatial::design_lqr) at rest, v_x = 3000 m/s\n";
    mat("A", A);
    mat("B", B);
    mat("Q", Q);
    mat("R", R);
    mat("K", d.lqr.K);
    slosh::write_file_atomically(fs::path(o.out) / "lqr_spatial_design.m", m.str());
  }
  return d;
}

int run(const Options& o) {
  const Case c = o.vehicle_file.empty() ? build_case(o) : file_case(o);
  const sp::Vehicle& v = c.vehicle;
  std::ostream& info = std::cout;
  const bool say = !o.quiet;

  // Initial state: attitude error, roll rate, velocity, first fuel mode swung in psi.
  const Eigen::Vector3d e0 =
      sp::euler_angles(sp::quaternion_from_euler(0.0, 3.0 * kDeg, -2.0 * kDeg));
  if ((e0 - Eigen::Vector3d(0.0, 3.0 * kDeg, -2.0 * kDeg)).cwiseAbs().maxCoeff() > 1e-12)
    throw std::logic_error("quaternion_from_euler does not invert euler_angles");
  const Eigen::VectorXd x0 = sp::avum_initial_state(v);

  // Gains from the authorities at rest (slosh accelerations eliminated).
  const Eigen::VectorXd xr = v.rest_state();
  const sp::Authorities auth = sp::authorities(v.rigid_rows(xr));
  const double b_p = auth.pitch, b_y = auth.yaw, b_r = auth.roll;
  // The sign conventions the laws rest on: a positive delta_p at the aft engine pitches the
  // nose about +y, a positive delta_y yaws it about -z.
  if (!(b_p > 0.0) || !(b_y < 0.0) || !(b_r > 0.0))
    throw std::logic_error("unexpected control authority signs: b_p = " + fmt(b_p) +
                           ", b_y = " + fmt(b_y) + ", b_r = " + fmt(b_r));
  // The PD's and the PID's common tuning (bandwidth, damping, roll time, gimbal limit).
  const auto tune = [&](auto tuning) {
    tuning.omega = o.omega;
    tuning.zeta = o.zeta;
    tuning.roll_time = o.roll_time;
    tuning.gimbal_max = o.gimbal_deg * kDeg;
    return tuning;
  };
  const sp::PdAttitude pd = sp::PdAttitude::tuned(v, xr, tune(sp::PdAttitude::Tuning{}));

  if (say && c.from_file) {
    info << "spatial_avum: the vehicle of " << o.vehicle_file << " (" << v.tanks().size()
         << " tanks, " << v.element_count() << " elements, total mass " << fmt(v.mass(), 6)
         << " kg, a = F / m = " << fmt(c.accel, 5) << " m/s^2), BEYOND THE THESIS\n";
  }
  if (say && !c.from_file) {
    const Eigen::Vector3d cg = v.mass_centre(xr);
    info << "spatial_avum: a 3-D AVUM-like burn, BEYOND THE THESIS (its cases are planar).\n"
         << "  dry body: Table 3.1 (m = " << v.body().m << " kg, I = " << v.body().inertia(1, 1)
         << " kg m^2, F = " << v.body().F << " N, h1 = -0.6 m, h2 = 1.2 m), roll inertia "
         << kRollInertia
         << " kg m^2 (assumed); dry mass centre moved to y = " << fmt(c.dry_centre_y, 4)
         << " m (assumed balance: the loaded mass centre is on the axis)\n"
         << "  fuel: UDMH " << fmt(c.fuel.model.liquid_mass) << " kg in a " << c.fuel.shape
         << ", fill " << fmt(c.fuel.model.fill_height, 4) << " m, centred at the reference point; "
         << "modes as spherical pendulums\n"
         << "  oxidizer: N2O4 " << fmt(c.ox.model.liquid_mass) << " kg in a " << c.ox.shape
         << ", fill " << fmt(c.ox.model.fill_height, 4) << " m, centre (" << kOxCentre.transpose()
         << ") m; modes as 2-D spring-masses\n"
         << "  total mass " << fmt(v.mass(), 6)
         << " kg, axial acceleration a = F / m = " << fmt(c.accel, 5)
         << " m/s^2, mass centre at rest (" << fmt(cg(0), 4) << ", " << fmt(cg(1), 2) << ", "
         << fmt(cg(2), 2) << ") m\n";
    for (Eigen::Index k = 0; k < v.element_count(); ++k) {
      const sp::Element& el = v.element(k);
      const auto& md =
          (v.tank_of(k) == 0 ? c.fuel : c.ox).model.modes[static_cast<std::size_t>(k % kModes)];
      info << "  element " << k + 1 << " ("
           << v.tanks()[static_cast<std::size_t>(v.tank_of(k))].name << ", "
           << sp::to_string(el.kind) << "): m = " << fmt(el.mass())
           << " kg, omega = " << fmt(md.omega) << " rad/s";
      if (el.kind == sp::ElementKind::SphericalPendulum)
        info << ", a = " << fmt(el.pendulum.a) << " m";
      info << "\n";
    }
    // The smooth wall's viscous damping of the first fuel mode (NASA SP-106 correlations), for
    // comparison with the assumed ratio: UDMH dynamic viscosity about 0.51 mPa s.
    const double nu_fuel = 0.51e-3 / kFuelDensity, h_fuel = c.fuel.model.fill_height;
    const double zeta_wall =
        o.fuel_tank == "sphere"
            ? slosh::tanks::sphere_damping_ratio(kFuelSphereRadius, h_fuel, nu_fuel, c.accel)
            : slosh::tanks::viscous_damping_ratio(kFuelCylinderRadius, h_fuel, nu_fuel, c.accel);
    info << "  slosh damping ratio " << o.slosh_zeta
         << " in every mode (default: Table 3.1's modes, 0.0502 and 0.0492; the smooth wall alone "
            "gives "
         << fmt(zeta_wall, 2) << " for the first fuel mode, tanks::"
         << (o.fuel_tank == "sphere" ? "sphere_damping_ratio" : "viscous_damping_ratio") << ")\n"
         << "  authorities at rest: d(w_y')/d(delta_p) = " << fmt(b_p, 5)
         << " 1/s^2 (> 0: a positive delta_p pitches about +y), d(w_z')/d(delta_y) = "
         << fmt(b_y, 5)
         << " 1/s^2 (< 0: a positive delta_y yaws about -z), d(w_x')/d(M_x) = " << fmt(b_r, 5)
         << " 1/(kg m^2)\n"
         << "  closed loop: delta_p = -(kp e_y + kd w_y), delta_y = +(kp e_z + kd w_z), kp = "
         << fmt(pd.pitch().kp, 5) << ", kd = " << fmt(pd.pitch().kd, 5) << " s (omega = " << o.omega
         << " rad/s, zeta = " << o.zeta << " on the pitch axis), e = body-axis attitude error; "
         << "M_x = -" << fmt(pd.roll().kd, 4) << " w_x (roll time constant " << o.roll_time
         << " s); |delta_p|, |delta_y| and the cone <= " << o.gimbal_deg << " deg\n";
  }

  sp::SimulationOptions so;
  so.cvode.rtol = o.rtol;
  so.cvode.atol = o.atol;
  so.cvode.stop_time = o.t_end;
  // Output every min(dt, 0.05 s) up to 60 s (the slosh periods are 1.2 to 2.7 s; the bobs' paths
  // are plotted there), then every dt.
  {
    std::vector<double> ts;
    const double fine = std::min(o.dt, 0.05), fine_end = std::min(60.0, o.t_end);
    for (long k = 1;; ++k) {
      const double t = static_cast<double>(k) * fine;
      if (t >= fine_end * (1.0 - 1e-12)) break;
      ts.push_back(t);
    }
    for (long k = 1;; ++k) {
      const double t = static_cast<double>(k) * o.dt;
      if (t >= o.t_end * (1.0 - 1e-12)) break;
      if (ts.empty() || t > ts.back() * (1.0 + 1e-12)) ts.push_back(t);
    }
    so.cvode.output = slosh::OutputTimes{std::move(ts)};
  }
  so.cvode.max_steps = 500000;

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out))
    throw std::runtime_error("cannot create the output directory '" + o.out + "'");

  std::vector<Row> rows;
  std::vector<std::string> names;
  const auto fly = [&](const std::string& name, const auto& policy) {
    const auto t0 = std::chrono::steady_clock::now();
    const sp::Run r = sp::simulate(v, policy, x0, so);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const fs::path path = fs::path(o.out) / (name + ".csv");
    write_run_csv(path, v, r);
    rows.push_back(summarize(name, v, r, wall));
    names.push_back(name);
    if (say) info << "wrote " << path.string() << " (" << r.trajectory.size() << " samples)\n";
  };
  fly("spatial_avum_open_loop", OpenLoop{});
  fly("spatial_avum_closed_loop", pd);
  // The LQR with the slosh states, within the same gimbal cone.
  const sp::LqrDesign lqr_design = design_lqr(o, v);
  sp::ActuatorLimits lqr_limits;
  lqr_limits.axis_max = lqr_limits.cone_max = o.gimbal_deg * kDeg;
  const sp::LqrPolicy lqr(lqr_design, lqr_limits);
  if (say)
    info
        << "  LQR (spatial::design_lqr at rest): states w, the pitch and yaw errors, every slosh "
           "coordinate and rate; inputs delta_p, delta_y, M_x; slowest closed-loop pole "
        << fmt(lqr_design.lqr.closed_loop_poles(lqr_design.lqr.closed_loop_poles.size() - 1).real(),
               3)
        << " 1/s\n";
  fly("spatial_avum_lqr", lqr);
  // The PID of the campaign scenario spatial_avum_pid (same bandwidth and limits as the PD; its
  // integrals are states of the loop), in the linear analysis only.
  const sp::PidAttitude pid = sp::PidAttitude::tuned(v, xr, tune(sp::PidAttitude::Tuning{}));
  const auto pid_plant = pid.plant(v);
  write_margins(
      o, v,
      {{"pd", [&](const Eigen::VectorXd& x) { return sp::loop_at_actuator_state_space(v, pd, x); }},
       {"lqr",
        [&](const Eigen::VectorXd& x) { return sp::loop_at_actuator_state_space(v, lqr, x); }},
       {"pid",
        [&](const Eigen::VectorXd& x) {
          return sp::loop_at_actuator_state_space(pid_plant, pid, pid_plant.initial_state(x));
        }}},
      x0(sp::Spatial::kW));

  std::ostringstream csv;
  csv << "run";
  for (const auto& [col, val] : rows.front().cells) csv << ',' << col;
  csv << "\n";
  for (const Row& r : rows) {
    csv << r.run;
    for (const auto& [col, val] : r.cells) csv << ',' << val;
    csv << "\n";
  }
  const fs::path summary = fs::path(o.out) / "summary_spatial_avum.csv";
  slosh::write_file_atomically(summary, csv.str());
  if (say) info << "wrote " << summary.string() << "\n";

  std::vector<std::vector<std::string>> table{printed_header(v)};
  for (const Row& r : rows) table.push_back(r.printed);
  std::cout << "\nSummary (spatial_avum, beyond the thesis): final attitude errors (z-y-x Euler "
               "angles; axis = the body x axis's angle from the reference), roll rate, largest "
               "gimbal deflection, each element's largest swing or "
               "displacement\n";
  slosh::examples::print_summary_table(std::cout, table);
  return run_plots(o, v, names) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "spatial_avum: a three-dimensional AVUM-like burn, BEYOND THE THESIS (its cases are "
      "planar). The Table 3.1 dry body (roll inertia 150 kg m^2 assumed) carries a spherical UDMH "
      "tank on the axis (about 400 kg; finite-element model, 0.02 s to build; 2 modes as "
      "spherical pendulums) and a cylindrical N2O4 tank 0.45 m off the axis (about 250 kg; 2 "
      "modes as 2-D spring-masses); slosh damping ratio 0.05 (Table 3.1's); the dry mass centre is "
      "moved to -y so that the loaded one is on the thrust axis (assumed balance). From a 3 deg "
      "pitch and -2 deg yaw error, a 0.05 rad/s roll rate and the first fuel mode swung 5 deg it "
      "flies the 660 s burn open loop and with per-axis PD gimbal laws plus roll-rate damping "
      "(RCS moment), writing spatial_avum_open_loop.csv, spatial_avum_closed_loop.csv, "
      "summary_spatial_avum.csv, margins_spatial_avum.csv (per-channel and multi-loop disk margins "
      "at the start of the burn) and (with gnuplot) spatial_avum_*.png into --out."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();
  Options o;
  o.out = slosh::examples::results_subdir("spatial_avum");
  app.add_option("--out", o.out,
                 "output directory (created; default $SLOSH_RESULTS_DIR/spatial_avum or "
                 "results/spatial_avum)")
      ->capture_default_str();
  app.add_option("--t-end", o.t_end, "final time [s] (the burn time is 660 s)")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1e5, true));
  app.add_option("--dt", o.dt, "output spacing after t = 60 s [s] (before: every min(dt, 0.05 s))")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(1e-4, 1e4, false));
  app.add_option("--rtol", o.rtol, "CVODE relative tolerance")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1.0, true));
  app.add_option("--atol", o.atol, "CVODE absolute tolerance (state units)")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1.0, true));
  app.add_option("--omega", o.omega, "closed-loop rigid bandwidth of the pitch and yaw PD [rad/s]")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 100.0, true));
  app.add_option("--zeta", o.zeta, "closed-loop rigid damping ratio of the pitch and yaw PD")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 10.0, false));
  app.add_option("--roll-time-constant", o.roll_time,
                 "time constant of the roll-rate damping M_x = -k_roll w_x [s]")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1e5, true));
  app.add_option("--gimbal-limit", o.gimbal_deg,
                 "gimbal limit per axis and on the total deflection (cone) [deg]")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 90.0, true));
  app.add_option("--slosh-zeta", o.slosh_zeta,
                 "damping ratio of every slosh mode (default Table 3.1's; the smooth wall alone "
                 "gives about 0.004)")
      ->capture_default_str()
      ->check(slosh::examples::finite_number(0.0, 1.0, false));
  app.add_option("--fuel-tank", o.fuel_tank,
                 "shape of the UDMH tank: sphere R = 0.55 m (finite elements) or cylinder R = 0.5 "
                 "m (closed form)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sphere", "cylinder"}));
  app.add_option("--vehicle", o.vehicle_file,
                 "fly the vehicle of this JSON file instead of the built-in case (format: "
                 "include/slosh/spatial/vehicle_json.hpp, example examples/spatial/avum_3d.json); "
                 "same initial state, laws and outputs; a bad file is refused naming the field");
  app.add_flag("--no-plots", o.no_plots, "write the CSV files only (no gnuplot)");
  app.add_flag(
      "--export-models", o.export_models,
      "also write each broken loop as loop_<law>_<point>_<channel>.m and the LQR design as "
      "lqr_spatial_design.m (MATLAB/Octave; the Octave cross-check reads them)");
  app.add_flag("--quiet", o.quiet, "print only the summary table");
  CLI11_PARSE(app, argc, argv);
  if (o.dt > o.t_end) {
    std::cerr << "error: --dt " << o.dt << " must not exceed --t-end " << o.t_end << "\n";
    return 2;
  }
  if (o.t_end / o.dt > 2e6) {
    std::cerr << "error: --t-end / --dt gives more than 2e6 output samples\n";
    return 2;
  }
  if (o.out.empty()) {
    std::cerr << "error: --out must not be empty\n";
    return 2;
  }
  if (std::error_code ec; fs::exists(o.out, ec) && !fs::is_directory(o.out, ec)) {
    std::cerr << "error: --out " << o.out << " exists and is not a directory\n";
    return 2;
  }
  try {
    return run(o);
  } catch (const slosh::IntegrationFailure& e) {
    std::cerr << "error: simulation failed: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  }
  return 1;
}
