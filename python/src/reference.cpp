// SPDX-License-Identifier: MIT
// What the Python module takes from the closed loops precompiled for the project's C++ programs
// (slosh_instances, tests/support/instances): fixed-N vehicles built the way the C++ examples
// build them.
//  - simulate_commanded_acceleration() for the thesis cases (two or four mass-spring modes under
//    MassSpringLyapunov, one pendulum under PendulumLyapunov): the ideal plant is a thesis
//    device, so only its precompiled instantiations are bound (no compile time of its own).
//  - Private references for the tests and the benchmark: a preset's equations of motion on the
//    fixed-N C++ vehicle, and the section 4.2.1 pendulum LQR flown as
//    examples/pendulum_lqr.cpp flies it.
//  - For the scipy LSODA benchmark (benchmarks/python/bench_lsoda.py): the two-mass closed loop
//    of simulate_commanded_acceleration() as a right-hand side and Jacobian (core_commanded.cpp),
//    and the same burn timed in C++.
#include <string>

#include "common.hpp"
#include "core_commanded.hpp"
#include "instances/closed_loops.hpp"  // the shared instantiations (simulate, design_lqr)
#include "slosh/sample_models.hpp"

namespace slosh::python {

namespace {

template <class V>
py::tuple eom(const V& v, const Eigen::VectorXd& x, const Inputs<double>& u) {
  const Eigen::VectorXd xdot = v.derivative(x, u);
  return py::make_tuple(xdot, v.energy(x), v.kinetic_energy(x), v.potential_energy(x),
                        v.power(x, u));
}

/// The section 4.2.1 design and policy, as examples/pendulum_lqr.cpp builds them (one fixed
/// pendulum, samples::pendulum_lqr_design).
struct PendulumLqr {
  PendulumVehicle<1> vehicle = make_vehicle<1>(presets::pendulum_table_4_1().parameters);
  LqrDesign design = samples::pendulum_lqr_design(vehicle);
  LqrPolicy policy{design};
};

template <int N, class V>
auto fixed_vehicle(const V& v) {
  std::vector<typename V::Parameters> modes;
  for (Eigen::Index n = 0; n < v.mode_count(); ++n) modes.push_back(v.mode(n));
  return Vehicle<typename V::ElementKind, N>(v.body(), v.fuel().fixed(), modes,
                                             kRequiresFixedMass<typename V::ElementKind>);
}

template <int N, class V, class Law>
Trajectory commanded(const V& v, const Law& law, const Eigen::VectorXd& x0,
                     const SimulationOptions& options) {
  const auto fixed = fixed_vehicle<N>(v);
  // Ctrl-C: these closed loops are the C++ programs' (precompiled, no stop check in the law), so
  // an event function carries the check: CVODE evaluates it after every step. It never fires
  // (its value stays 1), so the run is the same; its column is dropped from the root events.
  return interruptible("simulate_commanded_acceleration()", [&](const std::atomic<bool>* stop) {
    SimulationOptions o = options;
    const std::size_t user_events = o.events.size();
    if (stop != nullptr) {
      o.events.push_back([stop](double, const Eigen::Ref<const Eigen::VectorXd>&) -> double {
        if (stop->load(std::memory_order_relaxed)) throw Interrupted();
        return 1.0;
      });
    }
    const auto drop_stop_column = [user_events](Trajectory& t) {
      for (RootEvent& e : t.root_events) e.directions.resize(user_events);
    };
    try {
      const GilRelease release;
      Trajectory tr = simulate_commanded_acceleration(fixed, law, x0, o);
      drop_stop_column(tr);
      return tr;
    } catch (const IntegrationFailure& e) {
      Trajectory partial = e.partial();
      drop_stop_column(partial);
      throw IntegrationFailure(e, std::move(partial));
    }
  });
}

[[noreturn]] void unsupported_commanded(const std::string& what) {
  throw std::invalid_argument(
      "simulate_commanded_acceleration: " + what +
      ": bound for the thesis cases only, a MassSpringVehicle with 2 or 4 modes under "
      "MassSpringLyapunov or a PendulumVehicle with 1 pendulum under PendulumLyapunov (fly "
      "other cases on the physical plant: ExactInversion(vehicle, law, limits))");
}

/// x as a C-contiguous float64 array of CommandedTwoMassLoop::kStates entries: such an array
/// as it is (what an integrator passes at every call), anything else through checked_array().
py::array_t<double, py::array::c_style> loop_state(const py::handle& x) {
  using Array = py::array_t<double, py::array::c_style>;
  const Array a =
      py::isinstance<Array>(x) ? py::reinterpret_borrow<Array>(x) : checked_array("x", x, 1);
  if (a.ndim() != 1 || a.shape(0) != CommandedTwoMassLoop::kStates)
    throw std::invalid_argument("x.size() = " + std::to_string(a.size()) + ": must be " +
                                std::to_string(CommandedTwoMassLoop::kStates));
  return a;
}

}  // namespace

void bind_reference(py::module_& m) {
  m.def(
      "_simulate_commanded_acceleration",
      [](const py::object& vehicle, const py::object& law, const Vec<"x0">& x0,
         SimulationOptions options, const py::list& events) {
        for (const py::handle e : events)
          options.events.push_back(
              make_event(py::reinterpret_borrow<py::object>(e), x0.value.size()));
        if (py::isinstance<MassSpringV>(vehicle)) {
          const auto& v = vehicle.cast<const MassSpringV&>();
          if (!py::isinstance<MassSpringLyapunov>(law))
            unsupported_commanded("a MassSpringVehicle needs a MassSpringLyapunov law");
          const auto& l = law.cast<const MassSpringLyapunov&>();
          if (v.mode_count() == 2) return PyTrajectory(commanded<2>(v, l, x0.value, options));
          if (v.mode_count() == 4) return PyTrajectory(commanded<4>(v, l, x0.value, options));
          unsupported_commanded("mode_count = " + std::to_string(v.mode_count()));
        }
        if (py::isinstance<PendulumV>(vehicle)) {
          const auto& v = vehicle.cast<const PendulumV&>();
          if (!py::isinstance<PendulumLyapunov>(law))
            unsupported_commanded("a PendulumVehicle needs a PendulumLyapunov law");
          if (v.mode_count() != 1)
            unsupported_commanded("mode_count = " + std::to_string(v.mode_count()));
          return PyTrajectory(
              commanded<1>(v, law.cast<const PendulumLyapunov&>(), x0.value, options));
        }
        throw py::type_error(
            "simulate_commanded_acceleration: vehicle must be a MassSpringVehicle or a "
            "PendulumVehicle");
      },
      py::arg("vehicle"), py::arg("law"), py::arg("x0"), py::arg("options"), py::arg("events"),
      "The C++ simulate_commanded_acceleration(); use slosh.simulate_commanded_acceleration().");

  py::class_<CommandedTwoMassLoop>(
      m, "_CommandedTwoMassLoop",
      "Private (benchmark): the closed loop that simulate_commanded_acceleration() integrates for "
      "a MassSpringVehicle with 2 modes under a MassSpringLyapunov law (the fixed-N C++ loop, "
      "compiled like the library's), as rhs(t, x) and its automatic-differentiation "
      "jacobian(t, x), for an external integrator (benchmarks/python/bench_lsoda.py).")
      .def(py::init<const MassSpringV&, const MassSpringLyapunov&>(), py::arg("vehicle"),
           py::arg("law"))
      .def(
          "rhs",
          [](const CommandedTwoMassLoop& loop, double t, const py::handle& x) {
            const auto a = loop_state(x);
            py::array_t<double> xdot(CommandedTwoMassLoop::kStates);
            loop.rhs(t, a.data(), xdot.mutable_data());
            return xdot;
          },
          py::arg("t"), py::arg("x"), "x_dot = f(t, x) (a new array of 8 entries)")
      .def(
          "jacobian",
          [](const CommandedTwoMassLoop& loop, double t, const py::handle& x) {
            const auto a = loop_state(x);
            constexpr auto n = static_cast<py::ssize_t>(CommandedTwoMassLoop::kStates);
            py::array_t<double> J({n, n});
            loop.jacobian(t, a.data(), J.mutable_data());
            return J;
          },
          py::arg("t"), py::arg("x"), "J[r, c] = d f_r / d x_c at (t, x) (a new 8 x 8 array)");

  m.def(
      "_time_cpp_commanded_acceleration",
      [](const MassSpringV& v, const MassSpringLyapunov& law, const Vec<"x0">& x0,
         const SimulationOptions& options, int repeats) {
        if (v.mode_count() != 2)
          unsupported_commanded("mode_count = " + std::to_string(v.mode_count()));
        const auto fixed = fixed_vehicle<2>(v);
        std::vector<Interval> times;
        const GilRelease release;
        for (int k = 0; k < repeats; ++k) {
          const double start = steady_seconds();
          { const Trajectory tr = simulate_commanded_acceleration(fixed, law, x0.value, options); }
          times.emplace_back(start, steady_seconds());
        }
        return times;
      },
      py::arg("vehicle"), py::arg("law"), py::arg("x0"), py::arg("options"), py::arg("repeats") = 1,
      "Private (benchmark): (start, end) times [s] on the C++ steady clock of `repeats` runs of "
      "simulate_commanded_acceleration() for a MassSpringVehicle with 2 modes, on the fixed-N "
      "vehicle and precompiled instantiation that slosh.simulate_commanded_acceleration() uses "
      "(the vehicle converted once, outside the timed runs).");

  m.def(
      "_reference_eom",
      [](const std::string& preset, const Vec<"x">& x, const Inputs<double>& u) {
        if (preset == "avum_two_mass")
          return eom(make_vehicle<2>(presets::avum_two_mass().parameters), x.value, u);
        if (preset == "avum_four_mass")
          return eom(make_vehicle<4>(presets::avum_four_mass().parameters), x.value, u);
        if (preset == "pendulum_table_4_1")
          return eom(make_vehicle<1>(presets::pendulum_table_4_1().parameters), x.value, u);
        throw std::invalid_argument("preset = '" + preset + "': not a preset name");
      },
      py::arg("preset"), py::arg("x"), py::arg("u") = Inputs<double>{},
      "Private (tests): (x_dot, E, T, U, power) of a preset's fixed-N C++ vehicle.");

  m.def(
      "_reference_pendulum_lqr",
      [](const SimulationOptions& options) {
        const PendulumLqr c;
        Trajectory tr;
        {
          const GilRelease release;
          tr = simulate(c.vehicle, c.policy, presets::pendulum_table_4_1().x0, options);
        }
        return py::make_tuple(PyTrajectory(std::move(tr)), c.design.lqr.K,
                              c.design.lqr.closed_loop_poles);
      },
      py::arg("options"),
      "Private (tests): the section 4.2.1 LQR flown from the thesis state on the fixed-N C++ "
      "vehicle of examples/pendulum_lqr.cpp: (Trajectory, K, closed-loop poles).");

  m.def(
      "_time_cpp_fixed_pendulum_lqr",
      [](const SimulationOptions& options, int repeats) {
        const PendulumLqr c;
        const Eigen::VectorXd x0 = presets::pendulum_table_4_1().x0;
        std::vector<Interval> times;
        const GilRelease release;
        for (int k = 0; k < repeats; ++k) {
          const double start = steady_seconds();
          { const Trajectory tr = simulate(c.vehicle, c.policy, x0, options); }
          times.emplace_back(start, steady_seconds());
        }
        return times;
      },
      py::arg("options"), py::arg("repeats") = 1,
      "Private (benchmark): (start, end) times [s] of the section 4.2.1 LQR run on the fixed-N "
      "vehicle of the C++ example (PendulumVehicle<1>, precompiled in slosh_instances).");
}

}  // namespace slosh::python
