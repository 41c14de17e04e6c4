// SPDX-License-Identifier: MIT
// simulate(): accuracy against an analytic slosh mode, 660 s energy conservation, statistics,
// AD versus difference-quotient Jacobians, failures with partial trajectories, events, CSV.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "slosh/control/pd_attitude.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/plants/frozen_fuel.hpp"
#include "slosh/sample_models.hpp"
#include "support/instances/closed_loops.hpp"  // build-time device: shared instantiations

namespace slosh {
namespace {

// One damped mass-spring mode in a tank held fixed (prescribed zero body motion): exactly
// m s'' + c s' + k s = 0, whose solution from (s0, 0) is known in closed form.
struct HeldFixedMode {
  MassSpringVehicle<1> v;
  Eigen::Index size() const { return 6; }
  void rhs(double, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xd) const {
    const auto pm = v.fuel_response(x, Eigen::Vector3d::Zero());
    xd.setZero();
    xd(4) = x(5);
    xd(5) = pm.eta_ddot(0);
  }
};

double damped_solution(double m, double c, double k, double s0, double t) {
  const double zeta_w = c / (2.0 * m), wd = std::sqrt(k / m - zeta_w * zeta_w);
  return s0 * std::exp(-zeta_w * t) * (std::cos(wd * t) + zeta_w / wd * std::sin(wd * t));
}

TEST(Simulate, HeldFixedModeErrorTracksTolerance) {
  auto p = presets::avum_two_mass().parameters;
  p.modes.resize(1);
  HeldFixedMode prob{make_vehicle<1>(p)};
  const auto& q = p.modes[0];
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(6);
  x0(4) = 0.15;
  double previous = std::numeric_limits<double>::infinity();
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    CvodeOptions o{.rtol = rtol,
                   .atol = rtol * 1e-2,
                   .stop_time = 20.0,
                   .output = OutputGrid{.dt = 0.0, .count = 200}};
    const Trajectory sol = simulate_collect(prob, 0.0, x0, o);
    double err = 0.0;
    for (std::size_t i = 0; i < sol.t.size(); ++i)
      err = std::max(err, std::abs(sol.x[i](4) - damped_solution(q.m, q.c, q.k, 0.15, sol.t[i])));
    EXPECT_LT(err, previous) << "rtol " << rtol;
    // Global error of an adaptive code is a modest multiple of the local tolerance; 200x covers
    // the ~50 periods integrated here.
    EXPECT_LT(err / 0.15, 200.0 * rtol) << "rtol " << rtol;
    previous = err;
  }
}

// Without damping and thrust: BDF at rtol 1e-10 conserves energy to 1e-7 over the 660 s burn.
template <class V>
void expect_energy_conserved(const V& v, const Eigen::VectorXd& x0) {
  SimulationOptions opt;
  opt.cvode.rtol = 1e-10;
  opt.cvode.atol = 1e-12;
  opt.cvode.stop_time = 660.0;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 660};
  const Trajectory tr = simulate(v, FixedInputs{}, x0, opt);
  ASSERT_EQ(tr.t.back(), 660.0);
  const double E0 = v.energy(x0);
  double worst = 0.0;
  for (const auto& x : tr.x) worst = std::max(worst, std::abs(v.energy(x) - E0) / E0);
  EXPECT_LT(worst, 1e-7);
  EXPECT_GT(tr.stats.steps, 100);
  // The run's own energy balance says the same: no work is done (W = 0), r = E - E0.
  ASSERT_TRUE(tr.energy_balance.available) << tr.energy_balance.note;
  EXPECT_EQ(tr.work.back(), 0.0);
  EXPECT_NEAR(tr.energy_balance.max_abs_residual, worst * E0, 1e-9 * worst * E0);
}

TEST(Simulate, EnergyConservedOver660sMassSpring) {
  const auto v = make_vehicle<4>(samples::four_mass(false, 0.0));
  std::mt19937 rng(41);
  expect_energy_conserved(v, samples::random_state(4, rng, 0.2));
}

TEST(Simulate, EnergyConservedOver660sPendulum) {
  const auto v = make_vehicle<3>(samples::three_pendulums(false, 0.0));
  std::mt19937 rng(43);
  expect_energy_conserved(v, samples::random_state(3, rng, 0.8));
}

TEST(Simulate, StatisticsConsistentAndStopTimeHit) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = 60.0;
  const Trajectory tr = simulate(v, FixedInputs{0.001, 5.0}, preset.x0, opt);
  EXPECT_EQ(tr.t.front(), 0.0);
  EXPECT_EQ(tr.t.back(), 60.0);
  EXPECT_EQ(tr.t.size(), 1001u);  // default grid: 1000 intervals
  EXPECT_GE(tr.stats.total_rhs_evals, tr.stats.steps);
  EXPECT_GE(tr.stats.jac_evals, 1);
  EXPECT_EQ(tr.stats.lin_rhs_evals, 0);  // AD Jacobian: no RHS calls spent on it
  EXPECT_GT(tr.stats.last_step, 0.0);
  EXPECT_GT(tr.stats.wall_time_seconds, 0.0);
  ASSERT_EQ(tr.policy.size(), tr.t.size());
  EXPECT_EQ(tr.policy[10].command.delta, 0.001);
  EXPECT_EQ(tr.policy[10].requested.M, 5.0);
}

// AD and difference-quotient Newton Jacobians give the same trajectory within tolerance.
TEST(Simulate, AutodiffAndDifferenceQuotientJacobiansAgree) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions a, b;
  a.cvode.stop_time = b.cvode.stop_time = 100.0;
  a.cvode.rtol = b.cvode.rtol = 1e-9;
  a.cvode.atol = b.cvode.atol = 1e-11;
  b.cvode.jacobian = CvodeJacobian::DifferenceQuotient;
  const Trajectory ta = simulate(v, FixedInputs{0.002, 0.0}, preset.x0, a);
  const Trajectory tb = simulate(v, FixedInputs{0.002, 0.0}, preset.x0, b);
  ASSERT_EQ(ta.size(), tb.size());
  EXPECT_GT(tb.stats.lin_rhs_evals, 0);
  for (std::size_t k = 0; k < ta.size(); ++k) {
    const Eigen::VectorXd scale = ta.x[k].cwiseAbs().array() + 1e-3;
    // Each run carries a global error of order (periods integrated) x rtol; the two differ by
    // no more than 1e4 x rtol over these ~40 slosh periods.
    EXPECT_LT(((ta.x[k] - tb.x[k]).array() / scale.array()).abs().maxCoeff(), 1e-5)
        << "t = " << ta.t[k];
  }
}

TEST(Simulate, TooFewStepsFailsWithFlagAndKeepsPartialTrajectory) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;
  opt.cvode.max_steps = 20;
  try {
    (void)simulate(v, FixedInputs{}, preset.x0, opt);
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_EQ(e.flag_name(), "CV_TOO_MUCH_WORK");
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos);
    ASSERT_GE(e.partial().size(), 1u);
    EXPECT_LT(e.partial().t.back(), 660.0);
    EXPECT_NEAR(e.partial().t.back(), e.time(), 1e-12);
    EXPECT_EQ(e.partial().x.front(), preset.x0);
  }
}

// A policy that returns NaN after t = 1 s: the failure is reported, not propagated.
struct NaNAfterOneSecond {
  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>&) const {
    using S = typename D::Scalar;
    return {t > 1.0 ? S(std::numeric_limits<double>::quiet_NaN()) : S(0.0), S(0.0)};
  }
};

TEST(Simulate, NonFiniteRightHandSideIsReported) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = 5.0;
  try {
    (void)simulate(v, NaNAfterOneSecond{}, preset.x0, opt);
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    // The time reached is the last accepted step, just before the NaN appears at t > 1 s.
    EXPECT_GT(e.time(), 0.5);
    EXPECT_LE(e.time(), 1.0 + 1e-9);
    EXPECT_EQ(e.partial().t.back(), e.time());
    for (const auto& x : e.partial().x) EXPECT_TRUE(x.allFinite());
    EXPECT_EQ(e.partial().policy.size(), e.partial().size());
  }
}

// A policy that throws after t = 1 s: the failure carries the partial trajectory (with a
// policy sample for every state) and nests the policy's exception.
struct ThrowsAfterOneSecond {
  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>&) const {
    if (t > 1.0) throw std::domain_error("policy left its domain");
    return {typename D::Scalar(0.0), typename D::Scalar(0.0)};
  }
};

TEST(Simulate, PolicyExceptionIsNestedInTheFailure) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = 5.0;
  try {
    (void)simulate(v, ThrowsAfterOneSecond{}, preset.x0, opt);
    FAIL() << "expected IntegrationFailure";
  } catch (const IntegrationFailure& e) {
    EXPECT_NE(std::string(e.what()).find("policy left its domain"), std::string::npos) << e.what();
    EXPECT_NE(e.cause(), nullptr);
    EXPECT_THROW(std::rethrow_if_nested(e), std::domain_error);
    const Trajectory& partial = e.partial();
    ASSERT_FALSE(partial.t.empty());
    EXPECT_LE(partial.t.back(), 1.0 + 1e-12);
    EXPECT_EQ(partial.x.size(), partial.size());
    EXPECT_EQ(partial.policy.size(), partial.size());
    EXPECT_EQ(partial.names, state_names(v));
    EXPECT_GT(partial.stats.steps, 0);
  }
}

TEST(Simulate, EventStopsTheRun) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;
  // theta grows from 5 deg under a constant pitching moment; stop when it reaches 6 deg.
  opt.events.push_back([](double, const Eigen::Ref<const Eigen::VectorXd>& x) {
    return x(2) - 6.0 * presets::kDeg;
  });
  const Trajectory tr = simulate(v, FixedInputs{0.0, 50.0}, preset.x0, opt);
  ASSERT_EQ(tr.root_times.size(), 1u);
  EXPECT_EQ(tr.t.back(), tr.root_times[0]);
  EXPECT_NEAR(tr.x.back()(2), 6.0 * presets::kDeg, 1e-7);
  EXPECT_LT(tr.t.back(), 660.0);
}

TEST(Simulate, RejectsBadInitialState) {
  const auto v = make_vehicle<2>(presets::avum_two_mass().parameters);
  Eigen::VectorXd x0 = presets::avum_two_mass().x0;
  x0(1) = std::numeric_limits<double>::infinity();
  SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  EXPECT_THROW((void)simulate(v, FixedInputs{}, x0, opt), std::invalid_argument);
  EXPECT_THROW((void)simulate(v, FixedInputs{}, Eigen::VectorXd::Zero(3), opt),
               std::invalid_argument);
}

// No mission default in the integrator: without a stop time the run is refused, naming it.
TEST(Simulate, RejectsUnsetStopTime) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  try {
    (void)simulate(v, FixedInputs{}, preset.x0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("stop_time = nan: must be set", 0), 0U) << e.what();
  }
  SimulationOptions opt;
  opt.cvode.stop_time = preset.burn_time;  // the burn time belongs to the preset
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 4};
  opt.cvode.rtol = 1e-6;
  EXPECT_EQ(simulate(v, FixedInputs{}, preset.x0, opt).t.back(), 660.0);
}

// Columns of the common result by name: states (and outputs, see the tank responses).
TEST(Simulate, TrajectoryColumnsByName) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 4};
  const Trajectory tr = simulate(v, FixedInputs{0.01, 2.0}, preset.x0, opt);
  const std::vector<double> theta = tr.column("theta");
  ASSERT_EQ(theta.size(), tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k) EXPECT_EQ(theta[k], tr.x[k](2));
  EXPECT_EQ(tr.column("s_2_dot"), tr.state_column(7));
  EXPECT_THROW((void)tr.column("F_x"), std::invalid_argument);
  EXPECT_THROW((void)tr.state_column(8), std::invalid_argument);
  EXPECT_TRUE(tr.output_names.empty());
  EXPECT_TRUE(tr.root_events.empty());
}

TEST(Csv, HeaderAndStreamedRows) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  std::ostringstream os;
  CsvWriter w(os, state_names(v));
  EXPECT_EQ(os.str(),
            "t,v_x,v_z,theta,theta_dot,s_1,s_2,s_1_dot,s_2_dot,delta,M,delta_cmd,M_cmd,saturated,"
            "infeasible\n");
  SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  opt.cvode.output = OutputGrid{.dt = 0.0, .count = 4};
  std::size_t rows_seen_during_run = 0;
  const Trajectory tr = simulate(v, FixedInputs{0.01, 2.0}, preset.x0, opt,
                                 [&](double t, const Eigen::VectorXd& x, const PolicySample& s) {
                                   w(t, x, s);
                                   ++rows_seen_during_run;
                                 });
  EXPECT_EQ(rows_seen_during_run, 5u);
  std::istringstream is(os.str());
  std::string line;
  std::getline(is, line);
  int rows = 0;
  while (std::getline(is, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 14) << line;
  }
  EXPECT_EQ(rows, 5);
  std::ostringstream os2;
  CsvWriter w2(os2, state_names(make_vehicle<1>(presets::pendulum_table_4_1().parameters)),
               {"V", "V_dot"}, CsvColumns{.commanded = false});
  EXPECT_EQ(os2.str(), "t,v_x,v_z,theta,theta_dot,psi_1,psi_1_dot,delta,M,V,V_dot\n");
  // A streamed file of a failed run ends in a comment line, not in a row that looks valid.
  w.mark_failed("CVODE failed with CV_CONV_FAILURE\nat t = 1 s");
  EXPECT_NE(os.str().find("\n# FAILED: CVODE failed with CV_CONV_FAILURE at t = 1 s\n"),
            std::string::npos);
  // write_csv() writes simulate() trajectories only: one without policy samples is refused.
  Trajectory no_policy = tr;
  no_policy.policy.clear();
  EXPECT_THROW(write_csv("/nonexistent/never_written.csv", no_policy), std::invalid_argument);

  // write_csv(): the CSV and its metadata, both complete (written atomically).
  const std::string path =
      (std::filesystem::temp_directory_path() / "slosh_simulate_test_run.csv").string();
  write_csv(path, tr, CsvMetadata{.model = "two-mass \"AVUM\"", .rtol = 1e-8, .atol = 1e-10});
  std::ifstream meta(path + ".meta.json");
  const std::string m((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
  for (const char* key :
       {"\"library\": \"slosh ", "\"model\": \"two-mass \\\"AVUM\\\"\"", "\"status\": \"complete\"",
        "\"samples\": 5", "\"t_end\": 1", "\"rtol\": 1e-08",
        "\"energy_balance\": {\"available\": true", "\"columns\": [\"t\", \"v_x\""})
    EXPECT_NE(m.find(key), std::string::npos) << key << " in " << m;
  std::ifstream data(path);
  std::getline(data, line);
  EXPECT_EQ(line.substr(0, 6), "t,v_x,");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

// ---- Energy balance: r(t) = E(t) - E(0) - int power dt ---------------------------------------

// power(x, u) is dE/dt along the motion: equal to the directional derivative of energy() along
// derivative(x, u), taken by forward AD (an independent route through the kinetic energy of
// every body), at random states with thrust, gimbal, moment and damping.
template <class V>
void expect_power_is_energy_rate(const V& v, Eigen::Index modes, std::mt19937& rng) {
  using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  std::uniform_real_distribution<double> d(-0.1, 0.1);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd x = samples::random_state(modes, rng, 0.3);
    const Inputs<double> u{d(rng), 1e4 * d(rng)};
    const Eigen::VectorXd f = v.derivative(x, u);
    Eigen::Matrix<AD1, Eigen::Dynamic, 1> xa(x.size());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      xa(i).value() = x(i);
      xa(i).derivatives() = Eigen::Matrix<double, 1, 1>::Constant(f(i));
    }
    const double rate = v.energy(xa).derivatives()(0), power = v.power(x, u);
    EXPECT_NEAR(power, rate, 1e-9 * (std::abs(rate) + v.body().F * std::abs(x(0))))
        << "sample " << k;
  }
}

TEST(EnergyBalance, PowerIsTheRateOfEnergy) {
  std::mt19937 rng(7);
  expect_power_is_energy_rate(make_vehicle<4>(samples::four_mass(true, 2450.0)), 4, rng);
  expect_power_is_energy_rate(make_vehicle<3>(samples::three_pendulums(true, 2450.0)), 3, rng);
}

// The conservative case of the issue (uncontrolled, undamped two-mass vehicle with spin, no
// thrust) at the default tolerances: residual relative to the energy in play below 1e-8 over
// 100 s and 1e-7 over 660 s (measured 3.2e-9 and 1.4e-8 with BDF); a tolerance 100x tighter
// makes it smaller.
TEST(EnergyBalance, ConservativeRunAtTheDefaultTolerances) {
  const auto preset = presets::avum_two_mass();
  auto p = preset.parameters;
  p.body.F = 0.0;
  for (auto& m : p.modes) m.c = 0.0;
  const auto v = make_vehicle<2>(p);
  Eigen::VectorXd x0 = preset.x0;
  x0(state_index::kThetaDot) = 0.5;  // [rad/s]
  auto residual = [&](double stop, double rtol) {
    SimulationOptions o;
    o.cvode.stop_time = stop;
    o.cvode.rtol = rtol;
    const Trajectory tr = simulate(v, FixedInputs{}, x0, o);
    EXPECT_TRUE(tr.energy_balance.available);
    EXPECT_EQ(tr.energy_residual.size(), tr.size());
    EXPECT_EQ(tr.energy_residual.front(), 0.0);
    EXPECT_EQ(tr.stats.quadrature_evals > 0, true);
    return tr.energy_balance.max_relative_residual;
  };
  const double r100 = residual(100.0, 1e-8), r660 = residual(660.0, 1e-8);
  EXPECT_LT(r100, 1e-8);
  EXPECT_LT(r660, 1e-7);
  EXPECT_LT(residual(100.0, 1e-10), 0.5 * r100);
}

// The conservative case (issue #26): the undamped two-mass vehicle without thrust, at
// rest and spinning at 0.5 rad/s, so that the energy in play is the rotation's and the slosh's
// (not the axial kinetic energy, which hides the drift). The default BDF drifts 6.6e-7 over 100 s
// and 5.5e-6 over 660 s; conservative_options() (Adams, rtol 1e-11) reaches the goal of < 1e-8
// and < 1e-7 (measured 1.6e-11 and 1.3e-10) in fewer steps, and conserves both momenta. The
// Table 4.1 pendulum alike (measured 3.1e-11, 2.1e-10).
TEST(EnergyBalance, ConservativeOptionsConserve) {
  const auto check = [](const auto& v, Eigen::VectorXd x0, const char* name) {
    SCOPED_TRACE(name);
    x0(state_index::kVx) = x0(state_index::kVz) = 0.0;
    x0(state_index::kThetaDot) = 0.5;  // [rad/s]
    for (const double stop : {100.0, 660.0}) {
      SimulationOptions d;
      d.cvode.stop_time = stop;
      const Trajectory def = simulate(v, FixedInputs{}, x0, d);
      const Trajectory tr = simulate(v, FixedInputs{}, x0, conservative_options(stop));
      ASSERT_TRUE(tr.energy_balance.available);
      EXPECT_LT(tr.energy_balance.max_relative_residual, stop < 200 ? 1e-8 : 1e-7) << stop;
      EXPECT_GT(def.energy_balance.max_relative_residual, stop < 200 ? 1e-8 : 1e-7) << stop;
      EXPECT_LT(tr.stats.steps, def.stats.steps);
      // The invariants, computed from the states (independent of the balance's quadrature).
      const auto m0 = v.momentum(tr.x.front()), m1 = v.momentum(tr.x.back());
      EXPECT_LT((m1.inertial - m0.inertial).norm(), 1e-8 * m0.inertial.norm()) << stop;
      EXPECT_LT(std::abs(m1.angular_about_com - m0.angular_about_com),
                1e-9 * std::abs(m0.angular_about_com))
          << stop;
      const double e0 = v.energy(tr.x.front()), e1 = v.energy(tr.x.back());
      EXPECT_LT(std::abs(e1 - e0), (stop < 200 ? 1e-8 : 1e-7) * std::abs(e0)) << stop;
    }
  };
  const auto preset = presets::avum_two_mass();
  auto p = preset.parameters;
  p.body.F = 0.0;
  for (auto& m : p.modes) m.c = 0.0;
  check(make_vehicle<2>(p), preset.x0, "two-mass");
  const auto pp = presets::pendulum_table_4_1();
  auto q = pp.parameters;
  q.body.F = 0.0;
  for (auto& m : q.pendulums) m.epsilon = 0.0;
  check(make_vehicle<1>(q), pp.x0, "pendulum");
}

// With thrust, gimbal, moment and damping the energy changes by the work done: on a PD-held
// burn with a rate-damping moment the balance closes to the integration error, many orders
// below the energy change. (A vehicle left to tumble under a
// constant moment is a much harder problem: there the same tolerances leave 1e-5.)
TEST(EnergyBalance, ClosesWithThrustMomentAndDamping) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const PdAttitude pd = PdAttitude::tuned(v, preset.x0, 0.5, 0.7, 3.0 * presets::kDeg);
  auto policy = [pd](double t, const auto& x) {
    auto u = pd(t, x);
    u.M = -3e4 * x(state_index::kThetaDot);  // [N m]
    return u;
  };
  auto run = [&](double rtol) {
    SimulationOptions o;
    o.cvode.stop_time = 200.0;
    o.cvode.rtol = rtol;
    return simulate(v, policy, preset.x0, o);
  };
  const Trajectory coarse = run(1e-8), fine = run(1e-10);
  const EnergyBalance& b = coarse.energy_balance;
  ASSERT_TRUE(b.available);
  const double change = std::abs(v.energy(coarse.x.back()) - b.initial_energy);
  EXPECT_GT(change, 1e6 * b.max_abs_residual) << b.max_abs_residual;
  EXPECT_NEAR(coarse.work.back(), v.energy(coarse.x.back()) - b.initial_energy,
              b.max_abs_residual + 1e-12 * change);
  // Measured 4e-14 relative (2e-4 J of 6e9 J): the rounding of E itself, so a tighter
  // tolerance cannot lower it (the conservative test above shows the convergence).
  EXPECT_LT(b.max_relative_residual, 1e-11);
  EXPECT_LT(fine.energy_balance.max_relative_residual, 1e-11);
}

// The work rides in CVODE's state vector (slosh's N_Vector, CvodeVector::Slosh): across the
// work-precision range (rtol 1e-6 .. 1e-10) the energy balance changes the two-mass burn's step
// count by at most 2 % at rtol 1e-6 (measured +104 of 6311) and not at all at 1e-8 and 1e-10,
// where the trajectory stays bit-identical to the run without it; it adds at most three steps
// to the section 4.2.1 LQR burn (the work's error test caps CVODE's steps once the state has
// settled; uncontrolled, that burn's work drifts by 0.3-0.9 %). The residual stays at the size
// the CVODES quadrature of slosh 0.x gave (measured: 5.6e-8 .. 1.2e-11 for the LQR burn,
// 1.1e-7 .. 4e-11 for the two-mass burn, twice the 2e-11 of slosh 0.x at rtol 1e-10). The
// Serial vector flies the same states to the bit.
TEST(EnergyBalance, CarriedWorkAddsNoStepsAndKeepsTheResidual) {
  const auto p2 = presets::avum_two_mass();
  const auto v2 = make_vehicle<2>(p2.parameters);
  const MassSpringLyapunov law(thesis_mass_spring_gains());
  const auto pp = presets::pendulum_table_4_1();
  const auto vp = make_vehicle<1>(pp.parameters);
  const LqrPolicy lqr(samples::pendulum_lqr_design(vp));
  for (const double rtol : {1e-6, 1e-8, 1e-10}) {
    auto options = [rtol](bool balance, CvodeVector vector) {
      SimulationOptions o;
      o.cvode.rtol = rtol;
      o.cvode.atol = 1e-2 * rtol;
      o.cvode.stop_time = 660.0;
      o.cvode.output = OutputGrid{.dt = 0.0, .count = 20};
      o.cvode.vector = vector;
      o.energy_balance = balance;
      return o;
    };
    const Trajectory on =
        simulate_commanded_acceleration(v2, law, p2.x0, options(true, CvodeVector::Slosh));
    const Trajectory off =
        simulate_commanded_acceleration(v2, law, p2.x0, options(false, CvodeVector::Slosh));
    const Trajectory serial =
        simulate_commanded_acceleration(v2, law, p2.x0, options(false, CvodeVector::Serial));
    if (rtol < 1e-7) {
      EXPECT_EQ(on.stats.steps, off.stats.steps) << rtol;
      EXPECT_EQ(on.x.back(), off.x.back()) << rtol;
    } else {
      EXPECT_LE(std::abs(on.stats.steps - off.stats.steps), off.stats.steps / 50) << rtol;
    }
    EXPECT_EQ(serial.stats.steps, off.stats.steps) << rtol;
    EXPECT_EQ(serial.x.back(), off.x.back()) << rtol;
    EXPECT_GT(on.stats.quadrature_evals, 0);
    // Measured 1.1e-7 (1e-6), 7.7e-10 (1e-8), 4.1e-11 (1e-10; the CVODES quadrature at 10 rtol
    // gave 2.0e-11 there).
    EXPECT_LT(on.energy_balance.max_relative_residual, rtol) << rtol;

    const Trajectory lon = simulate(vp, lqr, pp.x0, options(true, CvodeVector::Slosh));
    const Trajectory loff = simulate(vp, lqr, pp.x0, options(false, CvodeVector::Slosh));
    EXPECT_GE(lon.stats.steps, loff.stats.steps) << rtol;
    EXPECT_LE(lon.stats.steps, loff.stats.steps + 3) << rtol;
    // Measured 5.6e-8 (1e-6), 1.5e-9 (1e-8), 1.2e-11 (1e-10); a drifting work gives 3e-3.
    EXPECT_LT(lon.energy_balance.max_relative_residual, 0.2 * rtol) << rtol;
  }
}

// Plants without an energy balance say so (FrozenFuel); the balance can be switched off; the
// commanded-acceleration plant has one; a plant behind a
// rate-limited gimbal has one (the vehicle's energy, the power under the actual gimbal angle).
TEST(EnergyBalance, AvailabilityIsReported) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions o;
  o.cvode.stop_time = 5.0;
  // The commanded-acceleration plant has one: the power of the forces that make the body follow
  // the command (tau = S r - c), real or fictitious.
  const Trajectory ideal = simulate_commanded_acceleration(
      v, MassSpringLyapunov(thesis_mass_spring_gains()), preset.x0, o);
  ASSERT_TRUE(ideal.energy_balance.available);
  EXPECT_LT(ideal.energy_balance.max_relative_residual, 1e-8);
  const FrozenFuel<instances::TwoMass> rigid(v);
  const Trajectory frozen = simulate(rigid, FixedInputs{}, Eigen::VectorXd(preset.x0.head(4)), o);
  EXPECT_FALSE(frozen.energy_balance.available);
  EXPECT_NE(frozen.energy_balance.note.find("no energy balance"), std::string::npos);
  EXPECT_TRUE(frozen.energy_residual.empty());
  EXPECT_TRUE(std::isnan(frozen.energy_balance.max_relative_residual));

  SimulationOptions off = o;
  off.energy_balance = false;
  const Trajectory plain = simulate(v, FixedInputs{}, preset.x0, off);
  EXPECT_FALSE(plain.energy_balance.available);
  EXPECT_NE(plain.energy_balance.note.find("off"), std::string::npos);
  EXPECT_EQ(plain.stats.quadrature_evals, 0);

  const instances::TwoMassServo servo(v, 0.05);
  Eigen::VectorXd xs = Eigen::VectorXd::Zero(servo.state_size());
  xs.head(v.state_size()) = preset.x0;
  const Trajectory behind = simulate(
      servo, instances::TwoMassActuated(servo, MassSpringLyapunov(thesis_mass_spring_gains())), xs,
      o);
  ASSERT_TRUE(behind.energy_balance.available);
  EXPECT_LT(behind.energy_balance.max_relative_residual, 1e-6);
}

// ---- Faults: every failure is an IntegrationFailure with the partial trajectory and the cause

// A policy whose report() (called at every sample) throws from t_fail on, and whose inputs
// turn non-finite from t_nan on (double-only: CVODE's difference quotient).
struct FaultyPolicy {
  double t_fail = 1e300, t_nan = 1e300, t_throw_rhs = 1e300;
  Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>&) const {
    if (t >= t_throw_rhs) throw std::runtime_error("policy broke in the RHS");
    if (t >= t_nan) return {std::numeric_limits<double>::quiet_NaN(), 0.0};
    return {0.0, 0.0};
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    if (t >= t_fail) throw std::runtime_error("report broke");
    PolicySample s;
    s.command = s.requested = (*this)(t, x);
    return s;
  }
  std::vector<std::string> extra_names() const { return {}; }
};

std::string nested_message(const std::exception& e) {
  try {
    std::rethrow_if_nested(e);
  } catch (const std::exception& inner) {
    return inner.what();
  }
  return "not nested";
}

TEST(Faults, AThrowingReportEndsInIntegrationFailureWithTheCauseNested) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions o;
  o.cvode.stop_time = 10.0;
  for (const double t_fail : {0.0, 5.0}) {  // at t0 and later
    try {
      (void)simulate(v, FaultyPolicy{.t_fail = t_fail}, preset.x0, o);
      ADD_FAILURE() << "no exception";
    } catch (const IntegrationFailure& e) {
      EXPECT_EQ(e.flag(), IntegrationError::kSampleFailed);
      EXPECT_NE(std::string(e.what()).find("recording the sample threw: report broke"),
                std::string::npos)
          << e.what();
      EXPECT_EQ(nested_message(e), "report broke");
      EXPECT_NEAR(e.time(), t_fail, 1e-12);
      // Everything before the failing sample is kept, and nothing after it.
      EXPECT_EQ(e.partial().size(), static_cast<std::size_t>(std::lround(t_fail / 0.01)));
      if (!e.partial().t.empty()) {
        EXPECT_LT(e.partial().t.back(), t_fail);
        EXPECT_EQ(e.partial().energy_residual.size(), e.partial().size());
      }
    }
  }
}

TEST(Faults, NonFiniteInputsAreNamed) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions o;
  o.cvode.stop_time = 10.0;
  try {  // at t0: the first sample
    (void)simulate(v, FaultyPolicy{.t_nan = 0.0}, preset.x0, o);
    ADD_FAILURE() << "no exception";
  } catch (const IntegrationFailure& e) {
    EXPECT_EQ(nested_message(e),
              "the policy returned non-finite inputs at t = 0 s: delta = nan "
              "rad, M = 0 N m");
  }
  try {  // later: inside the right-hand side, where the vehicle names what went wrong
    (void)simulate(v, FaultyPolicy{.t_nan = 2.0}, preset.x0, o);
    ADD_FAILURE() << "no exception";
  } catch (const IntegrationFailure& e) {
    const std::string m = nested_message(e);
    EXPECT_NE(m.find("non-finite state derivative: d(v_x)/dt = nan at state (v_x = "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find(") under delta = nan rad, M = 0 N m"), std::string::npos) << m;
    EXPECT_GT(e.partial().size(), 100u);
    EXPECT_LT(e.time(), 2.0);
  }
}

// With fixed-point iteration (no Jacobian) a throwing right-hand side still stops at once:
// CVODE is told the failure is unrecoverable (return -1), so it does not retry with ever
// smaller steps.
TEST(Faults, AThrowingRhsStopsAtOnceWithFixedPointIteration) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  for (const CvodeIteration it : {CvodeIteration::FixedPoint, CvodeIteration::Newton}) {
    SimulationOptions o;
    o.cvode.stop_time = 10.0;
    o.cvode.iteration = it;
    o.cvode.method = CvodeMethod::Adams;
    try {
      (void)simulate(v, FaultyPolicy{.t_throw_rhs = 3.0}, preset.x0, o);
      ADD_FAILURE() << "no exception";
    } catch (const IntegrationFailure& e) {
      // Newton: CV_RHSFUNC_FAIL; fixed point: CV_CONV_FAILURE (its solver reports any failed
      // RHS as non-convergence), after a handful of attempts instead of 100 000 steps.
      EXPECT_TRUE(e.flag_name() == "CV_RHSFUNC_FAIL" || e.flag_name() == "CV_CONV_FAILURE")
          << e.what();
      EXPECT_EQ(nested_message(e), "policy broke in the RHS");
      EXPECT_LT(e.time(), 3.0);
      EXPECT_GT(e.time(), 2.9);
      EXPECT_LT(e.partial().stats.steps, 2000) << e.what();
    }
  }
}

// An output schedule whose trajectory cannot fit in memory is refused before anything is
// allocated (1e11 samples of a two-mass state: about 26 TB).
TEST(Faults, AnOutputCountBeyondMemoryIsRefused) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  SimulationOptions o;
  o.cvode.stop_time = 660.0;
  o.cvode.output = OutputGrid{.dt = 0.0, .count = 100'000'000'000};
  try {
    (void)simulate(v, FixedInputs{}, preset.x0, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("output.count = 1e+11: gives 100000000001 samples", 0), 0u) << m;
    EXPECT_NE(m.find("GB of memory: use fewer output samples"), std::string::npos) << m;
  }
  o.cvode.output = OutputGrid{.dt = 1e-9, .count = 0};  // the same through dt
  EXPECT_THROW((void)simulate(v, FixedInputs{}, preset.x0, o), std::invalid_argument);
}

// Every public function that takes a state checks its size, in release builds too.
TEST(Faults, WrongStateSizesAreRefusedInReleaseBuilds) {
  const auto v = make_vehicle<2>(presets::avum_two_mass().parameters);
  const Eigen::VectorXd short_x = Eigen::VectorXd::Zero(3);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message([&] { (void)v.derivative(short_x, Inputs<double>{}); }),
            "Vehicle::compute: x.size() = 3: must equal the state size 4 + 2N = 8");
  Eigen::VectorXd xdot(5);
  EXPECT_EQ(message([&] { v.derivative(presets::avum_two_mass().x0, Inputs<double>{}, xdot); }),
            "Vehicle::derivative: xdot.size() = 5: must equal the state size 4 + 2N = 8");
  EXPECT_NE(message([&] { (void)v.energy(short_x); }).find("Vehicle::kinetic_energy: x.size() = 3"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)v.momentum(short_x); }).find("Vehicle::momentum"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)v.mass_matrix(short_x); }).find("Vehicle::mass_matrix"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)v.power(short_x, Inputs<double>{}); }).find("x.size() = 3"),
            std::string::npos);
}

}  // namespace
}  // namespace slosh
