# SPDX-License-Identifier: MIT
"""No wrong verdict at any tolerance (issue #26).

Runs a reproduction program once at its default tolerances (the converged reference) and then at
each coarse --rtol/--atol given, and checks every run of every coarse invocation: it either says
UNRESOLVED (and then gives no verdict: no "regulated", no "EXCEEDED"/"within", no stop note), or
its verdict is the converged one: the same regulation phrase, the same slosh-bound verdict, the
same stop note, the same burn-out line kind, and its figures (final v_z and theta, peak slosh,
peak gimbal angle, saturated and infeasible time, stop and burn-out times) within 3 % of the
converged ones plus a floor (the program's own check allows 1 % against a 10x tighter run; the
final v_z is judged to 1e-4 of its initial value, as the library's verdict_tolerances_for()).

usage: verdict_at_any_tolerance.py EXE OUT_DIR RTOL:ATOL [RTOL:ATOL ...] [-- EXTRA ARGS]
"""
import re
import subprocess
import sys


def run(exe, out, extra, tol=None):
    args = [exe, "--no-plots", "--out", out] + extra
    if tol:
        args += ["--rtol", tol[0], "--atol", tol[1]]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(args)} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p.stdout


NUM = r"(-?[0-9.]+(?:e[-+]?[0-9]+)?)"


def blocks(text):
    """{run name: its verdict block} from "What each run achieves:" to the summary."""
    part = text.split("What each run achieves:", 1)[1].split("\nSummary (", 1)[0]
    out, name = {}, None
    for line in part.splitlines():
        m = re.match(r"^(\S+) \(.*\):$", line)
        if m:
            name = m.group(1)
            out[name] = ""
        elif name:
            out[name] += line + "\n"
    return out


def burnout_lines(text):
    """{run name: (kind, time)} of the depletion program's burn-out lines."""
    out = {}
    for m in re.finditer(r"^(\S+): burn-out (UNRESOLVED|at t = " + NUM + r" s|NOT reached \((.*), t = "
                         + NUM + r" s\))", text, re.M):
        if m.group(2) == "UNRESOLVED":
            out[m.group(1)] = ("UNRESOLVED", None)
        elif m.group(3):
            out[m.group(1)] = ("at", float(m.group(3)))
        else:
            out[m.group(1)] = ("NOT reached: " + m.group(4), float(m.group(5)))
    return out


def facts(block):
    f = {}
    m = re.search(r"-> ([^.;]*regulated[^.;]*)", block)
    f["regulation"] = m.group(1) if m else None
    f["slosh verdict"] = "EXCEEDED" if "EXCEEDED" in block else ("within" if ": within" in block else None)
    m = re.search(r"stopped at t = " + NUM + r" s: (.*)", block)
    f["stop note"] = m.group(2) if m else None
    nums = {
        "stop time": r"stopped at t = " + NUM,
        "v_z": r"s: v_z = " + NUM,
        "theta": r"theta = " + NUM + r" deg \(from",
        "peak slosh": r"max \|eta\| = " + NUM,
        "peak delta": r"max \|delta\| = " + NUM,
        "saturated": r"saturated " + NUM + " s",
        "infeasible": r"infeasible " + NUM + " s",
    }
    for k, rx in nums.items():
        m = re.search(rx, block)
        f[k] = float(m.group(1)) if m else None
    m = re.search(r"s: v_z = " + NUM + r" m/s \(from " + NUM, block)
    f["v_z start"] = float(m.group(2)) if m else None
    return f


FLOORS = {"saturated": 1.0, "infeasible": 1.0, "theta": 1e-3, "v_z": 1e-3, "stop time": 1e-3,
          "peak slosh": 1e-3, "peak delta": 1e-3}


def close(a, b, floor):
    return abs(a - b) <= 0.03 * max(abs(a), abs(b)) + floor


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    exe, out, tols = argv[0], argv[1], [t.split(":") for t in argv[2:]]
    ref_text = run(exe, out + "/converged", extra)
    ref, ref_burn = blocks(ref_text), burnout_lines(ref_text)
    if not ref:
        sys.exit("FAIL: no verdicts in the converged run's output")
    for name, b in ref.items():
        if "UNRESOLVED" in b:
            sys.exit(f"FAIL: the converged run {name} is UNRESOLVED:\n{b}")
    problems, unresolved, judged = [], 0, 0
    for tol in tols:
        text = run(exe, out + "/rtol" + tol[0], extra, tol)
        got, burn = blocks(text), burnout_lines(text)
        if set(got) != set(ref):
            problems.append(f"rtol {tol[0]}: runs {sorted(got)} != {sorted(ref)}")
            continue
        for name, b in got.items():
            where = f"rtol {tol[0]} atol {tol[1]}, {name}"
            if "UNRESOLVED" in b:
                unresolved += 1
                for word in ("regulated", "EXCEEDED", ": within", "stopped at"):
                    if word in b:
                        problems.append(f"{where}: UNRESOLVED but still says '{word}':\n{b}")
                continue
            judged += 1
            fr, fg = facts(ref[name]), facts(b)
            floors = dict(FLOORS)
            if fr["v_z start"]:  # as the library: v_z to 1e-4 of its start (verdict_tolerances_for)
                floors["v_z"] = max(floors["v_z"], 1e-4 * abs(fr["v_z start"]))
            for k in fr:
                if k == "v_z start":
                    continue
                a, g = fr[k], fg[k]
                if isinstance(a, float) and isinstance(g, float):
                    if not close(a, g, floors[k]):
                        problems.append(f"{where}: {k} {g} where the converged run has {a}")
                elif a != g:
                    problems.append(f"{where}: {k} '{g}' where the converged run has '{a}'")
        for name, (kind, t) in burn.items():
            where = f"rtol {tol[0]} atol {tol[1]}, burn-out line of {name}"
            if kind == "UNRESOLVED":
                continue
            rk, rt = ref_burn.get(name, (None, None))
            if kind != rk or not close(t, rt, 1e-3):
                problems.append(f"{where}: '{kind}' at {t} s where the converged run has '{rk}' at {rt} s")
    print(f"{len(tols)} coarse invocations: {judged} verdicts agree with the converged run, "
          f"{unresolved} UNRESOLVED")
    if problems:
        sys.exit("FAIL:\n" + "\n".join(problems))


if __name__ == "__main__":
    main()
