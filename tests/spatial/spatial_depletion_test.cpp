// SPDX-License-Identifier: MIT
// Propellant depletion of the spatial vehicle (include/slosh/spatial/depletion.hpp,
// docs/theory-spatial.md section 8): restricted to the pitch plane it is the planar
// tanks::DepletingVehicle; with no flow it is the constant-mass spatial vehicle bit for bit;
// the jet damping against a quadrature of the Coriolis integral along the stream; power is the
// rate of energy; a two-tank 3-D burn keeps its mass and energy balances and ends at the first
// tank's burn-out; no heap in the right-hand side; bad input refused by name.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/count_allocations.hpp"
#include "../support/expect_invalid.hpp"

#include "slosh/core/dual.hpp"
#include "slosh/cvode.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/spatial.hpp"
#include "slosh/tanks/depletion.hpp"

#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once

namespace slosh::spatial {
namespace {

using test::g_allocations;
using test::g_counting;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
using tanks::PropellantFlow;
using tanks::PropellantTable;
using test::expect_invalid;

// The planar depletion test's tank (tests/tanks/depletion_test.cpp): a cylinder R = 0.5 m,
// L = 0.8 m, rho = 1166 kg/m^3 filled to 0.44 m (406 kg), its bottom at body x = -0.3 m.
constexpr double kR = 0.5, kLength = 0.8, kRho = 1166.0, kFill = 0.44, kXBottom = -0.3;
const double kM0 = kRho * kPi * kR * kR * kFill;

PropellantTable fuel_table(int modes = 2) {
  return PropellantTable::cylinder(kR, kLength, kRho, modes, 0.02 * kM0, kM0);
}
// An oxidizer cylinder R = 0.35 m, L = 0.7 m, rho = 1440 kg/m^3, full at 0.6 m (277 kg).
constexpr double kRo = 0.35, kLo = 0.7, kRhoO = 1440.0;
const double kMo = kRhoO * kPi * kRo * kRo * 0.6;
PropellantTable oxidizer_table() {
  return PropellantTable::cylinder(kRo, kLo, kRhoO, 1, 0.02 * kMo, kMo);
}

slosh::RigidBody planar_dry() { return presets::avum_two_mass().parameters.body; }

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// A three-tank vehicle: the fuel on the axis (2 spherical pendulums) and two oxidizer tanks
// 0.45 m off the axis at +y and -y (one 2-D spring-mass each), so that the mass centre stays on
// the axis while the two drain alike.
DepletingVehicle three_tank_vehicle(PropellantFlow fuel_flow, PropellantFlow ox_flow_a,
                                    PropellantFlow ox_flow_b, DepletionOptions o = {}) {
  DepletingTank fuel("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0), fuel_table(), fuel_flow);
  fuel.zeta = {0.02};
  DepletingTank ox_a("ox_a", Eigen::Vector3d(-0.2, 0.45, 0.0), oxidizer_table(), ox_flow_a,
                     ElementKind::SpringMass2D);
  ox_a.zeta = {0.03};
  DepletingTank ox_b = ox_a;
  ox_b.name = "ox_b";
  ox_b.bottom(1) = -0.45;
  ox_b.flow = ox_flow_b;
  return DepletingVehicle(from_planar(planar_dry(), 150.0), {fuel, ox_a, ox_b}, {}, o);
}
DepletingVehicle three_tank_vehicle(double qf, double qo, DepletionOptions o = {}) {
  return three_tank_vehicle(PropellantFlow::constant(qf), PropellantFlow::constant(qo),
                            PropellantFlow::constant(qo), o);
}

// A 3-D state at liquid masses m.
Eigen::VectorXd state_3d(const DepletingVehicle& dv, const Eigen::VectorXd& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> un(-1.0, 1.0);
  Eigen::VectorXd x = dv.vehicle_at(m).rest_state(
      quaternion_from_euler(0.1 * un(rng), 3.0 * kDeg * un(rng), 2.0 * kDeg * un(rng)));
  x.segment<3>(0) << 3000.0, 20.0 * un(rng), 150.0 * un(rng);
  x.segment<3>(3) << 0.05 * un(rng), 0.02 * un(rng), 0.02 * un(rng);
  for (Eigen::Index i = 10; i < 10 + 2 * dv.coordinate_count(); ++i) x(i) = 0.05 * un(rng);
  return dv.initial_state(x, m);
}
Eigen::VectorXd masses(double mf, double mo_a, double mo_b) {
  return Eigen::Vector3d(mf, mo_a, mo_b);
}

// --- the planar special case ---------------------------------------------------------------------

// Restricted to the pitch plane, a tank on the axis: the derivative and the power equal the
// planar tanks::DepletingVehicle's, for both element kinds, with and without jet damping.
template <class PlanarElement>
void expect_planar_special_case(ElementKind kind) {
  const PropellantFlow flow = PropellantFlow::engine(planar_dry().F, 315.0);
  for (const bool jet : {true, false}) {
    tanks::DepletionOptions po;
    po.zeta = {0.02};
    po.jet_damping = jet;
    const tanks::DepletingVehicle<PlanarElement, 2> planar(planar_dry(), fuel_table(), flow,
                                                           kXBottom, po);
    DepletingTank tank("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0), fuel_table(), flow, kind);
    tank.zeta = {0.02};
    DepletionOptions so;
    so.jet_damping = jet;
    const DepletingVehicle spatial(from_planar(planar_dry(), 150.0), {tank}, {}, so);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> un(-1.0, 1.0);
    for (int trial = 0; trial < 8; ++trial) {
      Eigen::VectorXd xv(8);
      xv << 3000.0, 150.0 * un(rng), 5.0 * kDeg * un(rng), 0.05 * un(rng), 0.1 * un(rng),
          0.1 * un(rng), 0.1 * un(rng), 0.1 * un(rng);
      const double m = kM0 * (0.2 + 0.1 * trial);
      const Eigen::VectorXd xp = planar.initial_state(xv, m);
      Eigen::VectorXd xs(spatial.state_size());
      xs << spatial_state(xv), m;
      const slosh::Inputs<double> u{0.03 * un(rng), 100.0 * un(rng)};
      const double t = 30.0 * trial;
      Eigen::VectorXd dp(9), ds(spatial.state_size());
      planar.derivative(t, xp, u, dp);
      spatial.derivative(t, xs, spatial_inputs(u), ds);
      Eigen::VectorXd mapped(9);
      mapped << ds(0), ds(2), xs(4), ds(4), ds(10), ds(12), ds(14), ds(16), ds(18);
      EXPECT_LT(relative_difference(mapped, dp), 1e-12) << to_string(kind) << " jet " << jet;
      for (Eigen::Index i : {1, 3, 5, 7, 9, 11, 13, 15, 17}) EXPECT_EQ(ds(i), 0.0) << i;
      EXPECT_NEAR(spatial.energy(xs), planar.energy(xp), 1e-12 * planar.energy(xp));
      const double pp = planar.power(t, xp, u);
      EXPECT_NEAR(spatial.power(t, xs, spatial_inputs(u)), pp, 1e-7 * std::abs(pp) + 1e-6)
          << to_string(kind) << " jet " << jet;
    }
  }
}

TEST(SpatialDepletion, PlanarSpecialCase) {
  expect_planar_special_case<MassSpringElement>(ElementKind::SpringMass2D);
  expect_planar_special_case<PendulumElement>(ElementKind::SphericalPendulum);
}

// No flow: the depleting vehicle is the constant-mass vehicle at its liquid masses, bit for bit
// (a tank that does not drain included, its elements last); each draining tank's elements are
// its own table's modes at its own mass. With flow but no jet damping the vehicle's rows are
// still the constant-mass vehicle's.
TEST(SpatialDepletion, ZeroFlowIsTheConstantMassVehicle) {
  Tank helium;  // a tank that does not drain: one explicit spherical pendulum
  helium.name = "helium";
  helium.centre = Eigen::Vector3d(0.6, 0.0, -0.3);
  helium.fixed.m0 = 20.0;
  helium.elements.push_back(Element::make_pendulum({5.0, 0.0, 0.2, 0.5, {0.1, 0.0, 0.0}}));
  const auto vehicle = [&](double qf, double qo, bool jet) {
    DepletingVehicle three = three_tank_vehicle(qf, qo);
    DepletionOptions o;
    o.jet_damping = jet;
    return DepletingVehicle(three.dry_body(), three.tanks(), {helium}, o);
  };
  std::mt19937 rng(3);
  for (const bool flowing : {false, true}) {
    const DepletingVehicle dv = flowing ? vehicle(0.6, 0.3, false) : vehicle(0.0, 0.0, true);
    ASSERT_EQ(dv.element_count(), 5);
    EXPECT_EQ(dv.layout().name(dv.mass_index(2)), "m_F_ox_b");
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd m =
          masses(kM0 * (0.3 + 0.15 * trial), kMo * (0.9 - 0.15 * trial), kMo * (0.4 + 0.1 * trial));
      const Eigen::VectorXd x = state_3d(dv, m, rng);
      const Vehicle v = dv.vehicle_at(m);
      const Inputs<double> u{0.02, -0.01, Eigen::Vector3d(5.0, -20.0, 30.0)};
      Eigen::VectorXd d(dv.state_size()), dc(v.state_size());
      dv.derivative(1.0, x, u, d);
      const auto xv = x.head(v.state_size());
      v.derivative(xv, u, dc);
      for (Eigen::Index i = 0; i < v.state_size(); ++i) EXPECT_EQ(d(i), dc(i)) << i;
      EXPECT_EQ(d(dv.mass_index(0)), flowing ? -0.6 : 0.0);
      EXPECT_EQ(d(dv.mass_index(2)), flowing ? -0.3 : 0.0);
      EXPECT_EQ(dv.energy(x), v.energy(xv));
      EXPECT_EQ(dv.momentum(x).angular_inertial, v.momentum(xv).angular_inertial);
      if (!flowing) {
        EXPECT_EQ(dv.power(1.0, x, u), v.power(xv, u));
      }
      // The mass sum rule: the vehicle's mass is the dry mass, the liquids and the helium tank.
      EXPECT_NEAR(v.mass(), dv.dry_body().m + m.sum() + 25.0, 1e-9 * v.mass());
      // Each draining tank's elements are its table's modes at its own liquid mass.
      Eigen::Index k = 0;
      for (std::size_t t = 0; t < dv.tanks().size(); ++t)
        for (int n = 0; n < dv.tanks()[t].table.mode_count(); ++n, ++k) {
          EXPECT_EQ(v.element(k).mass(),
                    dv.tanks()[t].table.mode(n, m(static_cast<Eigen::Index>(t))).mass)
              << "tank " << t << " mode " << n;
          EXPECT_EQ(v.tank_of(k), static_cast<Eigen::Index>(t));
        }
      EXPECT_EQ(v.element(k).mass(), 5.0);  // the helium tank's pendulum, last
    }
  }
}

// --- jet damping
// ----------------------------------------------------------------------------------

// The generalized force of the streams against a direct quadrature of the Coriolis reaction
// -2 q w x dr along each stream's path (free surface -> tank bottom -> engine), and its
// closed form for a tank on the axis: the planar (0, -2 q w (x_s - x_e), q w (x_s^2 - x_e^2)) in
// pitch and yaw alike, nothing in roll.
TEST(SpatialDepletion, JetDampingIsTheCoriolisIntegralAlongTheStream) {
  const double qf = 0.5, qo = 0.3;
  const DepletingVehicle dv =
      three_tank_vehicle(PropellantFlow::constant(qf), PropellantFlow::constant(qo),
                         PropellantFlow::constant(0.5 * qo));
  const Eigen::VectorXd m = masses(0.6 * kM0, 0.4 * kMo, 0.7 * kMo);
  const Eigen::Vector3d w(0.03, -0.02, 0.05);
  const Eigen::Matrix<double, 6, 1> tau = dv.jet_damping_forces<double>(0.0, w, m);
  Eigen::Matrix<double, 6, 1> ref = Eigen::Matrix<double, 6, 1>::Zero();
  const int steps = 20000;
  for (std::size_t i = 0; i < 3; ++i) {
    const DepletingTank& tk = dv.tanks()[i];
    const double q = i == 0 ? qf : i == 1 ? qo : 0.5 * qo;
    const Eigen::Vector3d rs =
        tk.bottom + Eigen::Vector3d(tk.table.height(m(static_cast<Eigen::Index>(i))), 0.0, 0.0);
    const Eigen::Vector3d pts[3] = {rs, tk.bottom, dv.dry_body().engine};
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d d = (pts[s + 1] - pts[s]) / steps;
      for (int k = 0; k < steps; ++k) {  // midpoint rule
        const Eigen::Vector3d r = pts[s] + (k + 0.5) * d;
        const Eigen::Vector3d dF = -2.0 * q * w.cross(d);
        ref.head<3>() += dF;
        ref.tail<3>() += r.cross(dF);
      }
    }
  }
  EXPECT_LT((tau - ref).cwiseAbs().maxCoeff(), 1e-9 * ref.cwiseAbs().maxCoeff());
  // One tank on the axis: the planar closed form in pitch and in yaw, none in roll.
  DepletingTank tank("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0), fuel_table(),
                     PropellantFlow::constant(qf));
  const DepletingVehicle axial(from_planar(planar_dry(), 150.0), {tank});
  const double xs = kXBottom + tank.table.height(0.6 * kM0), xe = axial.dry_body().engine(0);
  const Eigen::VectorXd m1 = Eigen::VectorXd::Constant(1, 0.6 * kM0);
  const double om = 0.04;
  const auto pitch = axial.jet_damping_forces<double>(0.0, Eigen::Vector3d(0.0, om, 0.0), m1);
  const auto yaw = axial.jet_damping_forces<double>(0.0, Eigen::Vector3d(0.0, 0.0, om), m1);
  const auto roll = axial.jet_damping_forces<double>(0.0, Eigen::Vector3d(om, 0.0, 0.0), m1);
  EXPECT_NEAR(pitch(2), -2.0 * qf * om * (xs - xe), 1e-14);
  EXPECT_NEAR(pitch(4), qf * om * (xs * xs - xe * xe), 1e-14);
  EXPECT_NEAR(yaw(1), 2.0 * qf * om * (xs - xe), 1e-14);
  EXPECT_NEAR(yaw(5), qf * om * (xs * xs - xe * xe), 1e-14);
  EXPECT_EQ(roll.cwiseAbs().maxCoeff(), 0.0);
  // It damps: the moment opposes a pitch or yaw rate (the engine further aft than the surface).
  EXPECT_LT(pitch(4) * om, 0.0);
  EXPECT_LT(yaw(5) * om, 0.0);
}

// dE/dt along the motion (central difference of E along x_dot, the liquid masses included)
// equals power(t, x, u): thrust, moment, dampers, jet damping and the leaving mass's energy.
TEST(SpatialDepletion, PowerIsTheRateOfEnergy) {
  std::mt19937 rng(5);
  for (const bool jet : {true, false}) {
    DepletionOptions o;
    o.jet_damping = jet;
    const DepletingVehicle dv =
        three_tank_vehicle(PropellantFlow::constant(2.0), PropellantFlow::constant(1.2),
                           PropellantFlow::constant(0.7), o);
    for (int trial = 0; trial < 6; ++trial) {
      // Half the states fly at 3000 m/s with gimbal deflections (the thrust's power and the
      // leaving mass's term, 1e7 W, dominate); half turn fast at rest with the gimbal centred, so
      // that the jet damping's power (0.02 to 0.4 W here) stands far above the tolerance.
      const bool spinning = trial % 2 == 1;
      Eigen::VectorXd x = state_3d(
          dv, masses(kM0 * (0.3 + 0.12 * trial), kMo * (0.8 - 0.1 * trial), kMo * 0.5), rng);
      if (spinning) {
        x.segment<3>(0).setZero();
        x.segment<3>(3) *= 10.0;
      }
      const Inputs<double> u =
          spinning
              ? Inputs<double>{0.0, 0.0, Eigen::Vector3d(3.0, 40.0, -25.0)}
              : Inputs<double>{0.01 * trial, -0.005 * trial, Eigen::Vector3d(3.0, 40.0, -25.0)};
      Eigen::VectorXd f(dv.state_size());
      dv.derivative(1.0, x, u, f);
      const double dt = 1e-4;
      const double dEdt =
          (dv.energy(Eigen::VectorXd(x + dt * f)) - dv.energy(Eigen::VectorXd(x - dt * f))) /
          (2 * dt);
      const double tol = 1e-6 * std::abs(dEdt) + 1e-4;
      EXPECT_NEAR(dv.power(1.0, x, u), dEdt, tol) << "jet " << jet;
      if (jet && spinning) {  // the jet's share is far above the tolerance: a wrong one fails
        Eigen::Matrix<double, 6, 1> nu;
        nu << x.segment<3>(0), x.segment<3>(3);
        const Eigen::Vector3d w = x.segment<3>(3);
        EXPECT_GT(std::abs(dv.jet_damping_forces<double>(1.0, w, dv.liquid_masses(x)).dot(nu)),
                  100.0 * tol);
      }
    }
  }
}

// The derivative accepts slosh::Dual states (AD Jacobians of the vehicle's part, the fuel
// parameters constant within an evaluation): equal to central differences over the vehicle's
// columns, jet damping included; the liquid masses' rows are constant (-q).
TEST(SpatialDepletion, AutomaticDifferentiationJacobianEqualsFiniteDifferences) {
  DepletingTank fuel("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0), fuel_table(),
                     PropellantFlow::constant(0.8));
  fuel.zeta = {0.02};
  DepletingTank ox("ox", Eigen::Vector3d(-0.2, 0.45, 0.0), oxidizer_table(),
                   PropellantFlow::constant(0.4), ElementKind::SpringMass2D);
  const DepletingVehicle dv(from_planar(planar_dry(), 150.0), {fuel, ox});
  constexpr int kN = 24;
  ASSERT_EQ(dv.state_size(), kN);
  std::mt19937 rng(8);
  const Eigen::VectorXd x = [&] {
    std::uniform_real_distribution<double> un(-1.0, 1.0);
    const Eigen::VectorXd m = Eigen::Vector2d(0.6 * kM0, 0.5 * kMo);
    Eigen::VectorXd v = dv.vehicle_at(m).rest_state(quaternion_from_euler(0.1, 0.05, -0.03));
    v.segment<3>(0) << 3000.0, 20.0, 150.0;
    v.segment<3>(3) << 0.05, 0.02, -0.03;
    for (Eigen::Index i = 10; i < v.size(); ++i) v(i) = 0.05 * un(rng);
    return dv.initial_state(v, m);
  }();
  const Inputs<double> u{0.02, -0.01, Eigen::Vector3d(3.0, 20.0, -10.0)};
  using D = slosh::Dual<kN>;
  Eigen::Matrix<D, Eigen::Dynamic, 1> xa(kN), xda(kN);
  for (Eigen::Index i = 0; i < kN; ++i) xa(i) = D::variable(x(i), static_cast<int>(i));
  dv.derivative(4.0, xa, u, xda);
  const Eigen::Index nv = dv.vehicle_state_size();
  double worst = 0.0, largest = 0.0;
  for (Eigen::Index j = 0; j < nv; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd xp = x, xm = x, fp(kN), fm(kN);
    xp(j) += h;
    xm(j) -= h;
    dv.derivative(4.0, xp, u, fp);
    dv.derivative(4.0, xm, u, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2.0 * h);
    for (Eigen::Index i = 0; i < kN; ++i) {
      worst = std::max(worst, std::abs(xda(i).derivatives()(j) - fd(i)));
      largest = std::max(largest, std::abs(fd(i)));
    }
  }
  EXPECT_LT(worst, 1e-6 * largest);
  for (Eigen::Index i = nv; i < kN; ++i) {
    EXPECT_DOUBLE_EQ(xda(i).value(), i == nv ? -0.8 : -0.4);
    EXPECT_EQ(xda(i).derivatives().cwiseAbs().maxCoeff(), 0.0);
  }
}

// --- burns ---------------------------------------------------------------------------------------

// The example's per-axis law: PD on the body-axis attitude error, roll-rate damping.
struct AxisPd {
  double kp = 0.0, kd = 0.0;
  Inputs<double> operator()(double, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d e = rotation_vector(x.segment<4>(Spatial::kQ));
    const auto d =
        clamp_gimbal(-(kp * e(1) + kd * x(4)), kp * e(2) + kd * x(5), 5.0 * kDeg, 5.0 * kDeg);
    return Inputs<double>{d[0], d[1], Eigen::Vector3d(-20.0 * x(3), 0.0, 0.0)};
  }
};

AxisPd tuned_law(const DepletingVehicle& dv) {
  const Vehicle v = dv.vehicle_at(dv.full_masses());
  Eigen::VectorXd fp(v.state_size()), fm(v.state_size());
  v.derivative(v.rest_state(), Inputs<double>{1e-6, 0.0, Eigen::Vector3d::Zero()}, fp);
  v.derivative(v.rest_state(), Inputs<double>{-1e-6, 0.0, Eigen::Vector3d::Zero()}, fm);
  const double b = (fp(4) - fm(4)) / 2e-6, omega = 0.3, zeta = 0.7;
  return AxisPd{omega * omega / b, 2.0 * zeta * omega / b};
}

SimulationOptions burn_options(double stop) {
  SimulationOptions o;
  o.cvode.stop_time = stop;
  o.cvode.output = OutputGrid{.dt = 0.0, .count = 330};
  return o;
}

// A 3-D closed-loop burn of the three-tank vehicle (yaw and pitch errors, a roll rate): every
// liquid mass falls by the integral of its flow, the vehicle's mass at every sample is the dry
// mass plus the liquids (the tables' sum rules), and the energy balance with the leaving mass
// closes.
TEST(SpatialDepletion, MassAndEnergyBalanceOverA3DBurn) {
  const double qf = 0.35, q0 = 0.2;
  const PropellantFlow ramp =
      PropellantFlow::schedule([q0](double t) { return q0 * (1.0 + t / 660.0); }, "ramp");
  const DepletingVehicle dv = three_tank_vehicle(PropellantFlow::constant(qf), ramp, ramp);
  std::mt19937 rng(9);
  const Eigen::VectorXd x0 = state_3d(dv, dv.full_masses(), rng);
  const spatial::Run run = simulate(dv, tuned_law(dv), x0, burn_options(660.0));
  const Trajectory& tr = run.trajectory;
  ASSERT_EQ(tr.t.back(), 660.0);
  EXPECT_EQ(run.burned_out_tank, -1);
  EXPECT_NEAR(kM0 - tr.x.back()(dv.mass_index(0)), qf * 660.0, 1e-10 * kM0);
  for (Eigen::Index i = 1; i < 3; ++i)
    EXPECT_NEAR(kMo - tr.x.back()(dv.mass_index(i)), q0 * (660.0 + 330.0), 1e-10 * kMo);
  for (std::size_t k = 0; k < tr.size(); k += 10) {
    const Eigen::VectorXd m = dv.liquid_masses(tr.x[k]);
    EXPECT_NEAR(dv.vehicle_at(m).mass(), dv.dry_body().m + m.sum(), 1e-9 * kM0) << tr.t[k];
  }
  ASSERT_TRUE(tr.energy_balance.available);
  EXPECT_LT(tr.energy_balance.max_relative_residual, 1e-7);
  EXPECT_LT(run.max_quaternion_norm_error, 1e-6);
  // The law holds the attitude while the tanks drain: errors below 0.01 deg at the end.
  const Eigen::Vector3d e = rotation_vector(tr.x.back().segment<4>(Spatial::kQ));
  EXPECT_LT(std::abs(e(1)), 0.01 * kDeg);
  EXPECT_LT(std::abs(e(2)), 0.01 * kDeg);
  EXPECT_EQ(tr.names.back(), "m_F_ox_b");
}

// The engine shuts down when the first propellant is gone: the oxidizer's flow empties it at
// t = (m_0 - residual) / q, before the fuel; the run ends there and names that tank.
TEST(SpatialDepletion, BurnOutEndsTheRunAtTheFirstEmptyTank) {
  const double qo = 3.0;  // empties the 277 kg in about 90 s
  const DepletingVehicle dv = three_tank_vehicle(
      PropellantFlow::constant(0.3), PropellantFlow::constant(0.3), PropellantFlow::constant(qo));
  const double expected = (kMo - dv.residual_mass(2)) / qo;
  ASSERT_LT(expected, 660.0);
  std::mt19937 rng(2);
  const spatial::Run run =
      simulate(dv, tuned_law(dv), state_3d(dv, dv.full_masses(), rng), burn_options(660.0));
  EXPECT_EQ(run.burned_out_tank, 2);
  EXPECT_NEAR(run.trajectory.t.back(), expected, 1e-6 * expected);
  EXPECT_NEAR(run.trajectory.x.back()(dv.mass_index(2)), dv.residual_mass(2), 1e-6);
  for (Eigen::Index i = 0; i < 2; ++i)
    EXPECT_GT(run.trajectory.x.back()(dv.mass_index(i)), dv.residual_mass(i));
  SimulationOptions o = burn_options(660.0);
  o.cvode.stop_at_root = false;
  expect_invalid([&] { (void)simulate(dv, tuned_law(dv), state_3d(dv, dv.full_masses(), rng), o); },
                 {"stop_at_root", "burn-out"});
}

// The right-hand side and the power (the energy balance's integrand) assemble the vehicle on
// the stack.
TEST(SpatialDepletion, RightHandSideAndPowerDoNotAllocate) {
  const DepletingVehicle dv = three_tank_vehicle(0.5, 0.3);
  std::mt19937 rng(4);
  const Eigen::VectorXd x = state_3d(dv, masses(0.7 * kM0, 0.5 * kMo, 0.6 * kMo), rng);
  Eigen::VectorXd xd(dv.state_size());
  const Inputs<double> u{0.01, 0.02, Eigen::Vector3d(1.0, 2.0, 3.0)};
  double p = 0.0;
  g_allocations = 0;
  g_counting = true;
  dv.derivative(2.0, x, u, xd);
  p = dv.power(2.0, x, u);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(xd.allFinite());
  EXPECT_TRUE(std::isfinite(p));
}

TEST(SpatialDepletion, BadInputIsRefusedByName) {
  const RigidBody dry = from_planar(planar_dry(), 150.0);
  const PropellantFlow q = PropellantFlow::constant(0.5);
  const auto tank = [&] {
    return DepletingTank("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0), fuel_table(), q);
  };
  expect_invalid([&] { (void)DepletingVehicle(dry, {}); }, {"tanks.size()", ">= 1"});
  expect_invalid(
      [&] {
        DepletingTank t = tank();
        t.modes = 3;
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0].modes", "3"});
  expect_invalid(
      [&] {
        DepletingTank t = tank();
        t.zeta = {0.1, 0.2, 0.3};
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0].zeta.size()"});
  expect_invalid(
      [&] {
        DepletingTank t = tank();
        t.zeta = {-0.1};
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0].zeta[0]"});
  expect_invalid(
      [&] {
        DepletingTank t = tank();
        t.residual_mass = 2.0 * kM0;
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0].residual_mass", "range"});
  expect_invalid(
      [&] {
        DepletingTank t = tank();
        t.bottom(1) = std::nan("");
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0].bottom[1]"});
  expect_invalid(
      [&] {
        RigidBody coasting = dry;
        coasting.F = 0.0;
        DepletingTank t = tank();
        t.kind = ElementKind::SpringMass2D;
        (void)DepletingVehicle(coasting, {t});
      },
      {"body.F", "spring-masses"});
  expect_invalid(
      [&] {
        tanks::DampingOptions d;
        d.kinematic_viscosity = 1.0e-6;
        d.baffles = {tanks::RingBaffle{0.3, 0.06}};
        DepletingTank t("fuel", Eigen::Vector3d(kXBottom, 0.0, 0.0),
                        PropellantTable::cylinder(kR, kLength, kRho, 2, 0.02 * kM0, kM0, 65, d), q);
        (void)DepletingVehicle(dry, {t});
      },
      {"tanks[0] (fuel).table", "baffle"});
  expect_invalid(
      [&] {
        RigidBody b = dry;
        b.m = -1.0;
        (void)DepletingVehicle(b, {tank()});
      },
      {"body.m", "-1"});
  expect_invalid(
      [&] {
        Tank bad_fixed;
        bad_fixed.fixed.m0 = -3.0;
        (void)DepletingVehicle(dry, {tank()}, {bad_fixed});
      },
      {"fixed_tanks[0].fixed.m0", "-3"});
  expect_invalid(
      [&] {
        (void)DepletingVehicle(dry, {tank(), tank()});
      },
      {"tanks[1].name", "fuel", "must differ"});
  const DepletingVehicle dv(dry, {tank()});
  expect_invalid(
      [&] {
        const Eigen::VectorXd x0 =
            dv.initial_state(dv.vehicle_at(dv.full_masses()).rest_state(),
                             Eigen::VectorXd::Constant(1, dv.residual_mass(0)));
        SimulationOptions o;
        o.cvode.stop_time = 10.0;
        (void)simulate(
            dv, [](double, const auto&) { return Inputs<double>{}; }, x0, o);
      },
      {"m_F of tank fuel", "residual mass"});
  expect_invalid(
      [&] {
        (void)dv.initial_state(dv.vehicle_at(dv.full_masses()).rest_state(),
                               Eigen::VectorXd::Constant(1, 2.0 * kM0));
      },
      {"m_F of tank fuel", "range"});
  expect_invalid([&] { (void)dv.vehicle_at(Eigen::VectorXd::Constant(2, kM0)); },
                 {"liquid_masses.size()", "1"});
  EXPECT_THROW((void)dv.mass_index(1), std::out_of_range);
  // A flow schedule that turns negative stops the run naming the tank, the time and q.
  DepletingTank bad = tank();
  bad.flow = PropellantFlow::schedule([](double t) { return t < 1.0 ? 0.5 : -1.0; }, "bad");
  const DepletingVehicle dvb(dry, {bad});
  Eigen::VectorXd xd(dvb.state_size());
  const Eigen::VectorXd x =
      dvb.initial_state(dvb.vehicle_at(dvb.full_masses()).rest_state(), dvb.full_masses());
  try {
    dvb.derivative(2.0, x, Inputs<double>{}, xd);
    ADD_FAILURE() << "no error";
  } catch (const NumericalError& e) {
    for (const char* part : {"tank fuel", "q = -1 kg/s at t = 2 s"})
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slosh::spatial
