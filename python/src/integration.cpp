// SPDX-License-Identifier: MIT
// CVODE options, trajectories as numpy arrays, integrator statistics, and the simulate()
// dispatcher over vehicles and policies.
#include <algorithm>
#include <cstring>
#include <limits>
#include <string>

#include "common.hpp"

namespace slosh::python {

namespace {

py::array readonly(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// Rows of `rows` (each of length `cols`) as a C-contiguous samples x cols array.
template <class Get>
py::array matrix(std::size_t rows, std::size_t cols, Get&& get) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  double* d = a.mutable_data();
  for (std::size_t k = 0; k < rows; ++k) get(k, d + k * cols);
  return readonly(a);
}

py::array vector_of(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return readonly(a);
}

template <class Get>
py::array bools(std::size_t n, Get&& get) {
  py::array_t<bool> a(static_cast<py::ssize_t>(n));
  bool* d = a.mutable_data();
  for (std::size_t k = 0; k < n; ++k) d[k] = get(k);
  return readonly(a);
}

/// Cached array: built by `make` on first use.
template <class Make>
py::array cached(py::object& slot, Make&& make) {
  if (!slot) slot = make();
  return slot.cast<py::array>();
}

template <class V>
py::object run(const V& vehicle, const py::handle& policy, const Eigen::VectorXd& x0,
               const SimulationOptions& options) {
  Interval released{-1.0, -1.0};
  if (auto p = builtin_policy<V>(policy)) {
    Trajectory tr = interruptible("simulate()", [&](const std::atomic<bool>* stop) {
      return simulate_builtin(vehicle, *p, x0, options, released, stop);
    });
    return py::cast(PyTrajectory(std::move(tr), released));
  }
  if (auto f = callable_policy_of(policy)) {
    Trajectory tr = simulate_callable(vehicle, *f, x0, options, released);
    return py::cast(PyTrajectory(std::move(tr), released));
  }
  throw py::type_error(
      "simulate: policy must be a slosh policy (FixedInputs, PdAttitude, LqrPolicy, Limited, "
      "ActuatorErrors, "
      "ExactInversion) or a Python callable policy(t, x) -> (delta, M); got " +
      std::string(py::str(py::type::handle_of(policy).attr("__name__"))));
}

/// simulate() on a FrozenFuel: `policy` an OnFrozenFuel of it, or a built-in policy of its
/// vehicle (flown the same way).
py::object run_rigid(const py::object& rigid_obj, const py::handle& policy,
                     const Eigen::VectorXd& x0, const SimulationOptions& options) {
  const PyFrozenFuel& rigid = rigid_obj.cast<const PyFrozenFuel&>();
  py::handle inner = policy;
  if (py::isinstance<PyOnFrozenFuel>(policy)) {
    const PyOnFrozenFuel& on = policy.cast<const PyOnFrozenFuel&>();
    if (!on.plant.is(rigid_obj))
      throw std::invalid_argument(
          "OnFrozenFuel.plant: the policy was made for another FrozenFuel than the one "
          "simulated");
    inner = on.policy;
  }
  return std::visit(
      [&](const auto& plant) -> py::object {
        using V = std::decay_t<decltype(plant.vehicle())>;
        const std::optional<AnyPolicy<V>> p = builtin_policy<V>(inner);
        Interval released{-1.0, -1.0};
        if (!p) {
          std::optional<PyPolicyFunction> f = callable_policy_of(inner);
          if (!f)
            throw py::type_error(
                "simulate: a FrozenFuel flies a built-in policy of its vehicle (FixedInputs, "
                "PdAttitude, LqrPolicy, a Limited of one, ExactInversion, ActuatorErrors) or a "
                "Python callable, bare (it sees the four rigid states) or in OnFrozenFuel(plant, "
                "policy) (it sees the vehicle's state, every slosh coordinate 0)");
          if (!inner.is(policy)) {  // OnFrozenFuel: the vehicle's state, the slosh at rest
            const auto n = static_cast<py::ssize_t>(plant.vehicle().state_size());
            f = with_state_view(*f, [n](const py::array_t<double>& x) -> py::object {
              py::array_t<double> full(n);
              double* d = full.mutable_data();
              std::fill(d, d + n, 0.0);
              std::copy(x.data(), x.data() + std::min<py::ssize_t>(x.size(), 4), d);
              return full;
            });
          }
          return py::cast(
              PyTrajectory(simulate_callable_on(plant, *f, x0, options, released), released));
        }
        Trajectory tr = interruptible("simulate()", [&](const std::atomic<bool>* stop) {
          return simulate_rigid(plant, *p, x0, options, released, stop);
        });
        return py::cast(PyTrajectory(std::move(tr), released));
      },
      rigid.variant());
}

}  // namespace

py::array PyTrajectory::t() const {
  return cached(t_, [&] { return vector_of(tr_->t); });
}

py::array PyTrajectory::x() const {
  return cached(x_, [&] {
    const std::size_t n =
        tr_->x.empty() ? tr_->names.size() : static_cast<std::size_t>(tr_->x.front().size());
    return matrix(tr_->x.size(), n, [&](std::size_t k, double* row) {
      std::memcpy(row, tr_->x[k].data(), n * sizeof(double));
    });
  });
}

py::array PyTrajectory::inputs() const {
  return cached(inputs_, [&] {
    return matrix(tr_->policy.size(), 2, [&](std::size_t k, double* row) {
      row[0] = tr_->policy[k].command.delta;
      row[1] = tr_->policy[k].command.M;
    });
  });
}

py::array PyTrajectory::requested() const {
  return cached(requested_, [&] {
    return matrix(tr_->policy.size(), 2, [&](std::size_t k, double* row) {
      row[0] = tr_->policy[k].requested.delta;
      row[1] = tr_->policy[k].requested.M;
    });
  });
}

py::array PyTrajectory::actual() const {
  return cached(actual_, [&] {
    return matrix(tr_->policy.size(), 2, [&](std::size_t k, double* row) {
      row[0] = tr_->policy[k].actual.delta;
      row[1] = tr_->policy[k].actual.M;
    });
  });
}

py::array PyTrajectory::saturated() const {
  return cached(saturated_, [&] {
    return bools(tr_->policy.size(), [&](std::size_t k) { return tr_->policy[k].saturated; });
  });
}

py::array PyTrajectory::infeasible() const {
  return cached(infeasible_, [&] {
    return bools(tr_->policy.size(), [&](std::size_t k) { return tr_->policy[k].infeasible; });
  });
}

py::array PyTrajectory::extra() const {
  return cached(extra_, [&] {
    const std::size_t n = tr_->extra_names.size();
    return matrix(tr_->policy.size(), n, [&](std::size_t k, double* row) {
      const Eigen::VectorXd& e = tr_->policy[k].extra;
      for (std::size_t j = 0; j < n; ++j)
        row[j] = static_cast<Eigen::Index>(j) < e.size() ? e(static_cast<Eigen::Index>(j))
                                                         : std::numeric_limits<double>::quiet_NaN();
    });
  });
}

py::array PyTrajectory::outputs() const {
  return cached(outputs_, [&] {
    const std::size_t n = tr_->output_names.size();
    return matrix(tr_->outputs.size(), n, [&](std::size_t k, double* row) {
      const Eigen::VectorXd& o = tr_->outputs[k];
      for (std::size_t j = 0; j < n; ++j)
        row[j] = static_cast<Eigen::Index>(j) < o.size() ? o(static_cast<Eigen::Index>(j))
                                                         : std::numeric_limits<double>::quiet_NaN();
    });
  });
}

py::array PyTrajectory::work() const {
  return cached(work_, [&] { return vector_of(tr_->work); });
}

py::array PyTrajectory::energy_residual() const {
  return cached(residual_, [&] { return vector_of(tr_->energy_residual); });
}

py::array PyTrajectory::slosh_out_of_bounds() const {
  return cached(oob_, [&] {
    return bools(tr_->slosh_out_of_bounds.size(),
                 [&](std::size_t k) { return static_cast<bool>(tr_->slosh_out_of_bounds[k]); });
  });
}

void bind_integration(py::module_& m) {
  py::enum_<CvodeMethod>(m, "CvodeMethod", "Integration method of CVODE.")
      .value("BDF", CvodeMethod::Bdf, "backward differentiation formulas, orders 1..5 (stiff)")
      .value("ADAMS", CvodeMethod::Adams, "Adams-Moulton, orders 1..12 (non-stiff)");
  py::enum_<CvodeIteration>(m, "CvodeIteration", "Corrector iteration of each step.")
      .value("NEWTON", CvodeIteration::Newton, "Newton with the dense linear solver")
      .value("FIXED_POINT", CvodeIteration::FixedPoint, "functional iteration, no Jacobian");
  py::enum_<CvodeJacobian>(m, "CvodeJacobian", "Jacobian of the Newton iteration.")
      .value("AUTO", CvodeJacobian::Auto,
             "automatic differentiation when the policy allows it (built-in policies), else "
             "CVODE's difference quotient (Python policies)")
      .value("ANALYTIC", CvodeJacobian::Analytic, "the automatic-differentiation Jacobian")
      .value("DIFFERENCE_QUOTIENT", CvodeJacobian::DifferenceQuotient,
             "CVODE's difference quotients");
  py::enum_<CvodeLinearSolver>(m, "CvodeLinearSolver", "Dense linear solver of the Newton steps.")
      .value("EIGEN_LU", CvodeLinearSolver::EigenLu, "Eigen's partial-pivoting LU (default)")
      .value("SUNDIALS_DENSE", CvodeLinearSolver::SundialsDense, "SUNDIALS' SUNLinSol_Dense");

  py::class_<OutputGrid>(m, "OutputGrid",
                         "Output on a uniform grid: spacing dt [s] or count intervals (one of "
                         "them).")
      .def(py::init([](double dt, long count) {
             return OutputGrid{dt, count};
           }),
           py::arg("dt") = 0.0, py::arg("count") = 0)
      .def_readwrite("dt", &OutputGrid::dt, "sample spacing [s]; 0 = not used")
      .def_readwrite("count", &OutputGrid::count, "number of equal intervals; 0 = not used");
  py::class_<OutputTimes>(m, "OutputTimes", "Output at listed times [s] (strictly increasing).")
      .def(py::init([](const Vec<"times">& times) {
             return OutputTimes{std::vector<double>(times.value.begin(), times.value.end())};
           }),
           py::arg("times"))
      .def_readwrite("times", &OutputTimes::times, "requested output times [s]");
  py::class_<OutputEveryStep>(m, "OutputEveryStep", "Output after every internal CVODE step.")
      .def(py::init<>());

  py::class_<CvodeOptions>(m, "CvodeOptions",
                           "Options of the CVODE integrator (docs/api-cvode-reference.md); every "
                           "field is validated when the run starts (ValidationError).")
      .def(py::init<>())
      .def_readwrite("method", &CvodeOptions::method, "CvodeMethod, default BDF")
      .def_readwrite("iteration", &CvodeOptions::iteration, "CvodeIteration, default NEWTON")
      .def_readwrite("rtol", &CvodeOptions::rtol, "relative tolerance, default 1e-8")
      .def_readwrite("atol", &CvodeOptions::atol,
                     "absolute tolerance in each state's units, default 1e-10")
      .def_property(
          "atol_vector", [](const CvodeOptions& o) { return o.atol_vector; },
          [](CvodeOptions& o, const std::optional<Vec<"atol_vector">>& a) {
            o.atol_vector = a ? std::optional<Eigen::VectorXd>(a->value) : std::nullopt;
          },
          "per-state absolute tolerances (or None)")
      .def_readwrite("max_steps", &CvodeOptions::max_steps,
                     "maximum internal steps between two output times, default 100000")
      .def_readwrite("max_order", &CvodeOptions::max_order, "maximum method order, 0 = default")
      .def_readwrite("stability_limit_detection", &CvodeOptions::stability_limit_detection,
                     "BDF stability-limit detection (default False)")
      .def_readwrite("initial_step", &CvodeOptions::initial_step, "initial step [s], 0 = estimated")
      .def_readwrite("max_step", &CvodeOptions::max_step, "maximum step [s], 0 = unlimited")
      .def_readwrite("stop_time", &CvodeOptions::stop_time, "final time [s] (must be set)")
      .def_readwrite("output", &CvodeOptions::output,
                     "OutputGrid, OutputTimes or OutputEveryStep (assign a whole object: the "
                     "value read is a copy); default OutputGrid(count=1000)")
      .def_readwrite("jacobian", &CvodeOptions::jacobian, "CvodeJacobian, default AUTO")
      .def_readwrite("linear_solver", &CvodeOptions::linear_solver,
                     "CvodeLinearSolver, default EIGEN_LU")
      .def_readwrite("stop_at_root", &CvodeOptions::stop_at_root,
                     "stop at the first event (True) or record it and go on")
      .def_readwrite("max_nonlinear_iterations", &CvodeOptions::max_nonlinear_iterations,
                     "0 = CVODE default (3)")
      .def_readwrite("max_error_test_failures", &CvodeOptions::max_error_test_failures,
                     "0 = CVODE default (7)")
      .def_readwrite("max_convergence_failures", &CvodeOptions::max_convergence_failures,
                     "0 = CVODE default (10)");

  py::class_<SimulationOptions>(m, "SimulationOptions",
                                "Options of simulate(): cvode (CvodeOptions), slosh_bound, "
                                "energy_balance (events are passed to simulate() itself).")
      .def(py::init<>())
      .def_readwrite("cvode", &SimulationOptions::cvode, "CvodeOptions")
      .def_readwrite("slosh_bound", &SimulationOptions::slosh_bound,
                     "model-validity bound on |eta_n| (m or rad); samples beyond are flagged; "
                     "default inf")
      .def_readwrite("energy_balance", &SimulationOptions::energy_balance,
                     "integrate the work of thrust, moment and dampers (default True)");

  m.def("conservative_options", &conservative_options, py::arg("stop_time"),
        "Options for a conservative run (no thrust, no damping) to stop_time [s]: Adams at rtol "
        "1e-11, atol 1e-13; the spinning two-mass vehicle drifts 1.6e-11 (100 s) and 1.3e-10 "
        "(660 s) in energy instead of 6.6e-7 and 5.5e-6 at the defaults (C++ "
        "slosh::conservative_options).");
  m.def(
      "tighter_tolerances",
      [](const SimulationOptions& o, double factor) { return tighter_tolerances(o, factor); },
      py::arg("options"), py::arg("factor") = 10.0,
      "The same options with rtol, atol and atol_vector divided by factor (> 1): the check run "
      "behind every verdict (docs/theory.md, section 12).");

  py::class_<IntegratorStats>(m, "IntegratorStats",
                              "Integrator counters at the end (or the failure).")
      .def_readonly("steps", &IntegratorStats::steps)
      .def_readonly("rhs_evals", &IntegratorStats::rhs_evals)
      .def_readonly("lin_rhs_evals", &IntegratorStats::lin_rhs_evals,
                    "right-hand-side calls of difference-quotient Jacobians")
      .def_readonly("total_rhs_evals", &IntegratorStats::total_rhs_evals)
      .def_readonly("jac_evals", &IntegratorStats::jac_evals)
      .def_readonly("lin_setups", &IntegratorStats::lin_setups)
      .def_readonly("error_test_failures", &IntegratorStats::error_test_failures)
      .def_readonly("nonlinear_iterations", &IntegratorStats::nonlinear_iterations)
      .def_readonly("nonlinear_convergence_failures",
                    &IntegratorStats::nonlinear_convergence_failures)
      .def_readonly("root_fn_evals", &IntegratorStats::root_fn_evals)
      .def_readonly("quadrature_evals", &IntegratorStats::quadrature_evals)
      .def_readonly("root_events", &IntegratorStats::root_events)
      .def_readonly("warnings", &IntegratorStats::warnings)
      .def_readonly("stability_limit_order_reductions",
                    &IntegratorStats::stability_limit_order_reductions,
                    "order reductions by BDF stability-limit detection")
      .def_readonly("last_step", &IntegratorStats::last_step, "[s]")
      .def_readonly("last_order", &IntegratorStats::last_order)
      .def_readonly("current_time", &IntegratorStats::current_time, "[s]")
      .def_readonly("wall_time_seconds", &IntegratorStats::wall_time_seconds,
                    "time spent advancing the integrator [s]")
      .def_readonly("jacobian", &IntegratorStats::jacobian, "how the Newton Jacobian was obtained");

  py::class_<EnergyBalance>(m, "EnergyBalance",
                            "The energy balance r(t) = E(t) - E(0) - W(t) of a run [J].")
      .def_readonly("available", &EnergyBalance::available)
      .def_readonly("note", &EnergyBalance::note)
      .def_readonly("initial_energy", &EnergyBalance::initial_energy, "E(0) [J]")
      .def_readonly("max_abs_residual", &EnergyBalance::max_abs_residual, "max |r| [J]")
      .def_readonly("max_relative_residual", &EnergyBalance::max_relative_residual,
                    "max |r| / max(|E|, |W|)")
      .def_readonly("final_residual", &EnergyBalance::final_residual, "r at the last sample [J]");

  py::class_<RootEvent>(m, "CvodeRootEvent", "One event: its time and the roots that fired.")
      .def_readonly("t", &RootEvent::t, "[s]")
      .def_readonly("directions", &RootEvent::directions,
                    "per event function: +1 rose through 0, -1 fell, 0 did not fire");

  py::class_<PolicySample>(m, "PolicySample", "What a policy reports for one sample.")
      .def_readonly("requested", &PolicySample::requested,
                    "inputs the controller asked for, before any limit")
      .def_readonly("command", &PolicySample::command, "inputs the plant received (after limits)")
      .def_readonly("actual", &PolicySample::actual,
                    "inputs the vehicle felt (behind a servo or a delay); NaN when unknown")
      .def_property_readonly(
          "applied",
          [](const PolicySample& s) {
            deprecated("PolicySample.applied", "PolicySample.command");
            return s.command;
          },
          "deprecated: command")
      .def_property_readonly(
          "commanded",
          [](const PolicySample& s) {
            deprecated("PolicySample.commanded", "PolicySample.requested");
            return s.requested;
          },
          "deprecated: requested")
      .def_readonly("saturated", &PolicySample::saturated)
      .def_readonly("infeasible", &PolicySample::infeasible)
      .def_readonly("extra", &PolicySample::extra, "the policy's extra columns");

  py::class_<PyTrajectory>(m, "Trajectory",
                           "A simulated run. Arrays (numpy, read-only, SI units): t (samples), "
                           "x (samples x states, columns `names`), inputs (the command after "
                           "limits: delta [rad], M [N m]), requested, actual, saturated, "
                           "infeasible, extra (columns "
                           "`extra_names`), work and energy_residual [J].")
      .def_property_readonly("t", &PyTrajectory::t, "sample times [s]")
      .def_property_readonly("x", &PyTrajectory::x,
                             "states, one row per sample (columns `names`, SI units)")
      .def_property_readonly("inputs", &PyTrajectory::inputs,
                             "the command the plant received, after limits (delta [rad], M "
                             "[N m]), one row per sample")
      .def_property_readonly("requested", &PyTrajectory::requested,
                             "what the controller asked for, before limits (delta [rad], M [N m])")
      .def_property_readonly("actual", &PyTrajectory::actual,
                             "what the vehicle felt, behind a servo or a delay (delta [rad], M "
                             "[N m]); NaN where unknown")
      .def_property_readonly(
          "commanded",
          [](const PyTrajectory& t) {
            deprecated("Trajectory.commanded", "Trajectory.requested");
            return t.requested();
          },
          "deprecated: requested")
      .def_property_readonly("saturated", &PyTrajectory::saturated)
      .def_property_readonly("infeasible", &PyTrajectory::infeasible)
      .def_property_readonly("extra", &PyTrajectory::extra, "the policy's columns (extra_names)")
      .def_property_readonly("outputs", &PyTrajectory::outputs,
                             "per-sample outputs, one row per sample (columns `output_names`): "
                             "a spatial run's applied inputs (delta_p, delta_y [rad], M_x, M_y, "
                             "M_z [N m]), a tank run's motion and loads; empty for a planar run")
      .def_property_readonly(
          "output_names", [](const PyTrajectory& t) { return t.get().output_names; },
          "names of the columns of `outputs`")
      .def_property_readonly("work", &PyTrajectory::work, "W(t_k) [J]")
      .def_property_readonly("energy_residual", &PyTrajectory::energy_residual,
                             "r(t_k) = E(t_k) - E(0) - W(t_k) [J]")
      .def_property_readonly("slosh_out_of_bounds", &PyTrajectory::slosh_out_of_bounds)
      .def_property_readonly(
          "names", [](const PyTrajectory& t) { return t.get().names; }, "state column names")
      .def_property_readonly("extra_names",
                             [](const PyTrajectory& t) { return t.get().extra_names; })
      .def_property_readonly(
          "root_times", [](const PyTrajectory& t) { return t.get().root_times; },
          "times of the root events [s] (also samples of t)")
      .def_property_readonly("root_events",
                             [](const PyTrajectory& t) { return t.get().root_events; })
      .def_property_readonly(
          "max_abs_slosh", [](const PyTrajectory& t) { return t.get().max_abs_slosh; },
          "largest |eta_n| over the samples [m or rad]")
      .def_property_readonly(
          "limits_reported", [](const PyTrajectory& t) { return t.get().limits_reported; },
          "whether the policy reported its limits: False for a plain callable, whose "
          "saturated/infeasible flags are False whatever it did (\"not reported\")")
      .def_property_readonly(
          "first_out_of_bounds_time",
          [](const PyTrajectory& t) { return t.get().first_out_of_bounds_time; },
          "first sample time with |eta_n| beyond slosh_bound [s]; NaN if none")
      .def_property_readonly(
          "stats", [](const PyTrajectory& t) -> const IntegratorStats& { return t.get().stats; },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "energy_balance",
          [](const PyTrajectory& t) -> const EnergyBalance& { return t.get().energy_balance; },
          py::return_value_policy::reference_internal)
      .def("out_of_bounds_samples",
           [](const PyTrajectory& t) { return t.get().out_of_bounds_samples(); })
      .def_property_readonly(
          "_released_interval", [](const PyTrajectory& t) { return t.released(); },
          "Private (tests): (start, end) of the C++ run without the GIL on the clock of "
          "time.perf_counter() [s]; (-1, -1) when not known.")
      .def("__len__", [](const PyTrajectory& t) { return t.get().size(); });

  m.def(
      "_real_array",
      [](const std::string& name, const py::handle& value, int ndim) {
        return checked_array(name.c_str(), value, ndim);
      },
      py::arg("name"), py::arg("value"), py::arg("ndim"),
      "Private: the checked conversion of every array argument (a float64 array of ndim "
      "dimensions, or ValidationError naming `name`).");
  m.def(
      "_simulate",
      [](const py::object& vehicle, const py::object& policy, const Vec<"x0">& x0,
         SimulationOptions options, const py::list& events) {
        for (const py::handle e : events)
          options.events.push_back(
              make_event(py::reinterpret_borrow<py::object>(e), x0.value.size()));
        if (py::isinstance<MassSpringV>(vehicle))
          return run(vehicle.cast<const MassSpringV&>(), policy, x0.value, options);
        if (py::isinstance<PendulumV>(vehicle))
          return run(vehicle.cast<const PendulumV&>(), policy, x0.value, options);
        if (py::isinstance<PyFrozenFuel>(vehicle))
          return run_rigid(vehicle, policy, x0.value, options);
        if (auto r = simulate_plant(vehicle, policy, x0.value, options)) return *r;
        throw py::type_error(
            "simulate: vehicle must be a MassSpringVehicle, a PendulumVehicle, a FrozenFuel, a "
            "RateLimitedGimbal, a PadeDelay, a WithAttitudeIntegral, a "
            "CommandedAccelerationPlant or a tanks.DepletingVehicle");
      },
      py::arg("vehicle"), py::arg("policy"), py::arg("x0"), py::arg("options"), py::arg("events"),
      "The C++ simulate(); use slosh.simulate().");
}

}  // namespace slosh::python
