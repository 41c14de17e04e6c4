# SPDX-License-Identifier: MIT
"""The package installs the way Python packages install (issue #29), as ctest python.pip_install
and python.pip_wheel run it:

  install  `pip install --no-build-isolation --no-index .` from the source tree into a fresh
           virtual environment (with the system's site packages, for NumPy): the backend
           (python/build_backend/slosh_build.py) builds the module with CMake (here in the
           already configured build tree, `--config-settings=build-dir=...`, so that CI does not
           compile it twice) and pip installs it. `import slosh` in that environment, with no
           PYTHONPATH, must load the installed copy, report the C++ library's version (also as
           the distribution's metadata) and fly a short run.
  wheel    `pip wheel` the same way, then install the wheel into a second fresh environment and
           check the same there (and that the wheel ships the stubs and py.typed).

Usage: pip_install_check.py {install|wheel} --source DIR --build-dir DIR --work DIR --version V
"""

import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

CHECK = r"""
import importlib.metadata, json, pathlib, sys
import numpy as np
import slosh
p = slosh.presets.pendulum_table_4_1()
v = slosh.make_vehicle(p.parameters)
tr = slosh.simulate(v, slosh.PdAttitude.tuned(v, p.x0, omega=0.5, zeta=0.7), p.x0, 5.0, dt=1.0)
stubs = pathlib.Path(slosh.__file__).with_name("__init__.pyi")
print(json.dumps({"file": slosh.__file__, "version": slosh.__version__,
                  "distribution": importlib.metadata.version("slosh"),
                  "samples": len(tr), "stubs": stubs.exists(),
                  "typed": stubs.with_name("py.typed").exists()}))
"""


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    r = subprocess.run([str(c) for c in cmd], **kw)
    if r.returncode != 0:
        sys.exit(f"pip_install_check: failed ({r.returncode}): {' '.join(str(c) for c in cmd)}")
    return r


def clean_env():
    env = dict(os.environ)
    for k in ("PYTHONPATH", "PYTHONHOME", "PIP_REQUIRE_VIRTUALENV", "VIRTUAL_ENV"):
        env.pop(k, None)
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # nothing written into the source tree
    env["PIP_NO_INPUT"] = "1"
    return env


def make_venv(path):
    shutil.rmtree(path, ignore_errors=True)
    # --system-site-packages: NumPy (and pytest, matplotlib) from the system, no network
    run([sys.executable, "-m", "venv", "--system-site-packages", path], env=clean_env())
    return path / "bin" / "python"


def check_import(python, venv, version):
    import json

    r = run([python, "-c", CHECK], env=clean_env(), cwd=venv, capture_output=True, text=True)
    got = json.loads(r.stdout.strip().splitlines()[-1])
    print(got)
    failures = []
    if not pathlib.Path(got["file"]).resolve().is_relative_to(venv.resolve()):
        failures.append(f"slosh was imported from {got['file']}, not from the environment {venv}")
    if got["version"] != version:
        failures.append(f"slosh.__version__ = {got['version']}, the C++ library is {version}")
    if got["distribution"] != version:
        failures.append(f"the installed distribution is {got['distribution']}, not {version}")
    if got["samples"] != 6:
        failures.append(f"the check run has {got['samples']} samples, not 6")
    if not (got["stubs"] and got["typed"]):
        failures.append("the installed package lacks its stubs (__init__.pyi) or py.typed")
    if failures:
        sys.exit("pip_install_check: " + "; ".join(failures))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["install", "wheel"])
    ap.add_argument("--source", required=True, type=pathlib.Path)
    ap.add_argument("--build-dir", required=True, type=pathlib.Path)
    ap.add_argument("--work", required=True, type=pathlib.Path)
    ap.add_argument("--version", required=True)
    a = ap.parse_args()
    a.source, a.build_dir, a.work = (p.resolve() for p in (a.source, a.build_dir, a.work))
    work = a.work / a.mode
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    pip_args = ["--no-build-isolation", "--no-index", f"--config-settings=build-dir={a.build_dir}"]
    if a.mode == "install":
        venv = work / "venv"
        python = make_venv(venv)
        run([python, "-m", "pip", "install", *pip_args, a.source], env=clean_env(), cwd=work)
        check_import(python, venv, a.version)
        return 0
    builder = make_venv(work / "builder")
    dist = work / "dist"
    run([builder, "-m", "pip", "wheel", *pip_args, "--no-deps", "-w", dist, a.source],
        env=clean_env(), cwd=work)
    wheels = sorted(dist.glob("slosh-*.whl"))
    if len(wheels) != 1:
        sys.exit(f"pip_install_check: pip wheel made {wheels}, not one slosh wheel")
    names = zipfile.ZipFile(wheels[0]).namelist()
    for needed in ("slosh/__init__.py", "slosh/__init__.pyi", "slosh/py.typed"):
        if needed not in names:
            sys.exit(f"pip_install_check: {wheels[0].name} lacks {needed}: {names}")
    venv = work / "venv"
    python = make_venv(venv)
    run([python, "-m", "pip", "install", "--no-index", wheels[0]], env=clean_env(), cwd=work)
    check_import(python, venv, a.version)
    return 0


if __name__ == "__main__":
    sys.exit(main())
