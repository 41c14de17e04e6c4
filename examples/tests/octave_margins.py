#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cross-checks tvc_margins against Octave's control package (docs/control.md).

Usage: octave_margins.py TVC_MARGINS OUT_DIR [OCTAVE]

Runs tvc_margins --no-plots into OUT_DIR. For every case with defined classical margins, it
loads the exported loop_<case>.m model into Octave, computes margin(ss(A, B, C, D)) (gain
margin, phase margin and their crossover frequencies, found by Octave on the whole axis) and
compares them with margins.csv:
- gain margin: relative 1e-6 (both infinite, or both finite);
- phase margin: 1e-6 deg (the one of smallest magnitude: Octave's choice here);
- the crossover frequencies: relative 1e-6.
Also compares the section 4.2.1 LQR gain (lqr_pendulum_design.m) with Octave's lqr(A, B, Q, R)
to 1e-9 relative, and checks the closed-loop eigenvalues, eig(A - B C), against the library's stability verdict
(Re lambda <= 1e-9 (1 + |lambda|), the library's rule). Where only Octave finds a phase
crossover, the library's answer (none) is accepted if Octave's own L there is not at -180 deg.
Exit 77 (ctest: skipped) when Octave or its control package is not installed.
"""

import csv
import math
import subprocess
import sys
from pathlib import Path

from octave_common import SKIP, close, find_octave, number


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    exe, out = sys.argv[1], Path(sys.argv[2])
    octave = find_octave("octave_margins", sys.argv[3] if len(sys.argv) > 3 else None)
    if octave is None:
        return SKIP
    subprocess.run([exe, "--out", str(out), "--no-plots"], check=True, stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(out / "margins.csv", newline="")))
    cases = [r for r in rows if r["gain_margin"] != "undefined"]
    if len(cases) < 6:
        print(f"octave_margins: only {len(cases)} cases with defined margins in margins.csv")
        return 1
    script = ["pkg load control"]
    for r in cases:
        script.append(f"run('{(out / ('loop_' + r['case'] + '.m')).as_posix()}');")
        script.append("[gm, pm, wpc, wgc] = margin(ss(A, B, C, D));")
        script.append("ev = eig(A - B * C);")
        # arg L(j wpc) [deg] by Octave itself, to judge a phase crossover only Octave reports
        script.append("if isfinite(wpc), lp = angle(C * ((1i * wpc * eye(rows(A)) - A) \\ B) "
                      "+ D) * 180 / pi; else, lp = NaN; end")
        script.append(f"printf('{r['case']} %.17g %.17g %.17g %.17g %.17g %.17g\\n', gm, wpc, pm, "
                      "wgc, max(real(ev) - 1e-9 * (1 + abs(ev))), lp);")
    script.append(f"run('{(out / 'lqr_pendulum_design.m').as_posix()}');")
    script.append("K_octave = lqr(A, B, Q, R);")
    script.append("printf('lqr %.17g %.17g\\n', max(abs(K_octave(:) - K(:))) / max(abs(K(:))), "
                  "max(real(eig(A - B * K))));")
    res = subprocess.run([octave, "--no-gui", "-q", "--eval", "\n".join(script)],
                         capture_output=True, text=True)
    if res.returncode != 0:
        print(f"octave_margins: Octave failed:\n{res.stdout}\n{res.stderr}")
        return 1
    octave_rows = {}
    lqr_diff = None
    for line in res.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0] == "lqr":
            lqr_diff, lqr_re = float(parts[1]), float(parts[2])
        if len(parts) == 7:
            octave_rows[parts[0]] = [float(p) for p in parts[1:]]

    failures = 0
    print("case: library GM (w_pc), PM (w_gc) | Octave margin() | agreement")
    for r in cases:
        name = r["case"]
        if name not in octave_rows:
            print(f"{name}: no Octave result")
            failures += 1
            continue
        gm, wpc, pm, wgc, max_re, phase_at_wpc = octave_rows[name]
        lib = (number(r["gain_margin"]), number(r["gain_margin_omega"]), number(r["phase_margin_deg"]),
               number(r["phase_margin_omega"]))
        # Octave's margin() flags a "phase crossover" where arg L only approaches -180 deg
        # (e.g. at 1.8e-8 rad/s on a rigid double integrator under PD, |L| = 1e16): its own
        # L there is not at -180 deg. The library reports none; that is the right answer.
        octave_spurious = (math.isinf(lib[0]) and math.isfinite(gm) and
                           abs(phase_at_wpc + 180.0) > 1e-8)
        if octave_spurious:
            print(f"  ({name}: Octave's phase crossover at {wpc:.3g} rad/s (GM {gm:.3g}) is not "
                  f"one: arg L there = {phase_at_wpc:.12f} deg, never -180)")
        ok = [close(lib[0], gm, 1e-6) or octave_spurious,
              math.isinf(gm) or octave_spurious or close(lib[1], wpc, 1e-6),
              abs(lib[2] - pm) <= 1e-6 if math.isfinite(pm) else lib[2] == pm,
              math.isinf(pm) or close(lib[3], wgc, 1e-6),
              (max_re < 0) == (r["closed_loop_stable"] == "1")]
        worst = max((abs(lib[0] / gm - 1) if math.isfinite(gm) and not octave_spurious else 0.0),
                    (abs(lib[3] / wgc - 1) if math.isfinite(pm) else 0.0),
                    (abs(lib[2] - pm) / 180.0 if math.isfinite(pm) else 0.0))
        print(f"{name}: {lib[0]:.10g} ({lib[1]:.6g}), {lib[2]:.10g} ({lib[3]:.6g}) | "
              f"{gm:.10g} ({wpc:.6g}), {pm:.10g} ({wgc:.6g}) | "
              f"{'ok' if all(ok) else 'MISMATCH ' + str(ok)}, worst relative {worst:.1e}")
        failures += not all(ok)
    if lqr_diff is None:
        print("lqr: no Octave result")
        failures += 1
    else:
        ok = lqr_diff <= 1e-9 and lqr_re < 0
        print(f"lqr (section 4.2.1 design): max |K_octave - K| / max |K| = {lqr_diff:.1e}, "
              f"max Re eig(A - B K) = {lqr_re:.4g}: {'ok' if ok else 'MISMATCH'}")
        failures += not ok
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
