// SPDX-License-Identifier: MIT
// Pendulum LQR of section 4.2.1 (Table 4.1): A, B, K and closed-loop poles against the printed
// ones, flown.
//
// Design: the linearization at rest by automatic differentiation over [theta, theta_dot, psi,
// psi_dot], inputs [delta, M], Q = I, R = diag(10, 0.01) as printed. The gain is flown on the
// nonlinear pendulum plant from the thesis initial conditions (section 4.2) with the gimbal and
// moment limits applied: run pendulum_lqr_thesis. v_z is not a design state (nor in the thesis).
#include <array>
#include <complex>
#include <iostream>
#include <string>
#include <vector>

#include "common.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/core/files.hpp"
#include "slosh/sample_models.hpp"
#include "slosh/version.hpp"

namespace se = slosh::examples;
using namespace slosh;

namespace {

/// Last time |x_i| exceeds `level`, or 0 when it never does after t = 0.
double settling_time(const Trajectory& tr, Eigen::Index i, double level) {
  double t = 0.0;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (std::abs(tr.x[k](i)) > level) t = tr.t[k];
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Pendulum LQR of section 4.2.1 (Table 4.1): prints A, B, K and the closed-loop poles against "
      "the printed "
      "ones and flies the gain on the pendulum plant with gimbal/moment limits: run "
      "pendulum_lqr_thesis."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();  // no .tmp file left behind by Ctrl-C or a kill
  se::CommonOptions o;
  se::add_common_options(app, o, {"none", "lqr", "all"}, "lqr", 30.0, "deg");
  CLI11_PARSE(app, argc, argv);
  if (!se::check_common(o)) return 2;

  return se::guarded([&] {
    std::cout.precision(6);
    const auto preset = presets::pendulum_table_4_1();
    const auto vehicle = make_vehicle<1>(preset.parameters);
    const ActuatorLimits limits = se::limits_of(o);
    validate(limits);
    const SimulationOptions sim = se::simulation_options(o, se::kDeg);

    // Section 4.2.1 (states, inputs, Q, R; designed at rest with v_x = 10000 m/s, the section 4.2
    // initial v_x) and its printed matrices: slosh/sample_models.hpp.
    const LqrDesign d = samples::pendulum_lqr_design(vehicle);

    const Eigen::Matrix4d A_pr = samples::printed_pendulum_lqr_A();
    const Eigen::Matrix<double, 4, 2> B_pr = samples::printed_pendulum_lqr_B();
    const Eigen::Matrix<double, 2, 4> K_pr = samples::printed_pendulum_lqr_K();
    std::vector<std::pair<std::string, double>> kv, kv_rounded;
    const std::array<std::complex<double>, 4> poles_pr = samples::printed_pendulum_lqr_poles();

    std::cout << "=== Section 4.2.1: pendulum (Table 4.1), state [theta, theta_dot, psi, psi_dot], "
                 "inputs "
                 "[delta, M], Q = I, R = diag(10, 0.01) ===\n";
    se::print_matrix(std::cout, "A (ours, automatic differentiation):", d.model.A, 6);
    se::print_matrix(std::cout, "A (printed):", A_pr, 6);
    std::cout << "  A(2,4): ours " << d.model.A(1, 3)
              << ", printed -0.00025: sign misprint (errata E5)\n";
    se::print_matrix(std::cout, "B (ours):", d.model.B, 6);
    se::print_matrix(std::cout, "B (printed):", B_pr, 6);
    se::print_matrix(std::cout, "K (ours):", d.lqr.K, 6);
    se::print_matrix(std::cout, "K (printed):", K_pr, 6);
    const Eigen::MatrixXd dK = d.lqr.K - K_pr;
    std::cout << "  K - K_printed: delta row max |diff| "
              << se::fmt(dK.row(0).cwiseAbs().maxCoeff(), 3)
              << " (rounding); M row max relative diff "
              << se::fmt((dK.row(1).cwiseQuotient(K_pr.row(1))).cwiseAbs().maxCoeff(), 3)
              << " (the thesis solved with B rounded to 4 decimals: B(2,2) = 0.0014 for "
              << d.model.B(1, 1) << ")\n";
    {
      // The thesis's own numbers: LQR on the printed (rounded) A and B, with A(2,4) = +0.00025.
      Eigen::Matrix4d A_fixed = A_pr;
      A_fixed(1, 3) = +0.00025;
      const LqrResult rounded =
          lqr(A_fixed, B_pr, samples::pendulum_lqr_Q(), samples::pendulum_lqr_R());
      se::print_matrix(
          std::cout, "K from the printed (rounded) A and B with A(2,4) = +0.00025:", rounded.K, 6);
      const double dr = (rounded.K - K_pr).cwiseAbs().maxCoeff();
      std::cout << "  max |K_rounded - K_printed| = " << se::fmt(dr, 2)
                << ": the printed K is the LQR of the rounded matrices with the correct sign of "
                   "A(2,4), so "
                   "only the printed A carries the sign error\n";
      for (Eigen::Index r = 0; r < 2; ++r)
        for (Eigen::Index c = 0; c < 4; ++c)
          kv_rounded.emplace_back(
              "K_rounded_" + std::to_string(r + 1) + "_" + std::to_string(c + 1), rounded.K(r, c));
      kv_rounded.emplace_back("K_rounded_max_diff_to_printed", dr);
    }
    std::cout << "Closed-loop poles, ours vs printed (nearest):\n";
    double worst = 0.0;
    for (std::size_t k = 0; k < poles_pr.size(); ++k) {
      double best = 1e300;
      Eigen::Index bi = 0;
      for (Eigen::Index i = 0; i < 4; ++i) {
        const double dist = std::abs(d.lqr.closed_loop_poles(i) - poles_pr[k]);
        if (dist < best) {
          best = dist;
          bi = i;
        }
      }
      worst = std::max(worst, best);
      std::cout << "  " << se::complex_str(d.lqr.closed_loop_poles(bi), 5) << "   printed "
                << se::complex_str(poles_pr[k], 4) << "   |diff| " << se::fmt(best, 2) << "\n";
    }
    std::cout << "  largest pole difference " << se::fmt(worst, 2) << " (printed to 4 decimals)\n";
    for (Eigen::Index i = 0; i < 4; ++i) {
      const std::string s = std::to_string(i + 1);
      kv.emplace_back("pole_" + s + "_re", d.lqr.closed_loop_poles(i).real());
      kv.emplace_back("pole_" + s + "_im", d.lqr.closed_loop_poles(i).imag());
    }
    kv.emplace_back("pole_max_diff_to_printed", worst);
    for (Eigen::Index r = 0; r < 2; ++r)
      for (Eigen::Index c = 0; c < 4; ++c) {
        const std::string s = std::to_string(r + 1) + "_" + std::to_string(c + 1);
        kv.emplace_back("K_" + s, d.lqr.K(r, c));
        kv.emplace_back("K_printed_" + s, K_pr(r, c));
      }
    for (Eigen::Index r = 0; r < 4; ++r)
      for (Eigen::Index c = 0; c < 4; ++c)
        kv.emplace_back("A_" + std::to_string(r + 1) + "_" + std::to_string(c + 1),
                        d.model.A(r, c));
    for (Eigen::Index r = 0; r < 4; ++r)
      for (Eigen::Index c = 0; c < 2; ++c)
        kv.emplace_back("B_" + std::to_string(r + 1) + "_" + std::to_string(c + 1),
                        d.model.B(r, c));
    kv.emplace_back("care_relative_residual", d.lqr.relative_residual);
    kv.insert(kv.end(), kv_rounded.begin(), kv_rounded.end());

    se::make_out_dir(o);
    se::Reporter rep(o, "pendulum_lqr", 1.0 / se::kDeg, "deg");
    std::vector<std::string> plotted;
    if (o.controller == "none" || o.controller == "all") {
      const se::Run r = se::checked_run("pendulum_none", "physical", "open loop, delta = 0, M = 0",
                                        sim, [&](const SimulationOptions& s) {
                                          return simulate(vehicle, FixedInputs{}, preset.x0, s);
                                        });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (o.controller == "lqr" || o.controller == "all") {
      const slosh::Limited<LqrPolicy> policy(LqrPolicy(d), limits);
      const se::Run r = se::checked_run(
          "pendulum_lqr_thesis", "physical",
          "thesis LQR (Q = I, R = diag(10, 0.01)), physical plant, |delta| <= " +
              se::fmt(o.gimbal_limit_deg) + " deg, |M| <= " + se::fmt(o.moment_limit) + " N m",
          sim, [&](const SimulationOptions& s) { return simulate(vehicle, policy, preset.x0, s); });
      const double th = settling_time(r.traj, state_index::kTheta, 1e-3 * std::abs(preset.x0(2)));
      const double ps = settling_time(r.traj, 4, 1e-3 * std::abs(preset.x0(4)));
      const Eigen::VectorXd& x0 = preset.x0;
      const double Z0 = -std::sin(x0(2)) * x0(0) + std::cos(x0(2)) * x0(1);
      std::cout
          << "Settling (|.| below 1e-3 of its initial value for good): theta after "
          << se::fmt(th, 3) << " s, psi after " << se::fmt(ps, 3)
          << " s (slowest pole -0.33 1/s: 1e-3 in about 21 s).\n"
          << "v_z is not a design state: it ends near the inertial transverse velocity Z(0) = "
          << se::fmt(Z0, 3)
          << " m/s the vehicle started with, not at a regulated value (the thesis's "
          << "\"steady-state error in v_z\").\n";
      kv.emplace_back("settling_theta_s", th);
      kv.emplace_back("settling_psi_s", ps);
      kv.emplace_back("inertial_Z0", Z0);
      rep.add(r);
      plotted.push_back(r.name);
    }
    se::write_key_values(se::fs::path(o.out_dir) / "pendulum_lqr_thesis_design.csv", kv);
    rep.finish();
    return se::maybe_plot(o, "pendulum_lqr.gp", plotted) ? 0 : 1;
  });
}
