// SPDX-License-Identifier: MIT
// The compiled core (core_commanded.cpp) of the thesis two-mass closed loop on the
// commanded-acceleration plant: its right-hand side and automatic-differentiation Jacobian as
// plain functions, for an external integrator driven from Python (the scipy LSODA benchmark,
// benchmarks/python/bench_lsoda.py). Private; apart from core.hpp so that adding it did not
// rebuild every binding unit.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "core.hpp"

namespace slosh::python {

/// The closed loop that simulate_commanded_acceleration() integrates for the thesis two-mass
/// case: CommandedAccelerationPlant of the fixed-N vehicle MassSpringVehicle<2> under
/// CommandedAccelerationPolicy<MassSpringLyapunov>, the loop that CVODE calls in the C++ burn
/// benchmark (benchmarks/support/case_mass_spring.cpp) and in
/// slosh.simulate_commanded_acceleration() (reference.cpp).
class CommandedTwoMassLoop {
 public:
  static constexpr Eigen::Index kStates = 8;

  /// vehicle: two mass-spring modes (else std::invalid_argument); vehicle and law are copied.
  CommandedTwoMassLoop(const MassSpringV& vehicle, const MassSpringLyapunov& law);
  ~CommandedTwoMassLoop();
  CommandedTwoMassLoop(const CommandedTwoMassLoop&) = delete;
  CommandedTwoMassLoop& operator=(const CommandedTwoMassLoop&) = delete;

  /// xdot = f(t, x); x and xdot have kStates entries.
  void rhs(double t, const double* x, double* xdot) const;
  /// J = d f / d x at (t, x) by forward AD (ClosedLoop::jacobian), kStates x kStates, written
  /// whole in row-major order (NumPy's C order: J[r * kStates + c] = d f_r / d x_c).
  void jacobian(double t, const double* x, double* J_row_major) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slosh::python
