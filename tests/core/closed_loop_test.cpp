// SPDX-License-Identifier: MIT
// ClosedLoop without SUNDIALS: integrated with the test RK4 under a state-feedback moment, it
// satisfies the energy and angular-impulse balances, converges at order 4 under step halving,
// and its AD Jacobian matches central differences of its right-hand side.
#include "slosh/core/closed_loop.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"
#include "support/finite_difference.hpp"
#include "support/rk4.hpp"

#if defined(SUNDIALS_VERSION_MAJOR) || defined(CV_BDF)
#error "slosh/core/closed_loop.hpp (and this test) must not include any SUNDIALS header"
#endif

namespace slosh {
namespace {

/// A rate-damping pitching moment M = -k theta_dot [N m] (k [N m s/rad]), no gimbal deflection.
/// State-dependent, so the closed loop's Jacobian carries the policy's derivative.
struct RateDamping {
  double k = 0.0;
  template <class D>
  Inputs<typename D::Scalar> operator()(double /*t*/, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    return {S(0.0), S(-k) * x(state_index::kThetaDot)};
  }
};

/// The two-mass AVUM vehicle (Table 3.1, damped modes) with the thrust off: no external force,
/// so the only external action is the policy's moment.
MassSpringVehicle<2> two_mass_without_thrust() {
  auto p = presets::avum_two_mass().parameters;
  p.body.F = 0.0;
  return make_vehicle<2>(p);
}

/// The pendulum vehicle of Table 4.1 (damped hinge) with the thrust off.
template <int N = 1>
PendulumVehicle<N> pendulum_without_thrust() {
  auto p = presets::pendulum_table_4_1().parameters;
  p.body.F = 0.0;
  return make_vehicle<N>(p);
}

/// A moderate state: a few m/s, a tenth of a radian, slosh displacements of `eta` (m or rad).
Eigen::VectorXd moderate_state(Eigen::Index modes, double eta) {
  Eigen::VectorXd x(4 + 2 * modes);
  x.head(4) << 3.0, -2.0, 0.1, 0.2;
  for (Eigen::Index n = 0; n < modes; ++n) {
    x(4 + n) = eta * (n % 2 == 0 ? 1.0 : -0.7);
    x(4 + modes + n) = -0.5 * eta;
  }
  return x;
}

/// The closed loop's right-hand side as the RK4 helper wants it (autonomous policy: t = 0).
template <class Loop>
auto rhs_of(const Loop& loop) {
  return [&loop](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    Eigen::VectorXd xd(x.size());
    loop.rhs(0.0, x, xd);
    return xd;
  };
}

/// A damping gain with a time constant of about `tau` [s] on the pitch rate: k = I_pitch / tau.
template <class V>
double damping_gain(const V& v, const Eigen::VectorXd& x, double tau) {
  return v.mass_matrix(x)(2, 2) / tau;
}

// Work-energy balance of the closed loop: with F = 0, dE/dt = M theta_dot - D(x) where D is the
// damper power, so E(T) - E(0) = -int_0^T (k theta_dot^2 + D) dt. The integral is carried as an
// extra RK4 state, so both sides have RK4's O(h^4) error. The angular momentum about the mass
// centre changes by the moment's impulse, int M dt = -k (theta(T) - theta(0)) exactly, and the
// inertial linear momentum stays constant (a pure couple, no force).
template <class V>
void expect_balances(const V& v, const Eigen::VectorXd& x0, const char* what) {
  const RateDamping policy{damping_gain(v, x0, 5.0)};
  const ClosedLoop<V, RateDamping> loop(v, policy);
  ASSERT_EQ(loop.size(), x0.size());
  const Eigen::Index n = x0.size();
  const auto f = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    Eigen::VectorXd yd(n + 1);
    const Eigen::VectorXd x = y.head(n);
    Eigen::VectorXd xd(n);
    loop.rhs(0.0, x, xd);
    yd.head(n) = xd;
    const double theta_dot = x(state_index::kThetaDot);
    yd(n) = policy.k * theta_dot * theta_dot + v.dissipation_power(x);  // power removed [W]
    return yd;
  };
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(n + 1);
  y0.head(n) = x0;
  const double h = 1e-3;
  const long steps = 10000;  // 10 s, two time constants of the damping moment
  const double E0 = v.energy(x0);
  const auto P0 = v.momentum(x0);
  double worst_energy = 0.0, worst_angular = 0.0, worst_linear = 0.0;
  const Eigen::VectorXd y_end =
      test::rk4_integrate(f, y0, h, steps, [&](long i, const Eigen::VectorXd& y) {
        if (i % 100 != 0) return;
        const Eigen::VectorXd x = y.head(n);
        worst_energy = std::max(worst_energy, std::abs(v.energy(x) - E0 + y(n)));  // [J]
        const auto P = v.momentum(x);
        const double impulse =
            -policy.k * (x(state_index::kTheta) - x0(state_index::kTheta));  // int M dt
        worst_angular =
            std::max(worst_angular, std::abs(P.angular_about_com - P0.angular_about_com - impulse) /
                                        std::max(std::abs(P0.angular_about_com), 1.0));
        worst_linear =
            std::max(worst_linear, (P.inertial - P0.inertial).norm() / P0.inertial.norm());
      });
  // The balances are meaningful: the policy and the dampers remove a good part of the energy
  // and the moment changes the angular momentum.
  const double removed = y_end(n);
  EXPECT_GT(removed, 1e-3 * E0) << what;
  EXPECT_GT(std::abs(y_end(state_index::kThetaDot)), 0.0) << what;
  EXPECT_LT(std::abs(y_end(state_index::kThetaDot)), 0.5 * std::abs(x0(state_index::kThetaDot)))
      << what << ": the rate damping acts";
  EXPECT_LT(worst_energy, 1e-9 * removed) << what;  // relative to the energy removed
  EXPECT_LT(worst_angular, 1e-10) << what;
  EXPECT_LT(worst_linear, 1e-10) << what;
}

TEST(ClosedLoop, EnergyAndImpulseBalancesTwoMass) {
  expect_balances(two_mass_without_thrust(), moderate_state(2, 0.2), "two-mass");
}

TEST(ClosedLoop, EnergyAndImpulseBalancesPendulum) {
  expect_balances(pendulum_without_thrust(), moderate_state(1, 0.3), "pendulum");
}

// RK4 on the closed loop (thrust on, fixed gimbal angle and moment: FixedInputs) converges at
// order 4: halving the step divides the change of the end state by about 2^4 = 16.
TEST(ClosedLoop, Rk4ConvergesAtOrderFourUnderStepHalving) {
  const auto preset = presets::avum_two_mass();
  const auto v = make_vehicle<2>(preset.parameters);
  const ClosedLoop<MassSpringVehicle<2>, FixedInputs> loop(v,
                                                           FixedInputs{0.1 * presets::kDeg, 20.0});
  const double T = 4.0;
  std::vector<Eigen::VectorXd> ends;
  for (const long steps : {100L, 200L, 400L, 800L}) {
    ends.push_back(test::rk4_integrate(rhs_of(loop), preset.x0, T / static_cast<double>(steps),
                                       steps, [](long, const Eigen::VectorXd&) {}));
  }
  // Scale each component by its size at the end so that v_x (3000 m/s) does not dominate.
  const Eigen::ArrayXd scale = ends.back().cwiseAbs().array() + 1e-3;
  const auto diff = [&](std::size_t a) {
    return ((ends[a] - ends[a + 1]).array() / scale).abs().maxCoeff();
  };
  for (std::size_t a = 0; a + 2 < ends.size(); ++a) {
    const double ratio = diff(a) / diff(a + 1);
    EXPECT_GT(ratio, 13.0) << "halving " << a;
    EXPECT_LT(ratio, 19.0) << "halving " << a;
  }
  EXPECT_LT(diff(ends.size() - 2), 1e-4);  // and the finest runs agree closely
}

// The AD Jacobian equals central differences of rhs(), including the policy's feedback term,
// for a fixed and a dynamic state size (the same loop; with dynamic-size derivatives the
// constant delta has an empty derivative vector next to the moment's), and the events are
// evaluated.
TEST(ClosedLoop, AutodiffJacobianMatchesFiniteDifferences) {
  const auto fixed = two_mass_without_thrust();
  auto params = presets::avum_two_mass().parameters;
  params.body.F = 0.0;
  const auto dynamic = make_vehicle(params);  // MassSpringVehicle<Eigen::Dynamic>
  const Eigen::VectorXd x = moderate_state(2, 0.2);
  const RateDamping policy{damping_gain(fixed, x, 5.0)};
  const std::vector<EventFunction> events = {
      [](double t, const Eigen::Ref<const Eigen::VectorXd>& s) { return s(2) - 0.05 * t; },
      [](double, const Eigen::Ref<const Eigen::VectorXd>& s) { return s(4) * s(5); }};
  const ClosedLoop<MassSpringVehicle<2>, RateDamping> a(fixed, policy, events);
  const ClosedLoop<MassSpringVehicle<>, RateDamping> b(dynamic, policy);
  static_assert(ClosedLoop<MassSpringVehicle<2>, RateDamping>::kFixedSize == 8);
  static_assert(ClosedLoop<MassSpringVehicle<>, RateDamping>::kFixedSize == Eigen::Dynamic);

  Eigen::MatrixXd Ja(8, 8), Jb(8, 8);
  a.jacobian(0.0, x, Ja);
  b.jacobian(0.0, x, Jb);
  const Eigen::MatrixXd fd = test::central_difference(rhs_of(a), x, 1e-6, 1e-2);
  EXPECT_LT((Ja - fd).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + fd.cwiseAbs().maxCoeff()));
  EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + Ja.cwiseAbs().maxCoeff()));
  // The feedback is in the Jacobian: theta_dot_dot depends on theta_dot through M = -k theta_dot.
  const ClosedLoop<MassSpringVehicle<2>, RateDamping> open(fixed, RateDamping{0.0});
  Eigen::MatrixXd J0(8, 8);
  open.jacobian(0.0, x, J0);
  EXPECT_GT(std::abs(Ja(3, 3) - J0(3, 3)), 1e-3 * std::abs(Ja(3, 3)) + 1e-12);

  EXPECT_EQ(a.num_roots(), 2);
  EXPECT_EQ(b.num_roots(), 0);
  Eigen::VectorXd g(2);
  a.roots(2.0, x, g);
  EXPECT_DOUBLE_EQ(g(0), x(2) - 0.1);
  EXPECT_DOUBLE_EQ(g(1), x(4) * x(5));
  EXPECT_EQ(&a.plant(), &fixed);
  // The former name of plant() (deprecated) still names the same plant.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
  EXPECT_EQ(&a.vehicle(), &a.plant());
#pragma GCC diagnostic pop
  EXPECT_EQ(a.policy().k, policy.k);
}

}  // namespace
}  // namespace slosh
