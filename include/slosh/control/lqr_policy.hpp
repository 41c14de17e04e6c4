// SPDX-License-Identifier: MIT
// LQR designed on the AD linearization of a vehicle, and the LQR policy (optionally scheduled).
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/controllability.hpp"
#include "slosh/control/lqr.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/linearize.hpp"
#include "slosh/core/state.hpp"

namespace slosh {

/// An LQR design at one operating point: the linearization, the LQR result and a scaled
/// controllability report of (A, B).
struct LqrDesign {
  LinearModel model;                      ///< (A, B) over the chosen states and inputs
  LqrResult lqr;                          ///< K, S, closed-loop poles, residual
  ControllabilityReport controllability;  ///< weak or uncontrollable modes of (A, B)
  Eigen::VectorXd x_ref;                  ///< full reference state (the operating point)
  Inputs<double> u_ref;                   ///< reference inputs
};

/// Linearizes `vehicle` at (x_ref, u_ref) by automatic differentiation over `states` and
/// `inputs`, reports its controllability (states and inputs scaled by `state_scale` and
/// `input_scale` when given) and solves the LQR problem with weights Q and R.
/// @throws std::invalid_argument from lqr() when (A, B) is not stabilizable, (A, Q) not
///         detectable, or the weights are invalid; the message names the mode.
template <class V>
LqrDesign design_lqr(const V& vehicle, const Eigen::VectorXd& x_ref, const Inputs<double>& u_ref,
                     std::span<const Eigen::Index> states, std::span<const InputChannel> inputs,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const ControllabilityOptions& copts = {}) {
  LqrDesign d;
  d.model = linearize(vehicle, x_ref, u_ref, states, inputs);
  d.controllability = controllability(d.model.A, d.model.B, copts);
  d.lqr = lqr(d.model.A, d.model.B, Q, R);
  d.x_ref = x_ref;
  d.u_ref = u_ref;
  return d;
}

/// LQR state feedback u = u_ref - K (x_S - x_ref,S) over the design's states S and inputs
/// (inputs not in the design stay at u_ref). With a schedule (designs at increasing v_x), K
/// is interpolated linearly in v_x between neighbouring designs and held beyond the ends, for
/// a vehicle whose axial speed grows through the burn. Allocation-free on the hot path.
class LqrPolicy {
 public:
  /// A fixed-gain policy.
  explicit LqrPolicy(const LqrDesign& design) : LqrPolicy(std::vector<LqrDesign>{design}, {0.0}) {}

  /// A gain-scheduled policy: designs[i] holds at axial speed v_x = speeds[i] (strictly
  /// increasing [m/s]); all designs must share states, inputs and reference.
  LqrPolicy(const std::vector<LqrDesign>& designs, std::vector<double> speeds)
      : speeds_(std::move(speeds)) {
    if (designs.empty()) throw_invalid("designs.size()", 0.0, "at least one design is required");
    if (speeds_.size() != designs.size()) {
      throw_invalid("speeds.size()", static_cast<double>(speeds_.size()),
                    "must equal designs.size() = " + std::to_string(designs.size()));
    }
    for (std::size_t i = 1; i < speeds_.size(); ++i)
      if (!(speeds_[i] > speeds_[i - 1]))
        throw_invalid(indexed("speeds", static_cast<long>(i)), speeds_[i],
                      "must be strictly increasing");
    states_ = designs.front().model.states;
    inputs_ = designs.front().model.inputs;
    x_ref_ = designs.front().x_ref;
    u_ref_ = designs.front().u_ref;
    for (std::size_t i = 0; i < designs.size(); ++i) {
      const auto& d = designs[i];
      if (d.model.states != states_ || d.model.inputs != inputs_)
        throw std::invalid_argument("LqrPolicy: every design must use the same states and inputs");
      const std::string where = "designs[" + std::to_string(i) + "]";
      const auto ns = static_cast<Eigen::Index>(states_.size());
      const auto ni = static_cast<Eigen::Index>(inputs_.size());
      if (d.lqr.K.rows() != ni || d.lqr.K.cols() != ns) {
        throw_invalid(where + ".lqr.K.rows()", static_cast<double>(d.lqr.K.rows()),
                      "K must be inputs x states = " + std::to_string(ni) + " x " +
                          std::to_string(ns) + " (it is " + std::to_string(d.lqr.K.rows()) + " x " +
                          std::to_string(d.lqr.K.cols()) + ")");
      }
      for (const Eigen::Index s : states_) {
        if (s < 0 || s >= d.x_ref.size()) {
          throw_invalid(where + ".x_ref.size()", static_cast<double>(d.x_ref.size()),
                        "must cover design state index " + std::to_string(s));
        }
      }
      if (i == 0) {
        gains_.push_back(d.lqr.K);
        continue;
      }
      // One reference for the whole schedule: over the design states and for the inputs.
      for (const Eigen::Index s : states_) {
        if (d.x_ref(s) != x_ref_(s)) {
          throw_invalid(where + ".x_ref(" + std::to_string(s) + ")", d.x_ref(s),
                        "must equal designs[0].x_ref(" + std::to_string(s) +
                            ") = " + detail::format_value(x_ref_(s)) +
                            " (a schedule shares one reference over the design states)");
        }
      }
      if (d.u_ref.delta != u_ref_.delta)
        throw_invalid(where + ".u_ref.delta", d.u_ref.delta,
                      "must equal designs[0].u_ref.delta = " + detail::format_value(u_ref_.delta));
      if (d.u_ref.M != u_ref_.M)
        throw_invalid(where + ".u_ref.M", d.u_ref.M,
                      "must equal designs[0].u_ref.M = " + detail::format_value(u_ref_.M));
      gains_.push_back(d.lqr.K);
    }
  }

  template <class D>
  Inputs<typename D::Scalar> operator()(double /*t*/, const Eigen::MatrixBase<D>& x) const {
    using S = typename D::Scalar;
    // Bracket of the schedule and interpolation weight (held beyond the ends).
    std::size_t i = 0;
    S w(0);
    const double vx = scalar_value(x(Planar::kVx));
    if (speeds_.size() > 1) {
      if (vx <= speeds_.front()) {
        i = 0;
      } else if (vx >= speeds_.back()) {
        i = speeds_.size() - 2;
        w = S(1);
      } else {
        i = static_cast<std::size_t>(std::upper_bound(speeds_.begin(), speeds_.end(), vx) -
                                     speeds_.begin()) -
            1;
        w = (x(Planar::kVx) - speeds_[i]) / (speeds_[i + 1] - speeds_[i]);
      }
    }
    Inputs<S> u{S(u_ref_.delta), S(u_ref_.M)};
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
      S acc(0);
      for (std::size_t j = 0; j < states_.size(); ++j) {
        const auto jj = static_cast<Eigen::Index>(j), kk = static_cast<Eigen::Index>(k);
        S gain(gains_[i](kk, jj));
        if (speeds_.size() > 1) gain = gain + w * (gains_[i + 1](kk, jj) - gains_[i](kk, jj));
        acc += gain * (x(states_[j]) - x_ref_(states_[j]));
      }
      if (inputs_[k] == InputChannel::kDelta) {
        u.delta -= acc;
      } else {
        u.M -= acc;
      }
    }
    return u;
  }

  const std::vector<Eigen::MatrixXd>& gains() const { return gains_; }

 private:
  std::vector<double> speeds_;
  std::vector<Eigen::Index> states_;
  std::vector<InputChannel> inputs_;
  Eigen::VectorXd x_ref_;
  Inputs<double> u_ref_;
  std::vector<Eigen::MatrixXd> gains_;
};

}  // namespace slosh
