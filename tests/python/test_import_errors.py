# SPDX-License-Identifier: MIT
"""`import slosh` names what is missing: numpy, or a module built for another Python (issue
#29). Each case runs a fresh interpreter (this one) on a copy of the package."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import slosh


def run_import(path_entries, cwd):
    """`import slosh` in a fresh interpreter that sees only path_entries (cwd: a folder without
    a slosh package, since `python -c` puts the working directory first on sys.path)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(str(p) for p in path_entries))
    return subprocess.run([sys.executable, "-c", "import slosh"], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=60)


def test_without_numpy_the_error_names_numpy_and_the_interpreter(tmp_path):
    hide = tmp_path / "hide"
    (hide / "numpy").mkdir(parents=True)
    (hide / "numpy" / "__init__.py").write_text("raise ImportError('numpy hidden by the test')\n")
    package_parent = Path(slosh.__file__).resolve().parent.parent
    r = run_import([hide, package_parent], tmp_path)
    assert r.returncode != 0
    assert "slosh needs numpy, which this interpreter (" + sys.executable in r.stderr
    assert "numpy hidden by the test" in r.stderr
    assert "initialization failed" not in r.stderr
    # and the same package imports when numpy is there
    assert run_import([package_parent], tmp_path).returncode == 0


def test_a_module_built_for_another_python_is_named(tmp_path):
    src = Path(slosh.__file__).resolve().parent
    dst = tmp_path / "slosh"
    dst.mkdir()
    shutil.copy(src / "__init__.py", dst / "__init__.py")
    built = [f for f in src.iterdir() if f.name.startswith("_slosh.") and f.suffix == ".so"]
    assert built, "no compiled module next to slosh/__init__.py"
    shutil.copy(built[0], dst / "_slosh.cpython-39-x86_64-linux-gnu.so")  # another Python's tag
    r = run_import([tmp_path], tmp_path / "slosh")
    assert r.returncode != 0
    assert "was built for another Python" in r.stderr
    assert "_slosh.cpython-39-x86_64-linux-gnu.so" in r.stderr
    assert sys.executable in r.stderr
