// Prelude `my_policy` (tests/docs/extract_snippets.cmake): a policy of one's own for the
// fragments that name one, as the type `MyPolicy` and the objects `my_policy` and `law`: the
// README's differentiable PD attitude law (a template over the state), 5 deg gimbal limit.
#include <slosh/slosh.hpp>

struct MyPolicy {
  double kp = 0.4, kd = 0.5, limit = 5.0 * slosh::presets::kDeg;
  template <class D>
  slosh::Inputs<typename D::Scalar> operator()(double, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    S delta = -(kp * x(slosh::state_index::kTheta) + kd * x(slosh::state_index::kThetaDot));
    if (slosh::scalar_value(delta) > limit) delta = S(limit);
    if (slosh::scalar_value(delta) < -limit) delta = S(-limit);
    return {delta, S(0.0)};
  }
};
const MyPolicy my_policy{};
const MyPolicy law{};
