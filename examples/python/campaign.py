#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A Monte Carlo campaign from Python, the core of examples/slosh_campaign.cpp: a JSON
specification (examples/campaigns/*.json) flown by the library's thread pool with the GIL
released, its statistics printed and slosh_campaign's result files written.

    PYTHONPATH=build/release/python python3 examples/python/campaign.py \\
        --spec examples/campaigns/two_mass.json --runs 50 --out results/python_campaign

--runs, --seed, --t-end and --threads override the specification, as slosh_campaign's options
do. --cpp PATH runs slosh_campaign (PATH: its executable) with the same specification and
options into <out>/cpp and exits with status 1 unless runs.csv is byte for byte the same and
every statistic of summary.json is equal (the wall time aside).
"""

import argparse
import json
import math
import pathlib
import subprocess
import sys

import slosh
from slosh import campaign as sc


def run(a):
    file = sc.read_campaign_file(str(a.spec))
    options = sc.ScenarioOptions(
        t_end=a.t_end or file.t_end or 660.0,
        slosh_bound=file.slosh_bound if file.slosh_bound is not None else math.nan,
    )
    scenario = sc.scenario(file.scenario, options)
    spec = sc.make_spec(file, scenario)
    runs = a.runs or file.runs or 100
    seed = a.seed if a.seed is not None else (file.seed or 0)
    result = sc.run_campaign(scenario, spec, runs=runs, seed=seed, threads=a.threads)
    summary = sc.summarize(result)
    sc.write_results(a.out, result, summary, scenario.description)
    print(f"{scenario.name} ({scenario.description}): {summary.finished} of {summary.requested} "
          f"runs, {result.wall_s:.2f} s ({summary.finished / max(result.wall_s, 1e-9):.1f} runs/s)")
    counts = {k: v for k, v in summary.status_counts.items() if v}
    print("  statuses:", ", ".join(f"{k} {v}" for k, v in counts.items()))
    for m in summary.metrics:
        if m.name in ("theta_end_deg", "peak_slosh", "peak_delta_deg", "settle_theta_s"):
            s = m.stats
            print(f"  {m.name:16s} mean {s.mean:.6g}  sd {s.sd:.6g}  p99 {s.percentiles[99.0]:.6g}"
                  f"  most influential: {m.most_influential or '-'}")
    return runs, seed


def compare(a, runs, seed):
    cpp_out = a.out / "cpp"
    cmd = [a.cpp, "--spec", str(a.spec), "--runs", str(runs), "--seed", str(seed),
           "--out", str(cpp_out), "--quiet", "--no-plots"]
    if a.t_end:
        cmd += ["--t-end", str(a.t_end)]
    if a.threads:
        cmd += ["--threads", str(a.threads)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return [f"{' '.join(cmd)}: status {r.returncode}\n{r.stdout}{r.stderr}"]
    failures = []
    mine = (a.out / "runs.csv").read_bytes()
    theirs = (cpp_out / "runs.csv").read_bytes()
    if mine != theirs:
        failures.append("runs.csv differs from slosh_campaign's")
    js, jc = (json.loads((d / "summary.json").read_text()) for d in (a.out, cpp_out))
    for key in ("scenario", "description", "seed", "runs_requested", "runs_finished",
                "runs_completed", "partial", "verdicts_checked", "status_counts", "dispersions",
                "failures", "metrics"):
        if js.get(key) != jc.get(key):
            failures.append(f"summary.json[{key}]: Python {js.get(key)!r}, C++ {jc.get(key)!r}")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", type=pathlib.Path, required=True)
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/python_campaign"))
    ap.add_argument("--runs", type=int, default=0)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--t-end", type=float, default=0.0)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--cpp", help="the slosh_campaign executable: compare the results")
    a = ap.parse_args()
    runs, seed = run(a)
    print(f"wrote {a.out}/runs.csv, summary.json, sensitivity.csv, envelopes.csv")
    if a.cpp:
        failures = compare(a, runs, seed)
        for f in failures:
            print("check failed:", f, file=sys.stderr)
        if failures:
            return 1
        print("check: runs.csv byte for byte and summary.json's statistics equal slosh_campaign's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
