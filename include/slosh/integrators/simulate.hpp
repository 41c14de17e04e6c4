// SPDX-License-Identifier: MIT
// simulate(vehicle, policy, x0, options): closed-loop CVODE runs with trajectories and failures.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "slosh/control/actuation.hpp"
#include "slosh/control/policy.hpp"
#include "slosh/core/errors.hpp"
#include "slosh/core/state.hpp"
#include "slosh/integrators/cvode.hpp"

namespace slosh {

/// A user event g(t, x): the simulation records (and by default stops at) its zero crossings.
using EventFunction = std::function<double(double, const Eigen::Ref<const Eigen::VectorXd>&)>;

/// Options of simulate(): the integrator options (stop time default 660 s, the burn time) and
/// optional events.
struct SimulationOptions {
  CvodeOptions cvode{};                 ///< see CvodeOptions for every default
  std::vector<EventFunction> events{};  ///< root functions; see CvodeOptions::stop_at_root
  /// Model-validity bound on every slosh coordinate, |eta_n| <= slosh_bound (m for mass-spring
  /// s_n, rad for pendulum psi_n), e.g. a tank dimension. Samples beyond it are flagged in the
  /// trajectory: the small-amplitude equivalent model no longer describes the fuel there.
  /// Default: infinity (no check).
  double slosh_bound = std::numeric_limits<double>::infinity();
};

/// Column names of the state of `vehicle`: v_x, v_z, theta, theta_dot, then eta_1..eta_N named
/// by the element kind (s_n or psi_n), then their rates (s_n_dot or psi_n_dot).
template <class V>
std::vector<std::string> state_names(const V& vehicle) {
  std::vector<std::string> names{"v_x", "v_z", "theta", "theta_dot"};
  const std::string base(V::ElementKind::kName);
  for (Eigen::Index n = 1; n <= vehicle.modes(); ++n)
    names.push_back(base + "_" + std::to_string(n));
  for (Eigen::Index n = 1; n <= vehicle.modes(); ++n)
    names.push_back(base + "_" + std::to_string(n) + "_dot");
  if (vehicle.state_size() == 4 + 2 * vehicle.modes() + 1)
    names.push_back("gimbal_angle");  // GimbalServo
  return names;
}

/// A simulated trajectory: samples, the inputs actually applied, what the policy commanded,
/// flags, and the integrator statistics (steps, RHS calls including Jacobian ones, Jacobian
/// evaluations, failures, last step, wall time).
struct Trajectory {
  std::vector<std::string> names;         ///< state column names (state_names())
  std::vector<std::string> extra_names;   ///< policy columns (PolicySample::extra)
  std::vector<double> t;                  ///< sample times [s]
  std::vector<Eigen::VectorXd> x;         ///< states at the samples
  std::vector<PolicySample> policy;       ///< applied/commanded inputs and flags per sample
  std::vector<double> root_times;         ///< event times [s]
  std::vector<bool> slosh_out_of_bounds;  ///< per sample: some |eta_n| > slosh_bound
  double max_abs_slosh = 0.0;             ///< largest |eta_n| over all samples
  double first_out_of_bounds_time = std::numeric_limits<double>::quiet_NaN();  ///< NaN if never
  CvodeStats stats;  ///< integrator statistics at the end

  /// Number of samples beyond the model-validity bound.
  std::size_t out_of_bounds_samples() const {
    return static_cast<std::size_t>(
        std::count(slosh_out_of_bounds.begin(), slosh_out_of_bounds.end(), true));
  }

  std::size_t size() const { return t.size(); }
};

/// Thrown by simulate() when CVODE fails; carries the trajectory computed up to the failure
/// (every output sample before it, then the last state reached when it is later and finite).
class SimulationFailure : public IntegrationError {
 public:
  SimulationFailure(const IntegrationError& error, Trajectory partial)
      : IntegrationError(error), partial_(std::make_shared<const Trajectory>(std::move(partial))) {}
  /// The partial trajectory.
  [[nodiscard]] const Trajectory& partial() const noexcept { return *partial_; }

 private:
  std::shared_ptr<const Trajectory> partial_;
};

/// The closed loop x_dot = f(x, policy(t, x)) as a CVODE problem, with the Newton Jacobian by
/// forward automatic differentiation through the policy and the vehicle (fixed-size
/// derivatives for fixed N, so neither the right-hand side nor the Jacobian allocates).
template <class V, class P>
class ClosedLoop {
 public:
  static constexpr int kN = V::kStates;
  /// Compile-time state dimension for the integrator's fixed-size linear algebra (or Dynamic).
  static constexpr int kFixedSize = kN;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kN, 1>>;

  ClosedLoop(const V& vehicle, const P& policy, std::vector<EventFunction> events = {})
      : vehicle_(&vehicle), policy_(policy), events_(std::move(events)) {}
  ClosedLoop(const V&&, const P&, std::vector<EventFunction> = {}) = delete;  ///< no temporaries

  Eigen::Index size() const { return vehicle_->state_size(); }

  void rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
           Eigen::Ref<Eigen::VectorXd> xdot) const {
    vehicle_->derivative(x, policy_(t, x), xdot);
  }

  void jacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::MatrixXd> J) const {
    const Eigen::Index n = size();
    Eigen::Matrix<AD, kN, 1> xa(n), xd(n);
    xd.setConstant(AD(0.0));
    for (Eigen::Index i = 0; i < n; ++i) {
      xa(i).value() = x(i);
      xa(i).derivatives() = Eigen::Matrix<double, kN, 1>::Unit(n, i);
    }
    vehicle_->derivative(xa, policy_(t, xa), xd);
    for (Eigen::Index r = 0; r < n; ++r) {
      if (xd(r).derivatives().size() == n) {
        J.row(r) = xd(r).derivatives().transpose();
      } else {
        J.row(r).setZero();  // an output that did not depend on any input (e.g. a constant)
      }
    }
  }

  int num_roots() const { return static_cast<int>(events_.size()); }
  void roots(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> g) const {
    for (std::size_t i = 0; i < events_.size(); ++i)
      g(static_cast<Eigen::Index>(i)) = events_[i](t, x);
  }

  const P& policy() const { return policy_; }

 private:
  const V* vehicle_;
  P policy_;
  std::vector<EventFunction> events_;
};

/// Simulates `vehicle` under `policy` from x0 (at t = 0) to options.cvode.stop_time.
///
/// @param observer optional callable `observer(double t, const Eigen::VectorXd& x,
///        const PolicySample& s)`, called at every sample as soon as it is computed (e.g. a
///        CsvWriter), so an interrupted run keeps what was already written.
/// @returns the Trajectory.
/// @throws std::invalid_argument for a bad x0 (size, non-finite) or bad options;
///         SimulationFailure (an IntegrationError naming the SUNDIALS flag, the time reached and
///         the step count) with the partial trajectory when CVODE fails, including when the
///         right-hand side produces a non-finite value.
template <class V, Policy P, class Observer = std::nullptr_t>
requires requires(const V& v, const P& p, const Eigen::VectorXd& x, Eigen::VectorXd& xd) {
  v.derivative(x, p(0.0, x), xd);
}
Trajectory simulate(const V& vehicle, const P& policy, const Eigen::VectorXd& x0,
                    const SimulationOptions& options = {}, Observer&& observer = nullptr) {
  vehicle.check_state(x0, "x0");
  ClosedLoop<V, P> loop(vehicle, policy, options.events);
  Trajectory traj;
  traj.names = state_names(vehicle);
  traj.extra_names = policy_extra_names(policy);
  if (!(options.slosh_bound > 0.0))
    throw_invalid("SimulationOptions.slosh_bound", options.slosh_bound,
                  "must be > 0 (infinity: no check)");
  auto record = [&](double t, const Eigen::VectorXd& x) {
    traj.t.push_back(t);
    traj.x.push_back(x);
    const double eta_max = x.segment(4, vehicle.modes()).cwiseAbs().maxCoeff();
    traj.max_abs_slosh = std::max(traj.max_abs_slosh, eta_max);
    traj.slosh_out_of_bounds.push_back(eta_max > options.slosh_bound);
    if (eta_max > options.slosh_bound && std::isnan(traj.first_out_of_bounds_time))
      traj.first_out_of_bounds_time = t;
    traj.policy.push_back(sample_policy(policy, t, x));
    if constexpr (!std::is_same_v<std::decay_t<Observer>, std::nullptr_t>)
      observer(t, x, traj.policy.back());
  };
  Cvode<ClosedLoop<V, P>> cvode(loop, 0.0, x0, options.cvode);
  try {
    cvode.integrate(record);
  } catch (const IntegrationError& e) {
    const Eigen::VectorXd& last = cvode.state();
    if ((traj.t.empty() || cvode.time() > traj.t.back()) && last.allFinite()) {
      try {
        record(cvode.time(), last);
      } catch (...) {
        // The policy itself may fail at the last state; keep what we have.
      }
    }
    for (const auto& ev : cvode.root_events()) traj.root_times.push_back(ev.t);
    traj.stats = cvode.stats();
    throw SimulationFailure(e, std::move(traj));
  }
  for (const auto& ev : cvode.root_events()) traj.root_times.push_back(ev.t);
  traj.stats = cvode.stats();
  return traj;
}

/// The thesis's way of simulating a transformed-input policy (IdealTransformedPlant with
/// IdealMode): the plant follows (u1, u2) exactly; delta and M are computed and reported and
/// every sample where no real gimbal angle realizes the command is flagged `infeasible`.
/// Never the default; see Actuated for the physical plant with actuator limits.
template <class V, TransformedPolicy TP, class Observer = std::nullptr_t>
Trajectory simulate_ideal(const V& vehicle, const TP& policy, const Eigen::VectorXd& x0,
                          const SimulationOptions& options = {}, Observer&& observer = nullptr) {
  const IdealTransformedPlant<V> plant(vehicle);
  return simulate(plant, IdealMode<V, TP>(vehicle, policy), x0, options,
                  std::forward<Observer>(observer));
}

}  // namespace slosh
