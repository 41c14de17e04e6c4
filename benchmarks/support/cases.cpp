// SPDX-License-Identifier: MIT
#include "support/cases.hpp"

#include <random>
#include <stdexcept>

#include "slosh/models/presets.hpp"
#include "support/cases_impl.hpp"

namespace slosh::bench {

const char* case_name(Case c) {
  switch (c) {
    case Case::kTwoMass:
      return "two_mass";
    case Case::kFourMass:
      return "four_mass";
    case Case::kPendulumLqr:
      return "pendulum_lqr";
    case Case::kPendulumLqrDoubleOnly:
      return "pendulum_lqr_double_only";
  }
  return "?";
}

Eigen::VectorXd initial_state(Case c) {
  switch (c) {
    case Case::kTwoMass:
      return presets::avum_two_mass().x0;
    case Case::kFourMass:
      return presets::avum_four_mass().x0;
    case Case::kPendulumLqr:
    case Case::kPendulumLqrDoubleOnly:
      return presets::pendulum_table_4_1().x0;
  }
  throw std::invalid_argument("unknown case");
}

CvodeOptions burn_options() {
  CvodeOptions o;
  o.stop_time = presets::avum_two_mass().burn_time;  // 660 s, the same for every case
  o.output = OutputGrid{.dt = 0.0, .count = 10};
  return o;
}

std::vector<Eigen::VectorXd> dispersed_states(Case c, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> eta(-0.3, 0.3), rate(-0.1, 0.1);
  const Eigen::VectorXd x0 = initial_state(c);
  const Eigen::Index n = (x0.size() - 4) / 2;
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd x = x0;
    for (Eigen::Index i = 0; i < n; ++i) {
      x(4 + i) = eta(rng);
      x(4 + n + i) = rate(rng);
    }
    out.push_back(x);
  }
  return out;
}

LibraryRun run_library(Case c, const CvodeOptions& options, const Eigen::VectorXd& x0,
                       bool energy_balance) {
  switch (c) {
    case Case::kTwoMass:
      return detail::run_two_mass(options, x0, energy_balance);
    case Case::kFourMass:
      return detail::run_four_mass(options, x0, energy_balance);
    case Case::kPendulumLqr:
      return detail::run_pendulum_lqr(options, x0, energy_balance);
    case Case::kPendulumLqrDoubleOnly:
      return detail::run_pendulum_lqr_double_only(options, x0, energy_balance);
  }
  throw std::invalid_argument("unknown case");
}

}  // namespace slosh::bench
