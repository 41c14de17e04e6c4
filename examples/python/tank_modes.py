#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tank geometry to slosh parameters from Python (slosh.tanks, docs/tanks.md), the core of
examples/tank_modes.cpp: the lateral modes of an axisymmetric tank and their equivalent
mechanical model (frequencies, eigenvalues, slosh masses, their heights, pendulum lengths and
hinges, the fixed and impulsive parts, the damping from the tank's wall and ring baffles), for
a set of tanks and fills, and two fill sweeps.

    PYTHONPATH=build/release/python python3 examples/python/tank_modes.py --out results/python_tanks

The cases are tank_modes' test cases (examples/CMakeLists.txt, example.tank_modes.*) plus two:
every shape (cylinder in closed form and by finite elements, sphere, capsule, elliptical heads,
a profile file), both damping cases (J. W. Miles' cylinder, a sphere with a ring baffle), a low
fill with other mesh options, and the sweeps of a cylinder (closed form) and a sphere (finite
elements). Writes tank_<case>.json per case (tank_modes --json's document) and the sweeps'
tank_<name>.csv (tank_modes --sweep-fill's file), and prints one line per mode.

--cpp PATH runs tank_modes (PATH: its executable) with each case's options into <out>/cpp and
exits with status 1 unless every JSON document has the same keys, strings and flags as
tank_modes --json's and every number equal to 1e-12 relative (the same library code runs: on
2026-12-25 all bit-identical), and each sweep CSV is the same text as the C++ one (10 digits,
its format). --case NAME (repeatable) runs only those cases. Nothing of tank_modes' output is
skipped; its table and --csv formats print the same numbers as the JSON, rounded.
"""

import argparse
import json
import math
import pathlib
import subprocess
import sys

import slosh
from slosh import tanks

RTOL = 1e-12
PROFILE = "# cylinder R = 1 m, 2 m tall, as a profile: z r [m]\n0 0\n0, 1   # flat bottom\n\n2\t1\n"

# name: tank_modes' options (one fill, --json added) or, for a sweep, its options (--sweep-fill)
CASES = {
    "cylinder_closed": "--shape cylinder --radius 1 --fill-fraction 0.5",
    "cylinder_fe": "--shape cylinder --radius 1 --fill-height 1 --solver fe",
    "sphere_half": "--shape sphere --radius 1 --fill-fraction 0.5",
    "capsule": "--shape capsule --radius 1 --length 2 --fill-fraction 0.4 --accel 2 --modes 2",
    "elliptical": "--shape elliptical --radius 1 --length 1 --elliptical-head-height 0.5 "
                  "--fill-fraction 0.3 --modes 2",
    "profile_cylinder": "--shape profile --profile {profile} --fill-height 1",
    "damping_miles_cylinder": "--shape cylinder --radius 1.524 --length 10 --fill-height 4.572 "
                              "--accel 9.80665 --viscosity 1e-6",
    "damping_sphere_baffle": "--shape sphere --radius 0.6 --fill-fraction 0.55 --accel 2 "
                             "--viscosity 0.9e-6 --baffle 0.1,0.05 --modes 2",
    "low_fill_capsule": "--shape capsule --radius 0.8 --length 1.5 --fill-height 0.012 "
                        "--accel 0.5 --density 1440 --fe-order 3 --fe-elements 10 --modes 2",
    "sweep_cylinder": "--shape cylinder --radius 1 --length 4 --accel 2 --modes 3 --sweep-fill 9",
    "sweep_sphere": "--shape sphere --radius 1 --accel 2 --modes 3 --sweep-fill 9",
}


def parse_options(argv):
    """tank_modes' options (the subset the cases use) with its defaults."""
    p = argparse.ArgumentParser(prog="tank_modes", add_help=False)
    p.add_argument("--shape", required=True)
    for name in ("--radius", "--length", "--elliptical-head-height", "--fill-height",
                 "--fill-fraction", "--viscosity"):
        p.add_argument(name, type=float, default=math.nan)
    p.add_argument("--profile")
    p.add_argument("--accel", type=float, default=1.0)
    p.add_argument("--density", type=float, default=1000.0)
    p.add_argument("--modes", type=int, default=3)
    p.add_argument("--solver")
    p.add_argument("--fe-order", type=int, default=tanks.FeOptions().order)
    p.add_argument("--fe-elements", type=int, default=tanks.FeOptions().surface_elements)
    p.add_argument("--sweep-fill", type=int, default=0)
    p.add_argument("--baffle", action="append", default=[])
    p.add_argument("--baffle-depth-factor", type=float, default=1.0)
    o = p.parse_args(argv)
    if o.solver is None:
        o.solver = "closed" if o.shape == "cylinder" else "fe"
    return o


def read_profile(path):
    points = []
    for line in pathlib.Path(path).read_text().splitlines():
        fields = line.split("#")[0].replace(",", " ").split()
        if fields:
            points.append((float(fields[0]), float(fields[1])))
    return points


def make_tank(o):
    """tank_modes' make_tank(): the shape, its reference radius and the JSON "shape" member."""
    R = o.radius
    L = 2.0 * R if math.isnan(o.length) else o.length
    if o.shape == "cylinder":
        shape, js = tanks.TankShape.cylinder(R, L), {"type": "cylinder", "radius_m": R,
                                                     "length_m": L}
    elif o.shape == "sphere":
        shape, js = tanks.TankShape.sphere(R), {"type": "sphere", "radius_m": R}
    elif o.shape == "capsule":
        shape, js = tanks.TankShape.capsule(R, L), {"type": "capsule", "radius_m": R,
                                                    "cylinder_length_m": L}
    elif o.shape == "elliptical":
        shape = tanks.TankShape.elliptical_heads(R, L, o.elliptical_head_height)
        js = {"type": "elliptical", "radius_m": R, "cylinder_length_m": L,
              "head_height_m": o.elliptical_head_height}
    else:
        pts = read_profile(o.profile)
        shape = tanks.TankShape.profile(pts)
        js = {"type": "profile", "file": o.profile, "points": len(pts),
              "radius_m": shape.max_radius}
    js.update(height_m=shape.height, capacity_m3=shape.capacity, closed_top=shape.closed_top)
    return shape, (shape.max_radius if o.shape == "profile" else R), js


def solve(shape, o, h):
    shape.validate_fill_height(h)
    if o.solver == "closed":
        return tanks.cylinder_model(o.radius, h, o.accel, o.density, o.modes)
    return tanks.axisymmetric_model(shape, h, o.accel, o.density, o.modes,
                                    tanks.FeOptions(order=o.fe_order,
                                                    surface_elements=o.fe_elements))


def height_at_fraction(shape, o, f):
    h = shape.height_at_fill_fraction(f)
    return f * shape.height if o.shape == "cylinder" else h


def damping_of(shape, o, e):
    if math.isnan(o.viscosity):
        return []
    d = tanks.DampingOptions(o.viscosity)
    baffles = []
    for b in o.baffle:
        depth, width = (float(v) for v in b.split(","))
        baffles.append(tanks.RingBaffle(e.fill_height - depth, width))
    d.baffles = baffles
    d.baffle_depth_factor = o.baffle_depth_factor
    return tanks.mode_damping(shape, e, d)


def part(p, mF):
    return {"mass_kg": p.mass, "mass_fraction": p.mass / mF, "position_m": p.position,
            "inertia_kg_m2": p.inertia}


def model_json(o, shape_json, R, e, fraction, damping):
    """tank_modes' model_json(): the --json document, key for key."""
    mF = e.liquid_mass
    j = {"program": "tank_modes", "version": slosh.version_string, "shape": shape_json,
         "reference_radius_m": R, "method": e.method,
         "fe": None if o.solver == "closed" else {"order": o.fe_order,
                                                  "surface_elements": o.fe_elements},
         "acceleration_m_s2": e.acceleration, "density_kg_m3": e.density,
         "fill": {"height_m": e.fill_height, "fraction": fraction,
                  "height_over_radius": e.fill_height / R,
                  "free_surface_radius_m": e.free_surface_radius},
         "liquid": {"mass_kg": mF, "volume_m3": mF / e.density, "centroid_m": e.liquid_centroid,
                    "frozen_inertia_kg_m2": e.frozen_inertia,
                    "rotation_inertia_kg_m2": e.rotation_inertia}}
    if damping:
        j["damping"] = {"kinematic_viscosity_m2_s": o.viscosity, "modes": [
            {"n": n + 1, "wall_zeta": m.wall, "wall_method": m.wall_method,
             "wall_estimate": m.wall_estimate, "wall_in_range": m.wall_in_range,
             "baffle_zeta_per_sqrt_m": m.amplitude, "baffle_zeta_at_bound": m.baffle_at_bound,
             "baffle_near_surface": m.baffle_near_surface, "baffle_estimate": m.baffle_estimate}
            for n, m in enumerate(damping)]}
    j["modes"] = [{"n": n + 1, "lambda": m.lambda_ * R, "lambda_per_m": m.lambda_,
                   "omega_rad_s": m.omega, "frequency_hz": m.omega / (2.0 * math.pi),
                   "period_s": 2.0 * math.pi / m.omega, "mass_kg": m.mass,
                   "mass_fraction": m.mass / mF, "position_m": m.position,
                   "pendulum_length_m": m.pendulum_length, "hinge_position_m": m.hinge_position}
                  for n, m in enumerate(e.modes)]
    j["fixed"] = part(e.fixed, mF)
    j["impulsive"] = part(e.impulsive, mF)
    j["all_modes_mass_fraction"] = e.all_modes_mass / mF
    j["low_fill"] = e.low_fill
    j["amplitude_bound_m"] = e.amplitude_bound
    return j


def cnum(v):
    """tank_modes' CSV numbers: 10 significant digits (%.10g), empty for NaN."""
    return "" if math.isnan(v) else "%.10g" % v


def sweep_csv(o, shape, R):
    """tank_modes' sweep_csv(): K fill fractions from 0.05 to 0.95."""
    fractions = [0.05 + (0.95 - 0.05) * k / (o.sweep_fill - 1) for k in range(o.sweep_fill)]
    models = [solve(shape, o, height_at_fraction(shape, o, f)) for f in fractions]
    cols = ["fill_fraction", "fill_height_m", "height_over_radius", "free_surface_radius_m",
            "liquid_mass_kg"]
    for q in ("omega_%d_rad_s", "lambda_%d", "mass_fraction_%d"):
        cols += [q % n for n in range(1, o.modes + 1)]
    lines = [",".join(cols + ["slosh_mass_fraction", "fixed_mass_fraction", "low_fill"])]
    for f, e in zip(fractions, models):
        mF = e.liquid_mass
        row = [cnum(f), cnum(e.fill_height), cnum(e.fill_height / R),
               cnum(e.free_surface_radius), cnum(mF)]
        row += [cnum(m.omega) for m in e.modes] + [cnum(m.lambda_ * R) for m in e.modes]
        slosh_mass = 0.0
        for m in e.modes:
            row.append(cnum(m.mass / mF))
            slosh_mass += m.mass
        row += [cnum(slosh_mass / mF), cnum(e.fixed.mass / mF), "1" if e.low_fill else "0"]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n", models


def run_case(name, argv, out):
    """Writes the case's file; returns (file name, content as text, for the comparison)."""
    o = parse_options(argv)
    shape, R, shape_json = make_tank(o)
    if o.sweep_fill:
        text, models = sweep_csv(o, shape, R)
        stem = f"tank_{o.shape}.csv"
        print(f"{name}: {o.shape}, {o.sweep_fill} fills from 0.05 to 0.95, {models[0].method}: "
              f"omega_1 from {models[0].modes[0].omega:.6g} to {models[-1].modes[0].omega:.6g} "
              "rad/s")
    else:
        h = o.fill_height if math.isnan(o.fill_fraction) else \
            height_at_fraction(shape, o, o.fill_fraction)
        e = solve(shape, o, h)
        fraction = (e.liquid_mass / o.density / shape.capacity if math.isnan(o.fill_fraction)
                    else o.fill_fraction)
        doc = model_json(o, shape_json, R, e, fraction, damping_of(shape, o, e))
        text, stem = json.dumps(doc, indent=2) + "\n", f"tank_{name}.json"
        print(f"{name}: {o.shape}, h = {e.fill_height:.6g} m (fill {fraction:.4g}), {e.method}, "
              f"m_F = {e.liquid_mass:.6g} kg" + (", low fill" if e.low_fill else ""))
        for m in doc["modes"]:
            print(f"  mode {m['n']}: lambda {m['lambda']:.7g}, omega {m['omega_rad_s']:.6g} "
                  f"rad/s, m_n/m_F {m['mass_fraction']:.6g}, z_n {m['position_m']:.6g} m, "
                  f"l_n {m['pendulum_length_m']:.6g} m"
                  + (f", wall zeta {doc['damping']['modes'][m['n'] - 1]['wall_zeta']:.4g}"
                     if "damping" in doc else ""))
    (out / stem).write_text(text)
    return stem, text, o


def compare_json(where, mine, theirs, failures, worst):
    """Every key, string and flag the same; every number equal to RTOL relative."""
    if isinstance(theirs, dict):
        if not isinstance(mine, dict) or list(mine) != list(theirs):
            failures.append(f"{where}: keys {list(mine) if isinstance(mine, dict) else mine} "
                            f"here, {list(theirs)} in C++")
            return
        for k in theirs:
            compare_json(f"{where}.{k}", mine[k], theirs[k], failures, worst)
    elif isinstance(theirs, list):
        if not isinstance(mine, list) or len(mine) != len(theirs):
            failures.append(f"{where}: {mine!r} here, {theirs!r} in C++")
            return
        for i, (a, b) in enumerate(zip(mine, theirs)):
            compare_json(f"{where}[{i}]", a, b, failures, worst)
    elif isinstance(theirs, bool) or isinstance(mine, bool) or theirs is None \
            or isinstance(theirs, str):
        if mine != theirs or type(mine) is not type(theirs):
            failures.append(f"{where}: {mine!r} here, {theirs!r} in C++")
    else:
        a, b = float(mine), float(theirs)
        d = 0.0 if a == b else abs(a - b) / max(abs(a), abs(b))
        worst[0] = max(worst[0], d)
        worst[1] += 1
        if not d <= RTOL:
            failures.append(f"{where}: Python {a!r}, C++ {b!r} (relative difference {d:.3g})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/python_tanks"))
    ap.add_argument("--cpp", help="the tank_modes executable: compare every case with its own")
    ap.add_argument("--case", action="append", choices=sorted(CASES),
                    help="run only this case (repeatable; default: all)")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    profile = a.out / "cylinder_profile.txt"
    profile.write_text(PROFILE)
    failures, worst, texts = [], [0.0, 0], 0
    for name in a.case or CASES:
        argv = CASES[name].format(profile=profile).split()
        stem, text, o = run_case(name, argv, a.out)
        if not a.cpp:
            continue
        cpp_dir = a.out / "cpp" / name
        cpp_dir.mkdir(parents=True, exist_ok=True)
        cmd = [a.cpp, *argv] + (["--out", str(cpp_dir), "--no-plots"] if o.sweep_fill
                                else ["--json"])
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"{' '.join(cmd)}: status {r.returncode}\n{r.stdout}{r.stderr}")
            continue
        if o.sweep_fill:
            theirs = (cpp_dir / stem).read_text()
            texts += 1
            if theirs != text:
                bad = [(i + 1, x, y) for i, (x, y) in
                       enumerate(zip(text.splitlines(), theirs.splitlines())) if x != y]
                failures.append(f"{name}: {stem} differs from tank_modes' "
                                f"({len(bad)} lines; first, line {bad[0][0] if bad else '?'}: "
                                f"{bad[0][1:] if bad else 'line count'})")
        else:
            (cpp_dir / stem).write_text(r.stdout)
            compare_json(name, json.loads(text), json.loads(r.stdout), failures, worst)
    if not a.cpp:
        return 0
    for f in failures:
        print("check failed:", f, file=sys.stderr)
    if failures:
        return 1
    print(f"check: {worst[1]} numbers of {len(a.case or CASES) - texts} JSON documents equal "
          f"tank_modes' to {RTOL:g} relative (largest difference {worst[0]:.3g}"
          f"{': bit-identical' if worst[0] == 0 else ''}), keys, strings and flags the same; "
          f"{texts} sweep CSV files the same text")
    return 0


if __name__ == "__main__":
    sys.exit(main())
