// SPDX-License-Identifier: MIT
// LQR for the spatial vehicle: designed on the linear model in attitude-error coordinates (the
// slosh states in it), flown as a policy with gimbal and moment limits, optionally scheduled
// over the burn.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/analysis/state_space.hpp"
#include "slosh/control/controllability.hpp"
#include "slosh/control/lqr.hpp"
#include "slosh/core/config.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/spatial/actuation.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/linear.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// An LQR design at one operating point of a spatial vehicle.
struct LqrDesign {
  StateSpace model;                       ///< open_loop_state_space() at (x_ref, u_ref), all of z
  std::vector<Eigen::Index> states;       ///< the z indices designed over (attitude_error_names)
  std::vector<Channel> inputs;            ///< the channels designed over
  LqrResult lqr;                          ///< K (inputs x states), S, closed-loop poles, residual
  ControllabilityReport controllability;  ///< of (A, B) restricted to states and inputs
  Eigen::VectorXd x_ref;                  ///< the operating state (spatial layout)
  Inputs<double> u_ref;                   ///< the operating inputs
};

/// Linearizes `vehicle` at (x_ref, u_ref) in attitude-error coordinates (open_loop_state_space),
/// restricts (A, B) to `states` (z indices: 0-2 v, 3-5 w, 6-8 theta, then the slosh states)
/// and `inputs`, reports its controllability and solves the LQR problem with weights Q
/// (states x states) and R (inputs x inputs). Leave out the states no input can move (v_x; the
/// lateral velocities and the roll angle when they are not to be regulated): (A, B) must be
/// stabilizable and (A, Q^1/2) detectable.
/// @throws std::invalid_argument for a bad index or weight, or from lqr() naming the mode that
///         is not stabilizable or not detectable.
SLOSH_DECL LqrDesign design_lqr(const Vehicle& vehicle, const Eigen::VectorXd& x_ref,
                                const Inputs<double>& u_ref, std::vector<Eigen::Index> states,
                                std::vector<Channel> inputs, const Eigen::MatrixXd& Q,
                                const Eigen::MatrixXd& R, const ControllabilityOptions& copts = {});

/// LQR state feedback u = u_ref - K (z_S(x) - z_S(x_ref)) over the design's states S and inputs
/// (the others stay at u_ref), z(x) with the attitude error attitude_error(q, q_ref) (roll-free
/// pointing error, twist about the axis); gimbal angles and moments then limited
/// (`limits`: per axis, cone, moments). With a schedule (designs at increasing times t_i, e.g.
/// along a burn whose tanks drain), K is interpolated linearly in t between neighbours and held
/// beyond the ends. Allocation-free on the hot path.
class LqrPolicy {
 public:
  explicit LqrPolicy(const LqrDesign& design, ActuatorLimits limits = {})
      : LqrPolicy(std::vector<LqrDesign>{design}, {0.0}, limits) {}

  /// designs[i] holds at time times[i] (strictly increasing [s]); every design must share the
  /// states, inputs and reference attitude.
  LqrPolicy(const std::vector<LqrDesign>& designs, std::vector<double> times,
            ActuatorLimits limits = {})
      : times_(std::move(times)), limits_(limits) {
    validate(limits_);
    if (designs.empty())
      throw_invalid("spatial::LqrPolicy: designs.size()", 0.0, "at least one design is required");
    if (times_.size() != designs.size())
      throw_invalid("spatial::LqrPolicy: times.size()", static_cast<double>(times_.size()),
                    "must equal designs.size() = " + std::to_string(designs.size()));
    for (std::size_t i = 1; i < times_.size(); ++i)
      if (!(times_[i] > times_[i - 1]))
        throw_invalid("spatial::LqrPolicy: times[" + std::to_string(i) + "]", times_[i],
                      "must be strictly increasing");
    const LqrDesign& d0 = designs.front();
    states_ = d0.states;
    inputs_ = d0.inputs;
    x_ref_ = d0.x_ref;
    u_ref_ = input_vector(d0.u_ref);
    q_ref_ = d0.x_ref.segment<4>(Spatial::kQ);
    for (std::size_t i = 0; i < designs.size(); ++i) {
      const LqrDesign& d = designs[i];
      const std::string where = "spatial::LqrPolicy: designs[" + std::to_string(i) + "]";
      if (d.states != states_ || d.inputs != inputs_)
        throw std::invalid_argument(where + " must use the states and inputs of designs[0]");
      if (d.lqr.K.rows() != static_cast<Eigen::Index>(inputs_.size()) ||
          d.lqr.K.cols() != static_cast<Eigen::Index>(states_.size()))
        throw_invalid(where + ".lqr.K.rows()", static_cast<double>(d.lqr.K.rows()),
                      "K must be inputs x states = " + std::to_string(inputs_.size()) + " x " +
                          std::to_string(states_.size()));
      if (d.x_ref.size() != x_ref_.size())
        throw_invalid(where + ".x_ref.size()", static_cast<double>(d.x_ref.size()),
                      "must equal designs[0].x_ref.size() = " + std::to_string(x_ref_.size()));
      if ((d.x_ref.segment<4>(Spatial::kQ) - q_ref_).norm() > 1e-12)
        throw std::invalid_argument(where +
                                    ".x_ref: its attitude must equal designs[0]'s (one "
                                    "reference attitude for the schedule)");
      gains_.push_back(d.lqr.K);
      refs_.push_back(attitude_error_of_state(d.x_ref));
    }
  }

  Inputs<double> operator()(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    if (x.size() != x_ref_.size())
      throw_invalid("spatial::LqrPolicy: x.size()", static_cast<double>(x.size()),
                    "must equal the design's state size " + std::to_string(x_ref_.size()));
    std::size_t i = 0;
    double w = 0.0;
    if (times_.size() > 1) {
      if (t <= times_.front()) {
        i = 0;
      } else if (t >= times_.back()) {
        i = times_.size() - 2;
        w = 1.0;
      } else {
        i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) -
                                     times_.begin()) -
            1;
        w = (t - times_[i]) / (times_[i + 1] - times_[i]);
      }
    }
    const Eigen::Vector3d e = attitude_error(x.segment<4>(Spatial::kQ), q_ref_);
    Eigen::Matrix<double, kChannels, 1> u = u_ref_;
    for (std::size_t j = 0; j < states_.size(); ++j) {
      const Eigen::Index s = states_[j];
      const auto z_of = [&](std::size_t d) {
        // The reference's z entry (theta_ref = 0) interpolated with the gains.
        return refs_[d](s);
      };
      double dz;
      if (s >= 6 && s < 9) {
        dz = e(s - 6);
      } else {
        const double ref = times_.size() > 1 ? z_of(i) + w * (z_of(i + 1) - z_of(i)) : z_of(0);
        dz = x(s < 6 ? s : s + 1) - ref;
      }
      for (std::size_t k = 0; k < inputs_.size(); ++k) {
        const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
        double gain = gains_[i](kk, jj);
        if (times_.size() > 1) gain += w * (gains_[i + 1](kk, jj) - gains_[i](kk, jj));
        u(static_cast<Eigen::Index>(inputs_[k])) -= gain * dz;
      }
    }
    const auto [dp, dy] = clamp_gimbal(u(0), u(1), limits_.axis_max, limits_.cone_max);
    Inputs<double> out;
    out.delta_p = dp;
    out.delta_y = dy;
    for (int a = 0; a < 3; ++a)
      out.M(a) = std::clamp(u(2 + a), -limits_.moment_max(a), limits_.moment_max(a));
    return out;
  }

  const std::vector<Eigen::MatrixXd>& gains() const { return gains_; }
  const std::vector<Eigen::Index>& states() const { return states_; }
  const std::vector<Channel>& inputs() const { return inputs_; }

 private:
  std::vector<double> times_;
  ActuatorLimits limits_;
  std::vector<Eigen::Index> states_;
  std::vector<Channel> inputs_;
  Eigen::VectorXd x_ref_;
  Eigen::Matrix<double, kChannels, 1> u_ref_;
  Eigen::Vector4d q_ref_;
  std::vector<Eigen::MatrixXd> gains_;
  std::vector<Eigen::VectorXd> refs_;
};

}  // namespace slosh::spatial

#if defined(SLOSH_HEADER_ONLY)
#include "slosh/spatial/impl/lqr.ipp"
#endif
