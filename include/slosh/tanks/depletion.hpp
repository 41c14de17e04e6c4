// SPDX-License-Identifier: MIT
// Propellant depletion over the burn (docs/theory.md section 11, docs/tanks.md "Depletion"): the
// vehicle whose fuel follows the tank's equivalent model as the liquid drains, a plant with the
// liquid mass as one more state (the flow and the table: tanks/propellant.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/control/policy.hpp"
#include "slosh/core/closed_loop.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/models/vehicle.hpp"
#include "slosh/tanks/axisymmetric.hpp"
#include "slosh/tanks/cylinder.hpp"
#include "slosh/tanks/equivalent.hpp"
#include "slosh/tanks/geometry.hpp"
#include "slosh/tanks/propellant.hpp"

namespace slosh::tanks {

/// The burn-out event of a DepletingVehicle, g(t, x) = x(index) - residual [kg]: the liquid
/// mass above the unusable residual (DepletingVehicle::burnout_event()). A named type, so that
/// DepletingVehicle::required_events() recognises it among a run's events.
struct BurnoutEvent {
  double residual = 0.0;   ///< the burn-out mass [kg]
  Eigen::Index index = 0;  ///< the liquid mass's index in the state
  double operator()(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return x(index) - residual;
  }
  bool operator==(const BurnoutEvent&) const = default;
};

/// Options of a DepletingVehicle.
struct DepletionOptions {
  /// Burn-out: the integration's burn-out event fires when the liquid reaches this mass [kg]
  /// (the unusable residual). NaN: the table's min_mass plus one sample spacing.
  double residual_mass = std::numeric_limits<double>::quiet_NaN();
  /// Include the jet-damping forces of the draining propellant (docs/theory.md section 11).
  bool jet_damping = true;
  /// Damping ratio of the slosh modes: empty (the table's damping when it carries one,
  /// PropellantTable::damped(), following the fill and the acceleration; else undamped), one
  /// for all, or one per mode (replacing the table's wall damping; its baffles still act).
  std::vector<double> zeta{};
};

namespace detail {
/// The damping ratio of mode n given DepletionOptions::zeta `zeta`: empty, 0; one, for all;
/// else per mode.
inline double option_zeta(const std::vector<double>& zeta, int n) {
  if (zeta.empty()) return 0.0;
  return zeta.size() == 1 ? zeta[0] : zeta[static_cast<std::size_t>(n)];
}

/// Mode n of `table` at liquid mass m and axial acceleration a [m/s^2] as an equivalent mode,
/// positions relative to the body x of the tank bottom x_bottom; its damping ratio the table's
/// wall damping at a (zeta ~ a^-p; 0 without thrust) when `zeta` is empty and the table carries
/// one, else option_zeta(zeta, n); the table's baffle damping (zeta_amplitude) passed on.
inline EquivalentMode equivalent_mode_at(const PropellantTable& table, int n, double m, double a,
                                         double x_bottom, const std::vector<double>& zeta) {
  const ModeAtMass md = table.mode(n, m);
  const double omega = std::sqrt(a * md.lambda);
  // The table's wall damping at acceleration a (zeta ~ a^-p); without thrust (a = 0, a
  // coasting pendulum vehicle) the modes do not oscillate and no ratio applies: 0.
  const double z = zeta.empty() && table.damped()
                       ? (a > 0.0 ? md.zeta_unit * std::pow(a, -table.damping_exponent()) : 0.0)
                       : option_zeta(zeta, n);
  const double len = 1.0 / md.lambda;
  EquivalentMode e;
  e.mass = md.mass;
  e.stiffness = md.mass * md.lambda * a;
  e.omega = omega;
  e.position = x_bottom + md.position;
  e.length = len;
  e.hinge = x_bottom + md.position + len;
  e.zeta = z;
  e.zeta_amplitude = md.zeta_amplitude;
  return e;
}

/// " (one sample spacing below its min_mass = ... kg, ...)" (or above its max_mass) for a
/// liquid mass m beyond the table `t`, where the integrator's trial steps may reach; empty
/// inside it. For the messages of the depleting vehicles' construction checks.
inline std::string beyond_table_note(const PropellantTable& t, double m) {
  if (m < t.min_mass())
    return " (one sample spacing below its min_mass = " +
           slosh::detail::format_value(t.min_mass()) +
           " kg, where the integrator's trial steps may reach)";
  if (m > t.max_mass())
    return " (one sample spacing above its max_mass = " +
           slosh::detail::format_value(t.max_mass()) +
           " kg, where the integrator's trial steps may reach)";
  return {};
}

/// The mass at which a table's parameters are evaluated: the liquid mass m inside the table;
/// beyond its ends a smooth saturation, m_end -+ s tanh(|m - m_end| / s) with s one sample
/// spacing (C1 at the ends, the end cubics continued at most one spacing). The integrator's
/// trial steps may overshoot the burn-out mass (even below zero for long steps) before the
/// burn-out event stops the run at the residual, which lies inside the table; the right-hand
/// side stays smooth and valid there. A non-finite mass is a NumericalError naming `who` and
/// the time t [s].
inline double saturated_mass(const PropellantTable& table, double m, double t,
                             std::string_view who) {
  if (!std::isfinite(m)) {
    throw NumericalError(std::string(who)
                             .append(": the liquid mass is ")
                             .append(slosh::detail::format_value(m))
                             .append(" at t = ")
                             .append(slosh::detail::format_value(t))
                             .append(" s"));
  }
  const double lo = table.min_mass(), hi = table.max_mass(), sp = table.spacing();
  if (m < lo) return lo - sp * std::tanh((lo - m) / sp);
  if (m > hi) return hi + sp * std::tanh((m - hi) / sp);
  return m;
}
}  // namespace detail

/// The vehicle with its propellant depleting (docs/theory.md section 11): the dry vehicle
/// `dry` (RigidBody: m, I, thrust F, h1, h2, its mass centre relative to the tank centre), the
/// tank's liquid described by a PropellantTable, the tank bottom at body x = x_bottom, and the
/// flow q(t). State: the vehicle's [v_x, v_z, theta, theta_dot, eta, eta_dot] and the liquid
/// mass m_F [kg] last; m_F_dot = -q(t).
///
/// At every instant the fuel is the tank's equivalent model at m_F (slosh masses, springs or
/// pendulums, fixed mass and inertia, all relative to the tank) and the springs follow the
/// axial acceleration a = F / (m + m_F) (k_n = m_n lambda_n a); the equations of motion are the
/// constant-mass ones with these parameters (the propellant leaves each equivalent body with
/// that body's velocity) plus, when DepletionOptions::jet_damping, the reaction of the draining
/// stream from the free surface to the nozzle. With q = 0 it is the Vehicle of vehicle_at(m_F)
/// to rounding. Policies written for the vehicle's state run on it through OnDepletingVehicle.
///
/// The AD Jacobian of a closed loop over this plant treats the fuel parameters as constants
/// within an evaluation (the d/d m_F column is zero): a slow coupling that CVODE's Newton
/// iteration tolerates.
///
/// @tparam Element a TankElement (MassSpringElement, PendulumElement or a user kind with the
/// tank hooks). @tparam N slosh modes (the table's
/// first N), or Eigen::Dynamic for all of them.
template <class Element, int N = Eigen::Dynamic>
class DepletingVehicle {
  static_assert(TankElement<Element>,
                "DepletingVehicle: Element must be a TankElement (an element kind with the tank "
                "hook from_equivalent_mode, e.g. MassSpringElement or PendulumElement)");
  static constexpr bool kFixedRequired = Element::kRequiresFixedMass;

 public:
  using ElementKind = Element;
  using VehicleType = Vehicle<Element, N>;
  using Parameters = typename Element::Parameters;
  static constexpr int kModes = N;
  static constexpr int kCoordinates = N == Eigen::Dynamic ? Eigen::Dynamic : N * Element::kDof;
  static constexpr int kStates =
      N == Eigen::Dynamic ? Eigen::Dynamic : Planar::kRigidStates + 2 * kCoordinates + 1;

  /// @param dry  the vehicle without its propellant (validated; F is the thrust).
  /// @param table the liquid's equivalent model over the liquid mass.
  /// @param flow the propellant flow.
  /// @param x_bottom body x of the tank bottom [m] (the tank centre, the origin, at 0).
  /// Throws std::invalid_argument naming the field before any computation.
  DepletingVehicle(const RigidBody& dry, PropellantTable table, PropellantFlow flow,
                   double x_bottom, DepletionOptions options = {})
      : body_(dry),
        table_(std::move(table)),
        flow_(std::move(flow)),
        x_bottom_(x_bottom),
        options_(std::move(options)) {
    validate(body_);
    if (Element::kParametersFollowAcceleration && !(body_.F > 0.0))
      throw_invalid("RigidBody.F", body_.F,
                    "must be > 0 for a DepletingVehicle of an element kind whose parameters follow "
                    "the axial acceleration (mass-spring: its springs are k_n = m_n lambda_n a "
                    "with a = F / (m + m_F); use pendulums for a coasting vehicle)");
    require_plausible_length("DepletingVehicle.x_bottom", x_bottom);
    const int available = table_.mode_count();
    modes_ = N == Eigen::Dynamic ? available : N;
    if (modes_ > available)
      throw_invalid("DepletingVehicle: table modes", available,
                    "must be >= the template parameter N = " + std::to_string(N));
    if (std::isnan(options_.residual_mass))
      options_.residual_mass = table_.min_mass() + table_.spacing();
    require_finite("DepletionOptions.residual_mass", options_.residual_mass);
    if (!(options_.residual_mass >= table_.min_mass() &&
          options_.residual_mass < table_.max_mass()))
      throw_invalid("DepletionOptions.residual_mass", options_.residual_mass,
                    "must lie in the table's range [" +
                        slosh::detail::format_value(table_.min_mass()) + ", " +
                        slosh::detail::format_value(table_.max_mass()) + ") kg");
    if (options_.zeta.size() > 1 && static_cast<int>(options_.zeta.size()) != modes_)
      throw_invalid("DepletionOptions.zeta.size()", static_cast<double>(options_.zeta.size()),
                    "must be 0, 1 or the number of modes " + std::to_string(modes_));
    for (std::size_t k = 0; k < options_.zeta.size(); ++k)
      require_non_negative(indexed("DepletionOptions.zeta", static_cast<long>(k)),
                           options_.zeta[k]);
    // Every sample of the table must give a valid vehicle (the checked constructor names the
    // field); between samples the hot path checks the few conditions that can fail.
    // (From one spacing below the table to one above: model_mass() reaches that far.)
    // A refusal names the liquid mass and the table (the bare vehicle message, e.g.
    // "modes[0].m = -184: must be > 0", names neither).
    for (double m = table_.min_mass() - table_.spacing();
         m <= table_.max_mass() + 1.5 * table_.spacing(); m += table_.spacing()) {
      const double mm = std::min(m, table_.max_mass() + table_.spacing());
      try {
        const Parts p = parts(mm);
        (void)VehicleType(p.body, p.fixed,
                          std::span<const Parameters>(p.modes.data(), p.modes.size()),
                          kFixedRequired);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(
            "DepletingVehicle: the propellant table's model at the liquid mass m_F = " +
            slosh::detail::format_value(mm) + " kg" + detail::beyond_table_note(table_, mm) +
            " gives no valid vehicle: " + e.what() +
            "; sample the table more finely (its spacing is " +
            slosh::detail::format_value(table_.spacing()) + " kg)");
      }
    }
  }

  Eigen::Index mode_count() const { return modes_; }
  /// Number of slosh coordinates (kDof per mode).
  Eigen::Index coordinate_count() const { return Element::kDof * mode_count(); }
  /// 4 + 2 nq + 1.
  Eigen::Index state_size() const { return Planar::kRigidStates + 2 * coordinate_count() + 1; }
  /// Index of the liquid mass in the state.
  Eigen::Index mass_index() const { return Planar::kRigidStates + 2 * coordinate_count(); }
  const RigidBody& dry_body() const { return body_; }
  const PropellantTable& table() const { return table_; }
  const PropellantFlow& flow() const { return flow_; }
  double x_bottom() const { return x_bottom_; }
  const DepletionOptions& options() const { return options_; }
  /// The burn-out mass [kg] (DepletionOptions::residual_mass).
  double residual_mass() const { return options_.residual_mass; }

  using SpaceType = typename VehicleType::SpaceType;
  /// The plant's inputs: those of the vehicle.
  template <class S>
  using Input = Inputs<S>;
  /// The vehicle's layout, then the extra state `propellant_mass` [kg].
  StateLayout<SpaceType> layout() const {
    return vehicle_at(table_.max_mass()).layout().with_extra({"propellant_mass"});
  }
  /// The vehicle's columns and "propellant_mass" [kg].
  std::vector<std::string> state_names() const { return layout().names(); }
  /// The inputs the vehicle feels: the command.
  template <class DX, class S>
  Inputs<S> actual_inputs(const Eigen::MatrixBase<DX>& /*x*/, const Inputs<S>& cmd) const {
    return cmd;
  }

  /// The initial state: the vehicle's state x0 (4 + 2N entries) and the liquid mass m_F0 [kg].
  Eigen::VectorXd initial_state(const Eigen::VectorXd& x0, double liquid_mass) const {
    if (x0.size() != state_size() - 1)
      throw_invalid(
          "x0.size()", static_cast<double>(x0.size()),
          "must equal the vehicle's state size 4 + 2N = " + std::to_string(state_size() - 1));
    check_mass("liquid_mass", liquid_mass);
    Eigen::VectorXd x(state_size());
    x << x0, liquid_mass;
    return x;
  }

  template <class D>
  void check_state(const Eigen::MatrixBase<D>& x, std::string_view what = "state") const {
    if (x.size() != state_size())
      throw_invalid(std::string(what) + ".size()", static_cast<double>(x.size()),
                    "must equal 4 + 2N + 1 = " + std::to_string(state_size()) +
                        " (the vehicle's state and the liquid mass)");
    for (Eigen::Index i = 0; i < x.size(); ++i)
      require_finite(indexed(what, static_cast<long>(i)), scalar_value(x(i)));
    check_mass(std::string(what) + "[" + std::to_string(mass_index()) + "] (liquid mass)",
               scalar_value(x(mass_index())));
  }

  /// The constant-mass vehicle at liquid mass m [kg]: the dry body (with the fixed part's
  /// inertia I_0 added to its own, so that a negative potential-flow I_0 stays valid) and the
  /// tank's equivalent model at m, the springs at a = F / (m_dry + m). Validated.
  VehicleType vehicle_at(double m) const {
    check_mass("liquid mass", m);
    const Parts p = parts(m);
    return VehicleType(p.body, p.fixed, std::span<const Parameters>(p.modes.data(), p.modes.size()),
                       kFixedRequired);
  }

  /// Mass properties at liquid mass m with the slosh masses at rest.
  MassProperties mass_properties(double m) const { return rest_mass_properties(vehicle_at(m)); }

  /// Generalized jet-damping forces on (v_x, v_z, theta_dot) at pitch rate w [rad/s], flow q
  /// [kg/s] and liquid mass m: the Coriolis reaction of the stream q draining along the axis
  /// from the free surface x_s = x_bottom + h(m) to the nozzle exit x_e = -(h1 + h2),
  /// (0, -2 q w (x_s - x_e), q w (x_s^2 - x_e^2)) (docs/theory.md section 11).
  template <class S>
  Eigen::Matrix<S, 3, 1> jet_damping_forces(const S& w, double q, double m) const {
    Eigen::Matrix<S, 3, 1> tau;
    const double xs =
        x_bottom_ + table_.height(std::clamp(m, table_.min_mass(), table_.max_mass()));
    const double xe = -(body_.h1 + body_.h2);
    tau << w * 0.0, -2.0 * q * (xs - xe) * w, q * (xs * xs - xe * xe) * w;
    if (!options_.jet_damping) tau.setConstant(w * 0.0);
    return tau;
  }

  /// The state derivative at time t [s] under inputs u.
  template <class DX, class DXd>
  void derivative(double t, const Eigen::MatrixBase<DX>& x, const Inputs<typename DX::Scalar>& u,
                  const Eigen::MatrixBase<DXd>& xdot_out) const {
    using S = typename DX::Scalar;
    auto& xdot = const_cast<Eigen::MatrixBase<DXd>&>(xdot_out);  // Eigen's documented idiom
    const Eigen::Index n = state_size() - 1;
    const double m = model_mass(scalar_value(x(n)), t);
    const double q = flow_.rate(t);
    const Parts p = parts(m);
    const VehicleType v(
        slosh::detail::kTrusted, p.body,
        Fuel<Element, N>(slosh::detail::kTrusted, p.fixed,
                         std::span<const Parameters>(p.modes.data(), p.modes.size())));
    auto xv = x.head(n);
    VehicleTerms<S, N> terms;
    v.compute(xv, terms);
    const Eigen::Matrix<S, 3, 1> tau =
        v.input_forces(u) + jet_damping_forces(S(x(Planar::kThetaDot)), q, m);
    const Eigen::Matrix<S, 3, 1> r = slosh::detail::solve_spd3(terms.S, (terms.c + tau).eval());
    v.derivative_for_accelerations(terms, xv, r, xdot.head(n));
    v.check_finite(xv, u, xdot.head(n));
    xdot(n) = x(n) * 0.0 - q;
  }

  /// Mechanical energy [J] of the vehicle at its current liquid mass (vehicle_at(m_F).energy).
  template <class DX>
  typename DX::Scalar energy(const Eigen::MatrixBase<DX>& x) const {
    check_size(x.size());
    const Eigen::Index n = state_size() - 1;
    const double m = model_mass(scalar_value(x(n)), std::numeric_limits<double>::quiet_NaN());
    return vehicle_at_unchecked(m).energy(x.head(n));
  }

  /// dE/dt [W] at time t under u: the constant-mass power of thrust, moment and dampers, the
  /// jet damping's, and the explicit rate (dE/dm_F) m_F_dot of the parameters (the energy that
  /// the leaving propellant carries; central difference in m_F).
  template <class DX>
  double power(double t, const Eigen::MatrixBase<DX>& x, const Inputs<double>& u) const {
    check_size(x.size());
    const Eigen::Index n = state_size() - 1;
    const double raw = x(n), m = model_mass(raw, t), q = flow_.rate(t);
    const VehicleType v = vehicle_at_unchecked(m);
    const auto xv = x.head(n);
    const Eigen::Vector3d nu(xv(Planar::kVx), xv(Planar::kVz), xv(Planar::kThetaDot));
    double p = v.power(xv, u) + jet_damping_forces(xv(Planar::kThetaDot), q, m).dot(nu);
    if (q > 0.0) {
      // d/dm_F of E at the parameters' mass model_mass(m_F) (chain rule included).
      const double dm = 1e-6 * std::max(std::abs(raw), 1.0);
      const double e_hi = vehicle_at_unchecked(model_mass(raw + dm, t)).energy(xv);
      const double e_lo = vehicle_at_unchecked(model_mass(raw - dm, t)).energy(xv);
      p -= q * (e_hi - e_lo) / (2.0 * dm);
    }
    return p;
  }

  /// The burn-out event g(t, x) = m_F - residual_mass (a BurnoutEvent): the run ends when the
  /// usable propellant is gone. The closed loop adds it itself when the events it is given do
  /// not hold it (required_events()), so a run cannot fly past burn-out; passing it in
  /// SimulationOptions::events places it at a chosen index of Trajectory::root_events.
  EventFunction burnout_event() const { return BurnoutEvent{residual_mass(), mass_index()}; }

  /// The events every run of this plant needs (issue #26): the burn-out event, unless `given`
  /// holds it already (a BurnoutEvent of this residual and state index). ClosedLoop appends
  /// them to its events and simulate() refuses `cvode.stop_at_root = false`: without them a run
  /// would go on past the table with a negative liquid mass.
  std::vector<EventFunction> required_events(const std::vector<EventFunction>& given) const {
    const BurnoutEvent mine{residual_mass(), mass_index()};
    for (const EventFunction& e : given)
      if (const auto* b = e.template target<BurnoutEvent>(); b != nullptr && *b == mine) return {};
    return {EventFunction(mine)};
  }

  /// The vehicle's part of a state (every entry but the liquid mass), for policies.
  template <class D>
  auto vehicle_state(const Eigen::MatrixBase<D>& x) const {
    return x.head(state_size() - 1);
  }

 private:
  struct Parts {
    RigidBody body;
    FixedMass fixed;
    std::conditional_t<N == Eigen::Dynamic, std::vector<Parameters>,
                       std::array<Parameters, (N > 0 ? N : 1)>>
        modes;
  };

  // The vehicle's parameters at liquid mass m (no validation, no allocation for fixed N).
  Parts parts(double m) const {
    Parts p;
    const LiquidAtMass l = table_.liquid(m);
    p.body = body_;
    p.body.I = body_.I + l.fixed_inertia;
    p.fixed = FixedMass{l.fixed_mass, 0.0, x_bottom_ + l.fixed_position};
    const double a = body_.F / (body_.m + m);
    if constexpr (N == Eigen::Dynamic) p.modes.resize(static_cast<std::size_t>(modes_));
    // Modes beyond the retained N are added to the fixed part with their mass and first moment.
    for (int n = modes_; n < table_.mode_count(); ++n) {
      const ModeAtMass md = table_.mode(n, m);
      const double m0 = p.fixed.m0 + md.mass;
      p.fixed.L0 = (p.fixed.m0 * p.fixed.L0 + md.mass * (x_bottom_ + md.position)) / m0;
      p.fixed.m0 = m0;
    }
    for (int n = 0; n < modes_; ++n)
      p.modes[static_cast<std::size_t>(n)] = Element::from_equivalent_mode(
          detail::equivalent_mode_at(table_, n, m, a, x_bottom_, options_.zeta));
    return p;
  }

  VehicleType vehicle_at_unchecked(double m) const {
    const Parts p = parts(m);
    return VehicleType(
        slosh::detail::kTrusted, p.body,
        Fuel<Element, N>(slosh::detail::kTrusted, p.fixed,
                         std::span<const Parameters>(p.modes.data(), p.modes.size())));
  }

  void check_size(Eigen::Index size) const {
    if (size != state_size())
      throw_invalid("DepletingVehicle: x.size()", static_cast<double>(size),
                    "must equal 4 + 2N + 1 = " + std::to_string(state_size()));
  }
  void check_mass(std::string_view what, double m) const {
    require_finite(what, m);
    if (!(m >= table_.min_mass() && m <= table_.max_mass()))
      throw_invalid(what, m,
                    "must lie in the propellant table's range [" +
                        slosh::detail::format_value(table_.min_mass()) + ", " +
                        slosh::detail::format_value(table_.max_mass()) + "] kg");
  }
  // The mass at which the fuel parameters are evaluated (detail::saturated_mass; every closed
  // loop has the burn-out event: required_events()).
  double model_mass(double m, double t) const {
    return detail::saturated_mass(table_, m, t, "DepletingVehicle");
  }

  RigidBody body_;
  PropellantTable table_;
  PropellantFlow flow_;
  double x_bottom_ = 0.0;
  DepletionOptions options_;
  int modes_ = 0;
};

/// A policy written for the vehicle's state (4 + 2N entries), flown on a DepletingVehicle: it
/// sees every state but the liquid mass (template over the state when the policy is).
template <class Element, int N, class P>
class OnDepletingVehicle {
 public:
  /// Its samples say when a limit acted only if the wrapped policy's do (reports_limits()).
  static constexpr bool kReportsLimits = reports_limits<P>();

  OnDepletingVehicle(const DepletingVehicle<Element, N>& plant, const P& policy)
      : plant_(&plant), policy_(policy) {}
  /// Constrained to what the policy accepts (PolicyFor the vehicle's part of the state): an
  /// adapter of a policy written for double states only is not differentiable either.
  template <class D>
  requires PolicyFor<P, decltype(std::declval<const Eigen::MatrixBase<D>&>().head(0))>
  auto operator()(double t, const Eigen::MatrixBase<D>& x) const {
    return policy_(t, plant_->vehicle_state(x));
  }
  /// The wrapped policy's report (limits, feasibility, its columns) when it has one.
  PolicySample report(double t, const Eigen::VectorXd& x) const requires ReportingPolicy<P> {
    return policy_.report(t, Eigen::VectorXd(plant_->vehicle_state(x)));
  }
  std::vector<std::string> extra_names() const requires ReportingPolicy<P> {
    return policy_.extra_names();
  }
  const P& policy() const { return policy_; }

 private:
  const DepletingVehicle<Element, N>* plant_;
  P policy_;
};

/// How a depleting run ended.
struct DepletionStatus {
  bool burned_out = false;  ///< the burn-out event stopped the run
  double burnout_time = std::numeric_limits<double>::quiet_NaN();  ///< [s] (NaN if not)
  double initial_mass = 0.0;  ///< liquid mass at the first sample [kg]
  double final_mass = 0.0;    ///< at the last sample [kg]
  double final_time = 0.0;    ///< last sample [s]
  /// The run went on below the table's min_mass: the fuel parameters were held at their values
  /// there. (simulate() stops every run at burn-out, DepletingVehicle::required_events(); a run
  /// integrated some other way may still get there.)
  bool left_table = false;
};

/// The status of a trajectory of `plant`. Its burn-out event is events[event_index]; with the
/// default -1, wherever it is (given in SimulationOptions::events or appended by the closed
/// loop, DepletingVehicle::required_events()): the first root event whose sample has the
/// liquid mass at the residual (to 1e-6 kg plus 1e-9 of the residual).
template <class Element, int N, class Traj>
DepletionStatus depletion_status(const DepletingVehicle<Element, N>& plant, const Traj& traj,
                                 int event_index = -1) {
  DepletionStatus s;
  if (traj.t.empty()) return s;
  const Eigen::Index i = plant.mass_index();
  s.initial_mass = traj.x.front()(i);
  s.final_mass = traj.x.back()(i);
  s.final_time = traj.t.back();
  for (const auto& x : traj.x) s.left_table = s.left_table || x(i) < plant.table().min_mass();
  const double residual = plant.residual_mass();
  const double tol = 1e-6 + 1e-9 * std::abs(residual);
  const auto at_residual = [&](double t) {
    for (std::size_t k = traj.t.size(); k-- > 0;)
      if (traj.t[k] == t) return std::abs(traj.x[k](i) - residual) <= tol;
    return false;
  };
  for (const auto& e : traj.root_events) {
    bool fired = false;
    if (event_index >= 0) {
      const auto k = static_cast<std::size_t>(event_index);
      fired = k < e.directions.size() && e.directions[k] != 0;
    } else {
      for (const int d : e.directions) fired = fired || d != 0;
      fired = fired && at_residual(e.t);
    }
    if (fired && !s.burned_out) {
      s.burned_out = true;
      s.burnout_time = e.t;
    }
  }
  return s;
}

static_assert(Plant<DepletingVehicle<MassSpringElement, 2>>);

}  // namespace slosh::tanks
