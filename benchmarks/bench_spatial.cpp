// SPDX-License-Identifier: MIT
// The spatial vehicle's throughput next to the planar one, in the same run (docs/benchmarks.md
// section 6): right-hand-side evaluations per second of a vehicle with 2 tanks and 4 elements
// and of the planar two-mass vehicle, and 660 s burns of the two-mass AVUM vehicle flown in 3-D
// (pitch, yaw and roll errors, per-axis PD) against the planar two-mass burn under the same
// pitch law, at the same tolerance.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <slosh/control/pd_attitude.hpp>
#include <slosh/cvode.hpp>
#include <slosh/integrators/simulate.hpp>
#include <slosh/models/presets.hpp>
#include <slosh/spatial.hpp>
#include <slosh/spatial/vehicle_json.hpp>

#include "instances/spatial_loops.hpp"  // the spatial closed loop, compiled once

namespace {

namespace sp = slosh::spatial;
constexpr double kDeg = std::numbers::pi / 180.0;

// Two tanks, four elements: a fuel tank on the axis with two spherical pendulums, an oxidizer
// tank off the axis with a spherical pendulum and a 2-D spring-mass.
sp::Vehicle two_tanks_four_elements() {
  sp::RigidBody b = sp::from_planar(slosh::presets::avum_two_mass().parameters.body, 150.0);
  sp::Tank fuel;
  fuel.fixed.m0 = 205.0;
  fuel.fixed.position = Eigen::Vector3d(0.135, 0.0, 0.0);
  fuel.fixed.inertia = Eigen::Vector3d(0.0, 44.1, 44.1).asDiagonal();
  fuel.elements.push_back(sp::Element::make_pendulum({195.0, 10.0, 0.25, 0.1, {0.1, 0.0, 0.0}}));
  fuel.elements.push_back(sp::Element::make_pendulum({6.5, 1.0, 0.08, 0.01, {0.1, 0.0, 0.0}}));
  sp::Tank ox;
  ox.centre = Eigen::Vector3d(0.1, 0.45, 0.0);
  ox.fixed.m0 = 150.0;
  ox.elements.push_back(sp::Element::make_pendulum({60.0, 0.0, 0.2, 0.05, {0.1, 0.0, 0.0}}));
  sp::SpringMass2DParameters s;
  s.m = 20.0;
  s.k_z = s.k_y = 150.0;
  s.c_z = s.c_y = 1.0;
  ox.elements.push_back(sp::Element::make_spring_mass(s));
  return sp::Vehicle(b, {fuel, ox});
}

void spatial_rhs(benchmark::State& st) {
  const sp::Vehicle v = two_tanks_four_elements();
  Eigen::VectorXd x = v.rest_state(sp::axis_angle_quaternion({0.0, 1.0, 0.5}, 0.05));
  x.segment<3>(0) << 3000.0, 20.0, 150.0;
  x.segment<3>(3) << 0.05, 0.01, -0.01;
  for (Eigen::Index i = 10; i < x.size(); ++i) x(i) = 0.01 * static_cast<double>(i % 5);
  Eigen::VectorXd xd(v.state_size());
  const sp::Inputs<double> u{0.01, -0.01, Eigen::Vector3d(1.0, 2.0, 3.0)};
  for (auto _ : st) {
    benchmark::DoNotOptimize(x.data());
    v.derivative(x, u, xd);
    benchmark::DoNotOptimize(xd.data());
  }
  st.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(spatial_rhs)->Name("rhs/spatial/2_tanks_4_elements");

void planar_rhs_two_mass(benchmark::State& st) {
  const auto p = slosh::presets::avum_two_mass();
  const auto v = slosh::make_vehicle<2>(p.parameters);
  const Eigen::VectorXd x = p.x0;
  Eigen::VectorXd xd(x.size());
  const slosh::Inputs<double> u{0.01, 2.0};
  for (auto _ : st) {
    benchmark::DoNotOptimize(x.data());
    v.derivative(x, u, xd);
    benchmark::DoNotOptimize(xd.data());
  }
  st.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(planar_rhs_two_mass)->Name("rhs/planar/two_mass");

void spatial_rhs_two_mass(benchmark::State& st) {
  const auto p = slosh::presets::avum_two_mass();
  const sp::Vehicle v = sp::from_planar(p.parameters, 150.0);
  const Eigen::VectorXd x = sp::spatial_state(p.x0);
  Eigen::VectorXd xd(x.size());
  const sp::Inputs<double> u = sp::spatial_inputs({0.01, 2.0});
  for (auto _ : st) {
    benchmark::DoNotOptimize(x.data());
    v.derivative(x, u, xd);
    benchmark::DoNotOptimize(xd.data());
  }
  st.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(spatial_rhs_two_mass)->Name("rhs/spatial/two_mass");

// Per-axis PD on the spatial vehicle: pitch gimbal from pitch, yaw gimbal from yaw (opposite
// sign: a positive delta_y yaws the nose towards -y), roll RCS from the roll rate.
struct PerAxisPd {
  double kp, kd, k_roll, delta_max;
  sp::Inputs<double> operator()(double, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d e = sp::euler_angles(Eigen::Vector4d(x.segment<4>(6)));
    sp::Inputs<double> u;
    u.delta_p = std::clamp(-(kp * e(1) + kd * x(4)), -delta_max, delta_max);
    u.delta_y = std::clamp(kp * e(2) + kd * x(5), -delta_max, delta_max);
    u.M = Eigen::Vector3d(-k_roll * x(3), 0.0, 0.0);
    return u;
  }
};

// The example's per-axis law (examples/spatial_avum.cpp): PD on the body-axis attitude error,
// clamped per axis and in a 5 deg cone, roll-rate damping.
struct AxisErrorPd {
  double kp, kd, k_roll, limit;
  sp::Inputs<double> operator()(double, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    const Eigen::Vector3d e = sp::rotation_vector(x.segment<4>(6));
    const auto d = sp::clamp_gimbal(-(kp * e(1) + kd * x(4)), kp * e(2) + kd * x(5), limit, limit);
    sp::Inputs<double> u;
    u.delta_p = d[0];
    u.delta_y = d[1];
    u.M = Eigen::Vector3d(-k_roll * x(3), 0.0, 0.0);
    return u;
  }
};

struct BurnTotals {
  double seconds = 0.0, steps = 0.0, rhs = 0.0, sims = 0.0;
  void add(double s, const slosh::IntegratorStats& stats) {
    seconds += s;
    steps += static_cast<double>(stats.steps);
    rhs += static_cast<double>(stats.total_rhs_evals);
    sims += 1.0;
  }
};

// Times `planar()` and `spatial()` (each returning the run's IntegratorStats) alternately in every
// iteration and reports both and their ratio (per simulated second: both fly the same time).
template <class Planar, class Spatial>
void compare_burns(benchmark::State& st, Planar&& planar, Spatial&& spatial) {
  BurnTotals pl, sl;
  for (auto _ : st) {
    auto t0 = std::chrono::steady_clock::now();
    const slosh::IntegratorStats a = planar();
    auto t1 = std::chrono::steady_clock::now();
    const slosh::IntegratorStats b = spatial();
    auto t2 = std::chrono::steady_clock::now();
    pl.add(std::chrono::duration<double>(t1 - t0).count(), a);
    sl.add(std::chrono::duration<double>(t2 - t1).count(), b);
  }
  st.counters["planar_ms"] = 1e3 * pl.seconds / pl.sims;
  st.counters["spatial_ms"] = 1e3 * sl.seconds / sl.sims;
  st.counters["ratio"] = sl.seconds / pl.seconds;
  st.counters["planar_steps"] = pl.steps / pl.sims;
  st.counters["spatial_steps"] = sl.steps / sl.sims;
  st.counters["planar_rhs"] = pl.rhs / pl.sims;
  st.counters["spatial_rhs"] = sl.rhs / sl.sims;
}

void burns(benchmark::State& st) {
  const double rtol = 1e-8;
  const auto p = slosh::presets::avum_two_mass();
  const auto planar = slosh::make_vehicle<2>(p.parameters);
  const slosh::PdAttitude pd = slosh::PdAttitude::tuned(planar, p.x0, 0.3, 0.7, 5.0 * kDeg);
  slosh::SimulationOptions po;
  po.cvode.stop_time = p.burn_time;
  po.cvode.rtol = rtol;
  po.cvode.output = slosh::OutputGrid{1.0};
  const sp::Vehicle spatial = sp::from_planar(p.parameters, 150.0);
  Eigen::VectorXd x0 = sp::spatial_state(p.x0);
  // Pitch 5 deg (the thesis's), yaw -3 deg, roll rate 0.05 rad/s, v_y 20 m/s, phi_1 = 0.1 m.
  const Eigen::Vector4d q =
      (Eigen::Quaterniond(Eigen::AngleAxisd(-3.0 * kDeg, Eigen::Vector3d::UnitZ())) *
       Eigen::Quaterniond(Eigen::AngleAxisd(5.0 * kDeg, Eigen::Vector3d::UnitY())))
          .coeffs();  // (x, y, z, w)
  x0.segment<4>(6) << q(3), q(0), q(1), q(2);
  x0(1) = 20.0;
  x0(3) = 0.05;
  x0(11) = 0.1;
  const PerAxisPd law{pd.kp(), pd.kd(), 200.0, 5.0 * kDeg};
  sp::SimulationOptions so;
  so.cvode = po.cvode;
  compare_burns(
      st, [&] { return slosh::simulate(planar, pd, p.x0, po).stats; },
      [&] { return sp::simulate(spatial, law, x0, so).trajectory.stats; });
}
BENCHMARK(burns)->Name("burn/two_mass/spatial_vs_planar")->Unit(benchmark::kMillisecond);

// The 3-D AVUM-like vehicle of examples/spatial/avum_3d.json (a spherical fuel tank with two
// spherical pendulums by finite elements, an off-axis oxidizer tank with a spring-mass), its
// 660 s closed-loop burn from the example's initial state, next to the planar two-mass burn.
void avum_3d_burn(benchmark::State& st) {
  // Arg 0: the file as it is (slosh damping ratio 0.05, Table 3.1's, as the example); arg 1:
  // its damping ratios lowered to 0.005 (a lightly damped tank, near the smooth wall's 0.004),
  // whose modes ring through the burn.
  std::ifstream in(SLOSH_SOURCE_DIR "/examples/spatial/avum_3d.json");
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  if (st.range(0) == 1) {
    int replaced = 0;
    for (std::size_t at = json.find("\"damping_ratio\": 0.05"); at != std::string::npos;
         at = json.find("\"damping_ratio\": 0.05", at + 1), ++replaced)
      json.replace(at, 21, "\"damping_ratio\": 0.005");
    if (replaced != 2) {
      st.SkipWithError("avum_3d.json no longer holds two \"damping_ratio\": 0.05 entries");
      return;
    }
  }
  const sp::Vehicle v = sp::parse_vehicle_json(json, "avum_3d.json");
  Eigen::VectorXd x0 = v.rest_state(sp::quaternion_from_euler(0.0, 3.0 * kDeg, -2.0 * kDeg));
  x0.segment<3>(0) << 3000.0, 20.0, 150.0;
  x0(3) = 0.05;
  x0(10) = 5.0 * kDeg;
  const auto p = slosh::presets::avum_two_mass();
  const auto planar = slosh::make_vehicle<2>(p.parameters);
  const slosh::PdAttitude pd = slosh::PdAttitude::tuned(planar, p.x0, 0.3, 0.7, 5.0 * kDeg);
  slosh::SimulationOptions po;
  po.cvode.stop_time = p.burn_time;
  po.cvode.rtol = 1e-8;
  po.cvode.output = slosh::OutputGrid{1.0};
  sp::SimulationOptions so;
  so.cvode = po.cvode;
  // Gains for the spatial vehicle's own pitch authority (as the example tunes them).
  Eigen::VectorXd fp(v.state_size()), fm(v.state_size());
  v.derivative(v.rest_state(), sp::Inputs<double>{1e-6, 0.0, Eigen::Vector3d::Zero()}, fp);
  v.derivative(v.rest_state(), sp::Inputs<double>{-1e-6, 0.0, Eigen::Vector3d::Zero()}, fm);
  const double b = (fp(4) - fm(4)) / 2e-6, omega = 0.3, zeta = 0.7;
  const AxisErrorPd law{omega * omega / b, 2.0 * zeta * omega / b, 20.0, 5.0 * kDeg};
  compare_burns(
      st, [&] { return slosh::simulate(planar, pd, p.x0, po).stats; },
      [&] { return sp::simulate(v, law, x0, so).trajectory.stats; });
}
BENCHMARK(avum_3d_burn)
    ->Name("burn/avum_3d_json/spatial_vs_planar_two_mass")
    ->ArgName("zeta_0.005")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
