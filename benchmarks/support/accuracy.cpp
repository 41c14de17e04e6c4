// SPDX-License-Identifier: MIT
#include "support/accuracy.hpp"

namespace slosh::bench {
namespace {

Eigen::VectorXd compute_reference(Case c) { return reference_state(c, initial_state(c)); }

}  // namespace

Eigen::VectorXd reference_state(Case c, const Eigen::VectorXd& x0) {
  CvodeOptions o = burn_options();
  o.rtol = kReferenceRtol;
  o.atol = kReferenceAtol;
  o.max_steps = 10'000'000;
  return run_library(c, o, x0).x;
}

const Eigen::VectorXd& reference_state(Case c) {
  switch (c) {
    case Case::kTwoMass: {
      static const Eigen::VectorXd two = compute_reference(Case::kTwoMass);
      return two;
    }
    case Case::kFourMass: {
      static const Eigen::VectorXd four = compute_reference(Case::kFourMass);
      return four;
    }
    case Case::kPendulumLqr:
    case Case::kPendulumLqrDoubleOnly:  // the same problem
      break;
  }
  static const Eigen::VectorXd pendulum = compute_reference(Case::kPendulumLqr);
  return pendulum;
}

}  // namespace slosh::bench
