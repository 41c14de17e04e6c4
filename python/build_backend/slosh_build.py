# SPDX-License-Identifier: MIT
"""The PEP 517 build backend of the Python package slosh (pyproject.toml): ``pip install .`` and
``pip wheel .`` from the source tree build the extension with CMake and package it as a wheel.

It needs no Python package beyond the standard library (no setuptools, no network: use
``pip install --no-build-isolation .``), and what the CMake build needs: a C++20 compiler,
CMake >= 3.20, Eigen 3.4, SUNDIALS 6.4, pybind11 >= 2.10 and NumPy for the interpreter that runs
pip (Debian 12: ``bash scripts/install-deps.sh``). docs/python.md, "Install with pip".

The build directory is ``build/pip-<interpreter tag>`` in the source tree (kept between runs,
so a second install only relinks what changed), or the ``build-dir`` config setting
(``pip install --config-settings=build-dir=/path .``), or ``SLOSH_PIP_BUILD_DIR``. A build
directory that is already configured is used as it is (e.g. ``build/release``): it must have
been configured for the interpreter that runs pip, or the backend says so and stops. Only the
module's targets are built (tests, examples and benchmarks are off in a directory the backend
configures itself). ``SLOSH_PIP_JOBS`` sets the parallel build jobs (default: the CPU count).
"""

import base64
import hashlib
import importlib.machinery
import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile

SOURCE = pathlib.Path(__file__).resolve().parents[2]
NAME = "slosh"
SUMMARY = "Dynamics and control of space vehicles with liquid fuel slosh (C++20, SUNDIALS CVODE)"


def _version():
    """The C++ library's version (include/slosh/version.hpp), which the module reports as
    slosh.__version__."""
    text = (SOURCE / "include" / "slosh" / "version.hpp").read_text()
    m = re.search(r'#define\s+SLOSH_VERSION_STRING\s+"([^"]+)"', text)
    if m is None:
        raise RuntimeError("slosh_build: no SLOSH_VERSION_STRING in include/slosh/version.hpp")
    return m.group(1)


def _tag():
    """The wheel tag of this interpreter: cpXY-cpXY-<platform> (the extension is CPython's)."""
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = impl + getattr(sys, "abiflags", "")  # e.g. cp313t for a free-threaded build
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}-{abi}-{platform}"


def _metadata():
    return (
        "Metadata-Version: 2.1\n"
        f"Name: {NAME}\n"
        f"Version: {_version()}\n"
        f"Summary: {SUMMARY}\n"
        "License: MIT\n"
        "Requires-Python: >=3.9\n"
        "Requires-Dist: numpy\n"
        "Provides-Extra: plot\n"
        "Requires-Dist: matplotlib; extra == \"plot\"\n"
        "Provides-Extra: pandas\n"
        "Requires-Dist: pandas; extra == \"pandas\"\n"
    )


def _dist_info():
    return f"{NAME}-{_version()}.dist-info"


def _build_dir(config_settings):
    given = (config_settings or {}).get("build-dir") or os.environ.get("SLOSH_PIP_BUILD_DIR")
    if given:
        return pathlib.Path(given).resolve()
    return SOURCE / "build" / f"pip-{sys.implementation.cache_tag}"


def _run(cmd, cwd=None):
    print("slosh_build:", " ".join(str(c) for c in cmd), flush=True)
    r = subprocess.run([str(c) for c in cmd], cwd=cwd)
    if r.returncode != 0:
        raise RuntimeError(f"slosh_build: {' '.join(str(c) for c in cmd)} failed ({r.returncode})")


def _cmake_cache(build):
    cache = build / "CMakeCache.txt"
    values = {}
    if cache.exists():
        for line in cache.read_text(errors="replace").splitlines():
            m = re.match(r"^([A-Za-z0-9_]+):[A-Z]+=(.*)$", line)
            if m:
                values[m.group(1)] = m.group(2)
    return values


def _configure(build):
    cache = _cmake_cache(build)
    if cache:
        python = cache.get("Python3_EXECUTABLE", "")
        same = python and os.path.realpath(python) == os.path.realpath(sys.executable)
        if not same and python:
            # A venv's python is a link to the interpreter it was made from: compare the
            # extension suffix the two load instead.
            probe = subprocess.run(
                [python, "-c", "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"],
                capture_output=True, text=True,
            )
            same = probe.stdout.strip() == sysconfig.get_config_var("EXT_SUFFIX")
        if not same:
            raise RuntimeError(
                f"slosh_build: the build directory {build} was configured for the Python "
                f"{python or '(none)'}, not for this one ({sys.executable}, extension suffix "
                f"{sysconfig.get_config_var('EXT_SUFFIX')}): choose another build-dir"
            )
        if cache.get("SLOSH_BUILD_PYTHON", "ON").upper() in ("OFF", "0", "FALSE", "NO"):
            raise RuntimeError(f"slosh_build: {build} has SLOSH_BUILD_PYTHON=OFF")
        return
    build.mkdir(parents=True, exist_ok=True)
    cmd = ["cmake", "-S", SOURCE, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
           "-DSLOSH_BUILD_PYTHON=ON", "-DSLOSH_BUILD_TESTS=OFF", "-DSLOSH_BUILD_EXAMPLES=OFF",
           "-DSLOSH_BUILD_BENCHMARKS=OFF", "-DSLOSH_BUILD_DOC_SNIPPETS=OFF",
           "-DSLOSH_INSTALL=OFF", f"-DPython3_EXECUTABLE={sys.executable}"]
    if shutil.which("ninja"):
        cmd += ["-G", "Ninja"]
    _run(cmd)


def _build(config_settings):
    """Configures (when needed) and builds the module; returns the package folder it is in."""
    build = _build_dir(config_settings)
    _configure(build)
    jobs = os.environ.get("SLOSH_PIP_JOBS") or str(os.cpu_count() or 1)
    _run(["cmake", "--build", build, "--target", "slosh_python", "--parallel", jobs])
    package = build / "python" / NAME
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    if not (package / f"_slosh{suffix}").exists():
        found = sorted(p.name for p in package.glob("_slosh*"))
        raise RuntimeError(
            f"slosh_build: {package} has no _slosh{suffix} for this interpreter "
            f"({sys.executable}); found: {', '.join(found) or 'nothing'}"
        )
    return package


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


# --- PEP 517 hooks -------------------------------------------------------------------------------


def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info = pathlib.Path(metadata_directory) / _dist_info()
    info.mkdir(parents=True, exist_ok=True)
    (info / "METADATA").write_text(_metadata())
    return info.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    package = _build(config_settings)
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    files = [f"_slosh{suffix}", "__init__.py", "__init__.pyi", "presets.pyi", "tanks.pyi",
             "excitation.pyi", "spatial.pyi",
             "py.typed"]
    files += [f for f in ("campaign.pyi",) if (package / f).exists()]
    missing = [f for f in files if not (package / f).exists()]
    if missing:
        raise RuntimeError(f"slosh_build: {package} lacks {', '.join(missing)}")
    name = f"{NAME}-{_version()}-{_tag()}.whl"
    path = pathlib.Path(wheel_directory) / name
    info = _dist_info()
    record = []
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as z:
        def add(arcname, data):
            # A fixed date and the usual modes: the same build gives the same wheel.
            info = zipfile.ZipInfo(arcname, date_time=(2020, 1, 1, 0, 0, 0))
            mode = 0o755 if arcname.endswith(".so") else 0o644
            info.external_attr = (0o100000 | mode) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
            record.append(_record_line(arcname, data))

        for f in files:
            add(f"{NAME}/{f}", (package / f).read_bytes())
        add(f"{info}/METADATA", _metadata().encode())
        add(f"{info}/WHEEL", (
            "Wheel-Version: 1.0\nGenerator: slosh_build\nRoot-Is-Purelib: false\n"
            f"Tag: {_tag()}\n").encode())
        add(f"{info}/LICENSE", (SOURCE / "LICENSE").read_bytes())
        record.append(f"{info}/RECORD,,")
        rec = zipfile.ZipInfo(f"{info}/RECORD", date_time=(2020, 1, 1, 0, 0, 0))
        rec.external_attr = (0o100000 | 0o644) << 16
        rec.compress_type = zipfile.ZIP_DEFLATED
        z.writestr(rec, "\n".join(record) + "\n")
    return name


def build_sdist(sdist_directory, config_settings=None):
    """The source tree as it is in git (every tracked file), or without build/ and .git."""
    base = f"{NAME}-{_version()}"
    name = f"{base}.tar.gz"
    try:
        listed = subprocess.run(["git", "ls-files", "-z"], cwd=SOURCE, capture_output=True,
                                check=True).stdout.decode().split("\0")
        paths = [SOURCE / p for p in listed if p]
    except (OSError, subprocess.CalledProcessError):
        paths = [p for p in SOURCE.rglob("*") if p.is_file()
                 and not {"build", ".git"} & set(p.relative_to(SOURCE).parts)]
    with tarfile.open(pathlib.Path(sdist_directory) / name, "w:gz") as t:
        for p in paths:
            if p.is_file():
                t.add(p, arcname=f"{base}/{p.relative_to(SOURCE)}")
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        import io

        t.addfile(info, io.BytesIO(data))
    return name
