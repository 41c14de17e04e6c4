// SPDX-License-Identifier: MIT
// Monte Carlo campaigns of the spatial vehicle (beyond the thesis): how a 3-D run is measured in
// the campaign room's RunMetrics, and the dispersed 3-D AVUM scenario (slosh/spatial/presets.hpp)
// flown by the per-axis PD law. The campaign machinery (draws, threads, MPI ranks, outputs,
// verdict checks) is the planar one of slosh/campaign; only the measures differ.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slosh/campaign/campaign.hpp"
#include "slosh/campaign/metrics.hpp"
#include "slosh/campaign/scenario_options.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/spatial/attitude.hpp"
#include "slosh/spatial/pid.hpp"
#include "slosh/spatial/presets.hpp"
#include "slosh/spatial/simulate.hpp"
#include "slosh/spatial/space.hpp"
#include "slosh/spatial/vehicle.hpp"

namespace slosh::spatial {

/// The bounds and bands of the spatial measures.
struct CampaignMeasureOptions {
  double swing_bound = 30.0 * std::numbers::pi / 180.0;  ///< spherical pendulums' swing [rad], > 0
  double displacement_bound = 0.5;                       ///< 2-D spring-masses' |s| [m], > 0
  /// Band of the pointing error for settle_theta_s [rad] (0.1 deg).
  double pointing_tolerance = 0.1 * std::numbers::pi / 180.0;
  double lateral_velocity_tolerance = 0.1;  ///< band of |(v_y, v_z)| for settle_vz_s [m/s]
};

/// Throws std::invalid_argument naming the field, value and rule.
inline void validate(const CampaignMeasureOptions& o) {
  require_positive("CampaignMeasureOptions.swing_bound", o.swing_bound);
  require_positive("CampaignMeasureOptions.displacement_bound", o.displacement_bound);
  require_positive("CampaignMeasureOptions.pointing_tolerance", o.pointing_tolerance);
  require_positive("CampaignMeasureOptions.lateral_velocity_tolerance",
                   o.lateral_velocity_tolerance);
}

/// The angle of the body x axis (the thrust axis at zero gimbal) from the reference x axis
/// [rad], roll aside: atan2(|(R_10, R_20)|, R_00) of the attitude's rotation (accurate at small
/// angles too). x holds the quaternion at Spatial::kQ.
inline double pointing_error(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Matrix3d R = rotation<double>(Eigen::Vector4d(x.segment<4>(Spatial::kQ)));
  return std::atan2(std::hypot(R(1, 0), R(2, 0)), R(0, 0));
}

/// How a spatial run is read as a campaign::RunMetrics (docs/campaigns.md, "Spatial
/// campaigns"): the planar fields keep their role, measured in three axes.
/// - theta_end_deg: the pointing error at the end [deg] (pointing_error(), >= 0);
/// - theta_dot_end: |w| at the end, all three axes (the roll rate included) [rad/s];
/// - v_z_end: the lateral speed |(v_y, v_z)| at the end [m/s]; v_x_end: v_x [m/s];
/// - slosh_end, peak_slosh: max over the elements of excursion / its bound (swing_bound for a
///   spherical pendulum, displacement_bound for a 2-D spring-mass) [1], so the model-validity
///   bound of every element is 1 and peak_slosh_ratio = peak_slosh; out_of_bounds_s from the
///   trajectory's flags (the same bounds given to spatial::simulate), else from the ratio;
/// - peak_delta_deg: the largest gimbal deflection gimbal_deflection(delta_p, delta_y) [deg];
///   peak_moment: the largest |M| (the body moment vector's norm) [N m];
/// - saturated_s, infeasible_s: NaN (not reported: the spatial runs do not flag their limits);
/// - settle_theta_s, settle_vz_s: within pointing_tolerance and lateral_velocity_tolerance;
/// - steps, rhs_calls, jacobian_evals, error_test_failures, energy_residual: CVODE's and the
///   energy balance's, as in the plane.
class CampaignMeasures {
 public:
  /// `vehicle` gives the element kinds and the state size (a dispersed run of the same layout
  /// is measured by the nominal vehicle's). A trajectory's states may go on after the
  /// vehicle's (a plant's own states, e.g. WithAttitudeIntegral's z): those are not measured.
  CampaignMeasures(const Vehicle& vehicle, const CampaignMeasureOptions& o,
                   std::vector<double> envelope_times = {})
      : kinds_(), size_(vehicle.state_size()), o_(o), times_(std::move(envelope_times)) {
    validate(o);
    for (Eigen::Index k = 0; k < vehicle.element_count(); ++k)
      kinds_.push_back(vehicle.element(k).kind);
  }

  /// max over the elements of excursion / bound at state x [1].
  [[nodiscard]] double slosh_ratio(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    double r = 0.0;
    for (std::size_t k = 0; k < kinds_.size(); ++k) {
      const double a = x(Spatial::kRigidStates + 2 * static_cast<Eigen::Index>(k)),
                   b = x(Spatial::kRigidStates + 2 * static_cast<Eigen::Index>(k) + 1);
      r = std::max(
          r, kinds_[k] == ElementKind::SphericalPendulum
                 ? std::acos(std::clamp(std::cos(a) * std::cos(b), -1.0, 1.0)) / o_.swing_bound
                 : std::hypot(a, b) / o_.displacement_bound);
    }
    return r;
  }

  /// The metrics of a spatial trajectory (the reading above).
  /// @throws std::invalid_argument for an empty trajectory or states of another size.
  [[nodiscard]] campaign::RunMetrics metrics(const Trajectory& tr) const {
    check(tr, "metrics");
    constexpr double deg = 180.0 / std::numbers::pi;
    campaign::RunMetrics m;
    const Eigen::VectorXd& x = tr.x.back();
    m.t_end = tr.t.back();
    m.theta_end_deg = pointing_error(x) * deg;
    m.theta_dot_end = x.segment<3>(Spatial::kW).norm();
    m.v_z_end = std::hypot(x(Spatial::kV + 1), x(Spatial::kV + 2));
    m.v_x_end = x(Spatial::kV);
    m.slosh_end = slosh_ratio(x);
    for (const Eigen::VectorXd& s : tr.x) m.peak_slosh = std::max(m.peak_slosh, slosh_ratio(s));
    m.peak_slosh_ratio = m.peak_slosh;
    if (tr.slosh_out_of_bounds.size() == tr.size())
      m.out_of_bounds_s = campaign::flagged_time(
          tr, [&](std::size_t k) { return static_cast<bool>(tr.slosh_out_of_bounds[k]); });
    else
      m.out_of_bounds_s =
          campaign::flagged_time(tr, [&](std::size_t k) { return slosh_ratio(tr.x[k]) > 1.0; });
    for (const Eigen::VectorXd& u : tr.outputs) {
      m.peak_delta_deg = std::max(m.peak_delta_deg, gimbal_deflection(u(0), u(1)) * deg);
      m.peak_moment = std::max(m.peak_moment, u.segment<3>(2).norm());
    }
    m.saturated_s = m.infeasible_s = std::numeric_limits<double>::quiet_NaN();
    m.settle_theta_s = campaign::settling_time(
        tr, o_.pointing_tolerance, [&](std::size_t k) { return pointing_error(tr.x[k]); });
    m.settle_vz_s = campaign::settling_time(tr, o_.lateral_velocity_tolerance, [&](std::size_t k) {
      return std::hypot(tr.x[k](Spatial::kV + 1), tr.x[k](Spatial::kV + 2));
    });
    m.steps = tr.stats.steps;
    m.rhs_calls = tr.stats.total_rhs_evals;
    m.jacobian_evals = tr.stats.jac_evals;
    m.error_test_failures = tr.stats.error_test_failures;
    m.energy_residual = tr.energy_balance.max_relative_residual;
    return m;
  }

  /// The envelope samples at the envelope times: the pointing error [deg], the gimbal
  /// deflection [deg] and the slosh ratio [1], linearly interpolated (NaN beyond the run).
  [[nodiscard]] std::vector<float> envelope(const Trajectory& tr) const {
    const std::size_t n = times_.size();
    std::vector<float> e(campaign::kEnvelopeCount * n, std::numeric_limits<float>::quiet_NaN());
    if (tr.size() == 0 || tr.x.front().size() < size_) return e;
    constexpr double deg = 180.0 / std::numbers::pi;
    const bool outputs = tr.outputs.size() == tr.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double t = times_[i];
      e[i] = campaign::detail::interpolate_sample(
          tr.t, t, [&](std::size_t k) { return pointing_error(tr.x[k]) * deg; });
      if (outputs)
        e[n + i] = campaign::detail::interpolate_sample(tr.t, t, [&](std::size_t k) {
          return gimbal_deflection(tr.outputs[k](0), tr.outputs[k](1)) * deg;
        });
      e[2 * n + i] = campaign::detail::interpolate_sample(
          tr.t, t, [&](std::size_t k) { return slosh_ratio(tr.x[k]); });
    }
    return e;
  }

  /// The verdict check's tolerances: the planar ones with the slosh bound 1 (the ratio) and the
  /// velocity floor 1e-4 of the initial lateral speed.
  [[nodiscard]] campaign::VerdictTolerances tolerances(const Trajectory& tr) const {
    campaign::VerdictTolerances tol;
    tol.duration = campaign::switch_interval(tr);
    tol.slosh = 1e-3;
    if (tr.size() > 0 && tr.x.front().size() >= size_)
      tol.velocity = std::max(tol.velocity, 1e-4 * std::hypot(tr.x.front()(Spatial::kV + 1),
                                                              tr.x.front()(Spatial::kV + 2)));
    return tol;
  }

  /// Installs these measures in a scenario (Scenario::measures), with its envelope times as
  /// they are now (set Scenario::envelope_times first).
  void install(campaign::Scenario& s) const {
    auto self = std::make_shared<CampaignMeasures>(*this);
    self->times_ = s.envelope_times;
    s.measures.metrics = [self](const Trajectory& tr) { return self->metrics(tr); };
    s.measures.envelope = [self](const Trajectory& tr) { return self->envelope(tr); };
    s.measures.tolerances = [self](const Trajectory& tr) { return self->tolerances(tr); };
  }

 private:
  void check(const Trajectory& tr, const char* what) const {
    if (tr.size() == 0)
      throw std::invalid_argument(std::string("spatial::CampaignMeasures::") + what +
                                  ": the trajectory is empty");
    if (tr.x.back().size() < size_)
      throw_invalid(std::string("spatial::CampaignMeasures::") + what + ": the state size",
                    static_cast<double>(tr.x.back().size()),
                    "must be at least the vehicle's " + std::to_string(size_) +
                        " (its state, then any states of the plant, e.g. a PID's integrals)");
  }

  std::vector<ElementKind> kinds_;
  Eigen::Index size_ = 0;
  CampaignMeasureOptions o_;
  std::vector<double> times_;
};

/// Options of the spatial AVUM scenario beyond the planar scenarios' (campaign::ScenarioOptions:
/// t_end, delta_max as the gimbal cone, moment_max as the roll-moment bound, tolerances, energy
/// balance, max_steps, check_verdicts; its slosh_bound must stay NaN, the bounds are here).
struct AvumScenarioOptions {
  AvumOptions vehicle{};              ///< the nominal case (balanced; dispersions apply to it)
  CampaignMeasureOptions measures{};  ///< the bounds and bands
  /// The law: the per-axis PD (scenario "spatial_avum") or the per-axis PID with the
  /// pointing-error integrals in the plant (WithAttitudeIntegral; scenario "spatial_avum_pid").
  enum class Law { kPd, kPid } law = Law::kPd;
  PdAttitude::Tuning tuning{};       ///< the PD law, tuned on the nominal vehicle at rest
  PidAttitude::Tuning pid_tuning{};  ///< the PID law, tuned likewise
};

namespace detail {
/// The parameters of the AVUM scenario, in the order Scenario::run receives them.
enum AvumParameter : std::size_t {
  kBodyM,
  kBodyF,
  kIxx,
  kIyy,
  kIzz,
  kIxy,
  kIxz,
  kIyz,
  kCentreY,
  kCentreZ,
  kFuelMass,
  kFuelX,
  kFuelY,
  kFuelZ,
  kOxMass,
  kOxX,
  kOxY,
  kOxZ,
  kZeta,
  kBiasP,
  kBiasY,
  kX0Pitch,
  kX0Yaw,
  kX0Wx,
  kX0Wy,
  kX0Wz,
  kAvumParameterCount
};
}  // namespace detail

/// The 3-D AVUM case (avum_case(), balanced) as a campaign scenario "spatial_avum" (or
/// "spatial_avum_pid", AvumScenarioOptions::law): each run builds the vehicle from its parameter
/// values and flies the per-axis PD (or PID) law tuned on the nominal vehicle (the law does not
/// know the dispersions; the PID's integrals start at 0), gimbal limited per axis and in the
/// cone delta_max, |M_x| <= moment_max, behind the thrust misalignment. Measured by
/// CampaignMeasures (slosh in units of its bound). Parameters (SI units):
///   body.m, body.F, body.Ixx, body.Iyy, body.Izz, body.Ixy, body.Ixz, body.Iyz, body.centre_y,
///   body.centre_z   dry body (inertia about its mass centre; products nominal 0; the centre's
///                   nominal is the balanced one)
///   fuel.mass, fuel.x, fuel.y, fuel.z, ox.mass, ox.x, ox.y, ox.z   tank fills [kg] and centres
///                   [m] (the liquid models are made again from the fill)
///   tanks.zeta      damping ratio of every slosh mode [1]
///   actuator.delta_p_bias, actuator.delta_y_bias   thrust misalignment in pitch and yaw [rad]
///   x0.pitch, x0.yaw [rad], x0.w_x, x0.w_y, x0.w_z [rad/s]   initial attitude and rates (the
///                   rest of x0 as avum_initial_state)
/// @throws std::invalid_argument for bad options (naming the field).
inline campaign::Scenario avum_scenario(const campaign::ScenarioOptions& so = {},
                                        const AvumScenarioOptions& ao = {}) {
  campaign::validate(so);
  validate(ao.measures);
  if (!std::isnan(so.slosh_bound))
    throw_invalid("ScenarioOptions.slosh_bound", so.slosh_bound,
                  "must be NaN for the spatial scenario: its bounds are "
                  "AvumScenarioOptions.measures.swing_bound and displacement_bound");
  const AvumCase nominal = avum_case(ao.vehicle);
  const Vehicle& v = nominal.vehicle;
  const RigidBody& b = v.body();
  const Eigen::VectorXd x0 = avum_initial_state(v);
  const Eigen::Vector3d e0 = euler_angles(Eigen::Vector4d(x0.segment<4>(Spatial::kQ)));
  const bool pid = ao.law == AvumScenarioOptions::Law::kPid;
  PdAttitude::Tuning tuning = ao.tuning;
  tuning.gimbal_max = so.delta_max;
  tuning.moment_max = so.moment_max;
  PidAttitude::Tuning pid_tuning = ao.pid_tuning;
  pid_tuning.gimbal_max = so.delta_max;
  pid_tuning.moment_max = so.moment_max;
  std::shared_ptr<const PdAttitude> pd_law;
  std::shared_ptr<const PidAttitude> pid_law;
  if (pid)
    pid_law =
        std::make_shared<const PidAttitude>(PidAttitude::tuned(v, v.rest_state(), pid_tuning));
  else
    pd_law = std::make_shared<const PdAttitude>(PdAttitude::tuned(v, v.rest_state(), tuning));

  campaign::Scenario s;
  s.name = pid ? "spatial_avum_pid" : "spatial_avum";
  s.description = std::string("3-D AVUM-like burn (beyond the thesis): per-axis ") +
                  (pid ? "PID" : "PD") +
                  " gimbal law with roll damping, spherical-pendulum fuel and spring-mass "
                  "oxidizer";
  const auto add = [&](std::string name, double nominal_value, std::string unit, std::string what) {
    s.parameters.push_back({std::move(name), nominal_value, std::move(unit), std::move(what)});
  };
  add("body.m", b.m, "kg", "dry mass");
  add("body.F", b.F, "N", "thrust");
  add("body.Ixx", b.inertia(0, 0), "kg m^2", "dry roll inertia");
  add("body.Iyy", b.inertia(1, 1), "kg m^2", "dry pitch inertia");
  add("body.Izz", b.inertia(2, 2), "kg m^2", "dry yaw inertia");
  add("body.Ixy", b.inertia(0, 1), "kg m^2", "dry inertia product xy");
  add("body.Ixz", b.inertia(0, 2), "kg m^2", "dry inertia product xz");
  add("body.Iyz", b.inertia(1, 2), "kg m^2", "dry inertia product yz");
  add("body.centre_y", b.centre(1), "m", "dry mass centre, y (nominal: balanced)");
  add("body.centre_z", b.centre(2), "m", "dry mass centre, z (nominal: balanced)");
  add("fuel.mass", ao.vehicle.fuel_mass, "kg", "fuel fill");
  add("fuel.x", ao.vehicle.fuel_centre(0), "m", "fuel tank centre, x");
  add("fuel.y", ao.vehicle.fuel_centre(1), "m", "fuel tank centre, y");
  add("fuel.z", ao.vehicle.fuel_centre(2), "m", "fuel tank centre, z");
  add("ox.mass", ao.vehicle.ox_mass, "kg", "oxidizer fill");
  add("ox.x", ao.vehicle.ox_centre(0), "m", "oxidizer tank centre, x");
  add("ox.y", ao.vehicle.ox_centre(1), "m", "oxidizer tank centre, y");
  add("ox.z", ao.vehicle.ox_centre(2), "m", "oxidizer tank centre, z");
  add("tanks.zeta", ao.vehicle.slosh_zeta, "1", "damping ratio of every slosh mode");
  add("actuator.delta_p_bias", 0.0, "rad", "thrust misalignment, pitch");
  add("actuator.delta_y_bias", 0.0, "rad", "thrust misalignment, yaw");
  add("x0.pitch", e0(1), "rad", "initial pitch");
  add("x0.yaw", e0(2), "rad", "initial yaw");
  add("x0.w_x", x0(Spatial::kW), "rad/s", "initial roll rate");
  add("x0.w_y", x0(Spatial::kW + 1), "rad/s", "initial pitch rate");
  add("x0.w_z", x0(Spatial::kW + 2), "rad/s", "initial yaw rate");
  if (s.parameters.size() != detail::kAvumParameterCount)
    throw std::logic_error(
        "spatial::avum_scenario: the parameters and detail::AvumParameter "
        "are out of step");
  s.modes = v.element_count() * 2;
  s.slosh_unit = "1";
  s.metrics.theta_tolerance = ao.measures.pointing_tolerance;
  s.metrics.vz_tolerance = ao.measures.lateral_velocity_tolerance;
  s.metrics.slosh_bound = 1.0;
  s.envelope_times = campaign::scenario_output_times(so.t_end);

  // Builds run's vehicle and initial state from the values (throws for invalid ones).
  struct Built {
    Vehicle vehicle;
    Eigen::VectorXd x0;
  };
  const AvumOptions base = ao.vehicle;
  const RigidBody nominal_body = b;
  auto build = [base, nominal_body](std::span<const double> p) {
    using namespace detail;
    AvumOptions o = base;
    o.balance = false;
    o.fuel_mass = p[kFuelMass];
    o.ox_mass = p[kOxMass];
    o.fuel_centre = Eigen::Vector3d(p[kFuelX], p[kFuelY], p[kFuelZ]);
    o.ox_centre = Eigen::Vector3d(p[kOxX], p[kOxY], p[kOxZ]);
    o.slosh_zeta = p[kZeta];
    require_non_negative("tanks.zeta", p[kZeta]);
    RigidBody body = nominal_body;  // the engine and the centre's x stay the nominal body's
    body.m = p[kBodyM];
    body.F = p[kBodyF];
    body.centre(1) = p[kCentreY];
    body.centre(2) = p[kCentreZ];
    body.inertia << p[kIxx], p[kIxy], p[kIxz], p[kIxy], p[kIyy], p[kIyz], p[kIxz], p[kIyz], p[kIzz];
    o.body = body;
    AvumCase c = avum_case(o);
    // The example's initial state with the run's attitude and rates.
    Eigen::VectorXd x = avum_initial_state(c.vehicle);
    x.segment<4>(Spatial::kQ) = quaternion_from_euler(0.0, p[kX0Pitch], p[kX0Yaw]);
    x.segment<3>(Spatial::kW) = Eigen::Vector3d(p[kX0Wx], p[kX0Wy], p[kX0Wz]);
    return Built{std::move(c.vehicle), std::move(x)};
  };
  // A run and its check run (the same values, one after the other on the same thread, in
  // campaign::run_one) share one vehicle: the sphere's finite-element modes cost about as much
  // as a run. The cache is per thread and per scenario (its id), and returns exactly what
  // build() would.
  static std::atomic<std::uint64_t> next_id{1};
  const std::uint64_t id = next_id.fetch_add(1);
  const auto built = [build, id](std::span<const double> p) {
    struct Cache {
      std::uint64_t id = 0;
      std::vector<double> values;
      std::shared_ptr<const Built> built;
    };
    thread_local Cache cache;
    // The key compares bits (-0.0 and +0.0 differ; a NaN value is refused by build()).
    if (cache.id != id || cache.values.size() != p.size() ||
        std::memcmp(cache.values.data(), p.data(), p.size() * sizeof(double)) != 0)
      cache = Cache{id, std::vector<double>(p.begin(), p.end()),
                    std::make_shared<const Built>(build(p))};
    return cache.built;
  };
  const CampaignMeasureOptions mo = ao.measures;
  const auto fly = [built, pd_law, pid_law, mo, so](std::span<const double> p, double tighten) {
    const std::shared_ptr<const Built> shared = built(p);
    const Built& bt = *shared;
    const double bias_p = p[detail::kBiasP], bias_y = p[detail::kBiasY];
    const auto misaligned = [bias_p, bias_y](Inputs<double> u) {
      u.delta_p += bias_p;
      u.delta_y += bias_y;
      return u;
    };
    SimulationOptions opt;
    opt.cvode.rtol = so.rtol / tighten;
    opt.cvode.atol = so.atol / tighten;
    opt.cvode.stop_time = so.t_end;
    opt.cvode.max_steps = so.max_steps;
    opt.cvode.output = OutputTimes{campaign::scenario_output_times(so.t_end)};
    opt.swing_bound = mo.swing_bound;
    opt.displacement_bound = mo.displacement_bound;
    opt.energy_balance = so.energy_balance;
    Run r;
    if (pid_law) {
      const auto plant = pid_law->plant(bt.vehicle);
      r = simulate(
          plant,
          [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
            return misaligned((*pid_law)(t, x));
          },
          plant.initial_state(bt.x0), opt);
    } else {
      r = simulate(
          bt.vehicle,
          [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
            return misaligned((*pd_law)(t, x));
          },
          bt.x0, opt);
    }
    campaign::RunOutcome out;
    out.trajectory = std::move(r.trajectory);
    out.trajectory.slosh_out_of_bounds = std::move(r.out_of_bounds);
    return out;
  };
  s.run = [fly](std::span<const double> p) { return fly(p, 1.0); };
  if (so.check_verdicts) s.check = [fly](std::span<const double> p) { return fly(p, 10.0); };
  s.validate = [build](std::span<const double> p) { (void)build(p); };
  CampaignMeasures(v, ao.measures).install(s);
  return s;
}

}  // namespace slosh::spatial
