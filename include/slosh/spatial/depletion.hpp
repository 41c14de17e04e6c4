// SPDX-License-Identifier: MIT
// Propellant depletion of the spatial vehicle (docs/theory-spatial.md section 8): tanks whose
// liquid drains, each element's parameters following its tank's fill level as the planar
// tanks::DepletingVehicle's do, one liquid mass per draining tank in the state, the draining
// streams' jet damping and the energy the leaving propellant carries.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/core/state_layout.hpp"
#include "slosh/spatial/elements.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"
#include "slosh/tanks/depletion.hpp"
#include "slosh/tanks/propellant.hpp"

namespace slosh::spatial {

/// A tank whose liquid drains (docs/theory-spatial.md section 8): its axis parallel to the body
/// x axis with the bottom at the body point `bottom` (the table's heights run along +x from
/// there), its liquid described by a tanks::PropellantTable, its outflow q(t), and the kind of
/// element each retained mode becomes (each degenerate lateral mode pair one spherical pendulum
/// or one 2-D spring-mass, as tank_from_model does at one fill level).
struct DepletingTank {
  std::string name;              ///< label for messages and columns
  Eigen::Vector3d bottom;        ///< body point of the tank bottom on its axis [m]
  tanks::PropellantTable table;  ///< the liquid's equivalent model over its mass
  tanks::PropellantFlow flow;    ///< outflow q(t) >= 0 [kg/s]
  ElementKind kind = ElementKind::SphericalPendulum;  ///< the element kind of every mode
  /// Modes kept as elements, the table's first ones (the others join the fixed mass with their
  /// mass and first moment); 0 (the default): all of the table's.
  int modes = 0;
  /// Damping ratio of the modes: empty (the table's wall damping when it carries one,
  /// following the fill and the acceleration; else undamped), one for all, or one per mode.
  std::vector<double> zeta{};
  /// Burn-out: the run ends when this tank's liquid reaches this mass [kg] (the unusable
  /// residual). NaN (the default): the table's min_mass plus one sample spacing.
  double residual_mass = std::numeric_limits<double>::quiet_NaN();

  DepletingTank(std::string name_, Eigen::Vector3d bottom_, tanks::PropellantTable table_,
                tanks::PropellantFlow flow_, ElementKind kind_ = ElementKind::SphericalPendulum)
      : name(std::move(name_)),
        bottom(std::move(bottom_)),
        table(std::move(table_)),
        flow(std::move(flow_)),
        kind(kind_) {}
};

/// Options of a spatial DepletingVehicle.
struct DepletionOptions {
  /// Include the draining streams' jet-damping forces (docs/theory-spatial.md section 8).
  bool jet_damping = true;
};

/// The spatial vehicle with its propellant depleting (docs/theory-spatial.md section 8): the
/// dry body, the draining tanks (DepletingTank) and optionally tanks that do not drain
/// (spatial::Tank, constant parameters). State:
///   [the spatial vehicle's 10 + 4 n_elements entries | m_F of each draining tank [kg]],
/// with m_F_i' = -q_i(t); the elements are the draining tanks' (in tank order) and then the
/// fixed tanks'.
///
/// At every instant each draining tank's fuel is its equivalent model at m_F_i: fixed mass,
/// slosh masses, pendulum lengths or springs (k_n = m_n lambda_n a, a = F / M the axial
/// acceleration of the whole vehicle) and damping. The fixed part sits on the tank's axis; its
/// pitch and yaw inertia I_0 (which a potential-flow model may make negative) is added to the
/// dry body's, diag(0, I_0, I_0), so that the body stays valid. The equations of motion are the
/// constant-mass ones with these parameters (the propellant leaves each equivalent body with
/// that body's velocity) plus, with DepletionOptions::jet_damping, the Coriolis reaction of
/// each draining stream. With every q_i = 0 it is vehicle_at(m_F) to rounding; restricted to the
/// pitch plane with one tank on the axis it is the planar tanks::DepletingVehicle (test
/// SpatialDepletion.PlanarSpecialCase).
///
/// The AD Jacobian of a closed loop over this plant treats the fuel parameters as constants
/// within an evaluation (the d/dm_F columns are zero): a slow coupling that CVODE's Newton
/// iteration tolerates. derivative() and power() assemble the vehicle on the stack: no heap.
class DepletingVehicle {
 public:
  using SpaceType = Spatial;
  template <class Scalar>
  using Input = Inputs<Scalar>;

  /// Validates everything before any computation; throws std::invalid_argument naming the
  /// field (e.g. "tanks[1].residual_mass", "tanks[0].table at m_F = 12.5 kg: ..."), its value
  /// and the rule. Every sample of every table (from one spacing below it to one above, where
  /// the integrator's trial steps may reach) must give a valid vehicle with the other tanks
  /// full.
  DepletingVehicle(RigidBody dry, std::vector<DepletingTank> tanks,
                   std::vector<Tank> fixed_tanks = {}, DepletionOptions options = {})
      : body_(std::move(dry)),
        tanks_(std::move(tanks)),
        fixed_tanks_(std::move(fixed_tanks)),
        options_(options) {
    validate_inputs();
  }

  const RigidBody& dry_body() const { return body_; }
  const std::vector<DepletingTank>& tanks() const { return tanks_; }
  const std::vector<Tank>& fixed_tanks() const { return fixed_tanks_; }
  const DepletionOptions& options() const { return options_; }
  /// Number of draining tanks (liquid-mass states).
  Eigen::Index tank_count() const { return static_cast<Eigen::Index>(tanks_.size()); }
  /// Number of slosh elements (all tanks).
  Eigen::Index element_count() const { return elements_; }
  /// Number of slosh coordinates (2 per element).
  Eigen::Index coordinate_count() const { return 2 * elements_; }
  /// Size of the vehicle's part of the state, 10 + 4 n_elements.
  Eigen::Index vehicle_state_size() const { return Spatial::kRigidStates + 4 * elements_; }
  /// Number of states: the vehicle's and one liquid mass per draining tank.
  Eigen::Index state_size() const { return vehicle_state_size() + tank_count(); }
  /// Index of draining tank i's liquid mass in the state.
  Eigen::Index mass_index(Eigen::Index i) const {
    check_tank(i);
    return vehicle_state_size() + i;
  }
  /// The burn-out mass of draining tank i [kg].
  double residual_mass(Eigen::Index i) const {
    check_tank(i);
    return residuals_[static_cast<std::size_t>(i)];
  }
  /// The element k (0-based, in state order) at the tanks' full masses.
  const Element& element(Eigen::Index k) const {
    if (k < 0 || k >= elements_)
      throw std::out_of_range("spatial::DepletingVehicle: element index " + std::to_string(k) +
                              " is not in [0, " + std::to_string(elements_) + ")");
    return full().element(k);
  }

  /// The vehicle's layout, then one extra state per draining tank, "m_F_<name>" [kg].
  StateLayout<Spatial> layout() const {
    std::vector<std::string> extras;
    for (const DepletingTank& t : tanks_) extras.push_back("m_F_" + t.name);
    return full().layout().with_extra(extras);
  }
  std::vector<std::string> state_names() const { return layout().names(); }

  /// The vehicle's part of a state (every entry but the liquid masses), for policies.
  template <class D>
  auto vehicle_state(const Eigen::MatrixBase<D>& x) const {
    return x.head(vehicle_state_size());
  }
  /// The liquid masses of a state [kg].
  template <class D>
  auto liquid_masses(const Eigen::MatrixBase<D>& x) const {
    return x.tail(tank_count());
  }

  /// The state of vehicle state x0 (10 + 4 n_elements entries) and liquid masses m (one per
  /// draining tank, each inside its table) [kg].
  Eigen::VectorXd initial_state(const Eigen::VectorXd& x0, const Eigen::VectorXd& m) const {
    if (x0.size() != vehicle_state_size())
      throw_invalid("x0.size()", static_cast<double>(x0.size()),
                    "must equal the vehicle's state size 10 + 4 n_elements = " +
                        std::to_string(vehicle_state_size()));
    if (m.size() != tank_count())
      throw_invalid("liquid_masses.size()", static_cast<double>(m.size()),
                    "must equal the number of draining tanks " + std::to_string(tank_count()));
    Eigen::VectorXd x(state_size());
    x << x0, m;
    check_state(x, "initial state");
    return x;
  }
  /// The tanks' full masses (each table's max_mass) [kg].
  Eigen::VectorXd full_masses() const {
    Eigen::VectorXd m(tank_count());
    for (Eigen::Index i = 0; i < tank_count(); ++i)
      m(i) = tanks_[static_cast<std::size_t>(i)].table.max_mass();
    return m;
  }

  /// Throws std::invalid_argument naming `what` unless x has state_size() finite entries, a
  /// valid vehicle part (Vehicle::check_state) and every liquid mass inside its table.
  template <class DX>
  void check_state(const Eigen::MatrixBase<DX>& x, std::string_view what) const {
    const std::string w(what);
    if (x.size() != state_size())
      throw_invalid(w + ".size()", static_cast<double>(x.size()),
                    "must equal 10 + 4 n_elements + n_tanks = " + std::to_string(state_size()));
    full().check_state(x.head(vehicle_state_size()), what);
    for (Eigen::Index i = 0; i < tank_count(); ++i) {
      const tanks::PropellantTable& t = tanks_[static_cast<std::size_t>(i)].table;
      const double m = detail::value_of(x(vehicle_state_size() + i));
      require_finite(w + "[" + std::to_string(vehicle_state_size() + i) + "] (m_F)", m);
      if (!(m >= t.min_mass() && m <= t.max_mass()))
        throw_invalid(w + "[" + std::to_string(vehicle_state_size() + i) + "] (m_F of tank " +
                          tanks_[static_cast<std::size_t>(i)].name + ")",
                      m,
                      "must lie in its propellant table's range [" +
                          slosh::detail::format_value(t.min_mass()) + ", " +
                          slosh::detail::format_value(t.max_mass()) + "] kg");
    }
  }

  /// The constant-mass vehicle at liquid masses m [kg] (one per draining tank, each inside its
  /// table), validated: its elements in this vehicle's order.
  Vehicle vehicle_at(const Eigen::VectorXd& m) const {
    check_masses_size(m.size());
    for (Eigen::Index i = 0; i < tank_count(); ++i) {
      const tanks::PropellantTable& t = tanks_[static_cast<std::size_t>(i)].table;
      require_finite("liquid_masses[" + std::to_string(i) + "]", m(i));
      if (!(m(i) >= t.min_mass() && m(i) <= t.max_mass()))
        throw_invalid("liquid_masses[" + std::to_string(i) + "]", m(i),
                      "must lie in tank " + tanks_[static_cast<std::size_t>(i)].name +
                          "'s propellant table's range [" +
                          slosh::detail::format_value(t.min_mass()) + ", " +
                          slosh::detail::format_value(t.max_mass()) + "] kg");
    }
    return vehicle_with(m);
  }

  /// The axial acceleration a = F / M at liquid masses m [m/s^2] (what the draining tanks'
  /// springs follow; the fixed tanks' springs keep the stiffness they were given).
  double acceleration(const Eigen::VectorXd& m) const { return body_.F / total_mass(m); }
  /// Total mass at liquid masses m (one per draining tank) [kg]: dry, liquids and the fixed
  /// tanks.
  double total_mass(const Eigen::VectorXd& m) const {
    check_masses_size(m.size());
    return fixed_tank_mass_ + body_.m + m.sum();
  }

  /// The generalized jet-damping force on the rigid speeds [v, w] at body angular velocity w
  /// [rad/s] and time t, liquid masses m (one per draining tank; clamped to each table): for
  /// every draining tank with flow q, the stream from its free surface (bottom + h(m) along x)
  /// down its axis to the bottom and straight on to the engine point, F = -2 q w x (r_end -
  /// r_start) and M = -2 q sum over the two segments of r_mid x (w x d) (docs/theory-spatial.md
  /// section 8; the planar (0, -2 q w (x_s - x_e), q w (x_s^2 - x_e^2)) for a tank and an engine
  /// on the axis). Zero with DepletionOptions::jet_damping off.
  template <class T, class M>
  Eigen::Matrix<T, 6, 1> jet_damping_forces(double t, const detail::V3<T>& w,
                                            const Eigen::MatrixBase<M>& m) const {
    check_masses_size(m.size());
    return jet_forces(w, m, flows(t));
  }

  /// xdot = f(t, x, u) (see the class comment); templated on the state's scalar (double or an
  /// AD scalar, the liquid masses' derivatives then constant). Throws NumericalError for a
  /// non-finite liquid mass or flow, RecoverableError for a pendulum at the chart's limit.
  template <class DX, class S, class DXD>
  void derivative(double t, const Eigen::MatrixBase<DX>& x, const Inputs<S>& u,
                  const Eigen::MatrixBase<DXD>& xdot_out) const {
    using T = typename DX::Scalar;
    auto& xdot = const_cast<Eigen::MatrixBase<DXD>&>(xdot_out);
    if (x.size() != state_size() || xdot.size() != state_size())
      throw_invalid("spatial::DepletingVehicle::derivative: x.size() or xdot.size()",
                    static_cast<double>(x.size() != state_size() ? x.size() : xdot.size()),
                    "must equal the state size " + std::to_string(state_size()));
    const Eigen::Index n = vehicle_state_size();
    at_state<T>(t, x, [&](const detail::Assembly& a, const auto& extra, const MassVector& q) {
      detail::derivative(a, x.head(n), u, xdot.head(n), extra);
      for (Eigen::Index i = 0; i < tank_count(); ++i) xdot(n + i) = x(n + i) * 0.0 - q(i);
    });
  }

  /// The rigid rows at (t, x) with the slosh accelerations eliminated (RigidRows; the jet
  /// damping in c): what the actuator inversion solves. x is the full state (masses included).
  template <class DX>
  RigidRows<typename DX::Scalar> rigid_rows(double t, const Eigen::MatrixBase<DX>& x) const {
    using T = typename DX::Scalar;
    if (x.size() != state_size())
      throw_invalid("spatial::DepletingVehicle::rigid_rows: x.size()",
                    static_cast<double>(x.size()),
                    "must equal the state size " + std::to_string(state_size()));
    const Eigen::Index n = vehicle_state_size();
    return at_state<T>(t, x, [&](const detail::Assembly& a, const auto& extra, const MassVector&) {
      return detail::rigid_rows(a, x.head(n), extra);
    });
  }

  /// Mechanical energy [J] of the vehicle at its current liquid masses.
  double energy(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x.size(), "energy");
    detail::Assembly a;
    assemble(model_masses(x, std::numeric_limits<double>::quiet_NaN()), a);
    return a.energy(x.head(vehicle_state_size()));
  }

  /// dE/dt [W] at time t under u: the constant-mass power of thrust, moment and dampers, the
  /// jet damping's, and the explicit rate sum_i (dE/dm_F_i) m_F_i' of the parameters (the
  /// energy that the leaving propellant carries; central differences in each m_F_i).
  double power(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
               const Inputs<double>& u) const {
    check_size(x.size(), "power");
    const Eigen::Index n = vehicle_state_size();
    const auto xv = x.head(n);
    MassVector m = model_masses(x, t);
    detail::Assembly a;
    assemble(m, a);
    const detail::V3<double> w = xv.segment<3>(Spatial::kW);
    Eigen::Matrix<double, 6, 1> nu;
    nu << xv.segment<3>(Spatial::kV), w;
    const MassVector q = flows(t);
    double p = a.power(xv, u) + jet_forces(w, m, q).dot(nu);
    for (Eigen::Index i = 0; i < tank_count(); ++i) {
      if (q(i) == 0.0) continue;
      const double raw = x(n + i), dm = 1e-6 * std::max(std::abs(raw), 1.0);
      MassVector mp = m, mm = m;
      mp(i) = model_mass(static_cast<std::size_t>(i), raw + dm, t);
      mm(i) = model_mass(static_cast<std::size_t>(i), raw - dm, t);
      assemble(mp, a);
      const double e_hi = a.energy(xv);
      assemble(mm, a);
      const double e_lo = a.energy(xv);
      p -= q(i) * (e_hi - e_lo) / (2.0 * dm);
    }
    return p;
  }

  /// Linear and angular momenta at state x (of the vehicle at its current liquid masses).
  Momentum momentum(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    check_size(x.size(), "momentum");
    detail::Assembly a;
    assemble(model_masses(x, std::numeric_limits<double>::quiet_NaN()), a);
    return a.momentum(x.head(vehicle_state_size()));
  }
  /// The excursion of element k at state x (Vehicle::excursion).
  double excursion(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k) const {
    check_size(x.size(), "excursion");
    return full().excursion(x.head(vehicle_state_size()), k);
  }

  /// The burn-out events, one per draining tank: g_i(t, x) = m_F_i - residual_i
  /// (tanks::BurnoutEvent); simulate() stops the run at the first (the engine shuts down when
  /// one propellant is gone).
  std::vector<tanks::BurnoutEvent> burnout_events() const {
    std::vector<tanks::BurnoutEvent> e;
    for (Eigen::Index i = 0; i < tank_count(); ++i)
      e.push_back(tanks::BurnoutEvent{residuals_[static_cast<std::size_t>(i)], mass_index(i)});
    return e;
  }

  /// Largest number of draining tanks.
  static constexpr int kMaxTanks = 8;

 private:
  using MassVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTanks, 1>;

  const Vehicle& full() const { return *full_; }

  void check_tank(Eigen::Index i) const {
    if (i < 0 || i >= tank_count())
      throw std::out_of_range("spatial::DepletingVehicle: tank index " + std::to_string(i) +
                              " is not in [0, " + std::to_string(tank_count()) + ")");
  }
  void check_size(Eigen::Index size, const char* what) const {
    if (size != state_size())
      throw_invalid(std::string("spatial::DepletingVehicle::") + what + ": x.size()",
                    static_cast<double>(size),
                    "must equal the state size " + std::to_string(state_size()));
  }

  // q_i(t); a schedule's bad value (PropellantFlow::rate throws) is reported with the tank.
  double flow_rate(std::size_t i, double t) const {
    try {
      return tanks_[i].flow.rate(t);
    } catch (const NumericalError& e) {
      throw NumericalError("spatial::DepletingVehicle: tank " + tanks_[i].name + ": " + e.what());
    }
  }
  // Every draining tank's flow at t.
  MassVector flows(double t) const {
    MassVector q(tank_count());
    for (Eigen::Index i = 0; i < tank_count(); ++i)
      q(i) = flow_rate(static_cast<std::size_t>(i), t);
    return q;
  }
  void check_masses_size(Eigen::Index size) const {
    if (size != tank_count())
      throw_invalid("liquid_masses.size()", static_cast<double>(size),
                    "must equal the number of draining tanks " + std::to_string(tank_count()));
  }

  // The vehicle assembled at the liquid masses of (t, x) (on the stack), passed to
  // fn(assembly, extra, flows) with extra the jet damping's generalized force on the rigid
  // speeds (detail::NoRigidForce when it is off or nothing flows): what derivative() and
  // rigid_rows() share.
  template <class T, class DX, class Fn>
  decltype(auto) at_state(double t, const Eigen::MatrixBase<DX>& x, Fn&& fn) const {
    const Eigen::Index n = vehicle_state_size();
    MassVector m(tank_count());
    for (Eigen::Index i = 0; i < tank_count(); ++i)
      m(i) = model_mass(static_cast<std::size_t>(i), detail::value_of(x(n + i)), t);
    const MassVector q = flows(t);
    detail::Assembly a;
    assemble(m, a);
    if (options_.jet_damping && q.maxCoeff() > 0.0) {
      const auto jet = [&](const detail::V3<T>& /*v*/, const detail::V3<T>& w) {
        return jet_forces(w, m, q);
      };
      return fn(a, jet, q);
    }
    return fn(a, detail::NoRigidForce{}, q);
  }

  // The jet-damping forces at flows q (jet_damping_forces).
  template <class T, class M, class Q>
  Eigen::Matrix<T, 6, 1> jet_forces(const detail::V3<T>& w, const Eigen::MatrixBase<M>& m,
                                    const Eigen::MatrixBase<Q>& q) const {
    Eigen::Matrix<T, 6, 1> tau = Eigen::Matrix<T, 6, 1>::Constant(w(0) * 0.0);
    if (!options_.jet_damping) return tau;
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      const double qi = q(static_cast<Eigen::Index>(i));
      if (qi == 0.0) continue;
      const DepletingTank& tk = tanks_[i];
      const tanks::PropellantTable& tb = tk.table;
      const double mi = std::clamp(static_cast<double>(m(static_cast<Eigen::Index>(i))),
                                   tb.min_mass(), tb.max_mass());
      const Eigen::Vector3d rs = tk.bottom + Eigen::Vector3d(tb.height(mi), 0.0, 0.0);
      const Eigen::Vector3d rb = tk.bottom, re = body_.engine;
      const Eigen::Vector3d d1 = rb - rs, d2 = re - rb;
      const detail::V3<T> f = -2.0 * qi * w.cross((re - rs).template cast<T>());
      const detail::V3<T> mm = -2.0 * qi *
                               (Eigen::Vector3d(0.5 * (rs + rb))
                                    .template cast<T>()
                                    .cross(w.cross(d1.template cast<T>())) +
                                Eigen::Vector3d(0.5 * (rb + re))
                                    .template cast<T>()
                                    .cross(w.cross(d2.template cast<T>())));
      tau.template head<3>() += f;
      tau.template tail<3>() += mm;
    }
    return tau;
  }

  double model_mass(std::size_t i, double m, double t) const {
    if (!std::isfinite(m))
      throw NumericalError("spatial::DepletingVehicle: tank " + tanks_[i].name +
                           "'s liquid mass is " + slosh::detail::format_value(m) +
                           " at t = " + slosh::detail::format_value(t) + " s");
    return tanks::detail::saturated_mass(tanks_[i].table, m, t, "spatial::DepletingVehicle");
  }
  MassVector model_masses(const Eigen::Ref<const Eigen::VectorXd>& x, double t) const {
    MassVector m(tank_count());
    for (Eigen::Index i = 0; i < tank_count(); ++i)
      m(i) = model_mass(static_cast<std::size_t>(i), x(vehicle_state_size() + i), t);
    return m;
  }

  int mode_count(std::size_t i) const {
    return tanks_[i].modes == 0 ? tanks_[i].table.mode_count() : tanks_[i].modes;
  }

  // The body with the draining tanks' fixed-part inertias diag(0, I_0, I_0) added.
  template <class M>
  RigidBody body_at(const Eigen::MatrixBase<M>& m) const {
    RigidBody b = body_;
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      const double i0 = tanks_[i].table.liquid(m(static_cast<Eigen::Index>(i))).fixed_inertia;
      b.inertia(1, 1) += i0;
      b.inertia(2, 2) += i0;
    }
    return b;
  }

  // Draining tank i's fixed part at liquid mass mi: the liquid's complement of the retained
  // modes (the others join it with their mass and first moment), on the tank's axis; its
  // inertia goes into the body (body_at).
  FixedMass fixed_part(std::size_t i, double mi) const {
    const DepletingTank& tk = tanks_[i];
    const tanks::LiquidAtMass l = tk.table.liquid(mi);
    FixedMass f;
    f.m0 = l.fixed_mass;
    double L0 = l.fixed_position;
    for (int n = mode_count(i); n < tk.table.mode_count(); ++n) {
      const tanks::ModeAtMass md = tk.table.mode(n, mi);
      const double m0 = f.m0 + md.mass;
      L0 = (f.m0 * L0 + md.mass * md.position) / m0;
      f.m0 = m0;
    }
    f.position = Eigen::Vector3d(L0, 0.0, 0.0);
    return f;
  }
  // Draining tank i's retained mode n at liquid mass mi and acceleration acc as an element
  // (positions relative to the tank bottom).
  Element element_at(std::size_t i, int n, double mi, double acc) const {
    const DepletingTank& tk = tanks_[i];
    const EquivalentMode e = tanks::detail::equivalent_mode_at(tk.table, n, mi, acc, 0.0, tk.zeta);
    return tk.kind == ElementKind::SphericalPendulum
               ? Element::make_pendulum(pendulum_from_equivalent_mode(e))
               : Element::make_spring_mass(spring_mass_from_equivalent_mode(e));
  }

  // The assembled vehicle at model masses m (no validation, no heap), in the order of
  // Vehicle's own assembly (tank by tank, the fixed mass and then the elements), so that it
  // equals vehicle_at(m)'s bit for bit.
  template <class M>
  void assemble(const Eigen::MatrixBase<M>& m, detail::Assembly& a) const {
    const double acc = body_.F / (fixed_tank_mass_ + body_.m + m.sum());
    a.begin(body_at(m));
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      const double mi = m(static_cast<Eigen::Index>(i));
      a.add_fixed(tanks_[i].bottom, fixed_part(i, mi));
      for (int n = 0; n < mode_count(i); ++n)
        a.add_element(tanks_[i].bottom, element_at(i, n, mi, acc), static_cast<Eigen::Index>(i));
    }
    for (std::size_t t = 0; t < fixed_tanks_.size(); ++t) {
      const Tank& tk = fixed_tanks_[t];
      a.add_fixed(tk.centre, tk.fixed);
      for (const Element& e : tk.elements)
        a.add_element(tk.centre, e, static_cast<Eigen::Index>(tanks_.size() + t));
    }
    a.finish();
  }

  // The validated constant-mass vehicle at model masses m.
  template <class M>
  Vehicle vehicle_with(const Eigen::MatrixBase<M>& m) const {
    const double acc = body_.F / (fixed_tank_mass_ + body_.m + m.sum());
    std::vector<Tank> all;
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      Tank t;
      t.name = tanks_[i].name;
      t.centre = tanks_[i].bottom;
      const double mi = m(static_cast<Eigen::Index>(i));
      t.fixed = fixed_part(i, mi);
      for (int n = 0; n < mode_count(i); ++n) t.elements.push_back(element_at(i, n, mi, acc));
      all.push_back(std::move(t));
    }
    all.insert(all.end(), fixed_tanks_.begin(), fixed_tanks_.end());
    return Vehicle(body_at(m), std::move(all));
  }

  void validate_inputs() {
    if (tanks_.empty())
      throw_invalid("tanks.size()", 0.0,
                    "must be >= 1 (a vehicle without draining tanks is a spatial::Vehicle)");
    if (tanks_.size() > static_cast<std::size_t>(kMaxTanks))
      throw_invalid("tanks.size()", static_cast<double>(tanks_.size()),
                    "must be <= " + std::to_string(kMaxTanks));
    // The dry body and the tanks that do not drain, alone first: their errors name their own
    // fields (body.*, fixed_tanks[j].*), not a table's sample.
    try {
      (void)Vehicle(body_, fixed_tanks_);
    } catch (const std::invalid_argument& e) {
      std::string what = e.what();
      if (what.compare(0, 6, "tanks[") == 0) what = "fixed_" + what;
      throw std::invalid_argument(what);
    }
    fixed_tank_mass_ = 0.0;
    for (const Tank& t : fixed_tanks_) {
      fixed_tank_mass_ += t.fixed.m0;
      for (const Element& e : t.elements) fixed_tank_mass_ += e.mass();
    }
    for (std::size_t i = 0; i < tanks_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (tanks_[i].name == tanks_[j].name)
          throw std::invalid_argument("tanks[" + std::to_string(i) + "].name = \"" +
                                      tanks_[i].name + "\": must differ from tanks[" +
                                      std::to_string(j) + "]'s (it names the state m_F_" +
                                      tanks_[i].name + ")");
    residuals_.clear();
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      DepletingTank& tk = tanks_[i];
      const std::string f = "tanks[" + std::to_string(i) + "]";
      for (int k = 0; k < 3; ++k)
        require_plausible_length(f + ".bottom[" + std::to_string(k) + "]", tk.bottom(k));
      const int available = tk.table.mode_count();
      if (tk.modes < 0 || tk.modes > available)
        throw_invalid(f + ".modes", tk.modes,
                      "must be 0 (all) or 1.." + std::to_string(available) +
                          " (the modes of its propellant table)");
      const int kept = mode_count(i);
      if (tk.zeta.size() > 1 && static_cast<int>(tk.zeta.size()) != kept)
        throw_invalid(f + ".zeta.size()", static_cast<double>(tk.zeta.size()),
                      "must be 0, 1 or the number of modes " + std::to_string(kept));
      for (std::size_t k = 0; k < tk.zeta.size(); ++k)
        require_non_negative(f + ".zeta[" + std::to_string(k) + "]", tk.zeta[k]);
      if (tk.kind == ElementKind::SpringMass2D && !(body_.F > 0.0))
        throw_invalid("body.F", body_.F,
                      "must be > 0 for " + f +
                          " of 2-D spring-masses: their springs follow the "
                          "axial acceleration (k_n = m_n lambda_n a, a = F / M); use spherical "
                          "pendulums for a coasting vehicle");
      double r = tk.residual_mass;
      if (std::isnan(r)) r = tk.table.min_mass() + tk.table.spacing();
      require_finite(f + ".residual_mass", r);
      if (!(r >= tk.table.min_mass() && r < tk.table.max_mass()))
        throw_invalid(f + ".residual_mass", r,
                      "must lie in its table's range [" +
                          slosh::detail::format_value(tk.table.min_mass()) + ", " +
                          slosh::detail::format_value(tk.table.max_mass()) + ") kg");
      tk.residual_mass = r;
      residuals_.push_back(r);
      elements_ += kept;
    }
    for (const Tank& t : fixed_tanks_) elements_ += static_cast<Eigen::Index>(t.elements.size());
    if (elements_ > kMaxElements)
      throw_invalid("tanks: number of slosh elements", static_cast<double>(elements_),
                    "must be <= " + std::to_string(kMaxElements));
    // Every sample of every table, the other tanks full, gives a valid vehicle (the checked
    // constructor names the field); ring baffles on the kept modes have no spatial form yet.
    const MassVector full = full_masses();
    Eigen::Matrix3d lowest_inertia = body_.inertia;  // every tank's smallest I_0 at once
    for (std::size_t i = 0; i < tanks_.size(); ++i) {
      const tanks::PropellantTable& tb = tanks_[i].table;
      const std::string f = "tanks[" + std::to_string(i) + "] (" + tanks_[i].name + ")";
      double lowest_i0 = std::numeric_limits<double>::infinity();
      for (double mm = tb.min_mass() - tb.spacing(); mm <= tb.max_mass() + 1.5 * tb.spacing();
           mm += tb.spacing()) {
        MassVector m = full;
        const double mi = std::min(mm, tb.max_mass() + tb.spacing());
        m(static_cast<Eigen::Index>(i)) = mi;
        for (int n = 0; n < mode_count(i); ++n)
          if (tb.mode(n, mi).zeta_amplitude != 0.0)
            throw_invalid(f + ".table: mode " + std::to_string(n) + " baffle damping",
                          tb.mode(n, mi).zeta_amplitude,
                          "must be 0: a ring baffle's amplitude-dependent damping has no spatial "
                          "form yet (give the table without baffles)");
        lowest_i0 = std::min(lowest_i0, tb.liquid(mi).fixed_inertia);
        try {
          (void)vehicle_with(m);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(
              "spatial::DepletingVehicle: " + f +
              ": the propellant table's model at m_F = " + slosh::detail::format_value(mi) + " kg" +
              tanks::detail::beyond_table_note(tb, mi) + " gives no valid vehicle: " + e.what() +
              "; sample the table more finely (its spacing is " +
              slosh::detail::format_value(tb.spacing()) + " kg)");
        }
      }
      lowest_inertia(1, 1) += lowest_i0;
      lowest_inertia(2, 2) += lowest_i0;
    }
    // A potential-flow I_0 may be negative: the body must stay valid with all of them at their
    // smallest together (each tank's was checked with the others full).
    try {
      RigidBody b = body_;
      b.inertia = lowest_inertia;
      (void)Vehicle(b, {});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          std::string("spatial::DepletingVehicle: the dry body with every draining tank's "
                      "smallest fixed-part inertia I_0 added, diag(0, I_0, I_0), is no valid "
                      "rigid body: ") +
          e.what());
    }
    full_.emplace(vehicle_with(full));
  }

  RigidBody body_;
  std::vector<DepletingTank> tanks_;
  std::vector<Tank> fixed_tanks_;
  DepletionOptions options_;
  std::vector<double> residuals_;
  double fixed_tank_mass_ = 0.0;
  Eigen::Index elements_ = 0;
  std::optional<Vehicle> full_;  // at the full masses: layout, element kinds, state checks
};

}  // namespace slosh::spatial
