// SPDX-License-Identifier: MIT
// Closed-loop CVODE runs of the spatial vehicle: trajectory, inputs, energy balance, quaternion
// norm error and each element's excursion against its validity bound.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/core/errors.hpp"
#include "slosh/cvode/options.hpp"
#include "slosh/cvode/stepper.hpp"
#include "slosh/ode/integrate.hpp"
#include "slosh/ode/result.hpp"
#include "slosh/spatial/depletion.hpp"
#include "slosh/spatial/plant.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// Options of simulate().
struct SimulationOptions {
  CvodeOptions cvode{};  ///< integrator options; cvode.stop_time must be set
  /// Validity bound of the spherical pendulums' swing angle arccos(cos psi cos phi) [rad];
  /// samples beyond it are flagged. Default infinity (no check).
  double swing_bound = std::numeric_limits<double>::infinity();
  /// Validity bound of the spring-masses' lateral displacement |(s_z, s_y)| [m]. Default
  /// infinity (no check).
  double displacement_bound = std::numeric_limits<double>::infinity();
  /// Integrate the work of thrust, moment and dampers and report the energy balance
  /// (Trajectory::energy_residual). Default true.
  bool energy_balance = true;
};

/// A spatial run: the trajectory (states; outputs delta_p, delta_y, M_x, M_y, M_z per sample;
/// energy balance; statistics) and the spatial diagnostics.
struct Run {
  Trajectory trajectory;
  /// max over the samples of | |q| - 1 | (the quaternion is integrated as four states and
  /// normalized wherever it is used; this is how far the integration let it drift).
  double max_quaternion_norm_error = 0.0;
  /// Largest excursion of each element over the run (Vehicle::excursion: swing angle [rad] or
  /// displacement [m]).
  std::vector<double> max_excursion;
  /// Per sample: some element beyond its bound (SimulationOptions::swing_bound,
  /// displacement_bound).
  std::vector<bool> out_of_bounds;
  /// First time an element left its bound [s]; NaN when none did.
  double first_out_of_bounds_time = std::numeric_limits<double>::quiet_NaN();
  /// A DepletingVehicle's run: the draining tank whose burn-out event ended it (its index in
  /// DepletingVehicle::tanks(); the lowest when several burn out at the same instant); -1 when
  /// none did (and for a constant-mass Vehicle).
  Eigen::Index burned_out_tank = -1;
};

/// A spatial policy: the inputs at (t, x). Every callable of this shape converts to it.
using Policy = std::function<Inputs<double>(double, const Eigen::Ref<const Eigen::VectorXd>&)>;

namespace detail {

/// The closed loop as an OdeProblem: x' = f(t, x, policy(t, x)), with the power as a
/// quadrature and, for a DepletingVehicle, its burn-out events as roots.
template <class Plant, class P>
struct ClosedLoopProblem {
  const Plant* vehicle;
  const P* policy;
  bool energy = true;

  Eigen::Index size() const { return vehicle->state_size(); }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    plant_rhs(*vehicle, t, x, Inputs<double>((*policy)(t, x)), xdot);
  }
  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot,
           Eigen::Ref<Eigen::VectorXd> q) const {
    const Inputs<double> u = (*policy)(t, x);
    plant_rhs(*vehicle, t, x, u, xdot);
    if (q.size() > 0) q(0) = plant_power(*vehicle, t, x, u);
  }
  int num_quadratures() const { return energy ? 1 : 0; }
  void quadrature(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                  Eigen::Ref<Eigen::VectorXd> q) const {
    q(0) = plant_power(*vehicle, t, x, (*policy)(t, x));
  }
  // The work's error test as the planar closed loop's (ode/closed_loop.hpp): 1 kJ absolute.
  static double quadrature_atol() { return 1e3; }
  static double quadrature_rtol_factor() { return 1e3; }

  // Burn-out: g_i = m_F_i - residual_i, one per draining tank.
  int num_roots() const requires DepletingPlant<Plant> {
    return static_cast<int>(vehicle->tank_count());
  }
  void roots(double /*t*/, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> g) const requires DepletingPlant<Plant> {
    for (Eigen::Index i = 0; i < vehicle->tank_count(); ++i)
      g(i) = x(vehicle->mass_index(i)) - vehicle->residual_mass(i);
  }
};

}  // namespace detail

namespace detail {
/// A depleting plant's run must end at burn-out and start before it.
template <class Plant>
void check_depleting_start(const Plant& vehicle, const Eigen::VectorXd& x0,
                           const SimulationOptions& options) {
  if (!options.cvode.stop_at_root)
    throw_invalid("SimulationOptions.cvode.stop_at_root", 0.0,
                  "must be true for a DepletingVehicle (or a plant wrapping one): a run must end "
                  "at burn-out (beyond it "
                  "the liquid mass leaves its propellant table)");
  vehicle.check_state(x0, "x0");
  for (Eigen::Index i = 0; i < vehicle.tank_count(); ++i) {
    const Eigen::Index k = vehicle.mass_index(i);
    if (!(x0(k) > vehicle.residual_mass(i)))
      throw_invalid("x0[" + std::to_string(k) + "] (m_F of tank " +
                        vehicle.tanks()[static_cast<std::size_t>(i)].name + ")",
                    x0(k),
                    "must be > the tank's residual mass " +
                        slosh::detail::format_value(vehicle.residual_mass(i)) +
                        " kg: the run ends at burn-out, which this state has passed");
  }
}

template <class Plant>
Run simulate_plant(const Plant& vehicle, const Policy& policy, const Eigen::VectorXd& x0,
                   const SimulationOptions& options) {
  if (!policy) throw std::invalid_argument("spatial::simulate: the policy is empty");

  vehicle.check_state(x0, "x0");
  if (!(options.swing_bound > 0.0))
    throw_invalid("SimulationOptions.swing_bound", options.swing_bound, "must be > 0");
  if (!(options.displacement_bound > 0.0))
    throw_invalid("SimulationOptions.displacement_bound", options.displacement_bound,
                  "must be > 0");
  ClosedLoopProblem<Plant, Policy> problem{&vehicle, &policy, options.energy_balance};
  Cvode<ClosedLoopProblem<Plant, Policy>> cvode(problem, 0.0, x0, options.cvode);
  Run run;
  Trajectory& traj = run.trajectory;
  traj.names = vehicle.state_names();
  traj.output_names = {"delta_p", "delta_y", "M_x", "M_y", "M_z"};
  // A plant with a servo (RateLimitedGimbal): the outputs are the inputs the vehicle feels,
  // followed by the commanded angles.
  constexpr bool kCommands = requires { vehicle.command_names(); };
  if constexpr (kCommands)
    for (const std::string& c : vehicle.command_names()) traj.output_names.push_back(c);
  traj.limits_reported = false;
  run.max_excursion.assign(static_cast<std::size_t>(vehicle.element_count()), 0.0);
  EnergyBalance& balance = traj.energy_balance;
  balance.available = options.energy_balance;
  if (!options.energy_balance) balance.note = "off (SimulationOptions::energy_balance = false)";
  double scale = 0.0;
  auto record = [&](double t, const Eigen::VectorXd& x) {
    const Inputs<double> u = policy(t, x);
    const Inputs<double> felt = plant_applied_inputs(vehicle, x, u);
    Eigen::VectorXd out(traj.output_names.size());
    out.head<5>() << felt.delta_p, felt.delta_y, felt.M(0), felt.M(1), felt.M(2);
    if constexpr (kCommands) out.tail<2>() << u.delta_p, u.delta_y;
    if (!out.allFinite())
      throw NumericalError(
          "the policy returned non-finite inputs at t = " + slosh::detail::format_value(t) + " s");
    if (balance.available)
      slosh::detail::record_energy_balance(traj, scale, vehicle.energy(x), cvode.quadratures()(0));
    run.max_quaternion_norm_error =
        std::max(run.max_quaternion_norm_error, std::abs(x.segment<4>(Spatial::kQ).norm() - 1.0));
    bool out_of_bounds = false;
    for (Eigen::Index k = 0; k < vehicle.element_count(); ++k) {
      const double e = vehicle.excursion(x, k);
      auto& m = run.max_excursion[static_cast<std::size_t>(k)];
      m = std::max(m, e);
      const double bound = vehicle.element(k).kind == ElementKind::SphericalPendulum
                               ? options.swing_bound
                               : options.displacement_bound;
      out_of_bounds = out_of_bounds || e > bound;
    }
    if (out_of_bounds && std::isnan(run.first_out_of_bounds_time)) run.first_out_of_bounds_time = t;
    run.out_of_bounds.push_back(out_of_bounds);
    traj.t.push_back(t);
    traj.x.push_back(x);
    traj.outputs.push_back(std::move(out));
  };
  slosh::detail::integrate_into(cvode, traj, record);
  if constexpr (DepletingPlant<Plant>) {
    if (!traj.root_events.empty()) {
      const auto& found = traj.root_events.front().directions;
      for (std::size_t k = 0; k < found.size(); ++k)
        if (found[k] != 0) {
          run.burned_out_tank = static_cast<Eigen::Index>(k);
          break;
        }
    }
  }
  return run;
}
}  // namespace detail

/// Simulates `vehicle` under `policy` from x0 at t = 0 to options.cvode.stop_time with CVODE
/// (difference-quotient Jacobian). The policy is type-erased (one std::function call per
/// right-hand side, about 2 ns against the vehicle's 250-500 ns), so the integrator is compiled
/// once per program, not once per policy type.
/// @throws std::invalid_argument for a bad x0 or bad options (naming the field);
///         IntegrationFailure with the partial trajectory when CVODE fails (the SUNDIALS flag
///         and the time), including a pendulum whose solution reaches the chart's limit
///         (CV_REPTD_RHSFUNC_ERR or CV_RHSFUNC_FAIL, the RecoverableError nested: trial states
///         beyond it only make CVODE retry with smaller steps) or a non-finite right-hand side.
inline Run simulate_policy(const Vehicle& vehicle, const Policy& policy, const Eigen::VectorXd& x0,
                           const SimulationOptions& options) {
  return detail::simulate_plant(vehicle, policy, x0, options);
}

/// simulate_policy() for a vehicle whose propellant depletes: the state carries the liquid
/// masses (the policy sees them too), the energy balance counts the energy the leaving
/// propellant carries (DepletingVehicle::power), and the run ends at the first tank's burn-out
/// (Run::burned_out_tank; options.cvode.stop_at_root must be true).
inline Run simulate_policy(const DepletingVehicle& vehicle, const Policy& policy,
                           const Eigen::VectorXd& x0, const SimulationOptions& options) {
  detail::check_depleting_start(vehicle, x0, options);
  return detail::simulate_plant(vehicle, policy, x0, options);
}

/// simulate_policy() for a plant that wraps a Vehicle or a DepletingVehicle (`Plant::
/// InnerPlant`: the PID's WithAttitudeIntegral, the servo RateLimitedGimbal, or one wrapping
/// the other). A template, so that a unit that includes a wrapper's header without flying it
/// does not compile its CVODE stepper. A wrapper of a depleting vehicle ends at burn-out as the
/// vehicle does.
template <class Plant>
requires requires { typename Plant::InnerPlant; }
Run simulate_policy(const Plant& plant, const Policy& policy, const Eigen::VectorXd& x0,
                    const SimulationOptions& options) {
  if constexpr (DepletingPlant<Plant>) detail::check_depleting_start(plant, x0, options);
  return detail::simulate_plant(plant, policy, x0, options);
}

/// simulate_policy() for any callable `policy(double t, const Eigen::Ref<const
/// Eigen::VectorXd>& x) -> Inputs<double>` (a lambda, a functor; held by reference for the run),
/// on any plant simulate_policy() takes (Vehicle, DepletingVehicle, and the plants wrapping
/// them: WithAttitudeIntegral, RateLimitedGimbal).
template <class Plant, class P>
requires requires(const Plant& v, const Policy& p, const Eigen::VectorXd& x,
                  const SimulationOptions& o) {
  simulate_policy(v, p, x, o);
}
Run simulate(const Plant& vehicle, const P& policy, const Eigen::VectorXd& x0,
             const SimulationOptions& options) {
  static_assert(std::is_invocable_r_v<Inputs<double>, const P&, double,
                                      const Eigen::Ref<const Eigen::VectorXd>&>,
                "slosh::spatial::simulate: a policy is a callable `policy(double t, const "
                "Eigen::Ref<const Eigen::VectorXd>& x)` returning slosh::spatial::Inputs<double>");
  if constexpr (std::is_same_v<P, Policy>) {
    return simulate_policy(vehicle, policy, x0, options);
  } else {
    return simulate_policy(vehicle, Policy(std::cref(policy)), x0, options);
  }
}

}  // namespace slosh::spatial
