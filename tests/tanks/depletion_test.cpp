// SPDX-License-Identifier: MIT
// Propellant depletion (include/slosh/tanks/depletion.hpp, docs/theory.md section 11): with no
// flow the depleting vehicle is today's constant-mass vehicle; mass balance and burn-out over a
// 660 s burn; the tabulated parameter functions against the exact tank model and its finite
// differences; the energy balance with depletion and jet damping; a vehicle coasting while it
// vents keeps its velocity; jet damping opposes the pitch rate; no allocation in the
// right-hand side for fixed N; bad input.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/count_allocations.hpp"
#include "../support/expect_invalid.hpp"

#include "slosh/cvode.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/depletion.hpp"

namespace slosh::tanks {
namespace {

using test::g_allocations;
using test::g_counting;

constexpr double kPi = std::numbers::pi;

// A cylinder like the AVUM tank of examples/depletion.cpp: R = 0.5 m, filled to 0.44 m with
// rho = 1166 kg/m^3 (406 kg, about the 406.5 kg of thesis Table 3.1).
constexpr double kR = 0.5, kLength = 0.8, kRho = 1166.0, kFill = 0.44;
const double kM0 = kRho * kPi * kR * kR * kFill;
constexpr double kXBottom = -0.3;  // tank bottom at body x = -0.3 m

PropellantTable avum_table(int modes = 2) {
  return PropellantTable::cylinder(kR, kLength, kRho, modes, 0.02 * kM0, kM0);
}

RigidBody dry_body() { return presets::avum_two_mass().parameters.body; }  // 975 kg, 2450 N

template <class Element = MassSpringElement, int N = 2>
DepletingVehicle<Element, N> plant(PropellantFlow flow, DepletionOptions o = {}) {
  if (o.zeta.empty()) o.zeta = {0.01};
  return DepletingVehicle<Element, N>(dry_body(), avum_table(), std::move(flow), kXBottom, o);
}

// A PD law on the gimbal angle, differentiable (a template over the state).
struct Pd {
  template <class D>
  Inputs<typename D::Scalar> operator()(double, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    return {S(-0.8 * x(state_index::kTheta) - 1.5 * x(state_index::kThetaDot)), S(0.0)};
  }
};

Eigen::VectorXd vehicle_x0() {
  Eigen::VectorXd x(8);
  x << 3000.0, 150.0, 2.0 * presets::kDeg, 0.01, 0.05, -0.02, 0.0, 0.0;
  return x;
}

SimulationOptions options(double stop, std::vector<EventFunction> events = {}) {
  SimulationOptions o;
  o.cvode.stop_time = stop;
  o.cvode.output = OutputGrid{.dt = 0.0, .count = 200};
  o.events = std::move(events);
  return o;
}

using test::expect_invalid;

// --- no flow: today's model ----------------------------------------------------------------------

TEST(Depletion, ZeroFlowIsTheConstantMassVehicle) {
  const auto dv = plant(PropellantFlow::constant(0.0));
  // The vehicle at the initial mass is the tank model at that fill, converted as README shows
  // (the top sample of the table is exact): mass-spring modes, fixed mass, springs at a0.
  const double h = avum_table().height(kM0);
  const double a0 = dry_body().F / (dry_body().m + kM0);
  const EquivalentModel e = cylinder_model(kR, h, a0, kRho, 2);
  const auto modes = e.mass_spring_modes(kXBottom, {0.01});
  const auto v = dv.vehicle_at(kM0);
  for (int n = 0; n < 2; ++n) {
    EXPECT_NEAR(v.mode(n).m, modes[static_cast<std::size_t>(n)].m, 1e-12 * kM0);
    EXPECT_NEAR(v.mode(n).k, modes[static_cast<std::size_t>(n)].k,
                1e-12 * modes[static_cast<std::size_t>(n)].k);
    EXPECT_NEAR(v.mode(n).c, modes[static_cast<std::size_t>(n)].c, 1e-12);
    EXPECT_NEAR(v.mode(n).L, modes[static_cast<std::size_t>(n)].L, 1e-12);
  }
  EXPECT_NEAR(v.fixed().m0, e.fixed.mass, 1e-10);
  EXPECT_NEAR(v.fixed().L0, kXBottom + e.fixed.position, 1e-12);
  EXPECT_NEAR(v.body().I, dry_body().I + e.fixed.inertia, 1e-10);
  EXPECT_NEAR(v.fuel_mass(), kM0, 1e-10 * kM0);

  // The right-hand side equals the vehicle's to rounding, and the mass does not move.
  std::srand(7);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd xv = vehicle_x0() + 0.1 * Eigen::VectorXd::Random(8);
    xv(state_index::kVx) = 3000.0 + 100.0 * trial;
    const Inputs<double> u{0.02 * (trial % 5 - 2), 10.0 * trial};
    const Eigen::VectorXd x = dv.initial_state(xv, kM0);
    Eigen::VectorXd xd(9);
    dv.derivative(0.0, x, u, xd);
    const Eigen::VectorXd ref = v.derivative(xv, u);
    EXPECT_LE((xd.head(8) - ref).cwiseAbs().maxCoeff(), 1e-13 * ref.cwiseAbs().maxCoeff());
    EXPECT_EQ(xd(8), 0.0);
  }

  // And a closed-loop burn equals the constant-mass one to the integrator tolerance.
  const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(dv, Pd{});
  const Trajectory td = simulate(dv, on, dv.initial_state(vehicle_x0(), kM0), options(660.0));
  const Trajectory tc = simulate(v, Pd{}, vehicle_x0(), options(660.0));
  ASSERT_EQ(td.t.back(), 660.0);
  ASSERT_EQ(tc.t.back(), 660.0);
  const Eigen::VectorXd a = td.x.back().head(8), b = tc.x.back();
  EXPECT_LE((a - b).norm(), 1e-6 * b.norm());
  EXPECT_EQ(td.x.back()(8), kM0);
}

// --- mass balance and burn-out -------------------------------------------------------------------

TEST(Depletion, MassBalanceOverA660SecondBurn) {
  // Constant flow (0.4 kg/s: 264 kg of the 406 kg) and a linear throttle ramp.
  struct Case {
    PropellantFlow flow;
    double removed;  // int_0^660 q dt [kg]
  };
  const double q0 = 0.3;
  const std::vector<Case> cases{
      {PropellantFlow::constant(0.4), 0.4 * 660.0},
      {PropellantFlow::schedule([q0](double t) { return q0 * (1.0 + t / 660.0); }, "ramp"),
       q0 * (660.0 + 330.0)}};
  for (const auto& c : cases) {
    const auto dv = plant(c.flow);
    const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(dv, Pd{});
    const Trajectory tr =
        simulate(dv, on, dv.initial_state(vehicle_x0(), kM0), options(660.0, {dv.burnout_event()}));
    ASSERT_EQ(tr.t.back(), 660.0) << c.flow.description();
    const double removed = kM0 - tr.x.back()(8);
    EXPECT_NEAR(removed, c.removed, 1e-10 * c.removed) << c.flow.description();
    // The vehicle's fuel at every sample is the liquid mass (sum rule m_0 + sum m_n = m_F).
    for (std::size_t k = 0; k < tr.size(); k += 20) {
      const double m = tr.x[k](8);
      EXPECT_NEAR(dv.vehicle_at(m).fuel_mass(), m, 1e-11 * kM0);
      EXPECT_NEAR(dv.mass_properties(m).total_mass, dry_body().m + m, 1e-9);
    }
    EXPECT_FALSE(depletion_status(dv, tr).burned_out);
  }
}

TEST(Depletion, BurnOutStopsTheRunAtTheResidual) {
  // I_sp = 315 s at 2450 N: 0.793 kg/s empties the 406 kg long before 660 s.
  const PropellantFlow flow = PropellantFlow::engine(dry_body().F, 315.0);
  const auto dv = plant(flow);
  const double q = flow.rate(0.0);
  const double expected = (kM0 - dv.residual_mass()) / q;
  ASSERT_LT(expected, 660.0);
  const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(dv, Pd{});
  const Trajectory tr =
      simulate(dv, on, dv.initial_state(vehicle_x0(), kM0), options(660.0, {dv.burnout_event()}));
  const DepletionStatus s = depletion_status(dv, tr);
  ASSERT_TRUE(s.burned_out);
  EXPECT_NEAR(s.burnout_time, expected, 1e-8 * expected);
  EXPECT_EQ(tr.t.back(), s.burnout_time);
  EXPECT_NEAR(s.final_mass, dv.residual_mass(), 1e-6);
  for (const auto& x : tr.x) {
    EXPECT_TRUE(x.allFinite());
    EXPECT_GE(x(8), dv.residual_mass() - 1e-6);
  }
  EXPECT_FALSE(s.left_table);
  // Liquid lower than the table's range is refused by name, not extrapolated silently.
  expect_invalid([&] { (void)dv.vehicle_at(0.5 * dv.table().min_mass()); }, "liquid mass");
}

TEST(Depletion, BurnOutStopsTheRunEvenWithoutTheEvent) {
  // Issue #26: a run given no burn-out event used to go on to 660 s with -117.5 kg of
  // propellant in the state. The closed loop now adds the plant's burn-out event itself
  // (DepletingVehicle::required_events()), after the events it was given.
  const PropellantFlow flow = PropellantFlow::engine(dry_body().F, 315.0);
  const auto dv = plant(flow);
  const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(dv, Pd{});
  const Eigen::VectorXd x0 = dv.initial_state(vehicle_x0(), kM0);
  const Trajectory given = simulate(dv, on, x0, options(660.0, {dv.burnout_event()}));
  const Trajectory forgotten = simulate(dv, on, x0, options(660.0));
  ASSERT_LT(forgotten.t.back(), 660.0);
  const DepletionStatus s = depletion_status(dv, forgotten);
  ASSERT_TRUE(s.burned_out);
  EXPECT_FALSE(s.left_table);
  EXPECT_NEAR(s.final_mass, dv.residual_mass(), 1e-6);
  for (const auto& x : forgotten.x) EXPECT_GE(x(8), dv.residual_mass() - 1e-6);
  // The same run as with the event given: one event either way, so bit for bit.
  ASSERT_EQ(forgotten.t.size(), given.t.size());
  EXPECT_EQ(forgotten.t.back(), given.t.back());
  EXPECT_EQ(forgotten.x.back(), given.x.back());
  ASSERT_EQ(forgotten.root_events.size(), 1U);
  EXPECT_EQ(forgotten.root_events[0].directions, given.root_events[0].directions);

  // With another event first, the burn-out comes after it (index 1) and the status finds it.
  const EventFunction never = [](double, const Eigen::Ref<const Eigen::VectorXd>&) { return 1.0; };
  const Trajectory other = simulate(dv, on, x0, options(660.0, {never}));
  ASSERT_EQ(other.root_events.size(), 1U);
  EXPECT_EQ(other.root_events[0].directions, (std::vector<int>{0, -1}));
  EXPECT_EQ(other.t.back(), given.t.back());
  EXPECT_TRUE(depletion_status(dv, other).burned_out);
  EXPECT_TRUE(depletion_status(dv, other, 1).burned_out);
  EXPECT_FALSE(depletion_status(dv, other, 0).burned_out);

  // A run that records the burn-out and goes on is refused up front.
  SimulationOptions on_and_on = options(660.0);
  on_and_on.cvode.stop_at_root = false;
  expect_invalid([&] { (void)simulate(dv, on, x0, on_and_on); }, "cvode.stop_at_root");
  // So is one that starts at or below the burn-out mass (the event would never cross zero).
  const Eigen::VectorXd empty = dv.initial_state(vehicle_x0(), dv.residual_mass() - 1.0);
  expect_invalid([&] { (void)simulate(dv, on, empty, options(660.0)); },
                 {"x0: the plant's stop event g(0, x0) = -1", "burn-out mass"});
}

// --- the parameter functions ---------------------------------------------------------------------

TEST(Depletion, TableFollowsTheTankModelAlongTheBurn) {
  const PropellantTable table = avum_table(3);
  double worst_value = 0.0, worst_slope = 0.0;
  for (int k = 0; k <= 40; ++k) {
    // Off the samples: 0.37 of the way between two of them, along the whole burn.
    const double m = table.min_mass() + (k + 0.37) * (table.max_mass() - table.min_mass()) / 41.3;
    const EquivalentModel e = cylinder_model(kR, table.height(m), 1.0, kRho, 3);
    const double dm = 1e-3;
    const EquivalentModel up = cylinder_model(kR, table.height(m + dm), 1.0, kRho, 3);
    const EquivalentModel dn = cylinder_model(kR, table.height(m - dm), 1.0, kRho, 3);
    for (int n = 0; n < 3; ++n) {
      const auto i = static_cast<std::size_t>(n);
      const ModeAtMass md = table.mode(n, m);
      worst_value = std::max({worst_value, std::abs(md.lambda / e.modes[i].lambda - 1.0),
                              std::abs(md.mass / e.modes[i].mass - 1.0),
                              std::abs(md.position - e.modes[i].position) / kR});
      const double dl = (up.modes[i].lambda - dn.modes[i].lambda) / (2 * dm);
      const double dmass = (up.modes[i].mass - dn.modes[i].mass) / (2 * dm);
      const double dz = (up.modes[i].position - dn.modes[i].position) / (2 * dm);
      worst_slope = std::max({worst_slope, std::abs(md.dlambda - dl) / std::abs(dl),
                              std::abs(md.dmass - dmass) / std::abs(dmass),
                              std::abs(md.dposition - dz) / std::abs(dz)});
    }
    const LiquidAtMass l = table.liquid(m);
    EXPECT_NEAR(l.centroid, e.liquid_centroid, 1e-7 * kR);
    EXPECT_NEAR(l.fixed_inertia, e.fixed.inertia, 1e-7 * std::abs(e.fixed.inertia) + 1e-9);
    EXPECT_NEAR(l.fill_height, e.fill_height, 1e-12);
  }
  // Interpolation error O(dm^4), slopes O(dm^3): with the default 257 samples measured 2.1e-8
  // and 3.2e-6 (65 samples: 1.6e-5 and 6.9e-4, the fourth power and the cube of 4).
  EXPECT_LT(worst_value, 1e-7);
  EXPECT_LT(worst_slope, 1e-5);
  std::cout << "table vs model: values " << worst_value << ", slopes " << worst_slope << "\n";
}

TEST(Depletion, FiniteElementTableAgreesWithTheClosedForms) {
  // PropellantTable::axisymmetric samples the finite-element solver: for a cylinder it must
  // give the closed-form table's modes (FE p = 4, 12 elements: relative errors near 1e-7).
  const PropellantTable fe =
      PropellantTable::axisymmetric(TankShape::cylinder(kR, kLength), kRho, 2, 0.2 * kM0, kM0, 9);
  const PropellantTable cf = PropellantTable::cylinder(kR, kLength, kRho, 2, 0.2 * kM0, kM0);
  for (const double m : {0.3 * kM0, 0.61 * kM0, 0.97 * kM0}) {
    for (int n = 0; n < 2; ++n) {
      const ModeAtMass a = fe.mode(n, m), b = cf.mode(n, m);
      EXPECT_NEAR(a.lambda, b.lambda, 1e-4 * b.lambda) << "mode " << n << " at " << m << " kg";
      EXPECT_NEAR(a.mass, b.mass, 1e-4 * b.mass) << "mode " << n << " at " << m << " kg";
      EXPECT_NEAR(a.position, b.position, 1e-4 * kR) << "mode " << n << " at " << m << " kg";
    }
    EXPECT_NEAR(fe.liquid(m).fixed_mass, cf.liquid(m).fixed_mass, 1e-4 * kM0);
  }
}

// --- energy and momentum -------------------------------------------------------------------------

TEST(Depletion, PowerIsTheRateOfEnergy) {
  // dE/dt along the motion (a central difference of E along x_dot, liquid mass included) equals
  // power(t, x, u): thrust, moment, dampers, jet damping and the energy of the leaving mass.
  for (const bool jet : {true, false}) {
    DepletionOptions o;
    o.jet_damping = jet;
    o.zeta = {0.02};
    const auto dv = plant(PropellantFlow::constant(2.0), o);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd xv = vehicle_x0();
      xv(state_index::kThetaDot) = 0.05 * (trial - 2);
      xv(4) = 0.03 * trial;
      xv(6) = -0.02 * trial;
      const double m = kM0 * (0.3 + 0.15 * trial);
      const Eigen::VectorXd x = dv.initial_state(xv, m);
      const Inputs<double> u{0.01 * trial, 50.0};
      Eigen::VectorXd f(9);
      dv.derivative(1.0, x, u, f);
      const double dt = 1e-4;
      const double dEdt =
          (dv.energy(Eigen::VectorXd(x + dt * f)) - dv.energy(Eigen::VectorXd(x - dt * f))) /
          (2 * dt);
      const double p = dv.power(1.0, x, u);
      EXPECT_NEAR(p, dEdt, 1e-5 * std::abs(dEdt) + 1e-3) << "jet damping " << jet;
    }
  }
}

TEST(Depletion, EnergyBalanceClosesOverTheBurn) {
  const auto dv = plant(PropellantFlow::engine(dry_body().F, 315.0));
  const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(dv, Pd{});
  const Trajectory tr =
      simulate(dv, on, dv.initial_state(vehicle_x0(), kM0), options(660.0, {dv.burnout_event()}));
  ASSERT_TRUE(tr.energy_balance.available);
  EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-7);
  std::cout << "energy residual with depletion: " << tr.energy_balance.max_relative_residual
            << " over " << tr.t.back() << " s\n";
}

// The tank's own damping along the burn (issue #30): the wall's from the viscosity and a ring
// baffle's amplitude-dependent damper (tanks::with_damping through the table). The energy
// balance still closes, the RHS and Jacobian stay allocation-free, and the baffle damps: the
// first mode's ringing is smaller than with the wall alone.
PropellantTable damped_table(std::vector<RingBaffle> baffles) {
  DampingOptions d;
  d.kinematic_viscosity = 1.0e-6;
  d.baffles = std::move(baffles);
  return PropellantTable::cylinder(kR, kLength, kRho, 2, 0.02 * kM0, kM0, 257, d);
}

TEST(Depletion, TankDampingAndBafflesAlongTheBurn) {
  const RingBaffle ring{0.3, 0.06};  // 6 cm wide, 14 cm below the initial surface
  const DepletingVehicle<MassSpringElement, 2> wall(
      dry_body(), damped_table({}), PropellantFlow::engine(dry_body().F, 315.0), kXBottom);
  const DepletingVehicle<MassSpringElement, 2> baffled(
      dry_body(), damped_table({ring}), PropellantFlow::engine(dry_body().F, 315.0), kXBottom);
  ASSERT_TRUE(baffled.table().damped());
  EXPECT_GT(baffled.vehicle_at(kM0).fuel().mode(0).c_amplitude, 0.0);
  EXPECT_EQ(wall.vehicle_at(kM0).fuel().mode(0).c_amplitude, 0.0);
  EXPECT_GT(wall.vehicle_at(kM0).fuel().mode(0).c, 0.0);
  double late[2] = {0.0, 0.0};
  int k = 0;
  for (const auto* dv : {&wall, &baffled}) {
    const auto on = OnDepletingVehicle<MassSpringElement, 2, Pd>(*dv, Pd{});
    const Trajectory tr = simulate(*dv, on, dv->initial_state(vehicle_x0(), kM0),
                                   options(150.0, {dv->burnout_event()}));
    ASSERT_TRUE(tr.energy_balance.available);
    EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-7) << k;
    for (std::size_t i = 0; i < tr.t.size(); ++i)
      if (tr.t[i] > 20.0 && tr.t[i] < 60.0) late[k] = std::max(late[k], std::abs(tr.x[i](4)));
    ++k;
  }
  // The first mode's ringing from 20 to 60 s (2.4e-3 m with the wall alone, 4.6e-4 m with the
  // ring when this test was written; later the loop's forced response, 1e-5 m, dominates).
  EXPECT_LT(late[1], 0.5 * late[0]);
  // Allocation-free with the baffle's damper.
  using On = OnDepletingVehicle<MassSpringElement, 2, Pd>;
  const On on(baffled, Pd{});
  ClosedLoop<DepletingVehicle<MassSpringElement, 2>, On> loop(baffled, on);
  const Eigen::VectorXd x = baffled.initial_state(vehicle_x0(), 0.9 * kM0);
  Eigen::VectorXd xd(9);
  Eigen::MatrixXd J(9, 9);
  g_allocations = 0;
  g_counting = true;
  loop.rhs(1.0, x, xd);
  loop.jacobian(1.0, x, J);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(J.allFinite());
}

TEST(Depletion, CoastingWhileVentingKeepsItsVelocity) {
  // No thrust, no rotation, the liquid at rest: the propellant leaves each body with that
  // body's velocity, so the rest of the vehicle is not accelerated (any mass, any flow).
  // (Pendulums: without thrust a mass-spring model has no springs.)
  RigidBody body = dry_body();
  body.F = 0.0;
  const auto dv = DepletingVehicle<PendulumElement, 1>(
      body, avum_table(),
      PropellantFlow::schedule([](double t) { return 1.0 + 0.5 * std::sin(t); }), kXBottom);
  Eigen::VectorXd xv = Eigen::VectorXd::Zero(6);
  xv(state_index::kVx) = 3000.0;
  xv(state_index::kVz) = 150.0;
  const FixedInputs none{0.0, 0.0};
  const Trajectory tr = simulate(dv, none, dv.initial_state(xv, kM0), options(200.0));
  ASSERT_EQ(tr.t.back(), 200.0);
  EXPECT_LT(tr.x.back()(6), kM0 - 150.0);
  EXPECT_NEAR(tr.x.back()(state_index::kVx), 3000.0, 1e-9 * 3000.0);
  EXPECT_NEAR(tr.x.back()(state_index::kVz), 150.0, 1e-9 * 3000.0);
  EXPECT_NEAR(tr.x.back()(state_index::kTheta), 0.0, 1e-12);
}

TEST(Depletion, JetDampingOpposesThePitchRate) {
  // Thrust off, a strong vent (5 kg/s for 60 s) and an initial pitch rate: with jet damping the
  // rate decays by the moment q w [(x_s - x_G)^2 - (x_e - x_G)^2] about the mass centre.
  RigidBody body = dry_body();
  body.F = 0.0;
  Eigen::VectorXd xv = Eigen::VectorXd::Zero(6);
  xv(state_index::kVx) = 3000.0;
  xv(state_index::kThetaDot) = 0.2;
  double rate[2];
  for (const bool jet : {false, true}) {
    DepletionOptions o;
    o.jet_damping = jet;
    const auto dv = DepletingVehicle<PendulumElement, 1>(
        body, avum_table(), PropellantFlow::constant(5.0), kXBottom, o);
    const Trajectory tr =
        simulate(dv, FixedInputs{0.0, 0.0}, dv.initial_state(xv, kM0), options(60.0));
    rate[jet ? 1 : 0] = tr.x.back()(state_index::kThetaDot);
    // The generalized forces at the start against the moment about the mass centre.
    const auto mp = dv.mass_properties(kM0);
    const double xs = kXBottom + dv.table().height(kM0), xe = -(body.h1 + body.h2);
    const Eigen::Vector3d tau = dv.jet_damping_forces(0.2, 5.0, kM0);
    const double moment_about_g = tau(2) + mp.mass_centre * tau(1);
    const double expected =
        jet ? 5.0 * 0.2 * (std::pow(xs - mp.mass_centre, 2) - std::pow(xe - mp.mass_centre, 2))
            : 0.0;
    EXPECT_NEAR(moment_about_g, expected, 1e-12 + 1e-12 * std::abs(expected));
    if (jet) {
      EXPECT_LT(expected, 0.0);  // the nozzle is farther from G than the free surface
    }
  }
  EXPECT_GT(rate[0], 0.0);
  EXPECT_LT(rate[1], rate[0]);
  std::cout << "pitch rate after 60 s: " << rate[0] << " rad/s without jet damping, " << rate[1]
            << " with\n";
}

// A table whose end cubic, continued one spacing below min_mass (where the integrator's trial
// steps may reach), gives an invalid vehicle is refused naming the liquid mass, the table and
// the remedy, not only the bare vehicle field (issue #26: "modes[0].m = -184: must be > 0").
TEST(Depletion, ACoarseTableIsRefusedNamingTheMassAndTheTable) {
  const double capacity = 1000.0 * std::numbers::pi * 0.25 * 0.8;  // R = 0.5 m, L = 0.8 m
  const PropellantTable coarse =
      PropellantTable::cylinder(0.5, 0.8, 1000.0, 2, 0.01 * capacity, 0.95 * capacity, 5);
  try {
    (void)DepletingVehicle<MassSpringElement, 2>(
        dry_body(), coarse, PropellantFlow::engine(dry_body().F, 315.0), kXBottom);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("propellant table's model at the liquid mass m_F = "), std::string::npos)
        << what;
    EXPECT_NE(what.find("one sample spacing below its min_mass = "), std::string::npos) << what;
    EXPECT_NE(what.find("modes[0].m = "), std::string::npos) << what;
    EXPECT_NE(what.find("sample the table more finely"), std::string::npos) << what;
  }
  // The same tank sampled finely is a valid plant.
  const PropellantTable fine =
      PropellantTable::cylinder(0.5, 0.8, 1000.0, 2, 0.01 * capacity, 0.95 * capacity, 257);
  const auto make_fine = [&] {
    return DepletingVehicle<MassSpringElement, 2>(
        dry_body(), fine, PropellantFlow::engine(dry_body().F, 315.0), kXBottom);
  };
  EXPECT_NO_THROW((void)make_fine());
}

TEST(Depletion, ReadmeSnippetRunsToBurnOut) {
  // README.md, "From tank geometry to a simulation", the depletion snippet (MyPolicy = Pd).
  namespace tk = slosh::tanks;
  using MyPolicy = Pd;
  const MyPolicy law{};
  const slosh::RigidBody body = slosh::presets::avum_two_mass().parameters.body;
  const Eigen::VectorXd x0 = slosh::presets::avum_two_mass().x0;
  const double rho = 1000.0;
  const tk::PropellantTable table = tk::PropellantTable::cylinder(/*R=*/0.5, /*L=*/0.8, rho,
                                                                  /*modes=*/2, 8.0, 406.0);
  const tk::DepletingVehicle<slosh::MassSpringElement, 2> plant(
      body, table, tk::PropellantFlow::engine(body.F, /*I_sp=*/315.0), /*x_bottom=*/-0.3);
  slosh::SimulationOptions o;
  o.cvode.stop_time = 660.0;
  o.events = {plant.burnout_event()};  // stop when the tank is empty
  const auto policy = tk::OnDepletingVehicle<slosh::MassSpringElement, 2, MyPolicy>(plant, law);
  const slosh::Trajectory tr = slosh::simulate(plant, policy, plant.initial_state(x0, 406.0), o);
  const DepletionStatus s = depletion_status(plant, tr);
  EXPECT_TRUE(s.burned_out);
  EXPECT_NEAR(s.burnout_time,
              (406.0 - plant.residual_mass()) / (body.F / (315.0 * kStandardGravity)), 1e-6);
}

// Standard gravity and the engine's mass flow against literals, not against the library's own
// constant (every other depletion test derives its expected flow from kStandardGravity, so a
// mistyped constant would pass them).
TEST(Depletion, EngineFlowUsesTheStandardGravityLiteral) {
  // g_n = 9.80665 m/s^2 exactly: the standard acceleration of free fall of the declaration of
  // the 3rd CGPM (1901), "980.665 cm/s^2", restated in ISO 80000-3 (under acceleration of free
  // fall: "standard acceleration of free fall g_n = 9.806 65 m/s^2").
  EXPECT_EQ(kStandardGravity, 9.80665);
  // The AVUM engine of thesis Table 3.1 with I_sp = 315 s: q = F / (I_sp g_n)
  //   = 2450 N / (315 s * 9.80665 m/s^2) = 2450 / 3089.09475 kg/s = 0.79311261009394... kg/s
  // (the digits from an independent evaluation, Python 3.11: 2450 / (315 * 9.80665)). With
  // 9.80655 it would be 0.79312069767..., 1.0e-5 relative: far outside the 1e-12 here.
  constexpr double kExpectedQ = 0.7931126100939443;  // kg/s
  EXPECT_NEAR(2450.0 / (315.0 * 9.80665), kExpectedQ, 1e-15);
  const PropellantFlow engine = PropellantFlow::engine(2450.0, 315.0);
  EXPECT_NEAR(engine.rate(0.0), kExpectedQ, 1e-12 * kExpectedQ);
  EXPECT_NEAR(engine.rate(400.0), kExpectedQ, 1e-12 * kExpectedQ);
  // The depleting vehicle drains its liquid at that rate: d(m_F)/dt = -q in its derivative.
  const auto dv = plant(engine);
  const Eigen::VectorXd x = dv.initial_state(vehicle_x0(), 300.0);
  Eigen::VectorXd xdot(dv.state_size());
  dv.derivative(10.0, x, Inputs<double>{0.01, 5.0}, xdot);
  EXPECT_NEAR(xdot(dv.mass_index()), -kExpectedQ, 1e-12 * kExpectedQ);
}

// A reporting policy (the report of an ExactInversion law: flags and columns).
struct Reporting {
  template <class D>
  Inputs<typename D::Scalar> operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return Pd{}(t, x);
  }
  PolicySample report(double t, const Eigen::VectorXd& x) const {
    PolicySample s;
    s.command = s.requested = (*this)(t, x);
    s.saturated = true;
    s.extra = Eigen::VectorXd::Constant(1, static_cast<double>(x.size()));
    return s;
  }
  std::vector<std::string> extra_names() const { return {"seen_size"}; }
};

TEST(Depletion, AdapterForwardsThePolicyReport) {
  // A reporting policy keeps its flags and columns through OnDepletingVehicle, and sees the
  // vehicle's state only (8 entries).
  const auto dv = plant(PropellantFlow::constant(0.5));
  const OnDepletingVehicle<MassSpringElement, 2, Reporting> on(dv, Reporting{});
  const Trajectory tr = simulate(dv, on, dv.initial_state(vehicle_x0(), kM0), options(10.0));
  ASSERT_EQ(tr.extra_names, std::vector<std::string>{"seen_size"});
  EXPECT_TRUE(tr.policy.back().saturated);
  EXPECT_EQ(tr.policy.back().extra(0), 8.0);
}

// --- hot path and bad input ----------------------------------------------------------------------

TEST(Depletion, RightHandSideAndJacobianDoNotAllocateForFixedN) {
  const auto dv = plant(PropellantFlow::engine(dry_body().F, 315.0));
  using On = OnDepletingVehicle<MassSpringElement, 2, Pd>;
  const On on(dv, Pd{});
  ClosedLoop<DepletingVehicle<MassSpringElement, 2>, On> loop(dv, on);
  const Eigen::VectorXd x = dv.initial_state(vehicle_x0(), 0.7 * kM0);
  Eigen::VectorXd xd(9), q(1);
  Eigen::MatrixXd J(9, 9);
  g_allocations = 0;
  g_counting = true;
  loop.rhs(1.0, x, xd);
  loop.jacobian(1.0, x, J);
  loop.quadrature(1.0, x, q);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(xd.allFinite());
  EXPECT_TRUE(J.allFinite());
  EXPECT_EQ(J(8, 8), 0.0);
}

TEST(Depletion, PendulumVehicleFollowsTheTankToo) {
  const auto dv = plant<PendulumElement, 1>(PropellantFlow::engine(dry_body().F, 315.0));
  const auto v = dv.vehicle_at(kM0);
  const EquivalentModel e = cylinder_model(kR, avum_table().height(kM0), 1.0, kRho, 2);
  EXPECT_NEAR(v.mode(0).a, e.modes[0].pendulum_length, 1e-12);
  EXPECT_NEAR(v.mode(0).b, kXBottom + e.modes[0].hinge_position, 1e-12);
  // The second tabulated mode joins the fixed mass (N = 1): the fuel mass is still m_F.
  EXPECT_NEAR(v.fuel_mass(), kM0, 1e-10 * kM0);
  Eigen::VectorXd xv(6);
  xv << 3000.0, 10.0, 0.01, 0.0, 0.1, 0.0;
  const Trajectory tr = simulate(dv, FixedInputs{0.0, 0.0}, dv.initial_state(xv, kM0),
                                 options(660.0, {dv.burnout_event()}));
  EXPECT_TRUE(depletion_status(dv, tr).burned_out);
  EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-7);
}

TEST(Depletion, BadInputIsRefusedByName) {
  expect_invalid([] { (void)PropellantFlow::engine(2450.0, -1.0); }, "specific_impulse");
  expect_invalid([] { (void)PropellantFlow::constant(-0.1); }, "mass_flow");
  expect_invalid([] { (void)PropellantTable::cylinder(kR, kLength, kRho, 2, 10.0, 5.0); },
                 "max_mass");
  expect_invalid([] { (void)PropellantTable::cylinder(kR, kLength, kRho, 2, 10.0, 1e5); },
                 "capacity");
  expect_invalid([] { (void)PropellantTable::cylinder(kR, kLength, kRho, 2, 10.0, 300.0, 3); },
                 "samples");
  expect_invalid([] { (void)PropellantTable::cylinder(-kR, kLength, kRho, 2, 10.0, 300.0); },
                 "radius");
  DepletionOptions o;
  o.residual_mass = 1.0;  // below the table's 2 % of the load
  expect_invalid([&] { (void)plant(PropellantFlow::constant(1.0), o); }, "residual_mass");
  const auto dv = plant(PropellantFlow::constant(1.0));
  expect_invalid([&] { (void)dv.initial_state(Eigen::VectorXd::Zero(7), kM0); }, "x0.size()");
  expect_invalid([&] { (void)dv.initial_state(vehicle_x0(), 2.0 * kM0); }, "liquid_mass");
  expect_invalid([&] { dv.check_state(Eigen::VectorXd::Zero(9), "x0"); }, "liquid mass");

  // A schedule that turns negative stops the run with the time and value named.
  const auto bad = plant(PropellantFlow::schedule([](double t) { return t < 1.0 ? 1.0 : -1.0; }));
  try {
    (void)simulate(bad, FixedInputs{0.0, 0.0}, bad.initial_state(vehicle_x0(), kM0), options(5.0));
    ADD_FAILURE() << "no failure";
  } catch (const IntegrationFailure& f) {
    try {
      std::rethrow_if_nested(f);
      ADD_FAILURE() << "no nested cause";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("q = -1 kg/s"), std::string::npos) << e.what();
    }
    EXPECT_GE(f.partial().t.back(), 0.9);
  }
}

}  // namespace
}  // namespace slosh::tanks
