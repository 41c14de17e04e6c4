#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cross-checks spatial_avum's margins and LQR against Octave's control package.

Usage: octave_spatial_margins.py SPATIAL_AVUM OUT_DIR [OCTAVE]

Runs spatial_avum --no-plots --export-models --quiet into OUT_DIR. For every single-channel
loop of margins_spatial_avum.csv (laws pd and lqr, at rest and with the roll rate; the loop
broken at one channel with the others closed, exported as loop_<law>_<point>_<channel>.m) it
loads the model into Octave and checks:
- where the library reports classical margins: margin(ss(A, B, C, D)) gives the same gain
  margin (relative 1e-6, or both infinite), phase margin (1e-6 deg) and gain-crossover
  frequency (relative 1e-6), and eig(A - B C) is stable; a crossover only Octave reports is
  accepted as spurious when Octave's own L there is not at |L| = 1 or arg L = -180 deg
  (margin() flags one at the frequency of an undamped, unobservable pole);
- where it reports them undefined (an unstable open loop): eig(A) has an eigenvalue with
  Re > 1e-9 (1 + |lambda|) and eig(A - B C) is stable (the disk margin is defined).
Then the LQR design (lqr_spatial_design.m): Octave's lqr(A, B, Q, R) equals the library's K to
1e-8 relative and A - B K is stable.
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
    octave = find_octave("octave_spatial_margins", sys.argv[3] if len(sys.argv) > 3 else None)
    if octave is None:
        return SKIP
    subprocess.run([exe, "--out", str(out), "--no-plots", "--export-models", "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    rows = [r for r in csv.DictReader(open(out / "margins_spatial_avum.csv", newline=""))
            if not r["loop"].startswith("all")]
    if len(rows) < 12:
        print(f"octave_spatial_margins: only {len(rows)} single-channel loops in the CSV")
        return 1
    script = ["pkg load control"]
    keys = []
    for r in rows:
        tag = "rest" if r["operating_point"].startswith("w_x = 0 ") else "roll"
        key = f"{r['law']}_{tag}_{r['loop']}"
        keys.append(key)
        script.append(f"run('{(out / ('loop_' + key + '.m')).as_posix()}');")
        script.append("[gm, pm, wpc, wgc] = margin(ss(A, B, C, D));")
        script.append("ev = eig(A - B * C); eo = eig(A);")
        # Octave's own |L| at its gain crossover and arg L at its phase crossover, to judge a
        # crossover only Octave reports (margin() can flag one at an undamped pole's frequency)
        script.append("Lg = NaN; Lp = NaN; n = rows(A);")
        script.append("if isfinite(wgc), Lg = abs(C * ((1i * wgc * eye(n) - A) \\ B)); end")
        script.append("if isfinite(wpc), Lp = angle(C * ((1i * wpc * eye(n) - A) \\ B)) * 180 / pi; end")
        script.append(f"printf('{key} %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\\n', gm, wpc, pm, "
                      "wgc, max(real(ev) - 1e-9 * (1 + abs(ev))), max(real(eo) - 1e-9 * (1 + abs(eo))), "
                      "Lg, Lp);")
    script.append(f"run('{(out / 'lqr_spatial_design.m').as_posix()}');")
    script.append("K_octave = lqr(A, B, Q, R);")
    script.append("printf('lqr %.17g %.17g\\n', max(abs(K_octave(:) - K(:))) / max(abs(K(:))), "
                  "max(real(eig(A - B * K))));")
    res = subprocess.run([octave, "--no-gui", "-q", "--eval", "\n".join(script)],
                         capture_output=True, text=True)
    if res.returncode != 0:
        print(f"octave_spatial_margins: Octave failed:\n{res.stdout}\n{res.stderr}")
        return 1
    got, lqr = {}, None
    for line in res.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0] == "lqr":
            lqr = (float(parts[1]), float(parts[2]))
        if len(parts) == 9:
            got[parts[0]] = [float(p) for p in parts[1:]]

    failures = 0
    print("loop: library GM, PM (w_gc) | Octave margin() | agreement")
    for r, key in zip(rows, keys):
        if key not in got:
            print(f"{key}: no Octave result")
            failures += 1
            continue
        gm, wpc, pm, wgc, closed_re, open_re, l_at_wgc, arg_at_wpc = got[key]
        lib_gm, lib_pm, lib_wgc = number(r["gain_margin"]), number(r["phase_margin_deg"]), \
            number(r["phase_margin_omega_rad_s"])
        defined = not math.isnan(lib_pm)
        if defined:
            # A crossover only Octave reports is accepted as spurious when Octave's own L is
            # not at |L| = 1 (gain) or arg L = -180 deg (phase) there.
            spurious_pc = math.isinf(lib_gm) and math.isfinite(gm) and \
                abs(abs(arg_at_wpc) - 180.0) > 1e-6
            spurious_gc = math.isfinite(wgc) and abs(l_at_wgc - 1.0) > 1e-6
            if spurious_pc:
                print(f"  ({key}: Octave's phase crossover at {wpc:.6g} rad/s (GM {gm:.3g}) is not "
                      f"one: arg L there = {arg_at_wpc:.9f} deg)")
            if spurious_gc:
                print(f"  ({key}: Octave's gain crossover at {wgc:.6g} rad/s (PM {pm:.6g}) is not "
                      f"one: |L| there = {l_at_wgc:.9f})")
            ok = [spurious_pc or close(lib_gm, gm, 1e-6),
                  spurious_gc or (abs(lib_pm - pm) <= 1e-6 if math.isfinite(pm) else lib_pm == pm),
                  spurious_gc or math.isinf(pm) or close(lib_wgc, wgc, 1e-6),
                  closed_re < 0]
            print(f"{key}: {lib_gm:.10g}, {lib_pm:.10g} ({lib_wgc:.6g}) | {gm:.10g}, {pm:.10g} "
                  f"({wgc:.6g}) | {'ok' if all(ok) else 'MISMATCH ' + str(ok)}")
        else:
            ok = [open_re > 0, closed_re < 0]
            print(f"{key}: undefined (open loop unstable) | Octave: max Re eig(A) = "
                  f"{open_re + 0:.3g} beyond rounding, closed loop max Re = {closed_re:.3g} | "
                  f"{'ok' if all(ok) else 'MISMATCH ' + str(ok)}")
        failures += not all(ok)
    if lqr is None:
        print("lqr: no Octave result")
        failures += 1
    else:
        ok = lqr[0] <= 1e-8 and lqr[1] < 0
        print(f"lqr (spatial design at rest): max |K_octave - K| / max |K| = {lqr[0]:.1e}, "
              f"max Re eig(A - B K) = {lqr[1]:.4g}: {'ok' if ok else 'MISMATCH'}")
        failures += not ok
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
