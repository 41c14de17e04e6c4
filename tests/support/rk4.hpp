// SPDX-License-Identifier: MIT
// Fixed-step classical Runge-Kutta, the tight reference integrator of the model tests.
#pragma once

#include <Eigen/Core>

namespace slosh::test {

/// Advances x by one RK4 step of size h for x_dot = f(x) (f: const VectorXd& -> VectorXd).
template <class F>
Eigen::VectorXd rk4_step(F&& f, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd k1 = f(x);
  const Eigen::VectorXd k2 = f(x + 0.5 * h * k1);
  const Eigen::VectorXd k3 = f(x + 0.5 * h * k2);
  const Eigen::VectorXd k4 = f(x + h * k3);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Integrates from x0 over `steps` steps of size h, calling observe(step, x) after each step.
template <class F, class Obs>
Eigen::VectorXd rk4_integrate(F&& f, Eigen::VectorXd x, double h, long steps, Obs&& observe) {
  for (long i = 1; i <= steps; ++i) {
    x = rk4_step(f, x, h);
    observe(i, x);
  }
  return x;
}

}  // namespace slosh::test
