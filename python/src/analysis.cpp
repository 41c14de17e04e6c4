// SPDX-License-Identifier: MIT
// Loop analysis (slosh/analysis/loop_analysis.hpp: frequency response, the loop broken at an
// actuator channel, its margins, labelled poles), building and exporting a StateSpace
// (slosh/analysis/state_space_io.hpp) and the trajectory CSV writer
// (slosh/integrators/csv_writer.hpp). The numerics are the precompiled ones of slosh::compiled;
// this unit is binding code only.
#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/stl/filesystem.h>

#include "common.hpp"
#include "slosh/analysis/loop_analysis.hpp"
#include "slosh/analysis/state_space_io.hpp"
#include "slosh/control/controllability.hpp"
#include "slosh/control/lyapunov_laws.hpp"
#include "slosh/control/riccati.hpp"
#include "slosh/integrators/csv_writer.hpp"
#include "slosh/version.hpp"

namespace slosh::python {

namespace {

/// A signal list from Python: names ("theta"), or (name, unit) pairs; a name alone takes the
/// library's unit of that state name (state_unit(), "" when it knows none).
std::vector<Signal> signals_of(const char* field, const py::handle& given, Eigen::Index expected,
                               const char* prefix) {
  std::vector<Signal> out;
  if (given.is_none()) {
    for (Eigen::Index i = 0; i < expected; ++i)
      out.push_back({std::string(prefix) + std::to_string(i + 1), ""});
    return out;
  }
  if (py::isinstance<py::str>(given) || !py::isinstance<py::sequence>(given))
    throw std::invalid_argument(std::string(field) +
                                ": must be a list of names or (name, unit) pairs");
  for (const py::handle item : given) {
    if (py::isinstance<py::str>(item)) {
      const std::string name = item.cast<std::string>();
      out.push_back({name, state_unit(name)});
    } else if (py::isinstance<Signal>(item)) {
      out.push_back(item.cast<Signal>());
    } else if (py::isinstance<py::sequence>(item) && py::len(item) == 2) {
      const auto pair = item.cast<py::sequence>();
      out.push_back({py::str(pair[0]).cast<std::string>(), py::str(pair[1]).cast<std::string>()});
    } else {
      throw std::invalid_argument(std::string(field) + "[" + std::to_string(out.size()) +
                                  "]: must be a name or a (name, unit) pair");
    }
  }
  return out;
}

/// G(j omega) as a complex array of shape (len(omega), p, m).
py::array_t<std::complex<double>> response_array(const std::vector<Eigen::MatrixXcd>& g,
                                                 Eigen::Index p, Eigen::Index m) {
  py::array_t<std::complex<double>> a({static_cast<py::ssize_t>(g.size()),
                                       static_cast<py::ssize_t>(p), static_cast<py::ssize_t>(m)});
  auto r = a.mutable_unchecked<3>();
  for (std::size_t k = 0; k < g.size(); ++k)
    for (Eigen::Index i = 0; i < p; ++i)
      for (Eigen::Index j = 0; j < m; ++j) r(static_cast<py::ssize_t>(k), i, j) = g[k](i, j);
  return a;
}

/// One field of a StateSpace's signal list, e.g. the state names.
template <std::vector<Signal> StateSpace::*List, std::string Signal::*Field>
std::vector<std::string> column(const StateSpace& s) {
  std::vector<std::string> v;
  for (const Signal& g : s.*List) v.push_back(g.*Field);
  return v;
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::class_<Signal>(m, "Signal", "One signal of a StateSpace: its name and SI unit.")
      .def(py::init([](std::string name, std::string unit) {
             return Signal{std::move(name), std::move(unit)};
           }),
           py::arg("name"), py::arg("unit") = "")
      .def_readwrite("name", &Signal::name)
      .def_readwrite("unit", &Signal::unit)
      .def("__repr__",
           [](const Signal& s) { return "Signal('" + s.name + "', '" + s.unit + "')"; });

  // --- State space ----------------------------------------------------------------------------
  py::class_<StateSpace>(m, "StateSpace",
                         "dx/dt = A dx + B du, dy = C dx + D du in deviations from (x0, u0), "
                         "with named signals (state_names, input_names, output_names; units in "
                         "*_units).")
      .def(py::init([](const Mat<"A">& A, const Mat<"B">& B, const py::object& C,
                       const py::object& D, const py::object& states, const py::object& inputs,
                       const py::object& outputs, std::string kind) {
             StateSpace s;
             s.A = A.value;
             s.B = B.value;
             const Eigen::Index n = s.A.rows(), k = s.B.cols();
             s.C = C.is_none() ? Eigen::MatrixXd::Identity(n, n)
                               : Eigen::MatrixXd(py::cast<Mat<"C">>(C).value);
             s.D = D.is_none() ? Eigen::MatrixXd::Zero(s.C.rows(), k)
                               : Eigen::MatrixXd(py::cast<Mat<"D">>(D).value);
             s.states = signals_of("states", states, n, "x");
             s.inputs = signals_of("inputs", inputs, k, "u");
             s.outputs = C.is_none() && outputs.is_none()
                             ? s.states
                             : signals_of("outputs", outputs, s.C.rows(), "y");
             s.kind = std::move(kind);
             s.x0 = Eigen::VectorXd::Zero(n);
             s.validate();
             return s;
           }),
           py::arg("A"), py::arg("B"), py::arg("C") = py::none(), py::arg("D") = py::none(),
           py::kw_only(), py::arg("states") = py::none(), py::arg("inputs") = py::none(),
           py::arg("outputs") = py::none(), py::arg("kind") = "",
           "A model dx/dt = A x + B u, y = C x + D u from matrices (C defaults to the identity, D "
           "to zero), with named signals: `states`, `inputs`, `outputs` are lists of names or "
           "(name, unit) pairs (a library state name alone takes its unit, e.g. 'theta': rad; "
           "default x1.., u1.., y1..). ValidationError names a matrix whose size does not match "
           "the names, or a non-finite entry.")
      .def_readonly("A", &StateSpace::A)
      .def_readonly("B", &StateSpace::B)
      .def_readonly("C", &StateSpace::C)
      .def_readonly("D", &StateSpace::D)
      .def_readonly("kind", &StateSpace::kind)
      .def_readonly("x0", &StateSpace::x0)
      .def_readonly("u0", &StateSpace::u0, "inputs at the operating point [rad, N m]")
      .def_readonly("t0", &StateSpace::t0, "time of the operating point [s]")
      .def_property_readonly("state_names", column<&StateSpace::states, &Signal::name>)
      .def_property_readonly("state_units", column<&StateSpace::states, &Signal::unit>)
      .def_property_readonly("input_names", column<&StateSpace::inputs, &Signal::name>)
      .def_property_readonly("input_units", column<&StateSpace::inputs, &Signal::unit>)
      .def_property_readonly("output_names", column<&StateSpace::outputs, &Signal::name>)
      .def_property_readonly("output_units", column<&StateSpace::outputs, &Signal::unit>)
      .def("state_count", &StateSpace::state_count)
      .def("input_count", &StateSpace::input_count)
      .def("output_count", &StateSpace::output_count)
      .def("validate", &StateSpace::validate,
           "ValidationError unless the sizes match the signal lists and every entry is finite")
      .def("__repr__", [](const StateSpace& s) {
        return "<slosh.StateSpace '" + s.kind + "': " + std::to_string(s.state_count()) +
               " states, " + std::to_string(s.input_count()) + " inputs, " +
               std::to_string(s.output_count()) + " outputs>";
      });

  m.def(
      "frequency_response",
      [](const StateSpace& s, const Vec<"omega">& omega) {
        std::vector<Eigen::MatrixXcd> g;
        {
          const std::span<const double> w(omega.value.data(),
                                          static_cast<std::size_t>(omega.value.size()));
          g = frequency_response(s, w);
        }
        return response_array(g, s.output_count(), s.input_count());
      },
      py::arg("ss"), py::arg("omega"),
      "G(j omega) = C (j omega I - A)^-1 B + D at every omega [rad/s] (non-negative, increasing): "
      "a complex array of shape (len(omega), outputs, inputs) (Hessenberg method, Laub 1981). "
      "ValidationError for an invalid model or grid, or a pole on the imaginary axis at a grid "
      "frequency.");
  m.def(
      "log_frequency_grid",
      [](double lo, double hi, int count) {
        const std::vector<double> g = log_frequency_grid(lo, hi, count);
        return Eigen::VectorXd(
            Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size())));
      },
      py::arg("lo"), py::arg("hi"), py::arg("count"),
      "`count` frequencies [rad/s] spaced logarithmically from lo to hi, both included.");
  m.def("loop_transfer", &loop_transfer, py::arg("loop_at_actuator"), py::arg("channel"),
        "The SISO loop transfer L(s) (negative feedback) of loop_at_actuator_state_space() broken "
        "at `channel` (InputChannel.DELTA or MOMENT), the other channel's feedback closed.");

  py::class_<Crossover>(m, "Crossover", "A crossover of a loop transfer and the margin read there.")
      .def_readonly("omega", &Crossover::omega, "[rad/s]")
      .def_readonly("margin", &Crossover::margin,
                    "gain margin [factor] at a phase crossover; phase margin [deg] at a gain "
                    "crossover (signed: > 0 a lag of that size destabilizes)")
      .def_readonly("slower_than_time_scale", &Crossover::slower_than_time_scale,
                    "omega < 1 / MarginOptions.time_scale")
      .def("__repr__", [](const Crossover& c) {
        return "Crossover(omega=" + fmt(c.omega) + ", margin=" + fmt(c.margin) +
               (c.slower_than_time_scale ? ", slower_than_time_scale=True)" : ")");
      });
  py::class_<MarginSummary>(m, "MarginSummary",
                            "The smallest gain, phase and delay margins over a set of crossovers.")
      .def_readonly("gain_margin", &MarginSummary::gain_margin, "[factor]")
      .def_readonly("gain_margin_db", &MarginSummary::gain_margin_db, "[dB]")
      .def_readonly("gain_margin_omega", &MarginSummary::gain_margin_omega, "[rad/s]")
      .def_readonly("phase_margin_deg", &MarginSummary::phase_margin_deg, "[deg], signed")
      .def_readonly("phase_margin_omega", &MarginSummary::phase_margin_omega, "[rad/s]")
      .def_readonly("delay_margin", &MarginSummary::delay_margin, "[s]");
  py::class_<LoopMargins>(
      m, "LoopMargins",
      "Stability margins of a SISO loop transfer (loop_margins()). Where a margin does not "
      "exist its *_defined flag is False, undefined_reason says why and its numbers are NaN.")
      .def_readonly("closed_loop_stable", &LoopMargins::closed_loop_stable)
      .def_readonly("open_loop_unstable_poles", &LoopMargins::open_loop_unstable_poles)
      .def_readonly("classical_defined", &LoopMargins::classical_defined)
      .def_readonly("phase_crossovers", &LoopMargins::phase_crossovers,
                    "arg L = -180 deg: the gain margins, increasing omega")
      .def_readonly("gain_crossovers", &LoopMargins::gain_crossovers,
                    "|L| = 1: the phase margins, increasing omega")
      .def_readonly("gain_margin", &LoopMargins::gain_margin, "smallest [factor]")
      .def_readonly("gain_margin_db", &LoopMargins::gain_margin_db, "[dB]")
      .def_readonly("gain_margin_omega", &LoopMargins::gain_margin_omega, "[rad/s]")
      .def_readonly("phase_margin_deg", &LoopMargins::phase_margin_deg,
                    "of smallest magnitude [deg], signed")
      .def_readonly("phase_margin_omega", &LoopMargins::phase_margin_omega, "[rad/s]")
      .def_readonly("delay_margin", &LoopMargins::delay_margin, "smallest destabilizing delay [s]")
      .def_readonly("within_time_scale", &LoopMargins::within_time_scale,
                    "the margins over the crossovers with omega >= 1 / time_scale")
      .def_readonly("disk_defined", &LoopMargins::disk_defined)
      .def_readonly("disk_alpha", &LoopMargins::disk_alpha,
                    "symmetric disk margin alpha = 1 / max |S - 1/2|")
      .def_readonly("disk_omega", &LoopMargins::disk_omega, "[rad/s] where |S - 1/2| peaks")
      .def_readonly("disk_gain_low", &LoopMargins::disk_gain_low, "[factor]")
      .def_readonly("disk_gain_high", &LoopMargins::disk_gain_high, "[factor]")
      .def_readonly("disk_phase_deg", &LoopMargins::disk_phase_deg, "[deg]")
      .def_readonly("undefined_reason", &LoopMargins::undefined_reason, "empty when all defined")
      .def("__repr__", [](const LoopMargins& l) {
        return "LoopMargins(gain_margin=" + fmt(l.gain_margin) +
               ", phase_margin_deg=" + fmt(l.phase_margin_deg) +
               ", delay_margin=" + fmt(l.delay_margin) + ", disk_alpha=" + fmt(l.disk_alpha) +
               (l.undefined_reason.empty() ? ""
                                           : ", undefined_reason='" + l.undefined_reason + "'") +
               ")";
      });
  py::class_<MarginOptions>(m, "MarginOptions",
                            "The frequency grid of loop_margins() and its time scale.")
      .def(py::init([](double omega_min, double omega_max, int points, double time_scale) {
             return MarginOptions{omega_min, omega_max, points, time_scale};
           }),
           py::arg("omega_min") = MarginOptions{}.omega_min,
           py::arg("omega_max") = MarginOptions{}.omega_max,
           py::arg("points") = MarginOptions{}.points,
           py::arg("time_scale") = MarginOptions{}.time_scale)
      .def_readwrite("omega_min", &MarginOptions::omega_min, "[rad/s]")
      .def_readwrite("omega_max", &MarginOptions::omega_max, "[rad/s]")
      .def_readwrite("points", &MarginOptions::points, "logarithmic grid points")
      .def_readwrite("time_scale", &MarginOptions::time_scale,
                     "[s], e.g. the burn time: slower crossovers are labelled; 0: none");
  m.def("loop_margins", &loop_margins, py::arg("L"), py::arg("options") = MarginOptions{},
        "Gain, phase, delay and disk margins of the SISO loop transfer L (loop_transfer()), every "
        "crossover on the whole frequency axis.");

  py::class_<LabelledPole>(m, "LabelledPole", "A closed-loop pole with what it belongs to.")
      .def_readonly("value", &LabelledPole::value, "[1/s]")
      .def_readonly("frequency", &LabelledPole::frequency, "|lambda| [rad/s]")
      .def_readonly("damping", &LabelledPole::damping, "-Re lambda / |lambda|")
      .def_readonly("mode", &LabelledPole::mode,
                    "'rigid', 'slosh n', 'actuator', 'controller' or 'other'")
      .def_readonly("participation", &LabelledPole::participation, "that group's share, (0, 1]")
      .def_readonly("loop_gain", &LabelledPole::loop_gain,
                    "slosh poles: |L(j |lambda|)| of the loop given to label_poles(); else NaN")
      .def_readonly("gain_stabilized", &LabelledPole::gain_stabilized)
      .def("__repr__", [](const LabelledPole& p) {
        return "LabelledPole(" + fmt(p.value.real()) + (p.value.imag() < 0 ? "" : "+") +
               fmt(p.value.imag()) + "j, mode='" + p.mode + "')";
      });
  m.def(
      "label_poles",
      [](const StateSpace& closed_loop, const std::optional<StateSpace>& L) {
        return label_poles(closed_loop, L ? &*L : nullptr);
      },
      py::arg("closed_loop"), py::arg("L") = py::none(),
      "The poles of a closed loop (closed_loop_state_space()), labelled from its state names, "
      "sorted by frequency; with L (a loop_transfer()) each slosh mode's loop gain says whether "
      "it is gain- or phase-stabilized.");

  m.def("state_unit", &state_unit, py::arg("name"),
        "The SI unit of a library state column ('theta' -> 'rad', 's_1' -> 'm'); '' if unknown.");

  // --- Riccati, Lyapunov, PBH, Gramian (slosh/control/riccati.hpp, controllability.hpp) ------
  py::class_<CareOptions>(m, "CareOptions", "Tolerances and limits of care() and lqr().")
      .def(py::init<>())
      .def_readwrite("symmetry_tolerance", &CareOptions::symmetry_tolerance,
                     "Q, R accepted as symmetric within this relative Frobenius distance")
      .def_readwrite("psd_tolerance", &CareOptions::psd_tolerance,
                     "Q accepted as positive semidefinite down to -psd_tolerance ||Q||_2")
      .def_readwrite("stability_margin", &CareOptions::stability_margin,
                     "eigenvalues with Re >= -margin ||A||_F are PBH-tested")
      .def_readwrite("pbh_tolerance", &CareOptions::pbh_tolerance,
                     "relative PBH sigma_min below which a mode is uncontrollable/unobservable")
      .def_readwrite("max_refinement_steps", &CareOptions::max_refinement_steps,
                     "Newton-Kleinman steps after the Schur solution (0: none)");
  py::class_<CareResult>(m, "CareResult", "Result of care().")
      .def_readonly("S", &CareResult::S, "stabilizing solution (symmetric PSD)")
      .def_readonly("residual", &CareResult::residual, "||CARE residual||_F, units of Q")
      .def_readonly("relative_residual", &CareResult::relative_residual,
                    "residual relative to the size of the equation's terms")
      .def_readonly("refinement_steps", &CareResult::refinement_steps);
  m.def(
      "care",
      [](const Mat<"A">& A, const Mat<"B">& B, const Mat<"Q">& Q, const Mat<"R">& R,
         const CareOptions& options) { return care(A.value, B.value, Q.value, R.value, options); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("options") = CareOptions{},
      "The stabilizing solution S of A^T S + S A - S B R^-1 B^T S + Q = 0 (ordered Schur method "
      "and Newton-Kleinman refinement). ValidationError names a bad shape, a non-symmetric or "
      "indefinite weight, or the eigenvalue that makes (A, B) unstabilizable.");
  m.def(
      "care_residual",
      [](const Mat<"A">& A, const Mat<"B">& B, const Mat<"Q">& Q, const Mat<"R">& R,
         const Mat<"S">& S) { return care_residual(A.value, B.value, Q.value, R.value, S.value); },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("S"),
      "A^T S + S A - S B R^-1 B^T S + Q for a given S.");
  m.def(
      "solve_lyapunov",
      [](const Mat<"A">& A, const Mat<"C">& C) { return solve_lyapunov(A.value, C.value); },
      py::arg("A"), py::arg("C"), "X with A^T X + X A + C = 0 (Bartels-Stewart).");
  py::class_<PbhTest>(m, "PbhTest", "Result of pbh_test().")
      .def_readonly("sigma_min", &PbhTest::sigma_min,
                    "smallest singular value of [A - lambda I, B]")
      .def_readonly("left_vector", &PbhTest::left_vector, "its unit left singular vector");
  m.def(
      "pbh_test",
      [](const Mat<"A">& A, const Mat<"B">& B, std::complex<double> lambda) {
        return pbh_test(A.value, B.value, lambda);
      },
      py::arg("A"), py::arg("B"), py::arg("lambda_"),
      "Popov-Belevitch-Hautus test of one eigenvalue: SVD of [A - lambda I, B].");
  py::class_<GramianInfo>(m, "GramianInfo", "A finite-horizon controllability Gramian.")
      .def_readonly("horizon", &GramianInfo::horizon, "T [s]")
      .def_readonly("W", &GramianInfo::W, "W(T), symmetrized")
      .def_readonly("min_eigenvalue", &GramianInfo::min_eigenvalue)
      .def_readonly("max_eigenvalue", &GramianInfo::max_eigenvalue)
      .def_readonly("condition_number", &GramianInfo::condition_number);
  m.def(
      "controllability_gramian",
      [](const Mat<"A">& A, const Mat<"B">& B, double horizon) {
        return controllability_gramian(A.value, B.value, horizon);
      },
      py::arg("A"), py::arg("B"), py::arg("horizon"),
      "W(T) = integral_0^T e^(A t) B B^T e^(A^T t) dt (Van Loan's block exponential), T [s].");
  m.def("thesis_mass_spring_gains", &thesis_mass_spring_gains,
        "The printed gains of thesis Table 3.3 (MassSpringLyapunovGains).");
  m.def("thesis_pendulum_gains", &thesis_pendulum_gains,
        "The printed gains of thesis Table 4.2 (PendulumLyapunovGains).");
  m.attr("version_major") = version_major;
  m.attr("version_minor") = version_minor;
  m.attr("version_patch") = version_patch;
  m.attr("version_string") = std::string(version_string);
  m.attr("MAX_GIMBAL_ANGLE") = kMaxGimbalAngle;  // [rad]: simulate() refuses a larger command

  // --- Export ---------------------------------------------------------------------------------
  m.def("to_json", &to_json, py::arg("ss"), "The model as JSON text (matrices, signals, units).");
  m.def(
      "to_csv",
      [](const StateSpace& s, const std::string& which) {
        if (which.size() != 1 || std::string("ABCD").find(which[0]) == std::string::npos)
          throw std::invalid_argument("which = '" + which + "': must be one of A, B, C, D");
        return to_csv(s, which[0]);
      },
      py::arg("ss"), py::arg("which"),
      "One matrix ('A', 'B', 'C' or 'D') as CSV text, with names.");
  m.def("to_matlab", &to_matlab, py::arg("ss"),
        "The model as a MATLAB/Octave script (A, B, C, D, names; ss() when the control package "
        "is there).");
  m.def(
      "to_python", [](const StateSpace& s) { return slosh::to_python(s); }, py::arg("ss"),
      "The model as a Python module's source (numpy matrices; control.ss when installed).");
  m.def(
      "write_state_space",
      [](const StateSpace& s, const std::filesystem::path& stem) { write_state_space(s, stem); },
      py::arg("ss"), py::arg("stem"),
      "Writes <stem>.json, <stem>_A.csv .. _D.csv, <stem>.m and <stem>.py as one set (all or "
      "none). The stem's file name must be a MATLAB and Python name.");

  py::class_<CsvMetadata>(m, "CsvMetadata", "What write_csv() records beside the CSV.")
      .def(py::init([](std::string model, std::string status, double rtol, double atol) {
             return CsvMetadata{std::move(model), std::move(status), rtol, atol};
           }),
           py::arg("model") = "", py::arg("status") = "complete",
           py::arg("rtol") = std::numeric_limits<double>::quiet_NaN(),
           py::arg("atol") = std::numeric_limits<double>::quiet_NaN())
      .def_readwrite("model", &CsvMetadata::model, "free text")
      .def_readwrite("status", &CsvMetadata::status, "'complete', or why the run ended early")
      .def_readwrite("rtol", &CsvMetadata::rtol)
      .def_readwrite("atol", &CsvMetadata::atol);
  m.def(
      "write_csv",
      [](const std::filesystem::path& path, const PyTrajectory& tr, const CsvMetadata& meta) {
        write_csv(path.string(), tr.get(), meta);
      },
      py::arg("path"), py::arg("trajectory"), py::arg("meta") = CsvMetadata{},
      "Writes a simulate() trajectory as CSV (t, the states, delta, M, delta_cmd, M_cmd, "
      "saturated, infeasible, the policy's columns; SI units, 17 digits) and <path>.meta.json "
      "(library version, model, status, tolerances, steps, the energy balance), each atomically.");
}

}  // namespace slosh::python
