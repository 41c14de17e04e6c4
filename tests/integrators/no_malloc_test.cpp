// SPDX-License-Identifier: MIT
// The closed-loop right-hand side and its AD Jacobian allocate nothing for fixed N.
#include "support/no_alloc.hpp"  // first: arms Eigen's allocation check before any Eigen header

#include <stdexcept>

#include <gtest/gtest.h>

#include "slosh/cvode.hpp"

namespace slosh {
namespace {

TEST(NoMalloc, GuardIsLive) {
  {
    const test::NoEigenAlloc guard;
    EXPECT_THROW(
        {
          Eigen::VectorXd v(1000);
          (void)v;
        },
        std::logic_error);
  }
  EXPECT_NO_THROW({
    Eigen::VectorXd v(1000);  // allowed again once the guard is gone
    (void)v;
  });
}

template <class V>
void expect_no_allocation(const V& v, const Eigen::VectorXd& x0) {
  ClosedLoop<V, FixedInputs> loop(v, FixedInputs{0.01, 3.0});
  Eigen::VectorXd xd(v.state_size());
  Eigen::MatrixXd J(v.state_size(), v.state_size());
  {
    const test::NoEigenAlloc guard;
    EXPECT_NO_THROW(loop.rhs(0.0, x0, xd));
    EXPECT_NO_THROW(loop.jacobian(0.0, x0, J));
  }
  EXPECT_TRUE(xd.allFinite());
  EXPECT_TRUE(J.allFinite());
}

TEST(NoMalloc, MassSpringFixedN) {
  const auto p = presets::avum_four_mass();
  expect_no_allocation(make_vehicle<4>(p.parameters), p.x0);
}

TEST(NoMalloc, PendulumFixedN) {
  const auto p = presets::pendulum_table_4_1();
  expect_no_allocation(make_vehicle<1>(p.parameters), p.x0);
}

}  // namespace
}  // namespace slosh
