// SPDX-License-Identifier: MIT
// The closed-loop right-hand side and its AD Jacobian allocate nothing for fixed N.
#include <stdexcept>
#define EIGEN_RUNTIME_NO_MALLOC
// Release builds define NDEBUG, which would silence Eigen's malloc guard: make it throw.
#define eigen_assert(x) \
  if (!(x)) throw std::logic_error("Eigen assertion failed: " #x)

#include <gtest/gtest.h>

#include "slosh/cvode.hpp"
#include "support/vehicles.hpp"

namespace slosh {
namespace {

TEST(NoMalloc, GuardIsLive) {
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(
      {
        Eigen::VectorXd v(1000);
        (void)v;
      },
      std::logic_error);
  Eigen::internal::set_is_malloc_allowed(true);
}

template <class V>
void expect_no_allocation(const V& v, const Eigen::VectorXd& x0) {
  ClosedLoop<V, FixedInputs> loop(v, FixedInputs{0.01, 3.0});
  Eigen::VectorXd xd(v.state_size());
  Eigen::MatrixXd J(v.state_size(), v.state_size());
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_NO_THROW(loop.rhs(0.0, x0, xd));
  EXPECT_NO_THROW(loop.jacobian(0.0, x0, J));
  Eigen::internal::set_is_malloc_allowed(true);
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
