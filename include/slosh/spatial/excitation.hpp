// SPDX-License-Identifier: MIT
// A spatial tank under prescribed motion (the excitation room's base motion, in 3-D): the tank
// translates laterally as prescribed while a constant axial acceleration (the thrust's) holds
// its slosh elements down. Its spherical pendulums show what the plane cannot: swirl.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/excitation/base_motion.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// A tank whose centre moves with the prescribed lateral displacements y(t), z(t) (body axes,
/// no rotation) under the constant axial acceleration `axial_acceleration` along +x (the
/// thrust's F / m: the elements hang towards -x). The state is the tank's slosh coordinates
/// and rates, [eta_1 .. eta_nq, eta_dot_1 .. eta_dot_nq] (2 per element, in element order;
/// names as Vehicle's). Each element's rows of Kane's equations with the tank's acceleration
/// a = (g, y'', z'') prescribed: D(eta) eta'' = q(eta, eta') - B_v^T a (docs/theory-spatial.md
/// section 11); the same element terms as the vehicle's.
class ExcitedTank {
 public:
  /// @param tank the tank (its centre is the moving point, the elements' positions relative to
  /// it; tank.centre and tank.fixed do not enter: the tank's own motion is prescribed);
  /// @param axial_acceleration g [m/s^2], > 0; @param y, z the lateral motions [m]
  /// (excitation::Excitation: sinusoid, sum, chirp, callable).
  /// @throws std::invalid_argument naming the field (the tank's elements as Vehicle does).
  ExcitedTank(Tank tank, double axial_acceleration, excitation::Excitation y,
              excitation::Excitation z = {})
      : tank_(std::move(tank)), g_(axial_acceleration), y_(std::move(y)), z_(std::move(z)) {
    require_positive("ExcitedTank.axial_acceleration", g_);
    if (tank_.elements.empty())
      throw_invalid("ExcitedTank.tank.elements.size()", 0.0, "must be >= 1 (nothing sloshes)");
    if (tank_.elements.size() > static_cast<std::size_t>(kMaxElements))
      throw_invalid("ExcitedTank.tank.elements.size()", static_cast<double>(tank_.elements.size()),
                    "must be <= " + std::to_string(kMaxElements));
    for (std::size_t e = 0; e < tank_.elements.size(); ++e) {
      validate(tank_.elements[e], "ExcitedTank.tank.elements[" + std::to_string(e) + "]");
      flat_.push_back(detail::FlatElement{tank_.elements[e], 0});
    }
  }

  const Tank& tank() const { return tank_; }
  double axial_acceleration() const { return g_; }
  Eigen::Index element_count() const { return static_cast<Eigen::Index>(flat_.size()); }
  /// Number of states, 4 per element.
  Eigen::Index state_size() const { return 4 * element_count(); }
  /// psi_n, phi_n (pendulum) or s_z_n, s_y_n (spring-mass), then the rates (suffix _dot).
  std::vector<std::string> state_names() const {
    std::vector<std::string> names, rates;
    for (std::size_t k = 0; k < flat_.size(); ++k)
      for (std::string_view p : flat_[k].element.names()) {
        names.push_back(std::string(p) + "_" + std::to_string(k + 1));
        rates.push_back(names.back() + "_dot");
      }
    names.insert(names.end(), rates.begin(), rates.end());
    return names;
  }

  /// The tank's lateral acceleration (0, y'', z'') at t [m/s^2].
  Eigen::Vector3d lateral_acceleration(double t) const {
    return {0.0, y_(t).acceleration, z_(t).acceleration};
  }

  /// xdot = f(t, x). Throws RecoverableError for a pendulum at the chart's limit (85 deg).
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                  Eigen::Ref<Eigen::VectorXd> xdot) const {
    check_size(x.size(), "derivative: x.size()");
    check_size(xdot.size(), "derivative: xdot.size()");
    const Eigen::Index nq = 2 * element_count();
    const Eigen::Vector3d a_lat = lateral_acceleration(t);
    Eigen::Matrix<double, 6, 1> nud = Eigen::Matrix<double, 6, 1>::Zero();
    nud(0) = g_;
    nud(1) = a_lat(1);
    nud(2) = a_lat(2);
    for (Eigen::Index k = 0; k < element_count(); ++k) {
      Eigen::Matrix<double, 6, 2> B;
      Eigen::Matrix2d D;
      Eigen::Vector2d q;
      terms(x, k, B, D, q);
      xdot.segment<2>(2 * k) = x.segment<2>(nq + 2 * k);
      xdot.segment<2>(nq + 2 * k) = D.ldlt().solve(q - B.transpose() * nud);
    }
  }

  /// Energy in the tank's frame [J]: the relative kinetic energy, the springs and the axial
  /// acceleration's potential (m g r_x of every translating point). Conserved without damping
  /// and lateral motion.
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x.size(), "energy: x.size()");
    const Eigen::Index nq = 2 * element_count();
    double E = 0.0;
    for (Eigen::Index k = 0; k < element_count(); ++k) {
      Eigen::Matrix<double, 6, 2> B;
      Eigen::Matrix2d D;
      Eigen::Vector2d q;
      terms(x, k, B, D, q);
      const Eigen::Vector2d ed = x.segment<2>(nq + 2 * k);
      E += 0.5 * ed.dot(D * ed);
      const Element& el = flat_[static_cast<std::size_t>(k)].element;
      const double a0 = x(2 * k), a1 = x(2 * k + 1);
      if (el.kind == ElementKind::SphericalPendulum) {
        const SphericalPendulumParameters& p = el.pendulum;
        E += p.m * g_ * (p.hinge(0) - p.a * std::cos(a0) * std::cos(a1));
      } else {
        const SpringMass2DParameters& p = el.spring;
        E += 0.5 * (p.k_z * a0 * a0 + p.k_y * a1 * a1) + p.m * g_ * p.rest(0);
      }
    }
    return E;
  }

  /// dE/dt [W]: the work rate of the lateral motion's inertial force, -sum m (J eta')·a_lat,
  /// minus the dampers' dissipation.
  double power(double t, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x.size(), "power: x.size()");
    const Eigen::Index nq = 2 * element_count();
    const Eigen::Vector3d a_lat = lateral_acceleration(t);
    double P = 0.0;
    for (Eigen::Index k = 0; k < element_count(); ++k) {
      Eigen::Matrix<double, 6, 2> B;
      Eigen::Matrix2d D;
      Eigen::Vector2d q;
      terms(x, k, B, D, q);
      const Eigen::Vector2d ed = x.segment<2>(nq + 2 * k);
      P -= (B.topRows<3>() * ed).dot(a_lat);
      const Element& el = flat_[static_cast<std::size_t>(k)].element;
      if (el.kind == ElementKind::SphericalPendulum) {
        const double c = std::cos(x(2 * k + 1));
        P -= el.pendulum.epsilon * (c * c * ed(0) * ed(0) + ed(1) * ed(1));
      } else {
        P -= el.spring.c_z * ed(0) * ed(0) + el.spring.c_y * ed(1) * ed(1);
      }
    }
    return P;
  }

  /// The lateral position (y, z) of element k's mass relative to its rest point [m] and its
  /// rate (the bob from under its hinge, the spring mass from its rest point).
  std::pair<Eigen::Vector2d, Eigen::Vector2d> lateral_motion(
      const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k) const {
    check_size(x.size(), "lateral_motion: x.size()");
    const Eigen::Index nq = 2 * element_count();
    const Element& el = flat_.at(static_cast<std::size_t>(k)).element;
    const double a0 = x(2 * k), a1 = x(2 * k + 1), d0 = x(nq + 2 * k), d1 = x(nq + 2 * k + 1);
    if (el.kind == ElementKind::SphericalPendulum) {
      const double a = el.pendulum.a, cp = std::cos(a0), sp = std::sin(a0), cf = std::cos(a1),
                   sf = std::sin(a1);
      // e = (-cos psi cos phi, sin phi, sin psi cos phi)
      return {Eigen::Vector2d(a * sf, a * sp * cf),
              Eigen::Vector2d(a * cf * d1, a * (cp * cf * d0 - sp * sf * d1))};
    }
    return {Eigen::Vector2d(a1, a0), Eigen::Vector2d(d1, d0)};
  }

 private:
  void terms(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k,
             Eigen::Matrix<double, 6, 2>& B, Eigen::Matrix2d& D, Eigen::Vector2d& q) const {
    const Eigen::Index nq = 2 * element_count();
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> r6 = Eigen::Matrix<double, 6, 1>::Zero();
    const detail::V3<double> zero = detail::V3<double>::Zero();
    detail::element_terms(flat_[static_cast<std::size_t>(k)], k, zero, zero,
                          Eigen::Vector2d(x.segment<2>(2 * k)),
                          Eigen::Vector2d(x.segment<2>(nq + 2 * k)), A, r6, B, D, q);
  }
  void check_size(Eigen::Index n, const char* what) const {
    if (n != state_size())
      throw_invalid(std::string("spatial::ExcitedTank::") + what, static_cast<double>(n),
                    "must equal the state size " + std::to_string(state_size()));
  }

  Tank tank_;
  double g_;
  excitation::Excitation y_, z_;
  std::vector<detail::FlatElement> flat_;
};

}  // namespace slosh::spatial
