// SPDX-License-Identifier: MIT
// Vega AVUM presets of the thesis: Tables 3.1, 3.2 and 4.1 with their initial conditions.
#pragma once

#include <numbers>
#include <string_view>

#include <Eigen/Core>

#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"

namespace slosh::presets {

inline constexpr double kDeg = std::numbers::pi / 180.0;  ///< one degree [rad]

/// A parameter set with the initial state and burn time the thesis uses with it.
template <class Parameters>
struct Preset {
  Parameters parameters;
  Eigen::VectorXd x0;        ///< initial state, layout of StateVector
  double burn_time = 660.0;  ///< fuel burn time t_b [s] (section 3.2, ref. [21] of the thesis)
  std::string_view source;   ///< where the numbers come from
};

/// Two inner masses, thesis Table 3.1; initial conditions of section 3.2:
/// v_x0 = 3000 m/s, v_z0 = 150 m/s, theta_0 = 5 deg, theta_dot_0 = 0, s_1 = 0.15 m,
/// s_2 = -0.15 m, rates 0. Note m0 L0 + m1 L1 + m2 L2 = -0.37 kg m, not 0 (errata E1).
inline Preset<MassSpringParameters> avum_two_mass() {
  Preset<MassSpringParameters> p;
  p.parameters.body = {975.0, 400.0, 2450.0, -0.6, 1.2};
  p.parameters.fixed = {205.0, 44.1, 0.135};
  p.parameters.modes = {{195.0, 1174.0, 48.0, -0.145, 10.0}, {6.5, 120.0, 2.75, 0.035, 1.0}};
  p.x0.resize(8);
  p.x0 << 3000.0, 150.0, 5.0 * kDeg, 0.0, 0.15, -0.15, 0.0, 0.0;
  p.source = "thesis Table 3.1 and section 3.2 initial conditions";
  return p;
}

/// Four inner masses, thesis Table 3.2; initial conditions of section 3.2 with
/// s_3 = 0.075 m, s_4 = -0.075 m.
inline Preset<MassSpringParameters> avum_four_mass() {
  Preset<MassSpringParameters> p;
  p.parameters.body = {975.0, 400.0, 2450.0, -0.6, 1.2};
  p.parameters.fixed = {205.0, 44.1, 0.135};
  p.parameters.modes = {{194.0, 1174.0, 48.0, -0.145, 10.0},
                        {6.0, 120.0, 2.75, 0.035, 1.0},
                        {1.0, 12.0, 2.0, -0.023, 0.5},
                        {0.5, 6.0, 1.5, 0.017, 0.1}};
  p.x0.resize(12);
  p.x0 << 3000.0, 150.0, 5.0 * kDeg, 0.0, 0.15, -0.15, 0.075, -0.075, 0.0, 0.0, 0.0, 0.0;
  p.source = "thesis Table 3.2 and section 3.2 initial conditions";
  return p;
}

/// One pendulum hinged at the tank centre, no fixed mass, thesis Table 4.1; initial conditions
/// of section 4.2: v_x0 = 10000 m/s, v_z0 = 350 m/s, theta_0 = 2 deg, theta_dot_0 = 0.57 deg/s,
/// psi_0 = 15 deg, psi_dot_0 = 0.
inline Preset<PendulumParameters> pendulum_table_4_1() {
  Preset<PendulumParameters> p;
  p.parameters.body = {600.0, 720.0, 2300.0, 0.3, 0.2};
  p.parameters.fixed = {0.0, 0.0, 0.0};
  p.parameters.pendulums = {{100.0, 90.0, 0.2, 0.0, 0.19}};
  p.x0.resize(6);
  p.x0 << 10000.0, 350.0, 2.0 * kDeg, 0.57 * kDeg, 15.0 * kDeg, 0.0;
  p.source = "thesis Table 4.1 and section 4.2 initial conditions";
  return p;
}

}  // namespace slosh::presets
