# SPDX-License-Identifier: MIT
"""The public entry points of the C++ headers and the table of their Python forms in
docs/python.md (issue #29).

An entry point is a name declared at namespace scope in include/slosh/**/*.hpp, outside the
`detail` and `impl` namespaces: a class, struct, enum, alias, concept, function or constant. The
table "Every C++ entry point" of docs/python.md has one row per entry point: its qualified C++
name, its Python form (`slosh.x`, `slosh.tanks.x`, ...) or a dash and the reason there is none.
tests/python/test_api_table.py fails when a header gains an entry point the table does not list,
when the table lists one the headers no longer have, or when a listed Python form is missing.

    python3 tests/python/api_entry_points.py --list           # the entry points, one a line
    PYTHONPATH=build/release/python python3 tests/python/api_entry_points.py --table
                                              # a table for docs/python.md (Python forms found
                                              # by name; the reasons are to be written by hand)
"""

import argparse
import pathlib
import re
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
INCLUDE = REPO / "include"
DOC = REPO / "docs" / "python.md"
TABLE_HEADING = "## Every C++ entry point and its Python form"

_PRIVATE_NAMESPACES = {"detail", "impl", "json_detail", "element_contract"}
# what a `requires requires { ... }` or `= delete` leaves where a name would be
_KEYWORDS = {"requires", "delete", "default", "noexcept", "const", "override", "final"}


def _strip(text):
    """The source without comments, string and character literals, and preprocessor lines."""
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r'R"(\w*)\((?:.|\n)*?\)\1"', '""', text)
    text = re.sub(r'"(?:\\.|[^"\\\n])*"', '""', text)
    text = re.sub(r"'(?:\\.|[^'\\\n])'", "''", text)
    text = re.sub(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", "", text, flags=re.M)
    return text


def _drop_template_head(d):
    """`template <...> rest` -> `rest` (balanced angle brackets), repeatedly; and a leading
    requires-clause."""
    while d.startswith("template"):
        i = d.find("<")
        if i < 0:
            return d
        depth = 0
        for j in range(i, len(d)):
            if d[j] == "<":
                depth += 1
            elif d[j] == ">":
                depth -= 1
                if depth == 0:
                    d = d[j + 1:].strip()
                    break
        else:
            return d
    return d


def _declarations(text):
    """(namespace path, declaration text) of every statement or block head at namespace scope."""
    stack = []  # ("ns", name) or ("block", None)
    buf = []
    depth_paren = 0
    for c in text:
        if c == "(":
            depth_paren += 1
        elif c == ")":
            depth_paren -= 1
        if c == "{" and depth_paren == 0:
            head = "".join(buf)
            m = re.search(r"(?:inline\s+)?namespace\s+([\w:]*)\s*$", head)
            if m is not None:
                stack.append(("ns", m.group(1)))
            else:
                if all(k == "ns" for k, _ in stack):
                    yield [n for _, n in stack], " ".join(head.split())
                stack.append(("block", None))
            buf = []
        elif c == "}" and depth_paren == 0:
            if stack:
                stack.pop()
            buf = []
        elif c == ";" and depth_paren == 0:
            if all(k == "ns" for k, _ in stack):
                yield [n for _, n in stack], " ".join("".join(buf).split())
            buf = []
        else:
            buf.append(c)


def _name_of(d):
    """(kind, name) of one namespace-scope declaration, or None."""
    d = re.sub(r"\[\[[^\]]*\]\]\s*", "", d).strip()
    if not d or d.startswith(("using namespace", "static_assert", "extern template", "friend")):
        return None
    if d.startswith("template") and not re.match(r"template\s*<", d):
        return None  # an explicit instantiation
    d = _drop_template_head(d)
    d = re.sub(r"^requires\s+.*?(?=\b(struct|class|inline|constexpr|SLOSH_DECL)\b)", "", d)
    m = re.match(r"(struct|class|enum class|enum struct|enum|union)\s+(\w+)", d)
    if m:
        return ("enum" if m.group(1).startswith("enum") else m.group(1)), m.group(2)
    m = re.match(r"using\s+(\w+)\s*=", d)
    if m:
        return "alias", m.group(1)
    if d.startswith("using "):
        return None  # using-declaration
    m = re.match(r"concept\s+(\w+)", d)
    if m:
        return "concept", m.group(1)
    if "operator" in d.split("(")[0]:
        return None
    # a variable: `[inline] [constexpr] type name = ...` / `type name{...}` (no '(' before '=')
    m = re.match(r"^(?:(?:inline|constexpr|static|const|extern)\s+)*[\w:<>,\s*&]+?\b(\w+)\s*(?:=|\{|$)", d)
    if m and "(" not in d.split("=")[0]:
        return "constant", m.group(1)
    m = re.match(r"^(?:(?:inline|constexpr|static|SLOSH_DECL|explicit|friend|consteval)\s+)*"
                 r"(?:[\w:<>,\s*&]|\[\[.*?\]\])*?\b(\w+)\s*\(", d)
    if m and m.group(1) not in ("decltype", "sizeof", "alignof", "noexcept", "requires"):
        return "function", m.group(1)
    return None


def entry_points(include=INCLUDE):
    """{qualified C++ name: (kind, header)} of every public entry point, in header order."""
    out = {}
    for f in sorted((include / "slosh").rglob("*.hpp")):
        for ns, d in _declarations(_strip(f.read_text())):
            parts = [p for n in ns for p in n.split("::") if p]
            if not parts or parts[0] != "slosh" or _PRIVATE_NAMESPACES & set(parts):
                continue
            got = _name_of(d)
            if got is None:
                continue
            kind, name = got
            if name.startswith("_") or name in _KEYWORDS:
                continue
            q = "::".join(parts + [name])
            out.setdefault(q, (kind, str(f.relative_to(include))))
    return out


def table_rows(text=None):
    """{C++ name: (python form or None, note)} of the table in docs/python.md."""
    text = DOC.read_text() if text is None else text
    if TABLE_HEADING not in text:
        return {}
    section = text.split(TABLE_HEADING, 1)[1]
    nxt = re.search(r"^## ", section, flags=re.M)
    section = section[: nxt.start()] if nxt else section
    rows = {}
    for line in section.splitlines():
        m = re.match(r"^\|\s*`([^`]+)`\s*\|\s*(.*?)\s*\|\s*(.*?)\s*\|\s*$", line)
        if not m:
            continue
        cpp, py, note = m.groups()
        forms = re.findall(r"`([^`]+)`", py)
        rows[cpp] = (forms, note)
    return rows


def python_form(cpp):
    """The Python object of that C++ name in the bound module, by name, or None."""
    import slosh

    parts = cpp.split("::")[1:]
    if not parts:
        return None
    candidates = []
    if len(parts) == 1:
        candidates.append(("slosh", parts[0]))
    elif parts[0] in ("tanks", "presets", "campaign", "excitation", "spatial"):
        candidates.append((f"slosh.{parts[0]}", parts[-1]))
    for mod, name in candidates:
        obj = slosh if mod == "slosh" else getattr(slosh, mod.split(".")[1], None)
        if obj is not None and hasattr(obj, name):
            return f"{mod}.{name}"
    return None


def resolve(form):
    """The object of a Python form such as `slosh.tanks.cylinder_model` or
    `slosh.Trajectory.column` (call parentheses and arguments dropped), or raise AttributeError."""
    import slosh

    path = re.sub(r"\(.*\)$", "", form).split(".")
    if path[0] != "slosh":
        raise AttributeError(f"{form}: not a name of the module slosh")
    obj = slosh
    for p in path[1:]:
        obj = getattr(obj, p)
    return obj


# Where a name has no Python form of its own name: the form, or why there is none. Used by
# --table for rows the table does not have yet; the table in docs/python.md is what counts.
OVERRIDES = {
    "slosh::Vehicle": (["slosh.MassSpringVehicle", "slosh.PendulumVehicle"],
                       "the two element kinds, any number of modes"),
    "slosh::VehicleOf": (["slosh.MassSpringVehicle", "slosh.PendulumVehicle"],
                         "the vehicle template, bound for both element kinds"),
    "slosh::presets::kDeg": (["slosh.DEG"], ""),
    "slosh::GimbalServo": (["slosh.GimbalServo"],
                           "deprecated alias of RateLimitedGimbal (DeprecationWarning)"),
    "slosh::RateLimitedGimbal": (["slosh.RateLimitedGimbal"],
                                 "over either vehicle kind; flies a built-in policy or a callable"),
    "slosh::PadeDelay": (["slosh.PadeDelay"],
                         "over either vehicle kind; simulate and the three state spaces"),
    "slosh::PidAttitude": (["slosh.PidAttitude"],
                           "over a vehicle, its FrozenFuel or a RateLimitedGimbal; fly it on "
                           "plant()"),
    "slosh::WithAttitudeIntegral": (["slosh.WithAttitudeIntegral"],
                                    "flies its PidAttitude (other policies on it: C++ only)"),
    "slosh::ActuatorErrors": (["slosh.ActuatorErrors"],
                              "around a built-in policy (C++ run) or a Python callable"),
    "slosh::CommandedAccelerationPlant": (["slosh.CommandedAccelerationPlant"],
                                          "simulate() on it is simulate_commanded_acceleration() "
                                          "(the thesis cases)"),
    "slosh::tanks::DepletingVehicle": (["slosh.tanks.DepletingVehicle"],
                                       "element='mass_spring' or 'pendulum', every mode of the "
                                       "table"),
    "slosh::tanks::OnDepletingVehicle": (["slosh.tanks.OnDepletingVehicle"],
                                         "around a built-in policy or a Python callable"),
    "slosh::presets::Preset": (["slosh.MassSpringPreset", "slosh.PendulumPreset"], ""),
    "slosh::kMaxGimbalAngle": (["slosh.MAX_GIMBAL_ANGLE"], "[rad]"),
    "slosh::version_major": (["slosh.version_major"], ""),
    "slosh::version_minor": (["slosh.version_minor"], ""),
    "slosh::version_patch": (["slosh.version_patch"], ""),
    "slosh::version_string": (["slosh.version_string", "slosh.__version__"], ""),
    "slosh::state_names": (["slosh.MassSpringVehicle.state_names"], "a vehicle property"),
    "slosh::to_string": (["slosh.ControllabilityReport.__str__"], "str(report)"),
    "slosh::ControllabilityOptions": ([], "the keywords state_scale, input_scale of "
                                          "controllability()"),
    "slosh::CallablePolicy": ([], "any Python callable policy(t, x) is one (simulate())"),
    "slosh::CsvColumns": ([], "C++ streaming writer's options; Python: write_csv()"),
    "slosh::CsvWriter": ([], "C++ streaming writer (an observer of simulate()); Python: "
                             "write_csv(path, trajectory)"),
    "slosh::CommandedAccelerationPolicy": ([], "inside simulate_commanded_acceleration()"),
    "slosh::IdealTransformedPlant": ([], "inside simulate_commanded_acceleration()"),
    "slosh::CommandedAcceleration": ([], "inside simulate_commanded_acceleration()"),
    "slosh::IdealMode": ([], "inside simulate_commanded_acceleration()"),
    "slosh::simulate_ideal": (["slosh.simulate_commanded_acceleration"], ""),
    "slosh::Inversion": ([], "C++ building block of ExactInversion"),
    "slosh::invert_transformed": ([], "C++ building block of ExactInversion"),
    "slosh::moment_for_pitch": ([], "C++ building block of ExactInversion"),
    "slosh::Realization": ([], "C++ building block of ExactInversion"),
    "slosh::realize": ([], "C++ building block of ExactInversion"),
    "slosh::transformed_extra_names": (["slosh.ExactInversion.extra_names"], ""),
    "slosh::wrapped_vehicle_t": ([], "C++ type trait"),
    "slosh::validate": (["slosh.ActuatorLimits.validate"], ""),
    "slosh::campaign::validate": (["slosh.campaign.ScenarioOptions"], "its constructor validates"),
    "slosh::campaign::serialize": ([], "MPI transport of run records (slosh_campaign under "
                                       "mpirun)"),
    "slosh::campaign::deserialize": ([], "MPI transport of run records (slosh_campaign under "
                                         "mpirun)"),
    "slosh::campaign::interrupt_flag": ([], "Ctrl-C stops run_campaign() (KeyboardInterrupt "
                                            "with the finished runs)"),
    "slosh::campaign::stop_on_interrupt": ([], "Ctrl-C stops run_campaign() (KeyboardInterrupt "
                                               "with the finished runs)"),
    "slosh::campaign::two_mass_lyapunov_scenario": (["slosh.campaign.scenario"],
                                                    "scenario('two_mass_lyapunov')"),
    "slosh::campaign::pendulum_lqr_scenario": (["slosh.campaign.scenario"],
                                               "scenario('pendulum_lqr')"),
    "slosh::campaign::CampaignOptions": (["slosh.campaign.run_campaign"],
                                         "its keywords runs, seed, indices, threads, envelopes, "
                                         "progress"),
    "slosh::campaign::Progress": (["slosh.campaign.run_campaign"],
                                  "progress(done, total, elapsed_s, final)"),
    "slosh::campaign::mpi::run_campaign": ([], "MPI: run slosh_campaign under mpirun (Python "
                                               "runs campaigns on threads)"),
    "slosh::campaign::RunOutcome": (["slosh.campaign.Scenario"], "a Python run returns the "
                                                                 "Trajectory"),
    "slosh::campaign::kEnvelopeCount": (["slosh.campaign.ENVELOPE_COUNT"], ""),
    "slosh::campaign::kWorstRuns": (["slosh.campaign.WORST_RUNS"], ""),
    "slosh::campaign::kRunStatusCount": (["slosh.campaign.RUN_STATUS_COUNT"], ""),
    "slosh::campaign::kMaxResolvedEnergyResidual": (["slosh.campaign.MAX_RESOLVED_ENERGY_RESIDUAL"],
                                                    ""),
    "slosh::campaign::kDampingScale": (["slosh.campaign.DAMPING_SCALE"], ""),
    "slosh::campaign::flagged_time": ([], "C++ building block of compute_metrics() (a template "
                                          "over a flag callable)"),
    "slosh::campaign::settling_time": ([], "C++ building block of compute_metrics() (a template "
                                           "over a value callable)"),
    "slosh::campaign::validate_campaign": (["slosh.campaign.run_campaign"],
                                           "run_campaign() validates its arguments first"),
    "slosh::campaign::campaign_indices": (["slosh.campaign.run_campaign"],
                                          "its keywords runs and indices"),
    "slosh::campaign::FailedRun": (["slosh.campaign.CampaignSummary.failures"],
                                   "(index, status, reason) tuples"),
    "slosh::campaign::mpi::launched_by_mpi": ([], "MPI: run slosh_campaign under mpirun (Python "
                                                  "runs campaigns on threads)"),
    "slosh::campaign::mpi::Session": ([], "MPI: run slosh_campaign under mpirun (Python runs "
                                          "campaigns on threads)"),
    "slosh::campaign::scale_tank_damping": (["slosh.campaign.scenario"],
                                            "the scenarios' tank.damping_scale parameter"),
    "slosh::campaign::mass_spring_lyapunov_scenario": (["slosh.campaign.scenario"],
                                                       "scenario('two_mass_lyapunov') is its "
                                                       "N = 2 instance; other N are C++ only"),
    # slosh::spatial
    "slosh::spatial::validate": (["slosh.spatial.ActuatorLimits.validate",
                                  "slosh.spatial.Element.validate",
                                  "slosh.spatial.SphericalPendulumParameters.validate",
                                  "slosh.spatial.SpringMass2DParameters.validate"],
                                 "a method of each validated type"),
    "slosh::spatial::kChannels": (["slosh.spatial.CHANNELS"], ""),
    "slosh::spatial::kMaxPhi": (["slosh.spatial.MAX_PHI"], "[rad]"),
    "slosh::spatial::kMaxElements": (["slosh.spatial.MAX_ELEMENTS"], ""),
    "slosh::spatial::WrappedPlant": (["slosh.spatial.RateLimitedGimbal",
                                      "slosh.spatial.WithAttitudeIntegral"],
                                     "the C++ base of the two wrapped plants (their .vehicle)"),
    "slosh::spatial::Policy": ([], "any Python callable policy(t, x) -> slosh.spatial.Inputs is "
                                   "one (spatial.simulate())"),
    "slosh::spatial::simulate_policy": (["slosh.spatial.simulate"], ""),
    "slosh::spatial::SphericalPendulumKinematics": ([], "C++ element kinematics inside the "
                                                        "vehicle's equations (Vehicle.derivative, "
                                                        "mass_matrix)"),
    "slosh::spatial::kinematics": ([], "C++ element kinematics inside the vehicle's equations"),
    "slosh::spatial::generalized_force": ([], "C++ element forces inside the vehicle's "
                                              "equations"),
    "slosh::spatial::position": ([], "C++ element kinematics inside the vehicle's equations"),
    "slosh::spatial::position_jacobian": ([], "C++ element kinematics inside the vehicle's "
                                              "equations"),
    "slosh::tanks::kStandardGravity": (["slosh.tanks.STANDARD_GRAVITY"], "[m/s^2]"),
    # slosh::excitation
    "slosh::excitation::PrescribedMotionTank": (["slosh.excitation.MassSpringTank",
                                                 "slosh.excitation.PendulumTank"],
                                                "the tank template, bound for both element "
                                                "kinds"),
    "slosh::excitation::Tank": (["slosh.excitation.MassSpringTank",
                                 "slosh.excitation.PendulumTank"],
                                "deprecated alias of PrescribedMotionTank: nothing new bound"),
    "slosh::excitation::TankTraits": ([], "C++ trait of the element kinds (parameter type, fuel "
                                          "mapping): Python binds MassSpringTank and "
                                          "PendulumTank"),
    "slosh::excitation::TankTimeResponse": (["slosh.Trajectory"],
                                            "deprecated alias of Trajectory (what simulate_tank "
                                            "returns): nothing new bound"),
    # slosh::tanks (the leftovers bound with slosh.excitation)
    "slosh::tanks::kFeMaxMemoryGiB": (["slosh.tanks.FE_MAX_MEMORY_GIB"], "[GiB]"),
    "slosh::tanks::kCylinderSeriesTerms": (["slosh.tanks.CYLINDER_SERIES_TERMS"], ""),
    "slosh::tanks::kMaxBesselZeros": (["slosh.tanks.MAX_BESSEL_ZEROS"], ""),
    "slosh::tanks::kMinTankDimension": (["slosh.tanks.MIN_TANK_DIMENSION"], "[m]"),
    "slosh::tanks::kMaxTankDimension": (["slosh.tanks.MAX_TANK_DIMENSION"], "[m]"),
}

_BY_HEADER = [
    (("slosh/cvode/", "slosh/ode/"),
     "integrator machinery: Python runs it inside simulate() (SimulationOptions, CvodeOptions)"),
    (("slosh/core/dual.hpp",), "dual numbers of the C++ templates: the bindings differentiate in "
                               "C++"),
    (("slosh/core/files.hpp", "slosh/core/signals.hpp"),
     "the C++ programs' file and signal plumbing (write_csv and write_state_space write "
     "atomically; Ctrl-C raises KeyboardInterrupt)"),
    (("slosh/core/state.hpp", "slosh/core/state_layout.hpp", "slosh/core/space.hpp",
      "slosh/core/plant.hpp", "slosh/core/linearize.hpp"),
     "C++ state layout and type machinery: Python uses vehicle.state_names and numpy"),
    (("slosh/core/errors.hpp",), "C++ validation helper: its errors reach Python as "
                                 "ValidationError"),
    (("slosh/models/elements.hpp", "slosh/models/fuel.hpp", "slosh/models/vehicle.hpp"),
     "C++ element and vehicle templates: Python binds both element kinds with any number of "
     "modes; a custom element is a C++ type"),
    (("slosh/sample_models.hpp",), "sample models of the C++ tests and benchmarks"),
    (("slosh/spatial/",), "not bound yet: the 3-D vehicle (#29)"),
    (("slosh/campaign/",), "not bound yet (#29): slosh.campaign binds the campaign itself"),
    (("slosh/excitation/",), "not bound yet: tank excitation (#29)"),
    (("slosh/models/plants/", "slosh/control/pid_attitude.hpp", "slosh/tanks/depletion.hpp",
      "slosh/tanks/propellant.hpp", "slosh/control/actuator_errors.hpp"),
     "not bound yet: plants, PID, depletion (#29)"),
]


def default_row(q, kind, header):
    """(Python forms, note) for a row the table does not have yet."""
    if q in OVERRIDES:
        return OVERRIDES[q]
    form = python_form(q)
    if form:
        return [form], ""
    if kind == "concept":
        return [], "C++ concept (a compile-time requirement; Python is duck-typed)"
    for prefixes, note in _BY_HEADER:
        if header.startswith(prefixes):
            return [], note
    return [], "not bound yet (#29)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--table", action="store_true")
    a = ap.parse_args()
    eps = entry_points()
    if a.list:
        for q, (kind, header) in eps.items():
            print(f"{kind:9s} {q:60s} {header}")
        print(f"{len(eps)} entry points", file=sys.stderr)
    if a.table:
        existing = table_rows()
        header = None
        for q, (kind, h) in eps.items():
            if h != header:
                print(f"\n| C++ (`{h}`) | Python | notes |\n|---|---|---|")
                header = h
            forms, note = existing.get(q, ([], "not bound yet"))
            if not forms and note.startswith("not bound yet"):
                forms, note = default_row(q, kind, h)  # bound since, perhaps
            py = ", ".join(f"`{f}`" for f in forms) or "—"
            print(f"| `{q}` | {py} | {note} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
