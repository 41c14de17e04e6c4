// SPDX-License-Identifier: MIT
// An element with two coordinates (support/sliding_pendulum.hpp, a test-only element written in
// that file alone) goes through everything a library element does: the vehicle property suite,
// the state layout, linearization (its frequencies are the pendulum's and the spring's in the
// light-slosh limit), simulate() against a fixed-step reference, the CSV writer and a campaign
// scenario.
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "slosh/campaign/campaign.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/cvode.hpp"
#include "slosh/sample_models.hpp"
#include "support/rk4.hpp"
#include "support/sliding_pendulum.hpp"
#include "support/vehicle_properties.hpp"

namespace slosh::test {
namespace {

/// Two sliding-hinge pendulums of different sizes, hinged on both sides of the tank centre.
std::vector<SlidingPendulumParameters> two_sliding(bool damped) {
  const double d = damped ? 1.0 : 0.0;
  return {{40.0, 0.6, 0.35, -0.2, 400.0, 40.0 * d, 3.0 * d},
          {12.0, 0.1, 0.2, 0.3, 120.0, 10.0 * d, 0.5 * d}};
}
RigidBody avum_body(double F) {
  RigidBody b = presets::avum_two_mass().parameters.body;
  b.F = F;
  return b;
}
const FixedMass kFixed{180.0, 12.0, -0.1};

struct TwoSliding {
  using V = VehicleOf<Planar, Elements<SlidingPendulum, 2>>;
  static V make(bool damped, double F) {
    const auto p = two_sliding(damped);
    return V(avum_body(F), kFixed, p, true);
  }
  static constexpr double kEta = 0.3;
  static constexpr bool kAxiallyRigid = false;  // the hinge slides under axial acceleration
  static constexpr double kStep = 2.5e-4;  // RK4 drift of H: 1.1e-8 at 1e-3 s, 1.0e-9 at 5e-4 s
};
struct SlidingDynamic {
  using V = VehicleOf<Planar, Elements<SlidingPendulum>>;
  static V make(bool damped, double F) {
    const auto p = two_sliding(damped);
    return V(avum_body(F), FixedMass{0.0, 0.0, 0.0}, p, false);
  }
  static constexpr double kEta = 0.3;
  static constexpr bool kAxiallyRigid = false;
  static constexpr double kStep = 2.5e-4;  // RK4 drift of H: 1.1e-8 at 1e-3 s, 1.0e-9 at 5e-4 s
};
struct SlidingAndMassSpring {
  using V = VehicleOf<Planar, Elements<MassSpringElement, 1>, Elements<SlidingPendulum, 1>>;
  static V make(bool damped, double F) {
    MassSpringMode ms = presets::avum_two_mass().parameters.modes[0];
    if (!damped) ms.c = 0.0;
    const auto sp = two_sliding(damped);
    return V(avum_body(F), kFixed, true, std::span<const MassSpringMode>(&ms, 1),
             std::span<const SlidingPendulumParameters>(sp.data(), 1));
  }
  static constexpr double kEta = 0.3;
  static constexpr bool kAxiallyRigid = false;
  static constexpr double kStep = 2.5e-4;  // RK4 drift of H: 1.1e-8 at 1e-3 s, 1.0e-9 at 5e-4 s
};

}  // namespace

using TwoCoordinateConfigs = ::testing::Types<TwoSliding, SlidingDynamic, SlidingAndMassSpring>;
INSTANTIATE_TYPED_TEST_SUITE_P(TwoCoordinates, VehicleProperties, TwoCoordinateConfigs);

namespace {

TEST(TwoCoordinateElement, StateLayoutNamesEveryCoordinate) {
  const auto v = SlidingAndMassSpring::make(true, 2000.0);
  EXPECT_EQ(v.mode_count(), 2);
  EXPECT_EQ(v.coordinate_count(), 3);
  EXPECT_EQ(v.state_size(), 10);
  const StateLayout<> l = v.layout();
  const std::vector<std::string> expected{"v_x",   "v_z", "theta",   "theta_dot", "s_1",
                                          "phi_2", "u_2", "s_1_dot", "phi_2_dot", "u_2_dot"};
  EXPECT_EQ(l.names(), expected);
  EXPECT_EQ(v.state_names(), expected);
  EXPECT_EQ(l.index_of("u_2"), 6);
  EXPECT_EQ(l.coordinate(2), 6);
  EXPECT_EQ(l.rate(2), 9);
  EXPECT_THROW((void)l.index_of("psi_1"), std::invalid_argument);
  // Element n is numbered over the vehicle in errors too.
  auto bad = two_sliding(true);
  bad[0].k = -1.0;
  MassSpringMode ms = presets::avum_two_mass().parameters.modes[0];
  try {
    (void)SlidingAndMassSpring::V(avum_body(1.0), kFixed, true,
                                  std::span<const MassSpringMode>(&ms, 1),
                                  std::span<const SlidingPendulumParameters>(bad.data(), 1));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sliding_pendulums[1].k"), std::string::npos) << e.what();
  }
}

// On a very heavy hub under thrust, the linearization about the steady state (the hinge's spring
// compressed by the bob's inertial load, u* = -m a / k) has the pendulum's frequency
// sqrt(m a l / (m l^2 + I)) (a compound pendulum: the bob's inertia I turns with the rod) and the
// spring's sqrt(k / m) for every element (the independent closed forms; the coupling to a
// 1e9 kg hub is of relative size 1e-8).
TEST(TwoCoordinateElement, LinearizedFrequenciesArePendulumAndSpring) {
  RigidBody hub{1e9, 1e9, 1e9, 0.5, 1.0};  // F at RigidBody's plausible maximum, 1e9 N
  const auto p = two_sliding(false);
  const TwoSliding::V v(hub, kFixed, p, true);
  const double a = v.nominal_axial_acceleration();
  Eigen::VectorXd x0 = v.zero_state();
  x0(Planar::kVx) = 100.0;
  for (int n = 0; n < 2; ++n) x0(Planar::kRigidStates + 2 * n + 1) = -p[n].m * a / p[n].k;
  // The steady state: no slosh acceleration.
  const Eigen::VectorXd xd = v.derivative(x0, Inputs<double>{});
  EXPECT_LT(xd.segment(Planar::kRigidStates, 8).cwiseAbs().maxCoeff(), 1e-9);
  std::vector<Eigen::Index> states;
  for (Eigen::Index i = 0; i < v.state_size(); ++i) states.push_back(i);
  const std::vector<InputChannel> inputs{InputChannel::kDelta};
  const auto lm = linearize(v, x0, Inputs<double>{}, states, inputs);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(lm.A).eigenvalues();
  for (int n = 0; n < 2; ++n) {
    const double pendulum = std::sqrt(p[n].m * a * p[n].a / (p[n].m * p[n].a * p[n].a + p[n].I));
    for (const double w : {pendulum, std::sqrt(p[n].k / p[n].m)}) {
      double best = 1e300;
      for (Eigen::Index i = 0; i < ev.size(); ++i)
        best = std::min(best, std::abs(ev(i) - std::complex<double>(0.0, w)));
      EXPECT_LT(best, 1e-6 * w) << "element " << n << ", omega " << w;
    }
  }
}

// simulate() (BDF with the AD Jacobian) follows a fixed-step RK4 reference over 20 s under a
// constant gimbal angle and moment, and its energy balance closes.
TEST(TwoCoordinateElement, SimulateFollowsTheReferenceAndClosesTheEnergyBalance) {
  const auto v = SlidingAndMassSpring::make(true, 2400.0);
  Eigen::VectorXd x0 = v.zero_state();
  x0 << 3000.0, 2.0, 0.05, -0.01, 0.1, 0.2, -0.01, 0.0, 0.1, 0.0;
  const FixedInputs policy{0.01, 5.0};
  SimulationOptions opt;
  opt.cvode.stop_time = 20.0;
  opt.cvode.rtol = 1e-11;
  opt.cvode.atol = 1e-12;
  const Trajectory tr = simulate(v, policy, x0, opt);
  const Eigen::VectorXd ref = rk4_integrate(
      [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        return v.derivative(x, Inputs<double>{0.01, 5.0});
      },
      x0, 1e-3, 20000, [](long, const Eigen::VectorXd&) {});
  const Eigen::VectorXd& xe = tr.x.back();
  for (Eigen::Index i = 1; i < xe.size(); ++i)
    EXPECT_NEAR(xe(i), ref(i), 1e-6 * (1.0 + std::abs(ref(i)))) << tr.names[i];
  EXPECT_NEAR(xe(0), ref(0), 1e-9 * std::abs(ref(0)));
  ASSERT_TRUE(tr.energy_balance.available);
  EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-8);
  EXPECT_GT(tr.max_abs_slosh, 0.1);
}

// The CSV writer names every column from the layout, two per element coordinate.
TEST(TwoCoordinateElement, CsvWriterNamesEveryColumn) {
  const auto v = TwoSliding::make(true, 2400.0);
  Eigen::VectorXd x0 = v.zero_state();
  x0(Planar::kVx) = 3000.0;
  x0(Planar::kRigidStates) = 0.1;
  SimulationOptions opt;
  opt.cvode.stop_time = 1.0;
  const Trajectory tr = simulate(v, FixedInputs{0.0, 0.0}, x0, opt);
  const auto path = std::filesystem::temp_directory_path() / "slosh_two_coordinate_test.csv";
  write_csv(path.string(), tr);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(0, header.find(",delta")),
            "t,v_x,v_z,theta,theta_dot,phi_1,u_1,phi_2,u_2,phi_1_dot,u_1_dot,phi_2_dot,u_2_dot");
  std::string row;
  std::getline(in, row);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
  in.close();
  std::filesystem::remove(path);
  std::filesystem::remove(path.string() + ".meta.json");
}

// A campaign scenario over the element's spring: identical records on 1 and 2 threads, every
// run complete, and the metrics read the slosh coordinates through the layout.
TEST(TwoCoordinateElement, CampaignScenario) {
  campaign::Scenario s;
  s.name = "sliding_pendulums";
  s.parameters = {{"sliding[0].k", 400.0, "N/m", "hinge spring of element 0"}};
  s.modes = TwoSliding::make(true, 1.0).coordinate_count();
  s.envelope_times = {0.0, 1.0, 2.0};
  s.run = [](std::span<const double> values) {
    auto p = two_sliding(true);
    p[0].k = values[0];
    const TwoSliding::V v(avum_body(2400.0), kFixed, p, true);
    Eigen::VectorXd x0 = v.zero_state();
    x0(Planar::kVx) = 3000.0;
    x0(Planar::kRigidStates + 1) = 0.05;
    SimulationOptions opt;
    opt.cvode.stop_time = 2.0;
    campaign::RunOutcome out;
    out.trajectory = simulate(v, FixedInputs{0.0, 0.0}, x0, opt);
    return out;
  };
  campaign::DispersionSpec spec;
  spec.add("sliding[0].k", campaign::Distribution::uniform(320.0, 480.0));
  campaign::CampaignOptions o;
  o.runs = 6;
  o.seed = 24;
  std::string reference;
  for (int threads : {1, 2}) {
    o.threads = threads;
    const campaign::CampaignResult r = campaign::run_campaign(s, spec, o);
    ASSERT_EQ(r.records.size(), 6u);
    std::string bytes;
    for (const auto& rec : r.records) {
      EXPECT_EQ(rec.status, campaign::RunStatus::kOk) << rec.reason;
      // The hinge slide's initial 0.05 m is the largest coordinate at t = 0.
      EXPECT_GE(rec.metrics.peak_slosh, 0.05);
      campaign::serialize(rec, bytes);
    }
    if (threads == 1) {
      reference = bytes;
    } else {
      EXPECT_EQ(bytes, reference);
    }
  }
}

}  // namespace
}  // namespace slosh::test
