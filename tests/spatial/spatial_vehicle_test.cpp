// SPDX-License-Identifier: MIT
// The spatial vehicle (include/slosh/spatial): its planar special case against slosh::Vehicle,
// an independent Newton-Euler derivation (tests/reference/spatial_newton_euler.hpp), the
// conservation laws over a tumbling coast, the spherical pendulum's frequencies and conical
// swirl against closed forms, the linearization's degenerate pairs against a tank's modal
// frequencies, bad input and the allocation-free right-hand side.
#include "support/no_alloc.hpp"  // first: arms Eigen's allocation check before any Eigen header

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <slosh/control/pd_attitude.hpp>
#include <slosh/core/dual.hpp>
#include <slosh/cvode.hpp>
#include <slosh/integrators/simulate.hpp>
#include <slosh/models/presets.hpp>
#include <slosh/spatial.hpp>
#include <slosh/spatial/vehicle_json.hpp>

#include <slosh/tanks/cylinder.hpp>
#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once

#include "reference/spatial_newton_euler.hpp"
#include "support/expect_invalid.hpp"

namespace {

using slosh::spatial::Element;
using slosh::spatial::ElementKind;
using slosh::spatial::Inputs;
using slosh::spatial::RigidBody;
using slosh::spatial::SphericalPendulumParameters;
using slosh::spatial::SpringMass2DParameters;
using slosh::spatial::Tank;
using slosh::spatial::Vehicle;
constexpr double kPi = std::numbers::pi;

// A vehicle with everything the planar model lacks: a full inertia tensor with products, an
// off-axis dry mass centre and engine, two tanks off the axis (one with a fixed mass with
// products of inertia), two spherical pendulums (one hinged off the axis, one with a rod
// inertia) and an orthotropic spring-mass, all damped.
Vehicle general_vehicle(bool damped = true, double thrust = 5000.0) {
  RigidBody b;
  b.m = 900.0;
  b.inertia << 300.0, 12.0, -7.0,  //
      12.0, 520.0, 9.0,            //
      -7.0, 9.0, 480.0;
  b.centre = Eigen::Vector3d(-0.7, 0.05, -0.03);
  b.F = thrust;
  b.engine = Eigen::Vector3d(-1.9, 0.01, 0.02);
  Tank t1;
  t1.name = "fuel";
  t1.centre = Eigen::Vector3d(0.0, 0.0, 0.0);
  t1.fixed.m0 = 150.0;
  t1.fixed.position = Eigen::Vector3d(0.1, 0.0, 0.0);
  t1.fixed.inertia = Eigen::Vector3d(0.0, 30.0, 30.0).asDiagonal();
  SphericalPendulumParameters p1;
  p1.m = 80.0;
  p1.I = 4.0;
  p1.a = 0.35;
  p1.epsilon = damped ? 6.0 : 0.0;
  p1.hinge = Eigen::Vector3d(0.2, 0.0, 0.0);
  t1.elements.push_back(Element::make_pendulum(p1));
  SpringMass2DParameters s1;
  s1.m = 12.0;
  s1.k_z = 400.0;
  s1.k_y = 520.0;
  s1.c_z = damped ? 3.0 : 0.0;
  s1.c_y = damped ? 4.5 : 0.0;
  s1.I = 0.8;
  s1.rest = Eigen::Vector3d(-0.05, 0.0, 0.0);
  t1.elements.push_back(Element::make_spring_mass(s1));
  Tank t2;
  t2.name = "oxidizer";
  t2.centre = Eigen::Vector3d(0.3, 0.45, -0.2);
  t2.fixed.m0 = 60.0;
  t2.fixed.position = Eigen::Vector3d(-0.05, 0.0, 0.0);
  t2.fixed.inertia << 5.0, 0.4, 0.0,  //
      0.4, 8.0, 0.3,                  //
      0.0, 0.3, 7.5;
  SphericalPendulumParameters p2;
  p2.m = 25.0;
  p2.I = 0.0;
  p2.a = 0.2;
  p2.epsilon = damped ? 2.0 : 0.0;
  p2.hinge = Eigen::Vector3d(0.1, 0.03, -0.02);
  t2.elements.push_back(Element::make_pendulum(p2));
  return Vehicle(b, {t1, t2});
}

// The same vehicle in the reference's own types (absolute positions).
slosh::reference::NeModel reference_model(const Vehicle& v) {
  slosh::reference::NeModel m;
  m.body.m = v.body().m;
  m.body.c = v.body().centre;
  m.body.Ic = v.body().inertia;
  m.body.F = v.body().F;
  m.body.r_E = v.body().engine;
  for (const Tank& t : v.tanks()) {
    m.fixed.push_back({t.fixed.m0, t.centre + t.fixed.position, t.fixed.inertia});
    for (const Element& e : t.elements) {
      slosh::reference::NeElement r;
      r.is_pendulum = e.kind == ElementKind::SphericalPendulum;
      r.pendulum = {e.pendulum.m, e.pendulum.I, e.pendulum.a, e.pendulum.epsilon,
                    t.centre + e.pendulum.hinge};
      r.spring = {e.spring.m,
                  e.spring.I,
                  e.spring.k_z,
                  e.spring.k_y,
                  e.spring.c_z,
                  e.spring.c_y,
                  t.centre + e.spring.rest};
      m.elements.push_back(r);
    }
  }
  return m;
}

Eigen::VectorXd random_state(const Vehicle& v, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(v.state_size());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = u(rng);
  x.segment<3>(0) *= 50.0;  // m/s
  x.segment<3>(3) *= 0.3;   // rad/s
  x.segment<4>(6).normalize();
  x.segment(10, v.coordinate_count()) *= 0.6;  // rad or m
  return x;
}

Inputs<double> some_inputs() {
  Inputs<double> u;
  u.delta_p = 0.03;
  u.delta_y = -0.02;
  u.M = Eigen::Vector3d(15.0, -40.0, 25.0);
  return u;
}

Eigen::VectorXd derivative(const Vehicle& v, const Eigen::VectorXd& x, const Inputs<double>& u) {
  Eigen::VectorXd xd(v.state_size());
  v.derivative(x, u, xd);
  return xd;
}

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// The Jacobian d xdot / dx at (x, u) by forward-mode AD: slosh::Dual with 22 directions (one
// scalar type for every vehicle of this file, each instantiation of the vehicle's derivative
// costing seconds of compilation), the first x.size() of them seeded.
constexpr int kDirections = 22;
Eigen::MatrixXd dual_jacobian(const Vehicle& v, const Eigen::VectorXd& x, const Inputs<double>& u) {
  using D = slosh::Dual<kDirections>;
  const Eigen::Index n = x.size();
  EXPECT_LE(n, kDirections);
  Eigen::Matrix<D, Eigen::Dynamic, 1> xa(n), xda(n);
  for (Eigen::Index i = 0; i < n; ++i) xa(i) = D::variable(x(i), static_cast<int>(i));
  v.derivative(xa, u, xda);
  Eigen::MatrixXd J(n, n);
  for (Eigen::Index i = 0; i < n; ++i) J.row(i) = xda(i).derivatives().head(n).transpose();
  return J;
}

// The imaginary parts > 1e-6 of the eigenvalues of J, ascending (one per oscillatory pair).
std::vector<double> oscillation_frequencies(const Eigen::MatrixXd& J) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
  std::vector<double> w;
  for (Eigen::Index i = 0; i < ev.size(); ++i)
    if (ev(i).imag() > 1e-6) w.push_back(ev(i).imag());
  std::sort(w.begin(), w.end());
  return w;
}

// --- The equations ---------------------------------------------------------------------------

TEST(SpatialVehicle, MassMatrixIsSymmetricPositiveDefinite) {
  const Vehicle v = general_vehicle();
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd M = v.mass_matrix(random_state(v, rng));
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
    const Eigen::VectorXd l = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
    EXPECT_GT(l.minCoeff(), 0.0);
  }
}

// The library's Kane assembly against an independent Newton-Euler derivation with constraint
// forces (tests/reference/spatial_newton_euler.hpp): every element kind, an off-axis hinge, a
// non-diagonal inertia, two tanks, thrust with both gimbal angles and a moment vector.
TEST(SpatialVehicle, AgreesWithTheIndependentNewtonEulerDerivation) {
  const Vehicle v = general_vehicle();
  const slosh::reference::NeModel ref = reference_model(v);
  std::mt19937 rng(2);
  const Inputs<double> u = some_inputs();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = random_state(v, rng);
    const Eigen::VectorXd lib = derivative(v, x, u);
    const Eigen::VectorXd ne =
        slosh::reference::newton_euler_derivative(ref, x, u.delta_p, u.delta_y, u.M);
    EXPECT_LT(relative_difference(lib, ne), 1e-12) << "trial " << trial;
    EXPECT_NEAR(v.energy(x), slosh::reference::ne_energy(ref, x), 1e-12 * v.energy(x));
    EXPECT_LT((v.momentum(x).body - slosh::reference::ne_linear_momentum_body(ref, x)).norm(),
              1e-12 * v.momentum(x).body.norm());
    EXPECT_LT(
        (v.momentum(x).angular_body - slosh::reference::ne_angular_momentum_about_com_body(ref, x))
            .norm(),
        1e-11 * v.momentum(x).angular_body.norm());
    EXPECT_NEAR(v.power(x, u), slosh::reference::ne_power(ref, x, u.delta_p, u.delta_y, u.M),
                1e-12 * std::abs(v.power(x, u)) + 1e-9);
  }
}

TEST(SpatialVehicle, AutomaticDifferentiationJacobianEqualsFiniteDifferences) {
  const Vehicle v = general_vehicle();
  std::mt19937 rng(3);
  const Inputs<double> u = some_inputs();
  const Eigen::VectorXd x = random_state(v, rng);
  const Eigen::Index n = x.size();
  const Eigen::MatrixXd J = dual_jacobian(v, x, u);
  Eigen::MatrixXd Jfd(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd a = x, b = x;
    a(j) += h;
    b(j) -= h;
    Jfd.col(j) = (derivative(v, a, u) - derivative(v, b, u)) / (2.0 * h);
  }
  EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-6 * J.cwiseAbs().maxCoeff());
  EXPECT_GT(J.cwiseAbs().maxCoeff(), 0.0);
}

// Instantaneous balances at random states with thrust and moment: dE/dt is the power of the
// thrust at the engine and of the moment minus the dampers'; d/dt of the inertial momentum is
// the thrust; d/dt of the inertial angular momentum about the mass centre is the thrust's
// moment about it plus M (time derivatives by central differences along the derivative).
TEST(SpatialVehicle, PowerAndImpulseOfThrustAndMoment) {
  const Vehicle v = general_vehicle();
  std::mt19937 rng(4);
  const Inputs<double> u = some_inputs();
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd x = random_state(v, rng);
    const Eigen::VectorXd xd = derivative(v, x, u);
    const double h = 1e-5;
    const Eigen::VectorXd xp = x + h * xd, xm = x - h * xd;
    const double dE = (v.energy(xp) - v.energy(xm)) / (2 * h);
    EXPECT_NEAR(dE, v.power(x, u), 1e-6 * (std::abs(v.input_power(x, u)) + v.dissipation(x)));
    const Eigen::Matrix3d R = slosh::spatial::rotation<double>(Eigen::Vector4d(x.segment<4>(6)));
    const Eigen::Vector3d f = v.body().F * slosh::spatial::thrust_direction(u.delta_p, u.delta_y);
    const Eigen::Vector3d dp = (v.momentum(xp).inertial - v.momentum(xm).inertial) / (2 * h);
    EXPECT_LT((dp - R * f).norm(), 1e-6 * f.norm());
    const Eigen::Vector3d rc = v.mass_centre(x);
    const Eigen::Vector3d torque = R * ((v.body().engine - rc).cross(f) + u.M);
    const Eigen::Vector3d dH =
        (v.momentum(xp).angular_inertial - v.momentum(xm).angular_inertial) / (2 * h);
    EXPECT_LT((dH - torque).norm(), 1e-6 * torque.norm());
  }
}

TEST(SpatialVehicle, RightHandSideDoesNotAllocate) {
  const Vehicle v = general_vehicle();
  std::mt19937 rng(5);
  const Eigen::VectorXd x = random_state(v, rng);
  Eigen::VectorXd xd(v.state_size());
  const Inputs<double> u = some_inputs();
  const slosh::test::NoEigenAlloc guard;
  v.derivative(x, u, xd);
  EXPECT_TRUE(xd.allFinite());
  EXPECT_TRUE(std::isfinite(v.power(x, u)));
}

// --- The planar model is the special case -----------------------------------------------------

struct PlanarCase {
  const char* name;
  Vehicle spatial;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&, const slosh::Inputs<double>&)> planar;
  Eigen::VectorXd x0;
  std::function<slosh::Trajectory(const slosh::SimulationOptions&)> planar_burn;
  std::function<slosh::Inputs<double>(double, const Eigen::VectorXd&)> policy;
};

template <class Params>
PlanarCase make_planar_case(const char* name, const slosh::presets::Preset<Params>& preset) {
  auto planar = std::make_shared<decltype(slosh::make_vehicle(preset.parameters))>(
      slosh::make_vehicle(preset.parameters));
  const slosh::PdAttitude pd = slosh::PdAttitude::tuned(*planar, preset.x0, 0.4, 0.7);
  PlanarCase c{name,
               slosh::spatial::from_planar(preset.parameters, 150.0),
               [planar](const Eigen::VectorXd& x, const slosh::Inputs<double>& u) {
                 Eigen::VectorXd xd(x.size());
                 planar->derivative(x, u, xd);
                 return xd;
               },
               preset.x0,
               {},
               // A double-only callable: the planar run takes CVODE's difference-quotient
               // Jacobian, as the spatial one does (and no AD closed loop is compiled here).
               [pd](double t, const Eigen::VectorXd& x) { return pd(t, x); }};
  const Eigen::VectorXd x0 = preset.x0;
  c.planar_burn = [planar, policy = c.policy, x0](const slosh::SimulationOptions& o) {
    return slosh::simulate(*planar, policy, x0, o);
  };
  return c;
}

std::vector<PlanarCase> planar_cases() {
  std::vector<PlanarCase> out;
  out.push_back(make_planar_case("two_mass", slosh::presets::avum_two_mass()));
  out.push_back(make_planar_case("four_mass", slosh::presets::avum_four_mass()));
  out.push_back(make_planar_case("pendulum", slosh::presets::pendulum_table_4_1()));
  return out;
}

// Restricted to the pitch plane the spatial vehicle's derivative is the planar one (thesis
// Tables 3.1, 3.2 and 4.1), and it leaves the plane alone: v_y, w_x, w_z, q_x, q_z and every
// second coordinate have zero rates.
TEST(SpatialPlanar, DerivativeEqualsThePlanarVehicleForTheThesisPresets) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> un(-1.0, 1.0);
  for (const PlanarCase& c : planar_cases()) {
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd xp = c.x0;
      for (Eigen::Index i = 0; i < xp.size(); ++i)
        xp(i) += 0.3 * un(rng) * std::max(1.0, std::abs(xp(i)) * 0.1);
      const slosh::Inputs<double> u{0.05 * un(rng), 200.0 * un(rng)};
      const Eigen::VectorXd xs = slosh::spatial::spatial_state(xp);
      const Eigen::VectorXd ds = derivative(c.spatial, xs, slosh::spatial::spatial_inputs(u));
      const Eigen::VectorXd dp = c.planar(xp, u);
      const Eigen::Index nq = (xp.size() - 4) / 2;
      // planar rates: v_x, v_z, theta (from q), theta_dot, eta, eta_dot
      Eigen::VectorXd mapped(xp.size());
      mapped(0) = ds(0);
      mapped(1) = ds(2);
      mapped(2) = xs(4);  // theta's rate is w_y (the quaternion's rate is checked below)
      mapped(3) = ds(4);
      for (Eigen::Index k = 0; k < nq; ++k) {
        mapped(4 + k) = ds(10 + 2 * k);
        mapped(4 + nq + k) = ds(10 + 2 * nq + 2 * k);
      }
      EXPECT_LT(relative_difference(mapped, dp), 1e-12) << c.name << " trial " << trial;
      // d/dt q = (-sin(theta/2), 0, cos(theta/2), 0) theta_dot / 2
      EXPECT_NEAR(ds(6), -0.5 * std::sin(0.5 * xp(2)) * xp(3), 1e-15);
      EXPECT_NEAR(ds(8), 0.5 * std::cos(0.5 * xp(2)) * xp(3), 1e-15);
      for (Eigen::Index i :
           {Eigen::Index(1), Eigen::Index(3), Eigen::Index(5), Eigen::Index(7), Eigen::Index(9)})
        EXPECT_EQ(ds(i), 0.0) << c.name << " component " << i;
      for (Eigen::Index k = 0; k < nq; ++k) {
        EXPECT_EQ(ds(11 + 2 * k), 0.0);
        EXPECT_EQ(ds(11 + 2 * nq + 2 * k), 0.0);
      }
    }
  }
}

// The 660 s closed-loop burns of the three thesis presets under the same PD law: the spatial
// run in the pitch plane follows the planar one to the integration tolerance.
TEST(SpatialPlanar, ClosedLoopBurnsEqualThePlanarOnes) {
  for (const PlanarCase& c : planar_cases()) {
    slosh::SimulationOptions po;
    po.cvode.stop_time = 660.0;
    po.cvode.rtol = 1e-10;
    po.cvode.atol = 1e-12;
    po.cvode.output = slosh::OutputGrid{60.0};
    const slosh::Trajectory tp = c.planar_burn(po);
    slosh::spatial::SimulationOptions so;
    so.cvode = po.cvode;
    const auto pol = c.policy;
    const slosh::spatial::PitchPlanePolicy<decltype(pol)> spatial_policy{pol};
    const slosh::spatial::Run run = slosh::spatial::simulate(
        c.spatial, spatial_policy, slosh::spatial::spatial_state(c.x0), so);
    ASSERT_EQ(run.trajectory.t.size(), tp.t.size()) << c.name;
    Eigen::VectorXd scale = Eigen::VectorXd::Zero(c.x0.size());
    for (const Eigen::VectorXd& x : tp.x) scale = scale.cwiseMax(x.cwiseAbs());
    // The planar run's own integration error: against the same run at rtol / 100.
    slosh::SimulationOptions tight = po;
    tight.cvode.rtol /= 100.0;
    tight.cvode.atol /= 100.0;
    const slosh::Trajectory tt = c.planar_burn(tight);
    ASSERT_EQ(tt.t.size(), tp.t.size());
    // Per state: the spatial run's distance from the tight planar run is within 3 times the
    // planar run's own (plus 1e-9 of the state's scale, for states that stay at rounding level).
    Eigen::VectorXd worst = Eigen::VectorXd::Zero(c.x0.size()), own = worst;
    for (std::size_t k = 0; k < tp.t.size(); ++k) {
      const Eigen::VectorXd xs = slosh::spatial::planar_state(run.trajectory.x[k]);
      worst = worst.cwiseMax((xs - tt.x[k]).cwiseAbs());
      own = own.cwiseMax((tp.x[k] - tt.x[k]).cwiseAbs());
      EXPECT_EQ(run.trajectory.x[k](1), 0.0);  // v_y stays 0 exactly
    }
    for (Eigen::Index i = 0; i < worst.size(); ++i)
      EXPECT_LE(worst(i), 3.0 * own(i) + 1e-9 * std::max(1.0, scale(i)))
          << c.name << " state " << i << ": spatial " << worst(i) << ", planar's own " << own(i);
    EXPECT_LT(run.max_quaternion_norm_error, 1e-8) << c.name;
    EXPECT_LT(run.trajectory.energy_balance.max_relative_residual, 1e-6) << c.name;
  }
}

// --- Conservation -----------------------------------------------------------------------------

// A tumbling coast without thrust, moment or damping, two tanks, two spherical pendulums and a
// spring-mass: energy, inertial linear momentum and inertial angular momentum about the mass
// centre are conserved to 1e-10 relative (Basilisk's tolerance for its effectors).
TEST(SpatialConservation, TumblingCoastConservesEnergyAndMomenta) {
  const Vehicle v = general_vehicle(/*damped=*/false, /*thrust=*/0.0);
  Eigen::VectorXd x0 = v.rest_state(slosh::spatial::axis_angle_quaternion({1, 2, 3}, 0.7));
  x0.segment<3>(0) << 20.0, -3.0, 5.0;
  x0.segment<3>(3) << 0.4, -0.25, 0.3;  // tumbling
  x0.segment<6>(10) << 0.3, -0.2, 0.1, 0.05, -0.25, 0.35;
  x0.segment<6>(16) << 0.1, 0.2, -0.1, 0.05, 0.3, -0.2;
  slosh::spatial::SimulationOptions o;
  o.cvode.method = slosh::CvodeMethod::Adams;
  o.cvode.rtol = 1e-12;
  o.cvode.atol = 1e-14;
  o.cvode.stop_time = 20.0;
  o.cvode.output = slosh::OutputGrid{0.5};
  const slosh::spatial::Run run = slosh::spatial::simulate(
      v, [](double, const auto&) { return Inputs<double>{}; }, x0, o);
  const double E0 = v.energy(x0);
  const slosh::spatial::Momentum m0 = v.momentum(x0);
  double dE = 0.0, dp = 0.0, dH = 0.0;
  for (const Eigen::VectorXd& x : run.trajectory.x) {
    const slosh::spatial::Momentum m = v.momentum(x);
    dE = std::max(dE, std::abs(v.energy(x) - E0) / E0);
    dp = std::max(dp, (m.inertial - m0.inertial).norm() / m0.inertial.norm());
    dH = std::max(dH,
                  (m.angular_inertial - m0.angular_inertial).norm() / m0.angular_inertial.norm());
  }
  EXPECT_LT(dE, 1e-10);
  EXPECT_LT(dp, 1e-10);
  EXPECT_LT(dH, 1e-10);
  // The coast did tumble and slosh (the test is not about a vehicle at rest).
  EXPECT_GT(run.max_excursion[0], 0.2);
  EXPECT_GT((run.trajectory.x.back().segment<4>(6) - x0.segment<4>(6)).norm(), 0.5);
}

// With damping the energy never rises: no step gains more than 1e-10 of the energy.
TEST(SpatialConservation, DampingNeverRaisesTheEnergy) {
  const Vehicle v = general_vehicle(/*damped=*/true, /*thrust=*/0.0);
  Eigen::VectorXd x0 = v.rest_state();
  x0.segment<3>(3) << 0.3, -0.2, 0.25;
  x0.segment<6>(10) << 0.3, -0.2, 0.1, 0.05, -0.25, 0.35;
  slosh::spatial::SimulationOptions o;
  o.cvode.rtol = 1e-10;
  o.cvode.atol = 1e-12;
  o.cvode.stop_time = 30.0;
  o.cvode.output = slosh::OutputEveryStep{};
  const slosh::spatial::Run run = slosh::spatial::simulate(
      v, [](double, const auto&) { return Inputs<double>{}; }, x0, o);
  const double E0 = v.energy(x0);
  double worst_rise = -1.0;
  for (std::size_t k = 1; k < run.trajectory.x.size(); ++k)
    worst_rise = std::max(worst_rise,
                          (v.energy(run.trajectory.x[k]) - v.energy(run.trajectory.x[k - 1])) / E0);
  EXPECT_LT(worst_rise, 1e-10);
  EXPECT_LT(v.energy(run.trajectory.x.back()), 0.9 * E0);  // the dampers did work
}

// --- The spherical pendulum against closed forms ----------------------------------------------

// One bob on a very heavy hub under thrust along the axis: the axial acceleration a pulls it
// aft like gravity.
Vehicle heavy_hub_pendulum(double a, double length, double hub_mass = 1e8) {
  RigidBody b;
  b.m = hub_mass;
  b.inertia = Eigen::Vector3d(1.0, 1.0, 1.0).asDiagonal() * hub_mass;
  b.centre = Eigen::Vector3d::Zero();
  b.F = a * (hub_mass + 1.0);
  b.engine = Eigen::Vector3d(-1.0, 0.0, 0.0);
  Tank t;
  SphericalPendulumParameters p;
  p.m = 1.0;
  p.a = length;
  t.elements.push_back(Element::make_pendulum(p));
  return Vehicle(b, {t});
}

// The time between the first and the last upward zero crossings of signal y, over their count.
double mean_period(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> up;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (y[k - 1] < 0.0 && y[k] >= 0.0)
      up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-y[k - 1]) / (y[k] - y[k - 1]));
  return up.size() < 2 ? 0.0 : (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

// Small oscillations have the same frequency in both lateral planes, that of the linearization
// (a pair +-i omega, twice), sqrt(a / L) for a point bob on a heavy hub.
TEST(SphericalPendulum, SmallOscillationsHaveOneFrequencyInBothPlanes) {
  const double a = 2.0, L = 0.5;
  const Vehicle v = heavy_hub_pendulum(a, L);
  // Linearization about the hanging position under thrust (AD Jacobian).
  const std::vector<double> omegas =
      oscillation_frequencies(dual_jacobian(v, v.rest_state(), Inputs<double>{}));
  ASSERT_EQ(omegas.size(), 2u);  // one pair per lateral plane
  const double omega_lin = std::sqrt(a / L);
  EXPECT_NEAR(omegas[0], omega_lin, 1e-6 * omega_lin);
  EXPECT_NEAR(omegas[1], omega_lin, 1e-6 * omega_lin);
  // Free small oscillations in each plane (1 deg), timed by zero crossings.
  slosh::spatial::SimulationOptions o;
  o.cvode.rtol = 1e-10;
  o.cvode.atol = 1e-12;
  o.cvode.stop_time = 20.0;
  o.cvode.output = slosh::OutputGrid{0.005};
  const auto zero = [](double, const auto&) { return Inputs<double>{}; };
  for (int plane = 0; plane < 2; ++plane) {
    Eigen::VectorXd x0 = v.rest_state();
    x0(10 + plane) = 1.0 * kPi / 180.0;
    const slosh::spatial::Run run = slosh::spatial::simulate(v, zero, x0, o);
    std::vector<double> y;
    for (const Eigen::VectorXd& x : run.trajectory.x) y.push_back(x(10 + plane));
    const double period = mean_period(run.trajectory.t, y);
    EXPECT_NEAR(2.0 * kPi / period, omega_lin, 2e-4 * omega_lin) << "plane " << plane;
  }
}

// A steady conical orbit (swirl) at cone angle theta around the thrust axis has the rate
// Omega^2 = a / (L cos theta) (the conical pendulum in the effective gravity a).
TEST(SphericalPendulum, ConicalSwirlHasTheClosedFormRate) {
  const double a = 2.0, L = 0.5;
  const Vehicle v = heavy_hub_pendulum(a, L);
  for (double theta_deg : {10.0, 30.0, 50.0}) {
    const double theta = theta_deg * kPi / 180.0;
    const double Omega = std::sqrt(a / (L * std::cos(theta)));
    // At t = 0 the bob is at e = (-cos theta, 0, sin theta) (psi = theta, phi = 0), moving
    // towards +y at Omega sin theta: phi_dot = Omega sin theta.
    Eigen::VectorXd x0 = v.rest_state();
    x0(10) = theta;
    x0(13) = Omega * std::sin(theta);
    slosh::spatial::SimulationOptions o;
    o.cvode.rtol = 1e-11;
    o.cvode.atol = 1e-13;
    o.cvode.stop_time = 0.4 * 2.0 * kPi / Omega;  // less than half a turn: |phi| < 90 deg
    o.cvode.output = slosh::OutputGrid{o.cvode.stop_time / 40.0};
    const slosh::spatial::Run run = slosh::spatial::simulate(
        v, [](double, const auto&) { return Inputs<double>{}; }, x0, o);
    double worst_cone = 0.0, worst_rate = 0.0;
    for (std::size_t k = 1; k < run.trajectory.t.size(); ++k) {
      const Eigen::VectorXd& x = run.trajectory.x[k];
      const double cp = std::cos(x(10)), sp = std::sin(x(10)), cf = std::cos(x(11)),
                   sf = std::sin(x(11));
      const Eigen::Vector3d e(-cp * cf, sf, sp * cf);
      worst_cone = std::max(worst_cone, std::abs(std::acos(-e(0)) - theta));
      const double azimuth = std::atan2(e(1), e(2));  // from +z towards +y
      worst_rate = std::max(worst_rate, std::abs(azimuth / run.trajectory.t[k] - Omega) / Omega);
    }
    EXPECT_LT(worst_cone, 1e-7) << theta_deg << " deg";
    EXPECT_LT(worst_rate, 1e-7) << theta_deg << " deg";
  }
}

// --- Linearization of an axisymmetric vehicle -------------------------------------------------

// An axisymmetric vehicle whose tank (a cylinder, tanks::cylinder_model) carries light slosh:
// the linearization about steady thrust has, for every slosh mode, a degenerate pair of pairs
// (pitch and yaw) at the tank's modal frequency, for both element kinds.
TEST(SpatialLinearization, AxisymmetricVehicleHasDegeneratePairsAtTheTanksFrequencies) {
  const double accel = 3.0;
  // A very small tank (light slosh against the 1000 t vehicle) with two modes.
  const slosh::tanks::EquivalentModel model =
      slosh::tanks::cylinder_model(0.5, 0.6, accel, 1000.0, 2);
  for (ElementKind kind : {ElementKind::SphericalPendulum, ElementKind::SpringMass2D}) {
    RigidBody b;
    b.m = 1e6;
    b.inertia = Eigen::Vector3d(2e5, 5e6, 5e6).asDiagonal();
    b.centre = Eigen::Vector3d(-2.0, 0.0, 0.0);
    Tank t = slosh::spatial::tank_from_model(model, Eigen::Vector3d::Zero(), -0.3, kind);
    b.F = accel * (b.m + model.liquid_mass);
    b.engine = Eigen::Vector3d(-4.0, 0.0, 0.0);
    const Vehicle v(b, {t});
    const std::vector<double> omegas =
        oscillation_frequencies(dual_jacobian(v, v.rest_state(), Inputs<double>{}));
    ASSERT_EQ(omegas.size(), 4u) << slosh::spatial::to_string(kind);
    for (int m = 0; m < 2; ++m) {
      const double w = model.modes[static_cast<std::size_t>(m)].omega;
      EXPECT_NEAR(omegas[2 * m], omegas[2 * m + 1], 1e-9 * w) << "degenerate pitch/yaw pair";
      EXPECT_NEAR(omegas[2 * m], w, 2e-4 * w) << slosh::spatial::to_string(kind) << " mode " << m;
    }
  }
}

// --- Bad input --------------------------------------------------------------------------------

TEST(SpatialVehicle, BadInputIsRefusedByNameWithTheValueAndTheRule) {
  using slosh::test::expect_invalid;
  const auto with = [](auto edit) {
    RigidBody b;
    b.m = 100.0;
    b.inertia = Eigen::Vector3d(10.0, 20.0, 20.0).asDiagonal();
    b.F = 10.0;
    Tank t;
    SphericalPendulumParameters p;
    p.m = 1.0;
    p.a = 0.3;
    t.elements.push_back(Element::make_pendulum(p));
    edit(b, t);
    return Vehicle(b, {t});
  };
  expect_invalid([&] { with([](RigidBody& b, Tank&) { b.m = -1.0; }); }, {"body.m", "-1", "> 0"});
  expect_invalid([&] { with([](RigidBody& b, Tank&) { b.inertia(0, 1) = 1.0; }); },
                 {"body.inertia(0,1)", "symmetric"});
  expect_invalid([&] { with([](RigidBody& b, Tank&) { b.inertia(0, 0) = 50.0; }); },
                 {"body.inertia", "triangle"});
  expect_invalid([&] { with([](RigidBody&, Tank& t) { t.elements[0].pendulum.a = 0.0; }); },
                 {"tanks[0].elements[0].pendulum.a", "0"});
  expect_invalid([&] { with([](RigidBody&, Tank& t) { t.fixed.m0 = -2.0; }); },
                 {"tanks[0].fixed.m0", "-2"});
  expect_invalid(
      [&] {
        with([](RigidBody&, Tank& t) {
          SpringMass2DParameters s;
          s.m = 1.0;
          s.k_z = 1.0;
          s.k_y = -1.0;
          t.elements.push_back(Element::make_spring_mass(s));
        });
      },
      {"tanks[0].elements[1].spring.k_y", "-1"});
  const Vehicle v = with([](RigidBody&, Tank&) {});
  Eigen::VectorXd x = v.rest_state();
  x(11) = 1.6;  // phi beyond 85 deg
  expect_invalid([&] { v.check_state(x, "x0"); }, {"x0[11] (phi_1)", "85 deg"});
  x(11) = 0.0;
  x(6) = 0.0;  // zero quaternion
  expect_invalid([&] { v.check_state(x, "x0"); }, {"quaternion norm"});
  expect_invalid([&] { v.check_state(Eigen::VectorXd::Zero(3), "x0"); }, {"x0.size()", "14"});
  // A planar mode with a ring baffle's amplitude damping has no spatial form yet.
  slosh::PendulumMode pm{1.0, 0.0, 0.3, 0.0, 0.1, 0.5, 2.0};
  expect_invalid([&] { (void)slosh::spatial::from_planar(pm); }, {"epsilon_amplitude"});
}

// A swing that reaches the chart's limit ends the run with an IntegrationFailure naming the
// pendulum (the NumericalError nested), and the partial trajectory.
TEST(SpatialVehicle, SwingIntoTheChartLimitIsAClearIntegrationFailure) {
  const Vehicle v = heavy_hub_pendulum(0.01, 0.5);
  Eigen::VectorXd x0 = v.rest_state();
  x0(13) = 3.0;  // phi_dot: a swing far past 85 deg in the weak acceleration
  slosh::spatial::SimulationOptions o;
  o.cvode.stop_time = 5.0;
  try {
    (void)slosh::spatial::simulate(
        v, [](double, const auto&) { return Inputs<double>{}; }, x0, o);
    ADD_FAILURE() << "no failure";
  } catch (const slosh::IntegrationFailure& f) {
    EXPECT_NE(std::string(f.what()).find("spherical pendulum 1"), std::string::npos) << f.what();
    EXPECT_FALSE(f.partial().t.empty());
    EXPECT_LT(f.time(), 5.0);
  }
}

}  // namespace

namespace {

// --- Attitude and gimbal helpers ----------------------------------------------------------------

TEST(SpatialAttitude, EulerAnglesQuaternionsAndRotationVectorsAgree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d rpy(u(rng), u(rng), 2.0 * u(rng));
    const Eigen::Vector4d q = slosh::spatial::quaternion_from_euler(rpy(0), rpy(1), rpy(2));
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((slosh::spatial::euler_angles(q) - rpy).cwiseAbs().maxCoeff(), 1e-12);
    // R(q) = R_z R_y R_x, built independently with Eigen's AngleAxis.
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_LT((slosh::spatial::rotation<double>(q) - R).cwiseAbs().maxCoeff(), 1e-14);
    // The rotation vector is the axis times the angle of the same rotation.
    const Eigen::Vector3d rv = slosh::spatial::rotation_vector(q);
    const Eigen::AngleAxisd aa(R);
    EXPECT_LT((rv - aa.angle() * aa.axis()).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(slosh::spatial::rotation_vector(Eigen::Vector4d(1, 0, 0, 0)), Eigen::Vector3d::Zero());
}

// The gimbal clamp: inside both limits nothing changes; beyond the cone the deflection is the
// cone's and the thrust keeps its azimuth about the axis.
TEST(SpatialGimbal, ClampKeepsTheAzimuthOnTheCone) {
  namespace sp = slosh::spatial;
  const double lim = 5.0 * kPi / 180.0;
  const auto inside = sp::clamp_gimbal(0.02, -0.03, lim, lim);
  EXPECT_EQ(inside[0], 0.02);
  EXPECT_EQ(inside[1], -0.03);
  for (double az : {0.6, 0.8, 1.0, 2.3, -0.8, -2.4}) {
    const double dp = 0.1 * std::sin(az), dy = 0.1 * std::cos(az);  // each axis within 5 deg
    const auto c = sp::clamp_gimbal(dp, dy, lim, lim);
    EXPECT_NEAR(sp::gimbal_deflection(c[0], c[1]), lim, 1e-12);
    const Eigen::Vector3d d0 =
        sp::thrust_direction(std::clamp(dp, -lim, lim), std::clamp(dy, -lim, lim));
    const Eigen::Vector3d d1 = sp::thrust_direction(c[0], c[1]);
    EXPECT_NEAR(std::atan2(d1(2), d1(1)), std::atan2(d0(2), d0(1)), 1e-12) << "azimuth " << az;
  }
  const auto axis = sp::clamp_gimbal(0.2, 0.0, lim, 2.0 * lim);  // the axis limit acts alone
  EXPECT_EQ(axis[0], lim);
  EXPECT_EQ(axis[1], 0.0);
}

}  // namespace

namespace {

// The mass matrix is the kinetic energy's: T = nu^T M nu / 2 at random states (M assembled in
// mass_matrix(), T body by body in kinetic_energy(): two separate code paths).
TEST(SpatialVehicle, MassMatrixGivesTheKineticEnergy) {
  const Vehicle v = general_vehicle();
  std::mt19937 rng(8);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd x = random_state(v, rng);
    const Eigen::Index nq = v.coordinate_count();
    Eigen::VectorXd nu(6 + nq);
    nu << x.segment<6>(0), x.segment(10 + nq, nq);
    const double T = 0.5 * nu.dot(v.mass_matrix(x) * nu);
    EXPECT_NEAR(T, v.kinetic_energy(x), 1e-12 * v.kinetic_energy(x));
  }
}

// --- A vehicle from JSON -------------------------------------------------------------------------

TEST(SpatialJson, ExplicitAndShapedTanksBuildTheVehicle) {
  const char* text = R"({
    "body": {"m": 900, "inertia": [300, 520, 480], "centre": [-0.7, 0, 0], "F": 5000,
             "engine": [-1.9, 0, 0]},
    "tanks": [
      {"name": "fuel", "centre": [0, 0, 0],
       "fixed": {"m0": 150, "position": [0.1, 0, 0], "inertia": [0, 30, 30]},
       "elements": [{"kind": "spherical_pendulum", "m": 80, "I": 4, "a": 0.35, "epsilon": 6,
                     "hinge": [0.2, 0, 0]},
                    {"kind": "spring_mass_2d", "m": 12, "k_z": 400, "k_y": 520, "c_z": 3,
                     "c_y": 4.5, "I": 0.8, "rest": [-0.05, 0, 0]}]},
      {"name": "ox", "centre": [0.3, 0.45, -0.2],
       "shape": {"type": "cylinder", "radius": 0.3, "fill_height": 0.4, "x_bottom": -0.2,
                 "density": 1440, "modes": 2, "element": "spring_mass_2d",
                 "damping_ratio": 0.01}}]})";
  const Vehicle v = slosh::spatial::parse_vehicle_json(text, "t.json");
  ASSERT_EQ(v.element_count(), 4);
  EXPECT_EQ(v.tanks()[0].name, "fuel");
  EXPECT_EQ(v.element(0).pendulum.a, 0.35);
  EXPECT_EQ(v.element(1).spring.k_y, 520.0);
  // The shaped tank: the cylinder's closed form at a = F / (total mass), its modes as isotropic
  // spring-masses with c = 2 zeta m omega.
  const double liquid = 1440.0 * kPi * 0.3 * 0.3 * 0.4;
  const double a = 5000.0 / (900.0 + 150.0 + 80.0 + 12.0 + liquid);
  const auto model = slosh::tanks::cylinder_model(0.3, 0.4, a, 1440.0, 2);
  EXPECT_NEAR(v.mass(), 900.0 + 150.0 + 80.0 + 12.0 + liquid, 1e-9 * v.mass());
  const auto& s = v.element(2).spring;
  EXPECT_NEAR(s.k_z, model.modes[0].mass * model.modes[0].omega * model.modes[0].omega,
              1e-9 * s.k_z);
  EXPECT_NEAR(s.c_y, 2.0 * 0.01 * model.modes[0].mass * model.modes[0].omega, 1e-12);
  EXPECT_EQ(v.tank_of(3), 1);
}

TEST(SpatialJson, BadFilesAreRefusedNamingTheField) {
  using slosh::test::expect_invalid;
  const auto parse = [](const std::string& t) {
    (void)slosh::spatial::parse_vehicle_json(t, "f.json");
  };
  const std::string body = R"("body": {"m": 100, "inertia": [10, 20, 20], "F": 50})";
  expect_invalid([&] { parse("{"); }, {"f.json: invalid JSON"});
  expect_invalid([&] { parse(R"({"tanks": []})"); }, {"f.json: body: missing"});
  expect_invalid([&] { parse("{" + body + R"(, "tank": []})"); }, {"f.json: tank: unknown key"});
  expect_invalid([&] { parse(R"({"body": {"m": "heavy", "inertia": [1, 2, 2]}})"); },
                 {"body.m: expected a number, got string"});
  expect_invalid([&] { parse(R"({"body": {"m": 1, "inertia": [1, 2]}})"); }, {"body.inertia"});
  expect_invalid(
      [&] {
        parse("{" + body +
              R"(, "tanks": [{"elements": [{"kind": "spherical_pendulum", "m": 1, "a": -2}]}]})");
      },
      {"tanks[0].elements[0].a = -2", "> 0"});
  expect_invalid([&] { parse("{" + body + R"(, "tanks": [{"elements": [{"kind": "blob"}]}]})"); },
                 {"tanks[0].elements[0].kind", "blob"});
  expect_invalid([&] { parse("{" + body + R"(, "tanks": [{"name": 3}]})"); },
                 {"tanks[0].name: expected a string"});
  const std::string shape =
      R"("type": "cylinder", "radius": 0.3, "fill_height": 0.4, "x_bottom": -0.2, "density": 1000)";
  expect_invalid(
      [&] { parse("{" + body + R"(, "tanks": [{"shape": {)" + shape + R"(, "modes": 2.5}}]})"); },
      {"tanks[0].shape.modes: expected an integer"});
  expect_invalid(
      [&] {
        parse("{" + body + R"(, "tanks": [{"shape": {)" + shape + R"(, "modes": 4294967298}}]})");
      },
      {"tanks[0].shape.modes", "[1, 1000]"});
  expect_invalid(
      [&] {
        parse("{" + body + R"(, "tanks": [{"shape": {)" + shape +
              R"(, "modes": 1, "head_height": 1}}]})");
      },
      {"tanks[0].shape.head_height: unknown key"});
  expect_invalid(
      [&] {
        parse("{" + body + R"(, "tanks": [{"shape": {)" + shape +
              R"(, "modes": 1}, "elements": []}]})");
      },
      {"tanks[0].shape", "not both"});
  expect_invalid(
      [&] {
        parse(R"({"body": {"m": 100, "inertia": [10, 20, 20]}, "tanks": [{"shape": {)" + shape +
              R"(, "modes": 1}}]})");
      },
      {"body.F", "> 0"});
  expect_invalid(
      [&] {
        parse("{" + body + R"(, "tanks": [{"shape": {)" + shape +
              R"(, "modes": 1, "damping_ratio": -1}}]})");
      },
      {"tanks[0].shape.damping_ratio", ">= 0"});
  expect_invalid([&] { (void)slosh::spatial::read_vehicle_file("/nonexistent/v.json"); },
                 {"/nonexistent/v.json", "no such file"});
}

}  // namespace
