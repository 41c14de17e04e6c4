// SPDX-License-Identifier: MIT
// The spatial actuator layer: exact inversion of a commanded lateral and angular acceleration
// into the two gimbal angles and the body moment, per-axis, cone and moment limits, and an
// adapter that flies an acceleration law through it.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// What an acceleration law commands (the 3-D form of the planar TransformedInputs (u1, u2)):
/// the lateral components of the reference point's inertial acceleration and the angular
/// acceleration, body axes.
template <class Scalar>
struct AccelerationCommand {
  Scalar a_y{0};  ///< (v_dot + w x v)_y [m/s^2]
  Scalar a_z{0};  ///< (v_dot + w x v)_z [m/s^2] (the planar u1)
  /// w_dot [rad/s^2] (alpha(1) is the planar u2, theta_ddot).
  Eigen::Matrix<Scalar, 3, 1> alpha = Eigen::Matrix<Scalar, 3, 1>::Zero();
};

/// The exact inversion of an AccelerationCommand at one state.
template <class Scalar>
struct Inversion {
  Inputs<Scalar> inputs;  ///< gimbal angles and moment that realize the command when feasible
  Scalar vx_dot{0};       ///< the axial rate v_x_dot that results [m/s^2]
  /// (s.b)^2 - |s|^2 (|b|^2 - F^2) of the thrust's quadratic (docs/theory-spatial.md section
  /// 10); < 0: no thrust direction realizes the lateral command [N^2 kg^2... in S's units].
  Scalar discriminant{0};
  /// A thrust direction realizing the command exists and points aft-to-fore (d_x > 0).
  bool feasible = true;
};

namespace detail {
template <class T>
T dot3(const V3<T>& a, const V3<T>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

/// Gimbal angles of a unit thrust direction d: delta_p = asin(d_z), delta_y = atan2(d_y, d_x)
/// (the inverse of thrust_direction()).
template <class T>
std::array<T, 2> gimbal_angles(const V3<T>& d) {
  using std::asin;
  using std::atan2;
  return {asin(d(2)), atan2(d(1), d(0))};
}
}  // namespace detail

/// Gimbal angles and body moment that give the vehicle the lateral acceleration (a_y, a_z) of
/// its reference point and the angular acceleration alpha exactly, from the rigid rows `rows`
/// at state x (Vehicle::rigid_rows, DepletingVehicle::rigid_rows). With nu_dot = (v_x_dot,
/// v_y_dot, v_z_dot, alpha), v_dot_y,z = a_y,z - (w x v)_y,z, the force rows S_f nu_dot = F d +
/// c_f give F d = s v_x_dot + b (s = S_f's first column, b = the rest times the known rates
/// minus c_f); |d| = 1 is a quadratic in v_x_dot whose larger root is the forward thrust; the
/// moment rows then give M = S_m nu_dot - c_m - r_E x F d. The planar invert_transformed() is
/// its pitch-plane case (test SpatialActuation.PlanarSpecialCase). When no direction exists
/// (discriminant < 0, or d_x <= 0, or F = 0) `feasible` is false and d is the direction of the
/// force nearest to the command (v_x_dot at the closest approach -s.b / |s|^2).
template <class DX, class S>
Inversion<S> invert_acceleration(const RigidRows<S>& rows, const Eigen::MatrixBase<DX>& x,
                                 const AccelerationCommand<S>& cmd) {
  using detail::V3;
  using std::sqrt;
  const V3<S> v = x.template segment<3>(Spatial::kV).template cast<S>();
  const V3<S> w = x.template segment<3>(Spatial::kW).template cast<S>();
  const V3<S> wxv = w.cross(v);
  Eigen::Matrix<S, 6, 1> nud;
  nud(0) = S(0);
  nud(1) = cmd.a_y - wxv(1);
  nud(2) = cmd.a_z - wxv(2);
  nud.template tail<3>() = cmd.alpha;
  const V3<S> s = rows.S.template block<3, 1>(0, 0);
  const V3<S> b = V3<S>(rows.S.template block<3, 5>(0, 1) * nud.template tail<5>()) -
                  V3<S>(rows.c.template head<3>());
  const S ss = detail::dot3(s, s), sb = detail::dot3(s, b), bb = detail::dot3(b, b);
  const double F = rows.F;
  Inversion<S> out;
  out.discriminant = sb * sb - ss * (bb - F * F);
  V3<S> fvec;  // the thrust vector F d
  if (F > 0.0 && detail::value_of(out.discriminant) >= 0.0) {
    out.vx_dot = (-sb + sqrt(out.discriminant)) / ss;
    fvec = s * out.vx_dot + b;
    out.feasible = detail::value_of(fvec(0)) > 0.0;
  } else {
    out.feasible = false;
    out.vx_dot = -sb / ss;
    fvec = s * out.vx_dot + b;
  }
  const double fn = std::sqrt(detail::value_of(detail::dot3(fvec, fvec)));
  V3<S> d;
  if (out.feasible) {
    d = fvec / F;
  } else if (fn > 0.0) {
    d = fvec / sqrt(detail::dot3(fvec, fvec));  // the nearest direction
  } else {
    d = V3<S>(S(1), S(0), S(0));
  }
  const auto [dp, dy] = detail::gimbal_angles(d);
  out.inputs.delta_p = dp;
  out.inputs.delta_y = dy;
  nud(0) = out.vx_dot;
  const V3<S> fF = F * thrust_direction(dp, dy);
  out.inputs.M = V3<S>(rows.S.template block<3, 6>(3, 0) * nud) - V3<S>(rows.c.template tail<3>()) -
                 rows.engine.template cast<S>().cross(fF);
  return out;
}

/// The body moment that gives the angular acceleration alpha with the gimbal at (delta_p,
/// delta_y) (the linear acceleration then follows from the force rows): attitude keeps
/// priority when the gimbal is limited.
template <class S>
Eigen::Matrix<S, 3, 1> moment_for_attitude(const RigidRows<S>& rows, const S& delta_p,
                                           const S& delta_y, const Eigen::Matrix<S, 3, 1>& alpha) {
  using detail::V3;
  const V3<S> fF = rows.F * thrust_direction(delta_p, delta_y);
  const Eigen::Matrix<S, 3, 3> Sff = rows.S.template topLeftCorner<3, 3>();
  const V3<S> vd =
      detail::solve_spd<S, 3>(Sff, V3<S>(fF + V3<S>(rows.c.template head<3>()) -
                                         V3<S>(rows.S.template block<3, 3>(0, 3) * alpha)));
  return V3<S>(rows.S.template block<3, 3>(3, 0) * vd) +
         V3<S>(rows.S.template block<3, 3>(3, 3) * alpha) - V3<S>(rows.c.template tail<3>()) -
         rows.engine.template cast<S>().cross(fF);
}

/// Limits of the spatial actuators (validate()); defaults impose only the geometric 90 deg.
struct ActuatorLimits {
  double axis_max = std::numbers::pi / 2;  ///< |delta_p|, |delta_y| bound [rad], (0, pi/2]
  /// Bound of the total deflection gimbal_deflection(delta_p, delta_y) [rad], (0, pi/2].
  double cone_max = std::numbers::pi / 2;
  /// |M_x|, |M_y|, |M_z| bounds [N m], > 0 (infinity: none).
  Eigen::Vector3d moment_max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
};

/// Throws std::invalid_argument naming the field, the value and the rule.
inline void validate(const ActuatorLimits& l) {
  if (!(l.axis_max > 0.0 && l.axis_max <= std::numbers::pi / 2))
    throw_invalid("spatial::ActuatorLimits.axis_max", l.axis_max, "must be in (0, pi/2] rad");
  if (!(l.cone_max > 0.0 && l.cone_max <= std::numbers::pi / 2))
    throw_invalid("spatial::ActuatorLimits.cone_max", l.cone_max, "must be in (0, pi/2] rad");
  for (int i = 0; i < 3; ++i)
    if (!(l.moment_max(i) > 0.0))
      throw_invalid("spatial::ActuatorLimits.moment_max[" + std::to_string(i) + "]",
                    l.moment_max(i), "must be > 0 N m (infinity: no limit)");
}

/// Gimbal angles limited per axis, then to the cone keeping the thrust's azimuth (the template
/// form of clamp_gimbal(), for AD scalars: a limited angle is a constant of the Jacobian unless
/// the cone acts, where it follows the azimuth). Limits as in ActuatorLimits.
template <class S>
std::array<S, 2> limit_gimbal(const S& delta_p, const S& delta_y, double axis_max,
                              double cone_max) {
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::sin;
  const auto clamp = [&](const S& a) {
    const double av = detail::value_of(a);
    return av > axis_max ? S(axis_max) : (av < -axis_max ? S(-axis_max) : a);
  };
  S dp = clamp(delta_p), dy = clamp(delta_y);
  if (gimbal_deflection(detail::value_of(dp), detail::value_of(dy)) <= cone_max) return {dp, dy};
  const detail::V3<S> d = thrust_direction(dp, dy);
  const S beta = atan2(d(2), d(1));  // azimuth of the lateral part, from +y to +z
  return {S(asin(std::sin(cone_max) * sin(beta))),
          S(atan2(std::sin(cone_max) * cos(beta), S(std::cos(cone_max))))};
}

/// The actuated inputs of a command and what the limits did.
template <class Scalar>
struct Actuation {
  Inputs<Scalar> inputs;                 ///< what the actuators apply
  Inversion<Scalar> exact;               ///< the unlimited inversion
  bool gimbal_limited = false;           ///< an axis or the cone limit acted
  std::array<bool, 3> moment_limited{};  ///< per axis
  bool feasible() const { return exact.feasible; }
  /// Any limit acted or the command was infeasible.
  bool limited() const {
    return gimbal_limited || moment_limited[0] || moment_limited[1] || moment_limited[2] ||
           !exact.feasible;
  }
};

/// invert_acceleration() within `limits`: when the gimbal angles must be limited (or the
/// command is infeasible) the moment is solved again for the commanded angular acceleration
/// at the limited angles (attitude priority, moment_for_attitude()); each moment axis is then
/// clamped. `limits` must be valid (validate()).
template <class DX, class S>
Actuation<S> actuate(const RigidRows<S>& rows, const Eigen::MatrixBase<DX>& x,
                     const AccelerationCommand<S>& cmd, const ActuatorLimits& limits) {
  Actuation<S> out;
  out.exact = invert_acceleration(rows, x, cmd);
  out.inputs = out.exact.inputs;
  const auto [dp, dy] = limit_gimbal(out.exact.inputs.delta_p, out.exact.inputs.delta_y,
                                     limits.axis_max, limits.cone_max);
  out.gimbal_limited = detail::value_of(dp) != detail::value_of(out.exact.inputs.delta_p) ||
                       detail::value_of(dy) != detail::value_of(out.exact.inputs.delta_y);
  if (out.gimbal_limited || !out.exact.feasible) {
    out.inputs.delta_p = dp;
    out.inputs.delta_y = dy;
    out.inputs.M = moment_for_attitude(rows, dp, dy, cmd.alpha);
  }
  for (int i = 0; i < 3; ++i) {
    const double m = detail::value_of(out.inputs.M(i)), lim = limits.moment_max(i);
    if (m > lim || m < -lim) {
      out.inputs.M(i) = S(m > 0 ? lim : -lim);
      out.moment_limited[static_cast<std::size_t>(i)] = true;
    }
  }
  return out;
}

/// A policy that flies an acceleration law `law(t, x) -> AccelerationCommand` through the
/// exact inversion and the limits on `vehicle` (a Vehicle, a DepletingVehicle or a plant
/// wrapping one, e.g. RateLimitedGimbal, whose inner vehicle's rigid rows it inverts; held by
/// reference): `(t, x) -> Inputs`, for simulate() and the linear analysis (templated on the
/// state's scalar when the law is).
template <class Plant, class Law>
class Actuated {
 public:
  Actuated(const Plant& vehicle, Law law, ActuatorLimits limits = {})
      : vehicle_(&vehicle), law_(std::move(law)), limits_(limits) {
    validate(limits_);
  }

  template <class DX>
  Inputs<typename DX::Scalar> operator()(double t, const Eigen::MatrixBase<DX>& x) const {
    return actuation(t, x).inputs;
  }

  /// The actuation at (t, x): inputs, the exact inversion and the limit flags.
  template <class DX>
  Actuation<typename DX::Scalar> actuation(double t, const Eigen::MatrixBase<DX>& x) const {
    using S = typename DX::Scalar;
    const AccelerationCommand<S> cmd = law_(t, x);
    return actuate(detail::plant_rigid_rows(*vehicle_, t, x), x, cmd, limits_);
  }

  const Law& law() const { return law_; }
  const ActuatorLimits& limits() const { return limits_; }

 private:
  const Plant* vehicle_;
  Law law_;
  ActuatorLimits limits_;
};

}  // namespace slosh::spatial
