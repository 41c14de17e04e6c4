// SPDX-License-Identifier: MIT
// Fixed-step classical Runge-Kutta, the tight reference integrator of the model tests: the
// autonomous form x_dot = f(x) of the library's slosh::rk4_step (slosh/ode/rk4.hpp), with the
// same arithmetic in the same order.
#pragma once

#include <Eigen/Core>

#include "slosh/ode/rk4.hpp"

namespace slosh::test {

/// The library step driven by an autonomous f: const VectorXd& -> VectorXd.
template <class F>
auto autonomous_rhs(F& f) {
  return [&f](double /*t*/, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) { ydot = f(y); };
}

/// Advances x by one RK4 step of size h for x_dot = f(x) (f: const VectorXd& -> VectorXd).
template <class F>
Eigen::VectorXd rk4_step(F&& f, const Eigen::VectorXd& x, double h) {
  Eigen::VectorXd y = x;
  Rk4Workspace<> work(x.size());
  slosh::rk4_step(autonomous_rhs(f), 0.0, y, h, work);
  return y;
}

/// Integrates from x0 over `steps` steps of size h, calling observe(step, x) after each step.
template <class F, class Obs>
Eigen::VectorXd rk4_integrate(F&& f, Eigen::VectorXd x, double h, long steps, Obs&& observe) {
  Rk4Workspace<> work(x.size());
  const auto rhs = autonomous_rhs(f);
  for (long i = 1; i <= steps; ++i) {
    slosh::rk4_step(rhs, 0.0, x, h, work);
    observe(i, x);
  }
  return x;
}

}  // namespace slosh::test
