// SPDX-License-Identifier: MIT
// Test tanks shared by the excitation suites (thesis chapter 2 models).
#pragma once

#include <complex>

#include "slosh/excitation/tank.hpp"

namespace slosh::excitation::test {

/// The AVUM-derived mass-spring tank (Table 3.1) with a damped disc added, so that every term
/// of (2.1)-(2.8) is exercised.
inline MassSpringTankParameters mass_spring_with_disc(double damping_scale = 1.0) {
  MassSpringTankParameters p = avum_mass_spring_tank(damping_scale);
  p.disc = {5.0, 20.0 * damping_scale};
  return p;
}

/// Three pendulums of different lengths with a tank height h and a fixed mass, all different
/// from the AVUM set, so that h, L0 and L_n enter separately.
inline PendulumTankParameters three_pendulums(double damping_scale = 1.0) {
  PendulumTankParameters p;
  p.m0 = 60.0;
  p.I0 = 8.0;
  p.L0 = 0.25;
  p.h = 1.2;
  p.g = 9.81;
  p.pendulums = {{80.0, 0.9, -0.3, 6.0 * damping_scale},
                 {20.0, 0.35, 0.05, 0.4 * damping_scale},
                 {6.0, 0.15, 0.2, 0.03 * damping_scale}};
  return p;
}

/// |a - b| / |b|, or |a - b| when |b| is below `floor`.
inline double rel_err(std::complex<double> a, std::complex<double> b, double floor = 1e-12) {
  const double d = std::abs(a - b), s = std::abs(b);
  return s > floor ? d / s : d;
}

}  // namespace slosh::excitation::test
