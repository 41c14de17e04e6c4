// SPDX-License-Identifier: MIT
// Ready-made campaign scenarios: the Vega AVUM cases of the thesis as a user would disperse
// them. Each flies the controller designed on the nominal vehicle (the controller's model does
// not know the dispersions) on a plant built from the run's parameter values, with the
// actuator errors (ActuatorErrors) between them:
//   mass_spring_lyapunov_scenario<N>: N mass-spring modes (Table 3.1 for N = 2, 3.2 for N = 4),
//     the corrected Lyapunov law (3.42)-(3.43) with the limited tuning of the examples, through
//     ExactInversion with the gimbal and moment limits (OnLimit::kSaturate), on the physical plant;
//   pendulum_lqr_scenario: Table 4.1, the section 4.2.1 LQR designed on the nominal vehicle,
//     through Limited with the same limits.
// Parameter names (SI units; indices 0-based):
//   body.m, body.I, body.F, body.h1, body.h2            rigid body (RigidBody)
//   fixed.m0, fixed.I0, fixed.L0                         fixed fuel mass (mass-spring only)
//   modes[n].m, modes[n].omega, modes[n].zeta, modes[n].L, modes[n].I
//       mass-spring mode n: mass, natural frequency sqrt(k/m) [rad/s], damping ratio
//       c / (2 sqrt(k m)); the spring k = m omega^2 and damper c = 2 zeta sqrt(k m) follow
//   pendulums[n].m, pendulums[n].I, pendulums[n].a, pendulums[n].b, pendulums[n].epsilon
//   tank.damping_scale [1] (nominal 1, >= 0): factor on every slosh damper of the tank, applied
//     after the per-mode values: c and c_amplitude of every mode (c from modes[n].zeta),
//     epsilon and epsilon_amplitude of every pendulum (scale_tank_damping)
//   x0.v_x, x0.v_z, x0.theta, x0.theta_dot, x0.eta[n], x0.eta_dot[n]   initial state
//   actuator.delta_bias [rad] (thrust misalignment), actuator.delta_scale, actuator.moment_bias
//     [N m], actuator.moment_scale (ActuatorErrorParameters); actuator.delta_max [rad],
//     actuator.moment_max [N m] (the limits)
//   controller.p1, controller.p2, controller.p3, controller.M1, controller.M2 (Lyapunov gains)
//   controller.gain_scale (LQR: the plant sees K scaled by it)
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/scenario_options.hpp"
#include "slosh/control/actuation.hpp"
#include "slosh/control/actuator_errors.hpp"
#include "slosh/control/limited.hpp"
#include "slosh/control/lqr_policy.hpp"
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/integrators/simulate.hpp"
#include "slosh/models/mass_spring.hpp"
#include "slosh/models/pendulum.hpp"
#include "slosh/models/presets.hpp"
#include "slosh/sample_models.hpp"

namespace slosh::campaign {

/// The name of the built-in scenarios' damping-scale parameter (one tank: one parameter).
inline constexpr const char* kDampingScale = "tank.damping_scale";

/// Multiplies every slosh damper of the tank by `scale` >= 0 (the damping uncertainty of a
/// campaign, docs/campaigns.md "Damping uncertainty"): c [N s/m] and c_amplitude [N s/m^1.5] of
/// every mass-spring mode. The frequencies, masses and everything else stay. scale = 1 leaves
/// the parameters untouched (nothing is multiplied).
/// @throws std::invalid_argument naming `field`, the value and the rule when scale is negative
///         or not finite.
inline void scale_tank_damping(MassSpringParameters& p, double scale,
                               std::string_view field = kDampingScale) {
  require_non_negative(field, scale);
  if (scale == 1.0) return;
  for (MassSpringMode& m : p.modes) {
    m.c *= scale;
    m.c_amplitude *= scale;
  }
}

/// As above for pendulums: epsilon [N m s/rad] and epsilon_amplitude [N m s/rad^1.5] of every
/// pendulum; amplitude_omega (a frequency) stays.
inline void scale_tank_damping(PendulumParameters& p, double scale,
                               std::string_view field = kDampingScale) {
  require_non_negative(field, scale);
  if (scale == 1.0) return;
  for (PendulumMode& m : p.pendulums) {
    m.epsilon *= scale;
    m.epsilon_amplitude *= scale;
  }
}

namespace detail {

/// Parameter list under construction: add() returns the index of the value in `values`.
struct ParameterList {
  std::vector<Parameter> items;
  std::size_t add(std::string name, double nominal, std::string unit, std::string description) {
    items.push_back({std::move(name), nominal, std::move(unit), std::move(description)});
    return items.size() - 1;
  }
};

inline std::string at(const char* group, std::size_t n, const char* field) {
  return std::string(group) + "[" + std::to_string(n) + "]." + field;
}

/// The damping-scale parameter of the built-in scenarios.
inline std::size_t add_damping_scale(ParameterList& l) {
  return l.add(kDampingScale, 1.0, "1",
               "factor on every slosh damper of the tank (wall and baffles)");
}

/// Indices of the body, initial state and actuator parameters shared by both scenarios.
struct CommonIndices {
  std::size_t body[5];
  std::vector<std::size_t> x0;
  std::size_t delta_bias, delta_scale, moment_bias, moment_scale, delta_max, moment_max;
};

inline CommonIndices add_common(ParameterList& l, const RigidBody& b, const Eigen::VectorXd& x0,
                                std::size_t modes, const char* eta_unit, const ScenarioOptions& o) {
  CommonIndices c;
  c.body[0] = l.add("body.m", b.m, "kg", "dry vehicle mass");
  c.body[1] = l.add("body.I", b.I, "kg m^2", "pitch inertia about the vehicle's mass centre");
  c.body[2] = l.add("body.F", b.F, "N", "thrust");
  c.body[3] = l.add("body.h1", b.h1, "m", "tank centre to vehicle mass centre");
  c.body[4] = l.add("body.h2", b.h2, "m", "vehicle mass centre to thruster");
  const char* names[] = {"x0.v_x", "x0.v_z", "x0.theta", "x0.theta_dot"};
  const char* units[] = {"m/s", "m/s", "rad", "rad/s"};
  for (int i = 0; i < 4; ++i) c.x0.push_back(l.add(names[i], x0(i), units[i], "initial state"));
  for (std::size_t n = 0; n < modes; ++n)
    c.x0.push_back(l.add("x0.eta[" + std::to_string(n) + "]",
                         x0(Planar::kRigidStates + static_cast<Eigen::Index>(n)), eta_unit,
                         "initial slosh coordinate"));
  for (std::size_t n = 0; n < modes; ++n)
    c.x0.push_back(l.add("x0.eta_dot[" + std::to_string(n) + "]",
                         x0(Planar::kRigidStates + static_cast<Eigen::Index>(modes + n)),
                         std::string(eta_unit) + "/s", "initial slosh rate"));
  c.delta_bias = l.add("actuator.delta_bias", 0.0, "rad", "thrust misalignment");
  c.delta_scale = l.add("actuator.delta_scale", 1.0, "1", "gimbal gain (1 + gain error)");
  c.moment_bias = l.add("actuator.moment_bias", 0.0, "N m", "pitching-moment bias");
  c.moment_scale = l.add("actuator.moment_scale", 1.0, "1", "pitching-moment gain");
  c.delta_max = l.add("actuator.delta_max", o.delta_max, "rad", "gimbal limit");
  c.moment_max = l.add("actuator.moment_max", o.moment_max, "N m", "moment limit");
  return c;
}

inline RigidBody body_of(const CommonIndices& c, std::span<const double> v) {
  return {v[c.body[0]], v[c.body[1]], v[c.body[2]], v[c.body[3]], v[c.body[4]]};
}

inline Eigen::VectorXd state_of(const CommonIndices& c, std::span<const double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(c.x0.size()));
  for (std::size_t i = 0; i < c.x0.size(); ++i) x(static_cast<Eigen::Index>(i)) = v[c.x0[i]];
  return x;
}

inline ActuatorErrorParameters errors_of(const CommonIndices& c, std::span<const double> v) {
  return {v[c.delta_bias], v[c.delta_scale], v[c.moment_bias], v[c.moment_scale]};
}

inline SimulationOptions simulation_of(const ScenarioOptions& o, double bound) {
  SimulationOptions s;
  s.cvode.rtol = o.rtol;
  s.cvode.atol = o.atol;
  s.cvode.stop_time = o.t_end;
  s.cvode.max_steps = o.max_steps;
  std::vector<double> t = scenario_output_times(o.t_end);
  t.erase(t.begin());  // the initial state is always the first sample
  s.cvode.output = OutputTimes{std::move(t)};
  s.slosh_bound = bound;
  s.energy_balance = o.energy_balance;
  return s;
}

}  // namespace detail

/// N mass-spring modes from `preset` under the corrected Lyapunov law with `gains` (default: the
/// examples' limited tuning, examples/mass_spring_lyapunov.hpp), through ExactInversion with the
/// limits and the actuator errors, on the physical plant. Slosh bound default 0.5 m.
template <int N>
Scenario mass_spring_lyapunov_scenario(const presets::Preset<MassSpringParameters>& preset,
                                       const MassSpringLyapunovGains& gains,
                                       const ScenarioOptions& o = {}, std::string name = {}) {
  validate(o);
  validate(gains);
  const MassSpringParameters& p = preset.parameters;
  if (static_cast<int>(p.modes.size()) != N)
    throw_invalid("mass_spring_lyapunov_scenario: preset modes",
                  static_cast<double>(p.modes.size()), "must equal N = " + std::to_string(N));
  auto nominal = std::make_shared<const MassSpringVehicle<N>>(make_vehicle<N>(p));
  detail::ParameterList l;
  const detail::CommonIndices c =
      detail::add_common(l, p.body, preset.x0, static_cast<std::size_t>(N), "m", o);
  const std::size_t fixed[3] = {l.add("fixed.m0", p.fixed.m0, "kg", "fixed fuel mass"),
                                l.add("fixed.I0", p.fixed.I0, "kg m^2", "its pitch inertia"),
                                l.add("fixed.L0", p.fixed.L0, "m", "its axial position")};
  std::vector<std::array<std::size_t, 5>> mode(N);
  for (std::size_t n = 0; n < static_cast<std::size_t>(N); ++n) {
    const MassSpringMode& m = p.modes[n];
    const double omega = std::sqrt(m.k / m.m);
    mode[n] = {
        l.add(detail::at("modes", n, "m"), m.m, "kg", "modal mass"),
        l.add(detail::at("modes", n, "omega"), omega, "rad/s", "natural frequency sqrt(k/m)"),
        l.add(detail::at("modes", n, "zeta"), m.c / (2.0 * std::sqrt(m.k * m.m)), "1",
              "damping ratio c / (2 sqrt(k m))"),
        l.add(detail::at("modes", n, "L"), m.L, "m", "axial position"),
        l.add(detail::at("modes", n, "I"), m.I, "kg m^2", "pitch inertia")};
  }
  const std::size_t damping = detail::add_damping_scale(l);
  // The preset's amplitude-dependent (baffle) dampers are carried at their nominal values; only
  // tank.damping_scale disperses them.
  std::array<double, N> c_amplitude{};
  for (std::size_t n = 0; n < static_cast<std::size_t>(N); ++n)
    c_amplitude[n] = p.modes[n].c_amplitude;
  const std::size_t g[5] = {l.add("controller.p1", gains.p1, "-", "Lyapunov gain p1"),
                            l.add("controller.p2", gains.p2, "-", "Lyapunov gain p2"),
                            l.add("controller.p3", gains.p3, "-", "Lyapunov gain p3"),
                            l.add("controller.M1", gains.M1, "1/s", "Lyapunov gain M1"),
                            l.add("controller.M2", gains.M2, "-", "Lyapunov gain M2")};
  Scenario s;
  s.name =
      name.empty() ? (N == 2 ? "two_mass_lyapunov" : std::to_string(N) + "_mass_lyapunov") : name;
  s.description = std::to_string(N) + " mass-spring modes (" + std::string(preset.source) +
                  "), corrected Lyapunov law, Actuated with limits, physical plant";
  s.parameters = l.items;
  s.modes = N;
  s.slosh_unit = "m";
  s.metrics.slosh_bound = std::isnan(o.slosh_bound) ? 0.5 : o.slosh_bound;
  s.envelope_times = scenario_output_times(o.t_end);
  const SimulationOptions sim = detail::simulation_of(o, s.metrics.slosh_bound);
  // The plant's parameters from the values; omega, zeta and the damping scale are checked by
  // their own names (the spring and damper they make would otherwise be blamed).
  const auto plant_of = [=](std::span<const double> v) {
    MassSpringParameters q;
    q.body = detail::body_of(c, v);
    q.fixed = {v[fixed[0]], v[fixed[1]], v[fixed[2]]};
    q.modes.resize(N);
    for (std::size_t n = 0; n < static_cast<std::size_t>(N); ++n) {
      const double m = v[mode[n][0]], omega = v[mode[n][1]], zeta = v[mode[n][2]];
      require_positive(detail::at("modes", n, "omega"), omega);
      require_non_negative(detail::at("modes", n, "zeta"), zeta);
      const double k = m * omega * omega;
      q.modes[n] = {
          m, k, 2.0 * zeta * std::sqrt(k * m), v[mode[n][3]], v[mode[n][4]], c_amplitude[n]};
    }
    scale_tank_damping(q, v[damping]);
    return q;
  };
  const auto gains_of = [=](std::span<const double> v) {
    const MassSpringLyapunovGains gv{v[g[0]], v[g[1]], v[g[2]], v[g[3]], v[g[4]]};
    validate(gv);
    return gv;
  };
  const SimulationOptions sim_check = tighter_tolerances(sim);
  s.validate = [=](std::span<const double> v) {
    (void)make_vehicle<N>(plant_of(v));
    (void)gains_of(v);
    validate(detail::errors_of(c, v));
    validate(ActuatorLimits{v[c.delta_max], v[c.moment_max]});
  };
  const auto fly = [=](std::span<const double> v, const SimulationOptions& so) {
    const MassSpringVehicle<N> plant = make_vehicle<N>(plant_of(v));
    const ActuatorErrors<ExactInversion<MassSpringVehicle<N>, MassSpringLyapunov>> policy(
        ExactInversion<MassSpringVehicle<N>, MassSpringLyapunov>(
            *nominal, MassSpringLyapunov(gains_of(v), MassSpringLaw::kCorrected),
            ActuatorLimits{v[c.delta_max], v[c.moment_max]}, OnLimit::kSaturate),
        detail::errors_of(c, v));
    return RunOutcome{simulate(plant, policy, detail::state_of(c, v), so), false};
  };
  s.run = [=](std::span<const double> v) { return fly(v, sim); };
  if (o.check_verdicts) s.check = [=](std::span<const double> v) { return fly(v, sim_check); };
  return s;
}

/// The AVUM two-mass case (Table 3.1) with the examples' limited Lyapunov tuning
/// {p1, p2, p3, M1, M2} = {8e-7, 50, 500, 1.5e-3, 300}.
inline Scenario two_mass_lyapunov_scenario(const ScenarioOptions& o = {}) {
  return mass_spring_lyapunov_scenario<2>(presets::avum_two_mass(),
                                          {8e-7, 50.0, 500.0, 1.5e-3, 300.0}, o);
}

/// The Table 4.1 pendulum under the section 4.2.1 LQR (designed once, on the nominal vehicle),
/// through Limited with the limits and the actuator errors. Slosh bound default 30 deg.
inline Scenario pendulum_lqr_scenario(const ScenarioOptions& o = {}) {
  validate(o);
  const auto preset = presets::pendulum_table_4_1();
  const PendulumParameters& p = preset.parameters;
  const auto nominal = make_vehicle<1>(p);
  const auto design = std::make_shared<const LqrDesign>(samples::pendulum_lqr_design(nominal));
  detail::ParameterList l;
  const detail::CommonIndices c = detail::add_common(l, p.body, preset.x0, 1, "rad", o);
  const PendulumMode& pm = p.pendulums[0];
  const std::size_t pend[5] = {
      l.add("pendulums[0].m", pm.m, "kg", "pendulum mass"),
      l.add("pendulums[0].I", pm.I, "kg m^2", "bob inertia"),
      l.add("pendulums[0].a", pm.a, "m", "pendulum length"),
      l.add("pendulums[0].b", pm.b, "m", "hinge position"),
      l.add("pendulums[0].epsilon", pm.epsilon, "N m s/rad", "hinge damping")};
  const std::size_t damping = detail::add_damping_scale(l);
  // The preset's amplitude-dependent (baffle) damper is carried at its nominal value; only
  // tank.damping_scale disperses it.
  const double epsilon_amplitude = pm.epsilon_amplitude, amplitude_omega = pm.amplitude_omega;
  const std::size_t gain = l.add("controller.gain_scale", 1.0, "1", "factor on the LQR gain K");
  Scenario s;
  s.name = "pendulum_lqr";
  s.description = "pendulum (" + std::string(preset.source) +
                  "), section 4.2.1 LQR designed on the nominal vehicle, Limited, physical plant";
  s.parameters = l.items;
  s.modes = 1;
  s.slosh_unit = "rad";
  s.metrics.slosh_bound =
      std::isnan(o.slosh_bound) ? 30.0 * std::numbers::pi / 180.0 : o.slosh_bound;
  s.envelope_times = scenario_output_times(o.t_end);
  const SimulationOptions sim = detail::simulation_of(o, s.metrics.slosh_bound);
  const auto plant_of = [=](std::span<const double> v) {
    PendulumParameters q;
    q.body = detail::body_of(c, v);
    q.fixed = {0.0, 0.0, 0.0};
    q.pendulums = {{v[pend[0]], v[pend[1]], v[pend[2]], v[pend[3]], v[pend[4]], epsilon_amplitude,
                    amplitude_omega}};
    scale_tank_damping(q, v[damping]);
    return q;
  };
  const SimulationOptions sim_check = tighter_tolerances(sim);
  s.validate = [=](std::span<const double> v) {
    (void)make_vehicle<1>(plant_of(v));
    require_positive("controller.gain_scale", v[gain]);
    validate(detail::errors_of(c, v));
    validate(ActuatorLimits{v[c.delta_max], v[c.moment_max]});
  };
  const auto fly = [=](std::span<const double> v, const SimulationOptions& so) {
    const PendulumVehicle<1> plant = make_vehicle<1>(plant_of(v));
    require_positive("controller.gain_scale", v[gain]);
    LqrDesign d = *design;
    d.lqr.K *= v[gain];
    const ActuatorErrors<Limited<LqrPolicy>> policy(
        Limited<LqrPolicy>(LqrPolicy(d), ActuatorLimits{v[c.delta_max], v[c.moment_max]}),
        detail::errors_of(c, v));
    return RunOutcome{simulate(plant, policy, detail::state_of(c, v), so), false};
  };
  s.run = [=](std::span<const double> v) { return fly(v, sim); };
  if (o.check_verdicts) s.check = [=](std::span<const double> v) { return fly(v, sim_check); };
  return s;
}

}  // namespace slosh::campaign
