// SPDX-License-Identifier: MIT
// The named layout of a plant's state vector: rigid states, slosh coordinates, their rates, and
// the states a wrapping plant adds.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/space.hpp"

namespace slosh {

/// The layout of a state vector of space `Sp`:
///   [rigid states (Sp::kRigidStates) | q_1..q_nq | q_1_dot..q_nq_dot | extra states]
/// where q are the slosh coordinates of every element, each element's own coordinates
/// contiguous in its declared order, and the extra states are those a wrapping plant appends
/// (a gimbal angle, a delay's states, an integral, a liquid mass). Every plant owns one
/// (`plant.layout()`), names every state and gives the offsets; code that reads a state by
/// position goes through it instead of hard-coded indices.
///
/// Building a layout allocates its names; the offsets are plain integers (the hot path reads
/// Sp's constants and the plant's coordinate count, not this object).
template <class Sp = Planar>
class StateLayout {
 public:
  using SpaceType = Sp;

  /// A layout with `coordinates` slosh coordinates named `names` (rigid names first, then the
  /// coordinates, then their rates; extra states are added with with_extra()). Throws
  /// std::invalid_argument unless names.size() == Sp::kRigidStates + 2 * coordinates.
  StateLayout(Eigen::Index coordinates, std::vector<std::string> names)
      : coordinates_(coordinates), names_(std::move(names)) {
    if (coordinates < 0)
      throw_invalid("StateLayout.coordinates", static_cast<double>(coordinates), "must be >= 0");
    const Eigen::Index expected = Sp::kRigidStates + 2 * coordinates;
    if (static_cast<Eigen::Index>(names_.size()) != expected)
      throw_invalid(
          "StateLayout.names.size()", static_cast<double>(names_.size()),
          "must equal the rigid states plus 2 x coordinates = " + std::to_string(expected));
  }

  /// This layout with extra states appended (one name each), e.g. a gimbal angle.
  [[nodiscard]] StateLayout with_extra(const std::vector<std::string>& extra) const {
    StateLayout out = *this;
    out.names_.insert(out.names_.end(), extra.begin(), extra.end());
    out.extra_ += static_cast<Eigen::Index>(extra.size());
    return out;
  }

  /// Number of states.
  Eigen::Index size() const { return static_cast<Eigen::Index>(names_.size()); }
  /// Number of rigid-body states (4 in the plane).
  static constexpr Eigen::Index rigid_size() { return Sp::kRigidStates; }
  /// Number of slosh coordinates nq (the sum of every element's coordinates).
  Eigen::Index coordinate_count() const { return coordinates_; }
  /// Number of states a wrapping plant appended.
  Eigen::Index extra_count() const { return extra_; }
  /// Offset of slosh coordinate k (0-based).
  Eigen::Index coordinate(Eigen::Index k) const { return Sp::kRigidStates + k; }
  /// Offset of the rate of slosh coordinate k (0-based).
  Eigen::Index rate(Eigen::Index k) const { return Sp::kRigidStates + coordinates_ + k; }
  /// Offset of extra state k (0-based).
  Eigen::Index extra(Eigen::Index k) const { return Sp::kRigidStates + 2 * coordinates_ + k; }
  /// Size of the mechanical part of the state (rigid, coordinates, rates).
  Eigen::Index mechanical_size() const { return Sp::kRigidStates + 2 * coordinates_; }

  /// The slosh coordinates of state x (a segment view).
  template <class DX>
  auto coordinates(const Eigen::MatrixBase<DX>& x) const {
    return x.segment(Sp::kRigidStates, coordinates_);
  }
  /// The rates of the slosh coordinates of state x (a segment view).
  template <class DX>
  auto rates(const Eigen::MatrixBase<DX>& x) const {
    return x.segment(Sp::kRigidStates + coordinates_, coordinates_);
  }
  /// The largest |q_k| of state x, 0 without coordinates [m or rad].
  template <class DX>
  double max_abs_coordinate(const Eigen::MatrixBase<DX>& x) const {
    return coordinates_ > 0 ? static_cast<double>(coordinates(x).cwiseAbs().maxCoeff()) : 0.0;
  }

  /// The column name of every state, in state order.
  const std::vector<std::string>& names() const { return names_; }
  /// The name of state i.
  const std::string& name(Eigen::Index i) const { return names_.at(static_cast<std::size_t>(i)); }
  /// The offset of the state called `name`; throws std::invalid_argument naming it if the
  /// layout has no such state.
  Eigen::Index index_of(std::string_view name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return static_cast<Eigen::Index>(i);
    std::string all;
    for (const auto& n : names_) all.append(all.empty() ? "" : ", ").append(n);
    throw std::invalid_argument("StateLayout: no state named '" + std::string(name) +
                                "' (the states are " + all + ")");
  }

 private:
  Eigen::Index coordinates_ = 0;
  Eigen::Index extra_ = 0;
  std::vector<std::string> names_;
};

}  // namespace slosh
