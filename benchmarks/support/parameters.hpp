// SPDX-License-Identifier: MIT
// N-mode parameter sets for the benchmarks, built from the thesis Table 3.2 modes.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"

namespace slosh::bench {

/// N mass-spring modes from the four of Table 3.2 (avum_four_mass()):
/// - N = 1, 2: the first N modes of Table 3.2 unchanged.
/// - N = 4 b (b blocks): block j (0-based) is a copy of the four Table 3.2 modes with m, k and
///   c divided by b (the total slosh mass stays 201.5 kg and each copy keeps its Table 3.2
///   frequency sqrt(k/m) and damping ratio), then perturbed so that no two modes coincide:
///   k multiplied by (1 + 0.03 j) and L shifted by +0.005 j m.
/// Body and fixed mass are those of Table 3.2.
inline MassSpringParameters mass_spring_parameters(int n_modes) {
  const auto table = presets::avum_four_mass().parameters;
  MassSpringParameters p;
  p.body = table.body;
  p.fixed = table.fixed;
  if (n_modes <= 2) {
    p.modes.assign(table.modes.begin(), table.modes.begin() + n_modes);
    return p;
  }
  const int blocks = n_modes / 4;
  for (int n = 0; n < n_modes; ++n) {
    const int j = n / 4;
    MassSpringMode m = table.modes[static_cast<std::size_t>(n % 4)];
    m.m /= blocks;
    m.k = m.k / blocks * (1.0 + 0.03 * j);
    m.c /= blocks;
    m.L += 0.005 * j;
    m.I /= blocks;
    p.modes.push_back(m);
  }
  return p;
}

/// N pendulums equivalent to the N mass-spring modes above (docs/theory.md section 7, item 3,
/// at the nominal axial acceleration a_x = F / (m + m_f) of the mass-spring vehicle):
/// a_n = m_n a_x / k_n, hinge b_n = L_n + a_n, epsilon_n = c_n a_n^2, same m_n and I_n.
/// Body and fixed mass as in Table 3.2.
inline PendulumParameters pendulum_parameters(int n_modes) {
  const MassSpringParameters ms = mass_spring_parameters(n_modes);
  double mf = ms.fixed.m0;
  for (const auto& m : ms.modes) mf += m.m;
  const double ax = ms.body.F / (ms.body.m + mf);
  PendulumParameters p;
  p.body = ms.body;
  p.fixed = ms.fixed;
  for (const auto& m : ms.modes) {
    const double a = m.m * ax / m.k;
    p.pendulums.push_back(PendulumMode{m.m, m.I, a, m.L + a, m.c * a * a});
  }
  return p;
}

/// A representative in-flight state for N slosh coordinates: v_x = 3000 m/s, v_z = 150 m/s,
/// theta = 5 deg, theta_dot = 0.01 rad/s, eta_n = +-0.1 (m or rad, alternating), eta_dot_n = 0.05.
inline Eigen::VectorXd representative_state(int n_modes) {
  Eigen::VectorXd x(4 + 2 * n_modes);
  x.head<4>() << 3000.0, 150.0, 5.0 * presets::kDeg, 0.01;
  for (int n = 0; n < n_modes; ++n) {
    x(4 + n) = (n % 2 == 0 ? 0.1 : -0.1);
    x(4 + n_modes + n) = 0.05;
  }
  return x;
}

}  // namespace slosh::bench
