// SPDX-License-Identifier: MIT
// Mass-spring LQR (section 3.2.1): the thesis's uncontrollable (3.33), the proper linearization,
// and our working design.
//
// 1. Thesis: A, B as printed in section 3.2.1 (state (3.33) [v_z, v_z_dot, theta, theta_dot, s1,
//    s1_dot] at v_x = 3000 m/s), Q = I, R = diag(10, 0.1): controllability report and the LQR
//    error.
// 2. Proper linearization (AD of the vehicle, Table 3.1): state [v_z, theta, theta_dot, s_n,
//    s_n_dot] at frozen v_x, inputs [delta, M], for one inner mass (the thesis's case) and for two;
//    the weak mode near lambda = 0 (direction theta - v_z/v_x of the velocity vector) and what LQR
//    with Q = I makes of it.
// 3. Ours (labelled "ours" everywhere): the same linearization in the coordinates
//    [Z, theta, theta_dot, s_n, s_n_dot], Z = -sin(theta) v_x + cos(theta) v_z the inertial
//    transverse velocity (linearized Z = v_z - v_x theta), with the term -a_x theta that the
//    frozen- v_x linearization drops: thrust along a pitched body turns the velocity vector, Z_dot
//    = a_x (delta - theta) + slosh forces. In these coordinates the weak mode is steerable through
//    theta (thrust direction) instead of only through the gimbal's side force, and v_x drops out of
//    the model, so one gain serves the whole burn (checked at 3000..4500 m/s). Weights by Bryson's
//    rule (sizes below); Z is evaluated exactly from the state (nonlinear); flown on the two-mass
//    physical plant with the gimbal and moment limits: run two_mass_lqr_ours.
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

/// Weights of our design: characteristic sizes (Bryson's rule, Q = diag(1/size^2)).
struct OurWeights {
  double Z = 15.0;          ///< inertial transverse velocity Z [m/s] (112 m/s at t = 0)
  double theta = 0.1;       ///< theta [rad]: sets how hard the vehicle pitches to turn the velocity
  double theta_dot = 0.05;  ///< [rad/s]
  double s = 0.1;           ///< slosh displacement [m]
  double s_dot = 0.3;       ///< slosh rate [m/s]
  double moment = 50.0;     ///< M [N m]; delta's size is the gimbal limit
};

const std::array<InputChannel, 2> kInputs{InputChannel::kDelta, InputChannel::kMoment};
const std::vector<double> kSpeeds{3000.0, 3500.0, 4000.0, 4500.0};  // design speeds [m/s]

/// Our design at speed V: the vehicle's linearization at (v_x = V, rest) transformed to
/// xi = [Z, theta, theta_dot, s1, s2, s1_dot, s2_dot] with Z = v_z - V theta, plus the
/// -a_x theta term of Z_dot. The returned design's model is the xi model, its K acts on xi.
LqrDesign our_design(const MassSpringVehicle<2>& v, double V, const OurWeights& wt,
                     double delta_size) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
  x(0) = V;
  const std::array<Eigen::Index, 7> states{1, 2, 3, 4, 5, 6, 7};
  LqrDesign d;
  d.model = linearize(v, x, Inputs<double>{}, states, kInputs);
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(7, 7);
  T(0, 1) = -V;  // Z = v_z - V theta
  d.model.A = T * d.model.A * T.inverse();
  d.model.B = T * d.model.B;
  d.model.A(0, 1) -= v.nominal_axial_acceleration();  // Z_dot = ... - a_x theta
  Eigen::VectorXd scale(7);
  scale << wt.Z, wt.theta, wt.theta_dot, wt.s, wt.s, wt.s_dot, wt.s_dot;
  const Eigen::MatrixXd Q = scale.cwiseInverse().cwiseAbs2().asDiagonal();
  const Eigen::Vector2d input_scale(delta_size, wt.moment);
  const Eigen::MatrixXd R = input_scale.cwiseInverse().cwiseAbs2().asDiagonal();
  ControllabilityOptions co;  // measured on the states and inputs scaled by their sizes
  co.state_scale = scale;
  co.input_scale = input_scale;
  d.controllability = controllability(d.model.A, d.model.B, co);
  d.lqr = lqr(d.model.A, d.model.B, Q, R);
  d.x_ref = x;
  d.u_ref = {};
  return d;
}

/// Our policy: u = -K xi(x) with the exact Z = -sin(theta) v_x + cos(theta) v_z (nonlinear in
/// the state; its linearization is Z = v_z - v_x theta). A template over the state scalar (runs
/// on AD scalars for the CVODE Jacobian).
class SteeringLqr {
 public:
  explicit SteeringLqr(const LqrDesign& design) : K_(design.lqr.K) {}

  template <class D>
  Inputs<typename D::Scalar> operator()(double /*t*/, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    using std::cos;
    using std::sin;
    const S Z = -sin(x(2)) * x(0) + cos(x(2)) * x(1);
    Inputs<S> u{S(0), S(0)};
    for (Eigen::Index r = 0; r < 2; ++r) {
      S acc = K_(r, 0) * Z;
      for (Eigen::Index c = 1; c < 7; ++c) acc += K_(r, c) * x(c + 1);
      (r == 0 ? u.delta : u.M) = -acc;
    }
    return u;
  }

 private:
  Eigen::Matrix<double, 2, 7> K_;
};

double slowest(const Eigen::VectorXcd& poles) {
  double s = -1e300;
  for (Eigen::Index i = 0; i < poles.size(); ++i) s = std::max(s, poles(i).real());
  return s;
}

void print_poles(const std::string& title, const Eigen::VectorXcd& p) {
  std::cout << title;
  for (Eigen::Index i = 0; i < p.size(); ++i)
    std::cout << (i ? ", " : " ") << se::complex_str(p(i), 4);
  std::cout << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Mass-spring LQR of section 3.2.1: the thesis's state (3.33) is uncontrollable (report and "
      "LQR error), "
      "the proper linearization has a weak mode, and our design (inertial transverse velocity as a "
      "state, "
      "Bryson weights) flown on the two-mass plant (Table 3.1) with gimbal/moment limits: run "
      "two_mass_lqr_ours."};
  app.set_version_flag("--version", std::string("slosh ") + SLOSH_VERSION_STRING);
  slosh::remove_temporaries_on_signals();  // no .tmp file left behind by Ctrl-C or a kill
  se::CommonOptions o;
  se::add_common_options(app, o, {"none", "lqr", "all"}, "lqr", 0.5, "m");
  double z_size = OurWeights{}.Z, theta_size = OurWeights{}.theta;
  app.add_option("--z-size", z_size,
                 "our design: size of the inertial transverse velocity Z in Q [m/s]")
      ->capture_default_str()
      ->check(se::finite_number(0.0, 1e6, true));
  app.add_option("--theta-size", theta_size,
                 "our design: size of theta in Q [rad] (larger: harder pitch-over, faster)")
      ->capture_default_str()
      ->check(se::finite_number(0.0, 10.0, true));
  CLI11_PARSE(app, argc, argv);
  if (!se::check_common(o)) return 2;

  return se::guarded([&] {
    std::cout.precision(6);
    const auto preset = presets::avum_two_mass();
    const auto vehicle = make_vehicle<2>(preset.parameters);
    const ActuatorLimits limits = se::limits_of(o);
    validate(limits);
    const SimulationOptions sim = se::simulation_options(o, 1.0);
    std::vector<std::pair<std::string, double>> kv;

    // ---- 1. The thesis's matrices ---------------------------------------------------------
    std::cout << "=== 1. Thesis, section 3.2.1: state (3.33) [v_z, v_z_dot, theta, theta_dot, s1, "
                 "s1_dot], "
                 "A and B as printed at v_x = 3000 m/s ===\n";
    const double vx = 3000.0;
    const Eigen::MatrixXd At = samples::printed_mass_spring_lqr_A(vx);  // sample_models.hpp
    const Eigen::MatrixXd Bt = samples::printed_mass_spring_lqr_B();
    se::print_matrix(std::cout, "A (printed, v_x = 3000 m/s):", At);
    se::print_matrix(std::cout, "B (printed):", Bt);
    const ControllabilityReport thesis_rep = controllability(At, Bt);
    std::cout << to_string(thesis_rep);
    std::cout
        << "Row 2 (the derivative of v_z_dot) is zero in A and in B: v_z_dot is carried as a state "
           "without dynamics, so the pair is uncontrollable by construction (docs/reproduction.md, "
           "section 3.2.1).\n";
    const Eigen::Matrix2d Rt = samples::mass_spring_lqr_R();
    bool thesis_failed = false;
    try {
      (void)lqr(At, Bt, Eigen::MatrixXd::Identity(6, 6), Rt);
      std::cout << "LQR (Q = I, R = diag(10, 0.1)): unexpectedly solved\n";
    } catch (const std::exception& e) {
      thesis_failed = true;
      std::cout << "LQR (Q = I, R = diag(10, 0.1)) fails, as in the thesis: " << e.what() << "\n";
    }
    kv.emplace_back("thesis_kalman_rank", static_cast<double>(thesis_rep.kalman_rank));
    kv.emplace_back("thesis_uncontrollable", thesis_rep.any_uncontrollable ? 1.0 : 0.0);
    kv.emplace_back("thesis_lqr_failed", thesis_failed ? 1.0 : 0.0);

    // ---- 2. Proper linearization ----------------------------------------------------------
    std::cout
        << "\n=== 2. Proper linearization (automatic differentiation of the vehicle, Table 3.1), "
           "state [v_z, theta, theta_dot, s_n, s_n_dot] at v_x = 3000 m/s, inputs [delta, M] ===\n";
    {
      auto p1 = preset.parameters;
      p1.modes.resize(1);
      const auto v1 = make_vehicle<1>(p1);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
      x(0) = vx;
      const std::array<Eigen::Index, 5> st{1, 2, 3, 4, 5};
      const LqrDesign d =
          design_lqr(v1, x, Inputs<double>{}, st, kInputs, Eigen::MatrixXd::Identity(5, 5), Rt);
      std::cout << "One inner mass (m1 = 195 kg, as the thesis's state (3.33)):\n";
      se::print_matrix(std::cout, "A:", d.model.A);
      se::print_matrix(std::cout, "B:", d.model.B);
      std::cout << to_string(d.controllability);
      const double s = slowest(d.lqr.closed_loop_poles);
      se::print_matrix(std::cout, "LQR with Q = I, R = diag(10, 0.1) solves; K:", d.lqr.K);
      print_poles("  closed-loop poles:", d.lqr.closed_loop_poles);
      std::cout
          << "  slowest pole " << s << " 1/s: time constant " << se::fmt(-1.0 / s, 3)
          << " s, far beyond the 660 s burn: the weak mode (theta - v_z/v_x) is left alone.\n";
      kv.emplace_back("proper1_weak", d.controllability.any_weak ? 1.0 : 0.0);
      kv.emplace_back("proper1_weakest_sigma", d.controllability.weakest_normalized_sigma_min);
      kv.emplace_back("proper1_slowest_time_constant_s", -1.0 / s);
    }
    {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
      x(0) = vx;
      const std::array<Eigen::Index, 7> st{1, 2, 3, 4, 5, 6, 7};
      const Eigen::Matrix2d R2 = samples::mass_spring_lqr_R();
      const LqrDesign d = design_lqr(vehicle, x, Inputs<double>{}, st, kInputs,
                                     Eigen::MatrixXd::Identity(7, 7), R2);
      std::cout << "\nTwo inner masses (the plant flown below):\n" << to_string(d.controllability);
      const double s = slowest(d.lqr.closed_loop_poles);
      std::cout << "  LQR with Q = I, R = diag(10, 0.1): slowest pole " << s
                << " 1/s (time constant " << se::fmt(-1.0 / s, 3) << " s)\n";
      kv.emplace_back("proper2_weakest_sigma", d.controllability.weakest_normalized_sigma_min);
      kv.emplace_back("proper2_slowest_time_constant_s", -1.0 / s);
    }

    // ---- 3. Ours --------------------------------------------------------------------------
    OurWeights wt;
    wt.Z = z_size;
    wt.theta = theta_size;
    std::cout << "\n=== 3. OUR design (not in the thesis): state [Z, theta, theta_dot, s1, s2, "
                 "s1_dot, s2_dot], "
                 "Z = -sin(theta) v_x + cos(theta) v_z the inertial transverse velocity, Z_dot = "
                 "a_x (delta - "
                 "theta) + ... ===\n"
              << "Weights (Bryson sizes): Z " << wt.Z << " m/s, theta " << wt.theta
              << " rad, theta_dot " << wt.theta_dot << " rad/s, s_n " << wt.s << " m, s_n_dot "
              << wt.s_dot << " m/s; delta " << o.gimbal_limit_deg << " deg, M " << wt.moment
              << " N m.\n"
              << "Designed at v_x = 3000, 3500, 4000, 4500 m/s (the burn goes from 3000 to about "
                 "4170 m/s):\n";
    std::vector<LqrDesign> designs;
    for (std::size_t i = 0; i < kSpeeds.size(); ++i) {
      designs.push_back(our_design(vehicle, kSpeeds[i], wt, limits.delta_max));
      const LqrDesign& d = designs.back();
      const double s = slowest(d.lqr.closed_loop_poles);
      std::cout << "  v_x = " << kSpeeds[i] << " m/s: slowest pole " << se::fmt(s, 4)
                << " 1/s (time constant " << se::fmt(-1.0 / s, 3)
                << " s), weakest scaled PBH value "
                << se::fmt(d.controllability.weakest_normalized_sigma_min, 3)
                << (d.controllability.any_weak ? " (weak)" : "") << "\n";
      const std::string sfx = "_" + std::to_string(i);
      kv.emplace_back("ours_speed" + sfx, kSpeeds[i]);
      kv.emplace_back("ours_slowest_pole" + sfx, s);
      kv.emplace_back("ours_weakest_sigma" + sfx, d.controllability.weakest_normalized_sigma_min);
    }
    const double k_spread =
        (designs.back().lqr.K - designs.front().lqr.K).norm() / designs.front().lqr.K.norm();
    std::cout
        << "  relative change of K from 3000 to 4500 m/s: " << se::fmt(k_spread, 2)
        << ". In these coordinates v_x drops out of the linear model (Z_dot = a_z - a_x theta, and "
           "the attitude and slosh rows see only a_z), so one gain serves the whole burn: no "
           "schedule "
           "is needed.\n";
    kv.emplace_back("ours_K_relative_spread", k_spread);
    for (Eigen::Index r = 0; r < 2; ++r)
      for (Eigen::Index c = 0; c < 7; ++c)
        kv.emplace_back("ours_K_" + std::to_string(r + 1) + "_" + std::to_string(c + 1),
                        designs.front().lqr.K(r, c));
    std::cout << "\nAt v_x = 3000 m/s:\n" << to_string(designs.front().controllability);
    se::print_matrix(
        std::cout,
        "K (rows delta [rad], M [N m]; columns Z, theta, theta_dot, s1, s2, s1_dot, s2_dot):",
        designs.front().lqr.K);
    print_poles("closed-loop poles:", designs.front().lqr.closed_loop_poles);
    se::make_out_dir(o);
    se::Reporter rep(o, "mass_spring_lqr", 1.0, "m");
    std::vector<std::string> plotted;
    if (o.controller == "none" || o.controller == "all") {
      const se::Run r = se::checked_run("two_mass_none", "physical", "open loop, delta = 0, M = 0",
                                        sim, [&](const SimulationOptions& s) {
                                          return simulate(vehicle, FixedInputs{}, preset.x0, s);
                                        });
      rep.add(r);
      plotted.push_back(r.name);
    }
    if (o.controller == "lqr" || o.controller == "all") {
      const slosh::Limited<SteeringLqr> policy(SteeringLqr(designs.front()), limits);
      const se::Run r = se::checked_run(
          "two_mass_lqr_ours", "physical",
          "OUR LQR (inertial transverse velocity Z as a state), physical plant, "
          "|delta| <= " +
              se::fmt(o.gimbal_limit_deg) + " deg, |M| <= " + se::fmt(o.moment_limit) + " N m",
          sim, [&](const SimulationOptions& s) { return simulate(vehicle, policy, preset.x0, s); });
      double peak = 0.0, t_peak = 0.0;
      for (std::size_t k = 0; k < r.traj.size(); ++k) {
        if (std::abs(r.traj.x[k](2)) > peak) {
          peak = std::abs(r.traj.x[k](2));
          t_peak = r.traj.t[k];
        }
      }
      std::cout << "The manoeuvre: the vehicle pitches to |theta| = " << se::fmt(peak / se::kDeg, 3)
                << " deg (t = " << se::fmt(t_peak, 3)
                << " s) so that the thrust turns the velocity vector, then returns as Z "
                << "decays with the slow pole.\n";
      kv.emplace_back("ours_peak_theta_deg", peak / se::kDeg);
      rep.add(r);
      plotted.push_back(r.name);
    }
    se::write_key_values(se::fs::path(o.out_dir) / "two_mass_lqr_ours_design.csv", kv);
    rep.finish();
    // Beside it, when present (scripts/reproduce.sh runs two_mass_lyapunov first, same limits),
    // the limited Lyapunov run on the same plant.
    if (o.controller != "none" &&
        se::fs::exists(se::fs::path(o.out_dir) / "two_mass_lyapunov_limited.csv"))
      plotted.push_back("two_mass_lyapunov_limited");
    return se::maybe_plot(o, "mass_spring_lqr.gp", plotted) ? 0 : 1;
  });
}
